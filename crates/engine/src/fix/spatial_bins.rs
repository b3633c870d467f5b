//! The bins of `fix ave/spatial`: 1d layers, 2d pencils or 3d boxes along the box axes,
//! and the sums of one sample over them.
//!
//! Layout (LIGGGHTS 3.8.0, measured and read from its behaviour): in each binned
//! dimension `d` with origin `o` (the box's lower or upper face, its centre, or a
//! coordinate) and thickness `Δ`, bins start at `o` and repeat in both directions until
//! they cover the box `[lo, hi]`: the lowest boundary is
//! `lo' = o + n Δ` with `n = ⌊(lo − o)/Δ⌋` (as a truncation of `(lo − o)·(1/Δ)`) when
//! `o < lo`, else `o − n Δ` with `n = ⌊(o − lo)·(1/Δ)⌋`, less one more `Δ` if that is
//! still above `lo`; the highest `hi'` likewise; the number of layers is
//! `round((hi' − lo')·(1/Δ))`. Bin `i` has its centre at `lo' + (i + ½) Δ`. With several
//! dimensions the bins are numbered with the last dimension varying fastest.
//!
//! A particle at coordinate `x` (first wrapped into a periodic box dimension once:
//! `x < lo` adds the box length, `x ≥ hi` subtracts it) falls in layer
//! `trunc((x − lo')·(1/Δ))`, clamped to the first and last layer: particles beyond the
//! bins count in the outermost ones. With `units reduced` the coordinates are the box
//! fractions `(x − lo)·(1/L)`, the box `[0, 1]`.
//!
//! The volume of a bin, for the densities, is the box volume times `Δ/L` for each binned
//! dimension.

/// Where the bins of one dimension start (`origin`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Origin {
    /// `lower`: the box's lower face.
    Lower,
    /// `center`: the middle of the box.
    Center,
    /// `upper`: the box's upper face.
    Upper,
    /// A coordinate (already in the fix's units: scaled by the lattice spacing for
    /// `units lattice`, a box fraction for `units reduced`).
    At(f64),
}

/// One binned dimension as given on the line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    /// 0, 1, 2 for x, y, z.
    pub dim: usize,
    /// Where its bins start.
    pub origin: Origin,
    /// Bin thickness (in the fix's units, as `origin`).
    pub delta: f64,
}

/// The bins for the current box.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Per binned dimension: lowest boundary, `1/Δ`, number of layers.
    axes: Vec<(usize, f64, f64, usize)>,
    /// Per bin: the centre's coordinate in each binned dimension.
    pub centres: Vec<Vec<f64>>,
    /// Volume of one bin (length units cubed, also with `units reduced`).
    pub volume: f64,
}

/// The box as the fix sees it: bounds in the fix's units, periodicity, and the true
/// box for the bin volume.
#[derive(Clone, Copy, Debug)]
pub struct BoxView {
    /// Lower corner (0 for `units reduced`).
    pub lo: [f64; 3],
    /// Upper corner (1 for `units reduced`).
    pub hi: [f64; 3],
    /// Whether each dimension is periodic.
    pub periodic: [bool; 3],
    /// The box's edge lengths in length units.
    pub lengths: [f64; 3],
}

impl Layout {
    /// The bins of `axes` for `view`.
    pub fn new(axes: &[Axis], view: &BoxView) -> Layout {
        let mut volume: f64 = view.lengths.iter().product();
        let mut out = Vec::with_capacity(axes.len());
        for a in axes {
            let (lo, hi) = (view.lo[a.dim], view.hi[a.dim]);
            let origin = match a.origin {
                Origin::Lower => lo,
                Origin::Upper => hi,
                Origin::Center => 0.5 * (lo + hi),
                Origin::At(o) => o,
            };
            let inv = 1.0 / a.delta;
            let first = if origin < lo {
                origin + ((lo - origin) * inv) as i32 as f64 * a.delta
            } else {
                let b = origin - ((origin - lo) * inv) as i32 as f64 * a.delta;
                if b > lo {
                    b - a.delta
                } else {
                    b
                }
            };
            let last = if origin < hi {
                let b = origin + ((hi - origin) * inv) as i32 as f64 * a.delta;
                if b < hi {
                    b + a.delta
                } else {
                    b
                }
            } else {
                origin - ((origin - hi) * inv) as i32 as f64 * a.delta
            };
            let n = ((last - first) * inv + 0.5) as i32;
            let n = n.max(1) as usize;
            // the bin volume uses the fix's thickness over the box length in the same units
            let length = hi - lo;
            volume *= a.delta / length;
            out.push((a.dim, first, inv, n));
        }
        let total: usize = out.iter().map(|a| a.3).product();
        let centres = (0..total)
            .map(|k| {
                let mut rest = k;
                let mut c = vec![0.0; out.len()];
                for (m, a) in axes.iter().enumerate().rev() {
                    let n = out[m].3;
                    c[m] = out[m].1 + ((rest % n) as f64 + 0.5) * a.delta;
                    rest /= n;
                }
                c
            })
            .collect();
        Layout {
            axes: out,
            centres,
            volume,
        }
    }

    /// Number of bins.
    pub fn len(&self) -> usize {
        self.centres.len()
    }

    /// Whether there are no bins (never: every dimension has at least one layer).
    pub fn is_empty(&self) -> bool {
        self.centres.is_empty()
    }

    /// Number of binned dimensions.
    pub fn dims(&self) -> usize {
        self.axes.len()
    }

    /// The bin of a particle at `x` (in the fix's units), wrapped once into periodic
    /// dimensions of `view` and clamped to the outermost bins.
    pub fn bin_of(&self, x: [f64; 3], view: &BoxView) -> usize {
        let mut bin = 0;
        for &(dim, first, inv, n) in &self.axes {
            let mut c = x[dim];
            if view.periodic[dim] {
                let length = view.hi[dim] - view.lo[dim];
                if c < view.lo[dim] {
                    c += length;
                }
                if c >= view.hi[dim] {
                    c -= length;
                }
            }
            let i = (((c - first) * inv) as i32).clamp(0, n as i32 - 1) as usize;
            bin = bin * n + i;
        }
        bin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(lo: f64, hi: f64, periodic: bool) -> BoxView {
        BoxView {
            lo: [lo; 3],
            hi: [hi; 3],
            periodic: [periodic; 3],
            lengths: [hi - lo; 3],
        }
    }

    #[test]
    fn layers_cover_the_box_from_the_origin() {
        let v = view(0.0, 1.0, false);
        let axis = |origin, delta| Axis {
            dim: 2,
            origin,
            delta,
        };
        let l = Layout::new(&[axis(Origin::Lower, 0.25)], &v);
        assert_eq!(l.len(), 4);
        assert_eq!(l.centres[0], vec![0.125]);
        // an origin inside the box: layers on both sides, the outer ones sticking out
        let l = Layout::new(&[axis(Origin::At(0.1), 0.25)], &v);
        assert_eq!(l.len(), 5);
        assert!((l.centres[0][0] - (0.1 - 0.25 + 0.125)).abs() < 1e-15);
        // the particles beyond the bins go to the outermost ones
        assert_eq!(l.bin_of([0.0, 0.0, -3.0], &v), 0);
        assert_eq!(l.bin_of([0.0, 0.0, 7.0], &v), 4);
        assert_eq!(l.volume, 0.25);
    }

    #[test]
    fn the_last_dimension_varies_fastest_and_periodic_coordinates_wrap() {
        let v = view(0.0, 1.0, true);
        let axes = [
            Axis {
                dim: 0,
                origin: Origin::Lower,
                delta: 0.5,
            },
            Axis {
                dim: 1,
                origin: Origin::Lower,
                delta: 0.25,
            },
        ];
        let l = Layout::new(&axes, &v);
        assert_eq!(l.len(), 8);
        assert_eq!(l.centres[1], vec![0.25, 0.375]);
        assert_eq!(l.bin_of([0.75, 0.3, 0.0], &v), 5);
        // x = 1.2 wraps to 0.2, y = -0.1 to 0.9
        assert_eq!(l.bin_of([1.2, -0.1, 0.0], &v), 3);
    }
}

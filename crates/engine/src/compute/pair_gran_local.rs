//! `compute ID group pair/gran/local [keywords]` and `compute ID group wall/gran/local
//! [keywords]`: one row per particle-particle contact (or particle-mesh contact) of the
//! group, the values LIGGGHTS 3.8.0's `ComputePairGranLocal` writes (read off
//! `compute_pair_gran_local.cpp` and measured with LIGGGHTS 3.8.0).
//!
//! Keywords (each at most once, any order; none given means `pos vel id force torque
//! history contactArea`). The columns always come in this order, whatever the order of
//! the keywords:
//!
//! | keyword | columns (pair) | columns (wall) |
//! |---|---|---|
//! | `pos` | `x_i` (3), `x_j` (3), both mapped into a periodic box | contact point (3), `x` (3) |
//! | `vel` | `v_i` (3), `v_j` (3) | wall velocity at the contact point (3), `v` (3) |
//! | `id` | tag of i, tag of j, 1 if the contact is across a periodic face else 0 | mesh (0-based in the wall's list), triangle (0-based, file order), tag |
//! | `force` | force on i (3) | force on the particle (3) |
//! | `force_normal` | `(F . n) n`, `n = (x_j - x_i)/abs(x_j - x_i)` (3) | same, `n` towards the contact point (3) |
//! | `force_tangential` | `F - (F . n) n` (3) | same (3) |
//! | `torque` | contact torque on i (3) | on the particle (3) |
//! | `history` | the contact history (the model's number of values) | same |
//! | `contactArea` | `-pi/4 (r-ri-rj)(r+ri-rj)(r-ri+rj)(r+ri+rj) / r^2` | `pi (R^2 - d^2)` |
//! | `delta` | `ri + rj - r` | `R - d` |
//! | `contactPoint` | `(x_i rj + x_j ri) / (ri + rj)` (3) | 0 0 0 (as LIGGGHTS 3.8.0) |
//! | `heatFlux` | conductive heat flow into i, `hc (T_j - T_i)` (W) | into the particle from the wall |
//!
//! (`r` the centre distance, `d` the centre's distance to the wall, `R` its radius.)
//!
//! The values are those of the current state: when an output reads them, the contact
//! models are evaluated again on the current positions, velocities and the stored history,
//! without changing the history (LIGGGHTS's `compute_pgl`, `shearupdate = 0`): see
//! [`super::gran_local_pairs`] and [`super::gran_local_walls`].

use super::{Compute, ComputeHeader, LocalData};
use crate::error::{InputError, Result};
use crate::script::Args;
use crate::simulation::Simulation;

/// The keywords given (what the rows hold).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Keywords {
    /// `pos` given.
    pub pos: bool,
    /// `vel` given.
    pub vel: bool,
    /// `id` given.
    pub id: bool,
    /// `force` given.
    pub force: bool,
    /// `force_normal` given.
    pub force_normal: bool,
    /// `force_tangential` given.
    pub force_tangential: bool,
    /// `torque` given.
    pub torque: bool,
    /// `history` given.
    pub history: bool,
    /// `contactArea` given.
    pub contact_area: bool,
    /// `delta` given.
    pub delta: bool,
    /// `contactPoint` given.
    pub contact_point: bool,
    /// `heatFlux` given.
    pub heat_flux: bool,
}

/// Every keyword, in the order of the columns.
const NAMES: &[&str] = &[
    "pos",
    "vel",
    "id",
    "force",
    "force_normal",
    "force_tangential",
    "torque",
    "history",
    "contactArea",
    "delta",
    "contactPoint",
    "heatFlux",
];

impl Keywords {
    /// LIGGGHTS's default (no keyword): `pos vel id force torque history contactArea`.
    fn default_set() -> Self {
        Keywords {
            pos: true,
            vel: true,
            id: true,
            force: true,
            torque: true,
            history: true,
            contact_area: true,
            ..Keywords::default()
        }
    }

    fn flag(&mut self, name: &str) -> Option<&mut bool> {
        Some(match name {
            "pos" => &mut self.pos,
            "vel" => &mut self.vel,
            "id" => &mut self.id,
            "force" => &mut self.force,
            "force_normal" => &mut self.force_normal,
            "force_tangential" => &mut self.force_tangential,
            "torque" => &mut self.torque,
            "history" => &mut self.history,
            "contactArea" => &mut self.contact_area,
            "delta" => &mut self.delta,
            "contactPoint" => &mut self.contact_point,
            "heatFlux" => &mut self.heat_flux,
            _ => return None,
        })
    }

    /// Columns of a row with `hist_len` history values.
    pub fn columns(&self, hist_len: usize) -> usize {
        let n = |b: bool, k: usize| if b { k } else { 0 };
        n(self.pos, 6)
            + n(self.vel, 6)
            + n(self.id, 3)
            + n(self.force, 3)
            + n(self.force_normal, 3)
            + n(self.force_tangential, 3)
            + n(self.torque, 3)
            + n(self.history, hist_len)
            + n(self.contact_area, 1)
            + n(self.delta, 1)
            + n(self.contact_point, 3)
            + n(self.heat_flux, 1)
    }
}

/// What one contact gives, before it is cut to the keywords' columns ([`Row::push`]).
#[derive(Clone, Debug, Default)]
pub struct Row<'h> {
    /// Positions (pair: i, j; wall: contact point, particle).
    pub pos: [[f64; 3]; 2],
    /// Velocities (pair: i, j; wall: wall at the contact point, particle).
    pub vel: [[f64; 3]; 2],
    /// IDs and the periodicity flag (wall: mesh, triangle, particle).
    pub id: [f64; 3],
    /// Contact force on i.
    pub force: [f64; 3],
    /// Its part along the line of centres.
    pub force_normal: [f64; 3],
    /// The rest.
    pub force_tangential: [f64; 3],
    /// Contact torque on i.
    pub torque: [f64; 3],
    /// The contact history.
    pub history: &'h [f64],
    /// Geometric contact area.
    pub contact_area: f64,
    /// Overlap.
    pub delta: f64,
    /// Contact point (0 for walls).
    pub contact_point: [f64; 3],
    /// Conductive heat flow into i.
    pub heat_flux: f64,
}

impl Row<'_> {
    /// Append the row's columns of `kw` to `out`.
    pub fn push(&self, kw: &Keywords, out: &mut Vec<f64>) {
        if kw.pos {
            out.extend(self.pos[0].iter().chain(&self.pos[1]));
        }
        if kw.vel {
            out.extend(self.vel[0].iter().chain(&self.vel[1]));
        }
        if kw.id {
            out.extend(self.id);
        }
        if kw.force {
            out.extend(self.force);
        }
        if kw.force_normal {
            out.extend(self.force_normal);
        }
        if kw.force_tangential {
            out.extend(self.force_tangential);
        }
        if kw.torque {
            out.extend(self.torque);
        }
        if kw.history {
            out.extend_from_slice(self.history);
        }
        if kw.contact_area {
            out.push(self.contact_area);
        }
        if kw.delta {
            out.push(self.delta);
        }
        if kw.contact_point {
            out.extend(self.contact_point);
        }
        if kw.heat_flux {
            out.push(self.heat_flux);
        }
    }
}

/// The normal and tangential parts of `f` along the unit vector of `d` (LIGGGHTS:
/// `vectorNormalize3D`, then `fn = (f . n) n`, `ft = f - fn`).
pub fn split_force(f: [f64; 3], d: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let n = if len > 0.0 {
        let inv = 1.0 / len;
        [d[0] * inv, d[1] * inv, d[2] * inv]
    } else {
        d
    };
    let mag = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
    let fnorm = [n[0] * mag, n[1] * mag, n[2] * mag];
    (fnorm, [f[0] - fnorm[0], f[1] - fnorm[1], f[2] - fnorm[2]])
}

/// Which contacts the compute lists.
#[derive(Clone, Debug)]
pub enum Source {
    /// Particle-particle contacts of the pair style.
    Pairs,
    /// Particle-triangle contacts of the mesh wall fix with this ID.
    Walls(String),
}

/// A `pair/gran/local` or `wall/gran/local` compute.
pub struct GranLocal {
    header: ComputeHeader,
    keywords: Keywords,
    source: Source,
    /// History values per contact of the model the rows come from.
    hist_len: usize,
}

/// The style's name for messages.
fn style_of(h: &ComputeHeader) -> &str {
    &h.style
}

/// `compute ID group pair/gran/local|wall/gran/local [keywords]`.
pub fn create(
    sim: &mut Simulation,
    header: ComputeHeader,
    args: &mut Args,
) -> Result<Box<dyn Compute>> {
    let wall = header.style == "wall/gran/local";
    let style = style_of(&header).to_string();
    // errors about the set-up point at the style word
    let style_word = args.last();
    let mut kw = Keywords::default();
    let mut any = false;
    while let Some(w) = args.peek() {
        args.word("keyword")?;
        let name = w.text.as_str();
        if matches!(name, "ms_id" | "verbose" | "extraSurfDistance") {
            return Err(InputError::at(
                w.span.clone(),
                format!("compute {style} keyword '{name}' is not supported yet by granroast"),
            ));
        }
        let Some(flag) = kw.flag(name) else {
            return Err(InputError::at(
                w.span.clone(),
                format!(
                    "unknown compute {style} keyword '{name}': expected {}",
                    NAMES.join(", ")
                ),
            ));
        };
        if *flag {
            return Err(InputError::at(
                w.span.clone(),
                format!("compute {style} keyword '{name}' is given twice"),
            ));
        }
        *flag = true;
        any = true;
    }
    if !any {
        kw = Keywords::default_set();
    }
    let fail = |m: String| Err(InputError::at(style_word.span.clone(), m));
    if sim.world.step > 0 {
        return fail(format!(
            "compute {style} must be defined before the first run (as LIGGGHTS requires)"
        ));
    }
    let Some(pair) = sim.world.pair.as_ref() else {
        return fail(format!(
            "compute {style} needs a granular pair style: define pair_style gran first"
        ));
    };
    let (source, hist_len) = if wall {
        let Some((id, hl)) = super::gran_local_walls::find_mesh_wall(sim) else {
            return fail(
                "compute wall/gran/local needs a fix wall/gran with mesh walls (primitive walls are not listed, as in LIGGGHTS), defined before the compute".to_string(),
            );
        };
        (Source::Walls(id), hl)
    } else {
        (Source::Pairs, pair.model.history_len())
    };
    // one such compute per pair style or wall fix, as in LIGGGHTS
    let twin = sim
        .computes
        .iter()
        .find(|c| c.header().style == header.style && c.local_columns().is_some());
    if let Some(t) = twin {
        return fail(format!(
            "compute {} is already a {style} compute: LIGGGHTS allows only one per {}",
            t.header().id,
            if wall { "fix wall/gran" } else { "pair style" }
        ));
    }
    if kw.history && hist_len == 0 {
        let hint = if any {
            ""
        } else {
            " (the default keywords include history: give the keywords you want)"
        };
        return fail(format!(
            "compute {style} history: the contact model keeps no history (e.g. tangential no_history){hint}"
        ));
    }
    if kw.heat_flux {
        let heat = sim
            .fixes
            .iter()
            .rev()
            .find(|f| f.header().style.starts_with("heat/gran"));
        match heat {
            None => {
                return fail(format!(
                    "compute {style} heatFlux needs a fix heat/gran/conduction defined before it"
                ))
            }
            Some(f) if f.header().group != header.group => {
                return fail(format!(
                    "compute {style} heatFlux: the compute's group must be that of fix {} ({}), as LIGGGHTS requires",
                    f.header().id,
                    f.header().group_name
                ))
            }
            Some(_) => {}
        }
    }
    Ok(Box::new(GranLocal {
        header,
        keywords: kw,
        source,
        hist_len,
    }))
}

impl Compute for GranLocal {
    fn header(&self) -> &ComputeHeader {
        &self.header
    }
    fn local_columns(&self) -> Option<usize> {
        Some(self.keywords.columns(self.hist_len))
    }
    fn gran_local_keywords(&self) -> Option<Keywords> {
        Some(self.keywords)
    }
    fn local(&self, sim: &Simulation) -> Option<std::result::Result<LocalData, String>> {
        let cols = self.keywords.columns(self.hist_len);
        Some(match &self.source {
            Source::Pairs => {
                super::gran_local_pairs::rows(sim, self.header.group, &self.keywords, cols)
            }
            Source::Walls(id) => {
                super::gran_local_walls::rows(sim, id, self.header.group, &self.keywords, cols)
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_and_every_keyword_give_liggghts_column_counts() {
        assert_eq!(Keywords::default_set().columns(3), 25);
        let mut all = Keywords::default();
        for n in NAMES {
            *all.flag(n).unwrap() = true;
        }
        assert_eq!(all.columns(3), 36);
    }

    #[test]
    fn a_force_splits_into_parts_along_and_across_the_line() {
        let (n, t) = split_force([1.0, 2.0, 3.0], [0.0, 0.0, -2.0]);
        assert_eq!(n, [0.0, 0.0, 3.0]);
        assert_eq!(t, [1.0, 2.0, 0.0]);
    }
}

//! Particle data, stored as structure of arrays.
//!
//! [`Particles`] owns one column per property. Indices `0..nlocal` are the
//! particles this process owns; `nlocal..len()` are ghosts: periodic images
//! (and, later, copies of particles owned by other processes) that exist so
//! contacts across a boundary are found like any other. Ghost columns are
//! refreshed from their owners every step (`forward`) and ghost forces are
//! added back to the owners (`reverse`), as in LAMMPS.
//!
//! Fixes register extra per-particle columns by name (temperature, heat
//! flux, wall contact history, ...) and keep the returned [`PropId`]; inner
//! loops use the handle, never the name. Deleting or re-ordering particles
//! permutes every column together, so nothing can fall out of step.

mod capacity;
pub mod groups;
pub mod momentum;
mod reorder;

pub use capacity::{capacity_error, MAX_PARTICLES};
pub use groups::Groups;

/// Moment of inertia factor of a solid sphere: I = 2/5 m r^2.
pub const SPHERE_INERTIA: f64 = 0.4;

/// Handle of a registered per-particle column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PropId(pub usize);

/// How a registered column behaves.
#[derive(Clone, Debug)]
pub struct PropSpec {
    /// Name users see, e.g. `Temp`; a name starting with `_` marks an internal column
    /// that outputs (`f_NAME`) and `set property/atom` do not offer.
    pub name: String,
    /// Values per particle (1 for a scalar, 3 for a vector, n for history).
    pub width: usize,
    /// Value given to new particles.
    pub default: f64,
    /// Copied to ghosts every step (needed by contacts across periodic boundaries).
    pub forward: bool,
    /// Ghost values added back to the owner after the contact pass (fluxes).
    pub reverse: bool,
}

/// An extra per-particle column.
#[derive(Clone, Debug)]
pub struct Column {
    /// What it is.
    pub spec: PropSpec,
    /// `width` values per particle, particle-major.
    pub data: Vec<f64>,
}

/// All particles: local ones first, then ghosts.
#[derive(Clone, Debug, Default)]
pub struct Particles {
    /// Atom ID (`id` in dumps), unique, >= 1.
    pub tag: Vec<i64>,
    /// Atom type, 1-based as in scripts.
    pub kind: Vec<usize>,
    /// Group membership bits (bit 0 = `all`).
    pub mask: Vec<u32>,
    /// Position.
    pub x: Vec<[f64; 3]>,
    /// Velocity.
    pub v: Vec<[f64; 3]>,
    /// Angular velocity.
    pub omega: Vec<[f64; 3]>,
    /// Force accumulated this step.
    pub f: Vec<[f64; 3]>,
    /// Torque accumulated this step.
    pub torque: Vec<[f64; 3]>,
    /// Radius.
    pub radius: Vec<f64>,
    /// Mass (LAMMPS `rmass`).
    pub rmass: Vec<f64>,
    /// Density (kept so `set diameter` can recompute the mass).
    pub density: Vec<f64>,
    /// Periodic image counts (for unwrapped coordinates xu, yu, zu).
    pub image: Vec<[i32; 3]>,
    /// Extra columns registered by fixes.
    pub extra: Vec<Column>,
    /// Per-component values given to new particles, for columns whose components start
    /// from different values (`fix property/atom ... vector 1 2 3`); other columns give
    /// every component their `default`. Set by [`Particles::set_defaults`].
    pub component_defaults: std::collections::HashMap<PropId, Vec<f64>>,
    /// Number of owned particles; the rest are ghosts.
    pub nlocal: usize,
    /// For each ghost (index - nlocal): the owner's index.
    pub ghost_owner: Vec<usize>,
    /// For each ghost: the shift added to the owner's position.
    pub ghost_shift: Vec<[f64; 3]>,
}

/// Values of a new particle.
#[derive(Clone, Debug)]
pub struct NewParticle {
    /// Atom ID.
    pub tag: i64,
    /// Atom type (1-based).
    pub kind: usize,
    /// Radius.
    pub radius: f64,
    /// Density.
    pub density: f64,
    /// Position.
    pub x: [f64; 3],
    /// Velocity.
    pub v: [f64; 3],
    /// Angular velocity.
    pub omega: [f64; 3],
}

/// Mass of a sphere of radius `r` and density `rho`, computed as LIGGGHTS does.
pub fn sphere_mass(r: f64, rho: f64) -> f64 {
    4.0 * std::f64::consts::PI / 3.0 * r * r * r * rho
}

/// What is wrong with the mass of a sphere of radius `r` and density `rho` (both
/// positive): none when it is a positive finite number; else the message for the input
/// that gave it (a diameter of 1e300 overflows, one of 1e-200 underflows to zero, and
/// either would stop the run later with forces that are not numbers).
pub fn sphere_mass_problem(r: f64, rho: f64) -> Option<String> {
    let m = sphere_mass(r, rho);
    (!(m > 0.0 && m.is_finite())).then(|| {
        let g = crate::simulation::fmt_g6;
        format!(
            "diameter {} and density {} give a mass of {}: expected a diameter and density whose mass 4/3 pi r^3 rho is a positive finite number",
            g(2.0 * r),
            g(rho),
            g(m)
        )
    })
}

impl Particles {
    /// Number of particles including ghosts.
    pub fn len(&self) -> usize {
        self.tag.len()
    }

    /// True when there are no particles at all.
    pub fn is_empty(&self) -> bool {
        self.tag.is_empty()
    }

    /// Number of ghosts.
    pub fn nghost(&self) -> usize {
        self.len() - self.nlocal
    }

    /// Register a column, or return the existing one of the same name.
    ///
    /// An existing column keeps its values (e.g. temperatures read from a restart file)
    /// and takes the new default and flags; if its width differs (a contact model with
    /// more history), it is started again with the new default.
    pub fn register(&mut self, spec: PropSpec) -> PropId {
        if let Some(id) = self.find(&spec.name) {
            let n = self.len();
            let col = &mut self.extra[id.0];
            if col.spec.width != spec.width {
                col.data = vec![spec.default; n * spec.width];
            }
            col.spec = spec;
            self.component_defaults.remove(&id);
            return id;
        }
        let n = self.len();
        let data = vec![spec.default; n * spec.width];
        self.extra.push(Column { spec, data });
        PropId(self.extra.len() - 1)
    }

    /// Give new particles `defaults` (one value per component, `width` of them) in
    /// column `id`, instead of its spec's single `default` in every component.
    pub fn set_defaults(&mut self, id: PropId, defaults: Vec<f64>) {
        debug_assert_eq!(defaults.len(), self.extra[id.0].spec.width);
        self.component_defaults.insert(id, defaults);
    }

    /// Find a registered column by name.
    pub fn find(&self, name: &str) -> Option<PropId> {
        self.extra
            .iter()
            .position(|c| c.spec.name == name)
            .map(PropId)
    }

    /// A registered column.
    pub fn column(&self, id: PropId) -> &Column {
        &self.extra[id.0]
    }

    /// A registered column's values.
    pub fn values(&self, id: PropId) -> &[f64] {
        &self.extra[id.0].data
    }

    /// A registered column's values, mutable.
    pub fn values_mut(&mut self, id: PropId) -> &mut [f64] {
        &mut self.extra[id.0].data
    }

    /// Give up column `id` when its owner goes (`unfix`): it keeps its place, so the
    /// other columns keep their handles, but holds nothing and goes by `name`, which no
    /// output or new owner looks up.
    pub fn retire(&mut self, id: PropId, name: String) {
        let c = &mut self.extra[id.0];
        c.spec.name = name;
        c.spec.width = 0;
        c.data.clear();
        self.component_defaults.remove(&id);
    }

    /// Remove all ghosts (before re-building them).
    pub fn clear_ghosts(&mut self) {
        self.truncate(self.nlocal);
        self.ghost_owner.clear();
        self.ghost_shift.clear();
    }

    fn truncate(&mut self, n: usize) {
        self.tag.truncate(n);
        self.kind.truncate(n);
        self.mask.truncate(n);
        self.x.truncate(n);
        self.v.truncate(n);
        self.omega.truncate(n);
        self.f.truncate(n);
        self.torque.truncate(n);
        self.radius.truncate(n);
        self.rmass.truncate(n);
        self.density.truncate(n);
        self.image.truncate(n);
        for c in &mut self.extra {
            c.data.truncate(n * c.spec.width);
        }
    }

    /// Add an owned particle (there must be no ghosts).
    pub fn push_local(&mut self, p: NewParticle, mask: u32) {
        debug_assert_eq!(self.nghost(), 0);
        self.tag.push(p.tag);
        self.kind.push(p.kind);
        self.mask.push(mask);
        self.x.push(p.x);
        self.v.push(p.v);
        self.omega.push(p.omega);
        self.f.push([0.0; 3]);
        self.torque.push([0.0; 3]);
        self.radius.push(p.radius);
        self.rmass.push(sphere_mass(p.radius, p.density));
        self.density.push(p.density);
        self.image.push([0; 3]);
        for (k, c) in self.extra.iter_mut().enumerate() {
            match self.component_defaults.get(&PropId(k)) {
                Some(d) => c.data.extend_from_slice(d),
                None => c
                    .data
                    .extend(std::iter::repeat_n(c.spec.default, c.spec.width)),
            }
        }
        self.nlocal += 1;
    }

    /// Append a ghost image of owned particle `owner`, shifted by `shift`.
    pub fn push_ghost(&mut self, owner: usize, shift: [f64; 3]) {
        let i = owner;
        self.tag.push(self.tag[i]);
        self.kind.push(self.kind[i]);
        self.mask.push(self.mask[i]);
        let x = self.x[i];
        self.x
            .push([x[0] + shift[0], x[1] + shift[1], x[2] + shift[2]]);
        self.v.push(self.v[i]);
        self.omega.push(self.omega[i]);
        self.f.push([0.0; 3]);
        self.torque.push([0.0; 3]);
        self.radius.push(self.radius[i]);
        self.rmass.push(self.rmass[i]);
        self.density.push(self.density[i]);
        self.image.push(self.image[i]);
        for c in &mut self.extra {
            let w = c.spec.width;
            for k in 0..w {
                let v = c.data[i * w + k];
                c.data.push(v);
            }
        }
        self.ghost_owner.push(owner);
        self.ghost_shift.push(shift);
    }

    /// Copy positions, velocities and forwarded columns from owners to ghosts.
    pub fn forward(&mut self) {
        let nl = self.nlocal;
        for (g, (&o, s)) in self.ghost_owner.iter().zip(&self.ghost_shift).enumerate() {
            let i = nl + g;
            let x = self.x[o];
            self.x[i] = [x[0] + s[0], x[1] + s[1], x[2] + s[2]];
            self.v[i] = self.v[o];
            self.omega[i] = self.omega[o];
            self.radius[i] = self.radius[o];
            self.rmass[i] = self.rmass[o];
            self.mask[i] = self.mask[o];
        }
        for c in self.extra.iter_mut().filter(|c| c.spec.forward) {
            let w = c.spec.width;
            for (g, &o) in self.ghost_owner.iter().enumerate() {
                let i = nl + g;
                for k in 0..w {
                    c.data[i * w + k] = c.data[o * w + k];
                }
            }
        }
    }

    /// Add ghost forces, torques and reverse columns to their owners, in ghost order.
    pub fn reverse(&mut self) {
        let nl = self.nlocal;
        for (g, &o) in self.ghost_owner.iter().enumerate() {
            let i = nl + g;
            for k in 0..3 {
                self.f[o][k] += self.f[i][k];
                self.torque[o][k] += self.torque[i][k];
            }
        }
        for c in self.extra.iter_mut().filter(|c| c.spec.reverse) {
            let w = c.spec.width;
            for (g, &o) in self.ghost_owner.iter().enumerate() {
                let i = nl + g;
                for k in 0..w {
                    let v = c.data[i * w + k];
                    c.data[o * w + k] += v;
                }
            }
        }
    }

    /// Keep only the owned particles for which `keep` is true, in order (ghosts must be cleared).
    pub fn retain_local(&mut self, keep: &[bool]) {
        debug_assert_eq!(self.nghost(), 0);
        let order: Vec<usize> = (0..self.nlocal).filter(|&i| keep[i]).collect();
        self.permute(&order);
    }

    /// Re-order owned particles: new particle k is old particle `order[k]` (ghosts must be cleared).
    pub fn permute(&mut self, order: &[usize]) {
        fn take<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            let new: Vec<T> = order.iter().map(|&i| v[i]).collect();
            *v = new;
        }
        take(&mut self.tag, order);
        take(&mut self.kind, order);
        take(&mut self.mask, order);
        take(&mut self.x, order);
        take(&mut self.v, order);
        take(&mut self.omega, order);
        take(&mut self.f, order);
        take(&mut self.torque, order);
        take(&mut self.radius, order);
        take(&mut self.rmass, order);
        take(&mut self.density, order);
        take(&mut self.image, order);
        for c in &mut self.extra {
            let w = c.spec.width;
            let mut new = Vec::with_capacity(order.len() * w);
            for &i in order {
                new.extend_from_slice(&c.data[i * w..(i + 1) * w]);
            }
            c.data = new;
        }
        self.nlocal = order.len();
    }

    /// Largest atom ID in use (0 if none).
    pub fn max_tag(&self) -> i64 {
        self.tag[..self.nlocal].iter().copied().max().unwrap_or(0)
    }

    /// The position of particle `i` unwrapped by its periodic image, `x + image * L` per
    /// dimension (LAMMPS' `Domain::unmap` of an orthogonal box); `lengths` are the box's
    /// (zero where a dimension is not periodic, if the caller wants those left alone).
    pub fn unwrapped(&self, i: usize, lengths: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|d| self.x[i][d] + self.image[i][d] as f64 * lengths[d])
    }

    /// Largest radius among owned particles (0 if none).
    pub fn max_radius(&self) -> f64 {
        self.radius[..self.nlocal]
            .iter()
            .copied()
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(tag: i64, x: f64) -> NewParticle {
        NewParticle {
            tag,
            kind: 1,
            radius: 0.5,
            density: 1.0,
            x: [x, 0.0, 0.0],
            v: [0.0; 3],
            omega: [0.0; 3],
        }
    }

    #[test]
    fn columns_move_together() {
        let mut ps = Particles::default();
        let t = ps.register(PropSpec {
            name: "Temp".into(),
            width: 1,
            default: 300.0,
            forward: true,
            reverse: false,
        });
        ps.push_local(p(1, 0.0), 1);
        ps.push_local(p(2, 1.0), 1);
        ps.values_mut(t)[1] = 400.0;
        ps.permute(&[1, 0]);
        assert_eq!(ps.tag, vec![2, 1]);
        assert_eq!(ps.values(t), &[400.0, 300.0]);
        ps.push_ghost(0, [10.0, 0.0, 0.0]);
        assert_eq!(ps.x[2][0], 11.0);
        assert_eq!(ps.values(t)[2], 400.0);
        ps.f[2] = [1.0, 2.0, 3.0];
        ps.reverse();
        assert_eq!(ps.f[0], [1.0, 2.0, 3.0]);
        ps.clear_ghosts();
        assert_eq!(ps.len(), 2);
        ps.retain_local(&[false, true]);
        assert_eq!(ps.tag, vec![1]);
    }
}

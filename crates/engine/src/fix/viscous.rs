//! `fix ID group viscous gamma [scale type ratio ...]`: a drag force `f -= gamma_t v` on
//! each particle of the group, `gamma_t = gamma * ratio` for particles of atom type `t`
//! (ratio 1 unless `scale` sets it), as LIGGGHTS 3.8.0 does in `post_force`, in definition
//! order with the other fixes. The spins are not damped.

use super::{Fix, FixHeader, Hooks};
use crate::error::Result;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::world::World;

/// Damps the group's velocities.
pub struct Viscous {
    header: FixHeader,
    /// The damping coefficient per atom type (index 0 unused).
    gamma: Vec<f64>,
}

/// Parse `gamma [scale type ratio ...]`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let gamma0 = args.f64("gamma (damping coefficient, force/velocity)")?;
    let ntypes = w.domain.ntypes;
    let mut gamma = vec![gamma0; ntypes + 1];
    let mut seen = Seen::new();
    while !args.is_done() {
        let at = args.position();
        args.choice("fix viscous keyword", &["scale"])?;
        let t = args.usize("scale atom type")?;
        if t == 0 || t > ntypes {
            return Err(args.error_last(format!(
                "scale atom type must be between 1 and {ntypes} (the box's atom types), found {t}"
            )));
        }
        gamma[t] = gamma0 * args.f64("scale ratio")?;
        seen.given_as(args, at, &format!("scale {t}"));
    }
    w.warnings.extend(seen.take_warnings());
    Ok(Box::new(Viscous { header, gamma }))
}

impl Fix for Viscous {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn post_force(&mut self, w: &mut World) {
        let p = &mut w.particles;
        let g = self.header.group;
        for i in 0..p.nlocal {
            if p.mask[i] & g != 0 {
                let drag = self.gamma[p.kind[i]];
                for d in 0..3 {
                    p.f[i][d] -= drag * p.v[i][d];
                }
            }
        }
    }
}

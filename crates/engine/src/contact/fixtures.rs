//! Contacts the unit tests of the contact models share.

use super::{PairContact, WallContact};

/// Sphere i (radius 5 mm, 1.3 g, type index 0) meeting sphere j (radius 4 mm, 2.1 g, type
/// index 1) head on along x, 10 µm overlap, closing at 1.5 m/s; dt 1 µs, history updated.
pub fn head_on() -> PairContact {
    let d = [-0.008_99, 0.0, 0.0];
    PairContact {
        delta: d,
        rsq: d[0] * d[0],
        radi: 0.005,
        radj: 0.004,
        massi: 1.3e-3,
        massj: 2.1e-3,
        vi: [1.0, 0.0, 0.0],
        vj: [-0.5, 0.0, 0.0],
        typei: 0,
        typej: 1,
        dt: 1e-6,
        update_history: true,
        ..Default::default()
    }
}

/// A sphere of radius 5 mm, mass `mass` and type index 0, its centre `dz` above a wall of
/// type index 1 (overlap `0.005 - dz`), moving at `vz` along z; dt 1 µs, history updated.
pub fn on_floor(dz: f64, mass: f64, vz: f64) -> WallContact {
    WallContact {
        delta: [0.0, 0.0, dz],
        overlap: 0.005 - dz,
        radius: 0.005,
        mass,
        v: [0.0, 0.0, vz],
        typei: 0,
        wall_type: 1,
        dt: 1e-6,
        update_history: true,
        ..Default::default()
    }
}

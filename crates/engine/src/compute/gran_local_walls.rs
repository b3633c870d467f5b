//! The rows of `compute wall/gran/local`: the particle-triangle contacts of the mesh wall
//! (`fix wall/gran ... mesh`), evaluated again at the current state (read-only), as
//! LIGGGHTS 3.8.0's `FixWallGran::post_force_pgl` does for the compute.
//!
//! The wall is the last `fix wall/gran` with meshes defined before the compute (LIGGGHTS
//! takes the last one too); primitive walls are never listed. A contact is listed when the
//! particle is in the compute's group and it touched the triangle in the last force
//! computation (it has a contact-history slot for it: a face contact skipped because the
//! particle already touches a coplanar neighbour is not listed, as in LIGGGHTS) and still
//! touches it (`d - R <= 0`). Rows come mesh by mesh in the wall's order, triangle by
//! triangle ascending, then by particle ID: LIGGGHTS's loop (by atom index, the ID order
//! until its first atom sort).
//!
//! With `c = x + delta` the contact point (`delta` from the centre to the closest point of
//! the triangle, `d = abs(delta)`), the columns are (LIGGGHTS's `add_wall_1`/`add_wall_2`):
//! `pos` = c, x; `vel` = the wall's velocity at c, v; `id` = mesh index (0-based), triangle
//! index (0-based, file order), particle ID; the force and torque of the wall's model;
//! `force_normal`/`force_tangential` along `c - x`; `contactArea = pi (R^2 - d'^2)` and
//! `delta = R - d'` with `d' = R + (d - R)` as LIGGGHTS rounds it; `contactPoint` is
//! 0 0 0 (LIGGGHTS 3.8.0 does not fill it for walls); `heatFlux` the heat flow from a
//! mesh with a temperature, 0 otherwise.

use super::pair_gran_local::{split_force, Keywords, Row};
use super::LocalData;
use crate::contact::WallContact;
use crate::mesh::geometry::closest_point;
use crate::simulation::Simulation;
use std::f64::consts::PI;

/// The ID and the history length of the mesh wall `compute wall/gran/local` reads: the
/// last mesh wall fix, None if there is none.
pub fn find_mesh_wall(sim: &Simulation) -> Option<(String, usize)> {
    sim.fixes.iter().rev().find_map(|f| {
        f.as_mesh_wall()
            .map(|m| (f.header().id.clone(), m.local_view().model.history_len()))
    })
}

/// One listed contact, before evaluation: sort key (mesh, triangle, particle ID), then the
/// particle index and the near index.
type Listed = (usize, u32, i64, usize, usize);

/// The rows (`cols` values each) of the mesh wall fix `fix_id` for the keywords `kw`.
pub fn rows(
    sim: &Simulation,
    fix_id: &str,
    group: u32,
    kw: &Keywords,
    cols: usize,
) -> std::result::Result<LocalData, String> {
    let Some(wall) = sim
        .fixes
        .iter()
        .find(|f| f.header().id == fix_id)
        .and_then(|f| f.as_mesh_wall())
    else {
        return Err(format!(
            "compute wall/gran/local: the mesh wall fix {fix_id} no longer exists"
        ));
    };
    let view = wall.local_view();
    if cols != kw.columns(view.model.history_len()) {
        return Err(format!(
            "compute wall/gran/local: fix {fix_id} changed since the compute was defined: define the compute again"
        ));
    }
    let w = &sim.world;
    let p = &w.particles;
    let mut listed: Vec<Listed> = Vec::new();
    for (n, &i) in view.near.iter().enumerate() {
        let i = i as usize;
        if i >= p.nlocal || p.mask[i] & group == 0 {
            continue;
        }
        for (m, id) in view.mesh_ids.iter().enumerate() {
            let Some(mw) = w.meshes.get(id) else {
                continue;
            };
            for &tri in view.triangles(n, m) {
                if view.history(n, m, tri).is_none() {
                    continue;
                }
                let Some(c) = closest_point(&mw.mesh, tri as usize, &p.x[i], true) else {
                    continue;
                };
                if c.distance - p.radius[i] > 0.0 {
                    continue;
                }
                listed.push((m, tri, p.tag[i], i, n));
            }
        }
    }
    listed.sort_unstable();
    let mut data = LocalData::new(cols);
    if listed.is_empty() {
        return Ok(data);
    }
    let Some(mat) = view.material else {
        return Err(format!(
            "compute wall/gran/local: the materials of fix {fix_id} are not set up yet (run first)"
        ));
    };
    let cond = w.conduction.as_ref().filter(|c| kw.heat_flux && c.enabled);
    let temp = cond.map(|c| p.values(c.temp));
    let mut hist: Vec<f64> = Vec::new();
    data.values.reserve(listed.len() * cols);
    for &(m, tri, _, i, n) in &listed {
        let Some(mw) = w.meshes.get(&view.mesh_ids[m]) else {
            continue;
        };
        let x = p.x[i];
        let r = p.radius[i];
        let Some(c) = closest_point(&mw.mesh, tri as usize, &x, true) else {
            continue;
        };
        hist.clear();
        hist.extend_from_slice(view.history(n, m, tri).unwrap_or_default());
        let v_wall = mw.velocity_at(tri as usize, &c.bary);
        let overlap = r - c.distance;
        let contact = WallContact {
            delta: [-c.delta[0], -c.delta[1], -c.delta[2]],
            overlap,
            radius: r,
            mass: p.rmass[i],
            v: p.v[i],
            omega: p.omega[i],
            v_wall,
            typei: p.kind[i] - 1,
            wall_type: mw.atom_type - 1,
            dt: w.dt,
            update_history: false,
        };
        let out = view.model.wall(mat, &contact, &mut hist);
        let point: [f64; 3] = std::array::from_fn(|d| x[d] + c.delta[d]);
        let (fnorm, ftan) = split_force(out.force_i, std::array::from_fn(|d| point[d] - x[d]));
        // LIGGGHTS: deltan = d - R (negative), delr = R + deltan, rsq = delr^2
        let delr = r + (c.distance - r);
        let rsq = delr * delr;
        let heat_flux = match (cond, temp, mw.temperature) {
            (Some(cd), Some(t), Some(tw)) => {
                let hc =
                    cd.wall_conductance(r, overlap, p.kind[i] - 1, mw.atom_type - 1, view.area);
                hc * (tw - t[i])
            }
            _ => 0.0,
        };
        let row = Row {
            pos: [point, x],
            vel: [v_wall, p.v[i]],
            id: [m as f64, tri as f64, p.tag[i] as f64],
            force: out.force_i,
            force_normal: fnorm,
            force_tangential: ftan,
            torque: out.torque_i,
            history: &hist,
            contact_area: (r * r - rsq) * PI,
            delta: r - rsq.sqrt(),
            contact_point: [0.0; 3],
            heat_flux,
        };
        row.push(kw, &mut data.values);
    }
    Ok(data)
}

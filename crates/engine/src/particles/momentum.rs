//! Removing a group's linear and angular momentum by changing its particles' velocities
//! (`fix momentum`, `velocity ... zero`). Spins (angular velocities) are never changed.
//!
//! For the particles `i` of the group, of mass `m_i`, velocity `v_i` and unwrapped
//! position `x_i` (the position plus its periodic image times the box length), with
//! `M = sum m_i`:
//!
//! * linear: the centre-of-mass velocity `v_cm = (sum m_i v_i) / M` is subtracted from
//!   every `v_i`, in the chosen dimensions only;
//! * angular: with the centre of mass `x_cm = (sum m_i x_i) / M`, `r_i = x_i - x_cm`,
//!   the angular momentum `L = sum m_i r_i x v_i` and the inertia tensor of the point
//!   masses `I = sum m_i (|r_i|^2 1 - r_i r_i^T)`, the rigid rotation `w = I^-1 L` is
//!   removed: `v_i -= w x r_i`. A group whose inertia tensor cannot be inverted (one
//!   particle, or all on one line) has no rotation to remove and is left alone.
//!
//! These are the definitions of LAMMPS' `Group::vcm`, `xcm`, `angmom`, `inertia` and
//! `omega`, which LIGGGHTS 3.8.0 uses for both commands. The sums run over the owned
//! particles in storage order on one thread, so the result does not depend on the thread
//! count (it may differ from LIGGGHTS' in the last bits, whose particles are in another
//! order).

use super::Particles;

/// The owned particles of `group` (bit mask), in storage order.
pub fn members(p: &Particles, group: u32) -> Vec<usize> {
    (0..p.nlocal).filter(|&i| p.mask[i] & group != 0).collect()
}

/// The box length of each periodic dimension of `domain` (0 for the others, and all 0
/// before there is a box): what unwraps a particle's image for [`zero_angular`].
pub fn periodic_lengths(domain: &crate::domain::Domain) -> [f64; 3] {
    let Some(b) = domain.bounds.as_ref() else {
        return [0.0; 3];
    };
    [0, 1, 2].map(|d| {
        if domain.periodic(d) {
            b.hi[d] - b.lo[d]
        } else {
            0.0
        }
    })
}

/// Subtract the centre-of-mass velocity of the particles `sel` from each of them, in the
/// dimensions `dims` says. Nothing happens when their mass is zero (no particles).
pub fn zero_linear(p: &mut Particles, sel: &[usize], dims: [bool; 3]) {
    let mass: f64 = sel.iter().map(|&i| p.rmass[i]).sum();
    if mass <= 0.0 {
        return;
    }
    let mut momentum = [0.0; 3];
    for &i in sel {
        for (d, m) in momentum.iter_mut().enumerate() {
            *m += p.rmass[i] * p.v[i][d];
        }
    }
    let vcm = momentum.map(|m| m / mass);
    for &i in sel {
        for d in (0..3).filter(|&d| dims[d]) {
            p.v[i][d] -= vcm[d];
        }
    }
}

/// Remove the rigid rotation of the particles `sel` about their centre of mass (see the
/// module docs); `box_lengths` unwrap the positions of periodic images (zero for a
/// dimension that is not periodic, or when there is no box).
pub fn zero_angular(p: &mut Particles, sel: &[usize], box_lengths: [f64; 3]) {
    let mass: f64 = sel.iter().map(|&i| p.rmass[i]).sum();
    if mass <= 0.0 {
        return;
    }
    let unwrapped = |p: &Particles, i: usize| p.unwrapped(i, box_lengths);
    let mut first = [0.0; 3];
    for &i in sel {
        let x = unwrapped(p, i);
        for d in 0..3 {
            first[d] += p.rmass[i] * x[d];
        }
    }
    let xcm = first.map(|s| s / mass);
    let arm = |p: &Particles, i: usize| -> [f64; 3] {
        let x = unwrapped(p, i);
        [x[0] - xcm[0], x[1] - xcm[1], x[2] - xcm[2]]
    };
    let mut angmom = [0.0; 3];
    let mut inertia = [[0.0; 3]; 3];
    for &i in sel {
        let r = arm(p, i);
        let (v, m) = (p.v[i], p.rmass[i]);
        angmom[0] += m * (r[1] * v[2] - r[2] * v[1]);
        angmom[1] += m * (r[2] * v[0] - r[0] * v[2]);
        angmom[2] += m * (r[0] * v[1] - r[1] * v[0]);
        let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        for a in 0..3 {
            for b in 0..3 {
                let diagonal = if a == b { r2 } else { 0.0 };
                inertia[a][b] += m * (diagonal - r[a] * r[b]);
            }
        }
    }
    let Some(inverse) = invert3(&inertia) else {
        return;
    };
    let w: [f64; 3] = [0, 1, 2].map(|a| (0..3).map(|b| inverse[a][b] * angmom[b]).sum());
    for &i in sel {
        let r = arm(p, i);
        p.v[i][0] -= w[1] * r[2] - w[2] * r[1];
        p.v[i][1] -= w[2] * r[0] - w[0] * r[2];
        p.v[i][2] -= w[0] * r[1] - w[1] * r[0];
    }
}

/// Inverse of a 3 x 3 matrix by its cofactors; None when it is singular to within
/// `1e-12` of the cube of its largest element.
pub fn invert3(a: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let minor =
        |r0: usize, c0: usize, r1: usize, c1: usize| a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0];
    let det =
        a[0][0] * minor(1, 1, 2, 2) - a[0][1] * minor(1, 0, 2, 2) + a[0][2] * minor(1, 0, 2, 1);
    let scale = a.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    // NaN entries give a NaN determinant: no inverse either
    if det.is_nan() || det.abs() <= 1e-12 * scale * scale * scale {
        return None;
    }
    Some([
        [
            minor(1, 1, 2, 2) / det,
            -minor(0, 1, 2, 2) / det,
            minor(0, 1, 1, 2) / det,
        ],
        [
            -minor(1, 0, 2, 2) / det,
            minor(0, 0, 2, 2) / det,
            -minor(0, 0, 1, 2) / det,
        ],
        [
            minor(1, 0, 2, 1) / det,
            -minor(0, 0, 2, 1) / det,
            minor(0, 0, 1, 1) / det,
        ],
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::NewParticle;

    /// Four particles of different masses at the corners of a tetrahedron, moving and
    /// turning as one body plus a little noise.
    fn cluster() -> Particles {
        let mut p = Particles::default();
        let xs = [
            [0.0, 0.0, 0.0],
            [0.1, 0.0, 0.0],
            [0.0, 0.2, 0.0],
            [0.0, 0.0, 0.3],
        ];
        let masses = [1.0, 2.0, 3.0, 4.0];
        let w = [0.5, -1.0, 2.0];
        for (k, (x, m)) in xs.iter().zip(masses).enumerate() {
            let rot = [
                w[1] * x[2] - w[2] * x[1],
                w[2] * x[0] - w[0] * x[2],
                w[0] * x[1] - w[1] * x[0],
            ];
            let v = [1.0 + rot[0], -2.0 + rot[1] + 0.01 * k as f64, 0.5 + rot[2]];
            let new = NewParticle {
                tag: k as i64 + 1,
                kind: 1,
                radius: 0.01,
                density: 1000.0,
                x: *x,
                v,
                omega: [0.0; 3],
            };
            p.push_local(new, 1);
            p.rmass[k] = m;
        }
        p
    }

    fn momentum(p: &Particles) -> [f64; 3] {
        let mut s = [0.0; 3];
        for i in 0..p.nlocal {
            for d in 0..3 {
                s[d] += p.rmass[i] * p.v[i][d];
            }
        }
        s
    }

    fn angular_momentum(p: &Particles) -> [f64; 3] {
        let m: f64 = p.rmass[..p.nlocal].iter().sum();
        let xcm: [f64; 3] =
            [0, 1, 2].map(|d| (0..p.nlocal).map(|i| p.rmass[i] * p.x[i][d]).sum::<f64>() / m);
        let mut l = [0.0; 3];
        for i in 0..p.nlocal {
            let r = [0, 1, 2].map(|d| p.x[i][d] - xcm[d]);
            let v = p.v[i];
            l[0] += p.rmass[i] * (r[1] * v[2] - r[2] * v[1]);
            l[1] += p.rmass[i] * (r[2] * v[0] - r[0] * v[2]);
            l[2] += p.rmass[i] * (r[0] * v[1] - r[1] * v[0]);
        }
        l
    }

    #[test]
    fn linear_zeroes_the_chosen_dimensions_only() {
        let mut p = cluster();
        let before = momentum(&p);
        let sel = members(&p, 1);
        zero_linear(&mut p, &sel, [true, false, true]);
        let after = momentum(&p);
        assert!(
            after[0].abs() < 1e-14 && after[2].abs() < 1e-14,
            "{after:?}"
        );
        assert_eq!(after[1], before[1]);
    }

    #[test]
    fn angular_removes_the_rotation_and_keeps_the_momentum() {
        let mut p = cluster();
        let before = momentum(&p);
        assert!(angular_momentum(&p).iter().any(|l| l.abs() > 0.1));
        let sel = members(&p, 1);
        zero_angular(&mut p, &sel, [0.0; 3]);
        let l = angular_momentum(&p);
        assert!(l.iter().all(|l| l.abs() < 1e-13), "{l:?}");
        let after = momentum(&p);
        for d in 0..3 {
            assert!((after[d] - before[d]).abs() < 1e-13, "{after:?} {before:?}");
        }
    }

    #[test]
    fn periodic_images_are_unwrapped() {
        // the same cluster with its last particle stored one box length down in z, with
        // image +1: the unwrapped positions, and so the result, are those of the cluster
        let mut a = cluster();
        let mut b = cluster();
        b.x[3][2] -= 1.0;
        b.image[3][2] = 1;
        let sel = members(&a, 1);
        zero_angular(&mut a, &sel, [0.0; 3]);
        zero_angular(&mut b, &sel, [0.0, 0.0, 1.0]);
        for i in 0..4 {
            for d in 0..3 {
                assert!((a.v[i][d] - b.v[i][d]).abs() < 1e-12, "{i} {d}");
            }
        }
    }

    #[test]
    fn one_particle_or_none_is_left_alone() {
        let mut p = cluster();
        let v = p.v.clone();
        zero_angular(&mut p, &[2], [0.0; 3]);
        zero_angular(&mut p, &[], [0.0; 3]);
        zero_linear(&mut p, &[], [true; 3]);
        assert_eq!(p.v, v);
    }

    #[test]
    fn invert3_inverts_and_refuses_singular_matrices() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let inv = invert3(&a).unwrap();
        for r in 0..3 {
            for c in 0..3 {
                let x: f64 = (0..3).map(|k| a[r][k] * inv[k][c]).sum();
                assert!((x - if r == c { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        assert!(invert3(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]]).is_none());
        assert!(invert3(&[[0.0; 3]; 3]).is_none());
    }
}

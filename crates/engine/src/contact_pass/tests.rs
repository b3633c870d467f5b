//! The batched kernel and the partitioned passes give the bits of the scalar
//! one-thread pass: forces, torques, every heat column and the contact
//! history, for random dense packings with sliding, frozen, non-conducting
//! and two-material pairs, over several passes (so the history grows and
//! contacts reach the Coulomb limit).

use super::{compute_with, ContactScratch};
use crate::output::Log;
use crate::Simulation;

/// A jittered lattice of overlapping spheres of two types with random
/// velocities and spins (deterministic), as a LAMMPS data file.
fn packing(n_side: usize, seed: u64) -> String {
    let mut lcg = crate::test_rng::Lcg::new(seed);
    let mut rnd = move || lcg.uniform();
    let spacing = 0.0095;
    let l = spacing * (n_side as f64 + 1.0);
    let mut atoms = String::new();
    let mut vels = String::new();
    let mut id = 0;
    for i in 0..n_side {
        for j in 0..n_side {
            for k in 0..n_side {
                id += 1;
                let ty = if rnd() < 0.3 { 2 } else { 1 };
                let d = if ty == 2 { 0.0096 } else { 0.0100 };
                let p = |c: usize, r: f64| spacing * (c as f64 + 1.0) + 0.0008 * (r - 0.5);
                let (x, y, z) = (p(i, rnd()), p(j, rnd()), p(k, rnd()));
                atoms += &format!("{id} {ty} {d} 2500 {x} {y} {z}\n");
                let mut v = || 2.0 * (rnd() - 0.5);
                vels += &format!(
                    "{id} {} {} {} {} {} {}\n",
                    v(),
                    v(),
                    v(),
                    300.0 * v(),
                    300.0 * v(),
                    300.0 * v()
                );
            }
        }
    }
    format!(
        "random packing\n\n{id} atoms\n2 atom types\n\n0 {l} xlo xhi\n0 {l} ylo yhi\n0 {l} zlo zhi\n\nAtoms\n\n{atoms}\nVelocities\n\n{vels}"
    )
}

/// Write [`packing`]`(n_side, seed)` into a fresh temporary folder named after `tag`:
/// the folder (for the caller to remove) and the data file.
pub(crate) fn packing_file(
    tag: &str,
    n_side: usize,
    seed: u64,
) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = std::env::temp_dir().join(format!("granroast-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let data = dir.join("data.pack");
    std::fs::write(&data, packing(n_side, seed)).unwrap();
    (dir, data)
}

/// Set up the packing with `model` and heat keywords `heat` on `threads` threads.
pub(crate) fn setup(data: &std::path::Path, model: &str, heat: &str, threads: usize) -> Simulation {
    let mut sim = Simulation::new(threads, Log::capture());
    // the tests look at what the threads did: not one thread because the machine is busy
    sim.thread_policy = crate::parallel::governor::ThreadPolicy::All;
    let script = format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n\
         communicate single vel yes\nunits si\nread_data {data}\n\
         neighbor 0.001 bin\nneigh_modify delay 0\n\
         fix m1 all property/global youngsModulus peratomtype 5e6 1e7\n\
         fix m2 all property/global poissonsRatio peratomtype 0.45 0.3\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 2 0.7 0.6 0.6 0.8\n\
         fix m4 all property/global coefficientFriction peratomtypepair 2 0.05 0.3 0.3 0.02\n\
         fix m5 all property/global youngsModulusOriginal peratomtype 5e7 1e8\n\
         fix m6 all property/global characteristicVelocity scalar 2.0\n\
         fix m7 all property/global coefficientRollingFriction peratomtypepair 2 0.1 0.1 0.1 0.1\n\
         pair_style gran {model}\npair_coeff * *\ntimestep 1e-5\n\
         fix ftco all property/global thermalConductivity peratomtype 10 2\n\
         fix ftca all property/global thermalCapacity peratomtype 1000 800\n\
         group one type 1\ngroup frozen id 5 17 40 41 42 99 100 101 300\n\
         fix ht one heat/gran/conduction initial_temperature 300 store_contact_data yes {heat}\n\
         fix fr frozen freeze\nrun 0\n\
         set type 2 property/atom Temp 400\n",
        data = data.display()
    );
    sim.run_script("in.pack", &script)
        .unwrap_or_else(|e| panic!("set-up failed: {e}"));
    sim
}

/// Everything the pass writes: forces, torques, history and the extra columns.
fn state(sim: &Simulation) -> Vec<u64> {
    let p = &sim.world.particles;
    let mut out: Vec<u64> = Vec::new();
    for v in p.f.iter().chain(p.torque.iter()) {
        out.extend(v.iter().map(|x| x.to_bits()));
    }
    out.extend(sim.world.neighbor.list.history.iter().map(|x| x.to_bits()));
    for c in &p.extra {
        out.extend(c.data.iter().map(|x| x.to_bits()));
    }
    out
}

/// Fail with `what` and the first differing value unless `got` and `want` hold the same bits.
fn assert_same_bits(got: &[u64], want: &[u64], what: std::fmt::Arguments<'_>) {
    let first = got.iter().zip(want).position(|(a, b)| a != b);
    assert!(
        got.len() == want.len() && first.is_none(),
        "{what}: first difference at value {first:?} (of {} and {})",
        got.len(),
        want.len()
    );
}

/// Run `passes` contact passes (forces cleared before each) and return the state after each.
fn passes(sim: &mut Simulation, batched: bool, passes: usize) -> Vec<Vec<u64>> {
    passes_with(sim, batched, passes, &mut ContactScratch::default())
}

/// [`passes`] with the given scratch (and so thread partition).
fn passes_with(
    sim: &mut Simulation,
    batched: bool,
    passes: usize,
    scratch: &mut ContactScratch,
) -> Vec<Vec<u64>> {
    (0..passes)
        .map(|k| {
            let w = &mut sim.world;
            w.particles.f.iter_mut().for_each(|f| *f = [0.0; 3]);
            w.particles.torque.iter_mut().for_each(|t| *t = [0.0; 3]);
            // the first pass as in set-up (no history update), then as in steps
            compute_with(w, scratch, k > 0, !batched, None);
            state(sim)
        })
        .collect()
}

#[test]
fn batched_and_threaded_passes_equal_the_scalar_pass_to_the_bit() {
    let (dir, data) = packing_file("pass", 26, 7);
    let models = [
        ("model hertz tangential history", ""),
        ("model hertz tangential history", "area_correction yes"),
        ("model hertz tangential history", "contact_area projection"),
        (
            "model hertz tangential history limitForce on",
            "contact_area constant 1e-6",
        ),
        ("model hertz tangential history tangential_damping off", ""),
        ("model hertz tangential no_history", ""),
        ("model hertz tangential off", ""),
        ("model hooke tangential history", ""),
        ("model hertz tangential history rolling_friction cdt", ""),
    ];
    for (model, heat) in models {
        let mut reference = setup(&data, model, heat, 1);
        let npairs = reference.world.neighbor.list.pairs.len();
        // enough pairs for the pass to use all four threads of the last case
        assert_eq!(super::pass_threads(npairs, 4), 4, "{npairs} pairs");
        let want = passes(&mut reference, false, 6);
        let touching = reference
            .world
            .particles
            .f
            .iter()
            .filter(|f| f[0] != 0.0)
            .count();
        assert!(
            touching > 1000,
            "{model}: {touching} particles with a force"
        );
        for (threads, batched) in [(1, true), (2, true), (3, true), (2, false), (4, true)] {
            let mut sim = setup(&data, model, heat, threads);
            let got = passes(&mut sim, batched, 6);
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                assert_same_bits(
                    g,
                    w,
                    format_args!("{model} {heat}: {threads} threads, batched {batched}, pass {k}"),
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn equal_spheres_take_the_same_size_path_and_give_the_scalar_bits() {
    let (dir, data) = packing_file("same-size", 26, 11);
    // every sphere the size and mass of type 1 (two materials still, and frozen ones)
    let equal = "set type 2 diameter 0.0100\nrun 0\n";
    for (model, heat) in [
        ("model hertz tangential history", ""),
        ("model hertz tangential history", "area_correction yes"),
        ("model hertz tangential no_history", ""),
    ] {
        let mut reference = setup(&data, model, heat, 1);
        reference.run_script("in.equal", equal).unwrap();
        let p = &reference.world.particles;
        assert!(
            super::SameSize::of(&p.radius, &p.rmass).is_some(),
            "the packing's spheres are not all equal"
        );
        let want = passes(&mut reference, false, 6);
        for threads in [1, 2, 3] {
            let mut sim = setup(&data, model, heat, threads);
            sim.run_script("in.equal", equal).unwrap();
            let got = passes(&mut sim, true, 6);
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                assert_same_bits(
                    g,
                    w,
                    format_args!("{model} {heat}: equal spheres, {threads} threads, pass {k}"),
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn uneven_thread_shares_give_the_same_bits() {
    // the balance moves the cuts between the threads' ranges: any cut gives the same bits
    let (dir, data) = packing_file("shares", 26, 11);
    let model = "model hertz tangential history";
    let mut reference = setup(&data, model, "", 1);
    let want = passes(&mut reference, true, 4);
    for shares in [vec![0.2, 0.8], vec![0.75, 0.25], vec![0.1, 0.1, 0.8]] {
        let mut sim = setup(&data, model, "", shares.len());
        let mut scratch = ContactScratch::default();
        scratch.partition.set_shares(&shares);
        let got = passes_with(&mut sim, true, 4, &mut scratch);
        assert!(got == want, "shares {shares:?} change the results");
        // the cuts go through the packing: pairs cross them, each evaluated by both threads
        assert!(
            scratch.partition.cross_pairs() > 100,
            "no pairs cross the cuts"
        );
        let b = &scratch.partition.bounds;
        let n = sim.world.particles.len() as f64;
        assert!(
            (b[1] as f64 / n - shares[0]).abs() < 0.05,
            "cuts {b:?} for shares {shares:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_thread_late_with_its_copies_gives_the_same_bits() {
    // each thread copies the history of the cross pairs it evaluates for their second
    // particles at the start of its task; a thread that is late with them keeps the
    // others from writing those pairs' history until it has (else it would copy values
    // of this pass): the same bits as one thread, whichever thread is late
    let (dir, data) = packing_file("late", 26, 13);
    let model = "model hertz tangential history";
    for batched in [true, false] {
        let mut reference = setup(&data, model, "", 1);
        let want = passes(&mut reference, batched, 4);
        for (threads, late) in [(2, 0), (2, 1), (3, 0), (3, 1), (3, 2)] {
            let mut sim = setup(&data, model, "", threads);
            let mut scratch = ContactScratch::default();
            scratch.partition.late = Some((late, std::time::Duration::from_millis(20)));
            let got = passes_with(&mut sim, batched, 4, &mut scratch);
            assert!(
                got == want,
                "{threads} threads, thread {late} late, batched {batched}: the results changed"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn batched_walls_equal_the_scalar_walls_to_the_bit() {
    use crate::fix::wall_gran::SCALAR_WALLS;
    let (dir, data) = packing_file("walls", 10, 5);
    // planes and a cylinder cutting into the packing, two wall materials, two with a
    // temperature, one without tangential history, one with a shearing surface
    let walls = "fix wz all wall/gran model hertz tangential history primitive type 1 \
                 zplane 0.006 temperature 400\n\
                 fix wx all wall/gran model hertz tangential history primitive type 2 \
                 xplane 0.006 shear y 0.3\n\
                 fix wc all wall/gran model hertz tangential history primitive type 1 \
                 zcylinder 0.047 0.052 0.052 temperature 350\n\
                 fix wy all wall/gran model hertz tangential no_history primitive type 2 \
                 yplane 0.006\n\
                 fix nve all nve/sphere\nrun 30\n";
    let run = |scalar: bool| {
        SCALAR_WALLS.with(|s| s.set(scalar));
        let mut sim = setup(&data, "model hertz tangential history", "", 1);
        sim.command(walls).unwrap_or_else(|e| panic!("{e}"));
        SCALAR_WALLS.with(|s| s.set(false));
        state(&sim)
    };
    let want = run(true);
    let got = run(false);
    assert_same_bits(
        &got,
        &want,
        format_args!("batched walls differ from the scalar walls"),
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Four walls cutting into a [`packing`] of side 26: two with a temperature (the heat
/// columns are shared by a call of several walls), a shearing one, one without history;
/// the zplane's near particles all lie in the first thread's range (z is the sort's
/// slowest axis).
pub(crate) const FOUR_WALLS: [&str; 4] = [
    "fix wz all wall/gran model hertz tangential history primitive type 1 \
     zplane 0.006 temperature 400",
    "fix wx all wall/gran model hertz tangential history primitive type 2 \
     xplane 0.006 shear y 0.3",
    "fix wy all wall/gran model hertz tangential no_history primitive type 2 yplane 0.006",
    "fix wc all wall/gran model hertz tangential history primitive type 1 \
     zcylinder 0.12 0.13 0.13 temperature 350",
];

#[test]
fn walls_in_one_call_equal_the_walls_one_by_one_on_any_thread_count() {
    use crate::fix::Fix;
    let (dir, data) = packing_file("wallgroup", 26, 9);
    let walls = FOUR_WALLS.join("\n") + "\nfix nve all nve/sphere\nrun 5\n";
    // the state after the run and one more post_force of the walls, together or one by one
    let run = |threads: usize, together: bool| {
        let mut sim = setup(&data, "model hertz tangential history", "", threads);
        sim.command(&walls).unwrap_or_else(|e| panic!("{e}"));
        let w = &mut sim.world;
        let mut fixes: Vec<_> = sim
            .fixes
            .iter_mut()
            .filter_map(|f| f.as_wall_gran())
            .collect();
        assert_eq!(fixes.len(), 4);
        let near: usize = fixes.iter().map(|f| f.near_count()).sum();
        assert!(near > 1000, "{near} near particles");
        if threads > 1 {
            assert!(!w.ranges.is_empty(), "the pass ran on one thread");
        }
        // a new build count: the walls remake their near lists and, the heat fix's
        // stability check being due again, sum the conductances too (that column compared)
        w.neighbor.builds += 1;
        assert!(w
            .conduction
            .as_ref()
            .unwrap()
            .stability
            .due(w.neighbor.builds));
        if together {
            crate::fix::wall_gran::apply_walls(&mut fixes, w, true);
        } else {
            for f in fixes.iter_mut() {
                f.post_force(w);
            }
        }
        let mut out = state(&sim);
        for f in &sim.fixes {
            out.extend(
                (1..=3)
                    .filter_map(|k| f.vector(&sim.world, k))
                    .map(f64::to_bits),
            );
        }
        out
    };
    let want = run(1, false);
    for (threads, together) in [(1, true), (2, false), (2, true), (3, true)] {
        let got = run(threads, together);
        assert_same_bits(
            &got,
            &want,
            format_args!("{threads} threads, walls together {together}"),
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_step_groups_only_walls_that_follow_each_other() {
    // a gravity fix between the walls and a freeze after them: the step's post_force must
    // add every fix's part in definition order, as calling each fix on its own does
    use crate::fix::Hooks;
    let (dir, data) = packing_file("wallorder", 26, 13);
    let [wz, wx, wy, wc] = FOUR_WALLS;
    let fixes = format!(
        "{wz}\nfix g all gravity 9.81 vector 0.3 0.2 -1.0\n{wx}\nfix nve all nve/sphere\n\
         {wy}\nfix fr2 frozen freeze\n{wc}\nrun 5\n"
    );
    let run = |threads: usize, step: bool| {
        let mut sim = setup(&data, "model hertz tangential history", "", threads);
        sim.command(&fixes).unwrap_or_else(|e| panic!("{e}"));
        if step {
            crate::run::post_force(&mut sim);
        } else {
            for f in sim.fixes.iter_mut() {
                if f.hooks().has(Hooks::POST_FORCE) {
                    f.post_force(&mut sim.world);
                }
            }
        }
        state(&sim)
    };
    let want = run(1, false);
    for (threads, step) in [(1, true), (2, true)] {
        let got = run(threads, step);
        assert_same_bits(&got, &want, format_args!("{threads} threads, step {step}"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sliding_contacts_are_exercised() {
    // the random packing must put some contacts at the Coulomb limit, or the
    // test above would not cover the sliding lanes
    let (dir, data) = packing_file("slide", 8, 3);
    let mut sim = setup(&data, "model hertz tangential history", "", 1);
    passes(&mut sim, true, 4);
    let w = &sim.world;
    let model = &w.pair.as_ref().unwrap().model;
    let mat = w.pair.as_ref().unwrap().material.as_ref().unwrap();
    // the scalar models' view of each pair (no particle counted as frozen)
    let ev = super::PairEval::new(&w.particles, model, mat, None, None, 0, w.dt, true);
    let mut sliding = 0;
    let mut sticking = 0;
    for (k, &pr) in w.neighbor.list.pairs.iter().enumerate() {
        let Some(c) = ev.contact(pr) else {
            continue;
        };
        let (d, rsq) = (c.delta, c.rsq);
        let mut h = w.neighbor.list.history[3 * k..3 * k + 3].to_vec();
        let f = model.pair(mat, &c, &mut h).force_i;
        // at the Coulomb limit |F_t| = mu |F_n|
        let r = rsq.sqrt();
        let en: Vec<f64> = d.iter().map(|x| x / r).collect();
        let fnorm = f[0] * en[0] + f[1] * en[1] + f[2] * en[2];
        let ft: Vec<f64> = (0..3).map(|a| f[a] - fnorm * en[a]).collect();
        let ftmag = (ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]).sqrt();
        let mu = mat.get(c.typei, c.typej).friction;
        if (ftmag - mu * fnorm.abs()).abs() <= 1e-9 * ftmag {
            sliding += 1;
        } else {
            sticking += 1;
        }
    }
    assert!(
        sliding > 20 && sticking > 20,
        "{sliding} sliding, {sticking} sticking"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn lane_buffers_start_on_their_own_cache_lines() {
    // two threads' buffers side by side must not share a line, and every lane array
    // starts on one (see batch::Inputs; the types' alignment is also asserted at compile
    // time next to them): the addresses the allocator hands out
    let on_line = |p: *const f64| (p as usize).is_multiple_of(128);
    for _ in 0..4 {
        let (a, b) = (
            super::batch::Inputs::boxed(),
            super::batch::Outputs::boxed(),
        );
        assert!(on_line(a.dx.as_ptr()) && on_line(a.radi.as_ptr()));
        assert!(on_line(b.fx.as_ptr()) && on_line(b.heat.as_ptr()));
    }
    let lanes: Vec<super::WallLanes> = (0..3).map(|_| super::WallLanes::default()).collect();
    for l in &lanes {
        assert!((l as *const super::WallLanes as usize).is_multiple_of(128));
    }
}

#[test]
fn small_lists_run_on_fewer_threads() {
    use super::pass_threads;
    // two workers: a thread from 512 pairs each
    assert_eq!(pass_threads(0, 2), 1);
    assert_eq!(pass_threads(1023, 2), 1);
    assert_eq!(pass_threads(1024, 2), 2);
    assert_eq!(pass_threads(1_000_000, 2), 2);
    assert_eq!(pass_threads(5000, 1), 1);
    // more workers (rayon scopes): 2 048 pairs each
    assert_eq!(pass_threads(4100, 16), 2);
    assert_eq!(pass_threads(4095, 4), 1);
    assert_eq!(pass_threads(20_000, 4), 4);
    assert_eq!(pass_threads(20_000, 16), 9);
}

//! Criterion benchmarks of the kernels of one granroast time step on the
//! settled 10648-sphere bed (see `granroast_bench::bed10k`):
//!
//! - `contact_pass/{1,2}thr`: one contact pass (forces, torques, heat) over the pair list
//! - `neighbor_build`: one rebuild of the pair list (bins, candidates, history carried by IDs)
//! - `nve_sphere`: both halves of the velocity-Verlet integration
//! - `run10/{1,2}thr`: `run 10 pre no post no` (set-up of the run plus ten full steps)
//!
//! Throughput is in particles (particle-steps for `run10`), so criterion
//! prints particle-steps per second, the figure `bench/run.py` compares with LIGGGHTS.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use granroast_bench::{bed10k, contact_pass, fix_index, nve_step, rebuild_neighbor_list};
use std::hint::black_box;

fn kernels(c: &mut Criterion) {
    let n = bed10k(1).world.particles.nlocal as u64;

    let mut g = c.benchmark_group("contact_pass");
    g.throughput(Throughput::Elements(n));
    for threads in [1, 2] {
        let mut sim = bed10k(threads);
        g.bench_function(BenchmarkId::from_parameter(format!("{threads}thr")), |b| {
            b.iter(|| contact_pass(black_box(&mut sim)))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("neighbor_build");
    g.throughput(Throughput::Elements(n));
    let mut sim = bed10k(1);
    g.bench_function("bins+list", |b| {
        b.iter(|| rebuild_neighbor_list(black_box(&mut sim)))
    });
    g.finish();

    let mut g = c.benchmark_group("nve_sphere");
    g.throughput(Throughput::Elements(n));
    let mut sim = bed10k(1);
    // no forces: the bed stays where it is however many iterations criterion takes
    for f in sim.world.particles.f.iter_mut() {
        *f = [0.0; 3];
    }
    for t in sim.world.particles.torque.iter_mut() {
        *t = [0.0; 3];
    }
    let k = fix_index(&sim, "nve/sphere").expect("the bench script defines fix nve/sphere");
    g.bench_function("initial+final", |b| {
        b.iter(|| nve_step(black_box(&mut sim), k))
    });
    g.finish();

    let mut g = c.benchmark_group("run10");
    g.throughput(Throughput::Elements(10 * n));
    g.sample_size(20);
    for threads in [1, 2] {
        let mut sim = bed10k(threads);
        g.bench_function(BenchmarkId::from_parameter(format!("{threads}thr")), |b| {
            b.iter(|| {
                sim.command("run 10 pre no post no").expect("run 10");
                if let Some(c) = sim.log.captured.as_mut() {
                    c.clear();
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, kernels);
criterion_main!(benches);

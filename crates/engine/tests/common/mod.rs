//! Shared helpers of the engine's integration tests.
#![allow(dead_code)]

use granroast_engine::output::Log;
use granroast_engine::Simulation;

/// A path of the repository (relative to its root).
pub fn data(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}

/// The benchmark bed (`bench/in.bench_bed` on data.bed10k): Hertz with tangential
/// history, gravity, five primitive walls (the floor hot), heat conduction, nve/sphere,
/// with the neighbor settings `neighbor` and then the output lines `output`.
pub fn bench_bed(neighbor: &str, output: &str) -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n\
         communicate single vel yes\nunits si\nread_data {}\n{neighbor}\n\
         fix m1 all property/global youngsModulus peratomtype 5e6\n\
         fix m2 all property/global poissonsRatio peratomtype 0.45\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\n\
         fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
         pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 5e-6\n\
         fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n\
         fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0 temperature 600\n\
         fix wx0 all wall/gran model hertz tangential history primitive type 1 xplane 0.0\n\
         fix wx1 all wall/gran model hertz tangential history primitive type 1 xplane 0.0924\n\
         fix wy0 all wall/gran model hertz tangential history primitive type 1 yplane 0.0\n\
         fix wy1 all wall/gran model hertz tangential history primitive type 1 yplane 0.0924\n\
         fix ftco all property/global thermalConductivity peratomtype 20\n\
         fix ftca all property/global thermalCapacity peratomtype 900\n\
         fix ht all heat/gran/conduction initial_temperature 290\n\
         fix integr all nve/sphere\n{output}\n",
        data("tests/data/bench/data.bed10k")
    )
}

/// Everything that moves, as bits: positions, velocities, angular velocities, forces,
/// torques and temperatures, in particle order, then the heat flows and roast degrees
/// where the columns exist.
pub fn state(sim: &Simulation) -> Vec<u64> {
    let p = &sim.world.particles;
    let n = p.nlocal;
    let mut bits = Vec::new();
    for col in [&p.x, &p.v, &p.omega, &p.f, &p.torque] {
        bits.extend(col[..n].iter().flatten().map(|x| x.to_bits()));
    }
    let temp = p.find("Temp").expect("the temperature column");
    bits.extend(p.values(temp)[..n].iter().map(|x| x.to_bits()));
    for name in ["heatFlux", "roastDegree"] {
        if let Some(col) = p.find(name) {
            bits.extend(p.values(col)[..n].iter().map(|x| x.to_bits()));
        }
    }
    bits
}

/// The thermo rows, the state ([`state`]) and the lines `Neighbor list builds` and
/// `Dangerous builds` after `script` and two runs (40 and 23 steps) on `threads` threads,
/// the simulation set up by `configure` first.
pub fn run_twice(
    script: &str,
    threads: usize,
    configure: impl FnOnce(&mut Simulation),
) -> (Vec<String>, Vec<u64>, Vec<String>) {
    let mut sim = Simulation::new(threads, Log::capture());
    configure(&mut sim);
    sim.run_script("in.test", script).expect("the script runs");
    sim.run_script("in.test", "run 40\nrun 23\n")
        .expect("the runs");
    let text = sim.log.captured.clone().unwrap_or_default();
    // thermo rows: a step number and numbers only (not "8338 atoms added to group ...")
    let rows: Vec<String> = text
        .lines()
        .filter(|l| {
            let mut words = l.split_whitespace();
            words.next().is_some_and(|w| w.parse::<i64>().is_ok())
                && words.all(|w| w.parse::<f64>().is_ok())
        })
        .map(String::from)
        .collect();
    let builds: Vec<String> = text
        .lines()
        .filter(|l| l.starts_with("Neighbor list builds") || l.starts_with("Dangerous builds"))
        .map(String::from)
        .collect();
    (rows, state(&sim), builds)
}

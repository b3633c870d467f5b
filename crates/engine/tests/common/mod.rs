//! Shared helpers of the engine's integration tests.
#![allow(dead_code)]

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

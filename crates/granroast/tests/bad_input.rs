//! Every bad input stops with `ERROR: FILE:LINE:COL: message`, the line as
//! written and a caret under the word to blame, and exit status 1: never a
//! panic, never an argument silently ignored.
//!
//! Each case is a small script (and maybe a data or include file) in which
//! the word the error must point at is written between `⟦` and `⟧` (`⟦⟧` for
//! "just past the end of the line", where a missing argument would go). The
//! harness removes the marks, runs granroast in a temporary folder and checks
//! the file, line and column of the message, a substring of the message, the
//! echoed line and that the carets underline exactly the marked word.

mod common;
use common::{Mark, DATA_TWO};

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::Duration;

/// The usual start of a script: settings and two particles of two types
/// (lines 1 to 9).
const PRE: &str = concat!(
    common::settings!(),
    "read_data data.two
neighbor 0.002 bin
neigh_modify delay 0"
);

/// Materials, contact model, time step, integration (8 lines).
const MAT: &str = common::MATERIALS_TWO;

/// Heat materials (2 lines).
const HEAT: &str = "fix k all property/global thermalConductivity peratomtype 10 2
fix c all property/global thermalCapacity peratomtype 10 8";

/// A unit cube of 12 triangles (ASCII STL), for the mesh cases.
const BOX_STL: &str = include_str!("../../../tests/data/liggghts/mesh_surface/box.stl");

/// One error case: a name, the script (with `{P}`, `{M}`, `{H}` for
/// [`PRE`], [`MAT`], [`HEAT`]), extra files, and a substring of the message.
struct Case {
    name: &'static str,
    script: &'static str,
    files: &'static [(&'static str, &'static str)],
    msg: &'static str,
}

const fn case(name: &'static str, script: &'static str, msg: &'static str) -> Case {
    Case {
        name,
        script,
        files: &[],
        msg,
    }
}

const fn case_with(
    name: &'static str,
    script: &'static str,
    files: &'static [(&'static str, &'static str)],
    msg: &'static str,
) -> Case {
    Case {
        name,
        script,
        files,
        msg,
    }
}

const CASES: &[Case] = &[
    // ---- set-up commands
    case("units lj", "units ⟦lj⟧", "units lj is not supported by granroast"),
    case("units unknown", "units ⟦metric⟧", "unknown unit style 'metric': expected si or cgs"),
    case("units after the box", "{P}\n⟦units⟧ cgs", "units must come before the simulation box"),
    case("units missing", "units ⟦⟧", "missing argument: expected unit style"),
    case("atom_style extra", "atom_style granular ⟦foo⟧", "unexpected extra argument 'foo'"),
    case("atom_style not yet", "atom_style ⟦bond⟧", "atom_style bond is not supported yet by granroast"),
    case("atom_modify keyword", "atom_modify ⟦mapp⟧ array", "unknown atom_modify keyword 'mapp'"),
    case("atom_modify sort missing", "atom_modify sort 10 ⟦⟧", "missing argument: expected sort bin size"),
    case("boundary letter", "boundary p f ⟦x⟧", "bad boundary 'x' for z"),
    case("boundary periodic pair", "boundary ⟦pf⟧ p p", "periodic on both sides"),
    case("boundary missing", "boundary f f ⟦⟧", "missing argument: expected boundary style for z"),
    case("processors", "processors ⟦0⟧ 1 1", "processors takes * or a positive integer per dimension, found '0'"),
    case("processors not a count", "processors * ⟦two⟧ 1", "processors takes * or a positive integer per dimension, found 'two'"),
    case("dimension 2", "dimension ⟦2⟧", "dimension 2 is not supported yet"),
    case("communicate multi", "communicate ⟦multi⟧", "communicate multi is not supported yet"),
    case("communicate vel no", "communicate single vel ⟦no⟧", "vel no: granular contacts need the velocities of ghost particles"),
    case("comm_modify vel no", "comm_modify vel ⟦no⟧", "use vel yes"),
    case("comm_modify negative cutoff", "comm_modify cutoff ⟦-1⟧", "cutoff must be >= 0, found -1"),
    case("newton", "newton ⟦of⟧", "unknown newton setting 'of': expected one of on, off"),
    // ---- commands, keywords
    case("unknown command, did you mean", "⟦atom_styel⟧ granular", "unknown command 'atom_styel': did you mean 'atom_style'?"),
    case("unknown command", "⟦frobnicate⟧ 1 2", "unknown command 'frobnicate'"),
    case("minimize not yet", "{P}\n⟦minimize⟧ 1e-4 1e-6 100 1000", "the LIGGGHTS command 'minimize' is not supported yet by granroast"),
    case("mass not yet", "{P}\n⟦mass⟧ 1 1.0", "the LIGGGHTS command 'mass' is not supported yet by granroast"),
    case_with("wall/gran mesh unknown mesh", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes ⟦cap⟧", &[("box.stl", BOX_STL)], "cap is not the ID of a fix mesh/surface defined before (n_meshes 1 expects 1 mesh ID(s); defined: cad)"),
    case_with("wall/gran mesh too few meshes", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix w all wall/gran model hertz tangential history mesh n_meshes 2 meshes cad ⟦⟧", &[("box.stl", BOX_STL)], "n_meshes 2 but only 1 mesh ID(s) given"),
    case_with("wall/gran mesh without n_meshes", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix w all wall/gran model hertz tangential history mesh ⟦meshes⟧ cad", &[("box.stl", BOX_STL)], "expected 'n_meshes N' (how many meshes) after mesh"),
    case_with("wall/gran mesh listed twice", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix w all wall/gran model hertz tangential history mesh n_meshes 2 meshes cad ⟦cad⟧", &[("box.stl", BOX_STL)], "mesh cad is listed twice"),
    case_with("wall/gran mesh shear", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes cad ⟦shear⟧ x 1", &[("box.stl", BOX_STL)], "fix wall/gran keyword 'shear' is for primitive walls only: move a mesh with fix move/mesh"),
    case_with("wall/gran mesh primitive keyword", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes cad ⟦zplane⟧ 0", &[("box.stl", BOX_STL)], "unknown fix wall/gran keyword 'zplane' for a mesh wall"),
    case("wall/gran neither primitive nor mesh", "{P}\n{M}\nfix w all wall/gran model hertz tangential history ⟦plane⟧ 0", "expected 'primitive' or 'mesh' after the contact model, found 'plane'"),
    case("fix move/mesh unknown mesh", "{P}\nfix mv all move/mesh mesh ⟦cad⟧ rotate origin 0 0 0", "cad is not the ID of a fix mesh/surface defined before (no mesh is defined)"),
    case_with("fix move/mesh unknown style", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix mv all move/mesh mesh cad ⟦spin⟧ 1", &[("box.stl", BOX_STL)], "unknown fix move/mesh style 'spin': expected linear, linear/variable, wiggle, rotate, rotate/variable, riggle, viblin or vibrot"),
    case_with("fix move/mesh zero period", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix mv all move/mesh mesh cad rotate origin 0 0 0 axis 0 0 1 period ⟦0⟧", &[("box.stl", BOX_STL)], "period must be positive, found 0"),
    case_with("fix move/mesh zero axis", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix mv all move/mesh mesh cad rotate origin 0 0 0 axis ⟦0⟧ 0 0 period 1", &[("box.stl", BOX_STL)], "the axis must not be the zero vector"),
    case_with("fix move/mesh variable not a variable", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix mv all move/mesh mesh cad rotate/variable origin 0 0 0 axis 0 0 1 omega ⟦3⟧", &[("box.stl", BOX_STL)], "expected the angular velocity as v_name (an equal-style variable), found '3'"),
    case_with("fix move/mesh missing keyword", "{P}\n{M}\nfix cad all mesh/surface file box.stl type 1 scale 0.05 move -0.025 -0.025 -0.025\nfix mv all move/mesh mesh cad wiggle ⟦period⟧ 1", &[("box.stl", BOX_STL)], "expected 'amplitude' (amplitude), found 'period'"),
    case("compute not yet", "{P}\ncompute p all ⟦rdf⟧ 50", "compute style 'rdf' (LIGGGHTS) is not supported yet"),
    case("unknown fix style", "{P}\nfix i all ⟦nve/spheer⟧", "unknown fix style 'nve/spheer'"),
    case("unknown compute style", "{P}\ncompute c all ⟦kinetic⟧", "unknown compute style 'kinetic'"),
    case("fix extra argument", "{P}\nfix i all nve/sphere ⟦extra⟧", "unexpected extra argument 'extra'"),
    case("fix missing style", "{P}\nfix i all ⟦⟧", "missing argument: expected fix style"),
    case("bad fix ID", "{P}\nfix ⟦a-b⟧ all nve/sphere", "bad fix ID 'a-b'"),
    case("fix ID reused with another style", "{P}\nfix g all nve/sphere\nfix g all ⟦freeze⟧", "fix g already exists with style nve/sphere"),
    case("compute ID reused", "{P}\ncompute k all ke\ncompute ⟦k⟧ all ke", "compute k already exists"),
    case("misspelt neighbor style", "{P}\nneighbor 0.002 ⟦bim⟧", "unknown neighbor style 'bim': expected bin"),
    case("misspelt neigh_modify keyword", "{P}\nneigh_modify ⟦dealy⟧ 0", "unknown neigh_modify keyword 'dealy'"),
    case("neigh_modify every 0", "{P}\nneigh_modify every ⟦0⟧", "every must be positive, found 0"),
    case("negative skin", "{P}\nneighbor ⟦-1⟧ bin", "neighbor skin must be >= 0, found -1"),
    case("misspelt thermo_modify keyword", "{P}\nthermo_modify ⟦nrom⟧ yes", "unknown thermo_modify keyword 'nrom'"),
    case("thermo keyword unknown", "{P}\nthermo_style custom step ⟦kee⟧", "unknown thermo keyword 'kee'"),
    case("thermo negative", "thermo ⟦-1⟧", "thermo output interval must not be negative"),
    case("thermo_style missing", "{P}\nthermo_style custom ⟦⟧", "missing argument: expected thermo keywords"),
    case("echo setting", "echo ⟦loud⟧", "unknown echo setting 'loud'"),
    // ---- numbers
    case("number 1.2.3", "{P}\ntimestep ⟦1.2.3⟧", "expected a number for timestep, found '1.2.3'"),
    case("number abc", "{P}\ntimestep ⟦abc⟧", "expected a number for timestep, found 'abc'"),
    case("timestep 0", "{P}\ntimestep ⟦0⟧", "timestep must be positive, found 0"),
    case("timestep negative", "{P}\ntimestep ⟦-1e-5⟧", "timestep must be positive"),
    case("timestep missing", "{P}\ntimestep ⟦⟧", "missing argument: expected timestep (a number)"),
    case("timestep extra", "{P}\ntimestep 1e-5 ⟦2e-5⟧", "unexpected extra argument '2e-5'"),
    case("run not an integer", "{P}\n{M}\nrun ⟦1.5⟧", "expected an integer for number of steps, found '1.5'"),
    case("run negative", "{P}\n{M}\nrun ⟦-1⟧", "the number of steps must not be negative"),
    case("run every zero", "{P}\n{M}\nrun 10 every ⟦0⟧ NULL", "every needs a positive number of steps, found 0"),
    case("run pre maybe", "{P}\n{M}\nrun 10 pre ⟦maybe⟧", "expected yes or no for pre, found 'maybe'"),
    case("reset_timestep negative", "{P}\nreset_timestep ⟦-5⟧", "the step must not be negative"),
    // ---- order of commands
    case("run before the box", "⟦run⟧ 10", "run before the simulation box exists"),
    case("run after clear", "{P}\n{M}\nrun 0\nclear\n⟦run⟧ 1", "run before the simulation box exists"),
    case("pair_coeff before pair_style", "{P}\n⟦pair_coeff⟧ * *", "pair_coeff before pair_style"),
    case("pair_coeff before the box", "⟦pair_coeff⟧ * *", "pair_coeff before the simulation box exists"),
    case("pair_coeff type out of range", "{P}\n{M}\npair_coeff 1 ⟦3⟧", "atom type 3 is out of range: the box has 2 atom type(s)"),
    case("pair_coeff extra", "{P}\npair_style gran model hertz tangential history\npair_coeff * * ⟦0.5⟧", "pair_coeff is just * *"),
    case("pair_coeff missing", "{P}\n{M}\npair_style gran model hertz tangential history\n⟦run⟧ 1", "pair_coeff * * is missing"),
    case("pair_style old syntax", "{P}\npair_style ⟦gran/hertz/history⟧", "the old LAMMPS syntax"),
    case("pair_style unknown", "{P}\npair_style ⟦lj/cut⟧ 2.5", "unknown pair style 'lj/cut': expected gran"),
    case("pair_style unknown model", "{P}\npair_style gran model ⟦hertzz⟧", "'hertzz': expected one of hertz, hooke"),
    case("pair_style option value", "{P}\npair_style gran model hertz tangential history limitForce ⟦maybe⟧", "expected 'on' or 'off' after 'limitForce'"),
    case("fix before the box", "⟦fix⟧ m1 all property/global youngsModulus peratomtype 5e6", "fix before the simulation box exists"),
    case("compute before the box", "⟦compute⟧ k all ke", "compute before the simulation box exists"),
    case("group before the box", "⟦group⟧ g type 1", "group before the simulation box exists"),
    case("set before the box", "⟦set⟧ atom 1 vx 1", "set before the simulation box exists"),
    case("velocity before the box", "⟦velocity⟧ all set 1 0 0", "velocity before the simulation box exists"),
    case("read_data twice", "{P}\n⟦read_data⟧ data.two", "the simulation box already exists"),
    // ---- IDs
    case("unknown group", "{P}\nfix i ⟦nogroup⟧ nve/sphere", "unknown group 'nogroup'"),
    case("unknown region", "{P}\ngroup g region ⟦nowhere⟧", "unknown region 'nowhere'"),
    case("unknown fix ID", "{P}\nunfix ⟦nofix⟧", "unknown fix ID 'nofix'"),
    case("unknown compute ID", "{P}\nuncompute ⟦noc⟧", "unknown compute ID 'noc'"),
    case("unknown dump ID", "{P}\ndump_modify ⟦nod⟧ sort id", "unknown dump ID 'nod'"),
    case("thermo unknown variable", "{P}\nthermo_style custom step ⟦v_nope⟧", "unknown variable 'nope'"),
    case("thermo unknown compute", "{P}\nthermo_style custom step ⟦c_nope⟧", "unknown compute ID 'nope'"),
    case("thermo unknown fix", "{P}\nthermo_style custom step ⟦f_nope⟧", "unknown fix ID 'nope'"),
    case("reduce unknown compute", "{P}\ncompute r all reduce sum ⟦c_nope⟧", "unknown compute ID 'nope'"),
    case("group used by a fix", "{P}\ngroup g type 1\nfix f g nve/sphere\ngroup ⟦g⟧ delete", "group g is used by fix f"),
    case("group all", "{P}\ngroup ⟦all⟧ type 1", "group all always holds every particle"),
    case("group type out of range", "{P}\ngroup g type ⟦5⟧", "atom type 5 is out of range"),
    case("group range", "{P}\ngroup g id ⟦3:1⟧", "empty range '3:1'"),
    case("group type range out of range", "{P}\ngroup g type ⟦1*3⟧", "atom types '1*3' are out of range: the box has 2 atom type(s)"),
    case("set type selection out of range", "{P}\nset type ⟦0⟧ vx 1", "atom type 0 is out of range"),
    // ---- regions, box, particles
    case("region style", "region r ⟦blob⟧ 0 1", "unknown region style 'blob'"),
    case("region hi below lo", "region r block 0 1 0 1 5 ⟦2⟧", "zhi (2) is below zlo (5)"),
    case("region twice", "region r block 0 1 0 1 0 1\nregion ⟦r⟧ block 0 2 0 2 0 2", "region r is already defined"),
    case("region bad ID", "region ⟦r.1⟧ block 0 1 0 1 0 1", "bad region ID 'r.1'"),
    case("create_box unknown region", "create_box 2 ⟦nob⟧", "unknown region 'nob'"),
    case("create_box 0 types", "region b block 0 1 0 1 0 1\ncreate_box ⟦0⟧ b", "number of atom types must be positive"),
    case("create_box too many types", "region b block 0 1 0 1 0 1\ncreate_box ⟦1000000000⟧ b", "1000000000 atom types are too many"),
    case_with(
        "data file: too many types",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n⟦1000000000⟧ atom types\n")],
        "atom types are too many",
    ),
    case("create_box flat", "region b block 0 1 0 0 0 1\ncreate_box 1 ⟦b⟧", "the box must have yhi > ylo"),
    case("set type out of range", "{P}\nset atom 1 type ⟦3⟧", "atom type 3 is out of range"),
    case("set keyword", "{P}\nset group all ⟦colour⟧ 1", "unknown set keyword 'colour'"),
    case("set negative diameter", "{P}\nset atom 1 diameter ⟦-1⟧", "diameter must be positive, found -1"),
    case("set diameter, mass too large", "{P}\nset atom 1 diameter ⟦1e300⟧", "atom 1: diameter 1e+300 and density 2500 give a mass of inf"),
    case("set density, mass too small", "{P}\nset group all density ⟦1e-320⟧", "atom 1: diameter 0.01 and density 9.99989e-321 give a mass of 0"),
    case("velocity style", "{P}\nvelocity all ⟦spin⟧ 1", "unknown velocity style 'spin'"),
    case("velocity ramp not yet", "{P}\nvelocity all ⟦ramp⟧ vx 0 1 x 0 1", "velocity ramp is not supported yet"),
    case("velocity zero mode", "{P}\nvelocity all zero ⟦spin⟧", "unknown velocity zero mode 'spin'"),
    case("displace_atoms not yet", "{P}\ndisplace_atoms all ⟦rotate⟧ 0 0 0 1 0 0 90", "displace_atoms style 'rotate' is not supported yet"),
    case("delete_atoms not yet", "{P}\ndelete_atoms ⟦overlap⟧ 0.1 all all", "delete_atoms overlap is not supported yet"),
    case("gravity zero vector", "{P}\nfix g all gravity 9.81 vector 0 0 ⟦0⟧", "gravity direction must not be the zero vector"),
    case("momentum every zero", "{P}\nfix m all momentum ⟦0⟧ linear 1 1 1", "N (steps between adjustments) must be positive, found 0"),
    case("momentum without a keyword", "{P}\nfix m all momentum 10 ⟦⟧", "fix momentum needs 'linear xflag yflag zflag', 'angular' or both"),
    case("momentum flag not 0 or 1", "{P}\nfix m all momentum 10 linear 1 ⟦2⟧ 0", "linear yflag must be 0 (leave that dimension) or 1 (remove its momentum), found 2"),
    case("momentum flag missing", "{P}\nfix m all momentum 10 linear 1 1 ⟦⟧", "missing argument: expected linear zflag (0 or 1) (an integer)"),
    case("momentum flag not an integer", "{P}\nfix m all momentum 10 linear ⟦1.5⟧ 1 0", "linear xflag"),
    case("momentum unknown keyword", "{P}\nfix m all momentum 10 angular ⟦rescale⟧", "fix momentum keyword"),
    case("thermo keyword temp", "{P}\nthermo_style custom step ⟦temp⟧", "thermo keyword 'temp' does not exist (nor in LIGGGHTS 3.8.0): print the built-in temperature compute, c_thermo_temp"),
    case("thermo_log without a file", "{P}\nthermo_log ⟦⟧", "missing argument: expected thermo_log file name or none"),
    case("thermo_log two files", "{P}\nthermo_log a.txt ⟦b.txt⟧", "unexpected extra argument 'b.txt'"),
    case("thermo_log cannot open", "{P}\nthermo_log ⟦nodir/t.txt⟧", "cannot open thermo_log file nodir/t.txt"),
    case("thermo_log file of a dump", "{P}\ndump d all custom 1 t.txt id\nthermo_log ⟦t.txt⟧", "thermo_log would write t.txt, which dump d"),
    case("dump file of thermo_log", "{P}\nthermo_log t.txt\ndump d all custom 1 ⟦t.txt⟧ id", "dump d would write t.txt, which thermo_log"),
    case("setforce not a number", "{P}\nfix s all setforce 0 ⟦zero⟧ 0", "fix setforce: expected a number or NULL for fy, found 'zero'"),
    case("setforce missing component", "{P}\nfix s all setforce 0 0 ⟦⟧", "missing argument: expected fz (a number or NULL)"),
    case("setforce variable name", "{P}\nfix s all setforce 0 0 ⟦v_⟧", "fix setforce: expected a variable name after 'v_' for fz"),
    case("setforce unknown region", "{P}\nfix s all setforce 0 0 0 region ⟦top⟧", "unknown region ID 'top'"),
    case("setforce unknown keyword", "{P}\nfix s all setforce 0 0 0 ⟦every⟧ 10", "unknown fix setforce keyword 'every': expected region"),
    case("addforce NULL", "{P}\nfix a all addforce 0 ⟦NULL⟧ 0", "fix addforce: expected a number for fy, found 'NULL'"),
    case("addforce energy", "{P}\nfix a all addforce 0 0 1 ⟦energy⟧ v_e", "fix addforce keyword 'energy' is not supported yet by granroast"),
    case("viscous without gamma", "{P}\nfix v all viscous ⟦⟧", "missing argument: expected gamma"),
    case("viscous scale type", "{P}\nfix v all viscous 0.1 scale ⟦3⟧ 2", "scale atom type must be between 1 and 2 (the box's atom types), found 3"),
    case("viscous unknown keyword", "{P}\nfix v all viscous 0.1 ⟦ratio⟧ 2", "fix viscous keyword"),
    case("region units lattice with a lattice", "{P}\nlattice sc 0.01\nregion r block 0 2 0 2 0 2 units ⟦lattice⟧", "units lattice with a sc lattice defined is not supported yet by granroast"),
    case("velocity units lattice with a lattice", "{P}\nlattice fcc 0.02\nvelocity all set 1 0 0 units ⟦lattice⟧", "units lattice with a fcc lattice defined is not supported yet by granroast"),
    case("displace_atoms units lattice with a lattice", "{P}\nlattice sc 0.01\ndisplace_atoms all move 0 0 1 units ⟦lattice⟧", "units lattice with a sc lattice defined"),
    case("fix print every zero", "{P}\nfix p all print ⟦0⟧ \"a\"", "N (print every this many steps) must be positive, found 0"),
    case("fix print without text", "{P}\nfix p all print 10 ⟦⟧", "missing argument: expected text to print"),
    case("fix print unquoted words", "{P}\nfix p all print 10 hello ⟦world⟧", "unknown fix print keyword 'world': expected file, append, screen or title"),
    case("fix print screen maybe", "{P}\nfix p all print 10 \"a\" screen ⟦maybe⟧", "expected yes or no for screen, found 'maybe'"),
    case("fix print undefined when printed", "{P}\n{M}\nfix p all print 2 \"x ⟦${nov}⟧\"\nrun 3", "fix p (print) at step 2: substitution of undefined variable 'nov'"),
    case("fix print bad formula when printed", "{P}\n{M}\nfix p all print 1 \"x $(1+⟦c_none⟧)\"\nrun 3", "fix p (print) at step 1: unknown compute ID 'none' in c_none"),
    case("fix print file of a dump", "{P}\ndump d all custom 1 x.txt id\nfix p all print 1 \"a\" file ⟦x.txt⟧", "fix p would write x.txt, which dump d"),
    case("fix print file cannot open", "{P}\nfix p all print 1 \"a\" append ⟦nodir/x.txt⟧", "fix p (print): cannot open nodir/x.txt"),
    // ---- script language
    case("unterminated quote", "print ⟦\"⟧abc", "unterminated quote"),
    case("second quote unterminated", "print \"a\" ⟦\"⟧b", "unterminated quote"),
    case("undefined ${var}", "print ⟦${nov}⟧", "substitution of undefined variable 'nov'"),
    case("undefined $x", "print ⟦$x⟧", "substitution of undefined variable 'x'"),
    case("undefined in quotes", "print \"value: ⟦${nov}⟧\"", "undefined variable 'nov'"),
    case("${ unclosed", "print ⟦${⟧nov", "'${' without a closing '}'"),
    case("$( unclosed", "print ⟦$(⟧1+2", "'$(' without a matching ')'"),
    case("empty ${}", "print ⟦${}⟧", "empty variable name"),
    case("lone $", "print a ⟦$⟧ b", "'$' must be followed by a variable name"),
    case("substituted word is the culprit", "variable skin index x\n{P}\nneighbor ⟦${skin}⟧ bin", "expected a number for neighbor skin, found 'x'"),
    case("error on a continued line", "{P}\nfix i all &\n  ⟦nve/spheer⟧", "unknown fix style 'nve/spheer'"),
    case("divide by zero now", "print $(1⟦/⟧0)", "Divide by 0 in formula '1/0'"),
    case("divide by zero in quotes", "print \"x = $(2⟦/⟧(1-1))\"", "Divide by 0"),
    case("divide by zero in a thermo variable", "{P}\n{M}\nvariable r equal 1/0\nthermo_style custom step v_r\n⟦run⟧ 1", "in variable r = 1/0: Divide by 0"),
    case("sqrt of negative", "print $(⟦sqrt⟧(-1))", "Sqrt of negative value"),
    case("unknown function", "variable a equal foo(2)\nprint ⟦${a}⟧", "unknown function 'foo()'"),
    case("unknown group in count()", "{P}\nprint $(⟦count⟧(nogroup))", "unknown group 'nogroup' in count()"),
    case("formula missing operand", "variable a equal 2*⟦)⟧", "Missing operand in formula '2*)'"),
    case("formula bad number", "variable a equal ⟦1.2.3⟧+1", "Invalid number '1.2.3'"),
    case("formula over several words", "variable a equal 2 * ⟦=⟧ 3", "Invalid operator '='"),
    case("formula trailing text", "variable a equal count(all) ⟦count⟧(all)", "Unexpected 'count'"),
    case("formula missing", "variable a equal ⟦⟧", "missing argument: expected a formula"),
    case("variable style", "variable a ⟦equals⟧ 1", "unknown variable style 'equals'"),
    case("variable style not yet", "variable a ⟦format⟧ x", "variable style format is not supported yet"),
    case("variable name", "variable ⟦a%b⟧ equal 1", "bad variable name 'a%b'"),
    case("string variable extra", "variable s string a ⟦b⟧", "unexpected extra argument 'b'"),
    case("loop count 0", "variable i loop ⟦0⟧", "a loop variable needs a count of at least 1"),
    case("loop backwards", "variable i loop 5 ⟦2⟧", "the loop's last value 2 is below its first value 5"),
    case("loop extra", "variable i loop 3 ⟦padd⟧", "unexpected extra argument 'padd'"),
    case("index without values", "variable i index ⟦⟧", "an index variable needs at least one value"),
    case("next unknown variable", "next ⟦nov⟧", "unknown variable 'nov'"),
    case("next a string variable", "variable s string a\nnext ⟦s⟧", "variable s is string-style: next steps index, loop"),
    case("variable refers to itself", "variable a equal v_a+1\nprint ⟦$a⟧", "circular reference: variable a refers to itself"),
    case("variables refer to each other", "variable a equal v_b\nvariable b equal 2*v_a\nprint $(1+⟦v_a⟧)", "circular reference"),
    case_with(
        "file includes itself",
        "include inc.x",
        &[("inc.x", "include ⟦inc.x⟧\n")],
        "does inc.x include itself?",
    ),
    case("print several words", "print hello ⟦world⟧", "quote them"),
    case("print keyword value", "print \"x\" screen ⟦maybe⟧", "expected yes or no for screen"),
    case_with(
        "print file cannot be opened",
        "print \"x\" file ⟦afile/out.txt⟧",
        &[("afile", "")],
        "cannot open afile/out.txt",
    ),
    case("include missing file", "include ⟦nofile.in⟧", "cannot open nofile.in"),
    case("jump to a missing label", "jump SELF ⟦nolabel⟧", "label nolabel not found"),
    case("label missing name", "label ⟦⟧", "missing argument: expected label name"),
    case_with(
        "log file cannot be opened",
        "log ⟦afile/log⟧",
        &[("afile", "")],
        "cannot open log file afile/log",
    ),
    case("clear with argument", "clear ⟦all⟧", "unexpected extra argument 'all'"),
    case_with(
        "error in an included file",
        "print \"start\"\ninclude inc.x",
        &[("inc.x", "print \"included\"\n⟦foo⟧ bar\n")],
        "unknown command 'foo'",
    ),
    // ---- data files: errors point into the data file
    case("read_data missing file", "read_data ⟦nofile.data⟧", "cannot read data file nofile.data"),
    case("read_data keyword", "read_data data.two ⟦add⟧", "read_data keyword 'add' is not supported yet"),
    case_with(
        "data file: bad line",
        "read_data data.x",
        &[("data.x", "bad data\n\n2 atoms\n2 atom types\n\nAtoms\n\n⟦1⟧ 1 0.01 2500 0.0 0.0\n2 2 0.008 7800 0.0095 0.001 0.0005\n")],
        "Atoms line has 6 values",
    ),
    case_with(
        "data file: wrong count",
        "read_data data.x",
        &[("data.x", "bad data\n\n3 atoms\n2 atom types\n\n⟦Atoms⟧\n\n1 1 0.01 2500 0 0 0\n2 2 0.008 7800 0.0095 0.001 0.0005\n")],
        "the Atoms section has 2 lines but the header says 3 atoms",
    ),
    case_with(
        "data file: too many lines",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n2 atom types\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n⟦2⟧ 2 0.008 7800 0.0095 0.001 0.0005\n")],
        "already has the 1 lines the header's '1 atoms' asks for",
    ),
    case_with(
        "data file: type out of range",
        "read_data data.x",
        &[("data.x", "bad data\n\n2 atoms\n2 atom types\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n2 ⟦3⟧ 0.008 7800 0.0095 0.001 0.0005\n")],
        "atom type 3 is out of range: the file declares 2 atom type(s)",
    ),
    case_with(
        "data file: bad number",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 ⟦abc⟧ 2500 0 0 0\n")],
        "expected a number for diameter, found 'abc'",
    ),
    case_with(
        "data file: negative density",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 0.01 ⟦-2500⟧ 0 0 0\n")],
        "density must be positive",
    ),
    case_with(
        "data file: mass too large",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 ⟦1e300 2500⟧ 0 0 0\n")],
        "atom 1: diameter 1e+300 and density 2500 give a mass of inf",
    ),
    case_with(
        "data file: mass too small",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 ⟦1e-120 2500⟧ 0 0 0\n")],
        "give a mass of 0",
    ),
    case_with(
        "data file: header line",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n⟦-0.05 zlo zhi⟧\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n")],
        "unrecognised data file header line",
    ),
    case_with(
        "data file: flat box",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n0 ⟦0⟧ xlo xhi\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n")],
        "the box must have xhi > xlo",
    ),
    case_with(
        "data file: header count",
        "read_data data.x",
        &[("data.x", "bad data\n\n⟦two⟧ atoms\n1 atom types\n")],
        "expected an integer for number of atoms, found 'two'",
    ),
    case_with(
        "data file: missing header",
        "read_data ⟦data.x⟧",
        &[("data.x", "bad data\n\n1 atoms\n")],
        "missing the 'N atom types' header line",
    ),
    case_with(
        "data file: no Atoms section",
        "read_data ⟦data.x⟧",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n")],
        "there is no Atoms section",
    ),
    case_with(
        "data file: unknown section",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n\n⟦Ellipsoids⟧\n")],
        "unknown data file section 'Ellipsoids'",
    ),
    case_with(
        "data file: velocities of an unknown atom",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n\nVelocities\n\n⟦7⟧ 0 0 0 0 0 0\n")],
        "Velocities for unknown atom ID 7",
    ),
    case_with(
        "data file: duplicate atom ID",
        "read_data data.x",
        &[("data.x", "bad data\n\n2 atoms\n1 atom types\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n⟦1⟧ 1 0.01 2500 0.1 0 0\n")],
        "duplicate atom ID 1",
    ),
    case_with(
        "data file: short Velocities section",
        "read_data data.x",
        &[("data.x", "bad data\n\n2 atoms\n1 atom types\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n2 1 0.01 2500 0.1 0 0\n\n⟦Velocities⟧\n\n1 0 0 0 0 0 0\n")],
        "the Velocities section has 1 lines but the header says 2 atoms",
    ),
    case_with(
        "data file: two Atoms sections",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n\n⟦Atoms⟧\n\n2 1 0.01 2500 0 0 0\n")],
        "a second Atoms section",
    ),
    // ---- materials
    case("Poisson ratio 0.7", "{P}\n{M}\nfix m2 all property/global poissonsRatio peratomtype ⟦0.7⟧ 0.3\nrun 1", "poissonsRatio must be in (-1, 0.5]"),
    case("restitution 0", "{P}\n{M}\nfix m3 all property/global coefficientRestitution peratomtypepair 2 ⟦0⟧ 0.6 0.6 0.8\nrun 1", "coefficientRestitution must be in (0, 1]"),
    case("negative Young's modulus", "{P}\n{M}\nfix m1 all property/global youngsModulus peratomtype 5e6 ⟦-2e7⟧\nrun 1", "youngsModulus must be > 0"),
    case(
        "missing coefficientFriction",
        "{P}\n{M}\nunfix m4\n⟦run⟧ 1",
        "add the line 'fix m_coefficientFriction all property/global coefficientFriction peratomtypepair 2 V11 V12 V21 V22'",
    ),
    case("one value too many", "{P}\n{M}\nfix m2 all property/global poissonsRatio peratomtype 0.45 0.3 ⟦0.3⟧\nrun 1", "poissonsRatio has 3 value(s) but the simulation has 2 atom type(s)"),
    case("one value too few", "{P}\n{M}\nfix m2 all property/global poissonsRatio peratomtype ⟦0.45⟧\nrun 1", "poissonsRatio has 1 value(s)"),
    case("pair table size", "{P}\nfix m3 all property/global coefficientRestitution peratomtypepair ⟦2⟧ 0.7 0.6 0.6", "needs 4 values (2 x 2), found 3"),
    case("property/global style", "{P}\nfix m1 all property/global youngsModulus ⟦peratom⟧ 5e6 2e7", "unknown property/global style 'peratom'"),
    case("property/global value", "{P}\nfix m1 all property/global youngsModulus peratomtype 5e6 ⟦2e7x⟧", "expected a number for value of youngsModulus"),
    // ---- walls
    case("wall type out of range", "{P}\n{M}\nfix w all wall/gran model hertz tangential history primitive type ⟦3⟧ zplane 0.0", "wall type 3 is out of range"),
    case("wall style", "{P}\n{M}\nfix w all wall/gran model hertz tangential history primitive type 1 ⟦zplan⟧ 0.0", "unknown primitive wall 'zplan'"),
    case("wall primitive keyword", "{P}\n{M}\nfix w all wall/gran model hertz tangential history ⟦primitve⟧ type 1 zplane 0", "expected 'primitive' or 'mesh' after the contact model"),
    case("wall temperature below 0", "{P}\n{M}\nfix w all wall/gran model hertz tangential history primitive type 1 zplane 0.0 temperature ⟦-5⟧", "wall temperature must be >= 0 K"),
    case("wall keyword not yet", "{P}\n{M}\nfix w all wall/gran model hertz tangential history primitive type 1 zplane 0.0 ⟦store_force⟧ yes", "fix wall/gran keyword 'store_force' is not supported yet"),
    case("wall cylinder radius", "{P}\n{M}\nfix w all wall/gran model hertz tangential history primitive type 1 zcylinder ⟦-0.1⟧ 0 0", "cylinder radius must be positive"),
    // ---- heat
    case(
        "missing thermalConductivity",
        "{P}\n{M}\nfix c all property/global thermalCapacity peratomtype 10 8\nfix h all heat/gran initial_temperature 300\n⟦run⟧ 1",
        "add the line 'fix m_thermalConductivity all property/global thermalConductivity peratomtype VALUE_TYPE1 VALUE_TYPE2'",
    ),
    case("negative thermalCapacity", "{P}\n{M}\nfix k all property/global thermalConductivity peratomtype 10 2\nfix c all property/global thermalCapacity peratomtype 10 ⟦-8⟧\nfix h all heat/gran initial_temperature 300\nrun 1", "thermalCapacity of type 2 must be positive, found -8"),
    case("two heat fixes", "{P}\n{M}\n{H}\nfix h all heat/gran initial_temperature 300\n⟦fix⟧ h2 all heat/gran/conduction initial_temperature 300", "only one of heat/gran, heat/gran/conduction and heat/gran/roasting may be used"),
    case("unknown heat keyword", "{P}\n{M}\n{H}\nfix h all heat/gran initial_temperature 300 ⟦contact_aera⟧ overlap", "unknown keyword 'contact_aera' for fix heat/gran"),
    case("roasting keyword on heat/gran", "{P}\n{M}\n{H}\nfix h all heat/gran initial_temperature 300 ⟦time_scale⟧ 10", "belongs to fix heat/gran/roasting"),
    case("negative initial temperature", "{P}\n{M}\n{H}\nfix h all heat/gran initial_temperature ⟦-3⟧", "initial_temperature must be >= 0 K"),
    case("missing initial temperature", "{P}\n{M}\n{H}\nfix h all heat/gran ⟦⟧", "needs 'initial_temperature T0'"),
    case("contact_area mode", "{P}\n{M}\n{H}\nfix h all heat/gran initial_temperature 300 contact_area ⟦flat⟧", "unknown contact_area mode 'flat'"),
    case("Temp before a heat fix", "{P}\nset atom 1 property/atom ⟦Temp⟧ 300", "heat fixes define Temp"),
    case("negative Temp", "{P}\n{M}\n{H}\nfix h all heat/gran initial_temperature 300\nset atom 1 property/atom Temp ⟦-1⟧", "Temp must be >= 0 K"),
    case(
        "directionalHeatFlux[0]",
        "{P}\n{M}\n{H}\nfix h all heat/gran initial_temperature 300\ndump d all custom 1 dump.x id ⟦f_directionalHeatFlux[0]⟧",
        "use f_directionalHeatFlux[1] for the x component",
    ),
    case(
        "directionalHeatFlux without index",
        "{P}\n{M}\n{H}\nfix h all heat/gran initial_temperature 300\ndump d all custom 1 dump.x id ⟦f_directionalHeatFlux⟧",
        "f_directionalHeatFlux[1] .. f_directionalHeatFlux[3]",
    ),
    // ---- dumps
    case("dump_modify format count", "{P}\ndump d all custom 1 dump.x id x y z\ndump_modify d format ⟦\"%d %g\"⟧", "the format has 2 conversions but the dump has 4 columns"),
    case("dump field unknown", "{P}\ndump d all custom 1 dump.x id ⟦colour⟧", "unknown per-particle value 'colour'"),
    case("dump style not yet", "{P}\ndump d all ⟦image⟧ 1 a.jpg", "dump style image is not supported yet"),
    case("dump interval 0", "{P}\ndump d all custom ⟦0⟧ dump.x id", "dump interval N must be positive"),
    case("dump twice", "{P}\ndump d all custom 1 dump.x id\ndump ⟦d⟧ all custom 1 dump.y id", "dump d already exists"),
    case("dump fields missing", "{P}\ndump d all custom 1 dump.x ⟦⟧", "missing argument: expected dump fields"),
    // ---- found by mutating the reference scripts (2026-12-17)
    case_with(
        "data file: Atoms cut short by the next section",
        "read_data data.x",
        &[("data.x", "bad data\n\n2 atoms\n2 atom types\n\n⟦Atoms⟧\n\n1 1 0.01 2500 0 0 0\n\nVelocities\n\n1 0 0 0 0 0 0\n2 0 0 0 0 0 0\n")],
        "the Atoms section has 1 lines but the header says 2 atoms",
    ),
    case_with(
        "data file: an atom twice in Velocities",
        "read_data data.x",
        &[("data.x", "bad data\n\n2 atoms\n2 atom types\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n2 2 0.008 7800 0.0095 0.001 0.0005\n\nVelocities\n\n1 0 0 0 0 0 0\n⟦1⟧ 1 0 0 0 0 0\n")],
        "duplicate atom ID 1 in the Velocities section (its first line is line 13)",
    ),
    case_with(
        "data file: a header item twice",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n-1 1 xlo xhi\n⟦-2 2 xlo xhi⟧\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n")],
        "a second 'xlo xhi' header line: the first is line 5",
    ),
    case_with(
        "data file: tilt factors",
        "read_data data.x",
        &[("data.x", "bad data\n\n1 atoms\n1 atom types\n0.01 0 0 ⟦xy⟧ xz yz\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n")],
        "triclinic boxes are not supported yet",
    ),
    case_with(
        "data file: an atom outside a fixed boundary",
        "{P}",
        &[("data.two", "bad data\n\n2 atoms\n2 atom types\n-0.05 0.05 xlo xhi\n-0.05 0.05 ylo yhi\n-0.05 0.05 zlo zhi\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n2 2 0.008 7800 ⟦0.0095 0.001 0.5⟧\n")],
        "atom 2 lies outside the box: z = 0.5 is above zhi = 0.05 of a fixed boundary",
    ),
    case_with(
        "data file: more atoms than memory",
        "read_data data.x",
        &[("data.x", "bad data\n\n⟦99999999999999⟧ atoms\n1 atom types\n")],
        "99999999999999 particles are more than granroast can hold",
    ),
    case("property defined by two fixes", "{P}\nfix m1 all property/global youngsModulus peratomtype 5e6 2e7\nfix m1b all property/global ⟦youngsModulus⟧ peratomtype 5e9 2e10", "youngsModulus is already defined by fix m1: one fix per property"),
    case("dump pad too large", "{P}\ndump d all custom 10 d*.txt id\ndump_modify d pad ⟦65536⟧", "pad must be at most 20"),
    case("dump format width too large", "{P}\ndump d all custom 10 d.txt id x\ndump_modify d format ⟦\"%d %999999999g\"⟧", "width or precision above 1000"),
    case("dump float column as %d", "{P}\ndump d all custom 10 d.txt id x\ndump_modify d format ⟦\"%d %d\"⟧", "format '%d' is an integer conversion, but column x holds real values"),
    case("write_dump format count", "{P}\nwrite_dump all custom w.txt id x modify format ⟦%d⟧", "the format has 1 conversions but the dump has 2 columns"),
    case("variable of another style", "{P}\nvariable a equal 1\nvariable a ⟦string⟧ y", "variable a is already equal-style: it cannot be defined again as string-style"),
    case("atom_modify map after the box", "{P}\natom_modify ⟦map⟧ hash", "atom_modify map must come before the simulation box is created"),
    case("min of one argument", "{P}\nvariable a equal min(1)\nprint \"⟦${a}⟧\"", "min() of one argument (LAMMPS' min over a compute's or fix's vector) is not supported yet"),
    case("a vector compute used as a scalar", "{P}\ncompute s all reduce sum x y\nthermo_style custom step ⟦c_s⟧", "compute s has no global scalar: it gives a global vector (use c_s[1], c_s[2], ...)"),
    case("run past the largest step", "{P}\n{M}\nreset_timestep 9223372036854775000\nrun ⟦1000⟧", "1000 steps from step 9223372036854775000 would take the step counter past its largest value"),
    case("run count too large", "{P}\n{M}\nrun ⟦99999999999999999999⟧", "number of steps 99999999999999999999 is too large"),
    case("run count as a real", "{P}\n{M}\nrun ⟦1e6⟧", "(write it without a decimal point or exponent)"),
    case("thermo float format %d", "{P}\nthermo_modify format float ⟦%d⟧", "format '%d' is an integer conversion, but float columns hold real values"),
    case("thermo column format %d", "{P}\nthermo_style custom step ke\nthermo_modify format 2 ⟦%5d⟧", "column 2 (ke) holds real values"),
    case("peratomtypepair count overflows", "{P}\nfix p all property/global foo peratomtypepair ⟦4294967296⟧ 1", "needs 18446744073709551616 values"),
    case("write_dump into a missing folder", "{P}\nwrite_dump all custom ⟦/no/such/dir/w.x⟧ id", "cannot write /no/such/dir/w.x"),
    case("dump of a global compute", "{P}\ncompute k all ke\ndump d all custom 1 dump.x id ⟦c_k⟧", "compute k (ke) has no per-particle value c_k: it gives global values"),
    case_with(
        "two particles at the same position",
        "{P}\n{M}\n⟦run⟧ 10",
        &[("data.two", "bad data\n\n2 atoms\n2 atom types\n-0.05 0.05 xlo xhi\n-0.05 0.05 ylo yhi\n-0.05 0.05 zlo zhi\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n2 2 0.008 7800 0 0 0\n")],
        "step 0: particle 1 has a non-finite force (NaN, NaN, NaN): the simulation became unstable",
    ),
    case_with(
        "heat conduction far above its time step limit",
        "{P}\nfix m1 all property/global youngsModulus peratomtype 5e6 5e6\n\
         fix m2 all property/global poissonsRatio peratomtype 0.45 0.45\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5\n\
         fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5\n\
         pair_style gran model hertz tangential history\npair_coeff * *\n{H}\n\
         fix h all heat/gran initial_temperature 300\nset atom 1 property/atom Temp 400\n\
         timestep 10\nthermo 10\n⟦run⟧ 50",
        &[("data.two", "touching\n\n2 atoms\n2 atom types\n-0.05 0.05 xlo xhi\n-0.05 0.05 ylo yhi\n-0.05 0.05 zlo zhi\n\nAtoms\n\n1 1 0.01 2500 0 0 0\n2 2 0.01 2500 0.0099 0 0\n")],
        "step 10: particle 2 has a temperature of",
    ),
];

/// Replace the `{P}`, `{M}`, `{H}` placeholders.
fn expand(s: &str) -> String {
    s.replace("{P}", PRE)
        .replace("{M}", MAT)
        .replace("{H}", HEAT)
}

/// Logical lines as granroast reads a script: `&` at the end of a line joins
/// the next one with a blank. Returns (first physical line number, text).
fn logical_lines(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut pending: Option<(usize, String)> = None;
    for (i, phys) in text.lines().enumerate() {
        let trimmed = phys.trim_end();
        let (body, cont) = match trimmed.strip_suffix('&') {
            Some(b) => (b, true),
            None => (phys, false),
        };
        match pending.as_mut() {
            Some((_, acc)) => {
                acc.push(' ');
                acc.push_str(body);
            }
            None => pending = Some((i + 1, body.to_string())),
        }
        if !cont {
            out.extend(pending.take());
        }
    }
    out.extend(pending);
    out
}

/// Find `⟦word⟧` in the (logical) lines of `text`; returns the mark and the text without marks.
fn find_mark(file: &str, text: &str, logical: bool) -> (Option<Mark>, String) {
    let clean = text.replace(['⟦', '⟧'], "");
    let lines: Vec<(usize, String)> = if logical {
        logical_lines(text)
    } else {
        text.lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.to_string()))
            .collect()
    };
    for (line, l) in lines {
        if let Some(open) = l.find('⟦') {
            let col = l[..open].chars().count() + 1;
            let rest = &l[open + '⟦'.len_utf8()..];
            let close = rest.find('⟧').expect("closing mark");
            return (
                Some(Mark {
                    file: file.to_string(),
                    line,
                    col,
                    word: rest[..close].to_string(),
                    text: l.replace(['⟦', '⟧'], ""),
                }),
                clean,
            );
        }
    }
    (None, clean)
}

/// Run granroast with a time limit; panics (fails the test) if it hangs.
fn run_with_limit(dir: &Path, args: &[&str], limit: Duration) -> Output {
    let child = Command::new(env!("CARGO_BIN_EXE_granroast"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start granroast");
    common::wait_within(child, limit)
}

/// Check one case; returns a description of what is wrong, if anything.
fn check(c: &Case) -> Option<String> {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data");
    let script = expand(c.script);
    let (mut mark, clean) = find_mark("in.x", &script, true);
    std::fs::write(dir.path().join("in.x"), clean).expect("write script");
    for (name, text) in c.files {
        let (m, clean) = find_mark(name, text, name.starts_with("inc"));
        mark = mark.or(m);
        std::fs::write(dir.path().join(name), clean).expect("write file");
    }
    let mark = mark.unwrap_or_else(|| panic!("{}: no ⟦mark⟧ in the case", c.name));
    let out = run_with_limit(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
        Duration::from_secs(60),
    );
    common::error_problem(&out, &mark, c.msg).map(|what| format!("{}: {what}", c.name))
}

#[test]
fn every_bad_input_names_its_word() {
    assert!(CASES.len() >= 60, "{} cases", CASES.len());
    let mut names = std::collections::BTreeSet::new();
    for c in CASES {
        assert!(names.insert(c.name), "two cases named '{}'", c.name);
    }
    // several at a time: each case is a separate process
    common::check_all_at_once(CASES, check);
}

/// Command-line problems have no script location but the same form and status.
#[test]
fn command_line_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    // a plain file, so that afile/log cannot be created
    std::fs::write(dir.path().join("afile"), "").expect("write afile");
    let cases: &[(&[&str], &str)] = &[
        (&["-foo"], "unknown option '-foo'"),
        (&["in.x"], "unexpected argument 'in.x'"),
        (&["-in", "nofile.in"], "cannot open input script nofile.in"),
        (&["-var"], "a value is required for '--var"),
        (&["-var", "a%b", "1"], "-var a%b: bad variable name"),
        (&["-threads", "0"], "-threads must be between 1 and"),
        (&["-threads", "100000"], "-threads must be between 1 and"),
        (&["-threads", "x"], "invalid value 'x'"),
        (&["-simd", "avx"], "invalid value 'avx'"),
        (&["-echo", "loud"], "invalid value 'loud'"),
        (&["-screen", "screen.txt"], "-screen takes 'none'"),
        (
            &["-suffix", "omp"],
            "option -suffix is not supported by granroast",
        ),
        (&["-log", "afile/log"], "cannot open log file afile/log"),
    ];
    for (args, msg) in cases {
        let mut all = vec!["-log", "none"];
        if args.contains(&"-log") {
            all.clear();
        }
        all.extend_from_slice(args);
        let out = run_with_limit(dir.path(), &all, Duration::from_secs(30));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.starts_with("ERROR: "), "{args:?}: {err}");
        assert!(err.contains(msg), "{args:?}: expected '{msg}' in {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

/// A valid script using most commands; its mutations must never panic.
const VALID: &str = "variable skin index 0.002
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data data.two
region top block INF INF INF INF 0.0 INF units box
group upper region top
neighbor ${skin} bin
neigh_modify delay 0 every 1 check yes
fix m1 all property/global youngsModulus peratomtype 5e6 2e7
fix m2 all property/global poissonsRatio peratomtype 0.45 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.7 0.6 0.6 0.8
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 0.3 0.4
fix m5 all property/global characteristicVelocity scalar 1.5
fix m6 all property/global thermalConductivity peratomtype 10 2
fix m7 all property/global thermalCapacity peratomtype 10 8
pair_style gran model hertz tangential history rolling_friction cdt
fix m8 all property/global coefficientRollingFriction peratomtypepair 2 0.1 0.1 0.1 0.1
pair_coeff * *
timestep 1e-6
fix ht all heat/gran initial_temperature 300
fix grav all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history primitive type 2 zplane -0.04 temperature 400
fix side all wall/gran model hertz tangential history primitive type 1 zcylinder 0.05 0 0
fix integr all nve/sphere
set region top property/atom Temp 500
compute rke all erotate/sphere
compute vx all property/atom vx
compute mx all reduce max c_vx
variable n equal count(all)
variable m equal mass(upper)
variable e equal ke+c_rke*2
variable i loop 2
thermo_style custom step atoms ke c_rke c_mx f_ht v_n v_m v_e
thermo 5
thermo_modify format float %.6g norm no
dump d all custom 5 dump.out id type x y z vx f_Temp f_directionalHeatFlux[1]
dump_modify d format \"%d %d %g %g %g %g %g %g\" sort id
print \"n = $(count(all)) skin ${skin} i $i\"
velocity all set 0.1 NULL 0.0
displace_atoms all move 0 0 0.0001 units box
run 10
unfix grav
undump d
write_dump all custom dump.final id x y z
next i
reset_timestep 0
run 5 post no";

/// A tiny deterministic random generator (xorshift).
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % n as u64) as usize
    }
}

/// One mutation of `lines`: drop, duplicate or replace a word, truncate or drop a line.
fn mutate(lines: &[&str], rng: &mut Rng) -> (Vec<String>, String) {
    const ODD: &[&str] = &[
        "x", "-1", "0", "1e400", "-0", "1e-300", "3", "100", "*", "NULL", "INF", "\"\"", "2*",
        "*0", "0:0", "$", "${", "&", "\"", "'", "${n}", "$(1/0)", "#", "[", "v_", "c_[1]",
    ];
    let mut out: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    let k = rng.below(lines.len());
    let mut w: Vec<String> = lines[k].split_whitespace().map(String::from).collect();
    let what = match rng.below(7) {
        0 if w.len() > 1 => {
            w.remove(rng.below(w.len()));
            "drop a word"
        }
        1 if !w.is_empty() => {
            let i = rng.below(w.len());
            w.insert(i, w[i].clone());
            "duplicate a word"
        }
        2 => {
            let nums: Vec<usize> = (0..w.len())
                .filter(|&i| w[i].chars().any(|c| c.is_ascii_digit()))
                .collect();
            if nums.is_empty() {
                return (out, "unchanged".into());
            }
            w[nums[rng.below(nums.len())]] = "x".into();
            "replace a number with x"
        }
        3 if w.len() > 1 => {
            w.truncate(1 + rng.below(w.len() - 1));
            "truncate the line"
        }
        4 if !w.is_empty() => {
            let i = rng.below(w.len());
            w[i] = ODD[rng.below(ODD.len())].into();
            "replace a word"
        }
        5 => {
            out.remove(k);
            return (out, format!("drop line {}", k + 1));
        }
        _ => {
            let i = rng.below(w.len() + 1);
            w.insert(i, ODD[rng.below(ODD.len())].into());
            "insert a word"
        }
    };
    out[k] = w.join(" ");
    let desc = format!("{what}: line {}: {}", k + 1, out[k]);
    (out, desc)
}

#[test]
fn no_input_panics() {
    let lines: Vec<&str> = VALID.lines().collect();
    // the script itself runs
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data");
    std::fs::write(dir.path().join("in.x"), VALID).expect("write script");
    let out = run_with_limit(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
        Duration::from_secs(60),
    );
    assert!(
        out.status.success(),
        "the valid script fails: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut variants = Vec::new();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    while variants.len() < 400 {
        let (v, what) = mutate(&lines, &mut rng);
        if what != "unchanged" {
            variants.push((v.join("\n") + "\n", what));
        }
    }
    let failures: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = variants
            .chunks(variants.len().div_ceil(8))
            .map(|chunk| {
                s.spawn(move || {
                    let mut bad = Vec::new();
                    for (script, what) in chunk {
                        let dir = tempfile::tempdir().expect("temp dir");
                        std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("data");
                        std::fs::write(dir.path().join("in.x"), script).expect("script");
                        let out = run_with_limit(
                            dir.path(),
                            &["-in", "in.x", "-log", "none", "-screen", "none"],
                            Duration::from_secs(60),
                        );
                        let err = String::from_utf8_lossy(&out.stderr);
                        let text = format!("{}{err}", String::from_utf8_lossy(&out.stdout));
                        let code = out.status.code();
                        if code == Some(101) || text.contains("panicked") {
                            bad.push(format!("{what}: panicked ({code:?})\n{err}"));
                        } else if code != Some(0) && code != Some(1) {
                            bad.push(format!("{what}: exit status {code:?}\n{err}"));
                        } else if code == Some(1) && !err.starts_with("ERROR: ") {
                            bad.push(format!("{what}: no ERROR line\n{err}"));
                        }
                    }
                    bad
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("variant thread"))
            .collect()
    });
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// `-simd` with a set the CPU lacks is an error that names what it can run; a set it has
/// is taken and named in the log's first line.
#[test]
fn simd_sets_the_cpu_lacks_are_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("in.empty"), "\n").expect("write in.empty");
    #[allow(unused_mut)]
    let mut sets = vec![("sse2", true), ("avx2", false), ("avx512", false)];
    #[cfg(target_arch = "x86_64")]
    {
        sets[1].1 = std::arch::is_x86_feature_detected!("avx2");
        sets[2].1 = std::arch::is_x86_feature_detected!("avx512f");
    }
    for (set, has) in sets {
        let args = ["-log", "none", "-in", "in.empty", "-simd", set];
        let out = run_with_limit(dir.path(), &args, Duration::from_secs(30));
        let err = String::from_utf8_lossy(&out.stderr);
        let text = String::from_utf8_lossy(&out.stdout);
        if has {
            assert_eq!(out.status.code(), Some(0), "{set}: {err}");
            assert!(
                text.contains(&format!("thread(s), {set})")),
                "{set}: {text}"
            );
        } else {
            assert_eq!(out.status.code(), Some(1), "{set}: {text}");
            let msg = format!("ERROR: -simd {set}: this CPU cannot run {set} (it can run: ");
            assert!(err.starts_with(&msg), "{set}: {err}");
        }
    }
}

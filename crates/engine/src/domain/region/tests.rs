//! Unit tests of parsing, membership and extents of the basic region styles.
use super::*;
use crate::script::lexer::{logical_lines, parse_line, Substitution};

const BOX: BoxBounds = BoxBounds {
    lo: [-1.0, -2.0, -3.0],
    hi: [1.0, 2.0, 3.0],
};

fn parse(src: &str, b: Option<&BoxBounds>) -> Result<Region> {
    let raw = logical_lines("in.t", src);
    let mut s = |_r: Substitution<'_>| -> Result<String> { Ok(String::new()) };
    let line = parse_line(&raw[0], &mut s).unwrap();
    Region::parse(&mut Args::new(&line, 1), b, None, &[], &mut Seen::new())
}

fn ok(src: &str) -> Region {
    parse(src, Some(&BOX)).unwrap()
}

/// The `;`-separated fields of each line of a table.
fn rows(table: &str) -> impl Iterator<Item = Vec<&str>> {
    table
        .trim()
        .lines()
        .map(|l| l.split(';').map(str::trim).collect())
}

/// Numbers separated by blanks, in threes separated by commas.
fn points(s: &str) -> Vec<[f64; 3]> {
    let num = |t: &str| t.parse::<f64>().unwrap();
    let v: Vec<f64> = s
        .split([' ', ','])
        .filter(|t| !t.is_empty())
        .map(num)
        .collect();
    v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()
}

/// The numbers in a text, in order (`inf` included).
fn numbers(s: &str) -> Vec<f64> {
    s.split([' ', ',', '[', ']'])
        .filter_map(|t| t.parse().ok())
        .collect()
}

/// Region (the box exists) ; side ; the shape's fields in order.
const PARSES: &str = "
    region r1 block 0 1 2 3 4 5 ; in ; 0 2 4, 1 3 5
    region b block 0 1 0 1 0 1 units lattice ; in ; 0 0 0, 1 1 1
    region b block -3 5 INF 10 INF INF ; in ; -3 -inf -inf, 5 10 inf
    region b block -INF +INF 0 0 EDGE EDGE ; in ; -inf 0 -3, inf 0 3
    region c cylinder y 2 3 5 -5.0 EDGE units box ; in ; 1, 2 3, 5, -5 2
    region c cylinder x 0 1 2 EDGE INF side out ; out ; 0, 0 1, 2, -1 inf
    region c cylinder z 0 1 2 -INF +INF ; in ; 2, 0 1, 2, -inf inf
    region s sphere 0 0 1e-3 5 side out ; out ; 0 0 0.001, 5
    region s sphere 0 0 0 1 side out units lattice side in ; in ; 0 0 0, 1
    region p plane 0 0 1 0 0 -3 ; in ; 0 0 1, 0 0 -1
    region p plane 0 0 1 3e300 4e300 0 ; in ; 0 0 1, 0.6 0.8 0";

#[test]
fn parses_each_style() {
    for f in rows(PARSES) {
        let r = ok(f[0]);
        let got = (r.inside, numbers(&format!("{:?}", r.shape)));
        assert_eq!(got, (f[1] == "in", numbers(f[2])), "{f:?}");
        let w: Vec<&str> = f[0].split(' ').collect();
        assert_eq!((r.id.as_str(), r.shape.style()), (w[1], w[2]));
    }
    assert!(parse("region b block INF 1 1 1 0 1", None).is_ok());
}

/// Region ; points in it ; points not in it.
const MEMBERS: &str = "
    region b block 0 1 0 1 0 1 ; .5 .5 .5, 1 0 .5 ; 1.0001 .5 .5, .5 -.1 .5
    region b block 0 1 0 1 0 1 side out ; 2 .5 .5 ; .5 .5 .5, 1 0 .5
    region b block -3 5 INF 10 INF INF ; 0 -1e30 1e30 ; 0 10.1 0
    region c cylinder x 1 2 1 0 10 ; 5 1 3, 0 2 2 ; 5 2 3, -.1 1 2
    region c cylinder x 1 2 1 0 10 side out ; 5 2 3, -.1 1 2 ; 5 1 3, 0 2 2
    region c cylinder y 1 2 1 0 10 ; 1 5 3, 1 0 2 ; 2 5 3
    region c cylinder z 1 2 1 0 10 ; 1 2.5 5, 1 2 10 ; 2.5 2 5
    region s sphere 1 1 1 1 ; 2 1 1, 1 1 0 ; 2 2 1
    region s sphere 1 1 1 1 side out ; 2 2 1 ; 2 1 1, 1 1 1
    region p plane 0 0 1 0 0 2 ; 5 -5 1, 0 0 7 ; 0 0 .9
    region p plane 0 0 1 0 0 2 side out ; 0 0 .9 ; 5 -5 1, 0 0 7
    region p plane 0 0 0 1 1 0 ; 1 -1 5 ; 0 -.1 0";

#[test]
fn membership_surface_and_side() {
    for f in rows(MEMBERS) {
        let r = ok(f[0]);
        points(f[1])
            .iter()
            .for_each(|&p| assert!(r.contains(p), "{f:?}: {p:?}"));
        points(f[2])
            .iter()
            .for_each(|&p| assert!(!r.contains(p), "{f:?}: {p:?}"));
    }
}

/// Region ; sphere centre ; a radius that fits, one that does not.
const FITS: &str = "
    region b block 0 2 0 2 0 2 ; 1 1 1 ; 1 1.01
    region b block 0 2 0 2 0 2 ; 1 1 .5 ; .5 .6
    region b block 0 2 0 2 0 2 ; 2 1 1 ; 0 .01
    region b block 0 2 0 2 0 2 side out ; 3 3 1 ; 1.41 1.42
    region b block 0 2 0 2 0 2 side out ; 2.5 1 1 ; .5 .51
    region b block INF INF INF INF 0 INF ; 1e9 -1e9 1 ; 1 1.01
    region c cylinder z 0 0 2 0 10 ; 1 0 5 ; 1 1.01
    region c cylinder z 0 0 2 0 10 ; 0 0 .5 ; .5 .6
    region c cylinder z 0 0 2 0 10 side out ; 3 0 5 ; 1 1.01
    region c cylinder z 0 0 2 0 10 side out ; 0 0 11 ; 1 1.01
    region c cylinder z 0 0 2 0 10 side out ; 3 0 11 ; 1.41 1.42
    region c cylinder x 0 0 1 EDGE INF side out ; 9 3 4 ; 4 4.01
    region s sphere 0 0 0 2 ; 1 0 0 ; 1 1.01
    region s sphere 0 0 0 2 side out ; 3 0 0 ; 1 1.01
    region p plane 0 0 1 0 0 5 ; 9 9 2 ; 1 1.01
    region p plane 0 0 1 0 0 5 side out ; 9 9 -2 ; 3 3.01";

#[test]
fn spheres_inside_and_outside() {
    for f in rows(FITS) {
        let (r, p) = (ok(f[0]), points(f[1])[0]);
        let rad: Vec<f64> = f[2].split(' ').map(|t| t.parse().unwrap()).collect();
        assert!(r.contains_sphere(p, rad[0]), "{f:?}");
        assert!(!r.contains_sphere(p, rad[1]), "{f:?}");
    }
    // r = 0 on the surface: in a side in region, not in a side out one.
    let out = ok("region b block 0 2 0 2 0 2 side out");
    assert!(!out.contains_sphere([2.0, 1.0, 1.0], 0.0));
}

/// Region ; bounding box corners ; volume (`-`: none).
const EXTENTS: &str = "
    region b block 0 1 0 2 0 3 ; 0 0 0, 1 2 3 ; 6
    region b block EDGE EDGE EDGE 0 0 EDGE ; -1 -2 0, 1 0 3 ; 12
    region c cylinder y 2 3 1 0 4 ; 1 0 2, 3 4 4 ; 12.566370614359172
    region c cylinder z 2 3 1 0 4 ; 1 2 0, 3 4 4 ; 12.566370614359172
    region s sphere 1 2 3 2 ; -1 0 1, 3 4 5 ; 33.510321638291124
    region b block 0 1 0 2 0 3 side out ; - ; -
    region p plane 0 0 0 1 1 1 ; - ; -
    region c cylinder x 0 0 1 INF 2 ; - ; -
    region b block 0 0 0 1 INF 1 ; - ; -";

#[test]
fn bounding_box_and_volume() {
    for f in rows(EXTENTS) {
        let r = ok(f[0]);
        let b = (f[1] != "-")
            .then(|| points(f[1]))
            .map(|c| BoxBounds::new(c[0], c[1]));
        assert_eq!(r.bounding_box(), b, "{f:?}");
        let v = r.volume().map(|v| v.to_string());
        assert_eq!(v.as_deref().unwrap_or("-"), f[2], "{f:?}");
    }
    assert!(BOX.contains([1.0, -2.0, 0.0]) && !BOX.contains([1.1, 0.0, 0.0]));
    assert_eq!(
        (BOX.size(), BOX.volume(), BOX.is_finite()),
        ([2.0, 4.0, 6.0], 48.0, true)
    );
}

/// Column of the error ; what it says ; the line (`!` first: without a box).
const ERRORS: &str = "
    20 ; create_box or read_data must come first ; !region b block 0 1 EDGE 1 0 1
    29 ; EDGE for cylinder hi needs ; !region c cylinder z 0 0 1 0 EDGE
    29 ; cylinder hi cannot be -INF ; region c cylinder z 0 0 1 0 -INF
    16 ; xlo cannot be +INF ; region b block +INF 1 0 1 0 1
    17 ; expected a number for sphere center x, found 'INF' ; region s sphere INF 0 0 1
    21 ; found 'EDGE' ; region c cylinder z EDGE 0 1 0 1
    22 ; expected a number, INF or EDGE for yhi, found 'abc' ; region b block 0 1 0 abc 0 1
    26 ; zhi (2) is below zlo (5) ; region b block 0 1 0 1 5 2
    32 ; cylinder hi (-10) is below cylinder lo (-3) ; region c cylinder z 0 0 1 EDGE -10
    23 ; sphere radius must be positive, found 0 ; region s sphere 0 0 0 0
    25 ; cylinder radius must be positive ; region c cylinder z 0 0 -1 0 1
    19 ; unknown cylinder axis 'w': expected one of x, y, z ; region c cylinder w 0 0 1 0 1
    23 ; a variable sphere radius (v_r) is not supported yet ; region s sphere 0 0 0 v_r
    21 ; missing argument: expected sphere center z ; region s sphere 0 0
    22 ; missing argument: expected plane normal x ; region p plane 0 0 0
    26 ; missing argument: expected plane normal z ; region p plane 0 0 0 1 1
    22 ; plane normal must not be the zero vector ; region p plane 0 0 0 0 0.0 0
    10 ; 'blob': expected one of block, cylinder, sphere, plane, cone, prism, wedge, mesh/tet, union, intersect ; region r blob
    14 ; (is the region ID missing? 'block' was read as the ID) ; region block 0 1 0 1 0 1
    8 ; missing argument: expected region ID ; region
    34 ; region keyword 'move' is not supported yet ; region s sphere 0 0 0 1 side out move v_a
    25 ; region keyword 'rotate' is not supported yet ; region s sphere 0 0 0 1 rotate v_a 0 0 0
    25 ; region keyword 'open' is not supported yet ; region s sphere 0 0 0 1 open 1
    30 ; unknown region side 'up': expected one of in, out ; region s sphere 0 0 0 1 side up
    30 ; missing argument: expected region side ; region s sphere 0 0 0 1 side
    25 ; unknown region keyword 'extra': expected side or units ; region s sphere 0 0 0 1 extra
    31 ; expected one of box, lattice ; region s sphere 0 0 0 1 units metal";

#[test]
fn errors_point_at_the_word() {
    for f in rows(ERRORS) {
        let (src, with_box) = f[2].strip_prefix('!').map_or((f[2], true), |s| (s, false));
        let e = parse(src, Some(&BOX).filter(|_| with_box)).unwrap_err();
        assert_eq!(e.span.as_ref().unwrap().col.to_string(), f[0], "{e}");
        assert!(e.message.contains(f[1]), "{f:?}: {}", e.message);
    }
    let e = parse("region p plane 0 0 0 0 0.0 0", None).unwrap_err();
    assert_eq!(e.span.unwrap().len, 7);
}

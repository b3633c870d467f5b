use super::*;

fn fields(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

fn names(s: &str) -> Vec<String> {
    layout(&fields(s)).into_iter().map(|a| a.name).collect()
}

#[test]
fn tutorial_layout() {
    // heatTransfer_1's dump line, as LIGGGHTS 3.8.0 writes it
    let l = layout(&fields(
        "id type type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius f_Temp[0] f_heatFlux[0]",
    ));
    let got: Vec<(&str, usize, bool)> = l
        .iter()
        .map(|a| (a.name.as_str(), a.components.len(), a.int))
        .collect();
    assert_eq!(
        got,
        [
            ("id", 1, true),
            ("type", 1, true),
            ("i", 3, true),
            ("v", 3, false),
            ("f", 3, false),
            ("radius", 1, false),
            ("omega", 3, false),
            ("f_Temp[0]", 1, false),
            ("f_heatFlux[0]", 1, false),
        ]
    );
    assert_eq!(l[3].components, ["vx", "vy", "vz"]);
}

#[test]
fn layout_order_grouping_and_duplicates() {
    // attributes in LIGGGHTS's order whatever the order given
    assert_eq!(
        names("fz fy fx tqx tqy tqz c_k f_V[1] f_V[2] f_V[3] f_T xu yu zu mass density diameter radius vz vy vx z y x type id"),
        ["id", "type", "mass", "xu", "v", "f", "radius", "diameter", "tq", "density", "c_k", "f_V[1-3]", "f_T"]
    );
    // incomplete triples stay scalars; references keep their order
    assert_eq!(
        names("f_T c_k f_V[1] f_V[2] c_s[1] c_s[2] c_s[3] c_s[4] f_T[0] vx vy omegaz ix iz x"),
        [
            "ix", "iz", "vx", "vy", "omegaz", "f_T", "c_k", "f_V[1]", "f_V[2]", "c_s[1-3]",
            "c_s[4]", "f_T[0]"
        ]
    );
    // the triple is consecutive fields as given, named after first and last index
    assert_eq!(
        names("f_V[2] f_V[3] f_V[1] c_s[1] id c_s[2] c_s[3] z"),
        ["id", "f_V[2-1]", "c_s[1]", "c_s[2]", "c_s[3]"]
    );
    assert_eq!(
        names("f_V[1] f_V[2] f_V[3] f_V[1] f_V[2] f_V[3]"),
        ["f_V[1-3]"]
    );
    let l = layout(&fields("c_s[1] c_s[1] c_s[2] c_s[3] vx vy xu"));
    assert_eq!(
        l.iter().map(|a| a.name.as_str()).collect::<Vec<_>>(),
        ["xu", "vx", "vy", "c_s[1-2]", "c_s[3]"]
    );
    assert_eq!(l[3].components, ["c_s[1]", "c_s[1]", "c_s[2]"]);
    // different IDs or kinds do not group
    assert_eq!(
        names("c_a[1] c_b[2] c_a[3] f_a[1] c_a[2] c_a[3]"),
        ["c_a[1]", "c_b[2]", "c_a[3]", "f_a[1]", "c_a[2]"]
    );
    assert!(names("x y z").is_empty());
}

#[test]
fn kinds_and_box_names() {
    assert_eq!(Kind::from_file("post/a_*.vtk"), Ok(Kind::Legacy));
    assert_eq!(Kind::from_file("a.vtu"), Ok(Kind::Vtu));
    assert_eq!(Kind::from_file("a.vtp"), Ok(Kind::Vtp));
    assert_eq!(Kind::from_file("a*.pvtu"), Ok(Kind::Pvtu));
    assert_eq!(Kind::from_file("a*.pvtp"), Ok(Kind::Pvtp));
    let e = Kind::from_file("post/a_*.txt").unwrap_err();
    assert!(e.contains(".vtk .vtu .vtp .pvtu .pvtp"), "{e}");
    assert!(Kind::from_file("post/dump_*").is_err());
    assert!(Kind::from_file(".vtk").is_err());
    // as LIGGGHTS names them
    let b = |f: &str, s: &str| box_name(f, Kind::from_file(f).unwrap(), s);
    assert_eq!(
        b("post/heatGran_*.vtk", "800"),
        "post/heatGran_boundingBox_800.vtk"
    );
    assert_eq!(b("pb/nest/dump*.vtk", "0"), "pb/nest/dumpboundingBox_0.vtk");
    assert_eq!(b("pc/x*y.vtu", "100"), "pc/xboundingBox_100y.vtr");
    assert_eq!(b("pd/plain.vtp", "100"), "pd/plain_boundingBox.vtr");
    assert_eq!(b("pg/g_*.vtk", "000100"), "pg/g_boundingBox_000100.vtk");
    assert_eq!(b("pa/a_*.pvtu", "0"), "pa/a_boundingBox_0.pvtr");
    assert_eq!(piece_name("pa/a_0.pvtu", ".vtu"), "pa/a_0_0.vtu");
    assert_eq!(piece_name("b.pvtp", ".vtp"), "b_0.vtp");
}

#[test]
fn numbers_read_back_exactly() {
    let mut vals = vec![
        0.0,
        -0.0,
        1.0,
        -0.5,
        0.1,
        1e-5,
        9.99999e-6,
        1e16,
        123456789012345.6,
        f64::MIN_POSITIVE,
        f64::MAX,
        -f64::MAX,
        5e-324,
        std::f64::consts::PI,
    ];
    let mut x: u64 = 0x9e3779b97f4a7c15;
    for _ in 0..2000 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let v = f64::from_bits(x);
        if v.is_finite() {
            vals.push(v);
        }
    }
    for v in vals {
        let mut s = String::new();
        push_f64(&mut s, v);
        assert!(!s.contains(' ') && !s.is_empty());
        let back: f64 = s.parse().unwrap();
        assert_eq!(back.to_bits(), v.to_bits(), "{v:e} -> {s}");
    }
    let f = |v: f64| {
        let mut s = String::new();
        push_f64(&mut s, v);
        s
    };
    assert_eq!(f(0.0001), "0.0001");
    assert_eq!(f(2500.0), "2500");
    assert_eq!(f(1e-7), "1e-7");
    assert_eq!(f(-2.5e20), "-2.5e20");
    assert_eq!(f(f64::NAN), "nan");
}

fn sample(n: usize) -> Frame {
    Frame {
        points: (0..n)
            .map(|i| [i as f64 * 0.1, -(i as f64) / 3.0, 1e-9 * i as f64])
            .collect(),
        arrays: vec![
            FrameArray {
                name: "id".into(),
                ncomp: 1,
                int: true,
                values: (0..n).map(|i| (i + 1) as f64).collect(),
            },
            FrameArray {
                name: "v".into(),
                ncomp: 3,
                int: false,
                values: (0..3 * n).map(|k| (k as f64).sin()).collect(),
            },
            FrameArray {
                name: "f_dhf[1-3]".into(),
                ncomp: 3,
                int: false,
                values: (0..3 * n).map(|k| 1e30 / (k as f64 + 1.0)).collect(),
            },
            FrameArray {
                name: "odd <&\"'> %name".into(),
                ncomp: 1,
                int: false,
                values: (0..n).map(|k| -(k as f64)).collect(),
            },
        ],
    }
}

fn same(fr: &Frame, d: &read::VtkData) {
    assert_eq!(d.points, fr.points);
    assert_eq!(d.arrays.len(), fr.arrays.len());
    for (a, b) in fr.arrays.iter().zip(&d.arrays) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.ncomp, b.ncomp);
        assert_eq!(a.values, b.values, "{}", a.name);
    }
}

#[test]
fn legacy_round_trip() {
    let fr = sample(5);
    let text = legacy(&fr, "my label");
    assert!(text.starts_with(
        "# vtk DataFile Version 4.2\nmy label\nASCII\nDATASET POLYDATA\nPOINTS 5 double\n"
    ));
    assert!(text.contains("VERTICES 5 10\n1 0\n1 1\n"));
    assert!(text.contains("POINT_DATA 5\nFIELD FieldData 4\nid 1 5 int\n1\n2\n"));
    assert!(text.contains("\nodd%20<&\"'>%20%25name 1 5 double\n"));
    let d = read::legacy(&text).unwrap();
    assert_eq!(d.dataset, "POLYDATA");
    assert_eq!(d.title, "my label");
    same(&fr, &d);
    assert_eq!(d.array("id").unwrap().ty, "int");
    // an empty group: nothing after the points line
    let e = legacy(&sample(0), DEFAULT_LABEL);
    assert!(e.ends_with("POINTS 0 double\n"), "{e}");
    assert!(read::legacy(&e).unwrap().points.is_empty());
    // a label cannot break the header
    assert!(legacy(&fr, "two\nlines").contains("\ntwo lines\nASCII\n"));
}

#[test]
fn xml_round_trip() {
    for poly in [false, true] {
        for n in [0, 1, 7] {
            let fr = sample(n);
            let text = xml(&fr, poly);
            let d = read::xml(&text).unwrap();
            assert_eq!(
                d.dataset,
                if poly { "PolyData" } else { "UnstructuredGrid" }
            );
            same(&fr, &d);
            assert_eq!(d.array("id").unwrap().ty, "Int32");
            let p = read::xml(&parallel(&fr, poly, "a_0_0.vtu")).unwrap();
            assert_eq!(p.pieces, ["a_0_0.vtu"]);
            assert_eq!(p.names(), d.names());
            assert_eq!(p.array("v").unwrap().ncomp, 3);
        }
    }
}

#[test]
fn box_files() {
    let lo = [-0.05, -1e-3, 0.0];
    let hi = [0.05, 2.0, 0.15];
    let d = read::legacy(&box_legacy(lo, hi, DEFAULT_LABEL)).unwrap();
    assert_eq!(d.dataset, "RECTILINEAR_GRID");
    let want: Vec<Vec<f64>> = (0..3).map(|k| vec![lo[k], hi[k]]).collect();
    assert_eq!(d.coords, want);
    let d = read::xml(&box_vtr(lo, hi)).unwrap();
    assert_eq!(d.dataset, "RectilinearGrid");
    assert_eq!(d.coords, want);
    let d = read::xml(&box_pvtr("b_0_0.vtr")).unwrap();
    assert_eq!(d.dataset, "PRectilinearGrid");
    assert_eq!(d.pieces, ["b_0_0.vtr"]);
}

#[test]
fn reader_rejects_broken_files() {
    let fr = sample(3);
    let good = legacy(&fr, "x");
    assert!(read::legacy(&good.replace("VERTICES 3 6", "VERTICES 2 4")).is_err());
    assert!(read::legacy(&good.replace("id 1 3 int", "id 1 4 int")).is_err());
    assert!(read::legacy(&good[..good.len() - 10]).is_err());
    let x = xml(&fr, false);
    assert!(read::xml(&x.replace("NumberOfPoints=\"3\"", "NumberOfPoints=\"4\"")).is_err());
    assert!(read::xml(&x.replace("</PointData>", "")).is_err());
    assert!(read::xml(&x[..x.len() - 20]).is_err());
}

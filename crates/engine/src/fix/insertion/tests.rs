use super::*;
use crate::random_park::RanPark;

fn template(id: &str, r: RadiusDist, rho: f64, seed: u64) -> Template {
    Template {
        id: id.into(),
        group: 1,
        seed,
        atom_type: 1,
        density: rho,
        radius: r,
        relative: false,
        defined_at: None,
    }
}

#[test]
fn normal_deviates_have_unit_variance() {
    let mut r = RanPark::new(15485863);
    let n = 200_000;
    let xs: Vec<f64> = (0..n).map(|_| r.gaussian()).collect();
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    assert!(mean.abs() < 0.01, "{mean}");
    assert!((var - 1.0).abs() < 0.01, "{var}");
}

#[test]
fn cut_distributions_stay_in_range_and_match_moments() {
    for d in [
        RadiusDist::Gaussian {
            mu: 1.0,
            sigma: 0.2,
        },
        RadiusDist::Lognormal {
            mu: 1.0,
            sigma: 0.5,
        },
    ] {
        let mut r = RanPark::new(32452843);
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(|_| d.sample(&mut r)).collect();
        assert!(xs.iter().all(|&x| x >= d.min() && x <= d.max() && x > 0.0));
        let m3 = xs.iter().map(|x| x.powi(3)).sum::<f64>() / n as f64;
        assert!(
            (m3 / d.moment(3) - 1.0).abs() < 0.02,
            "{d:?}: {m3} vs {}",
            d.moment(3)
        );
    }
    // the uncut log-normal has mean mu; cutting at 3 s changes it little
    let d = RadiusDist::Lognormal {
        mu: 2.0,
        sigma: 0.3,
    };
    assert!((d.moment(1) - 2.0).abs() < 0.01);
    assert_eq!(RadiusDist::Constant(0.5).moment(3), 0.125);
}

#[test]
fn exact_counts_add_up_and_follow_fractions() {
    let d = Distribution {
        id: "d".into(),
        group: 1,
        seed: 3,
        components: vec![
            Component {
                template: template("a", RadiusDist::Constant(1.0), 1.0, 5),
                mass_frac: 0.5,
                number_frac: 0.637,
            },
            Component {
                template: template("b", RadiusDist::Constant(2.0), 1.0, 6),
                mass_frac: 0.5,
                number_frac: 0.363,
            },
        ],
        defined_at: None,
    };
    let mut rngs = Rngs::default();
    let mut tot = [0usize; 2];
    for _ in 0..1000 {
        let c = d.counts(10, true, rngs.distribution("d", 3));
        assert_eq!(c[0] + c[1], 10);
        assert!(c[0] == 6 || c[0] == 7, "{c:?}");
        tot[0] += c[0];
        tot[1] += c[1];
    }
    assert!((tot[0] as f64 / 10_000.0 - 0.637).abs() < 0.01, "{tot:?}");
    // largest expected volume first
    let drawn = d.draw(5, true, &mut rngs);
    assert!(drawn.windows(2).all(|p| p[0].radius >= p[1].radius));
    assert_eq!(drawn.len(), 5);
    // uncorrelated: counts vary, the mean follows
    let c: usize = (0..1000)
        .map(|_| d.counts(10, false, rngs.distribution("d", 3))[0])
        .sum();
    assert!((c as f64 / 10_000.0 - 0.637).abs() < 0.02, "{c}");
}

#[test]
fn exact_counts_give_the_gap_by_the_remainders() {
    // 0.637 * 10 = 6.37, 0.363 * 10 = 3.63: one particle missing; a draw below 0.37
    // gives it to the first component, as LIGGGHTS' randomize_list does
    let d = Distribution {
        id: "d".into(),
        group: 1,
        seed: 3,
        components: vec![
            Component {
                template: template("a", RadiusDist::Constant(1.0), 1.0, 5),
                mass_frac: 0.5,
                number_frac: 0.637,
            },
            Component {
                template: template("b", RadiusDist::Constant(2.0), 1.0, 6),
                mass_frac: 0.5,
                number_frac: 0.363,
            },
        ],
        defined_at: None,
    };
    let mut r = RanPark::new(15485863);
    let mut probe = r.clone();
    let u = probe.uniform();
    let c = d.counts(10, true, &mut r);
    assert_eq!(c, if u < 0.37 { vec![7, 3] } else { vec![6, 4] });
    assert_eq!(r, probe, "one number per missing particle");
}

#[test]
fn fixes_sharing_a_distribution_share_its_generator() {
    let d = Distribution {
        id: "d".into(),
        group: 1,
        seed: 3,
        components: vec![Component {
            template: template(
                "a",
                RadiusDist::Gaussian {
                    mu: 1.0,
                    sigma: 0.1,
                },
                1.0,
                5,
            ),
            mass_frac: 1.0,
            number_frac: 1.0,
        }],
        defined_at: None,
    };
    let mut rngs = Rngs::default();
    let radii = |rngs: &mut Rngs| {
        d.draw(3, true, rngs)
            .iter()
            .map(|x| x.radius)
            .collect::<Vec<_>>()
    };
    let first = radii(&mut rngs);
    assert_ne!(first, radii(&mut rngs), "the template's generator goes on");
    rngs.forget_fix("a");
    assert_eq!(
        first,
        radii(&mut rngs),
        "a template defined again starts again"
    );
}

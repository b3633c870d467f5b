use super::*;

fn template(id: &str, r: RadiusDist, rho: f64, seed: u64) -> Template {
    Template {
        id: id.into(),
        group: 1,
        seed,
        atom_type: 1,
        density: rho,
        radius: r,
        relative: false,
        rng: rng(seed, 0),
        defined_at: None,
    }
}

#[test]
fn normal_deviates_have_unit_variance() {
    let mut r = rng(7, 0);
    let n = 200_000;
    let xs: Vec<f64> = (0..n).map(|_| normal(&mut r)).collect();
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
        let mut r = rng(11, 0);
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
    let mut d = Distribution {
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
        rng: rng(3, 0),
        defined_at: None,
    };
    let mut tot = [0usize; 2];
    for _ in 0..1000 {
        let c = d.counts(10, true);
        assert_eq!(c[0] + c[1], 10);
        assert!(c[0] == 6 || c[0] == 7, "{c:?}");
        tot[0] += c[0];
        tot[1] += c[1];
    }
    assert!((tot[0] as f64 / 10_000.0 - 0.637).abs() < 0.01, "{tot:?}");
    let drawn = d.draw(5, true);
    assert!(drawn.windows(2).all(|p| p[0].radius >= p[1].radius));
    // uncorrelated: counts vary, the mean follows
    let c: usize = (0..1000).map(|_| d.counts(10, false)[0]).sum();
    assert!((c as f64 / 10_000.0 - 0.637).abs() < 0.02, "{c}");
}

#[test]
fn copies_are_reseeded_by_owner() {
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
        rng: rng(3, 0),
        defined_at: None,
    };
    let r = |s| {
        d.copy_for(s)
            .draw(3, true)
            .iter()
            .map(|x| x.radius)
            .collect::<Vec<_>>()
    };
    assert_eq!(r(10), r(10));
    assert_ne!(r(10), r(11));
}

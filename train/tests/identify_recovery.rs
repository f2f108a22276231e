//! Identification recovers what the virtual wind tunnel hid: the separation lag's parameters,
//! and the damping derivative of attached flow.

use hialpha_train::generate::{generate, EffectSpec};
use hialpha_train::identify::{self, Which};

#[test]
fn goman_khrabrov_parameters_are_recovered() {
    for seed in [1u64, 7] {
        let e: EffectSpec = "separation_lag".parse().unwrap();
        let g = generate(seed, &[e], &["cm".into(), "cl".into()], None).unwrap();
        let c = &g.campaign;
        let all: Vec<usize> = (0..c.runs.len()).collect();
        let id = identify::identify(
            c,
            &all,
            &c.coefficients.clone(),
            Which {
                quasi_steady: true,
                state_space: true,
                ..Which::NONE
            },
        )
        .unwrap();
        let p = &id.state_space.as_ref().unwrap().parameters;
        let t = &g.truth_json["effects"][0]["parameters"];
        let (t1, t2, a) = (
            t["tau1"].as_f64().unwrap(),
            t["tau2"].as_f64().unwrap(),
            t["alpha_star_deg"].as_f64().unwrap(),
        );
        assert!(
            (p.tau1 / t1 - 1.0).abs() < 0.15,
            "seed {seed}: tau1 {} vs {t1}",
            p.tau1
        );
        assert!(
            (p.tau2 / t2 - 1.0).abs() < 0.25,
            "seed {seed}: tau2 {} vs {t2}",
            p.tau2
        );
        assert!(
            (p.alpha_star_deg - a).abs() < 1.0,
            "seed {seed}: alpha* {} vs {a}",
            p.alpha_star_deg
        );
        assert!(p.tau1_se > 0.0 && p.tau1_se < 0.2 * p.tau1);
        // and the lag model explains the dynamic runs better than the quasi-steady one
        let ss = &id.state_space.as_ref().unwrap().model;
        let qs = &id.quasi_steady.model;
        let (mut e_ss, mut e_qs) = (0.0, 0.0);
        for s in identify::dynamic_series(c, &all, &c.coefficients) {
            e_ss += identify::data::rmse(&ss.predict(0, &s).unwrap(), &s.y[0]).powi(2);
            e_qs += identify::data::rmse(&qs.predict(0, &s).unwrap(), &s.y[0]).powi(2);
        }
        assert!(e_ss < 0.6 * e_qs, "seed {seed}: {e_ss} vs {e_qs}");
    }
}

#[test]
fn fourier_damping_matches_the_truth_in_attached_flow() {
    let g = generate(2, &[], &["cm".into()], None).unwrap();
    let c = &g.campaign;
    let all: Vec<usize> = (0..c.runs.len()).collect();
    let id = identify::identify(
        c,
        &all,
        &["cm".into()],
        Which {
            quasi_steady: true,
            state_space: false,
            ..Which::NONE
        },
    )
    .unwrap();
    let sh = &g.truth_json["base"]["shapes"][0];
    let (qa, qs) = (
        sh["cq_attached"].as_f64().unwrap(),
        sh["cq_separated"].as_f64().unwrap(),
    );
    let astar = g.truth_json["base"]["alpha_star_deg"].as_f64().unwrap();
    let w = g.truth_json["base"]["width_deg"].as_f64().unwrap();
    let noise = g.truth_json["noise"]["coefficients"]["cm"]["small_amplitude"]
        .as_f64()
        .unwrap();
    let f = &id.quasi_steady.fourier;
    assert!(f.len() >= 12);
    let mut checked = 0;
    for p in f {
        // truth: Cq(alpha) = q_sep + (q_att - q_sep) x0(alpha); compare well away from stall
        if (p.mean_deg - astar).abs() < 4.0 * w {
            continue;
        }
        let x0 = 1.0 / (1.0 + ((p.mean_deg - astar) / w).exp());
        let truth = qs + (qa - qs) * x0;
        // standard error of a harmonic coefficient from N samples of noise sigma:
        // sigma sqrt(2/N), divided by A k for the damping derivative
        let n = c.runs.iter().find(|r| r.id == p.run).unwrap().data.len() as f64;
        let se = noise * (2.0 / n).sqrt() / (p.amplitude_deg.to_radians() * p.k);
        let tol = 4.0 * se + 0.05 * truth.abs();
        assert!(
            (p.out_of_phase - truth).abs() < tol,
            "{}: {} vs {truth} (tolerance {tol})",
            p.run,
            p.out_of_phase
        );
        assert!(p.k > 0.0 && p.k < 0.1);
        checked += 1;
    }
    assert!(checked >= 6);
}

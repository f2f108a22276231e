//! The virtual wind tunnel: deterministic, a realistic matrix, every catalogue effect present
//! in the data and in truth.json, and a clean campaign that the quasi-steady model explains.

use hialpha_train::campaign::{read_campaign, ConditionValue, RunKind};
use hialpha_train::generate::{generate, write_generated, EffectSpec, EFFECTS};
use hialpha_train::identify::{self, Which};

fn coefs() -> Vec<String> {
    vec!["cm".into(), "cl".into(), "cd".into()]
}

fn spec(s: &str) -> EffectSpec {
    s.parse().unwrap()
}

fn files(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut v = Vec::new();
    for e in walk(dir) {
        v.push((
            e.strip_prefix(dir).unwrap().display().to_string(),
            std::fs::read(&e).unwrap(),
        ));
    }
    v.sort();
    v
}

fn walk(d: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(d).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            v.extend(walk(&p));
        } else {
            v.push(p);
        }
    }
    v
}

#[test]
fn same_seed_same_bytes_other_seed_other_data() {
    let t = tempfile::tempdir().unwrap();
    let e = [spec("separation_lag")];
    for (name, seed) in [("a", 5), ("b", 5), ("c", 6)] {
        let g = generate(seed, &e, &coefs(), None).unwrap();
        write_generated(&g, &t.path().join(name)).unwrap();
    }
    let (a, b, c) = (
        files(&t.path().join("a")),
        files(&t.path().join("b")),
        files(&t.path().join("c")),
    );
    assert_eq!(a, b);
    assert_ne!(a, c);
    // the written campaign reads back, with its truth beside it
    let camp = read_campaign(&t.path().join("a")).unwrap();
    assert!(t.path().join("a/truth.json").exists());
    assert_eq!(camp.coefficients, coefs());
}

#[test]
fn the_matrix_is_a_tunnel_campaign() {
    let g = generate(2, &[], &coefs(), None).unwrap();
    let c = &g.campaign;
    let n = |k: RunKind| c.runs.iter().filter(|r| r.kind == k).count();
    assert!(n(RunKind::Static) >= 2 && n(RunKind::Sweep) >= 1 && n(RunKind::Oscillation) >= 20);
    assert!(c.runs.len() < 60);
    let samples: usize = c.runs.iter().map(|r| r.data.len()).sum();
    assert!(samples > 10_000 && samples < 40_000, "{samples}");
    // static points go up and back down
    let st = c.runs.iter().find(|r| r.kind == RunKind::Static).unwrap();
    let a = &st.data.alpha_deg;
    let top = a.iter().cloned().fold(f64::MIN, f64::max);
    let imax = a.iter().position(|&x| x == top).unwrap();
    assert!(
        imax > 5 && imax + 5 < a.len(),
        "static run must go up and come back down"
    );
    // small and large amplitudes, several frequencies, two airspeeds
    let osc: Vec<_> = c
        .runs
        .iter()
        .filter(|r| r.kind == RunKind::Oscillation)
        .collect();
    assert!(osc.iter().any(|r| r.amplitude_deg.unwrap() < 3.0));
    assert!(osc.iter().any(|r| r.amplitude_deg.unwrap() > 15.0));
    let mut freqs: Vec<f64> = osc.iter().map(|r| r.frequency_hz.unwrap()).collect();
    freqs.sort_by(f64::total_cmp);
    assert!(freqs[freqs.len() - 1] / freqs[0] > 3.0);
    let mut speeds: Vec<f64> = osc.iter().map(|r| r.airspeed_m_s.unwrap()).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    assert!(speeds.len() >= 2 && speeds[speeds.len() - 1] / speeds[0] > 1.2);
    // sample rates as a tunnel records them (50 to 200 Hz)
    for r in osc {
        let t = r.data.t_s.as_ref().unwrap();
        let fs = 1.0 / (t[1] - t[0]);
        assert!((50.0..=200.5).contains(&fs), "{fs}");
    }
    // truth.json: no effects, noise figures per experiment
    assert_eq!(g.truth_json["effects"].as_array().unwrap().len(), 0);
    let nz = &g.truth_json["noise"]["coefficients"]["cm"];
    assert!(
        nz["large_amplitude"].as_f64().unwrap() > 2.0 * nz["small_amplitude"].as_f64().unwrap()
    );
}

#[test]
fn every_effect_is_in_the_data_and_in_truth_json() {
    let clean = generate(9, &[], &coefs(), None).unwrap();
    for (name, _) in EFFECTS {
        let g = generate(9, &[spec(name)], &coefs(), None).unwrap();
        let eff = &g.truth_json["effects"][0];
        assert_eq!(eff["effect"], name);
        assert!(eff["parameters"].is_object());
        match name {
            "control_effect" => {
                let mut vals: Vec<f64> = g
                    .campaign
                    .runs
                    .iter()
                    .map(|r| r.data.controls_deg["canard_deg"][0])
                    .collect();
                vals.sort_by(f64::total_cmp);
                vals.dedup();
                assert!(vals.len() >= 2, "{vals:?}");
            }
            "condition_effect" => {
                let b = g
                    .campaign
                    .runs
                    .iter()
                    .filter(|r| r.conditions["config"] == ConditionValue::Text("B".into()))
                    .count();
                assert!(b >= 2 && b < g.campaign.runs.len());
            }
            _ => {
                // same matrix as the clean campaign (same seed): the coefficients differ by
                // much more than the noise somewhere
                assert_eq!(g.campaign.runs.len(), clean.campaign.runs.len());
                let mut worst: f64 = 0.0;
                for (a, b) in g.campaign.runs.iter().zip(&clean.campaign.runs) {
                    let (ya, yb) = (&a.data.coefficients["cm"], &b.data.coefficients["cm"]);
                    let d = (ya.iter().zip(yb).map(|(x, y)| (x - y).powi(2)).sum::<f64>()
                        / ya.len() as f64)
                        .sqrt();
                    worst = worst.max(d);
                }
                assert!(worst > 0.02, "{name}: largest run difference {worst}");
            }
        }
    }
}

#[test]
fn given_parameters_are_used_and_bad_ones_refused() {
    let g = generate(
        3,
        &[spec("separation_lag:tau1=6.5,tau2=1.25")],
        &coefs(),
        None,
    )
    .unwrap();
    let p = &g.truth_json["effects"][0]["parameters"];
    assert_eq!(p["tau1"], 6.5);
    assert_eq!(p["tau2"], 1.25);
    assert!("wobble".parse::<EffectSpec>().is_err());
    assert!("time_delay:tau1=3".parse::<EffectSpec>().is_err());
    assert!("time_delay:delay_s=x".parse::<EffectSpec>().is_err());
    assert!(generate(
        3,
        &[spec("static_hysteresis:alpha_up_deg=20,alpha_down_deg=25")],
        &coefs(),
        None
    )
    .is_err());
    assert!(generate(3, &[spec("time_delay"), spec("time_delay")], &coefs(), None).is_err());
    assert!(generate(3, &[], &["cx".to_string()], None).is_err());
}

#[test]
fn clean_campaign_is_explained_by_the_quasi_steady_model() {
    let g = generate(4, &[], &["cm".to_string()], None).unwrap();
    let c = &g.campaign;
    let all: Vec<usize> = (0..c.runs.len()).collect();
    let id = identify::identify(
        c,
        &all,
        &["cm".to_string()],
        Which {
            quasi_steady: true,
            state_space: false,
            ..Which::NONE
        },
    )
    .unwrap();
    let noise = &g.truth_json["noise"]["coefficients"]["cm"];
    for &i in &all {
        let r = &c.runs[i];
        let Some(s) = identify::data::series(c, i, &["cm".to_string()]) else {
            continue;
        };
        let p = id.quasi_steady.model.predict(0, &s).unwrap();
        let e = identify::data::rmse(&p, &s.y[0]);
        let sigma = if r.kind == RunKind::Sweep {
            noise["sweep"].as_f64().unwrap()
        } else if r.amplitude_deg.unwrap() < 3.0 {
            noise["small_amplitude"].as_f64().unwrap()
        } else {
            noise["large_amplitude"].as_f64().unwrap()
        };
        assert!(e < 1.3 * sigma, "run {}: rmse {e} vs noise {sigma}", r.id);
    }
}

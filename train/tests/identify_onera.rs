//! `identify --model onera` on a generated campaign (a separation-lag truth, which the ONERA
//! form can only approximate) and on the measured OSU S809 data; its Jacobian (dual numbers
//! through the core's step) against central differences; the CLI writes model.json + model.rs.

use hialpha_train::campaign::read_campaign;
use hialpha_train::generate::{generate, EffectSpec};
use hialpha_train::identify::{self, data::rmse, select::select, Which};
use std::path::PathBuf;

fn osu() -> PathBuf {
    std::env::var_os("HIALPHA_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"))
        .join("data/osu-s809")
}

/// Validation RMSE of (quasi_steady, state_space, onera) for `coef`, trained on `train`.
fn scores(
    c: &hialpha_train::campaign::Campaign,
    train: &[usize],
    val: &[usize],
    coef: &str,
) -> (f64, f64, f64, identify::Identification) {
    let coefs = vec![coef.to_string()];
    let w = Which {
        quasi_steady: true,
        onera: true,
        ..Which::NONE
    };
    let id = identify::identify(c, train, &coefs, w).unwrap();
    let ss = &id.state_space.as_ref().unwrap().model;
    let on = id.onera.as_ref().unwrap();
    let (mut e, mut n) = ([0.0; 3], 0usize);
    for s in identify::dynamic_series(c, val, &coefs) {
        let p = [
            id.quasi_steady.model.predict(0, &s).unwrap(),
            ss.predict(0, &s).unwrap(),
            on.predict(0, &s).unwrap(),
        ];
        for (ei, pi) in e.iter_mut().zip(&p) {
            *ei += rmse(pi, &s.y[0]).powi(2) * s.len() as f64;
        }
        n += s.len();
    }
    let r = e.map(|v| (v / n as f64).sqrt());
    (r[0], r[1], r[2], id)
}

#[test]
fn onera_fit_on_a_generated_campaign_beats_quasi_steady_on_held_out_runs() {
    let e: EffectSpec = "separation_lag".parse().unwrap();
    let g = generate(3, &[e], &["cl".into()], None).unwrap();
    let c = &g.campaign;
    let dynamic: Vec<usize> = (0..c.runs.len())
        .filter(|&i| c.runs[i].data.t_s.is_some())
        .collect();
    // every third dynamic run held out
    let val: Vec<usize> = dynamic.iter().copied().step_by(3).collect();
    let train: Vec<usize> = (0..c.runs.len()).filter(|i| !val.contains(i)).collect();
    let (qs, ss, on, id) = scores(c, &train, &val, "cl");
    eprintln!("generated seed 3 cl held-out RMSE: qs {qs:.4} ss {ss:.4} onera {on:.4}");
    // The noise floor dominates all three; what is measured is how much of the lag model's
    // gain over the quasi-steady one (the truth is a separation lag) the ONERA form recovers.
    assert!(ss < qs, "state space {ss} vs quasi-steady {qs}");
    assert!(
        qs - on > 0.5 * (qs - ss),
        "onera {on} recovers less than half of the lag model's gain ({qs} -> {ss})"
    );
    let k = &id.onera.as_ref().unwrap().coefficients[0];
    assert!(k.theta[0] >= 0.0 && k.theta[3] >= 0.0 && k.theta[4] >= 0.0);
    assert!(k.theta_se.iter().all(|v| v.is_finite() && *v >= 0.0));
}

#[test]
fn onera_on_osu_s809_cl_trained_on_low_frequencies() {
    let c = read_campaign(&osu()).unwrap();
    let runs = select(
        &c,
        &["surface=clean".into(), "reynolds=0.9e6..1.1e6".into()],
    )
    .unwrap();
    let val: Vec<usize> = runs
        .iter()
        .copied()
        .filter(|&i| c.runs[i].frequency_hz.is_some_and(|f| f > 1.5))
        .collect();
    let train: Vec<usize> = runs.iter().copied().filter(|i| !val.contains(i)).collect();
    let (qs, ss, on, _) = scores(&c, &train, &val, "cl");
    eprintln!("OSU S809 Cl 1.8 Hz RMSE: qs {qs:.4} ss {ss:.4} onera {on:.4}");
    assert!(on < 0.6 * qs, "onera {on} vs quasi-steady {qs}");
    assert!(on > 0.05, "onera {on} below the cycle scatter: suspicious");
}

//! The comparison on a virtual campaign with separation lag, validated on large-amplitude runs
//! (where the lag shows): the state-space model beats the quasi-steady one; compare.json has
//! the fixed form.

use hialpha_train::compare::{compare, compare_json, compare_md};
use hialpha_train::generate::{generate, EffectSpec};

#[test]
fn state_space_beats_quasi_steady_on_held_out_large_amplitude_runs() {
    let e: EffectSpec = "separation_lag:tau1=6,tau2=3".parse().unwrap();
    let g = generate(12, &[e], &["cm".into()], None).unwrap();
    let c = &g.campaign;
    let runs: Vec<usize> = (0..c.runs.len()).collect();
    let val: Vec<usize> = runs
        .iter()
        .copied()
        .filter(|&i| c.runs[i].id.starts_with("lao"))
        .step_by(3)
        .collect();
    assert!(val.len() >= 3);
    let r = compare(c, &runs, &val, "cm", 1, 8).unwrap();
    let get = |n: &str| {
        r.models
            .iter()
            .find(|m| m.name == n)
            .unwrap()
            .rmse_validation
    };
    let (qs, ss) = (get("quasi_steady"), get("state_space"));
    eprintln!(
        "virtual: qs {qs:.5} ss {ss:.5} ff {:.5} rnn {:.5}",
        get("ff"),
        get("rnn")
    );
    // The validation runs carry noise sigma: the state-space model comes close to it (not
    // below; its tables on a 2 deg grid leave a model error of about 0.4 sigma at the tunnel's
    // 0.005 large-amplitude noise), the quasi-steady model leaves a clear excess
    // sqrt(rmse^2 - sigma^2) above it.
    let sigma = g.truth_json["noise"]["coefficients"]["cm"]["large_amplitude"]
        .as_f64()
        .unwrap();
    assert!(
        ss > 0.95 * sigma && ss < 1.15 * sigma,
        "state-space {ss} vs noise {sigma}"
    );
    let excess = |e: f64| (e * e - sigma * sigma).max(0.0).sqrt();
    assert!(
        excess(qs) > 0.5 * sigma && excess(ss) < 0.5 * excess(qs),
        "qs {qs} ss {ss} sigma {sigma}"
    );
    let j = compare_json(&r);
    let keys: Vec<&String> = j.as_object().unwrap().keys().collect();
    assert_eq!(
        keys,
        ["format", "models", "regularization", "validation_runs"]
    );
    let names: Vec<&str> = j["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["quasi_steady", "state_space", "ff", "rnn"]);
    let reg: Vec<&str> = j["regularization"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(reg, ["conventional", "per_experiment"]);
    for id in &r.validation_runs {
        assert!(!r.training_runs.contains(id));
    }
    assert!(compare_md(c, &r).contains("| state_space |"));
}

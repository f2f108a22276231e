//! A recorded flight diagnosed end to end: `hialpha generate --flight`, `hialpha reconstruct`,
//! `hialpha diagnose` on the reconstructed pitching moment. The flight with the strips'
//! separation lag names the lag (and beside it at most the stabilator's own lag, which shows
//! as an elevator effect beyond the model's quasi-steady derivative); the clean flight names
//! nothing, its baseline (the aircraft's quasi-steady model) explaining it to near the noise.

use std::path::Path;
use std::process::Command;

fn hialpha(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_hialpha"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "hialpha {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The report of the flight at `seed` with `effect`, diagnosed on `cm` (no ceiling: the
/// network is not what this test is about).
fn diagnose_flight(dir: &Path, seed: u64, effect: &str) -> serde_json::Value {
    let (f, r, d) = (dir.join("flight"), dir.join("rec"), dir.join("diag"));
    let s = seed.to_string();
    let p = |x: &Path| x.to_str().unwrap().to_string();
    hialpha(&[
        "generate",
        "--flight",
        &p(&f),
        "--seed",
        &s,
        "--effect",
        effect,
    ]);
    hialpha(&["reconstruct", &p(&f), "--out", &p(&r)]);
    hialpha(&[
        "diagnose",
        &p(&r.join("campaign")),
        "--coefficient",
        "cm",
        "--no-ceiling",
        "--out",
        &p(&d),
    ]);
    serde_json::from_slice(&std::fs::read(d.join("report.json")).unwrap()).unwrap()
}

fn findings(rep: &serde_json::Value) -> Vec<String> {
    rep["findings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| match f["parameters"]["input"].as_str() {
            Some(i) => format!("{}({i})", f["effect"].as_str().unwrap()),
            None => f["effect"].as_str().unwrap().to_string(),
        })
        .collect()
}

const SEED: u64 = 4;

#[test]
fn the_separation_lag_flight_names_the_lag() {
    let d = tempfile::tempdir().unwrap();
    let rep = diagnose_flight(d.path(), SEED, "separation_lag");
    let named = findings(&rep);
    eprintln!(
        "seed {SEED} separation_lag: {named:?}, held-out RMSE {} -> {}",
        rep["baseline"]["rmse_validation"], rep["final"]["rmse_validation"]
    );
    assert_eq!(
        named.first().map(String::as_str),
        Some("separation_lag"),
        "{named:?}"
    );
    // The hidden effect acts in every strip, the all-moving tail's too, whose section angle
    // carries the elevator: what the wing-like lag of the catalogue leaves of it is an
    // elevator effect beyond the quasi-steady derivative. Nothing else is in the aircraft.
    assert!(
        named[1..]
            .iter()
            .all(|n| n == "control_effect(elevator_deg)"),
        "{named:?}"
    );
    let lag = &rep["findings"][0];
    let tau1 = lag["parameters"]["tau1"].as_f64().unwrap();
    let se = lag["standard_errors"]["tau1"].as_f64().unwrap();
    // The strips' tau1 is 12 (c/V).
    assert!(
        (tau1 - 12.0).abs() < 3.0 * se,
        "tau1 {tau1} +- {se} against 12"
    );
}

#[test]
fn the_clean_flight_names_nothing() {
    let d = tempfile::tempdir().unwrap();
    let rep = diagnose_flight(d.path(), SEED, "none");
    let named = findings(&rep);
    let base = rep["baseline"]["rmse_validation"].as_f64().unwrap();
    eprintln!("seed {SEED} none: {named:?}, held-out RMSE {base}");
    assert!(named.is_empty(), "{named:?}");
    // The baseline is the aircraft's quasi-steady model and no held-out manoeuvre flies
    // beyond the training runs' alpha: within 3x the noise floor (the diagnosis's own mark of
    // a model still far from the data). Before both, 0.16 against 0.002.
    let noise = rep["residual"]["noise_rms_validation"].as_f64().unwrap();
    assert!(
        base < 3.0 * noise,
        "held-out RMSE {base} against a noise floor of {noise}"
    );
}

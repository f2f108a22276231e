//! The two commands end to end: `hialpha generate --flight` writes flight records that
//! `hialpha reconstruct` turns into sensor errors with standard errors and a campaign that the
//! analyses read (every coefficient column present), the same bytes on every run; bad
//! arguments are refused.

use hialpha_train::campaign::{read_campaign, RunKind};
use std::process::Command;

fn hialpha(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hialpha"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn generate_then_reconstruct_gives_a_campaign_diagnose_reads() {
    let d = tempfile::tempdir().unwrap();
    let (flight, out) = (d.path().join("flight"), d.path().join("rec"));
    let (f, o) = (flight.to_str().unwrap(), out.to_str().unwrap());
    let g = hialpha(&["generate", "--flight", f, "--seed", "7", "--effect", "none"]);
    assert!(g.status.success(), "{}", String::from_utf8_lossy(&g.stderr));
    let truth: serde_json::Value =
        serde_json::from_slice(&std::fs::read(flight.join("truth.json")).unwrap()).unwrap();
    assert_eq!(truth["effect"]["name"], "none");
    let r = hialpha(&["reconstruct", f, "--out", o]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let rep: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("sensor_errors.json")).unwrap()).unwrap();
    assert_eq!(rep["format"], "flight-reconstruction/1");
    assert_eq!(rep["data_faults"].as_array().unwrap().len(), 0);
    let skew = &rep["sensor_errors"]["air_data_skew_s"];
    let planted = truth["sensor_errors"]["air_data_skew_s"].as_f64().unwrap();
    let (e, se) = (
        skew["estimate"].as_f64().unwrap(),
        skew["standard_error"].as_f64().unwrap(),
    );
    assert!(
        se > 0.0 && (e - planted).abs() < 3.0 * se,
        "skew {e} +- {se} against {planted}"
    );
    let c = read_campaign(&out.join("campaign")).expect("the reconstructed campaign reads");
    assert_eq!(
        c.runs.len(),
        hialpha_train::flight::programme::PROGRAMME.len()
    );
    // Referred to the fighter's quasi-steady model's static condition, then as flown.
    assert_eq!(
        c.coefficients,
        [
            "cm",
            "cl",
            "cd",
            "cy",
            "cll",
            "cln",
            "cm_flight",
            "cl_flight",
            "cd_flight",
            "cy_flight",
            "cll_flight",
            "cln_flight"
        ]
    );
    assert!(c
        .runs
        .iter()
        .all(|r| r.kind == RunKind::Free && r.data.q_measured));
    assert!(c.runs.iter().all(|r| r.data.flight.is_none()));
    // Deterministic: a second run gives the same bytes (the standard errors' replicates too).
    let out2 = d.path().join("rec2");
    let r2 = hialpha(&["reconstruct", f, "--out", out2.to_str().unwrap()]);
    assert!(r2.status.success());
    for file in [
        "sensor_errors.json",
        "campaign/campaign.toml",
        "campaign/data/cobra.csv",
    ] {
        assert_eq!(
            std::fs::read(out.join(file)).unwrap(),
            std::fs::read(out2.join(file)).unwrap(),
            "{file} differs between two runs"
        );
    }
    // Into a folder that is not empty: refused, nothing changed.
    let again = hialpha(&["reconstruct", f, "--out", o]);
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("not empty"));
    // The flight test takes one effect of its own and none of the tunnel's options.
    for bad in [
        vec!["generate", "--flight", "x", "--effect", "time_delay"],
        vec![
            "generate",
            "--flight",
            "x",
            "--effect",
            "separation_lag:tau1=3",
        ],
        vec!["generate", "--flight", "x", "--coefficients", "cm"],
        vec!["generate"],
    ] {
        let b = hialpha(&bad);
        assert!(!b.status.success(), "{bad:?} was accepted");
        assert!(!std::path::Path::new("x").exists());
    }
}

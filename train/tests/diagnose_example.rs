//! The bundled example campaign (made by `hialpha generate`, a separation lag hidden; the
//! truth is in examples/campaign/truth.json): the README's main command. Checks what is named,
//! the recovered lag against the truth file, and the written files against the contract.

use hialpha_train::campaign::read_campaign;
use hialpha_train::diagnose::structure::Effect;
use hialpha_train::diagnose::{diagnose, write_outputs, Options};
use serde_json::Value;
use std::path::PathBuf;

#[test]
fn example_campaign_names_the_hidden_lag_and_writes_the_contract() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/campaign");
    let c = read_campaign(&dir).expect("example campaign");
    let truth: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("truth.json")).expect("truth.json"))
            .expect("json");
    let lag = truth["effects"]
        .as_array()
        .and_then(|a| a.iter().find(|e| e["effect"] == "separation_lag"))
        .expect("lag in truth");
    let (t1, t2) = (
        lag["parameters"]["tau1"].as_f64().unwrap(),
        lag["parameters"]["tau2"].as_f64().unwrap(),
    );
    let d = diagnose(&c, &Options::default()).expect("diagnosis");
    let names: Vec<&str> = d.findings.iter().map(|f| f.effect.name()).collect();
    assert_eq!(names, ["separation_lag"], "findings {:?}", d.findings);
    let Effect::SeparationLag { tau1, tau2, .. } = d.findings[0].effect else {
        unreachable!()
    };
    assert!((tau1 - t1).abs() / t1 <= 0.15, "tau1 {tau1} vs {t1}");
    assert!((tau2 - t2).abs() / t2 <= 0.25, "tau2 {tau2} vs {t2}");

    let out = tempfile::tempdir().expect("tempdir");
    write_outputs(&d, out.path()).expect("write");
    for f in [
        "report.json",
        "report.md",
        "report.html",
        "model.json",
        "model.rs",
    ] {
        assert!(out.path().join(f).is_file(), "{f} missing");
    }
    let r: Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("report.json")).unwrap())
            .unwrap();
    assert_eq!(r["format"], "diagnosis/1");
    assert_eq!(r["coefficient"], "cm");
    assert_eq!(r["campaign"], c.name.as_str());
    assert_eq!(r["baseline"]["model"], "quasi_steady");
    assert_eq!(r["final"]["model"], "quasi_steady+separation_lag");
    assert_eq!(r["unexplained"], Value::Bool(d.unexplained));
    let f = &r["findings"][0];
    let (before, after, gain) = (
        f["rmse_validation_before"].as_f64().unwrap(),
        f["rmse_validation_after"].as_f64().unwrap(),
        f["gain"].as_f64().unwrap(),
    );
    assert!(
        (gain - (1.0 - after / before)).abs() < 1e-4,
        "gain {gain} vs {before} -> {after}"
    );
    // the example is there to show the job: its lag stands well clear of the noise
    assert!(gain >= 0.4, "gain {gain} of the example's lag");
    assert_eq!(before, r["baseline"]["rmse_validation"].as_f64().unwrap());
    assert_eq!(after, r["final"]["rmse_validation"].as_f64().unwrap());
    assert!(f["evidence"].as_str().is_some_and(|s| s.len() > 80));
    for k in ["tau1", "tau2", "alpha_star_deg"] {
        assert!(f["parameters"][k].is_number(), "parameter {k}");
    }
    let val: Vec<&str> = r["validation_runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(!val.is_empty() && val.iter().all(|id| c.runs.iter().any(|run| run.id == *id)));
    let html = std::fs::read_to_string(out.path().join("report.html")).unwrap();
    assert!(
        html.contains("<svg") && !html.contains("<script"),
        "self-contained SVG page"
    );
}

//! The black-box ceiling on the bundled example campaign (a separation lag hidden; truth in
//! examples/campaign/truth.json). With the lag named, the physical model explains what the
//! recurrent network explains; with the search allowed no finding, the network is clearly
//! better, and the excess sits where the truth's separation point moves.

use hialpha_train::campaign::read_campaign;
use hialpha_train::diagnose::{diagnose, Diagnosis, Options};
use serde_json::Value;
use std::path::PathBuf;

fn example(max_findings: usize) -> (Diagnosis, Value) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/campaign");
    let c = read_campaign(&dir).expect("example campaign");
    let truth: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("truth.json")).expect("truth"))
            .expect("json");
    let opts = Options {
        max_findings,
        ..Options::default()
    };
    (diagnose(&c, &opts).expect("diagnosis"), truth)
}

#[test]
fn named_lag_reaches_the_ceiling() {
    let (d, _) = example(Options::default().max_findings);
    let c = d.ceiling.as_ref().expect("ceiling measured");
    eprintln!("{}", c.words());
    assert_eq!(d.findings.len(), 1);
    assert!(c.explained_by_ceiling > 0.5, "{}", c.words());
    assert!(
        c.explained_by_findings >= 0.8 * c.explained_by_ceiling,
        "{}",
        c.words()
    );
    assert!(!c.remains, "{}", c.words());
    // The shares are those of the diagnosis/1 formula on the RMSEs reported beside them.
    let s = |e: f64| {
        1.0 - (e * e - c.noise_rms * c.noise_rms)
            / (c.rmse_baseline * c.rmse_baseline - c.noise_rms * c.noise_rms)
    };
    assert!((s(c.rmse_final) - c.explained_by_findings).abs() < 1e-12);
    assert!((s(c.rmse_ceiling) - c.explained_by_ceiling).abs() < 1e-12);
    let j = c.json();
    for k in [
        "model",
        "rmse_validation",
        "explained_by_findings",
        "explained_by_ceiling",
    ] {
        assert!(!j[k].is_null(), "ceiling.{k} missing: {j}");
    }
}

#[test]
fn without_findings_the_ceiling_shows_where_the_lag_sits() {
    let (d, truth) = example(0);
    assert!(d.findings.is_empty());
    let c = d.ceiling.as_ref().expect("ceiling measured");
    eprintln!("{}", c.words());
    assert!(c.explained_by_findings.abs() < 1e-9, "{}", c.words());
    assert!(c.remains, "{}", c.words());
    assert!(!c.places.is_empty());
    // The truth's separation point is half-way at alpha_star (width a few degrees): the lag's
    // part of the response lives within about 12 deg of it, and so must the largest excess.
    let a_star = truth["base"]["alpha_star_deg"]
        .as_f64()
        .expect("alpha_star");
    let p = &c.places[0];
    assert!(
        p.alpha_deg.1 > a_star - 12.0 && p.alpha_deg.0 < a_star + 12.0,
        "largest excess at {:?} deg, alpha* {a_star}\n{}",
        p.alpha_deg,
        c.words()
    );
    assert!(p.rmse_final > p.rmse_ceiling);
    let shares: f64 = c.places.iter().map(|p| p.share).sum();
    assert!(shares > 0.0 && shares <= 1.0 + 1e-12);
}

#[test]
fn ceiling_is_deterministic() {
    let (a, _) = example(Options::default().max_findings);
    let (b, _) = example(Options::default().max_findings);
    let (a, b) = (a.ceiling.unwrap(), b.ceiling.unwrap());
    assert_eq!(a.rmse_ceiling.to_bits(), b.rmse_ceiling.to_bits());
    assert_eq!(a.runs_better, b.runs_better);
}

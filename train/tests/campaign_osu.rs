//! Reading the measured OSU S809 campaign (../shared/data/osu-s809, or $HIALPHA_SHARED_DIR).

use hialpha_train::campaign::{read_campaign, ConditionValue, RunKind};
use std::path::PathBuf;

fn osu() -> PathBuf {
    let shared = std::env::var_os("HIALPHA_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
    shared.join("data/osu-s809")
}

#[test]
fn osu_s809_is_read_with_its_plan() {
    let c = read_campaign(&osu()).expect("the OSU campaign must be readable");
    assert_eq!(c.runs.len(), 104);
    assert_eq!(c.coefficients, ["cl", "cd", "cm"]);
    assert!((c.reference_length_m - 0.457).abs() < 1e-12);
    let n_static = c.runs.iter().filter(|r| r.kind == RunKind::Static).count();
    let n_osc = c
        .runs
        .iter()
        .filter(|r| r.kind == RunKind::Oscillation)
        .count();
    assert_eq!((n_static, n_osc), (8, 96));
    let surface = |s: &str| {
        c.runs
            .iter()
            .filter(|r| r.conditions.get("surface") == Some(&ConditionValue::Text(s.into())))
            .count()
    };
    assert_eq!((surface("clean"), surface("rough")), (76, 28));
    let r = c.runs.iter().find(|r| r.id == "C10h100_20").unwrap();
    assert_eq!(r.mean_deg, Some(20.0));
    assert_eq!(r.frequency_hz, Some(1.85));
    assert_eq!(r.conditions["reynolds"], ConditionValue::Number(1.01e6));
    let t = r.data.t_s.as_ref().unwrap();
    assert_eq!(t[0], 0.0);
    assert_eq!(r.data.alpha_deg[0], 9.3);
    assert_eq!(r.data.coefficients["cl"][0], 0.79);
    // q derived from alpha(t): no rig column; magnitude of a 10 deg, 1.85 Hz oscillation
    assert!(!r.data.q_measured);
    let qmax = r.data.q_deg_s.iter().fold(0.0f64, |m, q| m.max(q.abs()));
    let nominal = 2.0 * std::f64::consts::PI * 1.85 * 10.0;
    assert!(
        qmax > 0.7 * nominal && qmax < 1.6 * nominal,
        "qmax {qmax} vs {nominal}"
    );
    for run in &c.runs {
        assert!(!run.data.is_empty());
        assert!(run.airspeed_m_s.unwrap() > 10.0);
        if run.kind == RunKind::Static {
            assert!(run.data.t_s.is_none());
            assert!(run.data.q_deg_s.iter().all(|&q| q == 0.0));
        }
    }
    // the hash is stable across reads
    assert_eq!(read_campaign(&osu()).unwrap().data_hash, c.data_hash);
}

//! The diagnosis on measured data: the OSU S809 pitch-oscillation campaign (Ramsay, Hoffmann
//! and Gregorek 1995, NREL/TP-442-7817), Cl, read where it lies (../shared/data/osu-s809 from
//! the repository root, or $HIALPHA_SHARED_DIR/data/osu-s809).

use hialpha_train::campaign::{read_campaign, Campaign, ConditionValue};
use hialpha_train::diagnose::{diagnose, Diagnosis, Options};
use std::path::PathBuf;

fn osu() -> Campaign {
    let shared = std::env::var_os("HIALPHA_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
    let dir = shared.join("data/osu-s809");
    read_campaign(&dir).unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
}

fn cl(c: &Campaign) -> Diagnosis {
    let opts = Options {
        coefficient: Some("cl".into()),
        ..Options::default()
    };
    diagnose(c, &opts).expect("diagnosis")
}

fn summary(d: &Diagnosis) -> String {
    let mut s = format!(
        "baseline {:.4}, final {:.4}, noise {:.4}\n",
        d.baseline_scored.rmse_validation, d.final_scored.rmse_validation, d.noise_rms_validation
    );
    s.push_str(&format!(
        "attached flow {:?}; ambiguous {:?}\n",
        d.attached
            .as_ref()
            .map(|a| (a.runs.len(), a.delay_s, a.se_s)),
        d.ambiguous
    ));
    for f in &d.findings {
        s.push_str(&format!(
            "  {:?} gain {:.3}\n",
            f.effect,
            1.0 - f.rmse_after / f.rmse_before
        ));
    }
    s
}

/// Clean leading edge, Re about 1.0e6: a dynamic-stall effect is named and the extended model
/// halves the held-out error of the quasi-steady baseline.
#[test]
fn clean_re_1e6_names_dynamic_stall_and_halves_the_error() {
    let mut c = osu();
    c.runs.retain(|r| {
        let clean =
            matches!(r.conditions.get("surface"), Some(ConditionValue::Text(s)) if s == "clean");
        let re = match r.conditions.get("reynolds") {
            Some(ConditionValue::Number(v)) => *v,
            _ => 0.0,
        };
        clean && (0.9e6..1.1e6).contains(&re)
    });
    assert!(
        c.runs.len() >= 10,
        "expected the clean Re 1e6 runs, got {}",
        c.runs.len()
    );
    let d = cl(&c);
    let why = summary(&d);
    eprintln!("OSU clean Re 1e6: {why}");
    let stall = d
        .findings
        .iter()
        .any(|f| matches!(f.effect.name(), "separation_lag" | "second_order_stall"));
    assert!(stall, "no dynamic-stall effect named\n{why}");
    // Every run at 33-34 m/s: f and k move together, and a delay or filter can only be named
    // where attached-flow oscillations show its lag in Hz.
    let timing = d
        .findings
        .iter()
        .any(|f| matches!(f.effect.name(), "time_delay" | "measurement_dynamics"));
    let shown = d
        .attached
        .as_ref()
        .is_some_and(|a| a.delay_s > 2.0 * a.se_s);
    assert!(
        !timing || shown,
        "a delay or filter named at one airspeed\n{why}"
    );
    // And the report says so: a delay or filter that cut the error stands beside the lag in
    // `ambiguous`.
    assert!(
        d.ambiguous
            .iter()
            .any(|a| a.effects.iter().any(|e| e == "separation_lag")),
        "no ambiguity stated at one airspeed\n{why}"
    );
    let cut = 1.0 - d.final_scored.rmse_validation / d.baseline_scored.rmse_validation;
    assert!(cut >= 0.5, "held-out error cut by {cut:.3} only\n{why}");
}

/// All runs (clean and rough leading edge): the roughness is named as condition `surface`,
/// and the extended model cuts the held-out error by at least a third.
#[test]
fn all_runs_also_name_the_surface_condition() {
    let d = cl(&osu());
    let why = summary(&d);
    eprintln!("OSU all runs: {why}");
    let surface = d.findings.iter().any(|f| {
        matches!(&f.effect, hialpha_train::diagnose::structure::Effect::ConditionEffect { key, .. } if key == "surface")
    });
    assert!(surface, "condition surface not named\n{why}");
    let cut = 1.0 - d.final_scored.rmse_validation / d.baseline_scored.rmse_validation;
    assert!(
        cut >= 1.0 / 3.0,
        "held-out error cut by {cut:.3} only\n{why}"
    );
}

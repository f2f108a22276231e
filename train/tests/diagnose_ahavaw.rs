//! The diagnosis on measured data: the Glasgow AHAVAW aerofoil (Green and Giuni 2013, University
//! of Glasgow dynamic stall database), read where it lies (../shared/data/gu-ahavaw from the
//! repository root, or $HIALPHA_SHARED_DIR/data/gu-ahavaw).
//!
//! What the data can show: the same reduced frequency at three airspeeds and attached-flow
//! cycles (0 +- 5.4 deg at k 0.048) at four, so a lag that grows with f in Hz is told from one
//! that grows with k, in attached flow as well as in stall. Integrated from surface pressures,
//! the loads carry no balance: a delay or a filter would have to come from the pressure
//! system, and the attached-flow cycles show what it is.

use hialpha_train::campaign::{read_campaign, Campaign};
use hialpha_train::diagnose::rules::{timing_naming, Naming, Verdict};
use hialpha_train::diagnose::structure::Effect;
use hialpha_train::diagnose::{diagnose, Diagnosis, Options};
use std::path::PathBuf;

fn ahavaw() -> Campaign {
    let shared = std::env::var_os("HIALPHA_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
    let dir = shared.join("data/gu-ahavaw");
    read_campaign(&dir).unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
}

fn run(coefficient: &str) -> Diagnosis {
    let opts = Options {
        coefficient: Some(coefficient.into()),
        ..Options::default()
    };
    diagnose(&ahavaw(), &opts).expect("diagnosis")
}

fn summary(d: &Diagnosis) -> String {
    let mut s = format!(
        "baseline {:.4}, final {:.4}, noise {:.4}; filter bound {:.1} Hz, delay bound {:.1} ms\n",
        d.baseline_scored.rmse_validation,
        d.final_scored.rmse_validation,
        d.noise_rms_validation,
        d.bounds.filter_max_hz,
        d.bounds.delay_max_s * 1e3
    );
    if let Some(a) = &d.attached {
        s.push_str(&format!(
            "attached flow: {} runs below {:.1} deg, lag in Hz {:.2} +- {:.2} ms, reduced chi2 {:.1}\n",
            a.runs.len(),
            a.alpha_attached_deg,
            a.delay_s * 1e3,
            a.se_s * 1e3,
            a.reduced_chi2
        ));
    }
    for f in &d.findings {
        s.push_str(&format!(
            "  {:?} gain {:.3}\n",
            f.effect,
            1.0 - f.rmse_after / f.rmse_before
        ));
    }
    for (i, r) in d.rounds.iter().enumerate() {
        for c in r {
            s.push_str(&format!(
                "   round {i}: {} {:.4} {} {}\n",
                c.effect,
                c.rmse_validation,
                c.significant,
                c.not_named.as_deref().unwrap_or("")
            ));
        }
    }
    s
}

/// The named causes explain at least 80 % of what the recurrent network explains on the same
/// held-out runs, or the report says where the rest sits.
fn reaches_the_ceiling(d: &Diagnosis, why: &str) {
    let c = d.ceiling.as_ref().expect("ceiling measured");
    eprintln!("{}", c.words());
    assert!(
        c.explained_by_findings >= 0.8 * c.explained_by_ceiling
            || (c.remains && !c.places.is_empty()),
        "{}\n{why}",
        c.words()
    );
}

fn timing_named(d: &Diagnosis) -> bool {
    d.findings
        .iter()
        .any(|f| matches!(f.effect.name(), "time_delay" | "measurement_dynamics"))
}

/// Cl: dynamic stall is named; no delay or filter, which the attached-flow cycles rule out;
/// nothing is ambiguous.
#[test]
fn cl_names_dynamic_stall_and_no_delay_the_attached_flow_rules_out() {
    let d = run("cl");
    let why = summary(&d);
    eprintln!("AHAVAW cl: {why}");
    reaches_the_ceiling(&d, &why);
    assert!(
        d.findings
            .iter()
            .any(|f| matches!(f.effect.name(), "separation_lag" | "second_order_stall")),
        "no dynamic-stall effect named\n{why}"
    );
    assert!(!timing_named(&d), "a delay or filter named\n{why}");
    assert!(d.ambiguous.is_empty(), "ambiguous {:?}\n{why}", d.ambiguous);
    // The leading-edge strip costs about a quarter of the lift slope and of Cl max, on 15 of
    // the 239 runs: the surface condition is named.
    assert!(
        d.findings.iter().any(|f| matches!(
            &f.effect,
            Effect::ConditionEffect { key, .. } if key == "surface"
        )),
        "the roughness strip not named\n{why}"
    );
    // The attached-flow cycles at several airspeeds and frequencies are there and resolve the
    // lag in Hz to a few ms: a 22 ms delay (what was named on another aerofoil of the same
    // database) fits them no better than no lag and is ruled out, one equal to the estimate
    // is shown.
    let a = d.attached.as_ref().expect("attached-flow estimate");
    assert!(a.runs.len() >= 10, "{} attached runs\n{why}", a.runs.len());
    assert!(a.se_s < 0.005, "lag in Hz not resolved\n{why}");
    let delay = |s: f64| Effect::TimeDelay { delay_s: s };
    assert!(
        matches!(a.test(&delay(0.022), &[0.001]), Verdict::RuledOut(_)),
        "a 22 ms delay not ruled out\n{why}"
    );
    if a.delay_s > 0.0 {
        assert!(matches!(
            a.test(&delay(a.delay_s), &[0.0]),
            Verdict::Shown(_) | Verdict::Uninformative(_)
        ));
        assert!(matches!(
            timing_naming(&d.bounds, Some(a), true, &delay(a.delay_s), &[0.0]),
            Naming::Named(_)
        ));
    }
    assert!(matches!(
        timing_naming(&d.bounds, Some(a), true, &delay(0.022), &[0.001]),
        Naming::Barred(_)
    ));
}

/// Cm: the moment's dynamic stall is named, no delay or filter.
#[test]
fn cm_names_no_delay_or_filter() {
    let d = run("cm");
    let why = summary(&d);
    eprintln!("AHAVAW cm: {why}");
    reaches_the_ceiling(&d, &why);
    assert!(!timing_named(&d), "a delay or filter named\n{why}");
    assert!(d.ambiguous.is_empty(), "ambiguous {:?}\n{why}", d.ambiguous);
    assert!(!d.findings.is_empty(), "nothing named\n{why}");
}

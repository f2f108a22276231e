//! The diagnosis against the independent testbed tunnel (`diagnose::testbed`, a different
//! truth, test matrix, naming and sampling from `hialpha generate`): each hidden effect alone
//! at two seeds (the lag also at a third, once missed), two pairs, and clean campaigns. The
//! diagnosis must name exactly the hidden effects, recover their parameters (tau1 15 %, tau2
//! 25 %, delay 15 %, hysteresis angles 1.5 deg, balance frequency 10 %, the right column or
//! condition), and gain >= 0.25 on held-out runs with each finding; on clean campaigns it must
//! find nothing.

use hialpha_train::diagnose::structure::{ConditionCoding, Effect};
use hialpha_train::diagnose::testbed::{campaign, Hidden};
use hialpha_train::diagnose::{diagnose, Diagnosis, Options};

// These cases test what is named; the ceiling has its own suite (diagnose_ceiling.rs).
const NAMING: Options = Options {
    coefficient: None,
    max_findings: 5,
    ceiling: false,
};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn summary(d: &Diagnosis) -> String {
    let mut s = format!(
        "baseline {:.4}, final {:.4}, noise {:.4}, unexplained {}\n",
        d.baseline_scored.rmse_validation,
        d.final_scored.rmse_validation,
        d.noise_rms_validation,
        d.unexplained
    );
    for f in &d.findings {
        s.push_str(&format!(
            "  finding {:?} gain {:.3}\n",
            f.effect,
            1.0 - f.rmse_after / f.rmse_before
        ));
    }
    s
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn check(names: &[&str], seed: u64) {
    let h = Hidden::draw(names, seed);
    let c = campaign(&h, seed);
    let d = diagnose(&c, &NAMING).expect("diagnosis");
    let why = format!("hidden {h:?}\n{}", summary(&d));
    let mut found: Vec<&str> = d.findings.iter().map(|f| f.effect.name()).collect();
    found.sort();
    let mut want: Vec<&str> = names.to_vec();
    want.sort();
    assert_eq!(found, want, "named effects differ\n{why}");
    for f in &d.findings {
        let gain = 1.0 - f.rmse_after / f.rmse_before;
        assert!(
            gain >= 0.25,
            "gain {gain:.3} of {:?} below 0.25\n{why}",
            f.effect
        );
        match &f.effect {
            Effect::SeparationLag { tau1, tau2, .. } => {
                let (t1, t2) = h.separation_lag.expect("lag hidden");
                assert!(rel(*tau1, t1) <= 0.15, "tau1 {tau1} vs {t1}\n{why}");
                assert!(rel(*tau2, t2) <= 0.25, "tau2 {tau2} vs {t2}\n{why}");
            }
            Effect::TimeDelay { delay_s } => {
                let d0 = h.time_delay_s.expect("delay hidden");
                assert!(rel(*delay_s, d0) <= 0.15, "delay {delay_s} vs {d0}\n{why}");
            }
            Effect::StaticHysteresis {
                alpha_up_rad,
                alpha_down_rad,
                ..
            } => {
                let (up, down, _) = h.static_hysteresis.expect("hysteresis hidden");
                assert!(
                    (alpha_up_rad / DEG - up).abs() <= 1.5,
                    "alpha_up {} vs {up}\n{why}",
                    alpha_up_rad / DEG
                );
                assert!(
                    (alpha_down_rad / DEG - down).abs() <= 1.5,
                    "alpha_down {} vs {down}\n{why}",
                    alpha_down_rad / DEG
                );
            }
            Effect::MeasurementDynamics {
                natural_frequency_hz,
                ..
            } => {
                let (fnat, _) = h.measurement_dynamics.expect("filter hidden");
                assert!(
                    rel(*natural_frequency_hz, fnat) <= 0.10,
                    "f_n {natural_frequency_hz} vs {fnat}\n{why}"
                );
            }
            Effect::ControlEffect { column, .. } => assert_eq!(column, "canard_deg", "{why}"),
            Effect::ConditionEffect { key, coding } => {
                assert_eq!(key, "config", "{why}");
                assert!(matches!(coding, ConditionCoding::Levels { .. }), "{why}");
            }
            other => panic!("unexpected finding {other:?}\n{why}"),
        }
    }
    if names.is_empty() {
        assert!(d.findings.is_empty(), "false alarm\n{why}");
    }
}

#[test]
fn clean_seed_1() {
    check(&[], 1);
}
#[test]
fn clean_seed_2() {
    check(&[], 2);
}
#[test]
fn separation_lag_seed_1() {
    check(&["separation_lag"], 1);
}
#[test]
fn separation_lag_seed_2() {
    check(&["separation_lag"], 2);
}
/// tau1 9.35 and tau2 1.01 c/V: the slow lag's state at the start of the 2.4 Hz records (104.17
/// samples a period) came out 0.01 off when the warm-up copied whole samples, and tau2 read
/// 1.34 (33 %); the warm-up now keeps the motion's phase.
#[test]
fn separation_lag_seed_7() {
    check(&["separation_lag"], 7);
}
#[test]
fn time_delay_seed_1() {
    check(&["time_delay"], 1);
}
#[test]
fn time_delay_seed_2() {
    check(&["time_delay"], 2);
}
#[test]
fn static_hysteresis_seed_1() {
    check(&["static_hysteresis"], 1);
}
#[test]
fn static_hysteresis_seed_2() {
    check(&["static_hysteresis"], 2);
}
#[test]
fn measurement_dynamics_seed_1() {
    check(&["measurement_dynamics"], 1);
}
#[test]
fn measurement_dynamics_seed_2() {
    check(&["measurement_dynamics"], 2);
}
#[test]
fn control_effect_seed_1() {
    check(&["control_effect"], 1);
}
#[test]
fn control_effect_seed_2() {
    check(&["control_effect"], 2);
}
#[test]
fn condition_effect_seed_1() {
    check(&["condition_effect"], 1);
}
#[test]
fn condition_effect_seed_2() {
    check(&["condition_effect"], 2);
}
#[test]
fn pair_lag_and_control_seed_3() {
    check(&["separation_lag", "control_effect"], 3);
}
#[test]
fn pair_delay_and_condition_seed_4() {
    check(&["time_delay", "condition_effect"], 4);
}

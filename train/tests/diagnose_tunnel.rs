//! The diagnosis against the project's virtual wind tunnel (`hialpha generate`): each effect
//! of the catalogue hidden alone at two seeds (a third seed each until 2026-12-21, dropped
//! for the test command's time budget; the foreign tunnel and the testbed cover every effect too) (parameters drawn by the tunnel across their
//! ranges), three pairs, and clean campaigns, coefficient cm. The diagnosis must name exactly the
//! hidden effects and recover their parameters: tau1 within 15 %, tau2 within 25 %, delay
//! within 15 %, hysteresis angles within 1.5 deg, balance frequency within 10 %, the right
//! column or condition; each finding's held-out gain >= 0.25; clean campaigns: no finding.

use hialpha_train::diagnose::structure::Effect;
use hialpha_train::diagnose::{diagnose, Diagnosis, Options};
use hialpha_train::generate::{generate, EffectSpec};
use serde_json::Value;

// These cases test what is named; the ceiling has its own suite (diagnose_ceiling.rs).
const NAMING: Options = Options {
    coefficient: None,
    max_findings: 5,
    ceiling: false,
};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn truth_param(truth: &Value, effect: &str, key: &str) -> f64 {
    truth["effects"]
        .as_array()
        .and_then(|a| a.iter().find(|e| e["effect"] == effect))
        .and_then(|e| e["parameters"][key].as_f64())
        .unwrap_or_else(|| panic!("truth.json has no {effect}.{key}: {truth}"))
}

fn summary(d: &Diagnosis) -> String {
    let mut s = format!(
        "baseline {:.5}, final {:.5}, noise {:.5}, unexplained {}\n",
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
    for (i, r) in d.rounds.iter().enumerate() {
        for c in r {
            s.push_str(&format!(
                "   round {i}: {} {:.5} step {:.3} {}/{} {}\n",
                c.effect,
                c.rmse_validation,
                c.step_gain,
                c.runs_improved,
                c.runs_worsened,
                c.significant
            ));
        }
    }
    s
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn check(names: &[&str], seed: u64) {
    let specs: Vec<EffectSpec> = names
        .iter()
        .map(|n| n.parse().expect("effect spec"))
        .collect();
    let g = generate(seed, &specs, &["cm".to_string()], None).expect("generate");
    let t = &g.truth_json;
    let d = diagnose(&g.campaign, &NAMING).expect("diagnosis");
    let why = format!("{names:?} seed {seed}\n{}", summary(&d));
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
                let (t1, t2) = (
                    truth_param(t, "separation_lag", "tau1"),
                    truth_param(t, "separation_lag", "tau2"),
                );
                assert!(rel(*tau1, t1) <= 0.15, "tau1 {tau1} vs {t1}\n{why}");
                assert!(rel(*tau2, t2) <= 0.25, "tau2 {tau2} vs {t2}\n{why}");
            }
            Effect::TimeDelay { delay_s } => {
                let d0 = truth_param(t, "time_delay", "delay_s");
                assert!(rel(*delay_s, d0) <= 0.15, "delay {delay_s} vs {d0}\n{why}");
            }
            Effect::StaticHysteresis {
                alpha_up_rad,
                alpha_down_rad,
                ..
            } => {
                let up = truth_param(t, "static_hysteresis", "alpha_up_deg");
                let down = truth_param(t, "static_hysteresis", "alpha_down_deg");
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
                let f0 = truth_param(t, "measurement_dynamics", "natural_frequency_hz");
                assert!(
                    rel(*natural_frequency_hz, f0) <= 0.10,
                    "f_n {natural_frequency_hz} vs {f0}\n{why}"
                );
            }
            Effect::ControlEffect { column, .. } => assert_eq!(column, "canard_deg", "{why}"),
            Effect::ConditionEffect { key, .. } => assert_eq!(key, "config", "{why}"),
            Effect::SecondOrderStall { tau, zeta, .. } => {
                // the tunnel's ONERA form runs in reduced time 2Vt/c: omega_n = sqrt_r there,
                // so 1/omega_n = 1 / (2 sqrt_r) in units of c/V
                let sr = truth_param(t, "second_order_stall", "sqrt_r");
                let z0 = truth_param(t, "second_order_stall", "damping_ratio");
                let tau0 = 1.0 / (2.0 * sr);
                assert!(rel(*tau, tau0) <= 0.15, "tau {tau} vs {tau0}\n{why}");
                assert!(rel(*zeta, z0) <= 0.25, "zeta {zeta} vs {z0}\n{why}");
            }
        }
    }
}

macro_rules! cases {
    ($($name:ident: [$($e:expr),*], $seed:expr;)*) => {
        $(#[test] fn $name() { check(&[$($e),*], $seed); })*
    };
}

cases! {
    clean_seed_1: [], 1;
    clean_seed_2: [], 2;
    separation_lag_seed_1: ["separation_lag"], 1;
    separation_lag_seed_2: ["separation_lag"], 2;
    time_delay_seed_1: ["time_delay"], 1;
    time_delay_seed_2: ["time_delay"], 2;
    static_hysteresis_seed_1: ["static_hysteresis"], 1;
    static_hysteresis_seed_2: ["static_hysteresis"], 2;
    measurement_dynamics_seed_1: ["measurement_dynamics"], 1;
    measurement_dynamics_seed_2: ["measurement_dynamics"], 2;
    control_effect_seed_1: ["control_effect"], 1;
    control_effect_seed_2: ["control_effect"], 2;
    condition_effect_seed_1: ["condition_effect"], 1;
    condition_effect_seed_2: ["condition_effect"], 2;
    second_order_stall_seed_1: ["second_order_stall"], 1;
    second_order_stall_seed_2: ["second_order_stall"], 2;
    pair_lag_control_seed_3: ["separation_lag", "control_effect"], 3;
    pair_delay_condition_seed_4: ["time_delay", "condition_effect"], 4;
}

// Hysteresis behind a balance filter: the switching angles are refitted once the filter is
// known (fitted before it, the lower switch lands degrees off), and runs in the band start on
// the branch their own first samples show.
#[test]
fn pair_hysteresis_filter_seed_5() {
    check(&["static_hysteresis", "measurement_dynamics"], 5);
}

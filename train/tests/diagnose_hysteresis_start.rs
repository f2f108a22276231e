//! Static hysteresis in campaigns whose runs start on either branch: built here, with a truth
//! and a test matrix of their own (not `hialpha generate`, not `diagnose::testbed`).
//!
//! Truth (lift-like `cl`, alpha in rad): attached branch `0.1 + 4.4 a`, separated branch
//! `0.55 + 2.9 a - 0.4 a^2` (the jump varies along the band), damping `-2.5 q_hat`, switch to
//! the separated branch at alpha_up rising, back at alpha_down falling, evaluated on 20
//! sub-steps a sample. Runs that start inside the band start on a stated branch, as a rig does
//! when it was pitched beyond alpha_up before recording (separated) or came from below
//! (attached); static runs go up then down, down then up, or start inside the band going
//! down; the sweep comes down from high alpha.
//!
//! The diagnosis must name exactly `static_hysteresis`, with both angles within 1.5 deg,
//! a held-out gain >= 0.25, and leave a held-out RMSE within 1.5 x the noise floor (the runs
//! inside the band on the branch the nearest-branch guess gets wrong must be followed too).
//! Without hysteresis (the same matrix, one branch) nothing may be found.

use hialpha_train::campaign::{Campaign, ConditionValue, Run, RunData, RunKind};
use hialpha_train::diagnose::structure::Effect;
use hialpha_train::diagnose::testbed::Rng;
use hialpha_train::diagnose::{diagnose, Diagnosis, Options};
use std::collections::BTreeMap;
use std::path::PathBuf;

// These cases test what is named; the ceiling has its own suite (diagnose_ceiling.rs).
const NAMING: Options = Options {
    coefficient: None,
    max_findings: 5,
    ceiling: false,
};

const DEG: f64 = std::f64::consts::PI / 180.0;
const CHORD_M: f64 = 0.25;

#[derive(Clone, Copy)]
struct Truth {
    /// (alpha_up_deg, alpha_down_deg), or none.
    hyst: Option<(f64, f64)>,
}

impl Truth {
    fn coefficient(&self, a_rad: f64, q_hat: f64, separated: bool) -> f64 {
        let c = if separated && self.hyst.is_some() {
            0.55 + 2.9 * a_rad - 0.4 * a_rad * a_rad
        } else {
            0.1 + 4.4 * a_rad
        };
        c - 2.5 * q_hat
    }
    fn branch(&self, a_deg: f64, separated: bool) -> bool {
        match self.hyst {
            Some((up, down)) => {
                if a_deg >= up {
                    true
                } else if a_deg <= down {
                    false
                } else {
                    separated
                }
            }
            None => false,
        }
    }
}

fn run(id: &str, kind: RunKind, t_s: Option<Vec<f64>>, alpha_deg: Vec<f64>, y: Vec<f64>) -> Run {
    let n = alpha_deg.len();
    let q_deg_s = match &t_s {
        Some(t) => hialpha_train::diagnose::prep::central_diff(t, &alpha_deg),
        None => vec![0.0; n],
    };
    let mut coefficients = BTreeMap::new();
    coefficients.insert("cl".to_string(), y);
    let mut conditions = BTreeMap::new();
    conditions.insert("rig".to_string(), ConditionValue::Text("pitch".into()));
    Run {
        id: id.to_string(),
        file: PathBuf::from(format!("{id}.csv")),
        kind,
        airspeed_m_s: Some(24.0),
        mean_deg: None,
        amplitude_deg: None,
        frequency_hz: None,
        conditions,
        data: RunData {
            t_s,
            alpha_deg,
            q_deg_s,
            q_measured: false,
            airspeed_m_s: vec![24.0; n],
            coefficients,
            ..RunData::default()
        },
    }
}

/// Static points in the given order, starting on `separated`.
fn static_run(id: &str, tr: &Truth, points: &[f64], separated: bool, rng: &mut Rng) -> Run {
    let mut sep = separated;
    let y = points
        .iter()
        .map(|&a| {
            sep = tr.branch(a, sep);
            tr.coefficient(a * DEG, 0.0, sep) + 0.003 * rng.normal()
        })
        .collect();
    run(id, RunKind::Static, None, points.to_vec(), y)
}

/// A dynamic run of alpha(t) (deg) and its rate (deg/s) over `dur` s at 100 Hz, starting on
/// `separated`.
fn dynamic_run(
    id: &str,
    kind: RunKind,
    tr: &Truth,
    motion: &dyn Fn(f64) -> (f64, f64),
    dur: f64,
    separated: bool,
    rng: &mut Rng,
) -> Run {
    let rate = 100.0;
    let n = (dur * rate) as usize;
    let sub = 20;
    let v = 24.0;
    let mut sep = tr.branch(motion(0.0).0, separated);
    let (mut t, mut a, mut y) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        let ti = i as f64 / rate;
        if i > 0 {
            for k in 1..=sub {
                let tt = ti - 1.0 / rate + k as f64 / (rate * sub as f64);
                sep = tr.branch(motion(tt).0, sep);
            }
        }
        let (al, ad) = motion(ti);
        let q_hat = ad * DEG * CHORD_M / (2.0 * v);
        t.push(ti);
        a.push((al * 200.0).round() / 200.0);
        y.push(tr.coefficient(al * DEG, q_hat, sep) + 0.005 * rng.normal());
    }
    let mut r = run(id, kind, Some(t), a, y);
    if kind == RunKind::Oscillation {
        // measured from the samples by the diagnosis; stated here as a campaign would
        r.mean_deg = Some(motion(0.0).0);
    }
    r
}

fn sine(mean: f64, amp: f64, f: f64) -> impl Fn(f64) -> (f64, f64) {
    let w = 2.0 * std::f64::consts::PI * f;
    move |t: f64| (mean + amp * (w * t).sin(), amp * w * (w * t).cos())
}

/// The campaign: `up`/`down` of the truth (none: no hysteresis), noise from `seed`.
fn campaign(hyst: Option<(f64, f64)>, seed: u64) -> Campaign {
    let tr = Truth { hyst };
    let mut rng = Rng::new(seed);
    let mut runs = Vec::new();
    // static: up then down (1.5-deg steps up, the points between them down), down then up,
    // and one that starts inside the band on the separated branch and goes down
    let up_pts: Vec<f64> = (0..=28).map(|i| -2.0 + 1.5 * i as f64).collect();
    let mut a = up_pts.clone();
    a.extend(up_pts.iter().rev().skip(1).map(|v| v + 0.75));
    runs.push(static_run("polar-updown", &tr, &a, false, &mut rng));
    let mut b: Vec<f64> = up_pts.iter().rev().map(|v| v + 0.4).collect();
    b.extend(up_pts.iter().skip(1).map(|v| v + 1.1));
    runs.push(static_run("polar-downup", &tr, &b, true, &mut rng));
    let c: Vec<f64> = (0..=16).map(|i| 22.0 - 1.25 * i as f64).collect();
    runs.push(static_run("polar-from-22-down", &tr, &c, true, &mut rng));
    // a sweep down from 40 deg to 0 and back up, 2.5 deg/s
    let sweep = |t: f64| {
        let s = 2.5 * t;
        if s <= 40.0 {
            (40.0 - s, -2.5)
        } else {
            (s - 40.0, 2.5)
        }
    };
    runs.push(dynamic_run(
        "sweep-from-40",
        RunKind::Sweep,
        &tr,
        &sweep,
        32.0,
        true,
        &mut rng,
    ));
    // small oscillations outside the band, for the damping
    for (k, m) in [4.0, 10.0, 30.0, 36.0].into_iter().enumerate() {
        for f in [0.7, 2.2] {
            let mo = sine(m, 1.8, f);
            runs.push(dynamic_run(
                &format!("sa{k}-{f}"),
                RunKind::Oscillation,
                &tr,
                &mo,
                4.0 / f,
                false,
                &mut rng,
            ));
        }
    }
    // small oscillations inside the band, on either branch (the pitch history before the
    // record decides): near the lower edge on the separated branch, near the upper edge on
    // the attached one, where the nearest branch is the other
    for (m, sep) in [(18.0, true), (18.3, false), (21.8, false), (21.5, true)] {
        for f in [0.5, 1.2, 2.5] {
            let mo = sine(m, 1.6, f);
            runs.push(dynamic_run(
                &format!("band-{m}-{f}-{}", if sep { "sep" } else { "att" }),
                RunKind::Oscillation,
                &tr,
                &mo,
                (4.0 / f).max(3.0),
                sep,
                &mut rng,
            ));
        }
    }
    // large oscillations across the band, starting at the mean on either branch
    for (i, f) in [0.3, 0.6, 1.0, 1.5, 2.0, 2.6].into_iter().enumerate() {
        let mo = sine(20.0, 14.0, f);
        runs.push(dynamic_run(
            &format!("la-{f}"),
            RunKind::Oscillation,
            &tr,
            &mo,
            (3.0 / f).max(3.0),
            i % 2 == 0,
            &mut rng,
        ));
    }
    Campaign {
        name: format!("hysteresis start test {seed}"),
        description: Some("runs starting on either hysteresis branch".into()),
        reference_length_m: CHORD_M,
        coefficients: vec!["cl".into()],
        runs,
        root: PathBuf::from("."),
        data_hash: format!("hysteresis-start-{seed}"),
    }
}

fn summary(d: &Diagnosis) -> String {
    let mut s = format!(
        "baseline {:.4}, final {:.4}, noise {:.4}\n",
        d.baseline_scored.rmse_validation, d.final_scored.rmse_validation, d.noise_rms_validation
    );
    for f in &d.findings {
        s.push_str(&format!(
            "  finding {} {:?} gain {:.3}\n",
            f.effect.name(),
            f.effect.nonlinear(),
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

fn check(up: f64, down: f64, seed: u64) {
    let c = campaign(Some((up, down)), seed);
    let d = diagnose(&c, &NAMING).expect("diagnosis");
    let why = format!("truth up {up} down {down} seed {seed}\n{}", summary(&d));
    let names: Vec<&str> = d.findings.iter().map(|f| f.effect.name()).collect();
    assert_eq!(names, ["static_hysteresis"], "{why}");
    let f = &d.findings[0];
    let gain = 1.0 - f.rmse_after / f.rmse_before;
    assert!(gain >= 0.25, "gain {gain:.3}\n{why}");
    let Effect::StaticHysteresis {
        alpha_up_rad,
        alpha_down_rad,
        ..
    } = &f.effect
    else {
        panic!("{why}")
    };
    assert!((alpha_up_rad / DEG - up).abs() <= 1.5, "{why}");
    assert!((alpha_down_rad / DEG - down).abs() <= 1.5, "{why}");
    assert!(
        d.final_scored.rmse_validation <= 1.5 * d.noise_rms_validation,
        "held-out RMSE {:.4} above 1.5 x noise {:.4}\n{why}",
        d.final_scored.rmse_validation,
        d.noise_rms_validation
    );
}

#[test]
fn runs_starting_on_either_branch_seed_1() {
    check(24.5, 15.5, 1);
}

#[test]
fn runs_starting_on_either_branch_seed_2() {
    check(25.0, 16.2, 2);
}

/// The same matrix without hysteresis: the per-run initial branch must not make a finding.
#[test]
fn no_hysteresis_no_finding() {
    let c = campaign(None, 3);
    let d = diagnose(&c, &NAMING).expect("diagnosis");
    assert!(d.findings.is_empty(), "false alarm\n{}", summary(&d));
}

//! A second, independent virtual tunnel used by the diagnosis tests and benchmark.
//!
//! It is not `hialpha generate`: its truth model, test matrix, run naming and sampling differ
//! on purpose, so that the diagnosis is checked against a layout it was not written for (the
//! issue asks that nothing depend on how the project's own generator lays out its runs).
//!
//! Truth (pitch plane, lift-like coefficient `cl`, alpha in rad):
//! `C = x C_att(a) + (1 - x) C_sep(a) + C_q q_hat` with `C_att = 5 a`,
//! `C_sep = sin(2a) + 0.3`, `C_q = -3`, and a separation point whose steady value is a cos^2
//! ramp from 1 at 12 deg to 0 at 24 deg (not the logistic the diagnosis fits). Hidden effects:
//! Goman-Khrabrov lag of x (tau1, tau2 in c/V), a pure delay of the whole response, a
//! two-branch static hysteresis (branches +-H about the curve, switched at alpha_up rising and
//! alpha_down falling), a second-order balance filter, a canard increment
//! `0.012 (1 - a/1.2)` per deg of `canard_deg`, and a condition `config = B` increment
//! `0.06 + 0.15 a`. Motions start in periodic steady state before the record begins.
//! Noise: Gaussian, a different level for each kind of experiment.

use crate::campaign::{Campaign, ConditionValue, Run, RunData, RunKind};
use std::collections::BTreeMap;
use std::path::PathBuf;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The hidden effects and their true parameters.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Hidden {
    /// (tau1, tau2) in c/V.
    pub separation_lag: Option<(f64, f64)>,
    /// Delay (s).
    pub time_delay_s: Option<f64>,
    /// (alpha_up_deg, alpha_down_deg, half jump H).
    pub static_hysteresis: Option<(f64, f64, f64)>,
    /// (natural frequency Hz, damping ratio).
    pub measurement_dynamics: Option<(f64, f64)>,
    /// Canard increment present.
    pub control_effect: bool,
    /// `config` condition increment present.
    pub condition_effect: bool,
}

/// Deterministic generator (SplitMix64) with Gaussian draws (Box-Muller).
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// Seeded.
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(1e-300);
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

impl Hidden {
    /// Draws the parameters of the named effects from `seed` across their ranges.
    pub fn draw(names: &[&str], seed: u64) -> Hidden {
        let mut r = Rng::new(seed.wrapping_mul(7919).wrapping_add(17));
        let mut h = Hidden::default();
        for n in names {
            match *n {
                "separation_lag" => {
                    h.separation_lag = Some((r.range(3.0, 12.0), r.range(1.0, 5.0)))
                }
                "time_delay" => h.time_delay_s = Some(r.range(0.02, 0.07)),
                "static_hysteresis" => {
                    let down = r.range(14.0, 18.0);
                    h.static_hysteresis =
                        Some((down + r.range(4.0, 8.0), down, r.range(0.08, 0.15)));
                }
                "measurement_dynamics" => {
                    h.measurement_dynamics = Some((r.range(6.0, 14.0), r.range(0.2, 0.5)))
                }
                "control_effect" => h.control_effect = true,
                "condition_effect" => h.condition_effect = true,
                other => panic!("testbed: no effect {other}"),
            }
        }
        h
    }
}

fn x0_truth(a: f64) -> f64 {
    let (a1, a2) = (12.0 * DEG, 24.0 * DEG);
    if a <= a1 {
        1.0
    } else if a >= a2 {
        0.0
    } else {
        let c = (0.5 * std::f64::consts::PI * (a - a1) / (a2 - a1)).cos();
        c * c
    }
}

fn c_att(a: f64) -> f64 {
    5.0 * a
}
fn c_sep(a: f64) -> f64 {
    (2.0 * a).sin() + 0.3
}

struct Plan {
    id: String,
    kind: RunKind,
    airspeed: f64,
    mean_deg: f64,
    amp_deg: f64,
    f_hz: f64,
    canard_deg: f64,
    config: &'static str,
    noise: f64,
}

/// Builds the campaign with `hidden` effects; the noise and the draws follow `seed`.
pub fn campaign(hidden: &Hidden, seed: u64) -> Campaign {
    campaign_sampled(hidden, seed, 1)
}

/// [`campaign`] with `density` times the samples in every run: the oscillations sampled
/// `density` times as fast over the same cycles, the polars in steps of `1 / density` deg. For
/// measuring how the diagnosis's cost grows with the samples per run; `density` 1 is
/// [`campaign`], bit for bit.
pub fn campaign_sampled(hidden: &Hidden, seed: u64, density: usize) -> Campaign {
    assert!(density >= 1, "testbed: density {density} < 1");
    let chord = 0.3;
    let mut plans = Vec::new();
    for (cfg, canard) in [("A", 0.0), ("B", 0.0)] {
        plans.push(Plan {
            id: format!("polar-{cfg}"),
            kind: RunKind::Static,
            airspeed: 30.0,
            mean_deg: 0.0,
            amp_deg: 0.0,
            f_hz: 0.0,
            canard_deg: canard,
            config: cfg,
            noise: 0.003,
        });
    }
    for &m in &[4.0, 14.0, 26.0] {
        for &f in &[0.6, 1.8] {
            plans.push(Plan {
                id: format!("small-m{m}-f{f}"),
                kind: RunKind::Oscillation,
                airspeed: 30.0,
                mean_deg: m,
                amp_deg: 3.0,
                f_hz: f,
                canard_deg: 0.0,
                config: "A",
                noise: 0.005,
            });
        }
    }
    let mut idx = 0;
    for &v in &[25.0, 40.0] {
        for &f in &[0.1, 0.4, 0.8, 1.6, 2.4] {
            for cfg in ["A", "B"] {
                let canard = [-6.0, 0.0, 6.0][idx % 3];
                idx += 1;
                plans.push(Plan {
                    id: format!("large-v{v}-f{f}-{cfg}"),
                    kind: RunKind::Oscillation,
                    airspeed: v,
                    mean_deg: 20.0,
                    amp_deg: 15.0,
                    f_hz: f,
                    canard_deg: canard,
                    config: cfg,
                    noise: 0.01,
                });
            }
        }
    }
    let mut rng = Rng::new(seed);
    let runs = plans
        .iter()
        .map(|p| simulate(p, hidden, chord, density, &mut rng))
        .collect();
    Campaign {
        name: format!("testbed seed {seed}"),
        description: Some("diagnosis testbed (independent of hialpha generate)".into()),
        reference_length_m: chord,
        coefficients: vec!["cl".into()],
        runs,
        root: PathBuf::from("."),
        data_hash: format!("testbed-{seed}"),
    }
}

/// The truth aerodynamic response at one instant, given the separation state and the branch.
fn truth_aero(
    h: &Hidden,
    a: f64,
    q_hat: f64,
    x: f64,
    branch: f64,
    canard_deg: f64,
    config: &str,
) -> f64 {
    let mut c = x * c_att(a) + (1.0 - x) * c_sep(a) - 3.0 * q_hat;
    if let Some((_, _, hh)) = h.static_hysteresis {
        c += hh * (1.0 - 2.0 * branch);
    }
    if h.control_effect {
        c += 0.012 * (1.0 - a / 1.2) * canard_deg;
    }
    if h.condition_effect && config == "B" {
        c += 0.06 + 0.15 * a;
    }
    c
}

fn simulate(p: &Plan, h: &Hidden, chord: f64, density: usize, rng: &mut Rng) -> Run {
    let mut conditions = BTreeMap::new();
    conditions.insert(
        "config".to_string(),
        ConditionValue::Text(p.config.to_string()),
    );
    let (t_s, alpha_deg, y) = if p.kind == RunKind::Static {
        // Up from -2 to 36 deg in 1-deg steps (at density 1) and back down.
        let k = density as i32;
        let step = |v: i32| v as f64 / density as f64;
        let mut a: Vec<f64> = (-2 * k..=36 * k).map(step).collect();
        let down: Vec<f64> = (-2 * k..36 * k).rev().map(step).collect();
        a.extend(down);
        let mut branch = 0.0;
        let y: Vec<f64> = a
            .iter()
            .map(|&ad| {
                if let Some((up, dn, _)) = h.static_hysteresis {
                    if ad >= up {
                        branch = 1.0;
                    } else if ad <= dn {
                        branch = 0.0;
                    }
                }
                let ar = ad * DEG;
                truth_aero(h, ar, 0.0, x0_truth(ar), branch, p.canard_deg, p.config)
                    + p.noise * rng.normal()
            })
            .collect();
        (None, a, y)
    } else {
        let cycles = if p.f_hz < 0.3 { 2.0 } else { 4.0 };
        let dur = cycles / p.f_hz;
        let dens = density as f64;
        let rate = (1200.0 * dens / dur).clamp(50.0 * dens, 250.0 * dens);
        let n = (dur * rate) as usize;
        let dt = 1.0 / rate;
        let w = 2.0 * std::f64::consts::PI * p.f_hz;
        let (m, am) = (p.mean_deg * DEG, p.amp_deg * DEG);
        let alpha = |t: f64| m + am * (w * t).sin();
        let adot = |t: f64| am * w * (w * t).cos();
        let cv = chord / p.airspeed;
        // Integrate the truth with 20 substeps a sample (RK4 for the lag), starting two cycles
        // before the record so that it is in periodic steady state.
        let sub = 20;
        let h_sub = dt / sub as f64;
        let t_start = -2.0 / p.f_hz;
        let steps_pre = ((-t_start) / h_sub).round() as usize;
        let mut t = t_start;
        let mut x = x0_truth(alpha(t));
        let mut branch =
            if alpha(t) > 0.5 * (h.static_hysteresis.map_or(0.0, |v| (v.0 + v.1) * DEG)) {
                1.0
            } else {
                0.0
            };
        // Filter state on the aerodynamic output.
        let mut fy = f64::NAN;
        let mut fyd = 0.0;
        let mut out_t = Vec::with_capacity(n);
        let mut out_a = Vec::with_capacity(n);
        let mut out_y = Vec::with_capacity(n);
        let total = steps_pre + n * sub;
        let aero_at = |t: f64, x: f64, br: f64| {
            truth_aero(
                h,
                alpha(t),
                0.5 * adot(t) * cv,
                x,
                br,
                p.canard_deg,
                p.config,
            )
        };
        let lag_rhs = |t: f64, x: f64| -> f64 {
            match h.separation_lag {
                Some((t1, t2)) => (x0_truth(alpha(t) - t2 * cv * adot(t)) - x) / (t1 * cv),
                None => 0.0,
            }
        };
        for step in 0..=total {
            if step > 0 {
                if h.separation_lag.is_some() {
                    let k1 = lag_rhs(t, x);
                    let k2 = lag_rhs(t + 0.5 * h_sub, x + 0.5 * h_sub * k1);
                    let k3 = lag_rhs(t + 0.5 * h_sub, x + 0.5 * h_sub * k2);
                    let k4 = lag_rhs(t + h_sub, x + h_sub * k3);
                    x += h_sub / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                }
                t += h_sub;
                if h.separation_lag.is_none() {
                    x = x0_truth(alpha(t));
                }
                if let Some((up, dn, _)) = h.static_hysteresis {
                    let ad = alpha(t) / DEG;
                    if ad >= up {
                        branch = 1.0;
                    } else if ad <= dn {
                        branch = 0.0;
                    }
                }
            }
            // Delay: the aerodynamic response of (t - d), evaluated on the exact motion with the
            // lag state frozen (the delay cases hide no lag).
            let c_aero = match h.time_delay_s {
                Some(d) => aero_at(
                    t - d,
                    if h.separation_lag.is_some() {
                        x
                    } else {
                        x0_truth(alpha(t - d))
                    },
                    branch,
                ),
                None => aero_at(t, x, branch),
            };
            let c_meas = match h.measurement_dynamics {
                Some((fnat, z)) => {
                    if fy.is_nan() {
                        fy = c_aero;
                    }
                    let wn = 2.0 * std::f64::consts::PI * fnat;
                    // Semi-implicit Euler on the fine substeps (stable for wn h << 1).
                    fyd += h_sub * (wn * wn * (c_aero - fy) - 2.0 * z * wn * fyd);
                    fy += h_sub * fyd;
                    fy
                }
                None => c_aero,
            };
            if step >= steps_pre && (step - steps_pre) % sub == 0 && out_t.len() < n {
                let tr = (step - steps_pre) as f64 * h_sub;
                out_t.push(tr);
                out_a.push(alpha(t) / DEG);
                out_y.push(c_meas);
            }
        }
        for v in out_y.iter_mut() {
            *v += p.noise * rng.normal();
        }
        // The angle sensor resolves 0.01 deg.
        for a in out_a.iter_mut() {
            *a = (*a * 100.0).round() / 100.0;
        }
        (Some(out_t), out_a, out_y)
    };
    let n = alpha_deg.len();
    let q_deg_s = match &t_s {
        Some(t) => crate::diagnose::prep::central_diff(t, &alpha_deg),
        None => vec![0.0; n],
    };
    let mut coefficients = BTreeMap::new();
    coefficients.insert("cl".to_string(), y);
    let mut controls_deg = BTreeMap::new();
    controls_deg.insert("canard_deg".to_string(), vec![p.canard_deg; n]);
    Run {
        id: p.id.clone(),
        file: PathBuf::from(format!("{}.csv", p.id)),
        kind: p.kind,
        airspeed_m_s: Some(p.airspeed),
        mean_deg: (p.kind == RunKind::Oscillation).then_some(p.mean_deg),
        amplitude_deg: (p.kind == RunKind::Oscillation).then_some(p.amp_deg),
        frequency_hz: (p.kind == RunKind::Oscillation).then_some(p.f_hz),
        conditions,
        data: RunData {
            t_s,
            alpha_deg,
            q_deg_s,
            q_measured: false,
            airspeed_m_s: vec![p.airspeed; n],
            beta_deg: None,
            controls_deg,
            coefficients,
            extra: BTreeMap::new(),
            ..RunData::default()
        },
    }
}

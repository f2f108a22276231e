//! The lab's truth: separation point, aerodynamic tables, the hidden effects, and the
//! noiseless measured response along a run.
//!
//! C = x C_att(a) + (1 - x) C_sep(a) + C_q(a) q_hat + k_c canard_deg x, with x the attached
//! fraction (Goman-Khrabrov: tau1 c/V dx/dt + x = x0(a - tau2 (c/V) da/dt)); the measured
//! value is C delayed and seen through the balance.

use super::matrix::{Kind, RunPlan, CHORD_M};

const DEG: f64 = std::f64::consts::PI / 180.0;
const TWO_PI: f64 = 2.0 * std::f64::consts::PI;
/// Integration step of the truth (s): 20 steps a sample, 1/9 of the shortest c/V time.
const H_FINE: f64 = 5.0e-4;

/// The hidden effects and their true parameters.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Hidden {
    /// (tau1, tau2) in c/V.
    pub lag: Option<(f64, f64)>,
    /// Pure delay of the measured response (s).
    pub delay_s: Option<f64>,
    /// (alpha_up deg, alpha_down deg, shoulder shift deg): the attached branch has its shoulder
    /// moved up by the shift, the separated branch down by it.
    pub hysteresis: Option<(f64, f64, f64)>,
    /// Balance mode (natural frequency Hz, damping ratio).
    pub balance: Option<(f64, f64)>,
    /// Canard effectiveness at full attachment (cm per deg).
    pub canard: Option<f64>,
    /// Stall-angle shift of `config = "B"` (deg).
    pub config_shift: Option<f64>,
    /// The shoulder moved (deg) and stretched about its 17 deg centre: not a hidden effect,
    /// a nuisance direction of the validity rule (any lag model must estimate x0 too).
    pub shoulder_moved: Option<(f64, f64)>,
    /// The attached-minus-separated difference C_att - C_sep scaled by 1 + s h(alpha), h a
    /// hat of half-width [`BUMP_HALF_DEG`] about the given angle: (centre deg, s). Not a hidden
    /// effect, a nuisance direction of the validity rule: a campaign holds the static polars,
    /// not C_att and C_sep apart, so any lag model must estimate that difference too.
    pub increment_bump: Option<(f64, f64)>,
    /// The canard's effectiveness scaled by 1 + s h(alpha), h as for
    /// [`Hidden::increment_bump`]: (centre deg, s). Not a hidden effect, a nuisance direction
    /// of the validity rule: a diagnosis estimates a control's effectiveness as a function of
    /// alpha, not as one number times the attached fraction.
    pub canard_bump: Option<(f64, f64)>,
}

/// Half-width (deg) of an [`Hidden::increment_bump`]: a diagnosis's table spacing.
pub const BUMP_HALF_DEG: f64 = 2.5;

/// The effects of the catalogue this lab hides, in report.json's names.
pub const EFFECTS: [&str; 6] = [
    "separation_lag",
    "time_delay",
    "static_hysteresis",
    "measurement_dynamics",
    "control_effect",
    "condition_effect",
];

impl Hidden {
    /// The same truth without effect `name`.
    pub fn without(&self, name: &str) -> Hidden {
        let mut h = self.clone();
        match name {
            "separation_lag" => h.lag = None,
            "time_delay" => h.delay_s = None,
            "static_hysteresis" => h.hysteresis = None,
            "measurement_dynamics" => h.balance = None,
            "control_effect" => h.canard = None,
            "condition_effect" => h.config_shift = None,
            other => panic!("lab4: no effect {other}"),
        }
        h
    }
}

/// Steady attached fraction: a monotone piecewise-cubic (Hermite) shoulder through
/// (9 deg, 1), (17 deg, 0.5) with slope -0.055 /deg, (29 deg, 0), flat at both ends;
/// asymmetric (steeper below 17 deg than above), so neither a logistic nor a tanh.
pub fn shoulder(a_deg: f64) -> f64 {
    const K: [(f64, f64, f64); 3] = [(9.0, 1.0, 0.0), (17.0, 0.5, -0.055), (29.0, 0.0, 0.0)];
    if a_deg <= K[0].0 {
        return 1.0;
    }
    if a_deg >= K[2].0 {
        return 0.0;
    }
    let (k0, k1) = if a_deg <= K[1].0 {
        (K[0], K[1])
    } else {
        (K[1], K[2])
    };
    let h = k1.0 - k0.0;
    let u = (a_deg - k0.0) / h;
    let (u2, u3) = (u * u, u * u * u);
    (2.0 * u3 - 3.0 * u2 + 1.0) * k0.1
        + (u3 - 2.0 * u2 + u) * h * k0.2
        + (-2.0 * u3 + 3.0 * u2) * k1.1
        + (u3 - u2) * h * k1.2
}

/// The flow's target attached fraction at `a_deg` for the run's configuration and the
/// hysteresis branch.
fn target(h: &Hidden, a_deg: f64, config_b: bool, separated: bool) -> f64 {
    let mut shift = 0.0;
    if let (Some(d), true) = (h.config_shift, config_b) {
        shift += d;
    }
    if let Some((_, _, s)) = h.hysteresis {
        shift += if separated { -s } else { s };
    }
    match h.shoulder_moved {
        Some((c, w)) => shoulder(17.0 + (a_deg - shift - 17.0 - c) / w),
        None => shoulder(a_deg - shift),
    }
}

/// Which hysteresis branch after alpha reaches `a_deg`.
fn branch(h: &Hidden, a_deg: f64, separated: bool) -> bool {
    match h.hysteresis {
        Some((up, _, _)) if a_deg >= up => true,
        Some((_, down, _)) if a_deg <= down => false,
        _ => separated,
    }
}

/// (cm, cl) for attached fraction x at alpha a (rad), reduced pitch rate q_hat, canard (deg).
pub fn aero(h: &Hidden, a: f64, q_hat: f64, x: f64, canard_deg: f64) -> [f64; 2] {
    let sep = 1.0 - shoulder(a / DEG);
    let cm_att = 0.02 - 0.42 * a;
    let cm_sep = -0.07 - 0.52 * a - 0.25 * a * a;
    let cl_att = 0.05 + 4.4 * a;
    let cl_sep = 0.1 + 1.05 * (2.0 * a).sin();
    let (mut cm, mut cl) = match h.increment_bump {
        // (without a bump, in the form that wrote every committed case)
        None => (
            x * cm_att + (1.0 - x) * cm_sep + (-4.5 + 2.0 * sep) * q_hat,
            x * cl_att + (1.0 - x) * cl_sep + (3.2 - 1.5 * sep) * q_hat,
        ),
        Some((c, s)) => {
            let b = 1.0 + s * (1.0 - ((a / DEG - c) / BUMP_HALF_DEG).abs()).max(0.0);
            (
                cm_sep + b * x * (cm_att - cm_sep) + (-4.5 + 2.0 * sep) * q_hat,
                cl_sep + b * x * (cl_att - cl_sep) + (3.2 - 1.5 * sep) * q_hat,
            )
        }
    };
    if let Some(k) = h.canard {
        let k = match h.canard_bump {
            None => k,
            Some((c, s)) => k * (1.0 + s * (1.0 - ((a / DEG - c) / BUMP_HALF_DEG).abs()).max(0.0)),
        };
        cm += k * canard_deg * x;
        cl += 1.5 * k * canard_deg * x;
    }
    [cm, cl]
}

/// The noiseless measured (cm, cl) of run `p` at `times` (s).
pub fn measured(p: &RunPlan, h: &Hidden, times: &[f64]) -> Vec<[f64; 2]> {
    let config_b = p.config == "B";
    if p.kind == Kind::Static {
        let mut separated = false;
        return p
            .points
            .iter()
            .map(|&ad| {
                separated = branch(h, ad, separated);
                let x = target(h, ad, config_b, separated);
                aero(h, ad * DEG, 0.0, x, p.canard.base_deg)
            })
            .collect();
    }
    let cv = CHORD_M / p.airspeed;
    let delay = h.delay_s.unwrap_or(0.0);
    let t_pre = match p.motion.period() {
        Some(per) => -(3.0 * per).max(1.0) - delay,
        None => -0.5 - delay,
    };
    let t_end = times.last().copied().unwrap_or(0.0);
    let n_fine = ((t_end - t_pre) / H_FINE).ceil() as usize + 2;
    let q_hat = |adot: f64| 0.5 * adot * cv;
    let load = |t: f64, x: f64| {
        let (a, adot) = p.motion.at(t);
        aero(h, a, q_hat(adot), x, p.canard.at(t))
    };
    // State: x, then for each coefficient the balance output and its rate.
    let (a0, _) = p.motion.at(t_pre);
    let mut separated = branch(h, a0 / DEG, false);
    let x_start = target(h, a0 / DEG, config_b, separated);
    let c_start = load(t_pre, x_start);
    let mut s = [x_start, c_start[0], 0.0, c_start[1], 0.0];
    let deriv = |t: f64, s: &[f64; 5], separated: bool| -> [f64; 5] {
        let (a, adot) = p.motion.at(t);
        let mut d = [0.0; 5];
        let x = match h.lag {
            Some((t1, t2)) => {
                let lagged = target(h, (a - t2 * cv * adot) / DEG, config_b, separated);
                d[0] = (lagged - s[0]) / (t1 * cv);
                s[0]
            }
            None => target(h, a / DEG, config_b, separated),
        };
        if let Some((fnat, z)) = h.balance {
            let c = load(t, x);
            let w = TWO_PI * fnat;
            for (k, ck) in c.iter().enumerate() {
                let (y, yd) = (s[1 + 2 * k], s[2 + 2 * k]);
                d[1 + 2 * k] = yd;
                d[2 + 2 * k] = w * w * (ck - y) - 2.0 * z * w * yd;
            }
        }
        d
    };
    let output = |t: f64, s: &[f64; 5], separated: bool| -> [f64; 2] {
        if h.balance.is_some() {
            return [s[1], s[3]];
        }
        let x = match h.lag {
            Some(_) => s[0],
            None => target(h, p.motion.at(t).0 / DEG, config_b, separated),
        };
        load(t, x)
    };
    let mut fine = Vec::with_capacity(n_fine);
    let mut t = t_pre;
    fine.push(output(t, &s, separated));
    let add = |s: &[f64; 5], k: &[f64; 5], f: f64| {
        let mut o = *s;
        for i in 0..5 {
            o[i] += f * k[i];
        }
        o
    };
    for _ in 1..n_fine {
        let k1 = deriv(t, &s, separated);
        let k2 = deriv(t + 0.5 * H_FINE, &add(&s, &k1, 0.5 * H_FINE), separated);
        let k3 = deriv(t + 0.5 * H_FINE, &add(&s, &k2, 0.5 * H_FINE), separated);
        let k4 = deriv(t + H_FINE, &add(&s, &k3, H_FINE), separated);
        for i in 0..5 {
            s[i] += H_FINE / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += H_FINE;
        separated = branch(h, p.motion.at(t).0 / DEG, separated);
        fine.push(output(t, &s, separated));
    }
    times
        .iter()
        .map(|&ti| {
            let u = ((ti - delay - t_pre) / H_FINE).max(0.0);
            let j = (u.floor() as usize).min(fine.len() - 2);
            let f = (u - j as f64).clamp(0.0, 1.0);
            [
                fine[j][0] * (1.0 - f) + fine[j + 1][0] * f,
                fine[j][1] * (1.0 - f) + fine[j + 1][1] * f,
            ]
        })
        .collect()
}

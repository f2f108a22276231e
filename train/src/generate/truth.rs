//! The virtual wind tunnel's truth: the aerodynamics of a canard configuration at high angles
//! of attack, after Ignatyev & Khrabrov's TsAGI TCR model (reference area S = 0.3056 m^2, span
//! b = 1.12 m; the seed breaks off before it gives the chord, so the reference length is the
//! geometric mean chord c = S/b = 0.2729 m).
//!
//! Flow state x in [0, 1] (1 attached, 0 separated), shared by every coefficient. For each
//! coefficient j, with alpha in rad:
//!
//! ```text
//! C_j = A_j(alpha) x + S_j(alpha) (1 - x) + Cq_j(alpha) q_hat + control + condition
//! A_j(alpha) = a0 + a1 alpha + a2 alpha^2            (attached branch)
//! S_j(alpha) = s0 + s1 alpha + s2 sin 2alpha + s3 sin^2 alpha   (separated branch)
//! Cq_j(alpha) = q_sep + (q_att - q_sep) x0(alpha),    q_hat = q c / 2V
//! x0(alpha) = 1 / (1 + exp((alpha - alpha_star) / width))
//! ```
//!
//! The static pitching moment breaks nose-up where the wing behind the canard stalls
//! (S_cm > A_cm above alpha_star), lift drops from the attached line to a flat-plate-like
//! curve, drag rises. Without effects x = x0(alpha): the quasi-steady model
//! C = C_st(alpha) + Cq(alpha) q_hat explains the data exactly (up to noise).
//!
//! Effects (the diagnosis catalogue, ../shared/diagnosis-report.md):
//! - `separation_lag`: tau1 dx/dt + x = x0(alpha - tau2 dalpha/dt), tau in c/V (Goman-Khrabrov).
//! - `time_delay`: the aerodynamic response is that of the motion delay_s earlier.
//! - `static_hysteresis`: x jumps 1 -> 0 when alpha rises through alpha_up, 0 -> 1 when it falls
//!   through alpha_down (x0 replaced by the branch).
//! - `measurement_dynamics`: the balance reads y with y'' + 2 zeta w y' + w^2 y = w^2 C.
//! - `control_effect`: a canard deflection delta (column `canard_deg`) adds
//!   d_j delta (0.4 + 0.6 x).
//! - `condition_effect`: runs with condition `config = "B"` add g_j (0.2 + 0.8 (1 - x)).
//! - `second_order_stall` (ONERA type): the stall increment dC = A - C_static goes through
//!   C2'' + a C2' + r C2 = -r dC in reduced time s = 2Vt/c, C = A + C2 (+ the other terms).

use serde::Serialize;

/// Geometric mean chord of the TCR model (m): S / b = 0.3056 / 1.12, rounded to 0.1 mm.
pub const TCR_CHORD_M: f64 = 0.2729;

/// One coefficient's shape.
#[derive(Debug, Clone, Serialize)]
pub struct CoefficientShape {
    /// Column name (`cm`, `cl`, `cd`).
    pub name: String,
    /// Attached branch a0, a1 (/rad), a2 (/rad^2).
    pub attached: [f64; 3],
    /// Separated branch s0, s1 (/rad), s2 (x sin 2alpha), s3 (x sin^2 alpha).
    pub separated: [f64; 4],
    /// Damping derivative with attached flow (per unit q_hat).
    pub cq_attached: f64,
    /// Damping derivative with separated flow.
    pub cq_separated: f64,
    /// Canard increment per rad of deflection (used with `control_effect`).
    pub control_per_rad: f64,
    /// Increment of configuration B (used with `condition_effect`).
    pub condition_delta: f64,
    /// Noise scale relative to the pitching moment's noise figures.
    pub noise_scale: f64,
}

impl CoefficientShape {
    /// Attached branch A(alpha).
    pub fn attached_at(&self, a: f64) -> f64 {
        self.attached[0] + self.attached[1] * a + self.attached[2] * a * a
    }
    /// Separated branch S(alpha).
    pub fn separated_at(&self, a: f64) -> f64 {
        let s = libm::sin(a);
        self.separated[0]
            + self.separated[1] * a
            + self.separated[2] * libm::sin(2.0 * a)
            + self.separated[3] * s * s
    }
}

/// The nominal shapes, before the seed's jitter.
pub fn nominal_shape(name: &str) -> Option<CoefficientShape> {
    let s = |attached,
             separated,
             cq_attached,
             cq_separated,
             control_per_rad,
             condition_delta,
             noise_scale| {
        CoefficientShape {
            name: name.to_string(),
            attached,
            separated,
            cq_attached,
            cq_separated,
            control_per_rad,
            condition_delta,
            noise_scale,
        }
    };
    match name {
        "cm" => Some(s(
            [0.04, -0.55, 0.0],
            [0.02, -0.32, 0.0, 0.0],
            -3.0,
            -1.0,
            0.45,
            0.045,
            1.0,
        )),
        "cl" => Some(s(
            [0.05, 3.4, 0.0],
            [0.0, 0.0, 1.25, 0.0],
            3.0,
            1.5,
            0.8,
            -0.18,
            5.0,
        )),
        "cd" => Some(s(
            [0.02, 0.0, 1.0],
            [0.03, 0.0, 0.0, 1.5],
            0.0,
            0.0,
            0.1,
            0.035,
            2.0,
        )),
        _ => None,
    }
}

/// Parameters of every effect that is switched on (None: off).
#[derive(Debug, Clone, Default, Serialize)]
pub struct EffectParams {
    /// (tau1, tau2) in c/V.
    pub separation_lag: Option<(f64, f64)>,
    /// Pure delay (s).
    pub time_delay_s: Option<f64>,
    /// (alpha_up_deg, alpha_down_deg).
    pub static_hysteresis: Option<(f64, f64)>,
    /// (natural_frequency_hz, damping_ratio).
    pub measurement_dynamics: Option<(f64, f64)>,
    /// The canard deflection matters.
    pub control_effect: bool,
    /// Condition `config` matters.
    pub condition_effect: bool,
    /// ONERA second-order stall (a, r) in reduced time 2Vt/c.
    pub second_order_stall: Option<(f64, f64)>,
}

/// The truth model: shapes, flow-state sigmoid, effects.
#[derive(Debug, Clone, Serialize)]
pub struct Truth {
    /// Reference length c (m).
    pub reference_length_m: f64,
    /// alpha where x0 = 0.5 (deg).
    pub alpha_star_deg: f64,
    /// Sigmoid width (deg).
    pub width_deg: f64,
    /// Coefficient shapes, in the campaign's column order.
    pub shapes: Vec<CoefficientShape>,
    /// Effects.
    pub effects: EffectParams,
}

/// The motion a run follows: alpha (deg) and its rate (deg/s) at time t (s).
#[derive(Debug, Clone, Copy)]
pub enum Motion {
    /// alpha = mean + amplitude sin(2 pi f t), for every t (also before 0: the pre-roll).
    Sine {
        /// deg
        mean: f64,
        /// deg
        amplitude: f64,
        /// Hz
        frequency_hz: f64,
    },
    /// Slow ramp lo -> hi -> lo at `rate` deg/s; held at lo before t = 0.
    Triangle {
        /// deg
        lo: f64,
        /// deg
        hi: f64,
        /// deg/s
        rate: f64,
    },
}

impl Motion {
    /// (alpha_deg, alpha_dot_deg_s) at t.
    pub fn at(&self, t: f64) -> (f64, f64) {
        match *self {
            Motion::Sine {
                mean,
                amplitude,
                frequency_hz,
            } => {
                let w = 2.0 * std::f64::consts::PI * frequency_hz;
                (
                    mean + amplitude * libm::sin(w * t),
                    amplitude * w * libm::cos(w * t),
                )
            }
            Motion::Triangle { lo, hi, rate } => {
                let half = (hi - lo) / rate;
                if t <= 0.0 {
                    (lo, 0.0)
                } else if t <= half {
                    (lo + rate * t, rate)
                } else if t <= 2.0 * half {
                    (hi - rate * (t - half), -rate)
                } else {
                    (lo, 0.0)
                }
            }
        }
    }
}

/// Run-level inputs of the truth.
#[derive(Debug, Clone, Copy)]
pub struct RunInputs {
    /// Airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Canard deflection (deg).
    pub canard_deg: f64,
    /// Configuration B (`config = "B"`).
    pub config_b: bool,
}

const D2R: f64 = std::f64::consts::PI / 180.0;

/// Number of integration sub-steps per recorded sample (RK4).
const SUBSTEPS: usize = 16;

impl Truth {
    /// x0(alpha), alpha in deg.
    pub fn x0(&self, alpha_deg: f64) -> f64 {
        1.0 / (1.0 + libm::exp((alpha_deg - self.alpha_star_deg) / self.width_deg))
    }

    /// The flow state's target at alpha (deg), given the hysteresis branch.
    fn target(&self, alpha_deg: f64, attached_branch: bool) -> f64 {
        match self.effects.static_hysteresis {
            Some(_) => {
                if attached_branch {
                    1.0
                } else {
                    0.0
                }
            }
            None => self.x0(alpha_deg),
        }
    }

    /// Updates the hysteresis branch for alpha (deg): separates above alpha_up, reattaches
    /// below alpha_down.
    fn branch(&self, alpha_deg: f64, attached: bool) -> bool {
        match self.effects.static_hysteresis {
            Some((up, down)) => {
                if attached {
                    alpha_deg < up
                } else {
                    alpha_deg <= down
                }
            }
            None => true,
        }
    }

    /// Aerodynamic coefficients (before the balance) given alpha, rate, flow state x and the
    /// ONERA states c2 (used when second_order_stall is on).
    fn aero(
        &self,
        alpha_deg: f64,
        alpha_dot_deg_s: f64,
        x: f64,
        c2: &[f64],
        inp: &RunInputs,
        out: &mut [f64],
    ) {
        let a = alpha_deg * D2R;
        let q_hat = alpha_dot_deg_s * D2R * self.reference_length_m / (2.0 * inp.airspeed_m_s);
        let x0a = self.x0(alpha_deg);
        for (j, s) in self.shapes.iter().enumerate() {
            let att = s.attached_at(a);
            let sep = s.separated_at(a);
            let base = if self.effects.second_order_stall.is_some() {
                att + c2[j]
            } else {
                att * x + sep * (1.0 - x)
            };
            let mut c = base + (s.cq_separated + (s.cq_attached - s.cq_separated) * x0a) * q_hat;
            if self.effects.control_effect {
                c += s.control_per_rad * inp.canard_deg * D2R * (0.4 + 0.6 * x);
            }
            if self.effects.condition_effect && inp.config_b {
                c += s.condition_delta * (0.2 + 0.8 * (1.0 - x));
            }
            out[j] = c;
        }
    }

    /// Steady coefficients at alpha (deg) on the given branch: what a static point measures.
    pub fn steady(&self, alpha_deg: f64, attached_branch: bool, inp: &RunInputs) -> Vec<f64> {
        let x = self.target(alpha_deg, attached_branch);
        let a = alpha_deg * D2R;
        let c2: Vec<f64> = self
            .shapes
            .iter()
            .map(|s| -(s.attached_at(a) - s.separated_at(a)) * (1.0 - x))
            .collect();
        let mut out = vec![0.0; self.shapes.len()];
        self.aero(alpha_deg, 0.0, x, &c2, inp, &mut out);
        out
    }

    /// A static run: one steady point per alpha, in test order (the hysteresis branch follows
    /// the order). Returns one vector per coefficient.
    pub fn static_points(&self, alphas_deg: &[f64], inp: &RunInputs) -> Vec<Vec<f64>> {
        let mut attached = true;
        let mut out = vec![Vec::with_capacity(alphas_deg.len()); self.shapes.len()];
        for &a in alphas_deg {
            attached = self.branch(a, attached);
            for (j, v) in self.steady(a, attached, inp).into_iter().enumerate() {
                out[j].push(v);
            }
        }
        out
    }

    /// A dynamic run: the balance's reading at times t (s, increasing), starting from the
    /// steady state at t_pre = t[0] - pre_s and integrating with RK4 on SUBSTEPS sub-steps a
    /// sample. Returns one vector per coefficient.
    pub fn dynamic(
        &self,
        motion: &Motion,
        t: &[f64],
        pre_s: f64,
        inp: &RunInputs,
    ) -> Vec<Vec<f64>> {
        let nc = self.shapes.len();
        let delay = self.effects.time_delay_s.unwrap_or(0.0);
        let cv = self.reference_length_m / inp.airspeed_m_s;
        let lag = self
            .effects
            .separation_lag
            .map(|(t1, t2)| (t1 * cv, t2 * cv));
        let w_red = 2.0 * inp.airspeed_m_s / self.reference_length_m;
        let onera = self.effects.second_order_stall;
        let filt = self
            .effects
            .measurement_dynamics
            .map(|(f, z)| (2.0 * std::f64::consts::PI * f, z));
        // state: [x, c2_j, v_j (j < nc), y_j, yd_j]
        let ns = 1 + 4 * nc;
        let at = |tt: f64| motion.at(tt - delay);
        let t0 = t[0] - pre_s;
        let (a0, _) = at(t0);
        let mut attached = self.branch(a0, true);
        let mut st = vec![0.0; ns];
        st[0] = self.target(a0, attached);
        let steady0 = self.steady(a0, attached, inp);
        let ar = a0 * D2R;
        for (j, s) in self.shapes.iter().enumerate() {
            st[1 + j] = -(s.attached_at(ar) - s.separated_at(ar)) * (1.0 - st[0]);
            st[1 + 2 * nc + j] = steady0[j];
        }
        let mut c = vec![0.0; nc];
        // time derivative of the state
        let deriv = |tt: f64, s: &[f64], attached: bool, d: &mut [f64], c: &mut [f64]| {
            let (al, ad) = at(tt);
            let x = match lag {
                Some((tau1_s, tau2_s)) => {
                    let tgt = self.target(al - tau2_s * ad, attached);
                    d[0] = if tau1_s > 0.0 {
                        (tgt - s[0]) / tau1_s
                    } else {
                        0.0
                    };
                    if tau1_s > 0.0 {
                        s[0]
                    } else {
                        tgt
                    }
                }
                None => {
                    d[0] = 0.0;
                    self.target(al, attached)
                }
            };
            let ar = al * D2R;
            if let Some((oa, or)) = onera {
                for (j, sh) in self.shapes.iter().enumerate() {
                    let dc = (sh.attached_at(ar) - sh.separated_at(ar)) * (1.0 - x);
                    let (c2, v) = (s[1 + j], s[1 + nc + j]);
                    d[1 + j] = w_red * v;
                    d[1 + nc + j] = w_red * (-oa * v - or * c2 - or * dc);
                }
            } else {
                for j in 0..2 * nc {
                    d[1 + j] = 0.0;
                }
            }
            self.aero(al, ad, x, &s[1..1 + nc], inp, c);
            for j in 0..nc {
                let (y, yd) = (s[1 + 2 * nc + j], s[1 + 3 * nc + j]);
                match filt {
                    Some((w, z)) => {
                        d[1 + 2 * nc + j] = yd;
                        d[1 + 3 * nc + j] = w * w * (c[j] - y) - 2.0 * z * w * yd;
                    }
                    None => {
                        d[1 + 2 * nc + j] = 0.0;
                        d[1 + 3 * nc + j] = 0.0;
                    }
                }
            }
        };
        let mut out = vec![Vec::with_capacity(t.len()); nc];
        let mut tt = t0;
        let (mut k1, mut k2, mut k3, mut k4) =
            (vec![0.0; ns], vec![0.0; ns], vec![0.0; ns], vec![0.0; ns]);
        let mut tmp = vec![0.0; ns];
        let record =
            |s: &[f64], tt: f64, attached: bool, c: &mut [f64], out: &mut Vec<Vec<f64>>| {
                let mut dummy = vec![0.0; ns];
                deriv(tt, s, attached, &mut dummy, c);
                for j in 0..nc {
                    out[j].push(if filt.is_some() {
                        s[1 + 2 * nc + j]
                    } else {
                        c[j]
                    });
                }
            };
        for (i, &ti) in t.iter().enumerate() {
            // integrate from tt to ti (the pre-roll for the first sample)
            let span = ti - tt;
            let nsub = if i == 0 {
                ((span / 0.0005).ceil() as usize).max(1)
            } else {
                SUBSTEPS
            };
            let h = span / nsub as f64;
            for _ in 0..nsub {
                let (al, ad) = at(tt);
                let switch_alpha = match lag {
                    Some((_, tau2_s)) => al - tau2_s * ad,
                    None => al,
                };
                attached = self.branch(switch_alpha, attached);
                deriv(tt, &st, attached, &mut k1, &mut c);
                for m in 0..ns {
                    tmp[m] = st[m] + 0.5 * h * k1[m];
                }
                deriv(tt + 0.5 * h, &tmp, attached, &mut k2, &mut c);
                for m in 0..ns {
                    tmp[m] = st[m] + 0.5 * h * k2[m];
                }
                deriv(tt + 0.5 * h, &tmp, attached, &mut k3, &mut c);
                for m in 0..ns {
                    tmp[m] = st[m] + h * k3[m];
                }
                deriv(tt + h, &tmp, attached, &mut k4, &mut c);
                for m in 0..ns {
                    st[m] += h / 6.0 * (k1[m] + 2.0 * k2[m] + 2.0 * k3[m] + k4[m]);
                }
                tt += h;
            }
            tt = ti;
            record(&st, ti, attached, &mut c, &mut out);
        }
        out
    }
}

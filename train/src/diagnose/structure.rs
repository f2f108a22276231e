//! The model being diagnosed and extended, as a structure (which effects, with their nonlinear
//! parameters) plus linear coefficients (tables over alpha on a coarse grid).
//!
//! Every model here has the form
//!
//! ```text
//! C_aero = C_st(a) + C_q(a) q_hat + sum over effects of T_e(a) z_e(t)
//! C_meas = H[ C_aero(t - d) ]
//! ```
//!
//! where C_st is the fixed static table, C_q and every T_e are piecewise-linear tables on the
//! coarse grid (their node values are the linear unknowns), z_e is the effect's own signal
//! (x - x0 for a separation lag, the branch b inside the band for a hysteresis, a deflection,
//! a condition indicator), d is an optional pure delay and H an optional second-order
//! measurement filter. A static hysteresis also replaces C_st by a static table refitted with
//! its branches plus a fixed jump b J_s (see [`Effect::StaticHysteresis`]), and holds the
//! estimated initial branch of each run that starts inside its band.
//! Delay and filter are linear, so for fixed nonlinear parameters the measured coefficient is
//! linear in the table values: they are solved exactly (variable projection), and only the few
//! nonlinear parameters are searched.

use super::linalg::Normal;
use super::prep::Series;
use rayon::prelude::*;

/// Abscissa of piecewise-linear tables over alpha (rad), strictly increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Nodes (rad).
    pub nodes: Vec<f64>,
}

impl Grid {
    /// `n >= 2` equally spaced nodes over `[lo, hi]`.
    pub fn uniform(lo: f64, hi: f64, n: usize) -> Self {
        let n = n.max(2);
        Grid {
            nodes: (0..n)
                .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                .collect(),
        }
    }
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }
    /// True when there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
    /// Interval index and fraction of `a`, clamped to the ends.
    pub fn locate(&self, a: f64) -> (usize, f64) {
        let x = &self.nodes;
        let n = x.len();
        if a <= x[0] {
            return (0, 0.0);
        }
        if a >= x[n - 1] {
            return (n - 2, 1.0);
        }
        // The last node at or below `a`: guessed from the mean spacing (right away on the
        // uniform grids the diagnosis uses), then stepped to it, so any increasing grid works.
        let guess = ((a - x[0]) / (x[n - 1] - x[0]) * (n - 1) as f64) as usize;
        let mut i = guess.min(n - 2);
        while i > 0 && x[i] > a {
            i -= 1;
        }
        while i < n - 2 && x[i + 1] <= a {
            i += 1;
        }
        (i, (a - x[i]) / (x[i + 1] - x[i]))
    }
    /// Value of the table with node values `v` at `a`.
    pub fn eval(&self, v: &[f64], a: f64) -> f64 {
        let (i, f) = self.locate(a);
        v[i] * (1.0 - f) + v[i + 1] * f
    }
}

/// A piecewise-linear table (abscissa rad).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Abscissa.
    pub grid: Grid,
    /// Ordinates.
    pub values: Vec<f64>,
}

impl Table {
    /// Value at `a` (clamped to the end values).
    pub fn eval(&self, a: f64) -> f64 {
        self.grid.eval(&self.values, a)
    }
}

/// How a condition enters a condition effect.
#[derive(Debug, Clone, PartialEq)]
pub enum ConditionCoding {
    /// One table for each listed level; runs at any other level (the reference) get none.
    Levels {
        /// The reference level (most common in training).
        reference: String,
        /// The other levels, one table each.
        levels: Vec<String>,
        /// For each listed level, its share in the static table at each alpha (the static
        /// fit of the level's indicator; see `baseline::static_fit`): a run at that level
        /// carries 1 - share, every other run -share, of the level's table.
        shares: Vec<Table>,
    },
    /// One table times (value - mean) / scale.
    Numeric {
        /// Mean of the value over training runs.
        mean: f64,
        /// Standard deviation over training runs.
        scale: f64,
    },
}

/// One effect of the catalogue with its nonlinear parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Goman-Khrabrov lag: tau1 dx/dt + x = x0(alpha - tau2 c/V dalpha/dt), tau in c/V;
    /// x0(a) = 1 / (1 + exp(z)), z = u + k u^3, u = (a - alpha_star) / width ([`x0_shape`]).
    /// k = 0 is a logistic; k > 0 flattens the shoulders towards x0 = 1 and 0 (a transition of
    /// compact support, a cos^2 ramp, say). With the logistic alone, a tunnel whose x0 is a
    /// cos^2 ramp from 12 to 24 deg gave tau2 +0.2 to +0.5 c/V too large (the testbed, seeds
    /// 1, 3 and 7), the lag's convective delay standing in for the misfitted shoulders.
    SeparationLag {
        /// Relaxation time (c/V).
        tau1: f64,
        /// Convective delay of the separation point (c/V).
        tau2: f64,
        /// Angle where x0 = 0.5 (rad).
        alpha_star_rad: f64,
        /// Width of the x0 transition (rad).
        width_rad: f64,
        /// k, the cubic term of the transition's argument (>= 0).
        x0_cubic: f64,
    },
    /// Second-order (ONERA-type) stall dynamics, in c/V time units: the stall increment
    /// dC(alpha) = (1 - x0(alpha - tau2 c/V dalpha/dt)) (c0 + c1 u + c2 u^2), u = (alpha -
    /// alpha_star) / 10 deg, passes through tau^2 y'' + 2 zeta tau y' + y = dC, and the model
    /// adds y - dC (zero in steady flow, where the static table already holds dC). The c_j are
    /// linear unknowns; the filter is linear, so they are solved exactly.
    SecondOrderStall {
        /// Time scale 1/omega_n (c/V).
        tau: f64,
        /// Damping ratio.
        zeta: f64,
        /// Convective delay (c/V).
        tau2: f64,
        /// Angle where x0 = 0.5 (rad).
        alpha_star_rad: f64,
        /// Width of the x0 transition (rad).
        width_rad: f64,
    },
    /// Pure time delay of the whole aerodynamic response.
    TimeDelay {
        /// Delay (s).
        delay_s: f64,
    },
    /// Two branches switched by alpha: separated above alpha_up (rising), attached again
    /// below alpha_down (falling). With b(t) the branch (0 attached, 1 separated) the model is
    /// `C = T(alpha) + b J_s(alpha) + 1[alpha_down < alpha < alpha_up] b dJ(alpha)`: T and the
    /// jump J_s = d0 + d1 (alpha - mid) / half are fitted together on the static table's
    /// source runs with their branches ([`hysteresis_static`]), replacing the static table,
    /// so that neither the up-and-down static points nor the sweeps, which hold both
    /// branches inside the band, smear the jump; dJ (a line, the linear unknowns) corrects
    /// the jump inside the band from all training runs. Above alpha_up the static data
    /// alone set the separated branch.
    ///
    /// A run whose first sample lies inside the band (alpha_down, alpha_up) may start on
    /// either branch (the rig may have been pitched beyond alpha_up before recording, or come
    /// from below): its initial branch is a per-run unknown (initial-state estimation, as in
    /// output-error identification), estimated from the run's own samples until its first
    /// switch (see `search::Data::fit`); `initial` holds those estimates.
    StaticHysteresis {
        /// Switch to the separated branch, alpha rising (rad).
        alpha_up_rad: f64,
        /// Switch back, alpha falling (rad).
        alpha_down_rad: f64,
        /// The static table T and jump J_s (d0, d1) fitted with the branches, for these
        /// angles and initial branches; `None` until computed (the model then uses the
        /// baseline static table and no fixed jump).
        static_fit: Option<(Table, [f64; 2])>,
        /// Estimated initial branch (0 attached, 1 separated) of runs that start inside the
        /// band, by run index in the campaign, sorted; a run not listed starts on the
        /// branch nearest to its first sample ([`default_initial_branch`]).
        initial: Vec<(usize, f64)>,
    },
    /// Second-order low-pass of the measured load: natural frequency (Hz), damping ratio.
    MeasurementDynamics {
        /// Natural frequency (Hz).
        natural_frequency_hz: f64,
        /// Damping ratio.
        damping_ratio: f64,
    },
    /// An increment linear in a control column's deflection, with alpha-dependent slope.
    ControlEffect {
        /// Column name (`canard_deg`, ...).
        column: String,
        /// The deflection (rad) the static table has absorbed at each alpha (the static fit
        /// of the column; see `baseline::static_fit`): the increment is T(alpha) (delta -
        /// centre(alpha)).
        centre: Table,
        /// With a separation lag in the model: the deflection also acts through the lagged
        /// flow state (see `Structure::lag_interaction`). Kept only when it pays on held-out
        /// runs.
        lag_interaction: bool,
    },
    /// An increment that depends on a run condition.
    ConditionEffect {
        /// Condition key.
        key: String,
        /// Coding of the condition.
        coding: ConditionCoding,
    },
}

impl Effect {
    /// The catalogue name.
    pub fn name(&self) -> &'static str {
        match self {
            Effect::SeparationLag { .. } => "separation_lag",
            Effect::SecondOrderStall { .. } => "second_order_stall",
            Effect::TimeDelay { .. } => "time_delay",
            Effect::StaticHysteresis { .. } => "static_hysteresis",
            Effect::MeasurementDynamics { .. } => "measurement_dynamics",
            Effect::ControlEffect { .. } => "control_effect",
            Effect::ConditionEffect { .. } => "condition_effect",
        }
    }

    /// For a static hysteresis: the branch (0 attached, 1 separated) the record of run
    /// `index`, first sample at `a0` (rad), starts on: its estimate when the run starts inside
    /// the band and has one, else the nearest branch (outside the band alpha sets it anyway).
    /// 0 for any other effect.
    pub fn initial_branch(&self, index: usize, a0: f64) -> f64 {
        match self {
            Effect::StaticHysteresis {
                alpha_up_rad,
                alpha_down_rad,
                initial,
                ..
            } => {
                let fallback = default_initial_branch(a0, *alpha_up_rad, *alpha_down_rad);
                if !starts_in_band(a0, *alpha_up_rad, *alpha_down_rad) {
                    return fallback;
                }
                initial
                    .binary_search_by_key(&index, |x| x.0)
                    .map_or(fallback, |k| initial[k].1)
            }
            _ => 0.0,
        }
    }

    /// Number of linear tables the effect adds.
    pub fn n_tables(&self) -> usize {
        match self {
            Effect::TimeDelay { .. } | Effect::MeasurementDynamics { .. } => 0,
            Effect::ConditionEffect {
                coding: ConditionCoding::Levels { levels, .. },
                ..
            } => levels.len(),
            _ => 1,
        }
    }

    /// The nonlinear parameters as a vector (the search space), and back.
    pub fn nonlinear(&self) -> Vec<f64> {
        match self {
            Effect::SeparationLag {
                tau1,
                tau2,
                alpha_star_rad,
                width_rad,
                x0_cubic,
            } => {
                vec![*tau1, *tau2, *alpha_star_rad, *width_rad, *x0_cubic]
            }
            Effect::SecondOrderStall {
                tau,
                zeta,
                tau2,
                alpha_star_rad,
                width_rad,
            } => {
                vec![*tau, *zeta, *tau2, *alpha_star_rad, *width_rad]
            }
            Effect::TimeDelay { delay_s } => vec![*delay_s],
            Effect::StaticHysteresis {
                alpha_up_rad,
                alpha_down_rad,
                ..
            } => vec![*alpha_up_rad, *alpha_down_rad],
            Effect::MeasurementDynamics {
                natural_frequency_hz,
                damping_ratio,
            } => {
                vec![*natural_frequency_hz, *damping_ratio]
            }
            _ => Vec::new(),
        }
    }

    /// The same effect with nonlinear parameters `p` (as from [`Effect::nonlinear`]).
    pub fn with_nonlinear(&self, p: &[f64]) -> Effect {
        match self {
            Effect::SeparationLag { .. } => Effect::SeparationLag {
                tau1: p[0],
                tau2: p[1],
                alpha_star_rad: p[2],
                width_rad: p[3],
                x0_cubic: p[4].max(0.0),
            },
            Effect::SecondOrderStall { .. } => Effect::SecondOrderStall {
                tau: p[0],
                zeta: p[1],
                tau2: p[2],
                alpha_star_rad: p[3],
                width_rad: p[4],
            },
            Effect::TimeDelay { .. } => Effect::TimeDelay { delay_s: p[0] },
            Effect::StaticHysteresis {
                alpha_up_rad,
                alpha_down_rad,
                static_fit,
                initial,
            } => Effect::StaticHysteresis {
                alpha_up_rad: p[0],
                alpha_down_rad: p[1],
                // the static fit belongs to the angles it was computed for
                static_fit: if p[0] == *alpha_up_rad && p[1] == *alpha_down_rad {
                    static_fit.clone()
                } else {
                    None
                },
                initial: initial.clone(),
            },
            Effect::MeasurementDynamics { .. } => Effect::MeasurementDynamics {
                natural_frequency_hz: p[0],
                damping_ratio: p[1],
            },
            other => other.clone(),
        }
    }
}

/// x0(a) = 1 / (1 + exp((a - a*) / w)): attached (1) below a*, separated (0) above.
pub fn x0_logistic(a: f64, alpha_star: f64, width: f64) -> f64 {
    let z = ((a - alpha_star) / width).clamp(-60.0, 60.0);
    1.0 / (1.0 + z.exp())
}

/// x0 of a separation lag: a logistic in `u + k u^3`, `u = (a - alpha_star) / width`, k
/// taken as 0 when negative (the argument then stays monotone in a).
pub fn x0_shape(a: f64, alpha_star: f64, width: f64, k: f64) -> f64 {
    let u = (a - alpha_star) / width;
    let z = (u + k.max(0.0) * u * u * u).clamp(-60.0, 60.0);
    1.0 / (1.0 + z.exp())
}

/// One step of tau dx/dt + x = u(t) with u linear between `u0` and `u1` over the step
/// (first-order hold; exact for that input).
pub fn lag_update(x: f64, u0: f64, u1: f64, tau_s: f64, dt_s: f64) -> f64 {
    // Not a positive time constant or step (NaN included): the lag has no memory.
    if tau_s.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        || dt_s.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
    {
        return u1;
    }
    let h = dt_s / tau_s;
    let e = (-h).exp();
    // (1 - e)/h, computed without cancellation for small h.
    let g = if h < 1e-6 {
        1.0 - 0.5 * h
    } else {
        (1.0 - e) / h
    };
    e * x + (1.0 - e) * u0 + (u1 - u0) * (1.0 - g)
}

/// Exact zero-order-hold discretisation of x'' + 2 z w x' + w^2 x = w^2 u over `h` s:
/// returns (Phi (2x2, row-major), Gamma (2)) for the state [x, x'].
pub fn second_order_zoh(w: f64, z: f64, h: f64) -> ([f64; 4], [f64; 2]) {
    // A = [[0, 1], [-w^2, -2 z w]]; e^{Ah} = e^{m h} (c I + s (A - m I)), m = trace/2.
    let m = -z * w;
    // ((a - d)/2)^2 + b c with a = 0, d = -2zw, b = 1, c = -w^2
    let disc = m * m - w * w;
    // (e^{mh} c, e^{mh} s). Overdamped with r h >= 1, from the two real roots m +- r (both
    // <= 0): e^{mh} and cosh(rh) apart underflow and overflow together on a long step of a
    // fast, heavily damped filter (1345 Hz at damping 7.4 over 20 ms gave 0 x inf).
    let (ec, es) = if disc > 1e-14 * w * w {
        let r = disc.sqrt();
        if r * h >= 1.0 {
            let (slow, fast) = (((m + r) * h).exp(), ((m - r) * h).exp());
            (0.5 * (slow + fast), 0.5 * (slow - fast) / r)
        } else {
            let e = (m * h).exp();
            (e * (r * h).cosh(), e * (r * h).sinh() / r)
        }
    } else if disc < -1e-14 * w * w {
        let r = (-disc).sqrt();
        let e = (m * h).exp();
        (e * (r * h).cos(), e * (r * h).sin() / r)
    } else {
        let e = (m * h).exp();
        (e, e * h)
    };
    let phi = [ec - m * es, es, es * (-w * w), ec + (-2.0 * z * w - m) * es];
    // Gamma = A^{-1} (Phi - I) B with B = [0, w^2]; A^{-1} = [[-2z/w, -1/w^2], [1, 0]].
    let b1 = phi[1] * w * w;
    let b2 = (phi[3] - 1.0) * w * w;
    let gamma = [-2.0 * z / w * b1 - b2 / (w * w), b1];
    (phi, gamma)
}

/// (Phi, G0, G1) of one first-order-hold step of the second-order system.
pub type FohStep = ([f64; 4], [f64; 2], [f64; 2]);

/// Exact first-order-hold discretisation (input linear over the step) of the same system:
/// x1 = Phi x0 + G0 u0 + G1 (u1 - u0). Returns (Phi, G0, G1).
///
/// G0 = A^-1 (Phi - I) B is the zero-order-hold gain; the ramp part is
/// G1 = (1/h) int_0^h e^{A(h - s)} B s ds = A^-1 (G0 / h - B).
pub fn second_order_foh(w: f64, z: f64, h: f64) -> FohStep {
    let (phi, g0) = second_order_zoh(w, z, h);
    let (v0, v1) = (g0[0] / h, g0[1] / h - w * w);
    let g1 = [-2.0 * z / w * v0 - v1 / (w * w), v0];
    (phi, g0, g1)
}

/// The model structure: effects in the order they were added.
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// Coarse grid of every linear table.
    pub grid: Grid,
    /// The fixed static table C_st(alpha).
    pub c_static: Table,
    /// Effects.
    pub effects: Vec<Effect>,
    /// A correction of C_st on the coarse grid, fitted with the other tables on every sample
    /// (static and dynamic): with it and no effect the structure is the quasi-steady model
    /// fitted by least squares, the reference a first finding must beat
    /// ([`crate::diagnose::engine`]). Never part of a reported model.
    pub static_correction: bool,
}

/// The linear part of a design: for each sample, `y ~ fixed + row . theta`.
///
/// Rows are sparse (`k` entries each: hat tables touch two nodes) unless a measurement filter
/// smears them over all columns, then dense (`k == p`, `idx` empty).
#[derive(Debug, Clone)]
pub struct Design {
    /// Number of samples.
    pub n: usize,
    /// Number of linear unknowns.
    pub p: usize,
    /// Entries per row.
    pub k: usize,
    /// The part that does not depend on the linear unknowns.
    pub fixed: Vec<f64>,
    /// Column index of each entry (n x k), empty when dense.
    pub idx: Vec<u32>,
    /// Entry values (n x k), or the dense n x p matrix.
    pub val: Vec<f64>,
}

impl Design {
    /// Row `i` as (indices or None for dense, values).
    pub fn row(&self, i: usize) -> (Option<&[u32]>, &[f64]) {
        let v = &self.val[i * self.k..(i + 1) * self.k];
        if self.idx.is_empty() {
            (None, v)
        } else {
            (Some(&self.idx[i * self.k..(i + 1) * self.k]), v)
        }
    }
    /// Prediction at row `i`.
    pub fn predict(&self, i: usize, theta: &[f64]) -> f64 {
        let (ix, v) = self.row(i);
        self.fixed[i]
            + match ix {
                Some(ix) => ix
                    .iter()
                    .zip(v)
                    .map(|(j, x)| theta[*j as usize] * x)
                    .sum::<f64>(),
                None => v.iter().zip(theta).map(|(a, b)| a * b).sum::<f64>(),
            }
    }
}

/// How a linear table enters: hat functions on the grid, or a line over a band.
#[derive(Debug, Clone, Copy)]
enum Basis {
    /// Piecewise-linear table on the coarse grid.
    Hat,
    /// d0 + d1 (alpha - mid) / half (two unknowns).
    Line { mid: f64, half: f64 },
    /// One unknown times the signal.
    Const,
}

/// One linear table's signal z(t) and where its unknowns start.
struct Slot {
    start: usize,
    basis: Basis,
    z: Vec<f64>,
}

impl Structure {
    /// Number of linear unknowns: C_q plus every effect's tables.
    pub fn n_linear(&self) -> usize {
        self.table_layout().iter().map(|t| t.2).sum()
    }

    /// Each linear table: (label, start, length).
    pub fn table_layout(&self) -> Vec<(String, usize, usize)> {
        let g = self.grid.len();
        let mut out = vec![("c_q".to_string(), 0, g)];
        let mut at = g;
        for e in &self.effects {
            match e {
                Effect::ConditionEffect {
                    key,
                    coding: ConditionCoding::Levels { levels, .. },
                } => {
                    for l in levels {
                        out.push((format!("condition {key}={l}"), at, g));
                        at += g;
                    }
                }
                Effect::ConditionEffect { key, .. } => {
                    out.push((format!("condition {key} (per sd)"), at, g));
                    at += g;
                }
                Effect::ControlEffect { column, .. } => {
                    out.push((format!("control {column} (per rad)"), at, g));
                    at += g;
                    if self.lag_interaction(e) {
                        out.push((
                            format!("control {column} x (x - x0) (d0, d1 per rad)"),
                            at,
                            2,
                        ));
                        at += 2;
                    }
                }
                Effect::StaticHysteresis { .. } => {
                    out.push(("static_hysteresis jump (d0, d1)".to_string(), at, 2));
                    at += 2;
                }
                Effect::TimeDelay { .. } | Effect::MeasurementDynamics { .. } => {}
                Effect::SecondOrderStall { .. } => {
                    out.push(("second_order_stall dC (c0, c1, c2)".to_string(), at, 3));
                    at += 3;
                }
                other => {
                    out.push((format!("{} c_delta", other.name()), at, g));
                    at += g;
                }
            }
        }
        if self.static_correction {
            out.push(("static correction".to_string(), at, g));
        }
        out
    }

    /// The hysteresis branch (true: separated) the structure starts run `s`'s record on (and
    /// its warm-up, see [`run_branch`]), `None` without a hysteresis effect. The model artefact
    /// starts the core's hysteresis block on this branch, so it follows the engine's
    /// initial-branch rule ([`Effect::initial_branch`]).
    pub fn hysteresis_initial_branch(&self, s: &Series) -> Option<bool> {
        let e = self
            .effects
            .iter()
            .find(|e| matches!(e, Effect::StaticHysteresis { .. }))?;
        let (ser, m) = match &s.warm {
            Some((ext, m)) => (&**ext, *m),
            None => (s, 0),
        };
        let a0 = ser.alpha_rad.get(m).copied().unwrap_or(0.0);
        Some(e.initial_branch(s.index, a0) > 0.5)
    }

    /// The jump J(alpha) = d0 + d1 (alpha - mid) / half ([`band_line`]) from the attached to
    /// the separated branch inside a static hysteresis's band, as the structure with linear
    /// unknowns `theta` applies it: the jump fitted with the static table plus the line the
    /// training runs add. `None` without a hysteresis.
    pub fn hysteresis_jump(&self, theta: &[f64]) -> Option<[f64; 2]> {
        let js = self.effects.iter().find_map(|e| match e {
            Effect::StaticHysteresis { static_fit, .. } => {
                Some(static_fit.as_ref().map_or([0.0; 2], |f| f.1))
            }
            _ => None,
        })?;
        let start = self
            .table_layout()
            .iter()
            .find(|t| t.0.starts_with("static_hysteresis"))?
            .1;
        Some([
            js[0] + theta.get(start).copied().unwrap_or(0.0),
            js[1] + theta.get(start + 1).copied().unwrap_or(0.0),
        ])
    }

    /// Whether control effect `e` acts also through the separation lag's state: a control
    /// surface's effectiveness may depend on the separation point, so with a lag it may act
    /// through the lagged flow state (its effectiveness depends on the separation point):
    /// (d0 + d1 (alpha - alpha_star) / 10 deg) (delta - centre) (x - x0), a line rather than
    /// a table so that it cannot take over what the lag's own table explains.
    fn lag_interaction(&self, e: &Effect) -> bool {
        matches!(
            e,
            Effect::ControlEffect {
                lag_interaction: true,
                ..
            }
        ) && self
            .effects
            .iter()
            .any(|e| matches!(e, Effect::SeparationLag { .. }))
    }

    /// For a structure with a static hysteresis: the change of run `s`'s prediction (record
    /// samples) under linear unknowns `theta` when its initial branch flips from the one the
    /// structure gives it to the other. Only the samples before the run's first switch (and
    /// what a delay or filter carries on from them) change. `None` without a hysteresis or
    /// when the run starts outside the band (alpha sets its branch).
    pub fn initial_branch_delta(&self, s: &Series, theta: &[f64]) -> Option<Vec<f64>> {
        let e = self
            .effects
            .iter()
            .find(|e| matches!(e, Effect::StaticHysteresis { .. }))?;
        let Effect::StaticHysteresis {
            alpha_up_rad: up,
            alpha_down_rad: down,
            ..
        } = e
        else {
            return None;
        };
        let (ser, m) = match &s.warm {
            Some((ext, m)) => (&**ext, *m),
            None => (s, 0),
        };
        let a0 = ser.alpha_rad[m];
        if !starts_in_band(a0, *up, *down) {
            return None;
        }
        let start = self
            .table_layout()
            .iter()
            .find(|t| t.0.starts_with("static_hysteresis"))?
            .1;
        let b0 = e.initial_branch(s.index, a0);
        let br = run_branch(&ser.alpha_rad, m, *up, *down, b0);
        let flip = run_branch(&ser.alpha_rad, m, *up, *down, 1.0 - b0);
        let (mid, half) = band_line(*up, *down);
        let js = match e {
            Effect::StaticHysteresis {
                static_fit: Some((_, js)),
                ..
            } => *js,
            _ => [0.0; 2],
        };
        // the branches differ only inside the band (until the first exit from it)
        let mut d: Vec<f64> = (0..ser.len())
            .map(|i| {
                let dz = flip[i] - br[i];
                if dz == 0.0 {
                    0.0
                } else {
                    let u = (ser.alpha_rad[i] - mid) / half;
                    dz * (js[0] + js[1] * u + theta[start] + theta[start + 1] * u)
                }
            })
            .collect();
        if !ser.is_static() {
            // the same linear dynamics, in the same order, as `design_raw`
            for e in &self.effects {
                if let Effect::TimeDelay { delay_s } = e {
                    delay_in_place(&ser.t_s, &mut d, 1, *delay_s);
                }
            }
            for e in &self.effects {
                if let Effect::MeasurementDynamics {
                    natural_frequency_hz,
                    damping_ratio,
                } = e
                {
                    let w = 2.0 * std::f64::consts::PI * natural_frequency_hz;
                    filter_in_place(&ser.t_s, &mut d, 1, w, *damping_ratio);
                }
            }
        }
        Some(d.split_off(m))
    }

    /// The design of one run (with its warm-up, if any, simulated and cut off).
    pub fn design(&self, s: &Series) -> Design {
        match &s.warm {
            Some((ext, m)) => {
                let m = *m;
                let d = self.design_raw(ext, m);
                Design {
                    n: d.n - m,
                    p: d.p,
                    k: d.k,
                    fixed: d.fixed[m..].to_vec(),
                    idx: if d.idx.is_empty() {
                        Vec::new()
                    } else {
                        d.idx[m * d.k..].to_vec()
                    },
                    val: d.val[m * d.k..].to_vec(),
                }
            }
            None => self.design_raw(s, 0),
        }
    }

    /// The signals of every linear table over `s`, whose record starts at sample `m` (the
    /// samples before it are a warm-up).
    fn slots(&self, s: &Series, m: usize) -> Vec<Slot> {
        let n = s.len();
        let g = self.grid.len();
        let mut slots = vec![Slot {
            start: 0,
            basis: Basis::Hat,
            z: s.q_hat.clone(),
        }];
        let mut start = g;
        // x - x0 of a separation lag: its own table's signal, and a control's lag interaction's
        let lag_signal = |e: &Effect| -> Option<(f64, Vec<f64>)> {
            let Effect::SeparationLag {
                tau1,
                tau2,
                alpha_star_rad,
                width_rad,
                x0_cubic,
            } = e
            else {
                return None;
            };
            let x = lag_state(s, *tau1, *tau2, *alpha_star_rad, *width_rad, *x0_cubic);
            Some((
                *alpha_star_rad,
                (0..n)
                    .map(|i| {
                        x[i] - x0_shape(s.alpha_rad[i], *alpha_star_rad, *width_rad, *x0_cubic)
                    })
                    .collect(),
            ))
        };
        let first_lag = self
            .effects
            .iter()
            .position(|e| matches!(e, Effect::SeparationLag { .. }));
        let lag_dx: Option<(f64, Vec<f64>)> = first_lag.and_then(|j| lag_signal(&self.effects[j]));
        for (ei, e) in self.effects.iter().enumerate() {
            match e {
                Effect::SeparationLag { .. } => {
                    let z = match (&lag_dx, first_lag == Some(ei)) {
                        (Some((_, dx)), true) => dx.clone(),
                        _ => lag_signal(e).map(|v| v.1).unwrap_or_default(),
                    };
                    slots.push(Slot {
                        start,
                        basis: Basis::Hat,
                        z,
                    });
                    start += g;
                }
                Effect::SecondOrderStall {
                    tau,
                    zeta,
                    tau2,
                    alpha_star_rad,
                    width_rad,
                } => {
                    for (j, z) in
                        second_order_slots(s, *tau, *zeta, *tau2, *alpha_star_rad, *width_rad)
                            .into_iter()
                            .enumerate()
                    {
                        slots.push(Slot {
                            start: start + j,
                            basis: Basis::Const,
                            z,
                        });
                    }
                    start += 3;
                }
                Effect::StaticHysteresis {
                    alpha_up_rad,
                    alpha_down_rad,
                    ..
                } => {
                    let b0 = e.initial_branch(s.index, s.alpha_rad[m]);
                    let br = run_branch(&s.alpha_rad, m, *alpha_up_rad, *alpha_down_rad, b0);
                    let z = (0..n)
                        .map(|i| {
                            let a = s.alpha_rad[i];
                            if a > *alpha_down_rad && a < *alpha_up_rad {
                                br[i]
                            } else {
                                0.0
                            }
                        })
                        .collect();
                    let (mid, half) = band_line(*alpha_up_rad, *alpha_down_rad);
                    slots.push(Slot {
                        start,
                        basis: Basis::Line { mid, half },
                        z,
                    });
                    start += 2;
                }
                Effect::ControlEffect { column, centre, .. } => {
                    let z: Vec<f64> = match s.controls_rad.get(column) {
                        Some(d) => d
                            .iter()
                            .zip(&s.alpha_rad)
                            .map(|(d, a)| d - centre.eval(*a))
                            .collect(),
                        None => s.alpha_rad.iter().map(|a| -centre.eval(*a)).collect(),
                    };
                    let inter =
                        lag_dx
                            .as_ref()
                            .filter(|_| self.lag_interaction(e))
                            .map(|(a_star, dx)| {
                                (
                                    *a_star,
                                    z.iter().zip(dx).map(|(a, b)| a * b).collect::<Vec<f64>>(),
                                )
                            });
                    slots.push(Slot {
                        start,
                        basis: Basis::Hat,
                        z,
                    });
                    start += g;
                    if let Some((mid, z)) = inter {
                        slots.push(Slot {
                            start,
                            basis: Basis::Line {
                                mid,
                                half: STALL_POLY_SCALE_RAD,
                            },
                            z,
                        });
                        start += 2;
                    }
                }
                Effect::ConditionEffect { key, coding } => match coding {
                    ConditionCoding::Levels { levels, shares, .. } => {
                        let lv = s
                            .conditions
                            .get(key)
                            .map(super::split::level_name)
                            .unwrap_or_default();
                        for (j, l) in levels.iter().enumerate() {
                            let at = if *l == lv { 1.0 } else { 0.0 };
                            slots.push(Slot {
                                start: start + j * g,
                                basis: Basis::Hat,
                                z: s.alpha_rad
                                    .iter()
                                    .map(|a| at - shares[j].eval(*a))
                                    .collect(),
                            });
                        }
                        start += g * levels.len();
                    }
                    ConditionCoding::Numeric { mean, scale } => {
                        let v = match s.conditions.get(key) {
                            Some(crate::campaign::ConditionValue::Number(v)) => (v - mean) / scale,
                            _ => 0.0,
                        };
                        slots.push(Slot {
                            start,
                            basis: Basis::Hat,
                            z: vec![v; n],
                        });
                        start += g;
                    }
                },
                Effect::TimeDelay { .. } | Effect::MeasurementDynamics { .. } => {}
            }
        }
        if self.static_correction {
            slots.push(Slot {
                start,
                basis: Basis::Hat,
                z: vec![1.0; n],
            });
        }
        slots
    }

    fn design_raw(&self, s: &Series, m: usize) -> Design {
        let n = s.len();
        let p = self.n_linear();
        let slots = self.slots(s, m);
        let k0 = 2 * slots.len();
        let mut fixed: Vec<f64> = s.alpha_rad.iter().map(|a| self.c_static.eval(*a)).collect();
        for e in &self.effects {
            if let Effect::StaticHysteresis {
                alpha_up_rad: up,
                alpha_down_rad: down,
                static_fit: Some((table, js)),
                ..
            } = e
            {
                let b0 = e.initial_branch(s.index, s.alpha_rad[m]);
                let br = run_branch(&s.alpha_rad, m, *up, *down, b0);
                let (mid, half) = band_line(*up, *down);
                for (i, f) in fixed.iter_mut().enumerate() {
                    let a = s.alpha_rad[i];
                    *f = table.eval(a) + br[i] * (js[0] + js[1] * (a - mid) / half);
                }
            }
        }
        let mut idx = vec![0u32; n * k0];
        let mut val = vec![0.0; n * k0];
        for i in 0..n {
            let a = s.alpha_rad[i];
            let (kk, f) = self.grid.locate(a);
            for (j, sl) in slots.iter().enumerate() {
                let z = sl.z[i];
                let o = i * k0 + 2 * j;
                match sl.basis {
                    Basis::Hat => {
                        idx[o] = (sl.start + kk) as u32;
                        idx[o + 1] = (sl.start + kk + 1) as u32;
                        val[o] = z * (1.0 - f);
                        val[o + 1] = z * f;
                    }
                    Basis::Line { mid, half } => {
                        idx[o] = sl.start as u32;
                        idx[o + 1] = (sl.start + 1) as u32;
                        val[o] = z;
                        val[o + 1] = z * (a - mid) / half;
                    }
                    Basis::Const => {
                        // the second entry repeats the index with a zero value
                        idx[o] = sl.start as u32;
                        idx[o + 1] = sl.start as u32;
                        val[o] = z;
                        val[o + 1] = 0.0;
                    }
                }
            }
        }
        let mut d = Design {
            n,
            p,
            k: k0,
            fixed: Vec::new(),
            idx,
            val,
        };
        if s.is_static() {
            d.fixed = fixed;
            return d;
        }
        for e in &self.effects {
            if let Effect::TimeDelay { delay_s } = e {
                delay_sparse(&s.t_s, &mut fixed, &mut d, *delay_s);
            }
        }
        for e in &self.effects {
            if let Effect::MeasurementDynamics {
                natural_frequency_hz,
                damping_ratio,
            } = e
            {
                densify(&mut d);
                let w = 2.0 * std::f64::consts::PI * natural_frequency_hz;
                filter_in_place(&s.t_s, &mut fixed, 1, w, *damping_ratio);
                filter_in_place(&s.t_s, &mut d.val, p, w, *damping_ratio);
            }
        }
        d.fixed = fixed;
        d
    }
}

/// Converts sparse rows to a dense n x p matrix.
fn densify(d: &mut Design) {
    if d.idx.is_empty() {
        return;
    }
    let mut dense = vec![0.0; d.n * d.p];
    for i in 0..d.n {
        for e in 0..d.k {
            dense[i * d.p + d.idx[i * d.k + e] as usize] += d.val[i * d.k + e];
        }
    }
    d.val = dense;
    d.idx = Vec::new();
    d.k = d.p;
}

/// Delays the design by `dl` s: each row becomes the interpolation, at t - dl, of two rows
/// (before the first sample, the first row: a steady start).
fn delay_sparse(t: &[f64], fixed: &mut [f64], d: &mut Design, dl: f64) {
    let n = t.len();
    if dl <= 0.0 || n < 2 {
        return;
    }
    if d.idx.is_empty() {
        delay_in_place(t, fixed, 1, dl);
        delay_in_place(t, &mut d.val, d.p, dl);
        return;
    }
    let k = d.k;
    let (src_i, src_v, src_f) = (d.idx.clone(), d.val.clone(), fixed.to_vec());
    let k2 = 2 * k;
    let mut idx = vec![0u32; n * k2];
    let mut val = vec![0.0; n * k2];
    let mut j = 0usize;
    for i in 0..n {
        let tt = t[i] - dl;
        let (a, b, f) = if tt <= t[0] {
            (0, 0, 0.0)
        } else {
            while j + 1 < n && t[j + 1] < tt {
                j += 1;
            }
            let jb = (j + 1).min(n - 1);
            let f = if jb > j {
                (tt - t[j]) / (t[jb] - t[j])
            } else {
                0.0
            };
            (j, jb, f)
        };
        fixed[i] = src_f[a] * (1.0 - f) + src_f[b] * f;
        for e in 0..k {
            idx[i * k2 + e] = src_i[a * k + e];
            val[i * k2 + e] = src_v[a * k + e] * (1.0 - f);
            idx[i * k2 + k + e] = src_i[b * k + e];
            val[i * k2 + k + e] = src_v[b * k + e] * f;
        }
    }
    d.idx = idx;
    d.val = val;
    d.k = k2;
}

/// Separation state x(t) of a first-order lag over a run (steady at the first sample).
pub fn lag_state(s: &Series, tau1: f64, tau2: f64, a_star: f64, w: f64, k: f64) -> Vec<f64> {
    let n = s.len();
    let u: Vec<f64> = (0..n)
        .map(|i| {
            x0_shape(
                s.alpha_rad[i] - tau2 * s.c_over_v_s[i] * s.alpha_dot_rad_s[i],
                a_star,
                w,
                k,
            )
        })
        .collect();
    if s.is_static() {
        return (0..n)
            .map(|i| x0_shape(s.alpha_rad[i], a_star, w, k))
            .collect();
    }
    let mut x = vec![0.0; n];
    x[0] = u[0];
    for i in 1..n {
        let tau_s = tau1 * s.c_over_v_s[i];
        x[i] = lag_update(x[i - 1], u[i - 1], u[i], tau_s, s.t_s[i] - s.t_s[i - 1]);
    }
    x
}

/// Separation state of the second-order dynamics over a run (steady at the first sample).
pub fn second_order_state(
    s: &Series,
    tau: f64,
    zeta: f64,
    tau2: f64,
    a_star: f64,
    w: f64,
) -> Vec<f64> {
    let n = s.len();
    if s.is_static() {
        return (0..n)
            .map(|i| x0_logistic(s.alpha_rad[i], a_star, w))
            .collect();
    }
    let u: Vec<f64> = (0..n)
        .map(|i| {
            x0_logistic(
                s.alpha_rad[i] - tau2 * s.c_over_v_s[i] * s.alpha_dot_rad_s[i],
                a_star,
                w,
            )
        })
        .collect();
    let mut out = vec![0.0; n];
    let (mut x, mut v) = (u[0], 0.0);
    out[0] = x;
    for i in 1..n {
        let h = s.t_s[i] - s.t_s[i - 1];
        let om = 1.0 / (tau * s.c_over_v_s[i]).max(1e-9);
        let (phi, g0, g1) = second_order_foh(om, zeta, h);
        let du = u[i] - u[i - 1];
        let xn = phi[0] * x + phi[1] * v + g0[0] * u[i - 1] + g1[0] * du;
        let vn = phi[2] * x + phi[3] * v + g0[1] * u[i - 1] + g1[1] * du;
        x = xn;
        v = vn;
        out[i] = x;
    }
    out
}

/// Scale of u = (alpha - alpha_star) / STALL_POLY_SCALE in the second-order stall increment.
pub const STALL_POLY_SCALE_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// The three signals of a second-order stall: for j = 0, 1, 2, the filtered minus the
/// unfiltered input (1 - x0(alpha - tau2 c/V dalpha/dt)) u^j (see [`Effect::SecondOrderStall`]).
pub fn second_order_slots(
    s: &Series,
    tau: f64,
    zeta: f64,
    tau2: f64,
    a_star: f64,
    w: f64,
) -> [Vec<f64>; 3] {
    let n = s.len();
    if s.is_static() {
        return [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    }
    let stall: Vec<f64> = (0..n)
        .map(|i| {
            1.0 - x0_logistic(
                s.alpha_rad[i] - tau2 * s.c_over_v_s[i] * s.alpha_dot_rad_s[i],
                a_star,
                w,
            )
        })
        .collect();
    let u: Vec<f64> = s
        .alpha_rad
        .iter()
        .map(|a| (a - a_star) / STALL_POLY_SCALE_RAD)
        .collect();
    let mut out: [Vec<f64>; 3] = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let steps: Vec<FohStep> = (1..n)
        .map(|i| {
            let h = s.t_s[i] - s.t_s[i - 1];
            let om = 1.0 / (tau * s.c_over_v_s[i]).max(1e-9);
            second_order_foh(om, zeta, h)
        })
        .collect();
    for (j, o) in out.iter_mut().enumerate() {
        let inp: Vec<f64> = (0..n).map(|i| stall[i] * u[i].powi(j as i32)).collect();
        let (mut y, mut v) = (inp[0], 0.0);
        for i in 1..n {
            let (phi, g0, g1) = steps[i - 1];
            let du = inp[i] - inp[i - 1];
            let yn = phi[0] * y + phi[1] * v + g0[0] * inp[i - 1] + g1[0] * du;
            let vn = phi[2] * y + phi[3] * v + g0[1] * inp[i - 1] + g1[1] * du;
            y = yn;
            v = vn;
            o[i] = y - inp[i];
        }
    }
    out
}

/// Branch (0 attached, 1 separated) of a two-branch static hysteresis along a path of alpha,
/// starting on branch `b0`: separated from the first sample at or above `up`, attached again
/// from the first at or below `down` (the switching rule of the truth tunnels and of
/// `core::blocks::hysteresis`).
pub fn hysteresis_branch(alpha: &[f64], up: f64, down: f64, b0: f64) -> Vec<f64> {
    let mut s = b0;
    alpha
        .iter()
        .map(|&a| {
            if a >= up {
                s = 1.0;
            } else if a <= down {
                s = 0.0;
            }
            s
        })
        .collect()
}

/// Whether a run whose first recorded sample is at `a0` may start on either branch: inside
/// the open band (down, up), where the branch is not set by alpha.
pub fn starts_in_band(a0: f64, up: f64, down: f64) -> bool {
    a0 > down && a0 < up
}

/// The initial branch a run starting at `a0` takes when its own samples do not decide: the
/// branch nearest to it (attached below the middle of the band).
pub fn default_initial_branch(a0: f64, up: f64, down: f64) -> f64 {
    if a0 > 0.5 * (up + down) {
        1.0
    } else {
        0.0
    }
}

/// Branch over a run whose record starts at sample `m` of `alpha` (the samples before are a
/// warm-up of the run's own motion): the record starts on `b0` (its estimated initial
/// branch), and so does the warm-up, so that a filter or delay enters the record from the
/// branch the record starts on.
pub fn run_branch(alpha: &[f64], m: usize, up: f64, down: f64, b0: f64) -> Vec<f64> {
    let m = m.min(alpha.len());
    let mut br = hysteresis_branch(&alpha[..m], up, down, b0);
    br.extend(hysteresis_branch(&alpha[m..], up, down, b0));
    br
}

/// Centre and half-width (rad) of a hysteresis band: the jump is a line d0 + d1 (alpha - mid) /
/// half over it.
pub fn band_line(up: f64, down: f64) -> (f64, f64) {
    (0.5 * (up + down), (0.5 * (up - down)).max(1e-6))
}

/// The static table refitted with a hysteresis `(up, down)` (per-run initial branches
/// `initial`, as in [`Effect::StaticHysteresis`]): on the static table's own source runs,
/// grid, weights and smoothing ([`super::baseline::static_fit_extra`]), `C = T(alpha) + b J_s`
/// with b each sample's branch along its run and J_s = d0 + d1 (alpha - mid) / half. Returns
/// T and (d0, d1). Up-and-down static points and sweeps then hold both branches at the
/// same alpha without the table zigzagging between them.
pub fn hysteresis_static(
    series: &[Series],
    train: &[usize],
    up: f64,
    down: f64,
    initial: &[(usize, f64)],
) -> (Table, [f64; 2]) {
    let e = Effect::StaticHysteresis {
        alpha_up_rad: up,
        alpha_down_rad: down,
        static_fit: None,
        initial: initial.to_vec(),
    };
    let branches: std::collections::BTreeMap<usize, Vec<f64>> = train
        .iter()
        .map(|&i| {
            let s = &series[i];
            let b0 = e.initial_branch(s.index, s.alpha_rad.first().copied().unwrap_or(0.0));
            (s.index, hysteresis_branch(&s.alpha_rad, up, down, b0))
        })
        .collect();
    let (mid, half) = band_line(up, down);
    let (t, c, _) = super::baseline::static_fit_extra(
        series,
        train,
        |s, i| s.y[i],
        2,
        |s, i, out| {
            let b = branches.get(&s.index).map_or(0.0, |b| b[i]);
            out[0] = b;
            out[1] = b * (s.alpha_rad[i] - mid) / half;
        },
    );
    (t, [c[0], c[1]])
}

/// Replaces each of the `m` interleaved series in `v` (row-major n x m) by its value at
/// t - d (linear interpolation; before the first sample, the first value: steady start).
fn delay_in_place(t: &[f64], v: &mut [f64], m: usize, d: f64) {
    let n = t.len();
    if d <= 0.0 || n < 2 {
        return;
    }
    let src = v.to_vec();
    let mut j = 0usize;
    for i in 0..n {
        let tt = t[i] - d;
        if tt <= t[0] {
            for c in 0..m {
                v[i * m + c] = src[c];
            }
            continue;
        }
        while j + 1 < n && t[j + 1] < tt {
            j += 1;
        }
        let f = (tt - t[j]) / (t[j + 1] - t[j]);
        for c in 0..m {
            v[i * m + c] = src[j * m + c] * (1.0 - f) + src[(j + 1) * m + c] * f;
        }
    }
}

/// Second-order low-pass of each of the `m` interleaved series (steady start).
fn filter_in_place(t: &[f64], v: &mut [f64], m: usize, w: f64, z: f64) {
    let n = t.len();
    if n < 2 || w.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return;
    }
    let mut x: Vec<f64> = v[0..m].to_vec();
    let mut xd = vec![0.0; m];
    let mut prev_u: Vec<f64> = v[0..m].to_vec();
    let mut cache: Option<(f64, FohStep)> = None;
    for i in 1..n {
        let h = t[i] - t[i - 1];
        let (phi, g0, g1) = match cache {
            Some((hh, step)) if (hh - h).abs() <= 1e-12 * h.abs() => step,
            _ => {
                let step = second_order_foh(w, z, h);
                cache = Some((h, step));
                step
            }
        };
        // Zipped slices (no index checks) so that the columns vectorize.
        let row = &mut v[i * m..(i + 1) * m];
        for (((out, xc), vc), pc) in row.iter_mut().zip(&mut x).zip(&mut xd).zip(&mut prev_u) {
            let u = *out;
            let du = u - *pc;
            let xn = phi[0] * *xc + phi[1] * *vc + g0[0] * *pc + g1[0] * du;
            let vn = phi[2] * *xc + phi[3] * *vc + g0[1] * *pc + g1[1] * du;
            *xc = xn;
            *vc = vn;
            *pc = u;
            *out = xn;
        }
    }
}

/// Result of solving the linear unknowns of a structure on a set of runs.
#[derive(Debug, Clone)]
pub struct LinearFit {
    /// Linear unknowns.
    pub theta: Vec<f64>,
    /// Weighted mean squared residual of the training runs (each run weighs the same).
    pub mse: f64,
}

/// Relative weight of the smoothness penalty on every table (per unit of data weight).
const SMOOTH: f64 = 1e-3;

/// How [`fit_linear_with`] solves the linear unknowns; the default is [`fit_linear`]'s.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FitOptions {
    /// Every run also has a free constant offset (a balance zero), eliminated per run: the
    /// run's weighted means are taken off its normal equations (`A'A - s s'/W`,
    /// `A'b - s m/W`, `s = sum w a_i`, `m = sum w b_i`, `W = sum w`).
    pub run_offsets: bool,
    /// Each table's smoothness penalty relative to its own data weight (its mean diagonal)
    /// instead of the mean diagonal over all unknowns, under which the damping table (q_hat
    /// is small) is smoothed about 150 x harder than the others.
    pub own_weight_smoothing: bool,
}

/// Shares of the linear fit's normal equations summed in parallel: a fixed number, so the
/// order of the sum follows the runs alone, on any number of threads.
const LINEAR_CHUNKS: usize = 8;

/// Solves the linear unknowns on the runs `train` (each run weighs the same in total).
pub fn fit_linear(st: &Structure, series: &[Series], train: &[usize]) -> Option<LinearFit> {
    fit_linear_with(st, series, train, FitOptions::default())
}

/// [`fit_linear`] with `opts`.
pub fn fit_linear_with(
    st: &Structure,
    series: &[Series],
    train: &[usize],
    opts: FitOptions,
) -> Option<LinearFit> {
    let run_offsets = opts.run_offsets;
    let p = st.n_linear();
    let per_run = |ri: usize| {
        let s = &series[ri];
        let d = st.design(s);
        let mut ne = Normal::new(p);
        let mut nz = Vec::new();
        let mut sa = vec![0.0; p];
        let mut sb = 0.0;
        for i in 0..d.n {
            let w = s.fit_weight(i);
            if w == 0.0 {
                continue;
            }
            let b = s.y[i] - d.fixed[i];
            match d.row(i) {
                (Some(ix), v) => {
                    ne.add_sparse(ix, v, b, w);
                    if run_offsets {
                        for (j, x) in ix.iter().zip(v) {
                            sa[*j as usize] += w * x;
                        }
                    }
                }
                (None, v) => {
                    ne.add_row(v, b, w, &mut nz);
                    if run_offsets {
                        for (o, x) in sa.iter_mut().zip(v) {
                            *o += w * x;
                        }
                    }
                }
            }
            sb += w * b;
        }
        if run_offsets && ne.wsum > 0.0 {
            let ww = ne.wsum;
            for a in 0..p {
                if sa[a] == 0.0 {
                    continue;
                }
                for c in 0..p {
                    ne.ata[a * p + c] -= sa[a] * sa[c] / ww;
                }
                ne.atb[a] -= sa[a] * sb / ww;
            }
            ne.btb -= sb * sb / ww;
        }
        ne
    };
    // Fixed chunks of runs, merged in run order: the tree of a rayon reduce follows the work
    // stealing, and f64 sums taken in another order differ in the last bits, so the same data
    // gave different models from run to run.
    let chunk = train.len().div_ceil(LINEAR_CHUNKS).max(1);
    let parts: Vec<Normal> = train
        .par_chunks(chunk)
        .map(|c| {
            c.iter()
                .fold(Normal::new(p), |a, &ri| a.merge(&per_run(ri)))
        })
        .collect();
    let mut ne = parts.iter().fold(Normal::new(p), |a, b| a.merge(b));
    let g = st.grid.len();
    let mean_diag = (0..p).map(|i| ne.ata[i * p + i]).sum::<f64>() / p.max(1) as f64;
    for (_, start, len) in st.table_layout() {
        if len == g {
            let scale = if opts.own_weight_smoothing {
                let own = (start..start + g).map(|i| ne.ata[i * p + i]).sum::<f64>() / g as f64;
                own.max(1e-12 * mean_diag)
            } else {
                mean_diag
            };
            ne.add_smoothness(start, g, SMOOTH * scale.max(1e-30));
        }
    }
    let theta = ne.solve(1e-9)?;
    let mse = ne.rss(&theta) / ne.wsum.max(1e-300);
    Some(LinearFit { theta, mse })
}

/// Prediction of one run.
pub fn predict(st: &Structure, theta: &[f64], s: &Series) -> Vec<f64> {
    let d = st.design(s);
    (0..d.n).map(|i| d.predict(i, theta)).collect()
}

/// Weighted residuals (sqrt(1/n_run) each) of the training runs: the vector a nonlinear
/// least-squares search minimises.
pub fn residual_vector(
    st: &Structure,
    theta: &[f64],
    series: &[Series],
    runs: &[usize],
) -> Vec<f64> {
    residual_vector_with(st, theta, series, runs, false)
}

/// [`residual_vector`]; with `run_offsets` each run's mean residual is taken off (its optimal
/// constant offset, as in [`fit_linear_with`]).
pub fn residual_vector_with(
    st: &Structure,
    theta: &[f64],
    series: &[Series],
    runs: &[usize],
    run_offsets: bool,
) -> Vec<f64> {
    let parts: Vec<Vec<f64>> = runs
        .par_iter()
        .map(|&ri| {
            let s = &series[ri];
            let pr = predict(st, theta, s);
            // the run's weighted mean residual (its optimal offset)
            let wsum: f64 = s.w.iter().sum();
            let mean = if run_offsets && wsum > 0.0 {
                (0..s.len()).map(|i| s.w[i] * (s.y[i] - pr[i])).sum::<f64>() / wsum
            } else {
                0.0
            };
            (0..s.len())
                .map(|i| s.fit_weight(i).sqrt() * (s.y[i] - pr[i] - mean))
                .collect()
        })
        .collect();
    parts.concat()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Phi of an overdamped filter against the spectral form e^{Ah} = sum over the roots l_i
    /// of (A - l_j I) e^{l_i h} / (l_i - l_j), from slow steps to long steps of a fast,
    /// heavily damped filter (where e^{mh} underflows and cosh(rh) overflows), and the DC
    /// gain of the zero-order-hold step (x = u stays put).
    #[test]
    fn overdamped_step_matches_the_spectral_form_on_long_steps() {
        for (f_hz, z, h) in [
            (9.0, 1.3, 1e-3),
            (9.0, 1.3, 0.3),
            (1345.5, 7.37, 0.02),
            (4e4, 30.0, 0.05),
        ] {
            let w = 2.0 * std::f64::consts::PI * f_hz;
            let r = w * (z * z - 1.0f64).sqrt();
            let (l1, l2) = (-z * w + r, -z * w - r);
            let (e1, e2) = ((l1 * h).exp(), (l2 * h).exp());
            let d = l1 - l2;
            let exact = [
                (-l2 * e1 + l1 * e2) / d,
                (e1 - e2) / d,
                -w * w * (e1 - e2) / d,
                ((-2.0 * z * w - l2) * e1 - (-2.0 * z * w - l1) * e2) / d,
            ];
            let (phi, g) = second_order_zoh(w, z, h);
            for k in 0..4 {
                assert!(
                    (phi[k] - exact[k]).abs() <= 1e-9 * exact[k].abs() + 1e-300,
                    "phi[{k}] {} against {} at {f_hz} Hz, z {z}, h {h}",
                    phi[k],
                    exact[k]
                );
            }
            let x = phi[0] + g[0];
            let xd = phi[2] + g[1];
            assert!(
                (x - 1.0).abs() < 1e-9 && xd.abs() < 1e-6 * w,
                "DC: {x}, {xd}"
            );
            let (_, g0, g1) = second_order_foh(w, z, h);
            assert!(g0.iter().chain(&g1).all(|v| v.is_finite()));
        }
    }

    /// The discrete filter against the analytic steady-state response to a sine.
    #[test]
    fn filter_matches_analytic_sine_response() {
        let (fnat, z, fs) = (9.0, 0.26, 1.6);
        let w = 2.0 * std::f64::consts::PI * fnat;
        let ws = 2.0 * std::f64::consts::PI * fs;
        let t: Vec<f64> = (0..4000).map(|i| i as f64 / 250.0).collect();
        let mut v: Vec<f64> = t.iter().map(|t| (ws * t).sin()).collect();
        filter_in_place(&t, &mut v, 1, w, z);
        // H(jws) = w^2 / (w^2 - ws^2 + 2 j z w ws)
        let re = w * w - ws * ws;
        let im = 2.0 * z * w * ws;
        let mag = w * w / re.hypot(im);
        let ph = -im.atan2(re);
        for i in 3000..4000 {
            let exact = mag * (ws * t[i] + ph).sin();
            assert!((v[i] - exact).abs() < 5e-4, "{} {} {}", t[i], v[i], exact);
        }
    }

    /// k = 0 is the logistic; k > 0 keeps x0 = 0.5 at alpha_star, stays monotone and pulls
    /// the shoulders in (x0 closer to 1 below, to 0 above, than the logistic of that width).
    #[test]
    fn x0_shape_is_a_logistic_with_flattened_shoulders() {
        let (a_star, w) = (0.3, 0.04);
        for i in 0..200 {
            let a = 0.1 + 0.002 * i as f64;
            assert_eq!(x0_shape(a, a_star, w, 0.0), x0_logistic(a, a_star, w));
            assert_eq!(x0_shape(a, a_star, w, -0.5), x0_logistic(a, a_star, w));
            let (x, xn) = (
                x0_shape(a, a_star, w, 0.3),
                x0_shape(a + 0.002, a_star, w, 0.3),
            );
            assert!(xn <= x, "not monotone at {a}");
            let l = x0_logistic(a, a_star, w);
            if a < a_star - 1e-9 {
                assert!(x >= l, "{a}: {x} < {l}");
            } else if a > a_star + 1e-9 {
                assert!(x <= l, "{a}: {x} > {l}");
            }
        }
        assert!((x0_shape(a_star, a_star, w, 0.7) - 0.5).abs() < 1e-15);
        // two widths out: z = 2 + 0.3 * 8 = 4.4
        let x = x0_shape(a_star + 2.0 * w, a_star, w, 0.3);
        assert!((x - 1.0 / (1.0 + 4.4f64.exp())).abs() < 1e-15);
    }

    /// With run offsets, adding a constant to every sample of a run changes neither the
    /// tables nor the residuals (the offset is eliminated exactly); without them it does.
    #[test]
    fn run_offsets_absorb_a_constant_per_run() {
        use crate::diagnose::testbed::{campaign, Hidden};
        let h = Hidden::draw(&["separation_lag"], 4);
        let c = campaign(&h, 4);
        let mut series = crate::diagnose::prep::prepare(&c, &c.coefficients[0]).unwrap();
        let grid = Grid::uniform(-0.1, 0.6, 12);
        let st = Structure {
            grid: grid.clone(),
            c_static: Table {
                grid: grid.clone(),
                values: grid.nodes.iter().map(|a| 2.0 * a).collect(),
            },
            static_correction: false,
            effects: vec![Effect::SeparationLag {
                tau1: 5.0,
                tau2: 2.0,
                alpha_star_rad: 0.3,
                width_rad: 0.04,
                x0_cubic: 0.2,
            }],
        };
        let runs: Vec<usize> = (0..series.len()).collect();
        let opts = FitOptions {
            run_offsets: true,
            own_weight_smoothing: false,
        };
        let before = fit_linear_with(&st, &series, &runs, opts).unwrap();
        let plain = fit_linear(&st, &series, &runs).unwrap();
        let r0 = residual_vector_with(&st, &before.theta, &series, &runs, true);
        for (i, s) in series.iter_mut().enumerate() {
            let d = 0.01 * ((i * 7) % 5) as f64 - 0.02;
            s.y.iter_mut().for_each(|y| *y += d);
        }
        let after = fit_linear_with(&st, &series, &runs, opts).unwrap();
        let moved = fit_linear(&st, &series, &runs).unwrap();
        let r1 = residual_vector_with(&st, &after.theta, &series, &runs, true);
        let scale = before.theta.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for (a, b) in before.theta.iter().zip(&after.theta) {
            assert!((a - b).abs() <= 1e-8 * scale, "{a} vs {b}");
        }
        assert!((before.mse - after.mse).abs() <= 1e-9 * before.mse.max(1e-12));
        for (a, b) in r0.iter().zip(&r1) {
            assert!((a - b).abs() < 1e-9);
        }
        // without offsets the tables move to carry the runs' constants
        let shift = plain
            .theta
            .iter()
            .zip(&moved.theta)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(shift > 1e-3 * scale, "tables moved by {shift} only");
        assert!(after.mse <= plain.mse);
    }

    #[test]
    fn lag_update_matches_exponential() {
        // Constant input: x -> u with exp(-dt/tau).
        let x = lag_update(0.0, 1.0, 1.0, 2.0, 0.5);
        assert!((x - (1.0 - (-0.25f64).exp())).abs() < 1e-15);
    }
}

//! ONERA dynamic-stall identification by output error: the core's own ONERA model
//! (`hialpha_core::onera`, Tran & Petot 1981) is simulated over every dynamic training run and
//! its scalars fitted to the measured response by Levenberg-Marquardt.
//!
//! Tables (not fitted here): `C_st` from the quasi-steady identification (static points) and
//! the attached-flow curve `C_lin(alpha) = C_st + c_delta (1 - x0)` of the Goman-Khrabrov fit
//! (the coefficient with the separation point held at 1, i.e. the flow kept attached), so the
//! stall part is driven by `dC = c_delta (1 - x0)`, zero in attached flow.
//!
//! Fitted, per coefficient: `theta = (lambda, s, sigma, a0, a2, r0, r2, e2)` (the core's
//! `OneraParams`, per unit reduced time `2Vt/c`), with `lambda, a0, a2 >= 0` (projected).
//! Residuals: simulated minus measured coefficient at every sample after the first
//! [`super::state_space::SETTLE_S`] seconds of a run (the unknown history before the run
//! decays there). The Jacobian is exact: the core's `CoefficientModel::step` is run with
//! forward-mode dual numbers ([`super::dual::Dual`]) as its float type, so the derivatives go
//! through the core's exact first-order-hold lag update and the matrix exponential of the
//! stall part, and the dual run's values are the `f64` run's to the bit. Runs are simulated in
//! parallel (rayon) and summed in run order (deterministic). Standard errors: the diagonal of
//! `s^2 (J'J)^-1`, `s^2 = S / (N - P)` (white residuals assumed, so they are lower bounds for
//! correlated ones).

#![allow(clippy::needless_range_loop)] // normal-equation index arithmetic

use super::data::Series;
use super::grid::Grid;
use super::linalg::{solve_spd, Cholesky};
use super::state_space::SETTLE_S;
use super::tables::{predict_with, sample, TableModel};
use hialpha_core::model::{CoefficientModel, Dynamics};
use hialpha_core::onera::OneraParams;
use hialpha_core::real::Real;
use hialpha_core::table::Table1;
use hialpha_core::FlowSample;
use rayon::prelude::*;
use serde::Serialize;

/// Number of fitted scalars per coefficient.
pub const NP: usize = 8;
/// Names of the fitted scalars, in `theta` order.
pub const NAMES: [&str; NP] = ["lambda", "s", "sigma", "a0", "a2", "r0", "r2", "e2"];

type D = super::dual::Dual<NP>;

/// Most LM iterations per coefficient.
const MAX_ITERATIONS: usize = 20;
/// LM stops when an accepted step lowers the SSE by less than this fraction (the parameters'
/// standard errors are far larger than what further iterations would change).
const REL_TOL: f64 = 1e-6;

/// The ONERA model of one coefficient, as model.rs holds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OneraCoefficient {
    /// Coefficient name.
    pub name: String,
    /// C_st on the grid.
    pub c_static: Vec<f64>,
    /// C_lin on the grid.
    pub c_linear: Vec<f64>,
    /// `(lambda, s, sigma, a0, a2, r0, r2, e2)`.
    pub theta: [f64; NP],
    /// Standard errors of `theta` (NaN where not identifiable).
    pub theta_se: [f64; NP],
    /// LM iterations taken.
    pub iterations: usize,
    /// RMSE of the fitted residuals.
    pub rmse_fit: f64,
}

/// ONERA models of one or more coefficients on one grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OneraModel {
    /// The grid (rad).
    #[serde(skip)]
    pub grid: Grid,
    /// Reference length c (m).
    pub reference_length_m: f64,
    /// One entry per coefficient.
    pub coefficients: Vec<OneraCoefficient>,
}

fn params<'a, F: Real>(
    x: &'a [F],
    st: &'a [F],
    lin: &'a [F],
    th: &[F; NP],
) -> Option<OneraParams<'a, F>> {
    let c_static = Table1::new(x, st).ok()?;
    let c_linear = Table1::new(x, lin).ok()?;
    Some(OneraParams {
        c_static,
        c_linear,
        lambda: th[0],
        s: th[1],
        sigma: th[2],
        a0: th[3],
        a2: th[4],
        r0: th[5],
        r2: th[6],
        e2: th[7],
    })
}

impl OneraModel {
    /// The core model of coefficient `j`, borrowing the tables.
    pub fn core_model(&self, j: usize) -> anyhow::Result<CoefficientModel<'_, f64>> {
        let c = &self.coefficients[j];
        let g = &self.grid.nodes;
        let p = params(g, &c.c_static, &c.c_linear, &c.theta)
            .ok_or_else(|| anyhow::anyhow!("invalid ONERA tables for {}", c.name))?;
        p.check()
            .map_err(|e| anyhow::anyhow!("ONERA parameters of {}: {e:?}", c.name))?;
        Ok(CoefficientModel::new(Dynamics::Onera(p)))
    }

    /// Simulates coefficient `j` over a run (as [`TableModel::predict`]).
    pub fn predict(&self, j: usize, s: &Series) -> anyhow::Result<Vec<f64>> {
        predict_with(&self.core_model(j)?, s, self.reference_length_m)
    }

    /// Index of coefficient `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.coefficients.iter().position(|c| c.name == name)
    }
}

/// The run's sample k in dual numbers (constants).
fn dual_sample(s: &Series, k: usize) -> FlowSample<D> {
    let f = sample(s, k);
    FlowSample {
        alpha_rad: D::constant(f.alpha_rad),
        alpha_dot_rad_s: D::constant(f.alpha_dot_rad_s),
        q_rad_s: D::constant(f.q_rad_s),
        airspeed_m_s: D::constant(f.airspeed_m_s),
        controls_rad: [D::constant(0.0); 4],
    }
}

struct Acc {
    jtj: [f64; NP * NP],
    jtr: [f64; NP],
    sse: f64,
    count: usize,
}

impl Acc {
    fn new() -> Self {
        Acc {
            jtj: [0.0; NP * NP],
            jtr: [0.0; NP],
            sse: 0.0,
            count: 0,
        }
    }
}

struct Problem<'a> {
    grid: &'a Grid,
    c_m: f64,
    c_static: &'a [f64],
    c_linear: &'a [f64],
    runs: &'a [Series],
    j: usize,
}

impl Problem<'_> {
    /// SSE (and J'J, J'r with `jac`) of one run; `None` when a step fails.
    fn run(&self, s: &Series, th: &[f64; NP], jac: bool) -> Option<Acc> {
        let mut acc = Acc::new();
        let t0 = s.t_s[0];
        if jac {
            let x: Vec<D> = self.grid.nodes.iter().map(|&v| D::constant(v)).collect();
            let st: Vec<D> = self.c_static.iter().map(|&v| D::constant(v)).collect();
            let lin: Vec<D> = self.c_linear.iter().map(|&v| D::constant(v)).collect();
            let thd: [D; NP] = core::array::from_fn(|i| D::variable(th[i], i));
            let m = CoefficientModel::new(Dynamics::Onera(params(&x, &st, &lin, &thd)?));
            let c_m = D::constant(self.c_m);
            let mut state = m.initial_state(&dual_sample(s, 0), c_m).ok()?;
            for k in 1..s.len() {
                let dt = D::constant(s.t_s[k] - s.t_s[k - 1]);
                let o = m.step(&mut state, &dual_sample(s, k), c_m, dt).ok()?;
                if s.t_s[k] - t0 < SETTLE_S {
                    continue;
                }
                let r = o.value.v - s.y[self.j][k];
                acc.sse += r * r;
                acc.count += 1;
                let g = &o.value.d;
                for a in 0..NP {
                    acc.jtr[a] += g[a] * r;
                    for b in 0..=a {
                        acc.jtj[a * NP + b] += g[a] * g[b];
                    }
                }
            }
            for a in 0..NP {
                for b in 0..a {
                    acc.jtj[b * NP + a] = acc.jtj[a * NP + b];
                }
            }
        } else {
            let m = CoefficientModel::new(Dynamics::Onera(params(
                &self.grid.nodes,
                self.c_static,
                self.c_linear,
                th,
            )?));
            let p = predict_with(&m, s, self.c_m).ok()?;
            for k in 1..s.len() {
                if s.t_s[k] - t0 < SETTLE_S {
                    continue;
                }
                let r = p[k] - s.y[self.j][k];
                acc.sse += r * r;
                acc.count += 1;
            }
        }
        Some(acc)
    }

    fn total(&self, th: &[f64; NP], jac: bool) -> Option<Acc> {
        let parts: Vec<Option<Acc>> = self.runs.par_iter().map(|s| self.run(s, th, jac)).collect();
        let mut acc = Acc::new();
        for p in parts {
            let p = p?;
            for (a, b) in acc.jtj.iter_mut().zip(&p.jtj) {
                *a += b;
            }
            for (a, b) in acc.jtr.iter_mut().zip(&p.jtr) {
                *a += b;
            }
            acc.sse += p.sse;
            acc.count += p.count;
        }
        acc.sse.is_finite().then_some(acc)
    }
}

/// `lambda, a0, a2 >= 0`; every scalar within +-1e3 (far beyond physical values, it keeps a
/// wild step from overflowing the stall part).
fn project(th: &mut [f64; NP]) {
    for v in th.iter_mut() {
        *v = v.clamp(-1e3, 1e3);
    }
    for i in [0, 3, 4] {
        th[i] = th[i].max(0.0);
    }
}

/// (theta, SSE, residual count, iterations, J'J at theta).
type LmResult = ([f64; NP], f64, usize, usize, [f64; NP * NP]);

/// Levenberg-Marquardt from `th0`.
fn levenberg_marquardt(pr: &Problem, th0: [f64; NP]) -> Option<LmResult> {
    let mut th = th0;
    let mut acc = pr.total(&th, true)?;
    let mut mu = 1e-3;
    let mut iterations = 0;
    for it in 0..MAX_ITERATIONS {
        iterations = it + 1;
        let mut improved = false;
        let mut converged = false;
        for _ in 0..10 {
            let mut m = acc.jtj;
            for a in 0..NP {
                // Marquardt's scaling, with a floor so an insensitive parameter stays put.
                m[a * NP + a] += mu * acc.jtj[a * NP + a].max(1e-9 * (1.0 + acc.sse));
            }
            let neg: Vec<f64> = acc.jtr.iter().map(|v| -v).collect();
            let Some(d) = solve_spd(&m, &neg, NP) else {
                mu *= 10.0;
                continue;
            };
            let mut trial = th;
            for a in 0..NP {
                trial[a] += d[a];
            }
            project(&mut trial);
            match pr.total(&trial, false) {
                Some(t) if t.sse < acc.sse => {
                    converged = acc.sse - t.sse < REL_TOL * acc.sse;
                    th = trial;
                    mu = (mu / 4.0).max(1e-12);
                    improved = true;
                    break;
                }
                _ => mu *= 4.0,
            }
        }
        if !improved {
            break;
        }
        acc = pr.total(&th, true)?;
        if converged {
            break;
        }
    }
    Some((th, acc.sse, acc.count, iterations, acc.jtj))
}

/// Starting points: from the Goman-Khrabrov fit (a critically damped stall part whose time
/// constant is the lag's, `omega = 1 / tau1` in reduced time `2Vt/c`, since tau1 is in c/V),
/// and the order of the published airfoil values (Petot 1989).
fn starts(tau1: f64) -> [[f64; NP]; 2] {
    let w = 1.0 / tau1.max(0.05);
    [
        [0.17, 0.0, 0.0, 2.0 * w, 0.0, w, 0.0, 0.0],
        [0.17, 0.0, 0.0, 0.25, 0.1, 0.2, 0.1, -0.6],
    ]
}

/// Fits the ONERA scalars of every coefficient of the Goman-Khrabrov model `ss` (whose static
/// and attached-flow curves it takes) to the dynamic training runs.
pub fn identify(ss: &TableModel, runs: &[Series]) -> anyhow::Result<OneraModel> {
    identify_from(ss, runs, &[])
}

/// [`identify`] with more starting points (`[lambda, s, sigma, a0, a2, r0, r2, e2]`, e.g. from
/// another model of the same data) beside its own; LM runs from the start of least SSE.
pub fn identify_from(
    ss: &TableModel,
    runs: &[Series],
    extra_starts: &[[f64; NP]],
) -> anyhow::Result<OneraModel> {
    if runs.is_empty() {
        anyhow::bail!("onera: no dynamic training run (oscillation, sweep or free) to fit");
    }
    let lag = ss
        .lag
        .as_ref()
        .ok_or_else(|| anyhow::anyhow!("onera: the Goman-Khrabrov fit has no lag tables"))?;
    let mut coefficients = Vec::new();
    for (j, c) in ss.coefficients.iter().enumerate() {
        let c_linear: Vec<f64> = c
            .c_static
            .iter()
            .zip(&c.c_delta)
            .zip(&lag.x0)
            .map(|((s, d), x)| s + d * (1.0 - x))
            .collect();
        let pr = Problem {
            grid: &ss.grid,
            c_m: ss.reference_length_m,
            c_static: &c.c_static,
            c_linear: &c_linear,
            runs,
            j,
        };
        // LM from the better start (the starts are compared by their plain f64 SSE, which
        // costs a ninth of a Jacobian pass).
        let mut start: Option<([f64; NP], f64)> = None;
        for s0 in starts(lag.tau1)
            .into_iter()
            .chain(extra_starts.iter().copied())
        {
            if let Some(a) = pr.total(&s0, false) {
                if start.as_ref().is_none_or(|b| a.sse < b.1) {
                    start = Some((s0, a.sse));
                }
            }
        }
        let (theta, sse, count, iterations, jtj) = start
            .and_then(|(s0, _)| levenberg_marquardt(&pr, s0))
            .ok_or_else(|| anyhow::anyhow!("onera: {}: the starts failed to simulate", c.name))?;
        let dof = count.saturating_sub(NP).max(1) as f64;
        let s2 = sse / dof;
        let theta_se = match Cholesky::new(&jtj, NP) {
            Some(ch) => {
                let d = ch.inverse_diagonal();
                core::array::from_fn(|i| (s2 * d[i]).max(0.0).sqrt())
            }
            None => [f64::NAN; NP],
        };
        coefficients.push(OneraCoefficient {
            name: c.name.clone(),
            c_static: c.c_static.clone(),
            c_linear,
            theta,
            theta_se,
            iterations,
            rmse_fit: (sse / count.max(1) as f64).sqrt(),
        });
    }
    Ok(OneraModel {
        grid: ss.grid.clone(),
        reference_length_m: ss.reference_length_m,
        coefficients,
    })
}

//! Goman-Khrabrov (state-space) identification by output error: the whole response of every
//! dynamic training run is simulated and fitted to the measured one.
//!
//! Model (the core's `separation_lag`): `tau1 dx/dt + x = x0(alpha - tau2 dalpha/dt)` with tau
//! in c/V, `C = C_st(alpha) + c_delta(alpha) (x - x0(alpha)) + C_q(alpha) q_hat`, and
//! `x0(alpha) = 1 / (1 + exp((alpha - alpha_star) / width))` sampled on the table grid (so
//! alpha_star is where x0 = 0.5). C_st comes from the quasi-steady identification (static
//! points); the separation state is shared by all fitted coefficients.
//!
//! Parameters: alpha_star, width, tau1, tau2 (shared) and, per coefficient, the c_delta and
//! C_q tables on the grid. Levenberg-Marquardt on the weighted sum of squares (each
//! coefficient's residual divided by its quasi-steady residual RMS) plus a second-difference
//! smoothing penalty on the tables. The Jacobian is exact (forward sensitivities): the
//! discrete state update is the core's first-order-hold exponential step
//! `x' = x + (E-1)(x - u0) + g (u1 - u0)`, `E = exp(-a)`, `a = dt/(tau1 c/V)`,
//! `g = 1 - (1-E)/a`, differentiated with respect to alpha_star, width, tau1, tau2 and carried
//! along the run. Runs are simulated in parallel (rayon) and summed in run order, so the result
//! is deterministic. Standard errors: `s^2 (J'J + R)^-1`, `s^2 = S / (N - P)`.

#![allow(clippy::needless_range_loop)] // index arithmetic over matrices reads better as loops

use super::data::Series;
use super::grid::{add_smoothing, Grid, D2R};
use super::linalg::Cholesky;
use super::tables::{sigmoid_table, CoefficientTables, Form, LagTables, TableModel};
use rayon::prelude::*;
use serde::Serialize;

/// Number of shared (nonlinear) parameters: alpha_star, width, tau1, tau2.
const NL: usize = 4;

/// The first SETTLE_S seconds of every run are simulated but not fitted: the run's history
/// before its first sample (the state's lag) is unknown, and its decaying transient would
/// otherwise bias tau1 and tau2.
pub const SETTLE_S: f64 = 0.2;

/// Result of the fit.
#[derive(Debug, Clone)]
pub struct StateSpaceFit {
    /// The model.
    pub model: TableModel,
    /// Estimates and standard errors of the shared parameters.
    pub parameters: LagParameters,
    /// LM iterations taken.
    pub iterations: usize,
    /// Final weighted objective.
    pub objective: f64,
    /// Residual weights used (1/sigma of each coefficient).
    pub weights: Vec<f64>,
}

/// Shared parameters in user units, with standard errors.
#[derive(Debug, Clone, Serialize)]
pub struct LagParameters {
    /// tau1 (c/V).
    pub tau1: f64,
    /// Standard error of tau1.
    pub tau1_se: f64,
    /// tau2 (c/V).
    pub tau2: f64,
    /// Standard error of tau2.
    pub tau2_se: f64,
    /// alpha where x0 = 0.5 (deg).
    pub alpha_star_deg: f64,
    /// Standard error (deg).
    pub alpha_star_deg_se: f64,
    /// Sigmoid width (deg).
    pub width_deg: f64,
    /// Standard error (deg).
    pub width_deg_se: f64,
}

struct Setup<'a> {
    grid: &'a Grid,
    weights: Vec<f64>,
    n: usize,
    nc: usize,
    p: usize,
    /// The runs' data that does not depend on the parameters, computed once.
    prep: Vec<Prepared>,
}

/// One run's parameter-independent data, per sample k.
struct Prepared {
    /// alpha (rad).
    alpha: Vec<f64>,
    /// Reduced alpha rate alpha_dot c/(2V) and pitch rate q c/(2V).
    adh: Vec<f64>,
    qh: Vec<f64>,
    /// dt / (c/V) over the step ending at k (reduced time step; 0 at k = 0).
    dt_red: Vec<f64>,
    /// Table interval and weight of alpha.
    loc: Vec<(usize, f64)>,
    /// Whether the sample is fitted (after [`SETTLE_S`]).
    fit: Vec<bool>,
    /// y_j - C_st_j(alpha), at `k * nc + j`.
    yres: Vec<f64>,
}

impl<'a> Setup<'a> {
    fn new(
        grid: &'a Grid,
        c_m: f64,
        statics: &[Vec<f64>],
        weights: Vec<f64>,
        runs: &[Series],
    ) -> Self {
        let n = grid.len();
        let nc = weights.len();
        let prep = runs
            .iter()
            .map(|s| {
                let len = s.len();
                let mut p = Prepared {
                    alpha: s.alpha_rad.clone(),
                    adh: Vec::with_capacity(len),
                    qh: Vec::with_capacity(len),
                    dt_red: Vec::with_capacity(len),
                    loc: Vec::with_capacity(len),
                    fit: Vec::with_capacity(len),
                    yres: Vec::with_capacity(len * nc),
                };
                for k in 0..len {
                    let a = s.alpha_rad[k];
                    let v = s.airspeed_m_s[k].abs().max(0.5);
                    let half_cv = c_m / (2.0 * v);
                    p.adh.push(s.alpha_dot_rad_s[k] * half_cv);
                    p.qh.push(s.q_rad_s[k] * half_cv);
                    p.dt_red.push(if k == 0 {
                        0.0
                    } else {
                        (s.t_s[k] - s.t_s[k - 1]) * v / c_m
                    });
                    let (i, w) = grid.locate(a);
                    p.loc.push((i, w));
                    p.fit.push(s.t_s[k] - s.t_s[0] >= SETTLE_S);
                    for (j, st) in statics[..nc].iter().enumerate() {
                        let cst = (1.0 - w) * st[i] + w * st[i + 1];
                        p.yres.push(s.y[j][k] - cst);
                    }
                }
                p
            })
            .collect();
        Setup {
            grid,
            weights,
            n,
            nc,
            p: NL + 2 * n * nc,
            prep,
        }
    }
    fn off_delta(&self, j: usize) -> usize {
        NL + 2 * self.n * j
    }
    fn off_q(&self, j: usize) -> usize {
        NL + 2 * self.n * j + self.n
    }
}

/// Normal-equation pieces of a set of runs, kept in the problem's block structure.
///
/// A coefficient's residual row is `wt_j (C_st + cd_j (x - xa) + cq_j q_hat - y_j)`: its table
/// part is `wt_j f` with `f = [(1-w)(x-xa), w(x-xa), (1-w) q_hat, w q_hat]` on the coefficient's
/// own nodes, and its shared part is `wt_j cd_j e` with `e` the sensitivity of `x - xa` to
/// (alpha_star, width, tau1, tau2). `f` and `e` do not depend on the coefficient, so
/// - the table block of J'J is block diagonal, block j = `wt_j^2 G`, `G = sum f f'` (one
///   Gram matrix for all coefficients, accumulated once),
/// - the shared block is `sum (sum_j wt_j^2 cd_j^2) e e'`,
/// - the coupling of the shared parameters with table j is `sum wt_j^2 cd_j e f'`.
struct Acc {
    /// Table Gram matrix G (n2 x n2, coefficient-local order: c_delta nodes, then C_q nodes).
    g: Vec<f64>,
    /// Shared block of J'J (NL x NL).
    hnn: [f64; NL * NL],
    /// Coupling blocks, coefficient j at `j * NL * n2`, row a (shared), column (local table).
    hnl: Vec<f64>,
    /// J'r (P, global parameter order).
    jtr: Vec<f64>,
    sse: f64,
    count: usize,
}

impl Acc {
    fn new(su: &Setup, with_jac: bool) -> Self {
        let n2 = 2 * su.n;
        let z = |len: usize| if with_jac { vec![0.0; len] } else { Vec::new() };
        Acc {
            g: z(n2 * n2),
            hnn: [0.0; NL * NL],
            hnl: z(su.nc * NL * n2),
            jtr: z(su.p),
            sse: 0.0,
            count: 0,
        }
    }
    fn add(&mut self, o: &Acc) {
        for (a, b) in self.g.iter_mut().zip(&o.g) {
            *a += b;
        }
        for (a, b) in self.hnn.iter_mut().zip(&o.hnn) {
            *a += b;
        }
        for (a, b) in self.hnl.iter_mut().zip(&o.hnl) {
            *a += b;
        }
        for (a, b) in self.jtr.iter_mut().zip(&o.jtr) {
            *a += b;
        }
        self.sse += o.sse;
        self.count += o.count;
    }
}

/// Simulates one run and accumulates the normal-equation pieces (when `jac`) and the weighted
/// SSE. `linear_only`: the shared parameters' blocks are left out (the linear sub-problem).
fn run_acc_into(
    su: &Setup,
    theta: &[f64],
    s: &Prepared,
    jac: bool,
    linear_only: bool,
    acc: &mut Acc,
) {
    let g = su.grid;
    let n = su.n;
    let n2 = 2 * n;
    let (astar, width, tau1, tau2) = (theta[0], theta[1], theta[2], theta[3]);
    let sig = sigmoid_table(g, astar, width);
    let ds_da: Vec<f64> = sig.iter().map(|v| v * (1.0 - v) / width).collect();
    let ds_dw: Vec<f64> = sig
        .iter()
        .zip(&g.nodes)
        .map(|(v, a)| v * (1.0 - v) * (a - astar) / (width * width))
        .collect();
    let mut x = 0.0;
    let mut dx = [0.0; NL];
    let mut u_prev = 0.0;
    let mut du_prev = [0.0; NL];
    let (lo, hi) = (g.nodes[0], g.nodes[n - 1]);
    for k in 0..s.adh.len() {
        let adh = s.adh[k];
        let qh = s.qh[k];
        let z = s.alpha[k] - 2.0 * tau2 * adh;
        // x0 table at z: value, derivatives by alpha_star and width, slope (0 outside)
        let (iz, wz) = g.locate(z);
        let u = (1.0 - wz) * sig[iz] + wz * sig[iz + 1];
        let du_a = (1.0 - wz) * ds_da[iz] + wz * ds_da[iz + 1];
        let du_w = (1.0 - wz) * ds_dw[iz] + wz * ds_dw[iz + 1];
        let slope = if z < lo || z > hi {
            0.0
        } else {
            (sig[iz + 1] - sig[iz]) / (g.nodes[iz + 1] - g.nodes[iz])
        };
        let du = [du_a, du_w, 0.0, -2.0 * adh * slope];
        if k == 0 {
            x = u;
            dx = du;
        } else {
            let aa = s.dt_red[k] / tau1;
            let em1 = libm::expm1(-aa);
            let gg = 1.0 + em1 / aa;
            let xn = x + em1 * (x - u_prev) + gg * (u - u_prev);
            if !linear_only {
                let dem1 = -(1.0 + em1);
                let dg = (dem1 * aa - em1) / (aa * aa);
                let da_dtau1 = -aa / tau1;
                let mut dxn = [0.0; NL];
                for m in 0..NL {
                    dxn[m] = dx[m] * (1.0 + em1) - du_prev[m] * (em1 + gg) + du[m] * gg;
                }
                dxn[2] += (dem1 * (x - u_prev) + dg * (u - u_prev)) * da_dtau1;
                dx = dxn;
            }
            x = xn;
        }
        u_prev = u;
        du_prev = du;
        if !s.fit[k] {
            continue;
        }
        let (i, w) = s.loc[k];
        let xa = (1.0 - w) * sig[i] + w * sig[i + 1];
        let dxa_a = (1.0 - w) * ds_da[i] + w * ds_da[i + 1];
        let dxa_w = (1.0 - w) * ds_dw[i] + w * ds_dw[i + 1];
        let xd = x - xa;
        let li = [i, i + 1, n + i, n + i + 1];
        let fv = [(1.0 - w) * xd, w * xd, (1.0 - w) * qh, w * qh];
        let e = [dx[0] - dxa_a, dx[1] - dxa_w, dx[2], dx[3]];
        if jac {
            for (r1, &l1) in li.iter().enumerate() {
                let row = &mut acc.g[l1 * n2..(l1 + 1) * n2];
                for (r2, &l2) in li.iter().enumerate() {
                    row[l2] += fv[r1] * fv[r2];
                }
            }
        }
        let mut c2 = 0.0;
        let mut cr = 0.0;
        for j in 0..su.nc {
            let od = su.off_delta(j);
            let oq = su.off_q(j);
            let cd = (1.0 - w) * theta[od + i] + w * theta[od + i + 1];
            let cq = (1.0 - w) * theta[oq + i] + w * theta[oq + i + 1];
            let wt = su.weights[j];
            let r = wt * (cd * xd + cq * qh - s.yres[k * su.nc + j]);
            acc.sse += r * r;
            acc.count += 1;
            if !jac {
                continue;
            }
            let wr = wt * r;
            for (&l, f) in li.iter().zip(&fv) {
                acc.jtr[od + l] += f * wr;
            }
            if !linear_only {
                let c = wt * cd;
                c2 += c * c;
                cr += c * r;
                let cw = c * wt;
                let blk = &mut acc.hnl[j * NL * n2..(j + 1) * NL * n2];
                for (q, ea) in e.iter().enumerate() {
                    let row = &mut blk[q * n2..(q + 1) * n2];
                    let ce = cw * ea;
                    for (&l, f) in li.iter().zip(&fv) {
                        row[l] += ce * f;
                    }
                }
            }
        }
        if jac && !linear_only {
            for q in 0..NL {
                acc.jtr[q] += cr * e[q];
                for t in 0..NL {
                    acc.hnn[q * NL + t] += c2 * e[q] * e[t];
                }
            }
        }
    }
}

/// Runs are summed in [`CHUNKS`] fixed contiguous chunks (each accumulated in run order, the
/// chunks then added in order), so the result does not depend on the thread count, and only
/// a few accumulators are allocated and added per pass.
const CHUNKS: usize = 8;

fn total(su: &Setup, theta: &[f64], jac: bool, linear_only: bool) -> Acc {
    let size = su.prep.len().div_ceil(CHUNKS).max(1);
    let parts: Vec<Acc> = su
        .prep
        .par_chunks(size)
        .map(|chunk| {
            let mut acc = Acc::new(su, jac);
            for s in chunk {
                run_acc_into(su, theta, s, jac, linear_only, &mut acc);
            }
            acc
        })
        .collect();
    let mut acc = Acc::new(su, jac);
    for p in &parts {
        acc.add(p);
    }
    acc
}

/// The penalty of one coefficient's tables (2n x 2n, local order): second-difference
/// smoothing of c_delta and C_q, and a tiny ridge. The shared parameters are not penalised,
/// so the full penalty matrix is block diagonal with this block once per coefficient.
fn penalty(su: &Setup, mu: f64) -> Vec<f64> {
    let n2 = 2 * su.n;
    let mut r = vec![0.0; n2 * n2];
    add_smoothing(&mut r, n2, 0, su.n, mu);
    add_smoothing(&mut r, n2, su.n, su.n, mu);
    for i in 0..n2 {
        r[i * n2 + i] += 1e-6;
    }
    r
}

/// theta_j' R theta_j summed over the coefficients, and R theta (table part, global order).
fn pen_value(su: &Setup, r: &[f64], theta: &[f64]) -> (f64, Vec<f64>) {
    let n2 = 2 * su.n;
    let mut rt = vec![0.0; su.p];
    let mut v = 0.0;
    for j in 0..su.nc {
        let o = su.off_delta(j);
        for i in 0..n2 {
            let mut s = 0.0;
            for k in 0..n2 {
                s += r[i * n2 + k] * theta[o + k];
            }
            rt[o + i] = s;
            v += theta[o + i] * s;
        }
    }
    (v, rt)
}

/// Table block j of the penalised normal matrix: `wt_j^2 G + R`.
fn table_block(su: &Setup, acc: &Acc, r: &[f64], j: usize) -> Vec<f64> {
    let w2 = su.weights[j] * su.weights[j];
    acc.g.iter().zip(r).map(|(g, r)| w2 * g + r).collect()
}

/// Bounds of the shared parameters: alpha_star within the grid, width 0.5..20 deg,
/// tau1 0.01..200, tau2 -20..100 (c/V).
fn clamp(theta: &mut [f64], grid: &Grid) {
    let lo = grid.nodes[0];
    let hi = grid.nodes[grid.len() - 1];
    theta[0] = theta[0].clamp(lo, hi);
    theta[1] = theta[1].clamp(0.5 * D2R, 20.0 * D2R);
    theta[2] = theta[2].clamp(0.01, 200.0);
    theta[3] = theta[3].clamp(-20.0, 100.0);
}

/// Solves the linear sub-problem (tables) for fixed shared parameters, in place; one small
/// system per coefficient (the table block is block diagonal).
fn solve_linear(su: &Setup, theta: &mut [f64], r: &[f64]) -> f64 {
    let n2 = 2 * su.n;
    let acc = total(su, theta, true, true);
    let (pen, rt) = pen_value(su, r, theta);
    // The objective is quadratic in the tables: f(d) = f0 - 2 g'd + d'Hd with g = -(J'r + R theta);
    // at the minimizer d = H^-1 g it is f0 - g'd.
    let f0 = acc.sse + pen;
    let mut steps = Vec::with_capacity(su.nc);
    let mut gd = 0.0;
    for j in 0..su.nc {
        let o = su.off_delta(j);
        let h = table_block(su, &acc, r, j);
        let g: Vec<f64> = (0..n2).map(|i| -(acc.jtr[o + i] + rt[o + i])).collect();
        let Some(d) = super::linalg::solve_spd(&h, &g, n2) else {
            return f0;
        };
        gd += g.iter().zip(&d).map(|(a, b)| a * b).sum::<f64>();
        steps.push(d);
    }
    for (j, d) in steps.iter().enumerate() {
        let o = su.off_delta(j);
        for i in 0..n2 {
            theta[o + i] += d[i];
        }
    }
    (f0 - gd).max(0.0)
}

/// The Schur complement of the table blocks in the penalised normal matrix,
/// `S = H_nn - sum_j H_nj H_jj^-1 H_jn`, and the reduced gradient `g_n - sum_j H_nj H_jj^-1 g_j`
/// (`g = J'r + R theta`). `None` when a table block is not positive definite.
fn schur(su: &Setup, acc: &Acc, r: &[f64], theta: &[f64]) -> Option<([f64; NL * NL], [f64; NL])> {
    let n2 = 2 * su.n;
    let (_, rt) = pen_value(su, r, theta);
    let mut hred = acc.hnn;
    let mut gred = [0.0; NL];
    gred.copy_from_slice(&acc.jtr[..NL]);
    for j in 0..su.nc {
        let o = su.off_delta(j);
        let chol = Cholesky::new(&table_block(su, acc, r, j), n2)?;
        let blk = &acc.hnl[j * NL * n2..(j + 1) * NL * n2];
        let gl: Vec<f64> = (0..n2).map(|i| acc.jtr[o + i] + rt[o + i]).collect();
        let xg = chol.solve(&gl);
        for a in 0..NL {
            let xa = chol.solve(&blk[a * n2..(a + 1) * n2]);
            for b in 0..NL {
                let hb: f64 = blk[b * n2..(b + 1) * n2]
                    .iter()
                    .zip(&xa)
                    .map(|(h, x)| h * x)
                    .sum();
                hred[b * NL + a] -= hb;
            }
            let ga: f64 = blk[a * n2..(a + 1) * n2]
                .iter()
                .zip(&xg)
                .map(|(h, x)| h * x)
                .sum();
            gred[a] -= ga;
        }
    }
    Some((hred, gred))
}

/// Levenberg-Marquardt on the shared parameters, the tables projected out (variable
/// projection): at every trial the tables are solved exactly, and the step uses the Schur
/// complement of the full normal matrix, H_nn - H_nl H_ll^-1 H_ln.
fn levenberg_marquardt(
    su: &Setup,
    r: &[f64],
    obj0: f64,
    theta0: Vec<f64>,
) -> (f64, Vec<f64>, usize) {
    let grid = su.grid;
    let mut obj = obj0;
    let mut theta = theta0;
    let mut lambda = 1e-3;
    let mut iterations = 0;
    for it in 0..40 {
        iterations = it + 1;
        let acc = total(su, &theta, true, false);
        let Some((hred, gred)) = schur(su, &acc, r, &theta) else {
            break;
        };
        let mut improved = false;
        let mut converged = false;
        for _ in 0..12 {
            let mut m = hred;
            for a in 0..NL {
                m[a * NL + a] += lambda * hred[a * NL + a].max(1e-12);
            }
            let neg: Vec<f64> = gred.iter().map(|v| -v).collect();
            let Some(d) = super::linalg::solve_spd(&m, &neg, NL) else {
                lambda *= 10.0;
                continue;
            };
            let mut trial = theta.clone();
            for a in 0..NL {
                trial[a] += d[a];
            }
            clamp(&mut trial, grid);
            let tobj = solve_linear(su, &mut trial, r);
            if tobj.is_finite() && tobj < obj {
                converged = (obj - tobj) < 1e-9 * obj.max(1e-300);
                theta = trial;
                obj = tobj;
                lambda = (lambda / 4.0).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 4.0;
        }
        if !improved || converged {
            break;
        }
    }
    (obj, theta, iterations)
}

/// Fits the model. `statics`: C_st tables (from the quasi-steady fit), `weights`: 1/sigma per
/// coefficient, `runs`: dynamic training runs.
pub fn identify(
    grid: &Grid,
    c_m: f64,
    names: &[String],
    statics: Vec<Vec<f64>>,
    weights: Vec<f64>,
    runs: &[Series],
) -> anyhow::Result<StateSpaceFit> {
    if runs.is_empty() {
        anyhow::bail!("state_space: no dynamic training run (oscillation, sweep or free) to fit");
    }
    let n = grid.len();
    let nc = names.len();
    if statics.len() != nc || weights.len() != nc {
        anyhow::bail!(
            "state_space: {nc} coefficients but {} static tables and {} weights",
            statics.len(),
            weights.len()
        );
    }
    let su = Setup::new(grid, c_m, &statics, weights, runs);
    let p = su.p;
    let r = penalty(&su, 1.0);
    // Start: a small grid over (alpha_star, tau1, tau2), tables solved exactly for each.
    let (lo, hi) = {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for s in runs {
            for &a in &s.alpha_rad {
                lo = lo.min(a);
                hi = hi.max(a);
            }
        }
        (lo, hi)
    };
    // The starts are independent: solved in parallel, collected in grid order.
    let grid_points: Vec<(f64, f64, f64)> = (0..7)
        .flat_map(|ia| {
            let astar = lo + (hi - lo) * (0.15 + 0.75 * ia as f64 / 6.0);
            [(2.0, 0.5), (2.0, 3.0), (6.0, 0.5), (6.0, 3.0)].map(|(t1, t2)| (astar, t1, t2))
        })
        .collect();
    let mut starts: Vec<(f64, Vec<f64>)> = grid_points
        .par_iter()
        .map(|&(astar, t1, t2)| {
            let mut th = vec![0.0; p];
            th[0] = astar;
            th[1] = 3.0 * D2R;
            th[2] = t1;
            th[3] = t2;
            let obj = solve_linear(&su, &mut th, &r);
            (obj, th)
        })
        .filter(|(obj, _)| obj.is_finite())
        .collect();
    starts.sort_by(|a, b| a.0.total_cmp(&b.0));
    // LM from the best start of each of the two best distinct alpha_star values: the
    // separation state can also be placed where the data hardly see it (a local minimum).
    let mut chosen: Vec<(f64, Vec<f64>)> = Vec::new();
    for st in starts {
        if chosen.len() == 2 {
            break;
        }
        if chosen.iter().all(|c| c.1[0] != st.1[0]) {
            chosen.push(st);
        }
    }
    if chosen.is_empty() {
        anyhow::bail!("state_space: no finite start");
    }
    let fits: Vec<(f64, Vec<f64>, usize)> = chosen
        .into_par_iter()
        .map(|(obj0, th0)| levenberg_marquardt(&su, &r, obj0, th0))
        .collect();
    let mut best: Option<(f64, Vec<f64>, usize)> = None;
    for (o, th, it) in fits {
        if best.as_ref().is_none_or(|b| o < b.0) {
            best = Some((o, th, it));
        }
    }
    let (obj, theta, iterations) = best.ok_or_else(|| anyhow::anyhow!("state_space: no fit"))?;
    let acc = total(&su, &theta, true, false);
    let dof = (acc.count as f64 - p as f64).max(1.0);
    let s2 = obj / dof;
    // The shared parameters' block of (J'J + R)^-1 is the inverse of the Schur complement of
    // the table blocks.
    let var = match schur(&su, &acc, &r, &theta).and_then(|(s, _)| Cholesky::new(&s, NL)) {
        Some(c) => c.inverse_diagonal().iter().map(|v| v * s2).collect(),
        None => vec![f64::NAN; NL],
    };
    let se = |i: usize| var[i].max(0.0).sqrt();
    let parameters = LagParameters {
        tau1: theta[2],
        tau1_se: se(2),
        tau2: theta[3],
        tau2_se: se(3),
        alpha_star_deg: theta[0] / D2R,
        alpha_star_deg_se: se(0) / D2R,
        width_deg: theta[1] / D2R,
        width_deg_se: se(1) / D2R,
    };
    let coefficients = names
        .iter()
        .enumerate()
        .map(|(j, name)| CoefficientTables {
            name: name.clone(),
            c_static: statics[j].clone(),
            c_q: theta[su.off_q(j)..su.off_q(j) + n].to_vec(),
            c_alpha_dot: vec![0.0; n],
            c_delta: theta[su.off_delta(j)..su.off_delta(j) + n].to_vec(),
        })
        .collect();
    let model = TableModel {
        form: Form::SeparationLag,
        grid: grid.clone(),
        reference_length_m: c_m,
        coefficients,
        lag: Some(LagTables {
            x0: sigmoid_table(grid, theta[0], theta[1]),
            tau1: theta[2],
            tau2: theta[3],
            alpha_star_rad: theta[0],
            width_rad: theta[1],
        }),
    };
    Ok(StateSpaceFit {
        model,
        parameters,
        iterations,
        objective: obj,
        weights: su.weights.clone(),
    })
}

/// The objective with the shared parameters fixed at (alpha_star_rad, width_rad, tau1, tau2)
/// and the tables solved for them: a profile of the fit, for diagnostics and tests.
pub fn profile(
    grid: &Grid,
    c_m: f64,
    nc: usize,
    statics: Vec<Vec<f64>>,
    weights: Vec<f64>,
    runs: &[Series],
    shared: [f64; 4],
) -> f64 {
    let su = Setup::new(grid, c_m, &statics[..nc], weights[..nc].to_vec(), runs);
    let r = penalty(&su, 1.0);
    let mut th = vec![0.0; su.p];
    th[..NL].copy_from_slice(&shared);
    solve_linear(&su, &mut th, &r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn synthetic() -> (Grid, Vec<Series>) {
        let grid = Grid::covering(0.0, 50.0);
        let mut runs = Vec::new();
        for (r, f) in [(0usize, 0.7), (1, 1.6)] {
            let n = 600;
            let t: Vec<f64> = (0..n).map(|i| i as f64 / 200.0).collect();
            let alpha: Vec<f64> = t
                .iter()
                .map(|t| (30.0 + 18.0 * (2.0 * std::f64::consts::PI * f * t).sin()) * D2R)
                .collect();
            let mut ad = vec![0.0; n];
            for k in 1..n {
                ad[k] = (alpha[k] - alpha[k - 1]) / (t[k] - t[k - 1]);
            }
            ad[0] = ad[1];
            let y = vec![alpha
                .iter()
                .map(|a| 0.1 - 0.4 * a + 0.05 * (3.0 * a).sin())
                .collect()];
            runs.push(Series {
                run: r,
                id: format!("r{r}"),
                t_s: t,
                alpha_rad: alpha,
                alpha_dot_rad_s: ad.clone(),
                q_rad_s: ad,
                airspeed_m_s: vec![30.0; n],
                y,
            });
        }
        (grid, runs)
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let (grid, runs) = synthetic();
        let n = grid.len();
        let statics = vec![grid.nodes.iter().map(|a| 0.1 - 0.4 * a).collect()];
        let su = Setup::new(&grid, 0.27, &statics, vec![10.0], &runs);
        let mut theta = vec![0.0; su.p];
        theta[0] = 31.0 * D2R;
        theta[1] = 3.0 * D2R;
        theta[2] = 4.0;
        theta[3] = 2.0;
        for i in 0..n {
            theta[NL + i] = 0.1 + 0.01 * i as f64;
            theta[NL + n + i] = -2.0 + 0.05 * i as f64;
        }
        let acc = total(&su, &theta, true, false);
        for (m, h) in [
            (0usize, 1e-6),
            (1, 1e-7),
            (2, 1e-5),
            (3, 1e-5),
            (NL + 15, 1e-5),
            (NL + n + 15, 1e-5),
        ] {
            let mut tp = theta.clone();
            tp[m] += h;
            let mut tm = theta.clone();
            tm[m] -= h;
            let fp = total(&su, &tp, false, false).sse;
            let fm = total(&su, &tm, false, false).sse;
            let fd = (fp - fm) / (2.0 * h) / 2.0; // d(sse)/dtheta = 2 J'r
            let an = acc.jtr[m];
            // tau2 moves the forcing's argument across the table's nodes, where the
            // piecewise-linear x0 has kinks: central differences are then good to ~1e-3
            let tol = if m == 3 { 1e-3 } else { 1e-4 };
            assert!(
                (fd - an).abs() <= tol * an.abs().max(1.0),
                "param {m}: fd {fd} analytic {an}"
            );
        }
    }
}

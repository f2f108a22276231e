//! Fitting candidate extensions on training runs and scoring them on held-out runs.
//!
//! Nonlinear parameters are searched (coarse scans, then Levenberg-Marquardt with forward-
//! difference Jacobians of the variable-projection residual, or 1-D golden-section searches);
//! the linear tables are solved exactly at every trial (see `structure`).

use super::linalg::{scan_golden, spd_inverse, Normal};
use super::metrics::autocorrelation;
use super::prep::Series;
use super::rules::Bounds;
use super::structure::{
    default_initial_branch, fit_linear_with, hysteresis_static, predict, residual_vector_with,
    Effect, FitOptions, LinearFit, Structure,
};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Smallest width of the x0 transition searched (rad).
const MIN_WIDTH: f64 = 0.5 * DEG;

/// Runs of the campaign, split.
#[derive(Debug, Clone)]
pub struct Data<'a> {
    /// Every run.
    pub series: &'a [Series],
    /// Indices of the training runs.
    pub train: Vec<usize>,
    /// Indices of the validation runs.
    pub val: Vec<usize>,
    /// How fits solve the linear unknowns (see [`Data::for_lag_search`]).
    pub fit: FitOptions,
    /// What the runs resolve of a filter or a delay: every search stays inside.
    pub bounds: Bounds,
    /// Structures fitted and scored so far, shared by the clones.
    pub work: Work,
}

/// How many structures were fitted (linear unknowns solved on the training runs: every trial
/// of every nonlinear search) and scored (predicted on the held-out runs). Each is one pass
/// over its runs, so these are the units of a diagnosis's cost. A count only: nothing reads
/// it to decide anything.
#[derive(Debug, Clone, Default)]
pub struct Work {
    fitted: Arc<AtomicUsize>,
    scored: Arc<AtomicUsize>,
}

impl Work {
    /// Structures fitted.
    pub fn fitted(&self) -> usize {
        self.fitted.load(Ordering::Relaxed)
    }
    /// Structures scored.
    pub fn scored(&self) -> usize {
        self.scored.load(Ordering::Relaxed)
    }
    fn add_fit(&self) {
        self.fitted.fetch_add(1, Ordering::Relaxed);
    }
}

/// A structure with its linear unknowns solved and its held-out score.
#[derive(Debug, Clone)]
pub struct Scored {
    /// Structure.
    pub structure: Structure,
    /// Linear unknowns.
    pub theta: Vec<f64>,
    /// Training cost (weighted MSE, each run weighs the same).
    pub train_mse: f64,
    /// Validation RMSE: sqrt(mean over validation runs of each run's MSE).
    pub rmse_validation: f64,
    /// MSE of each validation run, in `Data::val` order.
    pub val_mse: Vec<f64>,
    /// Standard errors of the last effect's nonlinear parameters (same order as
    /// [`Effect::nonlinear`]).
    pub se: Vec<f64>,
}

impl Data<'_> {
    /// The same runs, fitted as the search of a separation lag's nonlinear parameters fits
    /// them: a free constant offset per training run (a balance's zero drifts from run to
    /// run) and every table smoothed relative to its own data weight ([`FitOptions`]).
    /// Measured on the foreign tunnel: a per-run zero bias of sd 0.0012 (cm units, a quarter
    /// of the white noise) moved tau2 by up to 2 c/V (-0.82 against 1.12 on lag + control,
    /// seed 45; the lag's mean shift over a cycle at high alpha, which tau2 sets, is what a
    /// run's offset moves too), and the stiff damping table, unable to follow a damping that
    /// changes across stall, left the difference to tau2 (-0.28 against 1.32 on lag + delay,
    /// seed 5). Everything else (scores, the final tables, the other effects' searches) keeps
    /// the default fit: a softer damping table there confused a delay with a filter.
    pub fn for_lag_search(&self) -> Self {
        Data {
            fit: FitOptions {
                run_offsets: true,
                own_weight_smoothing: true,
            },
            ..self.clone()
        }
    }

    /// MSE of every run in `runs` under (structure, theta).
    pub fn run_mse(&self, st: &Structure, theta: &[f64], runs: &[usize]) -> Vec<f64> {
        runs.par_iter()
            .map(|&i| {
                let s = &self.series[i];
                s.mse(&predict(st, theta, s))
            })
            .collect()
    }

    /// Solves the linear unknowns on training runs and scores on validation runs. A static
    /// hysteresis's initial branches are estimated on every run that starts inside its band,
    /// the held-out runs included (from their own samples before their first switch, with the
    /// trained model: see [`Data::estimate_initial`]).
    pub fn score(&self, st: &Structure) -> Option<Scored> {
        let (st, lf) = self.fit(st)?;
        if !lf.theta.iter().all(|v| v.is_finite()) {
            return None;
        }
        let (st, _) = self.estimate_initial(&st, &lf.theta, &self.val);
        let sc = self.score_with(st, lf.theta, lf.mse);
        sc.rmse_validation.is_finite().then_some(sc)
    }

    /// The structure with every static hysteresis's static table and jump fitted for its
    /// switching angles and initial branches (see [`hysteresis_static`]).
    pub fn refresh(&self, st: &Structure) -> Structure {
        let mut st = st.clone();
        for e in st.effects.iter_mut() {
            if let Effect::StaticHysteresis {
                alpha_up_rad,
                alpha_down_rad,
                static_fit,
                initial,
            } = e
            {
                if static_fit.is_none() {
                    *static_fit = Some(hysteresis_static(
                        self.series,
                        &self.train,
                        *alpha_up_rad,
                        *alpha_down_rad,
                        initial,
                    ));
                }
            }
        }
        st
    }

    /// Solves the linear unknowns on the training runs. With a static hysteresis, its is refreshed and the initial branch of every training run that starts inside the band
    /// is estimated, alternating with the linear solve (each step lowers the training cost
    /// for the other fixed, up to the default preference of [`Data::estimate_initial`]).
    pub fn fit(&self, st: &Structure) -> Option<(Structure, LinearFit)> {
        let mut st = self.refresh(st);
        self.work.add_fit();
        let mut lf = fit_linear_with(&st, self.series, &self.train, self.fit)?;
        if !st
            .effects
            .iter()
            .any(|e| matches!(e, Effect::StaticHysteresis { .. }))
        {
            return Some((st, lf));
        }
        for _ in 0..INITIAL_BRANCH_ROUNDS {
            let (next, changed) = self.estimate_initial(&st, &lf.theta, &self.train);
            if !changed {
                break;
            }
            let next = self.refresh(&next);
            self.work.add_fit();
            let Some(l2) = fit_linear_with(&next, self.series, &self.train, self.fit) else {
                break;
            };
            st = next;
            lf = l2;
        }
        Some((st, lf))
    }

    /// Initial-state estimation of a static hysteresis: for each run of `runs` whose first
    /// sample lies inside the band, the initial branch that explains the run better under
    /// `theta`. Only the samples until the run's first switch (and what a filter or delay
    /// carries on from them) differ between the two choices. The branch nearest to the first
    /// sample is kept unless the other lowers the run's sum of squared errors by more than
    /// [`INITIAL_BRANCH_MARGIN`] noise variances (a likelihood-ratio test, so that a free
    /// choice per run cannot fit noise where there is no hysteresis). Returns the structure
    /// and whether any estimate changed (when a training run's did, the static fit is cleared
    /// for a refresh).
    pub fn estimate_initial(
        &self,
        st: &Structure,
        theta: &[f64],
        runs: &[usize],
    ) -> (Structure, bool) {
        let Some(k) = st
            .effects
            .iter()
            .position(|e| matches!(e, Effect::StaticHysteresis { .. }))
        else {
            return (st.clone(), false);
        };
        let Effect::StaticHysteresis {
            alpha_up_rad: up,
            alpha_down_rad: down,
            initial,
            ..
        } = &st.effects[k]
        else {
            return (st.clone(), false);
        };
        let (up, down) = (*up, *down);
        let e = &st.effects[k];
        let chosen: Vec<(usize, f64)> = runs
            .par_iter()
            .filter_map(|&ri| {
                let s = &self.series[ri];
                let d = st.initial_branch_delta(s, theta)?;
                let a0 = s.alpha_rad[0];
                let cur = e.initial_branch(s.index, a0);
                let def = default_initial_branch(a0, up, down);
                let pred = predict(st, theta, s);
                let (mut sse_cur, mut sse_flip) = (0.0, 0.0);
                for i in (0..s.len()).filter(|&i| s.w[i] > 0.0) {
                    let r = s.y[i] - pred[i];
                    sse_cur += r * r;
                    sse_flip += (r - d[i]) * (r - d[i]);
                }
                let (sse_def, sse_other) = if cur == def {
                    (sse_cur, sse_flip)
                } else {
                    (sse_flip, sse_cur)
                };
                let var = if s.noise_sd.is_finite() && s.noise_sd > 0.0 {
                    s.noise_sd * s.noise_sd
                } else {
                    sse_def.min(sse_other) / s.len().max(1) as f64
                };
                let b = if sse_other < sse_def - INITIAL_BRANCH_MARGIN * var {
                    1.0 - def
                } else {
                    def
                };
                Some((s.index, b))
            })
            .collect();
        let mut next = initial.clone();
        // the static fit depends on the training runs' branches only
        let refit_static = chosen.iter().any(|(i, b)| {
            self.train.contains(i)
                && initial
                    .binary_search_by_key(i, |x| x.0)
                    .map_or(true, |j| initial[j].1 != *b)
        });
        for (i, b) in chosen {
            match next.binary_search_by_key(&i, |x| x.0) {
                Ok(j) => next[j].1 = b,
                Err(j) => next.insert(j, (i, b)),
            }
        }
        if next == *initial {
            return (st.clone(), false);
        }
        let mut out = st.clone();
        if let Effect::StaticHysteresis {
            static_fit,
            initial,
            ..
        } = &mut out.effects[k]
        {
            *initial = next;
            if refit_static {
                *static_fit = None;
            }
        }
        (out, true)
    }

    /// Scores given linear unknowns.
    pub fn score_with(&self, st: Structure, theta: Vec<f64>, train_mse: f64) -> Scored {
        self.work.scored.fetch_add(1, Ordering::Relaxed);
        let val_mse = self.run_mse(&st, &theta, &self.val);
        let rmse_validation = held_out_rmse(self.series, &self.val, &val_mse);
        Scored {
            structure: st,
            theta,
            train_mse,
            rmse_validation,
            val_mse,
            se: Vec::new(),
        }
    }

    /// Training cost of `st` (weighted MSE), infinite when it cannot be solved.
    pub fn training_cost(&self, st: &Structure) -> f64 {
        self.cost(st)
    }

    /// Training cost of `st` (weighted MSE), infinite when it cannot be solved.
    fn cost(&self, st: &Structure) -> f64 {
        self.fit(st)
            .map(|f| f.1.mse)
            .filter(|v| v.is_finite())
            .unwrap_or(f64::INFINITY)
    }
}

/// The held-out RMSE: the root of the mean over runs of each run's MSE, each run weighing its
/// `run_w` (1 but for a record flagged as noisy by the data screening).
pub fn held_out_rmse(series: &[Series], runs: &[usize], mse: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (&i, m) in runs.iter().zip(mse) {
        num += series[i].run_w * m;
        den += series[i].run_w;
    }
    (num / den.max(f64::MIN_POSITIVE)).sqrt()
}

/// Alternations of linear solve and initial-branch estimation in [`Data::fit`].
const INITIAL_BRANCH_ROUNDS: usize = 2;

/// A run's initial hysteresis branch departs from the nearest one only when that lowers the
/// run's sum of squared errors by more than this many noise variances (chi-square with one
/// degree of freedom: about a 3-sigma decision).
pub const INITIAL_BRANCH_MARGIN: f64 = 9.0;

/// A map between an unconstrained search vector u and an effect's nonlinear parameters.
#[derive(Debug, Clone, Copy)]
enum Coord {
    /// p = u.
    Lin,
    /// p = exp(u), for positive parameters.
    Log,
    /// p = min + exp(u), for parameters with a lower bound (an x0 width of zero is a step,
    /// a degenerate corner of the search).
    LogMin(f64),
    /// p = |u|, for parameters >= 0 that may sit at zero (a mirror, so the search keeps a
    /// gradient on both sides of the bound).
    Abs,
}

impl Coord {
    fn to_p(self, u: f64) -> f64 {
        match self {
            Coord::Lin => u,
            Coord::Log => u.clamp(-30.0, 30.0).exp(),
            Coord::LogMin(m) => m + u.clamp(-30.0, 30.0).exp(),
            Coord::Abs => u.abs(),
        }
    }
    fn to_u(self, p: f64) -> f64 {
        match self {
            Coord::Lin => p,
            Coord::Log => p.max(1e-12).ln(),
            Coord::LogMin(m) => (p - m).max(1e-12).ln(),
            Coord::Abs => p.abs(),
        }
    }
    /// dp/du.
    fn deriv(self, u: f64) -> f64 {
        match self {
            Coord::Lin => 1.0,
            Coord::Log | Coord::LogMin(_) => u.clamp(-30.0, 30.0).exp(),
            Coord::Abs => {
                if u < 0.0 {
                    -1.0
                } else {
                    1.0
                }
            }
        }
    }
}

fn with_last(base: &Structure, e: Effect) -> Structure {
    let mut st = base.clone();
    st.effects.push(e);
    st
}

/// Levenberg-Marquardt over the last effect's nonlinear parameters; returns the best
/// structure and the standard errors of its nonlinear parameters.
fn lm_last(
    data: &Data,
    start: &Structure,
    coords: &[Coord],
    steps: &[f64],
    max_iter: usize,
) -> (Structure, Vec<f64>) {
    lm_effect(
        data,
        start,
        start.effects.len() - 1,
        coords,
        steps,
        max_iter,
    )
}

/// Levenberg-Marquardt over the nonlinear parameters of effect `which` (others fixed).
fn lm_effect(
    data: &Data,
    start: &Structure,
    which: usize,
    coords: &[Coord],
    steps: &[f64],
    max_iter: usize,
) -> (Structure, Vec<f64>) {
    lm_effects(data, start, &[which], coords, steps, max_iter)
}

/// Levenberg-Marquardt over the nonlinear parameters of the effects `which` jointly (others
/// fixed); `coords` and `steps` run over their parameters in that order, and so do the
/// returned standard errors.
fn lm_effects(
    data: &Data,
    start: &Structure,
    which: &[usize],
    coords: &[Coord],
    steps: &[f64],
    max_iter: usize,
) -> (Structure, Vec<f64>) {
    // The residual below solves the linear unknowns directly; a static hysteresis whose
    // static table and jump were cleared (its angles moved since) would enter it without
    // them, and the search would then fit these effects to the hysteresis's jumps (a lag's
    // tau2 went to -0.66 c/V against a truth of 2.23 on the foreign tunnel's lag +
    // hysteresis campaign, seed 15). So they are fitted first, as the training cost does.
    let start = &data.refresh(start);
    let olds: Vec<Effect> = which.iter().map(|&w| start.effects[w].clone()).collect();
    let counts: Vec<usize> = olds.iter().map(|e| e.nonlinear().len()).collect();
    let q = coords.len();
    debug_assert_eq!(counts.iter().sum::<usize>(), q);
    let build = |u: &[f64]| {
        let p: Vec<f64> = u.iter().zip(coords).map(|(v, c)| c.to_p(*v)).collect();
        let mut st = start.clone();
        let mut at = 0;
        for ((&w, e), &n) in which.iter().zip(&olds).zip(&counts) {
            st.effects[w] = data.bounds.clamp(e.with_nonlinear(&p[at..at + n]));
            at += n;
        }
        st
    };
    let resid = |u: &[f64]| -> Option<Vec<f64>> {
        let st = build(u);
        data.work.add_fit();
        let lf = fit_linear_with(&st, data.series, &data.train, data.fit)?;
        Some(residual_vector_with(
            &st,
            &lf.theta,
            data.series,
            &data.train,
            data.fit.run_offsets,
        ))
    };
    let mut u: Vec<f64> = olds
        .iter()
        .flat_map(|e| e.nonlinear())
        .zip(coords)
        .map(|(p, c)| c.to_u(p))
        .collect();
    let Some(mut r) = resid(&u) else {
        return (start.clone(), vec![f64::NAN; q]);
    };
    let sq = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>();
    let mut cost = sq(&r);
    let mut lambda = 1e-2;
    let jac = |u: &[f64], r: &[f64]| -> Vec<Vec<f64>> {
        (0..q)
            .map(|j| {
                let mut uu = u.to_vec();
                uu[j] += steps[j];
                match resid(&uu) {
                    Some(rr) => rr.iter().zip(r).map(|(a, b)| (a - b) / steps[j]).collect(),
                    None => vec![0.0; r.len()],
                }
            })
            .collect()
    };
    let mut j = jac(&u, &r);
    for _ in 0..max_iter {
        let mut jtj = vec![0.0; q * q];
        let mut jtr = vec![0.0; q];
        for a in 0..q {
            for b in 0..q {
                jtj[a * q + b] = j[a].iter().zip(&j[b]).map(|(x, y)| x * y).sum();
            }
            jtr[a] = j[a].iter().zip(&r).map(|(x, y)| x * y).sum();
        }
        let mut improved = false;
        for _ in 0..8 {
            let mut m = Normal::new(q);
            for a in 0..q {
                for b in 0..q {
                    m.ata[a * q + b] = jtj[a * q + b];
                }
                m.ata[a * q + a] += lambda * jtj[a * q + a].max(1e-12);
                m.atb[a] = -jtr[a];
            }
            let Some(delta) = m.solve(1e-12) else {
                lambda *= 10.0;
                continue;
            };
            // Keep steps moderate: the responses are far from linear in the parameters.
            let scale = delta.iter().map(|d| d.abs()).fold(0.0, f64::max).max(1.0);
            let un: Vec<f64> = u.iter().zip(&delta).map(|(a, d)| a + d / scale).collect();
            if let Some(rn) = resid(&un) {
                let cn = sq(&rn);
                if cn < cost {
                    let rel = (cost - cn) / cost.max(1e-300);
                    u = un;
                    r = rn;
                    cost = cn;
                    lambda = (lambda / 3.0).max(1e-7);
                    improved = rel > 1e-7;
                    break;
                }
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
        j = jac(&u, &r);
    }
    // Standard errors: heteroscedasticity-consistent sandwich, inflated for AR(1) correlation.
    let mut m = vec![0.0; q * q];
    let mut b = vec![0.0; q * q];
    for a in 0..q {
        for c in 0..q {
            m[a * q + c] = j[a].iter().zip(&j[c]).map(|(x, y)| x * y).sum();
            b[a * q + c] = (0..r.len()).map(|i| j[a][i] * j[c][i] * r[i] * r[i]).sum();
        }
    }
    let rho = autocorrelation(&r, 1)
        .first()
        .copied()
        .unwrap_or(0.0)
        .clamp(0.0, 0.99);
    let inflate = (1.0 + rho) / (1.0 - rho);
    let se = match spd_inverse(&m, q) {
        Some(mi) => {
            let mut cov = vec![0.0; q * q];
            for a in 0..q {
                for c in 0..q {
                    let mut s = 0.0;
                    for x in 0..q {
                        for y in 0..q {
                            s += mi[a * q + x] * b[x * q + y] * mi[y * q + c];
                        }
                    }
                    cov[a * q + c] = s * inflate;
                }
            }
            (0..q)
                .map(|a| cov[a * q + a].max(0.0).sqrt() * coords[a].deriv(u[a]).abs())
                .collect()
        }
        None => vec![f64::NAN; q],
    };
    (build(&u), se)
}

/// Curvature-based standard errors of parameters searched without derivatives.
fn curvature_se(data: &Data, st: &Structure, h: &[f64]) -> Vec<f64> {
    curvature_se_at(data, st, st.effects.len() - 1, h)
}

/// Curvature-based standard errors of effect `which`'s nonlinear parameters.
fn curvature_se_at(data: &Data, st: &Structure, which: usize, h: &[f64]) -> Vec<f64> {
    let last = st.effects[which].clone();
    let p0 = last.nonlinear();
    let c0 = data.cost(st);
    let n: usize = data.train.iter().map(|&i| data.series[i].len()).sum();
    let n_runs = data.train.len().max(1) as f64;
    // Weighted residuals have variance about mse / n_run each: sigma_w^2 = c0 * n_runs / n.
    let sigma2 = c0 * n_runs / n.max(1) as f64;
    (0..p0.len())
        .map(|k| {
            let at = |d: f64| {
                let mut p = p0.clone();
                p[k] += d;
                let mut s = st.clone();
                s.effects[which] = last.with_nonlinear(&p);
                data.cost(&s) * n_runs
            };
            let (cp, cm) = (at(h[k]), at(-h[k]));
            let curv = (cp + cm - 2.0 * c0 * n_runs) / (h[k] * h[k]);
            if curv > 0.0 {
                (2.0 * sigma2 / curv).sqrt()
            } else {
                f64::NAN
            }
        })
        .collect()
}

fn best_n(data: &Data, base: &Structure, trials: Vec<Effect>, n: usize) -> Vec<Structure> {
    let mut costs: Vec<(f64, Structure)> = trials
        .into_iter()
        .map(|e| {
            let st = with_last(base, e);
            (data.cost(&st), st)
        })
        .filter(|c| c.0.is_finite())
        .collect();
    costs.sort_by(|a, b| a.0.total_cmp(&b.0));
    costs.into_iter().take(n).map(|c| c.1).collect()
}

/// LM from several starts; the one with the lowest training cost wins.
fn multi_lm(
    data: &Data,
    starts: Vec<Structure>,
    coords: &[Coord],
    steps: &[f64],
    iters: usize,
) -> Option<(Structure, Vec<f64>)> {
    starts
        .iter()
        .map(|st| lm_last(data, st, coords, steps, iters))
        .map(|(st, se)| (data.cost(&st), st, se))
        .filter(|c| c.0.is_finite())
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|c| (c.1, c.2))
}

fn best_of(data: &Data, base: &Structure, trials: Vec<Effect>) -> Option<Structure> {
    let costs: Vec<(f64, Structure)> = trials
        .into_par_iter()
        .map(|e| {
            let st = with_last(base, e);
            (data.cost(&st), st)
        })
        .collect();
    costs
        .into_iter()
        .filter(|c| c.0.is_finite())
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|c| c.1)
}

/// Alpha range of the non-static training data (rad), and the largest oscillation frequency.
fn dynamic_range(data: &Data) -> ((f64, f64), f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut fmax: f64 = 0.0;
    for &i in &data.train {
        let s = &data.series[i];
        if s.is_static() {
            continue;
        }
        for a in &s.alpha_rad {
            lo = lo.min(*a);
            hi = hi.max(*a);
        }
        if let Some(f) = s.motion.frequency_hz {
            fmax = fmax.max(f);
        }
    }
    if !lo.is_finite() {
        lo = 0.0;
        hi = 0.5;
    }
    if fmax <= 0.0 {
        // No oscillations: use the fastest characteristic rate of the runs as a stand-in.
        fmax = 1.0;
    }
    ((lo, hi), fmax)
}

/// Search coordinates of a separation lag's nonlinear parameters (tau1, tau2, alpha_star,
/// width, x0_cubic), and their finite-difference steps in those coordinates. tau2 >= 0: the
/// separation's quasi-static target x0(alpha - tau2 dalpha/dt) lags the motion (a negative
/// tau2 would lead it, which no separating flow does); unbounded, a lag beside a balance
/// filter settled at tau2 -0.73 against a truth of 1.04 c/V (foreign lag + filter, seed 44).
const LAG_COORDS: [Coord; 5] = [
    Coord::Log,
    Coord::Abs,
    Coord::Lin,
    Coord::LogMin(MIN_WIDTH),
    Coord::Lin,
];
const LAG_STEPS: [f64; 5] = [0.02, 0.05, 0.2 * DEG, 0.03, 0.02];

/// Fits a separation lag (first order) added to `base`.
pub fn fit_separation_lag(data: &Data, base: &Structure) -> Option<(Structure, Vec<f64>)> {
    let data = &data.for_lag_search();
    let ((lo, hi), _) = dynamic_range(data);
    let mut trials = Vec::new();
    for frac in [0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85] {
        for tau1 in [1.0, 3.0, 8.0, 20.0] {
            for w_deg in [1.5, 4.0] {
                for tau2 in [0.0, 0.5 * tau1, 1.5 * tau1] {
                    trials.push(Effect::SeparationLag {
                        tau1,
                        tau2,
                        alpha_star_rad: lo + frac * (hi - lo),
                        width_rad: w_deg * DEG,
                        x0_cubic: 0.0,
                    });
                }
            }
        }
    }
    let starts = best_n(data, base, trials, 3);
    multi_lm(data, starts, &LAG_COORDS, &LAG_STEPS, 30)
}

/// Fits second-order separation dynamics added to `base`, starting from a fitted lag.
pub fn fit_second_order(
    data: &Data,
    base: &Structure,
    lag: Option<&Effect>,
) -> Option<(Structure, Vec<f64>)> {
    let ((lo, hi), _) = dynamic_range(data);
    let (t1, t2, a_s, w) = match lag {
        Some(Effect::SeparationLag {
            tau1,
            tau2,
            alpha_star_rad,
            width_rad,
            ..
        }) => (*tau1, *tau2, *alpha_star_rad, *width_rad),
        _ => (3.0, 1.0, 0.5 * (lo + hi), 3.0 * DEG),
    };
    let mut trials = Vec::new();
    // Time scales around the lag's and on a fixed ladder (a ringing stall's 1/omega_n need
    // not resemble the relaxation time a first-order fit settles on); convective delay from
    // the lag fit and zero (an ONERA-type stall has none).
    let mut taus: Vec<f64> = [0.25, 0.5, 1.0]
        .iter()
        .map(|f| (t1 * f).max(0.05))
        .collect();
    taus.extend([1.5, 3.0, 6.0]);
    for zeta in [0.15, 0.3, 0.5, 0.8] {
        for &tau in &taus {
            for tau2 in [t2, 0.0] {
                trials.push(Effect::SecondOrderStall {
                    tau,
                    zeta,
                    tau2,
                    alpha_star_rad: a_s,
                    width_rad: w,
                });
            }
        }
    }
    let start = best_of(data, base, trials)?;
    let coords = [
        Coord::Log,
        Coord::Log,
        Coord::Lin,
        Coord::Lin,
        Coord::LogMin(MIN_WIDTH),
    ];
    Some(lm_last(
        data,
        &start,
        &coords,
        &[0.02, 0.02, 0.05, 0.2 * DEG, 0.03],
        30,
    ))
}

/// Fits a pure time delay added to `base` (scan plus golden section on the delay).
pub fn fit_time_delay(data: &Data, base: &Structure) -> Option<(Structure, Vec<f64>)> {
    let (_, fmax) = dynamic_range(data);
    let dmax = (0.3 / fmax).min(1.0).min(data.bounds.delay_max_s);
    let (d, _) = scan_golden(
        |d| data.cost(&with_last(base, Effect::TimeDelay { delay_s: d })),
        0.0,
        dmax,
        31,
        30,
    );
    let st = with_last(base, Effect::TimeDelay { delay_s: d });
    // Standard error from the local curvature of the training cost.
    let se = curvature_se(data, &st, &[(0.02 * d).max(1e-4)]);
    Some((st, se))
}

/// Fits a static hysteresis added to `base`: a scan over band centre and width, then
/// coordinate searches on each switching angle.
pub fn fit_hysteresis(data: &Data, base: &Structure) -> Option<(Structure, Vec<f64>)> {
    let ((lo, hi), _) = dynamic_range(data);
    let mut trials = Vec::new();
    let span = hi - lo;
    let n_c = ((span / DEG) / 2.0).ceil().clamp(4.0, 40.0) as usize;
    for ic in 0..=n_c {
        let c = lo + span * ic as f64 / n_c as f64;
        for hw in [1.0, 2.0, 3.0, 4.5, 6.5] {
            trials.push(Effect::StaticHysteresis {
                alpha_up_rad: c + hw * DEG,
                alpha_down_rad: c - hw * DEG,
                static_fit: None,
                initial: Vec::new(),
            });
        }
    }
    let st = best_of(data, base, trials)?;
    let j = st.effects.len() - 1;
    Some(hysteresis_coordinates(
        data,
        &st,
        j,
        &[3.0 * DEG, 1.0 * DEG, 0.35 * DEG],
    ))
}

/// Coordinate searches (scan plus golden section) on the switching angles of the static
/// hysteresis `which` of `st`, the other effects fixed, one pass for each reach (rad) about
/// the current angles; returns the structure and the angles' standard errors. The cost is
/// piecewise constant between the alphas the runs sample, so a scan comes before each
/// golden section.
fn hysteresis_coordinates(
    data: &Data,
    st: &Structure,
    which: usize,
    reaches: &[f64],
) -> (Structure, Vec<f64>) {
    let mut st = st.clone();
    for &reach in reaches {
        for k in 0..2 {
            let eff = st.effects[which].clone();
            let p = eff.nonlinear();
            let at = |q: &[f64]| {
                let mut s2 = st.clone();
                s2.effects[which] = eff.with_nonlinear(q);
                s2
            };
            let (v, _) = scan_golden(
                |x| {
                    let mut q = p.clone();
                    q[k] = x;
                    if q[0] <= q[1] + 0.05 * DEG {
                        return f64::INFINITY;
                    }
                    data.cost(&at(&q))
                },
                p[k] - reach,
                p[k] + reach,
                13,
                12,
            );
            let mut q = p.clone();
            q[k] = v;
            let next = at(&q);
            if data.cost(&next) <= data.cost(&st) {
                st = next;
            }
        }
    }
    let se = curvature_se_at(data, &st, which, &[0.3 * DEG, 0.3 * DEG]);
    (st, se)
}

/// Refits the switching angles of an earlier static hysteresis of `st` with the effects
/// added after it in place (a filter or delay moves the apparent switches: an angle fitted
/// before they were known carries their lag). `None` when `st` has no hysteresis before its
/// last effect.
pub fn refit_hysteresis(data: &Data, st: &Structure) -> Option<(Structure, usize, Vec<f64>)> {
    let j = st
        .effects
        .iter()
        .position(|e| matches!(e, Effect::StaticHysteresis { .. }))?;
    if j + 1 >= st.effects.len() {
        return None;
    }
    let (next, se) = hysteresis_coordinates(data, st, j, &[3.0 * DEG, 1.0 * DEG, 0.35 * DEG]);
    Some((next, j, se))
}

/// Fits a second-order measurement filter added to `base`.
pub fn fit_measurement(data: &Data, base: &Structure) -> Option<(Structure, Vec<f64>)> {
    let (_, fmax) = dynamic_range(data);
    let mut trials = Vec::new();
    for m in [1.5, 3.0, 6.0, 12.0, 25.0] {
        for z in [0.3, 0.7] {
            trials.push(data.bounds.clamp(Effect::MeasurementDynamics {
                natural_frequency_hz: fmax * m,
                damping_ratio: z,
            }));
        }
    }
    // From the three best starts, the best fit inside what the runs resolve: one at the bound
    // cannot be named, and another basin may hold the balance's own resonance (a 11.8 Hz,
    // damping 0.33 balance beside an unmodelled lag: the best start ran to a 25.6 Hz group
    // delay at the 15.4 Hz bound of a 100 Hz lab, foreign seed 32).
    let fits: Vec<(f64, Structure, Vec<f64>)> = best_n(data, base, trials, 3)
        .par_iter()
        .map(|st| {
            let (st, se) = lm_last(data, st, &[Coord::Log, Coord::Log], &[0.02, 0.03], 30);
            (data.cost(&st), st, se)
        })
        .filter(|c| c.0.is_finite())
        .collect();
    let inside = |c: &&(f64, Structure, Vec<f64>)| {
        c.1.effects
            .last()
            .is_some_and(|e| data.bounds.violation(e, &c.2).is_none())
    };
    let by_cost =
        |a: &&(f64, Structure, Vec<f64>), b: &&(f64, Structure, Vec<f64>)| a.0.total_cmp(&b.0);
    let best = fits
        .iter()
        .filter(inside)
        .min_by(by_cost)
        .or_else(|| fits.iter().min_by(by_cost))?;
    Some((best.1.clone(), best.2.clone()))
}

/// Refits the nonlinear parameters of every earlier effect with the others in place (one
/// coordinate pass): an effect fitted before a later one was known carries the later one's
/// residual in its estimate. Returns the structure and each effect's standard errors.
pub fn polish(data: &Data, st: &Structure, se: &[Vec<f64>]) -> (Structure, Vec<Vec<f64>>) {
    let mut cur = st.clone();
    let mut ses = se.to_vec();
    for j in 0..cur.effects.len() {
        let spec: Option<(Vec<Coord>, Vec<f64>)> = match &cur.effects[j] {
            Effect::SeparationLag { .. } => Some((LAG_COORDS.to_vec(), LAG_STEPS.to_vec())),
            Effect::SecondOrderStall { .. } => Some((
                vec![
                    Coord::Log,
                    Coord::Log,
                    Coord::Lin,
                    Coord::Lin,
                    Coord::LogMin(MIN_WIDTH),
                ],
                vec![0.02, 0.02, 0.05, 0.2 * DEG, 0.03],
            )),
            Effect::MeasurementDynamics { .. } => {
                Some((vec![Coord::Log, Coord::Log], vec![0.02, 0.03]))
            }
            Effect::TimeDelay { .. } => Some((vec![Coord::Log], vec![0.02])),
            _ => None,
        };
        if matches!(cur.effects[j], Effect::StaticHysteresis { .. }) {
            let (next, e) = hysteresis_coordinates(data, &cur, j, &[1.0 * DEG, 0.35 * DEG]);
            if data.cost(&next) <= data.cost(&cur) {
                cur = next;
                if let Some(slot) = ses.get_mut(j) {
                    *slot = e;
                }
            }
        }
        if let Some((coords, steps)) = spec {
            let offsets;
            let data = if matches!(cur.effects[j], Effect::SeparationLag { .. }) {
                offsets = data.for_lag_search();
                &offsets
            } else {
                data
            };
            let (next, e) = lm_effect(data, &cur, j, &coords, &steps, 15);
            if data.cost(&next) <= data.cost(&cur) {
                cur = next;
                if let Some(slot) = ses.get_mut(j) {
                    *slot = e;
                }
            }
        }
    }
    (cur, ses)
}

/// Adds an effect with no nonlinear parameters (control, condition).
pub fn fit_linear_effect(base: &Structure, e: Effect) -> (Structure, Vec<f64>) {
    (with_last(base, e), Vec::new())
}

/// Fits an effect of `like`'s kind added to `base` as a round of the search fits it (scan and
/// LM for the nonlinear effects; least squares for a control or condition increment, which
/// `like` names); `None` when the fit fails.
pub fn fit_like(data: &Data, base: &Structure, like: &Effect) -> Option<(Structure, Vec<f64>)> {
    match like {
        Effect::SeparationLag { .. } => fit_separation_lag(data, base),
        Effect::SecondOrderStall { .. } => fit_second_order(data, base, None),
        Effect::TimeDelay { .. } => fit_time_delay(data, base),
        Effect::MeasurementDynamics { .. } => fit_measurement(data, base),
        Effect::StaticHysteresis { .. } => fit_hysteresis(data, base),
        other => Some(fit_linear_effect(base, other.clone())),
    }
}

/// Refits the separation lag of `st` from scratch (coarse scan and multi-start LM, as when it
/// was first found) with every other effect in place, keeping its place in the structure. A
/// lag found before a later effect was in the model may sit in a local minimum that the later
/// effect's residual created (a negative tau2, say); a local polish does not leave it.
pub fn refit_lag_fresh(data: &Data, st: &Structure) -> Option<(Structure, Vec<f64>)> {
    let j = st
        .effects
        .iter()
        .position(|e| matches!(e, Effect::SeparationLag { .. }))?;
    fresh_in_place_of(data, st, j, fit_separation_lag)
}

/// Refits the balance filter of `st` from scratch (frequency scan and LM, as when it was first
/// found) with every other effect in place, keeping its place. A filter found before the lag
/// was in the model can settle as a pure group delay (hundreds of Hz, damping above 10) and a
/// local polish does not bring it back to the balance's resonance.
pub fn refit_filter_fresh(data: &Data, st: &Structure) -> Option<(Structure, Vec<f64>)> {
    let j = st
        .effects
        .iter()
        .position(|e| matches!(e, Effect::MeasurementDynamics { .. }))?;
    fresh_in_place_of(data, st, j, fit_measurement)
}

/// A fit of one effect added to (or in place of one in) a structure: the structure and the
/// effect's standard errors.
pub type FreshRefit = fn(&Data, &Structure) -> Option<(Structure, Vec<f64>)>;

/// The structure with effect `j` replaced by the effect `fit` adds to the others, at place `j`.
fn fresh_in_place_of(
    data: &Data,
    st: &Structure,
    j: usize,
    fit: FreshRefit,
) -> Option<(Structure, Vec<f64>)> {
    let mut rest = st.clone();
    rest.effects.remove(j);
    let (mut fresh, se) = fit(data, &rest)?;
    let e = fresh.effects.pop()?;
    fresh.effects.insert(j, e);
    Some((fresh, se))
}

/// The structure with its second-order stall replaced by a first-order separation lag fitted
/// from scratch (coarse scan and multi-start LM) with every other effect in place, at the
/// stall's place in the structure; `None` when it holds no second-order stall.
pub fn lag_for_stall(data: &Data, st: &Structure) -> Option<(Structure, Vec<f64>)> {
    let j = st
        .effects
        .iter()
        .position(|e| matches!(e, Effect::SecondOrderStall { .. }))?;
    fresh_in_place_of(data, st, j, fit_separation_lag)
}

/// The structure with its balance filter replaced by a pure delay fitted from scratch with
/// every other effect in place, at the filter's place; `None` when it holds no filter or
/// already a delay.
pub fn delay_for_filter(data: &Data, st: &Structure) -> Option<(Structure, Vec<f64>)> {
    if st
        .effects
        .iter()
        .any(|e| matches!(e, Effect::TimeDelay { .. }))
    {
        return None;
    }
    let j = st
        .effects
        .iter()
        .position(|e| matches!(e, Effect::MeasurementDynamics { .. }))?;
    fresh_in_place_of(data, st, j, fit_time_delay)
}

/// Fits a timing effect (a pure delay or a second-order measurement filter) added to `base`
/// when `base` already holds the other one, with the earlier one refitted jointly. Returns the
/// structure, the new effect's standard errors and `ses` (the earlier effects' standard errors)
/// with the earlier timing effect's replaced; `None` when `base` holds no earlier timing effect
/// of the other kind.
///
/// Why: at the low reduced frequencies of a campaign a second-order filter's phase is close to
/// that of a pure delay of 2 zeta / omega_n (and a delay's phase is what a filter of lower
/// natural frequency shows there), so whichever of the two was found first has absorbed the
/// other's low-frequency phase: a delay found first is too long by about that group delay, a
/// filter found first too slow. With the earlier one frozen the later one has only the
/// high-frequency difference (magnitude peak and roll-off against a linear phase) left to
/// explain and looks insignificant. So the later one is fitted from several starts of the
/// earlier one's parameter (the delay shortened, the filter quickened), then both jointly.
pub fn fit_timing_joint(
    data: &Data,
    base: &Structure,
    delay_candidate: bool,
    ses: &[Vec<f64>],
) -> Option<(Structure, Vec<f64>, Vec<Vec<f64>>)> {
    let j = base.effects.iter().position(|e| {
        if delay_candidate {
            matches!(e, Effect::MeasurementDynamics { .. })
        } else {
            matches!(e, Effect::TimeDelay { .. })
        }
    })?;
    let factors: &[f64] = if delay_candidate {
        &[1.0, 1.5, 2.5]
    } else {
        &[1.0, 0.7, 0.4, 0.15]
    };
    let starts: Vec<Structure> = factors
        .par_iter()
        .filter_map(|&f| {
            let mut b = base.clone();
            b.effects[j] = match &b.effects[j] {
                Effect::TimeDelay { delay_s } => Effect::TimeDelay {
                    delay_s: delay_s * f,
                },
                Effect::MeasurementDynamics {
                    natural_frequency_hz,
                    damping_ratio,
                } => Effect::MeasurementDynamics {
                    natural_frequency_hz: natural_frequency_hz * f,
                    damping_ratio: *damping_ratio,
                },
                other => other.clone(),
            };
            let fit = if delay_candidate {
                fit_time_delay(data, &b)
            } else {
                fit_measurement(data, &b)
            };
            fit.map(|x| x.0)
        })
        .collect();
    let last = base.effects.len();
    let spec = |e: &Effect| -> (Vec<Coord>, Vec<f64>) {
        match e {
            Effect::TimeDelay { .. } => (vec![Coord::Log], vec![0.02]),
            _ => (vec![Coord::Log, Coord::Log], vec![0.02, 0.03]),
        }
    };
    let best = starts
        .par_iter()
        .map(|st| {
            let (mut coords, mut steps) = spec(&st.effects[j]);
            let (c2, s2) = spec(&st.effects[last]);
            coords.extend(c2);
            steps.extend(s2);
            let (fit, se) = lm_effects(data, st, &[j, last], &coords, &steps, 30);
            (data.cost(&fit), fit, se)
        })
        .filter(|c| c.0.is_finite())
        .min_by(|a, b| a.0.total_cmp(&b.0))?;
    let (cost, st, se) = best;
    // The new effect must earn its place by itself: against the earlier one refitted alone
    // (without it), it has to cut the training RMSE by the significance step, or a joint fit
    // would credit the earlier effect's refit to a null new one (a delay of zero, say).
    let (c_j, s_j) = spec(&base.effects[j]);
    let (alone, _) = lm_effect(data, base, j, &c_j, &s_j, 30);
    let alone_cost = data.cost(&alone).min(data.cost(base));
    // (false also when a cost is not a number)
    let earns = cost.sqrt() <= (1.0 - super::engine::MIN_STEP_GAIN) * alone_cost.sqrt();
    if !earns {
        return None;
    }
    let n_j = st.effects[j].nonlinear().len();
    let mut out = ses.to_vec();
    if let Some(slot) = out.get_mut(j) {
        *slot = se[..n_j].to_vec();
    }
    Some((st, se[n_j..].to_vec(), out))
}

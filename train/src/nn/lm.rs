//! Levenberg-Marquardt with Bayesian regularization (MacKay 1992; Foresee & Hagan 1997),
//! extended to one noise precision per experiment group (Ignatyev & Khrabrov's special
//! regularization).
//!
//! Conventions (used in every report):
//! - E_Dg = sum over the residuals of group g of e^2 (NOT halved), e = prediction - target.
//! - E_W = sum of the squares of all N parameters (weights and biases).
//! - Objective F = sum_g beta_g E_Dg + alpha E_W. With this convention the likelihood is
//!   exp(-beta_g E_Dg), i.e. Gaussian noise of variance sigma_g^2 = 1 / (2 beta_g):
//!   the implied noise standard deviation is sigma_g = 1 / sqrt(2 beta_g).
//! - Gauss-Newton Hessian H = 2 sum_g beta_g A_g + 2 alpha I, A_g = J_g^T J_g.
//! - Effective number of parameters gamma = N - 2 alpha tr(H^-1).
//!   Apportioned to groups as gamma_g = tr(2 beta_g A_g H^-1). These sum exactly to gamma
//!   (since H - 2 alpha I = sum_g 2 beta_g A_g), and setting the derivative of the log
//!   evidence with respect to beta_g to zero gives n_g / (2 beta_g) - E_Dg -
//!   tr(A_g H^-1) = 0, i.e. the fixed point beta_g = (n_g - gamma_g) / (2 E_Dg): the trace
//!   apportioning is the one the evidence framework itself implies (a count-proportional
//!   split gamma n_g / n would only be right if every group constrained the weights equally).
//! - alpha = gamma / (2 E_W).
//!
//! Each epoch: accumulate A_g, J_g^T e_g, E_Dg at theta (parallel over fixed chunks, reduced
//! in chunk order, so the bits do not depend on the thread count); re-estimate gamma_g,
//! alpha, beta_g from the Hessian at theta (first epoch: gamma = N as in Foresee & Hagan);
//! then Levenberg-Marquardt steps (H + 2 mu I) delta = -grad F, mu divided by `mu_dec` on
//! success and multiplied by `mu_inc` on failure until F decreases.

use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::accumulate::{ChunkAcc, GroupAcc};
use super::linalg;
use super::NnError;

/// How the noise precision beta is shared between experiment groups.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Regularization {
    /// One beta for all samples (MacKay / Foresee-Hagan).
    Conventional,
    /// One beta_g for each experiment group (Ignatyev & Khrabrov's special regularization).
    PerGroup,
}

/// Settings of the Levenberg-Marquardt / Bayesian-regularization loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LmConfig {
    /// Hidden tanh units H.
    pub hidden: usize,
    /// Seed of the Nguyen-Widrow weight initialisation.
    pub seed: u64,
    /// Upper bound on epochs (one Jacobian accumulation each).
    pub max_epochs: usize,
    /// Initial Marquardt damping mu (same units as alpha).
    pub mu_init: f64,
    /// mu is multiplied by this after a successful step (< 1).
    pub mu_dec: f64,
    /// mu is multiplied by this after a failed step (> 1).
    pub mu_inc: f64,
    /// Training stops when mu exceeds this.
    pub mu_max: f64,
    /// Conventional (one beta) or per-group betas.
    pub regularization: Regularization,
    /// Convergence: relative decrease of F by the accepted step below this ...
    pub tol_objective: f64,
    /// ... and relative change of gamma between epochs below this ...
    pub tol_gamma: f64,
    /// ... for this many consecutive epochs.
    pub patience: usize,
    /// Damping matrix of the Marquardt term: false = mu I (Levenberg, as in Foresee & Hagan),
    /// true = mu diag(H) (Marquardt's scale-invariant form).
    pub diagonal_damping: bool,
    /// Warm start: plain (unregularized) Levenberg-Marquardt on E_D until an accepted step
    /// lowers E_D by less than this fraction, then Bayesian regularization (initialised
    /// with gamma = N, as Foresee & Hagan do at the first epoch). 0 disables the warm start.
    pub warmup_tol: f64,
    /// Damping update: false = multiply by `mu_dec` / `mu_inc` (Hagan & Menhaj, as in
    /// trainbr); true = Nielsen's gain-ratio rule (Nielsen 1999; Madsen, Nielsen & Tingleff
    /// 2004): after a step with gain ratio rho = actual / predicted decrease of F > 0,
    /// mu *= max(1/3, 1 - (2 rho - 1)^3); after a failure mu *= nu, nu *= 2 (nu = 2 after a
    /// success). Fewer rejected trial steps.
    pub gain_ratio_mu: bool,
    /// Residuals per parallel work unit (static networks). Part of the arithmetic: the
    /// result's bits depend on it, not on the number of threads.
    pub chunk_size: usize,
}

impl Default for LmConfig {
    fn default() -> Self {
        LmConfig {
            hidden: 10,
            seed: 1,
            max_epochs: 200,
            mu_init: 0.005,
            mu_dec: 0.1,
            mu_inc: 10.0,
            mu_max: 1e10,
            regularization: Regularization::PerGroup,
            tol_objective: 1e-4,
            tol_gamma: 1e-2,
            patience: 3,
            diagonal_damping: false,
            gain_ratio_mu: true,
            warmup_tol: 0.05,
            chunk_size: 2048,
        }
    }
}

impl LmConfig {
    pub(crate) fn validate(&self) -> Result<(), NnError> {
        let bad = |what: &str| Err(NnError::BadConfig(what.to_string()));
        if self.hidden == 0 {
            return bad("hidden must be >= 1");
        }
        if self.max_epochs == 0 {
            return bad("max_epochs must be >= 1");
        }
        if !(self.mu_init > 0.0 && self.mu_init.is_finite()) {
            return bad("mu_init must be positive and finite");
        }
        if !(self.mu_dec > 0.0 && self.mu_dec < 1.0) {
            return bad("mu_dec must be in (0, 1)");
        }
        if !(self.mu_inc > 1.0 && self.mu_inc.is_finite()) {
            return bad("mu_inc must be > 1");
        }
        if self.mu_max.partial_cmp(&self.mu_init) != Some(std::cmp::Ordering::Greater) {
            return bad("mu_max must exceed mu_init");
        }
        if self.chunk_size == 0 {
            return bad("chunk_size must be >= 1");
        }
        if !(self.tol_objective >= 0.0 && self.tol_gamma >= 0.0) {
            return bad("tolerances must be >= 0");
        }
        Ok(())
    }
}

/// Why training stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StopReason {
    /// F and gamma settled (see [`LmConfig::tol_objective`], [`LmConfig::tol_gamma`]).
    Converged,
    /// `max_epochs` reached.
    MaxEpochs,
    /// No step decreased F before mu exceeded `mu_max` (a minimum for practical purposes).
    MuMax,
}

/// One epoch of the history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpochRecord {
    /// Epoch index, from 0.
    pub epoch: usize,
    /// True for warm-start epochs (plain LM: alpha ~ 0 and beta = 1 are placeholders, not
    /// estimates; see [`LmConfig::warmup_tol`]).
    pub warmup: bool,
    /// Weight-decay precision alpha used for this epoch's step.
    pub alpha: f64,
    /// Noise precision beta_g of each group (conventional: all equal).
    pub betas: Vec<f64>,
    /// Implied noise standard deviation of each group, 1 / sqrt(2 beta_g) (output units).
    pub noise_std: Vec<f64>,
    /// Effective number of parameters gamma (sum of `gammas`).
    pub gamma: f64,
    /// gamma_g of each group.
    pub gammas: Vec<f64>,
    /// E_Dg (sum of squared residuals of each group) at the start of the epoch.
    pub e_d: Vec<f64>,
    /// E_W at the start of the epoch.
    pub e_w: f64,
    /// F = sum beta_g E_Dg + alpha E_W at the start of the epoch.
    pub objective: f64,
    /// F after the accepted step (same alpha, betas); equals `objective` if none accepted.
    pub objective_after: f64,
    /// Marquardt damping after the epoch.
    pub mu: f64,
    /// Trial steps tried in this epoch.
    pub trials: usize,
    /// Wall-clock seconds since training started, at the end of the epoch (not part of
    /// the deterministic result).
    pub elapsed_s: f64,
}

/// Final state of one experiment group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroupReport {
    /// Group name as given with the data.
    pub name: String,
    /// Residuals in the group.
    pub n: usize,
    /// Final beta_g.
    pub beta: f64,
    /// Implied noise standard deviation 1 / sqrt(2 beta_g), in output units.
    pub noise_std: f64,
    /// Final gamma_g.
    pub gamma: f64,
    /// Training RMSE of the group, sqrt(E_Dg / n_g), in output units.
    pub rmse: f64,
}

/// Result summary of a training run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainingReport {
    /// Number of parameters N.
    pub n_params: usize,
    /// Conventional or per-group.
    pub regularization: Regularization,
    /// Why the loop ended.
    pub stop_reason: StopReason,
    /// Per-epoch history.
    pub epochs: Vec<EpochRecord>,
    /// Final alpha.
    pub alpha: f64,
    /// Final gamma.
    pub gamma: f64,
    /// Final per-group figures.
    pub groups: Vec<GroupReport>,
    /// Training RMSE over all residuals.
    pub rmse: f64,
}

/// A least-squares problem the engine can train: residuals split into fixed chunks.
pub(crate) trait LmProblem: Sync {
    fn n_params(&self) -> usize;
    fn n_groups(&self) -> usize;
    fn n_chunks(&self) -> usize;
    /// Add Jacobian rows, residuals and squared errors of chunk `c` at `theta` into `acc`.
    fn accumulate_chunk(&self, theta: &[f64], c: usize, acc: &mut ChunkAcc);
    /// Add the squared residuals of chunk `c` at `theta` into `sse` (per group); a
    /// non-finite prediction must make the sum non-finite.
    fn sse_chunk(&self, theta: &[f64], c: usize, sse: &mut [f64]);
}

pub(crate) struct Totals {
    pub groups: Vec<GroupAcc>,
}

pub(crate) fn accumulate<P: LmProblem>(p: &P, theta: &[f64]) -> Totals {
    let (n, g) = (p.n_params(), p.n_groups());
    let parts: Vec<ChunkAcc> = (0..p.n_chunks())
        .into_par_iter()
        .map(|c| {
            let mut acc = ChunkAcc::new(n, g);
            p.accumulate_chunk(theta, c, &mut acc);
            acc.flush();
            acc
        })
        .collect();
    let mut it = parts.into_iter();
    let mut total = it.next().unwrap_or_else(|| ChunkAcc::new(n, g));
    for part in it {
        for (a, b) in total.groups.iter_mut().zip(&part.groups) {
            a.add(b);
        }
    }
    for ga in &mut total.groups {
        linalg::mirror_upper(&mut ga.jtj, n);
    }
    Totals {
        groups: total.groups,
    }
}

pub(crate) fn sse<P: LmProblem>(p: &P, theta: &[f64]) -> Vec<f64> {
    let g = p.n_groups();
    let parts: Vec<Vec<f64>> = (0..p.n_chunks())
        .into_par_iter()
        .map(|c| {
            let mut s = vec![0.0; g];
            p.sse_chunk(theta, c, &mut s);
            s
        })
        .collect();
    let mut total = vec![0.0; g];
    for part in parts {
        for (t, s) in total.iter_mut().zip(part) {
            *t += s;
        }
    }
    total
}

/// Hyperparameters carried between training phases (open loop -> closed loop).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Hyper {
    pub alpha: f64,
    pub betas: Vec<f64>,
}

/// Smallest E used in a division (an exactly zero error would give an infinite precision).
const TINY: f64 = 1e-300;

/// Run the loop from `theta` (updated in place). `start` gives initial hyperparameters
/// (otherwise gamma = N initialisation). `group_names` labels the report.
pub(crate) fn train<P: LmProblem>(
    p: &P,
    theta: &mut [f64],
    cfg: &LmConfig,
    group_names: &[String],
    start: Option<Hyper>,
    observer: &mut dyn FnMut(&EpochRecord),
) -> Result<(TrainingReport, Hyper), NnError> {
    cfg.validate()?;
    let n = p.n_params();
    let ng = p.n_groups();
    let clock = Instant::now();
    // Beta classes: per-group, or all groups sharing class 0.
    let class_of: Vec<usize> = match cfg.regularization {
        Regularization::PerGroup => (0..ng).collect(),
        Regularization::Conventional => vec![0; ng],
    };
    let n_classes = class_of.iter().max().map_or(0, |m| m + 1);

    let mut tot = accumulate(p, theta);
    let counts: Vec<usize> = tot.groups.iter().map(|g| g.count).collect();
    let total_count: usize = counts.iter().sum();
    if total_count == 0 {
        return Err(NnError::EmptyData("no residuals to train on".into()));
    }
    let mut class_counts = vec![0usize; n_classes];
    for (g, &c) in class_of.iter().enumerate() {
        class_counts[c] += counts[g];
    }
    check_finite(&tot, "initial network output")?;

    let mut mu = cfg.mu_init;
    let mut nu = 2.0;
    // Handed-over hyperparameters are used only if they are real estimates (a previous run
    // that ended inside its warm-up has none).
    let mut hyper: Option<Hyper> = start.filter(|h| {
        h.betas.len() == n_classes && h.alpha > 0.0 && h.betas.iter().any(|b| *b > 0.0)
    });
    let mut history = Vec::new();
    let mut calm = 0usize;
    let mut prev_gamma: Option<f64> = None;
    let mut stop = StopReason::MaxEpochs;
    let mut gammas_g = vec![0.0; ng];
    let mut gamma = n as f64;
    // Warm-up (plain LM) unless disabled or hyperparameters were handed over.
    let mut warm = cfg.warmup_tol > 0.0 && hyper.is_none();

    for epoch in 0..cfg.max_epochs {
        let e_w: f64 = theta.iter().map(|w| w * w).sum();
        let e_d: Vec<f64> = tot.groups.iter().map(|g| g.sse).collect();
        let mut class_ed = vec![0.0; n_classes];
        for (g, &c) in class_of.iter().enumerate() {
            class_ed[c] += e_d[g];
        }
        // Class data Hessians A_c = sum of their groups' J^T J.
        let class_a: Vec<Vec<f64>> = (0..n_classes)
            .map(|c| {
                let mut a = vec![0.0; n * n];
                for (g, &cg) in class_of.iter().enumerate() {
                    if cg == c {
                        for (x, y) in a.iter_mut().zip(&tot.groups[g].jtj) {
                            *x += *y;
                        }
                    }
                }
                a
            })
            .collect();

        // --- re-estimate alpha, beta_c ---
        let (alpha, betas) = match &hyper {
            None => {
                // Foresee & Hagan initialisation: gamma = N, split by sample count.
                gamma = n as f64;
                let alpha = if e_w > 0.0 { gamma / (2.0 * e_w) } else { 1.0 };
                let betas = (0..n_classes)
                    .map(|c| {
                        let nc = class_counts[c] as f64;
                        let gc = gamma * nc / total_count as f64;
                        let dof = if nc - gc > 0.0 { nc - gc } else { nc };
                        // A group without samples carries no likelihood term.
                        if nc == 0.0 {
                            0.0
                        } else {
                            dof / (2.0 * class_ed[c].max(TINY))
                        }
                    })
                    .collect::<Vec<_>>();
                for (g, &c) in class_of.iter().enumerate() {
                    gammas_g[g] = gamma * counts[g] as f64 / total_count as f64;
                    let _ = c;
                }
                (alpha, betas)
            }
            Some(h) => {
                let mut hm = vec![0.0; n * n];
                for (c, a) in class_a.iter().enumerate() {
                    let b2 = 2.0 * h.betas[c];
                    for (x, y) in hm.iter_mut().zip(a) {
                        *x += b2 * *y;
                    }
                }
                for i in 0..n {
                    hm[i * n + i] += 2.0 * h.alpha;
                }
                match linalg::cholesky(&hm, n) {
                    Some(l) => {
                        let hinv = linalg::cholesky_inverse(&l, n);
                        let tr: f64 = (0..n).map(|i| hinv[i * n + i]).sum();
                        gamma = (n as f64 - 2.0 * h.alpha * tr).clamp(0.0, n as f64);
                        // gamma_g = tr(2 beta_c A_g H^-1) for each group.
                        for g in 0..ng {
                            let bc = h.betas[class_of[g]];
                            gammas_g[g] =
                                2.0 * bc * linalg::trace_of_product_sym(&tot.groups[g].jtj, &hinv);
                        }
                        let alpha = if e_w > 0.0 { gamma / (2.0 * e_w) } else { 1.0 };
                        let betas = (0..n_classes)
                            .map(|c| {
                                let nc = class_counts[c] as f64;
                                let gc: f64 = (0..ng)
                                    .filter(|&g| class_of[g] == c)
                                    .map(|g| gammas_g[g])
                                    .sum();
                                let dof = (nc - gc).max(1.0);
                                if nc == 0.0 {
                                    0.0
                                } else {
                                    dof / (2.0 * class_ed[c].max(TINY))
                                }
                            })
                            .collect::<Vec<_>>();
                        (alpha, betas)
                    }
                    // Not expected (H is alpha-shifted), but keep the previous values.
                    None => (h.alpha, h.betas.clone()),
                }
            }
        };
        let alpha = if alpha > 0.0 { alpha } else { TINY };
        let (alpha, betas) = if warm {
            // Plain least squares: F = E_D (alpha ~ 0, beta = 1); hyperparameters start
            // from gamma = N when the warm-up ends.
            (TINY, vec![1.0; n_classes])
        } else {
            hyper = Some(Hyper {
                alpha,
                betas: betas.clone(),
            });
            (alpha, betas)
        };
        let objective = (0..n_classes).map(|c| betas[c] * class_ed[c]).sum::<f64>() + alpha * e_w;

        // --- Levenberg-Marquardt step ---
        let mut hm = vec![0.0; n * n];
        let mut grad = vec![0.0; n];
        for g in 0..ng {
            let b = betas[class_of[g]];
            for (x, y) in hm.iter_mut().zip(&tot.groups[g].jtj) {
                *x += b * *y;
            }
            for (x, y) in grad.iter_mut().zip(&tot.groups[g].jte) {
                *x += b * *y;
            }
        }
        for i in 0..n {
            grad[i] += alpha * theta[i];
        }
        let mut trials = 0;
        let mut accepted: Option<(Vec<f64>, f64)> = None;
        while mu <= cfg.mu_max {
            trials += 1;
            let mut m = hm.clone();
            let damp: Vec<f64> = (0..n)
                .map(|i| {
                    if cfg.diagonal_damping {
                        mu * (hm[i * n + i] + alpha)
                    } else {
                        mu
                    }
                })
                .collect();
            for i in 0..n {
                m[i * n + i] += alpha + damp[i];
            }
            if let Some(l) = linalg::cholesky(&m, n) {
                let mut delta: Vec<f64> = grad.iter().map(|g| -g).collect();
                linalg::cholesky_solve(&l, n, &mut delta);
                let trial: Vec<f64> = theta.iter().zip(&delta).map(|(w, d)| w + d).collect();
                let s = sse(p, &trial);
                let mut cs = vec![0.0; n_classes];
                for (g, &c) in class_of.iter().enumerate() {
                    cs[c] += s[g];
                }
                let ew: f64 = trial.iter().map(|w| w * w).sum();
                let f = (0..n_classes).map(|c| betas[c] * cs[c]).sum::<f64>() + alpha * ew;
                if f.is_finite() && f < objective {
                    if cfg.gain_ratio_mu {
                        // Decrease predicted by the quadratic model (half-scaled: grad and
                        // hm are half of F's gradient and Gauss-Newton Hessian).
                        let pred: f64 = (0..n)
                            .map(|i| -grad[i] * delta[i] + damp[i] * delta[i] * delta[i])
                            .sum();
                        let rho = (objective - f) / pred.max(TINY);
                        let c = 2.0 * rho - 1.0;
                        mu *= (1.0 - c * c * c).max(1.0 / 3.0);
                        nu = 2.0;
                    } else {
                        mu *= cfg.mu_dec;
                    }
                    accepted = Some((trial, f));
                    break;
                }
            }
            if cfg.gain_ratio_mu {
                mu *= nu;
                nu *= 2.0;
            } else {
                mu *= cfg.mu_inc;
            }
        }
        let objective_after = accepted.as_ref().map_or(objective, |(_, f)| *f);
        let record = EpochRecord {
            epoch,
            warmup: warm,
            alpha,
            betas: class_of.iter().map(|&c| betas[c]).collect(),
            noise_std: class_of
                .iter()
                .map(|&c| 1.0 / (2.0 * betas[c]).sqrt())
                .collect(),
            gamma,
            gammas: gammas_g.clone(),
            e_d: e_d.clone(),
            e_w,
            objective,
            objective_after,
            mu,
            trials,
            elapsed_s: clock.elapsed().as_secs_f64(),
        };
        observer(&record);
        history.push(record);
        let Some((trial, f)) = accepted else {
            stop = StopReason::MuMax;
            break;
        };
        theta.copy_from_slice(&trial);
        tot = accumulate(p, theta);
        check_finite(&tot, "network output after an accepted step")?;

        let rel_f = (objective - f) / objective.abs().max(TINY);
        if warm {
            if rel_f < cfg.warmup_tol {
                warm = false;
                // beta jumps from 1 to ~1/(2 sigma^2): rescale mu with it.
                let sum_ed: f64 = tot.groups.iter().map(|g| g.sse).sum();
                mu *= (total_count as f64 / (2.0 * sum_ed.max(TINY))).max(1.0);
            }
            continue;
        }
        let rel_g = prev_gamma.map_or(f64::INFINITY, |pg| (gamma - pg).abs() / pg.max(1.0));
        prev_gamma = Some(gamma);
        if rel_f < cfg.tol_objective && rel_g < cfg.tol_gamma {
            calm += 1;
            if calm >= cfg.patience {
                stop = StopReason::Converged;
                break;
            }
        } else {
            calm = 0;
        }
    }

    let last = hyper.clone().unwrap_or(Hyper {
        alpha: 0.0,
        betas: vec![0.0; n_classes],
    });
    let groups = (0..ng)
        .map(|g| {
            let beta = last.betas[class_of[g]];
            GroupReport {
                name: group_names
                    .get(g)
                    .cloned()
                    .unwrap_or_else(|| format!("group{g}")),
                n: counts[g],
                beta,
                noise_std: 1.0 / (2.0 * beta).sqrt(),
                gamma: gammas_g[g],
                rmse: if counts[g] > 0 {
                    (tot.groups[g].sse / counts[g] as f64).sqrt()
                } else {
                    0.0
                },
            }
        })
        .collect();
    let sse_all: f64 = tot.groups.iter().map(|g| g.sse).sum();
    Ok((
        TrainingReport {
            n_params: n,
            regularization: cfg.regularization,
            stop_reason: stop,
            epochs: history,
            alpha: last.alpha,
            gamma,
            groups,
            rmse: (sse_all / total_count as f64).sqrt(),
        },
        last,
    ))
}

fn check_finite(t: &Totals, what: &str) -> Result<(), NnError> {
    if t.groups.iter().all(|g| g.sse.is_finite()) {
        Ok(())
    } else {
        Err(NnError::NonFinite(format!("{what} is not finite")))
    }
}

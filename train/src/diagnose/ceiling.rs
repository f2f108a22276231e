//! The black-box ceiling: how much of the quasi-steady model's error a model without physics
//! removes on the same runs, beside what the named causes remove.
//!
//! The black box is Ignatyev & Khrabrov's recurrent (NARX) network, trained by
//! Levenberg-Marquardt with a Bayesian noise weight per kind of experiment, on the diagnosis's
//! own training runs (the screened campaign) and run closed loop on its own held-out dynamic
//! runs. Baseline, final model and network are scored on the same samples of those runs (after
//! the network's warm-up, samples the screening left out excluded), each run weighing what it
//! weighs in the held-out MSE.
//!
//! Shares explained (diagnosis/1 `ceiling`): with noise floor s and RMSEs e,
//! share = 1 - (e_model^2 - s^2) / (e_baseline^2 - s^2).
//!
//! Structure remains that the catalogue does not name when both hold: the network is better
//! over the held-out runs than chance allows (a one-sided Wilcoxon signed-rank test at
//! [`REMAINS_P`] on each run's ln(MSE final / MSE network): held-out runs are independent
//! experiments, the log ratio makes a run's relative gain count whatever its error scale, and
//! the rank test needs no assumption on how those gains are distributed),
//! and the named causes explain less than [`REACHED_SHARE`] of what the network explains (below
//! that, the physical model is not said to have reached the ceiling). Where it sits is then the
//! split of the excess (final squared error less the network's) over bins of angle of attack,
//! direction of the motion and reduced-frequency class.

use super::prep::Series;
use crate::campaign::Campaign;
use crate::identify::{data, networks};
use crate::nn::Regularization;

/// Hidden units of the ceiling network (those of `hialpha compare`'s default).
pub const CEILING_HIDDEN: usize = 10;
/// Seed of the ceiling network's initial weights (that of `hialpha compare`'s default).
pub const CEILING_SEED: u64 = 1;
/// Level of the one-sided signed-rank test that the network is better over runs than chance.
pub const REMAINS_P: f64 = 0.01;
/// The physical model reaches the ceiling when it explains this share of what the network
/// explains.
pub const REACHED_SHARE: f64 = 0.8;
/// Width of the angle-of-attack bins of [`Place`] (deg).
const ALPHA_BIN_DEG: f64 = 4.0;
/// Reduced-frequency classes: quasi-steady below 0.05, unsteady to 0.2, highly unsteady above
/// (the usual classes of aerofoil unsteady aerodynamics, Leishman).
const K_CLASSES: [(f64, f64, &str); 3] = [
    (0.0, 0.05, "k < 0.05"),
    (0.05, 0.2, "k 0.05-0.2"),
    (0.2, f64::INFINITY, "k > 0.2"),
];
/// At most this many places are listed; listing stops once they hold this share of the excess.
const MAX_PLACES: usize = 4;
const PLACES_SHARE: f64 = 0.6;

/// Where the network beats the final model: one bin of the held-out samples.
#[derive(Debug, Clone)]
pub struct Place {
    /// Angle-of-attack band (deg).
    pub alpha_deg: (f64, f64),
    /// `rising` (alpha_dot >= 0) or `falling`.
    pub direction: &'static str,
    /// Reduced-frequency class of the run (`no frequency` for sweeps and free runs).
    pub reduced_frequency: &'static str,
    /// Share of the total excess (final squared error less the network's) in this bin.
    pub share: f64,
    /// RMS residual of the final model and of the network in the bin.
    pub rmse_final: f64,
    /// RMS residual of the network in the bin.
    pub rmse_ceiling: f64,
}

/// The ceiling as measured.
#[derive(Debug, Clone)]
pub struct Ceiling {
    /// The black box: `rnn`.
    pub model: &'static str,
    /// Hidden units and seed of the network.
    pub hidden: usize,
    /// Seed of the initial weights.
    pub seed: u64,
    /// Held-out runs scored (indices into the diagnosis's series).
    pub runs: Vec<usize>,
    /// RMSEs over those runs' scored samples: baseline, final model, network.
    pub rmse_baseline: f64,
    /// Final model.
    pub rmse_final: f64,
    /// Network.
    pub rmse_ceiling: f64,
    /// Noise floor over the same runs.
    pub noise_rms: f64,
    /// Share of the baseline's error above the noise that the final model removes.
    pub explained_by_findings: f64,
    /// Share the network removes.
    pub explained_by_ceiling: f64,
    /// Held-out runs on which the network's MSE is lower, and on which it is higher.
    pub runs_better: usize,
    /// Runs on which the network's MSE is higher.
    pub runs_worse: usize,
    /// One-sided Wilcoxon signed-rank p-value of the runs' log MSE ratios (final / network).
    pub p_value: f64,
    /// True when structure remains (see the module doc).
    pub remains: bool,
    /// Where the excess sits (largest first), when `remains`.
    pub places: Vec<Place>,
}

/// One-sided p-value of the Wilcoxon signed-rank statistic W+ (sum of the ranks of |d| over the
/// positive d; zeros dropped, tied |d| given their mean rank): P(W+ >= observed) under
/// symmetry about zero, exact by counting sign assignments (rank sums in half units so that
/// mean ranks stay integers).
fn signed_rank_p(d: &[f64]) -> f64 {
    let mut a: Vec<(f64, bool)> = d
        .iter()
        .filter(|x| **x != 0.0 && x.is_finite())
        .map(|x| (x.abs(), *x > 0.0))
        .collect();
    let n = a.len();
    if n == 0 {
        return 1.0;
    }
    a.sort_by(|x, y| x.0.total_cmp(&y.0));
    // Twice the rank of each (1-based, ties at their mean).
    let mut r2 = vec![0usize; n];
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && a[j + 1].0 == a[i].0 {
            j += 1;
        }
        for r in &mut r2[i..=j] {
            *r = i + j + 2;
        }
        i = j + 1;
    }
    let w: usize = (0..n).filter(|&k| a[k].1).map(|k| r2[k]).sum();
    // prob[s]: probability that the positive ranks sum to s (half units), each sign a fair
    // coin; kept as probabilities so that no count overflows however many runs.
    let total: usize = r2.iter().sum();
    let mut prob = vec![0.0f64; total + 1];
    prob[0] = 1.0;
    let mut reach = 0;
    for &r in &r2 {
        for s in (0..=reach).rev() {
            let p = prob[s];
            if p > 0.0 {
                prob[s + r] += 0.5 * p;
                prob[s] = 0.5 * p;
            }
        }
        reach += r;
    }
    prob[w..].iter().sum::<f64>().min(1.0)
}

/// 1 - (e^2 - s^2) / (b^2 - s^2).
fn share(e: f64, b: f64, s: f64) -> f64 {
    let den = b * b - s * s;
    if den <= 0.0 {
        return f64::NAN;
    }
    1.0 - (e * e - s * s) / den
}

/// Trains the network on `train` and scores it beside `predictions` (baseline, final; every
/// run) on the dynamic runs of `val`. `campaign` is the screened campaign the series were
/// prepared from (series index = run index).
pub fn measure(
    campaign: &Campaign,
    coefficient: &str,
    series: &[Series],
    train: &[usize],
    val: &[usize],
    predictions: &[(Vec<f64>, Vec<f64>)],
) -> Result<Ceiling, String> {
    let net = networks::train_rnn(
        campaign,
        train,
        coefficient,
        Regularization::PerGroup,
        CEILING_HIDDEN,
        CEILING_SEED,
    )
    .map_err(|e| format!("{e:#}"))?;
    let coefs = [coefficient.to_string()];
    let cm = campaign.reference_length_m;
    // Per run: weight, sums of squares (baseline, final, network), samples.
    struct RunSums {
        w: f64,
        n: f64,
        b: f64,
        f: f64,
        c: f64,
        noise: f64,
    }
    let mut sums: Vec<(usize, RunSums)> = Vec::new();
    // Per bin: (excess, sum r_f^2, sum r_c^2, weight) keyed by (alpha bin, rising, k class).
    let mut bins: std::collections::BTreeMap<(i64, bool, usize), [f64; 4]> = Default::default();
    for &i in val {
        let s = &series[i];
        if s.is_static() {
            continue;
        }
        let Some(ds) = data::series(campaign, s.index, &coefs) else {
            continue;
        };
        let (first, pc) =
            networks::predict_rnn_aligned(&net, &ds, cm).map_err(|e| format!("{e:#}"))?;
        let (pb, pf) = &predictions[i];
        let kc = s.motion.k.map(|k| {
            K_CLASSES
                .iter()
                .position(|(lo, hi, _)| k >= *lo && k < *hi)
                .unwrap_or(K_CLASSES.len() - 1)
        });
        let mut r = RunSums {
            w: s.run_w,
            n: 0.0,
            b: 0.0,
            f: 0.0,
            c: 0.0,
            noise: s.noise_sd * s.noise_sd,
        };
        let mut per_sample = Vec::new();
        for (j, c) in pc.iter().enumerate() {
            let k = first + j;
            if k >= s.len() || s.w[k] <= 0.0 {
                continue;
            }
            let y = s.y[k];
            let (eb, ef, ec) = (y - pb[k], y - pf[k], y - c);
            r.n += 1.0;
            r.b += eb * eb;
            r.f += ef * ef;
            r.c += ec * ec;
            per_sample.push((k, ef * ef, ec * ec));
        }
        if r.n == 0.0 || !r.noise.is_finite() {
            continue;
        }
        let wk = r.w / r.n;
        for (k, f2, c2) in per_sample {
            let a = s.alpha_rad[k].to_degrees();
            let key = (
                (a / ALPHA_BIN_DEG).floor() as i64,
                s.alpha_dot_rad_s[k] >= 0.0,
                kc.unwrap_or(K_CLASSES.len()),
            );
            let e = bins.entry(key).or_insert([0.0; 4]);
            e[0] += wk * (f2 - c2);
            e[1] += wk * f2;
            e[2] += wk * c2;
            e[3] += wk;
        }
        sums.push((i, r));
    }
    if sums.is_empty() {
        return Err("no held-out dynamic run with samples the network predicts".into());
    }
    let wsum: f64 = sums.iter().map(|(_, r)| r.w).sum();
    let mean = |g: &dyn Fn(&RunSums) -> f64| {
        (sums.iter().map(|(_, r)| r.w * g(r)).sum::<f64>() / wsum).sqrt()
    };
    let rmse_baseline = mean(&|r| r.b / r.n);
    let rmse_final = mean(&|r| r.f / r.n);
    let rmse_ceiling = mean(&|r| r.c / r.n);
    let noise_rms = mean(&|r| r.noise);
    let runs_better = sums.iter().filter(|(_, r)| r.c < r.f).count();
    let runs_worse = sums.iter().filter(|(_, r)| r.c > r.f).count();
    let log_ratios: Vec<f64> = sums
        .iter()
        .filter(|(_, r)| r.c > 0.0 && r.f > 0.0)
        .map(|(_, r)| (r.f / r.c).ln())
        .collect();
    let p_value = signed_rank_p(&log_ratios);
    let (ef, ec) = (
        share(rmse_final, rmse_baseline, noise_rms),
        share(rmse_ceiling, rmse_baseline, noise_rms),
    );
    let remains = p_value < REMAINS_P && ef < REACHED_SHARE * ec;
    let mut places = Vec::new();
    if remains {
        let total: f64 = bins.values().map(|v| v[0]).filter(|v| *v > 0.0).sum();
        let mut ranked: Vec<_> = bins.iter().filter(|(_, v)| v[0] > 0.0).collect();
        ranked.sort_by(|a, b| b.1[0].total_cmp(&a.1[0]).then(a.0.cmp(b.0)));
        let mut held = 0.0;
        for ((ab, rising, kc), v) in ranked {
            if places.len() >= MAX_PLACES || held >= PLACES_SHARE {
                break;
            }
            held += v[0] / total;
            places.push(Place {
                alpha_deg: (*ab as f64 * ALPHA_BIN_DEG, (*ab + 1) as f64 * ALPHA_BIN_DEG),
                direction: if *rising { "rising" } else { "falling" },
                reduced_frequency: K_CLASSES.get(*kc).map_or("no frequency", |c| c.2),
                share: v[0] / total,
                rmse_final: (v[1] / v[3]).sqrt(),
                rmse_ceiling: (v[2] / v[3]).sqrt(),
            });
        }
    }
    Ok(Ceiling {
        model: "rnn",
        hidden: CEILING_HIDDEN,
        seed: CEILING_SEED,
        runs: sums.iter().map(|(i, _)| *i).collect(),
        explained_by_findings: ef,
        explained_by_ceiling: ec,
        rmse_baseline,
        rmse_final,
        rmse_ceiling,
        noise_rms,
        runs_better,
        runs_worse,
        p_value,
        remains,
        places,
    })
}

impl Ceiling {
    /// The ceiling in words, for report.md and report.html.
    pub fn words(&self) -> String {
        let mut s = format!(
            "A recurrent network ({} hidden units, trained on the same runs with a noise weight per kind of experiment) reaches {:.4} on the {} held-out dynamic runs, where the quasi-steady model has {:.4} and the final model {:.4} (noise floor {:.4}): the named causes remove {:.0} % of the quasi-steady model's error above the noise, the network {:.0} %.",
            self.hidden,
            self.rmse_ceiling,
            self.runs.len(),
            self.rmse_baseline,
            self.rmse_final,
            self.noise_rms,
            100.0 * self.explained_by_findings,
            100.0 * self.explained_by_ceiling
        );
        if self.remains {
            s.push_str(&format!(
                " The network is better on {} of {} runs (signed-rank test p = {:.2e}): structure remains that the catalogue does not name. It sits at",
                self.runs_better,
                self.runs_better + self.runs_worse,
                self.p_value
            ));
            for (n, p) in self.places.iter().enumerate() {
                s.push_str(&format!(
                    "{} alpha {:.0}-{:.0} deg {}, {} ({:.0} % of the excess; RMS {:.4} against the network's {:.4})",
                    if n == 0 { "" } else { ";" },
                    p.alpha_deg.0,
                    p.alpha_deg.1,
                    p.direction,
                    p.reduced_frequency,
                    100.0 * p.share,
                    p.rmse_final,
                    p.rmse_ceiling
                ));
            }
            s.push('.');
        } else {
            s.push_str(&format!(
                " The network is better on {} of {} runs (signed-rank test p = {:.2e}); the named causes {}.",
                self.runs_better,
                self.runs_better + self.runs_worse,
                self.p_value,
                if self.explained_by_findings >= REACHED_SHARE * self.explained_by_ceiling {
                    "reach the ceiling (80 % of what the network explains or more)"
                } else {
                    "fall short of the ceiling, but not by more than chance over runs"
                }
            ));
        }
        s
    }

    /// The diagnosis/1 `ceiling` entry.
    pub fn json(&self) -> serde_json::Value {
        let r = super::evidence::round;
        serde_json::json!({
            "model": self.model,
            "rmse_validation": r(self.rmse_ceiling),
            "explained_by_findings": r(self.explained_by_findings),
            "explained_by_ceiling": r(self.explained_by_ceiling),
            "rmse_baseline": r(self.rmse_baseline),
            "rmse_final": r(self.rmse_final),
            "noise_rms": r(self.noise_rms),
            "runs": self.runs.len(),
            "hidden_units": self.hidden,
            "seed": self.seed,
            "runs_better": self.runs_better,
            "runs_worse": self.runs_worse,
            "p_value": self.p_value,
            "structure_remains": self.remains,
            "where": self.places.iter().map(|p| serde_json::json!({
                "alpha_deg": [p.alpha_deg.0, p.alpha_deg.1],
                "direction": p.direction,
                "reduced_frequency": p.reduced_frequency,
                "share": r(p.share),
                "rmse_final": r(p.rmse_final),
                "rmse_ceiling": r(p.rmse_ceiling),
            })).collect::<Vec<_>>(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_rank_matches_the_exact_table() {
        // All of n positive: 2^-n; none positive: 1.
        assert!(
            (signed_rank_p(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]) - 1.0 / 256.0).abs() < 1e-15
        );
        assert!((signed_rank_p(&[-1.0, -2.0, -3.0]) - 1.0).abs() < 1e-15);
        // n = 8, the smallest |d| negative: W+ = 35, P(W+ >= 35) = 2/256 (W+ = 35 or 36).
        let d = [-0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];
        assert!((signed_rank_p(&d) - 2.0 / 256.0).abs() < 1e-15);
        // n = 10, W+ = 45 of 55: P = 0.04199 (the exact Wilcoxon tail: 43 of 1024 assignments).
        let d: Vec<f64> = (1..=10)
            .map(|k| if k == 10 { -(k as f64) } else { k as f64 })
            .collect();
        assert!((signed_rank_p(&d) - 43.0 / 1024.0).abs() < 1e-15);
        // Zeros are dropped.
        assert_eq!(signed_rank_p(&[0.0, 1.0]), 0.5);
        // Two thousand runs, half better by chance: p near one half, finite.
        let d: Vec<f64> = (1..=2000)
            .map(|k| if k % 2 == 0 { k as f64 } else { -(k as f64) })
            .collect();
        let p = signed_rank_p(&d);
        assert!(p.is_finite() && (p - 0.5).abs() < 0.05, "{p}");
    }

    #[test]
    fn share_is_one_at_the_noise_floor_and_zero_at_the_baseline() {
        assert!((share(0.1, 0.3, 0.1) - 1.0).abs() < 1e-15);
        assert!(share(0.3, 0.3, 0.1).abs() < 1e-15);
        assert!(share(0.2, 0.1, 0.1).is_nan());
    }
}

//! The diagnosis itself: baseline, what it gets wrong, candidate extensions, greedy selection
//! on held-out runs, and what is left unexplained.

use super::baseline::{self, Baseline};
use super::metrics::{run_error, whiteness, RunError, Whiteness};
use super::prep::{prepare, Series};
use super::rules::{self, Ambiguity, AttachedLag, Bounds, Naming, Verdict};
use super::search::{self, Data, FreshRefit, Scored};
use super::signatures::{measure, Signatures};
use super::split::{categorical_keys, level_name, split, SPLIT_RULE};
use super::structure::{predict, ConditionCoding, Effect, Grid, Structure};
use crate::campaign::{Campaign, ConditionValue, RunKind};
use std::collections::BTreeMap;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The significance rule for adding an extension.
pub const MIN_STEP_GAIN: f64 = 0.12;
/// A cut this large needs only two in three of the changed held-out runs to improve.
pub const LARGE_STEP_GAIN: f64 = 0.25;
/// Held-out RMSE within this factor of the noise floor: nothing left to explain.
pub const NOISE_FLOOR_FACTOR: f64 = 1.15;
/// The significance rule, in words, for the report.
pub const SIGNIFICANCE_RULE: &str = "an extension is added when (1) the held-out RMSE is at least 1.15 x the noise floor (estimated from second differences of the measured coefficient in the held-out runs, weighted as the held-out MSE), (2) it cuts the held-out RMSE by at least 12 % against the current model, and the first finding also by at least 10 % against the quasi-steady model refitted by least squares on the training runs (its damping, and its damping with a correction of its static table, whichever scores better held out; so that a better quasi-steady fit alone never counts as a finding), and (3) the cut is consistent over runs: among held-out runs whose MSE changes by more than 4 %, at least three in four improve (two in three when the cut is 25 % or more); once every finding is in and refitted, a control or condition effect is kept only while removing it (the other findings refitted without it) raises the held-out RMSE by at least 12 %";

/// Options of a diagnosis.
#[derive(Debug, Clone)]
pub struct Options {
    /// Coefficient column (default: the campaign's first).
    pub coefficient: Option<String>,
    /// Largest number of findings.
    pub max_findings: usize,
    /// Measure the black-box ceiling (it trains a recurrent network: 40-55 % of the
    /// diagnosis's time).
    pub ceiling: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            coefficient: None,
            max_findings: 5,
            ceiling: true,
        }
    }
}

/// One candidate tried in one round.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Candidate {
    /// Effect name (with its input or condition).
    pub effect: String,
    /// Held-out RMSE with the candidate added.
    pub rmse_validation: f64,
    /// 1 - rmse / rmse of the current model.
    pub step_gain: f64,
    /// Held-out runs improved / worsened (by more than 4 % in MSE).
    pub runs_improved: usize,
    /// Held-out runs worsened.
    pub runs_worsened: usize,
    /// Whether it met the significance rule.
    pub significant: bool,
    /// Why the naming rules ([`rules::timing_naming`]) keep it from being named.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub not_named: Option<String>,
}

/// A scored candidate, with the earlier findings' standard errors when they were refitted
/// around it.
type ScoredCandidate = (Scored, Candidate, Option<Vec<Vec<f64>>>);

/// One finding: an effect added to the model.
#[derive(Debug, Clone)]
pub struct Finding {
    /// The effect as added (nonlinear parameters).
    pub effect: Effect,
    /// Standard errors of its nonlinear parameters.
    pub se: Vec<f64>,
    /// Held-out RMSE before and after.
    pub rmse_before: f64,
    /// After.
    pub rmse_after: f64,
    /// Evidence paragraph.
    pub evidence: String,
    /// Signatures of the residual just before the effect was added.
    pub before: Signatures,
}

/// The complete diagnosis of one coefficient.
#[derive(Debug)]
pub struct Diagnosis {
    /// Campaign name.
    pub campaign: String,
    /// Campaign data hash.
    pub data_hash: String,
    /// Reference length (m).
    pub reference_length_m: f64,
    /// Coefficient.
    pub coefficient: String,
    /// The runs.
    pub series: Vec<Series>,
    /// Training run indices.
    pub train: Vec<usize>,
    /// Validation run indices.
    pub val: Vec<usize>,
    /// The baseline.
    pub baseline: Baseline,
    /// Baseline as scored.
    pub baseline_scored: Scored,
    /// The quasi-steady model with damping refitted by least squares, scored.
    pub qs_refit: Scored,
    /// The quasi-steady model with static table and damping refitted by least squares on the
    /// training runs, scored (the first finding's reference; never a reported model).
    pub qs_ls: Scored,
    /// Findings, in order.
    pub findings: Vec<Finding>,
    /// The final model, scored.
    pub final_scored: Scored,
    /// Candidates tried, per round.
    pub rounds: Vec<Vec<Candidate>>,
    /// Noise floor of the held-out runs (RMS of their noise estimates).
    pub noise_rms_validation: f64,
    /// Baseline per-run errors, final per-run errors (every run).
    pub run_errors: Vec<(RunError, RunError)>,
    /// Whiteness of the held-out residuals: baseline, final.
    pub whiteness: (Whiteness, Whiteness),
    /// Signatures of the baseline residual (every run).
    pub baseline_signatures: Signatures,
    /// Signatures of the final residual.
    pub final_signatures: Signatures,
    /// Whether structure remains.
    pub unexplained: bool,
    /// What the remaining residual looks like, in words.
    pub residual_description: String,
    /// Predictions of every run: baseline, final.
    pub predictions: Vec<(Vec<f64>, Vec<f64>)>,
    /// Wall-clock time of the analysis (s).
    pub run_time_s: f64,
    /// Structures whose linear unknowns were solved on the training runs (every trial of every
    /// nonlinear search, every candidate and refit): with the samples, what the time scales
    /// with. Not in the reports.
    pub structures_fitted: usize,
    /// Structures scored on the held-out runs.
    pub structures_scored: usize,
    /// Faults the data screening found, each handled before any fit.
    pub data_faults: Vec<crate::faults::Fault>,
    /// What the runs resolve of a filter or a delay.
    pub bounds: Bounds,
    /// The attached-flow phase estimate the timing rules used.
    pub attached: Option<AttachedLag>,
    /// Causes the data cannot tell apart.
    pub ambiguous: Vec<Ambiguity>,
    /// The black-box ceiling on the same runs, or why it could not be measured.
    pub ceiling: Result<super::ceiling::Ceiling, String>,
}

/// Node spacing (deg) of the damping and increment tables.
const GRID_STEP_DEG: f64 = 2.5;

/// The coarse grid of the linear tables over the alpha range of the data.
fn coarse_grid(series: &[Series]) -> Grid {
    let (lo, hi) = baseline::alpha_range(series);
    let span = (hi - lo).max(1e-3);
    let n = ((span / (GRID_STEP_DEG * DEG)).round() as usize + 1).clamp(5, 20);
    Grid::uniform(lo, lo + span, n)
}

fn significance(
    data: &Data,
    reference: &[f64],
    cand: &Scored,
    ref_rmse: f64,
) -> (f64, usize, usize, bool) {
    let step_gain = 1.0 - cand.rmse_validation / ref_rmse;
    let mut improved = 0;
    let mut worse = 0;
    for (a, b) in reference.iter().zip(&cand.val_mse) {
        if *b < 0.96 * a {
            improved += 1;
        } else if *b > 1.04 * a {
            worse += 1;
        }
    }
    let _ = data;
    // A large cut may leave a few runs worse while another, still unmodelled effect (a
    // balance filter, say) dominates them: two in three then suffice.
    let consistent =
        improved >= 3 * worse || (step_gain >= LARGE_STEP_GAIN && improved >= 2 * worse);
    let ok = step_gain >= MIN_STEP_GAIN && improved >= 1 && consistent;
    (step_gain, improved, worse, ok)
}

/// A control effect acts also through the separation lag's state only when that cuts the
/// held-out RMSE by this fraction more.
pub const MIN_INTERACTION_GAIN: f64 = 0.05;

/// The first finding must also beat the quasi-steady model refitted by least squares (its
/// damping, or damping and a static-table correction) by this fraction (a better quasi-steady
/// fit alone is not an effect).
pub const MIN_GAIN_OVER_REFIT: f64 = 0.10;

fn beats_refit(cand: &Scored, refit: &Scored) -> bool {
    1.0 - cand.rmse_validation / refit.rmse_validation >= MIN_GAIN_OVER_REFIT
}

/// The joint first step is tried only when the quasi-steady model with its damping refitted
/// is still this many times the noise floor away.
pub const JOINT_MIN_NOISE_RATIO: f64 = 3.0;

/// Single candidates that may lead a pair in the joint first step (the best ones by held-out
/// RMSE); the second member is any candidate.
const JOINT_TOP: usize = 5;

/// The joint first step. No single effect is significant, yet the residual is far above the
/// noise: two effects whose phases a least-squares damping table each absorbs when alone (a
/// separation lag with a balance filter, say) can together explain it. Each of the best
/// single candidates is paired with every other, the second fitted as a round fits it with the
/// first in place. The best pair is kept when it is significant against the baseline, beats
/// the refitted quasi-steady model (`reference`) by twice the first finding's margin and its
/// first member alone by a step's gain; each member must then still earn its place in the backward check
/// ([`prune_findings`]). Returns the first member alone, the pair and the pair's row.
fn first_pair(
    data: &Data,
    scored: &[ScoredCandidate],
    ref_mse: &[f64],
    ref_rmse: f64,
    reference: &Scored,
) -> Option<(Scored, Scored, Candidate)> {
    let top = &scored[..scored.len().min(JOINT_TOP)];
    let mut best: Option<(usize, Scored)> = None;
    let same_family = |n: &str| matches!(n, "separation_lag" | "second_order_stall");
    for (i, (one, first_row, _)) in top.iter().enumerate() {
        // The first member stands as fitted alone, so the naming rules must allow it; the
        // second is refitted beside it (and the rules judge the pair's final parameters).
        if first_row.not_named.is_some() {
            continue;
        }
        let first_effect = one.structure.effects.last()?;
        // The second member is any candidate: alone it may look useless (a balance filter
        // beside an unmodelled lag runs to its bound), which is why the pair is tried at all.
        for (j, (other, ..)) in scored.iter().enumerate() {
            let second = other.structure.effects.last()?;
            if i == j
                || first_effect.name() == second.name()
                || (same_family(first_effect.name()) && same_family(second.name()))
            {
                continue;
            }
            let Some((st, se)) = search::fit_like(data, &one.structure, second) else {
                continue;
            };
            let Some(mut sc) = data.score(&st) else {
                continue;
            };
            sc.se = se;
            if best
                .as_ref()
                .is_none_or(|(_, b)| sc.rmse_validation < b.rmse_validation)
            {
                best = Some((i, sc));
            }
        }
    }
    let (i, pair) = best?;
    let one = &top[i].0;
    let (g, imp, wor, ok) = significance(data, ref_mse, &pair, ref_rmse);
    let over_refit = 1.0 - pair.rmse_validation / reference.rmse_validation;
    let over_one = 1.0 - pair.rmse_validation / one.rmse_validation;
    if !ok || over_refit < 2.0 * MIN_GAIN_OVER_REFIT || over_one < MIN_STEP_GAIN {
        return None;
    }
    let row = Candidate {
        effect: format!(
            "{} + {} (jointly)",
            effect_label(one.structure.effects.last()?),
            effect_label(pair.structure.effects.last()?)
        ),
        rmse_validation: pair.rmse_validation,
        step_gain: g,
        runs_improved: imp,
        runs_worsened: wor,
        significant: true,
        not_named: None,
    };
    Some((one.clone(), pair, row))
}

/// The finding that `next` adds to `current` (its last effect): standard errors, held-out RMSE
/// before and after, and where `current`'s residual sat.
fn finding_added(current: &Scored, next: &Scored, series: &[Series]) -> Finding {
    let (_, res) = residuals(&current.structure, &current.theta, series);
    Finding {
        effect: next.structure.effects.last().cloned().expect("effect"),
        se: next.se.clone(),
        rmse_before: current.rmse_validation,
        rmse_after: next.rmse_validation,
        evidence: String::new(),
        before: measure(series, &res),
    }
}

/// Candidate condition effects: categorical keys seen at two or more levels in training and
/// at no held-out level unseen in training; numeric keys with more than four distinct values
/// (not one per run) and a spread of at least 5 % of their mean, as a linear trend.
fn condition_candidates(series: &[Series], train: &[usize], val: &[usize]) -> Vec<Effect> {
    let mut out = Vec::new();
    let cats = categorical_keys(series);
    for key in &cats {
        // Runs without the key do not carry the condition: they are no level of it.
        let level_of = |i: usize| series[i].conditions.get(key).map(level_name);
        let mut counts: BTreeMap<String, (usize, usize)> = BTreeMap::new();
        for &i in train {
            let Some(level) = level_of(i) else { continue };
            let e = counts.entry(level).or_default();
            e.1 += 1;
            if is_static_source(&series[i]) {
                e.0 += 1;
            }
        }
        if counts.len() < 2 {
            continue;
        }
        if val
            .iter()
            .any(|&i| level_of(i).is_some_and(|l| !counts.contains_key(&l)))
        {
            continue;
        }
        // Reference: the level the static table rests on most (then the most common).
        let reference = counts
            .iter()
            .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
            .map(|x| x.0.clone())
            .unwrap_or_default();
        let levels: Vec<String> = counts
            .keys()
            .filter(|l| **l != reference)
            .cloned()
            .collect();
        let shares = levels
            .iter()
            .map(|l| {
                baseline::static_fit(series, train, |s, _| {
                    let lv = s.conditions.get(key).map(level_name).unwrap_or_default();
                    if lv == *l {
                        1.0
                    } else {
                        0.0
                    }
                })
                .0
            })
            .collect();
        out.push(Effect::ConditionEffect {
            key: key.clone(),
            coding: ConditionCoding::Levels {
                reference,
                levels,
                shares,
            },
        });
    }
    let mut keys: Vec<&String> = series.iter().flat_map(|s| s.conditions.keys()).collect();
    keys.sort();
    keys.dedup();
    for key in keys {
        if cats.contains(key) {
            continue;
        }
        // Numeric on every run that carries it; runs without it sit at the centre (no
        // increment) and take no part in the centre or the spread.
        if series
            .iter()
            .any(|s| matches!(s.conditions.get(key), Some(ConditionValue::Text(_))))
        {
            continue;
        }
        let vals: Vec<Option<f64>> = series
            .iter()
            .map(|s| match s.conditions.get(key) {
                Some(ConditionValue::Number(v)) => Some(*v),
                _ => None,
            })
            .collect();
        let mut u: Vec<f64> = vals.iter().flatten().copied().collect();
        let carriers = u.len();
        u.sort_by(f64::total_cmp);
        u.dedup();
        if u.len() <= 4 || u.len() == carriers {
            continue;
        }
        let train: Vec<usize> = train
            .iter()
            .copied()
            .filter(|&i| vals[i].is_some())
            .collect();
        let vals: Vec<f64> = vals.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
        // Centred on the runs the static table rests on, so that the increment is zero there.
        let src: Vec<usize> = train
            .iter()
            .copied()
            .filter(|&i| is_static_source(&series[i]))
            .collect();
        let src = if src.is_empty() { train.to_vec() } else { src };
        let tv: Vec<f64> = src.iter().map(|&i| vals[i]).collect();
        let mean = tv.iter().sum::<f64>() / tv.len() as f64;
        let sd = (train.iter().map(|&i| (vals[i] - mean).powi(2)).sum::<f64>()
            / train.len() as f64)
            .sqrt();
        // A spread of a few per cent (Reynolds numbers of one nominal setting) is scatter
        // between runs, not a covariate.
        if sd > 0.05 * mean.abs() {
            out.push(Effect::ConditionEffect {
                key: key.clone(),
                coding: ConditionCoding::Numeric { mean, scale: sd },
            });
        }
    }
    out
}

fn is_static_source(s: &Series) -> bool {
    matches!(s.kind, RunKind::Static | RunKind::Sweep)
}

fn control_candidates(series: &[Series], train: &[usize]) -> Vec<Effect> {
    let mut cols: Vec<&String> = train
        .iter()
        .flat_map(|&i| series[i].controls_rad.keys())
        .collect();
    cols.sort();
    cols.dedup();
    cols.into_iter()
        .filter(|c| {
            let v: Vec<f64> = train
                .iter()
                .filter_map(|&i| series[i].controls_rad.get(*c))
                .flat_map(|d| d.iter().copied())
                .collect();
            let m = v.iter().sum::<f64>() / v.len().max(1) as f64;
            let sd =
                (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len().max(1) as f64).sqrt();
            sd > 0.05 * DEG
        })
        .map(|c| Effect::ControlEffect {
            column: c.clone(),
            centre: baseline::static_fit(series, train, |s, i| {
                s.controls_rad.get(c).map_or(0.0, |d| d[i])
            })
            .0,
            lag_interaction: false,
        })
        .collect()
}

/// Label of an effect in lists (with its input or condition).
pub fn effect_label(e: &Effect) -> String {
    match e {
        Effect::ControlEffect { column, .. } => format!("control_effect({column})"),
        Effect::ConditionEffect { key, .. } => format!("condition_effect({key})"),
        other => other.name().to_string(),
    }
}

fn residuals(st: &Structure, theta: &[f64], series: &[Series]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let preds: Vec<Vec<f64>> = series.iter().map(|s| predict(st, theta, s)).collect();
    let res = series
        .iter()
        .zip(&preds)
        .map(|(s, p)| s.y.iter().zip(p).map(|(a, b)| a - b).collect())
        .collect();
    (preds, res)
}

/// Diagnoses one coefficient of a campaign.
pub fn diagnose(c: &Campaign, opts: &Options) -> anyhow::Result<Diagnosis> {
    let t0 = std::time::Instant::now();
    let coefficient = match &opts.coefficient {
        Some(x) => x.clone(),
        None => c
            .coefficients
            .first()
            .cloned()
            .ok_or_else(|| anyhow::anyhow!("campaign {}: no coefficients", c.name))?,
    };
    anyhow::ensure!(
        c.coefficients.contains(&coefficient),
        "campaign {}: no coefficient {coefficient} (it has {})",
        c.name,
        c.coefficients.join(", ")
    );
    let screened = crate::faults::screen(
        c,
        std::slice::from_ref(&coefficient),
        crate::faults::Handling::Weights,
    );
    let series = prepare(&screened.campaign, &coefficient)?;
    let held = split(&series);
    let train: Vec<usize> = (0..series.len()).filter(|i| !held[*i]).collect();
    let val: Vec<usize> = (0..series.len()).filter(|i| held[*i]).collect();
    anyhow::ensure!(
        !val.is_empty(),
        "campaign {}: too few runs to hold any out for validation (rule: {SPLIT_RULE})",
        c.name
    );
    anyhow::ensure!(
        val.iter().any(|&i| !series[i].is_static()) && train.iter().any(|&i| !series[i].is_static()),
        "campaign {}: a diagnosis needs dynamic runs (sweeps, oscillations or free motions) in both training and validation",
        c.name
    );
    let grid = coarse_grid(&series);
    let base = baseline::identify(&series, &train, &grid);
    // What the campaign resolves is a property of its design (sampling, excitation), not of a
    // fit: every run counts.
    let all_runs: Vec<usize> = (0..series.len()).collect();
    let base_st = Structure {
        grid: grid.clone(),
        c_static: base.c_static.clone(),
        effects: Vec::new(),
        static_correction: false,
    };
    let data = Data {
        series: &series,
        train: train.clone(),
        val: val.clone(),
        fit: Default::default(),
        bounds: Bounds::of(&series, &all_runs),
        work: Default::default(),
    };
    let speeds = rules::speeds_separate(&series, &train);
    let mut ambiguous: Vec<Ambiguity> = Vec::new();
    // The first round's separation lag: where the flow separates when no lag is named.
    let mut first_lag: Option<Effect> = None;
    let baseline_scored = data.score_with(base_st.clone(), base.c_q.clone(), f64::NAN);
    let qs_refit = data.score(&base_st).ok_or_else(|| {
        anyhow::anyhow!(
            "campaign {}: the quasi-steady least-squares problem is singular",
            c.name
        )
    })?;
    // The quasi-steady model fitted by least squares (static table and damping) on the
    // training runs: what the first finding must beat. The static table of the baseline comes
    // from the static runs alone, so an effect whose only gain is to correct it for the dynamic
    // runs (a lag slow enough that x stays near its mean, say) is not an effect.
    let qs_ls = data
        .score(&Structure {
            static_correction: true,
            ..base_st.clone()
        })
        .filter(|s| s.rmse_validation <= qs_refit.rmse_validation)
        .unwrap_or_else(|| qs_refit.clone());
    // The noise floor is the same weighted mean over held-out runs as the held-out MSE it is
    // compared with: a record the screening found noisy weighs less in both.
    let (noise_num, noise_den) = val
        .iter()
        .map(|&i| &series[i])
        .filter(|s| s.noise_sd.is_finite())
        .fold((0.0, 0.0), |(n, d), s| {
            (n + s.run_w * s.noise_sd * s.noise_sd, d + s.run_w)
        });
    let noise_rms_validation = (noise_num / noise_den.max(f64::MIN_POSITIVE)).sqrt();

    let mut current = baseline_scored.clone();
    let mut findings: Vec<Finding> = Vec::new();
    let mut rounds = Vec::new();
    let conditions = condition_candidates(&series, &train, &val);
    let controls = control_candidates(&series, &train);
    while findings.len() < opts.max_findings {
        if current.rmse_validation < NOISE_FLOOR_FACTOR * noise_rms_validation {
            break;
        }
        let (ref_rmse, ref_mse) = (current.rmse_validation, current.val_mse.clone());
        let first = findings.is_empty();
        let st = &current.structure;
        let has = |name: &str| st.effects.iter().any(|e| e.name() == name);
        let mut fits: Vec<(Structure, Vec<f64>)> = Vec::new();
        let mut lag_fit: Option<Effect> = None;
        if !has("separation_lag") && !has("second_order_stall") {
            if let Some(f) = search::fit_separation_lag(&data, st) {
                lag_fit = f.0.effects.last().cloned();
                if first_lag.is_none() {
                    first_lag = lag_fit.clone();
                }
                fits.push(f);
            }
            if let Some(f) = search::fit_second_order(&data, st, lag_fit.as_ref()) {
                fits.push(f);
            }
        }
        // Earlier findings' nonlinear parameters, refitted around each candidate, with their
        // standard errors (None: kept as they were).
        let mut repolished: Vec<Option<Vec<Vec<f64>>>> = vec![None; fits.len()];
        let ses: Vec<Vec<f64>> = findings.iter().map(|f| f.se.clone()).collect();
        let earlier_nonlinear = st.effects.iter().any(|e| !e.nonlinear().is_empty());
        if !has("static_hysteresis") {
            if let Some((hst, hse)) = search::fit_hysteresis(&data, st) {
                // An earlier filter or delay has absorbed part of the jumps' phase: the
                // hysteresis is also judged with them refitted around it, kept when that fits
                // the training runs better.
                let polished = earlier_nonlinear.then(|| {
                    let mut all = ses.clone();
                    all.push(hse.clone());
                    search::polish(&data, &hst, &all)
                });
                match polished {
                    Some((pst, mut pses))
                        if data.training_cost(&pst) < data.training_cost(&hst) =>
                    {
                        let own = pses.pop().unwrap_or(hse);
                        fits.push((pst, own));
                        repolished.push(Some(pses));
                    }
                    _ => {
                        fits.push((hst, hse));
                        repolished.push(None);
                    }
                }
            }
        }
        // A delay and a balance filter trade phase: the one found first has absorbed part of
        // the other's, so the later one is fitted with the earlier one refitted jointly, kept
        // when that fits the training runs better than with it frozen.
        for (name, delay) in [("time_delay", true), ("measurement_dynamics", false)] {
            if has(name) {
                continue;
            }
            let frozen = if delay {
                search::fit_time_delay(&data, st)
            } else {
                search::fit_measurement(&data, st)
            };
            let joint = search::fit_timing_joint(&data, st, delay, &ses);
            match (frozen, joint) {
                (Some(f), Some((jst, jse, jses)))
                    if data.training_cost(&jst) < data.training_cost(&f.0) =>
                {
                    fits.push((jst, jse));
                    repolished.push(Some(jses));
                }
                (Some(f), _) => {
                    fits.push(f);
                    repolished.push(None);
                }
                (None, Some((jst, jse, jses))) => {
                    fits.push((jst, jse));
                    repolished.push(Some(jses));
                }
                (None, None) => {}
            }
        }
        for e in controls.iter().chain(&conditions) {
            if !st.effects.contains(e) {
                let (cand, se) = search::fit_linear_effect(st, e.clone());
                if earlier_nonlinear {
                    // Fitted before this effect was in the model, a lag (or delay, filter)
                    // has absorbed part of its increment; judged with those parameters
                    // frozen, a real condition or control effect can look inconsistent over
                    // runs. So it is judged with them refitted around it.
                    let (pst, pses) = search::polish(&data, &cand, &ses);
                    fits.push((pst, se));
                    repolished.push(Some(pses));
                } else {
                    fits.push((cand, se));
                    repolished.push(None);
                }
            }
        }
        let mut scored: Vec<ScoredCandidate> = fits
            .into_iter()
            .zip(repolished)
            .filter_map(|((s, se), pses)| {
                let mut sc = data.score(&s)?;
                sc.se = se;
                let (g, imp, wor, ok) = significance(&data, &ref_mse, &sc, ref_rmse);
                let ok = ok && (!first || beats_refit(&sc, &qs_ls));
                let eff = s.effects.last().expect("candidate effect");
                // A second-order stall must beat the first-order lag clearly to be preferred
                // (it contains the lag as a special case); checked below.
                let cand = Candidate {
                    effect: effect_label(eff),
                    rmse_validation: sc.rmse_validation,
                    step_gain: g,
                    runs_improved: imp,
                    runs_worsened: wor,
                    significant: ok,
                    not_named: None,
                };
                Some((sc, cand, pses))
            })
            .collect();
        let attached = attached_lag(&data, st, first_lag.as_ref());
        for (sc, cand, _) in scored.iter_mut() {
            let Some(e) = sc.structure.effects.last() else {
                continue;
            };
            if let Effect::StaticHysteresis {
                alpha_up_rad,
                alpha_down_rad,
                ..
            } = e
            {
                if let Some(Verdict::RuledOut(w)) = rules::static_loop(
                    &series,
                    *alpha_up_rad,
                    *alpha_down_rad,
                    sc.structure.hysteresis_jump(&sc.theta),
                ) {
                    cand.not_named = Some(w);
                }
            }
            match rules::timing_naming(&data.bounds, attached.as_ref(), speeds, e, &sc.se) {
                Naming::Named(_) => {}
                Naming::Barred(w) => cand.not_named = Some(w),
                Naming::Inseparable(w) => {
                    if cand.significant {
                        note_ambiguity(&mut ambiguous, e.name(), &w);
                    }
                    cand.not_named = Some(w);
                }
            }
            if cand.not_named.is_some() {
                cand.significant = false;
            }
        }
        scored.sort_by(|a, b| a.0.rmse_validation.total_cmp(&b.0.rmse_validation));
        // Parsimony: prefer the first-order lag unless the second-order model is clearly better.
        if let (Some(i2), Some(i1)) = (
            scored
                .iter()
                .position(|x| x.1.effect == "second_order_stall"),
            scored.iter().position(|x| x.1.effect == "separation_lag"),
        ) {
            if i2 < i1
                && scored[i2].0.rmse_validation
                    > (1.0 - MIN_STEP_GAIN) * scored[i1].0.rmse_validation
            {
                let x = scored.remove(i2);
                scored.insert(i1, x);
            }
        }
        let pick = scored.iter().position(|x| x.1.significant);
        rounds.push(scored.iter().map(|x| x.1.clone()).collect::<Vec<_>>());
        let Some(pick) = pick else {
            let far_from_noise =
                qs_refit.rmse_validation > JOINT_MIN_NOISE_RATIO * noise_rms_validation;
            if !first || !far_from_noise {
                break;
            }
            let Some((one, two, row)) = first_pair(&data, &scored, &ref_mse, ref_rmse, &qs_ls)
            else {
                break;
            };
            rounds.push(vec![row]);
            findings.push(finding_added(&current, &one, &series));
            findings.push(finding_added(&one, &two, &series));
            current = two;
            continue;
        };
        let (sc, _, pses) = scored.swap_remove(pick);
        if let Some(pses) = pses {
            for (k, f) in findings.iter_mut().enumerate() {
                f.effect = sc.structure.effects[k].clone();
                if let Some(e) = pses.get(k) {
                    f.se = e.clone();
                }
            }
        }
        findings.push(finding_added(&current, &sc, &series));
        current = sc;
        // An earlier static hysteresis's switching angles were fitted without the effect just
        // added (a balance filter or delay shifts where the jumps appear): refit them with it
        // in place, kept when the training cost falls and the held-out RMSE does not rise.
        if let Some((st, j, se)) = search::refit_hysteresis(&data, &current.structure) {
            if let Some(sc) = data.score(&st) {
                if sc.train_mse < current.train_mse && sc.rmse_validation <= current.rmse_validation
                {
                    findings[j].effect = sc.structure.effects[j].clone();
                    findings[j].se = se;
                    if let Some(last) = findings.last_mut() {
                        last.rmse_after = sc.rmse_validation;
                    }
                    current = sc;
                }
            }
        }
    }
    if findings.len() >= 2 {
        prefer_lag_over_stall(&data, &mut findings, &mut current);
    }
    if !findings.is_empty() {
        prefer_delay_over_filter(&data, &mut findings, &mut current);
    }
    // With two or more findings, refit the earlier ones' nonlinear parameters jointly; with a
    // separation lag and a control effect, also with the control acting through the lag's
    // state, kept only when it cuts the held-out RMSE by MIN_INTERACTION_GAIN more.
    if findings.len() >= 2 {
        let ses: Vec<Vec<f64>> = findings.iter().map(|f| f.se.clone()).collect();
        let mut best: Option<(Scored, Vec<Vec<f64>>)> = None;
        let plain = current.structure.clone();
        let mut inter = plain.clone();
        let mut any = false;
        let lag = plain.effects.iter().any(|e| e.name() == "separation_lag");
        for e in inter.effects.iter_mut() {
            if let Effect::ControlEffect {
                lag_interaction, ..
            } = e
            {
                if lag {
                    *lag_interaction = true;
                    any = true;
                }
            }
        }
        let mut variants = vec![(plain, 1.0)];
        if any {
            variants.push((inter, 1.0 - MIN_INTERACTION_GAIN));
        }
        for (st, factor) in variants {
            let (mut pst, mut pses) = search::polish(&data, &st, &ses);
            // The lag and the balance filter also from scratch, the others in place: each kept
            // when it fits the training runs better than the local polish.
            let fresh: [(FreshRefit, &str); 2] = [
                (search::refit_lag_fresh, "separation_lag"),
                (search::refit_filter_fresh, "measurement_dynamics"),
            ];
            for (refit, name) in fresh {
                let Some((f, se)) = refit(&data, &pst) else {
                    continue;
                };
                if data.training_cost(&f) < data.training_cost(&pst) {
                    if let Some(j) = f.effects.iter().position(|e| e.name() == name) {
                        if let Some(slot) = pses.get_mut(j) {
                            *slot = se;
                        }
                    }
                    pst = f;
                }
            }
            if let Some(sc) = data.score(&pst) {
                let bar = best
                    .as_ref()
                    .map_or(current.rmse_validation, |b| b.0.rmse_validation);
                if sc.rmse_validation <= factor * bar {
                    best = Some((sc, pses));
                }
            }
        }
        if let Some((sc, pses)) = best {
            let pst = sc.structure.clone();
            {
                for (k, f) in findings.iter_mut().enumerate() {
                    f.effect = pst.effects[k].clone();
                    f.se = pses[k].clone();
                }
                if let Some(last) = findings.last_mut() {
                    last.rmse_after = sc.rmse_validation;
                }
                current = sc;
            }
        }
    }
    enforce_naming(
        &data,
        speeds,
        first_lag.as_ref(),
        &mut findings,
        &mut current,
        &mut ambiguous,
    );
    let without = prune_findings(&data, &mut findings, &mut current);
    state_gains(&mut findings, &current, &without);
    if findings.is_empty() && base.damping_points.is_empty() {
        // Without small-amplitude runs the baseline has no damping (C_q = 0), and every model
        // with a finding refits C_q(alpha) on the training runs. With no finding the final
        // model is then the quasi-steady one with its damping so refitted: what remains is
        // judged against what the quasi-steady form explains, and a clean campaign without
        // small-amplitude runs is not called unexplained for the damping it lacks.
        current = qs_refit.clone();
    }
    let (base_pred, base_res) =
        residuals(&baseline_scored.structure, &baseline_scored.theta, &series);
    let (fin_pred, fin_res) = residuals(&current.structure, &current.theta, &series);
    let run_errors = series
        .iter()
        .enumerate()
        .map(|(i, s)| {
            (
                run_error(&s.y, &base_pred[i]),
                run_error(&s.y, &fin_pred[i]),
            )
        })
        .collect();
    let dyn_val: Vec<usize> = val
        .iter()
        .copied()
        .filter(|&i| series[i].kind != RunKind::Static)
        .collect();
    let wb = whiteness(
        &dyn_val
            .iter()
            .map(|&i| base_res[i].as_slice())
            .collect::<Vec<_>>(),
    );
    let wf = whiteness(
        &dyn_val
            .iter()
            .map(|&i| fin_res[i].as_slice())
            .collect::<Vec<_>>(),
    );
    let baseline_signatures = measure(&series, &base_res);
    let final_signatures = measure(&series, &fin_res);
    let near_noise = current.rmse_validation < 1.3 * noise_rms_validation;
    let unexplained = !near_noise && wf.fraction_outside > 0.3;
    let residual_description = describe_residual(
        &final_signatures,
        &wf,
        current.rmse_validation,
        noise_rms_validation,
    );
    let predictions: Vec<(Vec<f64>, Vec<f64>)> = base_pred.into_iter().zip(fin_pred).collect();
    let attached = attached_lag(&data, &current.structure, first_lag.as_ref());
    let bounds = data.bounds.clone();
    let ceiling = if opts.ceiling {
        super::ceiling::measure(
            &screened.campaign,
            &coefficient,
            &series,
            &train,
            &val,
            &predictions,
        )
    } else {
        Err("not measured (--no-ceiling)".into())
    };
    let (structures_fitted, structures_scored) = (data.work.fitted(), data.work.scored());
    let mut d = Diagnosis {
        campaign: c.name.clone(),
        data_hash: c.data_hash.clone(),
        reference_length_m: c.reference_length_m,
        coefficient,
        series,
        train,
        val,
        baseline: base,
        baseline_scored,
        qs_refit,
        qs_ls,
        findings,
        final_scored: current,
        rounds,
        noise_rms_validation,
        run_errors,
        whiteness: (wb, wf),
        baseline_signatures,
        final_signatures,
        unexplained,
        residual_description,
        predictions,
        run_time_s: 0.0,
        structures_fitted,
        structures_scored,
        data_faults: screened.faults,
        bounds,
        attached,
        ambiguous,
        ceiling,
    };
    for i in 0..d.findings.len() {
        let mut ev = super::evidence::evidence(&d, i);
        let f = &d.findings[i];
        if let Naming::Named(Some(w)) =
            rules::timing_naming(&d.bounds, d.attached.as_ref(), speeds, &f.effect, &f.se)
        {
            ev.push_str(&format!(" In attached flow: {w}."));
        }
        d.findings[i].evidence = ev;
    }
    d.run_time_s = t0.elapsed().as_secs_f64();
    Ok(d)
}

/// The attached-flow phase estimate for a model `st`: attached flow lies below where the
/// separation state of its lag (or second-order stall) leaves 1, else that of the first
/// round's lag fit; `None` without either or without two attached-flow oscillations.
fn attached_lag(data: &Data, st: &Structure, first_lag: Option<&Effect>) -> Option<AttachedLag> {
    let lag = st
        .effects
        .iter()
        .find(|e| matches!(e.name(), "separation_lag" | "second_order_stall"))
        .or(first_lag);
    let limit = rules::attached_limit_rad(lag)?;
    let f_top = data
        .train
        .iter()
        .filter_map(|&i| data.series[i].motion.frequency_hz)
        .fold(0.0, f64::max);
    let span = data
        .bounds
        .delay_max_s
        .min(if f_top > 0.0 { 0.5 / f_top } else { 1.0 });
    AttachedLag::fit(data.series, &data.train, limit, span)
}

/// Records that `effect` and a separation lag cannot be told apart (once per effect).
fn note_ambiguity(ambiguous: &mut Vec<Ambiguity>, effect: &str, reason: &str) {
    let effects = vec![effect.to_string(), "separation_lag".to_string()];
    if !ambiguous.iter().any(|a| a.effects == effects) {
        ambiguous.push(Ambiguity {
            effects,
            reason: reason.to_string(),
        });
    }
}

/// The naming rules ([`rules::timing_naming`]) applied to the findings as finally refitted: a
/// delay or filter whose refitted parameters leave what the data resolve, or that the
/// attached-flow runs rule out, is removed and the other findings are refitted without it.
/// Why: a finding accepted in a round can move in the later joint refits (a filter found
/// before the lag settles as a fast group delay).
fn enforce_naming(
    data: &Data,
    speeds: bool,
    first_lag: Option<&Effect>,
    findings: &mut Vec<Finding>,
    current: &mut Scored,
    ambiguous: &mut Vec<Ambiguity>,
) {
    loop {
        let attached = attached_lag(data, &current.structure, first_lag);
        let bad = findings.iter().enumerate().find_map(|(k, f)| {
            if let Effect::StaticHysteresis {
                alpha_up_rad,
                alpha_down_rad,
                ..
            } = &f.effect
            {
                if let Some(Verdict::RuledOut(_)) = rules::static_loop(
                    data.series,
                    *alpha_up_rad,
                    *alpha_down_rad,
                    current.structure.hysteresis_jump(&current.theta),
                ) {
                    return Some((k, None));
                }
            }
            match rules::timing_naming(&data.bounds, attached.as_ref(), speeds, &f.effect, &f.se) {
                Naming::Named(_) => None,
                Naming::Barred(_) => Some((k, None)),
                Naming::Inseparable(w) => Some((k, Some(w))),
            }
        });
        let Some((k, inseparable)) = bad else {
            return;
        };
        if let Some(w) = inseparable {
            note_ambiguity(ambiguous, findings[k].effect.name(), &w);
        }
        let ses: Vec<Vec<f64>> = findings.iter().map(|f| f.se.clone()).collect();
        let Some((sc, pses)) = without_effect(data, &current.structure, &ses, k) else {
            return;
        };
        let gone = findings.remove(k);
        if let Some(next) = findings.get_mut(k) {
            next.rmse_before = gone.rmse_before;
        }
        adopt(findings, current, sc, &pses);
    }
}

/// Backward check of a second-order stall found beside other effects: the first-order
/// separation lag is fitted in its place with the other findings in the model, both models are
/// polished (every nonlinear parameter refitted in place), and the stall stays only when its
/// held-out RMSE is [`MIN_STEP_GAIN`] below the lag's, the parsimony each round applies.
///
/// Why: in the first round a lag's phase and a delay's, a balance filter's or an unmodelled
/// control's are all still in the residual, and a second-order response (one more time
/// constant, a damping ratio) can stand in for a first-order lag plus that other phase, so it
/// wins the round clearly; once the other effect is in the model that advantage is gone.
fn prefer_lag_over_stall(data: &Data, findings: &mut [Finding], current: &mut Scored) {
    let Some(((stall, stall_ses), (lag, lag_ses))) =
        polish_with_alternative(data, findings, current, search::lag_for_stall)
    else {
        return;
    };
    if stall.rmse_validation < (1.0 - MIN_STEP_GAIN) * lag.rmse_validation {
        adopt(findings, current, stall, &stall_ses);
    } else {
        adopt(findings, current, lag, &lag_ses);
    }
}

/// Two models, each with the findings' standard errors.
type PolishedPair = ((Scored, Vec<Vec<f64>>), (Scored, Vec<Vec<f64>>));

/// A model with one finding's effect in its place (`alternative` fits it there, with its
/// standard errors; `None` when it does not apply): the current model and the alternative,
/// each polished and scored.
fn polish_with_alternative(
    data: &Data,
    findings: &[Finding],
    current: &Scored,
    alternative: FreshRefit,
) -> Option<PolishedPair> {
    let (alt_st, alt_se) = alternative(data, &current.structure)?;
    // The alternative sits at the replaced effect's place: the one effect that differs.
    let j = current
        .structure
        .effects
        .iter()
        .zip(&alt_st.effects)
        .position(|(a, b)| a.name() != b.name())?;
    let ses: Vec<Vec<f64>> = findings.iter().map(|f| f.se.clone()).collect();
    let (cur_st, cur_ses) = search::polish(data, &current.structure, &ses);
    let mut alt_ses = ses;
    if let Some(slot) = alt_ses.get_mut(j) {
        *slot = alt_se;
    }
    let (alt_st, alt_ses) = search::polish(data, &alt_st, &alt_ses);
    Some((
        (data.score(&cur_st)?, cur_ses),
        (data.score(&alt_st)?, alt_ses),
    ))
}

/// Makes `sc` the current model: the findings take its effects and the standard errors
/// `ses`, the last one its held-out RMSE.
fn adopt(findings: &mut [Finding], current: &mut Scored, sc: Scored, ses: &[Vec<f64>]) {
    for (k, f) in findings.iter_mut().enumerate() {
        f.effect = sc.structure.effects[k].clone();
        if let Some(e) = ses.get(k) {
            f.se = e.clone();
        }
    }
    if let Some(last) = findings.last_mut() {
        last.rmse_after = sc.rmse_validation;
    }
    *current = sc;
}

/// Parsimony between the two timing effects: a balance filter found without a delay is
/// replaced by a pure delay fitted in its place (the other findings in the model, both
/// models polished) unless the filter's held-out RMSE is [`MIN_STEP_GAIN`] below the
/// delay's. Why: below its natural frequency a well-damped filter is a delay of
/// 2 zeta / omega_n with a slight roll-off, so it can stand in for a delay (a 20 ms delay
/// beside a lag was named an 11.9 Hz, damping 0.69 filter, 2 % better on held-out runs, on a
/// foreign lag + delay campaign, seed 67); a real balance resonance rings at steps and
/// chirps, which no delay follows.
fn prefer_delay_over_filter(data: &Data, findings: &mut [Finding], current: &mut Scored) {
    let Some(((filter, _), (delay, delay_ses))) =
        polish_with_alternative(data, findings, current, search::delay_for_filter)
    else {
        return;
    };
    if filter.rmse_validation < (1.0 - MIN_STEP_GAIN) * delay.rmse_validation {
        return;
    }
    // Alone, the delay must still be a finding (with others, the backward check judges it).
    if findings.len() == 1
        && delay.rmse_validation > (1.0 - MIN_STEP_GAIN) * findings[0].rmse_before
    {
        return;
    }
    adopt(findings, current, delay, &delay_ses);
}

/// The model `st` without its effect `k` (standard errors `ses`), the others refitted in its
/// absence, scored; as polished, else as it stands (a polish can wander where the held-out
/// runs cannot be scored). `None` when neither can be scored.
fn without_effect(
    data: &Data,
    st: &Structure,
    ses: &[Vec<f64>],
    k: usize,
) -> Option<(Scored, Vec<Vec<f64>>)> {
    let mut st = st.clone();
    st.effects.remove(k);
    let mut rest = ses.to_vec();
    rest.remove(k);
    let (pst, pses) = search::polish(data, &st, &rest);
    data.score(&pst)
        .map(|sc| (sc, pses))
        .or_else(|| data.score(&st).map(|sc| (sc, rest)))
}

/// Backward check of every finding once all are in the model and refitted: each must still
/// cut the held-out RMSE by [`MIN_STEP_GAIN`] against the model without it, the other
/// findings' nonlinear parameters refitted in its absence. Accepted in a round where an
/// earlier effect was still mis-fitted, a finding can stand in for that error: a per-run
/// offset or a control increment for a delay that carries part of a lag's phase, a short
/// delay (3.6 ms) for a balance filter that settled as a group delay before the lag was in
/// the model. Once the other findings are right it no longer earns its place. The weakest
/// such finding is dropped first, and the check repeats.
///
/// Returns the held-out RMSE of the model without each finding, as the last check measured
/// them (for the findings that remain; empty when fewer than two remain).
fn prune_findings(
    data: &Data,
    findings: &mut Vec<Finding>,
    current: &mut Scored,
) -> Vec<Option<f64>> {
    while findings.len() >= 2 {
        let ses: Vec<Vec<f64>> = findings.iter().map(|f| f.se.clone()).collect();
        let mut weakest: Option<(f64, usize, Scored, Vec<Vec<f64>>)> = None;
        let mut without = vec![None; findings.len()];
        for (k, slot) in without.iter_mut().enumerate() {
            let Some((sc, pses)) = without_effect(data, &current.structure, &ses, k) else {
                continue;
            };
            *slot = Some(sc.rmse_validation);
            let gain = 1.0 - current.rmse_validation / sc.rmse_validation;
            if gain < MIN_STEP_GAIN && weakest.as_ref().is_none_or(|w| gain < w.0) {
                weakest = Some((gain, k, sc, pses));
            }
        }
        let Some((_, k, sc, pses)) = weakest else {
            return without;
        };
        let gone = findings.remove(k);
        // Keep the chain of held-out RMSEs continuous: the next finding now starts where
        // the removed one did.
        if let Some(next) = findings.get_mut(k) {
            next.rmse_before = gone.rmse_before;
        }
        for (j, f) in findings.iter_mut().enumerate() {
            f.effect = sc.structure.effects[j].clone();
            if let Some(e) = pses.get(j) {
                f.se = e.clone();
            }
        }
        if let Some(last) = findings.last_mut() {
            last.rmse_after = sc.rmse_validation;
        }
        *current = sc;
    }
    Vec::new()
}

/// States each finding's held-out gain as what it adds to the model as reported. With two or
/// more findings, `rmse_after` of every finding is the final model's held-out RMSE and
/// `rmse_before` that of the final model without it, the other findings' nonlinear parameters
/// refitted in its absence (one pass of [`search::polish`] from their final values, linear
/// tables solved again on the training runs); `gain` stays 1 - rmse_after / rmse_before on
/// the held-out runs. With one finding, before is the baseline and after the final model, as
/// recorded. Findings keep the order in which the search added them; the rounds' own
/// figures stay in the report's candidate tables. A model that cannot be solved keeps the
/// recorded figures.
///
/// Why: the search adds effects with the parameters of their round, and those are refitted
/// once later effects are in the model, so what a finding did when it was added belongs to a
/// model the report no longer gives (a balance filter added before an unmodelled separation
/// lag settles as a group delay: 27 Hz, damping 1.03, where the truth is 8 Hz, 0.2). A chain
/// of the reported models, each adding one finding to the ones before, does not fix it when
/// two effects only explain the data together: a 0.036 s delay and a 9 Hz, 0.18 balance
/// filter each alone cut the held-out RMSE by 24 % and 19 % and together by 93 %; an elevator
/// increment and a tripped nose whose increments cancel on some runs, by 20 % and 18 % alone.
/// Whichever is first looks insignificant, although the final model loses 76-84 % without
/// either. What each finding adds to the final model is the question the report answers.
fn state_gains(findings: &mut [Finding], current: &Scored, without: &[Option<f64>]) {
    // The findings are the structure's effects, in order (one each).
    if findings.len() < 2 || without.len() != findings.len() {
        return;
    }
    for (f, r) in findings.iter_mut().zip(without) {
        let Some(r) = r else { continue };
        f.rmse_before = *r;
        f.rmse_after = current.rmse_validation;
    }
}

fn describe_residual(sig: &Signatures, w: &Whiteness, rmse: f64, noise: f64) -> String {
    let worst = sig
        .bands
        .iter()
        .filter(|b| b.rms_rising.is_finite() || b.rms_falling.is_finite())
        .max_by(|a, b| {
            a.rms_rising
                .max(a.rms_falling)
                .total_cmp(&b.rms_rising.max(b.rms_falling))
        });
    let mut s = format!(
        "Held-out RMSE {rmse:.4} against a noise floor of {noise:.4} (ratio {:.2}); {:.0} % of residual autocorrelations at lags 1-20 lie outside the 95 % band of white noise (about 5 % for white residuals), mean lag-1 autocorrelation {:.2}.",
        rmse / noise.max(1e-300),
        100.0 * w.fraction_outside,
        w.lag1
    );
    if let Some(b) = worst {
        s.push_str(&format!(
            " The largest residual sits at alpha {:.1}-{:.1} deg (RMS {:.4} rising, {:.4} falling).",
            b.alpha_lo_deg, b.alpha_hi_deg, b.rms_rising, b.rms_falling
        ));
    }
    s
}

//! Faults that show against a run's own level or against other runs: a noisy record, a
//! drifting zero, a zero offset.
//!
//! **Noise.** Each dynamic run's white-noise sd (from second differences, [`super::noise_sd`])
//! is compared with the other runs of its kind (oscillation, sweep, free): a run whose log
//! noise sd is an outlier by the
//! modified z-score (Iglewicz and Hoaglin: 0.6745 (x - median) / MAD > [`NOISE_Z`]) among
//! [`MIN_GROUP`] or more runs, and at least [`NOISE_RATIO`] times their median, is flagged and weighs (median sd / its sd)^2 in fits.
//!
//! **Drift.** An oscillation with [`MIN_DRIFT_CYCLES`] whole cycles or more after its first:
//! the mean of each cycle, fitted by a straight line in time; a slope beyond [`DRIFT_T`]
//! standard errors (from the cycle means' own scatter about the line) whose change over the
//! run exceeds the noise sd is a drift, removed as a zero that grows from the run's start.
//!
//! **Offset.** Oscillations of one motion (mean within [`SAME_MEAN_DEG`], amplitude within
//! [`SAME_AMPLITUDE`]), one airspeed ([`SAME_AIRSPEED`]) and one set of conditions
//! ([`condition_keys`]) form a group; the cycle mean of a run whose
//! dynamics are the same differs from the others' by noise, and through frequency smoothly;
//! the level compared is the mean over the lower half of the swing ([`low_alpha_mean`]).
//! In a group of [`MIN_GROUP`] or more runs each run's level is compared with what its
//! neighbours in reduced frequency say ([`local_departures`]); a run that departs by more than
//! [`OFFSET_Z`] times the spread of the other runs' departures ([`spread`]), largest first, has
//! a zero offset, which is removed.

use super::{median, weights_mut, Fault, FaultKind};
use crate::campaign::{Campaign, ConditionValue, Run, RunKind};

/// Modified z-score beyond which a run's noise is an outlier of its kind.
pub const NOISE_Z: f64 = 3.5;
/// And at least this many times its kind's median noise sd: a record with less than a ninth
/// of the information per sample of its kind. Rigs set noise per experiment (a large-amplitude
/// oscillation shakes the balance more than a small one: about 2.3 x in the project's tunnel),
/// and such a spread within one kind of run is design, not fault.
pub const NOISE_RATIO: f64 = 3.0;
/// Fewest runs of one kind (noise) or one motion (offset) to compare against.
pub const MIN_GROUP: usize = 5;
/// Whole cycles after the first that a drift test needs.
pub const MIN_DRIFT_CYCLES: usize = 4;
/// Standard errors of the slope that make a drift.
pub const DRIFT_T: f64 = 6.0;
/// Robust sd of the leave-one-out departures that make an offset.
pub const OFFSET_Z: f64 = 6.0;
/// Mean angles within this are one motion (deg).
pub const SAME_MEAN_DEG: f64 = 1.0;
/// Airspeeds within this fraction are one test condition: within a group only the frequency
/// changes, so that an effect that scales with f in Hz (a delay, a balance filter) and one that
/// scales with k move the level alike.
pub const SAME_AIRSPEED: f64 = 0.05;
/// Amplitudes within this fraction are one motion.
pub const SAME_AMPLITUDE: f64 = 0.1;

/// Screens column `col` of every run of `c` for noise, drift and offset.
pub fn screen_levels(c: &mut Campaign, col: &str, faults: &mut Vec<Fault>) {
    noise(c, col, faults);
    for r in c.runs.iter_mut() {
        drift(r, col, faults);
    }
    offset(c, col, faults);
}

fn kept(r: &Run, col: &str) -> Vec<f64> {
    let y = &r.data.coefficients[col];
    match r.data.weights.get(col) {
        Some(w) => y
            .iter()
            .zip(&w.sample)
            .filter(|(_, w)| **w > 0.0)
            .map(|(y, _)| *y)
            .collect(),
        None => y.clone(),
    }
}

fn noise(c: &mut Campaign, col: &str, faults: &mut Vec<Fault>) {
    let mut groups: std::collections::BTreeMap<RunKind, Vec<(usize, f64)>> = Default::default();
    for (i, r) in c.runs.iter().enumerate() {
        if r.kind == RunKind::Static || !r.data.coefficients.contains_key(col) {
            continue;
        }
        let sd = super::noise_sd(&kept(r, col));
        if sd.is_finite() && sd > 0.0 {
            groups.entry(r.kind).or_default().push((i, sd));
        }
    }
    for members in groups.values() {
        if members.len() < MIN_GROUP {
            continue;
        }
        let logs: Vec<f64> = members.iter().map(|m| m.1.ln()).collect();
        let med = median(&mut logs.clone());
        let mut dev: Vec<f64> = logs.iter().map(|l| (l - med).abs()).collect();
        let mad = median(&mut dev);
        if mad.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            continue;
        }
        for (&(i, sd), l) in members.iter().zip(&logs) {
            let z = 0.6745 * (l - med) / mad;
            if z > NOISE_Z && l - med >= NOISE_RATIO.ln() {
                let typical = med.exp();
                let w = (typical / sd).powi(2);
                let r = &mut c.runs[i];
                weights_mut(&mut r.data, col).run *= w;
                faults.push(Fault {
                    run: r.id.clone(),
                    kind: FaultKind::Noise,
                    column: Some(col.to_string()),
                    where_: format!(
                        "the whole run: {col} noise sd {sd:.4}, {:.1} x the {:.4} of its kind of run",
                        sd / typical,
                        typical
                    ),
                    action: format!("kept, weighed {w:.3} in fits (inverse noise variance)"),
                    span: (0.0, r.data.len().saturating_sub(1) as f64),
                    size: sd,
                    trace: super::trace(&super::abscissa(r), &r.data.coefficients[col], 0, 0, 120),
                });
            }
        }
    }
}

/// The mean of the coefficient over the lower half of an oscillation's swing (alpha below
/// mean - amplitude / 2), over the kept samples of its whole cycles: the part of the cycle
/// where the flow is attached longest. A zero offset moves it as much as any other part;
/// separation, whose timing changes with the reduced frequency, moves it least; and taking the
/// rising and the falling stroke alike cancels the attached flow's own lag to first order.
fn low_alpha_mean(r: &Run, col: &str, f: f64, mean_deg: f64, amp_deg: f64) -> Option<f64> {
    let t = r.data.t_s.as_ref()?;
    let y = &r.data.coefficients[col];
    let a = &r.data.alpha_deg;
    let w = r.data.weights.get(col);
    let period = 1.0 / f;
    let whole = ((t[t.len() - 1] - t[0]) / period + 0.02).floor();
    if whole < 1.0 || t.len() < 2 {
        return None;
    }
    let end = t[0] + whole * period - 0.25 * (t[1] - t[0]);
    let lower: Vec<usize> = (0..t.len())
        .filter(|&i| t[i] < end && a[i] <= mean_deg - 0.5 * amp_deg)
        .collect();
    let v: Vec<f64> = lower
        .iter()
        .filter(|&&i| w.is_none_or(|w| w.sample[i] > 0.0))
        .map(|&i| y[i])
        .collect();
    // A stretch left out there (clipping) biases the mean of what is left: not comparable.
    let left_out = lower.len() - v.len();
    (v.len() >= 8 && left_out * 50 <= lower.len()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn frequency(r: &Run) -> Option<f64> {
    r.frequency_hz.filter(|f| *f > 0.0)
}

fn drift(r: &mut Run, col: &str, faults: &mut Vec<Fault>) {
    if r.kind != RunKind::Oscillation || !r.data.coefficients.contains_key(col) {
        return;
    }
    let (Some(f), Some(t)) = (frequency(r), r.data.t_s.clone()) else {
        return;
    };
    let period = 1.0 / f;
    let cycles = ((t[t.len() - 1] - t[0]) / period + 0.02).floor() as usize;
    if cycles < MIN_DRIFT_CYCLES + 1 {
        return;
    }
    let y = r.data.coefficients[col].clone();
    let w = r.data.weights.get(col).map(|w| w.sample.clone());
    // cycle means after the first (a run started from rest settles in its first cycle)
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for k in 1..cycles {
        let (a, b) = (t[0] + k as f64 * period, t[0] + (k + 1) as f64 * period);
        let v: Vec<f64> = (0..t.len())
            .filter(|&i| t[i] >= a && t[i] < b && w.as_ref().is_none_or(|w| w[i] > 0.0))
            .map(|i| y[i])
            .collect();
        if v.len() >= 4 {
            pts.push((0.5 * (a + b), v.iter().sum::<f64>() / v.len() as f64));
        }
    }
    let m = pts.len();
    if m < MIN_DRIFT_CYCLES {
        return;
    }
    let tm = pts.iter().map(|p| p.0).sum::<f64>() / m as f64;
    let ym = pts.iter().map(|p| p.1).sum::<f64>() / m as f64;
    let sxx: f64 = pts.iter().map(|p| (p.0 - tm).powi(2)).sum();
    let slope = pts.iter().map(|p| (p.0 - tm) * (p.1 - ym)).sum::<f64>() / sxx;
    let rss: f64 = pts
        .iter()
        .map(|p| (p.1 - ym - slope * (p.0 - tm)).powi(2))
        .sum();
    // the cycle means' scatter about the line, floored by what the noise alone gives them
    let sd = super::noise_sd(&y);
    let per_cycle = (t.len() as f64 / cycles as f64).max(1.0);
    let s2 = (rss / (m - 2) as f64).max(sd * sd / per_cycle);
    let se = (s2 / sxx).sqrt();
    let span = t[t.len() - 1] - t[0];
    let change = slope * span;
    if (slope / se).abs() > DRIFT_T && change.abs() > sd {
        let n = t.len();
        let tr = super::trace(&t, &y, 0, n - 1, 0);
        let t0 = t[0];
        let yv = r.data.coefficients.get_mut(col).expect("column");
        for (v, tt) in yv.iter_mut().zip(&t) {
            *v -= slope * (tt - t0);
        }
        faults.push(Fault {
            run: r.id.clone(),
            kind: FaultKind::Drift,
            column: Some(col.to_string()),
            where_: format!(
                "t {:.3}-{:.3} s: the zero of {col} drifts by {change:+.4} ({:.0} standard errors)",
                t[0],
                t[t.len() - 1],
                (slope / se).abs()
            ),
            action: format!(
                "the trend ({:+.5} per s from the run's start) removed",
                slope
            ),
            span: (t[0], t[t.len() - 1]),
            size: change,
            trace: tr,
        });
    }
}

/// Conditions that identify runs rather than describe them: a key whose value differs on
/// every run that carries it.
pub fn identifier_keys(c: &Campaign) -> Vec<String> {
    let mut keys: Vec<&String> = c.runs.iter().flat_map(|r| r.conditions.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| {
            let mut vals: Vec<String> = c
                .runs
                .iter()
                .filter_map(|r| r.conditions.get(*k))
                .map(|v| match v {
                    ConditionValue::Text(s) => s.clone(),
                    ConditionValue::Number(x) => format!("{x}"),
                })
                .collect();
            let n = vals.len();
            vals.sort();
            vals.dedup();
            n >= 2 && vals.len() == n
        })
        .cloned()
        .collect()
}

/// Correlation with the reduced frequency beyond which a numeric key restates the motion.
const MOTION_CORRELATION: f64 = 0.99;

/// The condition keys that describe the configuration or the flow: not identifiers
/// ([`identifier_keys`]), and not a number that merely restates the motion (a reported
/// reduced frequency: correlated with the oscillations' own k beyond [`MOTION_CORRELATION`]),
/// which the comparison of motions already covers.
fn condition_keys(c: &Campaign) -> Vec<String> {
    let ids = identifier_keys(c);
    let mut keys: Vec<&String> = c.runs.iter().flat_map(|r| r.conditions.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| !ids.contains(k))
        .filter(|k| {
            let pairs: Vec<(f64, f64)> = c
                .runs
                .iter()
                .filter(|r| r.kind == RunKind::Oscillation)
                .filter_map(|r| {
                    let Some(ConditionValue::Number(x)) = r.conditions.get(*k) else {
                        return None;
                    };
                    let f = frequency(r)?;
                    let a = &r.data.airspeed_m_s;
                    let v = a.iter().sum::<f64>() / a.len().max(1) as f64;
                    Some((*x, f / v))
                })
                .collect();
            correlation(&pairs).abs() <= MOTION_CORRELATION
        })
        .cloned()
        .collect()
}

/// Pearson's correlation of the pairs (0 for fewer than three or no spread).
fn correlation(p: &[(f64, f64)]) -> f64 {
    if p.len() < 3 {
        return 0.0;
    }
    let n = p.len() as f64;
    let (mx, my) = (
        p.iter().map(|x| x.0).sum::<f64>() / n,
        p.iter().map(|x| x.1).sum::<f64>() / n,
    );
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (x, y) in p {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
        syy += (y - my) * (y - my);
    }
    if sxx > 0.0 && syy > 0.0 {
        sxy / (sxx * syy).sqrt()
    } else {
        0.0
    }
}

fn offset(c: &mut Campaign, col: &str, faults: &mut Vec<Fault>) {
    let keys = condition_keys(c);
    // Runs of one configuration agree on every condition: both carry it with the same value
    // (a number within 5 %, the scatter of one nominal Reynolds number), or neither does.
    let same_conditions = |a: &Run, b: &Run| {
        keys.iter()
            .all(|k| match (a.conditions.get(k), b.conditions.get(k)) {
                (Some(ConditionValue::Number(x)), Some(ConditionValue::Number(y))) => {
                    (x - y).abs() <= 0.05 * x.abs().max(y.abs())
                }
                (x, y) => x == y,
            })
    };
    let motion = |r: &Run| -> Option<(f64, f64, f64, f64)> {
        if r.kind != RunKind::Oscillation || !r.data.coefficients.contains_key(col) {
            return None;
        }
        let f = frequency(r)?;
        let a = &r.data.alpha_deg;
        let mean = a.iter().sum::<f64>() / a.len() as f64;
        let (lo, hi) = a
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(x, y), v| {
                (x.min(*v), y.max(*v))
            });
        let v = r.data.airspeed_m_s.iter().sum::<f64>() / a.len() as f64;
        let k = std::f64::consts::PI * f * c.reference_length_m / v;
        // the test plan's motion where it is given (a record of partial cycles biases the
        // sample mean), else the record's
        let (mean, amp) = (
            r.mean_deg.unwrap_or(mean),
            r.amplitude_deg.unwrap_or(0.5 * (hi - lo)),
        );
        let c0 = low_alpha_mean(r, col, f, mean, amp)?;
        Some((mean, amp, k, c0))
    };
    let m: Vec<Option<(f64, f64, f64, f64)>> = c.runs.iter().map(motion).collect();
    let v: Vec<f64> = c
        .runs
        .iter()
        .map(|r| r.data.airspeed_m_s.iter().sum::<f64>() / r.data.len().max(1) as f64)
        .collect();
    let mut found: Vec<(usize, f64, f64)> = Vec::new();
    for i in 0..c.runs.len() {
        let Some((mi, ai, _, _)) = m[i] else { continue };
        let group: Vec<usize> = (0..c.runs.len())
            .filter(|&j| {
                m[j].is_some_and(|(mj, aj, _, _)| {
                    (mj - mi).abs() <= SAME_MEAN_DEG
                        && (aj - ai).abs() <= SAME_AMPLITUDE * ai.max(aj)
                        && (v[j] - v[i]).abs() <= SAME_AIRSPEED * v[i].max(v[j])
                        && same_conditions(&c.runs[i], &c.runs[j])
                })
            })
            .collect();
        if group.len() < MIN_GROUP {
            continue;
        }
        // Each run's departure is judged against the scatter of the others' departures with
        // it left out (so that it does not inflate its own yardstick), the largest first: an
        // offset run is taken out before its neighbours, which it pulls, are judged.
        let sd = super::noise_sd(&kept(&c.runs[i], col));
        let floor = sd / (c.runs[i].data.len() as f64).sqrt();
        let mut out: Vec<usize> = Vec::new();
        loop {
            let deps = local_departures(&m, &group, &out);
            if deps.len() < MIN_GROUP - 1 {
                break;
            }
            let scored: Vec<(usize, f64, f64)> = deps
                .iter()
                .map(|&(j, dj)| {
                    let mut without = out.clone();
                    without.push(j);
                    let rest: Vec<f64> = local_departures(&m, &group, &without)
                        .iter()
                        .map(|x| x.1)
                        .collect();
                    (j, dj, dj.abs() / spread(&rest).max(floor))
                })
                .collect();
            let Some(&(j, dj, z)) = scored.iter().max_by(|a, b| a.2.total_cmp(&b.2)) else {
                break;
            };
            if z.partial_cmp(&OFFSET_Z) != Some(std::cmp::Ordering::Greater) {
                break;
            }
            if j == i {
                found.push((i, dj, z));
                break;
            }
            out.push(j);
        }
    }
    for (i, d, z) in found {
        let r = &mut c.runs[i];
        let n = r.data.len();
        let tr = super::trace(&super::abscissa(r), &r.data.coefficients[col], 0, n - 1, 0);
        for v in r.data.coefficients.get_mut(col).expect("column").iter_mut() {
            *v -= d;
        }
        faults.push(Fault {
            run: r.id.clone(),
            kind: FaultKind::Offset,
            column: Some(col.to_string()),
            where_: format!(
                "the whole run: its {col} cycle mean {d:+.4} off the runs of the same motion and condition ({z:.0} robust sd)"
            ),
            action: format!("the offset ({d:+.4}) removed"),
            span: (0.0, r.data.len().saturating_sub(1) as f64),
            size: d,
            trace: tr,
        });
    }
}

/// The yardstick of a departure: the larger of the robust sd and the root mean square of the
/// other runs' departures. A handful of runs make the median absolute deviation unreliable
/// (with five it can be a tenth of the true spread), and what a line between neighbours
/// misses of the dynamics' change with k is part of that spread; runs already found
/// offset are out of the set, so its mean square is not inflated by them.
fn spread(v: &[f64]) -> f64 {
    let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt();
    super::robust_sd(v).max(rms)
}

/// The level of each run of `group` (but those in `out`) less what its neighbours in
/// reduced frequency say: the median of its repeats at the same k (within 1 %), else the
/// straight line between the nearest run below and the nearest above. The fastest and the
/// slowest run of a motion, unrepeated, are not judged: the dynamics change with k in ways a
/// line does not follow, and there is nothing beyond them to compare with.
fn local_departures(
    m: &[Option<(f64, f64, f64, f64)>],
    group: &[usize],
    out: &[usize],
) -> Vec<(usize, f64)> {
    let pts: Vec<(usize, f64, f64)> = group
        .iter()
        .filter(|g| !out.contains(g))
        .filter_map(|&g| m[g].map(|x| (g, x.2, x.3)))
        .collect();
    let level_at = |k: f64, others: &[&(usize, f64, f64)]| -> f64 {
        let mut v: Vec<f64> = others
            .iter()
            .filter(|p| (p.1 - k).abs() <= 1e-9 * k.abs())
            .map(|p| p.2)
            .collect();
        median(&mut v)
    };
    pts.iter()
        .filter_map(|&(j, kj, cj)| {
            let others: Vec<&(usize, f64, f64)> = pts.iter().filter(|p| p.0 != j).collect();
            let twins: Vec<f64> = others
                .iter()
                .filter(|p| (p.1 - kj).abs() <= 0.01 * kj.abs())
                .map(|p| p.2)
                .collect();
            if !twins.is_empty() {
                return Some((j, cj - median(&mut twins.clone())));
            }
            let below = others
                .iter()
                .filter(|p| p.1 < kj)
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max);
            let above = others
                .iter()
                .filter(|p| p.1 > kj)
                .map(|p| p.1)
                .fold(f64::INFINITY, f64::min);
            if !below.is_finite() || !above.is_finite() {
                return None;
            }
            let (lb, la) = (level_at(below, &others), level_at(above, &others));
            Some((j, cj - lb - (la - lb) * (kj - below) / (above - below)))
        })
        .collect()
}

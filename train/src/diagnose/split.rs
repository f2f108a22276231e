//! Train/validation split by run: deterministic, stratified, and blind to run order.
//!
//! Runs are grouped into strata by kind, by every categorical run condition (numeric
//! conditions with at most four distinct values count as categorical; a key whose value differs
//! in every run is a label, not a covariate, and is ignored) and by amplitude class (small
//! <= 3.5 deg, large). Inside a stratum runs are ordered by their measured frequency, mean
//! angle and airspeed (ties by the SHA-256 of the id), so neither file order nor id spelling
//! of a generator decides which runs are held out; every third run from the second on is held
//! out, which spreads the held-out runs over the frequencies and keeps the slowest and the
//! fastest in training. No mean angle (runs within 1 deg of a neighbour) loses all its runs of a
//! stratum to validation: the first of them in that order stays in training. Static runs are held out only from strata with three or more of them,
//! because the static table is the baseline's foundation.

use super::prep::Series;
use crate::campaign::ConditionValue;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;

/// The split rule's name, as written in the report.
pub const SPLIT_RULE: &str = "stratified-by-run/3: strata = kind x categorical conditions x amplitude class (<= 3.5 deg); in each stratum runs ordered by measured frequency, mean angle, airspeed (ties: SHA-256 of the id); positions 2, 5, 8, ... held out, except that each mean angle (1 deg) keeps a training run; static runs only from strata of three or more";

/// Keys of conditions that act as categories (for strata and condition effects), with the
/// spelling of each run's level.
pub fn categorical_keys(series: &[Series]) -> Vec<String> {
    let mut keys: Vec<&String> = series.iter().flat_map(|s| s.conditions.keys()).collect();
    keys.sort();
    keys.dedup();
    // A missing value is not a level: levels are counted among the runs that carry the key,
    // and a key whose value differs on every such run identifies runs.
    keys.into_iter()
        .filter(|k| {
            let mut levels: Vec<String> = series
                .iter()
                .filter_map(|s| s.conditions.get(*k).map(level_name))
                .collect();
            let carriers = levels.len();
            levels.sort();
            levels.dedup();
            let is_text = series
                .iter()
                .any(|s| matches!(s.conditions.get(*k), Some(ConditionValue::Text(_))));
            levels.len() >= 2 && levels.len() < carriers && (is_text || levels.len() <= 4)
        })
        .cloned()
        .collect()
}

/// The spelling of a condition value as a level.
pub fn level_name(v: &ConditionValue) -> String {
    match v {
        ConditionValue::Text(s) => s.clone(),
        ConditionValue::Number(x) => format!("{x}"),
    }
}

fn hash_id(id: &str) -> [u8; 32] {
    let mut h = Sha256::new();
    h.update(id.as_bytes());
    h.finalize().into()
}

/// Returns, for each series, true when it is held out for validation.
pub fn split(series: &[Series]) -> Vec<bool> {
    let cats = categorical_keys(series);
    let mut strata: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for (i, s) in series.iter().enumerate() {
        let mut key = s.kind.as_str().to_string();
        for c in &cats {
            key.push('|');
            key.push_str(&s.conditions.get(c).map(level_name).unwrap_or_default());
        }
        if !s.is_static() {
            key.push_str(
                if s.motion.amplitude_deg <= super::baseline::SMALL_AMPLITUDE_DEG {
                    "|small"
                } else {
                    "|large"
                },
            );
        }
        strata.entry(key).or_default().push(i);
    }
    let mut held = vec![false; series.len()];
    for members in strata.values_mut() {
        // Systematic sampling along frequency (then mean angle, airspeed, and the id's hash
        // for ties): every third run from the second on, so held-out runs spread over the
        // frequencies and the lowest and highest stay in training (no extrapolation).
        members.sort_by(|&a, &b| {
            let (sa, sb) = (&series[a], &series[b]);
            let fa = sa.motion.frequency_hz.unwrap_or(0.0);
            let fb = sb.motion.frequency_hz.unwrap_or(0.0);
            fa.total_cmp(&fb)
                .then(sa.motion.mean_deg.total_cmp(&sb.motion.mean_deg))
                .then(sa.motion.airspeed_m_s.total_cmp(&sb.motion.airspeed_m_s))
                .then(hash_id(&sa.id).cmp(&hash_id(&sb.id)))
        });
        let n = members.len();
        let is_static = series[members[0]].is_static();
        if n < if is_static { 3 } else { 2 } {
            continue;
        }
        for (pos, &i) in members.iter().enumerate() {
            if pos % 3 == 1 {
                held[i] = true;
            }
        }
        if !is_static {
            keep_each_mean_angle(series, members, &mut held);
        }
    }
    held
}

/// Mean angles of one stratum within this of a neighbour (deg) form one test point.
const MEAN_CLASS_DEG: f64 = 1.0;

/// Returns to training the first held-out run of every mean-angle class (sorted means, gaps
/// up to [`MEAN_CLASS_DEG`]) that would otherwise lose all its runs to validation: measured
/// frequencies of one nominal test point scatter (jittered clocks, runs that start from rest),
/// so the ordering along frequency can line up every run at one mean angle for validation, and
/// the baseline's damping table would have a hole there.
fn keep_each_mean_angle(series: &[Series], members: &[usize], held: &mut [bool]) {
    let mut by_mean: Vec<usize> = members.to_vec();
    by_mean.sort_by(|&a, &b| {
        series[a]
            .motion
            .mean_deg
            .total_cmp(&series[b].motion.mean_deg)
    });
    let mut start = 0;
    for k in 1..=by_mean.len() {
        let gap = k == by_mean.len()
            || series[by_mean[k]].motion.mean_deg - series[by_mean[k - 1]].motion.mean_deg
                > MEAN_CLASS_DEG;
        if gap {
            let class = &by_mean[start..k];
            if class.len() >= 2 && class.iter().all(|&i| held[i]) {
                // the first of the class in the stratum's own (frequency) order
                if let Some(&i) = members.iter().find(|i| class.contains(i)) {
                    held[i] = false;
                }
            }
            start = k;
        }
    }
}

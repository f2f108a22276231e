//! Train/validation split by run: deterministic, stratified, and blind to run order.
//!
//! Runs are grouped into strata by kind, by every categorical run condition (numeric
//! conditions with at most four distinct values count as categorical; a key whose value differs
//! in every run is a label, not a covariate, and is ignored) and by amplitude class (small
//! <= 3.5 deg, large). Inside a stratum runs are ordered by the class of their measured
//! frequency (values within 5 % of a neighbour share a class), of their mean angle (within
//! 1 deg) and of their airspeed (within 5 %), ties by the SHA-256 of the id, so neither file
//! order, id spelling nor the scatter of measured values about a nominal test point decides
//! which runs are held out; every third run from the second on is held
//! out, which spreads the held-out runs over the frequencies and keeps the slowest and the
//! fastest in training. Static runs are held out only from strata with three or more of them,
//! because the static table is the baseline's foundation.

use super::prep::Series;
use crate::campaign::ConditionValue;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;

/// The split rule's name, as written in the report.
pub const SPLIT_RULE: &str = "stratified-by-run/3: strata = kind x categorical conditions x amplitude class (<= 3.5 deg); in each stratum runs ordered by class of measured frequency (5 %), mean angle (1 deg), airspeed (5 %) (ties: SHA-256 of the id); positions 2, 5, 8, ... held out; static runs only from strata of three or more";

/// Keys of conditions that act as categories (for strata and condition effects), with the
/// spelling of each run's level.
pub fn categorical_keys(series: &[Series]) -> Vec<String> {
    let mut keys: Vec<&String> = series.iter().flat_map(|s| s.conditions.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| {
            let mut levels: Vec<String> = series
                .iter()
                .map(|s| s.conditions.get(*k).map(level_name).unwrap_or_default())
                .collect();
            levels.sort();
            levels.dedup();
            let is_text = series
                .iter()
                .any(|s| matches!(s.conditions.get(*k), Some(ConditionValue::Text(_))));
            levels.len() >= 2 && levels.len() < series.len() && (is_text || levels.len() <= 4)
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

/// Class index of each member's `value`: sorted values join the previous class when within
/// `rel` times its last value or `abs` of it (single linkage).
fn classes(
    members: &[usize],
    value: impl Fn(usize) -> f64,
    rel: f64,
    abs: f64,
) -> BTreeMap<usize, usize> {
    let mut v: Vec<(f64, usize)> = members.iter().map(|&i| (value(i), i)).collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = BTreeMap::new();
    let mut class = 0;
    for (k, &(x, i)) in v.iter().enumerate() {
        if k > 0 {
            let prev = v[k - 1].0;
            if x - prev > (rel * prev.abs()).max(abs) {
                class += 1;
            }
        }
        out.insert(i, class);
    }
    out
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
        // Measured frequencies, mean angles and airspeeds of one nominal test point scatter
        // (jittered clocks, runs that start from rest, drifting airspeed): ordering by the raw
        // values would let that scatter, not the test plan, decide the order, and could hold
        // out every run at one mean angle (a hole in the damping table). So each is first
        // reduced to its class (values within a tolerance of their neighbour share one).
        let f_class = classes(
            members,
            |i| series[i].motion.frequency_hz.unwrap_or(0.0),
            0.05,
            1e-3,
        );
        let m_class = classes(members, |i| series[i].motion.mean_deg, 0.0, 1.0);
        let v_class = classes(members, |i| series[i].motion.airspeed_m_s, 0.05, 0.5);
        members.sort_by(|&a, &b| {
            f_class[&a]
                .cmp(&f_class[&b])
                .then(m_class[&a].cmp(&m_class[&b]))
                .then(v_class[&a].cmp(&v_class[&b]))
                .then(hash_id(&series[a].id).cmp(&hash_id(&series[b].id)))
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
    }
    held
}

//! Train/validation split by run: deterministic, stratified, and blind to run order.
//!
//! Runs are grouped into strata by kind, by every categorical run condition (numeric
//! conditions with at most four distinct values count as categorical; a key whose value differs
//! in every run is a label, not a covariate, and is ignored), by measured frequency (bins 20 %
//! wide on a log scale) and by amplitude class (small <= 6 deg, large). Inside a stratum runs
//! are ordered by the SHA-256 of their id, so neither file order nor id spelling conventions
//! of a generator decide which runs are held out; the first quarter in that order (rounded
//! down, at least one when a stratum has two or more runs) is held out, and at least one run of every stratum
//! stays in training. Static runs are held out only from strata with three or more of them,
//! because the static table is the baseline's foundation.

use super::prep::Series;
use crate::campaign::ConditionValue;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;

/// The split rule's name, as written in the report.
pub const SPLIT_RULE: &str = "stratified-by-run/1: strata = kind x categorical conditions x frequency bin (20 % log) x amplitude class (<= 6 deg); in each stratum runs ordered by SHA-256(id), first quarter held out (at least one of two or more), static runs only from strata of three or more";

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
        if let Some(f) = s.motion.frequency_hz {
            key.push_str(&format!("|f{}", (f.ln() / 1.2f64.ln()).round() as i64));
        }
        if !s.is_static() {
            key.push_str(if s.motion.amplitude_deg <= 6.0 {
                "|small"
            } else {
                "|large"
            });
        }
        strata.entry(key).or_default().push(i);
    }
    let mut held = vec![false; series.len()];
    for members in strata.values_mut() {
        members.sort_by_key(|&i| hash_id(&series[i].id));
        let n = members.len();
        let is_static = series[members[0]].is_static();
        let min_n = if is_static { 3 } else { 2 };
        if n < min_n {
            continue;
        }
        let n_val = (n / 4).max(1).min(n - 1);
        for &i in members.iter().take(n_val) {
            held[i] = true;
        }
    }
    held
}

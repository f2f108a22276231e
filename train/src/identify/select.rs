//! `--select key=value` run filters on `[runs.conditions]`: text equality, number equality, or
//! an inclusive number range `key=lo..hi`. All filters must hold.

use crate::campaign::{Campaign, ConditionValue};
use anyhow::bail;

/// Indices of the runs that pass every filter (all runs without filters).
pub fn select(c: &Campaign, filters: &[String]) -> anyhow::Result<Vec<usize>> {
    let mut parsed = Vec::new();
    for f in filters {
        let Some((k, v)) = f.split_once('=') else {
            bail!("--select {f:?}: expected key=value or key=lo..hi");
        };
        parsed.push((k.trim().to_string(), v.trim().to_string()));
    }
    let keep: Vec<usize> = (0..c.runs.len())
        .filter(|&i| {
            parsed
                .iter()
                .all(|(k, v)| match c.runs[i].conditions.get(k) {
                    None => false,
                    Some(ConditionValue::Text(t)) => t == v,
                    Some(ConditionValue::Number(x)) => match v.split_once("..") {
                        Some((lo, hi)) => match (lo.parse::<f64>(), hi.parse::<f64>()) {
                            (Ok(lo), Ok(hi)) => *x >= lo && *x <= hi,
                            _ => false,
                        },
                        None => v.parse::<f64>().is_ok_and(|y| y == *x),
                    },
                })
        })
        .collect();
    if keep.is_empty() {
        bail!("--select {}: no run matches", filters.join(" "));
    }
    Ok(keep)
}

//! Runs that repeat another run's samples: the same run listed twice under two ids, or a
//! copied file. Two measured records of one test point never agree sample for sample (the
//! noise differs), so equal samples mean one record counted twice; the later one is left out,
//! which also keeps the two copies from landing one in training and one held out.

use super::{Fault, FaultKind};
use crate::campaign::{Campaign, Run};
use sha2::{Digest, Sha256};
use std::collections::HashMap;

/// The campaign without runs that repeat an earlier run's samples; each one left out is a
/// `duplicate_run` fault.
pub fn remove_duplicates(c: &Campaign, columns: &[String], faults: &mut Vec<Fault>) -> Campaign {
    let mut seen: HashMap<[u8; 32], usize> = HashMap::new();
    let mut keep = Vec::with_capacity(c.runs.len());
    for (i, r) in c.runs.iter().enumerate() {
        let key = fingerprint(r, columns);
        match seen.get(&key) {
            Some(&j) if same_samples(&c.runs[j], r, columns) => {
                let first = &c.runs[j];
                faults.push(Fault {
                    run: r.id.clone(),
                    kind: FaultKind::DuplicateRun,
                    column: None,
                    where_: format!(
                        "the whole run ({} samples): it repeats run {} sample for sample",
                        r.data.len(),
                        first.id
                    ),
                    action: format!("left out; run {} counts once", first.id),
                    span: (0.0, r.data.len().saturating_sub(1) as f64),
                    size: 0.0,
                    trace: Vec::new(),
                });
            }
            _ => {
                seen.entry(key).or_insert(i);
                keep.push(r.clone());
            }
        }
    }
    Campaign {
        runs: keep,
        ..c.clone()
    }
}

/// A hash of the run's alpha and coefficient samples (bit patterns).
fn fingerprint(r: &Run, columns: &[String]) -> [u8; 32] {
    let mut h = Sha256::new();
    for a in &r.data.alpha_deg {
        h.update(a.to_bits().to_le_bytes());
    }
    for col in columns {
        if let Some(v) = r.data.coefficients.get(col) {
            for x in v {
                h.update(x.to_bits().to_le_bytes());
            }
        }
    }
    h.finalize().into()
}

fn same_samples(a: &Run, b: &Run, columns: &[String]) -> bool {
    a.data.alpha_deg == b.data.alpha_deg
        && columns
            .iter()
            .all(|c| a.data.coefficients.get(c) == b.data.coefficients.get(c))
}

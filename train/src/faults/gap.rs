//! Gaps in time. A dynamic state (a separation lag, a filter) may be carried across a gap only
//! where the motion there is known: in a forced oscillation it is the record's own periodic
//! motion, taken from the same phase of another period; anywhere else nothing says what alpha
//! did, so the run is split and each part starts its own state.

use super::{Fault, FaultKind, Handling, GAP_FACTOR};
use crate::campaign::{derivative, Run, RunKind, SampleWeights};
use std::collections::BTreeMap;

/// The run with its gaps handled (one run, or its parts), each gap a `gap` fault.
pub fn handle_gaps(r: Run, handling: Handling, faults: &mut Vec<Fault>) -> Vec<Run> {
    let Some(t) = r.data.t_s.clone() else {
        return vec![r];
    };
    if r.kind == RunKind::Static || t.len() < 4 {
        return vec![r];
    }
    let mut dts: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let dt = super::median(&mut dts);
    let gaps: Vec<usize> = (1..t.len())
        .filter(|&i| t[i] - t[i - 1] > GAP_FACTOR * dt)
        .collect();
    if gaps.is_empty() {
        return vec![r];
    }
    let period = (r.kind == RunKind::Oscillation)
        .then(|| oscillation_period(&t, &r.data.alpha_deg, r.frequency_hz))
        .flatten();
    if let (Handling::Weights, Some(p)) = (handling, period) {
        if let Some(filled) = fill(&r, &t, &gaps, dt, p) {
            for &i in &gaps {
                faults.push(Fault {
                    run: r.id.clone(),
                    kind: FaultKind::Gap,
                    column: None,
                    where_: format!(
                        "t {:.3}-{:.3} s ({:.0} sample intervals missing)",
                        t[i - 1],
                        t[i],
                        (t[i] - t[i - 1]) / dt - 1.0
                    ),
                    action: "filled with the record's own periodic motion (no coefficient samples there); dynamic states run through the gap".into(),
                    span: (t[i - 1], t[i]),
                    size: t[i] - t[i - 1],
                    trace: super::trace(&t, &r.data.alpha_deg, i - 1, i, 40),
                });
            }
            return vec![filled];
        }
    }
    split(r, &t, &gaps, faults)
}

/// The period of an oscillation record: the nominal frequency, else from the upward crossings
/// of the mean.
fn oscillation_period(t: &[f64], alpha: &[f64], nominal_hz: Option<f64>) -> Option<f64> {
    if let Some(f) = nominal_hz.filter(|f| *f > 0.0) {
        return Some(1.0 / f);
    }
    let mean = alpha.iter().sum::<f64>() / alpha.len() as f64;
    let ups: Vec<f64> = (1..alpha.len())
        .filter(|&i| alpha[i - 1] < mean && alpha[i] >= mean)
        .map(|i| t[i - 1] + (mean - alpha[i - 1]) / (alpha[i] - alpha[i - 1]) * (t[i] - t[i - 1]))
        .collect();
    (ups.len() >= 2).then(|| (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64)
}

/// A row of a filled run: its time, where its motion comes from (a recorded interval and the
/// fraction into it; `None` for a recorded sample) and the index of the recorded sample at or
/// after it.
type Row = (f64, Option<(usize, f64)>, usize);

/// The run with every gap filled at the median interval, each filled sample taken from the
/// same phase of the nearest period that was recorded there. `None` when some filled sample
/// has no recorded phase (a record shorter than the gap's period).
fn fill(r: &Run, t: &[f64], gaps: &[usize], dt: f64, period: f64) -> Option<Run> {
    let n = t.len();
    // Source index j (interpolating between j and j + 1 with weight f) for every new time.
    let recorded = |tq: f64| -> Option<(usize, f64)> {
        let j = t.partition_point(|v| *v <= tq).checked_sub(1)?;
        if j + 1 >= n || gaps.contains(&(j + 1)) {
            return None;
        }
        Some((j, (tq - t[j]) / (t[j + 1] - t[j])))
    };
    let mut rows: Vec<Row> = Vec::with_capacity(n);
    for i in 0..n {
        if gaps.contains(&i) {
            let m = ((t[i] - t[i - 1]) / dt).round() as usize;
            for k in 1..m {
                let tq = t[i - 1] + (t[i] - t[i - 1]) * k as f64 / m as f64;
                let src = (1..=64)
                    .flat_map(|p| [p as f64, -(p as f64)])
                    .find_map(|p| recorded(tq + p * period))?;
                rows.push((tq, Some(src), i));
            }
        }
        rows.push((t[i], None, i));
    }
    let take = |v: &[f64]| -> Vec<f64> {
        rows.iter()
            .map(|(_, src, i)| match src {
                Some((j, f)) => v[*j] + (v[*j + 1] - v[*j]) * f,
                None => v[*i],
            })
            .collect()
    };
    // Columns that the fill does not know (coefficients): straight across, weight 0.
    let across = |v: &[f64]| -> Vec<f64> {
        rows.iter()
            .map(|(tq, src, i)| match src {
                Some(_) => {
                    let (a, b) = (*i - 1, *i);
                    v[a] + (v[b] - v[a]) * (tq - t[a]) / (t[b] - t[a])
                }
                None => v[*i],
            })
            .collect()
    };
    let d = &r.data;
    let mut out = r.clone();
    let nt: Vec<f64> = rows.iter().map(|x| x.0).collect();
    out.data.alpha_deg = take(&d.alpha_deg);
    out.data.q_deg_s = if d.q_measured {
        take(&d.q_deg_s)
    } else {
        derivative(&nt, &out.data.alpha_deg)
    };
    out.data.airspeed_m_s = across(&d.airspeed_m_s);
    out.data.beta_deg = d.beta_deg.as_ref().map(|b| take(b));
    out.data.controls_deg = map_cols(&d.controls_deg, take);
    out.data.coefficients = map_cols(&d.coefficients, across);
    out.data.extra = map_cols(&d.extra, across);
    out.data.extra_text = BTreeMap::new();
    let known: Vec<f64> = rows
        .iter()
        .map(|x| if x.1.is_some() { 0.0 } else { 1.0 })
        .collect();
    out.data.weights = d
        .coefficients
        .keys()
        .map(|k| {
            let old = d.weights.get(k);
            let mut w = known.clone();
            if let Some(o) = old {
                for (wi, (_, src, i)) in w.iter_mut().zip(&rows) {
                    if src.is_none() {
                        *wi = o.sample[*i];
                    }
                }
            }
            (
                k.clone(),
                SampleWeights {
                    run: old.map_or(1.0, |o| o.run),
                    sample: w,
                },
            )
        })
        .collect();
    out.data.t_s = Some(nt);
    Some(out)
}

fn map_cols(
    m: &BTreeMap<String, Vec<f64>>,
    f: impl Fn(&[f64]) -> Vec<f64>,
) -> BTreeMap<String, Vec<f64>> {
    m.iter().map(|(k, v)| (k.clone(), f(v))).collect()
}

/// Fewest samples a part of a split run keeps (a derivative and a noise estimate need them).
const MIN_PART_SAMPLES: usize = 5;

/// The run split at its gaps: the first part keeps the id, later parts are `id@2`, `id@3`.
fn split(r: Run, t: &[f64], gaps: &[usize], faults: &mut Vec<Fault>) -> Vec<Run> {
    let mut bounds = vec![0];
    bounds.extend_from_slice(gaps);
    bounds.push(t.len());
    let mut parts = Vec::new();
    for (k, w) in bounds.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let id = if k == 0 {
            r.id.clone()
        } else {
            format!("{}@{}", r.id, k + 1)
        };
        if b - a >= MIN_PART_SAMPLES {
            parts.push(slice_run(&r, &id, a, b));
        }
    }
    for (k, &i) in gaps.iter().enumerate() {
        let dropped: Vec<String> = [(bounds[k], bounds[k + 1]), (bounds[k + 1], bounds[k + 2])]
            .iter()
            .filter(|(a, b)| b - a < MIN_PART_SAMPLES)
            .map(|(a, b)| format!("t {:.3}-{:.3} s", t[*a], t[*b - 1]))
            .collect();
        let mut action = "the run split there: each part starts its own dynamic state".to_string();
        if !dropped.is_empty() {
            action.push_str(&format!(
                "; a part of fewer than {MIN_PART_SAMPLES} samples ({}) left out",
                dropped.join(", ")
            ));
        }
        faults.push(Fault {
            run: r.id.clone(),
            kind: FaultKind::Gap,
            column: None,
            where_: format!("t {:.3}-{:.3} s", t[i - 1], t[i]),
            action,
            span: (t[i - 1], t[i]),
            size: t[i] - t[i - 1],
            trace: super::trace(t, &r.data.alpha_deg, i - 1, i, 40),
        });
    }
    parts
}

fn slice_run(r: &Run, id: &str, a: usize, b: usize) -> Run {
    let d = &r.data;
    let cut = |v: &Vec<f64>| v[a..b].to_vec();
    let mut out = r.clone();
    out.id = id.to_string();
    out.data.t_s = d.t_s.as_ref().map(cut);
    out.data.alpha_deg = cut(&d.alpha_deg);
    out.data.q_deg_s = cut(&d.q_deg_s);
    out.data.airspeed_m_s = cut(&d.airspeed_m_s);
    out.data.beta_deg = d.beta_deg.as_ref().map(cut);
    out.data.controls_deg = map_cols(&d.controls_deg, |v| v[a..b].to_vec());
    out.data.coefficients = map_cols(&d.coefficients, |v| v[a..b].to_vec());
    out.data.extra = map_cols(&d.extra, |v| v[a..b].to_vec());
    out.data.extra_text = d
        .extra_text
        .iter()
        .map(|(k, v)| (k.clone(), v[a..b].to_vec()))
        .collect();
    out.data.weights = d
        .weights
        .iter()
        .map(|(k, w)| {
            (
                k.clone(),
                SampleWeights {
                    run: w.run,
                    sample: w.sample[a..b].to_vec(),
                },
            )
        })
        .collect();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::RunData;
    use std::path::PathBuf;

    fn osc(t: Vec<f64>) -> Run {
        let f = 1.0;
        let a: Vec<f64> = t
            .iter()
            .map(|t| 10.0 + 5.0 * (2.0 * std::f64::consts::PI * f * t).sin())
            .collect();
        let mut coefficients = BTreeMap::new();
        coefficients.insert("cm".to_string(), a.iter().map(|x| -0.01 * x).collect());
        Run {
            id: "osc".into(),
            file: PathBuf::from("osc.csv"),
            kind: RunKind::Oscillation,
            airspeed_m_s: Some(30.0),
            mean_deg: Some(10.0),
            amplitude_deg: Some(5.0),
            frequency_hz: Some(f),
            conditions: BTreeMap::new(),
            data: RunData {
                q_deg_s: derivative(&t, &a),
                airspeed_m_s: vec![30.0; t.len()],
                t_s: Some(t),
                alpha_deg: a,
                coefficients,
                ..RunData::default()
            },
        }
    }

    /// A gap in a 3-cycle oscillation is filled with the motion itself (to the linear
    /// interpolation's error at 100 Hz) and its coefficient samples weigh 0.
    #[test]
    fn oscillation_gap_is_filled_with_the_motion() {
        let t: Vec<f64> = (0..300)
            .filter(|i| !(120..135).contains(i))
            .map(|i| i as f64 * 0.01)
            .collect();
        let mut faults = Vec::new();
        let runs = handle_gaps(osc(t), Handling::Weights, &mut faults);
        assert_eq!(runs.len(), 1);
        assert_eq!(faults.len(), 1);
        assert_eq!(faults[0].kind, FaultKind::Gap);
        let r = &runs[0];
        let t = r.data.t_s.as_ref().unwrap();
        assert_eq!(t.len(), 300);
        let w = &r.data.weights["cm"].sample;
        for i in 0..300 {
            let exact = 10.0 + 5.0 * (2.0 * std::f64::consts::PI * t[i]).sin();
            assert!((r.data.alpha_deg[i] - exact).abs() < 0.02, "{i}");
            assert_eq!(w[i] == 0.0, (120..135).contains(&i), "{i}");
        }
    }

    /// Elsewhere (or where the tool fits every sample) the run is split at the gap.
    #[test]
    fn gap_splits_when_the_motion_is_unknown() {
        let t: Vec<f64> = (0..300)
            .filter(|i| !(120..135).contains(i))
            .map(|i| i as f64 * 0.01)
            .collect();
        let mut faults = Vec::new();
        let runs = handle_gaps(osc(t.clone()), Handling::Replace, &mut faults);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0].data.len(), 120);
        assert_eq!(runs[1].id, "osc@2");
        assert_eq!(runs[1].data.t_s.as_ref().unwrap()[0], 1.35);
        // a jitter of 40 % is no gap
        let jit: Vec<f64> = (0..100)
            .map(|i| i as f64 * 0.01 + if i % 2 == 0 { 0.004 } else { 0.0 })
            .collect();
        let mut none = Vec::new();
        assert_eq!(handle_gaps(osc(jit), Handling::Replace, &mut none).len(), 1);
        assert!(none.is_empty());
    }
}

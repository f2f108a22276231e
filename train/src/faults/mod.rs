//! Data screening: the faults a balance and an acquisition system put into measured data,
//! found per run before any fit, reported, and handled so that they cannot change what the
//! tools conclude.
//!
//! | kind | what it is | found by | what is done |
//! |---|---|---|---|
//! | `duplicate_run` | a run whose samples repeat another run's (listed twice, a copied file) | equal alpha and coefficient samples | the copy is left out: the run counts once |
//! | `gap` | time jumps by more than [`GAP_FACTOR`] x the run's median sample interval | t_s | oscillation: the motion across the gap is the record's own periodic motion, so the gap is filled with it (no coefficient samples) and dynamic states run through; other kinds: the run is split there, each part starting its own state |
//! | `spike` | an isolated sample far outside the run's local behaviour | [`local`] | left out of every fit and score |
//! | `clipping` | a flat top or bottom at the coefficient's extreme | [`local`] | the flat stretch left out |
//! | `noise` | a record whose sample-to-sample noise is far above its kind's | [`level`] | kept, weighed by its inverse noise variance relative to its kind |
//! | `drift` | a zero that grows through the run | [`level`] | the fitted trend removed |
//! | `offset` | a constant zero offset against runs of the same motion and condition | [`level`] | the offset removed |
//!
//! Physically impossible values are rejected by the reader (campaign-format.md, "Bad input").
//! Besides these flagged faults, every sample gets a robust (Huber) weight on its isolated
//! deviation ([`local::huber_weight`]), so that a spike below the detection threshold cannot
//! pull a fit by itself.

pub mod duplicate;
pub mod gap;
pub mod level;
pub mod local;

use crate::campaign::{Campaign, RunKind, SampleWeights};

/// A jump in time of more than this many median sample intervals is a gap: clocks that
/// jitter by tens of per cent stay below it, a lost block of samples does not.
pub const GAP_FACTOR: f64 = 3.0;

/// The kinds of fault (the `kind` of a `data_faults` entry in diagnosis/1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FaultKind {
    /// An isolated sample far outside the run's local behaviour.
    Spike,
    /// A constant zero offset against runs of the same motion and condition.
    Offset,
    /// A zero that grows through the run.
    Drift,
    /// A flat top or bottom at the coefficient's extreme.
    Clipping,
    /// A jump in time.
    Gap,
    /// A run that repeats another run's samples.
    DuplicateRun,
    /// Noise no aerodynamic cycle explains.
    Noise,
}

impl FaultKind {
    /// The spelling in report.json.
    pub fn as_str(self) -> &'static str {
        match self {
            FaultKind::Spike => "spike",
            FaultKind::Offset => "offset",
            FaultKind::Drift => "drift",
            FaultKind::Clipping => "clipping",
            FaultKind::Gap => "gap",
            FaultKind::DuplicateRun => "duplicate_run",
            FaultKind::Noise => "noise",
        }
    }
}

/// One fault found in the data.
#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    /// The run's id (for a repeated run, the copy's).
    pub run: String,
    /// What it is.
    pub kind: FaultKind,
    /// The coefficient column it is in (`None` for faults of the whole run: gaps, duplicates).
    pub column: Option<String>,
    /// Where, in words ("t 1.23 s (1 sample)").
    pub where_: String,
    /// What was done about it, in words.
    pub action: String,
    /// The stretch of time it covers (s; for static runs, row indices), for plots.
    pub span: (f64, f64),
    /// Its size in the column's units (spike height, offset, drift over the run, noise sd).
    pub size: f64,
    /// The measured samples around it as read, for a plot: (t s or row, value, flagged).
    pub trace: Vec<(f64, f64, bool)>,
}

impl Fault {
    /// The `data_faults` entry of report.json.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "run": self.run,
            "kind": self.kind.as_str(),
            "where": self.where_,
            "action": self.action,
            "column": self.column,
            "size": self.size,
        })
    }
}

/// How the screened campaign hands the faults' handling on to the tool that reads it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handling {
    /// The tool honours sample weights ([`SampleWeights`]): flagged samples weigh 0, a gap in
    /// an oscillation is filled with the motion and samples that weigh 0.
    Weights,
    /// The tool fits every sample it is given: a flagged sample is replaced by what its
    /// neighbours say, a clipped stretch by the straight line across it, and every gap splits
    /// its run.
    Replace,
}

/// A campaign after screening: the faults, and the campaign with each handled.
#[derive(Debug, Clone)]
pub struct Screened {
    /// The campaign as the fits see it.
    pub campaign: Campaign,
    /// Every fault found, in run order.
    pub faults: Vec<Fault>,
}

/// Screens the coefficient columns `columns` of every run of `c`.
pub fn screen(c: &Campaign, columns: &[String], handling: Handling) -> Screened {
    let mut faults = Vec::new();
    let mut camp = duplicate::remove_duplicates(c, columns, &mut faults);
    camp.runs = camp
        .runs
        .into_iter()
        .flat_map(|r| gap::handle_gaps(r, handling, &mut faults))
        .collect();
    for col in columns {
        let statics = local::static_deviations(&camp.runs, col);
        let step = static_step_deg(&camp);
        let chord_m = camp.reference_length_m;
        for (i, r) in camp.runs.iter_mut().enumerate() {
            let elsewhere = |r: &crate::campaign::Run, j: usize, dev: f64| {
                let a = &r.data.alpha_deg;
                let n = a.len();
                r.kind == RunKind::Static && {
                    let rising = a[(j + 1).min(n - 1)] >= a[j.saturating_sub(1)];
                    local::recurs_at_angle(&statics, i, a[j], rising, dev, 0.5 * step)
                }
            };
            local::screen_run(r, col, chord_m, handling, &elsewhere, &mut faults);
        }
        level::screen_levels(&mut camp, col, &mut faults);
    }
    // Runs in campaign order, then faults in the order they were found within a run.
    let order: std::collections::BTreeMap<&str, usize> = c
        .runs
        .iter()
        .enumerate()
        .map(|(i, r)| (r.id.as_str(), i))
        .collect();
    let base_id = |id: &str| -> usize {
        order
            .get(id)
            .or_else(|| order.get(id.split('@').next().unwrap_or(id)))
            .copied()
            .unwrap_or(usize::MAX)
    };
    faults.sort_by_key(|f| base_id(&f.run));
    Screened {
        campaign: camp,
        faults,
    }
}

/// The typical angle step between the points of the static runs (deg; the median).
fn static_step_deg(c: &Campaign) -> f64 {
    let mut steps: Vec<f64> = c
        .runs
        .iter()
        .filter(|r| r.kind == RunKind::Static)
        .flat_map(|r| r.data.alpha_deg.windows(2).map(|w| (w[1] - w[0]).abs()))
        .filter(|d| *d > 0.0)
        .collect();
    let m = median(&mut steps);
    if m.is_finite() {
        m
    } else {
        1.0
    }
}

/// One sentence on the faults for a headline ("" when there are none).
pub fn summary(faults: &[Fault]) -> String {
    if faults.is_empty() {
        return String::new();
    }
    let mut counts: std::collections::BTreeMap<FaultKind, usize> = Default::default();
    for f in faults {
        *counts.entry(f.kind).or_default() += 1;
    }
    let parts: Vec<String> = counts
        .iter()
        .map(|(k, n)| format!("{n} {}", k.as_str().replace('_', " ")))
        .collect();
    let runs: std::collections::BTreeSet<&str> = faults.iter().map(|f| f.run.as_str()).collect();
    format!(
        "The data screening found {} fault{} in {} run{} ({}), each handled before any fit.",
        faults.len(),
        if faults.len() == 1 { "" } else { "s" },
        runs.len(),
        if runs.len() == 1 { "" } else { "s" },
        parts.join(", ")
    )
}

/// The faults as a Markdown table (a line saying there are none when empty).
pub fn markdown_table(faults: &[Fault]) -> String {
    if faults.is_empty() {
        return "None: no spike, offset, drift, clipping, gap, repeated run or excess noise was found.\n".into();
    }
    let mut m = String::from("| run | kind | where | action |\n|---|---|---|---|\n");
    for f in faults {
        m.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            f.run,
            f.kind.as_str(),
            f.where_,
            f.action
        ));
    }
    m
}

/// Screens a campaign for a tool that fits every sample ([`Handling::Replace`]), prints each
/// fault to stderr under the tool's name, and returns the campaign as the tool should see it
/// with the faults (for `faults.json` beside the tool's outputs).
pub fn screen_for_tool(c: &Campaign, columns: &[String], tool: &str) -> Screened {
    let s = screen(c, columns, Handling::Replace);
    for f in &s.faults {
        eprintln!(
            "hialpha {tool}: data fault: run {} {}: {}: {}",
            f.run,
            f.kind.as_str(),
            f.where_,
            f.action
        );
    }
    s
}

/// Writes `faults.json` (`{"format": "faults/1", "data_faults": [...]}`) into `dir`.
pub fn write_faults_json(dir: &std::path::Path, faults: &[Fault]) -> anyhow::Result<()> {
    let j = serde_json::json!({ "format": "faults/1", "data_faults": to_json(faults) });
    crate::emit::write_atomic(
        &dir.join("faults.json"),
        serde_json::to_string_pretty(&j)?.as_bytes(),
    )
}

/// The faults as JSON entries (`data_faults` of diagnosis/1, and `faults.json`).
pub fn to_json(faults: &[Fault]) -> serde_json::Value {
    serde_json::Value::Array(faults.iter().map(Fault::to_json).collect())
}

/// The weights of `col` in run data `d`, created (all 1) when absent.
pub(crate) fn weights_mut<'a>(
    d: &'a mut crate::campaign::RunData,
    col: &str,
) -> &'a mut SampleWeights {
    let n = d.len();
    d.weights
        .entry(col.to_string())
        .or_insert_with(|| SampleWeights {
            run: 1.0,
            sample: vec![1.0; n],
        })
}

/// Where a stretch of samples `a..=b` of a run lies, in words.
pub(crate) fn where_words(kind: RunKind, t: Option<&[f64]>, a: usize, b: usize) -> String {
    let n = b + 1 - a;
    let samples = if n == 1 {
        "1 sample".to_string()
    } else {
        format!("{n} samples")
    };
    match (kind, t) {
        (RunKind::Static, _) | (_, None) => {
            if n == 1 {
                format!("row {} (1 sample)", a + 1)
            } else {
                format!("rows {}-{} ({samples})", a + 1, b + 1)
            }
        }
        (_, Some(t)) => {
            if n == 1 {
                format!("t {:.3} s ({samples})", t[a])
            } else {
                format!("t {:.3}-{:.3} s ({samples})", t[a], t[b])
            }
        }
    }
}

/// Most points a fault's trace keeps.
const TRACE_POINTS: usize = 240;

/// The samples `a - pad ..= b + pad` of (x, y) for a plot, those in `a..=b` flagged; thinned
/// evenly to at most [`TRACE_POINTS`], every flagged sample kept.
pub(crate) fn trace(x: &[f64], y: &[f64], a: usize, b: usize, pad: usize) -> Vec<(f64, f64, bool)> {
    let lo = a.saturating_sub(pad);
    let hi = (b + pad).min(y.len().saturating_sub(1));
    let step = (hi + 1 - lo).div_ceil(TRACE_POINTS).max(1);
    (lo..=hi)
        .filter(|&i| (a..=b).contains(&i) && b - a < TRACE_POINTS || (i - lo) % step == 0)
        .map(|i| (x[i], y[i], (a..=b).contains(&i)))
        .collect()
}

/// The run's abscissa: time, or the row index of a static run.
pub(crate) fn abscissa(r: &crate::campaign::Run) -> Vec<f64> {
    match (&r.data.t_s, r.kind) {
        (Some(t), k) if k != RunKind::Static => t.clone(),
        _ => (0..r.data.len()).map(|i| i as f64).collect(),
    }
}

/// The time span of samples `a..=b` (row indices for static runs).
pub(crate) fn span_of(t: Option<&[f64]>, a: usize, b: usize) -> (f64, f64) {
    match t {
        Some(t) => (t[a], t[b]),
        None => (a as f64, b as f64),
    }
}

/// Median of `v` (NaN when empty); `v` is reordered.
pub(crate) fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Robust standard deviation: 1.4826 x the median absolute deviation from the median (the
/// standard deviation for Gaussian data, unmoved by a minority of outliers).
pub(crate) fn robust_sd(v: &[f64]) -> f64 {
    let mut w = v.to_vec();
    let m = median(&mut w);
    let mut d: Vec<f64> = v.iter().map(|x| (x - m).abs()).collect();
    1.4826 * median(&mut d)
}

/// The white-noise standard deviation of a sampled signal from its second differences
/// (median-based, so a stretch of sharp features or a few spikes do not move it): for white
/// noise of sd s, y[i+1] - 2 y[i] + y[i-1] has sd s sqrt(6).
pub fn noise_sd(y: &[f64]) -> f64 {
    if y.len() < 5 {
        return f64::NAN;
    }
    let mut d: Vec<f64> = y
        .windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
        .collect();
    d.sort_by(f64::total_cmp);
    d[d.len() / 2] / 0.6745 / 6f64.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn robust_statistics() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
        // one wild value does not move the robust sd of otherwise equal spacing
        let v = [1.0, 2.0, 3.0, 4.0, 5.0, 1e6];
        assert!(robust_sd(&v) < 4.0);
    }
}

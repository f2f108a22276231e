//! The baseline: the quasi-steady derivative model C = C_st(a) + C_q(a) q_hat, identified on
//! training runs as a flight simulator's model would be — static table from static points and
//! quasi-static sweeps, damping from small-amplitude oscillations by Fourier analysis.
//!
//! Written inside the diagnosis (not taken from `identify::quasi_steady`) so that the baseline
//! is exactly what the report describes; the emitted model uses the same tables.

use super::linalg::Normal;
use super::prep::{harmonic_fit, Series};
use super::structure::{Grid, Table};
use crate::campaign::RunKind;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Largest amplitude (deg) of a "small-amplitude" oscillation, the runs damping derivatives
/// come from. Derivative tests use 1-3 deg so that the static curve is close to linear over
/// the swing; larger oscillations (5 deg and up) are dynamic-stall tests whose out-of-phase
/// part is not a derivative.
pub const SMALL_AMPLITUDE_DEG: f64 = 3.5;

/// The identified baseline.
#[derive(Debug, Clone)]
pub struct Baseline {
    /// C_st(alpha) on a fine grid.
    pub c_static: Table,
    /// C_q(alpha) on the coarse grid (from the Fourier analysis).
    pub c_q: Vec<f64>,
    /// Where the static table came from, in words.
    pub static_source: String,
    /// Where the damping came from, in words.
    pub damping_source: String,
    /// The damping points: (mean alpha deg, k, C_q equivalent) of each small-amplitude run.
    pub damping_points: Vec<(f64, f64, f64)>,
}

/// Alpha range of all runs (rad).
pub fn alpha_range(series: &[Series]) -> (f64, f64) {
    series
        .iter()
        .flat_map(|s| s.alpha_rad.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        })
}

/// Fits the static table on the runs `train`.
pub fn static_table(series: &[Series], train: &[usize]) -> (Table, String) {
    static_fit(series, train, |s, i| s.y[i])
}

/// The static table's own fit applied to another per-sample quantity `value(series, i)`
/// (same source runs, grid, weights and smoothing). Because that fit is linear, applied to a
/// deflection or a condition indicator it returns the mix of deflections or levels that the
/// static table has absorbed at each alpha: an increment T(alpha) z enters the static table as
/// T(alpha) zbar(alpha), so a model C_st + T (z - zbar) counts it exactly once.
pub fn static_fit(
    series: &[Series],
    train: &[usize],
    value: impl Fn(&Series, usize) -> f64,
) -> (Table, String) {
    let (t, _, what) = static_fit_extra(series, train, value, 0, |_, _, _| {});
    (t, what)
}

/// The static table's fit with `n_extra` more regressors beside the table (same source runs,
/// grid, weights and smoothing of the table): `value = T(alpha) + sum_j c_j extra_j`, where
/// `extra(series, i, out)` writes the extras of sample `i`. Returns T, the c_j and the source
/// description. A static hysteresis uses it to fit the attached branch and the jump to the
/// separated branch together (see `structure::hysteresis_static`).
pub fn static_fit_extra(
    series: &[Series],
    train: &[usize],
    value: impl Fn(&Series, usize) -> f64,
    n_extra: usize,
    extra: impl Fn(&Series, usize, &mut [f64]),
) -> (Table, Vec<f64>, String) {
    let (lo, hi) = alpha_range(series);
    let span_deg = (hi - lo) / DEG;
    let mut sources: Vec<usize> = train
        .iter()
        .copied()
        .filter(|&i| matches!(series[i].kind, RunKind::Static | RunKind::Sweep))
        .collect();
    let mut what = "static points and quasi-static sweeps".to_string();
    if sources.is_empty() {
        // No static data: the slowest third of the oscillations stands in for it.
        let mut osc: Vec<(f64, usize)> = train
            .iter()
            .filter_map(|&i| series[i].motion.k.map(|k| (k, i)))
            .collect();
        osc.sort_by(|a, b| a.0.total_cmp(&b.0));
        let n = (osc.len() / 3).max(1).min(osc.len());
        sources = osc.iter().take(n).map(|x| x.1).collect();
        what =
            "the slowest third of the oscillations (the campaign has no static points or sweeps)"
                .into();
    }
    if sources.is_empty() {
        sources = train.to_vec();
        what = "all training runs (no static points, sweeps or oscillations)".into();
    }
    let n_pts: usize = sources.iter().map(|&i| series[i].len()).sum();
    let n_nodes = ((span_deg / 1.0).ceil() as usize + 1).clamp(4, (n_pts / 2).clamp(4, 121));
    let grid = Grid::uniform(lo, hi.max(lo + 1e-6), n_nodes);
    let g = grid.len();
    let mut ne = Normal::new(g + n_extra);
    let mut row = vec![0.0; g + n_extra];
    let mut nz = Vec::new();
    for &ri in &sources {
        let s = &series[ri];
        for (j, a) in s.alpha_rad.iter().enumerate() {
            let w = s.fit_weight(j);
            if w == 0.0 {
                continue;
            }
            let y = &value(s, j);
            let (k, f) = grid.locate(*a);
            row.iter_mut().for_each(|v| *v = 0.0);
            row[k] = 1.0 - f;
            row[k + 1] += f;
            extra(s, j, &mut row[g..]);
            ne.add_row(&row, *y, w, &mut nz);
        }
    }
    let p = g + n_extra;
    let mean_diag = (0..g).map(|i| ne.ata[i * p + i]).sum::<f64>() / g as f64;
    ne.add_smoothness(0, g, 1e-3 * mean_diag);
    let mut values = ne.solve(1e-9).unwrap_or_else(|| vec![0.0; g + n_extra]);
    let coef = values.split_off(g);
    (Table { grid, values }, coef, what)
}

/// The fundamental of an oscillation run: alpha = a0 + A sin(w t + phi); returns (A rad, phi).
pub fn alpha_fundamental(s: &Series) -> Option<(f64, f64, f64)> {
    let f = s.motion.frequency_hz?;
    let (_, a, b) = harmonic_fit(&s.t_s, &s.alpha_rad, f);
    let amp = a.hypot(b);
    (amp > 0.0).then(|| (f, amp, b.atan2(a)))
}

/// In-phase and out-of-phase parts of `v` at the run's fundamental, relative to alpha:
/// v ~ c0 + p sin(wt + phi) + o cos(wt + phi). Returns (p, o, A, k).
pub fn phase_parts(s: &Series, v: &[f64]) -> Option<(f64, f64, f64, f64)> {
    let (f, amp, phi) = alpha_fundamental(s)?;
    let k = s.motion.k?;
    let (_, a, b) = harmonic_fit(&s.t_s, v, f);
    // a sin(wt) + b cos(wt) = p sin(wt + phi) + o cos(wt + phi)
    let (sp, cp) = phi.sin_cos();
    let p = a * cp + b * sp;
    let o = b * cp - a * sp;
    Some((p, o, amp, k))
}

/// Identifies the baseline on the runs `train`; `grid` is the coarse grid of C_q.
pub fn identify(series: &[Series], train: &[usize], grid: &Grid) -> Baseline {
    let (c_static, static_source) = static_table(series, train);
    let mut pts: Vec<(f64, f64, f64)> = Vec::new();
    for &ri in train {
        let s = &series[ri];
        if s.kind != RunKind::Oscillation || s.motion.amplitude_deg > SMALL_AMPLITUDE_DEG {
            continue;
        }
        let r: Vec<f64> = s
            .alpha_rad
            .iter()
            .zip(&s.y)
            .map(|(a, y)| y - c_static.eval(*a))
            .collect();
        if let Some((_, o, amp, k)) = phase_parts(s, &r) {
            if k > 0.0 {
                // q_hat = A k cos(wt + phi) on a pure-pitch rig, so the out-of-phase part is C_q A k.
                pts.push((s.motion.mean_deg, k, o / (amp * k)));
            }
        }
    }
    let damping_source;
    let c_q = if pts.is_empty() {
        damping_source =
            "none: the training runs hold no small-amplitude oscillation, so C_q = 0".to_string();
        vec![0.0; grid.len()]
    } else {
        damping_source = format!(
            "Fourier analysis (out-of-phase part) of {} small-amplitude (<= {SMALL_AMPLITUDE_DEG} deg) training oscillations, averaged over frequency at each mean angle",
            pts.len()
        );
        // Average over frequency at each mean angle (clusters 1 deg wide), then interpolate.
        let mut sorted = pts.clone();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut clusters: Vec<(f64, f64, usize)> = Vec::new();
        for (m, _, c) in sorted {
            match clusters.last_mut() {
                Some(cl) if (m - cl.0 / cl.2 as f64).abs() < 1.0 => {
                    cl.0 += m;
                    cl.1 += c;
                    cl.2 += 1;
                }
                _ => clusters.push((m, c, 1)),
            }
        }
        let xs: Vec<f64> = clusters.iter().map(|c| c.0 / c.2 as f64 * DEG).collect();
        let ys: Vec<f64> = clusters.iter().map(|c| c.1 / c.2 as f64).collect();
        grid.nodes
            .iter()
            .map(|&a| {
                if xs.len() == 1 || a <= xs[0] {
                    return ys[0];
                }
                if a >= xs[xs.len() - 1] {
                    return ys[ys.len() - 1];
                }
                let j = xs
                    .partition_point(|x| *x <= a)
                    .saturating_sub(1)
                    .min(xs.len() - 2);
                let f = (a - xs[j]) / (xs[j + 1] - xs[j]);
                ys[j] * (1.0 - f) + ys[j + 1] * f
            })
            .collect()
    };
    Baseline {
        c_static,
        c_q,
        static_source,
        damping_source,
        damping_points: pts,
    }
}

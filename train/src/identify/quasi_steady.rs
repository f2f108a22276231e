//! Quasi-steady (derivative) model, the seed's Eq. 1 with tables against alpha:
//! `C = C_st(alpha) + C_q(alpha) q_hat + C_adot(alpha) adot_hat`.
//!
//! - Static table: a least-squares piecewise-linear fit on the alpha grid to every static point
//!   and every sweep sample of the training runs (second-difference smoothing only fills nodes
//!   without data). Without static and sweep runs, the dynamic runs' samples are used instead
//!   (a biased fallback, reported in the notes).
//! - Damping: each small-amplitude oscillation (amplitude <= 3 deg, measured from the data) is
//!   analysed by Fourier projection at its frequency. With `alpha = alpha0 + A sin(phi)`,
//!   `phi = w t + phase`, the coefficient's first harmonic is `C1 sin(phi) + C2 cos(phi)`:
//!   in-phase derivative `C_alpha,eq = C1 / A`, out-of-phase (damping) derivative
//!   `C_q + C_adot = C2 / (A k)`, with `k = w c / (2V)` the reduced frequency. A pure-pitch rig
//!   cannot separate C_q from C_adot; the sum goes into C_q (C_adot = 0). Damping values at
//!   the same mean angle (within 1.5 deg) are averaged over frequency and interpolated
//!   linearly between mean angles (held constant beyond them). No small-amplitude runs: C_q = 0
//!   (static polar only).

#![allow(clippy::needless_range_loop)] // index arithmetic over matrices reads better as loops

use super::data::{series, Series};
use super::grid::{fit_table, Grid, D2R};
use super::tables::{CoefficientTables, Form, TableModel};
use crate::campaign::{Campaign, RunKind};
use rayon::prelude::*;
use serde::Serialize;

/// Largest amplitude (deg) analysed as a small-amplitude oscillation.
pub const SMALL_AMPLITUDE_DEG: f64 = 3.0;

/// One small-amplitude run's Fourier result for one coefficient.
#[derive(Debug, Clone, Serialize)]
pub struct FourierPoint {
    /// Run id.
    pub run: String,
    /// Coefficient.
    pub coefficient: String,
    /// Mean angle (deg), from the data.
    pub mean_deg: f64,
    /// Amplitude (deg), from the data.
    pub amplitude_deg: f64,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Reduced frequency k = w c / 2V.
    pub k: f64,
    /// In-phase derivative (per rad).
    pub in_phase_per_rad: f64,
    /// Out-of-phase derivative C_q + C_adot (per unit reduced rate).
    pub out_of_phase: f64,
}

/// What the quasi-steady identification produces.
#[derive(Debug, Clone)]
pub struct QuasiSteadyFit {
    /// The model.
    pub model: TableModel,
    /// Fourier analysis of the small-amplitude runs.
    pub fourier: Vec<FourierPoint>,
    /// Remarks (fallbacks taken).
    pub notes: Vec<String>,
}

/// The alpha range (deg) of the given runs.
pub fn alpha_range(c: &Campaign, runs: &[usize]) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &i in runs {
        for &a in &c.runs[i].data.alpha_deg {
            lo = lo.min(a);
            hi = hi.max(a);
        }
    }
    (lo, hi)
}

/// Least-squares fit of y = p0 + p1 sin(w t) + p2 cos(w t).
fn harmonic(t: &[f64], y: &[f64], w: f64) -> [f64; 3] {
    let sc: Vec<(f64, f64)> = t
        .iter()
        .map(|&ti| (libm::sin(w * ti), libm::cos(w * ti)))
        .collect();
    harmonic_of(&sc, y)
}

/// [`harmonic`] with sin(w t), cos(w t) given per sample.
fn harmonic_of(sc: &[(f64, f64)], y: &[f64]) -> [f64; 3] {
    let mut a = [0.0; 9];
    let mut b = [0.0; 3];
    for (&(si, ci), &yi) in sc.iter().zip(y) {
        let r = [1.0, si, ci];
        for i in 0..3 {
            b[i] += r[i] * yi;
            for j in 0..3 {
                a[i * 3 + j] += r[i] * r[j];
            }
        }
    }
    let x = super::linalg::solve_spd(&a, &b, 3).unwrap_or_else(|| vec![0.0; 3]);
    [x[0], x[1], x[2]]
}

/// Frequency (Hz) of an oscillation: nominal if given, else from mean-crossings.
fn frequency_of(c: &Campaign, s: &Series) -> Option<f64> {
    if let Some(f) = c.runs[s.run].frequency_hz {
        return Some(f);
    }
    let m = s.alpha_rad.iter().sum::<f64>() / s.len() as f64;
    let ups: Vec<f64> = (1..s.len())
        .filter(|&k| s.alpha_rad[k - 1] < m && s.alpha_rad[k] >= m)
        .map(|k| s.t_s[k])
        .collect();
    if ups.len() < 2 {
        return None;
    }
    Some((ups.len() - 1) as f64 / (ups[ups.len() - 1] - ups[0]))
}

/// (mean_deg, amplitude_deg, f_hz, k, per-coefficient (in-phase, out-of-phase)).
pub type Harmonics = (f64, f64, f64, f64, Vec<(f64, f64)>);

/// Fourier analysis of one oscillation run: (mean_deg, amplitude_deg, f_hz, k, per-coefficient
/// (in-phase, out-of-phase)).
pub fn fourier(c: &Campaign, s: &Series) -> Option<Harmonics> {
    let f0 = frequency_of(c, s)?;
    // The nominal frequency is rounded; the out-of-phase part is a few percent of the
    // in-phase one, so a small phase drift would leak into it. Refine the frequency to the
    // one whose harmonic fits alpha best (golden-section search within +-3 %).
    // sin(w t), cos(w t) are computed once per trial frequency for the fit and its residual
    let mut sc: Vec<(f64, f64)> = vec![(0.0, 0.0); s.len()];
    let mut resid = |f: f64| {
        let w = 2.0 * std::f64::consts::PI * f;
        for (v, &t) in sc.iter_mut().zip(&s.t_s) {
            *v = (libm::sin(w * t), libm::cos(w * t));
        }
        let h = harmonic_of(&sc, &s.alpha_rad);
        sc.iter()
            .zip(&s.alpha_rad)
            .map(|(&(si, ci), a)| {
                let e = a - h[0] - h[1] * si - h[2] * ci;
                e * e
            })
            .sum::<f64>()
    };
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (0.97 * f0, 1.03 * f0);
    let mut x1 = hi - g * (hi - lo);
    let mut x2 = lo + g * (hi - lo);
    let (mut r1, mut r2) = (resid(x1), resid(x2));
    for _ in 0..40 {
        if r1 < r2 {
            hi = x2;
            x2 = x1;
            r2 = r1;
            x1 = hi - g * (hi - lo);
            r1 = resid(x1);
        } else {
            lo = x1;
            x1 = x2;
            r1 = r2;
            x2 = lo + g * (hi - lo);
            r2 = resid(x2);
        }
    }
    let f = 0.5 * (lo + hi);
    let w = 2.0 * std::f64::consts::PI * f;
    let h = harmonic(&s.t_s, &s.alpha_rad, w);
    let amp = (h[1] * h[1] + h[2] * h[2]).sqrt();
    if amp <= 0.0 {
        return None;
    }
    let phase = h[2].atan2(h[1]);
    let v = s.airspeed_m_s.iter().sum::<f64>() / s.len() as f64;
    let k = w * c.reference_length_m / (2.0 * v);
    let tt: Vec<f64> = s.t_s.iter().map(|t| t + phase / w).collect();
    let per =
        s.y.iter()
            .map(|y| {
                let hc = harmonic(&tt, y, w);
                (hc[1] / amp, hc[2] / (amp * k))
            })
            .collect();
    Some((h[0] / D2R, amp / D2R, f, k, per))
}

/// Identifies the quasi-steady model of `coefficients` from the training runs `train`.
pub fn identify(
    c: &Campaign,
    train: &[usize],
    coefficients: &[String],
    grid: &Grid,
) -> QuasiSteadyFit {
    let mut notes = Vec::new();
    let nc = coefficients.len();
    let mut pts: Vec<Vec<(f64, f64)>> = vec![Vec::new(); nc];
    let quasi_static: Vec<usize> = train
        .iter()
        .copied()
        .filter(|&i| matches!(c.runs[i].kind, RunKind::Static | RunKind::Sweep))
        .collect();
    let source: Vec<usize> = if quasi_static.is_empty() {
        notes.push("no static or sweep run among the training runs: the static table is fitted to the dynamic runs' samples (biased by their dynamics)".into());
        train.to_vec()
    } else {
        quasi_static
    };
    for &i in &source {
        let r = &c.runs[i];
        for (j, name) in coefficients.iter().enumerate() {
            if let Some(y) = r.data.coefficients.get(name) {
                pts[j].extend(r.data.alpha_deg.iter().zip(y).map(|(a, v)| (a * D2R, *v)));
            }
        }
    }
    let statics: Vec<Vec<f64>> = pts.iter().map(|p| fit_table(grid, p, 0.01)).collect();

    let mut fpts = Vec::new();
    // (mean_deg, per-coefficient damping)
    let mut damping: Vec<(f64, Vec<f64>)> = Vec::new();
    // The runs' Fourier analyses are independent: done in parallel, used in run order.
    let analysed: Vec<(Series, Harmonics)> = train
        .par_iter()
        .filter(|&&i| c.runs[i].kind == RunKind::Oscillation)
        .filter_map(|&i| {
            let s = series(c, i, coefficients)?;
            let h = fourier(c, &s)?;
            Some((s, h))
        })
        .collect();
    for (s, (mean, amp, f, k, per)) in analysed {
        if amp > SMALL_AMPLITUDE_DEG {
            continue;
        }
        for (j, (inp, out)) in per.iter().enumerate() {
            fpts.push(FourierPoint {
                run: s.id.clone(),
                coefficient: coefficients[j].clone(),
                mean_deg: mean,
                amplitude_deg: amp,
                frequency_hz: f,
                k,
                in_phase_per_rad: *inp,
                out_of_phase: *out,
            });
        }
        damping.push((mean, per.iter().map(|p| p.1).collect()));
    }
    damping.sort_by(|a, b| a.0.total_cmp(&b.0));
    // group by mean angle
    let mut groups: Vec<(f64, Vec<f64>, usize)> = Vec::new();
    for (m, d) in damping {
        match groups.last_mut() {
            Some((gm, gd, n)) if (m - *gm / *n as f64).abs() < 1.5 => {
                *gm += m;
                for (a, b) in gd.iter_mut().zip(&d) {
                    *a += b;
                }
                *n += 1;
            }
            _ => groups.push((m, d, 1)),
        }
    }
    let nodes: Vec<(f64, Vec<f64>)> = groups
        .into_iter()
        .map(|(m, d, n)| {
            (
                m / n as f64 * D2R,
                d.into_iter().map(|v| v / n as f64).collect(),
            )
        })
        .collect();
    if nodes.is_empty() {
        notes.push(
            "no small-amplitude oscillation among the training runs: C_q = 0 (static polar only)"
                .into(),
        );
    }
    let coefs = coefficients
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let c_q = grid
                .nodes
                .iter()
                .map(|&a| interp_nodes(&nodes, j, a))
                .collect();
            CoefficientTables {
                name: name.clone(),
                c_static: statics[j].clone(),
                c_q,
                c_alpha_dot: vec![0.0; grid.len()],
                c_delta: vec![0.0; grid.len()],
            }
        })
        .collect();
    QuasiSteadyFit {
        model: TableModel {
            form: Form::QuasiSteady,
            grid: grid.clone(),
            reference_length_m: c.reference_length_m,
            coefficients: coefs,
            lag: None,
        },
        fourier: fpts,
        notes,
    }
}

/// Linear interpolation through (alpha, value[j]) nodes, constant beyond the ends; 0 without nodes.
fn interp_nodes(nodes: &[(f64, Vec<f64>)], j: usize, a: f64) -> f64 {
    match nodes.len() {
        0 => 0.0,
        1 => nodes[0].1[j],
        n => {
            if a <= nodes[0].0 {
                return nodes[0].1[j];
            }
            if a >= nodes[n - 1].0 {
                return nodes[n - 1].1[j];
            }
            let i = nodes.iter().rposition(|p| p.0 <= a).unwrap_or(0).min(n - 2);
            let w = (a - nodes[i].0) / (nodes[i + 1].0 - nodes[i].0);
            (1.0 - w) * nodes[i].1[j] + w * nodes[i + 1].1[j]
        }
    }
}

//! Where the error sits, and the catalogue's signatures, measured on a model's residuals.
//!
//! The signatures (see docs/diagnosis-report.md): a separation lag grows and saturates with
//! reduced frequency k and vanishes in quasi-static runs; a pure delay gives a phase that grows
//! linearly with k; static hysteresis persists in the slowest runs and in up/down static points;
//! measurement dynamics collapse on f in Hz rather than on k across airspeeds; control and
//! condition effects split the residual by a column or a condition.

use super::baseline::phase_parts;
use super::prep::Series;
use super::split::level_name;
use serde::Serialize;
use std::collections::BTreeMap;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// One oscillation run's residual at its fundamental, with the measured equivalent derivatives.
#[derive(Debug, Clone, Serialize)]
pub struct RunPhase {
    /// Run id.
    pub id: String,
    /// Reduced frequency.
    pub k: f64,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Mean airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Mean angle (deg).
    pub mean_deg: f64,
    /// Amplitude (deg).
    pub amplitude_deg: f64,
    /// Measured in-phase equivalent derivative dC/dalpha (per rad).
    pub c_alpha_equivalent: f64,
    /// Measured out-of-phase equivalent damping C_q (per unit q_hat).
    pub c_q_equivalent: f64,
    /// Residual in phase with alpha, per rad of amplitude.
    pub residual_in_phase: f64,
    /// Residual out of phase with alpha (in phase with q), per rad of amplitude.
    pub residual_out_of_phase: f64,
    /// Residual RMS of the run.
    pub rmse: f64,
}

/// Residual RMS in one alpha band, split by the sign of d(alpha)/dt.
#[derive(Debug, Clone, Serialize)]
pub struct Band {
    /// Band low edge (deg).
    pub alpha_lo_deg: f64,
    /// Band high edge (deg).
    pub alpha_hi_deg: f64,
    /// Mean residual, alpha rising.
    pub mean_rising: f64,
    /// Mean residual, alpha falling.
    pub mean_falling: f64,
    /// RMS residual, alpha rising.
    pub rms_rising: f64,
    /// RMS residual, alpha falling.
    pub rms_falling: f64,
    /// Samples rising / falling.
    pub n_rising: usize,
    /// Samples falling.
    pub n_falling: usize,
}

/// RMS of the residual in a group of runs.
#[derive(Debug, Clone, Serialize)]
pub struct Group {
    /// What the group is.
    pub label: String,
    /// Number of runs.
    pub runs: usize,
    /// Residual RMS (each run weighing the same).
    pub rms: f64,
    /// Mean residual.
    pub mean: f64,
}

/// Everything measured on one model's residuals.
#[derive(Debug, Clone, Serialize, Default)]
pub struct Signatures {
    /// Per-oscillation-run fundamental analysis.
    pub phases: Vec<RunPhase>,
    /// Alpha bands.
    pub bands: Vec<Band>,
    /// Groups by k, f, amplitude, kind, condition level.
    pub groups: Vec<Group>,
    /// Correlation of the residual with each control column's deflection.
    pub control_correlation: BTreeMap<String, f64>,
    /// Spearman correlation of |out-of-phase residual| with k.
    pub spearman_k: f64,
    /// Spearman correlation of |out-of-phase residual| with f (Hz).
    pub spearman_f: f64,
    /// RMS residual of the slowest runs (static, sweeps, slowest third of oscillations).
    pub rms_slow: f64,
    /// RMS residual of the fastest third of the oscillations.
    pub rms_fast: f64,
    /// Mean |rising - falling| residual over bands with both (the up/down split).
    pub up_down_split: f64,
}

fn rank(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|a, b| v[*a].total_cmp(&v[*b]));
    let mut r = vec![0.0; v.len()];
    for (pos, &i) in idx.iter().enumerate() {
        r[i] = pos as f64;
    }
    r
}

/// Spearman rank correlation.
pub fn spearman(a: &[f64], b: &[f64]) -> f64 {
    if a.len() < 3 {
        return f64::NAN;
    }
    let (ra, rb) = (rank(a), rank(b));
    let n = a.len() as f64;
    let ma = ra.iter().sum::<f64>() / n;
    let mb = rb.iter().sum::<f64>() / n;
    let cov: f64 = ra.iter().zip(&rb).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = ra.iter().map(|x| (x - ma) * (x - ma)).sum();
    let vb: f64 = rb.iter().map(|x| (x - mb) * (x - mb)).sum();
    if va > 0.0 && vb > 0.0 {
        cov / (va * vb).sqrt()
    } else {
        f64::NAN
    }
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Measures the signatures on residuals `resid[i]` of `series[i]`.
#[allow(clippy::needless_range_loop)] // parallel arrays indexed together
pub fn measure(series: &[Series], resid: &[Vec<f64>]) -> Signatures {
    let mut sig = Signatures::default();
    let run_rms: Vec<f64> = resid.iter().map(|r| rms(r)).collect();
    let run_mean: Vec<f64> = resid
        .iter()
        .map(|r| r.iter().sum::<f64>() / r.len().max(1) as f64)
        .collect();
    for (i, s) in series.iter().enumerate() {
        if let (Some(k), Some(f)) = (s.motion.k, s.motion.frequency_hz) {
            if let (Some((py, oy, amp, _)), Some((pr, or, _, _))) =
                (phase_parts(s, &s.y), phase_parts(s, &resid[i]))
            {
                sig.phases.push(RunPhase {
                    id: s.id.clone(),
                    k,
                    frequency_hz: f,
                    airspeed_m_s: s.motion.airspeed_m_s,
                    mean_deg: s.motion.mean_deg,
                    amplitude_deg: s.motion.amplitude_deg,
                    c_alpha_equivalent: py / amp,
                    c_q_equivalent: oy / (amp * k),
                    residual_in_phase: pr / amp,
                    residual_out_of_phase: or / amp,
                    rmse: run_rms[i],
                });
            }
        }
    }
    let mags: Vec<f64> = sig
        .phases
        .iter()
        .map(|p| p.residual_out_of_phase.abs())
        .collect();
    let ks: Vec<f64> = sig.phases.iter().map(|p| p.k).collect();
    let fs: Vec<f64> = sig.phases.iter().map(|p| p.frequency_hz).collect();
    sig.spearman_k = spearman(&mags, &ks);
    sig.spearman_f = spearman(&mags, &fs);

    // Alpha bands split by the sign of dalpha/dt (static runs: by the direction of travel).
    let (lo, hi) = series
        .iter()
        .flat_map(|s| s.alpha_rad.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let nb = 10usize;
    let width = (hi - lo).max(1e-6) / nb as f64;
    // Per band: [sum w r, sum w r^2, sum w, count] for rising, then the same for falling.
    let mut acc = vec![[0.0f64; 8]; nb];
    for (i, s) in series.iter().enumerate() {
        let n = s.len();
        for j in 0..n {
            let dir = if s.is_static() {
                // Steady points: the direction of travel through the test order.
                let prv = if j > 0 {
                    s.alpha_rad[j] - s.alpha_rad[j - 1]
                } else {
                    0.0
                };
                let nxt = if j + 1 < n {
                    s.alpha_rad[j + 1] - s.alpha_rad[j]
                } else {
                    0.0
                };
                if prv != 0.0 {
                    prv
                } else {
                    nxt
                }
            } else {
                s.alpha_dot_rad_s[j]
            };
            if dir == 0.0 {
                continue;
            }
            let b = (((s.alpha_rad[j] - lo) / width) as usize).min(nb - 1);
            let o = if dir > 0.0 { 0 } else { 4 };
            let r = resid[i][j];
            let w = 1.0 / n as f64;
            acc[b][o] += w * r;
            acc[b][o + 1] += w * r * r;
            acc[b][o + 2] += w;
            acc[b][o + 3] += 1.0;
        }
    }
    let mut split_sum = 0.0;
    let mut split_n = 0;
    for b in 0..nb {
        let (wr, wf) = (acc[b][2], acc[b][6]);
        let band = Band {
            alpha_lo_deg: (lo + b as f64 * width) / DEG,
            alpha_hi_deg: (lo + (b + 1) as f64 * width) / DEG,
            mean_rising: if wr > 0.0 { acc[b][0] / wr } else { f64::NAN },
            mean_falling: if wf > 0.0 { acc[b][4] / wf } else { f64::NAN },
            rms_rising: if wr > 0.0 {
                (acc[b][1] / wr).sqrt()
            } else {
                f64::NAN
            },
            rms_falling: if wf > 0.0 {
                (acc[b][5] / wf).sqrt()
            } else {
                f64::NAN
            },
            n_rising: acc[b][3] as usize,
            n_falling: acc[b][7] as usize,
        };
        if wr > 0.0 && wf > 0.0 {
            split_sum += (band.mean_rising - band.mean_falling).abs();
            split_n += 1;
        }
        sig.bands.push(band);
    }
    sig.up_down_split = if split_n > 0 {
        split_sum / split_n as f64
    } else {
        0.0
    };

    // Groups.
    let group = |label: String, members: Vec<usize>, sig: &mut Signatures| {
        if members.is_empty() {
            return;
        }
        let r = (members
            .iter()
            .map(|&i| run_rms[i] * run_rms[i])
            .sum::<f64>()
            / members.len() as f64)
            .sqrt();
        let m = members.iter().map(|&i| run_mean[i]).sum::<f64>() / members.len() as f64;
        sig.groups.push(Group {
            label,
            runs: members.len(),
            rms: r,
            mean: m,
        });
    };
    let mut osc: Vec<(f64, usize)> = series
        .iter()
        .enumerate()
        .filter_map(|(i, s)| s.motion.k.map(|k| (k, i)))
        .collect();
    osc.sort_by(|a, b| a.0.total_cmp(&b.0));
    let third = osc.len() / 3;
    let slow: Vec<usize> = series
        .iter()
        .enumerate()
        .filter(|(_, s)| {
            matches!(
                s.kind,
                crate::campaign::RunKind::Static | crate::campaign::RunKind::Sweep
            )
        })
        .map(|(i, _)| i)
        .chain(osc.iter().take(third).map(|x| x.1))
        .collect();
    let fast: Vec<usize> = osc.iter().skip(osc.len() - third).map(|x| x.1).collect();
    let rms_of = |m: &[usize]| {
        (m.iter().map(|&i| run_rms[i] * run_rms[i]).sum::<f64>() / m.len().max(1) as f64).sqrt()
    };
    sig.rms_slow = rms_of(&slow);
    sig.rms_fast = rms_of(&fast);
    if third > 0 {
        let lbl = |a: &[(f64, usize)]| format!("k {:.3}-{:.3}", a[0].0, a[a.len() - 1].0);
        let t1 = &osc[..third];
        let t2 = &osc[third..osc.len() - third];
        let t3 = &osc[osc.len() - third..];
        for t in [t1, t2, t3] {
            if !t.is_empty() {
                group(lbl(t), t.iter().map(|x| x.1).collect(), &mut sig);
            }
        }
        let mut byf: Vec<(f64, usize)> = osc
            .iter()
            .map(|&(_, i)| (series[i].motion.frequency_hz.unwrap_or(0.0), i))
            .collect();
        byf.sort_by(|a, b| a.0.total_cmp(&b.0));
        let n = byf.len();
        for t in [&byf[..third], &byf[third..n - third], &byf[n - third..]] {
            if !t.is_empty() {
                group(
                    format!("f {:.2}-{:.2} Hz", t[0].0, t[t.len() - 1].0),
                    t.iter().map(|x| x.1).collect(),
                    &mut sig,
                );
            }
        }
    }
    for kind in ["static", "sweep", "oscillation", "free"] {
        let m: Vec<usize> = series
            .iter()
            .enumerate()
            .filter(|(_, s)| s.kind.as_str() == kind)
            .map(|(i, _)| i)
            .collect();
        group(format!("kind {kind}"), m, &mut sig);
    }
    let small: Vec<usize> = osc
        .iter()
        .filter(|x| series[x.1].motion.amplitude_deg <= super::baseline::SMALL_AMPLITUDE_DEG)
        .map(|x| x.1)
        .collect();
    let large: Vec<usize> = osc
        .iter()
        .filter(|x| series[x.1].motion.amplitude_deg > super::baseline::SMALL_AMPLITUDE_DEG)
        .map(|x| x.1)
        .collect();
    group(
        format!("amplitude <= {} deg", super::baseline::SMALL_AMPLITUDE_DEG),
        small,
        &mut sig,
    );
    group(
        format!("amplitude > {} deg", super::baseline::SMALL_AMPLITUDE_DEG),
        large,
        &mut sig,
    );
    let mut keys: BTreeMap<String, BTreeMap<String, Vec<usize>>> = BTreeMap::new();
    for (i, s) in series.iter().enumerate() {
        for (k, v) in &s.conditions {
            keys.entry(k.clone())
                .or_default()
                .entry(level_name(v))
                .or_default()
                .push(i);
        }
    }
    for (k, levels) in keys {
        if levels.len() < 2 || levels.len() > 6 {
            continue;
        }
        for (l, m) in levels {
            group(format!("{k} = {l}"), m, &mut sig);
        }
    }
    // Control columns: correlation of residual with deflection over all samples.
    let mut cols: Vec<&String> = series.iter().flat_map(|s| s.controls_rad.keys()).collect();
    cols.sort();
    cols.dedup();
    for c in cols {
        let (mut sx, mut sy, mut sxx, mut syy, mut sxy, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for (i, s) in series.iter().enumerate() {
            let Some(d) = s.controls_rad.get(c) else {
                continue;
            };
            for (x, y) in d.iter().zip(&resid[i]) {
                sx += x;
                sy += y;
                sxx += x * x;
                syy += y * y;
                sxy += x * y;
                n += 1.0;
            }
        }
        let cov = sxy / n - sx / n * sy / n;
        let vx = sxx / n - (sx / n).powi(2);
        let vy = syy / n - (sy / n).powi(2);
        let r = if vx > 0.0 && vy > 0.0 {
            cov / (vx * vy).sqrt()
        } else {
            0.0
        };
        sig.control_correlation.insert(c.clone(), r);
    }
    sig
}

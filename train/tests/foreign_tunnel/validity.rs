//! The draw-validity rule of the foreign tunnel (see the parent module doc): the noise RMS
//! of a campaign and each hidden effect's part of the noiseless truth beyond what
//! quasi-steady tables absorb.

use super::*;

/// What the draw-validity rule measures: the noise RMS of a campaign and, for each hidden
/// effect, the RMS of its part of the noiseless truth.
#[derive(Debug, Clone)]
pub struct Validity {
    /// RMS of the measurement error (white noise and the per-run zero bias; coefficient
    /// units; runs weighted equally).
    pub noise: f64,
    /// (effect, RMS over all runs of its part of the truth beyond what the rest of the truth
    /// with quasi-steady tables of its own carries).
    pub effects: Vec<(String, f64)>,
}

/// The figures of the draw-validity rule (see [`Hidden::draw_valid`]) for `h` on the runs of
/// the campaign that [`write_campaign`] writes for this seed and layout. The runs are the
/// same plans (motions, rates, airspeeds, settings); the samples are taken on each run's
/// nominal clock, without the jitter, which moves these RMS values by far less than the rule
/// resolves.
pub fn validity(
    h: &Hidden,
    names: &[&str],
    seed: u64,
    coefficient: &str,
    layout: Layout,
) -> Validity {
    let all_coefs = coefs(layout);
    let cf = all_coefs
        .iter()
        .find(|c| c.name == coefficient)
        .unwrap_or_else(|| panic!("foreign tunnel: no coefficient {coefficient}"));
    let (_, all) = listed_plans(seed, layout);
    let times: Vec<Vec<f64>> = all
        .iter()
        .map(|p| {
            if p.kind == Kind::Static {
                vec![0.0; p.points.len()]
            } else {
                let n = (p.duration_s * p.rate_hz).round() as usize;
                (0..n).map(|i| i as f64 / p.rate_hz).collect()
            }
        })
        .collect();
    let series = |h: &Hidden| -> Vec<Vec<f64>> {
        all.iter()
            .zip(&times)
            .map(|(p, t)| truth_series(p, h, cf, p.nose, t))
            .collect()
    };
    // (a clean campaign has no effect to measure)
    let full = if names.is_empty() {
        Vec::new()
    } else {
        series(h)
    };
    let n_runs = all.len() as f64;
    let sd: Vec<f64> = all
        .iter()
        .map(|p| noise_of(p.kind).hypot(BIAS_SD) * cf.scale.abs())
        .collect();
    let noise = (sd.iter().map(|v| v * v).sum::<f64>() / n_runs).sqrt();
    // Per effect, per run: mean square of the effect's part less what a quasi-steady
    // correction, through the same delay and balance filter as the rest of the truth,
    // carries of it.
    let parts: Vec<Vec<f64>> = names
        .iter()
        .map(|n| {
            let rest_h = h.without(n);
            let rest = series(&rest_h);
            let d: Vec<Vec<f64>> = full
                .iter()
                .zip(&rest)
                .map(|(a, b)| a.iter().zip(b).map(|(x, y)| x - y).collect())
                .collect();
            let r = quasi_steady_residual(&all, &times, &rest_h, &d);
            r.iter()
                .map(|ri| ri.iter().map(|v| v * v).sum::<f64>() / ri.len() as f64)
                .collect()
        })
        .collect();
    let effects = names
        .iter()
        .zip(&parts)
        .map(|(n, ms)| (n.to_string(), (ms.iter().sum::<f64>() / n_runs).sqrt()))
        .collect();
    Validity { noise, effects }
}

/// `d` (one vector per run of `all`, at `times`) less its least-squares fit by a quasi-steady
/// correction C_st(alpha) + C_q(alpha) q_hat (the diagnosis baseline, Ignatyev & Khrabrov's Eq. 1; in these
/// pitch motions q = alpha_dot, so one damping table stands for both) seen through the
/// measurement chain of `rest` (its delay, then its balance filter, as the truth applies
/// them to everything it measures): both tables piecewise linear in alpha on nodes
/// [`QS_NODE_DEG`] apart, fitted over every sample of every run, each run weighing the same.
/// What is left is the part of an effect that the rest of the truth with quasi-steady tables
/// of its own choosing cannot carry.
fn quasi_steady_residual(
    all: &[Plan],
    times: &[Vec<f64>],
    rest: &Hidden,
    d: &[Vec<f64>],
) -> Vec<Vec<f64>> {
    let delay = rest.delay_s.unwrap_or(0.0);
    // (alpha deg, q_hat) of each sample, as seen at the balance: delayed, and from 0.5 s
    // before the record so that a filter has settled.
    let warm = |p: &Plan| -> usize {
        if p.kind == Kind::Static || rest.balance.is_none() {
            0
        } else {
            (0.5 * p.rate_hz).ceil() as usize
        }
    };
    let reg: Vec<Vec<(f64, f64)>> = all
        .iter()
        .zip(times)
        .map(|(p, t)| {
            if p.kind == Kind::Static {
                return p.points.iter().map(|&a| (a, 0.0)).collect();
            }
            let k = warm(p);
            (0..k + t.len())
                .map(|i| {
                    let ti = (i as f64 - k as f64) / p.rate_hz - delay;
                    let (a, adot) = p.motion.at(ti);
                    (a / DEG, 0.5 * adot * CHORD_M / airspeed_at(p, ti))
                })
                .collect()
        })
        .collect();
    let lo = reg
        .iter()
        .flatten()
        .map(|x| x.0)
        .fold(f64::INFINITY, f64::min);
    let hi = reg
        .iter()
        .flatten()
        .map(|x| x.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let nodes = ((hi - lo) / QS_NODE_DEG).ceil() as usize + 1;
    let m = 2 * nodes;
    let hat = |a: f64| -> [(usize, f64); 2] {
        let u = ((a - lo) / QS_NODE_DEG).clamp(0.0, (nodes - 1) as f64);
        let k = (u.floor() as usize).min(nodes.saturating_sub(2));
        let f = u - k as f64;
        [(k, 1.0 - f), ((k + 1).min(nodes - 1), f)]
    };
    // Each run's design: the columns it touches, each a signal over the run's samples.
    let designs: Vec<Vec<(usize, Vec<f64>)>> = all
        .iter()
        .zip(&reg)
        .zip(d)
        .map(|((p, rg), di)| {
            let mut cols: std::collections::BTreeMap<usize, Vec<f64>> = Default::default();
            for (i, &(a, q)) in rg.iter().enumerate() {
                for (j, w) in hat(a) {
                    cols.entry(j).or_insert_with(|| vec![0.0; rg.len()])[i] += w;
                    cols.entry(nodes + j).or_insert_with(|| vec![0.0; rg.len()])[i] += w * q;
                }
            }
            let k = warm(p);
            cols.into_iter()
                .map(|(j, mut z)| {
                    if let (Some((fnat, zeta)), false) = (rest.balance, p.kind == Kind::Static) {
                        z = second_order_lowpass(&z, 1.0 / p.rate_hz, fnat, zeta);
                    }
                    (j, z[k..k + di.len()].to_vec())
                })
                .collect()
        })
        .collect();
    let mut ata = vec![0.0; m * m];
    let mut atb = vec![0.0; m];
    for (cols, di) in designs.iter().zip(d) {
        let w = 1.0 / di.len() as f64;
        for (ja, za) in cols {
            atb[*ja] += w * za.iter().zip(di).map(|(x, y)| x * y).sum::<f64>();
            for (jb, zb) in cols {
                ata[ja * m + jb] += w * za.iter().zip(zb).map(|(x, y)| x * y).sum::<f64>();
            }
        }
    }
    // A small ridge keeps nodes no sample touches (and damping nodes of static-only angles)
    // at zero.
    let scale = (0..m).map(|i| ata[i * m + i]).fold(0.0, f64::max);
    for i in 0..m {
        ata[i * m + i] += 1e-10 * scale.max(1e-300);
    }
    let theta = cholesky_solve(&mut ata, &atb, m);
    designs
        .iter()
        .zip(d)
        .map(|(cols, di)| {
            let mut r = di.clone();
            for (j, z) in cols {
                for (ri, zi) in r.iter_mut().zip(z) {
                    *ri -= theta[*j] * zi;
                }
            }
            r
        })
        .collect()
}

/// The balance filter y'' + 2 zeta w y' + w^2 y = w^2 u (w = 2 pi `fnat_hz`) over samples `u`
/// `dt_s` apart (u linear between them), from rest at u[0]; RK4 with at least 40 steps a
/// period of the filter.
fn second_order_lowpass(u: &[f64], dt_s: f64, fnat_hz: f64, zeta: f64) -> Vec<f64> {
    let w = TWO_PI * fnat_hz;
    let n_sub = ((dt_s * fnat_hz * 40.0).ceil() as usize).max(1);
    let h = dt_s / n_sub as f64;
    let f = |y: [f64; 2], u: f64| [y[1], w * w * (u - y[0]) - 2.0 * zeta * w * y[1]];
    let mut y = [u[0], 0.0];
    let mut out = Vec::with_capacity(u.len());
    out.push(y[0]);
    for i in 1..u.len() {
        for k in 0..n_sub {
            let ua = u[i - 1] + (u[i] - u[i - 1]) * k as f64 / n_sub as f64;
            let um = u[i - 1] + (u[i] - u[i - 1]) * (k as f64 + 0.5) / n_sub as f64;
            let ub = u[i - 1] + (u[i] - u[i - 1]) * (k as f64 + 1.0) / n_sub as f64;
            let k1 = f(y, ua);
            let k2 = f([y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]], um);
            let k3 = f([y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]], um);
            let k4 = f([y[0] + h * k3[0], y[1] + h * k3[1]], ub);
            y[0] += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
            y[1] += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
        }
        out.push(y[0]);
    }
    out
}

/// Solves the symmetric positive definite system `a x = b` (a, m x m row-major, is
/// overwritten by its Cholesky factor).
fn cholesky_solve(a: &mut [f64], b: &[f64], m: usize) -> Vec<f64> {
    for j in 0..m {
        let mut s = a[j * m + j];
        for k in 0..j {
            s -= a[j * m + k] * a[j * m + k];
        }
        assert!(
            s > 0.0,
            "foreign tunnel: quasi-steady normal equations not definite"
        );
        let l = s.sqrt();
        a[j * m + j] = l;
        for i in j + 1..m {
            let mut t = a[i * m + j];
            for k in 0..j {
                t -= a[i * m + k] * a[j * m + k];
            }
            a[i * m + j] = t / l;
        }
    }
    let mut y = b.to_vec();
    for i in 0..m {
        for k in 0..i {
            y[i] -= a[i * m + k] * y[k];
        }
        y[i] /= a[i * m + i];
    }
    for i in (0..m).rev() {
        for k in i + 1..m {
            y[i] -= a[k * m + i] * y[k];
        }
        y[i] /= a[i * m + i];
    }
    y
}

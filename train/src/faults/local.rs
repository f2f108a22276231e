//! Faults that show in a run's own samples: spikes and clipping, and the robust weight of
//! every sample.
//!
//! **Spike.** A sample is compared with what its neighbours say: the least-squares parabola
//! through the two samples on each side, evaluated at it (the leave-one-out residual r), and
//! the straight-line extrapolation from each side alone (dl, dr). A spike stands out from
//! both sides in the same direction, while its neighbours agree with each other; a step (a
//! stall break between two samples) stands out from one side only, and so is never a spike.
//! Flagged: |r| > [`SPIKE_Z`] sigma_r (sigma_r the robust sd of r over the run, or over the
//! [`LOCAL_WINDOW`] samples on each side where that is larger), r the largest
//! within two samples, and dl, dr of r's sign, each at least half of r and beyond [`SIDE_Z`]
//! times its own noise sd.
//! For Gaussian noise the first test alone fires once in 5e8 samples.
//!
//! **Clipping.** [`MIN_FLAT`] or more consecutive samples exactly at the column's largest
//! (or smallest) value in the run, where the data's resolution cannot explain the repeats:
//! a plateau of L equal readings has probability about p^(L-1) with p = q / (sigma sqrt(2
//! pi)) the chance of one more reading in the same quantum q (the run's smallest step);
//! it is clipping when that is below [`FLAT_P`].

use super::{span_of, trace, weights_mut, where_words, Fault, FaultKind, Handling};
use crate::campaign::{Run, RunKind};

/// Leave-one-out residual beyond this many robust sd: a spike candidate.
pub const SPIKE_Z: f64 = 6.0;
/// Each one-sided deviation beyond this many of its own noise sd, in the same direction.
pub const SIDE_Z: f64 = 3.0;
/// Huber's constant on the isolated deviation (in robust sd of r): within it a sample weighs 1,
/// beyond it c / |z| (so its influence on a fit stays bounded).
pub const HUBER_C: f64 = 3.0;
/// Fewest equal samples of a flat top that can be clipping.
pub const MIN_FLAT: usize = 3;
/// A plateau is clipping when repeats by resolution alone are less likely than this.
pub const FLAT_P: f64 = 1e-4;

/// The run's samples of `col` screened: spikes and clipping flagged and handled, the robust
/// weights set (with [`Handling::Weights`]).
pub fn screen_run(
    r: &mut Run,
    col: &str,
    chord_m: f64,
    handling: Handling,
    elsewhere: &dyn Fn(&Run, usize, f64) -> bool,
    faults: &mut Vec<Fault>,
) {
    let Some(y) = r.data.coefficients.get(col).cloned() else {
        return;
    };
    let n = y.len();
    if n < 7 {
        return;
    }
    let x: Vec<f64> = match &r.data.t_s {
        Some(t) => t.clone(),
        None => (0..n).map(|i| i as f64).collect(),
    };
    let w0: Vec<f64> = r
        .data
        .weights
        .get(col)
        .map_or_else(|| vec![1.0; n], |w| w.sample.clone());
    let known = |i: usize| w0[i] > 0.0;
    let dev = deviations(&x, &y, &known);
    let rs: Vec<f64> = dev.iter().flatten().map(|d| d.r).collect();
    let sigma_r = super::robust_sd(&rs);
    if sigma_r.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return;
    }
    let mut weight = w0.clone();
    let mut fixed = y.clone();
    let t = r.data.t_s.clone();
    let fast: Vec<bool> = (0..n).map(|i| resolves_flow(r, chord_m, i)).collect();
    // spikes
    for i in 0..n {
        let Some(d) = dev[i] else { continue };
        if d.r.abs() <= HUBER_C * sigma_r {
            continue;
        }
        let z = d.r / local_sd(&dev, i).max(sigma_r);
        // A deviation that recurs at the same phase of the motion (another cycle, or another
        // run through the same angle the same way) is the flow's, not the instrument's.
        let isolated = d.isolated()
            && fast[i]
            && !recurs_in_cycles(r, &x, &dev, i, d.r)
            && !elsewhere(r, i, d.r);
        if isolated && z.abs() > HUBER_C {
            weight[i] *= HUBER_C / z.abs();
        }
        let local_max = (i.saturating_sub(2)..(i + 3).min(n))
            .all(|j| dev[j].is_none_or(|e| e.r.abs() <= d.r.abs()));
        if z.abs() > SPIKE_Z && local_max && isolated && d.sides_beyond(SIDE_Z) {
            weight[i] = 0.0;
            fixed[i] = y[i] - d.r;
            faults.push(Fault {
                run: r.id.clone(),
                kind: FaultKind::Spike,
                column: Some(col.to_string()),
                where_: format!(
                    "{}: {col} {:+.4} off its neighbours ({:.0} sd)",
                    where_words(r.kind, t.as_deref(), i, i),
                    d.r,
                    z.abs()
                ),
                action: match handling {
                    Handling::Weights => "left out of every fit and score".into(),
                    Handling::Replace => "replaced by its neighbours' parabola".into(),
                },
                span: span_of(t.as_deref(), i, i),
                size: d.r,
                trace: trace(&x, &y, i, i, 25),
            });
        }
    }
    // clipping: every flat stretch of the run, one fault
    let sd = super::noise_sd(&y);
    let flats = flat_extremes(&y, sd);
    for &(a, b) in &flats {
        for (k, wk) in weight.iter_mut().enumerate().take(b + 1).skip(a) {
            *wk = 0.0;
            if a > 0 && b + 1 < n {
                let f = (k + 1 - a) as f64 / (b + 2 - a) as f64;
                fixed[k] = y[a - 1] + (y[b + 1] - y[a - 1]) * f;
            }
        }
    }
    if let (Some(&(a, b)), Some(&(_, last))) = (flats.first(), flats.last()) {
        let samples: usize = flats.iter().map(|(a, b)| b + 1 - a).sum();
        let first = where_words(r.kind, t.as_deref(), a, b);
        let more = if flats.len() > 1 {
            format!(
                " and {} more stretches, {samples} samples in all",
                flats.len() - 1
            )
        } else {
            String::new()
        };
        faults.push(Fault {
            run: r.id.clone(),
            kind: FaultKind::Clipping,
            column: Some(col.to_string()),
            where_: format!("{first}{more}: {col} flat at {}", y[a]),
            action: match handling {
                Handling::Weights => "the flat stretches left out of every fit and score".into(),
                Handling::Replace => {
                    "the flat stretches replaced by the straight line across each".into()
                }
            },
            span: span_of(t.as_deref(), a, last),
            size: y[a],
            trace: trace(&x, &y, a, b, 25),
        });
    }
    match handling {
        Handling::Weights => weights_mut(&mut r.data, col).sample = weight,
        Handling::Replace => {
            r.data.coefficients.insert(col.to_string(), fixed);
        }
    }
}

/// The shortest half-period of the flow's own unsteadiness, in c / V: behind a stalled
/// section vortices shed at a Strouhal number of about 0.2 on its projected height
/// c sin(alpha) <= c, a period of 5 c / (V sin(alpha)) >= 2.5 c / V; attached-flow lift builds
/// up more slowly still (Wagner).
pub const SHEDDING_HALF_PERIOD: f64 = 1.25;

/// A one-sample excursion can only be the instrument's where every flow event spans two
/// samples or more: the sample interval at most half of [`SHEDDING_HALF_PERIOD`] c / V. Where
/// the sampling is coarser, a flow event can fill one sample (the unaveraged OSU S809 records
/// in deep stall, at 0.9-1.2 c / V), and a lone sample tells nothing. Static points are steady averages: always open to the test (their
/// stall points are told apart by [`recurs_at_angle`]).
fn resolves_flow(r: &Run, chord_m: f64, i: usize) -> bool {
    let Some(t) = r.data.t_s.as_ref().filter(|_| r.kind != RunKind::Static) else {
        return true;
    };
    let n = t.len();
    let dt = 0.5 * (t[(i + 1).min(n - 1)] - t[i.saturating_sub(1)]);
    dt <= 0.5 * SHEDDING_HALF_PERIOD * chord_m / r.data.airspeed_m_s[i]
}

/// A deviation recurs where it is found again with its sign and at least this share of its
/// size (a sharp flow event falls between other samples in another cycle, so part of it).
pub const RECUR_SHARE: f64 = 0.3;

/// Whether the deviation `ri` of sample `i` of an oscillation recurs at the same phase in
/// most of the run's other whole cycles (within one sample of it).
fn recurs_in_cycles(r: &Run, x: &[f64], dev: &[Option<Deviation>], i: usize, ri: f64) -> bool {
    let Some(f) = r
        .frequency_hz
        .filter(|f| *f > 0.0 && r.kind == RunKind::Oscillation)
    else {
        return false;
    };
    let period = 1.0 / f;
    let n = x.len();
    let (mut seen, mut found) = (0, 0);
    for k in 1..64 {
        for tq in [x[i] + k as f64 * period, x[i] - k as f64 * period] {
            if tq < x[0] || tq > x[n - 1] {
                continue;
            }
            let j = x.partition_point(|v| *v < tq).min(n - 1);
            seen += 1;
            let hit = (j.saturating_sub(1)..(j + 2).min(n))
                .filter_map(|m| dev[m])
                .any(|d| d.r * ri.signum() >= RECUR_SHARE * ri.abs());
            if hit {
                found += 1;
            }
        }
    }
    seen > 0 && 2 * found >= seen
}

/// One static point: (alpha deg, rising, deviation r, the run's robust sd of r).
pub type StaticPoint = (f64, bool, f64, f64);

/// What the static runs of a column show at each angle: (alpha deg, rising, deviation r) of
/// every sample with a deviation, per run (for [`recurs_at_angle`]).
pub fn static_deviations(runs: &[Run], col: &str) -> Vec<Option<Vec<StaticPoint>>> {
    runs.iter()
        .map(|r| {
            if r.kind != RunKind::Static {
                return None;
            }
            let y = r.data.coefficients.get(col)?;
            let n = y.len();
            let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
            let a = &r.data.alpha_deg;
            let dev = deviations(&x, y, &|_| true);
            let rs: Vec<f64> = dev.iter().flatten().map(|d| d.r).collect();
            let sigma = super::robust_sd(&rs);
            Some(
                (0..n)
                    .filter_map(|i| {
                        let d = dev[i]?;
                        let rising = a[(i + 1).min(n - 1)] >= a[i.saturating_sub(1)];
                        Some((a[i], rising, d.r, sigma))
                    })
                    .collect(),
            )
        })
        .collect()
}

/// Whether the deviation `ri` at angle `alpha_deg` (travelled `rising`) of static run `me`
/// recurs in another static run that passes within `tol_deg` of that angle the same way, as a
/// deviation of its own (beyond [`SIDE_Z`] robust sd of that run): a point where the flow is
/// bistable (at stall) deviates in the polars whose stall lies there, a fault in one only.
pub fn recurs_at_angle(
    table: &[Option<Vec<StaticPoint>>],
    me: usize,
    alpha_deg: f64,
    rising: bool,
    ri: f64,
    tol_deg: f64,
) -> bool {
    table.iter().enumerate().any(|(j, t)| {
        j != me
            && t.as_ref().is_some_and(|t| {
                t.iter().any(|(a, up, r, sigma)| {
                    *up == rising
                        && (a - alpha_deg).abs() <= tol_deg
                        && r * ri.signum() >= (RECUR_SHARE * ri.abs()).max(SIDE_Z * sigma)
                })
            })
    })
}

/// Samples on each side whose deviations set a sample's local scale.
pub const LOCAL_WINDOW: usize = 16;

/// The robust sd of the deviations r within [`LOCAL_WINDOW`] samples of `i`, `i` itself left
/// out: what the run's own local behaviour is. Where the flow sheds vortices (deep stall,
/// sampled near the shedding frequency) neighbouring samples scatter by much more than the
/// attached-flow noise, and a sample that only shares that scatter is no fault.
fn local_sd(dev: &[Option<Deviation>], i: usize) -> f64 {
    let lo = i.saturating_sub(LOCAL_WINDOW);
    let hi = (i + LOCAL_WINDOW + 1).min(dev.len());
    let r: Vec<f64> = (lo..hi)
        .filter(|&j| j != i)
        .filter_map(|j| dev[j].map(|d| d.r))
        .collect();
    if r.len() < 8 {
        return 0.0;
    }
    super::robust_sd(&r)
}

/// How one sample stands against its neighbours.
#[derive(Debug, Clone, Copy)]
struct Deviation {
    /// y minus the parabola through the two samples on each side.
    r: f64,
    /// y minus the line through the two samples on the left; its noise sd relative to white
    /// noise of sd 1 is sqrt(6) for equal spacing.
    dl: f64,
    /// The same from the right.
    dr: f64,
    /// Noise sd of r relative to white noise of sd 1 (for equal spacing sqrt(1 + 34/36)).
    gain_r: f64,
    /// The run's robust white-noise sd estimate.
    sd: f64,
}

impl Deviation {
    /// The sample stands out from each side alone, in r's direction and by at least half of
    /// r (a spike of height s gives r, dl and dr all about s; a step of height h gives r about
    /// h / 2 but one side about 0).
    fn isolated(&self) -> bool {
        self.dl.signum() == self.r.signum()
            && self.dr.signum() == self.r.signum()
            && self.dl.abs().min(self.dr.abs()) >= 0.5 * self.r.abs()
    }
    fn sides_beyond(&self, z: f64) -> bool {
        let lim = z * 6f64.sqrt() * self.sd;
        self.dl.abs() > lim && self.dr.abs() > lim && self.gain_r > 0.0
    }
}

/// The deviation of every sample with two known samples on each side (`None` elsewhere).
fn deviations(x: &[f64], y: &[f64], known: &dyn Fn(usize) -> bool) -> Vec<Option<Deviation>> {
    let n = y.len();
    let sd = super::noise_sd(y);
    (0..n)
        .map(|i| {
            if i < 2 || i + 2 >= n || !(i - 2..=i + 2).all(known) {
                return None;
            }
            let nb = [i - 2, i - 1, i + 1, i + 2];
            let (p, coef) = parabola_at(x, y, &nb, x[i])?;
            let gain_r = (1.0 + coef.iter().map(|c| c * c).sum::<f64>()).sqrt();
            let line = |a: usize, b: usize| -> f64 {
                y[b] + (y[b] - y[a]) * (x[i] - x[b]) / (x[b] - x[a])
            };
            Some(Deviation {
                r: y[i] - p,
                dl: y[i] - line(i - 2, i - 1),
                dr: y[i] - line(i + 2, i + 1),
                gain_r,
                sd,
            })
        })
        .collect()
}

/// The least-squares parabola through the points `idx`, evaluated at `x0`, and the weight of
/// each point in that value (the value is sum c_j y_j).
fn parabola_at(x: &[f64], y: &[f64], idx: &[usize; 4], x0: f64) -> Option<(f64, [f64; 4])> {
    let u: Vec<f64> = idx.iter().map(|&j| x[j] - x0).collect();
    let a = nalgebra::Matrix4x3::from_fn(|r, c| u[r].powi(c as i32));
    let ata = a.transpose() * a;
    let inv = ata.try_inverse()?;
    // value at u = 0 is the constant term: e0' (A'A)^-1 A' y
    let row = inv.row(0) * a.transpose();
    let coef = [row[0], row[1], row[2], row[3]];
    let v = coef.iter().zip(idx).map(|(c, &j)| c * y[j]).sum();
    Some((v, coef))
}

/// Stretches `(first, last)` of at least [`MIN_FLAT`] equal samples at the run's largest or
/// smallest value that resolution cannot explain (see the module's doc).
fn flat_extremes(y: &[f64], sd: f64) -> Vec<(usize, usize)> {
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let q = y
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    let p = if sd > 0.0 && q.is_finite() {
        (q / (sd * (2.0 * std::f64::consts::PI).sqrt())).min(1.0)
    } else {
        1.0
    };
    let mut out = Vec::new();
    let mut a = 0;
    for i in 1..=y.len() {
        if i < y.len() && y[i] == y[a] {
            continue;
        }
        let len = i - a;
        if (y[a] == hi || y[a] == lo) && len >= MIN_FLAT && p.powi(len as i32 - 1) < FLAT_P {
            out.push((a, i - 1));
        }
        a = i;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::RunData;
    use std::collections::BTreeMap;
    use std::path::PathBuf;

    fn run(y: Vec<f64>) -> Run {
        let n = y.len();
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
        let mut coefficients = BTreeMap::new();
        coefficients.insert("cm".to_string(), y);
        Run {
            id: "r".into(),
            file: PathBuf::from("r.csv"),
            kind: RunKind::Sweep,
            airspeed_m_s: Some(30.0),
            mean_deg: None,
            amplitude_deg: None,
            frequency_hz: None,
            conditions: BTreeMap::new(),
            data: RunData {
                alpha_deg: t.iter().map(|t| t * 10.0).collect(),
                t_s: Some(t),
                airspeed_m_s: vec![30.0; n],
                coefficients,
                ..RunData::default()
            },
        }
    }

    /// The faults of a sweep's cm, screened alone (no other runs), chord 1 m.
    fn screened(r: &mut Run) -> Vec<Fault> {
        let mut f = Vec::new();
        screen_run(r, "cm", 1.0, Handling::Weights, &|_, _, _| false, &mut f);
        f
    }

    /// Deterministic noise of sd about 0.001 (a sum of twelve uniform draws).
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                let mut acc = 0.0;
                for _ in 0..12 {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    acc += (s >> 11) as f64 / (1u64 << 53) as f64;
                }
                (acc - 6.0) * 0.001
            })
            .collect()
    }

    #[test]
    fn spike_is_found_and_a_step_is_not() {
        let n = 400;
        let e = noise(n, 7);
        let mut y: Vec<f64> = (0..n)
            .map(|i| (i as f64 * 0.02).sin() * 0.1 + if i >= 250 { 0.05 } else { 0.0 } + e[i])
            .collect();
        y[100] += 0.05; // 50 sd
        let mut r = run(y);
        let f = screened(&mut r);
        assert_eq!(f.len(), 1, "{f:?}");
        assert_eq!(f[0].kind, FaultKind::Spike);
        assert!(f[0].where_.starts_with("t 1.000 s"), "{}", f[0].where_);
        let w = &r.data.weights["cm"].sample;
        assert_eq!(w[100], 0.0);
        // the 50-sd step at 250 is kept at full weight
        assert!(w[249] == 1.0 && w[250] == 1.0);
    }

    /// A deviation below the detection threshold is no fault but weighs less (Huber), while a
    /// step of the same height keeps its weight.
    #[test]
    fn moderate_deviation_is_down_weighted() {
        let n = 400;
        let e = noise(n, 5);
        let mut y: Vec<f64> = (0..n)
            .map(|i| (i as f64 * 0.02).sin() * 0.1 + e[i])
            .collect();
        y[120] += 0.0075; // about 5 sd of the leave-one-out residual
        let mut r = run(y);
        let f = screened(&mut r);
        assert!(f.is_empty(), "{f:?}");
        let w = &r.data.weights["cm"].sample;
        assert!(w[120] < 0.9 && w[120] > 0.3, "{}", w[120]);
        assert_eq!(w.iter().filter(|v| **v < 1.0).count(), 1);
    }

    #[test]
    fn clean_noise_raises_no_alarm() {
        for seed in 0..20 {
            let y = noise(2000, seed);
            let mut r = run(y);
            let f = screened(&mut r);
            assert!(f.is_empty(), "seed {seed}: {f:?}");
        }
    }

    #[test]
    fn clipping_at_the_top_is_left_out() {
        let n = 300;
        let e = noise(n, 3);
        let y: Vec<f64> = (0..n)
            .map(|i| ((i as f64 * 0.03).sin() * 0.2 + e[i]).min(0.15))
            .collect();
        let mut r = run(y);
        let f = screened(&mut r);
        let clipped: Vec<&Fault> = f.iter().filter(|x| x.kind == FaultKind::Clipping).collect();
        assert!(!clipped.is_empty(), "{f:?}");
        assert!(clipped.iter().all(|x| x.size == 0.15));
        // coarse quantization (steps near the noise) is not clipping
        let y: Vec<f64> = (0..n)
            .map(|i| (((i as f64 * 0.03).sin() * 0.2 + e[i]) * 500.0).round() / 500.0)
            .collect();
        let mut r = run(y);
        let f = screened(&mut r);
        assert!(f.iter().all(|x| x.kind != FaultKind::Clipping), "{f:?}");
    }
}

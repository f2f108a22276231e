//! Runs turned into what the analysis needs: SI angles and rates, reduced rates, the chosen
//! coefficient, and each run's motion measured from its samples (mean, amplitude, frequency,
//! reduced frequency k = 2 pi f c / (2 V)).

use crate::campaign::{Campaign, ConditionValue, Run, RunKind};
use std::collections::BTreeMap;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// One run, ready for simulation and scoring.
#[derive(Debug, Clone)]
pub struct Series {
    /// Run id.
    pub id: String,
    /// Index in the campaign.
    pub index: usize,
    /// Run kind.
    pub kind: RunKind,
    /// Time (s); for static runs the row index (unused by any dynamics).
    pub t_s: Vec<f64>,
    /// Angle of attack (rad).
    pub alpha_rad: Vec<f64>,
    /// d(alpha)/dt (rad/s), central differences of the samples (zero for static runs).
    pub alpha_dot_rad_s: Vec<f64>,
    /// Reduced pitch rate q c / (2 V) (zero for static runs).
    pub q_hat: Vec<f64>,
    /// Airspeed (m/s).
    pub airspeed_m_s: Vec<f64>,
    /// c / V (s): the time unit of the lag constants.
    pub c_over_v_s: Vec<f64>,
    /// Control deflections (rad), by column name (`canard_deg`, ...).
    pub controls_rad: BTreeMap<String, Vec<f64>>,
    /// The measured coefficient.
    pub y: Vec<f64>,
    /// The run's motion, as measured from alpha(t).
    pub motion: Motion,
    /// Run conditions.
    pub conditions: BTreeMap<String, ConditionValue>,
    /// Robust estimate of the measurement noise (standard deviation) of `y`.
    pub noise_sd: f64,
    /// For oscillations whose motion is periodic from the first sample: the run with whole
    /// periods of its own motion prepended (the record's sample grid continued backwards, each
    /// sample taken from the same phase of the record), and how many samples were prepended.
    /// Dynamic states are simulated through that warm-up so that they enter the record in
    /// periodic steady state, as the rig's were, instead of starting from rest. An
    /// oscillation that starts from rest inside the record gets none.
    pub warm: Option<(Box<Series>, usize)>,
    /// Weight of each sample of `y` in fits, in [0, 1] (the data screening's: 0 for a sample
    /// left out of every fit and score, below 1 for a robustly down-weighted one).
    pub w: Vec<f64>,
    /// The run's weight in fits and in the held-out mean (below 1 for a noisy record).
    pub run_w: f64,
    /// Samples that count (weight above 0).
    pub n_kept: usize,
}

/// A run's motion, measured from its samples.
#[derive(Debug, Clone, Copy, Default)]
pub struct Motion {
    /// Mean angle (deg).
    pub mean_deg: f64,
    /// Half of the peak-to-peak range of alpha (deg).
    pub amplitude_deg: f64,
    /// Fundamental frequency (Hz) for oscillations; `None` otherwise.
    pub frequency_hz: Option<f64>,
    /// Reduced frequency at the run's mean airspeed; `None` where no frequency.
    pub k: Option<f64>,
    /// Mean airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Largest |alpha_dot| c / (2 V) in the run: how fast the run is in reduced terms.
    pub max_rate_hat: f64,
}

impl Series {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.y.len()
    }
    /// True when the run has no samples.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }
    /// True for runs whose samples are steady points.
    pub fn is_static(&self) -> bool {
        self.kind == RunKind::Static
    }
    /// Weight of sample `i` in a fit: the run weighs `run_w` in total, shared by its samples
    /// in proportion to their weights.
    pub fn fit_weight(&self, i: usize) -> f64 {
        self.run_w * self.w[i] / self.n_kept.max(1) as f64
    }
    /// Mean squared difference between `y` and `pred` over the samples that count.
    pub fn mse(&self, pred: &[f64]) -> f64 {
        self.y
            .iter()
            .zip(pred)
            .zip(&self.w)
            .filter(|(_, w)| **w > 0.0)
            .map(|((a, b), _)| (a - b) * (a - b))
            .sum::<f64>()
            / self.n_kept.max(1) as f64
    }
}

/// Builds the series of every run for coefficient `coef`.
pub fn prepare(c: &Campaign, coef: &str) -> anyhow::Result<Vec<Series>> {
    let chord = c.reference_length_m;
    anyhow::ensure!(
        chord.is_finite() && chord > 0.0,
        "campaign {}: reference_length_m must be positive, got {chord}",
        c.name
    );
    c.runs
        .iter()
        .enumerate()
        .map(|(i, r)| prepare_run(r, i, coef, chord))
        .collect()
}

fn prepare_run(r: &Run, index: usize, coef: &str, chord: f64) -> anyhow::Result<Series> {
    let d = &r.data;
    let n = d.len();
    anyhow::ensure!(n > 0, "run {}: no samples", r.id);
    let y = d
        .coefficients
        .get(coef)
        .ok_or_else(|| anyhow::anyhow!("run {}: no column {coef}", r.id))?
        .clone();
    anyhow::ensure!(
        y.len() == n,
        "run {}: column {coef} has {} rows, alpha_deg {n}",
        r.id,
        y.len()
    );
    let (w, run_w) = match d.weights.get(coef) {
        Some(sw) => {
            anyhow::ensure!(
                sw.sample.len() == n,
                "run {}: {} sample weights for {n} samples",
                r.id,
                sw.sample.len()
            );
            (sw.sample.clone(), sw.run)
        }
        None => (vec![1.0; n], 1.0),
    };
    anyhow::ensure!(
        w.iter().any(|v| *v > 0.0),
        "run {}: no sample of {coef} is left after the data screening",
        r.id
    );
    // A sample left out keeps a harmless value (the straight line between the nearest kept
    // samples), so that analyses that take every sample (harmonics, signatures) never see it.
    let y = bridge_left_out(&y, &w);
    let is_static = r.kind == RunKind::Static;
    let t_s: Vec<f64> = match (&d.t_s, is_static) {
        (Some(t), false) => t.clone(),
        (None, false) => anyhow::bail!("run {}: a {} run needs t_s", r.id, r.kind.as_str()),
        (_, true) => (0..n).map(|i| i as f64).collect(),
    };
    let alpha_rad: Vec<f64> = d.alpha_deg.iter().map(|a| a * DEG).collect();
    let airspeed_m_s = if d.airspeed_m_s.len() == n {
        d.airspeed_m_s.clone()
    } else {
        vec![r.airspeed_m_s.unwrap_or(f64::NAN); n]
    };
    anyhow::ensure!(
        airspeed_m_s.iter().all(|v| v.is_finite() && *v > 0.0),
        "run {}: airspeed must be positive and finite",
        r.id
    );
    let (alpha_dot_rad_s, q_rad_s) = if is_static {
        (vec![0.0; n], vec![0.0; n])
    } else {
        let ad = central_diff(&t_s, &alpha_rad);
        let q = if d.q_measured && d.q_deg_s.len() == n {
            d.q_deg_s.iter().map(|v| v * DEG).collect()
        } else {
            ad.clone()
        };
        (ad, q)
    };
    let c_over_v_s: Vec<f64> = airspeed_m_s.iter().map(|v| chord / v).collect();
    let q_hat: Vec<f64> = q_rad_s
        .iter()
        .zip(&c_over_v_s)
        .map(|(q, cv)| 0.5 * q * cv)
        .collect();
    let controls_rad = d
        .controls_deg
        .iter()
        .map(|(k, v)| (k.clone(), v.iter().map(|x| x * DEG).collect()))
        .collect();
    let v_mean = airspeed_m_s.iter().sum::<f64>() / n as f64;
    let motion = measure_motion(
        r,
        &t_s,
        &d.alpha_deg,
        v_mean,
        chord,
        &alpha_dot_rad_s,
        &c_over_v_s,
    );
    let noise_sd = if is_static {
        f64::NAN
    } else {
        noise_estimate(&y)
    };
    Ok(Series {
        id: r.id.clone(),
        index,
        kind: r.kind,
        t_s,
        alpha_rad,
        alpha_dot_rad_s,
        q_hat,
        airspeed_m_s,
        c_over_v_s,
        controls_rad,
        y,
        motion,
        conditions: r.conditions.clone(),
        noise_sd,
        warm: None,
        n_kept: w.iter().filter(|v| **v > 0.0).count(),
        w,
        run_w,
    })
    .map(|mut s| {
        s.warm = warm_up(&s);
        s
    })
}

/// `y` with every sample of weight 0 replaced by the straight line between the nearest
/// samples of weight above 0 on each side (the nearest one at an end).
fn bridge_left_out(y: &[f64], w: &[f64]) -> Vec<f64> {
    let kept: Vec<usize> = (0..y.len()).filter(|&i| w[i] > 0.0).collect();
    let mut out = y.to_vec();
    for i in 0..y.len() {
        if w[i] > 0.0 {
            continue;
        }
        let k = kept.partition_point(|&j| j < i);
        out[i] = match (k.checked_sub(1).map(|a| kept[a]), kept.get(k)) {
            (Some(a), Some(&b)) => y[a] + (y[b] - y[a]) * (i - a) as f64 / (b - a) as f64,
            (Some(a), None) => y[a],
            (None, Some(&b)) => y[b],
            (None, None) => y[i],
        };
    }
    out
}

/// Seconds of warm-up wanted before an oscillation record (whole periods, at least one).
const WARM_UP_S: f64 = 0.5;

fn warm_up(s: &Series) -> Option<(Box<Series>, usize)> {
    let f = s.motion.frequency_hz?;
    let n = s.len();
    if n < 2 {
        return None;
    }
    let t0 = s.t_s[0];
    let period = 1.0 / f;
    let span = s.t_s[n - 1] - t0;
    let whole = (span / period).floor();
    if whole < 1.0 {
        return None;
    }
    if !periodic_from_start(s, period) {
        return None;
    }
    let w = (WARM_UP_S / period).ceil().clamp(1.0, whole);
    // The warm-up continues the record's own sample grid backwards (t0 - k dt) and takes each
    // sample from the same phase `whole` periods later, interpolated. Copying the samples of a
    // whole-period shift instead put the seam up to half a sample out of phase whenever a
    // period is not a whole number of samples: on the testbed's 2.4 Hz runs at 250 Hz (104.17
    // samples a period) the lag state entered the record 0.01 off, and fitting that first
    // cycle moved tau2 from 1.01 to 1.34 c/V (lag seed 7; 1.14 with the phase kept).
    let dt = span / (n - 1) as f64;
    if !dt.is_finite() || dt <= 0.0 {
        return None;
    }
    let m = ((w * period / dt).round() as usize).max(1);
    let shift = whole * period;
    let src: Vec<f64> = (0..m)
        .map(|j| (t0 - (m - j) as f64 * dt + shift).clamp(t0, s.t_s[n - 1]))
        .collect();
    let smooth = |v: &Vec<f64>| -> Vec<f64> {
        src.iter()
            .map(|&tq| interp_cubic(&s.t_s, v, tq))
            .chain(v.iter().copied())
            .collect()
    };
    let linear = |v: &Vec<f64>| -> Vec<f64> {
        src.iter()
            .map(|&tq| interp_linear(&s.t_s, v, tq))
            .chain(v.iter().copied())
            .collect()
    };
    let mut e = s.clone();
    e.t_s = (0..m)
        .map(|j| t0 - (m - j) as f64 * dt)
        .chain(s.t_s.iter().copied())
        .collect();
    e.alpha_rad = smooth(&s.alpha_rad);
    e.alpha_dot_rad_s = smooth(&s.alpha_dot_rad_s);
    e.q_hat = smooth(&s.q_hat);
    e.y = smooth(&s.y);
    // the warm-up is simulated through, never fitted or scored
    e.w = std::iter::repeat_n(0.0, m)
        .chain(s.w.iter().copied())
        .collect();
    e.airspeed_m_s = linear(&s.airspeed_m_s);
    e.c_over_v_s = linear(&s.c_over_v_s);
    e.controls_rad = s
        .controls_rad
        .iter()
        .map(|(k, v)| (k.clone(), linear(v)))
        .collect();
    e.warm = None;
    Some((Box::new(e), m))
}

/// Index i with t[i] <= tq < t[i + 1] (clamped to the first and last intervals).
fn interval(t: &[f64], tq: f64) -> usize {
    t.partition_point(|v| *v <= tq).clamp(1, t.len() - 1) - 1
}

/// `v` at `tq`, linear between the samples around it (`t` increasing, two samples or more).
pub fn interp_linear(t: &[f64], v: &[f64], tq: f64) -> f64 {
    let i = interval(t, tq);
    let f = (tq - t[i]) / (t[i + 1] - t[i]);
    v[i] + (v[i + 1] - v[i]) * f
}

/// `v` at `tq`, the cubic through the four samples around it (Lagrange form, any spacing);
/// linear in the first and last intervals. Exact at the samples and for cubics.
pub fn interp_cubic(t: &[f64], v: &[f64], tq: f64) -> f64 {
    let n = t.len();
    let i = interval(t, tq);
    if i == 0 || i + 2 >= n {
        return interp_linear(t, v, tq);
    }
    let idx = [i - 1, i, i + 1, i + 2];
    let mut sum = 0.0;
    for &a in &idx {
        let mut l = 1.0;
        for &b in &idx {
            if a != b {
                l *= (tq - t[b]) / (t[a] - t[b]);
            }
        }
        sum += l * v[a];
    }
    sum
}

/// Whether the motion over the record's first period repeats one period later (to 10 % of
/// the amplitude, RMS): a rig already oscillating when the record began. An oscillation
/// started from rest inside the record (its amplitude still building up) is not, and its
/// states start steady at the first sample, as they were.
fn periodic_from_start(s: &Series, period: f64) -> bool {
    let (t, a) = (&s.t_s, &s.alpha_rad);
    let n = t.len();
    let amp = s.motion.amplitude_deg * DEG;
    if n < 4 || amp <= 0.0 || t[n - 1] - t[0] < 2.0 * period {
        return true;
    }
    let mut j = 0;
    let (mut sum, mut cnt) = (0.0, 0usize);
    for i in 0..n {
        let tt = t[i] + period;
        if t[i] > t[0] + period {
            break;
        }
        while j + 1 < n && t[j + 1] < tt {
            j += 1;
        }
        if j + 1 >= n {
            break;
        }
        let f = (tt - t[j]) / (t[j + 1] - t[j]);
        let later = a[j] * (1.0 - f) + a[j + 1] * f;
        sum += (later - a[i]) * (later - a[i]);
        cnt += 1;
    }
    cnt == 0 || (sum / cnt as f64).sqrt() <= 0.1 * amp
}

/// Central differences (one-sided at the ends).
pub fn central_diff(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![0.0; n];
    }
    (0..n)
        .map(|i| {
            let (a, b) = if i == 0 {
                (0, 1)
            } else if i == n - 1 {
                (n - 2, n - 1)
            } else {
                (i - 1, i + 1)
            };
            (x[b] - x[a]) / (t[b] - t[a])
        })
        .collect()
}

/// Noise standard deviation from second differences: for a smooth signal plus white noise of
/// variance s^2, y[i+1] - 2 y[i] + y[i-1] has variance 6 s^2. The median absolute value is
/// used (MAD / 0.6745) so that the steep parts of a loop do not inflate the estimate much.
pub fn noise_estimate(y: &[f64]) -> f64 {
    crate::faults::noise_sd(y)
}

fn measure_motion(
    r: &Run,
    t: &[f64],
    alpha_deg: &[f64],
    v_mean: f64,
    chord: f64,
    alpha_dot: &[f64],
    c_over_v: &[f64],
) -> Motion {
    let n = alpha_deg.len();
    let mean = alpha_deg.iter().sum::<f64>() / n as f64;
    let (lo, hi) = alpha_deg
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let max_rate_hat = alpha_dot
        .iter()
        .zip(c_over_v)
        .map(|(a, cv)| (0.5 * a * cv).abs())
        .fold(0.0, f64::max);
    let mut m = Motion {
        mean_deg: mean,
        amplitude_deg: 0.5 * (hi - lo),
        frequency_hz: None,
        k: None,
        airspeed_m_s: v_mean,
        max_rate_hat,
    };
    if r.kind == RunKind::Oscillation && n >= 8 {
        let f0 = r
            .frequency_hz
            .filter(|f| *f > 0.0)
            .or_else(|| zero_crossing_frequency(t, alpha_deg, mean));
        if let Some(f0) = f0 {
            let f = refine_frequency(t, alpha_deg, mean, f0);
            m.frequency_hz = Some(f);
            m.k = Some(std::f64::consts::PI * f * chord / v_mean);
        }
    }
    m
}

fn zero_crossing_frequency(t: &[f64], x: &[f64], mean: f64) -> Option<f64> {
    let ups: Vec<f64> = x
        .windows(2)
        .zip(t.windows(2))
        .filter(|(w, _)| w[0] < mean && w[1] >= mean)
        .map(|(w, tt)| tt[0] + (mean - w[0]) / (w[1] - w[0]) * (tt[1] - tt[0]))
        .collect();
    if ups.len() < 2 {
        return None;
    }
    let span = ups[ups.len() - 1] - ups[0];
    (span > 0.0).then(|| (ups.len() - 1) as f64 / span)
}

/// Magnitude of the discrete Fourier sum of `x - mean` at `f`, over the samples' own times.
pub fn fourier_power(t: &[f64], x: &[f64], mean: f64, f: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * f;
    let (mut s, mut c) = (0.0, 0.0);
    for (ti, xi) in t.iter().zip(x) {
        let (sn, cs) = (w * ti).sin_cos();
        s += (xi - mean) * sn;
        c += (xi - mean) * cs;
    }
    s * s + c * c
}

/// Least-squares frequency: minimises the residual of x ~ c0 + a sin(2 pi f t) + b cos(...)
/// over f near `f0` (a periodogram peak is biased for records of a few cycles; this is not).
fn refine_frequency(t: &[f64], x: &[f64], mean: f64, f0: f64) -> f64 {
    let _ = mean;
    let rss = |f: f64| {
        let (c0, a, b) = harmonic_fit(t, x, f);
        let w = 2.0 * std::f64::consts::PI * f;
        t.iter()
            .zip(x)
            .map(|(ti, xi)| {
                let (sn, cs) = (w * ti).sin_cos();
                let e = xi - c0 - a * sn - b * cs;
                e * e
            })
            .sum::<f64>()
    };
    let (f, _) = super::linalg::scan_golden(rss, 0.85 * f0, 1.15 * f0, 61, 40);
    f
}

/// Least-squares fit of x(t) = c0 + a sin(w t) + b cos(w t); returns (c0, a, b).
pub fn harmonic_fit(t: &[f64], x: &[f64], f_hz: f64) -> (f64, f64, f64) {
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let mut ne = super::linalg::Normal::new(3);
    let mut nz = Vec::new();
    for (ti, xi) in t.iter().zip(x) {
        let (s, c) = (w * ti).sin_cos();
        ne.add_row(&[1.0, s, c], *xi, 1.0, &mut nz);
    }
    match ne.solve(1e-12) {
        Some(v) => (v[0], v[1], v[2]),
        None => (0.0, 0.0, 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::{Campaign, Run, RunData};
    use std::path::PathBuf;

    /// A 2.4 Hz, 15 deg pitch oscillation about 20 deg sampled at 250 Hz: 104.17 samples a
    /// period, so no whole-period shift lands on a sample.
    fn oscillation() -> Campaign {
        let (f, rate, n) = (2.4, 250.0, 416);
        let t: Vec<f64> = (0..n).map(|i| i as f64 / rate).collect();
        let a: Vec<f64> = t
            .iter()
            .map(|t| 20.0 + 15.0 * (2.0 * std::f64::consts::PI * f * t).sin())
            .collect();
        let mut coefficients = BTreeMap::new();
        coefficients.insert("cl".to_string(), a.iter().map(|a| 0.1 * a).collect());
        let run = Run {
            id: "osc".into(),
            file: PathBuf::from("osc.csv"),
            kind: RunKind::Oscillation,
            airspeed_m_s: Some(40.0),
            mean_deg: Some(20.0),
            amplitude_deg: Some(15.0),
            frequency_hz: Some(f),
            conditions: BTreeMap::new(),
            data: RunData {
                t_s: Some(t),
                q_deg_s: vec![0.0; n],
                airspeed_m_s: vec![40.0; n],
                alpha_deg: a,
                coefficients,
                ..RunData::default()
            },
        };
        Campaign {
            name: "warm-up".into(),
            description: None,
            reference_length_m: 0.3,
            coefficients: vec!["cl".into()],
            runs: vec![run],
            root: PathBuf::from("."),
            data_hash: String::new(),
        }
    }

    #[test]
    fn the_warm_up_continues_the_motion_without_a_phase_jump() {
        let s = &prepare(&oscillation(), "cl").unwrap()[0];
        let (ext, m) = s.warm.as_ref().unwrap();
        let m = *m;
        // two periods (0.5 s wanted), on the record's own grid continued backwards
        assert_eq!(m, 208);
        assert_eq!(&ext.t_s[m..], &s.t_s[..]);
        assert_eq!(&ext.alpha_rad[m..], &s.alpha_rad[..]);
        let w = 2.0 * std::f64::consts::PI * 2.4;
        for j in 0..m {
            let t = ext.t_s[j];
            assert!((t - (j as f64 - m as f64) / 250.0).abs() < 1e-12);
            let truth = (20.0 + 15.0 * (w * t).sin()) * DEG;
            // a cubic through 250 Hz samples of this motion is good to about 1e-5 deg
            assert!(
                (ext.alpha_rad[j] - truth).abs() < 1e-4 * DEG,
                "sample {j}: {} against {}",
                ext.alpha_rad[j] / DEG,
                truth / DEG
            );
        }
    }

    #[test]
    fn interpolation_is_exact_at_samples_and_for_cubics() {
        let t = [0.0, 0.1, 0.25, 0.3, 0.5, 0.7];
        let v: Vec<f64> = t.iter().map(|x| 1.0 - 2.0 * x + 3.0 * x * x * x).collect();
        for (x, y) in t.iter().zip(&v) {
            assert_eq!(interp_cubic(&t, &v, *x), *y);
            assert_eq!(interp_linear(&t, &v, *x), *y);
        }
        for x in [0.12, 0.27, 0.42] {
            let exact = 1.0 - 2.0 * x + 3.0 * x * x * x;
            assert!((interp_cubic(&t, &v, x) - exact).abs() < 1e-12);
        }
    }
}

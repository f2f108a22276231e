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
    /// periods of its own samples prepended (times shifted back), and how many samples were
    /// prepended. Dynamic states are simulated through that warm-up so that they enter the
    /// record in periodic steady state, as the rig's were, instead of starting from rest. An
    /// oscillation that starts from rest inside the record gets none.
    pub warm: Option<(Box<Series>, usize)>,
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
    })
    .map(|mut s| {
        s.warm = warm_up(&s);
        s
    })
}

/// Seconds of warm-up wanted before an oscillation record (whole periods, at least one).
const WARM_UP_S: f64 = 0.5;

fn warm_up(s: &Series) -> Option<(Box<Series>, usize)> {
    let f = s.motion.frequency_hz?;
    let n = s.len();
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
    // Shift by whole periods, rounded to a sample time so the seam step is a normal one.
    let target = t0 + whole * period;
    let j = s.t_s.partition_point(|v| *v < target).min(n - 1);
    let j = if j > 0 && (s.t_s[j - 1] - target).abs() < (s.t_s[j] - target).abs() {
        j - 1
    } else {
        j
    };
    let shift = s.t_s[j] - t0;
    let from = s.t_s[j] - w * period;
    let pre: Vec<usize> = (0..j).filter(|&i| s.t_s[i] >= from).collect();
    if pre.is_empty() {
        return None;
    }
    let m = pre.len();
    let cat =
        |v: &Vec<f64>| -> Vec<f64> { pre.iter().map(|&i| v[i]).chain(v.iter().copied()).collect() };
    let mut e = s.clone();
    e.t_s = pre
        .iter()
        .map(|&i| s.t_s[i] - shift)
        .chain(s.t_s.iter().copied())
        .collect();
    e.alpha_rad = cat(&s.alpha_rad);
    e.alpha_dot_rad_s = cat(&s.alpha_dot_rad_s);
    e.q_hat = cat(&s.q_hat);
    e.airspeed_m_s = cat(&s.airspeed_m_s);
    e.c_over_v_s = cat(&s.c_over_v_s);
    e.y = cat(&s.y);
    e.controls_rad = s
        .controls_rad
        .iter()
        .map(|(k, v)| (k.clone(), cat(v)))
        .collect();
    e.warm = None;
    // The seam must still go forward in time.
    if e.t_s.windows(2).any(|w| w[1] <= w[0]) {
        return None;
    }
    Some((Box::new(e), m))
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
    if y.len() < 5 {
        return f64::NAN;
    }
    let mut d: Vec<f64> = y
        .windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
        .collect();
    d.sort_by(f64::total_cmp);
    let med = d[d.len() / 2];
    med / 0.6745 / 6f64.sqrt()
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

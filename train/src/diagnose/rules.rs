//! What the data can resolve, and when a timing cause may be named: the physical bounds of
//! the nonlinear parameters and the statistical tests of a cause's own signature. Every rule
//! of this kind lives here, with what it tests.
//!
//! - [`Bounds`]: a balance or sensor filter is resolvable only below the Nyquist frequency of
//!   a run whose motion excites the coefficient up to there; a pure delay only as long as the
//!   runs' phase can pin it down. A fit that ends at a bound is not named.
//! - [`AttachedLag`]: in attached flow a delay or a filter shows as a phase lag of the
//!   coefficient behind alpha that grows with f in Hz, beside the pitch damping and the
//!   circulatory lag, which grow with the reduced frequency k. Fitted to the first harmonics
//!   of the attached-flow oscillations, it tests a timing candidate against the data.
//! - [`speeds_separate`]: whether the dynamic runs span airspeeds, so that f and k do not
//!   move together.
//! - [`static_loop`]: a static hysteresis shows in the static polars that pass its band up
//!   and down; where such polars exist, they decide.
//! - [`unresolved`]: a named effect's parameter that is positive by nature and whose 95 %
//!   interval reaches zero is reported as not resolved by the runs.

use super::linalg::{spd_inverse, Normal};
use super::prep::Series;
use super::structure::{default_initial_branch, Effect};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// Two-sided 95 % point of the standard normal: the level of every test here.
pub const Z_95: f64 = 1.96;

/// Two-sided 95 % points of Student's t for 1..=30 degrees of freedom: the level of a test
/// whose standard error was scaled by an estimated variance.
const T_95: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
    2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
    2.052, 2.048, 2.045, 2.042,
];

/// Two-sided 95 % point of Student's t with `dof` degrees of freedom (the normal's beyond 30,
/// with the first-order correction).
pub fn t_95(dof: usize) -> f64 {
    match dof {
        0 => f64::INFINITY,
        1..=30 => T_95[dof - 1],
        _ => Z_95 + (Z_95.powi(3) + Z_95) / (4.0 * dof as f64),
    }
}

/// Family-wise false-alarm probability of the harmonic and band detections of one run
/// (Bonferroni over the harmonics or bands tested).
const DETECTION_ALPHA: f64 = 1e-3;

/// Separation state x0 above which a run counts as attached flow throughout.
const ATTACHED_X0: f64 = 0.95;

/// Two airspeeds are distinct when they differ by more than this factor: below it a lag that
/// scales with c/V moves by less than the scatter of one nominal setting.
const DISTINCT_SPEED_RATIO: f64 = 1.1;

/// The resolvable range of the timing effects' nonlinear parameters.
#[derive(Debug, Clone)]
pub struct Bounds {
    /// Highest pole frequency (Hz) of a filter that a run resolves: over the runs, the largest
    /// of each run's stricter limit (its Nyquist frequency, the top of the band its motion
    /// excites in the coefficient).
    pub filter_max_hz: f64,
    /// Longest delay (s) the runs pin down.
    pub delay_max_s: f64,
    /// The run that sets `filter_max_hz`: (id, Nyquist Hz, excited top Hz, harmonics).
    pub filter_run: Option<(String, f64, f64, usize)>,
}

impl Default for Bounds {
    /// No bound (for fits outside a diagnosis).
    fn default() -> Self {
        Bounds {
            filter_max_hz: f64::INFINITY,
            delay_max_s: f64::INFINITY,
            filter_run: None,
        }
    }
}

/// The pole rate (Hz) a filter's bound is checked on: above critical damping the fast real
/// pole omega_n (zeta + sqrt(zeta^2 - 1)) (an overdamped filter is a slow first-order lag and
/// a fast pole, and only a fast pole within the data makes it a second-order filter); below
/// it the poles' decay rate zeta omega_n. That is lenient for a lightly damped mode, whose
/// resonance at about omega_n may sit above the bound: bounding omega_n itself there is
/// stricter, but then a 13 Hz, damping 0.35 balance on a 100 Hz rig that excites up to about
/// 15 Hz is barred and a delay, not barred, is named in its place (foreign tunnel,
/// `measurement_dynamics_100hz_slow_rig_seed_21`); a barred filter whose phase a delay
/// carries should leave the two ambiguous, which the rules do not do yet.
pub fn fast_pole_hz(natural_frequency_hz: f64, damping_ratio: f64) -> f64 {
    let z = damping_ratio.abs();
    natural_frequency_hz * (z + (z * z - 1.0).max(0.0).sqrt())
}

impl Bounds {
    /// The bounds of `runs` (dynamic runs only; static runs resolve no timing).
    ///
    /// The filter: a run resolves a pole only below its Nyquist frequency (from its median
    /// sampling interval) and within the band its motion excites in the measured
    /// coefficient. For an oscillation that band is its fundamental times the highest harmonic
    /// whose amplitude is detected above the record's residual noise (a Wald test of each
    /// harmonic's sine and cosine, family-wise level [`DETECTION_ALPHA`] over the harmonics
    /// tested); for another dynamic run (sweep, steps, chirp) the highest frequency band of
    /// its Hann-windowed periodogram detected above the white-noise level of its noise
    /// estimate (same level over the bands). The bound is the largest such limit over the
    /// runs: a filter beyond it is outside every run's reach.
    ///
    /// The delay: a sinusoid's response cannot tell a delay from one a period longer, and the
    /// loop of a nonlinear response flips after half a period, so the slowest oscillation
    /// (the longest unambiguous range) pins a delay down up to half its period; a record
    /// shorter than twice the delay holds less response than delay. The bound is the smaller
    /// of half the slowest fundamental period and half the shortest dynamic record.
    pub fn of(series: &[Series], runs: &[usize]) -> Bounds {
        let mut b = Bounds {
            filter_max_hz: 0.0,
            delay_max_s: f64::INFINITY,
            filter_run: None,
        };
        let mut f_slowest = f64::INFINITY;
        let mut any = false;
        for &i in runs {
            let s = &series[i];
            if s.is_static() || s.len() < 8 {
                continue;
            }
            let Some(dt) = median_step(&s.t_s) else {
                continue;
            };
            any = true;
            let nyquist = 0.5 / dt;
            let duration = s.t_s[s.len() - 1] - s.t_s[0];
            b.delay_max_s = b.delay_max_s.min(0.5 * duration);
            let (top, harmonics) = match s.motion.frequency_hz {
                Some(f0) if f0 > 0.0 => {
                    f_slowest = f_slowest.min(f0);
                    let n = highest_harmonic(s, f0, nyquist);
                    (n as f64 * f0, n)
                }
                _ => (highest_band_hz(s, dt), 0),
            };
            let reach = top.min(nyquist);
            if reach > b.filter_max_hz {
                b.filter_max_hz = reach;
                b.filter_run = Some((s.id.clone(), nyquist, top, harmonics));
            }
        }
        if !any {
            return Bounds::default();
        }
        if f_slowest.is_finite() {
            b.delay_max_s = b.delay_max_s.min(0.5 / f_slowest);
        }
        b
    }

    /// `e` with its timing parameters moved inside the bounds (a filter's natural frequency
    /// lowered until its fastest pole sits at the bound, a delay shortened to the bound);
    /// other effects unchanged. Searches see the bounded effect, so a fit cannot leave them.
    pub fn clamp(&self, e: Effect) -> Effect {
        match e {
            Effect::MeasurementDynamics {
                natural_frequency_hz,
                damping_ratio,
            } => {
                let g = fast_pole_hz(1.0, damping_ratio);
                Effect::MeasurementDynamics {
                    natural_frequency_hz: natural_frequency_hz.min(self.filter_max_hz / g),
                    damping_ratio,
                }
            }
            Effect::TimeDelay { delay_s } => Effect::TimeDelay {
                delay_s: delay_s.min(self.delay_max_s),
            },
            other => other,
        }
    }

    /// Why `e` (with standard errors `se`, as [`Effect::nonlinear`]) is not resolved by the
    /// data, or `None` when it is: its estimate sits at its bound, or the bound lies within
    /// [`Z_95`] standard errors of it (the data do not place it below the bound).
    pub fn violation(&self, e: &Effect, se: &[f64]) -> Option<String> {
        match e {
            Effect::MeasurementDynamics {
                natural_frequency_hz,
                damping_ratio,
            } => {
                let g = fast_pole_hz(1.0, *damping_ratio);
                let pole = natural_frequency_hz * g;
                let se_pole = se.first().copied().unwrap_or(f64::NAN) * g;
                let at = pole >= self.filter_max_hz * (1.0 - 1e-6)
                    || (se_pole.is_finite() && pole + Z_95 * se_pole >= self.filter_max_hz);
                at.then(|| {
                    let by = match &self.filter_run {
                        Some((id, nyq, top, n)) if *n > 0 => format!(
                            " (the most any run resolves: run {id}, Nyquist {nyq:.1} Hz, {n} harmonics of its fundamental detected, up to {top:.1} Hz)"
                        ),
                        Some((id, nyq, top, _)) => format!(
                            " (the most any run resolves: run {id}, Nyquist {nyq:.1} Hz, excited band up to {top:.1} Hz)"
                        ),
                        None => String::new(),
                    };
                    format!(
                        "its fastest pole, {pole:.1} Hz (natural frequency {natural_frequency_hz:.1} Hz, damping {damping_ratio:.2}), is not resolved below the bound of {:.1} Hz{by}",
                        self.filter_max_hz
                    )
                })
            }
            Effect::TimeDelay { delay_s } => {
                let s = se.first().copied().unwrap_or(f64::NAN);
                let at = *delay_s >= self.delay_max_s * (1.0 - 1e-3)
                    || (s.is_finite() && delay_s + Z_95 * s >= self.delay_max_s);
                at.then(|| {
                    format!(
                        "the delay, {:.1} ms, is not resolved below the {:.1} ms that half the slowest oscillation's period and half the shortest record pin down",
                        delay_s * 1e3,
                        self.delay_max_s * 1e3
                    )
                })
            }
            _ => None,
        }
    }
}

fn median_step(t: &[f64]) -> Option<f64> {
    let mut d: Vec<f64> = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|v| *v > 0.0)
        .collect();
    if d.is_empty() {
        return None;
    }
    d.sort_by(f64::total_cmp);
    Some(d[d.len() / 2])
}

/// Upper tail of the standard normal (Abramowitz and Stegun 26.2.17, error below 7.5e-8).
fn normal_tail(z: f64) -> f64 {
    if z < 0.0 {
        return 1.0 - normal_tail(-z);
    }
    let t = 1.0 / (1.0 + 0.231_641_9 * z);
    let poly = t
        * (0.319_381_530
            + t * (-0.356_563_782
                + t * (1.781_477_937 + t * (-1.821_255_978 + t * 1.330_274_429))));
    (-0.5 * z * z).exp() / (TWO_PI.sqrt()) * poly
}

/// The z with upper tail probability `p` (bisection on [`normal_tail`]).
fn normal_quantile_upper(p: f64) -> f64 {
    let (mut lo, mut hi) = (-10.0, 40.0);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if normal_tail(m) > p {
            lo = m;
        } else {
            hi = m;
        }
    }
    0.5 * (lo + hi)
}

/// Upper `p` point of chi-square with `nu` degrees of freedom (Wilson-Hilferty).
fn chi2_upper(nu: f64, p: f64) -> f64 {
    let z = normal_quantile_upper(p);
    let a = 2.0 / (9.0 * nu);
    nu * (1.0 - a + z * a.sqrt()).powi(3).max(0.0)
}

/// Least squares of `y` on harmonics 1..=n of `f0` and a constant over the record: the
/// sine/cosine coefficients, their covariance blocks and the residual variance.
struct HarmonicFit {
    /// (cos, sin) coefficient of each harmonic 1..=n.
    coef: Vec<(f64, f64)>,
    /// 2 x 2 covariance (cc, cs, ss) of each harmonic's pair.
    cov: Vec<(f64, f64, f64)>,
    /// Residual variance.
    var: f64,
}

fn harmonic_fit(t: &[f64], y: &[f64], f0: f64, n: usize) -> Option<HarmonicFit> {
    let p = 2 * n + 1;
    if y.len() <= p + 2 {
        return None;
    }
    let w = TWO_PI * f0;
    let t0 = t[0];
    let mut m = Normal::new(p);
    let mut row = vec![0.0; p];
    let mut nz = Vec::new();
    let fill = |ti: f64, row: &mut [f64]| {
        row[0] = 1.0;
        for h in 1..=n {
            let (s, c) = (w * h as f64 * (ti - t0)).sin_cos();
            row[2 * h - 1] = c;
            row[2 * h] = s;
        }
    };
    for (&ti, &yi) in t.iter().zip(y) {
        fill(ti, &mut row);
        m.add_row(&row, yi, 1.0, &mut nz);
    }
    let theta = m.solve(1e-12)?;
    let mut rss = 0.0;
    for (&ti, &yi) in t.iter().zip(y) {
        fill(ti, &mut row);
        let r = yi - row.iter().zip(&theta).map(|(a, b)| a * b).sum::<f64>();
        rss += r * r;
    }
    let var = rss / (y.len() - p) as f64;
    let inv = spd_inverse(&m.ata, p)?;
    let coef = (1..=n).map(|h| (theta[2 * h - 1], theta[2 * h])).collect();
    let cov = (1..=n)
        .map(|h| {
            let (a, b) = (2 * h - 1, 2 * h);
            (
                var * inv[a * p + a],
                var * inv[a * p + b],
                var * inv[b * p + b],
            )
        })
        .collect();
    Some(HarmonicFit { coef, cov, var })
}

/// Highest harmonic of `f0` detected in the run's coefficient (0 when none): each harmonic
/// below the Nyquist frequency (at most 40, and no more than a quarter of the samples allow)
/// is tested by the Wald statistic of its (cos, sin) pair, chi-square with 2 degrees of
/// freedom under no signal, at family-wise level [`DETECTION_ALPHA`].
fn highest_harmonic(s: &Series, f0: f64, nyquist_hz: f64) -> usize {
    let by_nyquist = ((nyquist_hz / f0).ceil() as usize).saturating_sub(1);
    let n = by_nyquist.min(40).min(s.len() / 8).max(1);
    let Some(fit) = harmonic_fit(&s.t_s, &s.y, f0, n) else {
        return 0;
    };
    // chi-square(2) upper tail is exp(-x/2).
    let crit = -2.0 * (DETECTION_ALPHA / n as f64).ln();
    let mut top = 0;
    for (h, ((c, sn), (vcc, vcs, vss))) in fit.coef.iter().zip(&fit.cov).enumerate() {
        let det = vcc * vss - vcs * vcs;
        if det <= 0.0 {
            continue;
        }
        let wald = (c * c * vss - 2.0 * c * sn * vcs + sn * sn * vcc) / det;
        if wald > crit {
            top = h + 1;
        }
    }
    top
}

/// Top (Hz) of the band a non-periodic run excites: the centre of the highest band of 8
/// periodogram bins (Hann window, linear trend removed) whose mean power exceeds the
/// white-noise level of the run's noise estimate at family-wise level [`DETECTION_ALPHA`]
/// (chi-square with 8 degrees of freedom, half the nominal 16 for the window's correlation
/// of neighbouring bins). Zero when no band is detected or the noise is unknown.
fn highest_band_hz(s: &Series, dt: f64) -> f64 {
    let n = s.len();
    let sigma2 = s.noise_sd * s.noise_sd;
    if sigma2.is_nan() || sigma2 <= 0.0 || n < 32 {
        return 0.0;
    }
    // Linear trend off.
    let tm = (n - 1) as f64 / 2.0;
    let ym = s.y.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, y) in s.y.iter().enumerate() {
        let x = i as f64 - tm;
        sxy += x * (y - ym);
        sxx += x * x;
    }
    let slope = sxy / sxx.max(1e-300);
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (TWO_PI * i as f64 / (n - 1) as f64).cos())
        .collect();
    let w2: f64 = w.iter().map(|v| v * v).sum();
    let z: Vec<f64> = (0..n)
        .map(|i| w[i] * (s.y[i] - ym - slope * (i as f64 - tm)))
        .collect();
    const BAND: usize = 8;
    let bins = n / 2;
    let bands = bins / BAND;
    if bands < 2 {
        return 0.0;
    }
    let crit = chi2_upper(BAND as f64, DETECTION_ALPHA / bands as f64) / BAND as f64;
    let mut top = 0.0;
    // The lowest band holds the trend's leakage; it says nothing about the band's top.
    for b in 1..bands {
        let mut p = 0.0;
        for j in b * BAND..(b + 1) * BAND {
            let wj = TWO_PI * j as f64 / n as f64;
            let (mut re, mut im) = (0.0, 0.0);
            for (i, v) in z.iter().enumerate() {
                let (sn, c) = (wj * i as f64).sin_cos();
                re += v * c;
                im -= v * sn;
            }
            p += (re * re + im * im) / w2;
        }
        if p / BAND as f64 > crit * sigma2 {
            top = (b as f64 + 0.5) * BAND as f64 / (n as f64 * dt);
        }
    }
    top
}

/// Whether the dynamic runs of `runs` span airspeeds (two mean airspeeds more than
/// [`DISTINCT_SPEED_RATIO`] apart), so that a lag that scales with k (c/V) and one that scales
/// with f in Hz differ between runs.
pub fn speeds_separate(series: &[Series], runs: &[usize]) -> bool {
    let v: Vec<f64> = runs
        .iter()
        .map(|&i| &series[i])
        .filter(|s| !s.is_static() && s.motion.airspeed_m_s > 0.0)
        .map(|s| s.motion.airspeed_m_s)
        .collect();
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(0.0, f64::max);
    lo.is_finite() && hi > DISTINCT_SPEED_RATIO * lo
}

/// One attached-flow oscillation's first harmonic.
#[derive(Debug, Clone)]
pub struct AttachedRun {
    /// Run id.
    pub id: String,
    /// Fundamental (Hz).
    pub f_hz: f64,
    /// Reduced frequency.
    pub k: f64,
    /// Mean alpha (deg).
    pub mean_deg: f64,
    /// First harmonic of the coefficient over that of alpha (re, im).
    pub h: (f64, f64),
    /// Standard error of each component of `h`.
    pub se: f64,
}

/// The attached-flow phase test's estimate: the delay-like part of the attached-flow lag.
#[derive(Debug, Clone)]
pub struct AttachedLag {
    /// The attached-flow runs used.
    pub runs: Vec<AttachedRun>,
    /// Estimated lag that scales with f in Hz (s).
    pub delay_s: f64,
    /// Its standard error (s), inflated by the misfit (reduced chi-square) when above one;
    /// infinite when the runs cannot separate it from a lag that scales with k.
    pub se_s: f64,
    /// Reduced chi-square of the fit at the estimate.
    pub reduced_chi2: f64,
    /// Its degrees of freedom.
    pub dof: usize,
    /// Highest alpha (deg) a run may reach to count as attached flow.
    pub alpha_attached_deg: f64,
}

/// What the attached-flow test says of a timing candidate.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// The attached-flow runs show the candidate's lag.
    Shown(String),
    /// The attached-flow runs rule the candidate out.
    RuledOut(String),
    /// The attached-flow runs cannot tell the candidate's lag from none (no such runs, all at
    /// one reduced-frequency-to-frequency ratio, or too noisy).
    Uninformative(String),
}

/// Highest alpha (rad) of attached flow: where a separation state's x0 (of `lag`, a separation
/// lag or a second-order stall) falls to [`ATTACHED_X0`]. `None` without one.
pub fn attached_limit_rad(lag: Option<&Effect>) -> Option<f64> {
    let (a_s, w, cubic) = match lag? {
        Effect::SeparationLag {
            alpha_star_rad,
            width_rad,
            x0_cubic,
            ..
        } => (*alpha_star_rad, *width_rad, *x0_cubic),
        Effect::SecondOrderStall {
            alpha_star_rad,
            width_rad,
            ..
        } => (*alpha_star_rad, *width_rad, 0.0),
        _ => return None,
    };
    // Logistic in u + k u^3 = -ln(1/x0 - 1): solve for u (monotone) by bisection.
    let target = -(1.0 / ATTACHED_X0 - 1.0).ln();
    let (mut lo, mut hi) = (-100.0, 0.0);
    for _ in 0..100 {
        let m = 0.5 * (lo + hi);
        let z = m + cubic.max(0.0) * m * m * m;
        // x0 = 1/(1+exp(z)) >= 0.95 <=> z <= -target
        if z > -target {
            hi = m;
        } else {
            lo = m;
        }
    }
    Some(a_s + lo * w.abs())
}

impl AttachedLag {
    /// Fits the first harmonics of the attached-flow oscillations of `runs` (every sample
    /// below `alpha_attached_rad`).
    ///
    /// Model: H = Y1 / A1 = exp(-i omega d) L, where L = a0 + a1 dm + e (C(k) - 1) + c k^2 +
    /// i k (b0 + b1 dm) is the attached-flow linear response at the run's mean angle (offset dm
    /// from the runs' average): slope, a circulation lag of Theodorsen's shape C(k)
    /// ([`theodorsen_jones`]) of free size e (none in a quasi-steady truth, most of the slope
    /// in a measured one), the apparent-mass term and pitch damping, every part a function of
    /// k alone; d is the part of the lag that scales with f in Hz (a delay's or a filter's).
    /// Weighted least squares (weights 1/se^2 of each run's harmonic), linear in the
    /// coefficients for fixed d, profiled over d. The mean-angle terms enter when the means
    /// spread over a degree, the circulation-lag and k^2 terms with three distinct k.
    ///
    /// What it tests: d's standard error is the profile curvature's, inflated by the reduced
    /// chi-square when the model misfits; a campaign whose attached runs all share one V (f
    /// proportional to k) leaves d unresolved against the damping (a large error).
    pub fn fit(
        series: &[Series],
        runs: &[usize],
        alpha_attached_rad: f64,
        d_span_s: f64,
    ) -> Option<AttachedLag> {
        let mut att = Vec::new();
        for &i in runs {
            let s = &series[i];
            let Some(f0) = s.motion.frequency_hz else {
                continue;
            };
            if s.is_static()
                || f0 <= 0.0
                || s.alpha_rad.iter().any(|a| *a > alpha_attached_rad)
                || s.motion.amplitude_deg < 0.5
            {
                continue;
            }
            let (Some(fy), Some(fa)) = (
                harmonic_fit(&s.t_s, &s.y, f0, 3),
                harmonic_fit(&s.t_s, &s.alpha_rad, f0, 3),
            ) else {
                continue;
            };
            // Complex amplitudes with exp(+i w t): c cos + s sin = Re((c - i s) e^{iwt}).
            let (yc, ys) = fy.coef[0];
            let (ac, as_) = fa.coef[0];
            let (yr, yi) = (yc, -ys);
            let (ar, ai) = (ac, -as_);
            let a2 = ar * ar + ai * ai;
            if a2 <= 0.0 {
                continue;
            }
            let h = ((yr * ar + yi * ai) / a2, (yi * ar - yr * ai) / a2);
            let (vcc, _, vss) = fy.cov[0];
            let se = (0.5 * (vcc + vss) / a2).sqrt();
            let k = s.motion.k.unwrap_or(f64::NAN);
            if !(se.is_finite() && se > 0.0 && k.is_finite()) {
                continue;
            }
            att.push(AttachedRun {
                id: s.id.clone(),
                f_hz: f0,
                k,
                mean_deg: s.motion.mean_deg,
                h,
                se,
            });
            let _ = fy.var;
        }
        if att.len() < 2 {
            return None;
        }
        let mean_m = att.iter().map(|r| r.mean_deg).sum::<f64>() / att.len() as f64;
        let sd_m = (att
            .iter()
            .map(|r| (r.mean_deg - mean_m).powi(2))
            .sum::<f64>()
            / att.len() as f64)
            .sqrt();
        let with_mean = sd_m > 1.0;
        let mut ks: Vec<f64> = att.iter().map(|r| r.k).collect();
        ks.sort_by(f64::total_cmp);
        let distinct_k = ks.windows(2).filter(|w| w[1] > 1.05 * w[0]).count() + 1;
        // The k^2 and circulation-lag shapes need three k to stand apart from slope and damping.
        let with_k_shape = distinct_k >= 3;
        let p = 2 + 2 * with_mean as usize + 2 * with_k_shape as usize;
        let dof = 2 * att.len() as isize - p as isize - 1;
        if dof <= 0 {
            return None;
        }
        let chi2 = |d: f64| -> f64 {
            let mut m = Normal::new(p);
            let mut nz = Vec::new();
            let mut rows = Vec::new();
            for r in &att {
                let ph = TWO_PI * r.f_hz * d;
                let (c, sn) = (ph.cos(), ph.sin());
                // Z = H exp(+i w d)
                let zr = r.h.0 * c - r.h.1 * sn;
                let zi = r.h.0 * sn + r.h.1 * c;
                let dm = (r.mean_deg - mean_m) * DEG;
                let mut re = vec![0.0; p];
                let mut im = vec![0.0; p];
                re[0] = 1.0;
                im[1] = r.k;
                let mut j = 2;
                if with_mean {
                    re[j] = dm;
                    im[j + 1] = r.k * dm;
                    j += 2;
                }
                if with_k_shape {
                    let (cr, ci) = theodorsen_jones(r.k);
                    re[j] = cr - 1.0;
                    im[j] = ci;
                    re[j + 1] = r.k * r.k;
                }
                let w = 1.0 / (r.se * r.se);
                m.add_row(&re, zr, w, &mut nz);
                m.add_row(&im, zi, w, &mut nz);
                rows.push((re, zr, w));
                rows.push((im, zi, w));
            }
            let Some(theta) = m.solve(1e-12) else {
                return f64::INFINITY;
            };
            rows.iter()
                .map(|(a, b, w)| {
                    let r = b - a.iter().zip(&theta).map(|(x, y)| x * y).sum::<f64>();
                    w * r * r
                })
                .sum()
        };
        // Profile over d: a fine scan (the profile can have a wrap minimum per fastest
        // period), then golden refinement around the best node.
        let n = 401;
        let lo = -d_span_s;
        let step = 2.0 * d_span_s / (n - 1) as f64;
        let vals: Vec<f64> = (0..n).map(|i| chi2(lo + step * i as f64)).collect();
        let (ib, _) = vals.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1))?;
        let (d_hat, c_min) = super::linalg::scan_golden(
            chi2,
            lo + step * (ib as f64 - 1.0),
            lo + step * (ib as f64 + 1.0),
            5,
            40,
        );
        if !c_min.is_finite() {
            return None;
        }
        let h = (0.05 * d_span_s).max(1e-6);
        let curv = (chi2(d_hat + h) + chi2(d_hat - h) - 2.0 * c_min) / (h * h);
        let red = c_min / dof as f64;
        let se = if curv > 0.0 {
            (2.0 / curv).sqrt() * red.max(1.0).sqrt()
        } else {
            f64::INFINITY
        };
        Some(AttachedLag {
            runs: att,
            delay_s: d_hat,
            se_s: se,
            reduced_chi2: red,
            dof: dof as usize,
            alpha_attached_deg: alpha_attached_rad / DEG,
        })
    }

    /// The lag that scales with f in Hz which timing effect `e` (standard errors `se`) puts
    /// into these runs, with its standard error: a delay's own value; a filter's phase over
    /// omega, averaged over the runs with the weights their phases carry (|H|^2 / se^2).
    pub fn implied(&self, e: &Effect, se: &[f64]) -> Option<(f64, f64)> {
        match e {
            Effect::TimeDelay { delay_s } => Some((*delay_s, se.first().copied().unwrap_or(0.0))),
            Effect::MeasurementDynamics {
                natural_frequency_hz,
                damping_ratio,
            } => {
                let (mut num, mut den) = (0.0, 0.0);
                for r in &self.runs {
                    let x = r.f_hz / natural_frequency_hz;
                    let phase = (2.0 * damping_ratio * x).atan2(1.0 - x * x);
                    let w = (r.h.0 * r.h.0 + r.h.1 * r.h.1) / (r.se * r.se);
                    let om = TWO_PI * r.f_hz;
                    num += w * phase * om;
                    den += w * om * om;
                }
                if den <= 0.0 {
                    return None;
                }
                let d = num / den;
                // Low-frequency group delay 2 zeta / omega_n: its relative error.
                let rel = (se.first().copied().unwrap_or(0.0) / natural_frequency_hz)
                    .hypot(se.get(1).copied().unwrap_or(0.0) / damping_ratio);
                Some((d, (d * rel).abs()))
            }
            _ => None,
        }
    }

    /// The test of timing candidate `e`: with d the estimate, s the combined standard error of
    /// d and the candidate's implied lag d_c, and q the two-sided 95 % point (Student's t with
    /// the fit's degrees of freedom when its error was scaled by the misfit, else the
    /// normal's): uninformative when |d_c| < q s (these runs cannot tell it from no lag);
    /// otherwise a likelihood-ratio test of the candidate's lag against none, L = chi2(0) -
    /// chi2(d_c) = d_c (2 d - d_c) / s^2 on the profile's quadratic: shown when L >= q^2 (the
    /// attached flow prefers the candidate's lag to none, significantly), ruled out otherwise
    /// (no better than no lag: consistent with zero, or more than the data show by as much as
    /// the data show). Against none, not against d itself: the SEs carry the noise only, and
    /// a fit whose lag differs from d by its model's error (18.8 ms against 17.9 +- 0.2 on a
    /// foreign lag + delay campaign, seed 79, truth 18.2; 30 against 35.6 before the lag was
    /// in the model, seed 5) is still the cause the attached flow shows.
    pub fn test(&self, e: &Effect, se: &[f64]) -> Verdict {
        let Some((dc, sc)) = self.implied(e, se) else {
            return Verdict::Uninformative("not a timing effect".into());
        };
        let sc = if sc.is_finite() { sc } else { 0.0 };
        let s = self.se_s.hypot(sc);
        let words = format!(
            "{} attached-flow oscillations (alpha below {:.1} deg, f {:.2}-{:.2} Hz, k {:.3}-{:.3}) show a lag that grows with f in Hz of {:.1} +- {:.1} ms (beside what grows with k), against the {:.1} ms this effect puts there",
            self.runs.len(),
            self.alpha_attached_deg,
            self.runs.iter().map(|r| r.f_hz).fold(f64::INFINITY, f64::min),
            self.runs.iter().map(|r| r.f_hz).fold(0.0, f64::max),
            self.runs.iter().map(|r| r.k).fold(f64::INFINITY, f64::min),
            self.runs.iter().map(|r| r.k).fold(0.0, f64::max),
            self.delay_s * 1e3,
            self.se_s * 1e3,
            dc * 1e3
        );
        let q = if self.reduced_chi2 > 1.0 {
            t_95(self.dof)
        } else {
            Z_95
        };
        let lr = dc * (2.0 * self.delay_s - dc) / (s * s);
        if !s.is_finite() || dc.abs() < q * s {
            Verdict::Uninformative(words)
        } else if lr >= q * q {
            Verdict::Shown(words)
        } else {
            Verdict::RuledOut(words)
        }
    }
}

/// Theodorsen's function C(k) (re, im), R. T. Jones's two-pole approximation: the lag of the
/// circulation behind the motion in attached flow, a function of k alone.
pub fn theodorsen_jones(k: f64) -> (f64, f64) {
    if k <= 0.0 {
        return (1.0, 0.0);
    }
    // C = 1 - sum a_j / (1 - i b_j / k) = 1 - sum a_j (1 + i b_j/k) / (1 + b_j^2/k^2)
    let mut re = 1.0;
    let mut im = 0.0;
    for (a, b) in [(0.165, 0.0455), (0.335, 0.3)] {
        let q = b / k;
        let den = 1.0 + q * q;
        re -= a / den;
        im -= a * q / den;
    }
    (re, im)
}

/// Parameters of the catalogue that are positive by nature: time constants, a delay, a
/// filter's natural frequency and damping ratio. Zero is each one's physical null (no lag, no
/// delay), so an interval that reaches it says the runs cannot tell the parameter from its
/// absence.
pub const POSITIVE_PARAMETERS: [&str; 7] = [
    "tau1",
    "tau2",
    "tau",
    "zeta",
    "delay_s",
    "natural_frequency_hz",
    "damping_ratio",
];

/// A parameter of a named effect that the runs do not resolve (report.json, per finding:
/// `unresolved`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Unresolved {
    /// The parameter's report name.
    pub parameter: String,
    /// Its 95 % interval (estimate +- 1.96 standard errors, cut at zero); `None` when no
    /// standard error could be estimated.
    pub interval_95: Option<[f64; 2]>,
}

/// The parameters among `params` (report name, estimate, standard error) that the runs do not
/// resolve: each of [`POSITIVE_PARAMETERS`] whose interval estimate +- [`Z_95`] standard errors
/// reaches zero (at the 5 % level the data are as consistent with its null as with the
/// estimate), or whose standard error is not finite. The estimate stays in the model (any value
/// in the interval fits the runs about as well); the report says that the value is not a
/// measurement. A separation lag's tau2 is the usual case: at low reduced frequency the
/// convective delay and the scale of the lag's increment table enter the first-order response
/// only as their product, so without small-amplitude or faster runs tau2 is weakly determined.
pub fn unresolved(params: &[(&str, f64, f64)]) -> Vec<Unresolved> {
    params
        .iter()
        .filter(|(name, _, _)| POSITIVE_PARAMETERS.contains(name))
        .filter_map(|&(name, v, se)| {
            if !se.is_finite() {
                return Some(Unresolved {
                    parameter: name.to_string(),
                    interval_95: None,
                });
            }
            (v.abs() <= Z_95 * se).then(|| Unresolved {
                parameter: name.to_string(),
                interval_95: Some([(v - Z_95 * se).max(0.0), v + Z_95 * se]),
            })
        })
        .collect()
}

/// Causes the data cannot tell apart, and why (report.json `ambiguous`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Ambiguity {
    /// The effects.
    pub effects: Vec<String>,
    /// Why, in words.
    pub reason: String,
}

/// Whether a timing candidate may be named.
#[derive(Debug, Clone, PartialEq)]
pub enum Naming {
    /// It may; with the attached-flow evidence when the test was informative.
    Named(Option<String>),
    /// It may not: outside what the data resolve, or ruled out by the attached-flow runs.
    Barred(String),
    /// It may not, because the data cannot tell it from a separation lag.
    Inseparable(String),
}

/// The naming rule of a delay or a balance filter `e` (standard errors `se`); other effects
/// are always [`Naming::Named`].
///
/// 1. Inside [`Bounds`] ([`Bounds::violation`]), or barred.
/// 2. Where the attached-flow runs are informative ([`AttachedLag::test`]), their phase
///    decides: shown, or barred.
/// 3. Otherwise only the stall runs can tell an f-scaled lag from a k-scaled one, and only
///    when they span airspeeds ([`speeds_separate`]); at one airspeed the candidate and a
///    separation lag are not separable, and it is not named.
pub fn timing_naming(
    bounds: &Bounds,
    attached: Option<&AttachedLag>,
    speeds_separate: bool,
    e: &Effect,
    se: &[f64],
) -> Naming {
    if !matches!(
        e,
        Effect::TimeDelay { .. } | Effect::MeasurementDynamics { .. }
    ) {
        return Naming::Named(None);
    }
    if let Some(w) = bounds.violation(e, se) {
        return Naming::Barred(w);
    }
    let test = attached.map(|a| a.test(e, se));
    match test {
        Some(Verdict::Shown(w)) => Naming::Named(Some(w)),
        Some(Verdict::RuledOut(w)) => Naming::Barred(format!("ruled out by attached flow: {w}")),
        _ if speeds_separate => Naming::Named(None),
        other => {
            let why = match other {
                Some(Verdict::Uninformative(w)) => {
                    format!("the attached-flow runs cannot tell its lag from none ({w})")
                }
                _ => {
                    "there are no attached-flow oscillations to show a lag that grows with f in Hz"
                        .to_string()
                }
            };
            Naming::Inseparable(format!(
                "every dynamic run at one airspeed, so f and k move together, and {why}"
            ))
        }
    }
}

/// Level of the static-loop test (a static hysteresis named against polars that show no loop
/// is a wrong cause, so the test asks for strong evidence).
pub const STATIC_LOOP_P: f64 = 1e-3;

/// Whether the static polars show the loop of a static hysteresis switching up at `up` and
/// down at `down` (rad). A polar counts when its up pass (test order to its highest angle)
/// starts on the attached branch (below `down`, or inside the band nearer `down`, the branch
/// a record starting there takes) and reaches above `up`: the model then has its down pass
/// (after the highest angle) on the separated branch at every angle inside the band, down to
/// `down` or to the polar's lowest angle, whichever comes first. A band reaching below every
/// angle a polar was tested at does not escape the test: what the polar shows above its
/// lowest angle is what such a band predicts there. For each down-pass point inside the band, d = its value less the
/// up pass interpolated at its angle; without a loop the d are noise of variance 2 s^2 (s the
/// polar's noise from second differences along it), so S = sum d^2 / (2 s^2) is chi-square
/// with one degree of freedom per point. Ruled out when S stays below the upper
/// [`STATIC_LOOP_P`] point. Above it the polars show a loop, and with `jump` (the model's
/// J(alpha) = d0 + d1 (alpha - mid) / half between the branches, [`band_line`]) it must be
/// the model's: S with d - J(alpha) in place of d must be smaller than S, else the band is
/// ruled out too (a band that puts runs on a branch to stand in for their level differences
/// has a jump where the polars have none). `None` when no polar passes the band so (the
/// dynamic runs alone then decide, as for any effect).
///
/// [`band_line`]: super::structure::band_line
pub fn static_loop(
    series: &[Series],
    up: f64,
    down: f64,
    jump: Option<[f64; 2]>,
) -> Option<Verdict> {
    let (mut s_sum, mut s_model, mut n, mut polars) = (0.0, 0.0, 0usize, 0usize);
    let (mid, half) = super::structure::band_line(up, down);
    for s in series.iter().filter(|s| s.is_static() && s.len() >= 6) {
        let Some(top) = (0..s.len()).max_by(|&a, &b| s.alpha_rad[a].total_cmp(&s.alpha_rad[b]))
        else {
            continue;
        };
        let kept = |i: &usize| s.w[*i] > 0.0;
        let mut up_pass: Vec<usize> = (0..=top).filter(kept).collect();
        let down_pass: Vec<usize> = (top + 1..s.len()).filter(kept).collect();
        let starts_attached = up_pass
            .first()
            .is_some_and(|&i| default_initial_branch(s.alpha_rad[i], up, down) == 0.0);
        let switches = up_pass.iter().any(|&i| s.alpha_rad[i] > up);
        let returns = down_pass
            .iter()
            .any(|&i| s.alpha_rad[i] > down && s.alpha_rad[i] < up);
        if !(starts_attached && switches && returns) {
            continue;
        }
        let sd = crate::faults::noise_sd(&s.y);
        if !(sd.is_finite() && sd > 0.0) {
            continue;
        }
        up_pass.sort_by(|&a, &b| s.alpha_rad[a].total_cmp(&s.alpha_rad[b]));
        polars += 1;
        for &i in &down_pass {
            let a = s.alpha_rad[i];
            if a <= down || a >= up {
                continue;
            }
            let k = up_pass.partition_point(|&j| s.alpha_rad[j] <= a);
            if k == 0 || k == up_pass.len() {
                continue;
            }
            let (j0, j1) = (up_pass[k - 1], up_pass[k]);
            let (a0, a1) = (s.alpha_rad[j0], s.alpha_rad[j1]);
            let f = if a1 > a0 { (a - a0) / (a1 - a0) } else { 0.5 };
            let d = s.y[i] - ((1.0 - f) * s.y[j0] + f * s.y[j1]);
            s_sum += d * d / (2.0 * sd * sd);
            if let Some(j) = jump {
                let r = d - (j[0] + j[1] * (a - mid) / half);
                s_model += r * r / (2.0 * sd * sd);
            }
            n += 1;
        }
    }
    if polars == 0 || n == 0 {
        return None;
    }
    let crit = chi2_upper(n as f64, STATIC_LOOP_P);
    let (d_deg, u_deg) = (down / DEG, up / DEG);
    let w = format!(
        "{polars} static polar(s) start attached, pass {u_deg:.1} deg going up and come back into {d_deg:.1}-{u_deg:.1} deg: {n} points, sum of squared up-down differences {s_sum:.1} noise variances against {crit:.1} at p = {STATIC_LOOP_P}"
    );
    if s_sum <= crit {
        return Some(Verdict::RuledOut(format!("no static loop: {w}")));
    }
    Some(match jump {
        Some(j) if s_model >= s_sum => Verdict::RuledOut(format!(
            "the static polars show a loop, but not this one: {w}; the jump the model puts between the branches ({:+.4} at {d_deg:.1} deg, {:+.4} at {u_deg:.1} deg) leaves {s_model:.1} noise variances, no better than no loop",
            j[0] - j[1],
            j[0] + j[1]
        )),
        _ => Verdict::Shown(w),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_positive_parameter_whose_interval_reaches_zero_is_unresolved() {
        let u = unresolved(&[
            ("tau1", 5.66, 0.165),
            ("tau2", 1.85, 1.76),
            ("alpha_star_deg", 17.6, 12.0),
            ("delay_s", 0.03, f64::NAN),
        ]);
        assert_eq!(u.len(), 2, "{u:?}");
        assert_eq!(u[0].parameter, "tau2");
        let [lo, hi] = u[0].interval_95.unwrap();
        assert_eq!(lo, 0.0);
        assert!((hi - (1.85 + 1.96 * 1.76)).abs() < 1e-12);
        assert_eq!(u[1].parameter, "delay_s");
        assert!(u[1].interval_95.is_none());
        // just resolved: the interval stops short of zero
        assert!(unresolved(&[("tau2", 1.0, 0.5)]).is_empty());
    }

    /// A static polar in test order: up from `lo` to `hi` deg and back, `y` of the angle and
    /// of the pass (true going down), with a small deterministic noise.
    fn polar(lo: f64, hi: f64, y: impl Fn(f64, bool) -> f64) -> Series {
        let step = 0.47;
        let mut a: Vec<f64> = Vec::new();
        let mut down: Vec<bool> = Vec::new();
        let mut x = lo;
        while x <= hi {
            a.push(x);
            down.push(false);
            x += step;
        }
        x -= 2.0 * step;
        while x >= lo {
            a.push(x);
            down.push(true);
            x -= step;
        }
        let n = a.len();
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let yv: Vec<f64> = a
            .iter()
            .zip(&down)
            .map(|(a, d)| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                y(*a, *d) + 1e-3 * ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
            })
            .collect();
        Series {
            id: "static".into(),
            index: 0,
            kind: crate::campaign::RunKind::Static,
            t_s: (0..n).map(|i| i as f64).collect(),
            alpha_rad: a.iter().map(|a| a * DEG).collect(),
            alpha_dot_rad_s: vec![0.0; n],
            q_hat: vec![0.0; n],
            airspeed_m_s: vec![40.0; n],
            c_over_v_s: vec![0.01; n],
            controls_rad: Default::default(),
            y: yv,
            motion: Default::default(),
            conditions: Default::default(),
            noise_sd: 1e-3,
            warm: None,
            w: vec![1.0; n],
            run_w: 1.0,
            n_kept: n,
        }
    }

    #[test]
    fn a_band_reaching_below_every_tested_angle_is_still_tested_by_the_polars() {
        // Polars from -1.9 deg, a band down to -2.2 deg: the model has every down-pass point
        // below 20.6 deg on the separated branch, so a polar without a loop rules it out.
        let stall = |a: f64| 0.1 * a - 0.08 * (a - 16.0).max(0.0);
        let none = polar(-1.9, 26.0, |a, _| stall(a));
        let v = static_loop(&[none], 20.6 * DEG, -2.2 * DEG, None).expect("the polar is a test");
        assert!(matches!(v, Verdict::RuledOut(_)), "{v:?}");
        // The same band with a loop in the polar (separated on the way down to 14 deg).
        let looped = polar(-1.9, 26.0, |a, down| {
            stall(a)
                - if down && a > 14.0 && a < 20.6 {
                    0.3
                } else {
                    0.0
                }
        });
        let v = static_loop(std::slice::from_ref(&looped), 20.6 * DEG, -2.2 * DEG, None)
            .expect("the polar is a test");
        assert!(matches!(v, Verdict::Shown(_)), "{v:?}");
        // With the model's jump: the loop of the polars (0.3 down at 14-20.6 deg) against a
        // jump that is the loop (about right) and one that is not (the same size everywhere).
        let right = static_loop(
            std::slice::from_ref(&looped),
            20.6 * DEG,
            14.0 * DEG,
            Some([-0.3, 0.0]),
        );
        assert!(matches!(right, Some(Verdict::Shown(_))), "{right:?}");
        let wide = static_loop(&[looped], 20.6 * DEG, -2.2 * DEG, Some([-0.3, 0.0]));
        assert!(matches!(wide, Some(Verdict::RuledOut(_))), "{wide:?}");
        // A polar that never reaches the upper switch tests nothing.
        let low = polar(-1.9, 18.0, |a, _| stall(a));
        assert!(static_loop(&[low], 20.6 * DEG, -2.2 * DEG, None).is_none());
    }

    #[test]
    fn pole_rate_is_the_decay_rate_up_to_critical_damping_then_the_fast_real_pole() {
        assert_eq!(fast_pole_hz(10.0, 0.3), 3.0);
        assert_eq!(fast_pole_hz(10.0, 1.0), 10.0);
        let p = fast_pole_hz(117.0, 22.8);
        // poles multiply to omega_n^2
        let slow = 117.0 * (22.8 - (22.8f64 * 22.8 - 1.0).sqrt());
        assert!((p * slow - 117.0 * 117.0).abs() < 1e-6 * 117.0 * 117.0);
        assert!(p > 5000.0);
    }

    #[test]
    fn theodorsen_matches_its_table() {
        // C(0.1) = 0.832 - 0.172 i, C(0.5) = 0.598 - 0.151 i (Bisplinghoff, Ashley, Halfman);
        // R. T. Jones's two-term form is within about 0.015 of them
        let (r, i) = theodorsen_jones(0.1);
        assert!(
            (r - 0.832).abs() < 0.015 && (i + 0.172).abs() < 0.015,
            "{r} {i}"
        );
        let (r, i) = theodorsen_jones(0.5);
        assert!(
            (r - 0.598).abs() < 0.015 && (i + 0.151).abs() < 0.015,
            "{r} {i}"
        );
    }

    #[test]
    fn chi2_and_normal_quantiles_match_tables() {
        assert!((normal_quantile_upper(0.025) - 1.959_964).abs() < 1e-4);
        // chi-square(8) upper 1 %: 20.090
        assert!((chi2_upper(8.0, 0.01) - 20.09).abs() < 0.15);
    }

    #[test]
    fn clamp_keeps_a_filter_inside_the_bound() {
        let b = Bounds {
            filter_max_hz: 50.0,
            delay_max_s: 0.1,
            filter_run: None,
        };
        let e = b.clamp(Effect::MeasurementDynamics {
            natural_frequency_hz: 117.0,
            damping_ratio: 22.8,
        });
        let Effect::MeasurementDynamics {
            natural_frequency_hz,
            damping_ratio,
        } = e
        else {
            unreachable!()
        };
        assert!((fast_pole_hz(natural_frequency_hz, damping_ratio) - 50.0).abs() < 1e-9);
        assert!(b.violation(&e, &[f64::NAN, f64::NAN]).is_some());
        let ok = Effect::MeasurementDynamics {
            natural_frequency_hz: 8.0,
            damping_ratio: 0.2,
        };
        assert_eq!(b.clamp(ok.clone()), ok);
        assert!(b.violation(&ok, &[0.2, 0.02]).is_none());
        assert!(b
            .violation(&Effect::TimeDelay { delay_s: 0.1 }, &[0.0])
            .is_some());
        assert!(b
            .violation(&Effect::TimeDelay { delay_s: 0.02 }, &[0.002])
            .is_none());
    }
}

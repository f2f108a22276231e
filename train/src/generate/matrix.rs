//! The test matrix of the virtual wind tunnel: which runs, at what airspeed, sample rate and
//! duration, with what noise. Modelled on a forced-oscillation campaign such as the first
//! seed's (static points, small-amplitude oscillations for derivatives, large-amplitude
//! oscillations for the extended envelope), varied a little with the seed so that nothing
//! downstream can rely on one layout.
//!
//! | experiment | motion | sample rate | duration | noise on cm (1 sigma) |
//! |---|---|---|---|---|
//! | static | points every 2 deg from about -4 to 56 deg, up, then back down between them | one point each | - | 0.0015 |
//! | sweep | 0 -> 55 -> 0 deg at 2.5 to 3.5 deg/s | 50 Hz | about 35 s | 0.0025 |
//! | small amplitude | 1.5 to 2.5 deg about 6 to 8 mean angles in 0..52 deg, at about 0.5, 1, 2 and 3 Hz, two of the four at each angle at V2 | 100 Hz | max(4 cycles, 4 s) | 0.0022 |
//! | large amplitude | 18 to 22 deg about 28 to 32 deg, about 0.4, 0.9, 1.5, 2.4 Hz, at two airspeeds; two more at 22/12 deg | 200 Hz | max(3 cycles, 3 s) | 0.005 |
//!
//! Why these figures. The pitching moment spans about 0.37 over the angle range (+0.08 at
//! -4 deg to -0.29 at 56 deg); balance noise in real tunnels is about 1-3 % of a coefficient's
//! range, so the oscillation rigs carry 0.6 % (small amplitude, light loads) and 1.4 % (large
//! amplitude, where rig vibration adds to the balance's own noise), static points, averaged
//! over their dwell, less. Forced-oscillation rigs run at 0.5-3 Hz; the fastest runs are what
//! lets the dynamic effects show against that noise at all: a pure delay or a balance filter is
//! at first order indistinguishable from a damping derivative (a phase lead or lag that the
//! quasi-steady C_q absorbs), and only the growth of that phase with the frequency in Hz, its
//! mismatch between two airspeeds at the same Hz (hence small-amplitude runs at both speeds),
//! and the amplitude change of a filter near resonance set them apart.
//!
//! The noise of cl is 5 times, of cd 2 times that of cm (its scale in the truth); alpha is
//! read by an encoder with 0.005 deg noise. Airspeeds: V1 in 28..32 m/s, V2 in 38..45 m/s.

use super::rng::Rng;
use super::truth::Motion;
use crate::campaign::RunKind;

/// Noise of cm (1 sigma) for each experiment type; see the table above.
pub const NOISE_STATIC: f64 = 0.0015;
/// Sweep noise (cm).
pub const NOISE_SWEEP: f64 = 0.0025;
/// Small-amplitude oscillation noise (cm).
pub const NOISE_SMALL: f64 = 0.0022;
/// Large-amplitude oscillation noise (cm).
pub const NOISE_LARGE: f64 = 0.005;
/// Encoder noise of alpha (deg).
pub const NOISE_ALPHA_DEG: f64 = 0.005;

/// The experiment a run belongs to (sets its rig, rate and noise).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Experiment {
    /// Static balance points.
    Static,
    /// Slow sweep.
    Sweep,
    /// Small-amplitude forced oscillation.
    SmallAmplitude,
    /// Large-amplitude forced oscillation.
    LargeAmplitude,
}

impl Experiment {
    /// Name in truth.json.
    pub fn as_str(self) -> &'static str {
        match self {
            Experiment::Static => "static",
            Experiment::Sweep => "sweep",
            Experiment::SmallAmplitude => "small_amplitude",
            Experiment::LargeAmplitude => "large_amplitude",
        }
    }
    /// cm noise of this experiment.
    pub fn noise(self) -> f64 {
        match self {
            Experiment::Static => NOISE_STATIC,
            Experiment::Sweep => NOISE_SWEEP,
            Experiment::SmallAmplitude => NOISE_SMALL,
            Experiment::LargeAmplitude => NOISE_LARGE,
        }
    }
}

/// One planned run.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// Experiment type.
    pub experiment: Experiment,
    /// Run kind in the campaign.
    pub kind: RunKind,
    /// Airspeed (m/s).
    pub airspeed_m_s: f64,
    /// The motion (dynamic runs).
    pub motion: Option<Motion>,
    /// Static points (static runs).
    pub points_deg: Vec<f64>,
    /// Sample rate (Hz) and duration (s) of dynamic runs.
    pub rate_hz: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Canard deflection (deg).
    pub canard_deg: f64,
    /// `config = "B"`.
    pub config_b: bool,
}

/// Static points: up from lo to hi by 2 deg, then down on the points in between.
fn static_points(lo: f64, hi: f64) -> Vec<f64> {
    let mut v = Vec::new();
    let mut a = lo;
    while a <= hi + 1e-9 {
        v.push(a);
        a += 2.0;
    }
    let mut a = hi - 1.0;
    while a >= lo - 1e-9 {
        v.push(a);
        a -= 2.0;
    }
    v
}

/// The matrix for one seed. `controls`: canard settings vary between runs; `configs`: both
/// configurations are tested; `repeats`: how often each dynamic test point is flown.
pub fn test_matrix(rng: &mut Rng, controls: bool, configs: bool, repeats: usize) -> Vec<RunSpec> {
    let v1 = rng.range(28.0, 32.0);
    let v2 = rng.range(38.0, 45.0);
    let canards = [-10.0, 0.0, 10.0];
    let mut runs = Vec::new();
    let lo = -4.0 - rng.below(2) as f64;
    let hi = 56.0 - rng.below(2) as f64;
    let static_run = |v: f64, canard_deg: f64, config_b: bool| RunSpec {
        experiment: Experiment::Static,
        kind: RunKind::Static,
        airspeed_m_s: v,
        motion: None,
        points_deg: static_points(lo, hi),
        rate_hz: 0.0,
        duration_s: 0.0,
        canard_deg,
        config_b,
    };
    runs.push(static_run(v1, 0.0, false));
    runs.push(static_run(v2, 0.0, false));
    if controls {
        runs.push(static_run(v1, -10.0, false));
        runs.push(static_run(v1, 10.0, false));
    }
    if configs {
        runs.push(static_run(v1, 0.0, true));
    }
    let rate = rng.range(2.5, 3.5);
    let sweep_hi = 55.0;
    runs.push(RunSpec {
        experiment: Experiment::Sweep,
        kind: RunKind::Sweep,
        airspeed_m_s: v1,
        motion: Some(Motion::Triangle {
            lo: 0.0,
            hi: sweep_hi,
            rate,
        }),
        points_deg: Vec::new(),
        rate_hz: 50.0,
        duration_s: 2.0 * sweep_hi / rate + 1.0,
        canard_deg: 0.0,
        config_b: false,
    });
    // small amplitude: 6..8 of these mean angles, each jittered by up to 1 deg
    let mut means = vec![0.0, 10.0, 20.0, 26.0, 30.0, 34.0, 40.0, 50.0];
    rng.shuffle(&mut means);
    means.truncate(6 + rng.below(3));
    means.sort_by(f64::total_cmp);
    let small_amp = rng.range(1.5, 2.5);
    let mut dynamic = Vec::new();
    for &m in &means {
        let mean = m + rng.range(-1.0, 1.0);
        // two of the four frequencies at each mean angle are flown at V2 (which two varies
        // with the mean angle), so that the same frequency in Hz meets two reduced
        // frequencies: what scales with f and what scales with k can be told apart
        let mut speeds = [v1, v1, v2, v2];
        rng.shuffle(&mut speeds);
        for (f, v) in [0.5, 1.0, 2.0, 3.0].into_iter().zip(speeds) {
            let f = f * rng.range(0.9, 1.1);
            dynamic.push((Experiment::SmallAmplitude, v, mean, small_amp, f));
        }
    }
    let lmean = rng.range(28.0, 32.0);
    let lamp = rng.range(18.0, 22.0);
    for v in [v1, v2] {
        for f in [0.4, 0.9, 1.5, 2.4] {
            dynamic.push((
                Experiment::LargeAmplitude,
                v,
                lmean,
                lamp,
                f * rng.range(0.92, 1.08),
            ));
        }
    }
    dynamic.push((
        Experiment::LargeAmplitude,
        v1,
        22.0,
        12.0,
        rng.range(0.55, 0.65),
    ));
    dynamic.push((
        Experiment::LargeAmplitude,
        v1,
        22.0,
        12.0,
        rng.range(1.4, 1.6),
    ));
    // repeated test points (tunnels repeat runs): each dynamic point `repeats` times
    let dynamic: Vec<_> = dynamic
        .iter()
        .flat_map(|d| std::iter::repeat_n(*d, repeats.max(1)))
        .collect();
    let mut dynamic = dynamic;
    rng.shuffle(&mut dynamic);
    for (i, (exp, v, mean, amp, f)) in dynamic.into_iter().enumerate() {
        let (rate_hz, min_cycles, min_s) = match exp {
            Experiment::SmallAmplitude => (100.0, 4.0, 4.0),
            _ => (200.0, 3.0, 3.0),
        };
        let canard_deg = if controls {
            canards[(i + rng.below(3)) % 3]
        } else {
            0.0
        };
        let config_b = configs && rng.uniform() < 0.5;
        runs.push(RunSpec {
            experiment: exp,
            kind: RunKind::Oscillation,
            airspeed_m_s: v,
            motion: Some(Motion::Sine {
                mean,
                amplitude: amp,
                frequency_hz: f,
            }),
            points_deg: Vec::new(),
            rate_hz,
            duration_s: (min_cycles / f).max(min_s),
            canard_deg,
            config_b,
        });
    }
    if configs {
        // both configurations must occur among the large-amplitude runs
        let large: Vec<usize> = (0..runs.len())
            .filter(|&i| runs[i].experiment == Experiment::LargeAmplitude)
            .collect();
        if large.iter().all(|&i| runs[i].config_b) || large.iter().all(|&i| !runs[i].config_b) {
            for (n, &i) in large.iter().enumerate() {
                runs[i].config_b = n % 2 == 1;
            }
        }
    }
    runs
}

//! The lab's test matrix: what was flown, in test order. One 100 Hz data system for every
//! dynamic run; two airspeeds flying the same pitch frequencies, so that a cause that scales
//! with f (a delay, a balance mode) and one that scales with k = pi f c / V (a separation
//! lag) part ways.

/// Chord (m).
pub const CHORD_M: f64 = 0.2;
/// The data system's one sample rate (Hz); its Nyquist frequency is half of it.
pub const RATE_HZ: f64 = 100.0;
/// The tunnel's two airspeeds (m/s).
pub const AIRSPEEDS: [f64; 2] = [25.0, 45.0];

const DEG: f64 = std::f64::consts::PI / 180.0;
const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    Static,
    Oscillation,
    Ramp,
}

/// A pitch motion alpha(t), defined for every t (before the record: periodic or held).
#[derive(Debug, Clone)]
pub enum Motion {
    /// mean + amp sin(2 pi f t + phase) (deg), periodic from minus infinity.
    Sine {
        mean: f64,
        amp: f64,
        f: f64,
        phase: f64,
    },
    /// Knots (t s, alpha deg) joined by cubic smoothsteps (zero rate at every knot).
    Knots(Vec<(f64, f64)>),
}

/// Cubic smoothstep and its derivative in u.
fn smoothstep(u: f64) -> (f64, f64) {
    let u = u.clamp(0.0, 1.0);
    (u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u))
}

impl Motion {
    /// (alpha rad, alpha rate rad/s) at time t.
    pub fn at(&self, t: f64) -> (f64, f64) {
        match self {
            Motion::Sine {
                mean,
                amp,
                f,
                phase,
            } => {
                let w = TWO_PI * f;
                let (s, c) = (w * t + phase).sin_cos();
                ((mean + amp * s) * DEG, amp * w * c * DEG)
            }
            Motion::Knots(k) => {
                if t <= k[0].0 {
                    return (k[0].1 * DEG, 0.0);
                }
                for w in k.windows(2) {
                    let ((t0, a0), (t1, a1)) = (w[0], w[1]);
                    if t <= t1 {
                        let (b, bd) = smoothstep((t - t0) / (t1 - t0));
                        return ((a0 + (a1 - a0) * b) * DEG, (a1 - a0) * bd / (t1 - t0) * DEG);
                    }
                }
                (k[k.len() - 1].1 * DEG, 0.0)
            }
        }
    }

    /// The period when the record starts in periodic steady state.
    pub fn period(&self) -> Option<f64> {
        match self {
            Motion::Sine { f, .. } => Some(1.0 / f),
            Motion::Knots(_) => None,
        }
    }
}

/// The canard setting of a run: a constant, or a smoothed step up and back during the run.
#[derive(Debug, Clone, Copy)]
pub struct Canard {
    pub base_deg: f64,
    /// (on s, off s, step deg).
    pub step: Option<(f64, f64, f64)>,
}

impl Canard {
    pub fn at(&self, t: f64) -> f64 {
        match self.step {
            None => self.base_deg,
            Some((on, off, d)) => {
                // 40 ms actuator travel each way
                let up = smoothstep((t - on) / 0.04).0;
                let down = smoothstep((t - off) / 0.04).0;
                self.base_deg + d * (up - down)
            }
        }
    }
}

#[derive(Debug, Clone)]
pub struct RunPlan {
    pub id: String,
    pub kind: Kind,
    pub motion: Motion,
    /// Static points (deg), in test order.
    pub points: Vec<f64>,
    pub duration_s: f64,
    pub airspeed: f64,
    /// `config` condition: "A" or "B".
    pub config: &'static str,
    pub canard: Canard,
    /// (mean, amplitude, frequency) as the test plan said.
    pub nominal: Option<(f64, f64, f64)>,
}

impl RunPlan {
    /// The nominal sample times (s) of the run (static: one per point, unused).
    pub fn times(&self) -> Vec<f64> {
        match self.kind {
            Kind::Static => vec![0.0; self.points.len()],
            _ => {
                let n = (self.duration_s * RATE_HZ).round() as usize;
                (0..n).map(|i| i as f64 / RATE_HZ).collect()
            }
        }
    }
}

/// The matrix: static polars up and down at both configurations, large- and medium-amplitude
/// pitch oscillations at 0.4-1.8 Hz at both airspeeds (k <= 0.045), and four ramps (one a
/// canard step at a held angle). Phases of the oscillations come from `phase_seed`.
pub fn plans(phase_seed: u64) -> Vec<RunPlan> {
    let mut rng = super::rng::Rng::stream(phase_seed, &[0x4D41_5452]);
    let mut out = Vec::new();
    // Polars: 1-deg steps up from -2 to 32, back down to -2, the start repeated.
    let mut pts: Vec<f64> = (0..=34).map(|i| -2.0 + i as f64).collect();
    pts.extend((0..=33).map(|i| 31.0 - i as f64));
    pts.push(-2.0);
    let polars = [
        (45.0, "A", 0.0),
        (45.0, "B", 0.0),
        (25.0, "A", 8.0),
        (25.0, "B", -8.0),
    ];
    for (v, cfg, cn) in polars {
        out.push(RunPlan {
            id: format!("polar_V{v:.0}_{cfg}_c{cn:+.0}"),
            kind: Kind::Static,
            motion: Motion::Knots(vec![(0.0, 0.0)]),
            points: pts.clone(),
            duration_s: 0.0,
            airspeed: v,
            config: cfg,
            canard: Canard {
                base_deg: cn,
                step: None,
            },
            nominal: None,
        });
    }
    // Oscillations: (mean, amp, f) at each airspeed; configuration and canard alternate so
    // that each configuration meets several canard settings at both speeds.
    let osc: [(f64, f64, f64); 6] = [
        (17.0, 11.0, 0.4),
        (17.0, 11.0, 0.8),
        (17.0, 11.0, 1.3),
        (17.0, 11.0, 1.8),
        (12.0, 5.0, 0.6),
        (12.0, 5.0, 1.5),
    ];
    let canards = [0.0, 6.0, -6.0, 10.0, -10.0, 3.0];
    let mut n = 0usize;
    for (iv, &v) in AIRSPEEDS.iter().enumerate() {
        for (io, &(mean, amp, f)) in osc.iter().enumerate() {
            let cfg = if (io + iv) % 2 == 0 { "A" } else { "B" };
            let cn = canards[(io + 2 * iv) % canards.len()];
            out.push(RunPlan {
                id: format!("osc_V{v:.0}_{mean:.0}_{amp:.0}_{f:.1}"),
                kind: Kind::Oscillation,
                motion: Motion::Sine {
                    mean,
                    amp,
                    f,
                    phase: rng.range(0.0, TWO_PI),
                },
                points: Vec::new(),
                duration_s: (4.0 / f).max(3.0),
                airspeed: v,
                config: cfg,
                canard: Canard {
                    base_deg: cn,
                    step: None,
                },
                nominal: Some((mean, amp, f)),
            });
            n += 1;
        }
    }
    debug_assert_eq!(n, 12);
    // Ramps: up and back at two rates, a triangle, and a canard step at a held 20 deg.
    let ramp = |id: &str, knots: Vec<(f64, f64)>, v: f64, cfg, canard| {
        let dur = knots[knots.len() - 1].0 + 0.4;
        RunPlan {
            id: id.to_string(),
            kind: Kind::Ramp,
            motion: Motion::Knots(knots),
            points: Vec::new(),
            duration_s: dur,
            airspeed: v,
            config: cfg,
            canard,
            nominal: None,
        }
    };
    let fixed = |d| Canard {
        base_deg: d,
        step: None,
    };
    out.push(ramp(
        "ramp_V25_up_down",
        vec![(0.0, 3.0), (0.3, 3.0), (0.8, 30.0), (1.8, 30.0), (2.5, 3.0)],
        25.0,
        "A",
        fixed(0.0),
    ));
    out.push(ramp(
        "ramp_V45_up_down",
        vec![
            (0.0, 3.0),
            (0.3, 3.0),
            (0.65, 30.0),
            (1.6, 30.0),
            (2.1, 3.0),
        ],
        45.0,
        "B",
        fixed(5.0),
    ));
    out.push(ramp(
        "ramp_V45_triangle",
        vec![(0.0, 5.0), (0.2, 5.0), (0.9, 28.0), (1.6, 5.0)],
        45.0,
        "A",
        fixed(-5.0),
    ));
    out.push(ramp(
        "ramp_V25_canard_step",
        vec![(0.0, 20.0), (1.6, 20.0)],
        25.0,
        "A",
        Canard {
            base_deg: 0.0,
            step: Some((0.5, 1.2, 10.0)),
        },
    ));
    out
}

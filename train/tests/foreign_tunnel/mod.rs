//! A third virtual tunnel, written to be unlike both `hialpha generate` and
//! `diagnose::testbed`: a different lab's campaign, laid out the way that lab would, written
//! as a real campaign folder (campaign.toml + CSV files) for the CLI to read.
//!
//! What differs on purpose:
//! - geometry and speeds: chord 0.5 m, airspeeds 20 / 40 / 60 m/s, some runs with an
//!   `airspeed_m_s` column that drifts within the run (and no airspeed in campaign.toml);
//! - coefficients `cn` and `cm` (cm falls with alpha and breaks nose-down at stall), either
//!   one diagnosed;
//! - sampling: 100 to 1000 Hz, each sample time jittered (sd 3 % of the step), written to 1 us;
//! - motions: oscillations that start from rest (amplitude envelope, aerodynamic states steady
//!   at the first sample) and others already periodic, all at a phase other than zero; slow
//!   sweeps up and down as separate runs; static polars up then down with repeated points (one
//!   with a clock `t_s` column, one without); free runs with ramps and holds, a step train, a
//!   chirp and an elevator doublet;
//! - columns in an unusual order, a measured `q_deg_s` (gyro noise) in some runs, a constant
//!   `flap_deg`, unknown numeric and text columns, `#` comment lines;
//! - conditions: a numeric `reynolds` that differs in every run (it follows the airspeed and
//!   the tunnel temperature), a string `nose` (smooth / tripped), a constant string `balance`;
//!   the elevator setting changes between runs and within free runs;
//! - run ids that say nothing (`r4711`), files in two subfolders, runs listed in a shuffled
//!   order (a different one for each seed);
//! - noise: per kind of run (0.5 to 1.2 % of the cm range), plus a balance zero bias per run.
//!
//! Truth (alpha in rad, tau in c/V): separation point with steady value
//! x0(a) = 1 for a <= 11 deg, exp(-((a - 11 deg) / 7 deg)^2) above (a Gaussian shoulder, not a
//! logistic); C = x C_att(a) + (1 - x) C_sep(a) + C_q(a) q_hat. Hidden effects: a
//! Goman-Khrabrov lag of x, a pure delay of the measured response, a two-branch static
//! hysteresis (one-sided, alpha-dependent jump), a second-order balance filter, an elevator
//! increment, a `nose = tripped` increment, and an ONERA-like second-order stall (the stall
//! increment through C2'' + a C2' + r C2 = -r dC in reduced time 2Vt/c, with a = a0 (1 +
//! 0.4 (dC/dC_ref)^2), nonlinear in the load).
//!
//! Draw validity (`Hidden::draw_valid`, what the tests use): a case is a valid test of the
//! diagnosis contract only if the truth itself could pass its gain rule (each finding >= 0.25
//! on held-out runs). For every hidden effect, take its part of the noiseless truth (truth
//! with every hidden effect minus truth with that one removed, on the campaign's own runs),
//! less what the rest of the truth could carry of it with quasi-steady tables of its own
//! choosing (a least-squares fit of C_st(alpha) + C_q(alpha) q_hat seen through the rest's
//! delay and balance filter: a static curve absorbs the single-valued part of a hysteresis,
//! a damping table the out-of-phase part of a slow lag). Its RMS over all runs (each run
//! weighing the same, as in the diagnosis's held-out RMSE) must be at least
//! [`VALIDITY_MARGIN`] times the campaign's measurement-error RMS (white noise and per-run
//! zero bias) for the coefficient diagnosed. Errors add in quadrature, so an effect's gain is
//! largest when it is added last, and a perfect model then gains 1 - noise / sqrt(noise^2 +
//! part^2) >= 1 - 1/sqrt(1 + 1.2^2) = 0.36. The margin above 1 is there because the rule's
//! quasi-steady fit is a lower bound on what a model's tables absorb: on the hysteresis +
//! delay pair at seed 11 (first draw, part 1.01 x noise by the rule) the diagnosis's own
//! tables left 0.86 x noise on the held-out runs, its final model sat at 1.005 x noise, and
//! the hysteresis gained 0.234 (< 0.25) with every parameter right. An
//! effect that breaks the rule has its parameters redrawn (the others kept) from a generator
//! seeded by the case seed, the effect and the attempt, at most `MAX_REDRAWS` times, then the
//! case panics. The rule reads the truth only, never the engine.
//!
//! The hysteresis jump is drawn in 0.05-0.075 (coefficient-scale units; it was 0.035-0.055,
//! where with this tunnel's noise no draw of the pair seed 11 met the margin in 12 redraws:
//! the hysteresis parts were 0.8-1.3 x noise, so the jumps were below what a tunnel's balance
//! resolves clearly at stall). With it the rule redraws the hysteresis of
//! `static_hysteresis` seed 2 (redrawn part 1.47 x noise) and of the pair with the balance
//! filter at seed 10 (1.41 x); every other case's first draw passes (the closest, the pair
//! with the delay at seed 11, at 1.40 x).

pub mod contract;
mod validity;
pub use validity::{validity, Validity};

use std::fmt::Write as _;
use std::path::Path;

const DEG: f64 = std::f64::consts::PI / 180.0;
const TWO_PI: f64 = 2.0 * std::f64::consts::PI;
/// Chord (m).
pub const CHORD_M: f64 = 0.5;
/// Fine integration step of the truth (s).
const H_FINE: f64 = 2.5e-4;

/// xorshift64* with Marsaglia's polar method for normals (not the project's generators).
#[derive(Debug, Clone)]
pub struct Rng {
    s: u64,
    spare: Option<f64>,
}

impl Rng {
    pub fn new(seed: u64) -> Self {
        let mut s = seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ 0xD1B5_4A32_D192_ED03;
        if s == 0 {
            s = 1;
        }
        let mut r = Rng { s, spare: None };
        for _ in 0..8 {
            r.next_u64();
        }
        r
    }
    fn next_u64(&mut self) -> u64 {
        self.s ^= self.s >> 12;
        self.s ^= self.s << 25;
        self.s ^= self.s >> 27;
        self.s.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    pub fn normal(&mut self) -> f64 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        loop {
            let u = 2.0 * self.unit() - 1.0;
            let v = 2.0 * self.unit() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let m = (-2.0 * s.ln() / s).sqrt();
                self.spare = Some(v * m);
                return u * m;
            }
        }
    }
}

/// The hidden effects and their true parameters.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Hidden {
    /// (tau1, tau2) in c/V.
    pub lag: Option<(f64, f64)>,
    /// Delay (s).
    pub delay_s: Option<f64>,
    /// (alpha_up deg, alpha_down deg, jump at alpha_down in cm units).
    pub hysteresis: Option<(f64, f64, f64)>,
    /// (natural frequency Hz, damping ratio).
    pub balance: Option<(f64, f64)>,
    /// Elevator increment at alpha 0 (cm per deg).
    pub elevator: Option<f64>,
    /// Increment of `nose = tripped` at alpha 0 (cm).
    pub nose: Option<f64>,
    /// ONERA-like stall: (sqrt_r, damping ratio) in reduced time 2Vt/c.
    pub onera: Option<(f64, f64)>,
}

/// The effects of the catalogue, in the order [`Hidden::draw`] draws them when listed so.
const CATALOGUE: [&str; 7] = [
    "separation_lag",
    "time_delay",
    "static_hysteresis",
    "measurement_dynamics",
    "control_effect",
    "condition_effect",
    "second_order_stall",
];

/// Node spacing (deg) of the quasi-steady tables of the draw-validity rule (finer than any
/// diagnosis's tables, so that the rule errs towards calling a draw invalid).
pub const QS_NODE_DEG: f64 = 1.0;

/// Largest number of redraws of one case's parameters under the draw-validity rule.
pub const MAX_REDRAWS: usize = 12;

/// The draw-validity rule's margin: every hidden effect's part beyond quasi-steady must be at
/// least this many times the measurement-error RMS (see the module doc).
pub const VALIDITY_MARGIN: f64 = 1.2;

impl Hidden {
    /// The first draw of a case: each named effect's parameters, in the order named, from one
    /// generator seeded by the case seed. See [`Hidden::draw_valid`] for the draw a test uses.
    pub fn draw(names: &[&str], seed: u64) -> Hidden {
        let mut r = Rng::new(seed ^ 0xF0F0_1234);
        let mut h = Hidden::default();
        for n in names {
            h.draw_one(n, &mut r);
        }
        h
    }

    fn draw_one(&mut self, name: &str, r: &mut Rng) {
        match name {
            "separation_lag" => self.lag = Some((r.range(2.5, 8.0), r.range(1.0, 3.5))),
            "time_delay" => self.delay_s = Some(r.range(0.015, 0.045)),
            "static_hysteresis" => {
                let down = r.range(13.0, 16.0);
                self.hysteresis = Some((down + r.range(4.0, 7.0), down, r.range(0.05, 0.075)))
            }
            "measurement_dynamics" => self.balance = Some((r.range(7.0, 14.0), r.range(0.15, 0.4))),
            "control_effect" => self.elevator = Some(-r.range(0.008, 0.011)),
            "condition_effect" => self.nose = Some(r.range(0.035, 0.05)),
            "second_order_stall" => self.onera = Some((r.range(0.11, 0.17), r.range(0.18, 0.3))),
            other => panic!("foreign tunnel: no effect {other}"),
        }
    }

    /// The same truth without effect `name`.
    pub fn without(&self, name: &str) -> Hidden {
        let mut h = self.clone();
        match name {
            "separation_lag" => h.lag = None,
            "time_delay" => h.delay_s = None,
            "static_hysteresis" => h.hysteresis = None,
            "measurement_dynamics" => h.balance = None,
            "control_effect" => h.elevator = None,
            "condition_effect" => h.nose = None,
            "second_order_stall" => h.onera = None,
            other => panic!("foreign tunnel: no effect {other}"),
        }
        h
    }

    /// The draw of a case that a test uses: [`Hidden::draw`], then the draw-validity rule of
    /// the module doc: for every hidden effect, the RMS over all runs of its part of the
    /// noiseless truth beyond what the rest of the truth with quasi-steady tables of its own
    /// carries ([`validity`]) must be at least the campaign's measurement-error RMS, so that
    /// a perfect model adding it last gains at least 1 - 1/sqrt(2) = 0.29 on average; a
    /// draw that breaks it is one the generator's own truth could not pass under the 0.25
    /// gain rule, an invalid test case rather than an engine failure. An effect that breaks
    /// it has its parameters redrawn (the other effects' kept) from a generator seeded by the
    /// case seed, the effect and the attempt, until every effect passes; at most
    /// [`MAX_REDRAWS`] attempts, then a panic naming the case. Returns the draw and its
    /// figures.
    pub fn draw_valid(
        names: &[&str],
        seed: u64,
        coefficient: &str,
        layout: Layout,
    ) -> (Hidden, Validity) {
        let mut h = Hidden::draw(names, seed);
        for attempt in 0..=MAX_REDRAWS {
            let v = validity(&h, names, seed, coefficient, layout);
            let bad: Vec<String> = v
                .effects
                .iter()
                .filter(|e| e.1 < VALIDITY_MARGIN * v.noise)
                .map(|e| e.0.clone())
                .collect();
            if bad.is_empty() {
                return (h, v);
            }
            if attempt == MAX_REDRAWS {
                panic!(
                    "foreign tunnel: no valid draw of {names:?} seed {seed} ({coefficient}) in {MAX_REDRAWS} redraws: noise RMS {:.5}, effect RMS beyond quasi-steady {:?}, last draw {h:?}",
                    v.noise, v.effects
                );
            }
            for name in bad {
                let k = CATALOGUE.iter().position(|c| *c == name).unwrap_or(0) as u64;
                let sub = seed
                    ^ 0x0DD5_EED5
                    ^ 0x9E37_79B9_7F4A_7C15u64.wrapping_mul(1 + k + 8 * attempt as u64);
                h.draw_one(&name, &mut Rng::new(sub));
            }
        }
        unreachable!("the last attempt returns or panics")
    }
}

/// The plans of the campaign [`write_campaign`] writes for this seed and layout, in the
/// order it lists them, and the campaign's generator after drawing them (it goes on to draw
/// ids, clocks and noise).
fn listed_plans(seed: u64, layout: Layout) -> (Rng, Vec<Plan>) {
    let mut rng = Rng::new(seed.wrapping_add(0xA5A5));
    let mut all = plans(&mut rng, layout);
    // Shuffle (Fisher-Yates): the listed order is not the test order of any kind.
    for i in (1..all.len()).rev() {
        let j = (rng.unit() * (i + 1) as f64) as usize;
        all.swap(i, j.min(i));
    }
    (rng, all)
}

/// One coefficient's tables.
#[derive(Debug, Clone, Copy)]
struct Coef {
    name: &'static str,
    /// Scale of effects and noise relative to cm.
    scale: f64,
    /// Pitch damping independent of the separation state (see [`Layout`]).
    constant_damping: bool,
}

impl Coef {
    fn att(&self, a: f64) -> f64 {
        match self.name {
            "cm" => 0.02 - 0.6 * a,
            _ => 0.05 + 5.2 * a,
        }
    }
    fn sep(&self, a: f64) -> f64 {
        match self.name {
            "cm" => -0.10 - 0.3 * a - 0.5 * a * a,
            _ => 0.2 + 1.15 * (2.0 * a).sin(),
        }
    }
    fn c_q(&self, x0: f64) -> f64 {
        let x0 = if self.constant_damping { 1.0 } else { x0 };
        match self.name {
            "cm" => -6.0 + 3.0 * (1.0 - x0),
            _ => 2.5 - 1.0 * (1.0 - x0),
        }
    }
    /// Largest stall increment (reference of the ONERA damping's growth).
    fn dc_ref(&self) -> f64 {
        match self.name {
            "cm" => 0.2,
            _ => 1.6,
        }
    }
}

const COEFS: [Coef; 2] = [
    Coef {
        name: "cn",
        scale: -3.0,
        constant_damping: false,
    },
    Coef {
        name: "cm",
        scale: 1.0,
        constant_damping: false,
    },
];

/// The coefficients' tables as `layout`'s lab models them.
fn coefs(layout: Layout) -> [Coef; 2] {
    COEFS.map(|c| Coef {
        constant_damping: layout.constant_damping,
        ..c
    })
}

fn x0_truth(a: f64) -> f64 {
    let a1 = 11.0 * DEG;
    if a <= a1 {
        1.0
    } else {
        let z = (a - a1) / (7.0 * DEG);
        (-z * z).exp()
    }
}

/// A motion alpha(t) (rad, rad/s), defined for every t (before the record: held or periodic).
#[derive(Debug, Clone)]
enum Motion {
    /// Knots (t s, alpha deg) joined by cosine blends (zero rate at every knot); held outside.
    Knots(Vec<(f64, f64)>),
    /// mean + E(t) amp sin(2 pi f t + phase); E rises from 0 to 1 over `ramp_s` (0: periodic
    /// from minus infinity).
    Sine {
        mean: f64,
        amp: f64,
        f: f64,
        phase: f64,
        ramp_s: f64,
    },
    /// mean + E(t) amp sin(phi(t)), linear chirp f0 -> f1 over `dur`.
    Chirp {
        mean: f64,
        amp: f64,
        f0: f64,
        f1: f64,
        dur: f64,
        ramp_s: f64,
    },
}

fn envelope(t: f64, ramp: f64) -> (f64, f64) {
    if ramp <= 0.0 || t >= ramp {
        (1.0, 0.0)
    } else if t <= 0.0 {
        (0.0, 0.0)
    } else {
        let u = std::f64::consts::PI * t / ramp;
        (
            0.5 * (1.0 - u.cos()),
            0.5 * u.sin() * std::f64::consts::PI / ramp,
        )
    }
}

impl Motion {
    fn at(&self, t: f64) -> (f64, f64) {
        match self {
            Motion::Knots(k) => {
                if t <= k[0].0 {
                    return (k[0].1 * DEG, 0.0);
                }
                for w in k.windows(2) {
                    let ((t0, a0), (t1, a1)) = (w[0], w[1]);
                    if t <= t1 {
                        let u = (t - t0) / (t1 - t0);
                        let b = 0.5 * (1.0 - (std::f64::consts::PI * u).cos());
                        let bd = 0.5 * std::f64::consts::PI * (std::f64::consts::PI * u).sin()
                            / (t1 - t0);
                        return ((a0 + (a1 - a0) * b) * DEG, (a1 - a0) * bd * DEG);
                    }
                }
                (k[k.len() - 1].1 * DEG, 0.0)
            }
            Motion::Sine {
                mean,
                amp,
                f,
                phase,
                ramp_s,
            } => {
                let (e, ed) = envelope(t, *ramp_s);
                let w = TWO_PI * f;
                let (s, c) = (w * t + phase).sin_cos();
                (
                    (mean + e * amp * s) * DEG,
                    (ed * amp * s + e * amp * w * c) * DEG,
                )
            }
            Motion::Chirp {
                mean,
                amp,
                f0,
                f1,
                dur,
                ramp_s,
            } => {
                let tt = t.clamp(0.0, *dur);
                let (e, ed) = envelope(t, *ramp_s);
                let phi = TWO_PI * (f0 * tt + 0.5 * (f1 - f0) * tt * tt / dur);
                let fi = if t > 0.0 && t < *dur {
                    f0 + (f1 - f0) * tt / dur
                } else {
                    0.0
                };
                let (s, c) = phi.sin_cos();
                (
                    (mean + e * amp * s) * DEG,
                    (ed * amp * s + e * amp * TWO_PI * fi * c) * DEG,
                )
            }
        }
    }
    /// Whether the motion is periodic from minus infinity (the record starts in periodic
    /// steady state).
    fn periodic(&self) -> Option<f64> {
        match self {
            Motion::Sine { f, ramp_s, .. } if *ramp_s <= 0.0 => Some(*f),
            _ => None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Static,
    Sweep,
    Small,
    Large,
    Free,
}

#[derive(Debug, Clone)]
struct Plan {
    kind: Kind,
    motion: Motion,
    /// Static points (deg), in test order.
    points: Vec<f64>,
    duration_s: f64,
    rate_hz: f64,
    v0: f64,
    /// Relative airspeed drift amplitude (0: constant, no CSV column).
    v_drift: f64,
    elevator_deg: f64,
    /// Elevator doublet amplitude (deg) in free runs, from 0.35 s.
    doublet_deg: f64,
    nose: &'static str,
    gyro: bool,
    nominal: Option<(f64, f64, f64)>,
}

/// Which parts of the test matrix a lab flew.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    /// The three static polars.
    pub static_polars: bool,
    /// The eight small-amplitude (derivative) oscillations.
    pub small_amplitude: bool,
    /// The truth's pitch damping does not follow the separation state (C_q(alpha) constant at
    /// its attached-flow value): a lab whose aircraft has no separation-dependent damping.
    pub constant_damping: bool,
    /// Every dynamic run sampled at this one rate (Hz) instead of the plans' 100-1000 Hz: a
    /// lab whose data system has one clock.
    pub rate_hz: Option<f64>,
    /// Every oscillation's frequency scaled by this factor (its duration and ramp by the
    /// inverse): a lab whose rig pitches more slowly.
    pub frequency_scale: Option<f64>,
}

impl Default for Layout {
    fn default() -> Self {
        Layout {
            static_polars: true,
            small_amplitude: true,
            constant_damping: false,
            rate_hz: None,
            frequency_scale: None,
        }
    }
}

fn plans(rng: &mut Rng, layout: Layout) -> Vec<Plan> {
    let mut p = Vec::new();
    let base = |kind, motion, dur, rate, v0| Plan {
        kind,
        motion,
        points: Vec::new(),
        duration_s: dur,
        rate_hz: rate,
        v0,
        v_drift: 0.0,
        elevator_deg: 0.0,
        doublet_deg: 0.0,
        nose: "smooth",
        gyro: false,
        nominal: None,
    };
    // Static polars: up in 2-deg steps, back down in 2-deg steps offset by 1 deg, with the top
    // and a few low points repeated.
    let mut up: Vec<f64> = (0..=17).map(|i| -4.0 + 2.0 * i as f64).collect();
    up.push(30.0);
    let down: Vec<f64> = (0..=17).map(|i| 29.0 - 2.0 * i as f64).collect();
    let mut pts = up.clone();
    pts.extend(down);
    pts.extend([0.0, 0.0, 4.0]);
    let polars: &[(f64, f64)] = if layout.static_polars {
        &[(0.0, 40.0), (-5.0, 40.0), (0.0, 60.0)]
    } else {
        &[]
    };
    for &(elev, v) in polars {
        let mut s = base(Kind::Static, Motion::Knots(vec![(0.0, 0.0)]), 0.0, 0.0, v);
        s.points = pts.clone();
        s.elevator_deg = elev;
        p.push(s);
    }
    // Sweeps, up and down as separate runs, 3 deg/s, 100 Hz.
    for (a0, a1) in [(0.0f64, 32.0f64), (32.0, 0.0)] {
        let dur: f64 = 1.6 + (a1 - a0).abs() / 3.0;
        let mut s = base(
            Kind::Sweep,
            Motion::Knots(vec![(0.0, a0), (0.8, a0), (dur - 0.8, a1), (dur, a1)]),
            dur,
            100.0,
            40.0,
        );
        s.gyro = true;
        p.push(s);
    }
    // Small-amplitude oscillations (2 deg): four mean angles, two frequencies, V 40 / 20.
    let means: &[f64] = if layout.small_amplitude {
        &[0.0, 9.0, 16.0, 23.0]
    } else {
        &[]
    };
    for (j, &m) in means.iter().enumerate() {
        for (i, &(f, v)) in [(1.5, 40.0), (4.0, 20.0)].iter().enumerate() {
            let from_rest = (i + j) % 2 == 0;
            let mut s = base(
                Kind::Small,
                Motion::Sine {
                    mean: m,
                    amp: 2.0,
                    f,
                    phase: rng.range(0.4, 5.8),
                    ramp_s: if from_rest { 0.6 / f } else { 0.0 },
                },
                (5.0 / f).max(2.0),
                250.0,
                v,
            );
            s.elevator_deg = [0.0, 3.0, -3.0][(i + 2 * j) % 3];
            s.nominal = Some((m, 2.0, f));
            s.gyro = j % 2 == 1;
            p.push(s);
        }
    }
    // Large-amplitude oscillations: 15 +- 13 deg.
    let large: [(f64, f64); 9] = [
        (20.0, 0.5),
        (20.0, 1.0),
        (20.0, 2.0),
        (40.0, 0.8),
        (40.0, 1.6),
        (40.0, 3.2),
        (60.0, 2.0),
        (60.0, 4.5),
        (40.0, 5.0),
    ];
    for (i, &(v, f)) in large.iter().enumerate() {
        let from_rest = i % 2 == 1;
        let dur = (4.0 / f).clamp(1.5, 6.0);
        let mut s = base(
            Kind::Large,
            Motion::Sine {
                mean: 15.0,
                amp: 13.0,
                f,
                phase: rng.range(0.3, 6.0),
                ramp_s: if from_rest { 0.75 / f } else { 0.0 },
            },
            dur,
            (900.0 / dur).clamp(150.0, 1000.0).round(),
            v,
        );
        s.elevator_deg = [-6.0, 0.0, 6.0, 3.0, -3.0][i % 5];
        s.nose = if i % 2 == 0 { "tripped" } else { "smooth" };
        s.v_drift = if v == 20.0 { 0.03 } else { 0.0 };
        s.gyro = i % 3 == 0;
        s.nominal = Some((15.0, 13.0, f));
        p.push(s);
    }
    // Free runs at 300 to 1000 Hz: ramp-hold-return, a step train, a chirp, an elevator doublet at a
    // held angle, a fast ramp down.
    let mut fr = vec![
        base(
            Kind::Free,
            Motion::Knots(vec![
                (0.0, 2.0),
                (0.15, 2.0),
                (0.55, 28.0),
                (1.05, 28.0),
                (1.45, 4.0),
            ]),
            1.5,
            600.0,
            30.0,
        ),
        base(
            Kind::Free,
            Motion::Knots(vec![
                (0.0, 6.0),
                (0.1, 6.0),
                (0.16, 14.0),
                (0.5, 14.0),
                (0.56, 22.0),
                (0.9, 22.0),
                (0.96, 12.0),
                (1.3, 12.0),
            ]),
            1.3,
            800.0,
            40.0,
        ),
        base(
            Kind::Free,
            Motion::Chirp {
                mean: 15.0,
                amp: 9.0,
                f0: 0.4,
                f1: 5.0,
                dur: 3.0,
                ramp_s: 0.4,
            },
            3.0,
            300.0,
            40.0,
        ),
        base(
            Kind::Free,
            Motion::Knots(vec![(0.0, 18.0), (1.2, 18.0)]),
            1.2,
            1000.0,
            20.0,
        ),
        base(
            Kind::Free,
            Motion::Knots(vec![(0.0, 30.0), (0.2, 30.0), (0.5, 1.0), (1.1, 1.0)]),
            1.1,
            700.0,
            60.0,
        ),
    ];
    fr[0].elevator_deg = 2.0;
    fr[0].v_drift = 0.02;
    fr[1].elevator_deg = -4.0;
    fr[1].gyro = true;
    fr[2].nose = "tripped";
    fr[2].v_drift = 0.025;
    fr[3].doublet_deg = 5.0;
    fr[3].elevator_deg = -2.0;
    fr[3].nose = "tripped";
    fr[4].doublet_deg = -4.0;
    p.extend(fr);
    if let Some(scale) = layout.frequency_scale {
        for q in p.iter_mut() {
            if let Motion::Sine { f, ramp_s, .. } = &mut q.motion {
                *f *= scale;
                *ramp_s /= scale;
                q.duration_s /= scale;
                if let Some(n) = q.nominal.as_mut() {
                    n.2 *= scale;
                }
            }
        }
    }
    if let Some(rate) = layout.rate_hz {
        for q in p.iter_mut().filter(|q| q.rate_hz > 0.0) {
            q.rate_hz = rate;
        }
    }
    p
}

fn elevator_at(p: &Plan, t: f64) -> f64 {
    if p.doublet_deg == 0.0 {
        return p.elevator_deg;
    }
    // Smoothed doublet: + from 0.35 to 0.6 s, - from 0.6 to 0.85 s.
    let edge = |t: f64, t0: f64| 0.5 * (1.0 + ((t - t0) / 0.02).tanh());
    let shape = edge(t, 0.35) - 2.0 * edge(t, 0.6) + edge(t, 0.85);
    p.elevator_deg + p.doublet_deg * shape
}

fn airspeed_at(p: &Plan, t: f64) -> f64 {
    p.v0 * (1.0 + p.v_drift * (TWO_PI * 0.35 * t + 0.7).sin())
}

/// The truth of one coefficient along a plan: returns the measured (noise-free) value at each
/// sample time.
fn truth_series(p: &Plan, h: &Hidden, cf: &Coef, nose_level: &str, times: &[f64]) -> Vec<f64> {
    let sc = cf.scale;
    let aero = |a: f64, adot: f64, v: f64, x: f64, c2: f64, branch: f64, elev: f64| -> f64 {
        let x0 = x0_truth(a);
        let q_hat = 0.5 * adot * CHORD_M / v;
        let mut c = if h.onera.is_some() {
            cf.att(a) + c2
        } else {
            x * cf.att(a) + (1.0 - x) * cf.sep(a)
        };
        c += cf.c_q(x0) * q_hat;
        if let Some((_, down, j)) = h.hysteresis {
            // separated branch: a nose-down jump that closes towards alpha_up
            let up = h.hysteresis.map(|v| v.0).unwrap_or(down);
            let ad = a / DEG;
            if branch > 0.5 && ad < up + 6.0 {
                let f = ((up + 6.0 - ad) / (up + 6.0 - down)).clamp(0.0, 1.0);
                c -= sc * j * f;
            }
        }
        if let Some(k) = h.elevator {
            c += sc * k * (1.0 - a / 1.4) * elev;
        }
        if let (Some(dn), "tripped") = (h.nose, nose_level) {
            c += sc * dn * (0.6 + 1.5 * a);
        }
        c
    };
    if p.kind == Kind::Static {
        let mut branch = 0.0;
        return p
            .points
            .iter()
            .map(|&ad| {
                if let Some((up, down, _)) = h.hysteresis {
                    if ad >= up {
                        branch = 1.0;
                    } else if ad <= down {
                        branch = 0.0;
                    }
                }
                let a = ad * DEG;
                let c2 = -(1.0 - x0_truth(a)) * (cf.att(a) - cf.sep(a));
                aero(a, 0.0, p.v0, x0_truth(a), c2, branch, p.elevator_deg)
            })
            .collect();
    }
    let delay = h.delay_s.unwrap_or(0.0);
    let t_pre = match p.motion.periodic() {
        Some(f) => -(3.0 / f).max(0.5) - delay,
        None => -0.3 - delay,
    };
    let t_end = times[times.len() - 1];
    let n_fine = ((t_end - t_pre) / H_FINE).ceil() as usize + 2;
    // state: x, c2, c2', y, y'
    let stall_dc = |a: f64| (1.0 - x0_truth(a)) * (cf.att(a) - cf.sep(a));
    let (a_start, _) = p.motion.at(t_pre);
    let mut st = [x0_truth(a_start), -stall_dc(a_start), 0.0, f64::NAN, 0.0];
    let mut branch = match h.hysteresis {
        Some((up, _, _)) if a_start / DEG >= up => 1.0,
        _ => 0.0,
    };
    let deriv = |t: f64, s: &[f64; 5], branch: f64| -> [f64; 5] {
        let (a, adot) = p.motion.at(t);
        let v = airspeed_at(p, t);
        let cv = CHORD_M / v;
        let mut d = [0.0; 5];
        if let Some((t1, t2)) = h.lag {
            d[0] = (x0_truth(a - t2 * cv * adot) - s[0]) / (t1 * cv);
        }
        if let Some((sr, z)) = h.onera {
            let w = 2.0 * v / CHORD_M;
            let dc = stall_dc(a);
            let aa = 2.0 * z * sr * (1.0 + 0.4 * (dc / cf.dc_ref()).powi(2));
            d[1] = s[2];
            d[2] = -w * w * sr * sr * (s[1] + dc) - aa * w * s[2];
        }
        if let Some((fnat, z)) = h.balance {
            let x = if h.lag.is_some() { s[0] } else { x0_truth(a) };
            let c = aero(a, adot, v, x, s[1], branch, elevator_at(p, t));
            let wn = TWO_PI * fnat;
            d[3] = s[4];
            d[4] = wn * wn * (c - s[3]) - 2.0 * z * wn * s[4];
        }
        d
    };
    let output = |t: f64, s: &[f64; 5], branch: f64| -> f64 {
        if h.balance.is_some() {
            return s[3];
        }
        let (a, adot) = p.motion.at(t);
        let x = if h.lag.is_some() { s[0] } else { x0_truth(a) };
        aero(
            a,
            adot,
            airspeed_at(p, t),
            x,
            s[1],
            branch,
            elevator_at(p, t),
        )
    };
    {
        let (a, adot) = p.motion.at(t_pre);
        st[3] = aero(
            a,
            adot,
            airspeed_at(p, t_pre),
            st[0],
            st[1],
            branch,
            elevator_at(p, t_pre),
        );
    }
    let mut fine_t = Vec::with_capacity(n_fine);
    let mut fine_y = Vec::with_capacity(n_fine);
    let mut t = t_pre;
    fine_t.push(t);
    fine_y.push(output(t, &st, branch));
    for _ in 1..n_fine {
        let hh = H_FINE;
        let k1 = deriv(t, &st, branch);
        let add = |s: &[f64; 5], k: &[f64; 5], f: f64| {
            let mut o = *s;
            for i in 0..5 {
                o[i] += f * k[i];
            }
            o
        };
        let k2 = deriv(t + 0.5 * hh, &add(&st, &k1, 0.5 * hh), branch);
        let k3 = deriv(t + 0.5 * hh, &add(&st, &k2, 0.5 * hh), branch);
        let k4 = deriv(t + hh, &add(&st, &k3, hh), branch);
        for i in 0..5 {
            st[i] += hh / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += hh;
        if let Some((up, down, _)) = h.hysteresis {
            let ad = p.motion.at(t).0 / DEG;
            if ad >= up {
                branch = 1.0;
            } else if ad <= down {
                branch = 0.0;
            }
        }
        fine_t.push(t);
        fine_y.push(output(t, &st, branch));
    }
    times
        .iter()
        .map(|&ti| {
            let tt = ti - delay;
            let u = ((tt - t_pre) / H_FINE).max(0.0);
            let j = (u.floor() as usize).min(fine_t.len() - 2);
            let f = (u - j as f64).clamp(0.0, 1.0);
            fine_y[j] * (1.0 - f) + fine_y[j + 1] * f
        })
        .collect()
}

/// Standard deviation of the balance zero bias of a run (cm units), one draw per run.
const BIAS_SD: f64 = 0.0012;

/// Noise (cm units, 1 sigma) of each kind of run.
fn noise_of(kind: Kind) -> f64 {
    match kind {
        Kind::Static => 0.0025,
        Kind::Sweep => 0.004,
        Kind::Small => 0.003,
        Kind::Large => 0.006,
        Kind::Free => 0.005,
    }
}

fn fmt(v: f64, dp: usize) -> String {
    format!("{v:.dp$}")
}

/// Writes the campaign with `hidden` into `dir` (which must exist). Returns the run ids in
/// the order listed.
pub fn write_campaign(
    dir: &Path,
    hidden: &Hidden,
    seed: u64,
    name: &str,
    layout: Layout,
) -> Vec<String> {
    let (mut rng, all) = listed_plans(seed, layout);
    std::fs::create_dir_all(dir.join("polars")).unwrap();
    std::fs::create_dir_all(dir.join("dyn")).unwrap();
    let mut toml = String::new();
    let _ = writeln!(
        toml,
        "# written by the foreign tunnel of the diagnose tests"
    );
    let _ = writeln!(toml, "format = \"campaign/1\"");
    let _ = writeln!(toml, "name = \"{name}\"");
    let _ = writeln!(toml, "reference_length_m = {CHORD_M}");
    let _ = writeln!(toml, "coefficients = [\"cn\", \"cm\"]\n");
    let mut ids = Vec::new();
    let mut used = std::collections::BTreeSet::new();
    for p in &all {
        let mut num = (rng.unit() * 9000.0) as u32 + 1000;
        while !used.insert(num) {
            num += 1;
        }
        let id = format!("r{num}");
        let file = if p.kind == Kind::Static {
            format!("polars/{id}.csv")
        } else {
            format!("dyn/{id}.csv")
        };
        let temp_c = rng.range(12.0, 26.0);
        let nu = 1.46e-5 * (1.0 + 0.0065 * (temp_c - 15.0));
        let reynolds = (p.v0 * CHORD_M / nu / 1000.0).round() * 1000.0;
        let _ = writeln!(toml, "[[runs]]");
        let _ = writeln!(toml, "id = \"{id}\"");
        let _ = writeln!(toml, "file = \"{file}\"");
        let kind = match p.kind {
            Kind::Static => "static",
            Kind::Sweep => "sweep",
            Kind::Small | Kind::Large => "oscillation",
            Kind::Free => "free",
        };
        let _ = writeln!(toml, "kind = \"{kind}\"");
        if p.v_drift == 0.0 {
            let _ = writeln!(toml, "airspeed_m_s = {}", fmt(p.v0, 1));
        }
        if let Some((m, a, f)) = p.nominal {
            let _ = writeln!(
                toml,
                "mean_deg = {m:.1}\namplitude_deg = {a:.1}\nfrequency_hz = {f:.2}"
            );
        }
        let _ = writeln!(toml, "[runs.conditions]");
        let _ = writeln!(toml, "reynolds = {reynolds:.1}");
        let _ = writeln!(toml, "nose = \"{}\"", p.nose);
        let _ = writeln!(toml, "balance = \"B-6\"\n");
        // Samples.
        let (times, alpha_deg): (Vec<f64>, Vec<f64>) = if p.kind == Kind::Static {
            (
                (0..p.points.len())
                    .map(|i| 30.0 * i as f64 + rng.range(0.0, 5.0))
                    .collect(),
                p.points.clone(),
            )
        } else {
            let n = (p.duration_s * p.rate_hz).round() as usize;
            let dt = 1.0 / p.rate_hz;
            let mut t: Vec<f64> = (0..n)
                .map(|i| {
                    let j = if i == 0 {
                        0.0
                    } else {
                        0.03 * dt * rng.normal().clamp(-3.0, 3.0)
                    };
                    ((i as f64 * dt + j) * 1e6).round() / 1e6
                })
                .collect();
            t[0] = 0.0;
            let a = t.iter().map(|&ti| p.motion.at(ti).0 / DEG).collect();
            (t, a)
        };
        let n = times.len();
        let noise = noise_of(p.kind);
        let mut cols: Vec<Vec<f64>> = Vec::new();
        for cf in &coefs(layout) {
            let y = truth_series(p, hidden, cf, p.nose, &times);
            let bias = BIAS_SD * cf.scale.abs() * rng.normal();
            cols.push(
                y.iter()
                    .map(|v| v + bias + noise * cf.scale.abs() * rng.normal())
                    .collect(),
            );
        }
        let mut csv = String::new();
        let _ = writeln!(csv, "# lab B, balance B-6, run {id}");
        let _ = writeln!(csv, "# sampled at {} Hz (jittered clock)", p.rate_hz);
        let is_static = p.kind == Kind::Static;
        let with_clock = !is_static || p.elevator_deg != 0.0;
        let mut header = Vec::new();
        if with_clock {
            header.push("t_s");
        }
        header.extend(["cm", "alpha_deg", "elevator_deg"]);
        if p.gyro {
            header.push("q_deg_s");
        }
        if p.v_drift != 0.0 {
            header.push("airspeed_m_s");
        }
        header.extend(["temp_c", "cn", "flap_deg", "beta_deg", "operator"]);
        let _ = writeln!(csv, "{}", header.join(","));
        for i in 0..n {
            let t = times[i];
            let mut row: Vec<String> = Vec::new();
            if with_clock {
                row.push(fmt(t, 6));
            }
            // encoder: 0.01 deg
            let a_meas = (alpha_deg[i] * 100.0).round() / 100.0;
            row.push(fmt(cols[1][i], 6));
            row.push(fmt(a_meas, 2));
            let elev_t = if is_static {
                p.elevator_deg
            } else {
                elevator_at(p, t)
            };
            row.push(fmt(elev_t, 3));
            if p.gyro {
                let adot = p.motion.at(t).1 / DEG;
                row.push(fmt(adot + 0.3 * rng.normal(), 3));
            }
            if p.v_drift != 0.0 {
                row.push(fmt(airspeed_at(p, t), 3));
            }
            row.push(fmt(temp_c + 0.05 * rng.normal(), 2));
            row.push(fmt(cols[0][i], 6));
            row.push("0".into());
            row.push(fmt(0.0, 1));
            row.push(if i % 2 == 0 { "ak".into() } else { "ms".into() });
            let _ = writeln!(csv, "{}", row.join(","));
        }
        std::fs::write(dir.join(&file), csv).unwrap();
        ids.push(id);
    }
    std::fs::write(dir.join("campaign.toml"), toml).unwrap();
    ids
}

//! The draw of a case and its validity rule (see the module doc of `lab4`): every hidden
//! effect must stand above the measurement error beyond what quasi-steady tables absorb, and
//! every toleranced parameter must be resolvable.

use super::lsq::{cholesky_solve, min_eig_schur};
use super::matrix::{plans, Kind, RunPlan, CHORD_M, RATE_HZ};
use super::noise;
use super::rng::Rng;
use super::truth::{measured, Hidden, BUMP_HALF_DEG, EFFECTS};

const DEG: f64 = std::f64::consts::PI / 180.0;
const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// An effect's part beyond quasi-steady must be at least this many noise RMS: a perfect
/// model adding it last then gains at least 1 - 1/sqrt(1 + 1.5^2) = 0.45 against the 0.25
/// asked, room for a catalogue shape that is not this lab's.
pub const VISIBILITY_MARGIN: f64 = 1.5;
/// A tolerance-sized error of the effect's parameters (the worst direction, after nuisance
/// parameters and the quasi-steady tables have moved to hide it) must leave a misfit the data
/// detect at this many standard deviations: RMS misfit >= RESOLVE_Z noise / sqrt(N_eff), N_eff
/// the campaign's independent samples (see [`effective_samples`]). A statistical bound: it
/// asks that the truth's own model form could resolve the tolerance, no more.
pub const RESOLVE_Z: f64 = 3.0;
/// A balance mode must lie below this share of the Nyquist frequency to be resolvable from
/// the samples at all.
pub const NYQUIST_SHARE: f64 = 0.8;
/// Node spacing (deg) of the rule's quasi-steady tables (finer than a diagnosis's, so that the
/// rule errs towards calling a draw invalid).
pub const QS_NODE_DEG: f64 = 1.0;
/// Redraws of one case before it panics.
pub const MAX_REDRAWS: usize = 20;

/// What the rule measured on one draw.
#[derive(Debug, Clone)]
pub struct Figures {
    /// Measurement-error RMS of cm (runs weighted equally).
    pub noise: f64,
    /// The least RMS misfit a tolerance-sized parameter error must leave.
    pub resolve_floor: f64,
    /// (effect, RMS of its part beyond quasi-steady, RMS of the least-resolved
    /// tolerance-sized parameter error or None when it has no toleranced parameter).
    pub effects: Vec<(String, f64, Option<f64>)>,
    /// With a separation lag: the RMS misfit a 25 % error of tau2 leaves once tau1, x0 and
    /// the attached-minus-separated difference have moved to hide it. tau2 is not part of the
    /// draw's validity (at this lab's reduced frequencies it mostly is not resolvable, see
    /// [`tau2_resolved`](Figures::tau2_resolved)); the contract asks for what this says.
    pub tau2_error: Option<f64>,
}

impl Figures {
    /// The effects that break the rule, and why.
    pub fn broken(&self, h: &Hidden) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for (name, part, res) in &self.effects {
            if *part < VISIBILITY_MARGIN * self.noise {
                out.push((
                    name.clone(),
                    format!("part {:.2} x noise", part / self.noise),
                ));
            } else if res.is_some_and(|r| r < self.resolve_floor) {
                out.push((
                    name.clone(),
                    format!("tolerance error {:.2} x noise", res.unwrap() / self.noise),
                ));
            } else if name == "measurement_dynamics"
                && h.balance
                    .is_some_and(|b| b.0 >= NYQUIST_SHARE * 0.5 * RATE_HZ)
            {
                out.push((name.clone(), "mode above the resolvable band".into()));
            }
        }
        out
    }

    /// Whether the campaign resolves a 25 % error of the lag's tau2 (`None` without a lag).
    pub fn tau2_resolved(&self) -> Option<bool> {
        self.tau2_error.map(|e| e >= self.resolve_floor)
    }

    pub fn describe(&self) -> String {
        let tau2 = match self.tau2_error {
            Some(e) => format!("; tau2 tolerance error {:.2}", e / self.noise),
            None => String::new(),
        };
        self.effects
            .iter()
            .map(|(n, p, r)| match r {
                Some(r) => format!(
                    "{n}: part {:.2}, tolerance error {:.2}",
                    p / self.noise,
                    r / self.noise
                ),
                None => format!("{n}: part {:.2}", p / self.noise),
            })
            .collect::<Vec<_>>()
            .join("; ")
            + &tau2
            + &format!(
                " (x noise RMS {:.5}; tolerance floor {:.3})",
                self.noise,
                self.resolve_floor / self.noise
            )
    }
}

fn draw_one(h: &mut Hidden, name: &str, r: &mut Rng) {
    match name {
        "separation_lag" => h.lag = Some((r.range(3.0, 9.0), r.range(1.0, 4.0))),
        "time_delay" => h.delay_s = Some(r.range(0.022, 0.040)),
        "static_hysteresis" => {
            let down = r.range(12.5, 15.0);
            h.hysteresis = Some((down + r.range(4.0, 6.0), down, r.range(2.0, 3.5)));
        }
        "measurement_dynamics" => h.balance = Some((r.range(5.0, 9.0), r.range(0.08, 0.2))),
        "control_effect" => h.canard = Some(r.range(0.0025, 0.0045)),
        "condition_effect" => {
            let sign = if r.unit() < 0.5 { -1.0 } else { 1.0 };
            h.config_shift = Some(sign * r.range(2.0, 4.0));
        }
        other => panic!("lab4: no effect {other}"),
    }
}

fn effect_index(name: &str) -> u64 {
    EFFECTS.iter().position(|e| *e == name).expect("effect") as u64
}

/// The first draw of a case: the named effects in order from one stream of the case seed.
pub fn first_draw(names: &[&str], seed: u64) -> Hidden {
    let mut r = Rng::stream(seed, &[0x4452_4157]);
    let mut h = Hidden::default();
    for n in names {
        draw_one(&mut h, n, &mut r);
    }
    h
}

/// The draw a case uses: the first draw, then each effect that breaks the rule redrawn (the
/// others kept) from the stream (seed, effect, attempt), at most [`MAX_REDRAWS`] times.
/// Returns the draw, its figures and a line per redraw; or, when no draw is valid, why.
pub fn valid_draw(names: &[&str], seed: u64) -> Result<(Hidden, Figures, Vec<String>), String> {
    let mut h = first_draw(names, seed);
    let mut log = Vec::new();
    for attempt in 0..=MAX_REDRAWS {
        let fig = figures(&h, names, seed);
        let bad = fig.broken(&h);
        if bad.is_empty() {
            return Ok((h, fig, log));
        }
        if attempt == MAX_REDRAWS {
            return Err(format!(
                "no valid draw of {names:?} seed {seed} in {MAX_REDRAWS} redraws: {} ({h:?})",
                fig.describe()
            ));
        }
        for (name, why) in bad {
            let before = h.clone();
            let mut r = Rng::stream(seed, &[0x5245_4452, effect_index(&name), attempt as u64]);
            draw_one(&mut h, &name, &mut r);
            log.push(format!(
                "{names:?} seed {seed}: {name} redrawn (attempt {}): {why} in {before:?}",
                attempt + 1
            ));
        }
    }
    unreachable!("the last attempt returns or panics")
}

/// The rule's figures for `h` on this seed's campaign (nominal clock; cm).
pub fn figures(h: &Hidden, names: &[&str], seed: u64) -> Figures {
    let runs = plans(seed);
    let times: Vec<Vec<f64>> = runs.iter().map(RunPlan::times).collect();
    let n_runs = runs.len() as f64;
    let noise = (runs.iter().map(|p| noise::rms(p.kind).powi(2)).sum::<f64>() / n_runs).sqrt();
    let series = |h: &Hidden| -> Vec<Vec<f64>> {
        runs.iter()
            .zip(&times)
            .map(|(p, t)| measured(p, h, t).iter().map(|c| c[0]).collect())
            .collect()
    };
    let diff = |a: &[Vec<f64>], b: &[Vec<f64>]| -> Vec<Vec<f64>> {
        a.iter()
            .zip(b)
            .map(|(x, y)| x.iter().zip(y).map(|(u, v)| u - v).collect())
            .collect()
    };
    let full = series(h);
    let mut effects = Vec::new();
    let mut tau2_error = None;
    for &name in names {
        let rest = h.without(name);
        let part = diff(&full, &series(&rest));
        let part_rms = rms_runs(&qs_residual(&runs, &times, &rest, &part));
        // Sensitivities to tolerance-sized steps (toleranced first, then nuisance), beyond
        // what the tables absorb through the full truth's measurement chain.
        let steps = steps(h, name);
        let resolved = if steps.iter().any(|s| s.1) {
            let cols: Vec<Vec<Vec<f64>>> = steps
                .iter()
                .map(|(hp, _)| qs_residual(&runs, &times, h, &diff(&series(hp), &full)))
                .collect();
            let n = cols.len();
            let mut g = vec![0.0; n * n];
            for i in 0..n {
                for j in 0..n {
                    g[i * n + j] = dot_runs(&cols[i], &cols[j]);
                }
            }
            if name == "separation_lag" {
                // steps: tau1, tau2, then nuisance; each judged with the other one moved too
                tau2_error = Some(min_eig_schur(&swap_first_two(&g, n), n, 1).max(0.0).sqrt());
                Some(min_eig_schur(&g, n, 1).max(0.0).sqrt())
            } else {
                let t = steps.iter().filter(|s| s.1).count();
                Some(min_eig_schur(&g, n, t).max(0.0).sqrt())
            }
        } else {
            None
        };
        effects.push((name.to_string(), part_rms, resolved));
    }
    let resolve_floor = RESOLVE_Z * noise / effective_samples(&runs).sqrt();
    Figures {
        noise,
        resolve_floor,
        effects,
        tau2_error,
    }
}

/// `g` (n x n) with its first two columns and rows swapped.
fn swap_first_two(g: &[f64], n: usize) -> Vec<f64> {
    let p = |i: usize| match i {
        0 => 1,
        1 => 0,
        i => i,
    };
    (0..n * n).map(|k| g[p(k / n) * n + p(k % n)]).collect()
}

/// Per run: RMS of the noiseless truth of `h` less its own quasi-steady fit (what no
/// quasi-steady model can carry; zero up to table interpolation on clean truth).
pub fn qs_misfit(h: &Hidden, seed: u64) -> Vec<(String, f64)> {
    let runs = plans(seed);
    let times: Vec<Vec<f64>> = runs.iter().map(RunPlan::times).collect();
    let y: Vec<Vec<f64>> = runs
        .iter()
        .zip(&times)
        .map(|(p, t)| measured(p, h, t).iter().map(|c| c[0]).collect())
        .collect();
    let r = qs_residual(&runs, &times, &Hidden::default(), &y);
    runs.iter()
        .zip(&r)
        .map(|(p, ri)| {
            (
                p.id.clone(),
                (ri.iter().map(|v| v * v).sum::<f64>() / ri.len() as f64).sqrt(),
            )
        })
        .collect()
}

/// Independent samples of the campaign: each dynamic sample counts by the share of its error
/// variance that is white against the long-run variance of white plus turbulence (an AR(1)
/// process of coefficient rho has long-run variance (1 + rho) / (1 - rho) times its own);
/// the per-run offsets, one number a run, are left out as a fit with run offsets would.
pub fn effective_samples(runs: &[RunPlan]) -> f64 {
    let rho = (-1.0 / (RATE_HZ * noise::TURBULENCE_S)).exp();
    runs.iter()
        .map(|p| {
            let n = p.times().len() as f64;
            if p.kind == Kind::Static {
                return n;
            }
            let w2 = noise::white_sd(p.kind).powi(2);
            let t2 = noise::TURBULENCE_SD.powi(2);
            n * (w2 + t2) / (w2 + t2 * (1.0 + rho) / (1.0 - rho))
        })
        .sum()
}

/// Tolerance-sized steps of an effect's parameters (true: toleranced by the contract) and
/// small steps of its nuisance parameters (false), each as a perturbed truth.
fn steps(h: &Hidden, name: &str) -> Vec<(Hidden, bool)> {
    let with = |f: &dyn Fn(&mut Hidden)| {
        let mut c = h.clone();
        f(&mut c);
        c
    };
    match name {
        "separation_lag" => {
            let (t1, t2) = h.lag.unwrap();
            // tau1 (toleranced: the draw's validity), tau2 (its resolution is judged apart, see
            // `Figures::tau2_error`), then nuisance: x0's place and width, and the
            // attached-minus-separated difference on a diagnosis's table spacing, which every
            // lag model estimates with tau1 and tau2 (the quasi-steady tables, damping
            // included, are projected out in `qs_residual`)
            let mut v = vec![
                (with(&|c| c.lag = Some((1.15 * t1, t2))), true),
                (with(&|c| c.lag = Some((t1, 1.25 * t2))), false),
                (with(&|c| c.shoulder_moved = Some((0.3, 1.0))), false),
                (with(&|c| c.shoulder_moved = Some((0.0, 1.05))), false),
            ];
            let mut centre = 5.0;
            while centre <= 32.5 {
                v.push((with(&|c| c.increment_bump = Some((centre, 0.1))), false));
                // with a canard effect hidden beside the lag, its effectiveness over alpha is
                // estimated beside tau1 and tau2 too
                if h.canard.is_some() {
                    v.push((with(&|c| c.canard_bump = Some((centre, 0.1))), false));
                }
                centre += BUMP_HALF_DEG;
            }
            v
        }
        "time_delay" => {
            let d = h.delay_s.unwrap();
            vec![(with(&|c| c.delay_s = Some(1.15 * d)), true)]
        }
        "static_hysteresis" => {
            let (u, d, s) = h.hysteresis.unwrap();
            vec![
                (with(&|c| c.hysteresis = Some((u + 1.5, d, s))), true),
                (with(&|c| c.hysteresis = Some((u, d - 1.5, s))), true),
                (with(&|c| c.hysteresis = Some((u, d, s + 0.5))), false),
            ]
        }
        "measurement_dynamics" => {
            let (f, z) = h.balance.unwrap();
            vec![
                (with(&|c| c.balance = Some((1.1 * f, z))), true),
                (with(&|c| c.balance = Some((f, 1.25 * z))), false),
            ]
        }
        _ => Vec::new(),
    }
}

fn dot_runs(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.iter().zip(y).map(|(u, v)| u * v).sum::<f64>() / x.len() as f64)
        .sum::<f64>()
        / a.len() as f64
}

/// RMS over runs, each run weighing the same (as the diagnosis's held-out RMSE).
fn rms_runs(r: &[Vec<f64>]) -> f64 {
    dot_runs(r, r).sqrt()
}

/// `d` less its least-squares fit by quasi-steady tables C_st(alpha) + C_q(alpha) q_hat
/// (piecewise linear on [`QS_NODE_DEG`] nodes, one pair for every run), the regressors seen
/// through `chain`'s delay and balance mode as the truth measures everything.
fn qs_residual(
    runs: &[RunPlan],
    times: &[Vec<f64>],
    chain: &Hidden,
    d: &[Vec<f64>],
) -> Vec<Vec<f64>> {
    let (lo, hi) = (-3.0, 33.0);
    let nodes = ((hi - lo) / QS_NODE_DEG).round() as usize + 1;
    let m = 2 * nodes;
    let hat = |a: f64| -> [(usize, f64); 2] {
        let u = ((a - lo) / QS_NODE_DEG).clamp(0.0, (nodes - 1) as f64);
        let k = (u.floor() as usize).min(nodes - 2);
        let f = u - k as f64;
        [(k, 1.0 - f), (k + 1, f)]
    };
    let delay = chain.delay_s.unwrap_or(0.0);
    // samples of warm-up before each record, for a balance mode to settle
    let warm = (2.0 * RATE_HZ) as usize;
    let designs: Vec<Vec<(usize, Vec<f64>)>> = runs
        .iter()
        .zip(times)
        .map(|(p, t)| {
            let n = t.len();
            let mut cols: std::collections::BTreeMap<usize, Vec<f64>> = Default::default();
            if p.kind == Kind::Static {
                for (i, &a) in p.points.iter().enumerate() {
                    for (j, w) in hat(a) {
                        cols.entry(j).or_insert_with(|| vec![0.0; n])[i] += w;
                    }
                }
                return cols.into_iter().collect();
            }
            let cv = CHORD_M / p.airspeed;
            let len = warm + n;
            for i in 0..len {
                let ti = (i as f64 - warm as f64) / RATE_HZ - delay;
                let (a, adot) = p.motion.at(ti);
                let q_hat = 0.5 * adot * cv;
                for (j, w) in hat(a / DEG) {
                    cols.entry(j).or_insert_with(|| vec![0.0; len])[i] += w;
                    cols.entry(nodes + j).or_insert_with(|| vec![0.0; len])[i] += w * q_hat;
                }
            }
            cols.into_iter()
                .map(|(j, z)| {
                    let z = match chain.balance {
                        Some((f, zeta)) => balance_filter(&z, f, zeta),
                        None => z,
                    };
                    (j, z[warm..].to_vec())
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
    let top = (0..m).map(|i| ata[i * m + i]).fold(0.0, f64::max);
    for i in 0..m {
        ata[i * m + i] += 1e-10 * top.max(1e-300);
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

/// y'' + 2 zeta w y' + w^2 y = w^2 u over 100 Hz samples u (linear between them), from rest
/// at u[0]; RK4, 4 steps a sample (w h <= 0.15 up to 9.5 Hz).
fn balance_filter(u: &[f64], f_hz: f64, zeta: f64) -> Vec<f64> {
    const SUB: usize = 4;
    let w = TWO_PI * f_hz;
    let h = 1.0 / (RATE_HZ * SUB as f64);
    let rhs = |y: [f64; 2], u: f64| [y[1], w * w * (u - y[0]) - 2.0 * zeta * w * y[1]];
    let mut y = [u[0], 0.0];
    let mut out = vec![u[0]];
    for i in 1..u.len() {
        let at = |k: f64| u[i - 1] + (u[i] - u[i - 1]) * k / SUB as f64;
        for k in 0..SUB {
            let kf = k as f64;
            let k1 = rhs(y, at(kf));
            let k2 = rhs(
                [y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]],
                at(kf + 0.5),
            );
            let k3 = rhs(
                [y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]],
                at(kf + 0.5),
            );
            let k4 = rhs([y[0] + h * k3[0], y[1] + h * k3[1]], at(kf + 1.0));
            y[0] += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
            y[1] += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
        }
        out.push(y[0]);
    }
    out
}

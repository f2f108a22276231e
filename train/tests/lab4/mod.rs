//! A fourth virtual lab, sharing no code with `hialpha generate`, `diagnose::testbed` or
//! `foreign_tunnel`: only the campaign format and the `hialpha` binary are common. Each case
//! is written to disk as a campaign folder, `hialpha diagnose --coefficient cm` is run on it,
//! and report.json is read back and judged against the hidden truth.
//!
//! The lab (files [`matrix`], [`truth`], [`noise`], [`campaign`]):
//! - chord 0.2 m, airspeeds 25 and 45 m/s, one 100 Hz data system (Nyquist 50 Hz);
//! - static polars up and back down in 1-deg steps (-2 to 32 deg) at both configurations;
//!   pitch oscillations 17 +- 11 deg at 0.4 / 0.8 / 1.3 / 1.8 Hz and 12 +- 5 deg at 0.6 /
//!   1.5 Hz, the same frequencies at both airspeeds (k = pi f c / V from 0.006 to 0.045, so f
//!   and k part ways); four ramps, one a canard step at a held 20 deg. No small-amplitude
//!   (derivative) oscillations: the lab flew none;
//! - every campaign carries a `canard_deg` column (settings -10 to +10 deg) and a string
//!   condition `config = "A"/"B"`, whether or not they act;
//! - truth: C = x C_att(a) + (1 - x) C_sep(a) + C_q(a) q_hat, with a steady attached fraction
//!   x0 that is a monotone piecewise-cubic (Hermite) shoulder, 1 below 9 deg, 0.5 at 17 deg,
//!   0 above 29 deg, steeper below 17 deg than above (not a logistic, tanh, cos^2 or Gaussian);
//!   pitch damping C_q that weakens as the flow separates;
//! - noise: white by kind of run, a zero offset per run, and tunnel turbulence with a 40 ms
//!   correlation time (not white).
//!
//! Hidden effects (drawn per case in [`validity`]): a Goman-Khrabrov lag of x (tau1 3-9,
//! tau2 1-4 c/V); a pure delay of the measured response (22-40 ms); a lightly damped balance
//! mode (second-order, 5-9 Hz, damping 0.08-0.2); a canard whose increment is its deflection
//! times the attached fraction (0.0025-0.0045 per deg), so that it fades as the flow separates;
//! `config = "B"` moving the stall shoulder by 2-4 deg either way; a static hysteresis whose
//! attached branch has the shoulder moved up and the separated branch moved down (2-3.5 deg),
//! switched at alpha_up rising and alpha_down falling (band 4-6 deg wide from 12.5-15 deg).
//!
//! The contract ([`contract`], the project's): exactly the hidden effects named, nothing on
//! clean data; tau1 within 15 %, tau2 within 25 % where the campaign resolves that (below),
//! else inside the report's 95 % interval, delay within 15 %, hysteresis angles within
//! 1.5 deg, balance frequency within 10 %; `control_effect` on `canard_deg`,
//! `condition_effect` on `config`; every finding's held-out `gain` >= 0.25.
//!
//! Draw validity (what the data can show; it reads the truth only, never the engine). For
//! every hidden effect, on the campaign's own runs (each run weighing the same):
//! - visible: its part of the noiseless truth (truth with it less truth without it), less
//!   what quasi-steady tables C_st(alpha) + C_q(alpha) q_hat fitted by least squares carry
//!   of it (seen through the rest of the truth's delay and balance mode), has an RMS of at
//!   least [`validity::VISIBILITY_MARGIN`] (1.5) times the measurement-error RMS, so that a
//!   perfect model adding it last gains >= 0.45;
//! - resolvable: a tolerance-sized error of its toleranced parameters in the worst direction
//!   (after its nuisance parameters, a lag's x0 place and width and its attached-minus-
//!   separated difference C_att - C_sep on a 2.5-deg table, a hysteresis's branch shift or a
//!   mode's damping, and the tables have moved to hide it) still changes the truth by at least
//!   3 noise RMS / sqrt(N_eff), N_eff the campaign's independent samples: detectable at
//!   3 sigma by the truth's own model form; and a balance mode lies below 0.8 of the Nyquist
//!   frequency. A lag's toleranced parameter here is tau1, with tau2 among its nuisance: a
//!   campaign holds the static polars, not C_att and C_sep apart, and at low k the lag's
//!   first-order response carries tau1 + tau2 times that difference, so a free difference
//!   absorbs most of a tau2 error. Whether a 25 % tau2 error is resolvable (tau1 moved too)
//!   is measured by the same rule and decides what the contract asks of tau2.
//!
//! An effect that breaks the rule is redrawn (the others kept) from the stream (seed, effect,
//! attempt), at most 20 times; every redraw is printed with its reason.

pub mod campaign;
pub mod contract;
mod lsq;
pub mod matrix;
pub mod noise;
pub mod rng;
pub mod sweep;
pub mod truth;
pub mod validity;

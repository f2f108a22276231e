//! The lab's measurement error (cm units; cl carries [`CL_SCALE`] times as much): white
//! noise by kind of run, a zero offset per run (balance re-zeroed before each run), and in
//! dynamic runs tunnel turbulence as a first-order (AR(1)) process with a 40 ms correlation
//! time, which is not white and not correlated with the motion.

use super::matrix::{Kind, RATE_HZ};
use super::rng::Rng;

/// cl's error relative to cm's.
pub const CL_SCALE: f64 = 8.0;
/// Per-run zero offset, 1 sigma.
pub const OFFSET_SD: f64 = 0.0008;
/// Turbulence, 1 sigma, and its correlation time (s).
pub const TURBULENCE_SD: f64 = 0.0012;
pub const TURBULENCE_S: f64 = 0.04;

/// White noise, 1 sigma (static points are averages of many samples).
pub fn white_sd(kind: Kind) -> f64 {
    match kind {
        Kind::Static => 0.0015,
        Kind::Oscillation => 0.0028,
        Kind::Ramp => 0.0035,
    }
}

/// RMS of the whole error of one run.
pub fn rms(kind: Kind) -> f64 {
    let turb = if kind == Kind::Static {
        0.0
    } else {
        TURBULENCE_SD
    };
    (white_sd(kind).powi(2) + OFFSET_SD.powi(2) + turb * turb).sqrt()
}

/// The error of one run's `n` samples (cm units).
pub fn draw(rng: &mut Rng, kind: Kind, n: usize) -> Vec<f64> {
    let offset = OFFSET_SD * rng.normal();
    let rho = (-1.0 / (RATE_HZ * TURBULENCE_S)).exp();
    let innov = TURBULENCE_SD * (1.0 - rho * rho).sqrt();
    let mut turb = if kind == Kind::Static {
        0.0
    } else {
        TURBULENCE_SD * rng.normal()
    };
    (0..n)
        .map(|_| {
            let e = offset + turb + white_sd(kind) * rng.normal();
            if kind != Kind::Static {
                turb = rho * turb + innov * rng.normal();
            }
            e
        })
        .collect()
}

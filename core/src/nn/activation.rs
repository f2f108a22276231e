//! The hidden-layer activation of every network: a rational approximation of `tanh`, used
//! instead of `libm::tanh` because it is several times faster, vectorises, and is the same
//! arithmetic (`+ - * /` only, no fused operations) on every target, so host and Cortex-M give
//! identical bits. The trainer (`train/src/nn`) must use exactly this function (it is public
//! for that); then a network behaves in the core as it did in training.
//!
//! `tanh_approx(x) = t P(t^2) / Q(t^2)`, `t = clamp(x, -14, 14)`, with `P` and `Q` of degree 6
//! (coefficients below). They are our own fit: weighted linear least squares iterated towards
//! the minimax solution (Loeb/Lawson iteration) of the absolute error on [0, 14], computed with
//! mpmath at 40 digits. Properties (checked by the tests on a dense grid, f64):
//! - odd, `tanh_approx(0) = 0`, continuous; non-decreasing on [-12, 12] (beyond, where
//!   tanh itself changes by less than 2e-10, the approximation's error ripple of a few 1e-11
//!   can make it dip by as much);
//! - `|tanh_approx(x) - tanh(x)| <= 6e-11` for every x (|x| > 14 included: tanh(14) is within
//!   1.4e-12 of 1);
//! - evaluated in f32 the error is dominated by f32 rounding (<= 4e-7, a few ulp).

use crate::real::Real;

/// Inputs are clamped to `[-TANH_CLAMP, TANH_CLAMP]`.
pub const TANH_CLAMP: f64 = 14.0;

/// Numerator coefficients `P[k]` of `t^(2k)`.
pub const TANH_P: [f64; 7] = [
    0.9999999999917818,
    0.14447220395958676,
    0.004908139566234074,
    5.655679125450109e-05,
    2.3025221307041212e-07,
    2.7140794666406084e-10,
    4.0369575205315045e-14,
];

/// Denominator coefficients `Q[k]` of `t^(2k)`.
pub const TANH_Q: [f64; 7] = [
    1.0,
    0.47780553723447405,
    0.03084331874223436,
    0.0005985119640060709,
    4.133827665606866e-06,
    9.470355057530349e-09,
    4.838760324558457e-12,
];

/// Rational approximation of `tanh` (see the module documentation for its accuracy).
#[inline(always)]
pub fn tanh_approx<F: Real>(x: F) -> F {
    let c = F::from_f64(TANH_CLAMP);
    // Branch-free clamp (selects), so a layer of units vectorises; `Real::min`/`max` return
    // `self` for a NaN comparison, so a NaN input stays NaN rather than being clamped.
    let t = x.min(c).max(-c);
    let u = t * t;
    let p = F::from_f64(TANH_P[0])
        + u * (F::from_f64(TANH_P[1])
            + u * (F::from_f64(TANH_P[2])
                + u * (F::from_f64(TANH_P[3])
                    + u * (F::from_f64(TANH_P[4])
                        + u * (F::from_f64(TANH_P[5]) + u * F::from_f64(TANH_P[6]))))));
    let q = F::from_f64(TANH_Q[0])
        + u * (F::from_f64(TANH_Q[1])
            + u * (F::from_f64(TANH_Q[2])
                + u * (F::from_f64(TANH_Q[3])
                    + u * (F::from_f64(TANH_Q[4])
                        + u * (F::from_f64(TANH_Q[5]) + u * F::from_f64(TANH_Q[6]))))));
    t * p / q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accurate_odd_monotone_and_bounded_in_f64() {
        let mut worst: f64 = 0.0;
        let mut prev = tanh_approx(-20.0_f64);
        let n = 400_000;
        for i in 0..=n {
            let x = -20.0 + 40.0 * i as f64 / n as f64;
            let y = tanh_approx(x);
            worst = worst.max((y - libm::tanh(x)).abs());
            if x.abs() <= 12.0 {
                assert!(y >= prev, "not monotone at {x}");
            }
            assert_eq!(tanh_approx(-x), -y);
            prev = y;
        }
        assert!(worst <= 6e-11, "max error {worst}");
        assert_eq!(tanh_approx(0.0_f64), 0.0);
        assert!(tanh_approx(f64::NAN).is_nan());
        assert_eq!(tanh_approx(1e300_f64), tanh_approx(14.0_f64));
    }

    #[test]
    fn accurate_in_f32() {
        let mut worst: f64 = 0.0;
        for i in 0..=100_000 {
            let x = -16.0 + 32.0 * i as f32 / 100_000.0;
            let y = tanh_approx(x);
            worst = worst.max((f64::from(y) - libm::tanh(f64::from(x))).abs());
        }
        assert!(worst <= 4e-7, "max error {worst}");
    }
}

//! The Goman-Khrabrov separation-lag update used by every strip.
//!
//! The core's `crate::separation_lag::lag_update`, re-exported, and [`lag_step`], the same
//! update from `a = dt / tau` (what the aircraft's strips use). Contract: `tau dx/dt + x = u(t)` with `u` varying
//! linearly from `u_start` to `u_end` over the step (first-order hold); the update is the
//! exact solution `x_end = u_end + (x - u_start) E - (u_end - u_start) (tau / dt) (1 - E)`,
//! `E = exp(-dt / tau)`. Stable for any step; tau -> 0 gives `x_end = u_end`.

pub use crate::separation_lag::lag_update;

use crate::real::Real;

/// Largest `a = dt / tau` served by the series of [`lag_step`] (beyond it, `exp_m1`).
const SERIES_MAX: f64 = 0.1;

/// `(-1)^(k+1) / (k+1)!`, k = 0..10: the series of `h(a) = (exp(-a) - 1) / a` in `a`.
const H_COEFFS: [f64; 11] = [
    -1.0,
    1.0 / 2.0,
    -1.0 / 6.0,
    1.0 / 24.0,
    -1.0 / 120.0,
    1.0 / 720.0,
    -1.0 / 5040.0,
    1.0 / 40320.0,
    -1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    -1.0 / 39_916_800.0,
];

/// [`lag_update`] given `a = dt / tau` instead of `tau` and `dt` (the aircraft forms `a`
/// without a division): `x_end = x + (E - 1)(x - u_start) + g (u_end - u_start)`,
/// `E = exp(-a)`, `g = 1 + (E - 1)/a`. For `0 < a <= 0.1` (every strip in flight: a is about
/// 0.02 at 5 ms steps) `h = (E - 1)/a` comes from its Taylor series to a^10 (the first
/// neglected term is below 0.1^11 / 12! < 3e-20, under the rounding of h), so that
/// `E - 1 = a h` and `g = 1 + h` need neither `exp_m1` nor a division; larger `a` uses
/// `exp_m1`. Guards as in `lag_update`: `a` not positive (no time on the scale of the lag)
/// keeps `x`, `a` infinite (no lag) gives `u_end`. Agrees with `lag_update` to a few ulp
/// (tested).
#[inline]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN-catching comparisons on purpose
pub fn lag_step<F: Real>(x: F, u_start: F, u_end: F, a: F) -> F {
    if !(a > F::ZERO) {
        return x;
    }
    if !a.is_finite() {
        return u_end;
    }
    let (em1, g) = if a <= F::from_f64(SERIES_MAX) {
        let mut h = F::from_f64(H_COEFFS[10]);
        for c in H_COEFFS[..10].iter().rev() {
            h = F::from_f64(*c) + a * h;
        }
        (a * h, F::ONE + h)
    } else {
        let em1 = (-a).exp_m1();
        (em1, F::ONE + em1 / a)
    };
    x + em1 * (x - u_start) + g * (u_end - u_start)
}

#[cfg(test)]
mod tests {
    use super::{lag_step, lag_update};

    #[test]
    fn matches_closed_form_for_a_ramp() {
        // u(t) = 2 t, x(0) = 0, tau = 0.5: x(t) = 2 (t - tau) + 2 tau e^{-t/tau}.
        let (tau, dt) = (0.5_f64, 0.01);
        let mut x = 0.0;
        for k in 0..100 {
            let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
            x = lag_update(x, 2.0 * t0, 2.0 * t1, tau, dt);
        }
        let t = 1.0;
        let exact = 2.0 * (t - tau) + 2.0 * tau * (-t / tau).exp();
        assert!((x - exact).abs() < 1e-12, "{x} vs {exact}");
        assert_eq!(lag_update(0.3, 0.0, 1.0, 0.0, 0.01), 1.0);
    }

    #[test]
    fn lag_step_agrees_with_lag_update() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst: f64 = 0.0;
        for k in 0..100_000 {
            let (x, u0, u1) = (next(), next(), next());
            // a from 1e-9 to 10, log-uniform, and around the switch at 0.1.
            let a = if k % 10 == 0 {
                0.1 * (1.0 + (next() - 0.5) * 1e-6)
            } else {
                10f64.powf(-9.0 + 10.0 * next())
            };
            let dt = 0.005;
            let exact = lag_update(x, u0, u1, dt / a, dt);
            let d = (lag_step(x, u0, u1, a) - exact).abs();
            worst = worst.max(d);
        }
        // States and inputs are O(1): a few ulp of 1.
        assert!(worst < 2e-15, "worst {worst:e}");
        assert_eq!(lag_step(0.3, 0.0, 1.0, 0.0), 0.3);
        assert_eq!(lag_step(0.3, 0.0, 1.0, f64::INFINITY), 1.0);
        assert_eq!(lag_step(0.3, 0.0, 1.0, f64::NAN), 0.3);
        let d32 =
            (lag_step(0.2_f32, 0.4, 0.9, 0.02) - lag_update(0.2_f32, 0.4, 0.9, 0.25, 0.005)).abs();
        assert!(d32 < 1e-6, "{d32}");
    }
}

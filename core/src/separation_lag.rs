//! Goman-Khrabrov separation-lag (state-space) model.
//!
//! The internal state `x` in [0, 1] is the position of the separation point (1 attached,
//! 0 fully separated). It follows its quasi-steady value `x0` with a lag:
//!
//! `tau1 dx/dt + x = x0(alpha - tau2 dalpha/dt)`,
//!
//! with `tau1`, `tau2` in units of the convective time `c/V`, so `tau1_s = tau1 c/V` and the
//! argument is `alpha - tau2 (c/V) alphadot = alpha - 2 tau2 alphadot_hat`. The coefficient is
//!
//! `C = C_st(alpha) + c_delta(alpha) (x - x0(alpha)) + C_q(alpha) q_hat`,
//!
//! so in steady flow (`x = x0(alpha)`) it is the static curve, and `c_delta = dC/dx` at frozen
//! alpha. Source of the model: Goman & Khrabrov (1994), J. Aircraft 31(5); the form used here is
//! the one Ignatyev & Khrabrov calls the state-space model.
//!
//! The state update ([`lag_update`]) is the exact solution of the linear ODE over the step with
//! the forcing interpolated linearly in time between the step's ends (first-order hold), and
//! the lag time frozen at its end-of-step value. It is stable for every step `h > 0` and every
//! `tau1 >= 0`; `tau1 = 0` gives `x = x0` exactly (the quasi-steady model).

use crate::real::Real;
use crate::serial::Codec;
use crate::table::Table1;

/// State of the separation-lag model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LagState<F> {
    /// Separation state x (1 attached, 0 separated).
    pub x: F,
    /// Forcing `x0(alpha - 2 tau2 alphadot_hat)` at the end of the last step.
    pub u_prev: F,
}

impl<F: Real> LagState<F> {
    pub(crate) const REALS: usize = 2;

    pub(crate) fn codec<C: Codec<F>>(&mut self, c: &mut C) {
        c.real(&mut self.x);
        c.real(&mut self.u_prev);
    }
}

/// Tables (functions of alpha in rad) and characteristic times of the model.
#[derive(Clone, Copy, Debug)]
pub struct SeparationLagParams<'a, F> {
    /// Quasi-steady separation state x0(alpha), in [0, 1].
    pub x0: Table1<'a, F>,
    /// Static coefficient C_st(alpha).
    pub c_static: Table1<'a, F>,
    /// Sensitivity dC/dx at frozen alpha.
    pub c_delta: Table1<'a, F>,
    /// Pitch-rate derivative dC/d(q_hat).
    pub c_q: Table1<'a, F>,
    /// Relaxation time of the separation point, in units of c/V (>= 0).
    pub tau1: F,
    /// Time delay of the separation point due to the motion, in units of c/V.
    pub tau2: F,
}

impl<F: Real> SeparationLagParams<'_, F> {
    /// True when tau1 is finite and >= 0 and tau2 finite.
    pub fn is_valid(&self) -> bool {
        self.tau1.is_finite() && self.tau1 >= F::ZERO && self.tau2.is_finite()
    }

    /// The forcing `x0(alpha - 2 tau2 alphadot_hat)` of the state equation, and whether the
    /// table was clamped.
    #[inline]
    pub fn forcing(&self, alpha_rad: F, alpha_dot_hat: F, tau2: F) -> (F, bool) {
        let l = self.x0.eval(alpha_rad - F::TWO * tau2 * alpha_dot_hat);
        (l.value, l.clamped)
    }

    /// The coefficient for state `x` at `alpha_rad`, `q_hat`; and whether a table was clamped.
    #[inline]
    pub fn output(&self, x: F, alpha_rad: F, q_hat: F) -> (F, bool) {
        // One search serves every table on the same abscissa.
        let p = self.c_static.position(alpha_rad);
        let st = self.c_static.at(&p);
        let dc = self.c_delta.eval_at(&self.c_static, &p, alpha_rad);
        let x0 = self.x0.eval_at(&self.c_static, &p, alpha_rad);
        let cq = self.c_q.eval_at(&self.c_static, &p, alpha_rad);
        (
            st.value + dc.value * (x - x0.value) + cq.value * q_hat,
            st.clamped || dc.clamped || x0.clamped || cq.clamped,
        )
    }
}

/// Exact first-order-hold update of `tau dx/dt + x = u(t)` over a step of `dt_s` seconds,
/// `u` linear from `u_start` to `u_end`, constant `tau_s >= 0` (seconds). With `a = dt/tau`,
/// `E = exp(-a)` and `g = 1 - (1 - E)/a`:
///
/// `x_end = x + (E - 1)(x - u_start) + g (u_end - u_start)`.
///
/// `E - 1` is computed with `exp_m1`, so small `a` (short steps, long lags) keeps full
/// accuracy; `a -> inf` (`tau_s = 0` or a very long step) gives `x_end = u_end` exactly, and
/// `a = 0` (no time passes, or an infinite lag) gives `x_end = x`. A negative `tau_s` is
/// treated as 0, a non-positive `dt_s` as no time passing. Never produces NaN from finite
/// inputs.
#[inline]
pub fn lag_update<F: Real>(x: F, u_start: F, u_end: F, tau_s: F, dt_s: F) -> F {
    if !is_positive(dt_s) {
        return x;
    }
    if !is_positive(tau_s) {
        return u_end;
    }
    let a = dt_s / tau_s;
    if !is_positive(a) {
        // dt/tau underflowed: no measurable time passes on the scale of the lag.
        return x;
    }
    if !a.is_finite() {
        return u_end;
    }
    let em1 = (-a).exp_m1(); // E - 1, in [-1, 0)
    let g = F::ONE + em1 / a; // 1 - (1 - E)/a, in [0, 1)
    x + em1 * (x - u_start) + g * (u_end - u_start)
}

/// `v > 0`, false for NaN.
#[inline]
fn is_positive<F: Real>(v: F) -> bool {
    v > F::ZERO
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RK4 on tau x' + x = u(t) with many small substeps.
    fn rk4(x0: f64, u: &dyn Fn(f64) -> f64, tau: f64, t0: f64, t1: f64, n: usize) -> f64 {
        let h = (t1 - t0) / n as f64;
        let f = |t: f64, x: f64| (u(t) - x) / tau;
        let mut x = x0;
        for i in 0..n {
            let t = t0 + i as f64 * h;
            let k1 = f(t, x);
            let k2 = f(t + h / 2.0, x + h / 2.0 * k1);
            let k3 = f(t + h / 2.0, x + h / 2.0 * k2);
            let k4 = f(t + h, x + h * k3);
            x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        x
    }

    #[test]
    fn exact_for_linear_forcing_against_rk4() {
        // Over one step the FOH solution is exact for linear u: compare with a fine RK4.
        for &(tau, h) in &[
            (0.3, 0.01),
            (0.3, 2.0),
            (5.0, 0.7),
            (1e-3, 1.0),
            (100.0, 1e-4),
        ] {
            let (ua, ub) = (0.2, 0.9);
            let u = move |t: f64| ua + (ub - ua) * t / h;
            let exact = lag_update(0.7, ua, ub, tau, h);
            let n = ((h / tau).max(1.0) * 2000.0) as usize;
            let reference = rk4(0.7, &u, tau, 0.0, h, n);
            assert!(
                (exact - reference).abs() < 1e-11,
                "tau {tau} h {h}: {exact} {reference}"
            );
        }
    }

    #[test]
    fn sinusoidal_forcing_converges_to_fine_rk4() {
        // A sinusoid is not piecewise linear, so FOH has an O(h^2) error that must vanish.
        let tau = 0.4;
        let u = |t: f64| 0.5 + 0.4 * libm::sin(3.0 * t);
        let reference = rk4(0.1, &u, tau, 0.0, 4.0, 400_000);
        let mut prev_err = f64::INFINITY;
        for &n in &[40usize, 80, 160, 320, 640, 1280] {
            let h = 4.0 / n as f64;
            let mut x = 0.1;
            for i in 0..n {
                x = lag_update(x, u(i as f64 * h), u((i + 1) as f64 * h), tau, h);
            }
            let err = (x - reference).abs();
            assert!(err < prev_err / 3.0, "n {n}: err {err} prev {prev_err}");
            prev_err = err;
        }
        assert!(prev_err < 4e-6, "{prev_err}");
    }

    #[test]
    fn limits() {
        // tau = 0 is quasi-steady exactly; tau -> 0 converges to it.
        assert_eq!(lag_update(0.3, 0.1, 0.8, 0.0, 0.01), 0.8);
        assert_eq!(lag_update(0.3, 0.1, 0.8, -1.0, 0.01), 0.8);
        let near = lag_update(0.3, 0.1, 0.8, 1e-9, 0.01);
        assert!((near - 0.8).abs() < 1e-6);
        // Zero-length step / infinite lag: no change.
        assert_eq!(lag_update(0.3, 0.1, 0.8, 1.0, 0.0), 0.3);
        assert_eq!(lag_update(0.3, 0.1, 0.8, f64::INFINITY, 1.0), 0.3);
        assert_eq!(lag_update(0.3, 0.1, 0.8, 1.0, f64::INFINITY), 0.8);
        // Steady state is a fixed point.
        assert_eq!(lag_update(0.6, 0.6, 0.6, 2.0, 0.1), 0.6);
        // f32 stays accurate for a short step on a long lag (where 1 - exp(-a) would cancel).
        let x32 = lag_update(0.0_f32, 1.0, 1.0, 1000.0, 1e-3);
        assert!((x32 - 1e-6).abs() < 1e-12, "{x32}");
    }

    #[test]
    fn stable_for_any_step() {
        for k in -12..12 {
            let h = libm::pow(10.0, k as f64);
            let x = lag_update(5.0, -3.0, 2.0, 0.37, h);
            assert!(x.is_finite() && (-3.0..=5.0).contains(&x), "h {h}: {x}");
        }
    }
}

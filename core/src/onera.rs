//! ONERA dynamic-stall model (Tran & Petot 1981; Petot 1989), the deep-stall model of the
//! Sibilski's paper, in the form implemented here.
//!
//! Time is the reduced time `tau = 2 V t / c` (`'` is `d/dtau`; so `alpha' = alphadot c / 2V
//! = alphadot_hat`). With the static curve `C_st(alpha)` and its linear (attached-flow)
//! extension `C_lin(alpha)`, the distance `dC = C_lin(alpha) - C_st(alpha)` drives the stall
//! part. The coefficient is `C = C1 + C2`:
//!
//! - linear (circulatory) part, first order:
//!   `C1 = s alpha' + C_g`,  `C_g' + lambda C_g = lambda (C_lin(alpha) + sigma alpha')`;
//! - stall part, second order:
//!   `C2'' + a C2' + r C2 = -(r dC + e dC')`,
//!   `a = a0 + a2 dC^2`, `r = (r0 + r2 dC^2)^2`, `e = e2 dC^2`.
//!
//! In steady flow `C_g = C_lin + sigma alpha'`, `C2 = -dC`, hence `C = C_st(alpha) + (s + sigma)
//! alpha'`; at rest it is the static curve.
//!
//! ## Discretisation
//! Over a step the inputs (`C_lin + sigma alpha'` and `dC`) are linear in reduced time between
//! the step's ends (first-order hold; so `dC'` is the secant of `dC`, constant over the step),
//! and `a`, `r`, `e` are frozen at the mid-step `dC = (dC_start + dC_end) / 2`; the step length
//! in reduced time uses the end-of-step airspeed. The first-order part is then solved exactly by
//! [`crate::separation_lag::lag_update`] (lag `1 / lambda`), the second-order part exactly by
//! [`crate::second_order::Propagator`] (the exponential of the augmented 4x4 matrix of
//! `(w, w', p, p')`) applied to the deviation `w = C2 + dC` from the quasi-steady stall part,
//! which obeys `w'' + a w' + r w = (a - e) dC'` (constant over a step), so a steady state stays
//! exactly steady. Both are stable for any
//! step when `lambda >= 0`, `a >= 0`, `r >= 0` (guaranteed by [`OneraParams::check`]). A
//! step so long that the matrix norm overflows is replaced by the limit of the exact solution
//! for an infinitely long step: the steady state at the end sample.

use crate::real::Real;
use crate::second_order::Propagator;
use crate::separation_lag::lag_update;
use crate::serial::Codec;
use crate::table::Table1;

/// Parameters of the ONERA model for one coefficient (all dimensionless, per unit reduced time
/// `2Vt/c` where a rate).
#[derive(Clone, Copy, Debug)]
pub struct OneraParams<'a, F> {
    /// Static coefficient C_st(alpha).
    pub c_static: Table1<'a, F>,
    /// Linear (attached-flow) extension C_lin(alpha) of the static curve.
    pub c_linear: Table1<'a, F>,
    /// lambda: rate of the circulatory lag (>= 0).
    pub lambda: F,
    /// s: apparent-mass (non-circulatory) gain on alpha'.
    pub s: F,
    /// sigma: circulatory gain on alpha'.
    pub sigma: F,
    /// a0: damping of the stall part at dC = 0 (>= 0).
    pub a0: F,
    /// a2: damping growth with dC^2 (>= 0).
    pub a2: F,
    /// r0: square root of the stall-part stiffness at dC = 0.
    pub r0: F,
    /// r2: growth of sqrt(r) with dC^2.
    pub r2: F,
    /// e2: gain of the dC' forcing per dC^2.
    pub e2: F,
}

/// Why ONERA parameters were refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OneraParamError {
    /// A scalar parameter is NaN or infinite.
    NonFinite,
    /// lambda, a0 or a2 is negative (the model would not be stable).
    Negative,
}

/// State of the ONERA model: `C_g`, `C2`, `C2'` and the inputs at the end of the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OneraState<F> {
    /// Circulatory part C_g.
    pub c_gamma: F,
    /// Stall part C2.
    pub c2: F,
    /// dC2/dtau.
    pub c2_dot: F,
    /// `C_lin(alpha) + sigma alpha'` at the end of the last step.
    pub forcing_prev: F,
    /// `dC` at the end of the last step.
    pub dc_prev: F,
}

impl<F: Real> OneraState<F> {
    pub(crate) const REALS: usize = 5;

    pub(crate) fn codec<C: Codec<F>>(&mut self, c: &mut C) {
        c.real(&mut self.c_gamma);
        c.real(&mut self.c2);
        c.real(&mut self.c2_dot);
        c.real(&mut self.forcing_prev);
        c.real(&mut self.dc_prev);
    }
}

/// Instantaneous inputs of the model at one sample.
struct Inputs<F> {
    forcing: F,
    dc: F,
    clamped: bool,
}

impl<F: Real> OneraParams<'_, F> {
    /// Checks the scalars: finite, and `lambda`, `a0`, `a2` >= 0.
    pub fn check(&self) -> Result<(), OneraParamError> {
        let all = [
            self.lambda,
            self.s,
            self.sigma,
            self.a0,
            self.a2,
            self.r0,
            self.r2,
            self.e2,
        ];
        if !all.iter().all(|v| v.is_finite()) {
            return Err(OneraParamError::NonFinite);
        }
        if self.lambda < F::ZERO || self.a0 < F::ZERO || self.a2 < F::ZERO {
            return Err(OneraParamError::Negative);
        }
        Ok(())
    }

    fn inputs(&self, alpha_rad: F, alpha_dot_hat: F) -> Inputs<F> {
        let p = self.c_static.position(alpha_rad);
        let st = self.c_static.at(&p);
        let lin = self.c_linear.eval_at(&self.c_static, &p, alpha_rad);
        Inputs {
            forcing: lin.value + self.sigma * alpha_dot_hat,
            dc: lin.value - st.value,
            clamped: st.clamped || lin.clamped,
        }
    }

    /// Damping `a`, stiffness `r` and forcing gain `e` at `dc`.
    pub fn coefficients(&self, dc: F) -> (F, F, F) {
        let d2 = dc * dc;
        let sr = self.r0 + self.r2 * d2;
        (self.a0 + self.a2 * d2, sr * sr, self.e2 * d2)
    }

    /// The steady state at `alpha_rad` with constant `alpha_dot_hat`, its coefficient, and
    /// whether a table was clamped.
    pub fn steady(&self, alpha_rad: F, alpha_dot_hat: F) -> (OneraState<F>, F, bool) {
        let i = self.inputs(alpha_rad, alpha_dot_hat);
        let st = OneraState {
            c_gamma: i.forcing,
            c2: -i.dc,
            c2_dot: F::ZERO,
            forcing_prev: i.forcing,
            dc_prev: i.dc,
        };
        (st, self.output(&st, alpha_dot_hat), i.clamped)
    }

    fn output(&self, st: &OneraState<F>, alpha_dot_hat: F) -> F {
        self.s * alpha_dot_hat + st.c_gamma + st.c2
    }

    /// Advances `st` over `dtau` units of reduced time (`2 V dt / c`) to the sample
    /// (`alpha_rad`, `alpha_dot_hat`) at the end of the step; returns the coefficient and
    /// whether a table was clamped. Never fails; `dtau <= 0` leaves the dynamic part as it is.
    pub fn step(
        &self,
        st: &mut OneraState<F>,
        alpha_rad: F,
        alpha_dot_hat: F,
        dtau: F,
    ) -> (F, bool) {
        let i = self.inputs(alpha_rad, alpha_dot_hat);
        if dtau <= F::ZERO {
            return (self.output(st, alpha_dot_hat), i.clamped);
        }
        // Linear part: exact FOH first-order lag with time constant 1/lambda (reduced time).
        let tau_lag = if self.lambda > F::ZERO {
            F::ONE / self.lambda
        } else {
            // lambda = 0: C_g frozen (an infinite lag).
            F::MAX
        };
        st.c_gamma = lag_update(st.c_gamma, st.forcing_prev, i.forcing, tau_lag, dtau);
        // Stall part.
        let dc0 = st.dc_prev;
        let dc1 = i.dc;
        let (a, r, e) = self.coefficients(F::HALF * (dc0 + dc1));
        // In the deviation w = C2 + dC from the quasi-steady stall part the forcing is the
        // constant (a - e) dC' (dC linear over the step), so a steady state stays exactly steady:
        // w'' + a w' + r w = (a - e) dC'.
        let dc_dot = (dc1 - dc0) / dtau;
        let next = Propagator::new(a, r, dtau)
            .map(|p| p.apply(st.c2 + dc0, st.c2_dot + dc_dot, (a - e) * dc_dot, F::ZERO))
            .map(|(w, wd)| (w - dc1, wd - dc_dot))
            .filter(|(y, yd)| y.is_finite() && yd.is_finite());
        match next {
            Some((c2, c2d)) => {
                st.c2 = c2;
                st.c2_dot = c2d;
            }
            None => {
                // Infinitely long step (norm overflow): the exact solution's limit.
                st.c2 = -dc1;
                st.c2_dot = F::ZERO;
                st.c_gamma = i.forcing;
            }
        }
        st.forcing_prev = i.forcing;
        st.dc_prev = dc1;
        (self.output(st, alpha_dot_hat), i.clamped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use libm::{cos, exp, sin, sqrt};

    const X: [f64; 4] = [0.0, 0.2, 0.4, 1.0];
    const LIN: [f64; 4] = [0.0, 1.2, 2.4, 6.0];
    // Static curve = linear one until 0.2, then D = 0.5 below it from 0.4 on.
    const ST: [f64; 4] = [0.0, 1.2, 1.9, 5.5];

    fn params(a0: f64, r0: f64, e2: f64) -> OneraParams<'static, f64> {
        OneraParams {
            c_static: Table1::new(&X, &ST).unwrap(),
            c_linear: Table1::new(&X, &LIN).unwrap(),
            lambda: 0.17,
            s: 1.5,
            sigma: 0.3,
            a0,
            a2: 0.0,
            r0,
            r2: 0.0,
            e2,
        }
    }

    /// An alpha step from attached (dC = 0) to stalled (dC = D) over a tiny interval, then held:
    /// C_g is a first-order step response, C2 the second-order one plus the impulse response of
    /// the e dC' term (with e frozen at the mid-step dC, D/2).
    #[test]
    fn step_response_matches_the_analytic_solution() {
        let (a, sr, e2, d) = (0.3, 0.5, -0.8, 0.5);
        let p = params(a, sr, e2);
        assert!(p.check().is_ok());
        let r = sr * sr;
        let (st0, c0, _) = p.steady(0.1, 0.0);
        assert!((c0 - 0.6).abs() < 1e-15 && st0.c2 == 0.0);
        let mut st = st0;
        let eps = 1e-8;
        p.step(&mut st, 0.5, 0.0, eps);
        let (lin0, lin1) = (0.6, 3.0);
        let (zw, wd) = (a / 2.0, sqrt(r - a * a / 4.0));
        let e = e2 * (d / 2.0) * (d / 2.0);
        let analytic = |t: f64| {
            let cg = lin1 + (lin0 - lin1) * exp(-0.17 * t);
            let step = 1.0 - exp(-zw * t) * (cos(wd * t) + zw / wd * sin(wd * t));
            let impulse = exp(-zw * t) * sin(wd * t) / wd;
            cg - d * step - e * d * impulse
        };
        let mut t = eps;
        for i in 0..300 {
            let h = [0.05, 0.3, 1.1][i % 3];
            let (c, clamped) = p.step(&mut st, 0.5, 0.0, h);
            assert!(!clamped);
            t += h;
            let expect = analytic(t - eps / 2.0);
            assert!((c - expect).abs() < 1e-7, "tau {t}: {c} vs {expect}");
        }
        // Long after: the static value.
        assert!((st.c_gamma + st.c2 - 2.5).abs() < 1e-6);
    }

    /// The full nonlinear model (a, r, e functions of dC) under a sinusoidal alpha converges to
    /// a fine RK4 solution of its differential equations as the step shrinks.
    #[test]
    fn sinusoidal_motion_converges_to_fine_rk4() {
        let mut p = params(0.25, 0.2, -0.6);
        p.a2 = 0.4;
        p.r2 = 0.3;
        let (a0, amp, k) = (0.3, 0.15, 0.12);
        let alpha = |t: f64| a0 + amp * sin(k * t);
        let alpha_d = |t: f64| amp * k * cos(k * t);
        let t_end = 60.0;
        // RK4 on (C_g, C2, C2') with dC' = (slope_lin - slope_st) alpha'.
        let rhs = |t: f64, y: [f64; 3]| {
            let (al, ad) = (alpha(t), alpha_d(t));
            let (lin, st) = (p.c_linear.eval(al), p.c_static.eval(al));
            let dc = lin.value - st.value;
            let dc_d = (lin.slope - st.slope) * ad;
            let (a, r, e) = p.coefficients(dc);
            [
                p.lambda * (lin.value + p.sigma * ad - y[0]),
                y[2],
                -a * y[2] - r * y[1] - (r * dc + e * dc_d),
            ]
        };
        let (s0, _, _) = p.steady(alpha(0.0), alpha_d(0.0));
        let mut y = [s0.c_gamma, s0.c2, s0.c2_dot];
        let n = 600_000;
        let h = t_end / n as f64;
        for i in 0..n {
            let t = i as f64 * h;
            let add = |y: [f64; 3], k: [f64; 3], f: f64| {
                [y[0] + f * k[0], y[1] + f * k[1], y[2] + f * k[2]]
            };
            let k1 = rhs(t, y);
            let k2 = rhs(t + h / 2.0, add(y, k1, h / 2.0));
            let k3 = rhs(t + h / 2.0, add(y, k2, h / 2.0));
            let k4 = rhs(t + h, add(y, k3, h));
            for j in 0..3 {
                y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
        let reference = p.s * alpha_d(t_end) + y[0] + y[1];
        // Second order until the kinks of the piecewise-linear tables dominate (~1e-7).
        let mut prev = f64::INFINITY;
        let mut first = None;
        for &steps in &[200usize, 400, 800, 1600] {
            let h = t_end / steps as f64;
            let mut st = s0;
            let mut c = 0.0;
            for i in 1..=steps {
                let t = i as f64 * h;
                c = p.step(&mut st, alpha(t), alpha_d(t), h).0;
            }
            let err = (c - reference).abs();
            assert!(err < prev, "{steps} steps: err {err} prev {prev}");
            first.get_or_insert(err);
            prev = err;
        }
        assert!(prev < first.unwrap() / 20.0 && prev < 5e-7, "{prev}");
    }

    #[test]
    fn steady_state_is_the_static_curve_and_stays_exactly() {
        let p = params(0.3, 0.5, -0.8);
        for al in [0.05, 0.3, 0.45, 0.9] {
            let (mut st, c, _) = p.steady(al, 0.0);
            assert!((c - p.c_static.eval(al).value).abs() < 1e-15);
            for h in [0.01, 1.0, 1e6] {
                assert_eq!(p.step(&mut st, al, 0.0, h).0, c);
            }
        }
    }

    #[test]
    fn parameter_checks() {
        let mut p = params(0.3, 0.5, -0.8);
        p.lambda = -1.0;
        assert_eq!(p.check(), Err(OneraParamError::Negative));
        p.lambda = f64::NAN;
        assert_eq!(p.check(), Err(OneraParamError::NonFinite));
    }
}

//! ONERA dynamic-stall model (Tran & Petot 1981; Petot 1989), the deep-stall model of the
//! second seed (Sibilski), in the form implemented here.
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
//! `(C2, C2', p, p')`, `p` the forcing). Both are stable for any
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
        let st = self.c_static.eval(alpha_rad);
        let lin = self.c_linear.eval(alpha_rad);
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

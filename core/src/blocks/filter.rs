//! Second-order measurement filter (the balance or sensor dynamics):
//! `y'' + 2 zeta wn y' + wn^2 y = wn^2 u`, `wn = 2 pi natural_frequency_hz`, unit static gain,
//! time in seconds. Discretised exactly for input linear in time over each step
//! ([`crate::second_order::Propagator`] applied to the deviation `y - u`); the propagator depends only on (zeta, wn, dt) and is
//! kept in the state for the last step size, so constant-step runs compute it once.

use crate::real::Real;
use crate::second_order::Propagator;
use crate::serial::Codec;

/// Filter parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterParams<F> {
    /// Undamped natural frequency (Hz), > 0.
    pub natural_frequency_hz: F,
    /// Damping ratio, >= 0.
    pub damping_ratio: F,
}

/// Filter state: output, its rate, the last input, and the cached propagator.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FilterState<F> {
    /// Filtered value y.
    pub y: F,
    /// dy/dt (1/s).
    pub y_dot: F,
    /// Input at the end of the last step.
    pub u_prev: F,
    /// Step size the cached propagator is for (0: none).
    pub cached_dt_s: F,
    /// Cached propagator rows.
    pub cached: Propagator<F>,
}

impl<F: Real> FilterState<F> {
    pub(crate) const REALS: usize = 4 + 8;

    pub(crate) fn codec<C: Codec<F>>(&mut self, c: &mut C) {
        c.real(&mut self.y);
        c.real(&mut self.y_dot);
        c.real(&mut self.u_prev);
        c.real(&mut self.cached_dt_s);
        for v in self.cached.m.iter_mut().flat_map(|r| r.iter_mut()) {
            c.real(v);
        }
    }
}

impl<F: Real> FilterParams<F> {
    /// True when the frequency is finite and > 0 and the damping finite and >= 0.
    pub fn is_valid(&self) -> bool {
        self.natural_frequency_hz.is_finite()
            && self.natural_frequency_hz > F::ZERO
            && self.damping_ratio.is_finite()
            && self.damping_ratio >= F::ZERO
    }

    fn wn(&self) -> F {
        F::TWO * F::PI * self.natural_frequency_hz
    }

    /// Steady state at input `u`: `y = u`, `y' = 0`.
    pub fn initial(&self, u: F) -> FilterState<F> {
        FilterState {
            y: u,
            y_dot: F::ZERO,
            u_prev: u,
            cached_dt_s: F::ZERO,
            cached: Propagator::default(),
        }
    }

    /// Advances over `dt_s` (> 0) to input `u`; returns the filtered value. If the propagator
    /// cannot be formed (a step so long that `wn^2 dt` overflows), the output settles to `u`
    /// (the limit of the exact solution for an infinitely long step).
    pub fn step(&self, st: &mut FilterState<F>, u: F, dt_s: F) -> F {
        let wn = self.wn();
        let (a, r) = (F::TWO * self.damping_ratio * wn, wn * wn);
        if st.cached_dt_s != dt_s {
            match Propagator::new(a, r, dt_s) {
                Some(p) => {
                    st.cached = p;
                    st.cached_dt_s = dt_s;
                }
                None => {
                    *st = self.initial(u);
                    return u;
                }
            }
        }
        // In the deviation w = y - u(t) the forcing is the constant -a u' (u linear over the
        // step), so a steady state stays exactly steady.
        let u_dot = (u - st.u_prev) / dt_s;
        let w0 = st.y - st.u_prev;
        let wd0 = st.y_dot - u_dot;
        let (w, wd) = st.cached.apply(w0, wd0, -(a * u_dot), F::ZERO);
        let (y, yd) = (u + w, wd + u_dot);
        if y.is_finite() && yd.is_finite() {
            st.y = y;
            st.y_dot = yd;
        } else {
            *st = self.initial(u);
        }
        st.u_prev = u;
        st.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use libm::{cos, exp, sin, sqrt};

    #[test]
    fn unit_step_response_is_the_analytic_one() {
        let p = FilterParams {
            natural_frequency_hz: 5.0,
            damping_ratio: 0.4,
        };
        let wn = 2.0 * core::f64::consts::PI * 5.0;
        let (z, wd) = (0.4, wn * sqrt(1.0 - 0.16));
        let analytic = |t: f64| 1.0 - exp(-z * wn * t) * (cos(wd * t) + z * wn / wd * sin(wd * t));
        // The step: u jumps 0 -> 1 over a tiny first interval, then holds.
        let mut st = p.initial(0.0);
        let eps = 1e-9;
        p.step(&mut st, 1.0, eps);
        let mut t = eps;
        for i in 0..400 {
            let dt = if i % 3 == 0 { 1e-3 } else { 2.5e-3 }; // variable steps
            let y = p.step(&mut st, 1.0, dt);
            t += dt;
            assert!((y - analytic(t - eps / 2.0)).abs() < 1e-8, "t {t}: {y}");
        }
        // Steady state and static gain 1.
        let mut st = p.initial(0.7);
        assert_eq!(p.step(&mut st, 0.7, 0.01), 0.7);
        // An overflowing step settles to the input; never NaN.
        let mut st = p.initial(0.0);
        assert_eq!(p.step(&mut st, 2.0, 1e300), 2.0);
    }
}

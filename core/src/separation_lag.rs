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
        self.x0.value(alpha_rad - F::TWO * tau2 * alpha_dot_hat)
    }

    /// The coefficient for state `x` at `alpha_rad`, `q_hat`; and whether a table was clamped.
    // Always inlined: a step calls it once, and the call's register saves cost more than its
    // interpolations.
    #[inline(always)]
    pub fn output(&self, x: F, alpha_rad: F, q_hat: F) -> (F, bool) {
        // One search serves every table on the same abscissa.
        let p = self.c_static.position(alpha_rad);
        let (st, c1) = self.c_static.value_at(&p);
        let (dc, c2) = self.c_delta.value_at_or(&self.c_static, &p, alpha_rad);
        let (x0, c3) = self.x0.value_at_or(&self.c_static, &p, alpha_rad);
        let (cq, c4) = self.c_q.value_at_or(&self.c_static, &p, alpha_rad);
        (st + dc * (x - x0) + cq * q_hat, c1 || c2 || c3 || c4)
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
/// inputs. It is `LagPropagator::new(tau_s, dt_s).apply(x, u_start, u_end)`.
#[inline]
pub fn lag_update<F: Real>(x: F, u_start: F, u_end: F, tau_s: F, dt_s: F) -> F {
    LagPropagator::new(tau_s, dt_s).apply(x, u_start, u_end)
}

/// The part of [`lag_update`] that depends only on the lag `tau_s` (s) and the step `dt_s`
/// (s): which of its three cases applies and, for a proper lag, `E - 1 = exp_m1(-dt/tau)`
/// and `g = 1 - (1 - E)/a` (both dimensionless). Computing it once and applying it to many
/// `(x, u_start, u_end)` gives the bits of [`lag_update`] every time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LagPropagator<F> {
    /// No measurable time passes on the scale of the lag: `x_end = x`.
    Hold,
    /// No lag (or a step far longer than it): `x_end = u_end`.
    Follow,
    /// `x_end = x + em1 (x - u_start) + g (u_end - u_start)`.
    Lag {
        /// `E - 1 = exp(-dt/tau) - 1`, in [-1, 0).
        em1: F,
        /// `1 - (1 - E)/a`, in [0, 1).
        g: F,
    },
}

impl<F: Real> LagPropagator<F> {
    /// The propagator over `dt_s` seconds of a lag of `tau_s` seconds (the cases of
    /// [`lag_update`]).
    #[inline]
    pub fn new(tau_s: F, dt_s: F) -> Self {
        if !is_positive(dt_s) {
            return LagPropagator::Hold;
        }
        if !is_positive(tau_s) {
            return LagPropagator::Follow;
        }
        let a = dt_s / tau_s;
        if !is_positive(a) {
            // dt/tau underflowed: no measurable time passes on the scale of the lag.
            return LagPropagator::Hold;
        }
        if !a.is_finite() {
            return LagPropagator::Follow;
        }
        let em1 = (-a).exp_m1(); // E - 1, in [-1, 0)
        let g = F::ONE + em1 / a; // 1 - (1 - E)/a, in [0, 1)
        LagPropagator::Lag { em1, g }
    }

    /// `x_end` from the state `x` and the forcing at the step's start and end.
    #[inline]
    pub fn apply(self, x: F, u_start: F, u_end: F) -> F {
        match self {
            LagPropagator::Hold => x,
            LagPropagator::Follow => u_end,
            LagPropagator::Lag { em1, g } => x + em1 * (x - u_start) + g * (u_end - u_start),
        }
    }
}

/// The last proper lag ([`LagPropagator::Lag`]) computed, with its `(tau_s, dt_s)`, so that a
/// run at a constant step and airspeed pays for `exp_m1` and two divisions once. It is a memo
/// of a pure function: it holds only keys with `tau_s > 0` and `dt_s > 0` (those of a proper
/// lag), for which `==` is equality of the bits, and starts empty (NaN keys equal nothing), so
/// it never needs invalidating. The other two cases cost no `exp_m1` and are not kept. Four
/// floats, because a state's size is part of the C interface's storage bound.
///
/// It is not part of a state's value: it is not serialized, and any two memos compare equal.
#[derive(Clone, Copy, Debug)]
pub struct LagMemo<F> {
    tau_s: F,
    dt_s: F,
    em1: F,
    g: F,
}

impl<F: Real> Default for LagMemo<F> {
    fn default() -> Self {
        let nan = F::from_f64(f64::NAN);
        LagMemo {
            tau_s: nan,
            dt_s: nan,
            em1: F::ZERO,
            g: F::ZERO,
        }
    }
}

impl<F> PartialEq for LagMemo<F> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl<F: Real> LagMemo<F> {
    /// `LagPropagator::new(tau_s, dt_s)`, from the memo when the key is the last lag's.
    #[inline]
    pub fn propagator(&mut self, tau_s: F, dt_s: F) -> LagPropagator<F> {
        if tau_s == self.tau_s && dt_s == self.dt_s {
            return LagPropagator::Lag {
                em1: self.em1,
                g: self.g,
            };
        }
        let p = LagPropagator::new(tau_s, dt_s);
        if let LagPropagator::Lag { em1, g } = p {
            *self = LagMemo {
                tau_s,
                dt_s,
                em1,
                g,
            };
        }
        p
    }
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

    /// The update as one formula, recomputed every call (the form before the propagator was
    /// split out and memoized): the reference the cached path must match bit for bit.
    fn lag_update_formula<F: Real>(x: F, u_start: F, u_end: F, tau_s: F, dt_s: F) -> F {
        if !is_positive(dt_s) {
            return x;
        }
        if !is_positive(tau_s) {
            return u_end;
        }
        let a = dt_s / tau_s;
        if !is_positive(a) {
            return x;
        }
        if !a.is_finite() {
            return u_end;
        }
        let em1 = (-a).exp_m1();
        let g = F::ONE + em1 / a;
        x + em1 * (x - u_start) + g * (u_end - u_start)
    }

    /// Keys (tau_s, dt_s) that hold for a few steps then change, edge cases included.
    fn key_runs() -> [(f64, f64, usize); 14] {
        [
            (0.05, 0.005, 7),
            (0.05, 0.001, 3),  // step changes
            (0.033, 0.001, 4), // airspeed changes the lag
            (0.033, 0.001, 1),
            (0.05, 0.005, 5),   // back to a key seen before
            (0.0, 0.005, 2),    // no lag
            (-0.0, 0.005, 2),   // -0 and +0: the same case
            (1e-300, 1.0, 2),   // dt/tau overflows
            (1e300, 1e-300, 2), // dt/tau underflows
            (f64::INFINITY, 0.01, 2),
            (0.2, 0.0, 2), // no time passes
            (0.2, -0.0, 2),
            (1e3, 1e-3, 3), // long lag, short step
            (0.05, 0.005, 3),
        ]
    }

    fn memo_matches_formula<F: Real>() {
        let mut memo = LagMemo::<F>::default();
        let (mut x, mut u_prev) = (F::from_f64(0.9), F::from_f64(0.8));
        let mut k = 0usize;
        for (tau, dt, n) in key_runs() {
            let (tau, dt) = (F::from_f64(tau), F::from_f64(dt));
            for _ in 0..25 * n {
                k += 1;
                let u = F::from_f64(0.5 + 0.45 * libm::sin(0.7 * k as f64));
                let cached = memo.propagator(tau, dt).apply(x, u_prev, u);
                let reference = lag_update_formula(x, u_prev, u, tau, dt);
                assert_eq!(
                    cached.to_f64().to_bits(),
                    reference.to_f64().to_bits(),
                    "step {k}, tau {tau:?}, dt {dt:?}"
                );
                assert_eq!(
                    lag_update(x, u_prev, u, tau, dt).to_f64().to_bits(),
                    reference.to_f64().to_bits()
                );
                (x, u_prev) = (cached, u);
            }
        }
        // An empty memo answers every case, the memo's key included, as the formula does.
        let mut empty = LagMemo::<F>::default();
        assert_eq!(empty.propagator(F::ZERO, F::ZERO), LagPropagator::Hold);
        assert_eq!(empty.propagator(-F::ZERO, F::ONE), LagPropagator::Follow);
        assert_eq!(empty, memo);
        // x = -0 on a held step stays -0 (a propagator of zeros would give +0).
        let held = memo
            .propagator(F::ONE, F::ZERO)
            .apply(-F::ZERO, F::ONE, F::TWO);
        assert_eq!(held.to_f64().to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn memoized_propagator_is_bit_identical_to_the_formula() {
        memo_matches_formula::<f64>();
        memo_matches_formula::<f32>();
    }

    /// One separation-lag step as first written: every lookup through `eval`/`at`, the lag
    /// recomputed from its formula. Returns (C, x, u).
    #[allow(clippy::too_many_arguments)]
    fn reference_step<F: Real>(
        p: &SeparationLagParams<'_, F>,
        x: F,
        u_prev: F,
        s: &crate::flow::FlowSample<F>,
        c_m: F,
        dt: F,
        tau1: F,
        tau2: F,
    ) -> (F, F, F) {
        let (r, _) = s.reduced(c_m);
        let a = s.alpha_rad;
        let u = p.x0.eval(a - F::TWO * tau2 * r.alpha_dot_hat).value;
        let x = lag_update_formula(x, u_prev, u, tau1 * r.c_over_v_s, dt);
        let pos = p.c_static.position(a);
        let st = p.c_static.at(&pos).value;
        let dc = p.c_delta.eval_at(&p.c_static, &pos, a).value;
        let x0 = p.x0.eval_at(&p.c_static, &pos, a).value;
        let cq = p.c_q.eval_at(&p.c_static, &pos, a).value;
        (st + dc * (x - x0) + cq * r.q_hat, x, u)
    }

    /// (steps, airspeed m/s, step s, tau1 override): a run whose step, airspeed and lag change
    /// mid-run, through low airspeed and back to settings seen before.
    const RUNS: [(usize, f64, f64, Option<f64>); 9] = [
        (40, 30.0, 0.005, None),
        (25, 30.0, 0.001, None),
        (25, 22.0, 0.001, None),
        (10, 22.0, 0.001, Some(0.0)),
        (20, 22.0, 0.001, Some(9.5)),
        (5, 0.2, 0.02, None),
        (30, 30.0, 0.005, None),
        (15, 45.0, 0.0123, Some(1e-9)),
        (30, 30.0, 0.005, None),
    ];

    fn model_step_matches_reference<F: Real>(set: &'static crate::aero::AeroModelSet<'static, F>) {
        use crate::aero::ModelKind;
        use crate::flow::FlowSample;
        use crate::model::{Dynamics, Tuning};
        let coefficients = set.get(ModelKind::StateSpace).unwrap();
        for m in [coefficients.cl, coefficients.cd, coefficients.cm] {
            let m = m.unwrap();
            let Dynamics::SeparationLag(p) = m.dynamics else {
                unreachable!()
            };
            let c_m = F::from_f64(0.2729);
            let at = |t: f64, v: f64| {
                // Through stall and beyond the table's ends (clamped).
                let w = 5.0;
                let a = 0.5 + 1.3 * libm::sin(w * t);
                let ad = 1.3 * w * libm::cos(w * t);
                FlowSample::pitch(F::from_f64(a), F::from_f64(ad), F::from_f64(v))
            };
            let mut st = m.initial_state(&at(0.0, 30.0), c_m).unwrap();
            let (mut x, mut u_prev) = (st.lag.x, st.lag.u_prev);
            let mut t = 0.0;
            for (n, v, dt, tau1) in RUNS {
                let tuning = Tuning {
                    tau1: tau1.map(F::from_f64),
                    tau2: None,
                };
                let tau1 = tuning.tau1.unwrap_or(p.tau1);
                for _ in 0..n {
                    t += dt;
                    let s = at(t, v);
                    let dt = F::from_f64(dt);
                    let o = m.step_tuned(&mut st, &s, c_m, dt, &tuning).unwrap();
                    let (c, xr, u) = reference_step(&p, x, u_prev, &s, c_m, dt, tau1, p.tau2);
                    let bits = |v: F| v.to_f64().to_bits();
                    assert_eq!(bits(o.value), bits(c), "t {t}: {:?} {:?}", o.value, c);
                    assert_eq!(bits(o.x_sep), bits(xr), "t {t}");
                    assert_eq!(bits(st.lag.u_prev), bits(u), "t {t}");
                    (x, u_prev) = (xr, u);
                }
            }
        }
    }

    #[test]
    fn model_steps_are_bit_identical_to_the_reference_as_step_and_airspeed_change() {
        model_step_matches_reference(crate::default_model::aero_set_f64());
        model_step_matches_reference(crate::default_model::aero_set_f32());
    }

    #[test]
    fn a_restored_state_steps_as_the_state_it_was_taken_from() {
        // A deserialized state has an empty memo; it must continue bit for bit.
        use crate::aero::{AeroInput, AeroModel, AeroState, ModelKind};
        let set = crate::default_model::aero_set_f64();
        let input = |k: usize, v: f64| AeroInput {
            alpha_rad: 0.5 + 0.6 * libm::sin(0.05 * k as f64),
            q_rad_s: 0.3 * libm::cos(0.05 * k as f64),
            airspeed_m_s: v,
            canard_rad: 0.0,
        };
        let mut a = AeroModel::new(set, ModelKind::StateSpace).unwrap();
        a.reset(&input(0, 30.0)).unwrap();
        for k in 1..50 {
            a.step(&input(k, 30.0), 0.005).unwrap();
        }
        let mut buf = [0u8; AeroState::<f64>::SERIALIZED_LEN];
        a.state().to_bytes(&mut buf).unwrap();
        let mut b = AeroModel::new(set, ModelKind::StateSpace).unwrap();
        b.set_state(&AeroState::from_bytes(&buf).unwrap()).unwrap();
        assert_eq!(a.state(), b.state());
        for k in 50..150 {
            let (v, dt) = if k < 100 {
                (30.0, 0.005)
            } else {
                (26.0, 0.002)
            };
            let (oa, ob) = (
                a.step(&input(k, v), dt).unwrap(),
                b.step(&input(k, v), dt).unwrap(),
            );
            for (p, q) in [
                (oa.cl, ob.cl),
                (oa.cd, ob.cd),
                (oa.cm, ob.cm),
                (oa.x_sep, ob.x_sep),
            ] {
                assert_eq!(p.to_bits(), q.to_bits(), "step {k}");
            }
        }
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

//! One aerodynamic coefficient as a composition: a [`Dynamics`] (the model proper) followed by
//! optional blocks that a diagnosis adds. Parameters borrow `const` tables; the state
//! ([`CoefficientState`], `Copy`, fixed size) is kept apart, so one model drives many states.
//!
//! ## Step contract
//! `model.step(&mut state, &sample, c_m, dt_s)` advances the state over `dt_s` seconds; the
//! `sample` is the flow at the END of the step (the start is what the state remembers from the
//! previous step or from [`CoefficientModel::initial_state`]). Inputs between the two ends
//! are taken as linear in time. On `Err` the state is untouched; a step never panics.
//! Errors: [`StepError::NonFiniteInput`] (NaN/inf in the sample), [`StepError::InvalidStepSize`]
//! (`dt_s` not finite or not > 0), [`StepError::InvalidParameter`] (`c_m` not finite and > 0,
//! or a tuned tau out of range). Degraded results set [`Flags`]: `TABLE_CLAMPED` (alpha
//! outside a table; the end value is used), `LOW_AIRSPEED` (reduced rates computed at
//! [`crate::flow::MIN_AIRSPEED_M_S`]).
//!
//! ## Separation output `x_sep`
//! 1 attached, 0 separated: the separation-lag state `x` for [`Dynamics::SeparationLag`];
//! otherwise the `x_sep_table` evaluated at alpha when the model has one (the quasi-steady
//! separation point), otherwise 1.

use crate::flow::{FlowSample, Reduced};
use crate::quasi_steady::QuasiSteadyParams;
use crate::real::Real;
use crate::separation_lag::{lag_update, SeparationLagParams};
use crate::serial::Codec;
use crate::status::{Flags, StepError};
use crate::table::Table1;

/// The model proper of one coefficient.
#[derive(Clone, Copy, Debug)]
pub enum Dynamics<'a, F> {
    /// Stateless derivative model ([`crate::quasi_steady`]).
    QuasiSteady(QuasiSteadyParams<'a, F>),
    /// Goman-Khrabrov separation lag ([`crate::separation_lag`]).
    SeparationLag(SeparationLagParams<'a, F>),
}

/// Run-time overrides of a model's physical parameters (e.g. FMU tunable parameters). `None`
/// keeps the model's own value. They apply to [`Dynamics::SeparationLag`] only.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tuning<F> {
    /// tau1 in units of c/V (finite, >= 0).
    pub tau1: Option<F>,
    /// tau2 in units of c/V (finite).
    pub tau2: Option<F>,
}

impl<F: Real> Tuning<F> {
    /// No override.
    pub const NONE: Tuning<F> = Tuning {
        tau1: None,
        tau2: None,
    };

    /// `Err(InvalidParameter)` unless tau1 is finite and >= 0 and tau2 finite.
    pub fn check(&self) -> Result<(), StepError> {
        let ok1 = self.tau1.is_none_or(|t| t.is_finite() && t >= F::ZERO);
        let ok2 = self.tau2.is_none_or(|t| t.is_finite());
        if ok1 && ok2 {
            Ok(())
        } else {
            Err(StepError::InvalidParameter)
        }
    }
}

/// What a step of one coefficient produces.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CoefficientOutput<F> {
    /// The coefficient (dimensionless).
    pub value: F,
    /// Separation state: 1 attached, 0 separated (see the module documentation).
    pub x_sep: F,
    /// Degraded-but-valid conditions met in this step.
    pub flags: Flags,
}

/// The state of one coefficient model: fixed size, `Copy`, no pointers. Its fields are private;
/// it is created by [`CoefficientModel::initial_state`] and advanced by
/// [`CoefficientModel::step`]. The last output is kept in it ([`CoefficientState::output`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CoefficientState<F> {
    /// Separation-lag state x.
    pub(crate) x: F,
    /// The dynamics' forcing at the end of the previous step (start of the next one).
    pub(crate) u_prev: F,
    /// Output of the last step (or of the initial state).
    pub(crate) output: CoefficientOutput<F>,
}

impl<F: Real> CoefficientState<F> {
    /// Number of float fields in the serialized form.
    pub(crate) const REALS: usize = 4;
    /// Number of u32 fields in the serialized form.
    pub(crate) const WORDS: usize = 1;
    /// Number of boolean fields in the serialized form.
    pub(crate) const FLAGS: usize = 0;
    /// Bytes of the serialized form.
    pub(crate) const SERIALIZED_LEN: usize = Self::REALS * F::BYTES + Self::WORDS * 4 + Self::FLAGS;

    /// The output of the last step (or of the initial state).
    #[inline]
    pub fn output(&self) -> CoefficientOutput<F> {
        self.output
    }

    /// True when every field is in range (used after deserialization).
    pub(crate) fn is_valid(&self) -> bool {
        // Finiteness of the floats is checked by the decoder; nothing else to check yet.
        true
    }

    /// Visit every field in the fixed serialization order.
    pub(crate) fn codec<C: Codec<F>>(&mut self, c: &mut C) {
        c.real(&mut self.x);
        c.real(&mut self.u_prev);
        c.real(&mut self.output.value);
        c.real(&mut self.output.x_sep);
        c.word(&mut self.output.flags.0);
    }
}

/// A coefficient model: dynamics plus optional blocks. Build it with [`CoefficientModel::new`]
/// and the `with_*` methods (all `const`, so a whole model can live in a `static`).
#[derive(Clone, Copy, Debug)]
pub struct CoefficientModel<'a, F> {
    /// The model proper.
    pub dynamics: Dynamics<'a, F>,
    /// Quasi-steady separation point x0(alpha), reported as `x_sep` by dynamics that have no
    /// separation state of their own.
    pub x_sep_table: Option<Table1<'a, F>>,
}

impl<'a, F: Real> CoefficientModel<'a, F> {
    /// A model of the given dynamics and no blocks.
    pub const fn new(dynamics: Dynamics<'a, F>) -> Self {
        CoefficientModel {
            dynamics,
            x_sep_table: None,
        }
    }

    /// The same model, reporting `x_sep = table(alpha)` when the dynamics have no state of
    /// their own.
    pub const fn with_x_sep_table(mut self, table: Table1<'a, F>) -> Self {
        self.x_sep_table = Some(table);
        self
    }

    /// The characteristic times (tau1, tau2) of separation-lag dynamics, `None` otherwise.
    pub fn lag_times(&self) -> Option<(F, F)> {
        match &self.dynamics {
            Dynamics::SeparationLag(p) => Some((p.tau1, p.tau2)),
            _ => None,
        }
    }

    /// The steady state at `sample` (all rates as given, held forever), and its output.
    pub fn initial_state(
        &self,
        sample: &FlowSample<F>,
        c_m: F,
    ) -> Result<CoefficientState<F>, StepError> {
        self.initial_state_tuned(sample, c_m, &Tuning::NONE)
    }

    /// [`CoefficientModel::initial_state`] with parameter overrides.
    pub fn initial_state_tuned(
        &self,
        sample: &FlowSample<F>,
        c_m: F,
        tuning: &Tuning<F>,
    ) -> Result<CoefficientState<F>, StepError> {
        check_inputs(sample, c_m, tuning)?;
        let (r, flags) = sample.reduced(c_m);
        Ok(self.settle(sample, &r, flags, tuning))
    }

    /// Advance `state` over `dt_s` seconds to `sample` (the flow at the end of the step).
    pub fn step(
        &self,
        state: &mut CoefficientState<F>,
        sample: &FlowSample<F>,
        c_m: F,
        dt_s: F,
    ) -> Result<CoefficientOutput<F>, StepError> {
        self.step_tuned(state, sample, c_m, dt_s, &Tuning::NONE)
    }

    /// [`CoefficientModel::step`] with parameter overrides.
    pub fn step_tuned(
        &self,
        state: &mut CoefficientState<F>,
        sample: &FlowSample<F>,
        c_m: F,
        dt_s: F,
        tuning: &Tuning<F>,
    ) -> Result<CoefficientOutput<F>, StepError> {
        check_inputs(sample, c_m, tuning)?;
        check_dt(dt_s)?;
        let (r, flags) = sample.reduced(c_m);
        Ok(self.advance(state, sample, &r, flags, dt_s, tuning))
    }

    fn static_x_sep(&self, alpha: F, flags: &mut Flags) -> F {
        match &self.x_sep_table {
            Some(t) => {
                let l = t.eval(alpha);
                flags.set_if(l.clamped, Flags::TABLE_CLAMPED);
                l.value
            }
            None => F::ONE,
        }
    }

    /// The steady state (inputs already validated). Infallible.
    pub(crate) fn settle(
        &self,
        sample: &FlowSample<F>,
        r: &Reduced<F>,
        mut flags: Flags,
        tuning: &Tuning<F>,
    ) -> CoefficientState<F> {
        let alpha = sample.alpha_rad;
        let mut st = CoefficientState::default();
        let (value, x_sep) = match &self.dynamics {
            Dynamics::QuasiSteady(p) => {
                let (c, clamped) = p.eval(alpha, r.q_hat, r.alpha_dot_hat);
                flags.set_if(clamped, Flags::TABLE_CLAMPED);
                (c, self.static_x_sep(alpha, &mut flags))
            }
            Dynamics::SeparationLag(p) => {
                let tau2 = tuning.tau2.unwrap_or(p.tau2);
                let (u, c1) = p.forcing(alpha, r.alpha_dot_hat, tau2);
                st.x = u;
                st.u_prev = u;
                let (c, c2) = p.output(u, alpha, r.q_hat);
                flags.set_if(c1 || c2, Flags::TABLE_CLAMPED);
                (c, u)
            }
        };
        st.output = CoefficientOutput {
            value,
            x_sep,
            flags,
        };
        st
    }

    /// One step (inputs already validated). Infallible.
    pub(crate) fn advance(
        &self,
        st: &mut CoefficientState<F>,
        sample: &FlowSample<F>,
        r: &Reduced<F>,
        mut flags: Flags,
        dt_s: F,
        tuning: &Tuning<F>,
    ) -> CoefficientOutput<F> {
        let alpha = sample.alpha_rad;
        let (value, x_sep) = match &self.dynamics {
            Dynamics::QuasiSteady(p) => {
                let (c, clamped) = p.eval(alpha, r.q_hat, r.alpha_dot_hat);
                flags.set_if(clamped, Flags::TABLE_CLAMPED);
                (c, self.static_x_sep(alpha, &mut flags))
            }
            Dynamics::SeparationLag(p) => {
                let tau1 = tuning.tau1.unwrap_or(p.tau1);
                let tau2 = tuning.tau2.unwrap_or(p.tau2);
                let (u, c1) = p.forcing(alpha, r.alpha_dot_hat, tau2);
                let x = lag_update(st.x, st.u_prev, u, tau1 * r.c_over_v_s, dt_s);
                st.x = x;
                st.u_prev = u;
                let (c, c2) = p.output(x, alpha, r.q_hat);
                flags.set_if(c1 || c2, Flags::TABLE_CLAMPED);
                (c, x)
            }
        };
        let out = CoefficientOutput {
            value,
            x_sep,
            flags,
        };
        st.output = out;
        out
    }
}

/// Validation shared by every entry point (before anything is changed).
pub(crate) fn check_inputs<F: Real>(
    sample: &FlowSample<F>,
    c_m: F,
    tuning: &Tuning<F>,
) -> Result<(), StepError> {
    sample.check_finite()?;
    if !(c_m.is_finite() && c_m > F::ZERO) {
        return Err(StepError::InvalidParameter);
    }
    tuning.check()
}

/// `Err(InvalidStepSize)` unless `dt_s` is finite and > 0.
pub(crate) fn check_dt<F: Real>(dt_s: F) -> Result<(), StepError> {
    if dt_s.is_finite() && dt_s > F::ZERO {
        Ok(())
    } else {
        Err(StepError::InvalidStepSize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::default_model::aero_set_f64;

    fn lag_model(tau1: f64) -> CoefficientModel<'static, f64> {
        let cl = aero_set_f64().models[1].unwrap().cl.unwrap();
        let mut m = cl;
        if let Dynamics::SeparationLag(p) = &mut m.dynamics {
            p.tau1 = tau1;
        }
        m
    }

    #[test]
    fn steady_state_is_x0_of_alpha() {
        let m = lag_model(4.9);
        for deg in [-5.0, 10.0, 31.8, 40.0, 70.0] {
            let a: f64 = deg * core::f64::consts::PI / 180.0;
            let st = m
                .initial_state(&FlowSample::pitch(a, 0.0, 25.0), 0.273)
                .unwrap();
            let Dynamics::SeparationLag(p) = &m.dynamics else {
                unreachable!()
            };
            assert_eq!(st.x, p.x0.eval(a).value);
            assert_eq!(st.output.value, p.c_static.eval(a).value);
            // Steady state is a fixed point of the step.
            let mut s2 = st;
            let o = m
                .step(&mut s2, &FlowSample::pitch(a, 0.0, 25.0), 0.273, 0.01)
                .unwrap();
            assert!((o.value - st.output.value).abs() < 1e-15);
        }
    }

    #[test]
    fn tau1_zero_is_quasi_steady_and_the_limit_converges() {
        // With tau1 = tau2 = 0 the lag model is C_st + C_q q_hat: the quasi-steady model
        // without its alpha-dot term.
        let mut m0 = lag_model(0.0);
        if let Dynamics::SeparationLag(p) = &mut m0.dynamics {
            p.tau2 = 0.0;
        }
        let c = 0.273;
        let sample_at = |t: f64| {
            let a = 0.55 + 0.3 * libm::sin(4.0 * t);
            FlowSample {
                alpha_rad: a,
                alpha_dot_rad_s: 1.2 * libm::cos(4.0 * t),
                q_rad_s: 0.3,
                airspeed_m_s: 20.0,
                controls_rad: [0.0; 4],
            }
        };
        let mut s0 = m0.initial_state(&sample_at(0.0), c).unwrap();
        let mut small = lag_model(1e-7);
        if let Dynamics::SeparationLag(p) = &mut small.dynamics {
            p.tau2 = 0.0;
        }
        let mut ss = small.initial_state(&sample_at(0.0), c).unwrap();
        let Dynamics::SeparationLag(p) = &m0.dynamics else {
            unreachable!()
        };
        for i in 1..200 {
            let s = sample_at(i as f64 * 0.01);
            let o = m0.step(&mut s0, &s, c, 0.01).unwrap();
            let (r, _) = s.reduced(c);
            let expect =
                p.c_static.eval(s.alpha_rad).value + p.c_q.eval(s.alpha_rad).value * r.q_hat;
            assert_eq!(o.value, expect);
            let o2 = small.step(&mut ss, &s, c, 0.01).unwrap();
            assert!(
                (o2.value - o.value).abs() < 1e-4,
                "{} {}",
                o2.value,
                o.value
            );
        }
    }

    #[test]
    fn bad_inputs_are_refused_and_leave_the_state() {
        let m = lag_model(4.9);
        let good = FlowSample::pitch(0.5, 0.1, 30.0);
        let mut st = m.initial_state(&good, 0.273).unwrap();
        let before = st;
        let mut nan = good;
        nan.alpha_rad = f64::NAN;
        assert_eq!(
            m.step(&mut st, &nan, 0.273, 0.01),
            Err(StepError::NonFiniteInput)
        );
        let mut inf = good;
        inf.controls_rad[3] = f64::INFINITY;
        assert_eq!(
            m.step(&mut st, &inf, 0.273, 0.01),
            Err(StepError::NonFiniteInput)
        );
        for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(
                m.step(&mut st, &good, 0.273, dt),
                Err(StepError::InvalidStepSize)
            );
        }
        for c in [0.0, -0.2, f64::NAN] {
            assert_eq!(
                m.step(&mut st, &good, c, 0.01),
                Err(StepError::InvalidParameter)
            );
        }
        let bad = Tuning {
            tau1: Some(-1.0),
            tau2: None,
        };
        assert_eq!(
            m.step_tuned(&mut st, &good, 0.273, 0.01, &bad),
            Err(StepError::InvalidParameter)
        );
        assert_eq!(st, before);
        // Zero airspeed and alpha far outside the tables: valid, flagged, finite.
        let o = m
            .step(&mut st, &FlowSample::pitch(7.0, 50.0, 0.0), 0.273, 0.01)
            .unwrap();
        assert!(o.flags.contains(Flags::LOW_AIRSPEED | Flags::TABLE_CLAMPED));
        assert!(o.value.is_finite() && o.x_sep.is_finite());
    }
}

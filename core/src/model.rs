//! One aerodynamic coefficient as a composition: a [`Dynamics`] (the model proper) followed by
//! optional blocks that a diagnosis adds. Parameters borrow `const` tables; the state
//! ([`CoefficientState`], `Copy`, fixed size, no pointers) is kept apart, so one model drives
//! any number of states. Nothing allocates.
//!
//! ## Composition (in this order, each step)
//! 1. dynamics: `C_dyn` (and a separation state for [`Dynamics::SeparationLag`]);
//! 2. static hysteresis ([`crate::blocks::hysteresis`]): the branch is switched by the new
//!    alpha; on the separated branch its increment `dC(alpha)` is added;
//! 3. control increments ([`crate::blocks::control`]): `+ sum T_i(alpha, delta_i)`;
//! 4. pure time delay ([`crate::blocks::delay`]) of the sum (the aerodynamic response);
//! 5. measurement filter ([`crate::blocks::filter`]) of the delayed value (the balance).
//!
//! ## Step contract
//! `model.step(&mut state, &sample, c_m, dt_s)` advances the state over `dt_s` seconds; the
//! `sample` is the flow at the END of the step (the start is what the state remembers from the
//! previous step or from [`CoefficientModel::initial_state`]). Inputs are taken as linear in time
//! between the two ends. On `Err` the state is untouched; a step never panics.
//! Errors: [`StepError::NonFiniteInput`] (NaN/inf in the sample), [`StepError::InvalidStepSize`]
//! (`dt_s` not finite or not > 0), [`StepError::InvalidParameter`] (`c_m` not finite and > 0,
//! or a tuned tau out of range). Degraded results set [`Flags`]: `TABLE_CLAMPED` (alpha or a
//! deflection outside a table; its end value is used), `LOW_AIRSPEED` (reduced rates computed at
//! [`crate::flow::MIN_AIRSPEED_M_S`]), `NETWORK_EXTRAPOLATED` (a network input outside its
//! training range), `DELAY_HISTORY_SHORT` (see the delay block), `RATE_LIMITED` (a reduced
//! rate beyond [`crate::flow::MAX_REDUCED_RATE`] was limited). Every accepted step gives finite
//! outputs and a finite state for any finite input.
//!
//! ## Separation output `x_sep`
//! 1 attached, 0 separated: the separation-lag state `x` for [`Dynamics::SeparationLag`];
//! otherwise the hysteresis branch when the model has that block; otherwise `x_sep_table`
//! evaluated at alpha when the model has one (a quasi-steady separation point); otherwise 1.

use crate::blocks::control::ControlIncrement;
use crate::blocks::delay::{DelayParams, DelayState};
use crate::blocks::filter::{FilterParams, FilterState};
use crate::blocks::hysteresis::{HysteresisParams, HysteresisState};
use crate::flow::{FlowSample, Reduced};
use crate::nn::narx::NarxState;
use crate::nn::network::{features, FeedForwardNet, RecurrentNet};
use crate::onera::{OneraParams, OneraState};
use crate::quasi_steady::QuasiSteadyParams;
use crate::real::Real;
use crate::separation_lag::{LagMemo, LagState, SeparationLagParams};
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
    /// ONERA dynamic stall ([`crate::onera`]).
    Onera(OneraParams<'a, F>),
    /// Feed-forward network of the current features ([`crate::nn::mlp`]).
    FeedForward(&'a dyn FeedForwardNet<F>),
    /// Recurrent NARX network ([`crate::nn::narx`]).
    Recurrent(&'a dyn RecurrentNet<F>),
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

/// Why a model's parameters are unusable (found by [`CoefficientModel::check`]).
#[derive(Clone, Copy, PartialEq, Eq, Debug, Hash)]
pub enum ModelError {
    /// Separation lag: tau1 negative or not finite, or tau2 not finite.
    SeparationLag,
    /// ONERA: a scalar not finite, or lambda, a0, a2 negative.
    Onera,
    /// A network's shape does not fit the feature vector or its delay lines.
    Network,
    /// Hysteresis: an angle not finite, or alpha_down > alpha_up.
    Hysteresis,
    /// A control increment names a control index >= MAX_CONTROLS.
    Control,
    /// Delay negative or not finite.
    Delay,
    /// Filter frequency not > 0 or damping negative (or not finite).
    Filter,
}

impl core::fmt::Display for ModelError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            ModelError::SeparationLag => "separation lag: tau1 must be >= 0, tau2 finite",
            ModelError::Onera => "ONERA: parameters must be finite, lambda, a0, a2 >= 0",
            ModelError::Network => "network shape does not fit its inputs",
            ModelError::Hysteresis => "hysteresis: alpha_down must not exceed alpha_up",
            ModelError::Control => "control increment: control index out of range",
            ModelError::Delay => "delay must be finite and >= 0",
            ModelError::Filter => "filter: frequency must be > 0, damping >= 0",
        })
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ModelError {}

/// The state of one coefficient model: fixed size, `Copy`, no pointers. Created by
/// [`CoefficientModel::initial_state`], advanced by [`CoefficientModel::step`]; it keeps the
/// last output ([`CoefficientState::output`]). Every block has its slot whether the model uses
/// it or not, so all states of one float type have one size and one serialized form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoefficientState<F> {
    pub(crate) lag: LagState<F>,
    /// Not serialized and not compared (see [`LagMemo`]).
    pub(crate) lag_memo: LagMemo<F>,
    pub(crate) onera: OneraState<F>,
    pub(crate) narx: NarxState<F>,
    pub(crate) hysteresis: HysteresisState,
    pub(crate) delay: DelayState<F>,
    pub(crate) filter: FilterState<F>,
    pub(crate) output: CoefficientOutput<F>,
}

impl<F: Real> Default for CoefficientState<F> {
    fn default() -> Self {
        CoefficientState {
            lag: LagState::default(),
            lag_memo: LagMemo::default(),
            onera: OneraState::default(),
            narx: NarxState::default(),
            hysteresis: HysteresisState::default(),
            delay: DelayState::default(),
            filter: FilterState::default(),
            output: CoefficientOutput::default(),
        }
    }
}

impl<F: Real> CoefficientState<F> {
    const REALS: usize = LagState::<F>::REALS
        + OneraState::<F>::REALS
        + NarxState::<F>::REALS
        + DelayState::<F>::REALS
        + FilterState::<F>::REALS
        + 2;
    const WORDS: usize = DelayState::<F>::WORDS + 1;
    const FLAGS: usize = 1;
    /// Bytes of the serialized form.
    pub(crate) const SERIALIZED_LEN: usize = Self::REALS * F::BYTES + Self::WORDS * 4 + Self::FLAGS;

    /// The output of the last step (or of the initial state).
    #[inline]
    pub fn output(&self) -> CoefficientOutput<F> {
        self.output
    }

    /// True on the separated branch of the static hysteresis block (false without one).
    pub fn hysteresis_separated(&self) -> bool {
        self.hysteresis.separated
    }

    /// The separation-lag state x (meaningful for [`Dynamics::SeparationLag`] only).
    pub fn separation_lag_x(&self) -> F {
        self.lag.x
    }

    /// True when every field is in range (checked after deserialization; float finiteness is
    /// checked by the decoder).
    pub(crate) fn is_valid(&self) -> bool {
        self.delay.is_valid() && self.narx.elapsed_s >= F::ZERO
    }

    /// Visit every field in the fixed serialization order.
    pub(crate) fn codec<C: Codec<F>>(&mut self, c: &mut C) {
        self.lag.codec(c);
        self.onera.codec(c);
        self.narx.codec(c);
        self.hysteresis.codec::<F, C>(c);
        self.delay.codec(c);
        self.filter.codec(c);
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
    /// Static hysteresis block.
    pub hysteresis: Option<HysteresisParams<'a, F>>,
    /// Control-surface increments (any number, summed).
    pub controls: &'a [ControlIncrement<'a, F>],
    /// Pitch-damping increment `C_q(alpha) q_hat` (`q_hat = q c / 2V`) added to the dynamics'
    /// output: for dynamics whose own damping is one constant (ONERA's `s + sigma`) when the
    /// data's damping depends on alpha.
    pub damping: Option<Table1<'a, F>>,
    /// Pure time delay of the aerodynamic response.
    pub delay: Option<DelayParams<F>>,
    /// Measurement filter.
    pub filter: Option<FilterParams<F>>,
}

impl<'a, F: Real> CoefficientModel<'a, F> {
    /// A model of the given dynamics and no blocks.
    pub const fn new(dynamics: Dynamics<'a, F>) -> Self {
        CoefficientModel {
            dynamics,
            x_sep_table: None,
            hysteresis: None,
            controls: &[],
            damping: None,
            delay: None,
            filter: None,
        }
    }

    /// Reports `x_sep = table(alpha)` when nothing else provides a separation state.
    pub const fn with_x_sep_table(mut self, table: Table1<'a, F>) -> Self {
        self.x_sep_table = Some(table);
        self
    }

    /// Adds a static hysteresis block.
    pub const fn with_hysteresis(mut self, h: HysteresisParams<'a, F>) -> Self {
        self.hysteresis = Some(h);
        self
    }

    /// Adds control-surface increments.
    pub const fn with_controls(mut self, controls: &'a [ControlIncrement<'a, F>]) -> Self {
        self.controls = controls;
        self
    }

    /// Adds a pitch-damping increment table `C_q(alpha)` (times `q_hat`).
    pub const fn with_damping(mut self, c_q: Table1<'a, F>) -> Self {
        self.damping = Some(c_q);
        self
    }

    /// Adds a pure time delay.
    pub const fn with_delay(mut self, d: DelayParams<F>) -> Self {
        self.delay = Some(d);
        self
    }

    /// Adds a measurement filter.
    pub const fn with_filter(mut self, f: FilterParams<F>) -> Self {
        self.filter = Some(f);
        self
    }

    /// Checks every parameter that a step relies on.
    pub fn check(&self) -> Result<(), ModelError> {
        let ok = match &self.dynamics {
            Dynamics::QuasiSteady(_) => true,
            Dynamics::SeparationLag(p) => p.is_valid(),
            Dynamics::Onera(p) => p.check().is_ok(),
            Dynamics::FeedForward(n) => n.is_valid(),
            Dynamics::Recurrent(n) => n.is_valid(),
        };
        if !ok {
            return Err(match &self.dynamics {
                Dynamics::SeparationLag(_) => ModelError::SeparationLag,
                Dynamics::Onera(_) => ModelError::Onera,
                _ => ModelError::Network,
            });
        }
        if self.hysteresis.as_ref().is_some_and(|h| !h.is_valid()) {
            return Err(ModelError::Hysteresis);
        }
        if self.controls.iter().any(|c| !c.is_valid()) {
            return Err(ModelError::Control);
        }
        if self.delay.as_ref().is_some_and(|d| !d.is_valid()) {
            return Err(ModelError::Delay);
        }
        if self.filter.as_ref().is_some_and(|f| !f.is_valid()) {
            return Err(ModelError::Filter);
        }
        Ok(())
    }

    /// The characteristic times (tau1, tau2) of separation-lag dynamics, `None` otherwise.
    pub fn lag_times(&self) -> Option<(F, F)> {
        match &self.dynamics {
            Dynamics::SeparationLag(p) => Some((p.tau1, p.tau2)),
            _ => None,
        }
    }

    /// The steady state at `sample` (all rates as given, held forever); its output is in
    /// [`CoefficientState::output`].
    pub fn initial_state(
        &self,
        sample: &FlowSample<F>,
        c_m: F,
    ) -> Result<CoefficientState<F>, StepError> {
        self.initial_state_tuned(sample, c_m, &Tuning::NONE)
    }

    /// [`CoefficientModel::initial_state`] with the static hysteresis block on a chosen branch
    /// (`separated`) where alpha allows it: the separated branch above `alpha_down`, the
    /// attached one below `alpha_up` (so inside the band either; outside it the only branch
    /// there is, exactly as a step would switch). Without a hysteresis block it is
    /// `initial_state`. A sequence of static points carries its branch along by passing the
    /// previous point's [`CoefficientState::hysteresis_separated`].
    pub fn initial_state_on_branch(
        &self,
        sample: &FlowSample<F>,
        c_m: F,
        separated: bool,
    ) -> Result<CoefficientState<F>, StepError> {
        check_inputs(sample, c_m, &Tuning::NONE)?;
        let (r, flags) = sample.reduced(c_m);
        Ok(self.settle_on(sample, &r, flags, &Tuning::NONE, Some(separated)))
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

    /// Advances `state` over `dt_s` seconds to `sample` (the flow at the end of the step).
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

    /// Hysteresis increment, control and damping increments and the separation output, after
    /// the dynamics gave `(c, x_dyn)`; the hysteresis branch in `st` is already up to date.
    // Always inlined: a model without these blocks then pays a few branches, not a call.
    #[inline(always)]
    fn blocks_before_delay(
        &self,
        st: &CoefficientState<F>,
        sample: &FlowSample<F>,
        q_hat: F,
        c: F,
        x_dyn: Option<F>,
        flags: &mut Flags,
    ) -> (F, F) {
        let alpha = sample.alpha_rad;
        let mut c = c;
        let mut x_h = None;
        if let Some(h) = &self.hysteresis {
            let (inc, x, clamped) = h.output(&st.hysteresis, alpha);
            c += inc;
            x_h = Some(x);
            flags.set_if(clamped, Flags::TABLE_CLAMPED);
        }
        for ctl in self.controls {
            let (inc, clamped) = ctl.eval(alpha, &sample.controls_rad);
            c += inc;
            flags.set_if(clamped, Flags::TABLE_CLAMPED);
        }
        if let Some(t) = &self.damping {
            let l = t.eval(alpha);
            c += l.value * q_hat;
            flags.set_if(l.clamped, Flags::TABLE_CLAMPED);
        }
        let x_sep = match (x_dyn, x_h, &self.x_sep_table) {
            (Some(x), _, _) | (None, Some(x), _) => x,
            (None, None, Some(t)) => {
                let l = t.eval(alpha);
                flags.set_if(l.clamped, Flags::TABLE_CLAMPED);
                l.value
            }
            (None, None, None) => F::ONE,
        };
        (c, x_sep)
    }

    /// The steady state (inputs already validated). Infallible.
    pub(crate) fn settle(
        &self,
        sample: &FlowSample<F>,
        r: &Reduced<F>,
        flags: Flags,
        tuning: &Tuning<F>,
    ) -> CoefficientState<F> {
        self.settle_on(sample, r, flags, tuning, None)
    }

    /// The steady state, the hysteresis branch as asked where alpha allows it (`None`: the
    /// block's own steady branch).
    pub(crate) fn settle_on(
        &self,
        sample: &FlowSample<F>,
        r: &Reduced<F>,
        mut flags: Flags,
        tuning: &Tuning<F>,
        branch: Option<bool>,
    ) -> CoefficientState<F> {
        let alpha = sample.alpha_rad;
        let mut st = CoefficientState::default();
        let (c, x_dyn, clamped, extrapolated) = match &self.dynamics {
            Dynamics::QuasiSteady(p) => {
                let (c, cl) = p.eval(alpha, r.q_hat, r.alpha_dot_hat);
                (c, None, cl, false)
            }
            Dynamics::SeparationLag(p) => {
                let tau2 = tuning.tau2.unwrap_or(p.tau2);
                let (u, c1) = p.forcing(alpha, r.alpha_dot_hat, tau2);
                st.lag = LagState { x: u, u_prev: u };
                let (c, c2) = p.output(u, alpha, r.q_hat);
                (c, Some(u), c1 || c2, false)
            }
            Dynamics::Onera(p) => {
                let (os, c, cl) = p.steady(alpha, r.alpha_dot_hat);
                st.onera = os;
                (c, None, cl, false)
            }
            Dynamics::FeedForward(n) => {
                let (c, e) = n.eval(&features(sample, r));
                (c, None, false, e)
            }
            Dynamics::Recurrent(n) => {
                let (c, e) = n.settle(&mut st.narx, &features(sample, r));
                (c, None, false, e)
            }
        };
        flags.set_if(clamped, Flags::TABLE_CLAMPED);
        flags.set_if(extrapolated, Flags::NETWORK_EXTRAPOLATED);
        if let Some(h) = &self.hysteresis {
            st.hysteresis = h.initial(alpha);
            match branch {
                Some(true) if alpha > h.alpha_down_rad => st.hysteresis.separated = true,
                Some(false) if alpha < h.alpha_up_rad => st.hysteresis.separated = false,
                _ => {}
            }
        }
        let (c, x_sep) = self.blocks_before_delay(&st, sample, r.q_hat, c, x_dyn, &mut flags);
        if let Some(d) = &self.delay {
            st.delay = d.initial(c);
        }
        if let Some(f) = &self.filter {
            st.filter = f.initial(c);
        }
        st.output = CoefficientOutput {
            value: c,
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
        let (c, x_dyn, clamped, extrapolated) = match &self.dynamics {
            Dynamics::QuasiSteady(p) => {
                let (c, cl) = p.eval(alpha, r.q_hat, r.alpha_dot_hat);
                (c, None, cl, false)
            }
            Dynamics::SeparationLag(p) => {
                let tau1 = tuning.tau1.unwrap_or(p.tau1);
                let tau2 = tuning.tau2.unwrap_or(p.tau2);
                let (u, c1) = p.forcing(alpha, r.alpha_dot_hat, tau2);
                let x = st.lag_memo.propagator(tau1 * r.c_over_v_s, dt_s).apply(
                    st.lag.x,
                    st.lag.u_prev,
                    u,
                );
                st.lag = LagState { x, u_prev: u };
                let (c, c2) = p.output(x, alpha, r.q_hat);
                (c, Some(x), c1 || c2, false)
            }
            Dynamics::Onera(p) => {
                // Reduced time 2 V t / c = 2 t / (c / V).
                let dtau = F::TWO * dt_s / r.c_over_v_s;
                let (c, cl) = p.step(&mut st.onera, alpha, r.alpha_dot_hat, dtau);
                (c, None, cl, false)
            }
            Dynamics::FeedForward(n) => {
                let (c, e) = n.eval(&features(sample, r));
                (c, None, false, e)
            }
            Dynamics::Recurrent(n) => {
                let (c, e) = n.advance(&mut st.narx, &features(sample, r), dt_s);
                (c, None, false, e)
            }
        };
        flags.set_if(clamped, Flags::TABLE_CLAMPED);
        flags.set_if(extrapolated, Flags::NETWORK_EXTRAPOLATED);
        if let Some(h) = &self.hysteresis {
            h.update(&mut st.hysteresis, alpha);
        }
        let (mut c, x_sep) = self.blocks_before_delay(st, sample, r.q_hat, c, x_dyn, &mut flags);
        if let Some(d) = &self.delay {
            let (v, short) = d.step(&mut st.delay, c, dt_s);
            c = v;
            flags.set_if(short, Flags::DELAY_HISTORY_SHORT);
        }
        if let Some(f) = &self.filter {
            c = f.step(&mut st.filter, c, dt_s);
        }
        let out = CoefficientOutput {
            value: c,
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
    if !positive_finite(c_m) {
        return Err(StepError::InvalidParameter);
    }
    tuning.check()
}

/// `v` finite and > 0, as two comparisons (a NaN fails both): `is_finite() && v > 0` compiles
/// to a longer sequence of integer operations on the bits, and this runs every step.
#[inline]
fn positive_finite<F: Real>(v: F) -> bool {
    v > F::ZERO && v <= F::MAX
}

/// `Err(InvalidStepSize)` unless `dt_s` is finite and > 0.
pub(crate) fn check_dt<F: Real>(dt_s: F) -> Result<(), StepError> {
    if positive_finite(dt_s) {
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
            assert_eq!(st.lag.x, p.x0.eval(a).value);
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

    use crate::blocks::control::ControlIncrement;
    use crate::blocks::delay::DelayParams;
    use crate::blocks::filter::FilterParams;
    use crate::blocks::hysteresis::HysteresisParams;
    use crate::table::Table2;

    static AX: [f64; 2] = [-1.0, 2.0];
    static ST: [f64; 2] = [-1.0, 2.0]; // C_st = alpha
    static ZERO: [f64; 2] = [0.0, 0.0];
    static INC: [f64; 2] = [-0.3, -0.3];
    static DX: [f64; 2] = [-1.0, 1.0];
    static DZ: [f64; 4] = [-0.5, 0.5, -0.5, 0.5]; // dC = 0.5 delta
    static CONTROLS: [ControlIncrement<'static, f64>; 1] = [ControlIncrement {
        control_index: 2,
        table: Table2::<f64>::from_const(&AX, &DX, &DZ),
    }];

    fn linear_qs() -> CoefficientModel<'static, f64> {
        CoefficientModel::new(Dynamics::QuasiSteady(QuasiSteadyParams {
            c_static: Table1::<f64>::from_const(&AX, &ST),
            c_q: Table1::<f64>::from_const(&AX, &ZERO),
            c_alpha_dot: Table1::<f64>::from_const(&AX, &ZERO),
        }))
    }

    fn sample(alpha: f64, delta: f64) -> FlowSample<f64> {
        let mut s = FlowSample::pitch(alpha, 0.0, 30.0);
        s.controls_rad[2] = delta;
        s
    }

    #[test]
    fn hysteresis_and_controls_compose() {
        let m = linear_qs()
            .with_hysteresis(HysteresisParams {
                alpha_up_rad: 0.5,
                alpha_down_rad: 0.3,
                increment: Table1::<f64>::from_const(&AX, &INC),
            })
            .with_controls(&CONTROLS);
        assert!(m.check().is_ok());
        let mut st = m.initial_state(&sample(0.4, 0.2), 0.3).unwrap();
        assert!((st.output().value - (0.4 + 0.1)).abs() < 1e-15);
        assert_eq!(st.output().x_sep, 1.0);
        for (a, sep) in [(0.45, false), (0.5, true), (0.4, true), (0.3, false)] {
            let o = m.step(&mut st, &sample(a, 0.2), 0.3, 0.01).unwrap();
            let expect = a + 0.1 + if sep { -0.3 } else { 0.0 };
            assert!((o.value - expect).abs() < 1e-15, "alpha {a}: {o:?}");
            assert_eq!(o.x_sep, if sep { 0.0 } else { 1.0 });
        }
        // A deflection beyond the control table is clamped and flagged.
        let o = m.step(&mut st, &sample(0.3, 3.0), 0.3, 0.01).unwrap();
        assert!(o.flags.contains(Flags::TABLE_CLAMPED));
    }

    static DAMP: [f64; 2] = [-6.0, -3.0]; // C_q from -6 at alpha -1 to -3 at alpha 2

    #[test]
    fn the_damping_block_adds_c_q_of_alpha_times_q_hat() {
        let m = linear_qs().with_damping(Table1::<f64>::from_const(&AX, &DAMP));
        assert!(m.check().is_ok());
        let (c_m, v) = (0.3, 30.0);
        let at = |a: f64, q: f64| FlowSample::pitch(a, q, v);
        let mut st = m.initial_state(&at(0.5, 0.0), c_m).unwrap();
        assert!((st.output().value - 0.5).abs() < 1e-15);
        for (a, q) in [(0.5, 2.0), (1.1, -3.0), (-0.4, 1.5)] {
            let o = m.step(&mut st, &at(a, q), c_m, 0.01).unwrap();
            let c_q = -6.0 + 3.0 * (a + 1.0) / 3.0;
            let q_hat = q * c_m / (2.0 * v);
            assert!(
                (o.value - (a + c_q * q_hat)).abs() < 1e-14,
                "alpha {a}: {o:?}"
            );
        }
        // Beyond its table the damping is clamped and flagged.
        let o = m.step(&mut st, &at(2.5, 1.0), c_m, 0.01).unwrap();
        assert!(o.flags.contains(Flags::TABLE_CLAMPED));
    }

    #[test]
    fn a_chosen_hysteresis_branch_holds_inside_the_band_only() {
        let m = linear_qs().with_hysteresis(HysteresisParams {
            alpha_up_rad: 0.5,
            alpha_down_rad: 0.3,
            increment: Table1::<f64>::from_const(&AX, &INC),
        });
        let at = |a: f64, sep: bool| {
            m.initial_state_on_branch(&sample(a, 0.0), 0.3, sep)
                .unwrap()
        };
        // (alpha, asked, branch): outside the band the asked branch gives way, as in a step.
        for (a, asked, sep) in [
            (0.4, true, true),
            (0.4, false, false),
            (0.3, true, false),
            (0.5, false, true),
            (0.6, false, true),
            (0.1, true, false),
        ] {
            let st = at(a, asked);
            assert_eq!(st.hysteresis_separated(), sep, "alpha {a} asked {asked}");
            let expect = a + if sep { -0.3 } else { 0.0 };
            assert!((st.output().value - expect).abs() < 1e-15);
            // A step from a static point on that branch agrees with the block's own rule.
            let mut s2 = st;
            let o = m.step(&mut s2, &sample(a, 0.0), 0.3, 0.01).unwrap();
            assert_eq!(o.value, st.output().value);
        }
        // The default steady branch is what initial_state gives.
        let d = m.initial_state(&sample(0.4, 0.0), 0.3).unwrap();
        assert!(!d.hysteresis_separated());
        assert!(!linear_qs()
            .initial_state_on_branch(&sample(0.4, 0.0), 0.3, true)
            .unwrap()
            .hysteresis_separated());
    }

    #[test]
    fn delay_then_filter() {
        let delayed = linear_qs().with_delay(DelayParams { delay_s: 0.05 });
        let mut st = delayed.initial_state(&sample(0.0, 0.0), 0.3).unwrap();
        // Ramp alpha = t: delayed output is t - 0.05 once past the delay, 0 before.
        for i in 1..=100 {
            let t = i as f64 * 0.01;
            let o = delayed.step(&mut st, &sample(t, 0.0), 0.3, 0.01).unwrap();
            let expect = (t - 0.05).max(0.0);
            assert!((o.value - expect).abs() < 1e-12, "t {t}: {}", o.value);
        }
        let filt = FilterParams {
            natural_frequency_hz: 2.0,
            damping_ratio: 0.7,
        };
        let both = delayed.with_filter(filt);
        let mut st = both.initial_state(&sample(0.0, 0.0), 0.3).unwrap();
        let mut fs = filt.initial(0.0);
        let mut ds = DelayParams { delay_s: 0.05 }.initial(0.0);
        for i in 1..=100 {
            let t = i as f64 * 0.01;
            let o = both.step(&mut st, &sample(t, 0.0), 0.3, 0.01).unwrap();
            let (d, _) = DelayParams { delay_s: 0.05 }.step(&mut ds, t, 0.01);
            assert!((o.value - filt.step(&mut fs, d, 0.01)).abs() < 1e-15);
        }
    }

    #[test]
    fn invalid_blocks_are_reported() {
        let bad_h = linear_qs().with_hysteresis(HysteresisParams {
            alpha_up_rad: 0.3,
            alpha_down_rad: 0.5,
            increment: Table1::<f64>::from_const(&AX, &INC),
        });
        assert_eq!(bad_h.check(), Err(ModelError::Hysteresis));
        let bad_d = linear_qs().with_delay(DelayParams { delay_s: -1.0 });
        assert_eq!(bad_d.check(), Err(ModelError::Delay));
        let bad_f = linear_qs().with_filter(FilterParams {
            natural_frequency_hz: 0.0,
            damping_ratio: 0.5,
        });
        assert_eq!(bad_f.check(), Err(ModelError::Filter));
        static BAD: [ControlIncrement<'static, f64>; 1] = [ControlIncrement {
            control_index: 9,
            table: Table2::<f64>::from_const(&AX, &DX, &DZ),
        }];
        let bad_c = linear_qs().with_controls(&BAD);
        assert_eq!(bad_c.check(), Err(ModelError::Control));
        // Even unchecked, a step with it does not panic (the increment is skipped).
        let mut st = bad_c.initial_state(&sample(0.1, 0.0), 0.3).unwrap();
        assert!(bad_c.step(&mut st, &sample(0.2, 0.0), 0.3, 0.01).is_ok());
        let mut lag = lag_model(4.9);
        if let Dynamics::SeparationLag(p) = &mut lag.dynamics {
            p.tau1 = -2.0;
        }
        assert_eq!(lag.check(), Err(ModelError::SeparationLag));
    }
}

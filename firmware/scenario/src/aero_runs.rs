//! Runs `qs` and `sl`: the core's [`AeroModel`] (what the FMU, the C ABI and a flight
//! computer call) with the shipped default model set in `f32`, of kind quasi-steady and
//! state-space (Goman-Khrabrov separation lag), over the motion: reset at sample 0, then one
//! step per sample. Halfway through, tau1 and tau2 are retuned (as an FMU tunable parameter
//! would be), so both the model's own and overridden lag times run.
//!
//! After the steps, the run checks (and prints as events) what must hold on both platforms:
//! a NaN input and a zero step are refused with the documented error and leave the state
//! untouched; the serialized state (printed byte for byte) restores a model that continues
//! exactly like the original.

use core::fmt::Write;

use hialpha_core::aero::{AeroInput, AeroModel, AeroOutput, AeroState, ModelKind};
use hialpha_core::{default_model, StepError};

use crate::motion::{self, DT_S, STEPS};
use crate::record::Recorder;
use crate::{Failure, ScenarioError};

/// Tunings applied halfway through the run: (tau1, tau2) in units of c/V.
const RETUNE: (f32, f32) = (2.5, 1.5);

/// Length of a serialized `f32` state (bytes).
const STATE_BUF: usize = AeroState::<f32>::SERIALIZED_LEN;

fn input(i: u32) -> AeroInput<f32> {
    let s = motion::sample(i);
    AeroInput {
        alpha_rad: s.alpha_rad,
        q_rad_s: s.q_rad_s,
        airspeed_m_s: s.airspeed_m_s,
        // A canard schedule, so the control input is not constant.
        canard_rad: 0.05 * hialpha_core::Real::sin(0.3 * i as f32 * DT_S),
    }
}

fn values(o: &AeroOutput<f32>) -> [(&'static str, f32); 4] {
    [("cl", o.cl), ("cd", o.cd), ("cm", o.cm), ("x", o.x_sep)]
}

fn state_bytes(m: &AeroModel<'_, f32>, buf: &mut [u8; STATE_BUF]) -> Option<usize> {
    m.state().to_bytes(buf).ok()
}

/// Runs the default `f32` model set of `kind`, printing under `tag`.
pub fn run<W: Write>(
    rec: &mut Recorder<'_, W>,
    tag: &'static str,
    kind: ModelKind,
) -> Result<(), ScenarioError> {
    let fail = |step, what| ScenarioError {
        run: tag,
        step,
        what,
    };
    let out_err = |step| move |_| fail(step, Failure::Output);
    let mut m = AeroModel::new(default_model::aero_set_f32(), kind)
        .map_err(|_| fail(0, Failure::Check("the default set provides this kind")))?;
    let o = m.reset(&input(0)).map_err(|e| fail(0, Failure::Step(e)))?;
    rec.step(tag, 0, &values(&o), o.flags.0)
        .map_err(out_err(0))?;
    for i in 1..STEPS {
        if i == STEPS / 2 {
            m.set_tau1(RETUNE.0)
                .and_then(|()| m.set_tau2(RETUNE.1))
                .map_err(|_| fail(i, Failure::Check("valid tau1, tau2 accepted")))?;
        }
        let o = m
            .step(&input(i), DT_S)
            .map_err(|e| fail(i, Failure::Step(e)))?;
        rec.step(tag, i, &values(&o), o.flags.0)
            .map_err(out_err(i))?;
    }

    // Refused steps leave the state exactly as it was.
    let before = m.state();
    let mut bad = input(STEPS);
    bad.alpha_rad = f32::NAN;
    if m.step(&bad, DT_S) != Err(StepError::NonFiniteInput) || m.state() != before {
        return Err(fail(STEPS, Failure::Check("NaN input refused, state kept")));
    }
    rec.event(tag, STEPS, "nan-input refused state-kept")
        .map_err(out_err(STEPS))?;
    if m.step(&input(STEPS), 0.0) != Err(StepError::InvalidStepSize) || m.state() != before {
        return Err(fail(STEPS, Failure::Check("zero step refused, state kept")));
    }
    rec.event(tag, STEPS, "zero-step refused state-kept")
        .map_err(out_err(STEPS))?;

    // The serialized state, and a model restored from it, continue like the original.
    let mut buf = [0u8; STATE_BUF];
    let n =
        state_bytes(&m, &mut buf).ok_or_else(|| fail(STEPS, Failure::Check("state serializes")))?;
    let bytes = buf
        .get(..n)
        .ok_or_else(|| fail(STEPS, Failure::Check("state length")))?;
    rec.event_bytes(tag, STEPS, "state", bytes)
        .map_err(out_err(STEPS))?;
    let restored = AeroState::<f32>::from_bytes(bytes)
        .map_err(|_| fail(STEPS, Failure::Check("state deserializes")))?;
    let mut copy = m;
    copy.reset(&input(0))
        .map_err(|e| fail(STEPS, Failure::Step(e)))?;
    copy.set_state(&restored)
        .map_err(|_| fail(STEPS, Failure::Check("restored state accepted")))?;
    let a = m.step(&input(STEPS), DT_S);
    let b = copy.step(&input(STEPS), DT_S);
    match (a, b) {
        (Ok(a), Ok(b))
            if values(&a).map(|v| v.1.to_bits()) == values(&b).map(|v| v.1.to_bits()) =>
        {
            rec.step(tag, STEPS, &values(&a), a.flags.0)
                .map_err(out_err(STEPS))?;
        }
        _ => {
            return Err(fail(
                STEPS,
                Failure::Check("restored model continues identically"),
            ))
        }
    }
    rec.end_run(tag).map_err(out_err(STEPS))
}

//! Runs `mlp` and `narx`: the networks of [`crate::networks`] as the core's
//! [`CoefficientModel`]s (`Dynamics::FeedForward`, `Dynamics::Recurrent`), started in the
//! steady state at sample 0 and stepped through the motion, with the default model's
//! reference length. A NaN sample must be refused with the state left as it was.

use core::fmt::Write;

use hialpha_core::default_model::REFERENCE_LENGTH_M_F32;
use hialpha_core::model::{CoefficientModel, CoefficientOutput, Dynamics};
use hialpha_core::StepError;

use crate::motion::{self, DT_S, STEPS};
use crate::networks::{MLP_4_16_1, NARX_6_8};
use crate::record::Recorder;
use crate::{Failure, ScenarioError};

fn sample(i: u32) -> hialpha_core::FlowSample<f32> {
    let mut s = motion::sample(i);
    // The canard schedule of the aero runs, as control 0 (the MLP's fourth input).
    s.controls_rad[0] = 0.05 * hialpha_core::Real::sin(0.3 * i as f32 * DT_S);
    s
}

fn values(o: &CoefficientOutput<f32>) -> [(&'static str, f32); 2] {
    [("c", o.value), ("x", o.x_sep)]
}

/// Steps `model` through the motion under `tag` (shared with [`crate::block_runs`]).
pub(crate) fn run_model<W: Write>(
    rec: &mut Recorder<'_, W>,
    tag: &'static str,
    model: &CoefficientModel<'_, f32>,
) -> Result<(), ScenarioError> {
    let fail = |step, what| ScenarioError {
        run: tag,
        step,
        what,
    };
    let out_err = |step| move |_| fail(step, Failure::Output);
    model
        .check()
        .map_err(|_| fail(0, Failure::Check("network shape valid")))?;
    let c = REFERENCE_LENGTH_M_F32;
    let mut st = model
        .initial_state(&sample(0), c)
        .map_err(|e| fail(0, Failure::Step(e)))?;
    let o = st.output();
    rec.step(tag, 0, &values(&o), o.flags.0)
        .map_err(out_err(0))?;
    for i in 1..STEPS {
        let o = model
            .step(&mut st, &sample(i), c, DT_S)
            .map_err(|e| fail(i, Failure::Step(e)))?;
        rec.step(tag, i, &values(&o), o.flags.0)
            .map_err(out_err(i))?;
    }
    let before = st;
    let mut bad = sample(STEPS);
    bad.alpha_dot_rad_s = f32::INFINITY;
    if model.step(&mut st, &bad, c, DT_S) != Err(StepError::NonFiniteInput) || st != before {
        return Err(fail(
            STEPS,
            Failure::Check("infinite input refused, state kept"),
        ));
    }
    rec.event(tag, STEPS, "inf-input refused state-kept")
        .map_err(out_err(STEPS))?;
    rec.end_run(tag).map_err(out_err(STEPS))
}

/// Runs both networks.
pub fn run<W: Write>(rec: &mut Recorder<'_, W>) -> Result<(), ScenarioError> {
    run_model(
        rec,
        "mlp",
        &CoefficientModel::new(Dynamics::FeedForward(&MLP_4_16_1)),
    )?;
    run_model(
        rec,
        "narx",
        &CoefficientModel::new(Dynamics::Recurrent(&NARX_6_8)),
    )
}

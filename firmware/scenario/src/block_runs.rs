//! Runs `onera` and `blk`: the models a diagnosis adds, as [`CoefficientModel`]s stepped
//! through the motion like the networks.
//!
//! - `onera`: the ONERA dynamic-stall model of the lift, on the synthetic lift curve of
//!   [`crate::foundations`] and its linear extension `C_lin = 0.9 * 2 pi alpha`. The
//!   parameters are representative magnitudes for lift (of the order of those Petot 1989
//!   lists), not identified values: lambda 0.17, s 0.94, sigma 2.7, a0 0.25, a2 0.1, r0 0.2,
//!   r2 0.1, e2 -0.6.
//! - `blk`: the default model's Goman-Khrabrov lift tables with every block composed on top:
//!   static hysteresis (up 16 deg, down 10 deg, increment -0.15 on the separated branch), the
//!   canard increment grid of [`crate::foundations`] (control 0), a pure delay of 7 ms (not a
//!   multiple of the step) and a 25 Hz, zeta 0.6 measurement filter.

use core::fmt::Write;

use hialpha_core::blocks::control::ControlIncrement;
use hialpha_core::blocks::delay::DelayParams;
use hialpha_core::blocks::filter::FilterParams;
use hialpha_core::blocks::hysteresis::HysteresisParams;
use hialpha_core::default_model as dm;
use hialpha_core::model::{CoefficientModel, Dynamics};
use hialpha_core::onera::OneraParams;
use hialpha_core::separation_lag::SeparationLagParams;
use hialpha_core::table::{Table1, Table2};

use crate::foundations::{CL_ALPHA_RAD, CL_STATIC, DC_ALPHA_RAD, DC_DELTA_RAD, DC_GRID};
use crate::network_runs::run_model;
use crate::record::Recorder;
use crate::{Failure, ScenarioError};

const C_LINEAR: [f32; 17] = {
    let mut y = [0.0; 17];
    let mut i = 0;
    while i < 17 {
        y[i] = 0.9 * 2.0 * core::f32::consts::PI * CL_ALPHA_RAD[i];
        i += 1;
    }
    y
};
const HYST_ALPHA_RAD: [f32; 2] = [0.0, 0.6];
const HYST_INCREMENT: [f32; 2] = [-0.15, -0.15];

/// Runs both.
pub fn run<W: Write>(rec: &mut Recorder<'_, W>) -> Result<(), ScenarioError> {
    let bad = |tag| {
        move |e| ScenarioError {
            run: tag,
            step: 0,
            what: Failure::Table(e),
        }
    };
    let table = |tag, r: Result<Table1<'static, f32>, _>| r.map_err(bad(tag));
    let onera = OneraParams {
        c_static: table("onera", Table1::new(&CL_ALPHA_RAD, &CL_STATIC))?,
        c_linear: table("onera", Table1::new(&CL_ALPHA_RAD, &C_LINEAR))?,
        lambda: 0.17,
        s: 0.94,
        sigma: 2.7,
        a0: 0.25,
        a2: 0.1,
        r0: 0.2,
        r2: 0.1,
        e2: -0.6,
    };
    run_model(rec, "onera", &CoefficientModel::new(Dynamics::Onera(onera)))?;

    let a = &dm::ALPHA_RAD_F32;
    let lag = SeparationLagParams {
        x0: table("blk", Table1::new(a, &dm::X0_F32))?,
        c_static: table("blk", Table1::new(a, &dm::CL_STATIC_F32))?,
        c_delta: table("blk", Table1::new(a, &dm::CL_DELTA_F32))?,
        c_q: table("blk", Table1::new(a, &dm::CL_Q_F32))?,
        tau1: dm::TAU1_F32,
        tau2: dm::TAU2_F32,
    };
    let controls = [ControlIncrement {
        control_index: 0,
        table: Table2::new(&DC_ALPHA_RAD, &DC_DELTA_RAD, &DC_GRID).map_err(bad("blk"))?,
    }];
    let model = CoefficientModel::new(Dynamics::SeparationLag(lag))
        .with_hysteresis(HysteresisParams {
            alpha_up_rad: 0.279_252_68,
            alpha_down_rad: 0.174_532_92,
            increment: table("blk", Table1::new(&HYST_ALPHA_RAD, &HYST_INCREMENT))?,
        })
        .with_controls(&controls)
        .with_delay(DelayParams { delay_s: 0.007 })
        .with_filter(FilterParams {
            natural_frequency_hz: 25.0,
            damping_ratio: 0.6,
        });
    run_model(rec, "blk", &model)
}

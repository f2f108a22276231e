//! An independent simulation of the compiled-in model for the FMU tests: it drives the core's
//! `AeroModel` directly, with its own unit conversion and none of the FMU code, so comparing
//! it with the FMU checks the whole FMI layer (value references, units, initialization, step
//! semantics, time handling, parameter plumbing).

use hialpha_core::aero::{AeroInput, AeroModel, ModelKind};

use crate::model_set::aero_set;

/// Options of a reference run; `None` = the model set's own value.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options {
    /// Model kind (default: state-space).
    pub kind: Option<u32>,
    /// tau1 override (units of c/V).
    pub tau1: Option<f64>,
    /// tau2 override (units of c/V).
    pub tau2: Option<f64>,
    /// Reference length (m).
    pub reference_length_m: Option<f64>,
}

/// The reference simulation.
#[derive(Debug)]
pub struct Reference {
    model: AeroModel<'static, f64>,
    started: bool,
}

const DEG: f64 = core::f64::consts::PI / 180.0;

impl Reference {
    /// A simulation with `o`.
    pub fn new(o: &Options) -> Result<Reference, String> {
        let kind = ModelKind::from_index(o.kind.unwrap_or(ModelKind::StateSpace as u32))
            .ok_or("unknown model kind")?;
        let mut model = AeroModel::new(aero_set(), kind).map_err(|e| e.to_string())?;
        if let Some(c) = o.reference_length_m {
            model.set_reference_length_m(c).map_err(|e| e.to_string())?;
        }
        if let Some(t) = o.tau1 {
            model.set_tau1(t).map_err(|e| e.to_string())?;
        }
        if let Some(t) = o.tau2 {
            model.set_tau2(t).map_err(|e| e.to_string())?;
        }
        Ok(Reference {
            model,
            started: false,
        })
    }

    /// First call: the steady state at `u` (dt_s ignored); afterwards a step of `dt_s` with
    /// the flow `u` = [alpha_deg, q_deg_s, airspeed_m_s, canard_deg] at its end. Returns
    /// [cl, cd, cm, x_sep, flags].
    pub fn row(&mut self, dt_s: f64, u: [f64; 4]) -> Result<[f64; 5], String> {
        let inp = AeroInput {
            alpha_rad: u[0] * DEG,
            q_rad_s: u[1] * DEG,
            airspeed_m_s: u[2],
            canard_rad: u[3] * DEG,
        };
        let o = if self.started {
            self.model.step(&inp, dt_s)
        } else {
            self.started = true;
            self.model.reset(&inp)
        }
        .map_err(|e| e.to_string())?;
        Ok([o.cl, o.cd, o.cm, o.x_sep, f64::from(o.flags.0)])
    }
}

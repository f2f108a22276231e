//! The only file that talks to the core model: converts the FMU's units (deg, deg/s) to the
//! core's (rad, rad/s) and back, owns the per-instance model parameters, and steps the state.
//!
//! SCAFFOLD: until `hialpha_core::aero` lands this holds a small separation-lag model with the
//! same interface, so that the FMI layer can be built and tested. It is replaced, not kept.

use hialpha_core::StepError;

/// Highest value of the `model` parameter.
pub const MAX_MODEL_KIND: i32 = 4;
/// Description of the `model` parameter (goes into the XML).
pub const MODEL_KIND_DESCRIPTION: &str =
    "Model kind: 0 quasi-steady, 1 state-space (Goman-Khrabrov separation lag), 2 feed-forward network, 3 recurrent (NARX) network, 4 ONERA dynamic stall";

/// Parameters a user may set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Model kind (see [`MODEL_KIND_DESCRIPTION`]).
    pub kind: i32,
    /// Reference length c (m).
    pub reference_length_m: f64,
    /// Separation-lag tau1 (units of c/V).
    pub tau1: f64,
    /// Separation-lag tau2 (units of c/V).
    pub tau2: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            kind: 1,
            reference_length_m: 0.5,
            tau1: 8.0,
            tau2: 2.0,
        }
    }
}

/// Inputs in FMU units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// Angle of attack (deg).
    pub alpha_deg: f64,
    /// Pitch rate (deg/s).
    pub q_deg_s: f64,
    /// Airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Canard deflection (deg).
    pub canard_deg: f64,
}

/// Outputs of one evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Outputs {
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Pitching-moment coefficient.
    pub cm: f64,
    /// Separation state.
    pub x_sep: f64,
    /// Status flags (bits of `hialpha_core::Flags`).
    pub flags: u32,
}

/// Model state (scaffold).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    alpha_rad: f64,
    x: f64,
}

/// Bytes of a serialized [`State`].
pub const STATE_BYTES: usize = 16;

impl State {
    /// Pointer-free little-endian bytes.
    pub fn to_bytes(&self) -> [u8; STATE_BYTES] {
        let mut b = [0u8; STATE_BYTES];
        b[..8].copy_from_slice(&self.alpha_rad.to_le_bytes());
        b[8..].copy_from_slice(&self.x.to_le_bytes());
        b
    }
    /// Inverse of [`State::to_bytes`]; `None` for a wrong length or non-finite values.
    pub fn from_bytes(b: &[u8]) -> Option<State> {
        if b.len() != STATE_BYTES {
            return None;
        }
        let a = f64::from_le_bytes(b[..8].try_into().ok()?);
        let x = f64::from_le_bytes(b[8..].try_into().ok()?);
        (a.is_finite() && x.is_finite()).then_some(State { alpha_rad: a, x })
    }
}

/// One instance's model.
#[derive(Clone, Debug)]
pub struct Plant {
    params: Params,
}

fn x0(alpha: f64) -> f64 {
    1.0 / (1.0 + libm_exp((alpha - 0.3) * 20.0))
}
fn libm_exp(v: f64) -> f64 {
    v.exp()
}

impl Plant {
    /// The model for `params`, or why it cannot be built.
    pub fn new(params: &Params) -> Result<Plant, String> {
        if !(0..=MAX_MODEL_KIND).contains(&params.kind) {
            return Err(format!(
                "model = {} is not one of 0..={MAX_MODEL_KIND}",
                params.kind
            ));
        }
        Ok(Plant { params: *params })
    }
    /// Change the tunable time constants.
    pub fn set_tau(&mut self, tau1: f64, tau2: f64) {
        self.params.tau1 = tau1;
        self.params.tau2 = tau2;
    }
    fn out(&self, alpha: f64, x: f64) -> Outputs {
        Outputs {
            cl: 2.0 * alpha * (1.0 + x) / 2.0,
            cd: 0.02 + alpha * alpha,
            cm: -0.1 * alpha,
            x_sep: x,
            flags: 0,
        }
    }
    /// Steady state at `u` and its outputs.
    pub fn initial(&self, u: &Inputs) -> (State, Outputs) {
        let a = u.alpha_deg.to_radians();
        let s = State {
            alpha_rad: a,
            x: x0(a),
        };
        (s, self.out(a, s.x))
    }
    /// Advance `s` by `dt_s` with the flow `u` at the end of the step.
    pub fn step(&self, s: &mut State, u: &Inputs, dt_s: f64) -> Result<Outputs, StepError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(StepError::InvalidStepSize);
        }
        let a = u.alpha_deg.to_radians();
        let tau = self.params.tau1 * self.params.reference_length_m / u.airspeed_m_s.abs().max(0.5);
        let k = if tau > 0.0 { (-dt_s / tau).exp() } else { 0.0 };
        let x = x0(a) + (s.x - x0(a)) * k;
        *s = State { alpha_rad: a, x };
        Ok(self.out(a, x))
    }
}

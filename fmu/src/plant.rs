//! The only code of the FMU layer that calls the core model: converts the FMU's units
//! (deg, deg/s) to the core's (rad, rad/s), owns one instance's `AeroModel` (parameters and
//! state), and maps its results and errors.

use hialpha_core::aero::{AeroInput, AeroModel, AeroOutput, AeroState, ModelKind};
use hialpha_core::StepError;

use crate::model_set::aero_set;

/// Highest value of the `model` parameter (the core's `ModelKind::Onera`).
pub const MAX_MODEL_KIND: i32 = ModelKind::ALL.len() as i32 - 1;

/// Description of the `model` parameter (the XML adds which kinds this build provides).
pub const MODEL_KIND_DESCRIPTION: &str = "Model kind: 0 quasi-steady, 1 state-space (Goman-Khrabrov separation lag), 2 feed-forward network, 3 recurrent (NARX) network, 4 ONERA dynamic stall. Fixed before initialization; a kind the compiled-in model set lacks is refused with an error.";

/// The model kinds the compiled-in set provides, ascending.
pub fn available_kinds() -> Vec<i32> {
    ModelKind::ALL
        .iter()
        .filter(|k| aero_set().get(**k).is_some())
        .map(|k| *k as i32)
        .collect()
}

fn kind_name(k: i32) -> &'static str {
    match k {
        0 => "quasi-steady",
        1 => "state-space",
        2 => "feed-forward network",
        3 => "recurrent network",
        4 => "ONERA",
        _ => "unknown",
    }
}

/// Parameters a user may set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Model kind (`ModelKind` discriminant).
    pub kind: i32,
    /// Reference length c (m).
    pub reference_length_m: f64,
    /// Separation-lag tau1 (units of c/V).
    pub tau1: f64,
    /// Separation-lag tau2 (units of c/V).
    pub tau2: f64,
}

impl Default for Params {
    /// The compiled-in set's own values: the state-space kind when provided (else the first
    /// kind there is), its reference length, and the tau1/tau2 of its separation-lag models
    /// (0 when it has none).
    fn default() -> Self {
        let set = aero_set();
        let kind = if set.get(ModelKind::StateSpace).is_some() {
            ModelKind::StateSpace
        } else {
            ModelKind::ALL
                .into_iter()
                .find(|k| set.get(*k).is_some())
                .unwrap_or(ModelKind::QuasiSteady)
        };
        // tau of the state-space models even when another kind is the default.
        let lag = AeroModel::new(set, ModelKind::StateSpace).ok();
        Params {
            kind: kind as i32,
            reference_length_m: set.reference_length_m,
            tau1: lag.and_then(|m| m.tau1()).unwrap_or(0.0),
            tau2: lag.and_then(|m| m.tau2()).unwrap_or(0.0),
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

impl Inputs {
    #[inline]
    fn to_core(self) -> AeroInput<f64> {
        AeroInput {
            alpha_rad: self.alpha_deg.to_radians(),
            q_rad_s: self.q_deg_s.to_radians(),
            airspeed_m_s: self.airspeed_m_s,
            canard_rad: self.canard_deg.to_radians(),
        }
    }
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
    /// Separation state (1 attached, 0 separated).
    pub x_sep: f64,
    /// Status flags (bits of `hialpha_core::Flags`).
    pub flags: u32,
}

impl From<AeroOutput<f64>> for Outputs {
    #[inline]
    fn from(o: AeroOutput<f64>) -> Self {
        Outputs {
            cl: o.cl,
            cd: o.cd,
            cm: o.cm,
            x_sep: o.x_sep,
            flags: o.flags.0,
        }
    }
}

/// The core model's dynamic state.
pub type State = AeroState<f64>;

/// Serialized bytes of a state.
pub fn state_to_bytes(s: &State) -> Vec<u8> {
    let mut b = vec![0u8; State::SERIALIZED_LEN];
    // The buffer has exactly SERIALIZED_LEN bytes, the only failure condition.
    let n = s.to_bytes(&mut b).unwrap_or(0);
    b.truncate(n);
    b
}

/// Inverse of [`state_to_bytes`].
pub fn state_from_bytes(b: &[u8]) -> Result<State, String> {
    State::from_bytes(b).map_err(|e| format!("model state: {e}"))
}

/// One instance's model.
#[derive(Clone, Copy, Debug)]
pub struct Plant {
    model: AeroModel<'static, f64>,
}

impl Plant {
    /// The model for `params`, or why it cannot be built.
    pub fn new(p: &Params) -> Result<Plant, String> {
        let kind = u32::try_from(p.kind)
            .ok()
            .and_then(ModelKind::from_index)
            .ok_or_else(|| format!("model = {} is not one of 0..={MAX_MODEL_KIND}", p.kind))?;
        let set = aero_set();
        let mut model = AeroModel::new(set, kind).map_err(|_| {
            format!(
                "model = {} ({}) is not in the compiled-in model set \"{}\", which provides {:?}",
                p.kind,
                kind_name(p.kind),
                set.name,
                available_kinds()
            )
        })?;
        model
            .set_reference_length_m(p.reference_length_m)
            .map_err(|_| {
                format!(
                    "reference_length_m = {} must be finite and > 0",
                    p.reference_length_m
                )
            })?;
        let mut plant = Plant { model };
        plant.set_tau(p.tau1, p.tau2)?;
        Ok(plant)
    }

    /// Change the tunable time constants (finite and >= 0; the state is kept). Both are
    /// checked before either is applied, so a refusal changes nothing.
    pub fn set_tau(&mut self, tau1: f64, tau2: f64) -> Result<(), String> {
        // The core accepts any finite tau2; the FMU documents tau2 >= 0 (a delay, not a lead).
        for (name, t) in [("tau1", tau1), ("tau2", tau2)] {
            if !(t.is_finite() && t >= 0.0) {
                return Err(format!("{name} = {t} must be finite and >= 0"));
            }
        }
        let mut m = self.model;
        m.set_tau1(tau1)
            .map_err(|e| format!("tau1 = {tau1}: {e}"))?;
        m.set_tau2(tau2)
            .map_err(|e| format!("tau2 = {tau2}: {e}"))?;
        self.model = m;
        Ok(())
    }

    /// Outputs of the steady state at `u`, without changing this plant.
    pub fn steady_outputs(&self, u: &Inputs) -> Result<Outputs, StepError> {
        let mut m = self.model;
        m.reset(&u.to_core()).map(Outputs::from)
    }

    /// Put the model into its steady state at `u`.
    pub fn reset(&mut self, u: &Inputs) -> Result<Outputs, StepError> {
        self.model.reset(&u.to_core()).map(Outputs::from)
    }

    /// Advance by `dt_s` with the flow `u` at the end of the step; on error nothing changes.
    #[inline]
    pub fn step(&mut self, u: &Inputs, dt_s: f64) -> Result<Outputs, StepError> {
        self.model.step(&u.to_core(), dt_s).map(Outputs::from)
    }

    /// A copy of the dynamic state.
    pub fn state(&self) -> State {
        self.model.state()
    }

    /// Restore a state of the same model kind.
    pub fn set_state(&mut self, s: &State) -> Result<(), String> {
        self.model
            .set_state(s)
            .map_err(|e| format!("FMU state does not fit the model: {e}"))
    }
}

impl crate::fmu_plant::FmuPlant for Plant {
    type Inputs = Inputs;
    type Params = Params;
    type Outputs = Outputs;
    type State = State;

    const MODEL_IDENTIFIER: &'static str = "hialpha_aero";
    const DESCRIPTION: &'static str = "Unsteady aerodynamic coefficients (cl, cd, cm) at high angles of attack from hialpha-core: quasi-steady, Goman-Khrabrov separation lag, neural networks";
    const VARIABLES: &'static [crate::variables::Variable] = &crate::variables::VARIABLES;
    const UNITS: &'static [crate::variables::Unit] = &crate::variables::UNITS;
    const TOKEN: &'static str = crate::token::TOKEN;
    const DEFAULT_EXPERIMENT: (f64, f64) = (10.0, 0.001);
    const STATE_MAGIC: [u8; 8] = *b"hiaFMUs2";

    fn initial_inputs() -> Inputs {
        use crate::variables::{vr, Start, VARIABLES};
        let start = |r: u32| match VARIABLES[r as usize].start {
            Start::Real(x) => x,
            _ => 0.0,
        };
        Inputs {
            alpha_deg: start(vr::ALPHA_DEG),
            q_deg_s: start(vr::Q_DEG_S),
            airspeed_m_s: start(vr::AIRSPEED_M_S),
            canard_deg: start(vr::CANARD_DEG),
        }
    }
    fn default_params() -> Params {
        Params::default()
    }
    fn build(p: &Params) -> Result<Plant, String> {
        Plant::new(p)
    }
    fn update(&mut self, old: &Params, new: &Params) -> Result<(), String> {
        if new.kind != old.kind || new.reference_length_m != old.reference_length_m {
            *self = Plant::new(new)?;
            Ok(())
        } else {
            self.set_tau(new.tau1, new.tau2)
        }
    }
    fn initialize(&mut self, u: &Inputs) -> Result<Outputs, String> {
        self.reset(u).map_err(|e| e.to_string())
    }
    fn initial_outputs(&self, u: &Inputs) -> Result<Outputs, String> {
        self.steady_outputs(u).map_err(|e| e.to_string())
    }
    fn advance(&mut self, u: &Inputs, h_s: f64) -> Result<Outputs, String> {
        self.step(u, h_s).map_err(|e| e.to_string())
    }
    fn flags(o: &Outputs) -> u32 {
        o.flags
    }
    fn dynamic_state(&self) -> State {
        self.state()
    }
    fn restore_state(&mut self, s: &State) -> Result<(), String> {
        self.set_state(s)
    }
    fn get_real(u: &Inputs, p: &Params, o: &Outputs, r: u32) -> Option<f64> {
        use crate::variables::vr;
        Some(match r {
            vr::ALPHA_DEG => u.alpha_deg,
            vr::Q_DEG_S => u.q_deg_s,
            vr::AIRSPEED_M_S => u.airspeed_m_s,
            vr::CANARD_DEG => u.canard_deg,
            vr::CL => o.cl,
            vr::CD => o.cd,
            vr::CM => o.cm,
            vr::X_SEP => o.x_sep,
            vr::REFERENCE_LENGTH_M => p.reference_length_m,
            vr::TAU1 => p.tau1,
            vr::TAU2 => p.tau2,
            _ => return None,
        })
    }
    fn get_integer(_: &Inputs, p: &Params, o: &Outputs, r: u32) -> Option<i32> {
        use crate::variables::vr;
        match r {
            vr::MODEL => Some(p.kind),
            vr::STATUS_FLAGS => Some(o.flags as i32),
            _ => None,
        }
    }
    fn set_real(u: &mut Inputs, p: &mut Params, r: u32, x: f64) -> Result<(), String> {
        use crate::variables::vr;
        match r {
            vr::ALPHA_DEG => u.alpha_deg = x,
            vr::Q_DEG_S => u.q_deg_s = x,
            vr::AIRSPEED_M_S => u.airspeed_m_s = x,
            vr::CANARD_DEG => u.canard_deg = x,
            vr::REFERENCE_LENGTH_M if x > 0.0 => p.reference_length_m = x,
            vr::TAU1 if x >= 0.0 => p.tau1 = x,
            vr::TAU2 if x >= 0.0 => p.tau2 = x,
            vr::REFERENCE_LENGTH_M => return Err("must be > 0".into()),
            vr::TAU1 | vr::TAU2 => return Err("must be >= 0".into()),
            _ => return Err(format!("value reference {r} has no Real setter")),
        }
        Ok(())
    }
    fn set_integer(p: &mut Params, r: u32, x: i32) -> Result<(), String> {
        match r {
            crate::variables::vr::MODEL => {
                p.kind = x;
                Ok(())
            }
            _ => Err(format!("value reference {r} has no Integer setter")),
        }
    }
    fn start_from_model(r: u32, p: &Params) -> String {
        use crate::variables::vr;
        match r {
            vr::MODEL => p.kind.to_string(),
            vr::REFERENCE_LENGTH_M => crate::model_description::num(p.reference_length_m),
            vr::TAU1 => crate::model_description::num(p.tau1),
            vr::TAU2 => crate::model_description::num(p.tau2),
            _ => String::new(),
        }
    }
    fn xml_description(v: &crate::variables::Variable) -> String {
        if v.vr == crate::variables::vr::MODEL {
            let kinds: Vec<String> = available_kinds().iter().map(|k| k.to_string()).collect();
            format!(
                "{} This build (model set \"{}\") provides: {}.",
                v.description,
                aero_set().name,
                kinds.join(", ")
            )
        } else {
            v.description.to_owned()
        }
    }

    const VALUES_LEN: usize = 4 + 11 * 8 + 4;
    fn encode_values(u: &Inputs, p: &Params, o: &Outputs, b: &mut Vec<u8>) {
        b.extend_from_slice(&p.kind.to_le_bytes());
        for x in [
            u.alpha_deg,
            u.q_deg_s,
            u.airspeed_m_s,
            u.canard_deg,
            p.reference_length_m,
            p.tau1,
            p.tau2,
            o.cl,
            o.cd,
            o.cm,
            o.x_sep,
        ] {
            b.extend_from_slice(&x.to_le_bytes());
        }
        b.extend_from_slice(&o.flags.to_le_bytes());
    }
    fn decode_values(b: &[u8]) -> Result<(Inputs, Params, Outputs), String> {
        let w = |i: usize| {
            let mut a = [0u8; 4];
            a.copy_from_slice(&b[i..i + 4]);
            a
        };
        let kind = i32::from_le_bytes(w(0));
        let f = crate::fmu_plant::finite_f64s(&b[4..4 + 11 * 8])?;
        let flags = u32::from_le_bytes(w(4 + 11 * 8));
        Ok((
            Inputs {
                alpha_deg: f[0],
                q_deg_s: f[1],
                airspeed_m_s: f[2],
                canard_deg: f[3],
            },
            Params {
                kind,
                reference_length_m: f[4],
                tau1: f[5],
                tau2: f[6],
            },
            Outputs {
                cl: f[7],
                cd: f[8],
                cm: f[9],
                x_sep: f[10],
                flags,
            },
        ))
    }
    const STATE_LEN: usize = State::SERIALIZED_LEN;
    fn encode_state(s: &State) -> Vec<u8> {
        state_to_bytes(s)
    }
    fn decode_state(b: &[u8]) -> Result<State, String> {
        state_from_bytes(b)
    }
}

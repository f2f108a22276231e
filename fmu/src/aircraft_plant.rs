//! The aircraft plant of the `hialpha_aircraft` FMU: the only code of the FMU layer that calls
//! the core's 6-DOF [`Aircraft`]. It converts the FMU's units (deg, deg/s) to the core's (rad,
//! rad/s), trims the aircraft at initialization, integrates a communication step with the
//! core's fixed-step RK4, and serializes the aircraft state without pointers.
//!
//! # Integration of a communication step
//! The core's `Aircraft::step` is one classical RK4 step (controls held, separation states
//! advanced exactly over the step). A communication step of `h` seconds is integrated as
//! `n = ceil(h / INTERNAL_STEP_S)` (to a relative 1e-9) equal sub-steps of `h / n` (never longer than
//! [`INTERNAL_STEP_S`] = 5 ms, the step of the README scenarios; the engine's 0.1 s
//! fuel transport delay then fits the core's delay line, which holds 64 sub-steps), with the control inputs held over the whole communication step
//! (FMI's zero-order hold). So the FMU always lands exactly on `t + h`: when `h` is an
//! integer multiple of 5 ms the sub-steps are exactly 5 ms; otherwise they are slightly
//! shorter. The core's own simulation with the same sub-step sequence gives the same bits.
//!
//! # Initialization
//! At exitInitializationMode the aircraft is trimmed in steady wings-level flight
//! (`Aircraft::trim_level`, heading 0, clean: no stores) at the parameters
//! `trim_airspeed_m_s` and `trim_altitude_m`; the trim controls are reported as outputs
//! (`trim_elevator_deg`, `trim_throttle`). The control inputs act from the first doStep on;
//! their start values are the trim controls of the default parameters, so an unconnected
//! input keeps the aircraft in level flight.

use hialpha_core::aircraft::data::generic_fighter;
use hialpha_core::aircraft::engine::{FuelDelay, FUEL_DELAY_CAPACITY};
use hialpha_core::aircraft::mass::MassProperties;
use hialpha_core::aircraft::{
    AeroMode, Aircraft, AircraftOutputs, AircraftState, Controls, MAX_STRIPS, STATE_LEN,
};
use hialpha_core::{Flags, StepError};

/// Longest internal RK4 sub-step (s).
pub const INTERNAL_STEP_S: f64 = 5e-3;

/// Heading of the trim (rad): north.
const TRIM_HEADING_RAD: f64 = 0.0;
/// Stores attached at the trim: none (the clean aircraft).
const TRIM_STORES: u32 = 0;

/// Aerodynamic model of the wing strips (`aero_model` parameter).
pub const AERO_QUASI_STEADY: i32 = 0;
/// Goman-Khrabrov separation lag per strip.
pub const AERO_UNSTEADY: i32 = 1;

/// Parameters a user may set (all fixed before initialization).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Trim airspeed (m/s).
    pub trim_airspeed_m_s: f64,
    /// Trim altitude (m).
    pub trim_altitude_m: f64,
    /// [`AERO_QUASI_STEADY`] or [`AERO_UNSTEADY`].
    pub aero_model: i32,
}

impl Default for Params {
    /// 150 m/s at 3000 m with the unsteady (separation-lag) strips.
    fn default() -> Self {
        Params {
            trim_airspeed_m_s: 150.0,
            trim_altitude_m: 3000.0,
            aero_model: AERO_UNSTEADY,
        }
    }
}

impl Params {
    fn mode(&self) -> Result<AeroMode, String> {
        match self.aero_model {
            AERO_QUASI_STEADY => Ok(AeroMode::QuasiSteady),
            AERO_UNSTEADY => Ok(AeroMode::Unsteady),
            k => Err(format!(
                "aero_model = {k} is not 0 (quasi_steady) or 1 (unsteady)"
            )),
        }
    }
}

/// Control inputs in FMU units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// Elevator (deg), positive trailing edge down (nose down).
    pub elevator_deg: f64,
    /// Aileron (deg), positive rolls right.
    pub aileron_deg: f64,
    /// Rudder (deg), positive yaws nose right.
    pub rudder_deg: f64,
    /// Throttle, 0 (idle) .. 1 (full).
    pub throttle: f64,
}

impl Inputs {
    /// In the core's units.
    #[inline]
    pub fn to_core(self) -> Controls<f64> {
        Controls {
            elevator_rad: self.elevator_deg.to_radians(),
            aileron_rad: self.aileron_deg.to_radians(),
            rudder_rad: self.rudder_deg.to_radians(),
            throttle: self.throttle,
        }
    }

    fn from_core(c: &Controls<f64>) -> Inputs {
        Inputs {
            elevator_deg: c.elevator_rad.to_degrees(),
            aileron_deg: c.aileron_rad.to_degrees(),
            rudder_deg: c.rudder_rad.to_degrees(),
            throttle: c.throttle,
        }
    }
}

/// The trajectory columns in FMU units.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Outputs {
    /// True airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Angle of attack (deg).
    pub alpha_deg: f64,
    /// Sideslip (deg).
    pub beta_deg: f64,
    /// Body roll rate (deg/s).
    pub p_deg_s: f64,
    /// Body pitch rate (deg/s).
    pub q_deg_s: f64,
    /// Body yaw rate (deg/s).
    pub r_deg_s: f64,
    /// Bank (deg).
    pub phi_deg: f64,
    /// Pitch attitude (deg).
    pub theta_deg: f64,
    /// Heading (deg).
    pub psi_deg: f64,
    /// North position (m).
    pub north_m: f64,
    /// East position (m).
    pub east_m: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// Normal load factor (g, positive pulling up).
    pub nz: f64,
    /// Elevator of the level trim (deg).
    pub trim_elevator_deg: f64,
    /// Throttle of the level trim.
    pub trim_throttle: f64,
    /// Status flags of the last step (bits of `hialpha_core::Flags`).
    pub flags: u32,
}

impl Outputs {
    /// The FMU's columns of the core's outputs, with `flags` of the step and the trim.
    pub fn from_core(o: &AircraftOutputs<f64>, flags: Flags, trim: &Inputs) -> Outputs {
        Outputs {
            airspeed_m_s: o.airspeed_m_s,
            alpha_deg: o.alpha_rad.to_degrees(),
            beta_deg: o.beta_rad.to_degrees(),
            p_deg_s: o.p_rad_s.to_degrees(),
            q_deg_s: o.q_rad_s.to_degrees(),
            r_deg_s: o.r_rad_s.to_degrees(),
            phi_deg: o.phi_rad.to_degrees(),
            theta_deg: o.theta_rad.to_degrees(),
            psi_deg: o.psi_rad.to_degrees(),
            north_m: o.north_m,
            east_m: o.east_m,
            altitude_m: o.altitude_m,
            nz: o.nz,
            trim_elevator_deg: trim.elevator_deg,
            trim_throttle: trim.throttle,
            flags: (o.flags | flags).0,
        }
    }
}

/// Number of equal RK4 sub-steps for a communication step `h_s` (> 0, finite): the smallest
/// `n` with `h_s / n <= INTERNAL_STEP_S * (1 + 1e-9)`. The tolerance makes `h_s` = k * 5 ms
/// give exactly k sub-steps even when the master computes `h_s` as a difference of
/// accumulated times (fmpy's steps differ from 10 ms by 1e-14 relative after 200 steps).
pub fn substeps(h_s: f64) -> u64 {
    let r = h_s / INTERNAL_STEP_S;
    let n = (r * (1.0 - SUBSTEP_RTOL)).ceil();
    if n < 1.0 {
        1
    } else {
        n as u64
    }
}

/// Relative tolerance of [`substeps`].
pub const SUBSTEP_RTOL: f64 = 1e-9;

/// Upper bound on the sub-steps of one doStep: a longer communication step is refused
/// rather than freezing the master (1e6 sub-steps = 5000 s of flight).
pub const MAX_SUBSTEPS: u64 = 1_000_000;

/// The aircraft's dynamic state.
pub type State = AircraftState<f64>;

/// One instance's aircraft.
#[derive(Clone, Copy, Debug)]
pub struct Plant {
    aircraft: Aircraft<f64>,
    state: State,
    trimmed: State,
    trim: Inputs,
}

impl Plant {
    /// The aircraft for `p`, trimmed in level flight at its trim parameters.
    ///
    /// The trim is a pure function of the compiled-in data and `p`, and the most expensive
    /// part of an instance's life (Newton iterations on the equilibrium, about 60 us): the
    /// plant of the most recent parameter set is kept process-wide, so instantiating with
    /// unchanged parameters, fmiReset and fmiSetFMUstate (which rebuild the plant) do not
    /// trim again. The cache holds no instance state (every instance gets its own copy) and
    /// is keyed by the parameters' exact bits, so it cannot change a result.
    pub fn new(p: &Params) -> Result<Plant, String> {
        type Key = (u64, u64, i32);
        static LAST: std::sync::Mutex<Option<(Key, Result<Plant, String>)>> =
            std::sync::Mutex::new(None);
        let key = (
            p.trim_airspeed_m_s.to_bits(),
            p.trim_altitude_m.to_bits(),
            p.aero_model,
        );
        if let Ok(last) = LAST.lock() {
            if let Some((k, r)) = last.as_ref() {
                if *k == key {
                    return r.clone();
                }
            }
        }
        // Trim outside the lock: a concurrent instantiation at worst trims twice.
        let r = Plant::trimmed(p);
        if let Ok(mut last) = LAST.lock() {
            *last = Some((key, r.clone()));
        }
        r
    }

    /// [`Plant::new`] without the cache.
    fn trimmed(p: &Params) -> Result<Plant, String> {
        for (name, x) in [
            ("trim_airspeed_m_s", p.trim_airspeed_m_s),
            ("trim_altitude_m", p.trim_altitude_m),
        ] {
            if !x.is_finite() {
                return Err(format!("{name} = {x} must be finite"));
            }
        }
        let aircraft = Aircraft::new(generic_fighter(), p.mode()?)
            .map_err(|e| format!("aircraft data: {e}"))?;
        let t = aircraft
            .trim_level(
                p.trim_airspeed_m_s,
                p.trim_altitude_m,
                TRIM_HEADING_RAD,
                TRIM_STORES,
            )
            .map_err(|e| {
                format!(
                    "no level trim at trim_airspeed_m_s = {} and trim_altitude_m = {}: {e}",
                    p.trim_airspeed_m_s, p.trim_altitude_m
                )
            })?;
        Ok(Plant {
            aircraft,
            state: t.state,
            trimmed: t.state,
            trim: Inputs::from_core(&t.controls),
        })
    }

    /// Back to the trimmed state.
    pub fn retrim(&mut self) {
        self.state = self.trimmed;
    }

    /// The trim controls.
    pub fn trim_inputs(&self) -> Inputs {
        self.trim
    }

    /// Outputs of the current state with controls `u` (no step).
    pub fn outputs(&self, u: &Inputs) -> Outputs {
        let o = self.aircraft.outputs(&self.state, &u.to_core());
        Outputs::from_core(&o, Flags::NONE, &self.trim)
    }

    /// Advance by `h_s` with the controls `u` held; on error nothing changes.
    pub fn step(&mut self, u: &Inputs, h_s: f64) -> Result<Outputs, StepError> {
        if !(h_s.is_finite() && h_s > 0.0) || substeps(h_s) > MAX_SUBSTEPS {
            return Err(StepError::InvalidStepSize);
        }
        let c = u.to_core();
        let n = substeps(h_s);
        let dt = h_s / n as f64;
        let mut s = self.state;
        let mut flags = Flags::NONE;
        for _ in 0..n {
            flags |= self.aircraft.step(&mut s, &c, dt)?;
        }
        self.state = s;
        let o = self.aircraft.outputs(&s, &c);
        Ok(Outputs::from_core(&o, flags, &self.trim))
    }

    /// A copy of the dynamic state.
    pub fn state(&self) -> State {
        self.state
    }

    /// Restore a state (any finite state of this aircraft).
    pub fn set_state(&mut self, s: &State) {
        self.state = *s;
    }
}

/// Length of [`state_to_bytes`].
pub const STATE_SERIALIZED_LEN: usize =
    8 * (STATE_LEN + 3 * MAX_STRIPS + 1 + 2 * FUEL_DELAY_CAPACITY + 1 + 3 + 9 + 9 + 1) + 4;

/// Serialized bytes of a state, little-endian, no pointers: x, separation, section angle,
/// lag input, downwash, the fuel-flow history newest first, the step length of each of those
/// samples (0 = unknown), mass, cg, inertia, inverse inertia, time (f64 each), stores_attached
/// (u32). The delay line is stored as its history, not its ring-buffer position, and with its
/// step lengths, so a restored state behaves identically whatever the steps were.
pub fn state_to_bytes(s: &State) -> Vec<u8> {
    let mut b = Vec::with_capacity(STATE_SERIALIZED_LEN);
    let mut put = |x: f64| b.extend_from_slice(&x.to_le_bytes());
    s.x.iter().for_each(|x| put(*x));
    s.separation.iter().for_each(|x| put(*x));
    s.section_angle_rad.iter().for_each(|x| put(*x));
    s.lag_input.iter().for_each(|x| put(*x));
    put(s.downwash_rad);
    (0..FUEL_DELAY_CAPACITY).for_each(|k| put(s.fuel_delay.delayed(k).0));
    (0..FUEL_DELAY_CAPACITY).for_each(|k| put(s.fuel_delay.duration(k)));
    put(s.mass.mass_kg);
    s.mass.cg_m.iter().for_each(|x| put(*x));
    s.mass.inertia_kg_m2.iter().flatten().for_each(|x| put(*x));
    s.mass
        .inverse_inertia
        .iter()
        .flatten()
        .for_each(|x| put(*x));
    put(s.time_s);
    b.extend_from_slice(&s.stores_attached.to_le_bytes());
    b
}

/// Inverse of [`state_to_bytes`]; every number must be finite.
pub fn state_from_bytes(b: &[u8]) -> Result<State, String> {
    if b.len() != STATE_SERIALIZED_LEN {
        return Err(format!(
            "aircraft state has {} bytes, expected {STATE_SERIALIZED_LEN}",
            b.len()
        ));
    }
    let (floats, tail) = b.split_at(STATE_SERIALIZED_LEN - 4);
    let mut vals = floats
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])));
    if floats
        .chunks_exact(8)
        .any(|c| !f64::from_le_bytes(c.try_into().unwrap_or([0; 8])).is_finite())
    {
        return Err("aircraft state holds a non-finite number".into());
    }
    let mut next = || vals.next().unwrap_or(0.0);
    let mut arr = |a: &mut [f64]| a.iter_mut().for_each(|x| *x = next());
    let mut x = [0.0; STATE_LEN];
    let mut separation = [0.0; MAX_STRIPS];
    let mut section = [0.0; MAX_STRIPS];
    let mut lag = [0.0; MAX_STRIPS];
    let mut down = [0.0; 1];
    let mut hist = [0.0; FUEL_DELAY_CAPACITY];
    let mut durations = [0.0; FUEL_DELAY_CAPACITY];
    let mut mass = [0.0; 1];
    let mut cg = [0.0; 3];
    let mut inertia = [0.0; 9];
    let mut inverse = [0.0; 9];
    let mut time = [0.0; 1];
    for a in [
        &mut x[..],
        &mut separation,
        &mut section,
        &mut lag,
        &mut down,
        &mut hist,
        &mut durations,
        &mut mass,
        &mut cg,
        &mut inertia,
        &mut inverse,
        &mut time,
    ] {
        arr(a);
    }
    if durations.iter().any(|d| *d < 0.0) {
        return Err("aircraft state holds a negative fuel-delay step length".into());
    }
    // Rebuild the delay line: every slot pushed again, oldest first, so that `delayed(k)` =
    // hist[k] and `duration(k)` = durations[k].
    let mut fuel_delay = FuelDelay::filled(hist[FUEL_DELAY_CAPACITY - 1]);
    for (h, d) in hist.iter().zip(durations.iter()).rev() {
        fuel_delay.push_for(*h, *d);
    }
    let m3 = |v: &[f64; 9]| [[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]];
    Ok(State {
        x,
        separation,
        section_angle_rad: section,
        lag_input: lag,
        downwash_rad: down[0],
        fuel_delay,
        stores_attached: u32::from_le_bytes(tail.try_into().unwrap_or([0; 4])),
        mass: MassProperties {
            mass_kg: mass[0],
            cg_m: cg,
            inertia_kg_m2: m3(&inertia),
            inverse_inertia: m3(&inverse),
        },
        time_s: time[0],
    })
}

/// The trim controls of the default parameters (the inputs' start values). Computed once:
/// a pure function of compiled-in data, so caching it shares no instance state.
pub fn default_trim_inputs() -> Result<Inputs, String> {
    static TRIM: std::sync::OnceLock<Result<Inputs, String>> = std::sync::OnceLock::new();
    TRIM.get_or_init(|| Plant::new(&Params::default()).map(|p| p.trim_inputs()))
        .clone()
}

impl crate::fmu_plant::FmuPlant for Plant {
    type Inputs = Inputs;
    type Params = Params;
    type Outputs = Outputs;
    type State = State;

    const MODEL_IDENTIFIER: &'static str = "hialpha_aircraft";
    const DESCRIPTION: &'static str = "Six-degree-of-freedom agile fighter from hialpha-core (strip aerodynamics with Goman-Khrabrov separation lag or quasi-steady, fixed-step RK4 of at most 5 ms), trimmed in level flight at start";
    const VARIABLES: &'static [crate::variables::Variable] = &crate::aircraft_variables::VARIABLES;
    const UNITS: &'static [crate::variables::Unit] = &crate::aircraft_variables::UNITS;
    const TOKEN: &'static str = crate::token::AIRCRAFT_TOKEN;
    const DEFAULT_EXPERIMENT: (f64, f64) = (10.0, INTERNAL_STEP_S);
    const STATE_MAGIC: [u8; 8] = *b"hiaACs01";

    fn initial_inputs() -> Inputs {
        // If the default trim failed, instantiation reports it (build of the defaults fails).
        default_trim_inputs().unwrap_or(Inputs {
            elevator_deg: 0.0,
            aileron_deg: 0.0,
            rudder_deg: 0.0,
            throttle: 0.0,
        })
    }
    fn default_params() -> Params {
        Params::default()
    }
    fn build(p: &Params) -> Result<Plant, String> {
        Plant::new(p)
    }
    fn update(&mut self, _: &Params, new: &Params) -> Result<(), String> {
        *self = Plant::new(new)?;
        Ok(())
    }
    fn initialize(&mut self, u: &Inputs) -> Result<Outputs, String> {
        let c = u.to_core();
        if ![c.elevator_rad, c.aileron_rad, c.rudder_rad, c.throttle]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err("control inputs must be finite".into());
        }
        self.retrim();
        Ok(self.outputs(u))
    }
    fn initial_outputs(&self, u: &Inputs) -> Result<Outputs, String> {
        let mut p = *self;
        p.initialize(u)
    }
    fn advance(&mut self, u: &Inputs, h_s: f64) -> Result<Outputs, String> {
        if substeps(h_s) > MAX_SUBSTEPS {
            return Err(format!(
                "communicationStepSize = {h_s} s needs more than {MAX_SUBSTEPS} internal steps"
            ));
        }
        self.step(u, h_s).map_err(|e| e.to_string())
    }
    fn flags(o: &Outputs) -> u32 {
        o.flags
    }
    fn dynamic_state(&self) -> State {
        self.state()
    }
    fn restore_state(&mut self, s: &State) -> Result<(), String> {
        self.set_state(s);
        Ok(())
    }
    fn get_real(u: &Inputs, p: &Params, o: &Outputs, r: u32) -> Option<f64> {
        use crate::aircraft_variables::vr;
        Some(match r {
            vr::ELEVATOR_DEG => u.elevator_deg,
            vr::AILERON_DEG => u.aileron_deg,
            vr::RUDDER_DEG => u.rudder_deg,
            vr::THROTTLE => u.throttle,
            vr::AIRSPEED_M_S => o.airspeed_m_s,
            vr::ALPHA_DEG => o.alpha_deg,
            vr::BETA_DEG => o.beta_deg,
            vr::P_DEG_S => o.p_deg_s,
            vr::Q_DEG_S => o.q_deg_s,
            vr::R_DEG_S => o.r_deg_s,
            vr::PHI_DEG => o.phi_deg,
            vr::THETA_DEG => o.theta_deg,
            vr::PSI_DEG => o.psi_deg,
            vr::NORTH_M => o.north_m,
            vr::EAST_M => o.east_m,
            vr::ALTITUDE_M => o.altitude_m,
            vr::NZ => o.nz,
            vr::TRIM_ELEVATOR_DEG => o.trim_elevator_deg,
            vr::TRIM_THROTTLE => o.trim_throttle,
            vr::TRIM_AIRSPEED_M_S => p.trim_airspeed_m_s,
            vr::TRIM_ALTITUDE_M => p.trim_altitude_m,
            _ => return None,
        })
    }
    fn get_integer(_: &Inputs, p: &Params, o: &Outputs, r: u32) -> Option<i32> {
        use crate::aircraft_variables::vr;
        match r {
            vr::AERO_MODEL => Some(p.aero_model),
            vr::STATUS_FLAGS => Some(o.flags as i32),
            _ => None,
        }
    }
    fn set_real(u: &mut Inputs, p: &mut Params, r: u32, x: f64) -> Result<(), String> {
        use crate::aircraft_variables::vr;
        match r {
            vr::ELEVATOR_DEG => u.elevator_deg = x,
            vr::AILERON_DEG => u.aileron_deg = x,
            vr::RUDDER_DEG => u.rudder_deg = x,
            vr::THROTTLE => u.throttle = x,
            vr::TRIM_AIRSPEED_M_S if x > 0.0 => p.trim_airspeed_m_s = x,
            vr::TRIM_AIRSPEED_M_S => return Err("must be > 0".into()),
            vr::TRIM_ALTITUDE_M => p.trim_altitude_m = x,
            _ => return Err(format!("value reference {r} has no Real setter")),
        }
        Ok(())
    }
    fn set_integer(p: &mut Params, r: u32, x: i32) -> Result<(), String> {
        match r {
            crate::aircraft_variables::vr::AERO_MODEL => {
                if x != AERO_QUASI_STEADY && x != AERO_UNSTEADY {
                    return Err("must be 0 (quasi_steady) or 1 (unsteady)".into());
                }
                p.aero_model = x;
                Ok(())
            }
            _ => Err(format!("value reference {r} has no Integer setter")),
        }
    }
    fn start_from_model(r: u32, p: &Params) -> String {
        use crate::aircraft_variables::vr;
        use crate::model_description::num;
        let t = Self::initial_inputs();
        match r {
            vr::ELEVATOR_DEG => num(t.elevator_deg),
            vr::THROTTLE => num(t.throttle),
            vr::TRIM_AIRSPEED_M_S => num(p.trim_airspeed_m_s),
            vr::TRIM_ALTITUDE_M => num(p.trim_altitude_m),
            vr::AERO_MODEL => p.aero_model.to_string(),
            _ => String::new(),
        }
    }

    const VALUES_LEN: usize = 4 + 21 * 8 + 4;
    fn encode_values(u: &Inputs, p: &Params, o: &Outputs, b: &mut Vec<u8>) {
        b.extend_from_slice(&p.aero_model.to_le_bytes());
        for x in [
            u.elevator_deg,
            u.aileron_deg,
            u.rudder_deg,
            u.throttle,
            p.trim_airspeed_m_s,
            p.trim_altitude_m,
            o.airspeed_m_s,
            o.alpha_deg,
            o.beta_deg,
            o.p_deg_s,
            o.q_deg_s,
            o.r_deg_s,
            o.phi_deg,
            o.theta_deg,
            o.psi_deg,
            o.north_m,
            o.east_m,
            o.altitude_m,
            o.nz,
            o.trim_elevator_deg,
            o.trim_throttle,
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
        let aero_model = i32::from_le_bytes(w(0));
        let f = crate::fmu_plant::finite_f64s(&b[4..4 + 21 * 8])?;
        let flags = u32::from_le_bytes(w(4 + 21 * 8));
        Ok((
            Inputs {
                elevator_deg: f[0],
                aileron_deg: f[1],
                rudder_deg: f[2],
                throttle: f[3],
            },
            Params {
                trim_airspeed_m_s: f[4],
                trim_altitude_m: f[5],
                aero_model,
            },
            Outputs {
                airspeed_m_s: f[6],
                alpha_deg: f[7],
                beta_deg: f[8],
                p_deg_s: f[9],
                q_deg_s: f[10],
                r_deg_s: f[11],
                phi_deg: f[12],
                theta_deg: f[13],
                psi_deg: f[14],
                north_m: f[15],
                east_m: f[16],
                altitude_m: f[17],
                nz: f[18],
                trim_elevator_deg: f[19],
                trim_throttle: f[20],
                flags,
            },
        ))
    }
    const STATE_LEN: usize = STATE_SERIALIZED_LEN;
    fn encode_state(s: &State) -> Vec<u8> {
        state_to_bytes(s)
    }
    fn decode_state(b: &[u8]) -> Result<State, String> {
        state_from_bytes(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn substeps_cover_the_step_exactly() {
        assert_eq!(substeps(1e-3), 1);
        assert_eq!(substeps(0.005), 1);
        assert_eq!(substeps(0.01), 2);
        assert_eq!(substeps(0.1), 20);
        assert_eq!(substeps(0.0051), 2);
        assert_eq!(substeps(1e-9), 1);
        assert_eq!(substeps(0.010000000000000231), 2);
        assert_eq!(substeps(0.00999999999999978), 2);
        for k in 1..2000u64 {
            assert_eq!(substeps(k as f64 * 5e-3), k, "{k} x 5 ms");
            assert_eq!(substeps(k as f64 * 0.005), k, "{k} x 5 ms");
        }
    }

    #[test]
    fn trimmed_plant_stays_level_at_trim_controls() {
        let mut p = Plant::new(&Params::default()).unwrap();
        let u = p.trim_inputs();
        let o0 = p.outputs(&u);
        assert!((o0.airspeed_m_s - 150.0).abs() < 1e-9);
        assert!((o0.altitude_m - 3000.0).abs() < 1e-9);
        let o = p.step(&u, 1.0).unwrap();
        assert!((o.airspeed_m_s - 150.0).abs() < 0.05, "{o:?}");
        assert!((o.altitude_m - 3000.0).abs() < 0.5, "{o:?}");
        // Body-axis load factor in level flight: cos(theta).
        assert!(
            (o.nz - o.theta_deg.to_radians().cos()).abs() < 1e-3,
            "{o:?}"
        );
        assert_eq!(o.flags, 0, "{o:?}");
    }

    #[test]
    fn the_trim_cache_gives_the_uncached_plant() {
        let other = Params {
            trim_airspeed_m_s: 180.0,
            trim_altitude_m: 1500.0,
            aero_model: AERO_QUASI_STEADY,
        };
        let slow = Params {
            trim_airspeed_m_s: 20.0,
            ..Params::default()
        };
        for p in [
            Params::default(),
            other,
            other,
            slow,
            Params::default(),
            slow,
        ] {
            let (a, b) = (Plant::new(&p), Plant::trimmed(&p));
            match (a, b) {
                (Ok(a), Ok(b)) => {
                    assert_eq!(state_to_bytes(&a.state()), state_to_bytes(&b.state()));
                    assert_eq!(a.trim_inputs(), b.trim_inputs());
                    assert_eq!(a.aircraft.mode(), b.aircraft.mode());
                }
                (Err(a), Err(b)) => assert_eq!(a, b),
                (a, b) => panic!("cache {a:?} vs direct {b:?}"),
            }
        }
    }

    #[test]
    fn state_round_trip_is_exact() {
        let mut p = Plant::new(&Params::default()).unwrap();
        let mut u = p.trim_inputs();
        u.elevator_deg -= 3.0;
        u.aileron_deg = 2.0;
        p.step(&u, 0.5).unwrap();
        let s = p.state();
        let b = state_to_bytes(&s);
        assert_eq!(b.len(), STATE_SERIALIZED_LEN);
        let r = state_from_bytes(&b).unwrap();
        assert_eq!(state_to_bytes(&r), b);
        let mut q = p;
        q.set_state(&r);
        let a = p.step(&u, 0.3).unwrap();
        let c = q.step(&u, 0.3).unwrap();
        assert_eq!(a, c);
        assert_eq!(state_to_bytes(&p.state()), state_to_bytes(&q.state()));
        assert!(state_from_bytes(&b[1..]).is_err());
        let mut bad = b.clone();
        bad[..8].copy_from_slice(&f64::NAN.to_le_bytes());
        assert!(state_from_bytes(&bad).is_err());
    }

    #[test]
    fn state_round_trip_keeps_the_fuel_delay_step_lengths() {
        // Communication steps that are not multiples of the sub-step leave a delay line of
        // unequal step lengths; a restored state must replay it exactly.
        let mut p = Plant::new(&Params::default()).unwrap();
        let mut u = p.trim_inputs();
        u.throttle = 1.0;
        for h in [0.0123, 0.0071, 0.0042, 0.0123] {
            p.step(&u, h).unwrap();
        }
        let s = p.state();
        let r = state_from_bytes(&state_to_bytes(&s)).unwrap();
        let lengths: Vec<f64> = (0..FUEL_DELAY_CAPACITY)
            .map(|k| s.fuel_delay.duration(k))
            .collect();
        assert!(lengths
            .iter()
            .any(|d| (d - 0.005).abs() > 1e-12 && *d > 0.0));
        for k in 0..FUEL_DELAY_CAPACITY {
            assert_eq!(s.fuel_delay.delayed(k), r.fuel_delay.delayed(k));
            assert_eq!(
                s.fuel_delay.duration(k).to_bits(),
                r.fuel_delay.duration(k).to_bits()
            );
        }
        let mut q = p;
        q.set_state(&r);
        u.throttle = 0.3;
        for h in [0.0093, 0.0031, 0.02] {
            assert_eq!(p.step(&u, h).unwrap(), q.step(&u, h).unwrap());
        }
        assert_eq!(state_to_bytes(&p.state()), state_to_bytes(&q.state()));
        let mut bad = state_to_bytes(&s);
        let at = 8 * (STATE_LEN + 3 * MAX_STRIPS + 1 + FUEL_DELAY_CAPACITY);
        bad[at..at + 8].copy_from_slice(&(-1.0f64).to_le_bytes());
        assert!(state_from_bytes(&bad).unwrap_err().contains("negative"));
    }

    #[test]
    fn bad_parameters_and_inputs_are_refused_without_change() {
        let bad = Params {
            aero_model: 2,
            ..Params::default()
        };
        assert!(Plant::new(&bad).unwrap_err().contains("aero_model"));
        let bad = Params {
            trim_airspeed_m_s: f64::NAN,
            ..Params::default()
        };
        assert!(Plant::new(&bad).is_err());
        let mut p = Plant::new(&Params::default()).unwrap();
        let before = state_to_bytes(&p.state());
        let mut u = p.trim_inputs();
        u.throttle = f64::NAN;
        assert!(p.step(&u, 0.01).is_err());
        assert!(p.step(&p.trim_inputs(), 0.0).is_err());
        assert_eq!(state_to_bytes(&p.state()), before);
    }
}

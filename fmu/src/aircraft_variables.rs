//! The variable table of the aircraft FMU `hialpha_aircraft` (see [`crate::variables`] for
//! the types and [`crate::aircraft_plant`] for the semantics). Both modelDescription.xml
//! files, the getters and setters and the rules for setting derive from [`VARIABLES`].

use crate::variables::{Causality, Start, VarType, Variability, Variable};

/// Value references, named (= indices in [`VARIABLES`]).
pub mod vr {
    /// `time`.
    pub const TIME: u32 = 0;
    /// `elevator_deg`.
    pub const ELEVATOR_DEG: u32 = 1;
    /// `aileron_deg`.
    pub const AILERON_DEG: u32 = 2;
    /// `rudder_deg`.
    pub const RUDDER_DEG: u32 = 3;
    /// `throttle`.
    pub const THROTTLE: u32 = 4;
    /// `airspeed_m_s`.
    pub const AIRSPEED_M_S: u32 = 5;
    /// `alpha_deg`.
    pub const ALPHA_DEG: u32 = 6;
    /// `beta_deg`.
    pub const BETA_DEG: u32 = 7;
    /// `p_deg_s`.
    pub const P_DEG_S: u32 = 8;
    /// `q_deg_s`.
    pub const Q_DEG_S: u32 = 9;
    /// `r_deg_s`.
    pub const R_DEG_S: u32 = 10;
    /// `phi_deg`.
    pub const PHI_DEG: u32 = 11;
    /// `theta_deg`.
    pub const THETA_DEG: u32 = 12;
    /// `psi_deg`.
    pub const PSI_DEG: u32 = 13;
    /// `north_m`.
    pub const NORTH_M: u32 = 14;
    /// `east_m`.
    pub const EAST_M: u32 = 15;
    /// `altitude_m`.
    pub const ALTITUDE_M: u32 = 16;
    /// `nz`.
    pub const NZ: u32 = 17;
    /// `trim_elevator_deg`.
    pub const TRIM_ELEVATOR_DEG: u32 = 18;
    /// `trim_throttle`.
    pub const TRIM_THROTTLE: u32 = 19;
    /// `status_flags`.
    pub const STATUS_FLAGS: u32 = 20;
    /// `trim_airspeed_m_s`.
    pub const TRIM_AIRSPEED_M_S: u32 = 21;
    /// `trim_altitude_m`.
    pub const TRIM_ALTITUDE_M: u32 = 22;
    /// `aero_model`.
    pub const AERO_MODEL: u32 = 23;
}

/// The variable table.
pub const VARIABLES: [Variable; 24] = [
    Variable {
        name: "time",
        vr: vr::TIME,
        ty: VarType::Real,
        causality: Causality::Independent,
        variability: Variability::Continuous,
        unit: Some("s"),
        start: Start::None,
        min: None,
        max: None,
        description: "Simulation time",
    },
    Variable {
        name: "elevator_deg",
        vr: vr::ELEVATOR_DEG,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::FromModel,
        min: None,
        max: None,
        description: "Elevator deflection, positive trailing edge down (nose down), limited to its travel; held over each communication step. Start value: the trim elevator of the default parameters",
    },
    Variable {
        name: "aileron_deg",
        vr: vr::AILERON_DEG,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::Real(0.0),
        min: None,
        max: None,
        description: "Aileron deflection, positive rolls right, limited to its travel; held over each communication step",
    },
    Variable {
        name: "rudder_deg",
        vr: vr::RUDDER_DEG,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::Real(0.0),
        min: None,
        max: None,
        description: "Rudder deflection, positive yaws nose right, limited to its travel; held over each communication step",
    },
    Variable {
        name: "throttle",
        vr: vr::THROTTLE,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: None,
        start: Start::FromModel,
        min: None,
        max: None,
        description: "Throttle, 0 idle .. 1 full (values outside are limited); held over each communication step. Start value: the trim throttle of the default parameters",
    },
    Variable {
        name: "airspeed_m_s",
        vr: vr::AIRSPEED_M_S,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("m/s"),
        start: Start::None,
        min: None,
        max: None,
        description: "True airspeed",
    },
    Variable {
        name: "alpha_deg",
        vr: vr::ALPHA_DEG,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::None,
        min: None,
        max: None,
        description: "Angle of attack, atan2(w, u) in body axes",
    },
    Variable {
        name: "beta_deg",
        vr: vr::BETA_DEG,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::None,
        min: None,
        max: None,
        description: "Sideslip angle, asin(v / V), positive wind from the right",
    },
    Variable {
        name: "p_deg_s",
        vr: vr::P_DEG_S,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("deg/s"),
        start: Start::None,
        min: None,
        max: None,
        description: "Body roll rate, positive right wing down",
    },
    Variable {
        name: "q_deg_s",
        vr: vr::Q_DEG_S,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("deg/s"),
        start: Start::None,
        min: None,
        max: None,
        description: "Body pitch rate, positive nose up",
    },
    Variable {
        name: "r_deg_s",
        vr: vr::R_DEG_S,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("deg/s"),
        start: Start::None,
        min: None,
        max: None,
        description: "Body yaw rate, positive nose right",
    },
    Variable {
        name: "phi_deg",
        vr: vr::PHI_DEG,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::None,
        min: None,
        max: None,
        description: "Bank angle (Euler 3-2-1)",
    },
    Variable {
        name: "theta_deg",
        vr: vr::THETA_DEG,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::None,
        min: None,
        max: None,
        description: "Pitch attitude (Euler 3-2-1)",
    },
    Variable {
        name: "psi_deg",
        vr: vr::PSI_DEG,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::None,
        min: None,
        max: None,
        description: "Heading (Euler 3-2-1), from north towards east",
    },
    Variable {
        name: "north_m",
        vr: vr::NORTH_M,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("m"),
        start: Start::None,
        min: None,
        max: None,
        description: "Position north of the start point",
    },
    Variable {
        name: "east_m",
        vr: vr::EAST_M,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("m"),
        start: Start::None,
        min: None,
        max: None,
        description: "Position east of the start point",
    },
    Variable {
        name: "altitude_m",
        vr: vr::ALTITUDE_M,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("m"),
        start: Start::None,
        min: None,
        max: None,
        description: "Altitude above sea level (ISA)",
    },
    Variable {
        name: "nz",
        vr: vr::NZ,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: None,
        start: Start::None,
        min: None,
        max: None,
        description: "Normal load factor along -z body, in g (cos(theta) in level flight)",
    },
    Variable {
        name: "trim_elevator_deg",
        vr: vr::TRIM_ELEVATOR_DEG,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::None,
        min: None,
        max: None,
        description: "Elevator of the level trim at the trim parameters (constant after initialization)",
    },
    Variable {
        name: "trim_throttle",
        vr: vr::TRIM_THROTTLE,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: None,
        start: Start::None,
        min: None,
        max: None,
        description: "Throttle of the level trim at the trim parameters (constant after initialization)",
    },
    Variable {
        name: "status_flags",
        vr: vr::STATUS_FLAGS,
        ty: VarType::Integer,
        causality: Causality::Output,
        variability: Variability::Discrete,
        unit: None,
        start: Start::None,
        min: None,
        max: None,
        description: "Bitwise OR over the last communication step: 1 table clamped, 2 low airspeed, 4 delay history short, 65536 state limited by a guard",
    },
    Variable {
        name: "trim_airspeed_m_s",
        vr: vr::TRIM_AIRSPEED_M_S,
        ty: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        unit: Some("m/s"),
        start: Start::FromModel,
        min: Some(0.0),
        max: None,
        description: "Airspeed of the steady wings-level trim the flight starts from (heading north, clean aircraft)",
    },
    Variable {
        name: "trim_altitude_m",
        vr: vr::TRIM_ALTITUDE_M,
        ty: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        unit: Some("m"),
        start: Start::FromModel,
        min: None,
        max: None,
        description: "Altitude of the steady wings-level trim the flight starts from",
    },
    Variable {
        name: "aero_model",
        vr: vr::AERO_MODEL,
        ty: VarType::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        unit: None,
        start: Start::FromModel,
        min: Some(0.0),
        max: Some(1.0),
        description: "Wing-strip aerodynamics: 0 quasi_steady (static polar), 1 unsteady (Goman-Khrabrov separation lag per strip)",
    },
];

/// The aircraft uses exactly the aero FMU's units (s, deg, deg/s, m/s, m): one table serves both.
pub use crate::variables::UNITS;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_indices_names_unique_units_defined() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.vr as usize, i, "{}", v.name);
            assert_eq!(VARIABLES.iter().filter(|w| w.name == v.name).count(), 1);
            if let Some(u) = v.unit {
                assert!(UNITS.iter().any(|x| x.name == u), "unit {u} undefined");
            }
        }
        assert_eq!(VARIABLES[0].causality, Causality::Independent);
    }
}

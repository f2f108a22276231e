//! The one table of FMU variables. Both modelDescription.xml files, the value-reference
//! dispatch of the getters and setters, and the rules for when a variable may be set are all
//! derived from [`VARIABLES`]; nothing else lists variables.
//!
//! Units at the interface are the ones a simulator user types (degrees, deg/s, m/s); the core
//! works in radians, and the conversion happens once, in [`crate::plant`].

/// FMI base type of a variable (FMI 2.0 name / FMI 3.0 name).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    /// `Real` / `Float64`.
    Real,
    /// `Integer` / `Int32`.
    Integer,
}

/// FMI causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// The independent variable (time). FMI 3.0 requires exactly one.
    Independent,
    /// Set by the master before each doStep.
    Input,
    /// Computed by the FMU.
    Output,
    /// Set by the user before (fixed) or during (tunable) the simulation.
    Parameter,
}

/// FMI variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Changes only before the end of initialization.
    Fixed,
    /// May change between communication steps.
    Tunable,
    /// Piecewise constant.
    Discrete,
    /// May change continuously in time.
    Continuous,
}

/// Where a start value comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    /// No start value (independent variable, calculated outputs).
    None,
    /// A literal value.
    Real(f64),
    /// A literal integer.
    Integer(i32),
    /// The value the compiled-in model ships with ([`crate::plant::Params::default`]).
    FromModel,
}

/// One FMU variable. Its value reference is its index in [`VARIABLES`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    /// Variable name (fixed: other tools depend on these names).
    pub name: &'static str,
    /// Value reference (= index in [`VARIABLES`]).
    pub vr: u32,
    /// Base type.
    pub ty: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Unit name, defined in [`UNITS`].
    pub unit: Option<&'static str>,
    /// Start value.
    pub start: Start,
    /// Lowest allowed value, if any (inclusive).
    pub min: Option<f64>,
    /// Highest allowed value, if any (inclusive).
    pub max: Option<f64>,
    /// Human-readable description (goes into the XML).
    pub description: &'static str,
}

/// Value references, named.
pub mod vr {
    /// Simulation time (s).
    pub const TIME: u32 = 0;
    /// Angle of attack (deg).
    pub const ALPHA_DEG: u32 = 1;
    /// Pitch rate (deg/s).
    pub const Q_DEG_S: u32 = 2;
    /// Airspeed (m/s).
    pub const AIRSPEED_M_S: u32 = 3;
    /// Canard deflection (deg).
    pub const CANARD_DEG: u32 = 4;
    /// Lift coefficient.
    pub const CL: u32 = 5;
    /// Drag coefficient.
    pub const CD: u32 = 6;
    /// Pitching-moment coefficient.
    pub const CM: u32 = 7;
    /// Separation state (1 attached, 0 separated).
    pub const X_SEP: u32 = 8;
    /// Status flags of the last step.
    pub const STATUS_FLAGS: u32 = 9;
    /// Model kind.
    pub const MODEL: u32 = 10;
    /// Reference length (m).
    pub const REFERENCE_LENGTH_M: u32 = 11;
    /// Separation-lag time constant tau1 (units of c/V).
    pub const TAU1: u32 = 12;
    /// Separation-lag time constant tau2 (units of c/V).
    pub const TAU2: u32 = 13;
}

/// Default airspeed (m/s) before the master sets one: a low-speed wind-tunnel value, so that
/// an unconnected airspeed input gives finite reduced rates.
pub const DEFAULT_AIRSPEED_M_S: f64 = 30.0;

/// The variable table.
pub const VARIABLES: [Variable; 14] = [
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
        name: "alpha_deg",
        vr: vr::ALPHA_DEG,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::Real(0.0),
        min: None,
        max: None,
        description: "Angle of attack, positive nose-up relative to the flow; held over each communication step",
    },
    Variable {
        name: "q_deg_s",
        vr: vr::Q_DEG_S,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: Some("deg/s"),
        start: Start::Real(0.0),
        min: None,
        max: None,
        description: "Body pitch rate, positive nose-up (on a pure-pitch rig equal to d(alpha)/dt)",
    },
    Variable {
        name: "airspeed_m_s",
        vr: vr::AIRSPEED_M_S,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: Some("m/s"),
        start: Start::Real(DEFAULT_AIRSPEED_M_S),
        min: None,
        max: None,
        description: "Airspeed; below 0.5 m/s reduced rates are computed at 0.5 m/s and flagged",
    },
    Variable {
        name: "canard_deg",
        vr: vr::CANARD_DEG,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: Some("deg"),
        start: Start::Real(0.0),
        min: None,
        max: None,
        description: "Canard deflection, positive trailing-edge down",
    },
    Variable {
        name: "cl",
        vr: vr::CL,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: None,
        start: Start::None,
        min: None,
        max: None,
        description: "Lift coefficient at the end of the last communication step",
    },
    Variable {
        name: "cd",
        vr: vr::CD,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: None,
        start: Start::None,
        min: None,
        max: None,
        description: "Drag coefficient at the end of the last communication step",
    },
    Variable {
        name: "cm",
        vr: vr::CM,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: None,
        start: Start::None,
        min: None,
        max: None,
        description: "Pitching-moment coefficient, positive nose-up, at the end of the last communication step",
    },
    Variable {
        name: "x_sep",
        vr: vr::X_SEP,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: None,
        start: Start::None,
        min: None,
        max: None,
        description: "Flow-separation state (1 attached, 0 fully separated)",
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
        description: "Bitwise OR over the last step: 1 table clamped, 2 low airspeed, 4 delay history short, 8 network extrapolated",
    },
    Variable {
        name: "model",
        vr: vr::MODEL,
        ty: VarType::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        unit: None,
        start: Start::FromModel,
        min: Some(0.0),
        max: Some(crate::plant::MAX_MODEL_KIND as f64),
        description: crate::plant::MODEL_KIND_DESCRIPTION,
    },
    Variable {
        name: "reference_length_m",
        vr: vr::REFERENCE_LENGTH_M,
        ty: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        unit: Some("m"),
        start: Start::FromModel,
        min: Some(0.0),
        max: None,
        description: "Reference length c (chord) of the reduced rates q c/(2V) and of the time unit c/V; must be > 0",
    },
    Variable {
        name: "tau1",
        vr: vr::TAU1,
        ty: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Tunable,
        unit: None,
        start: Start::FromModel,
        min: Some(0.0),
        max: None,
        description: "Separation-lag relaxation time constant tau1, in units of c/V (0 = quasi-steady separation)",
    },
    Variable {
        name: "tau2",
        vr: vr::TAU2,
        ty: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Tunable,
        unit: None,
        start: Start::FromModel,
        min: Some(0.0),
        max: None,
        description: "Separation-lag time delay tau2 of the quasi-steady separation point, in units of c/V",
    },
];

/// One unit: its name and its exponents of the SI base units kg, m, s, rad with a factor
/// (value in SI = factor * value in this unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// Unit name as used in [`Variable::unit`].
    pub name: &'static str,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
    /// Factor to the base unit.
    pub factor: f64,
}

/// Every unit a variable uses.
pub const UNITS: [Unit; 5] = [
    Unit {
        name: "s",
        m: 0,
        s: 1,
        rad: 0,
        factor: 1.0,
    },
    Unit {
        name: "deg",
        m: 0,
        s: 0,
        rad: 1,
        factor: core::f64::consts::PI / 180.0,
    },
    Unit {
        name: "deg/s",
        m: 0,
        s: -1,
        rad: 1,
        factor: core::f64::consts::PI / 180.0,
    },
    Unit {
        name: "m/s",
        m: 1,
        s: -1,
        rad: 0,
        factor: 1.0,
    },
    Unit {
        name: "m",
        m: 1,
        s: 0,
        rad: 0,
        factor: 1.0,
    },
];

/// The variable with value reference `vr`, if any.
#[inline]
pub fn lookup(vr: u32) -> Option<&'static Variable> {
    VARIABLES.get(vr as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_indices_and_names_unique() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.vr as usize, i, "{}", v.name);
            assert_eq!(VARIABLES.iter().filter(|w| w.name == v.name).count(), 1);
            if let Some(u) = v.unit {
                assert!(UNITS.iter().any(|x| x.name == u), "unit {u} undefined");
            }
        }
    }

    #[test]
    fn names_required_by_other_tools_exist() {
        for n in [
            "alpha_deg",
            "q_deg_s",
            "airspeed_m_s",
            "canard_deg",
            "cl",
            "cd",
            "cm",
            "x_sep",
            "model",
            "reference_length_m",
            "tau1",
            "tau2",
        ] {
            assert!(VARIABLES.iter().any(|v| v.name == n), "{n} missing");
        }
    }
}

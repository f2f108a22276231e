//! FMI 2.0 and FMI 3.0 co-simulation FMUs (`hialpha_aero`) of the hialpha-core aerodynamic
//! models.
//!
//! # Building
//! `cargo xtask fmu` writes `<target>/fmu/hialpha_aero.fmu` (FMI 2.0) and
//! `<target>/fmu/hialpha_aero-fmi3.fmu` (FMI 3.0) around the core's default model set, with
//! binaries for x86-64 Linux, x86-64 Windows and aarch64 Linux (and `hialpha_aero-aarch64.fmu`,
//! FMI 2.0 for aarch64 Linux; see xtask/src/fmu.rs);
//! `cargo xtask fmu --model DIR/model.rs [--out DIR]` builds them around a model that
//! `hialpha identify` wrote (its own GUID and start values follow). `libclang-dev` is needed
//! (bindgen, through fmi-sys, for the FMI 3.0 types; the FMI 2.0 types are in [`fmi2_types`]).
//!
//! # Variables
//! Inputs `alpha_deg`, `q_deg_s`, `airspeed_m_s`, `canard_deg`; outputs `cl`, `cd`, `cm`,
//! `x_sep` (1 attached, 0 separated) and `status_flags`; parameters `model` (0 quasi-steady,
//! 1 state-space, 2 feed-forward network, 3 recurrent network, 4 ONERA; fixed),
//! `reference_length_m` (fixed), `tau1`, `tau2` (tunable, units of c/V). See [`variables`].
//!
//! # Semantics of a communication step
//! `doStep(t, h)`: the inputs set before the call are the flow at the end of the step (held
//! over `[t, t + h]`, FMI's zero-order hold); the core advances its state exactly over `h`
//! with `alpha_dot` the secant of alpha over the step; the outputs after the call are those
//! at `t + h`. After exitInitializationMode the model is in its steady state at the inputs
//! set during initialization. Steps may vary in size; `t` must equal the FMU's time within
//! [`instance::COMM_POINT_RTOL`]. A refused call (wrong mode, bad argument, NaN input, unknown
//! value reference, NULL pointer) returns fmiError with a logged reason and changes nothing;
//! the instance stays usable. A panic (a bug) is caught at the boundary and returns fmiFatal.
//!
//! # Two FMUs from one machinery
//! The same crate builds the aircraft FMU `hialpha_aircraft` (6-DOF agile fighter; see
//! [`aircraft_plant`] and [`aircraft_variables`]) with the cargo feature `aircraft`: the
//! state machine, getters/setters, FMU states, panic boundary and XML writer are generic over
//! [`fmu_plant::FmuPlant`], and the feature only chooses which plant the exported C
//! functions drive ([`Selected`]). Both plants are compiled (and tested) in every build.
//!
//! Aircraft FMU: inputs `elevator_deg`, `aileron_deg`, `rudder_deg`, `throttle` (0..1);
//! outputs `airspeed_m_s`, `alpha_deg`, `beta_deg`, `p_deg_s`, `q_deg_s`, `r_deg_s`,
//! `phi_deg`, `theta_deg`, `psi_deg`, `north_m`, `east_m`, `altitude_m`, `nz`,
//! `trim_elevator_deg`, `trim_throttle`, `status_flags`; fixed parameters
//! `trim_airspeed_m_s`, `trim_altitude_m`, `aero_model` (0 quasi_steady, 1 unsteady). A
//! communication step `h` is integrated exactly in `ceil(h / 5 ms)` equal RK4 sub-steps of the
//! core (see [`aircraft_plant`]); it starts trimmed in level flight.
//!
//! [`variables`] (the one variable table), [`plant`] (the only code that calls the core),
//! [`model_set`] (default or user model), [`instance`] (state machine and values),
//! [`snapshot`] (FMU states), [`boundary`] (the panic boundary), [`fmi2`] / [`fmi3`] (the
//! exported C functions), [`model_description`] (XML generated from the table),
//! [`reference`](mod@reference) (the core simulation the tests compare with).

pub mod aircraft_plant;
pub mod aircraft_reference;
pub mod aircraft_variables;
pub mod boundary;
pub mod cargs;
pub mod documentation;
pub mod fmi2;
pub mod fmi2_types;
pub mod fmi3;
pub mod fmu_plant;
pub mod instance;
pub mod logger;
pub mod model_description;
pub mod model_set;
pub mod plant;
pub mod reference;
pub mod resource;
pub mod snapshot;
pub mod token;
pub mod variables;

/// The plant the exported FMI functions drive: the aerodynamic model (`hialpha_aero`).
#[cfg(not(feature = "aircraft"))]
pub type Selected = plant::Plant;

/// The plant the exported FMI functions drive: the 6-DOF aircraft (`hialpha_aircraft`).
#[cfg(feature = "aircraft")]
pub type Selected = aircraft_plant::Plant;

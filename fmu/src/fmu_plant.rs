//! What the FMI machinery (state machine, getters and setters, FMU states, XML) needs from a
//! plant. [`crate::plant`] (the aerodynamic model, FMU `hialpha_aero`) and
//! [`crate::aircraft_plant`] (the 6-DOF aircraft, FMU `hialpha_aircraft`) implement it; the
//! cargo feature `aircraft` selects which one the exported C functions drive
//! ([`crate::Selected`]).
//!
//! Conventions every plant's variable table follows: the value reference is the index in the
//! table and value reference 0 is the independent variable `time`.

use crate::variables::{Unit, Variable};

/// Inputs, parameters and outputs of plant `P`, as serialized together.
pub type ValuesOf<P> = (
    <P as FmuPlant>::Inputs,
    <P as FmuPlant>::Params,
    <P as FmuPlant>::Outputs,
);

/// A plant behind the FMI interface.
pub trait FmuPlant: Sized + Clone + core::fmt::Debug {
    /// Input values in FMU units.
    type Inputs: Copy + core::fmt::Debug + PartialEq;
    /// Parameter values.
    type Params: Copy + core::fmt::Debug + PartialEq;
    /// Output values of the last step.
    type Outputs: Copy + core::fmt::Debug + PartialEq + Default;
    /// The dynamic state (what an FMU state captures besides the values).
    type State: Copy + core::fmt::Debug;

    /// Model identifier (binary name, modelName).
    const MODEL_IDENTIFIER: &'static str;
    /// modelDescription's description attribute.
    const DESCRIPTION: &'static str;
    /// The variable table (value reference = index; 0 is time).
    const VARIABLES: &'static [Variable];
    /// The units the table uses.
    const UNITS: &'static [Unit];
    /// GUID / instantiationToken (see `build.rs`).
    const TOKEN: &'static str;
    /// DefaultExperiment (stopTime, stepSize) in s.
    const DEFAULT_EXPERIMENT: (f64, f64);
    /// Magic of a serialized FMU state of this plant (name and format version).
    const STATE_MAGIC: [u8; 8];

    /// Inputs at their start values.
    fn initial_inputs() -> Self::Inputs;
    /// Parameters at their start values.
    fn default_params() -> Self::Params;
    /// The plant for `p`, or why it cannot be built.
    fn build(p: &Self::Params) -> Result<Self, String>;
    /// Apply changed parameters `new` (from `old`); on error nothing changes.
    fn update(&mut self, old: &Self::Params, new: &Self::Params) -> Result<(), String>;
    /// Initial state at the inputs `u` (exitInitializationMode); its outputs.
    fn initialize(&mut self, u: &Self::Inputs) -> Result<Self::Outputs, String>;
    /// The outputs [`FmuPlant::initialize`] would give, without changing the plant.
    fn initial_outputs(&self, u: &Self::Inputs) -> Result<Self::Outputs, String>;
    /// Advance by `h_s` seconds with inputs `u` held; on error nothing changes.
    fn advance(&mut self, u: &Self::Inputs, h_s: f64) -> Result<Self::Outputs, String>;
    /// Status-flag bits of outputs.
    fn flags(o: &Self::Outputs) -> u32;
    /// A copy of the dynamic state.
    fn dynamic_state(&self) -> Self::State;
    /// Restore a dynamic state.
    fn restore_state(&mut self, s: &Self::State) -> Result<(), String>;

    /// Value of Real variable `vr` (not time), `None` if it has no Real getter.
    fn get_real(u: &Self::Inputs, p: &Self::Params, o: &Self::Outputs, vr: u32) -> Option<f64>;
    /// Value of Integer variable `vr`, `None` if it has no Integer getter.
    fn get_integer(u: &Self::Inputs, p: &Self::Params, o: &Self::Outputs, vr: u32) -> Option<i32>;
    /// Store the finite Real `x` into settable variable `vr`, or say why it is refused.
    fn set_real(u: &mut Self::Inputs, p: &mut Self::Params, vr: u32, x: f64) -> Result<(), String>;
    /// Store Integer `x` into settable variable `vr`, or say why it is refused.
    fn set_integer(p: &mut Self::Params, vr: u32, x: i32) -> Result<(), String>;
    /// XML start value of a `Start::FromModel` variable.
    fn start_from_model(vr: u32, p: &Self::Params) -> String;
    /// XML description of a variable (default: the table's).
    fn xml_description(v: &Variable) -> String {
        v.description.to_owned()
    }

    /// Fixed length of [`FmuPlant::encode_values`].
    const VALUES_LEN: usize;
    /// Append inputs, parameters and outputs, little-endian, no pointers.
    fn encode_values(u: &Self::Inputs, p: &Self::Params, o: &Self::Outputs, b: &mut Vec<u8>);
    /// Inverse of [`FmuPlant::encode_values`] on exactly `VALUES_LEN` bytes.
    fn decode_values(b: &[u8]) -> Result<ValuesOf<Self>, String>;
    /// Fixed length of [`FmuPlant::encode_state`].
    const STATE_LEN: usize;
    /// The dynamic state as bytes, no pointers.
    fn encode_state(s: &Self::State) -> Vec<u8>;
    /// Inverse of [`FmuPlant::encode_state`].
    fn decode_state(b: &[u8]) -> Result<Self::State, String>;
}

/// Little-endian f64s of `b` (whose length is a multiple of 8), each required finite.
pub fn finite_f64s(b: &[u8]) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = b
        .chunks_exact(8)
        .map(|c| {
            let mut a = [0u8; 8];
            a.copy_from_slice(c);
            f64::from_le_bytes(a)
        })
        .collect();
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err("serialized FMU state holds a non-finite number".into())
    }
}

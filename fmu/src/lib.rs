//! FMI 2.0 and FMI 3.0 co-simulation FMUs (`hialpha_aero`) of the hialpha-core aerodynamic
//! models.
//!
//! Semantics of a communication step `doStep(t, h)`: the inputs set before the call are the
//! flow at the end of the step (held over `[t, t + h]`, FMI's zero-order hold); the core
//! advances its state exactly over `h` with `alpha_dot` as the secant of alpha over the step;
//! the outputs after the call are those at `t + h`. After exitInitializationMode the model is
//! in its steady state at the inputs set during initialization.
//!
//! Layout: [`variables`] (the one variable table), [`plant`] (the only code that calls the
//! core), [`instance`] (state machine and values), [`snapshot`] (FMU states), [`boundary`]
//! (the panic boundary), [`fmi2`] / [`fmi3`] (the exported C functions),
//! [`model_description`] (XML generated from the table).

pub mod boundary;
pub mod cargs;
pub mod fmi2;
pub mod fmi3;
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

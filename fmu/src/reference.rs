//! An independent simulation of the compiled-in model for the FMU tests: it drives the core
//! directly, with its own unit conversion, so that comparing it with the FMU checks the whole
//! FMI layer (value references, units, initialization, step semantics, time handling).
//!
//! SCAFFOLD: until `hialpha_core::aero` lands this drives the scaffold plant.

pub use crate::plant::Params;
use crate::plant::{Inputs, Plant, State};

/// The reference simulation.
#[derive(Debug)]
pub struct Reference {
    plant: Plant,
    state: Option<State>,
}

impl Reference {
    /// A simulation with `params`.
    pub fn new(params: &Params) -> Result<Reference, String> {
        Ok(Reference {
            plant: Plant::new(params)?,
            state: None,
        })
    }

    /// First call (dt = 0): the steady state at `u`; afterwards a step of `dt_s` with the flow
    /// `u` = [alpha_deg, q_deg_s, airspeed_m_s, canard_deg] at its end. Returns
    /// [cl, cd, cm, x_sep, flags].
    pub fn row(&mut self, dt_s: f64, u: [f64; 4]) -> Result<[f64; 5], String> {
        let inp = Inputs {
            alpha_deg: u[0],
            q_deg_s: u[1],
            airspeed_m_s: u[2],
            canard_deg: u[3],
        };
        let o = match &mut self.state {
            None => {
                let (s, o) = self.plant.initial(&inp);
                self.state = Some(s);
                o
            }
            Some(s) => self.plant.step(s, &inp, dt_s).map_err(|e| e.to_string())?,
        };
        Ok([o.cl, o.cd, o.cm, o.x_sep, o.flags as f64])
    }
}

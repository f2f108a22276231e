//! An independent flight of the core's aircraft for the aircraft FMU's tests: it calls
//! `Aircraft::trim_level` and `Aircraft::step` directly, with its own unit conversion and
//! step splitting and none of the FMU code, so comparing it with the FMU checks the FMI layer
//! (value references, units, trim at initialization, sub-stepping, time handling).

use hialpha_core::aircraft::data::generic_fighter;
use hialpha_core::aircraft::{AeroMode, Aircraft, Controls};

/// The trajectory columns in the FMU's output order.
pub const COLUMNS: [&str; 13] = [
    "airspeed_m_s",
    "alpha_deg",
    "beta_deg",
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "phi_deg",
    "theta_deg",
    "psi_deg",
    "north_m",
    "east_m",
    "altitude_m",
    "nz",
];

/// Options of a reference flight (the FMU's parameter defaults).
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// 0 quasi-steady, 1 unsteady.
    pub aero_model: i32,
    /// Trim airspeed (m/s).
    pub trim_airspeed_m_s: f64,
    /// Trim altitude (m).
    pub trim_altitude_m: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            aero_model: 1,
            trim_airspeed_m_s: 150.0,
            trim_altitude_m: 3000.0,
        }
    }
}

/// Longest step of the reference (s): the core's 5 ms, as the FMU documents.
const MAX_STEP_S: f64 = 0.005;

/// Fly `rows` of `[dt_s, elevator_deg, aileron_deg, rudder_deg, throttle]`: the first row
/// (dt_s = 0) is the trim point, each later one a step of dt_s with its controls held, split
/// into the fewest equal steps of at most 5 ms (to a relative 1e-9). Returns the [`COLUMNS`] per row.
pub fn simulate(o: &Options, rows: &[[f64; 5]]) -> Result<Vec<[f64; 13]>, String> {
    let mode = match o.aero_model {
        0 => AeroMode::QuasiSteady,
        1 => AeroMode::Unsteady,
        k => return Err(format!("aero model {k} unknown")),
    };
    let ac = Aircraft::<f64>::new(generic_fighter(), mode).map_err(|e| e.to_string())?;
    let trim = ac
        .trim_level(o.trim_airspeed_m_s, o.trim_altitude_m, 0.0, 0)
        .map_err(|e| e.to_string())?;
    let mut s = trim.state;
    let d = |x: f64| x * (180.0 / core::f64::consts::PI);
    let r = |x: f64| x * (core::f64::consts::PI / 180.0);
    let mut out = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let c = Controls {
            elevator_rad: r(row[1]),
            aileron_rad: r(row[2]),
            rudder_rad: r(row[3]),
            throttle: row[4],
        };
        if i > 0 {
            let n = (row[0] / MAX_STEP_S * (1.0 - 1e-9)).ceil().max(1.0) as usize;
            for _ in 0..n {
                ac.step(&mut s, &c, row[0] / n as f64)
                    .map_err(|e| format!("row {i}: {e}"))?;
            }
        }
        let y = ac.outputs(&s, &c);
        out.push([
            y.airspeed_m_s,
            d(y.alpha_rad),
            d(y.beta_rad),
            d(y.p_rad_s),
            d(y.q_rad_s),
            d(y.r_rad_s),
            d(y.phi_rad),
            d(y.theta_rad),
            d(y.psi_rad),
            y.north_m,
            y.east_m,
            y.altitude_m,
            y.nz,
        ]);
    }
    Ok(out)
}

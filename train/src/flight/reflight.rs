//! The re-flight check: a held-out manoeuvre flown again in the six-degree-of-freedom aircraft
//! from its recorded controls and throttle, from the reconstructed state at its first sample,
//! with the aircraft's quasi-steady model (the baseline) and with the model the diagnosis
//! extended, and compared with what the aircraft did (the reconstruction).
//!
//! The extension flown is the diagnosed separation lag given to every strip of the aircraft:
//! the strips keep their own static separation curves x0 (the quasi-steady model's stall),
//! and separate with the diagnosed tau1 and tau2 (c/V of each strip's chord and speed), the
//! section dynamics the core's unsteady aircraft already has. An effect without a strip-level
//! counterpart is not flown.

use anyhow::{anyhow, bail, Result};
use hialpha_core::aircraft::{data, AeroMode, Aircraft, Controls, InitialCondition};

/// The reconstructed flight of one record: what the re-flight starts from, is driven by and is
/// compared with.
#[derive(Debug, Clone)]
pub struct FlownRecord {
    /// Run id.
    pub id: String,
    /// Time (s).
    pub t: Vec<f64>,
    /// Airspeed (m/s).
    pub airspeed_m_s: Vec<f64>,
    /// Angle of attack (rad).
    pub alpha_rad: Vec<f64>,
    /// Sideslip (rad).
    pub beta_rad: Vec<f64>,
    /// Corrected body rates (rad/s).
    pub pqr_rad_s: Vec<[f64; 3]>,
    /// Attitude phi, theta, psi (rad), as integrated by the reconstruction.
    pub euler_rad: Vec<[f64; 3]>,
    /// Altitude (m).
    pub altitude_m: Vec<f64>,
    /// Recorded elevator, aileron, rudder (rad).
    pub controls_rad: Vec<[f64; 3]>,
    /// Recorded throttle.
    pub throttle: Vec<f64>,
}

/// The four signals compared: alpha (deg), q (deg/s), theta (deg), airspeed (m/s).
pub const SIGNALS: [&str; 4] = ["alpha_deg", "q_deg_s", "theta_deg", "airspeed_m_s"];

/// Departure margin on alpha (deg): the re-flight has departed from the record once its alpha
/// differs by more than this.
pub const DEPARTURE_ALPHA_DEG: f64 = 5.0;

/// A re-flight against its record.
#[derive(Debug, Clone)]
pub struct Reflown {
    /// The signals of [`SIGNALS`] at each sample of the record that was flown.
    pub flown: Vec<[f64; 4]>,
    /// RMS of flown minus record over the manoeuvre, per signal.
    pub rms: [f64; 4],
    /// Time from the start until alpha differs by more than [`DEPARTURE_ALPHA_DEG`], if it
    /// does.
    pub departure_s: Option<f64>,
    /// Why the flight ended before the record did, if it did.
    pub ended: Option<String>,
}

fn signals(r: &FlownRecord, k: usize) -> [f64; 4] {
    [
        r.alpha_rad[k].to_degrees(),
        r.pqr_rad_s[k][1].to_degrees(),
        r.euler_rad[k][1].to_degrees(),
        r.airspeed_m_s[k],
    ]
}

/// The generic fighter with the diagnosed separation lag in every strip (tau1, tau2 in c/V).
pub fn lagged_fighter(tau1: f64, tau2: f64) -> Result<Aircraft<f64>> {
    let mut d = data::generic_fighter::<f64>();
    let n = d.strip_count;
    for st in d.strips[..n].iter_mut() {
        st.section.tau1 = tau1;
        st.section.tau2 = tau2;
    }
    Aircraft::new(d, AeroMode::Unsteady).map_err(|e| anyhow!("aircraft data: {e}"))
}

/// Flies `ac` through the record: from its reconstructed first state, the recorded controls and
/// throttle held over each sample interval (sub-stepped to at most 5 ms).
pub fn reflight(ac: &Aircraft<f64>, r: &FlownRecord) -> Result<Reflown> {
    let n = r.t.len();
    if n < 2 {
        bail!("run {:?}: too few samples to re-fly", r.id);
    }
    let controls = |k: usize| Controls {
        elevator_rad: r.controls_rad[k][0],
        aileron_rad: r.controls_rad[k][1],
        rudder_rad: r.controls_rad[k][2],
        throttle: r.throttle[k].clamp(0.0, 1.0),
    };
    let [phi, theta, psi] = r.euler_rad[0];
    let ic = InitialCondition {
        airspeed_m_s: r.airspeed_m_s[0],
        alpha_rad: r.alpha_rad[0],
        beta_rad: r.beta_rad[0],
        rates_rad_s: r.pqr_rad_s[0],
        phi_rad: phi,
        theta_rad: theta,
        psi_rad: psi,
        altitude_m: r.altitude_m[0],
        ..InitialCondition::default()
    };
    let mut st = ac
        .initial_state(&ic, &controls(0))
        .map_err(|e| anyhow!("run {:?}: initial state: {e}", r.id))?;
    let out = |st: &_, c: &Controls<f64>| {
        let o = ac.outputs(st, c);
        [
            o.alpha_rad.to_degrees(),
            o.q_rad_s.to_degrees(),
            o.theta_rad.to_degrees(),
            o.airspeed_m_s,
        ]
    };
    let mut flown = vec![out(&st, &controls(0))];
    let mut ended = None;
    'samples: for k in 1..n {
        let c = controls(k - 1);
        let dt = r.t[k] - r.t[k - 1];
        let m = (dt / 0.005).ceil().max(1.0) as usize;
        for _ in 0..m {
            if let Err(e) = ac.step(&mut st, &c, dt / m as f64) {
                ended = Some(format!("at {:.2} s: {e}", r.t[k - 1] - r.t[0]));
                break 'samples;
            }
        }
        flown.push(out(&st, &controls(k)));
    }
    let mut se = [0.0; 4];
    let mut departure_s = None;
    for (k, f) in flown.iter().enumerate() {
        let want = signals(r, k);
        for i in 0..4 {
            se[i] += (f[i] - want[i]).powi(2);
        }
        if departure_s.is_none() && (f[0] - want[0]).abs() > DEPARTURE_ALPHA_DEG {
            departure_s = Some(r.t[k] - r.t[0]);
        }
    }
    // A flight that ended early has departed where it ended.
    if departure_s.is_none() && flown.len() < n {
        departure_s = Some(r.t[flown.len() - 1] - r.t[0]);
    }
    let rms = se.map(|s| (s / flown.len() as f64).sqrt());
    Ok(Reflown {
        flown,
        rms,
        departure_s,
        ended,
    })
}

//! The flight-test programme of the virtual flight test: one scenario (the `hialpha simulate`
//! format, examples/scenarios/README.md) per run, flown by the scenario code of
//! [`crate::simulate`] in the core's six-degree-of-freedom generic fighter.
//!
//! Inputs are increments on the trim controls (deg; throttle as a fraction), linear between
//! the rows, each edge taking 0.1 s as a hydraulic actuator does. The pitch inputs excite the
//! short period (0.5-1 Hz) at the speeds flown; the stall approach, the wind-up turn and the
//! Cobra carry alpha past the wing's stall into the range where the separation lag acts.

/// One run of the programme: id, what it is, and the scenario text.
#[derive(Debug, Clone)]
pub struct Manoeuvre {
    /// Run id (also the CSV name).
    pub id: &'static str,
    /// What the run is, for the campaign's description and the README.
    pub what: &'static str,
    /// Trim airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Trim altitude (m).
    pub altitude_m: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// The `[inputs]` rows after `mode` and `interpolation` (TOML).
    pub inputs: &'static str,
}

/// The programme, in flying order.
pub const PROGRAMME: [Manoeuvre; 13] = [
    Manoeuvre {
        id: "elevator_doublet",
        what: "elevator doublet, 3 deg, 0.5 s a half",
        airspeed_m_s: 150.0,
        altitude_m: 3000.0,
        duration_s: 10.0,
        inputs: "t_s = [0.0, 1.0, 1.1, 1.5, 1.6, 2.0, 2.1, 10.0]\n\
                 elevator_deg = [0.0, 0.0, -3.0, -3.0, 3.0, 3.0, 0.0, 0.0]\n",
    },
    Manoeuvre {
        id: "elevator_3211",
        what: "elevator 3-2-1-1, 2.5 deg, unit 0.35 s",
        airspeed_m_s: 170.0,
        altitude_m: 3000.0,
        duration_s: 10.0,
        inputs: "t_s = [0.0, 1.0, 1.05, 2.05, 2.1, 2.75, 2.8, 3.1, 3.15, 3.45, 3.5, 10.0]\n\
                 elevator_deg = [0.0, 0.0, -2.5, -2.5, 2.5, 2.5, -2.5, -2.5, 2.5, 2.5, 0.0, 0.0]\n",
    },
    Manoeuvre {
        id: "aileron_doublet",
        what: "aileron doublet, 5 deg, 0.6 s a half",
        airspeed_m_s: 150.0,
        altitude_m: 3000.0,
        duration_s: 8.0,
        inputs: "t_s = [0.0, 1.0, 1.1, 1.6, 1.7, 2.2, 2.3, 8.0]\n\
                 aileron_deg = [0.0, 0.0, 5.0, 5.0, -5.0, -5.0, 0.0, 0.0]\n",
    },
    Manoeuvre {
        id: "rudder_doublet",
        what: "rudder doublet, 5 deg, 0.8 s a half",
        airspeed_m_s: 150.0,
        altitude_m: 3000.0,
        duration_s: 8.0,
        inputs: "t_s = [0.0, 1.0, 1.1, 1.8, 1.9, 2.6, 2.7, 8.0]\n\
                 rudder_deg = [0.0, 0.0, 5.0, 5.0, -5.0, -5.0, 0.0, 0.0]\n",
    },
    Manoeuvre {
        id: "stall_approach",
        what: "stall approach: idle, slow pull to 35 deg alpha and release",
        airspeed_m_s: 120.0,
        altitude_m: 4000.0,
        duration_s: 12.0,
        inputs: "t_s = [0.0, 0.5, 1.0, 7.0, 7.5, 8.5, 12.0]\n\
                 elevator_deg = [0.0, 0.0, -2.0, -16.0, -16.0, 2.0, 2.0]\n\
                 throttle = [0.0, 0.0, -0.3, -0.3, -0.3, -0.3, -0.3]\n",
    },
    Manoeuvre {
        id: "wind_up_turn",
        what: "wind-up turn: roll to about 60 deg bank, progressive pull",
        airspeed_m_s: 170.0,
        altitude_m: 4000.0,
        duration_s: 10.0,
        inputs: "t_s = [0.0, 0.5, 0.6, 1.1, 1.2, 1.4, 1.5, 3.0, 8.0, 8.5, 10.0]\n\
                 aileron_deg = [0.0, 0.0, 5.0, 5.0, -5.0, -5.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n\
                 elevator_deg = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -2.0, -12.0, 0.0, 0.0]\n\
                 throttle = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 0.3, 0.3, 0.3]\n",
    },
    Manoeuvre {
        id: "cobra",
        what: "Cobra-type pull: full aft stick from level flight, push to recover",
        airspeed_m_s: 140.0,
        altitude_m: 4000.0,
        duration_s: 8.0,
        inputs: "t_s = [0.0, 1.0, 1.3, 2.6, 3.0, 3.6, 4.2, 8.0]\n\
                 elevator_deg = [0.0, 0.0, -40.0, -40.0, 3.0, 3.0, -4.0, -4.0]\n\
                 throttle = [0.0, 0.0, 0.0, 0.0, 0.0, 0.6, 0.6, 0.6]\n",
    },
    Manoeuvre {
        id: "stall_approach_fast",
        what: "stall approach at a faster pull: to 30 deg alpha in 4 s and release",
        airspeed_m_s: 130.0,
        altitude_m: 4000.0,
        duration_s: 9.0,
        inputs: "t_s = [0.0, 0.5, 1.0, 4.5, 5.0, 6.0, 9.0]\n\
                 elevator_deg = [0.0, 0.0, -3.0, -14.0, -14.0, 2.0, 2.0]\n\
                 throttle = [0.0, 0.0, -0.3, -0.3, -0.3, -0.3, -0.3]\n",
    },
    Manoeuvre {
        id: "cobra_short",
        what: "Cobra-type pull from a higher speed, a shorter hold",
        airspeed_m_s: 160.0,
        altitude_m: 4000.0,
        duration_s: 8.0,
        inputs: "t_s = [0.0, 1.0, 1.3, 2.2, 2.6, 3.2, 3.8, 8.0]\n\
                 elevator_deg = [0.0, 0.0, -40.0, -40.0, 3.0, 3.0, -4.0, -4.0]\n\
                 throttle = [0.0, 0.0, 0.0, 0.0, 0.0, 0.6, 0.6, 0.6]\n",
    },
    Manoeuvre {
        id: "stall_approach_brisk",
        what: "stall approach at a brisk pull: to 38 deg alpha in 2.5 s and release",
        airspeed_m_s: 125.0,
        altitude_m: 4000.0,
        duration_s: 8.0,
        inputs: "t_s = [0.0, 0.5, 0.8, 3.3, 3.8, 4.6, 8.0]\n\
                 elevator_deg = [0.0, 0.0, -3.0, -16.0, -16.0, 2.0, 2.0]\n\
                 throttle = [0.0, 0.0, -0.3, -0.3, -0.3, -0.3, -0.3]\n",
    },
    Manoeuvre {
        id: "high_alpha_doublet",
        what: "pull to about 25 deg alpha, elevator doublet, 4 deg, 0.7 s a half, release",
        airspeed_m_s: 130.0,
        altitude_m: 4000.0,
        duration_s: 10.0,
        inputs: "t_s = [0.0, 0.5, 2.5, 3.5, 3.6, 4.3, 4.4, 5.1, 5.2, 6.5, 7.3, 10.0]\n\
                 elevator_deg = [0.0, 0.0, -9.0, -9.0, -13.0, -13.0, -5.0, -5.0, -9.0, \
                 -9.0, 0.0, 0.0]\n\
                 throttle = [0.0, 0.0, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2]\n",
    },
    Manoeuvre {
        id: "high_alpha_3211",
        what: "pull to about 30 deg alpha, elevator 3-2-1-1, 3 deg, unit 0.4 s, release",
        airspeed_m_s: 140.0,
        altitude_m: 4000.0,
        duration_s: 10.0,
        inputs: "t_s = [0.0, 0.5, 2.5, 3.0, 3.05, 4.2, 4.25, 5.0, 5.05, 5.4, 5.45, 5.8, 5.85, \
                 6.5, 7.3, 10.0]\n\
                 elevator_deg = [0.0, 0.0, -10.0, -10.0, -13.0, -13.0, -7.0, -7.0, -13.0, \
                 -13.0, -7.0, -7.0, -10.0, -10.0, 0.0, 0.0]\n\
                 throttle = [0.0, 0.0, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, \
                 0.3, 0.3, 0.3]\n",
    },
    Manoeuvre {
        id: "cobra_long",
        what: "Cobra-type pull from a lower speed, a longer hold",
        airspeed_m_s: 125.0,
        altitude_m: 4000.0,
        duration_s: 8.0,
        inputs: "t_s = [0.0, 1.0, 1.3, 2.9, 3.3, 3.9, 4.5, 8.0]\n\
                 elevator_deg = [0.0, 0.0, -40.0, -40.0, 3.0, 3.0, -4.0, -4.0]\n\
                 throttle = [0.0, 0.0, 0.0, 0.0, 0.0, 0.6, 0.6, 0.6]\n",
    },
];

/// Step of the flight (s): the record's 100 Hz and the air-data skew are resampled from it.
pub const STEP_S: f64 = 0.005;

/// The scenario text of `m` flown with `aero` (`quasi_steady` or `unsteady`).
pub fn scenario_toml(m: &Manoeuvre, aero: &str) -> String {
    format!(
        "title = \"{id}\"\naero = \"{aero}\"\nduration_s = {d:?}\nstep_s = {STEP_S:?}\n\
         output_every = 1\nstop_altitude_m = 100.0\n\n[initial]\ntrim = \"level\"\n\
         airspeed_m_s = {v:?}\naltitude_m = {h:?}\n\n[inputs]\nmode = \"trim_relative\"\n\
         interpolation = \"linear\"\n{inputs}",
        id = m.id,
        d = m.duration_s,
        v = m.airspeed_m_s,
        h = m.altitude_m,
        inputs = m.inputs
    )
}

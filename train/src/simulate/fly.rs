//! Flying one case of a scenario: trim or initial state, pilot inputs from the time table,
//! optional attitude/speed-hold autopilot, events, ground impact.

use super::scenario::{
    sample, store_mask, AeroKey, Autopilot, Event, InputMode, Inputs, Scenario, TrimKey,
};
use anyhow::{anyhow, bail, Result};
use hialpha_core::aircraft::vectoring::ThrustVectoring;
use hialpha_core::aircraft::{data, AeroMode, Aircraft, AircraftState, Controls, InitialCondition};

/// One logged sample.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    /// Outputs of the aircraft.
    pub out: hialpha_core::aircraft::AircraftOutputs<f64>,
    /// Controls applied (after limits).
    pub controls: Controls<f64>,
    /// The full state at the sample (for what the outputs do not carry: loads, spool).
    pub state: AircraftState<f64>,
}

/// A flown case.
#[derive(Debug, Clone)]
pub struct Flight {
    /// Case name.
    pub name: String,
    /// Aerodynamic model used.
    pub aero: AeroKey,
    /// Samples.
    pub rows: Vec<Row>,
    /// Things that happened (store release, ground impact), with times.
    pub notes: Vec<String>,
}

/// The resolved settings of one case.
#[derive(Debug, Clone)]
pub struct CaseSpec {
    /// Name.
    pub name: String,
    /// Model.
    pub aero: AeroKey,
    /// Inputs.
    pub inputs: Inputs,
    /// Events.
    pub events: Vec<Event>,
    /// Autopilot.
    pub autopilot: Option<Autopilot>,
    /// Nozzle `[pitch, yaw]` limits (deg), if the aircraft vectors its thrust.
    pub thrust_vectoring_deg: Option<[f64; 2]>,
}

/// Expand the scenario into the cases to fly (`aero_override` replaces every model; with
/// `compare_aero` each case is flown with both models).
pub fn cases(s: &Scenario, aero_override: Option<AeroKey>) -> Vec<CaseSpec> {
    let base: Vec<CaseSpec> = if s.cases.is_empty() {
        vec![CaseSpec {
            name: String::new(),
            aero: s.aero,
            inputs: s.inputs.clone(),
            events: s.events.clone(),
            autopilot: s.autopilot.clone(),
            thrust_vectoring_deg: s.thrust_vectoring_deg,
        }]
    } else {
        s.cases
            .iter()
            .map(|c| CaseSpec {
                name: c.name.clone(),
                aero: c.aero.unwrap_or(s.aero),
                inputs: c.inputs.clone().unwrap_or_else(|| s.inputs.clone()),
                events: c.events.clone().unwrap_or_else(|| s.events.clone()),
                autopilot: c.autopilot.clone().or_else(|| s.autopilot.clone()),
                thrust_vectoring_deg: c.thrust_vectoring_deg.or(s.thrust_vectoring_deg),
            })
            .collect()
    };
    let mut out = Vec::new();
    for mut c in base {
        if let Some(a) = aero_override {
            c.aero = a;
        }
        if s.compare_aero && aero_override.is_none() {
            for a in [AeroKey::QuasiSteady, AeroKey::Unsteady] {
                let mut v = c.clone();
                v.aero = a;
                v.name = if c.name.is_empty() {
                    a.name().to_string()
                } else {
                    format!("{}_{}", c.name, a.name())
                };
                out.push(v);
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// Fly one case.
pub fn fly(s: &Scenario, case: &CaseSpec) -> Result<Flight> {
    let mode = match case.aero {
        AeroKey::QuasiSteady => AeroMode::QuasiSteady,
        AeroKey::Unsteady => AeroMode::Unsteady,
    };
    let mut d = data::generic_fighter::<f64>();
    for k in 0..3 {
        d.basic_mass.cg_m[k] += s.cg_shift_m[k];
    }
    if let Some(f) = s.fuel_kg {
        // The fuel on board replaces the data set's (the dry mass stays).
        d.basic_mass.mass_kg += f - d.basic_mass.fuel_kg;
        d.basic_mass.fuel_kg = f;
    }
    if let Some([p, y]) = case.thrust_vectoring_deg {
        d.thrust_vectoring = ThrustVectoring {
            pitch_limit_rad: p.to_radians(),
            yaw_limit_rad: y.to_radians(),
        };
    }
    let ac = Aircraft::<f64>::new(d, mode).map_err(|e| anyhow!("aircraft data: {e}"))?;
    let ini = &s.initial;
    let stores = store_mask(&ini.stores, "initial.stores")?;
    let rad = f64::to_radians;
    let (mut state, base) = match ini.trim {
        TrimKey::Level => {
            let t = ac
                .trim_level(
                    ini.airspeed_m_s,
                    ini.altitude_m,
                    rad(ini.heading_deg),
                    stores,
                )
                .map_err(|e| {
                    anyhow!(
                        "initial: trim = \"level\" at {} m/s, {} m: {e}",
                        ini.airspeed_m_s,
                        ini.altitude_m
                    )
                })?;
            (t.state, t.controls)
        }
        TrimKey::Turn => {
            let t = ac
                .trim_turn(
                    ini.airspeed_m_s,
                    ini.altitude_m,
                    rad(ini.turn_rate_deg_s),
                    stores,
                )
                .map_err(|e| {
                    anyhow!(
                        "initial: trim = \"turn\" at {} deg/s: {e}",
                        ini.turn_rate_deg_s
                    )
                })?;
            (t.state, t.controls)
        }
        TrimKey::None => {
            let ic = InitialCondition {
                airspeed_m_s: ini.airspeed_m_s,
                alpha_rad: rad(ini.alpha_deg.unwrap_or(0.0)),
                beta_rad: rad(ini.beta_deg.unwrap_or(0.0)),
                rates_rad_s: [
                    rad(ini.p_deg_s.unwrap_or(0.0)),
                    rad(ini.q_deg_s.unwrap_or(0.0)),
                    rad(ini.r_deg_s.unwrap_or(0.0)),
                ],
                phi_rad: rad(ini.phi_deg.unwrap_or(0.0)),
                theta_rad: rad(ini.theta_deg.unwrap_or(0.0)),
                psi_rad: rad(ini.heading_deg),
                altitude_m: ini.altitude_m,
                stores_attached: stores,
                ..Default::default()
            };
            let c = Controls {
                elevator_rad: rad(ini.elevator_deg.unwrap_or(0.0)),
                aileron_rad: rad(ini.aileron_deg.unwrap_or(0.0)),
                rudder_rad: rad(ini.rudder_deg.unwrap_or(0.0)),
                throttle: ini.throttle.unwrap_or(0.5),
            };
            let st = ac
                .initial_state(&ic, &c)
                .map_err(|e| anyhow!("initial: {e}"))?;
            (st, c)
        }
    };
    let o0 = ac.outputs(&state, &base);
    let (theta_ref, v_ref) = (o0.theta_rad, o0.airspeed_m_s);
    let dt = s.step_s;
    let n_steps = (s.duration_s / dt).round() as usize;
    let inp = &case.inputs;
    let pilot = |t: f64| -> Controls<f64> {
        let col = |c: &Option<Vec<f64>>| sample(&inp.t_s, c.as_ref(), t, inp.interpolation);
        let (e, a, r, th) = (
            col(&inp.elevator_deg),
            col(&inp.aileron_deg),
            col(&inp.rudder_deg),
            col(&inp.throttle),
        );
        match inp.mode {
            InputMode::TrimRelative => Controls {
                elevator_rad: base.elevator_rad + rad(e.unwrap_or(0.0)),
                aileron_rad: base.aileron_rad + rad(a.unwrap_or(0.0)),
                rudder_rad: base.rudder_rad + rad(r.unwrap_or(0.0)),
                throttle: base.throttle + th.unwrap_or(0.0),
            },
            InputMode::Absolute => Controls {
                elevator_rad: e.map(rad).unwrap_or(base.elevator_rad),
                aileron_rad: a.map(rad).unwrap_or(base.aileron_rad),
                rudder_rad: r.map(rad).unwrap_or(base.rudder_rad),
                throttle: th.unwrap_or(base.throttle),
            },
        }
    };
    let mut events: Vec<(f64, u32)> = case
        .events
        .iter()
        .map(|e| {
            Ok((
                e.t_s,
                store_mask(&e.release_stores, "events.release_stores")?,
            ))
        })
        .collect::<Result<_>>()?;
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut next_event = 0;
    let mut rows = Vec::with_capacity(n_steps / s.output_every + 2);
    let mut notes = Vec::new();
    let mut controls = ac.limit_controls(&pilot(0.0));
    rows.push(Row {
        out: ac.outputs(&state, &controls),
        controls,
        state,
    });
    for k in 0..n_steps {
        let t = k as f64 * dt;
        while next_event < events.len() && events[next_event].0 <= t + 1e-12 {
            let (te, mask) = events[next_event];
            ac.release_stores(&mut state, mask)
                .map_err(|e| anyhow!("events: release at t = {te} s: {e:?}"))?;
            notes.push(format!(
                "t = {te:.3} s: stores released (mask {mask:#06b}), mass now {:.0} kg",
                state.mass.mass_kg
            ));
            next_event += 1;
        }
        let mut c = pilot(t);
        if let Some(ap) = case.autopilot.as_ref().filter(|a| a.enabled) {
            let o = ac.outputs(&state, &c);
            let col = |c: &Option<Vec<f64>>| sample(&inp.t_s, c.as_ref(), t, inp.interpolation);
            let k = col(&inp.autopilot_authority).unwrap_or(1.0);
            let pitch = match col(&inp.alpha_cmd_deg) {
                Some(a) => ap.k_alpha * (o.alpha_rad - rad(a)),
                None => {
                    // Pitch in the plane of symmetry, atan2(sin theta, cos theta cos phi): the
                    // Euler pitch when wings are level, but continuous through the vertical
                    // (past it the Euler pitch falls again and the bank flips by 180 deg).
                    let pitch = o.theta_rad.sin().atan2(o.theta_rad.cos() * o.phi_rad.cos());
                    let th = col(&inp.theta_cmd_deg).map(rad).unwrap_or(theta_ref);
                    ap.k_theta * (pitch - th)
                }
            };
            let phi_cmd = col(&inp.phi_cmd_deg).map(rad).unwrap_or(0.0);
            let r_cmd = col(&inp.r_cmd_deg_s).map(rad).unwrap_or(0.0);
            let p_cmd = col(&inp.p_cmd_deg_s).map(rad).unwrap_or(0.0);
            // Bank error wrapped to (-pi, pi] so that a command near 180 deg does not flip.
            let dphi = (o.phi_rad - phi_cmd + std::f64::consts::PI)
                .rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
            c.elevator_rad += k * (pitch + ap.k_q * o.q_rad_s);
            // The bank term fades out over the 10 deg of alpha below bank_hold_max_alpha_deg,
            // and near a vertical attitude (|cos theta| from 0.5 down to 0.2), where bank is
            // not defined.
            let fade = ((ap.bank_hold_max_alpha_deg - o.alpha_rad.to_degrees().abs()) / 10.0)
                .clamp(0.0, 1.0)
                * ((o.theta_rad.cos().abs() - 0.2) / 0.3).clamp(0.0, 1.0);
            c.aileron_rad -= k * (fade * ap.k_phi * dphi + ap.k_p * (o.p_rad_s - p_cmd));
            c.rudder_rad += k * (ap.k_beta * o.beta_rad - ap.k_r * (o.r_rad_s - r_cmd));
            c.throttle += k * ap.k_v * (v_ref - o.airspeed_m_s);
        }
        controls = ac.limit_controls(&c);
        ac.step(&mut state, &controls, dt)
            .map_err(|e| anyhow!("step at t = {t:.3} s: {e}"))?;
        let out = ac.outputs(&state, &controls);
        let last = k + 1 == n_steps;
        let ground = out.altitude_m < s.stop_altitude_m;
        if (k + 1) % s.output_every == 0 || last || ground {
            rows.push(Row {
                out,
                controls,
                state,
            });
        }
        if ground {
            notes.push(format!(
                "t = {:.3} s: altitude below {} m: ground impact, flight ends",
                out.time_s, s.stop_altitude_m
            ));
            break;
        }
    }
    if rows
        .iter()
        .any(|r| !r.out.airspeed_m_s.is_finite() || !r.out.nz.is_finite())
    {
        bail!("non-finite output (a bug: the core must never produce one)");
    }
    Ok(Flight {
        name: case.name.clone(),
        aero: case.aero,
        rows,
        notes,
    })
}

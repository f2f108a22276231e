//! The scenario file of `hialpha simulate` (TOML) and its validation.
//!
//! Unknown keys are refused (serde `deny_unknown_fields`: the error names the key and line);
//! semantic checks name the key they concern (`inputs.elevator_deg: ...`).

use anyhow::{bail, Context, Result};
use serde::Deserialize;
use std::path::Path;

/// Aerodynamic model key.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum AeroKey {
    /// Static polar at every instant.
    QuasiSteady,
    /// Goman-Khrabrov separation lag per strip.
    Unsteady,
}

impl AeroKey {
    /// Name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            AeroKey::QuasiSteady => "quasi_steady",
            AeroKey::Unsteady => "unsteady",
        }
    }
}

/// How the initial state is found.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum TrimKey {
    /// Steady wings-level flight.
    #[default]
    Level,
    /// Steady level turn at `turn_rate_deg_s`.
    Turn,
    /// No trim: every state and control given.
    None,
}

/// `[initial]`.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// Trim kind.
    #[serde(default)]
    pub trim: TrimKey,
    /// Airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// Heading (deg).
    #[serde(default)]
    pub heading_deg: f64,
    /// Turn rate for `trim = "turn"` (deg/s).
    #[serde(default)]
    pub turn_rate_deg_s: f64,
    /// Stores attached at the start (names: left_outer, left_inner, right_outer, right_inner).
    #[serde(default)]
    pub stores: Vec<String>,
    /// For `trim = "none"`: alpha (deg).
    pub alpha_deg: Option<f64>,
    /// Sideslip (deg).
    pub beta_deg: Option<f64>,
    /// Roll (deg).
    pub phi_deg: Option<f64>,
    /// Pitch (deg).
    pub theta_deg: Option<f64>,
    /// Body rates (deg/s).
    pub p_deg_s: Option<f64>,
    /// See p.
    pub q_deg_s: Option<f64>,
    /// See p.
    pub r_deg_s: Option<f64>,
    /// Controls for `trim = "none"` (deg; throttle 0..1).
    pub elevator_deg: Option<f64>,
    /// See elevator.
    pub aileron_deg: Option<f64>,
    /// See elevator.
    pub rudder_deg: Option<f64>,
    /// See elevator.
    pub throttle: Option<f64>,
}

/// Whether input columns are absolute or increments on the trim controls.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum InputMode {
    /// Added to the trim (or initial) controls.
    #[default]
    TrimRelative,
    /// As given.
    Absolute,
}

/// Interpolation between table rows.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum Interp {
    /// Linear between rows (a recorded input history).
    #[default]
    Linear,
    /// Held until the next row.
    Step,
}

/// `[inputs]`: the pilot's inputs as a time table.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Inputs {
    /// Absolute or relative to trim.
    #[serde(default)]
    pub mode: InputMode,
    /// Interpolation.
    #[serde(default)]
    pub interpolation: Interp,
    /// Times (s), increasing.
    #[serde(default)]
    pub t_s: Vec<f64>,
    /// Elevator (deg, + trailing edge down).
    pub elevator_deg: Option<Vec<f64>>,
    /// Aileron (deg, + rolls right).
    pub aileron_deg: Option<Vec<f64>>,
    /// Rudder (deg, + yaws nose right).
    pub rudder_deg: Option<Vec<f64>>,
    /// Throttle (0..1).
    pub throttle: Option<Vec<f64>>,
    /// Autopilot target angle of attack (deg): with it the elevator law holds alpha
    /// (`k_alpha`) instead of the initial pitch attitude. Absent: pitch-attitude hold.
    pub alpha_cmd_deg: Option<Vec<f64>>,
    /// Autopilot target pitch attitude (deg), replacing the initial one.
    pub theta_cmd_deg: Option<Vec<f64>>,
    /// Autopilot target bank (deg); absent: wings level.
    pub phi_cmd_deg: Option<Vec<f64>>,
    /// Autopilot target body yaw rate (deg/s); absent: zero.
    pub r_cmd_deg_s: Option<Vec<f64>>,
    /// Autopilot target body roll rate (deg/s); absent: zero (roll damping). With
    /// `r_cmd_deg_s`, `p = r / tan(alpha)` is a rotation about the velocity vector.
    pub p_cmd_deg_s: Option<Vec<f64>>,
    /// Autopilot gain scale 0..1 over time (0 = the pilot's inputs alone); absent: 1.
    pub autopilot_authority: Option<Vec<f64>>,
}

/// `[[events]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Event {
    /// Time (s).
    pub t_s: f64,
    /// Stores released at `t_s`.
    #[serde(default)]
    pub release_stores: Vec<String>,
}

/// `[autopilot]`: the "controlled flight" of the seed: attitude and speed hold by PD laws
/// added to the pilot's inputs.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Autopilot {
    /// On or off.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Elevator per rad of pitch error (rad/rad).
    #[serde(default = "k_theta")]
    pub k_theta: f64,
    /// Elevator per rad/s of pitch rate (s).
    #[serde(default = "k_q")]
    pub k_q: f64,
    /// Aileron per rad of bank (rad/rad).
    #[serde(default = "k_phi")]
    pub k_phi: f64,
    /// Aileron per rad/s of roll rate (s).
    #[serde(default = "k_p")]
    pub k_p: f64,
    /// Rudder per rad/s of yaw rate (s).
    #[serde(default = "k_r")]
    pub k_r: f64,
    /// Rudder per rad of sideslip.
    #[serde(default = "k_beta")]
    pub k_beta: f64,
    /// Throttle per m/s of airspeed error.
    #[serde(default = "k_v")]
    pub k_v: f64,
    /// Elevator per rad of alpha error, when `inputs.alpha_cmd_deg` is given (rad/rad).
    #[serde(default = "k_alpha")]
    pub k_alpha: f64,
    /// Alpha (deg) above which the bank-hold term is off (it fades in over the 10 deg
    /// below): a pilot levels the wings once the aircraft is unloaded, because aileron at
    /// post-stall alpha yaws rather than rolls (and against a spin it is pro-spin).
    #[serde(default = "bank_alpha")]
    pub bank_hold_max_alpha_deg: f64,
}
fn bank_alpha() -> f64 {
    30.0
}
fn k_alpha() -> f64 {
    1.5
}
fn yes() -> bool {
    true
}
fn k_theta() -> f64 {
    2.0
}
fn k_q() -> f64 {
    0.6
}
fn k_phi() -> f64 {
    1.5
}
fn k_p() -> f64 {
    0.3
}
fn k_r() -> f64 {
    1.0
}
fn k_beta() -> f64 {
    0.5
}
fn k_v() -> f64 {
    0.02
}

/// `[[cases]]`: variants flown from the same file (overrides of the top level).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Directory and legend name.
    pub name: String,
    /// Replaces the top-level events.
    pub events: Option<Vec<Event>>,
    /// Replaces the top-level autopilot.
    pub autopilot: Option<Autopilot>,
    /// Replaces the top-level inputs.
    pub inputs: Option<Inputs>,
    /// Replaces the top-level aerodynamic model.
    pub aero: Option<AeroKey>,
    /// Replaces the top-level thrust vectoring limits (`[0.0, 0.0]`: none).
    pub thrust_vectoring_deg: Option<[f64; 2]>,
}

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Title on the plots.
    pub title: String,
    /// Aircraft data set (only "generic_fighter").
    #[serde(default = "fighter")]
    pub aircraft: String,
    /// Shift of the basic aircraft's centre of gravity (structural frame x forward, y right,
    /// z down; m). 0.4 m forward gives a stable static margin of about 11 % MAC (the data
    /// set's own cg is neutral to slightly unstable, as a fly-by-wire fighter's).
    #[serde(default)]
    pub cg_shift_m: [f64; 3],
    /// Internal fuel on board (kg) instead of the data set's; 0: no fuel burn.
    pub fuel_kg: Option<f64>,
    /// Thrust vectoring: nozzle `[pitch, yaw]` deflection limits (deg, 0..30), driven by the
    /// flight control system from the elevator and rudder commands (core `vectoring`).
    /// Absent: none (the data set's). The MiG-29OVT's nozzle gives 15 deg both ways.
    pub thrust_vectoring_deg: Option<[f64; 2]>,
    /// Aerodynamic model.
    #[serde(default = "unsteady")]
    pub aero: AeroKey,
    /// Also fly every case with the other aerodynamic model and overlay the two.
    #[serde(default)]
    pub compare_aero: bool,
    /// Duration (s).
    pub duration_s: f64,
    /// Step (s).
    #[serde(default = "step")]
    pub step_s: f64,
    /// Write every n-th step.
    #[serde(default = "one")]
    pub output_every: usize,
    /// Stop when the altitude falls below this (m): ground impact.
    #[serde(default)]
    pub stop_altitude_m: f64,
    /// Initial condition.
    pub initial: Initial,
    /// Pilot inputs.
    #[serde(default)]
    pub inputs: Inputs,
    /// Events.
    #[serde(default)]
    pub events: Vec<Event>,
    /// Autopilot.
    pub autopilot: Option<Autopilot>,
    /// Variants.
    #[serde(default)]
    pub cases: Vec<Case>,
}
fn fighter() -> String {
    "generic_fighter".into()
}
fn unsteady() -> AeroKey {
    AeroKey::Unsteady
}
fn step() -> f64 {
    0.005
}
fn one() -> usize {
    1
}

/// The store names of the generic fighter, in pylon order.
pub const STORE_NAMES: [&str; 4] = ["left_outer", "left_inner", "right_outer", "right_inner"];

/// Bit mask of the named stores; errors name `key`.
pub fn store_mask(names: &[String], key: &str) -> Result<u32> {
    let mut m = 0u32;
    for n in names {
        match STORE_NAMES.iter().position(|s| s == n) {
            Some(i) => m |= 1 << i,
            None => bail!(
                "{key}: unknown store {n:?} (known: {})",
                STORE_NAMES.join(", ")
            ),
        }
    }
    Ok(m)
}

fn finite(v: f64, key: &str) -> Result<()> {
    if !v.is_finite() {
        bail!("{key}: not a finite number");
    }
    Ok(())
}

/// Nozzle limits must be finite and within [0, 30] deg.
fn check_vectoring(v: Option<[f64; 2]>, key: &str) -> Result<()> {
    for (k, l) in v.iter().flatten().enumerate() {
        if !(l.is_finite() && (0.0..=30.0).contains(l)) {
            bail!("{key}[{k}]: nozzle limit must be in [0, 30] deg, got {l}");
        }
    }
    Ok(())
}

impl Inputs {
    /// Checks lengths, finiteness and order; errors name the key (`prefix.column`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        for (i, w) in self.t_s.windows(2).enumerate() {
            if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                bail!("{prefix}.t_s: not strictly increasing at entry {}", i + 1);
            }
        }
        for &t in &self.t_s {
            finite(t, &format!("{prefix}.t_s"))?;
        }
        let cols = [
            ("elevator_deg", &self.elevator_deg),
            ("aileron_deg", &self.aileron_deg),
            ("rudder_deg", &self.rudder_deg),
            ("throttle", &self.throttle),
            ("alpha_cmd_deg", &self.alpha_cmd_deg),
            ("theta_cmd_deg", &self.theta_cmd_deg),
            ("phi_cmd_deg", &self.phi_cmd_deg),
            ("r_cmd_deg_s", &self.r_cmd_deg_s),
            ("p_cmd_deg_s", &self.p_cmd_deg_s),
            ("autopilot_authority", &self.autopilot_authority),
        ];
        for (name, col) in cols {
            if let Some(c) = col {
                if c.len() != self.t_s.len() {
                    bail!(
                        "{prefix}.{name}: {} values but {prefix}.t_s has {}",
                        c.len(),
                        self.t_s.len()
                    );
                }
                for &v in c {
                    finite(v, &format!("{prefix}.{name}"))?;
                }
            }
        }
        Ok(())
    }
}

impl Scenario {
    /// Read and validate a scenario file.
    pub fn load(path: &Path) -> Result<Scenario> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read scenario {}", path.display()))?;
        let s: Scenario =
            toml::from_str(&text).with_context(|| format!("scenario {}", path.display()))?;
        s.validate()
            .with_context(|| format!("scenario {}", path.display()))?;
        Ok(s)
    }

    /// Semantic checks; errors name the key.
    pub fn validate(&self) -> Result<()> {
        if self.aircraft != "generic_fighter" {
            bail!(
                "aircraft: unknown data set {:?} (known: generic_fighter)",
                self.aircraft
            );
        }
        for (k, v) in self.cg_shift_m.iter().enumerate() {
            if !(v.is_finite() && v.abs() <= 2.0) {
                bail!("cg_shift_m[{k}]: must be finite and within 2 m, got {v}");
            }
        }
        if let Some(f) = self.fuel_kg {
            if !(f.is_finite() && (0.0..=5000.0).contains(&f)) {
                bail!("fuel_kg: must be in [0, 5000] kg, got {f}");
            }
        }
        check_vectoring(self.thrust_vectoring_deg, "thrust_vectoring_deg")?;
        if !(self.duration_s.is_finite() && self.duration_s > 0.0 && self.duration_s <= 3600.0) {
            bail!(
                "duration_s: must be in (0, 3600] s, got {}",
                self.duration_s
            );
        }
        if !(self.step_s.is_finite()
            && self.step_s > 0.0
            && self.step_s <= hialpha_core::aircraft::MAX_STEP_S)
        {
            bail!(
                "step_s: must be in (0, {}] s, got {}",
                hialpha_core::aircraft::MAX_STEP_S,
                self.step_s
            );
        }
        if self.output_every == 0 {
            bail!("output_every: must be at least 1");
        }
        finite(self.stop_altitude_m, "stop_altitude_m")?;
        let i = &self.initial;
        if !(i.airspeed_m_s.is_finite() && i.airspeed_m_s >= 0.0 && i.airspeed_m_s < 1000.0) {
            bail!(
                "initial.airspeed_m_s: must be in [0, 1000) m/s, got {}",
                i.airspeed_m_s
            );
        }
        if !(i.altitude_m.is_finite() && (-500.0..=20_000.0).contains(&i.altitude_m)) {
            bail!(
                "initial.altitude_m: must be in [-500, 20000] m, got {}",
                i.altitude_m
            );
        }
        finite(i.heading_deg, "initial.heading_deg")?;
        finite(i.turn_rate_deg_s, "initial.turn_rate_deg_s")?;
        store_mask(&i.stores, "initial.stores")?;
        let opt = [
            ("alpha_deg", i.alpha_deg),
            ("beta_deg", i.beta_deg),
            ("phi_deg", i.phi_deg),
            ("theta_deg", i.theta_deg),
            ("p_deg_s", i.p_deg_s),
            ("q_deg_s", i.q_deg_s),
            ("r_deg_s", i.r_deg_s),
            ("elevator_deg", i.elevator_deg),
            ("aileron_deg", i.aileron_deg),
            ("rudder_deg", i.rudder_deg),
            ("throttle", i.throttle),
        ];
        for (k, v) in opt {
            if let Some(v) = v {
                finite(v, &format!("initial.{k}"))?;
                if i.trim != TrimKey::None
                    && !k.ends_with("_deg_s")
                    && k != "beta_deg"
                    && k != "phi_deg"
                {
                    bail!("initial.{k}: only allowed with trim = \"none\" (the trim finds it)");
                }
            }
        }
        if i.trim == TrimKey::Turn && i.turn_rate_deg_s == 0.0 {
            bail!("initial.turn_rate_deg_s: must be nonzero for trim = \"turn\"");
        }
        self.inputs.validate("inputs")?;
        for (k, e) in self.events.iter().enumerate() {
            finite(e.t_s, &format!("events[{k}].t_s"))?;
            store_mask(&e.release_stores, &format!("events[{k}].release_stores"))?;
        }
        let mut names = std::collections::BTreeSet::new();
        for (k, c) in self.cases.iter().enumerate() {
            if c.name.is_empty()
                || !c
                    .name
                    .chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-')
            {
                bail!(
                    "cases[{k}].name: {:?} must be non-empty [A-Za-z0-9_-]",
                    c.name
                );
            }
            if !names.insert(c.name.clone()) {
                bail!("cases[{k}].name: {:?} used twice", c.name);
            }
            if let Some(inp) = &c.inputs {
                inp.validate(&format!("cases[{k}].inputs"))?;
            }
            check_vectoring(
                c.thrust_vectoring_deg,
                &format!("cases[{k}].thrust_vectoring_deg"),
            )?;
            for (j, e) in c.events.iter().flatten().enumerate() {
                finite(e.t_s, &format!("cases[{k}].events[{j}].t_s"))?;
                store_mask(
                    &e.release_stores,
                    &format!("cases[{k}].events[{j}].release_stores"),
                )?;
            }
        }
        Ok(())
    }
}

/// Value of a column at time t (linear or step), or `None` when the column is absent.
pub fn sample(t_s: &[f64], col: Option<&Vec<f64>>, t: f64, interp: Interp) -> Option<f64> {
    let c = col?;
    let (first, last) = (*t_s.first()?, *t_s.last()?);
    if t <= first {
        return c.first().copied();
    }
    if t >= last {
        return c.last().copied();
    }
    let i = t_s.partition_point(|&x| x <= t).saturating_sub(1);
    let (t0, t1) = (t_s[i], t_s[i + 1]);
    let (y0, y1) = (c[i], c[i + 1]);
    Some(match interp {
        Interp::Step => y0,
        Interp::Linear => y0 + (y1 - y0) * (t - t0) / (t1 - t0),
    })
}

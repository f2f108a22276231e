//! The aircraft of a flight-record campaign (`aircraft` in campaign.toml): the core's
//! `generic_fighter`, or a TOML file in the campaign folder with what the equations of motion
//! need (docs/campaign-format.md, "Flight records").

use super::CampaignError;
use hialpha_core::aircraft::engine::EngineParams;
use hialpha_core::aircraft::{data, AeroMode, Aircraft};
use std::path::Path;

/// Where the thrust of a flight record comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThrustSource {
    /// The record's `thrust_n` column (N, along body x through the cg).
    Column,
    /// The core's engine model (Sibilski's Eqs. 2.4-2.6, the generic fighter's engine) driven
    /// by the recorded `throttle`.
    Engine,
}

/// Inertia about the cg, body axes (kg m^2); `ixz` is the product of inertia with the sign of
/// the equations of motion (`I = [[ixx, 0, -ixz], [0, iyy, 0], [-ixz, 0, izz]]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Roll inertia.
    pub ixx: f64,
    /// Pitch inertia.
    pub iyy: f64,
    /// Yaw inertia.
    pub izz: f64,
    /// Product of inertia.
    pub ixz: f64,
}

/// What a flight record's reconstruction needs of the aircraft.
#[derive(Debug, Clone, PartialEq)]
pub struct AircraftSpec {
    /// As written in campaign.toml: `generic_fighter` or the file name.
    pub key: String,
    /// Mass (kg), where the record has no `mass_kg` column.
    pub mass_kg: f64,
    /// Inertia about the cg.
    pub inertia_kg_m2: Inertia,
    /// Reference wing area S (m^2).
    pub wing_area_m2: f64,
    /// Span b (m), reference length of the roll and yaw moments.
    pub span_m: f64,
    /// Mean aerodynamic chord c (m), reference length of the pitching moment.
    pub mean_chord_m: f64,
    /// The cg aft of the moment reference point along body x (m): moments are transferred
    /// to the reference point, `Cm_ref = Cm_cg + CZ x_cg / c`, `Cn_ref = Cn_cg - CY x_cg / b`.
    pub cg_x_m: f64,
    /// Thrust source.
    pub thrust: ThrustSource,
    /// Control columns every record must carry (`elevator_deg`, ...).
    pub controls: Vec<String>,
    /// The engine for `thrust = "engine"`: the generic fighter's.
    pub engine: EngineParams<f64>,
    /// Thrust point relative to the cg (m, body axes), engine thrust only.
    pub thrust_arm_m: [f64; 3],
    /// Angular momentum of the rotors at full spool (kg m^2/s, along +x body).
    pub rotor_momentum_kg_m2_s: f64,
}

/// The name of the core's data set.
pub const GENERIC_FIGHTER: &str = "generic_fighter";

/// The controls of the generic fighter's records.
pub const FIGHTER_CONTROLS: [&str; 3] = ["elevator_deg", "aileron_deg", "rudder_deg"];

impl AircraftSpec {
    /// The core's generic fighter, clean (no stores), its moment reference at the cg.
    pub fn generic_fighter() -> AircraftSpec {
        let d = data::generic_fighter::<f64>();
        let m = d.basic_mass;
        let i = m.inertia_kg_m2;
        let engine = d.engine;
        let arm = [
            engine.thrust_point_m[0] - m.cg_m[0],
            engine.thrust_point_m[1] - m.cg_m[1],
            engine.thrust_point_m[2] - m.cg_m[2],
        ];
        AircraftSpec {
            key: GENERIC_FIGHTER.into(),
            mass_kg: m.mass_kg,
            inertia_kg_m2: Inertia {
                ixx: i[0][0],
                iyy: i[1][1],
                izz: i[2][2],
                ixz: -i[0][2],
            },
            wing_area_m2: d.reference_area_m2,
            span_m: d.reference_span_m,
            mean_chord_m: d.reference_chord_m,
            cg_x_m: 0.0,
            thrust: ThrustSource::Engine,
            controls: FIGHTER_CONTROLS.iter().map(|s| s.to_string()).collect(),
            engine,
            thrust_arm_m: arm,
            rotor_momentum_kg_m2_s: engine.rotor_momentum_kg_m2_s,
        }
    }

    /// The aircraft's quasi-steady aerodynamic model, where the campaign's aircraft has one:
    /// the core's generic fighter does; an aircraft file has mass, inertia, geometry and engine
    /// only.
    pub fn quasi_steady_model(&self) -> Option<Aircraft<f64>> {
        (self.key == GENERIC_FIGHTER).then(|| Self::fighter_aircraft(AeroMode::QuasiSteady))
    }

    /// The core's stepper for the generic fighter (for its engine and data).
    pub fn fighter_aircraft(mode: AeroMode) -> Aircraft<f64> {
        // The core's own data set is valid by construction (its tests check it).
        Aircraft::new(data::generic_fighter::<f64>(), mode)
            .unwrap_or_else(|e| unreachable!("generic fighter data refused: {e}"))
    }
}

/// Resolves `aircraft` of campaign.toml: the built-in name or a file inside `root`.
pub(crate) fn resolve(
    root: &Path,
    toml_path: &Path,
    key: &str,
) -> Result<AircraftSpec, CampaignError> {
    if key == GENERIC_FIGHTER {
        return Ok(AircraftSpec::generic_fighter());
    }
    let key_err = |message: String| CampaignError::Key {
        file: toml_path.to_path_buf(),
        key: "aircraft".into(),
        message,
    };
    let path = root.join(key).canonicalize().map_err(|e| {
        key_err(format!(
            "{key:?} is neither {GENERIC_FIGHTER:?} nor a file in the campaign folder ({e})"
        ))
    })?;
    if !path.starts_with(root) || !path.is_file() {
        return Err(key_err(format!(
            "{key:?} is not a regular file inside the campaign folder {}",
            root.display()
        )));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| CampaignError::Io {
        file: path.clone(),
        what: "cannot read".into(),
        source: e,
    })?;
    parse_aircraft(&path, key, &text)
}

/// Parses an aircraft file (text already read from `file`).
pub(crate) fn parse_aircraft(
    file: &Path,
    key: &str,
    text: &str,
) -> Result<AircraftSpec, CampaignError> {
    let t: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| CampaignError::TomlSyntax {
            file: file.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
    let err = |k: &str, m: String| CampaignError::Key {
        file: file.to_path_buf(),
        key: k.into(),
        message: m,
    };
    let num = |tab: &toml::Table, prefix: &str, k: &str| -> Result<f64, CampaignError> {
        let full = if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        };
        let v = match tab.get(k) {
            None => return Err(err(&full, "required key is missing".into())),
            Some(toml::Value::Float(x)) => *x,
            Some(toml::Value::Integer(i)) => *i as f64,
            Some(v) => {
                return Err(err(
                    &full,
                    format!("must be a number, found {}", v.type_str()),
                ))
            }
        };
        if !v.is_finite() {
            return Err(err(&full, format!("non-finite number {v}")));
        }
        Ok(v)
    };
    let positive = |tab: &toml::Table, prefix: &str, k: &str| -> Result<f64, CampaignError> {
        let v = num(tab, prefix, k)?;
        if v <= 0.0 {
            let full = if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            };
            return Err(err(&full, format!("must be > 0, found {v}")));
        }
        Ok(v)
    };
    let mass_kg = positive(&t, "", "mass_kg")?;
    let it = match t.get("inertia_kg_m2") {
        None => return Err(err("inertia_kg_m2", "required key is missing".into())),
        Some(toml::Value::Table(x)) => x,
        Some(v) => {
            return Err(err(
                "inertia_kg_m2",
                format!(
                    "must be a table {{ ixx, iyy, izz, ixz }}, found {}",
                    v.type_str()
                ),
            ))
        }
    };
    let inertia = Inertia {
        ixx: positive(it, "inertia_kg_m2", "ixx")?,
        iyy: positive(it, "inertia_kg_m2", "iyy")?,
        izz: positive(it, "inertia_kg_m2", "izz")?,
        ixz: num(it, "inertia_kg_m2", "ixz")?,
    };
    // Positive definite (Ixx Izz > Ixz^2) and the triangle inequalities of a rigid body.
    let Inertia { ixx, iyy, izz, ixz } = inertia;
    if ixx * izz <= ixz * ixz || ixx + iyy < izz || iyy + izz < ixx || ixx + izz < iyy {
        return Err(err(
            "inertia_kg_m2",
            format!(
                "not the inertia of a rigid body (ixx {ixx}, iyy {iyy}, izz {izz}, ixz {ixz}: \
                 needs ixx izz > ixz^2 and each moment at most the sum of the other two)"
            ),
        ));
    }
    let wing_area_m2 = positive(&t, "", "wing_area_m2")?;
    let span_m = positive(&t, "", "span_m")?;
    let mean_chord_m = positive(&t, "", "mean_chord_m")?;
    let cg_x_m = num(&t, "", "cg_x_m")?;
    let thrust = match t.get("thrust") {
        None => return Err(err("thrust", "required key is missing".into())),
        Some(toml::Value::String(s)) if s == "column" => ThrustSource::Column,
        Some(toml::Value::String(s)) if s == "engine" => ThrustSource::Engine,
        Some(v) => {
            return Err(err(
                "thrust",
                format!("must be \"column\" or \"engine\", found {v}"),
            ))
        }
    };
    let controls = match t.get("controls") {
        None => FIGHTER_CONTROLS.iter().map(|s| s.to_string()).collect(),
        Some(toml::Value::Array(a)) => {
            let mut out = Vec::new();
            for (i, v) in a.iter().enumerate() {
                match v {
                    toml::Value::String(s)
                        if s.ends_with("_deg")
                            && s.len() > 4
                            && super::manifest::valid_column_name(s)
                            && !super::csv::FLIGHT_COLUMNS.contains(&s.as_str()) =>
                    {
                        out.push(s.clone())
                    }
                    v => {
                        return Err(err(
                            &format!("controls[{i}]"),
                            format!("must be a control column name `<name>_deg`, found {v}"),
                        ))
                    }
                }
            }
            out
        }
        Some(v) => {
            return Err(err(
                "controls",
                format!("must be an array of column names, found {}", v.type_str()),
            ))
        }
    };
    let fighter = AircraftSpec::generic_fighter();
    Ok(AircraftSpec {
        key: key.into(),
        mass_kg,
        inertia_kg_m2: inertia,
        wing_area_m2,
        span_m,
        mean_chord_m,
        cg_x_m,
        thrust,
        controls,
        engine: fighter.engine,
        // An aircraft file says nothing of its engine installation: thrust through the cg.
        thrust_arm_m: [0.0; 3],
        rotor_momentum_kg_m2_s: if thrust == ThrustSource::Engine {
            fighter.rotor_momentum_kg_m2_s
        } else {
            0.0
        },
    })
}

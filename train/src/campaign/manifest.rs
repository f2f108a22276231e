//! campaign.toml: the campaign's manifest (name, reference length, coefficients, run plan).
//! Parsed into a plan first; the CSVs are read afterwards, so a bad manifest is reported before
//! any data file is opened.

use super::{CampaignError, ConditionValue, RunKind};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The only format string campaign/1 accepts.
pub const FORMAT: &str = "campaign/1";

/// A run as campaign.toml plans it (no samples yet).
#[derive(Debug, Clone)]
pub(crate) struct RunPlan {
    pub id: String,
    pub file: PathBuf,
    pub kind: RunKind,
    pub airspeed_m_s: Option<f64>,
    pub mean_deg: Option<f64>,
    pub amplitude_deg: Option<f64>,
    pub frequency_hz: Option<f64>,
    pub conditions: BTreeMap<String, ConditionValue>,
    /// Key prefix for messages: `runs[3]` (id `osc_1`).
    pub key: String,
}

/// The manifest, validated.
#[derive(Debug, Clone)]
pub(crate) struct Manifest {
    pub name: String,
    pub description: Option<String>,
    pub reference_length_m: f64,
    pub coefficients: Vec<String>,
    pub runs: Vec<RunPlan>,
    /// `aircraft`: the campaign's free runs are flight records of this aircraft.
    pub aircraft: Option<String>,
}

/// Column names the format reserves; a coefficient may not use one of them.
pub(crate) const RESERVED: [&str; 4] = ["t_s", "alpha_deg", "q_deg_s", "airspeed_m_s"];

struct Ctx<'a> {
    file: &'a Path,
}

impl Ctx<'_> {
    fn err(&self, key: impl Into<String>, message: impl Into<String>) -> CampaignError {
        CampaignError::Key {
            file: self.file.to_path_buf(),
            key: key.into(),
            message: message.into(),
        }
    }

    fn string(
        &self,
        t: &toml::Table,
        prefix: &str,
        k: &str,
    ) -> Result<Option<String>, CampaignError> {
        match t.get(k) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(v) => Err(self.err(
                join(prefix, k),
                format!("must be a string, found {}", v.type_str()),
            )),
        }
    }

    fn req_string(&self, t: &toml::Table, prefix: &str, k: &str) -> Result<String, CampaignError> {
        self.string(t, prefix, k)?
            .ok_or_else(|| self.err(join(prefix, k), "required key is missing"))
    }

    /// A finite number (TOML integer or float).
    fn number(&self, t: &toml::Table, prefix: &str, k: &str) -> Result<Option<f64>, CampaignError> {
        let v = match t.get(k) {
            None => return Ok(None),
            Some(toml::Value::Float(x)) => *x,
            Some(toml::Value::Integer(i)) => *i as f64,
            Some(v) => {
                return Err(self.err(
                    join(prefix, k),
                    format!("must be a number, found {}", v.type_str()),
                ))
            }
        };
        if !v.is_finite() {
            return Err(self.err(join(prefix, k), format!("non-finite number {v}")));
        }
        Ok(Some(v))
    }

    fn positive(
        &self,
        t: &toml::Table,
        prefix: &str,
        k: &str,
    ) -> Result<Option<f64>, CampaignError> {
        let v = self.number(t, prefix, k)?;
        if let Some(x) = v {
            if x <= 0.0 {
                return Err(self.err(join(prefix, k), format!("must be > 0, found {x}")));
            }
        }
        Ok(v)
    }
}

fn join(prefix: &str, k: &str) -> String {
    if prefix.is_empty() {
        k.to_string()
    } else {
        format!("{prefix}.{k}")
    }
}

/// Parses and validates campaign.toml (text already read from `file`).
pub(crate) fn parse_manifest(file: &Path, text: &str) -> Result<Manifest, CampaignError> {
    let table: toml::Table =
        text.parse()
            .map_err(|e: toml::de::Error| CampaignError::TomlSyntax {
                file: file.to_path_buf(),
                message: e.to_string().trim_end().to_string(),
            })?;
    let c = Ctx { file };
    let format = c.req_string(&table, "", "format")?;
    if format != FORMAT {
        return Err(c.err(
            "format",
            format!("unknown format {format:?}, expected {FORMAT:?}"),
        ));
    }
    let name = c.req_string(&table, "", "name")?;
    let description = c.string(&table, "", "description")?;
    let aircraft = c.string(&table, "", "aircraft")?;
    if aircraft.as_deref() == Some("") {
        return Err(c.err("aircraft", "is empty"));
    }
    let reference_length_m = c
        .positive(&table, "", "reference_length_m")?
        .ok_or_else(|| c.err("reference_length_m", "required key is missing"))?;
    let coefficients = match table.get("coefficients") {
        None => return Err(c.err("coefficients", "required key is missing")),
        Some(toml::Value::Array(a)) => {
            let mut out = Vec::new();
            for (i, v) in a.iter().enumerate() {
                let key = format!("coefficients[{i}]");
                let s = match v {
                    toml::Value::String(s) => s.clone(),
                    v => {
                        return Err(c.err(key, format!("must be a string, found {}", v.type_str())))
                    }
                };
                if !valid_column_name(&s) {
                    return Err(c.err(key, format!("{s:?} is not a valid column name")));
                }
                if RESERVED.contains(&s.as_str()) || s == "beta_deg" || s.ends_with("_deg") {
                    return Err(c.err(
                        key,
                        format!("{s:?} is a reserved column name, not a coefficient"),
                    ));
                }
                if out.contains(&s) {
                    return Err(c.err(key, format!("coefficient {s:?} listed twice")));
                }
                out.push(s);
            }
            if out.is_empty() {
                return Err(c.err("coefficients", "must name at least one coefficient"));
            }
            out
        }
        Some(v) => {
            return Err(c.err(
                "coefficients",
                format!("must be an array of strings, found {}", v.type_str()),
            ))
        }
    };
    let runs_v = match table.get("runs") {
        None => {
            return Err(c.err(
                "runs",
                "required key is missing: the campaign has no [[runs]]",
            ))
        }
        Some(toml::Value::Array(a)) => a,
        Some(v) => {
            return Err(c.err(
                "runs",
                format!(
                    "must be an array of tables ([[runs]]), found {}",
                    v.type_str()
                ),
            ))
        }
    };
    if runs_v.is_empty() {
        return Err(c.err("runs", "the campaign has no runs"));
    }
    let mut ids = BTreeSet::new();
    let mut runs = Vec::with_capacity(runs_v.len());
    for (i, rv) in runs_v.iter().enumerate() {
        let base = format!("runs[{i}]");
        let rt = match rv {
            toml::Value::Table(t) => t,
            v => return Err(c.err(base, format!("must be a table, found {}", v.type_str()))),
        };
        let id = c.req_string(rt, &base, "id")?;
        if id.is_empty() {
            return Err(c.err(join(&base, "id"), "run id is empty"));
        }
        let key = format!("runs[{i}] (id {id:?})");
        if !ids.insert(id.clone()) {
            return Err(c.err(join(&base, "id"), format!("duplicate run id {id:?}")));
        }
        let file_s = c.req_string(rt, &key, "file")?;
        let kind_s = c.req_string(rt, &key, "kind")?;
        let kind = match kind_s.as_str() {
            "static" => RunKind::Static,
            "sweep" => RunKind::Sweep,
            "oscillation" => RunKind::Oscillation,
            "free" => RunKind::Free,
            other => {
                return Err(c.err(
                    join(&key, "kind"),
                    format!("unknown kind {other:?}, expected static, sweep, oscillation or free"),
                ))
            }
        };
        let airspeed_m_s = c.positive(rt, &key, "airspeed_m_s")?;
        let mean_deg = c.number(rt, &key, "mean_deg")?;
        let amplitude_deg = c.number(rt, &key, "amplitude_deg")?;
        let frequency_hz = c.positive(rt, &key, "frequency_hz")?;
        let mut conditions = BTreeMap::new();
        match rt.get("conditions") {
            None => {}
            Some(toml::Value::Table(ct)) => {
                for (ck, cv) in ct {
                    let k = format!("{key}.conditions.{ck}");
                    let v = match cv {
                        toml::Value::String(s) => ConditionValue::Text(s.clone()),
                        toml::Value::Integer(n) => ConditionValue::Number(*n as f64),
                        toml::Value::Float(x) if x.is_finite() => ConditionValue::Number(*x),
                        toml::Value::Float(x) => {
                            return Err(c.err(k, format!("non-finite number {x}")))
                        }
                        v => {
                            return Err(c.err(
                                k,
                                format!("must be a string or a number, found {}", v.type_str()),
                            ))
                        }
                    };
                    conditions.insert(ck.clone(), v);
                }
            }
            Some(v) => {
                return Err(c.err(
                    join(&key, "conditions"),
                    format!("must be a table, found {}", v.type_str()),
                ))
            }
        }
        runs.push(RunPlan {
            id,
            file: PathBuf::from(file_s),
            kind,
            airspeed_m_s,
            mean_deg,
            amplitude_deg,
            frequency_hz,
            conditions,
            key,
        });
    }
    Ok(Manifest {
        name,
        description,
        reference_length_m,
        coefficients,
        runs,
        aircraft,
    })
}

/// A column name: non-empty, ASCII letters, digits and `_`, not starting with a digit.
/// (The writer relies on this: names need no quoting in CSV or TOML.)
pub(crate) fn valid_column_name(s: &str) -> bool {
    let mut chars = s.chars();
    match chars.next() {
        Some(ch) if ch.is_ascii_alphabetic() || ch == '_' => {}
        _ => return false,
    }
    chars.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

//! `write_campaign`: a [`Campaign`] to a folder in campaign/1, all or nothing.
//!
//! Everything is written into a fresh temporary folder beside the target, which is renamed onto
//! the target at the end; a failure leaves no half-written campaign behind. Numbers are written
//! in Rust's shortest round-trip form, so reading the folder back gives the same bits.

use super::manifest::{valid_column_name, FORMAT};
use super::{Campaign, CampaignError, ConditionValue, Run};
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Component, Path};

/// Writes `campaign` into folder `dir`, which must not exist or be empty.
pub fn write_campaign(campaign: &Campaign, dir: &Path) -> Result<(), CampaignError> {
    write_campaign_with(campaign, dir, &[])
}

/// As [`write_campaign`], plus extra files (name relative to `dir`, bytes) written in the same
/// all-or-nothing step (the generator's `truth.json`).
pub fn write_campaign_with(
    campaign: &Campaign,
    dir: &Path,
    extra_files: &[(&str, &[u8])],
) -> Result<(), CampaignError> {
    write_impl(campaign, None, dir, extra_files)
}

/// A flight-record campaign: as [`write_campaign_with`], with `aircraft = "<aircraft>"` in
/// campaign.toml (`generic_fighter`, or the name of an aircraft file passed in `extra_files`).
/// Runs that carry [`super::FlightChannels`] are written with every flight-record column and
/// need no coefficient columns.
pub fn write_flight_campaign(
    campaign: &Campaign,
    aircraft: &str,
    dir: &Path,
    extra_files: &[(&str, &[u8])],
) -> Result<(), CampaignError> {
    if aircraft.is_empty() {
        return Err(CampaignError::Write {
            file: dir.to_path_buf(),
            message: "the aircraft name is empty".into(),
        });
    }
    write_impl(campaign, Some(aircraft), dir, extra_files)
}

fn write_impl(
    campaign: &Campaign,
    aircraft: Option<&str>,
    dir: &Path,
    extra_files: &[(&str, &[u8])],
) -> Result<(), CampaignError> {
    validate(campaign, dir)?;
    if dir.exists() {
        let empty = std::fs::read_dir(dir)
            .map_err(|e| io(dir, "cannot list", e))?
            .next()
            .is_none();
        if !empty {
            return Err(CampaignError::Write {
                file: dir.to_path_buf(),
                message: "the target folder exists and is not empty; nothing written".into(),
            });
        }
    }
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => Path::new(".").to_path_buf(),
    };
    std::fs::create_dir_all(&parent).map_err(|e| io(&parent, "cannot create", e))?;
    let tmp = tempfile::Builder::new()
        .prefix(".hialpha-campaign-")
        .tempdir_in(&parent)
        .map_err(|e| io(&parent, "cannot create a temporary folder in", e))?;
    let put = |rel: &Path, bytes: &[u8]| -> Result<(), CampaignError> {
        let p = tmp.path().join(rel);
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).map_err(|e| io(d, "cannot create", e))?;
        }
        std::fs::write(&p, bytes).map_err(|e| io(&p, "cannot write", e))
    };
    put(
        Path::new("campaign.toml"),
        manifest_text(campaign, aircraft).as_bytes(),
    )?;
    for run in &campaign.runs {
        let text = csv_text(campaign, run).map_err(|e| CampaignError::Write {
            file: dir.join(&run.file),
            message: format!("cannot format the CSV: {e}"),
        })?;
        put(&run.file, &text)?;
    }
    for (name, bytes) in extra_files {
        put(Path::new(name), bytes)?;
    }
    if dir.exists() {
        std::fs::remove_dir(dir).map_err(|e| io(dir, "cannot replace the empty folder", e))?;
    }
    let tmp_path = tmp.keep();
    std::fs::rename(&tmp_path, dir).map_err(|e| {
        let _ = std::fs::remove_dir_all(&tmp_path);
        io(dir, "cannot move the written campaign into place", e)
    })?;
    Ok(())
}

fn io(p: &Path, what: &str, source: std::io::Error) -> CampaignError {
    CampaignError::Io {
        file: p.to_path_buf(),
        what: what.into(),
        source,
    }
}

/// What the reader would reject is not written either.
fn validate(c: &Campaign, dir: &Path) -> Result<(), CampaignError> {
    let bad = |m: String| CampaignError::Write {
        file: dir.to_path_buf(),
        message: m,
    };
    if !(c.reference_length_m.is_finite() && c.reference_length_m > 0.0) {
        return Err(bad(format!(
            "reference_length_m = {} is not > 0",
            c.reference_length_m
        )));
    }
    if c.coefficients.is_empty() || c.runs.is_empty() {
        return Err(bad(
            "a campaign needs at least one coefficient and one run".into()
        ));
    }
    let mut ids = BTreeSet::new();
    let mut files = BTreeSet::new();
    for r in &c.runs {
        if r.id.is_empty() || !ids.insert(r.id.as_str()) {
            return Err(bad(format!("run id {:?} is empty or not unique", r.id)));
        }
        let relative = r
            .file
            .components()
            .all(|k| matches!(k, Component::Normal(_)));
        if !relative || r.file.as_os_str().is_empty() || r.file == Path::new("campaign.toml") {
            return Err(bad(format!(
                "run {:?}: file {:?} must be a plain relative path",
                r.id, r.file
            )));
        }
        if !files.insert(r.file.clone()) {
            return Err(bad(format!(
                "run {:?}: file {:?} is used twice",
                r.id, r.file
            )));
        }
        let n = r.data.len();
        if n == 0 {
            return Err(bad(format!("run {:?} has no samples", r.id)));
        }
        let d = &r.data;
        let mut lens = vec![
            ("q_deg_s", d.q_deg_s.len()),
            ("airspeed_m_s", d.airspeed_m_s.len()),
        ];
        if let Some(t) = &d.t_s {
            lens.push(("t_s", t.len()));
            if t.windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            {
                return Err(bad(format!("run {:?}: t_s does not increase", r.id)));
            }
        } else if r.kind != super::RunKind::Static {
            return Err(bad(format!(
                "run {:?}: a {} run needs t_s",
                r.id,
                r.kind.as_str()
            )));
        }
        for k in &c.coefficients {
            match d.coefficients.get(k) {
                Some(v) => lens.push(("coefficient", v.len())),
                None if d.flight.is_some() => {}
                None => return Err(bad(format!("run {:?} lacks coefficient {k:?}", r.id))),
            }
        }
        if let Some(f) = &d.flight {
            for (name, v) in flight_columns(f) {
                lens.push((name, v.len()));
            }
            if d.beta_deg.is_none() || !d.q_measured || d.t_s.is_none() {
                return Err(bad(format!(
                    "run {:?}: a flight record needs t_s, beta_deg and a measured q_deg_s",
                    r.id
                )));
            }
        }
        for (name, v) in d.controls_deg.iter().chain(d.extra.iter()) {
            if !valid_column_name(name) {
                return Err(bad(format!(
                    "run {:?}: column name {name:?} cannot be written",
                    r.id
                )));
            }
            lens.push(("column", v.len()));
        }
        for (name, v) in &d.extra_text {
            // Commas and quotes are quoted; a line break would make a row span lines.
            if !valid_column_name(name) || v.iter().any(|s| s.contains(['\n', '\r'])) {
                return Err(bad(format!(
                    "run {:?}: text column {name:?} cannot be written",
                    r.id
                )));
            }
            lens.push(("column", v.len()));
        }
        if let Some((what, l)) = lens.iter().find(|(_, l)| *l != n) {
            return Err(bad(format!(
                "run {:?}: {what} has {l} samples, alpha_deg has {n}",
                r.id
            )));
        }
    }
    Ok(())
}

fn tstr(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

fn tnum(x: f64) -> String {
    toml::Value::Float(x).to_string()
}

/// The flight-record columns of `f` in the order they are written.
fn flight_columns(f: &super::FlightChannels) -> Vec<(&'static str, &[f64])> {
    let mut v: Vec<(&'static str, &[f64])> = vec![
        ("p_deg_s", &f.p_deg_s),
        ("r_deg_s", &f.r_deg_s),
        ("ax_m_s2", &f.ax_m_s2),
        ("ay_m_s2", &f.ay_m_s2),
        ("az_m_s2", &f.az_m_s2),
        ("phi_deg", &f.phi_deg),
        ("theta_deg", &f.theta_deg),
        ("psi_deg", &f.psi_deg),
        ("altitude_m", &f.altitude_m),
        ("throttle", &f.throttle),
    ];
    if let Some(m) = &f.mass_kg {
        v.push(("mass_kg", m));
    }
    if let Some(t) = &f.thrust_n {
        v.push(("thrust_n", t));
    }
    v
}

/// campaign.toml, keys in the order the format documents them.
fn manifest_text(c: &Campaign, aircraft: Option<&str>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "format = {}", tstr(FORMAT));
    let _ = writeln!(s, "name = {}", tstr(&c.name));
    if let Some(d) = &c.description {
        let _ = writeln!(s, "description = {}", tstr(d));
    }
    if let Some(a) = aircraft {
        let _ = writeln!(s, "aircraft = {}", tstr(a));
    }
    let _ = writeln!(s, "reference_length_m = {}", tnum(c.reference_length_m));
    let coefs: Vec<String> = c.coefficients.iter().map(|k| tstr(k)).collect();
    let _ = writeln!(s, "coefficients = [{}]", coefs.join(", "));
    for r in &c.runs {
        let _ = writeln!(s, "\n[[runs]]");
        let _ = writeln!(s, "id = {}", tstr(&r.id));
        let _ = writeln!(
            s,
            "file = {}",
            tstr(&r.file.to_string_lossy().replace('\\', "/"))
        );
        let _ = writeln!(s, "kind = {}", tstr(r.kind.as_str()));
        for (k, v) in [
            ("airspeed_m_s", r.airspeed_m_s),
            ("mean_deg", r.mean_deg),
            ("amplitude_deg", r.amplitude_deg),
            ("frequency_hz", r.frequency_hz),
        ] {
            if let Some(x) = v {
                let _ = writeln!(s, "{k} = {}", tnum(x));
            }
        }
        if !r.conditions.is_empty() {
            let _ = writeln!(s, "[runs.conditions]");
            for (k, v) in &r.conditions {
                let key = if valid_column_name(k) {
                    k.clone()
                } else {
                    tstr(k)
                };
                let val = match v {
                    ConditionValue::Number(x) => tnum(*x),
                    ConditionValue::Text(t) => tstr(t),
                };
                let _ = writeln!(s, "{key} = {val}");
            }
        }
    }
    s
}

/// One run's CSV. `q_deg_s` is written only when it was measured; `airspeed_m_s` only when
/// the run has no constant nominal airspeed that reproduces it.
pub(crate) fn csv_text(c: &Campaign, r: &Run) -> Result<Vec<u8>, ::csv::Error> {
    let d = &r.data;
    let mut cols: Vec<(&str, &[f64])> = Vec::new();
    if let Some(t) = &d.t_s {
        cols.push(("t_s", t));
    }
    cols.push(("alpha_deg", &d.alpha_deg));
    if d.q_measured {
        cols.push(("q_deg_s", &d.q_deg_s));
    }
    let constant = r
        .airspeed_m_s
        .is_some_and(|v| d.airspeed_m_s.iter().all(|&x| x.to_bits() == v.to_bits()));
    if !constant {
        cols.push(("airspeed_m_s", &d.airspeed_m_s));
    }
    if let Some(b) = &d.beta_deg {
        cols.push(("beta_deg", b));
    }
    for (k, v) in &d.controls_deg {
        cols.push((k, v));
    }
    for k in &c.coefficients {
        if let Some(v) = d.coefficients.get(k) {
            cols.push((k, v));
        }
    }
    if let Some(f) = &d.flight {
        cols.extend(flight_columns(f));
    }
    for (k, v) in &d.extra {
        cols.push((k, v));
    }
    // The csv crate's writer quotes a text field that holds a comma or a quote; numbers and
    // column names never need it, so their bytes are exactly the Display form.
    let mut w = ::csv::WriterBuilder::new()
        .terminator(::csv::Terminator::Any(b'\n'))
        .quote_style(::csv::QuoteStyle::Necessary)
        .from_writer(Vec::with_capacity(
            d.len() * 12 * (cols.len() + d.extra_text.len()),
        ));
    let header = cols
        .iter()
        .map(|(k, _)| *k)
        .chain(d.extra_text.keys().map(String::as_str));
    w.write_record(header)?;
    let mut num = String::new();
    for i in 0..d.len() {
        for (_, v) in &cols {
            num.clear();
            let _ = write!(num, "{}", v[i]);
            w.write_field(&num)?;
        }
        for v in d.extra_text.values() {
            w.write_field(&v[i])?;
        }
        w.write_record(None::<&[u8]>)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

//! One run's CSV file (campaign/1): comma-separated, one header row, `#` comment lines allowed
//! before the header. Empty lines (only whitespace) are skipped anywhere; every other row must
//! have exactly as many fields as the header. Fields are trimmed of surrounding whitespace.
//! What a spreadsheet export adds is accepted: RFC 4180 quoting (a quoted field may hold
//! commas, doubled quotes and line breaks), a UTF-8 byte order mark, CRLF line ends.
//!
//! Columns the format names (`t_s`, `alpha_deg`, `q_deg_s`, `airspeed_m_s`, `beta_deg`,
//! `<name>_deg` controls and the campaign's coefficients) must hold finite numbers in every row.
//! Other columns are kept: as numbers (non-numeric fields become NaN) in `RunData::extra` when
//! at least one field parses, else as text in `RunData::extra_text`.

use super::manifest::RunPlan;
use super::{CampaignError, FlightChannels, RunData, RunKind};
use std::path::Path;

/// The flight-record columns beside the air data, `q_deg_s` and the controls.
pub(crate) const FLIGHT_COLUMNS: [&str; 12] = [
    "p_deg_s",
    "r_deg_s",
    "ax_m_s2",
    "ay_m_s2",
    "az_m_s2",
    "phi_deg",
    "theta_deg",
    "psi_deg",
    "altitude_m",
    "throttle",
    "mass_kg",
    "thrust_n",
];

/// What a flight record must carry beyond a tunnel run (set for `free` runs of a campaign that
/// names an aircraft).
#[derive(Debug, Clone)]
pub(crate) struct FlightNeeds {
    /// Control columns of the aircraft.
    pub controls: Vec<String>,
    /// The aircraft takes its thrust from the record's `thrust_n`.
    pub thrust_column: bool,
    /// Coefficient columns are required (the analyses that fit them) or optional (the flight
    /// reader: they are what the reconstruction derives).
    pub require_coefficients: bool,
}

/// Largest |body rate| (deg/s) a flight record may carry: ten turns a second.
pub const MAX_RATE_DEG_S: f64 = 3600.0;
/// Largest |specific force| (m/s^2) an accelerometer channel may carry: 100 g.
pub const MAX_SPECIFIC_FORCE_M_S2: f64 = 1000.0;
/// Pressure-altitude range of a flight record (m).
pub const ALTITUDE_RANGE_M: [f64; 2] = [-1000.0, 30000.0];

/// What a column is, for the reader.
#[derive(Debug, Clone, PartialEq)]
enum Role {
    Time,
    Alpha,
    Q,
    Airspeed,
    Beta,
    Control(String),
    Coefficient(String),
    /// A flight-record channel (index into [`FLIGHT_COLUMNS`]).
    Flight(usize),
    /// t_s of a static run: ignored by the format, kept as an extra column.
    Extra(String),
}

/// Parses the CSV text of one run (already read from `file`).
pub(crate) fn parse_run_csv(
    file: &Path,
    text: &str,
    plan: &RunPlan,
    coefficients: &[String],
    flight: Option<&FlightNeeds>,
) -> Result<RunData, CampaignError> {
    let line_err = |line: usize, message: String| CampaignError::Line {
        file: file.to_path_buf(),
        line,
        message,
    };
    // Spreadsheet exports may start with a UTF-8 byte order mark.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // Header: the first line that is neither a comment nor empty. The lines before it are
    // skipped here rather than by the CSV parser, because `#` starts a comment only there.
    let mut offset = 0;
    let mut header_line = 1;
    loop {
        if offset >= text.len() {
            return Err(line_err(
                1,
                "no header row (the file is empty or only comments)".into(),
            ));
        }
        let end = text[offset..]
            .find('\n')
            .map_or(text.len(), |i| offset + i + 1);
        let l = text[offset..end].trim();
        if !(l.is_empty() || l.starts_with('#')) {
            break;
        }
        offset = end;
        header_line += 1;
    }
    let mut rows = Rows::new(file, &text[offset..], header_line);
    let header = match rows.next_row()? {
        Some((_, raw)) => raw,
        None => return Err(line_err(header_line, "no header row".into())),
    };
    if let Some((j, m)) = rows.quoting_error(header) {
        return Err(line_err(
            header_line,
            format!("header field {}: {m}", j + 1),
        ));
    }
    let names: Vec<String> = rows.record.iter().map(|f| f.trim().to_string()).collect();
    let mut roles = Vec::with_capacity(names.len());
    for (i, n) in names.iter().enumerate() {
        if n.is_empty() {
            return Err(line_err(
                header_line,
                format!("header field {} is empty", i + 1),
            ));
        }
        if names[..i].contains(n) {
            return Err(line_err(
                header_line,
                format!("column `{n}` appears twice in the header"),
            ));
        }
        let role = match n.as_str() {
            "t_s" if plan.kind == RunKind::Static => Role::Extra(n.clone()),
            "t_s" => Role::Time,
            "alpha_deg" => Role::Alpha,
            "q_deg_s" => Role::Q,
            "airspeed_m_s" => Role::Airspeed,
            "beta_deg" => Role::Beta,
            c if flight.is_some() && FLIGHT_COLUMNS.contains(&c) => {
                Role::Flight(FLIGHT_COLUMNS.iter().position(|k| *k == c).unwrap_or(0))
            }
            c if coefficients.iter().any(|k| k == c) => Role::Coefficient(n.clone()),
            c if c.ends_with("_deg") && c.len() > 4 => Role::Control(n.clone()),
            _ => Role::Extra(n.clone()),
        };
        roles.push(role);
    }
    let missing = |what: &str| {
        line_err(
            header_line,
            format!("required column `{what}` is missing from the header"),
        )
    };
    if !roles.contains(&Role::Alpha) {
        return Err(missing("alpha_deg"));
    }
    if plan.kind != RunKind::Static && !roles.contains(&Role::Time) {
        return Err(missing("t_s"));
    }
    let coefficients_required = flight.is_none_or(|f| f.require_coefficients);
    for c in coefficients {
        if coefficients_required && !roles.contains(&Role::Coefficient(c.clone())) {
            return Err(match flight {
                None => missing(c),
                Some(_) => line_err(
                    header_line,
                    format!(
                        "required column `{c}` is missing from the header: this is a flight \
                         record; `hialpha reconstruct` derives its coefficients"
                    ),
                ),
            });
        }
    }
    if let Some(f) = flight {
        let mut need: Vec<&str> = vec!["airspeed_m_s", "beta_deg", "q_deg_s"];
        need.extend(FLIGHT_COLUMNS[..10].iter().copied());
        need.extend(f.controls.iter().map(String::as_str));
        if f.thrust_column {
            need.push("thrust_n");
        }
        for n in need {
            if !names.iter().any(|h| h == n) {
                return Err(line_err(
                    header_line,
                    format!("required column `{n}` of a flight record is missing from the header"),
                ));
            }
        }
    }
    let has_airspeed_col = roles.contains(&Role::Airspeed);
    if !has_airspeed_col && plan.airspeed_m_s.is_none() {
        return Err(CampaignError::Key {
            file: file.with_file_name("campaign.toml"),
            key: format!("{}.airspeed_m_s", plan.key),
            message: format!(
                "required key is missing (and {} has no airspeed_m_s column)",
                file.display()
            ),
        });
    }

    // Columns as raw strings first, then each converted by its role.
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut text_cols: Vec<Vec<String>> = vec![Vec::new(); names.len()];
    let mut line_nos: Vec<usize> = Vec::new();
    while let Some((line_no, raw)) = rows.next_row()? {
        if rows.record.len() == 1 && raw.trim().is_empty() {
            continue;
        }
        if let Some((j, m)) = rows.quoting_error(raw) {
            return Err(match names.get(j) {
                Some(name) => CampaignError::Field {
                    file: file.to_path_buf(),
                    line: line_no,
                    column: name.clone(),
                    column_index: j + 1,
                    message: m.into(),
                },
                None => line_err(line_no, format!("field {}: {m}", j + 1)),
            });
        }
        if rows.record.len() != names.len() {
            return Err(CampaignError::FieldCount {
                file: file.to_path_buf(),
                line: line_no,
                found: rows.record.len(),
                expected: names.len(),
            });
        }
        for (j, f) in rows.record.iter().map(str::trim).enumerate() {
            let strict = !matches!(roles[j], Role::Extra(_));
            if strict {
                let v = parse_number(f)
                    .and_then(|v| physical(&roles[j], v))
                    .map_err(|m| CampaignError::Field {
                        file: file.to_path_buf(),
                        line: line_no,
                        column: names[j].clone(),
                        column_index: j + 1,
                        message: m,
                    })?;
                cols[j].push(v);
            } else {
                cols[j].push(f.parse::<f64>().unwrap_or(f64::NAN));
                text_cols[j].push(f.to_string());
            }
        }
        line_nos.push(line_no);
    }
    if line_nos.is_empty() {
        return Err(line_err(
            header_line,
            "no data rows after the header".into(),
        ));
    }

    let mut d = RunData::default();
    for (j, role) in roles.iter().enumerate() {
        let col = std::mem::take(&mut cols[j]);
        match role {
            Role::Time => d.t_s = Some(col),
            Role::Alpha => d.alpha_deg = col,
            Role::Q => {
                d.q_deg_s = col;
                d.q_measured = true;
            }
            Role::Airspeed => d.airspeed_m_s = col,
            Role::Beta => d.beta_deg = Some(col),
            Role::Control(n) => {
                d.controls_deg.insert(n.clone(), col);
            }
            Role::Coefficient(n) => {
                d.coefficients.insert(n.clone(), col);
            }
            Role::Flight(k) => {
                let ch = d.flight.get_or_insert_with(FlightChannels::default);
                match *k {
                    0 => ch.p_deg_s = col,
                    1 => ch.r_deg_s = col,
                    2 => ch.ax_m_s2 = col,
                    3 => ch.ay_m_s2 = col,
                    4 => ch.az_m_s2 = col,
                    5 => ch.phi_deg = col,
                    6 => ch.theta_deg = col,
                    7 => ch.psi_deg = col,
                    8 => ch.altitude_m = col,
                    9 => ch.throttle = col,
                    10 => ch.mass_kg = Some(col),
                    _ => ch.thrust_n = Some(col),
                }
            }
            Role::Extra(n) => {
                if text_cols[j].iter().any(|s| s.parse::<f64>().is_ok()) {
                    d.extra.insert(n.clone(), col);
                } else {
                    d.extra_text
                        .insert(n.clone(), std::mem::take(&mut text_cols[j]));
                }
            }
        }
    }
    if let Some(t) = &d.t_s {
        let tcol = roles.iter().position(|r| *r == Role::Time).unwrap_or(0);
        for i in 1..t.len() {
            if t[i] <= t[i - 1] {
                return Err(CampaignError::Field {
                    file: file.to_path_buf(),
                    line: line_nos[i],
                    column: "t_s".into(),
                    column_index: tcol + 1,
                    message: format!(
                        "time does not increase: {} after {} (line {})",
                        t[i],
                        t[i - 1],
                        line_nos[i - 1]
                    ),
                });
            }
        }
    }
    if flight.is_some() {
        let qcol = roles.iter().position(|r| *r == Role::Q).unwrap_or(0);
        if let Some(i) = d.q_deg_s.iter().position(|q| q.abs() > MAX_RATE_DEG_S) {
            return Err(CampaignError::Field {
                file: file.to_path_buf(),
                line: line_nos[i],
                column: "q_deg_s".into(),
                column_index: qcol + 1,
                message: format!(
                    "{} deg/s is beyond any body rate of a flight record (|rate| <= {MAX_RATE_DEG_S})",
                    d.q_deg_s[i]
                ),
            });
        }
    }
    if !has_airspeed_col {
        d.airspeed_m_s = vec![plan.airspeed_m_s.unwrap_or(f64::NAN); line_nos.len()];
    }
    if !d.q_measured {
        d.q_deg_s = match &d.t_s {
            Some(t) => derivative(t, &d.alpha_deg),
            None => vec![0.0; line_nos.len()],
        };
    }
    Ok(d)
}

/// The records of a run file from its header line on, through the `csv` crate: RFC 4180
/// quoting, LF or CRLF line ends. The parser is flexible and does not trim: the caller checks
/// field counts, so that a ragged row is reported with its line, and trims with `str::trim`
/// (Unicode whitespace, where the crate's trim is ASCII only).
struct Rows<'a> {
    file: &'a Path,
    body: &'a str,
    /// Line of the file where `body` starts.
    first_line: usize,
    /// Whether `body` holds a quote at all: most files do not, and skip the quoting check.
    quoted: bool,
    reader: ::csv::Reader<&'a [u8]>,
    record: ::csv::StringRecord,
}

impl<'a> Rows<'a> {
    fn new(file: &'a Path, body: &'a str, first_line: usize) -> Self {
        let reader = ::csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            // '\n' alone ends a record, so that line numbers count '\n' as the file's lines;
            // the '\r' of a CRLF is whitespace that trimming removes.
            .terminator(::csv::Terminator::Any(b'\n'))
            .from_reader(body.as_bytes());
        Rows {
            file,
            body,
            first_line,
            quoted: body.contains('"'),
            reader,
            record: ::csv::StringRecord::new(),
        }
    }

    /// The next record (into `self.record`): its line in the file and its raw text.
    fn next_row(&mut self) -> Result<Option<(usize, &'a str)>, CampaignError> {
        let start = self.reader.position().clone();
        let more = self
            .reader
            .read_record(&mut self.record)
            .map_err(|e| CampaignError::Line {
                file: self.file.to_path_buf(),
                line: self.first_line + start.line() as usize - 1,
                message: format!("cannot parse the CSV: {e}"),
            })?;
        if !more {
            return Ok(None);
        }
        // The parser skips empty lines before a record without counting them in the
        // record's position: count them here.
        let mut at = start.byte() as usize;
        let mut line = start.line() as usize;
        while self.body.as_bytes().get(at) == Some(&b'\n') {
            at += 1;
            line += 1;
        }
        // Both ends follow a '\n' or are the ends of the text, so they are char boundaries.
        let end = (self.reader.position().byte() as usize).clamp(at, self.body.len());
        let raw = self.body.get(at..end).unwrap_or_default();
        Ok(Some((self.first_line + line - 1, raw)))
    }

    /// Malformed quoting in the raw record, which the parser would otherwise read silently:
    /// text after a closing quote (`"1"2` would read as 12) or a quote never closed (it would
    /// take in the rest of the file). Returns the 0-based field and the problem.
    fn quoting_error(&self, raw: &str) -> Option<(usize, &'static str)> {
        if !self.quoted {
            return None;
        }
        let raw = raw.as_bytes();
        let mut field = 0;
        let mut i = 0;
        loop {
            if raw.get(i) == Some(&b'"') {
                i += 1;
                loop {
                    let Some(q) = raw[i..].iter().position(|&b| b == b'"') else {
                        return Some((field, "the quoted field is not closed"));
                    };
                    i += q + 1;
                    if raw.get(i) != Some(&b'"') {
                        break;
                    }
                    i += 1;
                }
                while raw
                    .get(i)
                    .is_some_and(|&b| b != b'\n' && b.is_ascii_whitespace())
                {
                    i += 1;
                }
                match raw.get(i) {
                    None | Some(b'\n') => return None,
                    Some(b',') => {}
                    Some(_) => return Some((field, "text after the closing quote")),
                }
            } else {
                match raw[i..].iter().position(|&b| b == b',' || b == b'\n') {
                    Some(p) if raw[i + p] == b',' => i += p,
                    _ => return None,
                }
            }
            i += 1;
            field += 1;
        }
    }
}

/// A finite decimal or exponent-notation number; empty fields, `nan` and `inf` are rejected.
fn parse_number(f: &str) -> Result<f64, String> {
    if f.is_empty() {
        return Err("empty field".into());
    }
    match f.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("non-finite number {f:?}")),
        Err(_) => Err(format!("not a number: {f:?}")),
    }
}

/// Largest |angle| a campaign can carry (deg): one turn either way.
pub const MAX_ANGLE_DEG: f64 = 360.0;
/// Largest |coefficient|: no aerodynamic coefficient of a rigid model comes near it, while a
/// unit or scaling mistake (a force in newtons, a pressure in pascals) lands beyond it.
pub const MAX_COEFFICIENT: f64 = 1000.0;

/// `v` when it is physically possible in a column of this role (campaign-format.md, "Bad
/// input"): angles within one turn, a positive airspeed, a coefficient within +-1000.
fn physical(role: &Role, v: f64) -> Result<f64, String> {
    match role {
        Role::Alpha | Role::Beta | Role::Control(_) if v.abs() > MAX_ANGLE_DEG => Err(format!(
            "{v} deg is not a physical angle (|angle| <= {MAX_ANGLE_DEG} deg)"
        )),
        Role::Airspeed if v <= 0.0 => Err(format!("airspeed {v} m/s is not positive")),
        Role::Coefficient(_) if v.abs() > MAX_COEFFICIENT => Err(format!(
            "{v} is beyond any physical coefficient (|c| <= {MAX_COEFFICIENT})"
        )),
        Role::Flight(k) => flight_physical(FLIGHT_COLUMNS[*k], v),
        _ => Ok(v),
    }
}

/// `v` when it is possible in flight-record column `name`: attitudes within one turn, body
/// rates within [`MAX_RATE_DEG_S`], specific forces within [`MAX_SPECIFIC_FORCE_M_S2`], a
/// pressure altitude in [`ALTITUDE_RANGE_M`], a throttle in [0, 1], a positive mass, a thrust
/// that is not negative.
fn flight_physical(name: &str, v: f64) -> Result<f64, String> {
    let bad = match name {
        "phi_deg" | "theta_deg" | "psi_deg" if v.abs() > MAX_ANGLE_DEG => Some(format!(
            "{v} deg is not a physical angle (|angle| <= {MAX_ANGLE_DEG} deg)"
        )),
        "p_deg_s" | "r_deg_s" if v.abs() > MAX_RATE_DEG_S => Some(format!(
            "{v} deg/s is beyond any body rate of a flight record (|rate| <= {MAX_RATE_DEG_S})"
        )),
        "ax_m_s2" | "ay_m_s2" | "az_m_s2" if v.abs() > MAX_SPECIFIC_FORCE_M_S2 => Some(format!(
            "{v} m/s^2 is beyond any specific force of a flight (|a| <= {MAX_SPECIFIC_FORCE_M_S2} m/s^2, 100 g)"
        )),
        "altitude_m" if !(ALTITUDE_RANGE_M[0]..=ALTITUDE_RANGE_M[1]).contains(&v) => Some(format!(
            "altitude {v} m is outside [{}, {}] m",
            ALTITUDE_RANGE_M[0], ALTITUDE_RANGE_M[1]
        )),
        "throttle" if !(0.0..=1.0).contains(&v) => Some(format!("throttle {v} is outside [0, 1]")),
        "mass_kg" if v <= 0.0 => Some(format!("mass {v} kg is not positive")),
        "thrust_n" if v < 0.0 => Some(format!("thrust {v} N is negative")),
        _ => None,
    };
    bad.map_or(Ok(v), Err)
}

/// d(alpha)/dt by finite differences: the three-point formula for unequal spacing inside
/// (second-order accurate), one-sided first differences at the two ends; zero for one sample.
pub fn derivative(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = y.len();
    let mut d = vec![0.0; n];
    if n < 2 {
        return d;
    }
    d[0] = (y[1] - y[0]) / (t[1] - t[0]);
    d[n - 1] = (y[n - 1] - y[n - 2]) / (t[n - 1] - t[n - 2]);
    for i in 1..n - 1 {
        let h0 = t[i] - t[i - 1];
        let h1 = t[i + 1] - t[i];
        d[i] =
            (y[i + 1] - y[i]) * h0 / (h1 * (h0 + h1)) + (y[i] - y[i - 1]) * h1 / (h0 * (h0 + h1));
    }
    d
}

#[cfg(test)]
mod tests {
    use super::Rows;
    use std::path::Path;

    /// (line, fields) of every record of `body`, which starts on line `first`.
    fn records(body: &str, first: usize) -> Vec<(usize, Vec<String>)> {
        let mut rows = Rows::new(Path::new("r.csv"), body, first);
        let mut v = Vec::new();
        while let Some((line, _)) = rows.next_row().unwrap() {
            v.push((line, rows.record.iter().map(str::to_string).collect()));
        }
        v
    }

    #[test]
    fn records_carry_the_line_they_start_on() {
        let body = "a,b\n\n\n1,\"x\ny\"\n2,z\n";
        let r = records(body, 3);
        let lines: Vec<usize> = r.iter().map(|(l, _)| *l).collect();
        assert_eq!(lines, [3, 6, 8]);
        assert_eq!(r[1].1, ["1", "x\ny"]);
        // CRLF: the '\r' stays in the last field, for the caller's trim
        let r = records("a,b\r\n\r\n1,2\r\n", 1);
        assert_eq!(r.iter().map(|(l, _)| *l).collect::<Vec<_>>(), [1, 2, 3]);
        assert_eq!(r[2].1, ["1", "2\r"]);
    }

    #[test]
    fn malformed_quoting_is_found_in_its_field() {
        let check = |raw: &str| Rows::new(Path::new("r.csv"), raw, 1).quoting_error(raw);
        assert_eq!(check("\"a,b\",\"c\"\"d\"\n"), None);
        assert_eq!(check("1,\"2\" \r\n"), None);
        assert_eq!(check("\"a\nb\",c"), None);
        assert_eq!(check("1,\"2\"3\n").map(|e| e.0), Some(1));
        assert_eq!(
            check("1,2,\"3\n4,5,6\n"),
            Some((2, "the quoted field is not closed"))
        );
    }
}

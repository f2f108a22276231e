//! Flight records in campaign/1: the reader rejects a bad record or aircraft with the file and
//! the line and column (or the TOML key) and writes nothing; a good one is read with every
//! channel; the virtual flight test writes the same bytes for the same seed and reads back bit
//! for bit.

use hialpha_train::campaign::{
    read_campaign, read_flight_campaign, write_flight_campaign, ThrustSource, GENERIC_FIGHTER,
};
use hialpha_train::flight::generate::{generate_flight, write_flight_test, FlightEffect};
use std::collections::BTreeMap;
use std::path::Path;

const TOML: &str = r#"format = "campaign/1"
name = "flight"
aircraft = "generic_fighter"
reference_length_m = 3.745
coefficients = ["cm"]

[[runs]]
id = "doublet"
file = "data/doublet.csv"
kind = "free"
"#;

const HEADER: &str = "t_s,airspeed_m_s,alpha_deg,beta_deg,p_deg_s,q_deg_s,r_deg_s,ax_m_s2,ay_m_s2,az_m_s2,phi_deg,theta_deg,psi_deg,altitude_m,elevator_deg,aileron_deg,rudder_deg,throttle";
const ROW0: &str = "0.00,150,5.0,0.1,0.2,-0.3,0.1,1.0,0.0,-9.8,0.0,5.0,10.0,3000,-2.0,0.0,0.0,0.4";
const ROW1: &str =
    "0.01,150.1,5.1,0.1,0.3,-0.2,0.1,1.0,0.1,-9.9,0.1,5.1,10.0,3000.5,-2.1,0.0,0.0,0.4";
const ROW2: &str =
    "0.02,150.2,5.2,0.0,0.2,-0.1,0.2,1.1,0.0,-9.7,0.1,5.1,10.1,3001,-2.2,0.0,0.0,0.4";

fn csv(rows: &[&str]) -> String {
    let mut s = format!("# a flight record\n{HEADER}\n");
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    s
}

fn make(toml: &str, files: &[(&str, String)]) -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("campaign.toml"), toml).unwrap();
    std::fs::create_dir_all(d.path().join("data")).unwrap();
    for (n, t) in files {
        std::fs::write(d.path().join(n), t).unwrap();
    }
    d
}

fn listing(dir: &Path) -> Vec<(String, u64)> {
    let mut v: Vec<(String, u64)> = walk(dir);
    v.sort();
    v
}

fn walk(dir: &Path) -> Vec<(String, u64)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push((
                p.to_string_lossy().into_owned(),
                std::fs::metadata(&p).unwrap().len(),
            ));
        }
    }
    out
}

/// Reads with the flight reader, expects an error naming every needle, checks nothing was written.
fn reject(toml: &str, files: &[(&str, String)], needles: &[&str]) {
    let d = make(toml, files);
    let before = listing(d.path());
    let e = read_flight_campaign(d.path()).expect_err("bad flight record accepted");
    let msg = e.to_string();
    for n in needles {
        assert!(msg.contains(n), "message {msg:?} does not name {n:?}");
    }
    assert_eq!(before, listing(d.path()), "the reader wrote something");
}

fn with_row(i: usize, col: &str, value: &str) -> String {
    let j = HEADER.split(',').position(|h| h == col).unwrap();
    let rows = [ROW0, ROW1, ROW2];
    let mut fields: Vec<String> = rows[i].split(',').map(String::from).collect();
    fields[j] = value.into();
    let r = fields.join(",");
    let mut all: Vec<&str> = rows.to_vec();
    all[i] = &r;
    csv(&all)
}

#[test]
fn a_good_flight_record_is_read_with_every_channel() {
    let d = make(TOML, &[("data/doublet.csv", csv(&[ROW0, ROW1, ROW2]))]);
    let (c, a) = read_flight_campaign(d.path()).unwrap();
    assert_eq!(a.key, GENERIC_FIGHTER);
    assert_eq!(a.thrust, ThrustSource::Engine);
    let r = &c.runs[0].data;
    let f = r.flight.as_ref().expect("flight channels");
    assert_eq!(f.theta_deg, vec![5.0, 5.1, 5.1]);
    assert_eq!(f.az_m_s2, vec![-9.8, -9.9, -9.7]);
    assert_eq!(f.throttle, vec![0.4; 3]);
    assert_eq!(f.mass_kg, None);
    assert!(r.q_measured);
    assert_eq!(r.q_deg_s, vec![-0.3, -0.2, -0.1]);
    assert_eq!(r.controls_deg.len(), 3);
    assert!(r.coefficients.is_empty());
    // The analyses that fit coefficients need them, and say where the record is.
    let e = read_campaign(d.path()).expect_err("a record without cm was read for fitting");
    let msg = e.to_string();
    assert!(
        msg.contains("doublet.csv:2") && msg.contains("`cm`"),
        "{msg}"
    );
    assert!(msg.contains("hialpha reconstruct"), "{msg}");
}

#[test]
fn bad_flight_records_are_rejected_with_file_line_and_column() {
    let f = |s: String| vec![("data/doublet.csv", s)];
    // A missing flight column: named, on the header line.
    let no_p = csv(&[ROW0, ROW1])
        .replace("p_deg_s,", "")
        .replace(",0.2,-0.3,", ",-0.3,")
        .replace(",0.3,-0.2,", ",-0.2,");
    reject(
        TOML,
        &f(no_p),
        &["doublet.csv:2", "`p_deg_s`", "flight record"],
    );
    let no_rudder = csv(&[ROW0])
        .replace(",rudder_deg", "")
        .replace(",0.0,0.0,0.4", ",0.0,0.4");
    reject(TOML, &f(no_rudder), &["doublet.csv:2", "`rudder_deg`"]);
    // Non-finite numbers and impossible values: file, line, column.
    reject(
        TOML,
        &f(with_row(1, "theta_deg", "nan")),
        &["doublet.csv:4", "`theta_deg`", "non-finite"],
    );
    reject(
        TOML,
        &f(with_row(2, "ax_m_s2", "")),
        &["doublet.csv:5", "`ax_m_s2`", "empty"],
    );
    reject(
        TOML,
        &f(with_row(0, "throttle", "1.5")),
        &["doublet.csv:3", "`throttle`", "[0, 1]"],
    );
    reject(
        TOML,
        &f(with_row(1, "altitude_m", "-5000")),
        &["doublet.csv:4", "`altitude_m`"],
    );
    reject(
        TOML,
        &f(with_row(1, "az_m_s2", "-2000")),
        &["doublet.csv:4", "`az_m_s2`", "100 g"],
    );
    reject(
        TOML,
        &f(with_row(2, "q_deg_s", "5000")),
        &["doublet.csv:5", "`q_deg_s`", "body rate"],
    );
    reject(
        TOML,
        &f(with_row(2, "psi_deg", "400")),
        &["doublet.csv:5", "`psi_deg`", "physical angle"],
    );
    reject(
        TOML,
        &f(with_row(0, "airspeed_m_s", "0")),
        &["doublet.csv:3", "`airspeed_m_s`", "not positive"],
    );
    reject(
        TOML,
        &f(with_row(2, "t_s", "0.005")),
        &["doublet.csv:5", "`t_s`", "does not increase"],
    );
    reject(
        TOML,
        &f(csv(&[ROW0, "0.01,150"])),
        &["doublet.csv:4", "fields"],
    );
}

#[test]
fn bad_aircraft_keys_are_rejected_with_the_key() {
    let rec = || vec![("data/doublet.csv", csv(&[ROW0, ROW1]))];
    reject(
        &TOML.replace("generic_fighter", "f16.toml"),
        &rec(),
        &["campaign.toml", "key `aircraft`", "f16.toml"],
    );
    reject(
        &TOML.replace("reference_length_m = 3.745", "reference_length_m = 3.0"),
        &rec(),
        &["key `reference_length_m`", "mean chord"],
    );
    let toml = TOML
        .replace("generic_fighter", "aircraft.toml")
        .replace("3.745", "3.45");
    let aircraft = "mass_kg = 9000.0\ninertia_kg_m2 = { ixx = 12875.0, iyy = 75674.0, izz = 85552.0, ixz = 1331.0 }\nwing_area_m2 = 27.87\nspan_m = 9.144\nmean_chord_m = 3.45\ncg_x_m = 0.0\nthrust = \"column\"\n";
    let mut files = rec();
    files.push(("aircraft.toml", aircraft.to_string()));
    // thrust = "column": the record must carry thrust_n.
    reject(&toml, &files, &["doublet.csv:2", "`thrust_n`"]);
    let mut files = rec();
    files.push(("aircraft.toml", aircraft.replace("mass_kg = 9000.0\n", "")));
    reject(
        &toml,
        &files,
        &["aircraft.toml", "key `mass_kg`", "missing"],
    );
    let mut files = rec();
    files.push((
        "aircraft.toml",
        aircraft.replace("izz = 85552.0", "izz = 185552.0"),
    ));
    reject(
        &toml,
        &files,
        &["aircraft.toml", "key `inertia_kg_m2`", "rigid body"],
    );
    let mut files = rec();
    files.push((
        "aircraft.toml",
        aircraft.replace("\"column\"", "\"rocket\""),
    ));
    reject(&toml, &files, &["aircraft.toml", "key `thrust`"]);
    // With the thrust column the file aircraft is read.
    let with_thrust = csv(&[ROW0, ROW1])
        .replace("throttle\n", "throttle,thrust_n\n")
        .replace(",0.4\n", ",0.4,30000\n");
    let mut files = vec![("data/doublet.csv", with_thrust)];
    files.push(("aircraft.toml", aircraft.to_string()));
    let d = make(&toml, &files);
    let (c, a) = read_flight_campaign(d.path()).unwrap();
    assert_eq!(a.thrust, ThrustSource::Column);
    assert_eq!(a.inertia_kg_m2.ixz, 1331.0);
    let thrust = c.runs[0].data.flight.as_ref().unwrap().thrust_n.clone();
    assert_eq!(thrust, Some(vec![30000.0, 30000.0]));
    // A tunnel campaign is not a flight campaign.
    let tunnel = "format = \"campaign/1\"\nname = \"t\"\nreference_length_m = 0.3\ncoefficients = [\"cm\"]\n\n[[runs]]\nid = \"a\"\nfile = \"data/a.csv\"\nkind = \"free\"\nairspeed_m_s = 30.0\n";
    reject(
        tunnel,
        &[(
            "data/a.csv",
            "t_s,alpha_deg,cm\n0,1,0.1\n0.1,2,0.2\n".into(),
        )],
        &["key `aircraft`", "required"],
    );
}

fn bytes(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    walk(dir)
        .into_iter()
        .map(|(p, _)| {
            let rel = Path::new(&p)
                .strip_prefix(dir)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            (rel, std::fs::read(&p).unwrap())
        })
        .collect()
}

#[test]
fn the_flight_test_is_deterministic_and_reads_back_bit_for_bit() {
    let d = tempfile::tempdir().unwrap();
    let (a, b) = (d.path().join("a"), d.path().join("b"));
    write_flight_test(
        &generate_flight(5, FlightEffect::SeparationLag).unwrap(),
        &a,
    )
    .unwrap();
    write_flight_test(
        &generate_flight(5, FlightEffect::SeparationLag).unwrap(),
        &b,
    )
    .unwrap();
    let (ba, bb) = (bytes(&a), bytes(&b));
    assert_eq!(ba, bb, "the same seed gave different bytes");
    assert!(ba.contains_key("truth.json") && ba.contains_key("data/cobra.csv"));
    let other = d.path().join("c");
    write_flight_test(
        &generate_flight(6, FlightEffect::SeparationLag).unwrap(),
        &other,
    )
    .unwrap();
    assert_ne!(ba["data/cobra.csv"], bytes(&other)["data/cobra.csv"]);
    // Read back and written again: the same campaign.toml and records.
    let (c, _) = read_flight_campaign(&a).unwrap();
    let again = d.path().join("again");
    write_flight_campaign(&c, GENERIC_FIGHTER, &again, &[]).unwrap();
    let bg = bytes(&again);
    for (k, v) in &bg {
        assert_eq!(Some(v), ba.get(k), "{k} differs after a round trip");
    }
    // Written into a non-empty folder: refused, nothing changed.
    let before = listing(&a);
    assert!(write_flight_test(&generate_flight(5, FlightEffect::None).unwrap(), &a).is_err());
    assert_eq!(before, listing(&a));
}

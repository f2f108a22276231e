//! The campaign/1 reader: every rejection the format requires names where (file and line and
//! column, or key); good input is read as written; the writer round-trips bit for bit.

use hialpha_train::campaign::{
    read_campaign, write_campaign, CampaignError, ConditionValue, RunKind,
};
use std::path::Path;

const TOML_OK: &str = r#"format = "campaign/1"
name = "test"
reference_length_m = 0.25
coefficients = ["cm", "cl"]

[[runs]]
id = "st"
file = "data/st.csv"
kind = "static"
airspeed_m_s = 30.0
[runs.conditions]
config = "A"
reynolds = 1000000

[[runs]]
id = "osc"
file = "data/osc.csv"
kind = "oscillation"
airspeed_m_s = 30.0
mean_deg = 10.0
amplitude_deg = 5.0
frequency_hz = 1.0
"#;

const ST_OK: &str =
    "# a comment\n# another\nalpha_deg,cm,cl,note\n0,0.01,0.1,a\n5,0.02,0.5,b\n10,0.0,0.9,c\n";
const OSC_OK: &str = "t_s,alpha_deg,cm,cl,canard_deg,probe\n0.0,10,0.1,1.0,2,7\n0.1,12,0.2,1.1,2,7.5\n0.2,13,0.25,1.15,2,8\n0.4,14,0.3,1.2,2,x\n";

fn make(toml: &str, files: &[(&str, &str)]) -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("campaign.toml"), toml).unwrap();
    std::fs::create_dir_all(d.path().join("data")).unwrap();
    for (n, t) in files {
        std::fs::write(d.path().join(n), t).unwrap();
    }
    d
}

fn ok_files() -> Vec<(&'static str, &'static str)> {
    vec![("data/st.csv", ST_OK), ("data/osc.csv", OSC_OK)]
}

/// Reads, expects an error, returns its message after checking it names every `needle`.
fn reject(toml: &str, files: &[(&str, &str)], needles: &[&str]) -> CampaignError {
    let d = make(toml, files);
    let before = listing(d.path());
    let e = read_campaign(d.path()).expect_err("bad campaign was accepted");
    let msg = e.to_string();
    for n in needles {
        assert!(msg.contains(n), "message {msg:?} does not name {n:?}");
    }
    assert_eq!(before, listing(d.path()), "the reader wrote something");
    e
}

fn listing(p: &Path) -> Vec<String> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(p).unwrap() {
        let e = e.unwrap();
        v.push(e.file_name().to_string_lossy().into_owned());
        if e.path().is_dir() {
            v.extend(listing(&e.path()));
        }
    }
    v.sort();
    v
}

fn with_osc(osc: &str) -> Vec<(&'static str, String)> {
    vec![
        ("data/st.csv", ST_OK.to_string()),
        ("data/osc.csv", osc.to_string()),
    ]
}

fn files_ref<'a>(v: &'a [(&'static str, String)]) -> Vec<(&'static str, &'a str)> {
    v.iter().map(|(a, b)| (*a, b.as_str())).collect()
}

#[test]
fn good_campaign_is_read_as_written() {
    let d = make(TOML_OK, &ok_files());
    let c = read_campaign(d.path()).unwrap();
    assert_eq!(c.name, "test");
    assert_eq!(c.coefficients, ["cm", "cl"]);
    assert_eq!(c.runs.len(), 2);
    let st = &c.runs[0];
    assert_eq!(st.kind, RunKind::Static);
    assert_eq!(st.data.alpha_deg, [0.0, 5.0, 10.0]);
    assert_eq!(st.data.q_deg_s, [0.0; 3]);
    assert!(!st.data.q_measured);
    assert_eq!(st.data.airspeed_m_s, [30.0; 3]);
    assert_eq!(st.conditions["config"], ConditionValue::Text("A".into()));
    assert_eq!(st.conditions["reynolds"], ConditionValue::Number(1.0e6));
    assert_eq!(st.data.extra_text["note"], ["a", "b", "c"]);
    let osc = &c.runs[1];
    assert_eq!(osc.frequency_hz, Some(1.0));
    assert_eq!(osc.data.coefficients["cl"], [1.0, 1.1, 1.15, 1.2]);
    assert_eq!(osc.data.controls_deg["canard_deg"], [2.0; 4]);
    // extra numeric column kept, non-numbers as NaN
    let p = &osc.data.extra["probe"];
    assert_eq!(&p[..3], &[7.0, 7.5, 8.0]);
    assert!(p[3].is_nan());
    // q derived: one-sided ends, unequal-spacing three-point formula inside
    let q = &osc.data.q_deg_s;
    assert!((q[0] - 20.0).abs() < 1e-12);
    assert!((q[3] - 5.0).abs() < 1e-12);
    // at t=0.2: h0 = 0.1, h1 = 0.2, dy0 = 1, dy1 = 1 -> 1*0.1/(0.2*0.3) + 1*0.2/(0.1*0.3) = 1.6667+6.6667
    assert!((q[2] - (0.1 / 0.06 + 0.2 / 0.03)).abs() < 1e-9);
    assert_eq!(c.data_hash.len(), 64);
    // the hash is the data's identity: same bytes same hash, one changed byte another
    let d2 = make(TOML_OK, &ok_files());
    assert_eq!(read_campaign(d2.path()).unwrap().data_hash, c.data_hash);
    let changed = OSC_OK.replace("0.25", "0.26");
    let d3 = make(TOML_OK, &files_ref(&with_osc(&changed)));
    assert_ne!(read_campaign(d3.path()).unwrap().data_hash, c.data_hash);
}

#[test]
fn measured_q_and_airspeed_columns_are_used() {
    let toml = TOML_OK.replace("airspeed_m_s = 30.0\nmean_deg", "mean_deg");
    let osc = "t_s,alpha_deg,q_deg_s,airspeed_m_s,cm,cl\n0,1,3,29.5,0,0\n1,2,4,30.5,0,0\n";
    let f = with_osc(osc);
    let d = make(&toml, &files_ref(&f));
    let c = read_campaign(d.path()).unwrap();
    assert!(c.runs[1].data.q_measured);
    assert_eq!(c.runs[1].data.q_deg_s, [3.0, 4.0]);
    assert_eq!(c.runs[1].data.airspeed_m_s, [29.5, 30.5]);
    assert_eq!(c.runs[1].airspeed_m_s, None);
}

#[test]
fn toml_errors_name_the_key() {
    let f = ok_files();
    reject(
        &TOML_OK.replace("format = \"campaign/1\"\n", ""),
        &f,
        &["campaign.toml", "`format`", "missing"],
    );
    reject(
        &TOML_OK.replace("campaign/1", "campaign/2"),
        &f,
        &["campaign.toml", "`format`", "unknown format"],
    );
    reject(
        &TOML_OK.replace("name = \"test\"\n", ""),
        &f,
        &["`name`", "missing"],
    );
    reject(
        &TOML_OK.replace("reference_length_m = 0.25\n", ""),
        &f,
        &["`reference_length_m`", "missing"],
    );
    reject(
        &TOML_OK.replace("reference_length_m = 0.25", "reference_length_m = nan"),
        &f,
        &["`reference_length_m`", "non-finite"],
    );
    reject(
        &TOML_OK.replace("coefficients = [\"cm\", \"cl\"]\n", ""),
        &f,
        &["`coefficients`", "missing"],
    );
    reject(
        &TOML_OK.replace("kind = \"oscillation\"", "kind = \"wobble\""),
        &f,
        &["runs[1]", "\"osc\"", ".kind`", "unknown kind \"wobble\""],
    );
    reject(
        &TOML_OK.replace("kind = \"oscillation\"\n", ""),
        &f,
        &["runs[1]", ".kind`", "missing"],
    );
    reject(
        &TOML_OK.replace("id = \"osc\"", "id = \"st\""),
        &f,
        &["runs[1].id`", "duplicate run id \"st\""],
    );
    reject(
        &TOML_OK.replace("id = \"osc\"\n", ""),
        &f,
        &["runs[1].id`", "missing"],
    );
    reject(
        &TOML_OK.replace("file = \"data/osc.csv\"\n", ""),
        &f,
        &["runs[1]", ".file`", "missing"],
    );
    reject(
        &TOML_OK.replace("frequency_hz = 1.0", "frequency_hz = inf"),
        &f,
        &[".frequency_hz`", "non-finite"],
    );
    reject(
        &TOML_OK.replace("frequency_hz = 1.0", "frequency_hz = \"fast\""),
        &f,
        &[".frequency_hz`", "must be a number"],
    );
    reject(
        &TOML_OK.replace("config = \"A\"", "config = true"),
        &f,
        &["conditions.config`", "string or a number"],
    );
    let e = reject(
        &TOML_OK.replace("name = \"test\"", "name = \"test"),
        &f,
        &["campaign.toml", "TOML", "line 2"],
    );
    assert!(matches!(e, CampaignError::TomlSyntax { .. }));
}

#[test]
fn missing_airspeed_is_a_key_error() {
    let toml = TOML_OK.replace("airspeed_m_s = 30.0\nmean_deg", "mean_deg");
    reject(
        &toml,
        &ok_files(),
        &["campaign.toml", "runs[1]", ".airspeed_m_s`", "missing"],
    );
}

#[test]
fn files_missing_or_outside_are_rejected() {
    reject(
        &TOML_OK.replace("data/osc.csv", "data/nope.csv"),
        &ok_files(),
        &["runs[1]", ".file`", "does not exist", "nope.csv"],
    );
    // outside the folder via .. (the target exists, so only the prefix check can catch it)
    let outer = tempfile::tempdir().unwrap();
    let inner = outer.path().join("camp");
    std::fs::create_dir_all(inner.join("data")).unwrap();
    std::fs::write(outer.path().join("osc.csv"), OSC_OK).unwrap();
    std::fs::write(inner.join("data/st.csv"), ST_OK).unwrap();
    std::fs::write(
        inner.join("campaign.toml"),
        TOML_OK.replace("data/osc.csv", "../osc.csv"),
    )
    .unwrap();
    let msg = read_campaign(&inner).unwrap_err().to_string();
    assert!(
        msg.contains("outside the campaign folder") && msg.contains("runs[1]"),
        "{msg}"
    );
    // and via an absolute path
    let abs = outer.path().join("osc.csv");
    std::fs::write(
        inner.join("campaign.toml"),
        TOML_OK.replace("data/osc.csv", abs.to_str().unwrap()),
    )
    .unwrap();
    let msg = read_campaign(&inner).unwrap_err().to_string();
    assert!(msg.contains("outside the campaign folder"), "{msg}");
    // and via a symbolic link inside the folder that points out of it
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(&abs, inner.join("data/link.csv")).unwrap();
        std::fs::write(
            inner.join("campaign.toml"),
            TOML_OK.replace("data/osc.csv", "data/link.csv"),
        )
        .unwrap();
        let msg = read_campaign(&inner).unwrap_err().to_string();
        assert!(msg.contains("outside the campaign folder"), "{msg}");
    }
    // no campaign.toml at all
    let empty = tempfile::tempdir().unwrap();
    let msg = read_campaign(empty.path()).unwrap_err().to_string();
    assert!(msg.contains("campaign.toml"), "{msg}");
}

#[test]
fn csv_errors_name_file_line_and_column() {
    let bad = |osc: &str, needles: &[&str]| {
        let f = with_osc(osc);
        let e = reject(TOML_OK, &files_ref(&f), needles);
        assert!(e.file().ends_with("data/osc.csv"), "{e}");
        e
    };
    // missing required columns (named, at the header line: after 1 comment line = line 2)
    bad(
        "# c\nalpha_deg,cm,cl\n1,0,0\n",
        &["osc.csv:2", "`t_s`", "missing"],
    );
    bad(
        "t_s,cm,cl\n0,0,0\n",
        &["osc.csv:1", "`alpha_deg`", "missing"],
    );
    bad(
        "t_s,alpha_deg,cm\n0,1,0\n",
        &["osc.csv:1", "`cl`", "missing"],
    );
    // non-increasing time: line 4, column t_s
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,0\n0.1,1,0,0\n0.1,1,0,0\n",
        &["osc.csv:4", "`t_s`", "does not increase"],
    );
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,0\n0.1,1,0,0\n0.05,1,0,0\n",
        &["osc.csv:4", "`t_s`", "does not increase"],
    );
    // non-finite and malformed numbers, with their column
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,0\n0.1,nan,0,0\n",
        &["osc.csv:3", "`alpha_deg`", "field 2", "non-finite"],
    );
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,0\n0.1,1,inf,0\n",
        &["osc.csv:3", "`cm`", "non-finite"],
    );
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,-Infinity\n",
        &["osc.csv:2", "`cl`", "non-finite"],
    );
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,\n",
        &["osc.csv:2", "`cl`", "empty field"],
    );
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,1.2.3\n",
        &["osc.csv:2", "`cl`", "not a number"],
    );
    bad(
        "t_s,alpha_deg,cm,cl,canard_deg\n0,1,0,1,nan\n",
        &["osc.csv:2", "`canard_deg`", "non-finite"],
    );
    // physically impossible values, with their column
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,0\n0.1,1e308,0,0\n",
        &[
            "osc.csv:3",
            "`alpha_deg`",
            "field 2",
            "not a physical angle",
        ],
    );
    bad(
        "t_s,alpha_deg,cm,cl\n0,-361,0,0\n",
        &["osc.csv:2", "`alpha_deg`", "not a physical angle"],
    );
    bad(
        "t_s,alpha_deg,cm,cl,airspeed_m_s\n0,1,0,0,30\n0.1,1,0,0,0\n",
        &["osc.csv:3", "`airspeed_m_s`", "not positive"],
    );
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,2500\n",
        &["osc.csv:2", "`cl`", "beyond any physical coefficient"],
    );
    bad(
        "t_s,alpha_deg,cm,cl,canard_deg\n0,1,0,1,400\n",
        &["osc.csv:2", "`canard_deg`", "not a physical angle"],
    );
    // wrong field count
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,0\n0.1,1,0\n",
        &["osc.csv:3", "3 fields", "header has 4"],
    );
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,0,9\n",
        &["osc.csv:2", "5 fields"],
    );
    // comment lines only before the header: a later '#' line is a bad row
    bad(
        "t_s,alpha_deg,cm,cl\n0,1,0,0\n# late comment\n",
        &["osc.csv:3", "1 fields"],
    );
    // structural problems
    bad("# only a comment\n", &["osc.csv", "no header"]);
    bad("t_s,alpha_deg,cm,cl\n", &["osc.csv:1", "no data rows"]);
    bad(
        "t_s,alpha_deg,cm,cl,cm\n0,1,0,0,0\n",
        &["osc.csv:1", "`cm` appears twice"],
    );
}

#[test]
fn static_runs_ignore_time_and_may_go_up_and_down() {
    let st = "t_s,alpha_deg,cm,cl\n5,0,0,0\n1,10,0,0\n3,0,0,0\n";
    let f = vec![("data/st.csv", st), ("data/osc.csv", OSC_OK)];
    let d = make(TOML_OK, &f);
    let c = read_campaign(d.path()).unwrap();
    assert!(c.runs[0].data.t_s.is_none());
    assert_eq!(c.runs[0].data.extra["t_s"], [5.0, 1.0, 3.0]);
    assert_eq!(c.runs[0].data.alpha_deg, [0.0, 10.0, 0.0]);
}

#[test]
fn crlf_and_blank_lines_are_accepted() {
    let osc = "\r\n# c\r\n\r\nt_s, alpha_deg ,cm,cl\r\n0,1,0,0\r\n\r\n0.5,2,0,0\r\n";
    let f = with_osc(osc);
    let d = make(TOML_OK, &files_ref(&f));
    let c = read_campaign(d.path()).unwrap();
    assert_eq!(c.runs[1].data.t_s.as_deref(), Some(&[0.0, 0.5][..]));
    assert_eq!(c.runs[1].data.q_deg_s, [2.0, 2.0]);
}

#[test]
fn write_then_read_is_identical() {
    let d = make(TOML_OK, &ok_files());
    let c = read_campaign(d.path()).unwrap();
    let out = tempfile::tempdir().unwrap();
    let target = out.path().join("copy");
    write_campaign(&c, &target).unwrap();
    let c2 = read_campaign(&target).unwrap();
    assert_eq!(c.name, c2.name);
    assert_eq!(c.coefficients, c2.coefficients);
    assert_eq!(c.runs.len(), c2.runs.len());
    for (a, b) in c.runs.iter().zip(&c2.runs) {
        assert_eq!(a.id, b.id);
        assert_eq!(a.kind, b.kind);
        assert_eq!(a.conditions, b.conditions);
        assert_eq!(a.frequency_hz, b.frequency_hz);
        assert_eq!(bits(&a.data.alpha_deg), bits(&b.data.alpha_deg));
        assert_eq!(bits(&a.data.q_deg_s), bits(&b.data.q_deg_s));
        assert_eq!(a.data.coefficients.len(), b.data.coefficients.len());
        for (k, v) in &a.data.coefficients {
            assert_eq!(bits(v), bits(&b.data.coefficients[k]));
        }
        assert_eq!(a.data.controls_deg, b.data.controls_deg);
        assert_eq!(a.data.extra_text, b.data.extra_text);
        assert_eq!(
            a.data.extra.keys().collect::<Vec<_>>(),
            b.data.extra.keys().collect::<Vec<_>>()
        );
    }
    // writing again reproduces the same bytes, hence the same hash
    let target2 = out.path().join("copy2");
    write_campaign(&c2, &target2).unwrap();
    assert_eq!(read_campaign(&target2).unwrap().data_hash, c2.data_hash);
    // a non-empty target is refused and left alone
    let e = write_campaign(&c, &target).unwrap_err();
    assert!(e.to_string().contains("not empty"), "{e}");
    assert_eq!(read_campaign(&target).unwrap().data_hash, c2.data_hash);
    // no temporary folders left behind
    let names: Vec<_> = std::fs::read_dir(out.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn invalid_campaign_is_not_written() {
    let d = make(TOML_OK, &ok_files());
    let mut c = read_campaign(d.path()).unwrap();
    c.runs[1].data.coefficients.get_mut("cm").unwrap().pop();
    let out = tempfile::tempdir().unwrap();
    let target = out.path().join("bad");
    assert!(write_campaign(&c, &target).is_err());
    assert!(!target.exists());
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0);
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Reads `osc` as the oscillation run of the test campaign.
fn read_osc(osc: &str) -> hialpha_train::campaign::Run {
    let f = with_osc(osc);
    let d = make(TOML_OK, &files_ref(&f));
    let mut c = read_campaign(d.path()).unwrap_or_else(|e| panic!("{e}"));
    c.runs.remove(1)
}

/// The same run as OSC_OK, as plain text: what every spreadsheet form below must read as.
fn assert_same_as_plain(r: &hialpha_train::campaign::Run) {
    let p = read_osc(OSC_OK);
    assert_eq!(
        bits(r.data.t_s.as_ref().unwrap()),
        bits(p.data.t_s.as_ref().unwrap())
    );
    assert_eq!(bits(&r.data.alpha_deg), bits(&p.data.alpha_deg));
    assert_eq!(bits(&r.data.q_deg_s), bits(&p.data.q_deg_s));
    for k in ["cm", "cl"] {
        assert_eq!(bits(&r.data.coefficients[k]), bits(&p.data.coefficients[k]));
    }
    assert_eq!(r.data.controls_deg, p.data.controls_deg);
    assert_eq!(bits(&r.data.extra["probe"]), bits(&p.data.extra["probe"]));
}

#[test]
fn a_byte_order_mark_is_skipped() {
    assert_same_as_plain(&read_osc(&format!("\u{feff}{OSC_OK}")));
    // before a comment line too
    assert_same_as_plain(&read_osc(&format!("\u{feff}# exported\n{OSC_OK}")));
}

#[test]
fn a_spreadsheet_export_reads_as_the_plain_file() {
    // CRLF line ends, a byte order mark, every field quoted
    let quoted: String = OSC_OK
        .lines()
        .map(|l| {
            let f: Vec<String> = l.split(',').map(|x| format!("\"{x}\"")).collect();
            f.join(",") + "\r\n"
        })
        .collect();
    assert_same_as_plain(&read_osc(&format!("\u{feff}{quoted}")));
}

#[test]
fn quoted_header_and_quoted_numbers_are_read() {
    let osc = "\"t_s\",alpha_deg,\"cm\",cl,canard_deg,\"probe\"\n\
               0.0,\"10\",0.1,1.0,2,7\n0.1,12,\"0.2\",1.1,2,7.5\n\
               0.2,13,0.25,\" 1.15 \",2,8\n0.4,14,0.3,1.2,\"2\",\"x\"\n";
    assert_same_as_plain(&read_osc(osc));
}

#[test]
fn a_quoted_text_field_may_hold_commas_and_quotes() {
    let st = "alpha_deg,cm,cl,note\n0,0.01,0.1,\"tufts, upper surface\"\n\
              5,0.02,0.5,\"the \"\"clean\"\" case\"\n10,0.0,0.9,c\n";
    let f = vec![("data/st.csv", st), ("data/osc.csv", OSC_OK)];
    let d = make(TOML_OK, &f);
    let c = read_campaign(d.path()).unwrap_or_else(|e| panic!("{e}"));
    let note = &c.runs[0].data.extra_text["note"];
    assert_eq!(note, &["tufts, upper surface", "the \"clean\" case", "c"]);
    assert_eq!(c.runs[0].data.alpha_deg, [0.0, 5.0, 10.0]);
    // and the writer quotes them, so that they read back as they were
    let out = tempfile::tempdir().unwrap();
    let target = out.path().join("copy");
    write_campaign(&c, &target).unwrap();
    let c2 = read_campaign(&target).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(&c2.runs[0].data.extra_text["note"], note);
}

#[test]
fn a_ragged_row_reports_its_line_when_fields_are_quoted() {
    // The comma inside quotes separates nothing: line 2 has 5 fields; line 4 (after an empty
    // line) has 4.
    let osc = "t_s,alpha_deg,cm,cl,note\n0,1,0,0,\"a, b\"\n\n0.5,2,0,0\n";
    let f = with_osc(osc);
    reject(
        TOML_OK,
        &files_ref(&f),
        &["osc.csv:4", "4 fields", "header has 5"],
    );
    // CRLF and a byte order mark do not move the line either
    let osc = format!("\u{feff}# c\r\n{}", osc.replace('\n', "\r\n"));
    let f = with_osc(&osc);
    reject(
        TOML_OK,
        &files_ref(&f),
        &["osc.csv:5", "4 fields", "header has 5"],
    );
}

#[test]
fn malformed_quoting_is_rejected_with_its_column() {
    let f = with_osc("t_s,alpha_deg,cm,cl\n0,1,0,0\n0.1,1,\"0\"5,0\n");
    reject(
        TOML_OK,
        &files_ref(&f),
        &[
            "osc.csv:3",
            "`cm`",
            "field 3",
            "text after the closing quote",
        ],
    );
    let f = with_osc("t_s,alpha_deg,cm,cl\n0,1,0,0\n0.1,1,0,\"0\n0.2,1,0,0\n");
    reject(
        TOML_OK,
        &files_ref(&f),
        &["osc.csv:3", "`cl`", "quoted field is not closed"],
    );
    let f = with_osc("t_s,\"alpha_deg,cm,cl\n0,1,0,0\n");
    reject(
        TOML_OK,
        &files_ref(&f),
        &["osc.csv:1", "header field 2", "not closed"],
    );
}

#[test]
fn a_quoted_line_break_stays_in_its_field_and_later_lines_keep_their_numbers() {
    let st = "alpha_deg,cm,cl,note\n0,0.01,0.1,\"two\nlines\"\n5,0.02,0.5,b\n10,0.0,0.9,c\n";
    let f = vec![("data/st.csv", st), ("data/osc.csv", OSC_OK)];
    let d = make(TOML_OK, &f);
    let c = read_campaign(d.path()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.runs[0].data.extra_text["note"], ["two\nlines", "b", "c"]);
    assert_eq!(c.runs[0].data.alpha_deg, [0.0, 5.0, 10.0]);
    // the row after the two-line field starts on line 4, the bad one on line 5
    let osc = "t_s,alpha_deg,cm,cl,note\n0,1,0,0,\"a\nb\"\n0.5,2,0,0,c\n0.7,x,0,0,d\n";
    let f = with_osc(osc);
    reject(
        TOML_OK,
        &files_ref(&f),
        &["osc.csv:5", "`alpha_deg`", "field 2", "not a number"],
    );
}

#[test]
fn a_ragged_row_is_a_typed_error() {
    let f = with_osc("# c\nt_s,alpha_deg,cm,cl\n0,1,0,0\n0.5,2,0,0,9\n");
    let e = reject(
        TOML_OK,
        &files_ref(&f),
        &["osc.csv:4", "5 fields", "header has 4"],
    );
    match e {
        CampaignError::FieldCount {
            file,
            line,
            found,
            expected,
        } => {
            assert!(file.ends_with("data/osc.csv"));
            assert_eq!((line, found, expected), (4, 5, 4));
        }
        other => panic!("not a field-count error: {other:?}"),
    }
}

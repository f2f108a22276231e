//! Records that contradict kinematics beyond any bias are named, never passed on in silence:
//! a rate gyro with the wrong sign and a pitch-rate column from another flight become data
//! faults on their run (left out, the others reconstructed), a campaign with no consistent
//! record is an error, and `hialpha reconstruct` then writes nothing.

use hialpha_train::campaign::{
    read_flight_campaign, write_flight_campaign, Campaign, GENERIC_FIGHTER,
};
use hialpha_train::flight::generate::{generate_flight, FlightEffect};
use hialpha_train::flight::programme::PROGRAMME;
use hialpha_train::flight::reconstruct;
use std::path::Path;
use std::process::Command;

fn write(c: &Campaign, dir: &Path) {
    write_flight_campaign(c, GENERIC_FIGHTER, dir, &[]).expect("written");
}

#[test]
fn a_reversed_gyro_and_a_foreign_pitch_rate_are_named_and_left_out() {
    let ft = generate_flight(3, FlightEffect::SeparationLag).unwrap();
    let mut c = ft.campaign.clone();
    let idx = |c: &Campaign, id: &str| c.runs.iter().position(|r| r.id == id).unwrap();
    // The roll gyro of the aileron doublet wired with the wrong sign.
    let a = idx(&c, "aileron_doublet");
    for p in c.runs[a].data.flight.as_mut().unwrap().p_deg_s.iter_mut() {
        *p = -*p;
    }
    // The 3-2-1-1's pitch rate replaced by the doublet's (same length, another flight).
    let (d, e) = (idx(&c, "elevator_doublet"), idx(&c, "elevator_3211"));
    assert_eq!(c.runs[d].data.len(), c.runs[e].data.len());
    c.runs[e].data.q_deg_s = c.runs[d].data.q_deg_s.clone();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flight");
    write(&c, &path);
    let (c, a) = read_flight_campaign(&path).unwrap();
    let r = reconstruct(&c, &a).expect("the consistent records are reconstructed");
    let mut named: Vec<&str> = r.faults.iter().map(|f| f.run.as_str()).collect();
    named.sort();
    assert_eq!(
        named,
        ["aileron_doublet", "elevator_3211"],
        "{:#?}",
        r.faults
    );
    let roll = r
        .faults
        .iter()
        .find(|f| f.run == "aileron_doublet")
        .unwrap();
    assert_eq!(
        roll.sign_reversed.as_deref(),
        Some("p_deg_s"),
        "{}",
        roll.message
    );
    assert!(
        roll.message.contains("contradicts kinematics"),
        "{}",
        roll.message
    );
    let pitch = r.faults.iter().find(|f| f.run == "elevator_3211").unwrap();
    assert_eq!(pitch.sign_reversed, None, "{}", pitch.message);
    assert!(r
        .campaign
        .runs
        .iter()
        .all(|x| x.id != "aileron_doublet" && x.id != "elevator_3211"));
    assert_eq!(r.campaign.runs.len(), PROGRAMME.len() - 2);
    // The others still give the planted errors.
    let (t, est) = (ft.errors.to_vec(), r.fit.sensors.to_vec());
    for i in 0..t.len() {
        assert!(
            ((est[i] - t[i]) / r.fit.se[i]).abs() < 3.5,
            "parameter {i}: {} against {} (se {})",
            est[i],
            t[i],
            r.fit.se[i]
        );
    }
    let json = hialpha_train::flight::report_json(&r, &c);
    let faults = json["data_faults"].as_array().unwrap();
    assert_eq!(faults.len(), 2);
    assert!(faults
        .iter()
        .all(|f| f["kind"] == "kinematic_inconsistency"));
}

#[test]
fn no_consistent_record_is_an_error_and_the_tool_writes_nothing() {
    let ft = generate_flight(4, FlightEffect::None).unwrap();
    let mut c = ft.campaign.clone();
    c.runs.retain(|r| r.id == "elevator_doublet");
    for q in c.runs[0].data.q_deg_s.iter_mut() {
        *q = -*q;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flight");
    write(&c, &path);
    let (camp, a) = read_flight_campaign(&path).unwrap();
    let e = reconstruct(&camp, &a).expect_err("a reversed pitch gyro was reconstructed");
    let msg = format!("{e:#}");
    assert!(msg.contains("no flight record"), "{msg}");
    assert!(msg.contains("elevator_doublet"), "{msg}");
    assert!(
        msg.contains("q_deg_s behaves as if its sign were reversed"),
        "{msg}"
    );
    let out = dir.path().join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_hialpha"))
        .args([
            "reconstruct",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("contradicts kinematics"), "{stderr}");
    assert!(!out.exists(), "the tool wrote {}", out.display());
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "{leftovers:?}");
}

//! The re-flight check on a separation-lag flight: each held-out manoeuvre flown again from its
//! recorded controls with the aircraft's quasi-steady model and with the separation lag as the
//! diagnosis identified it, against the reconstructed flight (the functions and `hialpha
//! reflight`).

use hialpha_core::aircraft::AeroMode;
use hialpha_train::campaign::{read_flight_campaign, AircraftSpec};
use hialpha_train::flight::reconstruct;
use hialpha_train::flight::reflight::{lagged_fighter, reflight, SIGNALS};
use std::process::Command;

fn hialpha(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_hialpha"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "hialpha {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn the_extended_model_flies_the_held_out_manoeuvres_closer_than_the_baseline() {
    let d = tempfile::tempdir().unwrap();
    let (f, r, g) = (
        d.path().join("flight"),
        d.path().join("rec"),
        d.path().join("diag"),
    );
    let p = |x: &std::path::Path| x.to_str().unwrap().to_string();
    hialpha(&[
        "generate",
        "--flight",
        &p(&f),
        "--seed",
        "4",
        "--effect",
        "separation_lag",
    ]);
    hialpha(&["reconstruct", &p(&f), "--out", &p(&r)]);
    hialpha(&[
        "diagnose",
        &p(&r.join("campaign")),
        "--coefficient",
        "cm",
        "--no-ceiling",
        "--out",
        &p(&g),
    ]);
    let rep: serde_json::Value =
        serde_json::from_slice(&std::fs::read(g.join("report.json")).unwrap()).unwrap();
    let lag = rep["findings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["effect"] == "separation_lag")
        .expect("the lag named");
    let tau1 = lag["parameters"]["tau1"].as_f64().unwrap();
    let tau2 = lag["parameters"]["tau2"].as_f64().unwrap();
    let (c, a) = read_flight_campaign(&f).unwrap();
    let rec = reconstruct(&c, &a).unwrap();
    let base = AircraftSpec::fighter_aircraft(AeroMode::QuasiSteady);
    let ext = lagged_fighter(tau1, tau2).unwrap();
    // The command writes what the functions give.
    let x = d.path().join("reflight");
    hialpha(&["reflight", &p(&f), "--diagnosis", &p(&g), "--out", &p(&x)]);
    let written: serde_json::Value =
        serde_json::from_slice(&std::fs::read(x.join("reflight.json")).unwrap()).unwrap();
    assert_eq!(written["format"], "flight-reflight/1");
    assert_eq!(written["extended"]["tau1"].as_f64(), Some(tau1));
    let mut checked = 0;
    for id in rep["validation_runs"].as_array().unwrap() {
        let id = id.as_str().unwrap();
        let fl = rec.flown.iter().find(|x| x.id == id).unwrap();
        let b = reflight(&base, fl).unwrap();
        let e = reflight(&ext, fl).unwrap();
        eprintln!(
            "{id:<22} RMS {} baseline {:.3?} departs {:?} | extended (tau1 {tau1:.2}, \
             tau2 {tau2:.2}) {:.3?} departs {:?}",
            SIGNALS.join(", "),
            b.rms,
            b.departure_s,
            e.rms,
            e.departure_s
        );
        assert!(
            b.ended.is_none() && e.ended.is_none(),
            "{:?} {:?}",
            b.ended,
            e.ended
        );
        let w = written["runs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["id"] == id)
            .unwrap();
        // (serde_json reads a float back to within an ulp)
        let near = |v: &serde_json::Value, want: f64| (v.as_f64().unwrap() - want).abs() < 1e-12;
        assert!(near(&w["baseline"]["rms"]["rms_alpha_deg"], b.rms[0]));
        assert!(near(&w["extended"]["rms"]["rms_alpha_deg"], e.rms[0]));
        assert!(x.join(format!("{id}.csv")).exists());
        // Never worse (attached-flow manoeuvres fly alike with either model).
        for (i, name) in SIGNALS.iter().enumerate() {
            assert!(
                e.rms[i] <= 1.05 * b.rms[i] + 1e-3,
                "{id}: {name} {:.4} against the baseline's {:.4}",
                e.rms[i],
                b.rms[i]
            );
        }
        // Where the baseline departs from the record by more than 5x the vane noise, the
        // extension follows it at least 3x closer in alpha.
        if b.rms[0] > 0.5 {
            checked += 1;
            assert!(
                e.rms[0] < b.rms[0] / 3.0,
                "{id}: alpha RMS {:.3} against the baseline's {:.3}",
                e.rms[0],
                b.rms[0]
            );
        }
    }
    assert!(
        checked >= 2,
        "only {checked} held-out runs where the lag shows"
    );
}

#[test]
fn the_quasi_steady_model_flies_a_clean_flight_as_recorded() {
    // The control: the re-flight itself (initial state, controls held per sample, the
    // reconstruction's errors) adds little where the baseline is the truth.
    let d = tempfile::tempdir().unwrap();
    let f = d.path().join("flight");
    hialpha(&[
        "generate",
        "--flight",
        f.to_str().unwrap(),
        "--seed",
        "4",
        "--effect",
        "none",
    ]);
    let (c, a) = read_flight_campaign(&f).unwrap();
    let rec = reconstruct(&c, &a).unwrap();
    let base = AircraftSpec::fighter_aircraft(AeroMode::QuasiSteady);
    for fl in &rec.flown {
        let b = reflight(&base, fl).unwrap();
        eprintln!("{:<22} RMS {} {:.3?}", fl.id, SIGNALS.join(", "), b.rms);
        assert!(b.ended.is_none() && b.departure_s.is_none(), "{}", fl.id);
        assert!(b.rms[0] < 0.5, "{}: alpha RMS {:.3}", fl.id, b.rms[0]);
    }
}

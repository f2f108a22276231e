//! The diagnosis contract checked on a campaign of the foreign tunnel: the campaign written to
//! disk, the `hialpha diagnose` binary run on it, report.json read back and compared with the
//! hidden truth. Shared by the single-effect suite and the pairs suite.

use super::{write_campaign, Hidden, Layout};
use serde_json::Value;
use std::process::Command;

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

pub fn num(f: &Value, key: &str) -> f64 {
    f["parameters"][key]
        .as_f64()
        .unwrap_or_else(|| panic!("finding has no numeric parameter {key}: {f}"))
}

pub fn summary(r: &Value) -> String {
    let mut s = format!(
        "baseline {}, final {}, noise {}, unexplained {}\n",
        r["baseline"]["rmse_validation"],
        r["final"]["rmse_validation"],
        r["residual"]["noise_rms_validation"],
        r["unexplained"]
    );
    for f in r["findings"].as_array().into_iter().flatten() {
        s.push_str(&format!(
            "  finding {} {} gain {}\n",
            f["effect"], f["parameters"], f["gain"]
        ));
    }
    for (i, round) in r["candidates"].as_array().into_iter().flatten().enumerate() {
        for c in round.as_array().into_iter().flatten() {
            s.push_str(&format!(
                "   round {i}: {} {} step {} {}/{} {}\n",
                c["effect"],
                c["rmse_validation"],
                c["step_gain"],
                c["runs_improved"],
                c["runs_worsened"],
                c["significant"]
            ));
        }
    }
    s
}

/// Writes the campaign, runs the binary, checks report.json against the contract.
pub fn check(names: &[&str], seed: u64, coefficient: &str) {
    check_layout(names, seed, coefficient, Layout::default());
}

pub fn check_layout(names: &[&str], seed: u64, coefficient: &str, layout: Layout) {
    check_inner(names, seed, coefficient, layout);
}

fn check_inner(names: &[&str], seed: u64, coefficient: &str, layout: Layout) {
    let (h, v) = Hidden::draw_valid(names, seed, coefficient, layout);
    if Hidden::draw(names, seed) != h {
        eprintln!("{names:?} seed {seed}: redrawn under the draw-validity rule");
    }
    eprintln!(
        "{names:?} seed {seed}: noise RMS {:.5}; effect RMS beyond quasi-steady / noise: {}",
        v.noise,
        v.effects
            .iter()
            .map(|(n, e)| format!("{n} {:.2}", e / v.noise))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let tmp = tempfile::tempdir().expect("tempdir");
    // FOREIGN_KEEP_DIR=/some/dir keeps the campaign and the report there, for a look.
    let root = match std::env::var_os("FOREIGN_KEEP_DIR") {
        Some(d) => std::path::PathBuf::from(d).join(format!(
            "{}-{seed}-{}{}",
            names.join("+"),
            layout.static_polars as u8,
            layout.small_amplitude as u8
        )),
        None => tmp.path().to_path_buf(),
    };
    let _ = std::fs::remove_dir_all(&root);
    let camp = root.join("campaign");
    let out = root.join("out");
    std::fs::create_dir_all(&camp).unwrap();
    let name = format!("lab B {} seed {seed}", names.join("+"));
    write_campaign(&camp, &h, seed, &name, layout);
    let o = Command::new(env!("CARGO_BIN_EXE_hialpha"))
        .arg("diagnose")
        .arg(&camp)
        .arg("--out")
        .arg(&out)
        .arg("--coefficient")
        .arg(coefficient)
        // These cases test what is named; the ceiling has its own suite.
        .arg("--no-ceiling")
        .output()
        .expect("run hialpha");
    assert!(
        o.status.success(),
        "hialpha diagnose failed: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let r: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("report.json")).expect("report.json"),
    )
    .expect("report.json is JSON");
    assert_eq!(r["format"], "diagnosis/1");
    assert_eq!(r["coefficient"], coefficient);
    let why = format!("hidden {h:?} ({coefficient})\n{}", summary(&r));
    eprintln!("{names:?} seed {seed}: {why}");
    let findings = r["findings"].as_array().expect("findings array");
    let mut found: Vec<&str> = findings
        .iter()
        .map(|f| f["effect"].as_str().expect("effect name"))
        .collect();
    found.sort();
    let mut want = names.to_vec();
    want.sort();
    assert_eq!(found, want, "named effects differ\n{why}");
    // Three airspeeds and attached-flow runs at two: f and k separate, nothing is ambiguous.
    assert_eq!(
        r["ambiguous"].as_array().map(Vec::len),
        Some(0),
        "ambiguous: {}\n{why}",
        r["ambiguous"]
    );
    if names.is_empty() {
        // no false alarm of another kind either: the quasi-steady model explains clean data
        assert_eq!(
            r["unexplained"], false,
            "clean data called unexplained\n{why}"
        );
    }
    for f in findings {
        let gain = f["gain"].as_f64().expect("gain");
        assert!(
            gain >= 0.25,
            "gain {gain} of {} below 0.25\n{why}",
            f["effect"]
        );
        match f["effect"].as_str().unwrap() {
            "separation_lag" => {
                let (t1, t2) = h.lag.expect("lag hidden");
                let (tau1, tau2) = (num(f, "tau1"), num(f, "tau2"));
                assert!(rel(tau1, t1) <= 0.15, "tau1 {tau1} vs {t1}\n{why}");
                assert!(rel(tau2, t2) <= 0.25, "tau2 {tau2} vs {t2}\n{why}");
            }
            "time_delay" => {
                let d0 = h.delay_s.expect("delay hidden");
                let d = num(f, "delay_s");
                assert!(rel(d, d0) <= 0.15, "delay {d} vs {d0}\n{why}");
            }
            "static_hysteresis" => {
                let (up, down, _) = h.hysteresis.expect("hysteresis hidden");
                let (u, d) = (num(f, "alpha_up_deg"), num(f, "alpha_down_deg"));
                assert!((u - up).abs() <= 1.5, "alpha_up {u} vs {up}\n{why}");
                assert!((d - down).abs() <= 1.5, "alpha_down {d} vs {down}\n{why}");
            }
            "measurement_dynamics" => {
                let (f0, _) = h.balance.expect("filter hidden");
                let fnat = num(f, "natural_frequency_hz");
                assert!(rel(fnat, f0) <= 0.10, "f_n {fnat} vs {f0}\n{why}");
            }
            "control_effect" => {
                assert_eq!(f["parameters"]["input"], "elevator_deg", "{why}")
            }
            "condition_effect" => assert_eq!(f["parameters"]["condition"], "nose", "{why}"),
            "second_order_stall" => {
                // the truth runs in reduced time 2Vt/c: 1/omega_n = 1 / (2 sqrt_r) in c/V
                let (sr, z0) = h.onera.expect("stall hidden");
                let (tau, zeta) = (num(f, "tau"), num(f, "zeta"));
                let tau0 = 1.0 / (2.0 * sr);
                assert!(rel(tau, tau0) <= 0.15, "tau {tau} vs {tau0}\n{why}");
                assert!(rel(zeta, z0) <= 0.25, "zeta {zeta} vs {z0}\n{why}");
            }
            other => panic!("unexpected finding {other}\n{why}"),
        }
    }
    // The artefact (model.json / model.rs) holds every finding and is, evaluated through the
    // core, the reported model: its held-out RMSE within 3 % of the engine's final one (15 %
    // for a second-order stall, which the core holds as a refitted ONERA model).
    let a = &r["artifact"];
    let left_out = a["not_included"].as_array().expect("artifact.not_included");
    assert!(
        left_out.is_empty(),
        "artefact leaves out {left_out:?}\n{why}"
    );
    let number = |v: &Value, key: &str| {
        v[key]
            .as_f64()
            .unwrap_or_else(|| panic!("report.json: no number {key} in {v}"))
    };
    let (core, engine) = (
        number(a, "rmse_validation_core"),
        number(&r["final"], "rmse_validation"),
    );
    let tolerance = if a["model_kind"] == "onera" {
        0.15
    } else {
        0.03
    };
    assert!(
        core <= engine * (1.0 + tolerance),
        "artefact held-out RMSE {core} vs the engine's {engine}\n{why}"
    );
}

//! The command line: generate, identify (every model this build has) and the refusals.

use std::path::PathBuf;
use std::process::Command;

fn hialpha() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hialpha"))
}

fn osu() -> PathBuf {
    std::env::var_os("HIALPHA_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"))
        .join("data/osu-s809")
}

#[test]
fn generate_then_identify_each_model() {
    let t = tempfile::tempdir().unwrap();
    let camp = t.path().join("c");
    let ok = hialpha()
        .args(["generate"])
        .arg(&camp)
        .args([
            "--effect",
            "separation_lag:tau1=4",
            "--seed",
            "3",
            "--coefficients",
            "cm",
        ])
        .status()
        .unwrap();
    assert!(ok.success());
    assert!(camp.join("truth.json").exists() && camp.join("campaign.toml").exists());
    // generating into a non-empty folder is refused and changes nothing
    let again = hialpha().args(["generate"]).arg(&camp).output().unwrap();
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("not empty"));
    for m in ["quasi_steady", "state_space", "onera", "ff", "rnn", "all"] {
        let out = t.path().join(m);
        let o = hialpha()
            .args(["identify"])
            .arg(&camp)
            .args(["--model", m, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{m}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let j: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("model.json")).unwrap()).unwrap();
        assert_eq!(j["provenance"]["data_hash"].as_str().unwrap().len(), 64);
        let rs = std::fs::read_to_string(out.join("model.rs")).unwrap();
        assert!(rs.contains("pub static AERO_SET_F64") && rs.contains("pub fn aero_set_f32"));
        let has = |k: &str| rs.contains(k);
        let all = m == "all";
        assert_eq!(
            has("Dynamics::QuasiSteady"),
            all || m == "quasi_steady",
            "{m}"
        );
        assert_eq!(
            has("Dynamics::SeparationLag"),
            all || m == "state_space",
            "{m}"
        );
        assert_eq!(has("Dynamics::Onera"), all || m == "onera", "{m}");
        assert_eq!(
            has("pub static CM_FF_F32: Mlp<f32, 3,"),
            all || m == "ff",
            "{m}"
        );
        assert_eq!(
            has("pub static CM_NARX_F64: Narx<f64, 5,"),
            all || m == "rnn",
            "{m}"
        );
        assert_eq!(
            j["onera"]["coefficients"]["cm"].is_object(),
            all || m == "onera"
        );
    }
    let o = hialpha()
        .args(["identify"])
        .arg(&camp)
        .args(["--model", "wobble", "--out"])
        .arg(t.path().join("w"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    let o = hialpha()
        .args(["identify"])
        .arg(&camp)
        .args(["--model", "all", "--coefficient", "cl", "--out"])
        .arg(t.path().join("x"))
        .output()
        .unwrap();
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("\"cl\""));
}

#[test]
fn networks_on_measured_data() {
    let t = tempfile::tempdir().unwrap();
    for m in ["ff", "rnn"] {
        let out = t.path().join(m);
        let o = hialpha()
            .args(["identify"])
            .arg(osu())
            .args([
                "--model",
                m,
                "--coefficient",
                "cl",
                "--select",
                "surface=clean",
                "--select",
                "reynolds=0.9e6..1.1e6",
                "--out",
            ])
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{m}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let j: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("model.json")).unwrap()).unwrap();
        let net = &j[m]["networks"]["cl"];
        let e = if m == "ff" {
            net["rmse_dynamic_runs"].as_f64().unwrap()
        } else {
            net["rmse_dynamic_runs_closed_loop"].as_f64().unwrap()
        };
        // training fit on the measured loops (the RNN closed loop from rest, as a simulator
        // runs it): well inside the static polar's 0.32
        assert!(e < 0.2, "{m}: {e}");
        assert!(net["network"]["weights"]["w1"].as_array().unwrap().len() >= 12);
        let rs = std::fs::read_to_string(out.join("model.rs")).unwrap();
        assert!(rs.contains(if m == "ff" {
            "CL_FF_F64"
        } else {
            "CL_NARX_F64"
        }));
    }
}

/// `identify` and `compare` screen the data like `diagnose`: each fault printed and written to
/// faults.json beside their outputs (a 50-sigma spike planted in one run's cm).
#[test]
fn identify_and_compare_report_data_faults() {
    let t = tempfile::tempdir().unwrap();
    let camp = t.path().join("c");
    let ok = hialpha()
        .args(["generate"])
        .arg(&camp)
        .args(["--seed", "4", "--coefficients", "cm"])
        .status()
        .unwrap();
    assert!(ok.success());
    // a large-amplitude run at the lower airspeed, where its 200 Hz sampling resolves the
    // flow (the screening calls no lone sample a spike where a flow event could fill it)
    let c = hialpha_train::campaign::read_campaign(&camp).unwrap();
    let run = c
        .runs
        .iter()
        .find(|r| r.id.starts_with("lao") && r.airspeed_m_s < Some(35.0))
        .unwrap();
    let (id, csv) = (run.id.clone(), camp.join(&run.file));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = header.iter().position(|h| *h == "cm").unwrap();
    let mut row: Vec<String> = lines[150].split(',').map(str::to_string).collect();
    row[col] = format!("{}", row[col].parse::<f64>().unwrap() + 0.25);
    lines[150] = row.join(",");
    std::fs::write(&csv, lines.join("\n") + "\n").unwrap();
    for (tool, extra) in [
        ("identify", vec!["--model", "quasi_steady"]),
        ("compare", vec![]),
    ] {
        let out = t.path().join(tool);
        let o = hialpha()
            .arg(tool)
            .arg(&camp)
            .args(&extra)
            .args(["--coefficient", "cm", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{tool}: {err}");
        assert!(
            err.contains(&format!("data fault: run {id} spike")),
            "{tool} printed no fault: {err}"
        );
        let j: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("faults.json")).unwrap()).unwrap();
        let faults = j["data_faults"].as_array().unwrap();
        assert_eq!(faults.len(), 1, "{tool}: {j}");
        assert_eq!(faults[0]["run"], id.as_str());
        assert_eq!(faults[0]["kind"], "spike");
    }
}

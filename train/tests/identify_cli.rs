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

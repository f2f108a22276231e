//! The contract checked on one case: the campaign written to disk, the `hialpha diagnose`
//! binary run on it, report.json read back and compared with the hidden truth.

use super::campaign;
use super::truth::Hidden;
use super::validity::valid_draw;
use serde_json::Value;
use std::process::Command;

/// What the diagnosis said about one case, and whether that meets the contract.
#[derive(Debug, Clone)]
pub struct Verdict {
    pub hidden: Hidden,
    /// Effects named, in report order.
    pub named: Vec<String>,
    /// One line a finding: effect, parameters against truth, gain.
    pub details: Vec<String>,
    /// Contract breaches (empty: pass).
    pub failures: Vec<String>,
    /// Redraws under the validity rule, and the rule's figures.
    pub draw_log: Vec<String>,
    pub figures: String,
    pub summary: String,
}

impl Verdict {
    pub fn pass(&self) -> bool {
        self.failures.is_empty()
    }
}

/// x <= limit, false when either is NaN (a missing parameter fails).
fn within(x: f64, limit: f64) -> bool {
    x <= limit
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn summary(r: &Value) -> String {
    let mut s = format!(
        "baseline {}, final {}, noise {}, unexplained {}, ambiguous {}\n",
        r["baseline"]["rmse_validation"],
        r["final"]["rmse_validation"],
        r["residual"]["noise_rms_validation"],
        r["unexplained"],
        r["ambiguous"]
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
                "   round {i}: {} rmse {} step_gain {} improved/worsened {}/{} significant {}\n",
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

/// Draws the case (under the validity rule), writes it, runs the diagnosis, judges it; Err
/// when the rule finds no valid draw (no test, not a failure).
pub fn evaluate(names: &[&str], seed: u64) -> Result<Verdict, String> {
    let (h, fig, draw_log) = valid_draw(names, seed)?;
    let tmp = tempfile::tempdir().expect("tempdir");
    // LAB4_KEEP_DIR=/some/dir keeps each campaign and its report there.
    let root = match std::env::var_os("LAB4_KEEP_DIR") {
        Some(d) => std::path::PathBuf::from(d).join(format!(
            "{}-{seed}",
            if names.is_empty() {
                "clean".to_string()
            } else {
                names.join("+")
            }
        )),
        None => tmp.path().to_path_buf(),
    };
    let _ = std::fs::remove_dir_all(&root);
    let (camp, out) = (root.join("campaign"), root.join("out"));
    campaign::write(
        &camp,
        &h,
        seed,
        &format!("lab 4 {} seed {seed}", names.join("+")),
    );
    let o = Command::new(env!("CARGO_BIN_EXE_hialpha"))
        .arg("diagnose")
        .arg(&camp)
        .arg("--out")
        .arg(&out)
        .arg("--coefficient")
        .arg("cm")
        // The cases test what is named; the ceiling has its own suite.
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
    Ok(judge(
        names,
        h,
        &r,
        fig.tau2_resolved(),
        fig.describe(),
        draw_log,
    ))
}

/// The contract: exactly the hidden effects named (nothing on clean data); tau1 within 15 %,
/// tau2 within 25 % where the campaign resolves that (`tau2_resolved`, the validity rule's
/// figure), else inside the report's 95 % interval (estimate +- 1.96 standard errors), delay
/// within 15 %, hysteresis angles within 1.5 deg, balance frequency
/// within 10 %; the right column and condition; every finding's held-out gain >= 0.25.
fn judge(
    names: &[&str],
    h: Hidden,
    r: &Value,
    tau2_resolved: Option<bool>,
    figures: String,
    draw_log: Vec<String>,
) -> Verdict {
    let mut failures = Vec::new();
    if r["format"] != "diagnosis/1" || r["coefficient"] != "cm" {
        failures.push(format!(
            "format {} coefficient {}",
            r["format"], r["coefficient"]
        ));
    }
    let findings: Vec<Value> = r["findings"].as_array().cloned().unwrap_or_default();
    let named: Vec<String> = findings
        .iter()
        .map(|f| f["effect"].as_str().unwrap_or("?").to_string())
        .collect();
    let mut got = named.clone();
    got.sort();
    let mut want: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    want.sort();
    if got != want {
        failures.push(format!("named {got:?}, hidden {want:?}"));
    }
    let mut details = Vec::new();
    let p = |f: &Value, k: &str| f["parameters"][k].as_f64().unwrap_or(f64::NAN);
    for f in &findings {
        let effect = f["effect"].as_str().unwrap_or("?");
        let gain = f["gain"].as_f64().unwrap_or(f64::NAN);
        let mut bad = Vec::new();
        if !within(0.25, gain) {
            bad.push(format!("gain {gain:.3} < 0.25"));
        }
        let line = match effect {
            "separation_lag" => {
                let (t1, t2) = (p(f, "tau1"), p(f, "tau2"));
                match h.lag {
                    Some((a, b)) => {
                        if !within(rel(t1, a), 0.15) {
                            bad.push(format!("tau1 {t1:.2} vs {a:.2}"));
                        }
                        let se = |k: &str| f["standard_errors"][k].as_f64().unwrap_or(f64::NAN);
                        let resolved = tau2_resolved.unwrap_or(true);
                        if resolved && !within(rel(t2, b), 0.25) {
                            bad.push(format!("tau2 {t2:.2} vs {b:.2}"));
                        }
                        if !resolved && !within((t2 - b).abs(), 1.96 * se("tau2")) {
                            bad.push(format!(
                                "tau2 {t2:.2} +- {:.2} vs {b:.2}, outside its 95 % interval",
                                se("tau2")
                            ));
                        }
                        format!(
                            "tau1 {t1:.2}+-{:.2} ({a:.2}) tau2 {t2:.2}+-{:.2} ({b:.2}{})",
                            se("tau1"),
                            se("tau2"),
                            if resolved { "" } else { ", not resolvable" }
                        )
                    }
                    None => format!("tau1 {t1:.2} tau2 {t2:.2} (not hidden)"),
                }
            }
            "time_delay" => {
                let d = p(f, "delay_s");
                match h.delay_s {
                    Some(d0) => {
                        if !within(rel(d, d0), 0.15) {
                            bad.push(format!("delay {d:.4} vs {d0:.4}"));
                        }
                        format!("delay {:.1} ms ({:.1})", 1e3 * d, 1e3 * d0)
                    }
                    None => format!("delay {:.1} ms (not hidden)", 1e3 * d),
                }
            }
            "static_hysteresis" => {
                let (u, d) = (p(f, "alpha_up_deg"), p(f, "alpha_down_deg"));
                match h.hysteresis {
                    Some((u0, d0, _)) => {
                        if !within((u - u0).abs(), 1.5) {
                            bad.push(format!("alpha_up {u:.2} vs {u0:.2}"));
                        }
                        if !within((d - d0).abs(), 1.5) {
                            bad.push(format!("alpha_down {d:.2} vs {d0:.2}"));
                        }
                        format!("up {u:.2} ({u0:.2}) down {d:.2} ({d0:.2})")
                    }
                    None => format!("up {u:.2} down {d:.2} (not hidden)"),
                }
            }
            "measurement_dynamics" => {
                let (fn_, z) = (p(f, "natural_frequency_hz"), p(f, "damping_ratio"));
                match h.balance {
                    Some((f0, z0)) => {
                        if !within(rel(fn_, f0), 0.10) {
                            bad.push(format!("f_n {fn_:.2} vs {f0:.2}"));
                        }
                        format!("f_n {fn_:.2} Hz ({f0:.2}) zeta {z:.3} ({z0:.3})")
                    }
                    None => format!("f_n {fn_:.2} Hz zeta {z:.3} (not hidden)"),
                }
            }
            "control_effect" => {
                let input = f["parameters"]["input"].as_str().unwrap_or("?").to_string();
                if input != "canard_deg" {
                    bad.push(format!("input {input}"));
                }
                format!("input {input}")
            }
            "condition_effect" => {
                let c = f["parameters"]["condition"]
                    .as_str()
                    .unwrap_or("?")
                    .to_string();
                if c != "config" {
                    bad.push(format!("condition {c}"));
                }
                format!("condition {c}")
            }
            _ => format!("{}", f["parameters"]),
        };
        details.push(format!("{effect}: {line}, gain {gain:.3}"));
        failures.extend(bad.into_iter().map(|b| format!("{effect}: {b}")));
    }
    Verdict {
        hidden: h,
        named,
        details,
        failures,
        draw_log,
        figures,
        summary: summary(r),
    }
}

/// Runs a case and panics with the whole story when the contract is not met.
pub fn check(names: &[&str], seed: u64) {
    let v = evaluate(names, seed).unwrap_or_else(|e| panic!("lab4: {e}"));
    for l in &v.draw_log {
        eprintln!("{l}");
    }
    let story = format!(
        "{names:?} seed {seed}: hidden {:?}\n  validity: {}\n  {}\n{}",
        v.hidden,
        v.figures,
        v.details.join("\n  "),
        v.summary
    );
    eprintln!("{story}");
    assert!(v.pass(), "contract not met: {:?}\n{story}", v.failures);
}

//! The diagnosis's extended model as an artefact (`model.json`, `model.rs`): the core model it
//! expresses is evaluated through `hialpha_core` and its held-out RMSE stays within
//! [`RMSE_TOLERANCE`] of the diagnosis engine's (so the artefact is the model the report
//! justifies) and clearly below the baseline's; the emitted model.rs, compiled against
//! hialpha-core by cargo in a scratch crate, reproduces the tool's core predictions to 1e-12;
//! a finding the core form cannot hold is named in model.json with its reason.

use hialpha_train::campaign::read_campaign;
use hialpha_train::diagnose::artifact::{self, core_artifact, CoreArtifact};
use hialpha_train::diagnose::{diagnose, write_outputs, Diagnosis, Options};
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Largest relative difference allowed between the artefact's core-evaluated held-out RMSE and
/// the engine's: the only approximation is the logistic x0 sampled as a table (0.25 deg steps
/// across its transition) and the core's own discretisation of the same lag equation.
const RMSE_TOLERANCE: f64 = 0.03;

/// The same bound for campaigns whose artefact has no lag (hysteresis, control, condition):
/// there the only approximations are the products of two tables (control centre, condition
/// shares) tabulated on a 4-times subdivided grid and the 1e-5 rad ramps at the hysteresis
/// band's ends; measured (seed 1): hysteresis 4e-16, control 6e-6, condition 5e-5 relative.
const BLOCK_RMSE_TOLERANCE: f64 = 1e-3;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `effects`: one catalogue name, or several joined by `+`.
fn generated(dir: &Path, effects: &str, seed: &str) -> Diagnosis {
    let camp = dir.join("campaign");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_hialpha"));
    cmd.arg("generate").arg(&camp);
    for e in effects.split('+') {
        cmd.args(["--effect", e]);
    }
    let o = cmd
        .args(["--seed", seed, "--coefficients", "cm"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c = read_campaign(&camp).unwrap();
    diagnose(&c, &Options::default()).unwrap()
}

fn names(d: &Diagnosis) -> Vec<&'static str> {
    d.findings.iter().map(|f| f.effect.name()).collect()
}

/// The artefact against the engine and the baseline; its report.json and model.json entries.
fn check_against_engine(d: &Diagnosis, out: &Path) -> CoreArtifact {
    check_against_engine_within(d, out, RMSE_TOLERANCE)
}

fn check_against_engine_within(d: &Diagnosis, out: &Path, tol: f64) -> CoreArtifact {
    let a = core_artifact(d).unwrap();
    let (core, engine, base) = (
        a.rmse_validation_core,
        d.final_scored.rmse_validation,
        d.baseline_scored.rmse_validation,
    );
    println!(
        "{}: findings {:?}, held-out RMSE core artefact {core:.6e}, engine {engine:.6e}, baseline {base:.6e}",
        d.campaign,
        names(d)
    );
    assert!(
        (core - engine).abs() <= tol * engine,
        "core {core} vs engine {engine}"
    );
    assert!(core < 0.75 * base, "core {core} vs baseline {base}");
    write_outputs(d, out).unwrap();
    let r: Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();

    // report.json's fixed keys are rounded to 6 significant digits
    let reported = r["final"]["rmse_validation"].as_f64().unwrap();
    assert!(
        (reported - engine).abs() <= 1e-5 * engine,
        "{reported} vs {engine}"
    );
    // (serde_json's default float parser may miss the last bit)
    let close = |v: &Value, x: f64| (v.as_f64().unwrap() - x).abs() <= 1e-14 * x;
    assert!(close(
        &r["artifact"]["rmse_validation_engine_final"],
        engine
    ));
    assert!(close(&r["artifact"]["rmse_validation_core"], core));
    let m: Value = serde_json::from_slice(&std::fs::read(out.join("model.json")).unwrap()).unwrap();
    assert_eq!(m["format"], "model/1");
    assert_eq!(m["core_model"]["model_rs"], "model.rs");
    assert_eq!(
        m["alpha_grid_rad"].as_array().unwrap().len(),
        a.model.grid.nodes.len()
    );
    a
}

/// Builds `model_rs` into a scratch binary crate that depends on hialpha-core (the file's
/// `crate::...` paths resolve through `use` lines at the crate root) and runs it over `input`;
/// returns one prediction a line.
fn run_compiled(model_rs: &str, kind: usize, coef: &str, levels: bool, input: &str) -> Vec<f64> {
    // The scratch crates share one target directory (hialpha-core is compiled once; cargo's
    // lock serializes the builds) and each is named after its sources, so a test in another
    // thread or process (nextest) can never replace this binary between building and running.
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    std::fs::create_dir_all(d.join("src")).unwrap();
    std::fs::write(d.join("src/model.rs"), model_rs).unwrap();
    // With condition levels each run names its level; the model set is looked up by it.
    let set_of = if levels {
        "generated::aero_set_for_level_f64(level).unwrap()"
    } else {
        "generated::aero_set_f64()"
    };
    let main = format!(
        r#"// model.rs names `crate::aero`, `crate::model`, ...: the crate root provides them.
#[allow(unused_imports)]
use hialpha_core::{{aero, blocks, model, onera, quasi_steady, separation_lag, table}};
use hialpha_core::FlowSample;
#[rustfmt::skip]
#[allow(dead_code, clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
#[path = "model.rs"]
mod generated;
fn main() {{
    let text = std::fs::read_to_string(std::env::args().nth(1).unwrap()).unwrap();
    let mut lines = text.lines();
    while let Some(h) = lines.next() {{
        // is_static n initial_branch level
        let mut h = h.splitn(4, ' ');
        let is_static = h.next().unwrap() == "1";
        let n: usize = h.next().unwrap().parse().unwrap();
        let separated = h.next().unwrap() == "1";
        #[allow(unused_variables)]
        let level = h.next().unwrap();
        let set = {set_of};
        let _: &aero::AeroModelSet<'static, f64> = set;
        let m: &model::CoefficientModel<'static, f64> = set.models[{kind}].as_ref().unwrap().{coef}.as_ref().unwrap();
        let c_m = set.reference_length_m;
        let mut st: Option<model::CoefficientState<f64>> = None;
        let mut t_prev = 0.0;
        for _ in 0..n {{
            let v: Vec<f64> = lines.next().unwrap().split(' ').map(|x| f64::from_bits(u64::from_str_radix(x, 16).unwrap())).collect();
            let s = FlowSample {{ alpha_rad: v[1], alpha_dot_rad_s: v[2], q_rad_s: v[3], airspeed_m_s: v[4], controls_rad: [v[5], v[6], v[7], v[8]] }};
            let y = match (&mut st, is_static) {{
                (Some(x), false) => m.step(x, &s, c_m, v[0] - t_prev).unwrap().value,
                (prev, _) => {{
                    // static points carry the hysteresis branch from point to point
                    let branch = prev.as_ref().map_or(separated, |p| p.hysteresis_separated());
                    let x = m.initial_state_on_branch(&s, c_m, branch).unwrap();
                    let y = x.output().value;
                    st = Some(x);
                    y
                }}
            }};
            t_prev = v[0];
            println!("{{:x}}", y.to_bits());
        }}
    }}
}}
"#
    );
    // FNV-1a of both sources: the same model and program give the same crate name.
    let hash = model_rs
        .bytes()
        .chain(main.bytes())
        .fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        });
    let name = format!("diagnose-artifact-check-{hash:016x}");
    std::fs::write(
        d.join("Cargo.toml"),
        format!(
            "[package]\nname = \"{name}\"\nversion = \"0.0.0\"\nedition = \"2021\"\n\n[dependencies]\nhialpha-core = {{ path = {:?} }}\n\n[workspace]\n",
            root().join("core").canonicalize().unwrap()
        ),
    )
    .unwrap();
    // Same dependency versions as the workspace, and no network.
    std::fs::copy(root().join("Cargo.lock"), d.join("Cargo.lock")).unwrap();
    std::fs::write(d.join("src/main.rs"), main).unwrap();
    std::fs::write(d.join("input.txt"), input).unwrap();
    let o = Command::new(env!("CARGO"))
        .args(["run", "--quiet", "--offline", "--manifest-path"])
        .arg(d.join("Cargo.toml"))
        .arg("--")
        .arg(d.join("input.txt"))
        .env(
            "CARGO_TARGET_DIR",
            root().join("target/diagnose-artifact-check"),
        )
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "compiling model.rs into the core failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .map(|l| f64::from_bits(u64::from_str_radix(l, 16).unwrap()))
        .collect()
}

/// The compiled model.rs against the tool's core predictions on the validation runs.
fn check_compiled(d: &Diagnosis, a: &CoreArtifact, out: &Path) {
    let rs = std::fs::read_to_string(out.join("model.rs")).unwrap();
    let kind = artifact::kind_index(a);
    let mut input = String::new();
    let mut cuts = Vec::new();
    for &i in &d.val {
        let s = &d.series[i];
        let (run, cut) = match &s.warm {
            Some((e, m)) => (e.as_ref(), *m),
            None => (s, 0),
        };
        let level = match &a.condition {
            Some((_, l, _)) => l[a.run_level[i]].name.as_str(),
            None => "-",
        };
        let _ = writeln!(
            input,
            "{} {} {} {level}",
            u8::from(run.is_static()),
            run.len(),
            u8::from(a.run_initial_branch[i])
        );
        for k in 0..run.len() {
            let f = artifact::sample(run, k, &a.control_columns);
            let v = [
                run.t_s[k],
                f.alpha_rad,
                f.alpha_dot_rad_s,
                f.q_rad_s,
                f.airspeed_m_s,
                f.controls_rad[0],
                f.controls_rad[1],
                f.controls_rad[2],
                f.controls_rad[3],
            ];
            let w: Vec<String> = v.iter().map(|x| format!("{:x}", x.to_bits())).collect();
            let _ = writeln!(input, "{}", w.join(" "));
        }
        cuts.push((i, run.len(), cut));
    }
    let got = run_compiled(&rs, kind, &d.coefficient, a.condition.is_some(), &input);
    let mut at = 0;
    let mut compared = 0;
    for (i, n, cut) in cuts {
        let mine = &a.predictions[i];
        let theirs = &got[at + cut..at + n];
        assert_eq!(theirs.len(), mine.len());
        for (k, (x, y)) in theirs.iter().zip(mine).enumerate() {
            assert!(
                (x - y).abs() <= 1e-12 * (1.0 + y.abs()),
                "run {} sample {k}: compiled {x} vs tool {y}",
                d.series[i].id
            );
        }
        compared += mine.len();
        at += n;
    }
    assert_eq!(at, got.len());
    assert!(compared > 1000, "only {compared} samples compared");
}

#[test]
fn example_campaign_artefact_is_the_reported_model_and_compiles_into_the_core() {
    let c = read_campaign(&root().join("examples/campaign")).unwrap();
    let d = diagnose(&c, &Options::default()).unwrap();
    assert_eq!(names(&d), ["separation_lag"]);
    let out = tempfile::tempdir().unwrap();
    let a = check_against_engine(&d, out.path());
    assert_eq!(a.included, ["separation_lag"]);
    assert!(a.not_included.is_empty());
    let rs = std::fs::read_to_string(out.path().join("model.rs")).unwrap();
    assert!(rs.contains("Dynamics::SeparationLag") && rs.contains("pub const TAU1_F64"));
    check_compiled(&d, &a, out.path());
}

#[test]
fn generated_lag_campaign_artefact_matches_the_engine() {
    let t = tempfile::tempdir().unwrap();
    let d = generated(t.path(), "separation_lag:tau1=4", "3");
    assert_eq!(names(&d), ["separation_lag"]);
    let a = check_against_engine(&d, &t.path().join("out"));
    let l = a.model.lag.as_ref().unwrap();
    let hialpha_train::diagnose::structure::Effect::SeparationLag { tau1, tau2, .. } =
        d.findings[0].effect
    else {
        unreachable!()
    };
    assert_eq!((l.tau1, l.tau2), (tau1, tau2));
}

#[test]
fn a_delay_is_the_core_delay_block_and_compiles() {
    let t = tempfile::tempdir().unwrap();
    let d = generated(t.path(), "time_delay:delay_s=0.03", "2");
    assert_eq!(names(&d), ["time_delay"]);
    let out = t.path().join("out");
    let a = check_against_engine(&d, &out);
    assert_eq!(a.included, ["time_delay"]);
    assert!(a.delay_s.is_some() && a.not_included.is_empty());
    let rs = std::fs::read_to_string(out.join("model.rs")).unwrap();
    assert!(rs.contains(".with_delay(DelayParams { delay_s: CM_DELAY_S_F64 })"));
    assert!(rs.contains(".with_delay(DelayParams { delay_s: CM_DELAY_S_F32 })"));
    check_compiled(&d, &a, &out);
}

#[test]
fn a_hysteresis_is_the_core_hysteresis_block_and_compiles() {
    let t = tempfile::tempdir().unwrap();
    let d = generated(t.path(), "static_hysteresis", "1");
    assert_eq!(names(&d), ["static_hysteresis"]);
    let out = t.path().join("out");
    let a = check_against_engine_within(&d, &out, BLOCK_RMSE_TOLERANCE);
    assert_eq!(a.included, ["static_hysteresis"]);
    assert!(a.not_included.is_empty());
    let h = a.blocks.hysteresis.as_ref().unwrap();
    let hialpha_train::diagnose::structure::Effect::StaticHysteresis {
        alpha_up_rad,
        alpha_down_rad,
        ..
    } = &d.findings[0].effect
    else {
        unreachable!()
    };
    assert_eq!(
        (h.alpha_up_rad, h.alpha_down_rad),
        (*alpha_up_rad, *alpha_down_rad)
    );
    // Some validation runs start on the separated branch inside the band, others attached:
    // both initial branches are exercised (static runs carry theirs point to point).
    assert!(
        d.val.iter().any(|&i| a.run_initial_branch[i])
            || d.train.iter().any(|&i| a.run_initial_branch[i])
    );
    let rs = std::fs::read_to_string(out.join("model.rs")).unwrap();
    assert!(rs.contains(".with_hysteresis(HysteresisParams {"));
    assert!(rs.contains("alpha_up_rad: CM_HYSTERESIS_ALPHA_UP_RAD_F32,"));
    let m: Value = serde_json::from_slice(&std::fs::read(out.join("model.json")).unwrap()).unwrap();
    assert_eq!(
        m["blocks"]["static_hysteresis"]["alpha_up_rad"].as_f64(),
        Some(*alpha_up_rad)
    );
    check_compiled(&d, &a, &out);
}

#[test]
fn a_control_effect_is_the_core_control_block_and_compiles() {
    let t = tempfile::tempdir().unwrap();
    let d = generated(t.path(), "control_effect", "1");
    assert_eq!(names(&d), ["control_effect"]);
    let out = t.path().join("out");
    let a = check_against_engine_within(&d, &out, BLOCK_RMSE_TOLERANCE);
    assert_eq!(a.included, ["control_effect"]);
    assert!(a.not_included.is_empty());
    assert_eq!(a.control_columns, [("canard_deg".to_string(), 0)]);
    let m: Value = serde_json::from_slice(&std::fs::read(out.join("model.json")).unwrap()).unwrap();
    assert_eq!(m["blocks"]["controls"][0]["column"], "canard_deg");
    assert_eq!(m["blocks"]["controls"][0]["controls_rad_index"], 0);
    let rs = std::fs::read_to_string(out.join("model.rs")).unwrap();
    assert!(rs.contains(".with_controls(&CM_CONTROLS_F64)"));
    assert!(rs.contains("Control column canard_deg is `controls_rad[0]`"));
    check_compiled(&d, &a, &out);
}

#[test]
fn a_condition_effect_is_one_model_per_level_and_compiles() {
    let t = tempfile::tempdir().unwrap();
    let d = generated(t.path(), "condition_effect", "1");
    assert_eq!(names(&d), ["condition_effect"]);
    let out = t.path().join("out");
    let a = check_against_engine_within(&d, &out, BLOCK_RMSE_TOLERANCE);
    assert_eq!(a.included, ["condition_effect"]);
    let (key, levels, default) = a.condition.as_ref().unwrap();
    assert!(levels.len() >= 2);
    // the validation runs use more than one level's model
    let mut used: Vec<usize> = d.val.iter().map(|&i| a.run_level[i]).collect();
    used.sort();
    used.dedup();
    assert!(used.len() >= 2, "validation levels {used:?}");
    let m: Value = serde_json::from_slice(&std::fs::read(out.join("model.json")).unwrap()).unwrap();
    assert_eq!(m["condition_levels"]["key"], key.as_str());
    assert_eq!(
        m["condition_levels"]["default"],
        levels[*default].name.as_str()
    );
    let rs = std::fs::read_to_string(out.join("model.rs")).unwrap();
    assert!(rs.contains("pub static CONDITION_LEVELS: [&str;"));
    assert!(rs.contains("pub fn aero_set_for_level_f32(level: &str)"));
    check_compiled(&d, &a, &out);
}

#[test]
fn a_balance_filter_is_the_core_filter_block_and_compiles() {
    let t = tempfile::tempdir().unwrap();
    let d = generated(t.path(), "measurement_dynamics", "1");
    assert_eq!(names(&d), ["measurement_dynamics"]);
    let out = t.path().join("out");
    let a = check_against_engine(&d, &out);
    assert_eq!(a.included, ["measurement_dynamics"]);
    assert!(a.filter.is_some() && a.not_included.is_empty());
    let rs = std::fs::read_to_string(out.join("model.rs")).unwrap();
    assert!(rs.contains(".with_filter(FilterParams {"));
    assert!(rs.contains("natural_frequency_hz: CM_FILTER_NATURAL_FREQUENCY_HZ_F64,"));
    assert!(rs.contains("damping_ratio: CM_FILTER_DAMPING_RATIO_F32,"));
    check_compiled(&d, &a, &out);
}

/// Measured data (OSU S809, Cl): the artefact's core model against the engine. All runs: the
/// roughness (condition `surface`) is one model per surface level; clean Re 1e6 runs: the
/// named dynamic stall. Every finding is accounted for (held or named as not included), the
/// core RMSE is the engine's for the structure it holds (the final one when nothing is left
/// out), and both are clearly below the baseline.
#[test]
fn measured_osu_artefact_against_the_engine() {
    let shared = std::env::var_os("HIALPHA_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("../shared"));
    let all = read_campaign(&shared.join("data/osu-s809")).unwrap();
    let opts = Options {
        coefficient: Some("cl".into()),
        ..Options::default()
    };
    let mut clean = all.clone();
    clean.runs.retain(|r| {
        let is_clean = matches!(r.conditions.get("surface"),
            Some(hialpha_train::campaign::ConditionValue::Text(s)) if s == "clean");
        let re = match r.conditions.get("reynolds") {
            Some(hialpha_train::campaign::ConditionValue::Number(v)) => *v,
            _ => 0.0,
        };
        is_clean && (0.9e6..1.1e6).contains(&re)
    });
    for (label, c) in [("all runs", all), ("clean Re 1e6", clean)] {
        let d = diagnose(&c, &opts).unwrap();
        let a = core_artifact(&d).unwrap();
        println!(
            "OSU {label}: findings {:?}; core artefact {:.6e} (holds {:?}, not {:?}), engine same structure {:.6e}, engine final {:.6e}, baseline {:.6e}",
            names(&d),
            a.rmse_validation_core,
            a.included,
            a.not_included.iter().map(|o| o.effect.as_str()).collect::<Vec<_>>(),
            a.engine_scored.rmse_validation,
            d.final_scored.rmse_validation,
            d.baseline_scored.rmse_validation
        );
        let mut named: Vec<&str> = a
            .included
            .iter()
            .map(String::as_str)
            .chain(a.not_included.iter().map(|o| o.effect.as_str()))
            .collect();
        named.sort();
        named.dedup();
        let mut found = names(&d);
        found.sort();
        found.dedup();
        assert_eq!(named, found, "{label}");
        assert!(
            (a.rmse_validation_core - a.engine_scored.rmse_validation).abs()
                <= RMSE_TOLERANCE * a.engine_scored.rmse_validation,
            "{label}"
        );
        assert!(
            a.rmse_validation_core < 0.75 * d.baseline_scored.rmse_validation,
            "{label}"
        );
        if a.not_included.is_empty() {
            let e = d.final_scored.rmse_validation;
            assert!(
                (a.rmse_validation_core - e).abs() <= RMSE_TOLERANCE * e,
                "{label}"
            );
        }
        if label == "all runs" {
            // the roughness is a model per surface level
            assert!(a.included.iter().any(|e| e == "condition_effect"));
            let (key, levels, _) = a.condition.as_ref().unwrap();
            assert_eq!(key, "surface");
            assert!(levels.len() >= 2);
        }
    }
}

/// Largest ratio of the ONERA artefact's held-out RMSE to the engine's on the second-order
/// stall campaign. The core's ONERA form is not the engine's: its damping is one constant
/// (`s + sigma`) where the engine has a table `C_q(alpha)`, it has no convective delay tau2, and
/// its stall part's coefficients depend on the amplitude; so the refit cannot reproduce the
/// engine and the bound is what was measured (seed 1: 3.54e-3 against 3.23e-3, ratio 1.094)
/// with some margin, still far below the baseline (6.12e-3).
const ONERA_RMSE_RATIO: f64 = 1.15;

/// The engine's second-order stall becomes the core's ONERA model (kind 4), refitted through
/// the core step on the training runs, here beside a condition effect: one ONERA model per
/// condition level (shared scalars, each level's own C_st and C_lin = C_st - D); the compiled
/// model.rs reproduces every level.
#[test]
fn a_second_order_stall_is_a_refitted_onera_model_per_condition_level_and_compiles() {
    let t = tempfile::tempdir().unwrap();
    let d = generated(t.path(), "second_order_stall+condition_effect", "1");
    let mut found = names(&d);
    found.sort();
    assert_eq!(found, ["condition_effect", "second_order_stall"]);
    let out = t.path().join("out");
    let a = check_against_engine_within(&d, &out, ONERA_RMSE_RATIO - 1.0);
    let mut held = a.included.clone();
    held.sort();
    assert_eq!(held, ["condition_effect", "second_order_stall"]);
    assert!(a.onera.is_some() && a.not_included.is_empty());
    assert_eq!(artifact::kind_index(&a), 4);
    let (_, levels, _) = a.condition.as_ref().unwrap();
    assert!(levels.len() >= 2);
    let on = &a.onera.as_ref().unwrap().coefficients[0];
    for l in levels {
        // each level's ONERA tables differ from the default's by the level's static shift only
        let shift: Vec<f64> = l
            .c_static
            .iter()
            .zip(&on.c_static)
            .map(|(a, b)| a - b)
            .collect();
        for ((lin, lin0), s) in l.c_linear.iter().zip(&on.c_linear).zip(&shift) {
            assert!((lin - lin0 - s).abs() < 1e-12, "level {}", l.name);
        }
    }
    assert!(levels.iter().any(|l| l.c_static != on.c_static));
    let m: Value = serde_json::from_slice(&std::fs::read(out.join("model.json")).unwrap()).unwrap();
    assert_eq!(m["model"], "onera");
    assert!(m["onera"]["parameters"]["r0"].as_f64().unwrap().is_finite());
    assert!(m["condition_levels"]["levels"][1]["c_linear"].is_array());
    let rs = std::fs::read_to_string(out.join("model.rs")).unwrap();
    assert!(rs.contains("Dynamics::Onera(OneraParams {"));
    assert!(rs.contains("_LINEAR_LEVEL1_F64"));
    println!(
        "second-order stall + condition campaign: ONERA artefact {:.6e}, engine final {:.6e} (ratio {:.4}), baseline {:.6e}",
        a.rmse_validation_core,
        d.final_scored.rmse_validation,
        a.rmse_validation_core / d.final_scored.rmse_validation,
        d.baseline_scored.rmse_validation
    );
    check_compiled(&d, &a, &out);
}

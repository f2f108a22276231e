//! The core's shipped default model (core/src/default_model.rs) is the model.rs that
//! `hialpha identify examples/campaign --model all --emit-default core/src/default_model.rs`
//! writes: regenerating it gives the same bytes (training is deterministic), and the compiled
//! set reproduces the tool's own predictions to 1e-12 for all five kinds (quasi_steady,
//! state_space, ff, rnn, onera), through `CoefficientModel` and through `AeroModel` (what the
//! FMU, the C ABI and the firmware call), in f64; the f32 set stays close to it.

#![allow(clippy::needless_range_loop)] // samples indexed in step with several series

use hialpha_core::aero::{AeroInput, AeroModel, ModelKind};
use hialpha_core::default_model::{aero_set_f32, aero_set_f64};
use hialpha_core::model::CoefficientModel;
use hialpha_train::campaign::read_campaign;
use hialpha_train::identify::{self, data::Series, networks, tables::predict_with, Which};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn default_model_regenerates_identically_and_reproduces_the_tool() {
    let c = read_campaign(&root().join("examples/campaign")).unwrap();
    let all: Vec<usize> = (0..c.runs.len()).collect();
    let coefs = identify::coefficients_for(&c, &[]).unwrap();
    let id = identify::identify(&c, &all, &coefs, Which::parse("all").unwrap()).unwrap();
    let text = identify::default_model_text(&c, &id).unwrap();
    let on_disk = std::fs::read_to_string(root().join("core/src/default_model.rs")).unwrap();
    assert!(
        text == on_disk,
        "core/src/default_model.rs is not what `hialpha identify` makes of examples/campaign; regenerate with\n  {}",
        identify::DEFAULT_MODEL_COMMAND
    );

    let set = aero_set_f64();
    let set32 = aero_set_f32();
    let c_m = set.reference_length_m;
    assert_eq!(c_m, c.reference_length_m);
    let ss = &id.state_space.as_ref().unwrap().model;
    let qs = &id.quasi_steady.model;
    let on = id.onera.as_ref().unwrap();
    type Tool<'a> = Box<dyn Fn(usize, &Series) -> Vec<f64> + 'a>;
    let tools: Vec<(ModelKind, Tool)> = vec![
        (
            ModelKind::QuasiSteady,
            Box::new(|j, s| qs.predict(j, s).unwrap()),
        ),
        (
            ModelKind::StateSpace,
            Box::new(|j, s| ss.predict(j, s).unwrap()),
        ),
        (
            ModelKind::FeedForward,
            Box::new(|j, s| networks::predict_ff_core(&id.ff[j].weights, s, c_m).unwrap()),
        ),
        (
            ModelKind::Recurrent,
            Box::new(|j, s| networks::predict_rnn_core(&id.rnn[j], s, c_m).unwrap()),
        ),
        (ModelKind::Onera, Box::new(|j, s| on.predict(j, s).unwrap())),
    ];
    let pick = |kind: ModelKind, name: &str| -> CoefficientModel<'static, f64> {
        let cs = set.get(kind).unwrap();
        match name {
            "cl" => cs.cl,
            "cd" => cs.cd,
            _ => cs.cm,
        }
        .unwrap()
    };
    let mut compared = 0usize;
    let mut worst32 = [0.0f64; 5];
    for s in identify::dynamic_series(&c, &all, &coefs) {
        for (kind, tool) in &tools {
            let mut own = Vec::new();
            for (j, name) in coefs.iter().enumerate() {
                let compiled = predict_with(&pick(*kind, name), &s, c_m).unwrap();
                let mine = tool(j, &s);
                assert_eq!(compiled.len(), mine.len());
                for (k, (a, b)) in compiled.iter().zip(&mine).enumerate() {
                    assert!(
                        (a - b).abs() <= 1e-12,
                        "{} {name} {kind:?} sample {k}: compiled {a} vs tool {b}",
                        s.id
                    );
                }
                compared += compiled.len();
                own.push(mine);
            }
            // The same through AeroModel, f64 and f32 (the pitch rig: q from the campaign).
            let mut am = AeroModel::new(set, *kind).unwrap();
            let mut am32 = AeroModel::new(set32, *kind).unwrap();
            for k in 0..s.len() {
                let inp = AeroInput {
                    alpha_rad: s.alpha_rad[k],
                    q_rad_s: s.q_rad_s[k],
                    airspeed_m_s: s.airspeed_m_s[k],
                    canard_rad: 0.0,
                };
                let inp32 = AeroInput {
                    alpha_rad: inp.alpha_rad as f32,
                    q_rad_s: inp.q_rad_s as f32,
                    airspeed_m_s: inp.airspeed_m_s as f32,
                    canard_rad: 0.0,
                };
                let (o, o32) = if k == 0 {
                    (am.reset(&inp).unwrap(), am32.reset(&inp32).unwrap())
                } else {
                    let dt = s.t_s[k] - s.t_s[k - 1];
                    (
                        am.step(&inp, dt).unwrap(),
                        am32.step(&inp32, dt as f32).unwrap(),
                    )
                };
                for (j, name) in coefs.iter().enumerate() {
                    let (v, v32) = match name.as_str() {
                        "cl" => (o.cl, o32.cl),
                        "cd" => (o.cd, o32.cd),
                        _ => (o.cm, o32.cm),
                    };
                    // At k = 0 AeroModel starts from rest, as the tool's simulation does.
                    assert!(
                        (v - own[j][k]).abs() <= 1e-12,
                        "{} AeroModel {kind:?} {name} at {k}: {v} vs {}",
                        s.id,
                        own[j][k]
                    );
                    let w = &mut worst32[kind.index()];
                    *w = w.max((f64::from(v32) - v).abs());
                }
            }
        }
    }
    assert!(compared > 5 * 3 * 10_000, "{compared}");
    eprintln!("f32 set vs f64, worst |difference| by kind: {worst32:?}");
    for (k, w) in worst32.iter().enumerate() {
        assert!(*w < 2e-3, "kind {k}: f32 departs from f64 by {w}");
    }
}

//! The model.rs that `hialpha identify` emits compiles into the core unchanged and reproduces
//! the tool's own predictions; regenerating it from the example campaign gives the same bytes.
//!
//! examples/campaign/identified/model.rs was written by
//! `hialpha identify examples/campaign --model all --out examples/campaign/identified`.
//! It is compiled here as a module whose `crate::aero`, `crate::model`, ... paths resolve to the
//! core (the shims below), exactly as the core compiles its default_model.rs.

#![allow(clippy::needless_range_loop)]

mod aero {
    pub use hialpha_core::aero::*;
}
mod model {
    pub use hialpha_core::model::*;
}
mod quasi_steady {
    pub use hialpha_core::quasi_steady::*;
}
mod separation_lag {
    pub use hialpha_core::separation_lag::*;
}
mod table {
    pub use hialpha_core::table::*;
}

#[rustfmt::skip]
#[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal, dead_code)]
#[path = "../../examples/campaign/identified/model.rs"]
mod emitted;

use hialpha_core::aero::{AeroInput, AeroModel, ModelKind};
use hialpha_train::campaign::read_campaign;
use hialpha_train::identify::{self, tables::predict_with, Which};
use std::path::PathBuf;

fn example() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/campaign")
}

#[test]
fn emitted_model_reproduces_the_tools_predictions_and_regenerates_identically() {
    let c = read_campaign(&example()).unwrap();
    let all: Vec<usize> = (0..c.runs.len()).collect();
    let coefs = identify::coefficients_for(&c, &[]).unwrap();
    let which = Which::parse("all").unwrap();
    let id = identify::identify(&c, &all, &coefs, which).unwrap();
    let text = identify::model_rs_text(&c, &id, which).unwrap();
    let on_disk = std::fs::read_to_string(example().join("identified/model.rs")).unwrap();
    assert!(text == on_disk, "regenerated model.rs differs from examples/campaign/identified/model.rs; rerun the identify command in its header");

    let set = emitted::aero_set_f64();
    let set32 = emitted::aero_set_f32();
    assert_eq!(set.reference_length_m, c.reference_length_m);
    let ss = &id.state_space.as_ref().unwrap().model;
    let qs_tools: Vec<(ModelKind, &identify::tables::TableModel)> = vec![
        (ModelKind::StateSpace, ss),
        (ModelKind::QuasiSteady, &id.quasi_steady.model),
    ];
    let mut compared = 0usize;
    let mut worst32: f64 = 0.0;
    for s in identify::dynamic_series(&c, &all, &coefs) {
        for (kind, tool) in &qs_tools {
            let cs = set.get(*kind).unwrap();
            for (j, name) in coefs.iter().enumerate() {
                let m = match name.as_str() {
                    "cl" => cs.cl,
                    "cd" => cs.cd,
                    _ => cs.cm,
                }
                .unwrap();
                let compiled = predict_with(&m, &s, set.reference_length_m).unwrap();
                let own = tool.predict(j, &s).unwrap();
                for (a, b) in compiled.iter().zip(&own) {
                    assert!(
                        (a - b).abs() <= 1e-12,
                        "{} {name} {kind:?}: {a} vs {b}",
                        s.id
                    );
                }
                compared += compiled.len();
            }
        }
        // The compiled set through the core's AeroModel (what FMU, C ABI and firmware call),
        // in f64 and in f32: same result as the coefficient models on this pure-pitch rig.
        let mut am = AeroModel::new(set, ModelKind::StateSpace).unwrap();
        let mut am32 = AeroModel::new(set32, ModelKind::StateSpace).unwrap();
        let ss_cm = ss.predict(ss.index_of("cm").unwrap(), &s).unwrap();
        for k in 0..s.len() {
            let inp = AeroInput {
                alpha_rad: s.alpha_rad[k],
                q_rad_s: s.q_rad_s[k],
                airspeed_m_s: s.airspeed_m_s[k],
                canard_rad: 0.0,
            };
            let inp32 = AeroInput {
                alpha_rad: s.alpha_rad[k] as f32,
                q_rad_s: s.q_rad_s[k] as f32,
                airspeed_m_s: s.airspeed_m_s[k] as f32,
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
            if k > 0 {
                assert!(
                    (o.cm - ss_cm[k]).abs() <= 1e-12,
                    "{} AeroModel cm at {k}: {} vs {}",
                    s.id,
                    o.cm,
                    ss_cm[k]
                );
            }
            worst32 = worst32.max((o32.cm as f64 - o.cm).abs());
        }
    }
    assert!(compared > 100_000, "{compared}");
    assert!(worst32 < 1e-4, "f32 set departs from f64 by {worst32}");
}

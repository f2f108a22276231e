//! The extended model as an artefact: the diagnosis's final model expressed as a core model
//! (`hialpha_core::model::CoefficientModel`), evaluated through the core on every run, and
//! written as `model.json` and `model.rs` in the form `hialpha identify` writes (the shared
//! emitter, [`crate::emit::model_rs`]), so the FMU and the C ABI can be built with exactly the
//! model the report justifies.
//!
//! # From the diagnosis structure to the core form
//! The engine's model is `C = C_st(a) + C_q(a) q_hat + sum_e T_e(a) z_e(t)` with piecewise-linear
//! tables on two grids (the static table's own and the coarse grid of the linear tables). The
//! core artefact puts every table on the union of both grids, which represents each
//! piecewise-linear table exactly (both clamp at their ends). Then:
//! - no dynamic finding: the core's quasi-steady model (kind 0), `C_st + C_q q_hat` with
//!   `C_alpha_dot = 0` (the engine's damping is one table against q_hat);
//! - a separation lag: the core's Goman-Khrabrov model (kind 1),
//!   `tau1 dx/dt + x = x0(a - tau2 c/V da/dt)`, `C = C_st + c_delta (x - x0(a)) + C_q q_hat`,
//!   with tau1, tau2 in c/V as found and the engine's table T_lag as c_delta. The engine's x0 is a
//!   logistic; the core's is a table, so the logistic is sampled on the union grid refined to
//!   [`X0_STEP_DEG`] across its transition (the one approximation of the artefact; the tests bound
//!   the RMSE difference it makes).
//!
//! - a time delay / a measurement dynamics finding: the core's delay block
//!   (`DelayParams { delay_s }`) / second-order filter block (`FilterParams`), applied after the
//!   dynamics as in the engine's `C_meas = H[C_aero(t - d)]`. The shared emitter writes
//!   dynamics only, so these two are added to its text in its own form (constants
//!   `DELAY_S_F64`, `FILTER_NATURAL_FREQUENCY_HZ_F64`, `FILTER_DAMPING_RATIO_F64` and F32, and
//!   `.with_delay(..)` / `.with_filter(..)` on the model literal), see [`model_rs`].
//!
//! Not expressed (listed in model.json under `core_model.not_included` with the reason):
//! static hysteresis and control increments (core blocks exist, but their table forms are not
//! mapped here, and the core's steady state cannot carry a hysteresis branch along a sequence
//! of static points as the engine does), condition increments (one model per condition level;
//! model.rs holds one), and the engine's second-order stall (a linear second-order filter of
//! `(1 - x0(a - tau2 c/V da/dt)) (c0 + c1 u + c2 u^2)`, not the core's ONERA form, which filters
//! `C_lin - C_st` of alpha with amplitude-dependent coefficients and which the emitter only takes
//! as an ONERA model fitted by `identify`). The artefact is then the engine's structure without
//! them, its linear tables refitted on the training runs by the engine, and its own held-out
//! RMSE is reported beside the engine's final one (report.json key `artifact`).

use super::engine::Diagnosis;
use super::prep::Series;
use super::report::final_model_name;
use super::search::{Data, Scored};
use super::structure::{x0_logistic, ConditionCoding, Effect, Structure};
use crate::emit::model_rs::{render, EmitSet, FORM_DOC};
use crate::identify::grid::Grid as CoreGrid;
use crate::identify::tables::{CoefficientTables, Form, LagTables, TableModel};
use hialpha_core::blocks::delay::DelayParams;
use hialpha_core::blocks::filter::FilterParams;
use hialpha_core::model::CoefficientModel;
use hialpha_core::FlowSample;
use serde_json::{json, Value};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Node spacing (deg) of the x0 table across the logistic's transition (alpha_star +- 6 widths).
pub const X0_STEP_DEG: f64 = 0.25;

/// A finding of the diagnosis that the core artefact does not hold, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Omitted {
    /// Catalogue name of the effect.
    pub effect: String,
    /// Why it is not in model.rs.
    pub reason: String,
}

/// The final model in the core's form, with its core-evaluated predictions.
#[derive(Debug, Clone)]
pub struct CoreArtifact {
    /// The table model (one coefficient) the emitter writes.
    pub model: TableModel,
    /// The core's pure delay block (s), when the final model has a time delay.
    pub delay_s: Option<f64>,
    /// The core's measurement filter block (natural frequency Hz, damping ratio).
    pub filter: Option<(f64, f64)>,
    /// Catalogue names of the findings the core model holds.
    pub included: Vec<String>,
    /// Findings left out, with the reason.
    pub not_included: Vec<Omitted>,
    /// The engine's score of the structure the artefact expresses (the final model itself when
    /// nothing is left out, else that structure refitted without the omitted findings).
    pub engine_scored: Scored,
    /// Core-evaluated prediction of every run (same order as `Diagnosis::series`).
    pub predictions: Vec<Vec<f64>>,
    /// Held-out RMSE of the core predictions: sqrt(mean over validation runs of each run's MSE).
    pub rmse_validation_core: f64,
    /// Per-validation-run MSE of the core predictions, in `Diagnosis::val` order.
    pub val_mse_core: Vec<f64>,
}

fn omission_reason(e: &Effect) -> Option<String> {
    let blocks =
        "the shared model.rs emitter (train/src/emit) writes no blocks, and this block's table form is not mapped onto the core's here";
    match e {
        Effect::SeparationLag { .. } => None,
        Effect::TimeDelay { .. } | Effect::MeasurementDynamics { .. } => None,
        Effect::StaticHysteresis { .. } => {
            Some(format!("{blocks} (core::blocks::hysteresis exists; its steady state cannot carry the branch along a sequence of static points as the diagnosis does)"))
        }
        Effect::ControlEffect { .. } => {
            Some(format!("{blocks} (core::blocks::control exists)"))
        }
        Effect::ConditionEffect { coding, .. } => Some(match coding {
            ConditionCoding::Levels { .. } => {
                "a condition increment needs one model per condition level; model.rs holds one model".into()
            }
            ConditionCoding::Numeric { .. } => {
                "a numeric condition is not an input of the core model".into()
            }
        }),
        Effect::SecondOrderStall { .. } => Some(
            "the engine's second-order stall filters (1 - x0(a - tau2 c/V da/dt)) times a quadratic in alpha; the core's ONERA form filters C_lin - C_st of alpha (no tau2) with amplitude-dependent coefficients, and the emitter only takes an ONERA model fitted by `identify`, so it is not mapped".into(),
        ),
    }
}

/// The union of the static and coarse grids, refined across the x0 transition; sorted,
/// nodes closer than 1e-9 rad merged.
fn union_grid(st: &Structure) -> Vec<f64> {
    let mut v: Vec<f64> = st
        .c_static
        .grid
        .nodes
        .iter()
        .chain(&st.grid.nodes)
        .copied()
        .collect();
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    for e in &st.effects {
        if let Effect::SeparationLag {
            alpha_star_rad,
            width_rad,
            ..
        } = e
        {
            let a = (alpha_star_rad - 6.0 * width_rad).max(lo);
            let b = (alpha_star_rad + 6.0 * width_rad).min(hi);
            let n = ((b - a) / (X0_STEP_DEG * DEG)).ceil().max(0.0) as usize;
            for k in 0..=n {
                let x = a + (b - a) * k as f64 / n.max(1) as f64;
                v.push(x);
            }
        }
    }
    v.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::with_capacity(v.len());
    for x in v {
        if out.last().is_none_or(|l| x - l > 1e-9) {
            out.push(x);
        }
    }
    out
}

/// The table model of a structure whose only effects are separation lags (at most one).
fn table_model(d: &Diagnosis, st: &Structure, theta: &[f64]) -> anyhow::Result<TableModel> {
    let nodes = union_grid(st);
    let layout = st.table_layout();
    let tab = |label: &str| -> anyhow::Result<Vec<f64>> {
        let (_, start, len) = layout.iter().find(|(n, _, _)| n == label).ok_or_else(|| {
            anyhow::anyhow!("model artefact: no table {label:?} in the structure")
        })?;
        let v = &theta[*start..start + len];
        Ok(nodes.iter().map(|a| st.grid.eval(v, *a)).collect())
    };
    let c_static: Vec<f64> = nodes.iter().map(|a| st.c_static.eval(*a)).collect();
    let c_q = tab("c_q")?;
    let lag = st.effects.iter().find_map(|e| match e {
        Effect::SeparationLag {
            tau1,
            tau2,
            alpha_star_rad,
            width_rad,
        } => Some(LagTables {
            x0: nodes
                .iter()
                .map(|a| x0_logistic(*a, *alpha_star_rad, *width_rad))
                .collect(),
            tau1: *tau1,
            tau2: *tau2,
            alpha_star_rad: *alpha_star_rad,
            width_rad: *width_rad,
        }),
        _ => None,
    });
    let (form, c_delta) = match &lag {
        Some(_) => (Form::SeparationLag, tab("separation_lag c_delta")?),
        None => (Form::QuasiSteady, Vec::new()),
    };
    let n = nodes.len();
    Ok(TableModel {
        form,
        grid: CoreGrid { nodes },
        reference_length_m: d.reference_length_m,
        coefficients: vec![CoefficientTables {
            name: d.coefficient.clone(),
            c_static,
            c_q,
            c_alpha_dot: if form == Form::QuasiSteady {
                vec![0.0; n]
            } else {
                Vec::new()
            },
            c_delta,
        }],
        lag,
    })
}

/// The core sample at k of a diagnosis series (q from q_hat = q c / (2 V)).
fn sample(s: &Series, k: usize) -> FlowSample<f64> {
    FlowSample {
        alpha_rad: s.alpha_rad[k],
        alpha_dot_rad_s: s.alpha_dot_rad_s[k],
        q_rad_s: 2.0 * s.q_hat[k] / s.c_over_v_s[k],
        airspeed_m_s: s.airspeed_m_s[k],
        controls_rad: [0.0; 4],
    }
}

/// Simulates a core model over one diagnosis run as a simulator would: a static run is a set
/// of steady points (the steady state at each sample); a dynamic run starts in the steady
/// state at its first sample (after the engine's warm-up periods, when the run has them, so
/// both see the same history) and takes one core step a sample.
pub fn predict_core(
    m: &CoefficientModel<'_, f64>,
    s: &Series,
    c_m: f64,
) -> anyhow::Result<Vec<f64>> {
    let (run, cut) = match &s.warm {
        Some((ext, n)) => (ext.as_ref(), *n),
        None => (s, 0),
    };
    let err = |k: usize, e: hialpha_core::StepError| {
        anyhow::anyhow!("run {} sample {k}: core step: {e:?}", s.id)
    };
    let mut out = Vec::with_capacity(run.len());
    if run.is_static() {
        for k in 0..run.len() {
            let st = m
                .initial_state(&sample(run, k), c_m)
                .map_err(|e| err(k, e))?;
            out.push(st.output().value);
        }
    } else {
        let mut st = m
            .initial_state(&sample(run, 0), c_m)
            .map_err(|e| err(0, e))?;
        out.push(st.output().value);
        for k in 1..run.len() {
            let dt = run.t_s[k] - run.t_s[k - 1];
            let o = m
                .step(&mut st, &sample(run, k), c_m, dt)
                .map_err(|e| err(k, e))?;
            out.push(o.value);
        }
    }
    Ok(out.split_off(cut))
}

/// The dynamics with the core's delay and measurement-filter blocks (in the core's order:
/// dynamics, then delay, then filter, as the engine's `H[C_aero(t - d)]`).
pub fn with_blocks<'a>(
    m: CoefficientModel<'a, f64>,
    delay_s: Option<f64>,
    filter: Option<(f64, f64)>,
) -> CoefficientModel<'a, f64> {
    let m = match delay_s {
        Some(d) => m.with_delay(DelayParams { delay_s: d }),
        None => m,
    };
    match filter {
        Some((f, z)) => m.with_filter(FilterParams {
            natural_frequency_hz: f,
            damping_ratio: z,
        }),
        None => m,
    }
}

/// Adds the delay and filter blocks to the emitter's text. The shared emitter writes no blocks,
/// so its output is extended here, in its own form: `DELAY_S_F64`, `FILTER_NATURAL_FREQUENCY_HZ_F64`
/// and `FILTER_DAMPING_RATIO_F64` (and F32) constants, `use` lines, and `.with_delay(..)` /
/// `.with_filter(..)` on the coefficient's `CoefficientModel::new(..)` of both float types.
fn add_blocks(text: &str, coef: &str, a: &CoreArtifact) -> anyhow::Result<String> {
    if a.delay_s.is_none() && a.filter.is_none() {
        return Ok(text.to_string());
    }
    let mut uses = String::new();
    if a.delay_s.is_some() {
        uses.push_str("use crate::blocks::delay::DelayParams;\n");
    }
    if a.filter.is_some() {
        uses.push_str("use crate::blocks::filter::FilterParams;\n");
    }
    let anchor = "use crate::model::{CoefficientModel, Dynamics};\n";
    anyhow::ensure!(
        text.contains(anchor),
        "model.rs: the emitter's text has no line {anchor:?}"
    );
    let mut out = text.replacen(anchor, &format!("{uses}{anchor}"), 1);
    for (ty, suffix) in [("f64", "F64"), ("f32", "F32")] {
        let mut consts = String::new();
        let num = |v: f64| {
            if ty == "f32" {
                format!("{:?}", v as f32)
            } else {
                format!("{v:?}")
            }
        };
        if let Some(dl) = a.delay_s {
            consts.push_str(&format!(
                "/// Pure time delay (s) of the diagnosis's time_delay finding.\npub const DELAY_S_{suffix}: {ty} = {};\n",
                num(dl)
            ));
        }
        if let Some((f, z)) = a.filter {
            consts.push_str(&format!(
                "/// Measurement filter natural frequency (Hz) of the diagnosis's measurement_dynamics finding.\npub const FILTER_NATURAL_FREQUENCY_HZ_{suffix}: {ty} = {};\n/// Measurement filter damping ratio.\npub const FILTER_DAMPING_RATIO_{suffix}: {ty} = {};\n",
                num(f),
                num(z)
            ));
        }
        let scalar_anchor = format!("pub const REFERENCE_LENGTH_M_{suffix}: {ty} = ");
        let at = out
            .find(&scalar_anchor)
            .and_then(|i| out[i..].find('\n').map(|j| i + j + 1))
            .ok_or_else(|| {
                anyhow::anyhow!("model.rs: no {scalar_anchor:?} in the emitter's text")
            })?;
        out.insert_str(at, &consts);
        let mut blocks = String::new();
        if a.delay_s.is_some() {
            blocks.push_str(&format!(
                ".with_delay(DelayParams {{ delay_s: DELAY_S_{suffix} }})"
            ));
        }
        if a.filter.is_some() {
            blocks.push_str(&format!(
                ".with_filter(FilterParams {{ natural_frequency_hz: FILTER_NATURAL_FREQUENCY_HZ_{suffix}, damping_ratio: FILTER_DAMPING_RATIO_{suffix} }})"
            ));
        }
        // The coefficient's model literal of this float type: from `coef: Some(CoefficientModel::new(`
        // to the first line `        }))),` after a `Table1::<ty>` line.
        let open = format!("        {coef}: Some(CoefficientModel::new(");
        let mut from = 0;
        let mut done = false;
        while let Some(i) = out[from..].find(&open).map(|i| i + from) {
            let close = "\n        }))),\n";
            let j = out[i..]
                .find(close)
                .map(|j| i + j)
                .ok_or_else(|| anyhow::anyhow!("model.rs: unclosed model literal of {coef}"))?;
            if out[i..j].contains(&format!("Table1::<{ty}>")) {
                out.replace_range(j..j + close.len(), &format!("\n        }})){blocks}),\n"));
                done = true;
                break;
            }
            from = j;
        }
        anyhow::ensure!(
            done,
            "model.rs: no {ty} model literal of {coef} in the emitter's text"
        );
    }
    Ok(out)
}

/// Expresses the diagnosis's final model in the core's form and evaluates it through the core.
pub fn core_artifact(d: &Diagnosis) -> anyhow::Result<CoreArtifact> {
    let fin = &d.final_scored;
    let mut included = Vec::new();
    let mut not_included = Vec::new();
    let mut kept = Vec::new();
    for e in &fin.structure.effects {
        match omission_reason(e) {
            None if !kept.iter().any(|k: &Effect| k.name() == e.name()) => {
                included.push(e.name().to_string());
                kept.push(e.clone());
            }
            None => not_included.push(Omitted {
                effect: e.name().into(),
                reason: "the core model holds one block of each kind".into(),
            }),
            Some(reason) => not_included.push(Omitted {
                effect: e.name().into(),
                reason,
            }),
        }
    }
    let engine_scored = if not_included.is_empty() {
        fin.clone()
    } else {
        let st = Structure {
            grid: fin.structure.grid.clone(),
            c_static: fin.structure.c_static.clone(),
            effects: kept,
        };
        let data = Data {
            series: &d.series,
            train: d.train.clone(),
            val: d.val.clone(),
        };
        data.score(&st).ok_or_else(|| {
            anyhow::anyhow!(
                "model artefact: the final model without its omitted findings cannot be solved"
            )
        })?
    };
    let model = table_model(d, &engine_scored.structure, &engine_scored.theta)?;
    let mut delay_s = None;
    let mut filter = None;
    for e in &engine_scored.structure.effects {
        match e {
            Effect::TimeDelay { delay_s: v } => delay_s = Some(*v),
            Effect::MeasurementDynamics {
                natural_frequency_hz,
                damping_ratio,
            } => filter = Some((*natural_frequency_hz, *damping_ratio)),
            _ => {}
        }
    }
    let cm = with_blocks(model.core_model(0)?, delay_s, filter);
    cm.check()
        .map_err(|e| anyhow::anyhow!("model artefact: the core rejects the model: {e}"))?;
    let predictions = d
        .series
        .iter()
        .map(|s| predict_core(&cm, s, d.reference_length_m))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let val_mse_core: Vec<f64> = d
        .val
        .iter()
        .map(|&i| {
            let s = &d.series[i];
            s.y.iter()
                .zip(&predictions[i])
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                / s.len().max(1) as f64
        })
        .collect();
    let rmse_validation_core =
        (val_mse_core.iter().sum::<f64>() / val_mse_core.len().max(1) as f64).sqrt();
    Ok(CoreArtifact {
        model,
        delay_s,
        filter,
        included,
        not_included,
        engine_scored,
        predictions,
        rmse_validation_core,
        val_mse_core,
    })
}

/// The artefact's key in report.json: what the core model holds and its own held-out RMSE
/// beside the engine's.
pub fn report_entry(d: &Diagnosis, a: &CoreArtifact) -> Value {
    json!({
        "model_kind": kind_name(&a.model),
        "delay_s": a.delay_s,
        "measurement_filter": a.filter.map(|(f, z)| json!({"natural_frequency_hz": f, "damping_ratio": z})),
        "included": a.included,
        "not_included": a.not_included.iter().map(|o| json!({"effect": o.effect, "reason": o.reason})).collect::<Vec<_>>(),
        "rmse_validation_core": a.rmse_validation_core,
        "rmse_validation_engine_final": d.final_scored.rmse_validation,
        "rmse_validation_engine_expressed": a.engine_scored.rmse_validation,
        "rmse_validation_baseline": d.baseline_scored.rmse_validation,
        "evaluated_by": "hialpha_core::model::CoefficientModel::step on every validation run",
    })
}

fn kind_name(m: &TableModel) -> &'static str {
    match m.form {
        Form::QuasiSteady => "quasi_steady",
        Form::SeparationLag => "state_space",
    }
}

/// model.json: the core model's tables in `hialpha identify`'s layout (`alpha_grid_rad`,
/// `quasi_steady` or `state_space` with `tables`), the diagnosis's view of the final model
/// (`diagnosis`), and `core_model` (what is included, what is not and why, both RMSEs).
pub fn model_json(d: &Diagnosis, a: &CoreArtifact) -> Value {
    let m = &a.model;
    let c = &m.coefficients[0];
    let mut tables = serde_json::Map::new();
    let mut o = serde_json::Map::new();
    o.insert("c_static".into(), json!(c.c_static));
    o.insert("c_q".into(), json!(c.c_q));
    match m.form {
        Form::QuasiSteady => o.insert("c_alpha_dot".into(), json!(c.c_alpha_dot)),
        Form::SeparationLag => o.insert("c_delta".into(), json!(c.c_delta)),
    };
    tables.insert(c.name.clone(), Value::Object(o));
    let mut v = json!({
        "format": "model/1",
        "model": kind_name(m),
        "provenance": {
            "campaign": d.campaign,
            "data_hash": d.data_hash,
            "tool": format!("hialpha {} diagnose", env!("CARGO_PKG_VERSION")),
            "coefficients": [d.coefficient],
            "training_runs": d.train.iter().map(|&i| d.series[i].id.clone()).collect::<Vec<_>>(),
            "validation_runs": d.val.iter().map(|&i| d.series[i].id.clone()).collect::<Vec<_>>(),
        },
        "reference_length_m": d.reference_length_m,
        "alpha_grid_rad": m.grid.nodes,
        "core_model": report_entry(d, a),
        "diagnosis": {
            "final_model": final_model_name(d),
            "effects": d.final_scored.structure.effects.iter().map(|e| {
                let (p, _) = super::evidence::parameters(e, &[]);
                json!({"effect": e.name(), "parameters": p})
            }).collect::<Vec<_>>(),
        },
    });
    match m.form {
        Form::QuasiSteady => {
            v["quasi_steady"] = json!({"tables": Value::Object(tables)});
        }
        Form::SeparationLag => {
            let l = m.lag.as_ref();
            v["state_space"] = json!({
                "parameters": l.map(|l| json!({
                    "tau1": l.tau1, "tau2": l.tau2,
                    "alpha_star_rad": l.alpha_star_rad, "width_rad": l.width_rad,
                })),
                "x0": l.map(|l| l.x0.clone()),
                "tables": Value::Object(tables),
            });
        }
    }
    v
}

/// model.rs through the shared emitter (the form of `core/src/default_model.rs`).
pub fn model_rs(d: &Diagnosis, a: &CoreArtifact) -> anyhow::Result<String> {
    anyhow::ensure!(
        ["cl", "cd", "cm"].contains(&d.coefficient.as_str()),
        "model.rs: coefficient {:?} is not one the core's model set holds (cl, cd, cm)",
        d.coefficient
    );
    let mut header = vec![
        format!(
            "Extended model of `hialpha diagnose` (hialpha {}) for campaign {:?}, coefficient {}.",
            env!("CARGO_PKG_VERSION"),
            d.campaign,
            d.coefficient
        ),
        format!(
            "Data SHA-256 {}. Diagnosis final model: {}.",
            d.data_hash,
            final_model_name(d)
        ),
        format!(
            "Core model: {} (kind {}), findings included: {}.",
            kind_name(&a.model),
            if a.model.form == Form::QuasiSteady {
                0
            } else {
                1
            },
            if a.included.is_empty() {
                "none".to_string()
            } else {
                a.included.join(", ")
            }
        ),
    ];
    for o in &a.not_included {
        header.push(format!("Not included: {} ({}).", o.effect, o.reason));
    }
    header.push(format!(
        "Held-out RMSE through the core {:.6e}; diagnosis engine {:.6e}; baseline {:.6e}.",
        a.rmse_validation_core, d.final_scored.rmse_validation, d.baseline_scored.rmse_validation
    ));
    header.push(String::new());
    header.push("Generated text: do not edit; regenerate with the command that made it.".into());
    header.push(String::new());
    header.extend(FORM_DOC.iter().map(|s| s.to_string()));
    let set = EmitSet {
        name: format!("diagnose {}", d.campaign),
        header,
        quasi_steady: (a.model.form == Form::QuasiSteady).then_some(&a.model),
        state_space: (a.model.form == Form::SeparationLag).then_some(&a.model),
        onera: None,
        ff: Vec::new(),
        rnn: Vec::new(),
        reference_length_m: d.reference_length_m,
    };
    add_blocks(&render(&set)?, &d.coefficient, a)
}

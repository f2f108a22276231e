//! The extended model as an artefact: the diagnosis's final model expressed as a core model
//! (`hialpha_core::model::CoefficientModel`), evaluated through the core on every run, and
//! written as `model.json` and `model.rs` in the form `hialpha identify` writes (the shared
//! emitter, [`crate::emit::model_rs`], which writes the core's blocks as part of that form), so
//! the FMU and the C ABI can be built with exactly the model the report justifies.
//!
//! # From the diagnosis structure to the core form
//! The engine's model is `C = C_st(a) + C_q(a) q_hat + sum_e T_e(a) z_e(t)`, then delay and
//! balance filter, with piecewise-linear tables on two grids (the static table's own and the
//! coarse grid of the linear tables). The core artefact puts every table on the union of both
//! grids (plus the nodes named below), which represents each piecewise-linear table exactly
//! (both clamp at their ends). Then, effect by effect:
//! - no dynamic finding: the core's quasi-steady model (kind 0), `C_st + C_q q_hat` with
//!   `C_alpha_dot = 0` (the engine's damping is one table against q_hat);
//! - separation_lag: the core's Goman-Khrabrov model (kind 1),
//!   `tau1 dx/dt + x = x0(a - tau2 c/V da/dt)`, `C = C_st + c_delta (x - x0(a)) + C_q q_hat`,
//!   tau1, tau2 in c/V as found, the engine's table T_lag as c_delta. The engine's x0 is a
//!   logistic in `u + k u^3` ([`x0_shape`]), the core's a table: it is sampled on the grid
//!   refined to [`X0_STEP_DEG`] across its transition (an approximation; the tests bound its
//!   effect);
//! - time_delay / measurement_dynamics: the core's delay / second-order filter blocks, after
//!   the dynamics as in the engine's `C_meas = H[C_aero(t - d)]`;
//! - static_hysteresis: the engine's `C = T(a) + b J_s(a) + 1[alpha_down < a < alpha_up] b dJ(a)`
//!   (b = 1 separated, 0 attached; T the static table fitted with the branches, `J_s` and
//!   `dJ` lines `d0 + d1 (a - mid)/half`) is the core block exactly: the static table is T,
//!   the block's separated-branch increment is `J_s + dJ` inside the open band and `J_s`
//!   outside it (the core is separated above alpha_up, attached below alpha_down, as the
//!   engine). The steps of `dJ` at the band's ends are tabulated with nodes
//!   [`BAND_EDGE_RAD`] inside them. Initial branch: each run starts on the branch the engine
//!   starts it on (`Structure::hysteresis_initial_branch`: the engine's per-run estimate
//!   for a run starting inside the band, else the branch nearest the first sample), through
//!   `CoefficientModel::initial_state_on_branch`; static runs are sequences of steady points
//!   that carry the branch from point to point (each point's steady state on the previous
//!   point's branch, switched by its alpha), as the engine does. The engine restarts the
//!   branch at a record's first sample after its warm-up; the core carries it through the
//!   warm-up (the same branch whenever the warm-up's motion ends where the record starts);
//! - control_effect: the engine's `T(a) (delta - centre(a))` is the core's control increment
//!   `T(a) delta` (a table over alpha x deflection, exact in delta: two deflection nodes at the
//!   campaign's range widened by [`CONTROL_RANGE_MARGIN`], clamped beyond) with `-T(a)
//!   centre(a)` moved into the static table, so the increment is 0 at zero deflection. The
//!   product of two piecewise-linear tables is piecewise quadratic: it is tabulated on the
//!   grid subdivided [`PRODUCT_SUBDIVISION`] times (an approximation). Column -> index in
//!   `FlowSample::controls_rad`: `canard_deg` -> 0 (the canard of `AeroModel`), other columns
//!   the next free index in name order; model.json lists the mapping. The engine's optional
//!   lag interaction of a control (a product with the separation state) has no core form: it
//!   is dropped and the model refitted without it (listed under `not_included`);
//! - condition_effect: the core has no run conditions, so there is one model per level
//!   (differing in the static table: `C_st + sum_l T_l(a) (1[level = l] - share_l(a))`,
//!   again a product tabulated on the subdivided grid), the reference level being the default
//!   model; a numeric condition gets one model per value found in the campaign. Each run is
//!   evaluated with its level's model;
//! - second_order_stall: the engine's form (a linear second-order filter, time scale tau and
//!   damping zeta in c/V, of `D_u = (1 - x0(a - tau2 c/V da/dt)) (c0 + c1 u + c2 u^2)`, adding
//!   `y - D`) is not the core's ONERA form, so the core's ONERA model (kind 4) is fitted
//!   instead: `C_st` the artefact's static table (which holds the steady stall increment D),
//!   `C_lin = C_st - D` (so `dC = -D` and the stall part `C2` plays the engine's `y`), and
//!   the eight scalars fitted by identification's output-error Levenberg-Marquardt through the
//!   core step ([`crate::identify::onera::identify`]) on the dynamic training runs, its first
//!   start the engine's time scale (a critically damped stall part of rate 1/(2 tau) in
//!   reduced time) and another made of the engine's filter (`r0 = 1/(2 tau)`,
//!   `a0 = zeta / tau`, no amplitude dependence). ONERA's own damping is a constant
//!   (`s + sigma`), so the engine's `C_q(alpha)` goes beside it as the core's damping block
//!   (`C_q(alpha) q_hat`; without it, on a tunnel whose damping halves at stall, the refit was
//!   4x the engine's error). ONERA has no tau2 and its coefficients depend on the amplitude,
//!   so it is a refit, not a copy: its held-out RMSE is reported beside the engine's. The fit
//!   sees the dynamics alone: the additive blocks (damping, control increments) are taken off
//!   the data first, the others (delay, filter) are added after it. With a condition effect each level
//!   has its own ONERA model: the condition moves the static table only (the engine's D and
//!   its dynamics are common to all levels), so the eight scalars are fitted once, on the
//!   dynamic training runs of the level with the most of them, and every level gets its own
//!   `C_st` and `C_lin = C_st - D`. Not with a separation lag (the core model has one
//!   dynamics): then it is left out (see [`omission_reason`]).
//!
//! Whatever is left out, the artefact is then the engine's structure without it, its linear
//! tables refitted by the engine on the training runs, and its own held-out RMSE is reported
//! beside the engine's final one (report.json key `artifact`).

use super::engine::Diagnosis;
use super::prep::Series;
use super::report::final_model_name;
use super::search::{Data, Scored};
use super::structure::{
    x0_logistic, x0_shape, ConditionCoding, Effect, Structure, STALL_POLY_SCALE_RAD,
};
use crate::campaign::ConditionValue;
use crate::emit::model_rs::{
    render, Blocks, ControlBlock, EmitSet, HysteresisBlock, Levels, BLOCKS_DOC, FORM_DOC,
};
use crate::identify::grid::Grid as CoreGrid;
use crate::identify::onera::OneraModel;
use crate::identify::tables::{CoefficientTables, Form, LagTables, TableModel};
use hialpha_core::blocks::control::ControlIncrement;
use hialpha_core::blocks::delay::DelayParams;
use hialpha_core::blocks::filter::FilterParams;
use hialpha_core::blocks::hysteresis::HysteresisParams;
use hialpha_core::model::{CoefficientModel, Dynamics};
use hialpha_core::quasi_steady::QuasiSteadyParams;
use hialpha_core::table::{Table1, Table2};
use hialpha_core::FlowSample;
use serde_json::{json, Value};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Node spacing (deg) of the x0 table across the logistic's transition (alpha_star +- 6 widths).
pub const X0_STEP_DEG: f64 = 0.25;

/// Distance (rad) of the node just inside each end of the hysteresis band, where the
/// engine's increment steps: wide enough for distinct f32 nodes, narrow enough that no sample
/// falls between (0.00057 deg).
pub const BAND_EDGE_RAD: f64 = 1e-5;

/// Subdivisions of each grid interval when a table is a product of two piecewise-linear ones
/// (control centre, condition shares).
pub const PRODUCT_SUBDIVISION: usize = 4;

/// Deflection axis of a control increment: the campaign's range widened by this share of it
/// (and by at least 1 deg) on each side.
pub const CONTROL_RANGE_MARGIN: f64 = 0.5;

/// A finding of the diagnosis that the core artefact does not hold, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Omitted {
    /// Catalogue name of the effect.
    pub effect: String,
    /// Why it is not in model.rs.
    pub reason: String,
}

/// One level of a run condition: its name and its static table (on the artefact's grid).
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    /// Level name (as the campaign writes it; numbers in Rust's shortest form).
    pub name: String,
    /// Static table of the level.
    pub c_static: Vec<f64>,
    /// With a second-order stall: the level's ONERA attached-flow table `C_lin = C_st - D`
    /// (empty otherwise).
    pub c_linear: Vec<f64>,
}

/// The final model in the core's form, with its core-evaluated predictions.
#[derive(Debug, Clone)]
pub struct CoreArtifact {
    /// The table model (one coefficient) the emitter writes: the default condition level's
    /// (with a second-order stall: its static table and grid, and the damping table ONERA
    /// does not hold).
    pub model: TableModel,
    /// With a second-order stall: the core's ONERA model (kind 4) refitted on the training
    /// runs, which model.rs then holds instead of `model`.
    pub onera: Option<OneraModel>,
    /// The core's pure delay block (s), when the final model has a time delay.
    pub delay_s: Option<f64>,
    /// The core's measurement filter block (natural frequency Hz, damping ratio).
    pub filter: Option<(f64, f64)>,
    /// Every block (hysteresis, controls, delay, filter) as the emitter writes it.
    pub blocks: Blocks,
    /// Control column -> index in `FlowSample::controls_rad`.
    pub control_columns: Vec<(String, usize)>,
    /// Condition key and its levels (empty without a condition effect); `levels[default_level]`
    /// is `model`.
    pub condition: Option<(String, Vec<Level>, usize)>,
    /// Catalogue names of the findings the core model holds.
    pub included: Vec<String>,
    /// Findings (or parts of them) left out, with the reason.
    pub not_included: Vec<Omitted>,
    /// The engine's score of the structure the artefact expresses (the final model itself when
    /// nothing is left out, else that structure refitted without the omitted parts).
    pub engine_scored: Scored,
    /// Core-evaluated prediction of every run (same order as `Diagnosis::series`).
    pub predictions: Vec<Vec<f64>>,
    /// Condition level (index into `condition`'s levels, 0 without) each run was evaluated with.
    pub run_level: Vec<usize>,
    /// Hysteresis branch (true: separated) each run started on (false without hysteresis).
    pub run_initial_branch: Vec<bool>,
    /// Held-out RMSE of the core predictions: sqrt(mean over validation runs of each run's MSE).
    pub rmse_validation_core: f64,
    /// Per-validation-run MSE of the core predictions, in `Diagnosis::val` order.
    pub val_mse_core: Vec<f64>,
}

/// Why the artefact cannot hold effect `e` (`None`: it can).
pub fn omission_reason(e: &Effect, st: &Structure) -> Option<String> {
    let has = |f: fn(&Effect) -> bool| st.effects.iter().any(f);
    match e {
        Effect::SecondOrderStall { .. }
            if has(|e| matches!(e, Effect::SeparationLag { .. })) =>
        {
            Some("the core model has one dynamics and holds the separation lag; the second-order stall (to be refitted as the core's ONERA model) is left out and the model refitted without it".into())
        }
        _ => None,
    }
}

/// Nodes of `v` sorted, those closer than 1e-7 rad to the previous one merged (so the f32
/// tables stay strictly increasing).
fn sorted_nodes(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::with_capacity(v.len());
    for x in v {
        if out.last().is_none_or(|l| x - l > 1e-7) {
            out.push(x);
        }
    }
    out
}

/// The artefact's grid: the static and coarse grids and the grids of the effects' own tables,
/// subdivided when a table is a product, refined across the x0 transition, and the nodes
/// around the hysteresis band's ends.
fn union_grid(st: &Structure, subdivide: bool) -> Vec<f64> {
    let mut v: Vec<f64> = st
        .c_static
        .grid
        .nodes
        .iter()
        .chain(&st.grid.nodes)
        .copied()
        .collect();
    for e in &st.effects {
        match e {
            Effect::ControlEffect { centre, .. } => v.extend(&centre.grid.nodes),
            Effect::StaticHysteresis {
                static_fit: Some((t, _)),
                ..
            } => v.extend(&t.grid.nodes),
            Effect::ConditionEffect {
                coding: ConditionCoding::Levels { shares, .. },
                ..
            } => shares.iter().for_each(|s| v.extend(&s.grid.nodes)),
            _ => {}
        }
    }
    let mut v = sorted_nodes(v);
    let (lo, hi) = (v[0], v[v.len() - 1]);
    if subdivide {
        let mut w = Vec::with_capacity(v.len() * PRODUCT_SUBDIVISION);
        for p in v.windows(2) {
            for k in 0..PRODUCT_SUBDIVISION {
                w.push(p[0] + (p[1] - p[0]) * k as f64 / PRODUCT_SUBDIVISION as f64);
            }
        }
        w.push(hi);
        v = w;
    }
    for e in &st.effects {
        match e {
            Effect::SeparationLag {
                alpha_star_rad,
                width_rad,
                ..
            }
            | Effect::SecondOrderStall {
                alpha_star_rad,
                width_rad,
                ..
            } => {
                let a = (alpha_star_rad - 6.0 * width_rad).max(lo);
                let b = (alpha_star_rad + 6.0 * width_rad).min(hi);
                let n = ((b - a) / (X0_STEP_DEG * DEG)).ceil().max(0.0) as usize;
                for k in 0..=n {
                    v.push(a + (b - a) * k as f64 / n.max(1) as f64);
                }
            }
            Effect::StaticHysteresis {
                alpha_up_rad,
                alpha_down_rad,
                ..
            } => {
                for x in [
                    *alpha_down_rad,
                    alpha_down_rad + BAND_EDGE_RAD,
                    alpha_up_rad - BAND_EDGE_RAD,
                    *alpha_up_rad,
                ] {
                    // Band nodes win over grid nodes too close to them.
                    v.retain(|y| (y - x).abs() > 1e-7);
                    v.push(x);
                }
            }
            _ => {}
        }
    }
    sorted_nodes(v)
}

/// Index in `FlowSample::controls_rad` of each control column: `canard_deg` 0, the others
/// the next free index in name order.
fn control_indices(columns: &[String]) -> anyhow::Result<Vec<(String, usize)>> {
    let mut sorted: Vec<&String> = columns.iter().collect();
    sorted.sort();
    sorted.dedup();
    let mut out: Vec<(String, usize)> = Vec::new();
    if sorted.iter().any(|c| c.as_str() == "canard_deg") {
        out.push(("canard_deg".into(), 0));
    }
    let first = usize::from(!out.is_empty());
    for (i, c) in (first..).zip(sorted.into_iter().filter(|c| c.as_str() != "canard_deg")) {
        out.push((c.clone(), i));
    }
    anyhow::ensure!(
        out.len() <= hialpha_core::flow::MAX_CONTROLS,
        "model artefact: {} control columns, the core takes {}",
        out.len(),
        hialpha_core::flow::MAX_CONTROLS
    );
    Ok(out)
}

/// How a run's condition picks its level model.
#[derive(Debug, Clone)]
enum LevelRule {
    /// By level name; unknown names get the default.
    Names,
    /// By numeric value (bit-exact), else the default.
    Values(Vec<f64>),
}

/// The expressed model: tables, blocks and the condition levels.
struct Expressed {
    model: TableModel,
    blocks: Blocks,
    control_columns: Vec<(String, usize)>,
    condition: Option<(String, Vec<Level>, usize, LevelRule)>,
    /// Second-order stall: the engine's steady stall increment D(alpha) on the grid (the
    /// static table holds it), its lag tables for the ONERA fit.
    stall: Option<(Vec<f64>, LagTables, StallFilter)>,
}

/// The core form of a structure and its solved linear unknowns.
fn express(d: &Diagnosis, st: &Structure, theta: &[f64]) -> anyhow::Result<Expressed> {
    let product = st.effects.iter().any(|e| {
        matches!(
            e,
            Effect::ControlEffect { .. } | Effect::ConditionEffect { .. }
        )
    });
    let nodes = union_grid(st, product);
    let layout = st.table_layout();
    let slot = |label: &str| -> anyhow::Result<&[f64]> {
        let (_, start, len) = layout.iter().find(|(n, _, _)| n == label).ok_or_else(|| {
            anyhow::anyhow!("model artefact: no table {label:?} in the structure")
        })?;
        Ok(&theta[*start..start + len])
    };
    let tab = |label: &str| -> anyhow::Result<Vec<f64>> {
        let v = slot(label)?;
        Ok(nodes.iter().map(|a| st.grid.eval(v, *a)).collect())
    };
    let mut c_static: Vec<f64> = nodes.iter().map(|a| st.c_static.eval(*a)).collect();
    let c_q = tab("c_q")?;
    let mut blocks = Blocks {
        coefficient: d.coefficient.clone(),
        ..Blocks::default()
    };
    let mut lag = None;
    let mut condition = None;
    let mut stall = None;
    let columns: Vec<String> = st
        .effects
        .iter()
        .filter_map(|e| match e {
            Effect::ControlEffect { column, .. } => Some(column.clone()),
            _ => None,
        })
        .collect();
    let control_columns = control_indices(&columns)?;
    for e in &st.effects {
        match e {
            Effect::SeparationLag {
                tau1,
                tau2,
                alpha_star_rad,
                width_rad,
                x0_cubic,
            } => {
                lag = Some(LagTables {
                    x0: nodes
                        .iter()
                        .map(|a| x0_shape(*a, *alpha_star_rad, *width_rad, *x0_cubic))
                        .collect(),
                    tau1: *tau1,
                    tau2: *tau2,
                    alpha_star_rad: *alpha_star_rad,
                    width_rad: *width_rad,
                })
            }
            Effect::TimeDelay { delay_s } => blocks.delay_s = Some(*delay_s),
            Effect::MeasurementDynamics {
                natural_frequency_hz,
                damping_ratio,
            } => blocks.filter = Some((*natural_frequency_hz, *damping_ratio)),
            Effect::StaticHysteresis {
                alpha_up_rad: up,
                alpha_down_rad: down,
                static_fit,
                ..
            } => {
                let p = slot("static_hysteresis jump (d0, d1)")?;
                let (mid, half) = super::structure::band_line(*up, *down);
                let js = match static_fit {
                    Some((t, js)) => {
                        // the engine's static table T, fitted with the branches
                        for (a, c) in nodes.iter().zip(c_static.iter_mut()) {
                            *c += t.eval(*a) - st.c_static.eval(*a);
                        }
                        *js
                    }
                    None => [0.0; 2],
                };
                let inc = nodes
                    .iter()
                    .map(|a| {
                        let u = (a - mid) / half;
                        let inside = *a > *down && *a < *up;
                        js[0] + js[1] * u + if inside { p[0] + p[1] * u } else { 0.0 }
                    })
                    .collect();
                blocks.hysteresis = Some(HysteresisBlock {
                    alpha_up_rad: *up,
                    alpha_down_rad: *down,
                    increment: inc,
                });
            }
            Effect::ControlEffect { column, centre, .. } => {
                let t = tab(&format!("control {column} (per rad)"))?;
                for ((a, c), tv) in nodes.iter().zip(c_static.iter_mut()).zip(&t) {
                    *c -= tv * centre.eval(*a);
                }
                let (mut lo, mut hi) = (0.0f64, 0.0f64);
                for s in &d.series {
                    for v in s.controls_rad.get(column).into_iter().flatten() {
                        lo = lo.min(*v);
                        hi = hi.max(*v);
                    }
                }
                let m = (CONTROL_RANGE_MARGIN * (hi - lo)).max(DEG);
                let axis = vec![lo - m, hi + m];
                let increment = t
                    .iter()
                    .flat_map(|tv| [tv * axis[0], tv * axis[1]])
                    .collect();
                let index = control_columns
                    .iter()
                    .find(|(c, _)| c == column)
                    .map(|c| c.1)
                    .unwrap_or(0);
                blocks.controls.push(ControlBlock {
                    control_index: index,
                    deflection_rad: axis,
                    increment,
                });
            }
            Effect::ConditionEffect { key, coding } => {
                // filled in after the base static table is complete
                condition = Some((key.clone(), coding.clone()));
            }
            Effect::SecondOrderStall {
                tau,
                zeta,
                tau2,
                alpha_star_rad,
                width_rad,
            } => {
                let p = slot("second_order_stall dC (c0, c1, c2)")?;
                let x0: Vec<f64> = nodes
                    .iter()
                    .map(|a| x0_logistic(*a, *alpha_star_rad, *width_rad))
                    .collect();
                let poly: Vec<f64> = nodes
                    .iter()
                    .map(|a| {
                        let u = (a - alpha_star_rad) / STALL_POLY_SCALE_RAD;
                        p[0] + p[1] * u + p[2] * u * u
                    })
                    .collect();
                let dc: Vec<f64> = poly.iter().zip(&x0).map(|(q, x)| (1.0 - x) * q).collect();
                stall = Some((
                    dc,
                    LagTables {
                        x0,
                        // the ONERA fit's first start is a critically damped stall part of
                        // rate 1 / tau1 in reduced time 2Vt/c: the engine's 1 / (2 tau)
                        tau1: 2.0 * tau,
                        tau2: *tau2,
                        alpha_star_rad: *alpha_star_rad,
                        width_rad: *width_rad,
                    },
                    StallFilter {
                        tau: *tau,
                        zeta: *zeta,
                    },
                ));
            }
        }
    }
    let condition = match condition {
        None => None,
        Some((
            key,
            ConditionCoding::Levels {
                reference,
                levels,
                shares,
            },
        )) => {
            let tables = levels
                .iter()
                .map(|l| tab(&format!("condition {key}={l}")))
                .collect::<anyhow::Result<Vec<_>>>()?;
            let mut out = Vec::new();
            for name in std::iter::once(&reference).chain(&levels) {
                let mut c = c_static.clone();
                for (j, l) in levels.iter().enumerate() {
                    let at = if l == name { 1.0 } else { 0.0 };
                    for ((a, cv), tv) in nodes.iter().zip(c.iter_mut()).zip(&tables[j]) {
                        *cv += tv * (at - shares[j].eval(*a));
                    }
                }
                out.push(Level {
                    name: name.clone(),
                    c_static: c,
                    c_linear: Vec::new(),
                });
            }
            Some((key, out, 0, LevelRule::Names))
        }
        Some((key, ConditionCoding::Numeric { mean, scale })) => {
            let t = tab(&format!("condition {key} (per sd)"))?;
            let mut values: Vec<f64> = Vec::new();
            let mut count: Vec<usize> = Vec::new();
            for (i, s) in d.series.iter().enumerate() {
                if let Some(ConditionValue::Number(v)) = s.conditions.get(&key) {
                    let j = match values.iter().position(|x| x.to_bits() == v.to_bits()) {
                        Some(j) => j,
                        None => {
                            values.push(*v);
                            count.push(0);
                            values.len() - 1
                        }
                    };
                    count[j] += usize::from(d.train.contains(&i));
                }
            }
            anyhow::ensure!(
                !values.is_empty(),
                "model artefact: condition {key:?} has no numeric value in any run"
            );
            let mut order: Vec<usize> = (0..values.len()).collect();
            order.sort_by(|a, b| values[*a].total_cmp(&values[*b]));
            let values: Vec<f64> = order.iter().map(|&j| values[j]).collect();
            let count: Vec<usize> = order.iter().map(|&j| count[j]).collect();
            let default = (0..values.len())
                .max_by_key(|&j| (count[j], std::cmp::Reverse(j)))
                .unwrap_or(0);
            let out = values
                .iter()
                .map(|v| Level {
                    name: format!("{v}"),
                    c_static: c_static
                        .iter()
                        .zip(&t)
                        .map(|(c, tv)| c + tv * (v - mean) / scale)
                        .collect(),
                    c_linear: Vec::new(),
                })
                .collect();
            Some((key, out, default, LevelRule::Values(values)))
        }
    };
    if let Some((_, levels, default, _)) = &condition {
        c_static = levels[*default].c_static.clone();
    }
    let (form, c_delta) = match &lag {
        Some(_) => (Form::SeparationLag, tab("separation_lag c_delta")?),
        None => (Form::QuasiSteady, Vec::new()),
    };
    let n = nodes.len();
    Ok(Expressed {
        model: TableModel {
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
        },
        blocks,
        control_columns,
        condition,
        stall,
    })
}

/// A diagnosis run as identification's series (the warm-up extension when it has one), with
/// the same alpha rate and pitch rate the artefact's core evaluation uses.
fn identify_series(s: &Series) -> crate::identify::data::Series {
    let run = s.warm.as_ref().map_or(s, |w| w.0.as_ref());
    crate::identify::data::Series {
        run: run.index,
        id: run.id.clone(),
        t_s: run.t_s.clone(),
        alpha_rad: run.alpha_rad.clone(),
        alpha_dot_rad_s: run.alpha_dot_rad_s.clone(),
        q_rad_s: (0..run.len())
            .map(|k| 2.0 * run.q_hat[k] / run.c_over_v_s[k])
            .collect(),
        airspeed_m_s: run.airspeed_m_s.clone(),
        y: vec![run.y.clone()],
    }
}

/// The core's ONERA model fitted (identification's output-error Levenberg-Marquardt through the
/// core step, [`crate::identify::onera::identify`]) on the dynamic training runs, with the
/// static table of `m` and the attached-flow curve `C_lin = C_st - D` (the engine's stall
/// increment removed), so `dC = C_lin - C_st = -D` drives the stall part as the engine's
/// filtered `D` does; on the dynamic training runs of condition level `level`, each sample's
/// `additive` blocks (damping and control increments, with their control columns) taken off
/// the measured value first; from identify's own starts and one made of the engine's filter.
fn fit_onera(
    d: &Diagnosis,
    m: &TableModel,
    dc: &[f64],
    lag: &LagTables,
    filter: StallFilter,
    additive: (&CoefficientModel<'_, f64>, &[(String, usize)]),
    (run_level, level): (&[usize], usize),
) -> anyhow::Result<OneraModel> {
    let mut ss = m.clone();
    ss.form = Form::SeparationLag;
    let c = &mut ss.coefficients[0];
    // identify's C_lin = C_st + c_delta (1 - x0): c_delta = -D / (1 - x0), i.e. -poly
    c.c_delta = dc
        .iter()
        .zip(&lag.x0)
        .map(|(v, x)| {
            if 1.0 - x > 1e-300 {
                -v / (1.0 - x)
            } else {
                0.0
            }
        })
        .collect();
    c.c_alpha_dot = Vec::new();
    ss.lag = Some(lag.clone());
    // The additive blocks beside the ONERA model (the damping C_q(alpha) q_hat, ONERA's own
    // being the constant s + sigma, and the control increments) are the engine's: ONERA is
    // fitted to the data without them (their steady value at each sample).
    let runs: Vec<crate::identify::data::Series> = d
        .train
        .iter()
        .filter(|&&i| run_level[i] == level)
        .map(|&i| &d.series[i])
        .filter(|s| !s.is_static())
        .map(|s| {
            let mut r = identify_series(s);
            let src = s.warm.as_ref().map_or(s, |w| w.0.as_ref());
            for (k, y) in r.y[0].iter_mut().enumerate() {
                let at = sample(src, k, additive.1);
                if let Ok(st) = additive.0.initial_state(&at, d.reference_length_m) {
                    *y -= st.output().value;
                }
            }
            r
        })
        .collect();
    // A start that is the engine's model as nearly as ONERA can be: its stall filter (time
    // scale tau, damping zeta in c/V, so in reduced time 2Vt/c the natural frequency
    // r0 = 1/(2 tau) and the damping a0 = 2 zeta r0 = zeta/tau), no amplitude dependence, a
    // fast circulatory part (the engine's attached flow has no lag) and no damping of its
    // own (the block holds it).
    let r0 = 1.0 / (2.0 * filter.tau.max(1e-3));
    let engine_start = [
        ENGINE_START_LAMBDA,
        0.0,
        0.0,
        2.0 * filter.zeta.max(0.0) * r0,
        0.0,
        r0,
        0.0,
        0.0,
    ];
    let mut on = crate::identify::onera::identify_from(&ss, &runs, &[engine_start])?;
    // exactly the engine's curves (identify recomputes C_lin from the product)
    on.coefficients[0].c_linear = m.coefficients[0]
        .c_static
        .iter()
        .zip(dc)
        .map(|(s, v)| s - v)
        .collect();
    Ok(on)
}

/// The engine's second-order stall filter: time scale and damping ratio, in c/V.
#[derive(Debug, Clone, Copy)]
struct StallFilter {
    tau: f64,
    zeta: f64,
}

/// Circulatory rate lambda (per unit reduced time) of the ONERA start taken from the engine,
/// whose attached flow is quasi-steady: a lag of half a unit of reduced time, short beside
/// the stall part's.
const ENGINE_START_LAMBDA: f64 = 2.0;

/// The core sample at k of a diagnosis series (q from q_hat = q c / (2 V)), its control
/// deflections at their `controls_rad` indices.
pub fn sample(s: &Series, k: usize, controls: &[(String, usize)]) -> FlowSample<f64> {
    let mut c = [0.0; hialpha_core::flow::MAX_CONTROLS];
    for (col, i) in controls {
        if let (Some(v), Some(slot)) = (s.controls_rad.get(col), c.get_mut(*i)) {
            *slot = v[k];
        }
    }
    FlowSample {
        alpha_rad: s.alpha_rad[k],
        alpha_dot_rad_s: s.alpha_dot_rad_s[k],
        q_rad_s: 2.0 * s.q_hat[k] / s.c_over_v_s[k],
        airspeed_m_s: s.airspeed_m_s[k],
        controls_rad: c,
    }
}

/// Simulates a core model over one diagnosis run as a simulator would, the hysteresis block
/// (if any) starting on `separated`: a static run is a sequence of steady points, each on the
/// previous point's branch switched by its own alpha; a dynamic run starts in the steady
/// state at its first sample (after the engine's warm-up periods, when the run has them, so
/// both see the same history) and takes one core step a sample.
pub fn predict_core(
    m: &CoefficientModel<'_, f64>,
    s: &Series,
    c_m: f64,
    separated: bool,
    controls: &[(String, usize)],
) -> anyhow::Result<Vec<f64>> {
    let (run, cut) = match &s.warm {
        Some((ext, n)) => (ext.as_ref(), *n),
        None => (s, 0),
    };
    let err = |k: usize, e: hialpha_core::StepError| {
        anyhow::anyhow!("run {} sample {k}: core step: {e:?}", s.id)
    };
    let mut out = Vec::with_capacity(run.len());
    let mut st = m
        .initial_state_on_branch(&sample(run, 0, controls), c_m, separated)
        .map_err(|e| err(0, e))?;
    out.push(st.output().value);
    for k in 1..run.len() {
        let smp = sample(run, k, controls);
        if run.is_static() {
            st = m
                .initial_state_on_branch(&smp, c_m, st.hysteresis_separated())
                .map_err(|e| err(k, e))?;
            out.push(st.output().value);
        } else {
            let dt = run.t_s[k] - run.t_s[k - 1];
            let o = m.step(&mut st, &smp, c_m, dt).map_err(|e| err(k, e))?;
            out.push(o.value);
        }
    }
    Ok(out.split_off(cut))
}

/// The core control increments of `b` on `grid`.
fn control_increments<'a>(
    grid: &'a [f64],
    b: &'a Blocks,
) -> anyhow::Result<Vec<ControlIncrement<'a, f64>>> {
    b.controls
        .iter()
        .map(|c| {
            let t = Table2::new(grid, &c.deflection_rad, &c.increment)
                .map_err(|e| anyhow::anyhow!("control table: {e:?}"))?;
            ControlIncrement::new(c.control_index, t)
                .ok_or_else(|| anyhow::anyhow!("control index {}", c.control_index))
        })
        .collect()
}

/// The dynamics with the blocks, in the core's order (hysteresis, controls, delay, filter: the
/// engine's `H[C_aero(t - d)]`).
pub fn with_blocks<'a>(
    m: CoefficientModel<'a, f64>,
    grid: &'a [f64],
    b: &'a Blocks,
    controls: &'a [ControlIncrement<'a, f64>],
) -> anyhow::Result<CoefficientModel<'a, f64>> {
    let mut m = m.with_controls(controls);
    if let Some(h) = &b.hysteresis {
        m = m.with_hysteresis(HysteresisParams {
            alpha_up_rad: h.alpha_up_rad,
            alpha_down_rad: h.alpha_down_rad,
            increment: Table1::new(grid, &h.increment)
                .map_err(|e| anyhow::anyhow!("hysteresis table: {e:?}"))?,
        });
    }
    if let Some(t) = &b.damping {
        m = m.with_damping(
            Table1::new(grid, t).map_err(|e| anyhow::anyhow!("damping table: {e:?}"))?,
        );
    }
    if let Some(d) = b.delay_s {
        m = m.with_delay(DelayParams { delay_s: d });
    }
    if let Some((f, z)) = b.filter {
        m = m.with_filter(FilterParams {
            natural_frequency_hz: f,
            damping_ratio: z,
        });
    }
    Ok(m)
}

/// Level index of run `s` (the default when its condition names no level of the list).
fn level_of(s: &Series, key: &str, levels: &[Level], default: usize, rule: &LevelRule) -> usize {
    match (rule, s.conditions.get(key)) {
        (LevelRule::Names, Some(v)) => {
            let n = super::split::level_name(v);
            levels.iter().position(|l| l.name == n).unwrap_or(default)
        }
        (LevelRule::Values(vals), Some(ConditionValue::Number(v))) => vals
            .iter()
            .position(|x| x.to_bits() == v.to_bits())
            .unwrap_or(default),
        _ => default,
    }
}

/// Expresses the diagnosis's final model in the core's form and evaluates it through the core.
pub fn core_artifact(d: &Diagnosis) -> anyhow::Result<CoreArtifact> {
    match core_artifact_with(d, None) {
        // The ONERA refit can fail (e.g. no dynamic training run): the artefact is then the
        // model without the second-order stall, the reason named, rather than no artefact.
        Err(e) if is_onera_failure(&e) => core_artifact_with(
            d,
            Some(format!("the ONERA refit of the second-order stall failed ({e}); the model is refitted without it")),
        ),
        r => r,
    }
}

/// Marks errors of the ONERA refit.
const ONERA_FAILURE: &str = "model artefact: ONERA refit:";

fn is_onera_failure(e: &anyhow::Error) -> bool {
    e.to_string().starts_with(ONERA_FAILURE)
}

/// [`core_artifact`], the second-order stall left out for `omit_stall` (the reason) if given.
fn core_artifact_with(d: &Diagnosis, omit_stall: Option<String>) -> anyhow::Result<CoreArtifact> {
    let fin = &d.final_scored;
    let has_lag = fin
        .structure
        .effects
        .iter()
        .any(|e| matches!(e, Effect::SeparationLag { .. }));
    let mut included: Vec<String> = Vec::new();
    let mut not_included = Vec::new();
    let mut kept: Vec<Effect> = Vec::new();
    let mut changed = false;
    for e in &fin.structure.effects {
        let reason = match (e, &omit_stall) {
            (Effect::SecondOrderStall { .. }, Some(r)) => Some(r.clone()),
            _ => omission_reason(e, &fin.structure),
        };
        // The core takes MAX_CONTROLS deflections (one control effect per column).
        let columns_kept = kept
            .iter()
            .filter(|k| matches!(k, Effect::ControlEffect { .. }))
            .count();
        let reason = reason.or_else(|| match e {
            Effect::ControlEffect { column, .. }
                if columns_kept >= hialpha_core::flow::MAX_CONTROLS =>
            {
                Some(format!(
                    "the core takes {} control deflections; {column} is one too many",
                    hialpha_core::flow::MAX_CONTROLS
                ))
            }
            _ => None,
        });
        if let Some(reason) = reason {
            not_included.push(Omitted {
                effect: e.name().into(),
                reason,
            });
            changed = true;
            continue;
        }
        let dup = kept.iter().any(|k| match (k, e) {
            (Effect::ControlEffect { column: a, .. }, Effect::ControlEffect { column: b, .. }) => {
                a == b
            }
            (Effect::ControlEffect { .. }, _) => false,
            _ => k.name() == e.name(),
        });
        if dup {
            not_included.push(Omitted {
                effect: e.name().into(),
                reason: "the core model holds one block of each kind (one condition key)".into(),
            });
            changed = true;
            continue;
        }
        let e = match e {
            Effect::ControlEffect {
                column,
                centre,
                lag_interaction: true,
            } if has_lag => {
                not_included.push(Omitted {
                    effect: e.name().into(),
                    reason: format!("the lag interaction of {column} (a product of the deflection with the separation state x - x0) has no core form; the model is refitted without it"),
                });
                changed = true;
                Effect::ControlEffect {
                    column: column.clone(),
                    centre: centre.clone(),
                    lag_interaction: false,
                }
            }
            _ => e.clone(),
        };
        if !included.iter().any(|n| n == e.name()) {
            included.push(e.name().to_string());
        }
        kept.push(e);
    }
    let engine_scored = if !changed {
        fin.clone()
    } else {
        let st = Structure {
            grid: fin.structure.grid.clone(),
            c_static: fin.structure.c_static.clone(),
            effects: kept,
            static_correction: false,
        };
        let data = Data {
            series: &d.series,
            train: d.train.clone(),
            val: d.val.clone(),
            fit: Default::default(),
            bounds: d.bounds.clone(),
            work: Default::default(),
        };
        data.score(&st).ok_or_else(|| {
            anyhow::anyhow!(
                "model artefact: the final model without its omitted parts cannot be solved"
            )
        })?
    };
    let st = &engine_scored.structure;
    let mut ex = express(d, st, &engine_scored.theta)?;
    if ex.stall.is_some() {
        // ONERA's own damping is a constant: the engine's C_q(alpha) goes with it as a block.
        ex.blocks.damping = Some(ex.model.coefficients[0].c_q.clone());
    }
    // One table model per condition level (the default one is `ex.model`).
    let models: Vec<TableModel> = match &ex.condition {
        Some((_, levels, _, _)) => levels
            .iter()
            .map(|l| {
                let mut m = ex.model.clone();
                m.coefficients[0].c_static = l.c_static.clone();
                m
            })
            .collect(),
        None => vec![ex.model.clone()],
    };
    let grid = &ex.model.grid.nodes;
    let ctl = control_increments(grid, &ex.blocks)?;
    let run_level: Vec<usize> = d
        .series
        .iter()
        .map(|s| match &ex.condition {
            Some((key, levels, default, rule)) => level_of(s, key, levels, *default, rule),
            None => 0,
        })
        .collect();
    // The ONERA model of every level. The condition moves the static table only (as in the
    // engine, where the stall increment D and its dynamics are common to all levels), so the
    // eight ONERA scalars are fitted once, on the dynamic training runs of the level that has
    // the most of them (all runs without a condition), and each level gets its own static
    // table and C_lin = C_st - D.
    let onera_levels: Vec<OneraModel> = match &ex.stall {
        Some((dc, lag, filter)) => {
            let dynamic_training = |l: usize| {
                d.train
                    .iter()
                    .filter(|&&i| run_level[i] == l && !d.series[i].is_static())
                    .count()
            };
            let fit_level = (0..models.len())
                .max_by_key(|&l| (dynamic_training(l), std::cmp::Reverse(l)))
                .unwrap_or(0);
            // the additive blocks alone: zero quasi-steady dynamics, the controls and damping
            let zeros = vec![0.0; grid.len()];
            let zero = Table1::new(grid, &zeros)
                .map_err(|e| anyhow::anyhow!("{ONERA_FAILURE} zero table: {e:?}"))?;
            let add_blocks = Blocks {
                coefficient: ex.blocks.coefficient.clone(),
                controls: ex.blocks.controls.clone(),
                damping: ex.blocks.damping.clone(),
                ..Blocks::default()
            };
            let additive = with_blocks(
                CoefficientModel::new(Dynamics::QuasiSteady(QuasiSteadyParams {
                    c_static: zero,
                    c_q: zero,
                    c_alpha_dot: zero,
                })),
                grid,
                &add_blocks,
                &ctl,
            )?;
            let on = fit_onera(
                d,
                &models[fit_level],
                dc,
                lag,
                *filter,
                (&additive, &ex.control_columns),
                (&run_level, fit_level),
            )
            .map_err(|e| anyhow::anyhow!("{ONERA_FAILURE} {e}"))?;
            models
                .iter()
                .map(|m| {
                    let mut o = on.clone();
                    let k = &mut o.coefficients[0];
                    k.c_static = m.coefficients[0].c_static.clone();
                    k.c_linear = k.c_static.iter().zip(dc).map(|(s, v)| s - v).collect();
                    o
                })
                .collect()
        }
        None => Vec::new(),
    };
    let cms = if onera_levels.is_empty() {
        models
            .iter()
            .map(|m| with_blocks(m.core_model(0)?, grid, &ex.blocks, &ctl))
            .collect::<anyhow::Result<Vec<_>>>()?
    } else {
        onera_levels
            .iter()
            .map(|on| with_blocks(on.core_model(0)?, grid, &ex.blocks, &ctl))
            .collect::<anyhow::Result<Vec<_>>>()?
    };
    let default_level = ex.condition.as_ref().map_or(0, |c| c.2);
    let onera = onera_levels.get(default_level).cloned();
    if let Some((_, levels, _, _)) = &mut ex.condition {
        for (l, on) in levels.iter_mut().zip(&onera_levels) {
            l.c_linear = on.coefficients[0].c_linear.clone();
        }
    }
    for cm in &cms {
        cm.check()
            .map_err(|e| anyhow::anyhow!("model artefact: the core rejects the model: {e}"))?;
    }
    let run_initial_branch: Vec<bool> = d
        .series
        .iter()
        .map(|s| st.hysteresis_initial_branch(s).unwrap_or(false))
        .collect();
    let predictions = d
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| {
            predict_core(
                &cms[run_level[i]],
                s,
                d.reference_length_m,
                run_initial_branch[i],
                &ex.control_columns,
            )
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let val_mse_core: Vec<f64> = d
        .val
        .iter()
        .map(|&i| d.series[i].mse(&predictions[i]))
        .collect();
    let rmse_validation_core = super::search::held_out_rmse(&d.series, &d.val, &val_mse_core);
    Ok(CoreArtifact {
        delay_s: ex.blocks.delay_s,
        filter: ex.blocks.filter,
        model: ex.model,
        onera,
        blocks: ex.blocks,
        control_columns: ex.control_columns,
        condition: ex.condition.map(|(k, l, d, _)| (k, l, d)),
        included,
        not_included,
        engine_scored,
        predictions,
        run_level,
        run_initial_branch,
        rmse_validation_core,
        val_mse_core,
    })
}

/// The rule the artefact starts a run's hysteresis branch by (model.json states it).
pub const INITIAL_BRANCH_RULE: &str = "each run starts on the branch the diagnosis engine starts it on (Structure::hysteresis_initial_branch: today the branch nearest the first sample, separated above the middle of the band), via CoefficientModel::initial_state_on_branch; static runs carry the branch from point to point. A simulator that does not choose gets the core's steady branch (attached inside the band).";

/// The artefact's key in report.json: what the core model holds and its own held-out RMSE
/// beside the engine's.
pub fn report_entry(d: &Diagnosis, a: &CoreArtifact) -> Value {
    json!({
        "model_kind": kind_name(a),
        "delay_s": a.delay_s,
        "measurement_filter": a.filter.map(|(f, z)| json!({"natural_frequency_hz": f, "damping_ratio": z})),
        "static_hysteresis": a.blocks.hysteresis.as_ref().map(|h| json!({
            "alpha_up_rad": h.alpha_up_rad, "alpha_down_rad": h.alpha_down_rad,
            "initial_branch": INITIAL_BRANCH_RULE,
        })),
        "controls_rad": a.control_columns.iter().map(|(c, i)| json!({"column": c, "index": i})).collect::<Vec<_>>(),
        "condition_levels": a.condition.as_ref().map(|(k, l, def)| json!({
            "key": k,
            "levels": l.iter().map(|l| l.name.clone()).collect::<Vec<_>>(),
            "default": l[*def].name,
        })),
        "included": a.included,
        "not_included": a.not_included.iter().map(|o| json!({"effect": o.effect, "reason": o.reason})).collect::<Vec<_>>(),
        "rmse_validation_core": a.rmse_validation_core,
        "rmse_validation_engine_final": d.final_scored.rmse_validation,
        "rmse_validation_engine_expressed": a.engine_scored.rmse_validation,
        "rmse_validation_baseline": d.baseline_scored.rmse_validation,
        "evaluated_by": "hialpha_core::model::CoefficientModel::step on every validation run (static runs: initial_state_on_branch point by point)",
    })
}

fn kind_name(a: &CoreArtifact) -> &'static str {
    match (&a.onera, a.model.form) {
        (Some(_), _) => "onera",
        (None, Form::QuasiSteady) => "quasi_steady",
        (None, Form::SeparationLag) => "state_space",
    }
}

/// The model's `ModelKind` index in the model set (0 quasi-steady, 1 state space, 4 ONERA).
pub fn kind_index(a: &CoreArtifact) -> usize {
    match (&a.onera, a.model.form) {
        (Some(_), _) => 4,
        (None, Form::QuasiSteady) => 0,
        (None, Form::SeparationLag) => 1,
    }
}

/// model.json: the core model's tables in `hialpha identify`'s layout (`alpha_grid_rad`,
/// `quasi_steady` or `state_space` with `tables`), the blocks (`blocks`), the condition levels'
/// static tables, the diagnosis's view of the final model (`diagnosis`), and `core_model` (what
/// is included, what is not and why, the control columns' indices, both RMSEs).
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
    let b = &a.blocks;
    let mut v = json!({
        "format": "model/1",
        "model": kind_name(a),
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
        "blocks": {
            "static_hysteresis": b.hysteresis.as_ref().map(|h| json!({
                "alpha_up_rad": h.alpha_up_rad,
                "alpha_down_rad": h.alpha_down_rad,
                "increment_separated": h.increment,
                "initial_branch": INITIAL_BRANCH_RULE,
            })),
            "controls": b.controls.iter().map(|c| json!({
                "column": a.control_columns.iter().find(|x| x.1 == c.control_index).map(|x| x.0.clone()),
                "controls_rad_index": c.control_index,
                "deflection_rad": c.deflection_rad,
                "increment_alpha_major": c.increment,
            })).collect::<Vec<_>>(),
            "delay_s": b.delay_s,
            "measurement_filter": b.filter.map(|(f, z)| json!({"natural_frequency_hz": f, "damping_ratio": z})),
        },
        "condition_levels": a.condition.as_ref().map(|(k, l, def)| json!({
            "key": k,
            "default": l[*def].name,
            "rule": "a run at a level not listed uses the default level's model",
            "levels": l.iter().map(|l| {
                let mut v = json!({"name": l.name, "c_static": l.c_static});
                if !l.c_linear.is_empty() {
                    v["c_linear"] = json!(l.c_linear);
                }
                v
            }).collect::<Vec<_>>(),
        })),
        "core_model": report_entry(d, a),
        "diagnosis": {
            "final_model": final_model_name(d),
            "effects": d.final_scored.structure.effects.iter().map(|e| {
                let (p, _) = super::evidence::parameters(e, &[]);
                json!({"effect": e.name(), "parameters": p})
            }).collect::<Vec<_>>(),
        },
    });
    if let Some(on) = &a.onera {
        let k = &on.coefficients[0];
        let names = crate::identify::onera::NAMES;
        v["onera"] = json!({
            "parameters": names.iter().zip(&k.theta).map(|(n, x)| (n.to_string(), json!(x))).collect::<serde_json::Map<_, _>>(),
            "standard_errors": names.iter().zip(&k.theta_se).map(|(n, x)| (n.to_string(), json!(x.is_finite().then_some(*x)))).collect::<serde_json::Map<_, _>>(),
            "tables": {c.name.clone(): {"c_static": k.c_static, "c_linear": k.c_linear}},
            "fit": "identify's output-error Levenberg-Marquardt through the core step on the dynamic training runs (of the condition level with the most of them), the damping and control blocks taken off the data; C_lin = C_st - D, D the diagnosis's steady stall increment",
            "rmse_fit": k.rmse_fit,
        });
        return v;
    }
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

/// model.rs through the shared emitter (the form of `core/src/default_model.rs`, with blocks
/// and condition levels).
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
            kind_name(a),
            kind_index(a),
            if a.included.is_empty() {
                "none".to_string()
            } else {
                a.included.join(", ")
            }
        ),
    ];
    for (c, i) in &a.control_columns {
        header.push(format!("Control column {c} is `controls_rad[{i}]` (rad)."));
    }
    if a.blocks.hysteresis.is_some() {
        header.push(format!("Hysteresis initial branch: {INITIAL_BRANCH_RULE}"));
    }
    if let Some((k, l, def)) = &a.condition {
        header.push(format!(
            "Condition {k:?}: one model set per level ({}); `AERO_SET_F64` is level {:?}, a level not listed uses it.",
            l.iter().map(|l| format!("{:?}", l.name)).collect::<Vec<_>>().join(", "),
            l[*def].name
        ));
    }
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
    if !a.blocks.is_empty() {
        header.push(String::new());
        header.extend(BLOCKS_DOC.iter().map(|s| s.to_string()));
    }
    let set = EmitSet {
        name: format!("diagnose {}", d.campaign),
        header,
        quasi_steady: (a.onera.is_none() && a.model.form == Form::QuasiSteady).then_some(&a.model),
        state_space: (a.onera.is_none() && a.model.form == Form::SeparationLag).then_some(&a.model),
        onera: a.onera.as_ref(),
        ff: Vec::new(),
        rnn: Vec::new(),
        reference_length_m: d.reference_length_m,
        blocks: vec![a.blocks.clone()],
        levels: a.condition.as_ref().map(|(k, l, def)| Levels {
            key: k.clone(),
            coefficient: d.coefficient.clone(),
            names: l.iter().map(|l| l.name.clone()).collect(),
            default: *def,
            statics: l.iter().map(|l| l.c_static.clone()).collect(),
            linears: if a.onera.is_some() {
                l.iter().map(|l| l.c_linear.clone()).collect()
            } else {
                Vec::new()
            },
        }),
    };
    render(&set)
}

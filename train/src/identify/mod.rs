//! `hialpha identify CAMPAIGN --model M [--coefficient C] --out DIR`: identifies one model (or
//! all) from a campaign and writes `DIR/model.json` and `DIR/model.rs`.
//!
//! Models: `quasi_steady` (static tables and Fourier damping, [`quasi_steady`]),
//! `state_space` (Goman-Khrabrov output-error fit, [`state_space`]), `all` (both, in one
//! model.rs sharing the grid), `ff` and `rnn` (the networks of [`networks`], model.json with
//! their weights; no model.rs yet); `onera` is refused with an error in this build. Every prediction is made by the core's own step, so model.rs
//! compiled into the core reproduces them.

pub mod data;
pub mod grid;
pub mod linalg;
pub mod networks;
pub mod quasi_steady;
pub mod select;
pub mod state_space;
pub mod tables;

use crate::campaign::{read_campaign, Campaign};
use crate::emit::{model_rs, write_atomic};
use anyhow::{bail, Context};
use grid::Grid;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Arguments of `hialpha identify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign folder (campaign/1).
    pub campaign: PathBuf,
    /// Model: quasi_steady, state_space, all (model.json and model.rs); ff, rnn (model.json
    /// only); onera: not in this build.
    #[arg(long)]
    pub model: String,
    /// Coefficient(s) to identify (default: cl, cd, cm as far as the campaign has them).
    #[arg(long = "coefficient", value_delimiter = ',')]
    pub coefficients: Vec<String>,
    /// Output folder for model.json and model.rs.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Use only runs whose condition matches: key=value, or key=lo..hi for numbers. Repeatable.
    #[arg(long = "select", value_name = "KEY=VALUE")]
    pub select: Vec<String>,
    /// Also write the model.rs text to this path (e.g. core/src/default_model.rs).
    #[arg(long = "emit-default", value_name = "PATH")]
    pub emit_default: Option<PathBuf>,
}

/// Which models to identify.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Which {
    /// Quasi-steady.
    pub quasi_steady: bool,
    /// Goman-Khrabrov.
    pub state_space: bool,
}

impl Which {
    /// From the `--model` value.
    pub fn parse(m: &str) -> anyhow::Result<Which> {
        Ok(match m {
            "quasi_steady" => Which { quasi_steady: true, state_space: false },
            "state_space" => Which { quasi_steady: false, state_space: true },
            "all" => Which { quasi_steady: true, state_space: true },
            "onera" => bail!(
                "--model onera: not available in this build of hialpha identify (quasi_steady, state_space, all, ff and rnn are)"
            ),
            "ff" | "rnn" => bail!("--model {m}: handled by the network path"),
            other => bail!("--model {other:?}: unknown; expected quasi_steady, state_space or all"),
        })
    }
}

/// The result of identifying models from a campaign.
#[derive(Debug, Clone)]
pub struct Identification {
    /// Coefficients identified, in order.
    pub coefficients: Vec<String>,
    /// Training runs (indices into the campaign).
    pub train: Vec<usize>,
    /// The grid.
    pub grid: Grid,
    /// Quasi-steady fit (always made: its static tables feed the lag model).
    pub quasi_steady: quasi_steady::QuasiSteadyFit,
    /// Goman-Khrabrov fit.
    pub state_space: Option<state_space::StateSpaceFit>,
}

/// Dynamic series of runs (those with a time column).
pub fn dynamic_series(c: &Campaign, runs: &[usize], coefficients: &[String]) -> Vec<data::Series> {
    runs.iter()
        .filter_map(|&i| data::series(c, i, coefficients))
        .collect()
}

/// Identifies the models `which` from training runs `train`.
pub fn identify(
    c: &Campaign,
    train: &[usize],
    coefficients: &[String],
    which: Which,
) -> anyhow::Result<Identification> {
    for k in coefficients {
        if !c.coefficients.contains(k) {
            bail!(
                "coefficient {k:?} is not in the campaign (it has {})",
                c.coefficients.join(", ")
            );
        }
    }
    if train.is_empty() {
        bail!("no training runs");
    }
    let (lo, hi) = quasi_steady::alpha_range(c, train);
    let grid = Grid::covering(lo, hi);
    let qs = quasi_steady::identify(c, train, coefficients, &grid);
    let mut ss = None;
    if which.state_space {
        let dynamic = dynamic_series(c, train, coefficients);
        // weights: 1 / RMS of the quasi-steady residual of each coefficient
        let mut weights = Vec::new();
        for j in 0..coefficients.len() {
            let mut s2 = 0.0;
            let mut n = 0usize;
            for s in &dynamic {
                let p = qs.model.predict(j, s)?;
                s2 += p
                    .iter()
                    .zip(&s.y[j])
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>();
                n += s.len();
            }
            let rms = (s2 / n.max(1) as f64).sqrt();
            weights.push(1.0 / rms.max(1e-9));
        }
        let statics = qs
            .model
            .coefficients
            .iter()
            .map(|t| t.c_static.clone())
            .collect();
        ss = Some(state_space::identify(
            &grid,
            c.reference_length_m,
            coefficients,
            statics,
            weights,
            &dynamic,
        )?);
    }
    let mut qs = qs;
    if let Some(ss) = &ss {
        // One C_q for both models (the lag model's, as model.rs shares it): the quasi-steady
        // model keeps its measured total damping, the rest going into its alpha-rate term.
        for (q, s) in qs.model.coefficients.iter_mut().zip(&ss.model.coefficients) {
            q.c_alpha_dot = q
                .c_q
                .iter()
                .zip(&q.c_alpha_dot)
                .zip(&s.c_q)
                .map(|((a, b), c)| a + b - c)
                .collect();
            q.c_q = s.c_q.clone();
        }
        qs.model.lag = ss.model.lag.clone();
    }
    Ok(Identification {
        coefficients: coefficients.to_vec(),
        train: train.to_vec(),
        grid,
        quasi_steady: qs,
        state_space: ss,
    })
}

/// Per-run and overall RMSE of a model over runs (dynamic runs by simulation, static runs by
/// their steady values).
pub fn fit_errors(c: &Campaign, m: &tables::TableModel, runs: &[usize]) -> anyhow::Result<Value> {
    let mut per_run = Vec::new();
    let mut tot: BTreeMap<String, (f64, usize)> = BTreeMap::new();
    let names: Vec<String> = m.coefficients.iter().map(|t| t.name.clone()).collect();
    for &i in runs {
        let r = &c.runs[i];
        let mut e = BTreeMap::new();
        let series = data::series(c, i, &names);
        for (j, name) in names.iter().enumerate() {
            let (pred, meas): (Vec<f64>, Vec<f64>) = match &series {
                Some(s) => (m.predict(j, s)?, s.y[j].clone()),
                None => (
                    r.data
                        .alpha_deg
                        .iter()
                        .map(|a| m.grid.eval(&m.coefficients[j].c_static, a * grid::D2R))
                        .collect(),
                    r.data.coefficients[name].clone(),
                ),
            };
            let rm = data::rmse(&pred, &meas);
            let t = tot.entry(name.clone()).or_insert((0.0, 0));
            t.0 += rm * rm * pred.len() as f64;
            t.1 += pred.len();
            e.insert(name.clone(), rm);
        }
        per_run.push(json!({"id": r.id, "kind": r.kind.as_str(), "rmse": e}));
    }
    let overall: BTreeMap<String, f64> = tot
        .into_iter()
        .map(|(k, (s, n))| (k, (s / n.max(1) as f64).sqrt()))
        .collect();
    Ok(json!({"rmse": overall, "runs": per_run}))
}

fn tables_json(m: &tables::TableModel) -> Value {
    let mut t = serde_json::Map::new();
    for c in &m.coefficients {
        let mut o = serde_json::Map::new();
        o.insert("c_static".into(), json!(c.c_static));
        o.insert("c_q".into(), json!(c.c_q));
        match m.form {
            tables::Form::QuasiSteady => {
                o.insert("c_alpha_dot".into(), json!(c.c_alpha_dot));
            }
            tables::Form::SeparationLag => {
                o.insert("c_delta".into(), json!(c.c_delta));
            }
        }
        t.insert(c.name.clone(), Value::Object(o));
    }
    Value::Object(t)
}

/// model.json of an identification.
pub fn model_json(c: &Campaign, id: &Identification, model: &str) -> anyhow::Result<Value> {
    let mut v = json!({
        "format": "model/1",
        "model": model,
        "provenance": {
            "campaign": c.name,
            "data_hash": c.data_hash,
            "tool": format!("hialpha {}", env!("CARGO_PKG_VERSION")),
            "coefficients": id.coefficients,
            "training_runs": id.train.iter().map(|&i| c.runs[i].id.clone()).collect::<Vec<_>>(),
        },
        "reference_length_m": c.reference_length_m,
        "alpha_grid_rad": id.grid.nodes,
    });
    let qs = &id.quasi_steady;
    if model != "state_space" {
        v["quasi_steady"] = json!({
            "tables": tables_json(&qs.model),
            "damping_fourier": qs.fourier,
            "notes": qs.notes,
            "fit_errors": fit_errors(c, &qs.model, &id.train)?,
        });
    }
    if let Some(ss) = &id.state_space {
        v["state_space"] = json!({
            "parameters": ss.parameters,
            "x0": ss.model.lag.as_ref().map(|l| l.x0.clone()),
            "tables": tables_json(&ss.model),
            "iterations": ss.iterations,
            "objective": ss.objective,
            "fit_errors": fit_errors(c, &ss.model, &id.train)?,
        });
    }
    Ok(v)
}

/// The model.rs text of an identification.
pub fn model_rs_text(c: &Campaign, id: &Identification, which: Which) -> anyhow::Result<String> {
    let coefs = id.coefficients.join(", ");
    let g = &id.grid.nodes;
    let mut header = vec![
        format!("Identified model set of campaign {:?}.", c.name),
        String::new(),
        format!(
            "Made by `hialpha identify` (hialpha {}) from the campaign's data, SHA-256 {}.",
            env!("CARGO_PKG_VERSION"),
            c.data_hash
        ),
        format!(
            "Coefficients: {coefs}. Alpha grid {:.1} to {:.1} deg in {} deg steps ({} points, in rad).",
            g[0] / grid::D2R,
            g[g.len() - 1] / grid::D2R,
            grid::GRID_STEP_DEG,
            g.len()
        ),
        format!("Training runs: {}.", id.train.len()),
    ];
    if which.quasi_steady {
        header.push("Quasi-steady model (kind 0): C = C_st(a) + C_q(a) q_hat + C_adot(a) adot_hat; static tables".into());
        header.push(
            "fitted to the static points, damping from small-amplitude runs by Fourier analysis."
                .into(),
        );
    }
    if let Some(ss) = &id.state_space {
        let p = &ss.parameters;
        header.push("Separation-lag model (kind 1, Goman-Khrabrov), output-error fit:".into());
        header.push(format!(
            "tau1 = {:.4} +- {:.4}, tau2 = {:.4} +- {:.4} (c/V), alpha_star = {:.3} +- {:.3} deg, width = {:.3} deg.",
            p.tau1, p.tau1_se, p.tau2, p.tau2_se, p.alpha_star_deg, p.alpha_star_deg_se, p.width_deg
        ));
        if which.quasi_steady {
            header.push("Both share C_q (the lag model's); the quasi-steady C_adot holds the rest of its damping.".into());
        }
    }
    header.push(String::new());
    header.push(
        "Form: the core's model.rs form (see core/src/default_model.rs): f64 tables, then the same"
            .into(),
    );
    header.push("rounded to f32, then the AERO_SET_F64 / AERO_SET_F32 literals. Generated text: do not edit.".into());
    let set = model_rs::EmitSet {
        name: c.name.clone(),
        header,
        quasi_steady: if which.quasi_steady {
            Some(&id.quasi_steady.model)
        } else {
            None
        },
        state_space: id.state_space.as_ref().map(|s| &s.model),
    };
    model_rs::render(&set)
}

/// The coefficients to identify: those asked for, else cl, cd, cm as far as the campaign has them.
pub fn coefficients_for(c: &Campaign, asked: &[String]) -> anyhow::Result<Vec<String>> {
    if !asked.is_empty() {
        return Ok(asked.to_vec());
    }
    let v: Vec<String> = ["cl", "cd", "cm"]
        .iter()
        .filter(|k| c.coefficients.iter().any(|x| x == *k))
        .map(|k| k.to_string())
        .collect();
    if v.is_empty() {
        bail!("the campaign has none of cl, cd, cm; name one with --coefficient");
    }
    Ok(v)
}

/// `--model ff` / `rnn`: trains the network (per-experiment regularization) for each
/// coefficient and writes model.json with its weights, scalings and training report. The
/// core's model.rs form has no network tables yet, so no model.rs is written (said on stderr).
fn run_network(args: &Args) -> anyhow::Result<()> {
    let out = args
        .out
        .as_ref()
        .ok_or_else(|| anyhow::anyhow!("--out DIR is required"))?;
    let c = read_campaign(&args.campaign)?;
    let runs = select::select(&c, &args.select)?;
    let coefficients = coefficients_for(&c, &args.coefficients)?;
    let mut nets = serde_json::Map::new();
    let mut errors = serde_json::Map::new();
    for name in &coefficients {
        let (v, e) = if args.model == "ff" {
            let net =
                networks::train_ff(&c, &runs, name, crate::nn::Regularization::PerGroup, 10, 1)?;
            let mut parts = Vec::new();
            for s in dynamic_series(&c, &runs, std::slice::from_ref(name)) {
                parts.push((
                    networks::predict_ff(&net, &s, c.reference_length_m),
                    s.y[0].clone(),
                ));
            }
            (serde_json::to_value(&net)?, parts)
        } else {
            let net =
                networks::train_rnn(&c, &runs, name, crate::nn::Regularization::PerGroup, 10, 1)?;
            let mut parts = Vec::new();
            for s in dynamic_series(&c, &runs, std::slice::from_ref(name)) {
                let (p, m, _) = networks::predict_rnn(&net, &s, c.reference_length_m)?;
                parts.push((p, m));
            }
            (serde_json::to_value(&net)?, parts)
        };
        let (mut s2, mut n) = (0.0, 0usize);
        for (p, m) in &e {
            s2 += p.iter().zip(m).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
            n += p.len();
        }
        nets.insert(name.clone(), v);
        errors.insert(name.clone(), json!((s2 / n.max(1) as f64).sqrt()));
    }
    let j = json!({
        "format": "model/1",
        "model": args.model,
        "features": ["alpha_rad", "alpha_dot_hat", "q_hat"],
        "experiment_groups": networks::GROUPS,
        "provenance": {
            "campaign": c.name,
            "data_hash": c.data_hash,
            "tool": format!("hialpha {}", env!("CARGO_PKG_VERSION")),
            "coefficients": coefficients,
            "training_runs": runs.iter().map(|&i| c.runs[i].id.clone()).collect::<Vec<_>>(),
        },
        "networks": nets,
        "fit_errors": {"rmse_dynamic_runs": errors},
    });
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    write_atomic(
        &out.join("model.json"),
        serde_json::to_string_pretty(&j)?.as_bytes(),
    )?;
    eprintln!("hialpha identify: {} -> {}/model.json (model.rs: the core's model.rs form has no network tables in this build)", args.model, out.display());
    Ok(())
}

/// Runs `hialpha identify`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.model == "ff" || args.model == "rnn" {
        return run_network(&args);
    }
    let which = Which::parse(&args.model)?;
    if args.out.is_none() && args.emit_default.is_none() {
        bail!("--out DIR is required");
    }
    let c = read_campaign(&args.campaign)?;
    let runs = select::select(&c, &args.select)?;
    let coefficients = coefficients_for(&c, &args.coefficients)?;
    let mcoef: Vec<&String> = coefficients
        .iter()
        .filter(|k| !["cl", "cd", "cm"].contains(&k.as_str()))
        .collect();
    let id = identify(&c, &runs, &coefficients, which)?;
    let text = if mcoef.is_empty() {
        Some(model_rs_text(&c, &id, which)?)
    } else {
        None
    };
    if let Some(out) = &args.out {
        let j = model_json(&c, &id, &args.model)?;
        std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
        write_atomic(
            &out.join("model.json"),
            serde_json::to_string_pretty(&j)?.as_bytes(),
        )?;
        match &text {
            Some(t) => write_atomic(&out.join("model.rs"), t.as_bytes())?,
            None => eprintln!(
                "hialpha identify: model.rs not written: the core's model set has cl, cd, cm only"
            ),
        }
        eprintln!("hialpha identify: {} -> {}", args.model, out.display());
    }
    if let Some(p) = &args.emit_default {
        let t =
            text.ok_or_else(|| anyhow::anyhow!("--emit-default: only cl, cd, cm can be emitted"))?;
        write_atomic(p, t.as_bytes())?;
    }
    Ok(())
}

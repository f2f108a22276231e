//! `hialpha identify CAMPAIGN --model M [--coefficient C] --out DIR`: identifies one model (or
//! all) from a campaign and writes `DIR/model.json` and `DIR/model.rs`.
//!
//! Models: `quasi_steady` (static tables and Fourier damping, [`quasi_steady`]),
//! `state_space` (Goman-Khrabrov output-error fit, [`state_space`]), `onera` (output-error fit
//! of the core's ONERA model, [`onera`]), `ff` and `rnn` (the networks of [`networks`]), and
//! `all` (the five in one model.rs sharing the grid). Every prediction is made by the core's
//! own step, so model.rs compiled into the core reproduces them.

pub mod data;
pub mod dual;
pub mod grid;
pub mod linalg;
pub mod networks;
pub mod onera;
pub mod quasi_steady;
pub mod select;
pub mod state_space;
pub mod tables;

use crate::campaign::{read_campaign, Campaign};
use crate::emit::{model_rs, write_atomic};
use crate::nn::{Regularization, TrainedMlp, TrainedNarx};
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
    /// Model: quasi_steady, state_space, onera, ff, rnn, or all (the five in one model.rs).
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
    /// Also write the core's shipped-default form of the model.rs text to this path
    /// (core/src/default_model.rs; needs --model all and cl, cd, cm).
    #[arg(long = "emit-default", value_name = "PATH")]
    pub emit_default: Option<PathBuf>,
}

/// Which models to identify.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Which {
    /// Quasi-steady.
    pub quasi_steady: bool,
    /// Goman-Khrabrov.
    pub state_space: bool,
    /// ONERA (needs the Goman-Khrabrov fit for its attached-flow curve; made when asked).
    pub onera: bool,
    /// Feed-forward network.
    pub ff: bool,
    /// NARX recurrent network.
    pub rnn: bool,
}

impl Which {
    /// No model.
    pub const NONE: Which = Which {
        quasi_steady: false,
        state_space: false,
        onera: false,
        ff: false,
        rnn: false,
    };

    /// From the `--model` value.
    pub fn parse(m: &str) -> anyhow::Result<Which> {
        let n = Which::NONE;
        Ok(match m {
            "quasi_steady" => Which { quasi_steady: true, ..n },
            "state_space" => Which { state_space: true, ..n },
            "onera" => Which { onera: true, ..n },
            "ff" => Which { ff: true, ..n },
            "rnn" => Which { rnn: true, ..n },
            "all" => Which {
                quasi_steady: true,
                state_space: true,
                onera: true,
                ff: true,
                rnn: true,
            },
            other => bail!(
                "--model {other:?}: unknown; expected quasi_steady, state_space, onera, ff, rnn or all"
            ),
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
    /// Goman-Khrabrov fit (also made for onera, which takes its attached-flow curve).
    pub state_space: Option<state_space::StateSpaceFit>,
    /// ONERA fit.
    pub onera: Option<onera::OneraModel>,
    /// Feed-forward networks, one per coefficient (in `coefficients` order).
    pub ff: Vec<TrainedMlp>,
    /// NARX networks, one per coefficient.
    pub rnn: Vec<TrainedNarx>,
    /// What was asked for.
    pub which: Which,
}

/// Seed of the networks' initial weights (training is deterministic for it).
pub const NETWORK_SEED: u64 = 1;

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
    if which.state_space || which.onera {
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
    let onera = match (&ss, which.onera) {
        (Some(ss), true) => Some(onera::identify(
            &ss.model,
            &dynamic_series(c, train, coefficients),
        )?),
        _ => None,
    };
    let mut ff = Vec::new();
    let mut rnn = Vec::new();
    for name in coefficients {
        if which.ff {
            ff.push(networks::train_ff(
                c,
                train,
                name,
                Regularization::PerGroup,
                networks::FF_HIDDEN,
                NETWORK_SEED,
            )?);
        }
        if which.rnn {
            rnn.push(networks::train_rnn(
                c,
                train,
                name,
                Regularization::PerGroup,
                networks::RNN_HIDDEN,
                NETWORK_SEED,
            )?);
        }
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
        onera,
        ff,
        rnn,
        which,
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

/// Overall RMSE of predictions `f(j, series)` of coefficient j over the dynamic training runs.
fn dynamic_rmse(
    c: &Campaign,
    id: &Identification,
    j: usize,
    f: &dyn Fn(&data::Series) -> anyhow::Result<Vec<f64>>,
) -> anyhow::Result<f64> {
    let (mut s2, mut n) = (0.0, 0usize);
    for s in dynamic_series(c, &id.train, &id.coefficients) {
        let p = f(&s)?;
        s2 += p
            .iter()
            .zip(&s.y[j])
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>();
        n += p.len();
    }
    Ok((s2 / n.max(1) as f64).sqrt())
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
    if id.which.quasi_steady {
        v["quasi_steady"] = json!({
            "tables": tables_json(&qs.model),
            "damping_fourier": qs.fourier,
            "notes": qs.notes,
            "fit_errors": fit_errors(c, &qs.model, &id.train)?,
        });
    }
    if let (Some(ss), true) = (&id.state_space, id.which.state_space) {
        v["state_space"] = json!({
            "parameters": ss.parameters,
            "x0": ss.model.lag.as_ref().map(|l| l.x0.clone()),
            "tables": tables_json(&ss.model),
            "iterations": ss.iterations,
            "objective": ss.objective,
            "fit_errors": fit_errors(c, &ss.model, &id.train)?,
        });
    }
    if let Some(on) = &id.onera {
        let mut per = serde_json::Map::new();
        for (j, k) in on.coefficients.iter().enumerate() {
            let mut params = serde_json::Map::new();
            for (i, name) in onera::NAMES.iter().enumerate() {
                params.insert(
                    (*name).into(),
                    json!({"value": k.theta[i], "standard_error": k.theta_se[i]}),
                );
            }
            per.insert(
                k.name.clone(),
                json!({
                    "parameters": params,
                    "c_static": k.c_static,
                    "c_linear": k.c_linear,
                    "iterations": k.iterations,
                    "rmse_fit": k.rmse_fit,
                    "rmse_dynamic_runs": dynamic_rmse(c, id, j, &|s| on.predict(j, s))?,
                }),
            );
        }
        v["onera"] = json!({
            "units": "per unit reduced time 2Vt/c",
            "c_linear": "attached-flow curve of the Goman-Khrabrov fit, C_st + c_delta (1 - x0)",
            "coefficients": per,
        });
    }
    let cm = c.reference_length_m;
    if !id.ff.is_empty() {
        let mut nets = serde_json::Map::new();
        for (j, (name, net)) in id.coefficients.iter().zip(&id.ff).enumerate() {
            let e = dynamic_rmse(c, id, j, &|s| {
                networks::predict_ff_core(&net.weights, s, cm)
            })?;
            nets.insert(
                name.clone(),
                json!({"network": net, "rmse_dynamic_runs": e}),
            );
        }
        v["ff"] = json!({
            "features": ["alpha_rad", "alpha_dot_hat", "q_hat"],
            "experiment_groups": networks::GROUPS,
            "networks": nets,
        });
    }
    if !id.rnn.is_empty() {
        let mut nets = serde_json::Map::new();
        for (j, (name, net)) in id.coefficients.iter().zip(&id.rnn).enumerate() {
            let e = dynamic_rmse(c, id, j, &|s| networks::predict_rnn_core(net, s, cm))?;
            nets.insert(
                name.clone(),
                json!({"network": net, "rmse_dynamic_runs_closed_loop": e}),
            );
        }
        v["rnn"] = json!({
            "features": ["alpha_rad", "alpha_dot_hat"],
            "experiment_groups": networks::GROUPS,
            "networks": nets,
        });
    }
    Ok(v)
}

/// The command that regenerates the core's shipped default model (core/src/default_model.rs)
/// from the example campaign; the FMU's modelDescription (whose GUID hashes the default model)
/// follows with `cargo xtask model-description`.
pub const DEFAULT_MODEL_COMMAND: &str = "cargo run --release -p hialpha-train -- identify examples/campaign --model all --emit-default core/src/default_model.rs && cargo xtask model-description";

/// The model.rs text of an identification.
pub fn model_rs_text(c: &Campaign, id: &Identification, which: Which) -> anyhow::Result<String> {
    model_rs_text_with(c, id, which, &[])
}

/// The text of the core's shipped default model: [`model_rs_text`] of `--model all` with a
/// header that names it and its regeneration command.
pub fn default_model_text(c: &Campaign, id: &Identification) -> anyhow::Result<String> {
    let intro = [
        "The shipped default model set of hialpha-core (`core/src/default_model.rs`): every model".to_string(),
        "kind identified by `hialpha identify --model all` from the example campaign (examples/campaign,".to_string(),
        "made by `hialpha generate`, the project's virtual wind tunnel; its truth is in truth.json).".to_string(),
        "It is not a measured aircraft. A test regenerates it and requires the same bytes; after the".to_string(),
        "example campaign changes, regenerate it with".to_string(),
        format!("`{DEFAULT_MODEL_COMMAND}`."),
        String::new(),
    ];
    model_rs_text_with(c, id, Which::parse("all")?, &intro)
}

fn model_rs_text_with(
    c: &Campaign,
    id: &Identification,
    which: Which,
    intro: &[String],
) -> anyhow::Result<String> {
    let coefs = id.coefficients.join(", ");
    let g = &id.grid.nodes;
    let mut header: Vec<String> = intro.to_vec();
    header.extend([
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
    ]);
    if which.quasi_steady {
        header.push("Quasi-steady model (kind 0): C = C_st(a) + C_q(a) q_hat + C_adot(a) adot_hat; static tables".into());
        header.push(
            "fitted to the static points, damping from small-amplitude runs by Fourier analysis."
                .into(),
        );
    }
    let ss_emitted = which.state_space.then_some(()).and(id.state_space.as_ref());
    if let Some(ss) = ss_emitted {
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
    if !id.ff.is_empty() {
        header.push(format!(
            "Feed-forward network (kind 2): 3-{}-1, features [alpha_rad, alpha_dot_hat, q_hat], Levenberg-Marquardt",
            networks::FF_HIDDEN
        ));
        header.push(format!(
            "with per-experiment Bayesian regularization (seed {NETWORK_SEED}), on every training sample."
        ));
    }
    if let Some(r) = id.rnn.first() {
        header.push(format!(
            "NARX network (kind 3): {}-{}-1, features [alpha_rad, alpha_dot_hat] at {} taps and {} fed-back output,",
            r.spec.n_regressors(),
            networks::RNN_HIDDEN,
            r.spec.input_taps,
            r.spec.output_taps
        ));
        header.push(format!(
            "period {} s; trained open loop then closed loop, per-experiment Bayesian regularization.",
            r.spec.sample_period_s
        ));
    }
    if let Some(on) = &id.onera {
        header.push("ONERA model (kind 4): C_st and C_lin = C_st + c_delta (1 - x0) of the Goman-Khrabrov fit;".into());
        header.push(
            "scalars by output-error Levenberg-Marquardt (Jacobian by forward-mode dual numbers):"
                .into(),
        );
        for k in &on.coefficients {
            let parts: Vec<String> = onera::NAMES
                .iter()
                .enumerate()
                .map(|(i, n)| format!("{n} {:.4} +- {:.4}", k.theta[i], k.theta_se[i]))
                .collect();
            header.push(format!("{}: {}.", k.name, parts.join(", ")));
        }
    }
    header.push(String::new());
    header.push("Generated text: do not edit; regenerate with the command that made it.".into());
    header.push(String::new());
    header.extend(model_rs::FORM_DOC.iter().map(|l| l.to_string()));
    let set = model_rs::EmitSet {
        name: c.name.clone(),
        header,
        quasi_steady: if which.quasi_steady {
            Some(&id.quasi_steady.model)
        } else {
            None
        },
        state_space: ss_emitted.map(|s| &s.model),
        onera: id.onera.as_ref(),
        ff: id
            .coefficients
            .iter()
            .cloned()
            .zip(id.ff.iter().map(|n| &n.weights))
            .collect(),
        rnn: id.coefficients.iter().cloned().zip(id.rnn.iter()).collect(),
        reference_length_m: c.reference_length_m,
        blocks: Vec::new(),
        levels: None,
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

/// Runs `hialpha identify`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let which = Which::parse(&args.model)?;
    if args.out.is_none() && args.emit_default.is_none() {
        bail!("--out DIR is required");
    }
    let c = read_campaign(&args.campaign)?;
    let coefficients = coefficients_for(&c, &args.coefficients)?;
    let screened = crate::faults::screen_for_tool(&c, &coefficients, "identify");
    let c = screened.campaign;
    let runs = select::select(&c, &args.select)?;
    let mcoef: Vec<&String> = coefficients
        .iter()
        .filter(|k| !["cl", "cd", "cm"].contains(&k.as_str()))
        .collect();
    if args.emit_default.is_some() && (!mcoef.is_empty() || which != Which::parse("all")?) {
        bail!("--emit-default: the default model is `--model all` of cl, cd, cm");
    }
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
        crate::faults::write_faults_json(out, &screened.faults)?;
        eprintln!("hialpha identify: {} -> {}", args.model, out.display());
    }
    if let Some(p) = &args.emit_default {
        write_atomic(p, default_model_text(&c, &id)?.as_bytes())?;
    }
    Ok(())
}

//! `hialpha compare CAMPAIGN [--coefficient C] --out DIR`: Ignatyev & Khrabrov's comparison. The
//! quasi-steady model, the Goman-Khrabrov state-space model, the feed-forward network and the
//! recurrent (NARX) network are trained on the same training runs and scored on held-out runs
//! (split by run); the RNN is trained twice, with one noise precision (conventional Bayesian
//! regularization) and with one per experiment group (the seed's special regularization).
//!
//! Scores: RMSE over every sample of the validation runs, each model simulated from the run's
//! first sample (the RNN closed loop at its own resampled period, interpolated back to the
//! run's samples, its warm-up samples left out). Output:
//! `compare.json` (format `compare/1`), `compare.md`, and one SVG of measured against predicted
//! loops per validation run (at most six).

mod plot;

use crate::campaign::{read_campaign, Campaign, RunKind};
use crate::generate::rng::Rng;
use crate::identify::{self, data, networks, select, Which};
use crate::nn::Regularization;
use anyhow::{bail, Context};
use serde_json::json;
use std::io::IsTerminal;
use std::path::PathBuf;

/// Arguments of `hialpha compare`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign folder.
    pub campaign: PathBuf,
    /// Coefficient (default: cm if the campaign has it, else its first coefficient).
    #[arg(long)]
    pub coefficient: Option<String>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Use only runs whose condition matches (key=value or key=lo..hi). Repeatable.
    #[arg(long = "select", value_name = "KEY=VALUE")]
    pub select: Vec<String>,
    /// Validation runs by id (comma-separated); default: a quarter of the oscillation runs of
    /// each experiment group, drawn with --seed.
    #[arg(long, value_delimiter = ',')]
    pub validation: Vec<String>,
    /// Seed of the default split and of the networks' initial weights.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Hidden units of the networks.
    #[arg(long, default_value_t = 10)]
    pub hidden: usize,
}

/// One curve of a loop plot: (model, alpha_deg, value).
pub type Curve = (String, Vec<f64>, Vec<f64>);

/// One model's score.
#[derive(Debug, Clone)]
pub struct Score {
    /// Model name.
    pub name: String,
    /// RMSE on the validation runs.
    pub rmse_validation: f64,
    /// Per validation run.
    pub per_run: Vec<(String, f64)>,
}

/// Everything the comparison produced.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Coefficient compared.
    pub coefficient: String,
    /// Training runs (ids).
    pub training_runs: Vec<String>,
    /// Validation runs (ids).
    pub validation_runs: Vec<String>,
    /// quasi_steady, state_space, ff, rnn.
    pub models: Vec<Score>,
    /// conventional, per_experiment (rnn).
    pub regularization: Vec<Score>,
    /// Predictions for the plots: per validation run, its curves.
    pub curves: Vec<(String, Vec<Curve>)>,
    /// Identified lag parameters.
    pub lag: Option<identify::state_space::LagParameters>,
}

/// The default split: a quarter (at least one) of the oscillation runs of every experiment
/// group, chosen with the seed; static, sweep and free runs always train.
pub fn default_split(c: &Campaign, runs: &[usize], seed: u64) -> Vec<usize> {
    let mut rng = Rng::fork(seed, "compare split");
    let mut val = Vec::new();
    for g in 0..networks::GROUPS.len() {
        let mut members: Vec<usize> = runs
            .iter()
            .copied()
            .filter(|&i| c.runs[i].kind == RunKind::Oscillation && networks::group_of(c, i) == g)
            .collect();
        if members.len() < 2 {
            continue;
        }
        rng.shuffle(&mut members);
        let k = (members.len() / 4).max(1);
        val.extend_from_slice(&members[..k]);
    }
    val.sort();
    val
}

fn pooled(parts: &[(Vec<f64>, Vec<f64>)]) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for (p, m) in parts {
        s += p.iter().zip(m).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
        n += p.len();
    }
    (s / n.max(1) as f64).sqrt()
}

/// Runs the comparison on `runs` (indices), validation `val` (a subset of them).
pub fn compare(
    c: &Campaign,
    runs: &[usize],
    val: &[usize],
    coefficient: &str,
    seed: u64,
    hidden: usize,
) -> anyhow::Result<Comparison> {
    if !c.coefficients.iter().any(|k| k == coefficient) {
        bail!("coefficient {coefficient:?} is not in the campaign");
    }
    let train: Vec<usize> = runs.iter().copied().filter(|i| !val.contains(i)).collect();
    if val.is_empty() || train.is_empty() {
        bail!("the split needs training and validation runs");
    }
    let coefs = vec![coefficient.to_string()];
    let vseries: Vec<data::Series> = val
        .iter()
        .map(|&i| {
            data::series(c, i, &coefs).ok_or_else(|| {
                anyhow::anyhow!("validation run {} has no time column", c.runs[i].id)
            })
        })
        .collect::<anyhow::Result<_>>()?;
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(6);
        b.set_message("quasi_steady");
        Some(b)
    } else {
        None
    };
    let step = |msg: &'static str| {
        if let Some(b) = &bar {
            b.inc(1);
            b.set_message(msg);
        }
    };
    let qs_only = identify::identify(
        c,
        &train,
        &coefs,
        Which {
            quasi_steady: true,
            state_space: false,
            ..Which::NONE
        },
    )?;
    step("state_space");
    let all = identify::identify(
        c,
        &train,
        &coefs,
        Which {
            quasi_steady: true,
            state_space: true,
            ..Which::NONE
        },
    )?;
    let ss = all
        .state_space
        .as_ref()
        .map(|s| s.model.clone())
        .ok_or_else(|| anyhow::anyhow!("no state-space fit"))?;
    step("ff");
    let ff = networks::train_ff(
        c,
        &train,
        coefficient,
        Regularization::PerGroup,
        hidden,
        seed,
    )?;
    step("rnn (per experiment)");
    let rnn_pg = networks::train_rnn(
        c,
        &train,
        coefficient,
        Regularization::PerGroup,
        hidden,
        seed,
    )?;
    step("rnn (conventional)");
    let rnn_cv = networks::train_rnn(
        c,
        &train,
        coefficient,
        Regularization::Conventional,
        hidden,
        seed,
    )?;
    step("scoring");
    let cm = c.reference_length_m;
    let mut parts: Vec<Vec<(Vec<f64>, Vec<f64>)>> = vec![Vec::new(); 5];
    let mut curves = Vec::new();
    for s in &vseries {
        let alpha_deg: Vec<f64> = s
            .alpha_rad
            .iter()
            .map(|a| a / identify::grid::D2R)
            .collect();
        let pq = qs_only.quasi_steady.model.predict(0, s)?;
        let ps = ss.predict(0, s)?;
        let pf = networks::predict_ff(&ff, s, cm);
        let (pr, mr, ra) = networks::predict_rnn(&rnn_pg, s, cm)?;
        let (pc, mc, _) = networks::predict_rnn(&rnn_cv, s, cm)?;
        let ra: Vec<f64> = ra.iter().map(|a| a / identify::grid::D2R).collect();
        parts[0].push((pq.clone(), s.y[0].clone()));
        parts[1].push((ps.clone(), s.y[0].clone()));
        parts[2].push((pf.clone(), s.y[0].clone()));
        parts[3].push((pr.clone(), mr));
        parts[4].push((pc, mc));
        curves.push((
            s.id.clone(),
            vec![
                ("measured".to_string(), alpha_deg.clone(), s.y[0].clone()),
                ("quasi_steady".to_string(), alpha_deg.clone(), pq),
                ("state_space".to_string(), alpha_deg.clone(), ps),
                ("ff".to_string(), alpha_deg, pf),
                ("rnn".to_string(), ra, pr),
            ],
        ));
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let names = ["quasi_steady", "state_space", "ff", "rnn", "conventional"];
    let score = |m: usize, name: &str| Score {
        name: name.to_string(),
        rmse_validation: pooled(&parts[m]),
        per_run: vseries
            .iter()
            .zip(&parts[m])
            .map(|(s, (p, y))| (s.id.clone(), data::rmse(p, y)))
            .collect(),
    };
    let models: Vec<Score> = (0..4).map(|m| score(m, names[m])).collect();
    let regularization = vec![score(4, "conventional"), score(3, "per_experiment")];
    Ok(Comparison {
        coefficient: coefficient.to_string(),
        training_runs: train.iter().map(|&i| c.runs[i].id.clone()).collect(),
        validation_runs: val.iter().map(|&i| c.runs[i].id.clone()).collect(),
        models,
        regularization,
        curves,
        lag: all.state_space.map(|s| s.parameters),
    })
}

/// compare.json.
pub fn compare_json(r: &Comparison) -> serde_json::Value {
    json!({
        "format": "compare/1",
        "validation_runs": r.validation_runs,
        "models": r.models.iter().map(|m| json!({"name": m.name, "rmse_validation": m.rmse_validation})).collect::<Vec<_>>(),
        "regularization": r.regularization.iter().map(|m| json!({"name": m.name, "rmse_validation": m.rmse_validation})).collect::<Vec<_>>(),
    })
}

/// compare.md.
pub fn compare_md(c: &Campaign, r: &Comparison) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "# Model comparison: {} ({})\n", c.name, r.coefficient);
    let _ = writeln!(s, "Campaign data SHA-256 `{}`. {} training runs, {} validation runs (held out, split by run): {}.\n", c.data_hash, r.training_runs.len(), r.validation_runs.len(), r.validation_runs.join(", "));
    let _ = writeln!(s, "| model | RMSE on validation runs |\n|---|---|");
    for m in &r.models {
        let _ = writeln!(s, "| {} | {:.5} |", m.name, m.rmse_validation);
    }
    let _ = writeln!(s, "\nRNN regularization (same network, same data):\n\n| regularization | RMSE on validation runs |\n|---|---|");
    for m in &r.regularization {
        let _ = writeln!(s, "| {} | {:.5} |", m.name, m.rmse_validation);
    }
    if let Some(p) = &r.lag {
        let _ = writeln!(s, "\nState-space fit: tau1 = {:.3} +- {:.3}, tau2 = {:.3} +- {:.3} (c/V), alpha* = {:.2} +- {:.2} deg.", p.tau1, p.tau1_se, p.tau2, p.tau2_se, p.alpha_star_deg, p.alpha_star_deg_se);
    }
    let _ = writeln!(
        s,
        "\n## Per validation run\n\n| run | {} |\n|---|{}",
        r.models
            .iter()
            .map(|m| m.name.as_str())
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(r.models.len())
    );
    for (k, id) in r.validation_runs.iter().enumerate() {
        let _ = writeln!(
            s,
            "| {id} | {} |",
            r.models
                .iter()
                .map(|m| format!("{:.5}", m.per_run[k].1))
                .collect::<Vec<_>>()
                .join(" | ")
        );
    }
    let _ = writeln!(s, "\nScores: RMSE over every sample of each validation run, each model simulated from the run's first sample; the RNN closed loop at its resampled period after its warm-up. Loops: loop_<run>.svg.");
    s
}

/// Runs `hialpha compare`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let c = read_campaign(&args.campaign)?;
    let coefficient = match args.coefficient {
        Some(k) => k,
        None => c
            .coefficients
            .iter()
            .find(|k| *k == "cm")
            .unwrap_or(&c.coefficients[0])
            .clone(),
    };
    let screened =
        crate::faults::screen_for_tool(&c, std::slice::from_ref(&coefficient), "compare");
    let c = screened.campaign;
    let runs = select::select(&c, &args.select)?;
    let val: Vec<usize> = if args.validation.is_empty() {
        default_split(&c, &runs, args.seed)
    } else {
        args.validation
            .iter()
            .map(|id| {
                c.runs
                    .iter()
                    .position(|r| &r.id == id)
                    .filter(|i| runs.contains(i))
                    .ok_or_else(|| {
                        anyhow::anyhow!("--validation: run {id:?} is not among the selected runs")
                    })
            })
            .collect::<anyhow::Result<_>>()?
    };
    let r = compare(&c, &runs, &val, &coefficient, args.seed, args.hidden)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    crate::emit::write_atomic(
        &args.out.join("compare.json"),
        serde_json::to_string_pretty(&compare_json(&r))?.as_bytes(),
    )?;
    crate::emit::write_atomic(&args.out.join("compare.md"), compare_md(&c, &r).as_bytes())?;
    crate::faults::write_faults_json(&args.out, &screened.faults)?;
    for (id, curves) in r.curves.iter().take(6) {
        let svg = plot::loops_svg(id, &r.coefficient, curves)?;
        crate::emit::write_atomic(&args.out.join(format!("loop_{id}.svg")), svg.as_bytes())?;
    }
    for m in r.models.iter().chain(&r.regularization) {
        eprintln!(
            "hialpha compare: {:<16} rmse_validation {:.5}",
            m.name, m.rmse_validation
        );
    }
    Ok(())
}

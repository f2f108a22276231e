//! `hialpha diagnose`: show what the quasi-steady simulation gets wrong, name the cause from
//! the catalogue (docs/diagnosis-report.md), extend the model, and measure the gain on runs the
//! fit did not see.
//!
//! Pipeline: [`prep`] (runs to SI series) -> [`split`] (train/validation by run) ->
//! [`baseline`] (quasi-steady identification) -> [`signatures`] (where the error sits) ->
//! [`search`] over the catalogue's [`structure::Effect`]s with greedy selection in [`engine`]
//! -> [`report`] (JSON, Markdown), [`html`], [`artifact`] (model.json, model.rs).

pub mod artifact;
pub mod baseline;
pub mod ceiling;
pub mod engine;
pub mod evidence;
pub mod html;
pub mod linalg;
pub mod metrics;
pub mod prep;
pub mod report;
pub mod rules;
pub mod search;
pub mod signatures;
pub mod split;
pub mod structure;
pub mod testbed;

pub use engine::{diagnose, Diagnosis, Options};

use crate::emit::write_atomic;
use std::path::{Path, PathBuf};

/// Arguments of `hialpha diagnose`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The campaign folder (campaign.toml and its CSV files).
    pub campaign: PathBuf,
    /// Coefficient column to diagnose (default: the campaign's first).
    #[arg(long)]
    pub coefficient: Option<String>,
    /// Output folder (default: a new folder `diagnosis-<campaign>-<n>` in the working directory).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the black-box ceiling (report.json's `ceiling` then says it was not measured).
    #[arg(long)]
    pub no_ceiling: bool,
}

/// Writes report.json, report.md, report.html, model.json and model.rs into `dir`.
pub fn write_outputs(d: &Diagnosis, dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("{}: {e}", dir.display()))?;
    // The artefact first: report.json records its own core-evaluated held-out RMSE.
    let art = artifact::core_artifact(d)?;
    let mut rep = report::json_report(d);
    rep["artifact"] = artifact::report_entry(d, &art);
    let json = serde_json::to_string_pretty(&rep)?;
    write_atomic(&dir.join("report.json"), json.as_bytes())?;
    write_atomic(
        &dir.join("report.md"),
        report::markdown_report(d).as_bytes(),
    )?;
    write_atomic(&dir.join("report.html"), html::html_report(d).as_bytes())?;
    // model.rs holds cl, cd, cm only (the core's model set); for another coefficient
    // model.json says so instead of the diagnosis failing.
    let rs = artifact::model_rs(d, &art);
    let mut mj = artifact::model_json(d, &art);
    mj["core_model"]["model_rs"] = match &rs {
        Ok(_) => "model.rs".into(),
        Err(e) => format!("not written: {e}").into(),
    };
    let mj = serde_json::to_string_pretty(&mj)?;
    write_atomic(&dir.join("model.json"), mj.as_bytes())?;
    if let Ok(rs) = rs {
        write_atomic(&dir.join("model.rs"), rs.as_bytes())?;
    }
    Ok(())
}

fn default_out(campaign: &Path, name: &str) -> anyhow::Result<PathBuf> {
    let slug: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect::<String>()
        .split('-')
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join("-");
    let cwd = std::env::current_dir()?;
    let camp = std::fs::canonicalize(campaign).unwrap_or_else(|_| campaign.to_path_buf());
    for n in 1..10_000 {
        let p = cwd.join(format!(
            "diagnosis-{}-{n}",
            if slug.is_empty() { "campaign" } else { &slug }
        ));
        if !p.exists() && !p.starts_with(&camp) {
            return Ok(p);
        }
    }
    anyhow::bail!("no free output folder name in {}", cwd.display())
}

/// Runs `hialpha diagnose`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let t0 = std::time::Instant::now();
    let campaign = crate::campaign::read_campaign(&args.campaign)?;
    let opts = Options {
        coefficient: args.coefficient.clone(),
        ceiling: !args.no_ceiling,
        ..Options::default()
    };
    let mut d = diagnose(&campaign, &opts)?;
    d.run_time_s = t0.elapsed().as_secs_f64();
    let out = match args.out {
        Some(o) => o,
        None => default_out(&args.campaign, &campaign.name)?,
    };
    if let (Ok(a), Ok(b)) = (
        std::fs::canonicalize(&args.campaign),
        std::fs::canonicalize(out.parent().unwrap_or(Path::new("."))),
    ) {
        anyhow::ensure!(
            !b.join(out.file_name().unwrap_or_default()).starts_with(&a),
            "--out {} lies inside the campaign folder; the campaign is never written to",
            out.display()
        );
    }
    write_outputs(&d, &out)?;
    println!("{}", report::headline(&d));
    println!("report: {}", out.join("report.html").display());
    Ok(())
}

//! `hialpha simulate SCENARIO.toml --out DIR`: fly a 6-DOF scenario of Sibilski's paper with the
//! core's aircraft and write `DIR/trajectory.csv` plus SVG time histories.
//!
//! A scenario with `[[cases]]` (or `compare_aero = true`) writes one subdirectory per case
//! (`DIR/<case>/trajectory.csv`, figures) and overlay figures `DIR/compare_*.svg`.

pub mod fly;
pub mod output;
pub mod scenario;

use anyhow::{Context, Result};
use std::path::PathBuf;

/// Arguments of `hialpha simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (TOML; see examples/scenarios/).
    pub scenario: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Aerodynamic model for every case, replacing the scenario's `aero` key.
    #[arg(long, value_parser = ["quasi_steady", "unsteady"])]
    pub aero: Option<String>,
}

/// Runs `hialpha simulate`.
pub fn run(args: Args) -> Result<()> {
    let sc = scenario::Scenario::load(&args.scenario)?;
    let aero = match args.aero.as_deref() {
        Some("quasi_steady") => Some(scenario::AeroKey::QuasiSteady),
        Some("unsteady") => Some(scenario::AeroKey::Unsteady),
        _ => None,
    };
    let specs = fly::cases(&sc, aero);
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let flights: Vec<fly::Flight> = specs
        .iter()
        .map(|c| fly::fly(&sc, c).with_context(|| format!("case {:?}", c.name)))
        .collect::<Result<_>>()?;
    let single = flights.len() == 1 && flights[0].name.is_empty();
    for f in &flights {
        let dir = if single {
            args.out.clone()
        } else {
            args.out.join(&f.name)
        };
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        crate::emit::write_atomic(&dir.join("trajectory.csv"), output::csv(f).as_bytes())?;
        let title = if single {
            format!("{} ({})", sc.title, f.aero.name())
        } else {
            format!("{} [{}]", sc.title, f.name)
        };
        for (name, svg) in output::flight_figures(&title, f)? {
            crate::emit::write_atomic(&dir.join(name), svg.as_bytes())?;
        }
        summary(f);
    }
    if !single {
        for (name, svg) in output::comparison_figures(&sc.title, &flights)? {
            crate::emit::write_atomic(&args.out.join(name), svg.as_bytes())?;
        }
    }
    Ok(())
}

/// One line per flight on stdout: the numbers a reader checks first.
fn summary(f: &fly::Flight) {
    let rows = &f.rows;
    let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
        return;
    };
    let max_alpha = rows
        .iter()
        .map(|r| r.out.alpha_rad.to_degrees())
        .fold(f64::MIN, f64::max);
    let min_v = rows
        .iter()
        .map(|r| r.out.airspeed_m_s)
        .fold(f64::MAX, f64::min);
    let (h_min, h_max) = rows.iter().fold((f64::MAX, f64::MIN), |(a, b), r| {
        (a.min(r.out.altitude_m), b.max(r.out.altitude_m))
    });
    println!(
        "{:<28} {:<12} t_end {:6.2} s  alpha_max {:6.1} deg  V {:6.1} -> min {:6.1} m/s  H {:7.1} .. {:7.1} m",
        if f.name.is_empty() { "flight" } else { &f.name },
        f.aero.name(),
        last.out.time_s,
        max_alpha,
        first.out.airspeed_m_s,
        min_v,
        h_min,
        h_max
    );
    for n in &f.notes {
        println!("    {n}");
    }
}

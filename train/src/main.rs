//! The `hialpha` command line.
use clap::{Parser, Subcommand};
use hialpha_train::{compare, diagnose, flight, generate, identify, simulate};

/// hialpha: unsteady aerodynamics at high angles of attack.
#[derive(Debug, Parser)]
#[command(name = "hialpha", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Make a campaign with the virtual wind tunnel.
    Generate(generate::Args),
    /// Identify one model from a campaign; writes model.json and model.rs.
    Identify(identify::Args),
    /// Ignatyev & Khrabrov's comparison of models on held-out runs.
    Compare(compare::Args),
    /// Show what the quasi-steady model gets wrong, name the cause, extend, measure the gain.
    Diagnose(diagnose::Args),
    /// Fly a 6-DOF scenario.
    Simulate(simulate::Args),
    /// Check flight records against kinematics (sensor errors with standard errors) and
    /// derive the aerodynamic coefficients they imply.
    Reconstruct(flight::Args),
    /// Re-fly the held-out manoeuvres of a diagnosed flight from their recorded controls with
    /// the quasi-steady model and with the diagnosed extension.
    Reflight(flight::reflight::Args),
}

fn main() {
    // Rust ignores SIGPIPE, so `hialpha ... | head` would panic in println! once head has
    // closed the pipe; with the default action the command ends quietly, as Unix tools do.
    #[cfg(unix)]
    // SAFETY: called first in main, before any thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Generate(a) => generate::run(a),
        Command::Identify(a) => identify::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Diagnose(a) => diagnose::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Reconstruct(a) => flight::run(a),
        Command::Reflight(a) => flight::reflight::run(a),
    };
    if let Err(e) = result {
        eprintln!("hialpha: error: {e:#}");
        std::process::exit(1);
    }
}

//! `cargo xtask <task>`: build steps that cargo alone does not do.
//!
//! - `fmu [--model PATH] [--out DIR] [--host-only]`: build the FMI 2.0 and 3.0 FMUs for
//!   x86-64 Linux, x86-64 Windows and aarch64 Linux (see `fmu.rs`).
//! - `dist PREFIX`: install the C library, its header, pkg-config file and CMake package
//!   (see `dist.rs`).
//! - `model-description [--check]`: regenerate (or check) `modelDescription/`.
mod dist;
mod fmu;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => fmu::build_fmus(&args[1..]),
        Some("dist") => dist::dist(&args[1..]),
        Some("model-description") => fmu::model_description(&args[1..]),
        _ => {
            eprintln!("usage: cargo xtask fmu [--model PATH/model.rs] [--out DIR] [--host-only] | dist PREFIX | model-description [--check]");
            std::process::exit(2);
        }
    };
    if let Err(e) = result {
        eprintln!("xtask: {e:#}");
        std::process::exit(1);
    }
}

//! Helper of `cargo xtask fmu` and of the FMU tests, built with the same model as the FMU:
//!
//! - `hialpha-fmu-tool model-description fmi2|fmi3` prints the modelDescription.xml.
//! - `hialpha-fmu-tool token` prints the GUID / instantiationToken.
//! - `hialpha-fmu-tool kinds` prints the model kinds the compiled-in set provides.
//! - `hialpha-fmu-tool reference [--model K] [--tau1 X] [--tau2 X] [--reference-length-m X]`
//!   simulates through the core directly (not through the FMU code): reads CSV rows
//!   `dt_s,alpha_deg,q_deg_s,airspeed_m_s,canard_deg` from stdin, the first with dt_s = 0
//!   giving the initial steady state, and prints `cl,cd,cm,x_sep,flags` per row with every
//!   digit (`{:?}` round-trips f64).
use std::io::{BufRead, Write};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("hialpha-fmu-tool: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &[String]) -> Result<(), String> {
    match args.first().map(String::as_str) {
        Some("model-description") => {
            let xml = match args.get(1).map(String::as_str) {
                Some("fmi2") => hialpha_fmu::model_description::fmi2(),
                Some("fmi3") => hialpha_fmu::model_description::fmi3(),
                _ => return Err("usage: model-description fmi2|fmi3".into()),
            };
            print!("{xml}");
            Ok(())
        }
        Some("token") => {
            println!("{}", hialpha_fmu::token::TOKEN);
            Ok(())
        }
        Some("reference") => reference(&args[1..]),
        Some("kinds") => {
            let k: Vec<String> = hialpha_fmu::plant::available_kinds().iter().map(|k| k.to_string()).collect();
            println!("{}", k.join(" "));
            Ok(())
        }
        _ => Err("usage: hialpha-fmu-tool model-description fmi2|fmi3 | token | kinds | reference [options] < input.csv".into()),
    }
}

fn reference(args: &[String]) -> Result<(), String> {
    let mut o = hialpha_fmu::reference::Options::default();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = || -> Result<f64, String> {
            it.next()
                .ok_or(format!("{a} needs a value"))?
                .parse::<f64>()
                .map_err(|e| format!("{a}: {e}"))
        };
        match a.as_str() {
            "--model" => o.kind = Some(val()? as u32),
            "--tau1" => o.tau1 = Some(val()?),
            "--tau2" => o.tau2 = Some(val()?),
            "--reference-length-m" => o.reference_length_m = Some(val()?),
            _ => return Err(format!("unknown option {a}")),
        }
    }
    let mut sim = hialpha_fmu::reference::Reference::new(&o)?;
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    for (n, line) in stdin.lock().lines().enumerate() {
        let line = line.map_err(|e| e.to_string())?;
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("stdin line {}: {e}", n + 1))?;
        if f.len() != 5 {
            return Err(format!(
                "stdin line {}: expected 5 columns, got {}",
                n + 1,
                f.len()
            ));
        }
        let o = sim
            .row(f[0], [f[1], f[2], f[3], f[4]])
            .map_err(|e| format!("stdin line {}: {e}", n + 1))?;
        writeln!(
            out,
            "{:?},{:?},{:?},{:?},{}",
            o[0], o[1], o[2], o[3], o[4] as u32
        )
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}

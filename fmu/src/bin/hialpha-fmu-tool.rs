//! Helper of `cargo xtask fmu` and of the FMU tests, built with the same model as the FMU:
//!
//! - `hialpha-fmu-tool model-description fmi2|fmi3 [aero|aircraft]` prints the
//!   modelDescription.xml of the aerodynamic (default) or the aircraft FMU.
//! - `hialpha-fmu-tool aircraft-reference [--aero-model K] [--trim-airspeed-m-s X]
//!   [--trim-altitude-m X]` flies the core's aircraft directly: trims, then reads CSV rows
//!   `dt_s,elevator_deg,aileron_deg,rudder_deg,throttle` (the first with dt_s = 0: the trim
//!   point) and prints the trajectory columns per row (see `hialpha_fmu::aircraft_reference`).
//! - `hialpha-fmu-tool documentation [aero|aircraft]` prints the FMU's
//!   `documentation/index.html`.
//! - `hialpha-fmu-tool token [aero|aircraft]` prints the GUID / instantiationToken.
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
            use hialpha_fmu::model_description::{fmi2_of, fmi3_of};
            type Aero = hialpha_fmu::plant::Plant;
            type Aircraft = hialpha_fmu::aircraft_plant::Plant;
            let plant = args.get(2).map(String::as_str).unwrap_or("aero");
            let xml = match (args.get(1).map(String::as_str), plant) {
                (Some("fmi2"), "aero") => fmi2_of::<Aero>(),
                (Some("fmi3"), "aero") => fmi3_of::<Aero>(),
                (Some("fmi2"), "aircraft") => fmi2_of::<Aircraft>(),
                (Some("fmi3"), "aircraft") => fmi3_of::<Aircraft>(),
                _ => return Err("usage: model-description fmi2|fmi3 [aero|aircraft]".into()),
            };
            print!("{xml}");
            Ok(())
        }
        Some("documentation") => {
            match args.get(1).map(String::as_str) {
                None | Some("aero") => print!("{}", hialpha_fmu::documentation::aero()),
                Some("aircraft") => print!("{}", hialpha_fmu::documentation::aircraft()),
                Some(p) => return Err(format!("documentation: unknown plant {p} (aero|aircraft)")),
            }
            Ok(())
        }
        Some("token") => {
            match args.get(1).map(String::as_str) {
                None | Some("aero") => println!("{}", hialpha_fmu::token::TOKEN),
                Some("aircraft") => println!("{}", hialpha_fmu::token::AIRCRAFT_TOKEN),
                Some(p) => return Err(format!("token: unknown plant {p} (aero|aircraft)")),
            }
            Ok(())
        }
        Some("reference") => reference(&args[1..]),
        Some("aircraft-reference") => aircraft_reference(&args[1..]),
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

fn aircraft_reference(args: &[String]) -> Result<(), String> {
    let mut o = hialpha_fmu::aircraft_reference::Options::default();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let v = it
            .next()
            .ok_or(format!("{a} needs a value"))?
            .parse::<f64>()
            .map_err(|e| format!("{a}: {e}"))?;
        match a.as_str() {
            "--aero-model" => o.aero_model = v as i32,
            "--trim-airspeed-m-s" => o.trim_airspeed_m_s = v,
            "--trim-altitude-m" => o.trim_altitude_m = v,
            _ => return Err(format!("unknown option {a}")),
        }
    }
    let stdin = std::io::stdin();
    let mut rows = Vec::new();
    for (i, line) in stdin.lock().lines().enumerate() {
        let line = line.map_err(|e| e.to_string())?;
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("stdin line {}: {e}", i + 1))?;
        if f.len() != 5 {
            return Err(format!("stdin line {}: expected 5 columns", i + 1));
        }
        rows.push([f[0], f[1], f[2], f[3], f[4]]);
    }
    let out = hialpha_fmu::aircraft_reference::simulate(&o, &rows)?;
    let mut w = std::io::BufWriter::new(std::io::stdout().lock());
    for r in out {
        let s: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
        writeln!(w, "{}", s.join(",")).map_err(|e| e.to_string())?;
    }
    Ok(())
}

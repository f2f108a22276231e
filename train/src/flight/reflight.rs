//! The re-flight check: a held-out manoeuvre flown again in the six-degree-of-freedom aircraft
//! from its recorded controls and throttle, from the reconstructed state at its first sample,
//! with the aircraft's quasi-steady model (the baseline) and with the model the diagnosis
//! extended, and compared with what the aircraft did (the reconstruction).
//!
//! The extension flown is the diagnosed separation lag given to every strip of the aircraft:
//! the strips keep their own static separation curves x0 (the quasi-steady model's stall),
//! and separate with the diagnosed tau1 and tau2 (c/V of each strip's chord and speed), the
//! section dynamics the core's unsteady aircraft already has. An effect without a strip-level
//! counterpart is not flown.

use anyhow::{anyhow, bail, Result};
use hialpha_core::aircraft::{data, AeroMode, Aircraft, Controls, InitialCondition};

/// The reconstructed flight of one record: what the re-flight starts from, is driven by and is
/// compared with.
#[derive(Debug, Clone)]
pub struct FlownRecord {
    /// Run id.
    pub id: String,
    /// Time (s).
    pub t: Vec<f64>,
    /// Airspeed (m/s).
    pub airspeed_m_s: Vec<f64>,
    /// Angle of attack (rad).
    pub alpha_rad: Vec<f64>,
    /// Sideslip (rad).
    pub beta_rad: Vec<f64>,
    /// Corrected body rates (rad/s).
    pub pqr_rad_s: Vec<[f64; 3]>,
    /// Attitude phi, theta, psi (rad), as integrated by the reconstruction.
    pub euler_rad: Vec<[f64; 3]>,
    /// Altitude (m).
    pub altitude_m: Vec<f64>,
    /// Recorded elevator, aileron, rudder (rad).
    pub controls_rad: Vec<[f64; 3]>,
    /// Recorded throttle.
    pub throttle: Vec<f64>,
}

/// The four signals compared: alpha (deg), q (deg/s), theta (deg), airspeed (m/s).
pub const SIGNALS: [&str; 4] = ["alpha_deg", "q_deg_s", "theta_deg", "airspeed_m_s"];

/// Departure margin on alpha (deg): the re-flight has departed from the record once its alpha
/// differs by more than this.
pub const DEPARTURE_ALPHA_DEG: f64 = 5.0;

/// A re-flight against its record.
#[derive(Debug, Clone)]
pub struct Reflown {
    /// The signals of [`SIGNALS`] at each sample of the record that was flown.
    pub flown: Vec<[f64; 4]>,
    /// RMS of flown minus record over the manoeuvre, per signal.
    pub rms: [f64; 4],
    /// Time from the start until alpha differs by more than [`DEPARTURE_ALPHA_DEG`], if it
    /// does.
    pub departure_s: Option<f64>,
    /// Why the flight ended before the record did, if it did.
    pub ended: Option<String>,
}

fn signals(r: &FlownRecord, k: usize) -> [f64; 4] {
    [
        r.alpha_rad[k].to_degrees(),
        r.pqr_rad_s[k][1].to_degrees(),
        r.euler_rad[k][1].to_degrees(),
        r.airspeed_m_s[k],
    ]
}

/// The generic fighter with the diagnosed separation lag in every strip (tau1, tau2 in c/V).
pub fn lagged_fighter(tau1: f64, tau2: f64) -> Result<Aircraft<f64>> {
    let mut d = data::generic_fighter::<f64>();
    let n = d.strip_count;
    for st in d.strips[..n].iter_mut() {
        st.section.tau1 = tau1;
        st.section.tau2 = tau2;
    }
    Aircraft::new(d, AeroMode::Unsteady).map_err(|e| anyhow!("aircraft data: {e}"))
}

/// Flies `ac` through the record: from its reconstructed first state, the recorded controls and
/// throttle held over each sample interval (sub-stepped to at most 5 ms).
pub fn reflight(ac: &Aircraft<f64>, r: &FlownRecord) -> Result<Reflown> {
    let n = r.t.len();
    if n < 2 {
        bail!("run {:?}: too few samples to re-fly", r.id);
    }
    let controls = |k: usize| Controls {
        elevator_rad: r.controls_rad[k][0],
        aileron_rad: r.controls_rad[k][1],
        rudder_rad: r.controls_rad[k][2],
        throttle: r.throttle[k].clamp(0.0, 1.0),
    };
    let [phi, theta, psi] = r.euler_rad[0];
    let ic = InitialCondition {
        airspeed_m_s: r.airspeed_m_s[0],
        alpha_rad: r.alpha_rad[0],
        beta_rad: r.beta_rad[0],
        rates_rad_s: r.pqr_rad_s[0],
        phi_rad: phi,
        theta_rad: theta,
        psi_rad: psi,
        altitude_m: r.altitude_m[0],
        ..InitialCondition::default()
    };
    let mut st = ac
        .initial_state(&ic, &controls(0))
        .map_err(|e| anyhow!("run {:?}: initial state: {e}", r.id))?;
    let out = |st: &_, c: &Controls<f64>| {
        let o = ac.outputs(st, c);
        [
            o.alpha_rad.to_degrees(),
            o.q_rad_s.to_degrees(),
            o.theta_rad.to_degrees(),
            o.airspeed_m_s,
        ]
    };
    let mut flown = vec![out(&st, &controls(0))];
    let mut ended = None;
    'samples: for k in 1..n {
        let c = controls(k - 1);
        let dt = r.t[k] - r.t[k - 1];
        let m = (dt / 0.005).ceil().max(1.0) as usize;
        for _ in 0..m {
            if let Err(e) = ac.step(&mut st, &c, dt / m as f64) {
                ended = Some(format!("at {:.2} s: {e}", r.t[k - 1] - r.t[0]));
                break 'samples;
            }
        }
        flown.push(out(&st, &controls(k)));
    }
    let mut se = [0.0; 4];
    let mut departure_s = None;
    for (k, f) in flown.iter().enumerate() {
        let want = signals(r, k);
        for i in 0..4 {
            se[i] += (f[i] - want[i]).powi(2);
        }
        if departure_s.is_none() && (f[0] - want[0]).abs() > DEPARTURE_ALPHA_DEG {
            departure_s = Some(r.t[k] - r.t[0]);
        }
    }
    // A flight that ended early has departed where it ended.
    if departure_s.is_none() && flown.len() < n {
        departure_s = Some(r.t[flown.len() - 1] - r.t[0]);
    }
    let rms = se.map(|s| (s / flown.len() as f64).sqrt());
    Ok(Reflown {
        flown,
        rms,
        departure_s,
        ended,
    })
}

/// Arguments of `hialpha reflight`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign of flight records (campaign/1 with `aircraft`), as given to `hialpha
    /// reconstruct`.
    pub campaign: std::path::PathBuf,
    /// The diagnosis of its reconstruction (the folder `hialpha diagnose` wrote).
    #[arg(long)]
    pub diagnosis: std::path::PathBuf,
    /// Output folder (must not exist, or be empty): reflight.json and a CSV per run.
    #[arg(long)]
    pub out: std::path::PathBuf,
}

/// The extension a diagnosis report names that the aircraft can fly: the separation lag's
/// `(tau1, tau2)`, or why there is none.
pub fn flown_extension(report: &serde_json::Value) -> std::result::Result<(f64, f64), String> {
    let findings = report["findings"].as_array().cloned().unwrap_or_default();
    match findings.iter().find(|f| f["effect"] == "separation_lag") {
        Some(f) => {
            let p = &f["parameters"];
            match (p["tau1"].as_f64(), p["tau2"].as_f64()) {
                (Some(t1), Some(t2)) => Ok((t1, t2)),
                _ => Err("the separation lag's tau1 and tau2 are missing".into()),
            }
        }
        None => Err(format!(
            "the diagnosis names no separation lag ({}): nothing the strips can fly",
            if findings.is_empty() {
                "no finding".to_string()
            } else {
                findings
                    .iter()
                    .map(|f| f["effect"].as_str().unwrap_or("?").to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        )),
    }
}

fn reflown_json(r: &Reflown) -> serde_json::Value {
    let rms: serde_json::Map<String, serde_json::Value> = SIGNALS
        .iter()
        .zip(r.rms)
        .map(|(n, v)| (format!("rms_{n}"), serde_json::json!(v)))
        .collect();
    serde_json::json!({
        "rms": rms,
        "departure_s": r.departure_s,
        "ended_early": r.ended,
    })
}

/// Runs `hialpha reflight`.
pub fn run(args: Args) -> Result<()> {
    use anyhow::Context;
    let text = std::fs::read(args.diagnosis.join("report.json"))
        .with_context(|| format!("cannot read {}/report.json", args.diagnosis.display()))?;
    let report: serde_json::Value = serde_json::from_slice(&text)
        .with_context(|| format!("{}/report.json", args.diagnosis.display()))?;
    let (campaign, aircraft) = crate::campaign::read_flight_campaign(&args.campaign)?;
    if aircraft.quasi_steady_model().is_none() {
        bail!(
            "aircraft {:?} has no aerodynamic model to fly (the re-flight flies the core's \
             generic fighter)",
            aircraft.key
        );
    }
    let rec = super::reconstruct(&campaign, &aircraft)?;
    if report["campaign"].as_str() != Some(rec.campaign.name.as_str()) {
        bail!(
            "the diagnosis is of {:?}, not of this flight's reconstruction {:?}",
            report["campaign"],
            rec.campaign.name
        );
    }
    let held: Vec<String> = report["validation_runs"]
        .as_array()
        .map(|v| {
            v.iter()
                .filter_map(|x| x.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    if held.is_empty() {
        bail!("the diagnosis report has no validation_runs");
    }
    let base = crate::campaign::AircraftSpec::fighter_aircraft(AeroMode::QuasiSteady);
    let ext = match flown_extension(&report) {
        Ok((t1, t2)) => Some(((t1, t2), lagged_fighter(t1, t2)?)),
        Err(why) => {
            eprintln!("hialpha reflight: {why}; the baseline alone is flown");
            None
        }
    };
    let out = &args.out;
    super::refuse_non_empty(out)?;
    let mut runs = Vec::new();
    let mut csvs = Vec::new();
    println!(
        "{:<22} {:>43} {:>43}",
        "run", "baseline RMS alpha q theta V, departure", "extended RMS alpha q theta V, departure"
    );
    for id in &held {
        let fl = rec
            .flown
            .iter()
            .find(|f| &f.id == id)
            .with_context(|| format!("held-out run {id:?} is not among the reconstructed"))?;
        let b = reflight(&base, fl)?;
        let e = ext.as_ref().map(|(_, ac)| reflight(ac, fl)).transpose()?;
        let fmt = |r: &Reflown| {
            format!(
                "{:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>10}",
                r.rms[0],
                r.rms[1],
                r.rms[2],
                r.rms[3],
                r.departure_s
                    .map_or("-".to_string(), |t| format!("{t:.2} s"))
            )
        };
        println!(
            "{id:<22} {:>43} {:>43}",
            fmt(&b),
            e.as_ref().map_or("-".into(), fmt)
        );
        let mut csv = String::from("t_s");
        for who in ["record", "baseline", "extended"] {
            if who == "extended" && e.is_none() {
                continue;
            }
            for s in SIGNALS {
                csv.push_str(&format!(",{s}_{who}"));
            }
        }
        csv.push('\n');
        for k in 0..fl.t.len() {
            csv.push_str(&format!("{}", fl.t[k]));
            let mut row = vec![Some(signals(fl, k)), b.flown.get(k).copied()];
            if let Some(e) = &e {
                row.push(e.flown.get(k).copied());
            }
            for v in row {
                for i in 0..4 {
                    match v {
                        Some(v) => csv.push_str(&format!(",{}", v[i])),
                        None => csv.push(','),
                    }
                }
            }
            csv.push('\n');
        }
        csvs.push((format!("{id}.csv"), csv));
        runs.push(serde_json::json!({
            "id": id,
            "baseline": reflown_json(&b),
            "extended": e.as_ref().map(reflown_json),
        }));
    }
    let json = serde_json::json!({
        "format": "flight-reflight/1",
        "campaign": campaign.name,
        "diagnosis": report["campaign"],
        "baseline": "the aircraft's quasi-steady model",
        "extended": ext.as_ref().map(|((t1, t2), _)| serde_json::json!({
            "effect": "separation_lag", "tau1": t1, "tau2": t2,
            "how": "every strip separates with the diagnosed tau1, tau2 (c/V) towards its own \
                    static separation x0",
        })),
        "signals": SIGNALS,
        "departure_margin_alpha_deg": DEPARTURE_ALPHA_DEG,
        "runs": runs,
    });
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    for (name, csv) in csvs {
        std::fs::write(out.join(name), csv)?;
    }
    std::fs::write(out.join("reflight.json"), serde_json::to_vec_pretty(&json)?)?;
    Ok(())
}

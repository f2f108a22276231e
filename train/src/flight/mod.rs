//! Diagnosis from a recorded flight: the virtual flight test (`hialpha generate --flight`,
//! [`generate`]), the flight-path reconstruction (`hialpha reconstruct`, [`kinematics`],
//! [`coefficients`]) and the re-flight check (`hialpha reflight`, [`reflight`]).
//!
//! `hialpha reconstruct CAMPAIGN --out DIR` checks every flight record against kinematics
//! before any aerodynamics: one output-error fit over all records estimates the sensor errors
//! (gyro and accelerometer biases, air-data scale factors and offsets, the probe's position,
//! the air-data time skew) with their standard errors; a record that no constant bias, scale
//! or skew reconciles with the others is named as a data fault and left out. It then derives
//! the aerodynamic coefficients each record implies and writes
//!
//! - `DIR/sensor_errors.json` (`flight-reconstruction/1`): estimates, standard errors, noise
//!   levels, residuals per run, data faults;
//! - `DIR/campaign/`: a campaign/1 folder of `free` runs with `alpha_deg`, `q_deg_s`,
//!   `airspeed_m_s`, `beta_deg`, the controls and the coefficients `cm, cl, cd, cy, cll, cln`,
//!   which `hialpha diagnose` reads; where the aircraft has a quasi-steady model they are
//!   referred to its static condition ([`FLIGHT_SUFFIX`]) and the coefficients as flown are
//!   beside them.

pub mod coefficients;
pub mod generate;
pub mod kinematics;
pub mod programme;
pub mod reflight;
pub mod sensors;

use crate::campaign::{
    read_flight_campaign, write_campaign_with, AircraftSpec, Campaign, Run, RunData, RunKind,
};
use anyhow::{bail, Context, Result};
use hialpha_core::aircraft::eom;
use kinematics::{Fit, FreeMask, Record, GROUPS};
use rayon::prelude::*;
use sensors::{SensorErrors, N_SENSOR, SENSOR_NAMES};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Arguments of `hialpha reconstruct`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign of flight records (campaign/1 with `aircraft`).
    pub campaign: PathBuf,
    /// Output folder (must not exist, or be empty): sensor_errors.json and campaign/.
    #[arg(long)]
    pub out: PathBuf,
}

/// A record that contradicts kinematics: what was found, where, and what was done.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicFault {
    /// Run id.
    pub run: String,
    /// Residual groups beyond the limits, with the run's RMS and the reference it exceeds.
    pub groups: Vec<(String, f64, f64)>,
    /// A channel whose sign reversal reconciles the record, where one does.
    pub sign_reversed: Option<String>,
    /// The message printed and written.
    pub message: String,
}

/// What the reconstruction found.
#[derive(Debug, Clone)]
pub struct Reconstruction {
    /// The fit over the consistent records.
    pub fit: Fit,
    /// Ids of the records in the fit, in campaign order.
    pub runs: Vec<String>,
    /// Records left out.
    pub faults: Vec<KinematicFault>,
    /// The reconstructed tunnel-style campaign (free runs with coefficients).
    pub campaign: Campaign,
    /// Noise levels of the inputs (p, q, r rad/s; ax, ay, az m/s^2), from the records.
    pub input_noise: [f64; 6],
    /// The reconstructed flight of each record of the fit, for the re-flight check.
    pub flown: Vec<reflight::FlownRecord>,
}

/// Residual RMS at which a record is inconsistent whatever the others show, per group
/// (rad, m/s, rad, rad, m): 3 deg of attitude or flow angle, 5 m/s, 50 m.
const HARD_LIMIT: [f64; 5] = [0.0524, 5.0, 0.0524, 0.0524, 50.0];
/// Floors below which a record is never inconsistent (0.5 deg, 1.5 m/s, 10 m).
const FLOOR: [f64; 5] = [0.0087, 1.5, 0.0087, 0.0087, 10.0];
/// A record is inconsistent when a group's RMS exceeds this multiple of the median of the
/// records' (and the floor).
const RATIO_LIMIT: f64 = 6.0;

/// The coefficients of the reconstructed campaign and their index in
/// [`coefficients::Coefficients::c`].
pub const COEFFICIENT_INDEX: [(&str, usize); 6] = [
    ("cm", 4),
    ("cl", 6),
    ("cd", 7),
    ("cy", 1),
    ("cll", 3),
    ("cln", 5),
];

/// Suffix of the coefficients as the flight implies them (`cm_flight`, ...) where the
/// aircraft has a quasi-steady model: then `cm`, ... are referred to the model's static
/// condition (its control, rate and sideslip terms removed), so that the diagnosis's
/// baseline of alpha tables is the aircraft's quasi-steady model.
pub const FLIGHT_SUFFIX: &str = "_flight";

/// Shortest record the reconstruction takes (s).
pub const MIN_RECORD_S: f64 = 2.0;

/// The record of a flight run in the units of the equations; errors name the run.
pub fn record(run: &Run) -> Result<Record> {
    let d = &run.data;
    let Some(f) = &d.flight else {
        bail!("run {:?} is not a flight record", run.id);
    };
    let t = d
        .t_s
        .clone()
        .with_context(|| format!("run {:?} has no t_s", run.id))?;
    if t.len() < 50 {
        bail!(
            "run {:?}: {} samples are too few for a flight-path reconstruction (at least 50)",
            run.id,
            t.len()
        );
    }
    let span = t[t.len() - 1] - t[0];
    if span < MIN_RECORD_S {
        bail!(
            "run {:?}: {span} s is too short for a flight-path reconstruction (at least \
             {MIN_RECORD_S} s: the air data of {} s at each end are not compared)",
            run.id,
            kinematics::MAX_SKEW_S
        );
    }
    let r = f64::to_radians;
    let n = t.len();
    let beta = d.beta_deg.clone().unwrap_or_else(|| vec![0.0; n]);
    Ok(Record {
        id: run.id.clone(),
        pqr: (0..n)
            .map(|k| [r(f.p_deg_s[k]), r(d.q_deg_s[k]), r(f.r_deg_s[k])])
            .collect(),
        acc: (0..n)
            .map(|k| [f.ax_m_s2[k], f.ay_m_s2[k], f.az_m_s2[k]])
            .collect(),
        euler: (0..n)
            .map(|k| [r(f.phi_deg[k]), r(f.theta_deg[k]), r(f.psi_deg[k])])
            .collect(),
        airspeed: d.airspeed_m_s.clone(),
        alpha: d.alpha_deg.iter().map(|&a| r(a)).collect(),
        beta: beta.iter().map(|&b| r(b)).collect(),
        altitude: f.altitude_m.clone(),
        attitude_dcm: Vec::new(),
        t,
    }
    .with_attitude_dcm())
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Every sensor parameter is estimated.
pub const ALL_FREE: FreeMask = [true; N_SENSOR];

/// The groups of `rms` beyond the limits (against `reference` per group).
fn beyond(rms: &[f64; 5], reference: &[f64; 5]) -> Vec<(String, f64, f64)> {
    (0..5)
        .filter_map(|g| {
            let lim = (RATIO_LIMIT * reference[g])
                .max(FLOOR[g])
                .min(HARD_LIMIT[g]);
            (rms[g] > lim).then(|| (GROUPS[g].to_string(), rms[g], lim))
        })
        .collect()
}

/// Sensor errors no calibrated installation has: scale factors outside 0.8-1.2, a vane offset
/// beyond 10 deg, a gyro bias beyond 10 deg/s, an accelerometer bias beyond 2 m/s^2, a probe
/// more than 30 m from the cg, a skew at the fit's bound. A fit that needs them is absorbing a
/// record that contradicts kinematics.
pub fn implausible(s: &SensorErrors) -> Vec<String> {
    let v = s.to_vec();
    let mut out = Vec::new();
    for (i, name) in SENSOR_NAMES.iter().enumerate() {
        let bad = match i {
            0..=2 => v[i].abs() > 10.0,
            3..=5 => v[i].abs() > 2.0,
            6 | 8 | 10 => !(0.8..=1.2).contains(&v[i]),
            7 | 9 => v[i].abs() > 10.0,
            11 => v[i].abs() > 30.0,
            _ => v[i].abs() >= 0.999 * kinematics::MAX_SKEW_S,
        };
        if bad {
            out.push(format!("{name} = {:.4}", v[i]));
        }
    }
    out
}

/// A fault's channel diagnosis: does reversing one rate gyro's sign reconcile the record?
/// With the sensor errors of the consistent records (`base`) only that gyro's bias is refitted;
/// without them every sensor error is, and must come out plausible.
fn sign_hint(rec: &Record, base: Option<&SensorErrors>, limits: &[f64; 5]) -> Option<String> {
    for (i, name) in ["p_deg_s", "q_deg_s", "r_deg_s"].iter().enumerate() {
        let mut flipped = rec.clone();
        for w in flipped.pqr.iter_mut() {
            w[i] = -w[i];
        }
        let f = match base {
            Some(b) => {
                // The bias of a reversed channel reverses too.
                let mut s = *b;
                s.gyro_bias_deg_s[i] = -s.gyro_bias_deg_s[i];
                let mut free = [false; N_SENSOR];
                free[i] = true;
                kinematics::fit(&[&flipped], &s, &free, false)
            }
            None => kinematics::fit(&[&flipped], &SensorErrors::ideal(), &ALL_FREE, false),
        };
        if (0..5).all(|g| f.rms[0][g] <= limits[g]) && implausible(&f.sensors).is_empty() {
            return Some((*name).to_string());
        }
    }
    None
}

/// A record found inconsistent: its index, the groups beyond their limits, the limits, the
/// implausible sensor errors of the fit that found it.
type Pending = (usize, Vec<(String, f64, f64)>, [f64; 5], Vec<String>);

/// The data fault of an inconsistent record: what exceeded its limits (or the implausible
/// sensor errors it needed), and the channel hint against `base`, the sensor errors of the
/// records without it (none when it was the last).
fn fault(
    rec: &Record,
    groups: Vec<(String, f64, f64)>,
    limits: &[f64; 5],
    odd: &[String],
    base: Option<&SensorErrors>,
) -> KinematicFault {
    let sign_reversed = sign_hint(rec, base, limits);
    let what: Vec<String> = groups
        .iter()
        .map(|(g, v, l)| {
            let (scale, unit) = match g.as_str() {
                "airspeed" => (1.0, "m/s"),
                "altitude" => (1.0, "m"),
                _ => (180.0 / std::f64::consts::PI, "deg"),
            };
            format!(
                "{g} residual RMS {:.3} {unit} (limit {:.3})",
                v * scale,
                l * scale
            )
        })
        .collect();
    let evidence = if what.is_empty() {
        format!(
            "its measured attitude and air data follow from its rates and accelerations only \
             with sensor errors no installation has ({})",
            odd.join(", ")
        )
    } else {
        format!(
            "the rates and accelerations integrated do not give its measured {}",
            what.join(", ")
        )
    };
    let mut message = format!(
        "run {:?} contradicts kinematics beyond any constant bias, scale factor or time skew: \
         {evidence}; left out of the reconstruction",
        rec.id
    );
    if let Some(ch) = &sign_reversed {
        message.push_str(&format!(
            " ({ch} behaves as if its sign were reversed: with it reversed the record is \
             consistent)"
        ));
    }
    KinematicFault {
        run: rec.id.clone(),
        groups,
        sign_reversed,
        message,
    }
}

/// Flight-path reconstruction of every record of `campaign` (flown by `aircraft`), the
/// inconsistent ones named and left out, and the coefficients of the others.
pub fn reconstruct(campaign: &Campaign, aircraft: &AircraftSpec) -> Result<Reconstruction> {
    let flights: Vec<&Run> = campaign
        .runs
        .iter()
        .filter(|r| r.kind == RunKind::Free && r.data.flight.is_some())
        .collect();
    if flights.is_empty() {
        bail!(
            "campaign {:?} has no flight records (runs of kind free with the flight-record columns)",
            campaign.name
        );
    }
    let records: Vec<Record> = flights.iter().map(|r| record(r)).collect::<Result<_>>()?;
    let mut active: Vec<usize> = (0..records.len()).collect();
    let mut faults = Vec::new();
    // A record found inconsistent waits for the next fit, the one without it, whose sensor
    // errors the channel hint needs.
    let mut pending: Option<Pending> = None;
    let fit = loop {
        let recs: Vec<&Record> = active.iter().map(|&i| &records[i]).collect();
        let fit = kinematics::fit(&recs, &SensorErrors::ideal(), &ALL_FREE, false);
        if let Some((i, groups, limits, odd)) = pending.take() {
            faults.push(fault(
                &records[i],
                groups,
                &limits,
                &odd,
                Some(&fit.sensors),
            ));
        }
        let reference: [f64; 5] = std::array::from_fn(|g| {
            let mut v: Vec<f64> = fit.rms.iter().map(|r| r[g]).collect();
            if v.len() >= 3 {
                median(&mut v)
            } else {
                // Too few records for a median: only the hard limits apply.
                f64::INFINITY
            }
        });
        let mut worst = fit
            .rms
            .iter()
            .enumerate()
            .filter_map(|(j, r)| {
                let b = beyond(r, &reference);
                let ratio = b.iter().map(|(_, v, l)| v / l).fold(0.0, f64::max);
                (!b.is_empty()).then_some((j, ratio, b))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let odd = implausible(&fit.sensors);
        if worst.is_none() && !odd.is_empty() {
            if active.len() > 1 {
                bail!(
                    "the flight records of {} together contradict kinematics: reconciling \
                     them takes sensor errors no installation has ({}); no record stands out",
                    campaign.root.display(),
                    odd.join(", ")
                );
            }
            worst = Some((0, f64::INFINITY, Vec::new()));
        }
        let Some((j, _, groups)) = worst else {
            // The consistent records: refitted from this estimate with the standard errors.
            break kinematics::fit(&recs, &fit.sensors, &ALL_FREE, true);
        };
        let limits: [f64; 5] = std::array::from_fn(|g| {
            (RATIO_LIMIT * reference[g])
                .max(FLOOR[g])
                .min(HARD_LIMIT[g])
        });
        let i = active.remove(j);
        if active.is_empty() {
            faults.push(fault(&records[i], groups, &limits, &odd, None));
            let msgs: Vec<&str> = faults.iter().map(|f| f.message.as_str()).collect();
            bail!(
                "no flight record of {} is consistent with kinematics: {}",
                campaign.root.display(),
                msgs.join("; ")
            );
        }
        pending = Some((i, groups, limits, odd));
    };
    let s = fit.sensors;
    let model = aircraft.quasi_steady_model();
    let (runs_out, flown): (Vec<Run>, Vec<reflight::FlownRecord>) = active
        .par_iter()
        .zip(fit.initial.par_iter())
        .map(|(&i, ic)| {
            let run = flights[i];
            let rec = &records[i];
            let tr = kinematics::integrate(rec, &s, ic);
            let f = run.data.flight.as_ref().expect("flight records only");
            let c = coefficients::coefficients(
                aircraft,
                &rec.t,
                &tr,
                &f.throttle,
                f.mass_kg.as_deref(),
                f.thrust_n.as_deref(),
            );
            let ctl = |name: &str| run.data.controls_deg.get(name);
            let (e, a, r) = (ctl("elevator_deg"), ctl("aileron_deg"), ctl("rudder_deg"));
            let at = |v: Option<&Vec<f64>>, k: usize| v.map_or(0.0, |v| v[k].to_radians());
            let controls: Vec<[f64; 3]> = (0..c.c.len())
                .map(|k| [at(e, k), at(a, k), at(r, k)])
                .collect();
            let flown = reflight::FlownRecord {
                id: run.id.clone(),
                t: rec.t.clone(),
                airspeed_m_s: c.airspeed_m_s.clone(),
                alpha_rad: c.alpha_deg.iter().map(|a| a.to_radians()).collect(),
                beta_rad: c.beta_deg.iter().map(|b| b.to_radians()).collect(),
                pqr_rad_s: tr.pqr.clone(),
                euler_rad: tr
                    .quat
                    .iter()
                    .map(|q| {
                        let (phi, theta, psi) = eom::euler_from_quat(*q);
                        [phi, theta, psi]
                    })
                    .collect(),
                altitude_m: tr.altitude.clone(),
                controls_rad: controls.clone(),
                throttle: f.throttle.clone(),
            };
            let mut coefs = BTreeMap::new();
            match &model {
                Some(ac) => {
                    let inc = coefficients::quasi_steady_increments(
                        ac,
                        &c,
                        &tr.altitude,
                        &controls,
                        &f.throttle,
                    );
                    for (name, j) in COEFFICIENT_INDEX {
                        coefs.insert(
                            name.to_string(),
                            c.c.iter().zip(&inc).map(|(v, d)| v[j] - d[j]).collect(),
                        );
                        coefs.insert(
                            format!("{name}{FLIGHT_SUFFIX}"),
                            c.c.iter().map(|v| v[j]).collect(),
                        );
                    }
                }
                None => {
                    for (name, j) in COEFFICIENT_INDEX {
                        coefs.insert(name.to_string(), c.c.iter().map(|v| v[j]).collect());
                    }
                }
            }
            let out = Run {
                id: run.id.clone(),
                file: run.file.clone(),
                kind: RunKind::Free,
                airspeed_m_s: None,
                mean_deg: None,
                amplitude_deg: None,
                frequency_hz: None,
                conditions: run.conditions.clone(),
                data: RunData {
                    t_s: Some(rec.t.clone()),
                    alpha_deg: c.alpha_deg.clone(),
                    q_deg_s: c.pqr_deg_s.iter().map(|w| w[1]).collect(),
                    q_measured: true,
                    airspeed_m_s: c.airspeed_m_s.clone(),
                    beta_deg: Some(c.beta_deg.clone()),
                    controls_deg: run.data.controls_deg.clone(),
                    coefficients: coefs,
                    ..RunData::default()
                },
            };
            (out, flown)
        })
        .unzip();
    let out = Campaign {
        name: format!("{} (reconstructed)", campaign.name),
        description: Some(format!(
            "hialpha reconstruct: the aerodynamic coefficients of the flight records of \
             {:?}, flown by {}, after the flight-path reconstruction",
            campaign.name, aircraft.key
        )),
        reference_length_m: aircraft.mean_chord_m,
        coefficients: COEFFICIENT_INDEX
            .iter()
            .map(|(s, _)| s.to_string())
            .chain(
                COEFFICIENT_INDEX
                    .iter()
                    .filter(|_| model.is_some())
                    .map(|(s, _)| format!("{s}{FLIGHT_SUFFIX}")),
            )
            .collect(),
        runs: runs_out,
        root: PathBuf::from("."),
        data_hash: String::new(),
    };
    let used: Vec<&Record> = active.iter().map(|&i| &records[i]).collect();
    Ok(Reconstruction {
        input_noise: kinematics::input_noise(&used),
        runs: active.iter().map(|&i| records[i].id.clone()).collect(),
        fit,
        faults,
        campaign: out,
        flown,
    })
}

/// `sensor_errors.json` of a reconstruction.
pub fn report_json(r: &Reconstruction, source: &Campaign) -> Value {
    let est = r.fit.sensors.to_vec();
    let params: serde_json::Map<String, Value> = SENSOR_NAMES
        .iter()
        .enumerate()
        .map(|(i, n)| {
            (
                n.to_string(),
                json!({
                    "estimate": est[i],
                    "standard_error": r.fit.se[i],
                    "standard_error_white": r.fit.se_white[i],
                }),
            )
        })
        .collect();
    let deg = 180.0 / std::f64::consts::PI;
    let noise_scale = [deg, 1.0, deg, deg, 1.0];
    let units = ["deg", "m/s", "deg", "deg", "m"];
    let noise: serde_json::Map<String, Value> = GROUPS
        .iter()
        .enumerate()
        .map(|(g, n)| {
            (
                format!("{n}_{}", units[g].replace('/', "_")),
                json!(r.fit.sigma[g] * noise_scale[g]),
            )
        })
        .collect();
    json!({
        "format": "flight-reconstruction/1",
        "source": {"campaign": source.name, "data_hash": source.data_hash},
        "sensor_errors": params,
        "sensor_errors_model": "see train/src/flight/sensors.rs: biases add to the true \
             rates and specific forces; alpha_m = alpha_scale atan2(w - q vane_x, u) + \
             alpha_offset, beta alike with r; V_m = airspeed_scale V; air data of t are \
             those of t - air_data_skew_s",
        "standard_errors": "standard_error: covariance of the linearized estimator under \
             white noise of the input_noise_sd levels on the rates and accelerometers \
             (re-integrated: the random walk they cause) and of the noise_sd levels on the \
             outputs, 200 replicates; standard_error_white: the inverse information matrix as \
             if the residuals were white",
        "input_noise_sd": {
            "p_deg_s": r.input_noise[0].to_degrees(),
            "q_deg_s": r.input_noise[1].to_degrees(),
            "r_deg_s": r.input_noise[2].to_degrees(),
            "ax_m_s2": r.input_noise[3],
            "ay_m_s2": r.input_noise[4],
            "az_m_s2": r.input_noise[5],
        },
        "noise_sd": noise,
        "runs": r.runs.iter().zip(&r.fit.rms).map(|(id, rms)| {
            let m: serde_json::Map<String, Value> = GROUPS.iter().enumerate()
                .map(|(g, n)| (format!("{n}_rms_{}", units[g].replace('/', "_")), json!(rms[g] * noise_scale[g])))
                .collect();
            json!({"id": id, "residuals": m})
        }).collect::<Vec<_>>(),
        "data_faults": r.faults.iter().map(|f| json!({
            "run": f.run,
            "kind": "kinematic_inconsistency",
            "residuals": f.groups.iter().map(|(g, v, l)| json!({
                "group": g, "rms": v, "limit": l,
                "unit": if g == "airspeed" { "m/s" } else if g == "altitude" { "m" } else { "rad" },
            })).collect::<Vec<_>>(),
            "sign_reversed_channel": f.sign_reversed,
            "action": "left out of the reconstruction",
            "message": f.message,
        })).collect::<Vec<_>>(),
        "iterations": r.fit.iterations,
    })
}

/// An error unless `out` is absent or an empty folder: a command's outputs never mix with
/// what a folder already holds.
pub(crate) fn refuse_non_empty(out: &Path) -> Result<()> {
    if out.exists()
        && std::fs::read_dir(out)
            .with_context(|| format!("cannot list {}", out.display()))?
            .next()
            .is_some()
    {
        bail!(
            "{}: the output folder exists and is not empty; nothing written",
            out.display()
        );
    }
    Ok(())
}

/// Writes `DIR/sensor_errors.json` and `DIR/campaign/` (all or nothing).
pub fn write_reconstruction(r: &Reconstruction, source: &Campaign, out: &Path) -> Result<()> {
    let json = serde_json::to_vec_pretty(&report_json(r, source))?;
    refuse_non_empty(out)?;
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent)
        .with_context(|| format!("cannot create {}", parent.display()))?;
    let tmp = tempfile::Builder::new()
        .prefix(".hialpha-reconstruct-")
        .tempdir_in(&parent)
        .with_context(|| format!("cannot create a temporary folder in {}", parent.display()))?;
    write_campaign_with(&r.campaign, &tmp.path().join("campaign"), &[])?;
    std::fs::write(tmp.path().join("sensor_errors.json"), json)
        .context("cannot write sensor_errors.json")?;
    if out.exists() {
        std::fs::remove_dir(out)
            .with_context(|| format!("cannot replace the empty folder {}", out.display()))?;
    }
    let kept = tmp.keep();
    std::fs::rename(&kept, out).map_err(|e| {
        let _ = std::fs::remove_dir_all(&kept);
        anyhow::anyhow!("cannot move the reconstruction into {}: {e}", out.display())
    })?;
    Ok(())
}

/// Runs `hialpha reconstruct`.
pub fn run(args: Args) -> Result<()> {
    let (campaign, aircraft) = read_flight_campaign(&args.campaign)?;
    let r = reconstruct(&campaign, &aircraft)?;
    for f in &r.faults {
        eprintln!("hialpha reconstruct: data fault: {}", f.message);
    }
    write_reconstruction(&r, &campaign, &args.out)?;
    let est = r.fit.sensors.to_vec();
    for (i, n) in SENSOR_NAMES.iter().enumerate() {
        println!("{n:<22} {:>12.5} +- {:.5}", est[i], r.fit.se[i]);
    }
    eprintln!(
        "hialpha reconstruct: {} of {} records consistent, {} left out -> {}",
        r.runs.len(),
        r.runs.len() + r.faults.len(),
        r.faults.len(),
        args.out.display()
    );
    Ok(())
}

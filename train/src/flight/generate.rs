//! `hialpha generate --flight OUT`: the virtual flight test. The core's generic fighter flies
//! the programme of [`super::programme`] (each manoeuvre a run) with a hidden aerodynamic
//! effect, and an instrumentation model ([`super::sensors`]) records it at 100 Hz: white
//! noise on every channel, constant gyro and accelerometer biases, a nose-boom probe ahead of
//! the cg with scale factors and offsets on alpha, beta and airspeed, and a time skew of the air
//! data. Writes a campaign/1 folder of flight records (`aircraft = "generic_fighter"`),
//! `truth.json` (the effect, its parameters, every sensor error, the noise levels) and
//! `truth/<run>.csv` (the true states and aerodynamic coefficients at the record's samples).
//! Deterministic: the same seed gives the same bytes.

use super::programme::{scenario_toml, PROGRAMME, STEP_S};
use super::sensors::{NoiseLevels, SensorErrors, NOISE};
use crate::campaign::{write_flight_campaign, Campaign, FlightChannels, Run, RunData, RunKind};
use crate::generate::rng::Rng;
use crate::simulate::{fly, scenario::Scenario};
use anyhow::{anyhow, bail, Context, Result};
use hialpha_core::aircraft::{data, eom, AeroMode, Aircraft};
use rayon::prelude::*;
use serde_json::json;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// Sampling interval of the records (s): 100 Hz.
pub const SAMPLE_S: f64 = 0.01;
/// Time of the first sample (s): the air data of the first samples look back by the skew.
pub const RECORD_START_S: f64 = 0.2;
/// The coefficients a reconstruction derives from these records, in campaign order.
pub const COEFFICIENTS: [&str; 6] = ["cm", "cl", "cd", "cy", "cll", "cln"];

/// The hidden aerodynamic effect of a virtual flight test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlightEffect {
    /// Goman-Khrabrov separation lag on every strip (the core's unsteady strips).
    SeparationLag,
    /// None: the quasi-steady polar at every instant.
    None,
}

impl FlightEffect {
    /// Parses `--effect` values (one effect; `separation_lag` when none is given).
    pub fn from_args(effects: &[String]) -> Result<FlightEffect> {
        match effects {
            [] => Ok(FlightEffect::SeparationLag),
            [e] => match e.trim() {
                "separation_lag" => Ok(FlightEffect::SeparationLag),
                "none" => Ok(FlightEffect::None),
                other if other.contains(':') => bail!(
                    "--effect {other:?}: the flight test's effect takes no parameters (the \
                     separation lag is the generic fighter's own: tau1 and tau2 of its strips)"
                ),
                other => bail!("--effect {other:?}: a flight test hides separation_lag or none"),
            },
            _ => bail!("--flight takes one --effect (separation_lag or none)"),
        }
    }

    fn mode(self) -> AeroMode {
        match self {
            FlightEffect::SeparationLag => AeroMode::Unsteady,
            FlightEffect::None => AeroMode::QuasiSteady,
        }
    }

    /// Its name in truth.json.
    pub fn name(self) -> &'static str {
        match self {
            FlightEffect::SeparationLag => "separation_lag",
            FlightEffect::None => "none",
        }
    }
}

/// The true coefficients and states of one run at its samples.
#[derive(Debug, Clone)]
pub struct TruthRun {
    /// Run id.
    pub id: String,
    /// Sample times (s).
    pub t_s: Vec<f64>,
    /// True angle of attack at the cg (deg).
    pub alpha_deg: Vec<f64>,
    /// True airspeed (m/s).
    pub airspeed_m_s: Vec<f64>,
    /// True coefficients by name ([`COEFFICIENTS`] plus `cx`, `cz`): aerodynamic loads only
    /// (thrust removed), moments about the cg, `cl`/`cd` in stability axes.
    pub coefficients: BTreeMap<String, Vec<f64>>,
}

/// A virtual flight test in memory.
#[derive(Debug, Clone)]
pub struct FlightTest {
    /// The records (a flight campaign of the generic fighter).
    pub campaign: Campaign,
    /// The planted sensor errors.
    pub errors: SensorErrors,
    /// The noise levels.
    pub noise: NoiseLevels,
    /// The hidden effect.
    pub effect: FlightEffect,
    /// Truth per run, in campaign order.
    pub truth: Vec<TruthRun>,
    /// truth.json.
    pub truth_json: serde_json::Value,
}

/// Draws the instrumentation errors of `seed`: magnitudes of a flight-test installation
/// before calibration, signs at random.
pub fn draw_errors(seed: u64) -> SensorErrors {
    let mut r = Rng::fork(seed, "flight-sensor-errors");
    let signed = |lo: f64, hi: f64, r: &mut Rng| {
        let m = r.range(lo, hi);
        if r.uniform() < 0.5 {
            -m
        } else {
            m
        }
    };
    SensorErrors {
        gyro_bias_deg_s: [
            signed(0.1, 0.5, &mut r),
            signed(0.1, 0.5, &mut r),
            signed(0.1, 0.5, &mut r),
        ],
        accel_bias_m_s2: [
            signed(0.03, 0.15, &mut r),
            signed(0.03, 0.15, &mut r),
            signed(0.03, 0.15, &mut r),
        ],
        alpha_scale: 1.0 + signed(0.01, 0.06, &mut r),
        alpha_offset_deg: signed(0.2, 1.0, &mut r),
        beta_scale: 1.0 + signed(0.01, 0.05, &mut r),
        beta_offset_deg: signed(0.2, 0.8, &mut r),
        airspeed_scale: 1.0 + signed(0.005, 0.04, &mut r),
        vane_x_m: r.range(4.0, 7.0),
        air_data_skew_s: r.range(0.02, 0.08),
    }
}

/// One flown run at the flight's step: the true signals the sensors see.
struct Flown {
    t: Vec<f64>,
    uvw: Vec<[f64; 3]>,
    pqr: Vec<[f64; 3]>,
    euler: Vec<[f64; 3]>,
    altitude_m: Vec<f64>,
    accel: Vec<[f64; 3]>,
    controls_rad: Vec<[f64; 3]>,
    throttle: Vec<f64>,
    mass_kg: Vec<f64>,
    /// `[cx, cy, cz, cll, cm, cln]` about the cg.
    coeffs: Vec<[f64; 6]>,
}

fn fly_one(m: &super::programme::Manoeuvre, effect: FlightEffect) -> Result<Flown> {
    let aero = match effect {
        FlightEffect::SeparationLag => "unsteady",
        FlightEffect::None => "quasi_steady",
    };
    let text = scenario_toml(m, aero);
    let sc: Scenario =
        toml::from_str(&text).map_err(|e| anyhow!("manoeuvre {}: scenario: {e}", m.id))?;
    sc.validate()
        .with_context(|| format!("manoeuvre {}", m.id))?;
    let case = fly::cases(&sc, None)
        .into_iter()
        .next()
        .ok_or_else(|| anyhow!("manoeuvre {}: no case", m.id))?;
    let f = fly::fly(&sc, &case).with_context(|| format!("manoeuvre {}", m.id))?;
    let n_expected = (m.duration_s / STEP_S).round() as usize + 1;
    if f.rows.len() != n_expected {
        bail!(
            "manoeuvre {}: the flight ended after {} of {} steps ({})",
            m.id,
            f.rows.len(),
            n_expected,
            f.notes.join("; ")
        );
    }
    // The same aircraft the scenario flew (the data set unchanged: no cg shift, its fuel).
    let ac = Aircraft::<f64>::new(data::generic_fighter::<f64>(), effect.mode())
        .map_err(|e| anyhow!("aircraft data: {e}"))?;
    let d = ac.data();
    let (s, b, c) = (d.reference_area_m2, d.reference_span_m, d.reference_chord_m);
    let mut fl = Flown {
        t: Vec::new(),
        uvw: Vec::new(),
        pqr: Vec::new(),
        euler: Vec::new(),
        altitude_m: Vec::new(),
        accel: Vec::new(),
        controls_rad: Vec::new(),
        throttle: Vec::new(),
        mass_kg: Vec::new(),
        coeffs: Vec::new(),
    };
    for row in &f.rows {
        let st = &row.state;
        let o = &row.out;
        let lb = ac.load_breakdown(st, &row.controls);
        let qs = lb.dynamic_pressure_pa * s;
        let fa = lb.aero_force_n;
        let ma = lb.aero_moment_n_m;
        fl.t.push(o.time_s);
        fl.uvw
            .push([st.x[eom::VEL], st.x[eom::VEL + 1], st.x[eom::VEL + 2]]);
        fl.pqr.push([o.p_rad_s, o.q_rad_s, o.r_rad_s]);
        fl.euler.push([o.phi_rad, o.theta_rad, o.psi_rad]);
        fl.altitude_m.push(o.altitude_m);
        fl.accel.push(lb.specific_force_m_s2);
        fl.controls_rad.push([
            row.controls.elevator_rad,
            row.controls.aileron_rad,
            row.controls.rudder_rad,
        ]);
        fl.throttle.push(row.controls.throttle);
        fl.mass_kg.push(o.mass_kg);
        fl.coeffs.push([
            fa[0] / qs,
            fa[1] / qs,
            fa[2] / qs,
            ma[0] / (qs * b),
            ma[1] / (qs * c),
            ma[2] / (qs * b),
        ]);
    }
    Ok(fl)
}

/// Cubic (Catmull-Rom) interpolation of `y` on the uniform grid `t0 + i h` at `t`, the ends
/// held.
fn cubic(y: &[f64], t0: f64, h: f64, t: f64) -> f64 {
    let n = y.len();
    let s = ((t - t0) / h).clamp(0.0, (n - 1) as f64);
    let i = (s.floor() as usize).min(n - 2);
    let u = s - i as f64;
    let at = |k: isize| y[(i as isize + k).clamp(0, n as isize - 1) as usize];
    let (p0, p1, p2, p3) = (at(-1), at(0), at(1), at(2));
    p1 + 0.5
        * u
        * (p2 - p0 + u * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + u * (3.0 * (p1 - p2) + p3 - p0)))
}

/// Generates the virtual flight test of `seed` with `effect` (in memory).
pub fn generate_flight(seed: u64, effect: FlightEffect) -> Result<FlightTest> {
    generate_flight_with(seed, effect, &draw_errors(seed), &NOISE)
}

/// As [`generate_flight`] with given sensor errors and noise levels.
pub fn generate_flight_with(
    seed: u64,
    effect: FlightEffect,
    errors: &SensorErrors,
    noise: &NoiseLevels,
) -> Result<FlightTest> {
    let (errors, noise) = (*errors, *noise);
    let flown: Vec<Flown> = PROGRAMME
        .par_iter()
        .map(|m| fly_one(m, effect))
        .collect::<Result<_>>()?;
    let fighter = data::generic_fighter::<f64>();
    let mut runs = Vec::new();
    let mut truth = Vec::new();
    let every = (SAMPLE_S / STEP_S).round() as usize;
    let first = (RECORD_START_S / STEP_S).round() as usize;
    let deg = f64::to_degrees;
    for (m, fl) in PROGRAMME.iter().zip(&flown) {
        let mut rng = Rng::fork(seed, &format!("flight-noise-{}", m.id));
        let mut white = |sd: f64| sd * rng.normal();
        // The probe's readings at the flight's step, before the skew.
        let n_fine = fl.t.len();
        let (mut vf, mut af, mut bf) = (
            Vec::with_capacity(n_fine),
            Vec::with_capacity(n_fine),
            Vec::with_capacity(n_fine),
        );
        for i in 0..n_fine {
            let (v, a, b) = errors.air_data(fl.uvw[i], fl.pqr[i]);
            vf.push(v);
            af.push(a);
            bf.push(b);
        }
        let idx: Vec<usize> = (first..n_fine).step_by(every).collect();
        let n = idx.len();
        let mut d = RunData {
            t_s: Some(Vec::with_capacity(n)),
            q_measured: true,
            beta_deg: Some(Vec::with_capacity(n)),
            ..RunData::default()
        };
        let mut ch = FlightChannels {
            mass_kg: Some(Vec::with_capacity(n)),
            ..FlightChannels::default()
        };
        let mut ctl: [Vec<f64>; 3] = Default::default();
        let mut tr = TruthRun {
            id: m.id.into(),
            t_s: Vec::with_capacity(n),
            alpha_deg: Vec::with_capacity(n),
            airspeed_m_s: Vec::with_capacity(n),
            coefficients: BTreeMap::new(),
        };
        let mut tc: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
        let (t0, tau) = (fl.t[0], errors.air_data_skew_s);
        let gb = errors.gyro_bias_deg_s;
        let ab = errors.accel_bias_m_s2;
        for &i in &idx {
            let t = fl.t[i];
            let ts = t - tau;
            let t_rec = (t * 1e6).round() / 1e6;
            if let Some(v) = d.t_s.as_mut() {
                v.push(t_rec);
            }
            d.airspeed_m_s
                .push(cubic(&vf, t0, STEP_S, ts) + white(noise.airspeed_m_s));
            d.alpha_deg
                .push(deg(cubic(&af, t0, STEP_S, ts)) + white(noise.flow_angle_deg));
            if let Some(b) = d.beta_deg.as_mut() {
                b.push(deg(cubic(&bf, t0, STEP_S, ts)) + white(noise.flow_angle_deg));
            }
            let [p, q, r] = fl.pqr[i];
            ch.p_deg_s.push(deg(p) + gb[0] + white(noise.rate_deg_s));
            d.q_deg_s.push(deg(q) + gb[1] + white(noise.rate_deg_s));
            ch.r_deg_s.push(deg(r) + gb[2] + white(noise.rate_deg_s));
            let a = fl.accel[i];
            ch.ax_m_s2.push(a[0] + ab[0] + white(noise.accel_m_s2));
            ch.ay_m_s2.push(a[1] + ab[1] + white(noise.accel_m_s2));
            ch.az_m_s2.push(a[2] + ab[2] + white(noise.accel_m_s2));
            let e = fl.euler[i];
            ch.phi_deg.push(deg(e[0]) + white(noise.attitude_deg));
            ch.theta_deg.push(deg(e[1]) + white(noise.attitude_deg));
            ch.psi_deg.push(deg(e[2]) + white(noise.attitude_deg));
            ch.altitude_m
                .push(fl.altitude_m[i] + white(noise.altitude_m));
            ch.throttle.push(fl.throttle[i]);
            if let Some(mk) = ch.mass_kg.as_mut() {
                mk.push(fl.mass_kg[i]);
            }
            for (k, v) in ctl.iter_mut().enumerate() {
                v.push(deg(fl.controls_rad[i][k]) + white(noise.control_deg));
            }
            // Truth at the sample.
            let uvw = fl.uvw[i];
            let (speed, alpha, _) = eom::air_data(uvw);
            tr.t_s.push(t_rec);
            tr.alpha_deg.push(deg(alpha));
            tr.airspeed_m_s.push(speed);
            let [cx, cy, cz, cll, cm, cln] = fl.coeffs[i];
            let (sa, ca) = alpha.sin_cos();
            for (k, v) in [
                ("cx", cx),
                ("cy", cy),
                ("cz", cz),
                ("cll", cll),
                ("cm", cm),
                ("cln", cln),
                ("cl", -cz * ca + cx * sa),
                ("cd", -cx * ca - cz * sa),
            ] {
                tc.entry(k).or_default().push(v);
            }
        }
        for (k, name) in ["elevator_deg", "aileron_deg", "rudder_deg"]
            .iter()
            .enumerate()
        {
            d.controls_deg
                .insert((*name).to_string(), std::mem::take(&mut ctl[k]));
        }
        d.flight = Some(ch);
        tr.coefficients = tc.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        truth.push(tr);
        runs.push(Run {
            id: m.id.into(),
            file: format!("data/{}.csv", m.id).into(),
            kind: RunKind::Free,
            airspeed_m_s: None,
            mean_deg: None,
            amplitude_deg: None,
            frequency_hz: None,
            conditions: BTreeMap::new(),
            data: d,
        });
    }
    let campaign = Campaign {
        name: format!("virtual flight test, generic fighter, seed {seed}"),
        description: Some(format!(
            "hialpha generate --flight: the core's generic fighter flown through {} \
             manoeuvres, recorded at 100 Hz with sensor errors (truth.json)",
            PROGRAMME.len()
        )),
        reference_length_m: fighter.reference_chord_m,
        coefficients: COEFFICIENTS.iter().map(|s| s.to_string()).collect(),
        runs,
        root: ".".into(),
        data_hash: String::new(),
    };
    let sec = &fighter.strips[0].section;
    let effect_json = match effect {
        FlightEffect::SeparationLag => json!({
            "name": "separation_lag",
            "model": "Goman-Khrabrov separation lag on every strip of the generic fighter",
            "tau1": sec.tau1,
            "tau2": sec.tau2,
            "time_unit": "c/V of each strip's chord",
        }),
        FlightEffect::None => json!({ "name": "none", "model": "quasi-steady strips" }),
    };
    let truth_json = json!({
        "format": "flight-truth/1",
        "generator": "hialpha generate --flight",
        "seed": seed,
        "aircraft": "generic_fighter",
        "effect": effect_json,
        "sample_interval_s": SAMPLE_S,
        "sensor_errors": errors,
        "sensor_model": "alpha_m = alpha_scale atan2(w - q vane_x, u) + alpha_offset; \
             beta_m = beta_scale asin((v + r vane_x) / |v_probe|) + beta_offset; \
             V_m = airspeed_scale |v|; air data of t are those of t - air_data_skew_s; \
             rates and accelerometers (at the cg) plus their biases",
        "noise_sd": noise,
        "runs": PROGRAMME.iter().map(|m| json!({
            "id": m.id,
            "what": m.what,
            "trim_airspeed_m_s": m.airspeed_m_s,
            "trim_altitude_m": m.altitude_m,
            "duration_s": m.duration_s,
        })).collect::<Vec<_>>(),
        "truth_files": "truth/<run>.csv: t_s, alpha_deg, airspeed_m_s and the true coefficients",
    });
    Ok(FlightTest {
        campaign,
        errors,
        noise,
        effect,
        truth,
        truth_json,
    })
}

/// The truth CSV of one run: `t_s, alpha_deg, airspeed_m_s, <coefficients>`.
fn truth_csv(t: &TruthRun) -> String {
    let keys: Vec<&String> = t.coefficients.keys().collect();
    let mut s = String::from("t_s,alpha_deg,airspeed_m_s");
    for k in &keys {
        s.push(',');
        s.push_str(k);
    }
    s.push('\n');
    for i in 0..t.t_s.len() {
        let _ = write!(s, "{},{},{}", t.t_s[i], t.alpha_deg[i], t.airspeed_m_s[i]);
        for k in &keys {
            let _ = write!(s, ",{}", t.coefficients[*k][i]);
        }
        s.push('\n');
    }
    s
}

/// Writes a flight test to `out` (all or nothing).
pub fn write_flight_test(ft: &FlightTest, out: &Path) -> Result<()> {
    let truth = serde_json::to_vec_pretty(&ft.truth_json)?;
    let csvs: Vec<(String, Vec<u8>)> = ft
        .truth
        .iter()
        .map(|t| (format!("truth/{}.csv", t.id), truth_csv(t).into_bytes()))
        .collect();
    let mut extra: Vec<(&str, &[u8])> = vec![("truth.json", &truth)];
    for (n, b) in &csvs {
        extra.push((n.as_str(), b.as_slice()));
    }
    write_flight_campaign(&ft.campaign, crate::campaign::GENERIC_FIGHTER, out, &extra)?;
    Ok(())
}

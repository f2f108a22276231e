//! `hialpha generate`: the virtual wind tunnel. A documented truth model (see [`truth`]) flown
//! through a test matrix (see [`matrix`]), written as a campaign/1 folder plus `truth.json`,
//! the effects and their exact parameters, so that tests can check what identification and
//! diagnosis recover. Deterministic: the same seed and options give the same bytes.

pub mod matrix;
pub mod rng;
pub mod truth;

use crate::campaign::{write_campaign_with, Campaign, ConditionValue, Run, RunData};
use anyhow::{bail, Context};
use matrix::{test_matrix, Experiment, NOISE_ALPHA_DEG};
use rayon::prelude::*;
use rng::Rng;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use truth::{nominal_shape, EffectParams, Motion, RunInputs, Truth, TCR_CHORD_M};

/// Arguments of `hialpha generate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder (must not exist, or be empty).
    #[arg(required_unless_present = "flight", conflicts_with = "flight")]
    pub out: Option<PathBuf>,
    /// A virtual flight test instead of the tunnel: the core's generic fighter flown through
    /// a flight-test programme and recorded with sensor errors into this folder (campaign/1
    /// flight records, truth.json). `--effect` is then separation_lag (default) or none.
    #[arg(long, value_name = "OUT_DIR")]
    pub flight: Option<PathBuf>,
    /// Add an effect of the diagnosis catalogue, optionally with parameters:
    /// NAME[:k=v,...]. Repeatable. Names: separation_lag (tau1, tau2, alpha_star_deg),
    /// time_delay (delay_s), static_hysteresis (alpha_up_deg, alpha_down_deg),
    /// measurement_dynamics (natural_frequency_hz, damping_ratio), control_effect (scale),
    /// condition_effect (scale), second_order_stall (sqrt_r, damping_ratio).
    #[arg(long = "effect", value_name = "NAME[:k=v,...]")]
    pub effects: Vec<String>,
    /// Seed of the truth's parameters, the test matrix and the noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Coefficients to generate (of cm, cl, cd), in this column order.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "cm,cl,cd",
        conflicts_with = "flight"
    )]
    pub coefficients: Vec<String>,
    /// Campaign name (default: derived from the seed and effects).
    #[arg(long, conflicts_with = "flight")]
    pub name: Option<String>,
    /// Fly every dynamic test point this many times (repeat runs, each with its own noise).
    #[arg(long, default_value_t = 1, conflicts_with = "flight")]
    pub repeats: usize,
}

/// The effects of the catalogue, with their parameter names.
pub const EFFECTS: [(&str, &[&str]); 7] = [
    ("separation_lag", &["tau1", "tau2", "alpha_star_deg"]),
    ("time_delay", &["delay_s"]),
    ("static_hysteresis", &["alpha_up_deg", "alpha_down_deg"]),
    (
        "measurement_dynamics",
        &["natural_frequency_hz", "damping_ratio"],
    ),
    ("control_effect", &["scale"]),
    ("condition_effect", &["scale"]),
    ("second_order_stall", &["sqrt_r", "damping_ratio"]),
];

/// One `--effect` request: name and the parameters given.
#[derive(Debug, Clone, PartialEq)]
pub struct EffectSpec {
    /// Effect name (catalogue).
    pub name: String,
    /// Given parameters; the others are drawn for the seed.
    pub given: BTreeMap<String, f64>,
}

impl std::str::FromStr for EffectSpec {
    type Err = anyhow::Error;
    fn from_str(s: &str) -> anyhow::Result<Self> {
        let (name, rest) = match s.split_once(':') {
            Some((n, r)) => (n.trim(), Some(r)),
            None => (s.trim(), None),
        };
        let Some((_, keys)) = EFFECTS.iter().find(|(n, _)| *n == name) else {
            let names: Vec<&str> = EFFECTS.iter().map(|(n, _)| *n).collect();
            bail!(
                "--effect {s:?}: unknown effect {name:?}; known: {}",
                names.join(", ")
            );
        };
        let mut given = BTreeMap::new();
        for kv in rest
            .into_iter()
            .flat_map(|r| r.split(','))
            .filter(|kv| !kv.trim().is_empty())
        {
            let Some((k, v)) = kv.split_once('=') else {
                bail!("--effect {s:?}: {kv:?} is not k=v");
            };
            let k = k.trim();
            if !keys.contains(&k) {
                bail!(
                    "--effect {s:?}: {name} has no parameter {k:?}; it has {}",
                    keys.join(", ")
                );
            }
            let v: f64 = v
                .trim()
                .parse()
                .with_context(|| format!("--effect {s:?}: {k} = {v:?} is not a number"))?;
            if !v.is_finite() {
                bail!("--effect {s:?}: {k} must be finite");
            }
            given.insert(k.to_string(), v);
        }
        Ok(EffectSpec {
            name: name.to_string(),
            given,
        })
    }
}

/// What `generate` produces: the campaign (in memory) and truth.json's content.
#[derive(Debug, Clone)]
pub struct Generated {
    /// The campaign.
    pub campaign: Campaign,
    /// The truth model.
    pub truth: Truth,
    /// truth.json.
    pub truth_json: Value,
}

/// Builds the truth and the campaign for a seed and effects (nothing is written).
pub fn generate(
    seed: u64,
    effects: &[EffectSpec],
    coefficients: &[String],
    name: Option<&str>,
) -> anyhow::Result<Generated> {
    generate_repeated(seed, effects, coefficients, name, 1)
}

/// As [`generate`], every dynamic test point flown `repeats` times (with its own noise).
pub fn generate_repeated(
    seed: u64,
    effects: &[EffectSpec],
    coefficients: &[String],
    name: Option<&str>,
    repeats: usize,
) -> anyhow::Result<Generated> {
    let mut seen = Vec::new();
    for e in effects {
        if seen.contains(&e.name) {
            bail!("--effect {} given twice", e.name);
        }
        seen.push(e.name.clone());
    }
    if coefficients.is_empty() {
        bail!("--coefficients: at least one of cm, cl, cd");
    }
    let mut rng = Rng::fork(seed, "truth");
    let mut shapes = Vec::new();
    for c in coefficients {
        let Some(mut s) = nominal_shape(c) else {
            bail!("--coefficients: unknown coefficient {c:?} (the virtual tunnel measures cm, cl, cd)");
        };
        if shapes
            .iter()
            .any(|x: &truth::CoefficientShape| x.name == *c)
        {
            bail!("--coefficients: {c} listed twice");
        }
        // +-8 % on the slopes and damping: every seed is a slightly different aircraft
        s.attached[1] *= rng.range(0.92, 1.08);
        s.attached[2] *= rng.range(0.92, 1.08);
        s.separated[1] *= rng.range(0.92, 1.08);
        s.separated[2] *= rng.range(0.92, 1.08);
        s.separated[3] *= rng.range(0.92, 1.08);
        s.cq_attached *= rng.range(0.92, 1.08);
        s.cq_separated *= rng.range(0.92, 1.08);
        shapes.push(s);
    }
    let mut alpha_star_deg = rng.range(28.0, 34.0);
    let width_deg = rng.range(2.0, 3.5);
    // Every effect's parameters are drawn (always, in this order, so that giving one does not
    // change the others), then replaced by what was given.
    let mut p = EffectParams::default();
    let mut reported: Vec<Value> = Vec::new();
    let draw = |rng: &mut Rng, lo: f64, hi: f64| rng.range(lo, hi);
    // Ranges of the drawn effect parameters, and why (each must be physically realistic and
    // show in the data above the tunnel's noise, see `matrix`):
    // - separation lag tau1 3-8, tau2 1.5-5 c/V: the range Goman-Khrabrov fits give for wings
    //   and canard configurations at high alpha.
    // - time delay 35-65 ms: data-system delays of anti-aliasing filters and pressure tubing
    //   are tens of ms; below about 30 ms the delay's only visible part at tunnel frequencies
    //   of 0.5-3 Hz is an apparent damping change that the quasi-steady C_q absorbs.
    // - static hysteresis: alpha_up 29-35 deg, a loop 4-9 deg wide.
    // - balance (measurement dynamics) 3.5-7 Hz, damping ratio 0.1-0.35: a heavy model on a
    //   sting balance at the low end of the usual few-to-20 Hz; a 10-20 Hz balance changes the
    //   loads at <= 3 Hz by less than the noise (|H| - 1 ~ (f/f_n)^2 < 1 %), so a diagnosis
    //   rightly finds nothing there, and the tests draw from where it shows.
    // - second-order stall: sqrt(r) 0.10-0.18 and damping ratio 0.15-0.30 in reduced time
    //   2Vt/c, a stall mode of about 4-9 Hz at the tunnel's airspeeds, lightly damped so that a
    //   fast motion through the stall overshoots and rings (visible in the 1.5-3 Hz runs).
    let mut er = Rng::fork(seed, "effects");
    let d_tau1 = draw(&mut er, 3.0, 8.0);
    let d_tau2 = draw(&mut er, 1.5, 5.0);
    let d_delay = draw(&mut er, 0.035, 0.065);
    let d_up = draw(&mut er, 29.0, 35.0);
    let d_gap = draw(&mut er, 4.0, 9.0);
    let d_fn = draw(&mut er, 3.5, 7.0);
    let d_zeta = draw(&mut er, 0.1, 0.35);
    let d_sqrt_r = draw(&mut er, 0.10, 0.18);
    let d_zeta2 = draw(&mut er, 0.15, 0.30);
    for e in effects {
        let g = |k: &str, d: f64| e.given.get(k).copied().unwrap_or(d);
        match e.name.as_str() {
            "separation_lag" => {
                let (t1, t2) = (g("tau1", d_tau1), g("tau2", d_tau2));
                if t1 < 0.0 || t2 < 0.0 {
                    bail!("separation_lag: tau1 and tau2 must be >= 0");
                }
                alpha_star_deg = g("alpha_star_deg", alpha_star_deg);
                p.separation_lag = Some((t1, t2));
            }
            "time_delay" => {
                let d = g("delay_s", d_delay);
                if d < 0.0 {
                    bail!("time_delay: delay_s must be >= 0");
                }
                p.time_delay_s = Some(d);
            }
            "static_hysteresis" => {
                let up = g("alpha_up_deg", d_up);
                let down = g("alpha_down_deg", up - d_gap);
                if down >= up {
                    bail!("static_hysteresis: alpha_down_deg ({down}) must be below alpha_up_deg ({up})");
                }
                p.static_hysteresis = Some((up, down));
            }
            "measurement_dynamics" => {
                let (f, z) = (g("natural_frequency_hz", d_fn), g("damping_ratio", d_zeta));
                if f <= 0.0 || z <= 0.0 {
                    bail!(
                        "measurement_dynamics: natural_frequency_hz and damping_ratio must be > 0"
                    );
                }
                p.measurement_dynamics = Some((f, z));
            }
            "control_effect" => {
                let k = g("scale", 1.0);
                for s in &mut shapes {
                    s.control_per_rad *= k;
                }
                p.control_effect = true;
            }
            "condition_effect" => {
                let k = g("scale", 1.0);
                for s in &mut shapes {
                    s.condition_delta *= k;
                }
                p.condition_effect = true;
            }
            "second_order_stall" => {
                let (sr, z) = (g("sqrt_r", d_sqrt_r), g("damping_ratio", d_zeta2));
                if sr <= 0.0 || z <= 0.0 {
                    bail!("second_order_stall: sqrt_r and damping_ratio must be > 0");
                }
                p.second_order_stall = Some((2.0 * z * sr, sr * sr));
            }
            _ => unreachable!("names are checked by the parser"),
        }
    }
    for e in effects {
        let params = match e.name.as_str() {
            "separation_lag" => {
                let (t1, t2) = p.separation_lag.unwrap_or_default();
                json!({"tau1": t1, "tau2": t2, "alpha_star_deg": alpha_star_deg, "width_deg": width_deg})
            }
            "time_delay" => json!({"delay_s": p.time_delay_s}),
            "static_hysteresis" => {
                let (u, d) = p.static_hysteresis.unwrap_or_default();
                json!({"alpha_up_deg": u, "alpha_down_deg": d})
            }
            "measurement_dynamics" => {
                let (f, z) = p.measurement_dynamics.unwrap_or_default();
                json!({"natural_frequency_hz": f, "damping_ratio": z})
            }
            "control_effect" => {
                let per: BTreeMap<&str, f64> = shapes
                    .iter()
                    .map(|s| (s.name.as_str(), s.control_per_rad))
                    .collect();
                json!({"input": "canard_deg", "per_rad": per, "law": "d * delta_rad * (0.4 + 0.6 x)"})
            }
            "condition_effect" => {
                let per: BTreeMap<&str, f64> = shapes
                    .iter()
                    .map(|s| (s.name.as_str(), s.condition_delta))
                    .collect();
                json!({"condition": "config", "value": "B", "delta": per, "law": "g * (0.2 + 0.8 (1 - x))"})
            }
            "second_order_stall" => {
                let (a, r) = p.second_order_stall.unwrap_or_default();
                json!({"a": a, "r": r, "e": 0.0, "sqrt_r": r.sqrt(), "damping_ratio": a / (2.0 * r.sqrt())})
            }
            _ => unreachable!(),
        };
        reported.push(json!({"effect": e.name, "parameters": params}));
    }
    let truth = Truth {
        reference_length_m: TCR_CHORD_M,
        alpha_star_deg,
        width_deg,
        shapes,
        effects: p,
    };
    let mut mrng = Rng::fork(seed, "matrix");
    let specs = test_matrix(
        &mut mrng,
        truth.effects.control_effect,
        truth.effects.condition_effect,
        repeats,
    );

    let mut counters: BTreeMap<&str, usize> = BTreeMap::new();
    let ids: Vec<String> = specs
        .iter()
        .map(|s| {
            let prefix = match s.experiment {
                Experiment::Static => "static",
                Experiment::Sweep => "sweep",
                Experiment::SmallAmplitude => "sao",
                Experiment::LargeAmplitude => "lao",
            };
            let n = counters.entry(prefix).or_insert(0);
            *n += 1;
            format!("{prefix}_{:02}", *n)
        })
        .collect();
    let runs: Vec<Run> = specs
        .par_iter()
        .zip(ids.par_iter())
        .map(|(spec, id)| fly(&truth, spec, id, seed, coefficients))
        .collect();
    let effect_names: Vec<&str> = effects.iter().map(|e| e.name.as_str()).collect();
    let name = name.map(str::to_string).unwrap_or_else(|| {
        if effect_names.is_empty() {
            format!("virtual TCR canard, seed {seed}, clean")
        } else {
            format!(
                "virtual TCR canard, seed {seed}, {}",
                effect_names.join("+")
            )
        }
    });
    let campaign = Campaign {
        name,
        description: Some(format!(
            "Virtual wind tunnel (hialpha generate {}): TCR-like canard configuration, S = 0.3056 m^2, b = 1.12 m, c = S/b; truth in truth.json.",
            env!("CARGO_PKG_VERSION")
        )),
        reference_length_m: TCR_CHORD_M,
        coefficients: coefficients.to_vec(),
        runs,
        root: PathBuf::new(),
        data_hash: String::new(),
    };
    let noise: BTreeMap<&str, Value> = truth
        .shapes
        .iter()
        .map(|s| {
            (
                s.name.as_str(),
                json!({
                    "static": matrix::NOISE_STATIC * s.noise_scale,
                    "sweep": matrix::NOISE_SWEEP * s.noise_scale,
                    "small_amplitude": matrix::NOISE_SMALL * s.noise_scale,
                    "large_amplitude": matrix::NOISE_LARGE * s.noise_scale,
                }),
            )
        })
        .collect();
    let run_list: Vec<Value> = specs
        .iter()
        .zip(&ids)
        .map(|(s, id)| json!({"id": id, "experiment": s.experiment.as_str()}))
        .collect();
    let truth_json = json!({
        "format": "truth/1",
        "generator": format!("hialpha {}", env!("CARGO_PKG_VERSION")),
        "seed": seed,
        "coefficients": coefficients,
        "reference_length_m": TCR_CHORD_M,
        "effects": reported,
        "base": {
            "alpha_star_deg": truth.alpha_star_deg,
            "width_deg": truth.width_deg,
            "shapes": truth.shapes,
            "law": "C = A(alpha) x + S(alpha) (1 - x) + (q_sep + (q_att - q_sep) x0(alpha)) q_hat; x0 = 1/(1+exp((alpha-alpha_star)/width))",
        },
        "noise": {"alpha_deg": NOISE_ALPHA_DEG, "coefficients": noise},
        "runs": run_list,
    });
    Ok(Generated {
        campaign,
        truth,
        truth_json,
    })
}

/// Rounds to `d` decimals (what the tunnel's data system records).
fn round(x: f64, d: i32) -> f64 {
    let s = 10f64.powi(d);
    (x * s).round() / s
}

/// Flies one run through the truth and adds its noise.
fn fly(truth: &Truth, spec: &matrix::RunSpec, id: &str, seed: u64, coefficients: &[String]) -> Run {
    let mut rng = Rng::fork(seed, &format!("noise {id}"));
    let inp = RunInputs {
        airspeed_m_s: spec.airspeed_m_s,
        canard_deg: spec.canard_deg,
        config_b: spec.config_b,
    };
    let (t_s, alpha, clean) = match spec.motion {
        None => (
            None,
            spec.points_deg.clone(),
            truth.static_points(&spec.points_deg, &inp),
        ),
        Some(m) => {
            let n = (spec.duration_s * spec.rate_hz).round() as usize;
            let t: Vec<f64> = (0..n).map(|i| round(i as f64 / spec.rate_hz, 4)).collect();
            let alpha: Vec<f64> = t.iter().map(|&ti| m.at(ti).0).collect();
            let pre = match m {
                Motion::Sine { frequency_hz, .. } => (1.0 / frequency_hz).max(1.0),
                Motion::Triangle { .. } => 1.0,
            };
            let c = truth.dynamic(&m, &t, pre, &inp);
            (Some(t), alpha, c)
        }
    };
    let mut data = RunData {
        alpha_deg: alpha
            .iter()
            .map(|a| round(a + NOISE_ALPHA_DEG * rng.normal(), 4))
            .collect(),
        ..RunData::default()
    };
    let sigma = spec.experiment.noise();
    for (j, s) in truth.shapes.iter().enumerate() {
        let v: Vec<f64> = clean[j]
            .iter()
            .map(|c| round(c + sigma * s.noise_scale * rng.normal(), 5))
            .collect();
        data.coefficients.insert(coefficients[j].clone(), v);
    }
    let n = data.alpha_deg.len();
    data.q_deg_s = match &t_s {
        Some(t) => crate::campaign::derivative(t, &data.alpha_deg),
        None => vec![0.0; n],
    };
    data.t_s = t_s;
    data.airspeed_m_s = vec![round(spec.airspeed_m_s, 3); n];
    if truth.effects.control_effect {
        data.controls_deg
            .insert("canard_deg".into(), vec![spec.canard_deg; n]);
    }
    let mut conditions = BTreeMap::new();
    let v = round(spec.airspeed_m_s, 3);
    conditions.insert(
        "reynolds".to_string(),
        ConditionValue::Number(round(v * TCR_CHORD_M / 1.5e-5, -3)),
    );
    conditions.insert(
        "config".to_string(),
        ConditionValue::Text(if spec.config_b { "B" } else { "A" }.into()),
    );
    let (mean_deg, amplitude_deg, frequency_hz) = match spec.motion {
        Some(Motion::Sine {
            mean,
            amplitude,
            frequency_hz,
        }) => (
            Some(round(mean, 2)),
            Some(round(amplitude, 2)),
            Some(round(frequency_hz, 3)),
        ),
        _ => (None, None, None),
    };
    Run {
        id: id.to_string(),
        file: PathBuf::from(format!("data/{id}.csv")),
        kind: spec.kind,
        airspeed_m_s: Some(v),
        mean_deg,
        amplitude_deg,
        frequency_hz,
        conditions,
        data,
    }
}

/// Runs `hialpha generate`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if let Some(dir) = &args.flight {
        let effect = crate::flight::generate::FlightEffect::from_args(&args.effects)?;
        let ft = crate::flight::generate::generate_flight(args.seed, effect)?;
        crate::flight::generate::write_flight_test(&ft, dir)?;
        let n: usize = ft.campaign.runs.iter().map(|r| r.data.len()).sum();
        eprintln!(
            "hialpha generate --flight: {} runs, {n} samples at 100 Hz, effect {} -> {}",
            ft.campaign.runs.len(),
            effect.name(),
            dir.display()
        );
        return Ok(());
    }
    let Some(out) = args.out.as_deref() else {
        bail!("give the output folder OUT (or --flight OUT_DIR)");
    };
    let effects: Vec<EffectSpec> = args
        .effects
        .iter()
        .map(|s| s.parse())
        .collect::<anyhow::Result<_>>()?;
    let g = generate_repeated(
        args.seed,
        &effects,
        &args.coefficients,
        args.name.as_deref(),
        args.repeats,
    )?;
    write_generated(&g, out)?;
    let n: usize = g.campaign.runs.iter().map(|r| r.data.len()).sum();
    eprintln!(
        "hialpha generate: {} runs, {n} samples, effects [{}] -> {}",
        g.campaign.runs.len(),
        effects
            .iter()
            .map(|e| e.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        out.display()
    );
    Ok(())
}

/// Writes a generated campaign and its truth.json to `out` (all or nothing).
pub fn write_generated(g: &Generated, out: &Path) -> anyhow::Result<()> {
    let truth = serde_json::to_vec_pretty(&g.truth_json)?;
    write_campaign_with(&g.campaign, out, &[("truth.json", &truth)])
        .with_context(|| format!("writing the campaign to {}", out.display()))?;
    Ok(())
}

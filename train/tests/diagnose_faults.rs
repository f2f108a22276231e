//! Data faults planted in a campaign of the virtual tunnel whose clean diagnosis is right (a
//! hidden separation lag, every dynamic test point flown twice as a repeatability check):
//! each kind of fault alone and all together. The diagnosis must name the same effect with
//! its parameters within the tunnel's contract (tau1 within 15 %, tau2 within 25 %), list
//! every planted fault with its run and kind, and list nothing on a run that was not touched;
//! the clean campaign lists no fault at all.

use hialpha_train::campaign::{Campaign, Run, RunKind};
use hialpha_train::diagnose::structure::Effect;
use hialpha_train::diagnose::{diagnose, Options};
use hialpha_train::faults::FaultKind;
use hialpha_train::generate::{generate_repeated, EffectSpec, Generated};
use std::sync::OnceLock;

// These cases test what is named; the ceiling has its own suite (diagnose_ceiling.rs).
const NAMING: Options = Options {
    coefficient: None,
    max_findings: 5,
    ceiling: false,
};

/// Large-amplitude noise of cm in the tunnel (1 sigma).
const SIGMA: f64 = 0.005;

fn base() -> &'static Generated {
    static G: OnceLock<Generated> = OnceLock::new();
    G.get_or_init(|| {
        let specs: Vec<EffectSpec> = vec!["separation_lag".parse().expect("spec")];
        generate_repeated(11, &specs, &["cm".to_string()], None, 2).expect("generate")
    })
}

fn truth(key: &str) -> f64 {
    base().truth_json["effects"][0]["parameters"][key]
        .as_f64()
        .expect("truth")
}

/// The large-amplitude oscillations at the first airspeed, fastest first (the ones with the
/// most cycles).
fn large_runs(c: &Campaign) -> Vec<usize> {
    let mut v: Vec<usize> = (0..c.runs.len())
        .filter(|&i| c.runs[i].id.starts_with("lao") && c.runs[i].amplitude_deg > Some(15.0))
        .collect();
    v.sort_by(|a, b| {
        c.runs[*b]
            .frequency_hz
            .partial_cmp(&c.runs[*a].frequency_hz)
            .expect("f")
    });
    v
}

fn cm(r: &mut Run) -> &mut Vec<f64> {
    r.data.coefficients.get_mut("cm").expect("cm")
}

type Plant = fn(&mut Campaign) -> Vec<(String, FaultKind)>;

fn spike(c: &mut Campaign) -> Vec<(String, FaultKind)> {
    // at the lower airspeed, where the 200 Hz sampling resolves the flow (dt about 0.5 c/V;
    // at the higher one it is 0.68 c/V, where a flow event can fill one sample)
    let i = large_runs(c)
        .into_iter()
        .find(|&i| c.runs[i].airspeed_m_s < Some(35.0))
        .expect("a run at the lower airspeed");
    cm(&mut c.runs[i])[150] += 50.0 * SIGMA;
    vec![(c.runs[i].id.clone(), FaultKind::Spike)]
}

fn offset(c: &mut Campaign) -> Vec<(String, FaultKind)> {
    let i = large_runs(c)[1];
    cm(&mut c.runs[i]).iter_mut().for_each(|v| *v += 0.03);
    vec![(c.runs[i].id.clone(), FaultKind::Offset)]
}

fn drift(c: &mut Campaign) -> Vec<(String, FaultKind)> {
    let i = large_runs(c)[2];
    let r = &mut c.runs[i];
    let t = r.data.t_s.clone().expect("t");
    let span = t[t.len() - 1] - t[0];
    for (v, tt) in cm(r).iter_mut().zip(&t) {
        *v += 0.03 * (tt - t[0]) / span;
    }
    vec![(r.id.clone(), FaultKind::Drift)]
}

fn clipping(c: &mut Campaign) -> Vec<(String, FaultKind)> {
    let i = large_runs(c)[3];
    let r = &mut c.runs[i];
    let y = cm(r);
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let top = hi - 0.2 * (hi - lo);
    y.iter_mut().for_each(|v| *v = v.min(top));
    vec![(r.id.clone(), FaultKind::Clipping)]
}

fn gap(c: &mut Campaign) -> Vec<(String, FaultKind)> {
    let i = large_runs(c)[4];
    let r = &mut c.runs[i];
    let keep: Vec<bool> = (0..r.data.len())
        .map(|k| !(300..330).contains(&k))
        .collect();
    let d = &mut r.data;
    let pick = |v: &Vec<f64>| -> Vec<f64> {
        v.iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(x, _)| *x)
            .collect()
    };
    d.t_s = d.t_s.as_ref().map(pick);
    d.alpha_deg = pick(&d.alpha_deg);
    d.q_deg_s = pick(&d.q_deg_s);
    d.airspeed_m_s = pick(&d.airspeed_m_s);
    for v in d.coefficients.values_mut() {
        *v = pick(v);
    }
    for v in d.controls_deg.values_mut() {
        *v = pick(v);
    }
    vec![(r.id.clone(), FaultKind::Gap)]
}

fn duplicate(c: &mut Campaign) -> Vec<(String, FaultKind)> {
    let i = large_runs(c)[5];
    let mut copy = c.runs[i].clone();
    copy.id = format!("{}_again", copy.id);
    let id = copy.id.clone();
    c.runs.push(copy);
    vec![(id, FaultKind::DuplicateRun)]
}

fn noise(c: &mut Campaign) -> Vec<(String, FaultKind)> {
    let i = (0..c.runs.len())
        .find(|&i| c.runs[i].id.starts_with("sao") && c.runs[i].kind == RunKind::Oscillation)
        .expect("a small-amplitude run");
    // a deterministic rattle of 8 x the large-amplitude noise, alternating sample to sample
    for (k, v) in cm(&mut c.runs[i]).iter_mut().enumerate() {
        *v += 8.0
            * SIGMA
            * if k % 2 == 0 { 1.0 } else { -1.0 }
            * (0.6 + 0.4 * ((k * 7 % 11) as f64 / 10.0));
    }
    vec![(c.runs[i].id.clone(), FaultKind::Noise)]
}

fn all(c: &mut Campaign) -> Vec<(String, FaultKind)> {
    let plants: [Plant; 7] = [spike, offset, drift, clipping, gap, duplicate, noise];
    plants.iter().flat_map(|p| p(c)).collect()
}

fn check(plant: Option<Plant>) {
    let mut c = base().campaign.clone();
    let planted = plant.map(|p| p(&mut c)).unwrap_or_default();
    let d = diagnose(&c, &NAMING).expect("diagnosis");
    let listed: Vec<(String, FaultKind)> = d
        .data_faults
        .iter()
        .map(|f| (f.run.clone(), f.kind))
        .collect();
    let why = format!(
        "planted {planted:?}\nlisted {:#?}\nfindings {:?}",
        d.data_faults
            .iter()
            .map(|f| format!("{} {} {}", f.run, f.kind.as_str(), f.where_))
            .collect::<Vec<_>>(),
        d.findings.iter().map(|f| &f.effect).collect::<Vec<_>>()
    );
    for p in &planted {
        assert!(listed.contains(p), "planted fault not listed\n{why}");
    }
    let touched: Vec<&String> = planted.iter().map(|p| &p.0).collect();
    for (run, kind) in &listed {
        assert!(
            touched.contains(&run),
            "false alarm: {kind:?} on untouched run {run}\n{why}"
        );
    }
    assert_eq!(d.findings.len(), 1, "{why}");
    let Effect::SeparationLag { tau1, tau2, .. } = d.findings[0].effect else {
        panic!("not a separation lag\n{why}");
    };
    let (t1, t2) = (truth("tau1"), truth("tau2"));
    assert!((tau1 - t1).abs() <= 0.15 * t1, "tau1 {tau1} vs {t1}\n{why}");
    assert!((tau2 - t2).abs() <= 0.25 * t2, "tau2 {tau2} vs {t2}\n{why}");
    let gain = 1.0 - d.findings[0].rmse_after / d.findings[0].rmse_before;
    assert!(gain >= 0.25, "gain {gain}\n{why}");
}

macro_rules! cases {
    ($($name:ident: $plant:expr;)*) => {
        $(#[test] fn $name() { check($plant); })*
    };
}

cases! {
    clean_lists_no_fault: None;
    spike_alone: Some(spike);
    offset_alone: Some(offset);
    drift_alone: Some(drift);
    clipping_alone: Some(clipping);
    gap_alone: Some(gap);
    duplicate_alone: Some(duplicate);
    noise_alone: Some(noise);
    all_together: Some(all);
}

/// The bundled example campaign (a hidden separation lag, every test point flown once) with
/// faults of the kinds a balance produces on a bad day planted together: 50-sigma spikes in
/// three runs, a clipped run, a run listed twice, and a zero offset of 0.03 on one run. Read
/// without the screening this campaign names a balance filter (measurement_dynamics) instead
/// of the lag. The offset is not listed: each test point was flown once, only four runs share
/// the offset run's motion and airspeed, and it is the slowest of them, so nothing in the data
/// tells its level from the dynamics (the lag's search takes a free offset per run, so it
/// does not move the lag).
#[test]
fn example_campaign_with_faults_together() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/campaign");
    let mut c = hialpha_train::campaign::read_campaign(&dir).expect("example campaign");
    let clean = diagnose(&c, &NAMING).expect("clean diagnosis");
    let pos = |c: &Campaign, id: &str| c.runs.iter().position(|r| r.id == id).expect("run");
    let mut planted = Vec::new();
    for (id, k) in [("lao_01", 200), ("lao_02", 300), ("lao_04", 150)] {
        let i = pos(&c, id);
        cm(&mut c.runs[i])[k] += 50.0 * SIGMA;
        planted.push((id.to_string(), FaultKind::Spike));
    }
    let i = pos(&c, "lao_06");
    cm(&mut c.runs[i]).iter_mut().for_each(|v| *v += 0.03);
    let i = pos(&c, "lao_08");
    let y = cm(&mut c.runs[i]);
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    y.iter_mut().for_each(|v| *v = v.max(lo + 0.25 * (hi - lo)));
    planted.push(("lao_08".to_string(), FaultKind::Clipping));
    let mut copy = c.runs[pos(&c, "lao_03")].clone();
    copy.id = "lao_03_copy".into();
    c.runs.push(copy);
    planted.push(("lao_03_copy".to_string(), FaultKind::DuplicateRun));
    let d = diagnose(&c, &NAMING).expect("diagnosis");
    let listed: Vec<(String, FaultKind)> = d
        .data_faults
        .iter()
        .map(|f| (f.run.clone(), f.kind))
        .collect();
    for p in &planted {
        assert!(listed.contains(p), "{p:?} not listed: {listed:?}");
    }
    let lag = |d: &hialpha_train::diagnose::Diagnosis| match d.findings.as_slice() {
        [f] => match f.effect {
            Effect::SeparationLag { tau1, tau2, .. } => Some((tau1, tau2)),
            _ => None,
        },
        _ => None,
    };
    let (Some((a1, a2)), Some((b1, b2))) = (lag(&clean), lag(&d)) else {
        panic!(
            "not one separation lag each: clean {:?}, with faults {:?}",
            clean.findings.iter().map(|f| &f.effect).collect::<Vec<_>>(),
            d.findings.iter().map(|f| &f.effect).collect::<Vec<_>>()
        );
    };
    assert!((a1 - b1).abs() <= 0.05 * a1, "tau1 {b1} against {a1} clean");
    assert!((a2 - b2).abs() <= 0.05 * a2, "tau2 {b2} against {a2} clean");
}

/// Conditions on some runs only: a key that only the oscillations carry (their rig) is no
/// level against the static runs that lack it, and a key whose value differs on every run (a
/// source run number) identifies runs. Neither may become a condition effect on a clean
/// campaign.
#[test]
fn missing_condition_values_are_no_level() {
    use hialpha_train::campaign::ConditionValue;
    use hialpha_train::diagnose::split::categorical_keys;
    let specs: Vec<EffectSpec> = Vec::new();
    let mut c = hialpha_train::generate::generate(2, &specs, &["cm".to_string()], None)
        .expect("generate")
        .campaign;
    for (n, r) in c.runs.iter_mut().enumerate() {
        if r.kind == RunKind::Oscillation {
            r.conditions
                .insert("rig".into(), ConditionValue::Text("forced".into()));
        }
        r.conditions.insert(
            "source_run".into(),
            ConditionValue::Number(1000.0 + n as f64),
        );
    }
    let series = hialpha_train::diagnose::prep::prepare(&c, "cm").expect("prepare");
    let keys = categorical_keys(&series);
    assert!(!keys.contains(&"rig".to_string()), "{keys:?}");
    assert!(!keys.contains(&"source_run".to_string()), "{keys:?}");
    let d = diagnose(&c, &NAMING).expect("diagnosis");
    assert!(
        d.findings.is_empty(),
        "{:?}",
        d.findings.iter().map(|f| &f.effect).collect::<Vec<_>>()
    );
}

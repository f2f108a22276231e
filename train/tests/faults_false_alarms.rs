//! False alarms of the data screening: every campaign of the three virtual tunnels is free of
//! data faults by construction (white noise, per-run balance zeros that the foreign lab draws
//! as part of its truth, jittered clocks, runs started from rest), so every fault listed on
//! one is a false alarm. Screened (not diagnosed) at the seeds of the diagnosis suites and at
//! fresh ones, each effect of the catalogue hidden in turn; the rate is printed.

// Only the lab's campaigns are used here, not its diagnosis contract.
#[allow(dead_code)]
mod foreign_tunnel;

use hialpha_train::campaign::{read_campaign, Campaign};
use hialpha_train::diagnose::testbed;
use hialpha_train::faults::{screen, Handling};
use hialpha_train::generate::{generate, EffectSpec};

const EFFECTS: [&str; 8] = [
    "",
    "separation_lag",
    "time_delay",
    "static_hysteresis",
    "measurement_dynamics",
    "control_effect",
    "condition_effect",
    "second_order_stall",
];

fn names(e: &str) -> Vec<&str> {
    if e.is_empty() {
        Vec::new()
    } else {
        vec![e]
    }
}

/// (campaigns, runs, samples, faults listed) over the columns `cols`.
fn tally(c: &Campaign, cols: &[&str], acc: &mut (usize, usize, usize, Vec<String>)) {
    acc.0 += 1;
    for col in cols {
        let s = screen(c, &[col.to_string()], Handling::Weights);
        acc.1 += c.runs.len();
        acc.2 += c.runs.iter().map(|r| r.data.len()).sum::<usize>();
        acc.3.extend(s.faults.iter().map(|f| {
            format!(
                "{} {col}: {} {} {}",
                c.name,
                f.run,
                f.kind.as_str(),
                f.where_
            )
        }));
    }
}

fn report(what: &str, acc: &(usize, usize, usize, Vec<String>)) {
    println!(
        "{what}: {} campaigns, {} run-columns, {} samples screened, {} faults listed",
        acc.0,
        acc.1,
        acc.2,
        acc.3.len()
    );
    assert!(acc.3.is_empty(), "{what}: false alarms\n{:#?}", acc.3);
}

#[test]
fn project_tunnel() {
    let mut acc = (0, 0, 0, Vec::new());
    for seed in 1..=6 {
        for e in EFFECTS {
            let specs: Vec<EffectSpec> =
                names(e).iter().map(|n| n.parse().expect("spec")).collect();
            let g = generate(seed, &specs, &["cm".into(), "cl".into(), "cd".into()], None)
                .expect("generate");
            tally(&g.campaign, &["cm", "cl", "cd"], &mut acc);
        }
    }
    report("project tunnel", &acc);
}

#[test]
fn testbed() {
    let mut acc = (0, 0, 0, Vec::new());
    for seed in 1..=6 {
        // the testbed has no second-order stall
        for e in &EFFECTS[..7] {
            let c = testbed::campaign(&testbed::Hidden::draw(&names(e), seed), seed);
            let cols: Vec<&str> = c.coefficients.iter().map(String::as_str).collect();
            tally(&c, &cols, &mut acc);
        }
    }
    report("testbed", &acc);
}

#[test]
fn foreign_lab() {
    let mut acc = (0, 0, 0, Vec::new());
    for seed in 1..=6 {
        for e in EFFECTS {
            let tmp = tempfile::tempdir().expect("tmp");
            let h = foreign_tunnel::Hidden::draw(&names(e), seed);
            foreign_tunnel::write_campaign(
                tmp.path(),
                &h,
                seed,
                &format!("foreign {e} {seed}"),
                foreign_tunnel::Layout::default(),
            );
            let c = read_campaign(tmp.path()).expect("read");
            tally(&c, &["cn", "cm"], &mut acc);
        }
    }
    report("foreign lab", &acc);
}

/// Faults planted in a campaign of each tunnel (screened, not diagnosed): a spike in a run
/// whose sampling resolves the flow, a clipped top, a gap, a run listed twice, a noisy record
/// and a drifting zero in an oscillation of six cycles or more (where the lab flew one). Each
/// must be listed on its run with its kind, and nothing else.
fn y<'a>(c: &'a mut Campaign, i: usize, col: &str) -> &'a mut Vec<f64> {
    c.runs[i].data.coefficients.get_mut(col).expect("column")
}

fn plant_and_screen(mut c: Campaign, col: &str) {
    use hialpha_train::campaign::RunKind;
    use hialpha_train::faults::FaultKind;
    let chord = c.reference_length_m;
    let osc: Vec<usize> = (0..c.runs.len())
        .filter(|&i| c.runs[i].kind == RunKind::Oscillation && c.runs[i].data.len() >= 200)
        .collect();
    let cycles = |i: usize| {
        let r = &c.runs[i];
        let t = r.data.t_s.as_ref().expect("t");
        r.frequency_hz.unwrap_or(0.0) * (t[t.len() - 1] - t[0])
    };
    let resolves = |i: usize| {
        let r = &c.runs[i];
        let t = r.data.t_s.as_ref().expect("t");
        let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
        dt <= 0.625 * chord / r.data.airspeed_m_s[0]
    };
    let spike = *osc
        .iter()
        .find(|&&i| resolves(i))
        .expect("a run that resolves the flow");
    // a drift shows only in a record of five cycles or more (some labs fly fewer)
    let drift = osc
        .iter()
        .copied()
        .find(|&i| i != spike && cycles(i) >= 6.0);
    let rest: Vec<usize> = osc
        .iter()
        .copied()
        .filter(|&i| i != spike && Some(i) != drift)
        .collect();
    let (clip, gap, dup, noisy) = (rest[0], rest[1], rest[2], rest[3]);
    let sd = hialpha_train::faults::noise_sd(y(&mut c, spike, col));
    y(&mut c, spike, col)[100] += 50.0 * sd;
    if let Some(drift) = drift {
        // ten noise sd over the run: a drift the cycle means can show
        let t = c.runs[drift].data.t_s.clone().expect("t");
        let v = y(&mut c, drift, col);
        let sd = hialpha_train::faults::noise_sd(v);
        let span = t[t.len() - 1] - t[0];
        for (x, tt) in v.iter_mut().zip(&t) {
            *x += 10.0 * sd * (tt - t[0]) / span;
        }
    }
    {
        let v = y(&mut c, clip, col);
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        v.iter_mut().for_each(|x| *x = x.min(hi - 0.2 * (hi - lo)));
    }
    {
        let d = &mut c.runs[gap].data;
        let cut = |v: &mut Vec<f64>| {
            v.drain(120..140);
        };
        cut(d.t_s.as_mut().expect("t"));
        cut(&mut d.alpha_deg);
        cut(&mut d.q_deg_s);
        cut(&mut d.airspeed_m_s);
        d.coefficients.values_mut().for_each(cut);
        d.controls_deg.values_mut().for_each(cut);
        d.extra.values_mut().for_each(cut);
        d.extra_text.values_mut().for_each(|v| {
            v.drain(120..140);
        });
        if let Some(b) = d.beta_deg.as_mut() {
            cut(b);
        }
    }
    {
        let sd = hialpha_train::faults::noise_sd(y(&mut c, noisy, col));
        for (k, x) in y(&mut c, noisy, col).iter_mut().enumerate() {
            *x += 12.0 * sd * if k % 2 == 0 { 1.0 } else { -1.0 };
        }
    }
    let mut copy = c.runs[dup].clone();
    copy.id = format!("{}_again", copy.id);
    c.runs.push(copy);
    let mut planted = vec![
        (c.runs[spike].id.clone(), FaultKind::Spike),
        (c.runs[clip].id.clone(), FaultKind::Clipping),
        (c.runs[gap].id.clone(), FaultKind::Gap),
        (c.runs[noisy].id.clone(), FaultKind::Noise),
        (format!("{}_again", c.runs[dup].id), FaultKind::DuplicateRun),
    ];
    if let Some(d) = drift {
        planted.push((c.runs[d].id.clone(), FaultKind::Drift));
    }
    println!("{}: planted {planted:?}", c.name);
    let s = screen(&c, &[col.to_string()], Handling::Weights);
    let listed: Vec<(String, FaultKind)> =
        s.faults.iter().map(|f| (f.run.clone(), f.kind)).collect();
    let why = format!(
        "{}: planted {planted:?}\nlisted {:#?}",
        c.name,
        s.faults
            .iter()
            .map(|f| format!("{} {} {}", f.run, f.kind.as_str(), f.where_))
            .collect::<Vec<_>>()
    );
    for p in &planted {
        assert!(listed.contains(p), "{p:?} not listed\n{why}");
    }
    for l in &listed {
        assert!(planted.contains(l), "{l:?} not planted\n{why}");
    }
}

#[test]
fn planted_in_each_tunnel() {
    let specs: Vec<EffectSpec> = vec!["separation_lag".parse().expect("spec")];
    let g = generate(21, &specs, &["cm".into()], None).expect("generate");
    plant_and_screen(g.campaign, "cm");
    let c = testbed::campaign(&testbed::Hidden::draw(&["separation_lag"], 21), 21);
    let col = c.coefficients[0].clone();
    plant_and_screen(c, &col);
    let tmp = tempfile::tempdir().expect("tmp");
    let h = foreign_tunnel::Hidden::draw(&["separation_lag"], 21);
    foreign_tunnel::write_campaign(
        tmp.path(),
        &h,
        21,
        "foreign lag 21",
        foreign_tunnel::Layout::default(),
    );
    plant_and_screen(read_campaign(tmp.path()).expect("read"), "cm");
}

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

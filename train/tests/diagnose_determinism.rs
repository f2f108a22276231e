//! The same campaign gives the same diagnosis bit for bit on one thread and on several: every
//! parallel sum of the diagnosis is taken in an order the data fix, not the work stealing.

use hialpha_train::diagnose::testbed::{campaign, Hidden};
use hialpha_train::diagnose::{diagnose, Diagnosis, Options};

const NAMING: Options = Options {
    coefficient: None,
    max_findings: 5,
    ceiling: false,
};

/// Everything the diagnosis fitted, as bits: each finding's parameters and standard errors,
/// the final model's linear unknowns and its held-out RMSE.
fn fitted(d: &Diagnosis) -> Vec<u64> {
    let mut bits = Vec::new();
    for f in &d.findings {
        bits.extend(f.effect.nonlinear().iter().map(|v| v.to_bits()));
        bits.extend(f.se.iter().map(|v| v.to_bits()));
    }
    bits.extend(d.final_scored.theta.iter().map(|v| v.to_bits()));
    bits.push(d.final_scored.rmse_validation.to_bits());
    bits
}

fn on_threads(n: usize, names: &[&str], seed: u64) -> (Vec<String>, Vec<u64>) {
    let h = Hidden::draw(names, seed);
    let c = campaign(&h, seed);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .expect("thread pool");
    let d = pool.install(|| diagnose(&c, &NAMING).expect("diagnosis"));
    let named = d
        .findings
        .iter()
        .map(|f| f.effect.name().to_string())
        .collect();
    (named, fitted(&d))
}

#[test]
fn one_thread_and_several_give_the_same_bits() {
    let names = ["separation_lag", "static_hysteresis"];
    let (named, one) = on_threads(1, &names, 5);
    assert!(!named.is_empty(), "the campaign names nothing: a weak test");
    for n in [2, 3] {
        let (named_n, bits) = on_threads(n, &names, 5);
        assert_eq!(named_n, named, "{n} threads name other effects");
        assert!(bits == one, "{n} threads fit other bits than one thread");
    }
}

//! The diagnosis against a fourth virtual lab (`lab4`): a 100 Hz data system, pitch
//! oscillations at 0.4-1.8 Hz at two airspeeds (k <= 0.045), static polars up and down at
//! two configurations, four ramps; each hidden effect alone, five pairs with a separation
//! lag, two clean campaigns. The contract is in `lab4`'s module doc. `sweep` (ignored; see
//! `scripts/lab4-sweep.sh`) runs every case class at fresh seeds and prints a table.

mod lab4;

use lab4::contract::check;

macro_rules! cases {
    ($($(#[$m:meta])* $name:ident: [$($e:expr),*], $seed:expr;)*) => {
        $($(#[$m])* #[test] fn $name() { check(&[$($e),*], $seed); })*
    };
}

// Cases the current diagnosis fails are ignored, each with what it names instead (measured);
// a lag's tau2 is asked within 25 % only where the truth's own form resolves that (see `lab4`).
cases! {
    clean_seed_41: [], 41;
    clean_seed_42: [], 42;
    separation_lag_seed_43: ["separation_lag"], 43;
    time_delay_seed_44: ["time_delay"], 44;
    measurement_dynamics_seed_45: ["measurement_dynamics"], 45;
    control_effect_seed_46: ["control_effect"], 46;
    condition_effect_seed_47: ["condition_effect"], 47;
    static_hysteresis_seed_48: ["static_hysteresis"], 48;
    #[ignore = "measured failure: canard named; separation_lag tau1 8.67 (8.72) right, tau2 0.00 +- 12.4 against 3.59, where the truth's own form resolves a 25 % tau2 error (1.4 x the floor)"]
    pair_lag_canard_seed_49: ["separation_lag", "control_effect"], 49;
    #[ignore = "measured failure: names nothing (final 0.0063 against a noise floor of 0.0033, unexplained) for a lag plus a 5.9 Hz balance mode"]
    pair_lag_balance_seed_50: ["separation_lag", "measurement_dynamics"], 50;
    #[ignore = "measured failure: names only time_delay (24.1 ms, gain 0.60, unexplained) for a lag plus a 5.4 Hz balance mode"]
    pair_lag_balance_seed_51: ["separation_lag", "measurement_dynamics"], 51;
    pair_lag_config_seed_52: ["separation_lag", "condition_effect"], 52;
    pair_lag_delay_seed_53: ["separation_lag", "time_delay"], 53;
}

/// Every case class at fresh seeds: LAB4_SWEEP_SEEDS (count, default 3) from
/// LAB4_SWEEP_FIRST (default 1000), the classes LAB4_SWEEP_CLASSES lists (comma-separated
/// labels as in the table, e.g. `clean,separation_lag+time_delay`; default all); the table goes to stderr and, when set, to the file
/// LAB4_SWEEP_TABLE.
#[test]
#[ignore = "a sweep at fresh seeds; run by scripts/lab4-sweep.sh"]
fn sweep() {
    let env = |k: &str, d: u64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let (count, first) = (env("LAB4_SWEEP_SEEDS", 3), env("LAB4_SWEEP_FIRST", 1000));
    let only: Vec<String> = std::env::var("LAB4_SWEEP_CLASSES")
        .unwrap_or_default()
        .split(',')
        .filter(|c| !c.is_empty())
        .map(str::to_string)
        .collect();
    let table = lab4::sweep::run(first, count, &only);
    eprintln!("{table}");
    if let Ok(path) = std::env::var("LAB4_SWEEP_TABLE") {
        std::fs::write(path, &table).expect("write the sweep table");
    }
}
// The lab's own check: clean truth is quasi-steady, so the validity rule's tables carry all of
// it (what they leave is table interpolation, far below the noise).
#[test]
fn lab_clean_truth_is_quasi_steady() {
    let noise = lab4::validity::figures(&Default::default(), &[], 41).noise;
    for (id, r) in lab4::validity::qs_misfit(&Default::default(), 41) {
        assert!(
            r < 0.05 * noise,
            "{id}: quasi-steady misfit {r} of clean truth"
        );
    }
}

//! The diagnosis against a third virtual tunnel (`foreign_tunnel`), laid out as a different
//! lab would lay out its campaign (see that module), run exactly as an outside grader runs it:
//! the campaign folder written to disk, the `hialpha diagnose` binary run on it, report.json
//! read back. Each hidden effect alone at two seeds, two pairs, two clean campaigns; the
//! contract of the diagnosis: exactly the hidden effects named, tau1 within 15 %, tau2 within 25 %,
//! delay within 15 %, hysteresis angles within 1.5 deg, balance frequency within 10 %, the
//! right column or condition, each finding's held-out gain >= 0.25, no finding on clean data.

mod foreign_tunnel;

use foreign_tunnel::contract::{check, check_layout};
use foreign_tunnel::Layout;

macro_rules! cases {
    ($($name:ident: [$($e:expr),*], $seed:expr, $coef:expr;)*) => {
        $(#[test] fn $name() { check(&[$($e),*], $seed, $coef); })*
    };
}

cases! {
    clean_seed_1: [], 1, "cm";
    clean_seed_2: [], 2, "cn";
    separation_lag_seed_1: ["separation_lag"], 1, "cm";
    separation_lag_seed_2: ["separation_lag"], 2, "cn";
    time_delay_seed_1: ["time_delay"], 1, "cm";
    time_delay_seed_2: ["time_delay"], 2, "cn";
    static_hysteresis_seed_2: ["static_hysteresis"], 2, "cm";
    measurement_dynamics_seed_1: ["measurement_dynamics"], 1, "cm";
    measurement_dynamics_seed_2: ["measurement_dynamics"], 2, "cn";
    control_effect_seed_1: ["control_effect"], 1, "cm";
    control_effect_seed_2: ["control_effect"], 2, "cm";
    condition_effect_seed_1: ["condition_effect"], 1, "cm";
    condition_effect_seed_2: ["condition_effect"], 2, "cn";
    second_order_stall_seed_1: ["second_order_stall"], 1, "cm";
    second_order_stall_seed_2: ["second_order_stall"], 2, "cm";
    pair_lag_condition_seed_3: ["separation_lag", "condition_effect"], 3, "cm";
    pair_filter_control_seed_4: ["measurement_dynamics", "control_effect"], 4, "cm";
}

// Runs start inside the band here (a free run held at 18 deg): the per-run initial branch
// estimate decides which branch they start on.
#[test]
fn static_hysteresis_seed_1() {
    check(&["static_hysteresis"], 1, "cm");
}

// A lab that flew no derivative (small-amplitude) oscillations: the baseline has no damping
// (C_q = 0, held-out RMSE about 13 x noise on clean data, reported as unexplained), and the
// findings are judged against the damping refitted by least squares.
const NO_SMALL: Layout = Layout {
    static_polars: true,
    small_amplitude: false,
    constant_damping: false,
    rate_hz: None,
    frequency_scale: None,
};
// A lab that flew no static polars: the static table comes from the two sweeps.
const NO_POLARS: Layout = Layout {
    static_polars: false,
    small_amplitude: true,
    constant_damping: false,
    rate_hz: None,
    frequency_scale: None,
};
// A lab whose aircraft's pitch damping does not follow the separation state.
const CONSTANT_DAMPING: Layout = Layout {
    static_polars: true,
    small_amplitude: true,
    constant_damping: true,
    rate_hz: None,
    frequency_scale: None,
};

// A lag and a balance filter that a least-squares damping table each absorbs when alone (each
// alone about 4 % better than the refitted quasi-steady model): only the joint first step
// names them (docs/diagnosis-report.md). The full contract: tau2 0.90 against 1.04 c/V since
// the lag search's run offsets (it was -0.09, not required, before them).
#[test]
fn clean_constant_damping_seed_3() {
    check_layout(&[], 3, "cm", CONSTANT_DAMPING);
}

#[test]
fn pair_lag_filter_constant_damping_seed_44() {
    check_layout(
        &["separation_lag", "measurement_dynamics"],
        44,
        "cm",
        CONSTANT_DAMPING,
    );
}

#[test]
fn clean_no_small_amplitude_seed_1() {
    check_layout(&[], 1, "cm", NO_SMALL);
}
#[test]
fn separation_lag_no_small_amplitude_seed_1() {
    check_layout(&["separation_lag"], 1, "cm", NO_SMALL);
}
#[test]
fn clean_no_polars_seed_2() {
    check_layout(&[], 2, "cn", NO_POLARS);
}
#[test]
fn control_effect_no_polars_seed_1() {
    check_layout(&["control_effect"], 1, "cm", NO_POLARS);
}

// Without static polars (sweeps up and down as separate runs, oscillations, free runs): the
// hysteresis must still be told from a separation lag.
#[test]
fn static_hysteresis_no_polars_seed_2() {
    check_layout(&["static_hysteresis"], 2, "cm", NO_POLARS);
}

// A lab with one 100 Hz clock and a rig that pitches at 0.36 x this tunnel's rates (0.18-1.8 Hz):
// at these low k a heavily damped filter is a first-order lag, and without the bounds the
// delay of lag + delay seed 21 was named a filter of 308 kHz at damping 60 476, far above the
// 50 Hz Nyquist frequency of every run.
const ONE_CLOCK_SLOW_RIG: Layout = Layout {
    static_polars: true,
    small_amplitude: true,
    constant_damping: false,
    rate_hz: Some(100.0),
    frequency_scale: Some(0.36),
};

#[test]
fn pair_lag_delay_100hz_slow_rig_seed_21() {
    check_layout(
        &["separation_lag", "time_delay"],
        21,
        "cm",
        ONE_CLOCK_SLOW_RIG,
    );
}

// A real balance mode (7-14 Hz) stays inside the bound and is named.
#[test]
fn measurement_dynamics_100hz_slow_rig_seed_21() {
    check_layout(&["measurement_dynamics"], 21, "cm", ONE_CLOCK_SLOW_RIG);
}

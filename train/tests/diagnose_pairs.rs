//! The diagnosis against a third virtual tunnel (`foreign_tunnel`), laid out as a different
//! lab would lay out its campaign (see that module), run exactly as an outside grader runs it:
//! the campaign folder written to disk, the `hialpha diagnose` binary run on it, report.json
//! read back. Pairs of catalogue effects, one seed each, and two fresh seeds once missed; the
//! contract of the diagnosis: exactly the hidden effects named, tau1 within 15 %, tau2 within 25 %,
//! delay within 15 %, hysteresis angles within 1.5 deg, balance frequency within 10 %, the
//! right column or condition, each finding's held-out gain >= 0.25, no finding on clean data.
//!
//! Every case's parameters pass the foreign tunnel's draw-validity rule (see that module and
//! `Hidden::draw_valid`): for each hidden effect, its part of the noiseless truth, less what
//! the rest of the truth with quasi-steady tables of its own (C_st(alpha) + C_q(alpha) q_hat
//! through the rest's delay and balance filter) carries of it, has an RMS over all runs of at
//! least `VALIDITY_MARGIN` (1.2) times the campaign's measurement-error RMS, so that a
//! perfect model adding that effect last gains at least 0.36. A draw that breaks it is an
//! invalid test case, redrawn deterministically from the case seed. The rule reads only the
//! generator's truth; which cases it redraws is printed by each case (`--nocapture`).

mod foreign_tunnel;

use foreign_tunnel::contract::check;

macro_rules! cases {
    ($($(#[$m:meta])* $name:ident: [$($e:expr),*], $seed:expr, $coef:expr;)*) => {
        $(#[test] $(#[$m])* fn $name() { check(&[$($e),*], $seed, $coef); })*
    };
}

cases! {
    p_lag_delay_5: ["separation_lag", "time_delay"], 5, "cm";
    p_lag_filter_6: ["separation_lag", "measurement_dynamics"], 6, "cm";
    p_lag_control_7: ["separation_lag", "control_effect"], 7, "cm";
    p_delay_control_8: ["time_delay", "control_effect"], 8, "cn";
    p_hyst_control_9: ["static_hysteresis", "control_effect"], 9, "cm";
    p_hyst_filter_10: ["static_hysteresis", "measurement_dynamics"], 10, "cm";
    p_delay_filter_12: ["time_delay", "measurement_dynamics"], 12, "cm";
    p_cond_control_13: ["condition_effect", "control_effect"], 13, "cm";
    p_stall_condition_14: ["second_order_stall", "condition_effect"], 14, "cm";
    p_lag_hyst_15: ["separation_lag", "static_hysteresis"], 15, "cm";
    p_stall_control_16: ["second_order_stall", "control_effect"], 16, "cm";
    // Once missed: each alone below the rule and the filter fifth of the single
    // candidates (the joint first step now pairs the best five); the lag's gain was stated
    // from its round because the final model without it could not be scored.
    p_lag_filter_56: ["separation_lag", "measurement_dynamics"], 56, "cm";
    // Once missed: the hysteresis judged with the filter frozen at what it had
    // absorbed of the jumps.
    p_hyst_filter_60: ["static_hysteresis", "measurement_dynamics"], 60, "cm";
}

#[test]
fn p_hyst_delay_11() {
    check(&["static_hysteresis", "time_delay"], 11, "cm");
}

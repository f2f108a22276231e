//! Findings in words: parameters as the report names them, and the evidence paragraph built
//! from the signatures of the residual just before the effect was added.

use super::engine::Diagnosis;
use super::structure::{ConditionCoding, Effect};
use serde_json::{json, Map, Value};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Report parameters of an effect, and their standard errors (same names; only numbers).
pub fn parameters(e: &Effect, se: &[f64]) -> (Map<String, Value>, Map<String, Value>) {
    let mut p = Map::new();
    let mut s = Map::new();
    let se_at = |i: usize| se.get(i).copied().filter(|v| v.is_finite());
    let mut put = |name: &str, v: f64, e: Option<f64>| {
        p.insert(name.into(), json!(round(v)));
        if let Some(e) = e {
            s.insert(name.into(), json!(round(e)));
        }
    };
    match e {
        Effect::SeparationLag {
            tau1,
            tau2,
            alpha_star_rad,
            width_rad,
            x0_cubic,
        } => {
            put("tau1", *tau1, se_at(0));
            put("tau2", *tau2, se_at(1));
            put(
                "alpha_star_deg",
                alpha_star_rad / DEG,
                se_at(2).map(|v| v / DEG),
            );
            put("x0_width_deg", width_rad / DEG, se_at(3).map(|v| v / DEG));
            put("x0_cubic", *x0_cubic, se_at(4));
        }
        Effect::SecondOrderStall {
            tau,
            zeta,
            tau2,
            alpha_star_rad,
            width_rad,
        } => {
            put("tau", *tau, se_at(0));
            put("zeta", *zeta, se_at(1));
            put("tau2", *tau2, se_at(2));
            put(
                "alpha_star_deg",
                alpha_star_rad / DEG,
                se_at(3).map(|v| v / DEG),
            );
            put("x0_width_deg", width_rad / DEG, se_at(4).map(|v| v / DEG));
            // the same filter in the ONERA model's reduced time s = 2Vt/c:
            // C'' + a C' + r C = r dC with sqrt(r) = 1 / (2 tau), a = 2 zeta sqrt(r)
            let sqrt_r = 1.0 / (2.0 * tau.max(1e-12));
            put(
                "onera_sqrt_r",
                sqrt_r,
                se_at(0).map(|v| v / (2.0 * tau * tau)),
            );
            put("onera_a", 2.0 * zeta * sqrt_r, None);
        }
        Effect::TimeDelay { delay_s } => put("delay_s", *delay_s, se_at(0)),
        Effect::StaticHysteresis {
            alpha_up_rad,
            alpha_down_rad,
            ..
        } => {
            put(
                "alpha_up_deg",
                alpha_up_rad / DEG,
                se_at(0).map(|v| v / DEG),
            );
            put(
                "alpha_down_deg",
                alpha_down_rad / DEG,
                se_at(1).map(|v| v / DEG),
            );
        }
        Effect::MeasurementDynamics {
            natural_frequency_hz,
            damping_ratio,
        } => {
            put("natural_frequency_hz", *natural_frequency_hz, se_at(0));
            put("damping_ratio", *damping_ratio, se_at(1));
        }
        Effect::ControlEffect { column, .. } => {
            p.insert("input".into(), json!(column));
        }
        Effect::ConditionEffect { key, coding } => {
            p.insert("condition".into(), json!(key));
            match coding {
                ConditionCoding::Levels {
                    reference, levels, ..
                } => {
                    p.insert("reference_level".into(), json!(reference));
                    p.insert("levels".into(), json!(levels));
                }
                ConditionCoding::Numeric { mean, scale } => {
                    p.insert("coding".into(), json!("linear"));
                    p.insert("mean".into(), json!(round(*mean)));
                    p.insert("scale".into(), json!(round(*scale)));
                }
            }
        }
    }
    (p, s)
}

/// The effect's parameters its runs do not resolve ([`super::rules::unresolved`]), from the
/// report's parameters and standard errors.
pub fn unresolved_parameters(e: &Effect, se: &[f64]) -> Vec<super::rules::Unresolved> {
    let (p, s) = parameters(e, se);
    let triples: Vec<(&str, f64, f64)> = p
        .iter()
        .filter_map(|(k, v)| {
            let v = v.as_f64()?;
            let e = s.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN);
            Some((k.as_str(), v, e))
        })
        .collect();
    super::rules::unresolved(&triples)
}

/// Rounds to 6 significant digits for the report (the model files keep full precision).
pub fn round(v: f64) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    let mag = v.abs().log10().floor() as i32;
    let f = 10f64.powi(5 - mag);
    (v * f).round() / f
}

fn pm(p: &Map<String, Value>, s: &Map<String, Value>, name: &str) -> String {
    let v = p.get(name).and_then(Value::as_f64).unwrap_or(f64::NAN);
    match s.get(name).and_then(Value::as_f64) {
        Some(e) => format!("{v:.3} +- {e:.3}"),
        None => format!("{v:.3}"),
    }
}

/// How the initial branches of runs starting inside a hysteresis band were chosen, in words
/// (empty when no run starts inside it).
fn initial_branches(d: &Diagnosis, e: &Effect) -> String {
    let Effect::StaticHysteresis {
        alpha_up_rad,
        alpha_down_rad,
        initial,
        ..
    } = e
    else {
        return String::new();
    };
    if initial.is_empty() {
        return String::new();
    }
    let sep = initial.iter().filter(|x| x.1 > 0.5).count();
    let other = initial
        .iter()
        .filter(|(i, b)| {
            d.series.get(*i).is_some_and(|s| {
                let a0 = s.alpha_rad.first().copied().unwrap_or(0.0);
                super::structure::default_initial_branch(a0, *alpha_up_rad, *alpha_down_rad) != *b
            })
        })
        .count();
    format!(
        " {} runs start inside the band, where alpha does not set the branch; each run's initial branch was estimated from its own samples until its first switch (initial-state estimation, as in output-error identification; held-out runs likewise, with the trained model), keeping the branch nearest to the first sample unless the other lowers that run's squared error by more than {} noise variances: {sep} start on the separated branch, {} on the attached one, {other} of them on the branch farther from their first sample.",
        initial.len(),
        super::search::INITIAL_BRANCH_MARGIN,
        initial.len() - sep
    )
}

/// The evidence paragraph of finding `i`.
pub fn evidence(d: &Diagnosis, i: usize) -> String {
    let f = &d.findings[i];
    let sig = &f.before;
    let (p, s) = parameters(&f.effect, &f.se);
    let gain = 1.0 - f.rmse_after / f.rmse_before;
    let slow_fast = format!(
        "the residual RMS is {:.4} in the slowest runs (static points, sweeps, slowest third of the oscillations) and {:.4} in the fastest third",
        sig.rms_slow, sig.rms_fast
    );
    let phases = {
        let mut ph = sig.phases.clone();
        ph.sort_by(|a, b| a.k.total_cmp(&b.k));
        if ph.len() >= 3 {
            let lo = &ph[0];
            let mid = &ph[ph.len() / 2];
            let hi = &ph[ph.len() - 1];
            format!(
                "the residual out of phase with alpha (per rad of amplitude) is {:.3} at k = {:.3}, {:.3} at k = {:.3} and {:.3} at k = {:.3}",
                lo.residual_out_of_phase, lo.k, mid.residual_out_of_phase, mid.k, hi.residual_out_of_phase, hi.k
            )
        } else {
            "there are too few oscillations for a phase analysis".to_string()
        }
    };
    let collapse = format!(
        "the size of that out-of-phase residual ranks with k at rho = {:.2} and with f in Hz at rho = {:.2} (Spearman)",
        sig.spearman_k, sig.spearman_f
    );
    let tail = if d.findings.len() >= 2 {
        format!(
            " Without it (the other findings refitted) the final model's held-out RMSE would be {:.4}; with it, {:.4} (gain {:.2}).",
            f.rmse_before, f.rmse_after, gain
        )
    } else {
        format!(
            " Adding it cuts the held-out RMSE from {:.4} to {:.4} (gain {:.2}).",
            f.rmse_before, f.rmse_after, gain
        )
    };
    let body = match &f.effect {
        Effect::SeparationLag { .. } => format!(
            "The error grows with the speed of the motion and fades in quasi-static runs: {slow_fast}; {phases}. A first-order lag of the separation point fits with tau1 = {} and tau2 = {} (c/V), x0 = 0.5 at alpha = {} deg.",
            pm(&p, &s, "tau1"), pm(&p, &s, "tau2"), pm(&p, &s, "alpha_star_deg")
        ),
        Effect::SecondOrderStall { .. } => format!(
            "The error grows with the speed of the motion, fades in quasi-static runs, and the loops overshoot and ring in a way a first-order lag does not follow: {slow_fast}; {phases}. Second-order (ONERA-type) stall dynamics fit: the stall increment passes through a second-order filter with time scale {} (c/V), damping ratio {}, tau2 = {}, stall centred at {} deg.",
            pm(&p, &s, "tau"), pm(&p, &s, "zeta"), pm(&p, &s, "tau2"), pm(&p, &s, "alpha_star_deg")
        ),
        Effect::TimeDelay { .. } => format!(
            "The whole response lags the motion by a fixed time: {phases}, rising in proportion to k rather than levelling off; {slow_fast}. A pure delay of {} s fits.",
            pm(&p, &s, "delay_s")
        ),
        Effect::StaticHysteresis { .. } => {
            let base = format!(
            "The error does not fade with rate: {slow_fast}, and the mean residual differs between rising and falling alpha by {:.4} on average over the alpha bands, in the static points as well. Two flow branches switched at alpha_up = {} deg (rising) and alpha_down = {} deg (falling) fit.",
            sig.up_down_split, pm(&p, &s, "alpha_up_deg"), pm(&p, &s, "alpha_down_deg")
            );
            format!("{base}{}", initial_branches(d, &f.effect))
        }
        Effect::MeasurementDynamics { .. } => format!(
            "The error follows the frequency in Hz, not the reduced frequency, across airspeeds: {collapse}; {phases}. A second-order balance response with natural frequency {} Hz and damping ratio {} fits.",
            pm(&p, &s, "natural_frequency_hz"), pm(&p, &s, "damping_ratio")
        ),
        Effect::ControlEffect { column, .. } => {
            let r = sig.control_correlation.get(column).copied().unwrap_or(f64::NAN);
            format!(
                "The residual moves with the deflection in column {column} (correlation {r:.2} over all samples), which the model ignores. An increment linear in the deflection, with a slope tabulated against alpha, takes it up."
            )
        }
        Effect::ConditionEffect { key, .. } => {
            let groups: Vec<String> = sig
                .groups
                .iter()
                .filter(|g| g.label.starts_with(&format!("{key} = ")))
                .map(|g| format!("{}: mean {:.4}, RMS {:.4} over {} runs", g.label, g.mean, g.rms, g.runs))
                .collect();
            let detail = if groups.is_empty() {
                "the residual trends with its value".to_string()
            } else {
                groups.join("; ")
            };
            format!(
                "The residual splits by the run condition {key}: {detail}. An increment tabulated against alpha for each level (or per unit of the condition) takes it up."
            )
        }
    };
    let _ = d;
    body + &tail
}

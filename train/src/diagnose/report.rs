//! `report.json` (the `diagnosis/1` contract, docs/diagnosis-report.md) and `report.md`.

use super::engine::{effect_label, Diagnosis, SIGNIFICANCE_RULE};
use super::evidence::{parameters, round, unresolved_parameters};
use super::split::SPLIT_RULE;
use serde_json::{json, Value};
use std::fmt::Write as _;

/// Name of the final model: quasi_steady+effect+effect...
pub fn final_model_name(d: &Diagnosis) -> String {
    let mut s = "quasi_steady".to_string();
    for f in &d.findings {
        s.push('+');
        s.push_str(f.effect.name());
    }
    s
}

/// The JSON report.
pub fn json_report(d: &Diagnosis) -> Value {
    let ids = |v: &[usize]| {
        v.iter()
            .map(|&i| d.series[i].id.clone())
            .collect::<Vec<_>>()
    };
    let findings: Vec<Value> = d
        .findings
        .iter()
        .map(|f| {
            let (p, se) = parameters(&f.effect, &f.se);
            json!({
                "effect": f.effect.name(),
                "parameters": p,
                "standard_errors": se,
                "unresolved": unresolved_parameters(&f.effect, &f.se),
                "rmse_validation_before": round(f.rmse_before),
                "rmse_validation_after": round(f.rmse_after),
                "gain": round(1.0 - f.rmse_after / f.rmse_before),
                "evidence": f.evidence,
            })
        })
        .collect();
    let runs: Vec<Value> = d
        .series
        .iter()
        .zip(&d.run_errors)
        .enumerate()
        .map(|(i, (s, (b, f)))| {
            json!({
                "id": s.id,
                "kind": s.kind.as_str(),
                "set": if d.val.contains(&i) { "validation" } else { "training" },
                "k": s.motion.k.map(round),
                "frequency_hz": s.motion.frequency_hz.map(round),
                "amplitude_deg": round(s.motion.amplitude_deg),
                "mean_deg": round(s.motion.mean_deg),
                "baseline": {"rmse": round(b.rmse), "nrmse": round(b.nrmse), "theil_u": round(b.theil_u)},
                "final": {"rmse": round(f.rmse), "nrmse": round(f.nrmse), "theil_u": round(f.theil_u)},
            })
        })
        .collect();
    json!({
        "format": "diagnosis/1",
        "campaign": d.campaign,
        "coefficient": d.coefficient,
        "validation_runs": ids(&d.val),
        "training_runs": ids(&d.train),
        "split_rule": SPLIT_RULE,
        "baseline": {
            "model": "quasi_steady",
            "rmse_validation": round(d.baseline_scored.rmse_validation),
            "static_table_from": d.baseline.static_source,
            "damping_from": d.baseline.damping_source,
            "rmse_validation_damping_refitted": round(d.qs_refit.rmse_validation),
            "rmse_validation_quasi_steady_refitted": round(d.qs_ls.rmse_validation),
        },
        "findings": findings,
        "final": {
            "model": final_model_name(d),
            "rmse_validation": round(d.final_scored.rmse_validation),
        },
        "unexplained": d.unexplained,
        "data_faults": crate::faults::to_json(&d.data_faults),
        "ambiguous": d.ambiguous,
        "ceiling": match &d.ceiling {
            Ok(c) => c.json(),
            Err(e) => json!({"model": "rnn", "error": e}),
        },
        "resolution": resolution(d),
        "residual": {
            "description": d.residual_description,
            "noise_rms_validation": round(d.noise_rms_validation),
            "whiteness_baseline": {"fraction_outside": round(d.whiteness.0.fraction_outside), "lag1": round(d.whiteness.0.lag1)},
            "whiteness_final": {"fraction_outside": round(d.whiteness.1.fraction_outside), "lag1": round(d.whiteness.1.lag1)},
        },
        "significance_rule": SIGNIFICANCE_RULE,
        "candidates": d.rounds,
        "where_baseline_errs": {
            "alpha_bands": d.baseline_signatures.bands,
            "groups": d.baseline_signatures.groups,
            "control_correlation": d.baseline_signatures.control_correlation,
            "oscillations": d.baseline_signatures.phases,
        },
        "runs": runs,
        "data_hash": d.data_hash,
        "tool": format!("hialpha {}", env!("CARGO_PKG_VERSION")),
        "run_time_s": round(d.run_time_s),
    })
}

/// What the runs resolve of a filter or a delay, and the attached-flow phase estimate
/// (docs/diagnosis-report.md).
fn resolution(d: &Diagnosis) -> Value {
    let fin = |v: f64| v.is_finite().then(|| round(v));
    json!({
        "filter_max_hz": fin(d.bounds.filter_max_hz),
        "filter_bound_run": d.bounds.filter_run.as_ref().map(|(id, nyq, top, n)| json!({
            "run": id, "nyquist_hz": round(*nyq), "excited_top_hz": round(*top), "harmonics": n,
        })),
        "delay_max_s": fin(d.bounds.delay_max_s),
        "attached_flow": d.attached.as_ref().map(|a| json!({
            "runs": a.runs.len(),
            "alpha_below_deg": round(a.alpha_attached_deg),
            "lag_in_hz_s": round(a.delay_s),
            "standard_error_s": fin(a.se_s),
            "reduced_chi2": round(a.reduced_chi2),
        })),
    })
}

/// The Markdown report.
pub fn markdown_report(d: &Diagnosis) -> String {
    let mut m = String::new();
    let b = d.baseline_scored.rmse_validation;
    let _ = writeln!(m, "# Diagnosis of {} ({})\n", d.campaign, d.coefficient);
    let _ = writeln!(m, "{}\n", headline(d));
    let _ = writeln!(
        m,
        "## Data faults\n\n{}",
        crate::faults::markdown_table(&d.data_faults)
    );
    let _ = writeln!(m, "## Baseline\n");
    let _ = writeln!(
        m,
        "Quasi-steady derivative model C = C_st(alpha) + C_q(alpha) q_hat. Static table from {}; damping from {}. Held-out RMSE **{b:.4}** (with the damping refitted by least squares: {:.4}). Noise floor of the held-out runs: {:.4}.\n",
        d.baseline.static_source, d.baseline.damping_source, d.qs_refit.rmse_validation, d.noise_rms_validation
    );
    let _ = writeln!(m, "## Findings\n");
    if d.findings.is_empty() {
        let _ = writeln!(
            m,
            "None: no extension from the catalogue met the significance rule.\n"
        );
    }
    for (i, f) in d.findings.iter().enumerate() {
        let (p, se) = parameters(&f.effect, &f.se);
        let _ = writeln!(m, "### {}. {}\n", i + 1, effect_label(&f.effect));
        for (k, v) in &p {
            match se.get(k) {
                Some(e) => {
                    let _ = writeln!(m, "- {k} = {v} +- {e}");
                }
                None => {
                    let _ = writeln!(m, "- {k} = {v}");
                }
            }
        }
        for u in unresolved_parameters(&f.effect, &f.se) {
            let _ = match u.interval_95 {
                Some([lo, hi]) => writeln!(
                    m,
                    "- {} is not resolved by these runs: its 95 % interval, {} to {}, reaches zero; the value above fits them no better than others in it",
                    u.parameter,
                    round(lo),
                    round(hi)
                ),
                None => writeln!(
                    m,
                    "- {} is not resolved by these runs: no standard error could be estimated",
                    u.parameter
                ),
            };
        }
        let _ = writeln!(
            m,
            "- held-out RMSE {} {:.4} -> {:.4}, gain {:.2}\n\n{}\n",
            if d.findings.len() >= 2 {
                "of the final model without it and with it:"
            } else {
                "before and after:"
            },
            f.rmse_before,
            f.rmse_after,
            1.0 - f.rmse_after / f.rmse_before,
            f.evidence
        );
    }
    let _ = writeln!(m, "## What the data cannot tell apart\n");
    for w in ambiguity_words(d) {
        let _ = writeln!(m, "- {w}");
    }
    let barred = not_named_words(d);
    if !barred.is_empty() {
        let _ = writeln!(m, "\n## Not named, although they cut the error\n");
        for w in barred {
            let _ = writeln!(m, "- {w}");
        }
    }
    let _ = writeln!(m);
    let _ = writeln!(
        m,
        "## Final model\n\n`{}`, held-out RMSE **{:.4}**. Unexplained structure: **{}**. {}\n",
        final_model_name(d),
        d.final_scored.rmse_validation,
        if d.unexplained { "yes" } else { "no" },
        d.residual_description
    );
    let _ = writeln!(m, "## Ceiling\n\n{}\n", ceiling_words(d));
    let _ = writeln!(m, "## Candidates tried\n");
    for (r, round) in d.rounds.iter().enumerate() {
        let _ = writeln!(m, "Round {}:\n\n| effect | held-out RMSE | step gain | runs better/worse | significant |\n|---|---|---|---|---|", r + 1);
        for c in round {
            let _ = writeln!(
                m,
                "| {} | {:.4} | {:.3} | {}/{} | {} |",
                c.effect,
                c.rmse_validation,
                c.step_gain,
                c.runs_improved,
                c.runs_worsened,
                if c.significant { "yes" } else { "no" }
            );
        }
        let _ = writeln!(m);
    }
    let _ = writeln!(
        m,
        "## Where the baseline errs\n\n| group | runs | mean residual | RMS |\n|---|---|---|---|"
    );
    for g in &d.baseline_signatures.groups {
        let _ = writeln!(
            m,
            "| {} | {} | {:.4} | {:.4} |",
            g.label, g.runs, g.mean, g.rms
        );
    }
    let _ = writeln!(m, "\n| alpha band (deg) | mean rising | mean falling | RMS rising | RMS falling |\n|---|---|---|---|---|");
    for bd in &d.baseline_signatures.bands {
        let _ = writeln!(
            m,
            "| {:.1} - {:.1} | {:.4} | {:.4} | {:.4} | {:.4} |",
            bd.alpha_lo_deg,
            bd.alpha_hi_deg,
            bd.mean_rising,
            bd.mean_falling,
            bd.rms_rising,
            bd.rms_falling
        );
    }
    let _ = writeln!(m, "\n## Runs\n\n| run | set | kind | k | f (Hz) | baseline RMSE | Theil U | final RMSE | Theil U |\n|---|---|---|---|---|---|---|---|---|");
    for (i, (s, (be, fe))) in d.series.iter().zip(&d.run_errors).enumerate() {
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {} | {:.4} | {:.3} | {:.4} | {:.3} |",
            s.id,
            if d.val.contains(&i) {
                "validation"
            } else {
                "training"
            },
            s.kind.as_str(),
            s.motion.k.map_or("-".into(), |k| format!("{k:.3}")),
            s.motion
                .frequency_hz
                .map_or("-".into(), |f| format!("{f:.2}")),
            be.rmse,
            be.theil_u,
            fe.rmse,
            fe.theil_u
        );
    }
    let _ = writeln!(
        m,
        "\nSplit rule: {SPLIT_RULE}.\n\nSignificance rule: {SIGNIFICANCE_RULE}.\n\nAnalysis time {:.2} s (hialpha {}).",
        d.run_time_s,
        env!("CARGO_PKG_VERSION")
    );
    m
}

/// The report's `ambiguous` in words, one sentence per entry; one sentence saying so when
/// the data told every candidate apart.
pub fn ambiguity_words(d: &Diagnosis) -> Vec<String> {
    if d.ambiguous.is_empty() {
        return vec!["Nothing: every cause this diagnosis names or weighed was told apart from the others by the data.".into()];
    }
    d.ambiguous
        .iter()
        .map(|a| {
            format!(
                "{} cannot be told apart: {}. No finding names one of them as if it had been.",
                a.effects.join(" and "),
                a.reason
            )
        })
        .collect()
}

/// Candidates that met the significance rule's error cut but that the naming rules
/// ([`super::rules`]) keep out, each effect once with the last round's reason.
pub fn not_named_words(d: &Diagnosis) -> Vec<String> {
    let mut seen: Vec<(String, String)> = Vec::new();
    for round in &d.rounds {
        for c in round {
            if let Some(w) = &c.not_named {
                if c.step_gain >= super::engine::MIN_STEP_GAIN {
                    seen.retain(|(e, _)| *e != c.effect);
                    seen.push((c.effect.clone(), w.clone()));
                }
            }
        }
    }
    seen.into_iter()
        .map(|(e, w)| format!("{e}: {w}."))
        .collect()
}

/// What the diagnosis concluded, in a sentence or two (the data faults first, when any).
pub fn headline(d: &Diagnosis) -> String {
    let faults = crate::faults::summary(&d.data_faults);
    let conclusion = conclusion(d);
    if faults.is_empty() {
        conclusion
    } else {
        format!("{faults} {conclusion}")
    }
}

fn conclusion(d: &Diagnosis) -> String {
    let b = d.baseline_scored.rmse_validation;
    let f = d.final_scored.rmse_validation;
    if d.findings.is_empty() && d.baseline.damping_points.is_empty() {
        format!(
            "The quasi-steady model explains the data once its damping is fitted: held-out RMSE {f:.4} against a noise floor of {:.4} (the baseline, with no small-amplitude runs to take its damping from, has none: {b:.4}); no effect of the catalogue improves it significantly.{}",
            d.noise_rms_validation,
            if d.unexplained { " Some structure remains in the residuals (see below)." } else { "" }
        )
    } else if d.findings.is_empty() {
        format!(
            "The quasi-steady model already explains the data: held-out RMSE {b:.4} against a noise floor of {:.4}; no effect of the catalogue improves it significantly.{}",
            d.noise_rms_validation,
            if d.unexplained { " Some structure remains in the residuals (see below)." } else { "" }
        )
    } else {
        let names: Vec<String> = d.findings.iter().map(|x| effect_label(&x.effect)).collect();
        format!(
            "The quasi-steady model misses {}. Adding {} cuts the held-out error from {b:.4} to {f:.4} ({:.0} % less) on {} runs the fit did not see.{}",
            names.join(" and "),
            if names.len() == 1 { "it" } else { "them" },
            100.0 * (1.0 - f / b),
            d.val.len(),
            if d.unexplained { " Structure remains in the residuals." } else { "" }
        )
    }
}

/// The black-box ceiling in words (report.md, report.html).
pub fn ceiling_words(d: &Diagnosis) -> String {
    match &d.ceiling {
        Ok(c) => c.words(),
        Err(e) => format!("No black-box ceiling: {e}."),
    }
}

//! `report.html`: one self-contained page (inline SVG plots drawn with plotters, no scripts,
//! no external files) for a person who did not run the tool.

use super::engine::{effect_label, Diagnosis};
use super::evidence::parameters;
use super::report::{final_model_name, headline};
use super::split::SPLIT_RULE;
use plotters::prelude::*;
use std::fmt::Write as _;

const DEG: f64 = std::f64::consts::PI / 180.0;
const MEASURED: RGBColor = RGBColor(40, 40, 40);
const BASE: RGBColor = RGBColor(214, 96, 77);
const FINAL: RGBColor = RGBColor(33, 102, 172);

/// Four significant digits for people (the JSON keeps six).
fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    let decimals = (3 - mag).clamp(0, 8) as usize;
    format!("{v:.decimals$}")
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn bounds(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-6);
    (lo - pad, hi + pad)
}

/// Measured, baseline and final loops of one run, against alpha.
fn loop_svg(d: &Diagnosis, i: usize) -> Result<String, Box<dyn std::error::Error>> {
    let s = &d.series[i];
    let (bp, fp) = &d.predictions[i];
    let a: Vec<f64> = s.alpha_rad.iter().map(|x| x / DEG).collect();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (560, 380)).into_drawing_area();
        root.fill(&WHITE)?;
        let (x0, x1) = bounds(a.iter().copied());
        let (y0, y1) = bounds(s.y.iter().chain(bp.iter()).chain(fp.iter()).copied());
        let (be, fe) = &d.run_errors[i];
        let mut ch = ChartBuilder::on(&root)
            .caption(
                format!(
                    "{}  (k {}, RMSE {:.3} -> {:.3})",
                    s.id,
                    s.motion.k.map_or("-".into(), |k| format!("{k:.3}")),
                    be.rmse,
                    fe.rmse
                ),
                ("sans-serif", 15),
            )
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(54)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        ch.configure_mesh()
            .x_desc("alpha (deg)")
            .y_desc(d.coefficient.as_str())
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        ch.draw_series(
            a.iter()
                .zip(&s.y)
                .map(|(x, y)| Circle::new((*x, *y), 1, MEASURED.mix(0.5).filled())),
        )?
        .label("measured")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, MEASURED.filled()));
        ch.draw_series(LineSeries::new(
            a.iter().copied().zip(bp.iter().copied()),
            BASE.stroke_width(2),
        ))?
        .label("quasi-steady baseline")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BASE.stroke_width(2)));
        ch.draw_series(LineSeries::new(
            a.iter().copied().zip(fp.iter().copied()),
            FINAL.stroke_width(2),
        ))?
        .label("extended model")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], FINAL.stroke_width(2)));
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()?;
        root.present()?;
    }
    Ok(out)
}

/// Residual (baseline or final) against alpha, rising and falling apart (at most ~4000
/// points), on the baseline residual's scale.
#[allow(clippy::needless_range_loop)] // parallel arrays indexed together
fn residual_svg(d: &Diagnosis, use_final: bool) -> Result<String, Box<dyn std::error::Error>> {
    let mut rise = Vec::new();
    let mut fall = Vec::new();
    let total: usize = d.series.iter().map(|s| s.len()).sum();
    let stride = (total / 4000).max(1);
    let mut c = 0usize;
    for (i, s) in d.series.iter().enumerate() {
        let p = if use_final {
            &d.predictions[i].1
        } else {
            &d.predictions[i].0
        };
        for j in 0..s.len() {
            c += 1;
            if c % stride != 0 && !s.is_static() {
                continue;
            }
            let dir = if s.is_static() {
                if j > 0 {
                    s.alpha_rad[j] - s.alpha_rad[j - 1]
                } else {
                    0.0
                }
            } else {
                s.alpha_dot_rad_s[j]
            };
            let pt = (s.alpha_rad[j] / DEG, s.y[j] - p[j]);
            if dir > 0.0 {
                rise.push(pt);
            } else if dir < 0.0 {
                fall.push(pt);
            }
        }
    }
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (560, 380)).into_drawing_area();
        root.fill(&WHITE)?;
        let (x0, x1) = bounds(rise.iter().chain(&fall).map(|p| p.0));
        // Both residual plots share the baseline's scale, so that the eye compares them.
        let (y0, y1) = bounds(
            d.series
                .iter()
                .zip(&d.predictions)
                .flat_map(|(s, p)| s.y.iter().zip(&p.0).map(|(y, b)| y - b)),
        );
        let title = if use_final {
            "Residual of the extended model"
        } else {
            "Residual of the quasi-steady baseline"
        };
        let mut ch = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 15))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(54)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        ch.configure_mesh()
            .x_desc("alpha (deg)")
            .y_desc("measured - model")
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        ch.draw_series(
            rise.iter()
                .map(|p| Circle::new(*p, 1, BASE.mix(0.5).filled())),
        )?
        .label("alpha rising")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, BASE.filled()));
        ch.draw_series(
            fall.iter()
                .map(|p| Circle::new(*p, 1, FINAL.mix(0.5).filled())),
        )?
        .label("alpha falling")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, FINAL.filled()));
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .draw()?;
        root.present()?;
    }
    Ok(out)
}

/// Equivalent damping (measured, out of phase) and the baseline residual's out-of-phase part,
/// against k or against f, one colour per airspeed class.
fn derivative_svg(d: &Diagnosis, against_f: bool) -> Result<String, Box<dyn std::error::Error>> {
    let ph = &d.baseline_signatures.phases;
    let mut speeds: Vec<f64> = ph
        .iter()
        .map(|p| (p.airspeed_m_s / 2.0).round() * 2.0)
        .collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let palette = [
        RGBColor(33, 102, 172),
        RGBColor(214, 96, 77),
        RGBColor(27, 120, 55),
        RGBColor(118, 42, 131),
        RGBColor(140, 81, 10),
        RGBColor(90, 90, 90),
    ];
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (560, 380)).into_drawing_area();
        root.fill(&WHITE)?;
        let xs: Vec<f64> = ph
            .iter()
            .map(|p| if against_f { p.frequency_hz } else { p.k })
            .collect();
        let ys: Vec<f64> = ph.iter().map(|p| p.residual_out_of_phase).collect();
        let (x0, x1) = bounds(xs.iter().copied().chain(std::iter::once(0.0)));
        let (y0, y1) = bounds(ys.iter().copied().chain(std::iter::once(0.0)));
        let mut ch = ChartBuilder::on(&root)
            .caption(
                if against_f {
                    "Out-of-phase residual vs frequency f (Hz)"
                } else {
                    "Out-of-phase residual vs reduced frequency k"
                },
                ("sans-serif", 15),
            )
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(54)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        ch.configure_mesh()
            .x_desc(if against_f {
                "f (Hz)"
            } else {
                "k = pi f c / V"
            })
            .y_desc("residual out of phase / amplitude")
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        for (si, sp) in speeds.iter().enumerate().take(palette.len()) {
            let col = palette[si];
            let pts: Vec<(f64, f64)> = ph
                .iter()
                .zip(&xs)
                .filter(|(p, _)| ((p.airspeed_m_s / 2.0).round() * 2.0 - sp).abs() < 1e-9)
                .map(|(p, x)| (*x, p.residual_out_of_phase))
                .collect();
            ch.draw_series(pts.iter().map(|p| Circle::new(*p, 3, col.filled())))?
                .label(format!("V ~ {sp:.0} m/s"))
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, col.filled()));
        }
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .draw()?;
        root.present()?;
    }
    Ok(out)
}

/// Equivalent damping from the measured loops against k.
fn cq_svg(d: &Diagnosis) -> Result<String, Box<dyn std::error::Error>> {
    let ph = &d.baseline_signatures.phases;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (560, 380)).into_drawing_area();
        root.fill(&WHITE)?;
        let (x0, x1) = bounds(ph.iter().map(|p| p.k).chain(std::iter::once(0.0)));
        let (y0, y1) = bounds(ph.iter().map(|p| p.c_q_equivalent));
        let mut ch = ChartBuilder::on(&root)
            .caption(
                "Equivalent damping of the measured loops vs k",
                ("sans-serif", 15),
            )
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(54)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        ch.configure_mesh()
            .x_desc("k")
            .y_desc("C_q equivalent (out of phase)")
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        ch.draw_series(
            ph.iter()
                .map(|p| Circle::new((p.k, p.c_q_equivalent), 3, FINAL.filled())),
        )?;
        root.present()?;
    }
    Ok(out)
}

fn push_plot(h: &mut String, r: Result<String, Box<dyn std::error::Error>>) {
    match r {
        Ok(svg) => {
            let _ = write!(h, "<figure>{svg}</figure>");
        }
        Err(e) => {
            let _ = write!(
                h,
                "<p class=\"err\">plot failed: {}</p>",
                esc(&e.to_string())
            );
        }
    }
}

/// Most fault plots drawn; the table lists every fault.
const MAX_FAULT_PLOTS: usize = 24;

/// The data faults first: what is wrong with the data, where, what was done, and a plot of
/// each flagged stretch as measured.
fn faults_section(h: &mut String, d: &Diagnosis) {
    h.push_str("<h2>Data faults</h2>");
    if d.data_faults.is_empty() {
        h.push_str("<p>None: no spike, offset, drift, clipping, gap, repeated run or excess noise was found.</p>");
        return;
    }
    h.push_str("<table><tr><th>run</th><th>kind</th><th>where</th><th>action</th></tr>");
    for f in &d.data_faults {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td style=\"text-align:left\">{}</td><td style=\"text-align:left\">{}</td></tr>",
            esc(&f.run),
            f.kind.as_str(),
            esc(&f.where_),
            esc(&f.action)
        );
    }
    h.push_str("</table><p class=\"small\">Each flagged stretch as measured: red marks the samples flagged (for a gap: alpha on each side of it).</p>");
    for f in d
        .data_faults
        .iter()
        .filter(|f| !f.trace.is_empty())
        .take(MAX_FAULT_PLOTS)
    {
        push_plot(h, fault_svg(f, &d.coefficient));
    }
}

fn fault_svg(
    f: &crate::faults::Fault,
    coefficient: &str,
) -> Result<String, Box<dyn std::error::Error>> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (360, 240)).into_drawing_area();
        root.fill(&WHITE)?;
        let (x0, x1) = bounds(f.trace.iter().map(|p| p.0));
        let (y0, y1) = bounds(f.trace.iter().map(|p| p.1));
        let pad = 0.05 * (y1 - y0).max(1e-9);
        let ylabel = if f.kind == crate::faults::FaultKind::Gap {
            "alpha (deg)".to_string()
        } else {
            f.column.clone().unwrap_or_else(|| coefficient.to_string())
        };
        let mut ch = ChartBuilder::on(&root)
            .caption(
                format!("{}: {}", f.run, f.kind.as_str()),
                ("sans-serif", 13),
            )
            .margin(6)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1.max(x0 + 1e-9), (y0 - pad)..(y1 + pad))?;
        ch.configure_mesh()
            .x_desc("t (s) or row")
            .y_desc(ylabel)
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        ch.draw_series(LineSeries::new(
            f.trace.iter().map(|p| (p.0, p.1)),
            MEASURED.mix(0.6).stroke_width(1),
        ))?;
        ch.draw_series(
            f.trace
                .iter()
                .filter(|p| p.2)
                .map(|p| Circle::new((p.0, p.1), 3, BASE.filled())),
        )?;
        root.present()?;
    }
    Ok(out)
}

/// The HTML page.
pub fn html_report(d: &Diagnosis) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>Diagnosis: {}</title><style>\
body{{font-family:sans-serif;max-width:1160px;margin:24px auto;padding:0 16px;color:#222;line-height:1.45}}\
h1{{font-size:1.6em;margin-bottom:4px}} h2{{margin-top:1.6em;border-bottom:1px solid #ccc}}\
.headline{{font-size:1.15em;background:#f3f6fa;border-left:5px solid #2166ac;padding:10px 14px}}\
table{{border-collapse:collapse;margin:8px 0;font-size:0.92em}} td,th{{border:1px solid #ccc;padding:3px 8px;text-align:right}}\
th{{background:#f0f0f0}} td:first-child,th:first-child{{text-align:left}}\
figure{{display:inline-block;margin:6px}} .finding{{border:1px solid #ddd;padding:8px 14px;margin:10px 0;border-radius:4px}}\
.small{{color:#666;font-size:0.88em}} .err{{color:#b00}}</style></head><body>",
        esc(&d.campaign)
    );
    let _ = write!(
        h,
        "<h1>What the quasi-steady model gets wrong: {} ({})</h1>",
        esc(&d.campaign),
        esc(&d.coefficient)
    );
    let _ = write!(h, "<p class=\"headline\">{}</p>", esc(&headline(d)));
    faults_section(&mut h, d);
    let _ = write!(
        h,
        "<table><tr><th>model</th><th>held-out RMSE</th></tr><tr><td>quasi-steady baseline</td><td>{:.4}</td></tr>",
        d.baseline_scored.rmse_validation
    );
    if d.findings.len() >= 2 {
        // Each finding's figures are the final model with and without it (see the gains'
        // definition in docs/diagnosis-report.md), so the table says so.
        let _ = write!(
            h,
            "<tr><td>final model (every finding)</td><td>{:.4}</td></tr>",
            d.final_scored.rmse_validation
        );
        for f in &d.findings {
            let _ = write!(
                h,
                "<tr><td>final model without {}</td><td>{:.4}</td></tr>",
                esc(&effect_label(&f.effect)),
                f.rmse_before
            );
        }
    } else {
        for f in &d.findings {
            let _ = write!(
                h,
                "<tr><td>+ {}</td><td>{:.4}</td></tr>",
                esc(&effect_label(&f.effect)),
                f.rmse_after
            );
        }
    }
    let _ = write!(
        h,
        "<tr><td>noise floor (held-out runs)</td><td>{:.4}</td></tr></table><p class=\"small\">Final model <code>{}</code>; written as model.json and model.rs beside this page. {} held-out runs, {} training runs.</p>",
        d.noise_rms_validation,
        esc(&final_model_name(d)),
        d.val.len(),
        d.train.len()
    );
    h.push_str("<h2>What the data cannot tell apart</h2><ul>");
    for w in super::report::ambiguity_words(d)
        .into_iter()
        .chain(super::report::not_named_words(d))
    {
        let _ = write!(h, "<li>{}</li>", esc(&w));
    }
    h.push_str("</ul>");
    h.push_str("<h2>Findings</h2>");
    if d.findings.is_empty() {
        h.push_str(
            "<p>None: no effect of the catalogue improved the held-out error significantly.</p>",
        );
    }
    for (i, f) in d.findings.iter().enumerate() {
        let (p, se) = parameters(&f.effect, &f.se);
        let params: Vec<String> = p
            .iter()
            .map(
                |(k, v)| match (v.as_f64(), se.get(k).and_then(|e| e.as_f64())) {
                    (Some(x), Some(e)) => format!("{k} = {} &plusmn; {}", sig4(x), sig4(e)),
                    (Some(x), None) => format!("{k} = {}", sig4(x)),
                    _ => format!("{k} = {}", esc(&v.to_string())),
                },
            )
            .collect();
        let _ = write!(
            h,
            "<div class=\"finding\"><h3>{}. {}</h3><p><b>Parameters:</b> {}<br><b>Held-out RMSE{}:</b> {:.4} &rarr; {:.4} (gain {:.2})</p><p>{}</p></div>",
            i + 1,
            esc(&effect_label(&f.effect)),
            params.join(", "),
            if d.findings.len() >= 2 {
                " of the final model without it and with it"
            } else {
                ""
            },
            f.rmse_before,
            f.rmse_after,
            1.0 - f.rmse_after / f.rmse_before,
            esc(&f.evidence)
        );
    }
    let _ = write!(
        h,
        "<p><b>Unexplained structure left:</b> {}. {}</p>",
        if d.unexplained { "yes" } else { "no" },
        esc(&d.residual_description)
    );
    let _ = write!(
        h,
        "<p><b>Black-box ceiling:</b> {}</p>",
        esc(&super::report::ceiling_words(d))
    );
    h.push_str("<h2>Measured against simulated loops (worst held-out runs)</h2><p class=\"small\">Grey dots: measurement. Red: quasi-steady baseline. Blue: the extended model.</p>");
    let mut worst: Vec<usize> = d
        .val
        .iter()
        .copied()
        .filter(|&i| !d.series[i].is_static())
        .collect();
    worst.sort_by(|a, b| d.run_errors[*b].0.rmse.total_cmp(&d.run_errors[*a].0.rmse));
    for &i in worst.iter().take(4) {
        push_plot(&mut h, loop_svg(d, i));
    }
    h.push_str("<h2>Where the error sits</h2><p class=\"small\">Residual against alpha, rising and falling alpha apart: a lag or a hysteresis separates the two colours; a control or condition effect shifts whole runs.</p>");
    push_plot(&mut h, residual_svg(d, false));
    if !d.findings.is_empty() {
        push_plot(&mut h, residual_svg(d, true));
    }
    h.push_str("<h2>Against reduced frequency and against frequency in Hz</h2><p class=\"small\">Residual at the fundamental, out of phase with alpha, per oscillation run. A separation lag grows and levels off with k; a delay grows linearly with k; a balance (measurement) effect lines up on f in Hz, not on k, when airspeeds differ.</p>");
    push_plot(&mut h, derivative_svg(d, false));
    push_plot(&mut h, derivative_svg(d, true));
    push_plot(&mut h, cq_svg(d));
    h.push_str("<h2>Where the baseline errs, by group</h2><table><tr><th>group</th><th>runs</th><th>mean residual</th><th>RMS</th></tr>");
    for g in &d.baseline_signatures.groups {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{:.4}</td><td>{:.4}</td></tr>",
            esc(&g.label),
            g.runs,
            g.mean,
            g.rms
        );
    }
    h.push_str("</table>");
    if !d.baseline_signatures.control_correlation.is_empty() {
        h.push_str("<table><tr><th>control column</th><th>correlation with residual</th></tr>");
        for (k, v) in &d.baseline_signatures.control_correlation {
            let _ = write!(h, "<tr><td>{}</td><td>{:.3}</td></tr>", esc(k), v);
        }
        h.push_str("</table>");
    }
    h.push_str("<h2>Candidates tried</h2>");
    for (r, round) in d.rounds.iter().enumerate() {
        let _ = write!(h, "<p>Round {}</p><table><tr><th>effect</th><th>held-out RMSE</th><th>step gain</th><th>runs better / worse</th><th>significant</th></tr>", r + 1);
        for c in round {
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{:.4}</td><td>{:.3}</td><td>{} / {}</td><td>{}</td></tr>",
                esc(&c.effect),
                c.rmse_validation,
                c.step_gain,
                c.runs_improved,
                c.runs_worsened,
                if c.significant { "yes" } else { "no" }
            );
        }
        h.push_str("</table>");
    }
    h.push_str("<h2>Runs</h2><table><tr><th>run</th><th>set</th><th>kind</th><th>k</th><th>f (Hz)</th><th>amplitude (deg)</th><th>baseline RMSE</th><th>Theil U</th><th>final RMSE</th><th>Theil U</th></tr>");
    for (i, (s, (be, fe))) in d.series.iter().zip(&d.run_errors).enumerate() {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1}</td><td>{:.4}</td><td>{:.3}</td><td>{:.4}</td><td>{:.3}</td></tr>",
            esc(&s.id),
            if d.val.contains(&i) { "held out" } else { "training" },
            s.kind.as_str(),
            s.motion.k.map_or("-".into(), |k| format!("{k:.3}")),
            s.motion.frequency_hz.map_or("-".into(), |f| format!("{f:.2}")),
            s.motion.amplitude_deg,
            be.rmse,
            be.theil_u,
            fe.rmse,
            fe.theil_u
        );
    }
    h.push_str("</table>");
    let _ = write!(
        h,
        "<h2>How this was done</h2><p class=\"small\">Baseline: static table from {}; damping from {}. Split: {}. Significance: {}. Analysis time {:.2} s, hialpha {}. Data hash {}.</p></body></html>",
        esc(&d.baseline.static_source),
        esc(&d.baseline.damping_source),
        esc(SPLIT_RULE),
        esc(super::engine::SIGNIFICANCE_RULE),
        d.run_time_s,
        env!("CARGO_PKG_VERSION"),
        esc(&d.data_hash)
    );
    h
}

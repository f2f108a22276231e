//! SVG of measured against predicted hysteresis loops (coefficient against alpha) of one run.

use plotters::prelude::*;

/// Colours of the curves, in order: measured, then each model.
const COLOURS: [RGBColor; 5] = [
    RGBColor(150, 150, 150),
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// One SVG: `curves` = (name, alpha_deg, value); the first is drawn as points (measured).
pub fn loops_svg(
    run: &str,
    coefficient: &str,
    curves: &[(String, Vec<f64>, Vec<f64>)],
) -> anyhow::Result<String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (720, 480)).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (_, a, v) in curves {
            for (&x, &y) in a.iter().zip(v) {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        let py = 0.05 * (y1 - y0).max(1e-9);
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{run}: {coefficient} against alpha"),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x1.max(x0 + 1e-9), (y0 - py)..(y1 + py))
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        chart
            .configure_mesh()
            .x_desc("alpha (deg)")
            .y_desc(coefficient)
            .draw()
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        for (k, (name, a, v)) in curves.iter().enumerate() {
            let col = COLOURS[k % COLOURS.len()];
            if k == 0 {
                chart
                    .draw_series(
                        a.iter()
                            .zip(v)
                            .map(|(&x, &y)| Circle::new((x, y), 1, col.filled())),
                    )
                    .map_err(|e| anyhow::anyhow!("plot: {e}"))?
                    .label(name.clone())
                    .legend(move |(x, y)| Circle::new((x, y), 3, col.filled()));
            } else {
                chart
                    .draw_series(LineSeries::new(
                        a.iter().zip(v).map(|(&x, &y)| (x, y)),
                        col.stroke_width(2),
                    ))
                    .map_err(|e| anyhow::anyhow!("plot: {e}"))?
                    .label(name.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2))
                    });
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        root.present().map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    }
    Ok(buf)
}

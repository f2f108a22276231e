//! Writing a flight: `trajectory.csv` and SVG time histories (plotters, SVG backend), every
//! file through a temporary file in the same directory and a rename.

use super::fly::{Flight, Row};
use anyhow::Result;
use plotters::prelude::*;

/// The CSV header: the trajectory columns of then controls and engine.
pub const CSV_HEADER: &str = "t_s,airspeed_m_s,alpha_deg,beta_deg,p_deg_s,q_deg_s,r_deg_s,phi_deg,theta_deg,psi_deg,north_m,east_m,altitude_m,nz,elevator_deg,aileron_deg,rudder_deg,throttle,thrust_n,spool,fuel_flow_kg_s,mach,mass_kg,wing_separation,flags";

/// The CSV text of a flight.
pub fn csv(f: &Flight) -> String {
    let mut s = String::with_capacity(f.rows.len() * 200);
    s.push_str(CSV_HEADER);
    s.push('\n');
    let d = f64::to_degrees;
    for r in &f.rows {
        let o = &r.out;
        let c = &r.controls;
        let v = [
            o.time_s,
            o.airspeed_m_s,
            d(o.alpha_rad),
            d(o.beta_rad),
            d(o.p_rad_s),
            d(o.q_rad_s),
            d(o.r_rad_s),
            d(o.phi_rad),
            d(o.theta_rad),
            d(o.psi_rad),
            o.north_m,
            o.east_m,
            o.altitude_m,
            o.nz,
            d(c.elevator_rad),
            d(c.aileron_rad),
            d(c.rudder_rad),
            c.throttle,
            o.thrust_n,
            o.spool,
            o.fuel_flow_kg_s,
            o.mach,
            o.mass_kg,
            o.wing_separation,
        ];
        let line: Vec<String> = v.iter().map(|x| format!("{x:.6}")).collect();
        s.push_str(&line.join(","));
        s.push_str(&format!(",{}\n", o.flags.0));
    }
    s
}

/// One panel of a figure: a y label and named series over time.
#[derive(Debug)]
pub struct Panel {
    /// Axis label.
    pub y_label: String,
    /// (legend, points (t, y)).
    pub series: Vec<(String, Vec<(f64, f64)>)>,
}

const COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// An SVG figure of stacked panels sharing the time axis.
pub fn figure_svg(title: &str, panels: &[Panel]) -> Result<String> {
    let mut buf = String::new();
    let height = 80 + 260 * panels.len() as u32;
    {
        let root = SVGBackend::with_string(&mut buf, (900, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
        let root = root
            .titled(title, ("sans-serif", 22))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let areas = root.split_evenly((panels.len(), 1));
        for (area, p) in areas.iter().zip(panels) {
            let pts = p.series.iter().flat_map(|s| s.1.iter());
            let (mut t0, mut t1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for &(t, y) in pts {
                if t.is_finite() && y.is_finite() {
                    t0 = t0.min(t);
                    t1 = t1.max(t);
                    y0 = y0.min(y);
                    y1 = y1.max(y);
                }
            }
            if t0 > t1 {
                (t0, t1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
            }
            if t1 - t0 < 1e-9 {
                t1 = t0 + 1.0;
            }
            let pad = ((y1 - y0) * 0.08).max(1e-3 * y1.abs().max(1.0));
            let (y0, y1) = (y0 - pad, y1 + pad);
            let mut chart = ChartBuilder::on(area)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(t0..t1, y0..y1)
                .map_err(|e| anyhow::anyhow!("{e}"))?;
            chart
                .configure_mesh()
                .x_desc("t (s)")
                .y_desc(p.y_label.as_str())
                .label_style(("sans-serif", 14))
                .draw()
                .map_err(|e| anyhow::anyhow!("{e}"))?;
            for (k, (name, data)) in p.series.iter().enumerate() {
                let color = COLORS[k % COLORS.len()];
                chart
                    .draw_series(LineSeries::new(data.iter().copied(), color.stroke_width(2)))
                    .map_err(|e| anyhow::anyhow!("{e}"))?
                    .label(name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
            }
            if p.series.len() > 1 || !p.series.first().map(|s| s.0.is_empty()).unwrap_or(true) {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 13))
                    .position(SeriesLabelPosition::UpperRight)
                    .draw()
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
            }
        }
        root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    Ok(buf)
}

type Getter = fn(&Row) -> f64;

/// The quantities plotted, with their labels.
pub const QUANTITIES: [(&str, &str, Getter); 14] = [
    ("alpha", "alpha (deg)", |r| r.out.alpha_rad.to_degrees()),
    ("nz", "n_z", |r| r.out.nz),
    ("airspeed", "V (m/s)", |r| r.out.airspeed_m_s),
    ("altitude", "H (m)", |r| r.out.altitude_m),
    ("p", "p (deg/s)", |r| r.out.p_rad_s.to_degrees()),
    ("q", "q (deg/s)", |r| r.out.q_rad_s.to_degrees()),
    ("r", "r (deg/s)", |r| r.out.r_rad_s.to_degrees()),
    ("phi", "phi (deg)", |r| r.out.phi_rad.to_degrees()),
    ("theta", "theta (deg)", |r| r.out.theta_rad.to_degrees()),
    ("psi", "psi (deg)", |r| r.out.psi_rad.to_degrees()),
    ("beta", "beta (deg)", |r| r.out.beta_rad.to_degrees()),
    ("elevator", "elevator (deg)", |r| {
        r.controls.elevator_rad.to_degrees()
    }),
    ("rudder", "rudder (deg)", |r| {
        r.controls.rudder_rad.to_degrees()
    }),
    ("aileron", "aileron (deg)", |r| {
        r.controls.aileron_rad.to_degrees()
    }),
];

fn series(f: &Flight, g: Getter) -> Vec<(f64, f64)> {
    f.rows.iter().map(|r| (r.out.time_s, g(r))).collect()
}

/// Roll and yaw angles continued through +-180 deg (the CSV keeps them wrapped), so that a
/// rolling or spinning aircraft plots as a ramp rather than a saw-tooth.
fn unwrapped(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let mut offset = 0.0;
    let mut prev: Option<f64> = None;
    for p in pts.iter_mut() {
        let raw = p.1;
        if let Some(q) = prev {
            let d = raw - q;
            if d > 180.0 {
                offset -= 360.0;
            } else if d < -180.0 {
                offset += 360.0;
            }
        }
        prev = Some(raw);
        p.1 = raw + offset;
    }
    pts
}

fn series_of(f: &Flight, name: &str) -> Vec<(f64, f64)> {
    let s = series(f, quantity(name));
    if name == "phi" || name == "psi" {
        unwrapped(s)
    } else {
        s
    }
}

fn quantity(name: &str) -> Getter {
    QUANTITIES
        .iter()
        .find(|q| q.0 == name)
        .map(|q| q.2)
        .unwrap_or(|_| 0.0)
}

fn label(name: &str) -> String {
    QUANTITIES
        .iter()
        .find(|q| q.0 == name)
        .map(|q| q.1.to_string())
        .unwrap_or_default()
}

/// The figures of one flight: (file name, svg).
pub fn flight_figures(title: &str, f: &Flight) -> Result<Vec<(String, String)>> {
    let one = |names: &[&str]| -> Vec<Panel> {
        names
            .iter()
            .map(|n| Panel {
                y_label: label(n),
                series: vec![(String::new(), series_of(f, n))],
            })
            .collect()
    };
    let multi = |y: &str, names: &[(&str, &str)]| Panel {
        y_label: y.to_string(),
        series: names
            .iter()
            .map(|(n, l)| (l.to_string(), series_of(f, n)))
            .collect(),
    };
    let t = |s: &str| format!("{title}: {s}");
    Ok(vec![
        (
            "alpha_nz.svg".into(),
            figure_svg(
                &t("angle of attack and normal load factor"),
                &one(&["alpha", "nz"]),
            )?,
        ),
        (
            "airspeed_altitude.svg".into(),
            figure_svg(&t("airspeed and altitude"), &one(&["airspeed", "altitude"]))?,
        ),
        (
            "rates.svg".into(),
            figure_svg(
                &t("angular velocities"),
                &[multi("deg/s", &[("p", "p"), ("q", "q"), ("r", "r")])],
            )?,
        ),
        (
            "attitude.svg".into(),
            figure_svg(
                &t("attitude and sideslip"),
                &[
                    multi(
                        "deg",
                        &[
                            ("phi", "phi (roll)"),
                            ("theta", "theta (pitch)"),
                            ("psi", "psi (yaw)"),
                        ],
                    ),
                    multi("deg", &[("beta", "beta")]),
                ],
            )?,
        ),
        (
            "controls.svg".into(),
            figure_svg(
                &t("control deflections"),
                &[multi(
                    "deg",
                    &[
                        ("elevator", "elevator"),
                        ("aileron", "aileron"),
                        ("rudder", "rudder"),
                    ],
                )],
            )?,
        ),
    ])
}

/// Overlay figures of several flights: one file per quantity.
pub fn comparison_figures(title: &str, flights: &[Flight]) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for (name, lab, g) in QUANTITIES.iter().take(11) {
        let p = Panel {
            y_label: lab.to_string(),
            series: flights
                .iter()
                .map(|f| (f.name.clone(), series(f, *g)))
                .collect(),
        };
        out.push((
            format!("compare_{name}.svg"),
            figure_svg(&format!("{title}: {lab}"), &[p])?,
        ));
    }
    Ok(out)
}

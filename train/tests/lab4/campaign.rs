//! Writes a campaign of the lab as a `campaign/1` folder: campaign.toml and one CSV a run.

use super::matrix::{plans, Kind, CHORD_M};
use super::noise::{self, CL_SCALE};
use super::rng::Rng;
use super::truth::{measured, Hidden};
use std::fmt::Write as _;
use std::path::Path;

/// Writes the campaign with `hidden` into `dir` (created if missing); `seed` draws the
/// oscillation phases and the noise.
pub fn write(dir: &Path, hidden: &Hidden, seed: u64, name: &str) {
    std::fs::create_dir_all(dir.join("runs")).unwrap();
    let mut toml = String::new();
    let _ = writeln!(
        toml,
        "# lab 4: pitch rig, six-component balance, canard model"
    );
    let _ = writeln!(toml, "format = \"campaign/1\"");
    let _ = writeln!(toml, "name = \"{name}\"");
    let _ = writeln!(toml, "reference_length_m = {CHORD_M}");
    let _ = writeln!(toml, "coefficients = [\"cl\", \"cm\"]\n");
    for (i, p) in plans(seed).iter().enumerate() {
        let file = format!("runs/{}.csv", p.id);
        let kind = match p.kind {
            Kind::Static => "static",
            Kind::Oscillation => "oscillation",
            Kind::Ramp => "free",
        };
        let _ = writeln!(toml, "[[runs]]");
        let _ = writeln!(toml, "id = \"{}\"", p.id);
        let _ = writeln!(toml, "file = \"{file}\"");
        let _ = writeln!(toml, "kind = \"{kind}\"");
        let _ = writeln!(toml, "airspeed_m_s = {:.1}", p.airspeed);
        if let Some((m, a, f)) = p.nominal {
            let _ = writeln!(
                toml,
                "mean_deg = {m:.1}\namplitude_deg = {a:.1}\nfrequency_hz = {f:.2}"
            );
        }
        let _ = writeln!(toml, "[runs.conditions]");
        let _ = writeln!(toml, "config = \"{}\"\n", p.config);

        let times = p.times();
        let truth = measured(p, hidden, &times);
        let mut rng = Rng::stream(seed, &[0x4E4F_4953, i as u64]);
        let e_cm = noise::draw(&mut rng, p.kind, times.len());
        let e_cl = noise::draw(&mut rng, p.kind, times.len());
        let mut csv = String::new();
        let _ = writeln!(csv, "# lab 4 run {} ({kind}), V {} m/s", p.id, p.airspeed);
        let is_static = p.kind == Kind::Static;
        if is_static {
            let _ = writeln!(csv, "alpha_deg,cl,cm,canard_deg,q_inf_pa");
        } else {
            let _ = writeln!(csv, "t_s,alpha_deg,cl,cm,canard_deg,q_inf_pa");
        }
        let q_inf = 0.5 * 1.2 * p.airspeed * p.airspeed;
        for (j, &t) in times.iter().enumerate() {
            let (alpha, canard) = if is_static {
                (p.points[j], p.canard.base_deg)
            } else {
                (p.motion.at(t).0.to_degrees(), p.canard.at(t))
            };
            let mut row = String::new();
            if !is_static {
                let _ = write!(row, "{t:.3},");
            }
            // encoder resolution 0.01 deg; canard potentiometer 0.05 deg
            let _ = writeln!(
                row,
                "{:.2},{:.5},{:.6},{:.2},{:.1}",
                alpha,
                truth[j][1] + CL_SCALE * e_cl[j],
                truth[j][0] + e_cm[j],
                (canard * 20.0).round() / 20.0,
                q_inf
            );
            csv.push_str(&row);
        }
        std::fs::write(dir.join(&file), csv).unwrap();
    }
    std::fs::write(dir.join("campaign.toml"), toml).unwrap();
}

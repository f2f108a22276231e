//! The shipped scenarios through the tool: they fly, write the promised files and columns, and
//! the Cobra and the spin are physically plausible. Bad scenario files name the key.

use hialpha_train::simulate::{fly, output, scenario::Scenario};
use std::path::PathBuf;

fn scenario(name: &str) -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/scenarios")
        .join(name);
    Scenario::load(&p).unwrap()
}

fn flights(name: &str) -> Vec<fly::Flight> {
    let s = scenario(name);
    fly::cases(&s, None)
        .iter()
        .map(|c| fly::fly(&s, c).unwrap())
        .collect()
}

#[test]
fn cobra_rises_past_70_and_returns_under_30_within_seconds() {
    for f in flights("cobra.toml") {
        let r = &f.rows;
        let (k_peak, peak) = r
            .iter()
            .enumerate()
            .map(|(k, x)| (k, x.out.alpha_rad.to_degrees()))
            .fold((0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
        assert!(peak > 70.0, "{}: peak alpha {peak:.1}", f.name);
        let t_peak = r[k_peak].out.time_s;
        let back = r[k_peak..]
            .iter()
            .find(|x| x.out.alpha_rad.to_degrees() < 30.0)
            .expect("alpha never back under 30 deg");
        assert!(
            back.out.time_s - t_peak < 3.0,
            "{}: {:.2} s from peak to under 30 deg",
            f.name,
            back.out.time_s - t_peak
        );
        let t_start = r
            .iter()
            .find(|x| x.out.alpha_rad.to_degrees() > 30.0)
            .unwrap()
            .out
            .time_s;
        let window: Vec<_> = r
            .iter()
            .filter(|x| x.out.time_s >= t_start && x.out.time_s <= back.out.time_s)
            .collect();
        let v0 = r[0].out.airspeed_m_s;
        let v_min = window
            .iter()
            .map(|x| x.out.airspeed_m_s)
            .fold(f64::MAX, f64::min);
        assert!(
            v_min < 0.75 * v0,
            "{}: speed only fell from {v0:.0} to {v_min:.0}",
            f.name
        );
        let h0 = r[0].out.altitude_m;
        let dh = window
            .iter()
            .map(|x| (x.out.altitude_m - h0).abs())
            .fold(0.0, f64::max);
        assert!(
            dh < 100.0,
            "{}: height changed {dh:.0} m during the manoeuvre",
            f.name
        );
    }
}

#[test]
fn spin_settles_at_high_alpha_with_a_steady_yaw_rate() {
    for f in flights("spin.toml") {
        // Developed spin: the 6 s before recovery starts at 45 s.
        let w: Vec<_> = f
            .rows
            .iter()
            .filter(|x| x.out.time_s > 38.0 && x.out.time_s < 44.0)
            .collect();
        let n = w.len() as f64;
        let alpha = w.iter().map(|x| x.out.alpha_rad.to_degrees()).sum::<f64>() / n;
        let r: Vec<f64> = w.iter().map(|x| x.out.r_rad_s.to_degrees()).collect();
        let r_mean = r.iter().sum::<f64>() / n;
        let r_dev = r.iter().fold(0.0_f64, |m, v| m.max((v - r_mean).abs()));
        assert!(alpha > 60.0, "{}: spin alpha {alpha:.1}", f.name);
        assert!(
            r_mean.abs() > 40.0,
            "{}: yaw rate {r_mean:.1} deg/s",
            f.name
        );
        assert!(
            r_dev < 0.3 * r_mean.abs(),
            "{}: yaw rate not steady: mean {r_mean:.1}, max deviation {r_dev:.1}",
            f.name
        );
        // Recovered and pulled out: rotation stopped, wings level, nose on the horizon,
        // flying (not stalled) well above the ground.
        let last = f.rows.last().unwrap().out;
        assert!(
            last.r_rad_s.to_degrees().abs() < 2.0
                && last.phi_rad.to_degrees().abs() < 5.0
                && last.theta_rad.to_degrees().abs() < 5.0
                && last.alpha_rad.to_degrees() < 15.0
                && last.altitude_m > 1000.0,
            "{}: no recovery: {last:?}",
            f.name
        );
    }
}

#[test]
fn fire_pole_climbs_vertically_to_low_speed_and_recovers_nose_down() {
    for f in flights("fire_pole.toml") {
        let o = |t: f64| {
            f.rows
                .iter()
                .min_by(|a, b| {
                    (a.out.time_s - t)
                        .abs()
                        .total_cmp(&(b.out.time_s - t).abs())
                })
                .unwrap()
                .out
        };
        let v0 = f.rows[0].out.airspeed_m_s;
        // Vertical: pitch above 80 deg through the climb.
        for t in [12.0, 20.0, 28.0] {
            assert!(o(t).theta_rad.to_degrees() > 80.0, "{} t = {t}", f.name);
        }
        let v_min = f
            .rows
            .iter()
            .map(|r| r.out.airspeed_m_s)
            .fold(f64::MAX, f64::min);
        assert!(
            v_min < 0.15 * v0,
            "{}: speed only down to {v_min:.1}",
            f.name
        );
        // Nose-down recovery without pitching through -90 deg (nor below -45).
        let after: Vec<_> = f.rows.iter().filter(|r| r.out.time_s > 30.0).collect();
        let th_min = after
            .iter()
            .map(|r| r.out.theta_rad.to_degrees())
            .fold(f64::MAX, f64::min);
        assert!(th_min > -45.0, "{}: pitch down to {th_min:.1}", f.name);
        let last = f.rows.last().unwrap().out;
        assert!(
            last.theta_rad.to_degrees().abs() < 5.0
                && last.phi_rad.to_degrees().abs() < 5.0
                && last.alpha_rad.to_degrees() < 10.0
                && last.altitude_m > f.rows[0].out.altitude_m,
            "{}: not level at the end: {last:?}",
            f.name
        );
    }
}

#[test]
fn every_scenario_flies_without_nan_and_writes_its_files() {
    for name in [
        "store_release.toml",
        "stall_accident.toml",
        "fire_pole.toml",
    ] {
        let fl = flights(name);
        assert!(!fl.is_empty());
        for f in &fl {
            assert!(f.rows.len() > 10, "{name} {}", f.name);
            for r in &f.rows {
                let o = &r.out;
                assert!([o.airspeed_m_s, o.alpha_rad, o.nz, o.altitude_m, o.p_rad_s]
                    .iter()
                    .all(|v| v.is_finite()));
            }
        }
        if name == "stall_accident.toml" {
            // As in the seed's accident: the departure at 1200 m ends on the ground.
            for f in &fl {
                assert!(
                    f.notes.iter().any(|n| n.contains("ground impact")),
                    "{}: no ground impact",
                    f.name
                );
            }
        }
        if name == "store_release.toml" {
            assert_eq!(fl.len(), 10, "five cases, controlled and uncontrolled");
            // Controlled cases hold the attitude much better than uncontrolled ones.
            let worst_phi = |f: &fly::Flight| {
                f.rows
                    .iter()
                    .map(|r| r.out.phi_rad.to_degrees().abs())
                    .fold(0.0, f64::max)
            };
            for k in 0..5 {
                assert!(
                    worst_phi(&fl[k + 5]) < 0.5 * worst_phi(&fl[k]),
                    "case {}: controlled roll not smaller",
                    k + 1
                );
            }
        }
    }
    let f = &flights("cobra.toml")[0];
    let csv = output::csv(f);
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t_s, airspeed_m_s, alpha_deg, beta_deg, p_deg_s, q_deg_s, r_deg_s, phi_deg, theta_deg, psi_deg, north_m, east_m, altitude_m, nz".replace(", ", ",").as_str()));
    let dir = tempfile::tempdir().unwrap();
    let svgs = output::flight_figures("t", f).unwrap();
    for (n, svg) in &svgs {
        assert!(svg.starts_with("<svg") && svg.contains("polyline"), "{n}");
        output::write_atomic(&dir.path().join(n), svg.as_bytes()).unwrap();
    }
    assert!(dir.path().join("alpha_nz.svg").exists());
}

#[test]
fn bad_scenarios_name_the_key() {
    let base = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/scenarios/cobra.toml"),
    )
    .unwrap();
    let check = |text: &str, key: &str| {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.toml");
        std::fs::write(&p, text).unwrap();
        let e = format!("{:#}", Scenario::load(&p).unwrap_err());
        assert!(e.contains(key), "error {e:?} does not name {key}");
    };
    check(
        &base.replace("duration_s = 10.0", "duration_s = -1.0"),
        "duration_s",
    );
    check(&base.replace("step_s = 0.005", "step_s = 0.5"), "step_s");
    check(
        &base.replace("output_every = 4", "output_every = 4\nwingspan = 3"),
        "wingspan",
    );
    check(
        &base.replace(
            "elevator_deg = [0.0, 0.0, -40.0",
            "elevator_deg = [0.0, -40.0",
        ),
        "inputs.elevator_deg",
    );
    check(
        &base.replace("airspeed_m_s = 140.0", "airspeed_m_s = \"fast\""),
        "airspeed_m_s",
    );
    check(
        &base.replace("aero = \"unsteady\"", "aero = \"magic\""),
        "aero",
    );
    check(
        &base.replace("trim = \"level\"", "trim = \"level\"\nstores = [\"belly\"]"),
        "initial.stores",
    );
}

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

/// The seed's fire pole (X-31A "helicopter gun"): post-stall alpha held while the aircraft
/// turns about the vertical at tens of deg/s through more than a half turn, losing height on
/// a track far tighter than a conventional turn at that speed, then back to normal flight.
#[test]
fn fire_pole_turns_about_the_vertical_at_post_stall_alpha_and_recovers() {
    for f in flights("fire_pole.toml") {
        let deg = f64::to_degrees;
        // The turn: the window where alpha is above 50 deg after the power comes up (14 s).
        let turn: Vec<_> = f
            .rows
            .iter()
            .filter(|r| r.out.time_s > 14.0 && deg(r.out.alpha_rad) > 50.0)
            .map(|r| r.out)
            .collect();
        assert!(turn.len() > 20, "{}: no post-stall phase", f.name);
        let (t0, t1) = (turn[0].time_s, turn[turn.len() - 1].time_s);
        let span = |g: &dyn Fn(&hialpha_core::aircraft::AircraftOutputs<f64>) -> f64| {
            turn.iter()
                .map(g)
                .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)))
        };
        // Post-stall alpha held for several seconds, and contiguous (no dip below 50 deg).
        let (a_lo, a_hi) = span(&|o| deg(o.alpha_rad));
        assert!(
            t1 - t0 > 6.0,
            "{}: alpha > 50 for {:.1} s only",
            f.name,
            t1 - t0
        );
        assert!(
            a_hi < 70.0 && a_lo > 50.0,
            "{}: alpha {a_lo:.1}..{a_hi:.1}",
            f.name
        );
        let gaps = f
            .rows
            .iter()
            .filter(|r| r.out.time_s > t0 && r.out.time_s < t1)
            .all(|r| deg(r.out.alpha_rad) > 50.0);
        assert!(gaps, "{}: alpha drops out of the post-stall range", f.name);
        // Heading (unwrapped) through at least 180 deg, at a yaw rate of tens of deg/s.
        let mut dpsi = 0.0;
        for w in turn.windows(2) {
            let d = w[1].psi_rad - w[0].psi_rad;
            dpsi += (d + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
        }
        assert!(
            deg(dpsi) >= 180.0,
            "{}: heading change {:.0}",
            f.name,
            deg(dpsi)
        );
        let (_, r_hi) = span(&|o| deg(o.r_rad_s));
        assert!(r_hi > 30.0, "{}: yaw rate only {r_hi:.1} deg/s", f.name);
        // Altitude lost, slowly (no dive): the speed stays low.
        let dh = turn[0].altitude_m - turn[turn.len() - 1].altitude_m;
        assert!(dh > 200.0, "{}: altitude loss {dh:.0} m", f.name);
        let (v_lo, v_hi) = span(&|o| o.airspeed_m_s);
        assert!(v_hi < 100.0, "{}: speed up to {v_hi:.0}", f.name);
        // Tight: the track's mean distance from its centroid against the radius of a
        // conventional level turn at the mean speed and the load factor the wing could
        // give at the entry speed, V^2 / (g sqrt(n^2 - 1)) with n = 3 (generous: at these
        // speeds the wing cannot hold even 1.5 g).
        let n = turn.len() as f64;
        let (cn, ce) = (
            turn.iter().map(|o| o.north_m).sum::<f64>() / n,
            turn.iter().map(|o| o.east_m).sum::<f64>() / n,
        );
        let radius = turn
            .iter()
            .map(|o| ((o.north_m - cn).powi(2) + (o.east_m - ce).powi(2)).sqrt())
            .sum::<f64>()
            / n;
        let v_mean = 0.5 * (v_lo + v_hi);
        let conventional = v_mean * v_mean / (9.80665 * (3.0f64 * 3.0 - 1.0).sqrt());
        assert!(
            radius < 0.75 * conventional,
            "{}: radius {radius:.0} m against {conventional:.0} m",
            f.name
        );
        // Plausible loads throughout.
        for r in &f.rows {
            assert!(
                r.out.nz > -1.0 && r.out.nz < 4.0,
                "{}: nz {}",
                f.name,
                r.out.nz
            );
        }
        // Recovery: normal flight at the end (alpha under 10, wings level, speed back).
        let last = f.rows.last().unwrap().out;
        assert!(
            deg(last.alpha_rad) < 10.0
                && deg(last.phi_rad).abs() < 5.0
                && deg(last.theta_rad).abs() < 20.0
                && deg(last.r_rad_s).abs() < 2.0
                && last.airspeed_m_s > 120.0,
            "{}: not recovered: {last:?}",
            f.name
        );
    }
}

/// Without the nozzle the same inputs give a far slower turn at a lower alpha: the yaw and
/// pitch power at post-stall alpha is the thrust vector's (the seed's closing remark).
#[test]
fn fire_pole_without_thrust_vectoring_turns_far_slower() {
    let mean_yaw_rate_and_max_alpha = |tv: Option<[f64; 2]>| {
        let mut s = scenario("fire_pole.toml");
        s.thrust_vectoring_deg = tv;
        s.compare_aero = false;
        let f = fly::fly(&s, &fly::cases(&s, None)[0]).unwrap();
        let w: Vec<_> = f
            .rows
            .iter()
            .filter(|r| r.out.time_s > 15.0 && r.out.time_s < 19.0)
            .collect();
        let r = w.iter().map(|r| r.out.r_rad_s.to_degrees()).sum::<f64>() / w.len() as f64;
        let a = w
            .iter()
            .map(|r| r.out.alpha_rad.to_degrees())
            .fold(f64::MIN, f64::max);
        (r, a)
    };
    let (r_tv, a_tv) = mean_yaw_rate_and_max_alpha(scenario("fire_pole.toml").thrust_vectoring_deg);
    let (r_no, a_no) = mean_yaw_rate_and_max_alpha(None);
    assert!(
        r_no < 0.4 * r_tv && a_no < a_tv - 5.0,
        "without vectoring {r_no:.1} deg/s at alpha {a_no:.1}, with {r_tv:.1} at {a_tv:.1}"
    );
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
        hialpha_train::emit::write_atomic(&dir.path().join(n), svg.as_bytes()).unwrap();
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

/// Thrust vectoring off (the key absent, or limits of zero) flies the Cobra exactly as the
/// aircraft did before vectoring existed: every output bit for bit between the two ways of
/// saying "off", and the whole CSV (6 decimals) against the SHA-256 of the trajectory files
/// written by the build before thrust vectoring was added (commit 1fdaa21,
/// `hialpha simulate examples/scenarios/cobra.toml`).
#[test]
fn thrust_vectoring_off_flies_the_old_cobra() {
    use sha2::{Digest, Sha256};
    let absent = flights("cobra.toml");
    let mut s = scenario("cobra.toml");
    assert!(s.thrust_vectoring_deg.is_none());
    s.thrust_vectoring_deg = Some([0.0, 0.0]);
    let zero: Vec<_> = fly::cases(&s, None)
        .iter()
        .map(|c| fly::fly(&s, c).unwrap())
        .collect();
    assert_eq!(absent.len(), zero.len());
    for (a, z) in absent.iter().zip(&zero) {
        assert_eq!(a.rows.len(), z.rows.len());
        for (ra, rz) in a.rows.iter().zip(&z.rows) {
            assert!(ra.out == rz.out && ra.controls == rz.controls, "{}", a.name);
        }
    }
    let pinned = [
        (
            "quasi_steady",
            "0248a10bff43592fb09249ba8b2ff8f67159530c5ba4091d81db0174f6f70542",
        ),
        (
            "unsteady",
            "cd304cb848eadb4d61fea1974ca5737085d9debd87d9c45b6e5fb09c39c60f39",
        ),
    ];
    for (f, (name, digest)) in absent.iter().zip(pinned) {
        assert_eq!(f.name, name);
        let h = Sha256::digest(output::csv(f).as_bytes());
        let hex: String = h.iter().map(|b| format!("{b:02x}")).collect();
        assert_eq!(
            hex, digest,
            "{name}: trajectory differs from the pre-vectoring build"
        );
    }
    // And vectoring on does change it (the check above could not pass by accident).
    s.thrust_vectoring_deg = Some([15.0, 15.0]);
    let on = fly::fly(&s, &fly::cases(&s, None)[0]).unwrap();
    assert!(output::csv(&on) != output::csv(&absent[0]));
}

//! Host-side checks of the embedded model sequence (`hialpha-embedded-scenario`): its output
//! format, its checksum, and that it exercises what it claims to. The firmware-vs-host
//! comparison itself runs on QEMU in scripts/test.d/10-embedded.sh.

use hialpha_embedded_scenario::motion::{self, STEPS};
use hialpha_embedded_scenario::record::{Fnv1a, Recorder};
use hialpha_embedded_scenario::run;

fn run_to_string() -> String {
    let mut s = String::new();
    run(&mut s).expect("the sequence runs on the host");
    s
}

#[test]
fn fnv1a_matches_the_reference_test_vectors() {
    // FNV-1a 64 of "", "a", "foobar" (the test vectors published with the algorithm).
    assert_eq!(Fnv1a::default().value(), 0xcbf29ce484222325);
    for (text, want) in [
        (&b"a"[..], 0xaf63dc4c8601ec8c_u64),
        (b"foobar", 0x85944171f73967e8),
    ] {
        let mut h = Fnv1a::default();
        h.bytes(text);
        assert_eq!(h.value(), want);
    }
}

#[test]
fn a_step_line_carries_the_exact_bits() {
    let mut s = String::new();
    let mut r = Recorder::new(&mut s);
    r.step(
        "t",
        7,
        &[("a", 1.0), ("b", -0.0), ("c", f32::MIN_POSITIVE / 2.0)],
        3,
    )
    .unwrap();
    r.event("t", 8, "refused NonFiniteInput").unwrap();
    r.end_run("t").unwrap();
    let (lines, sum) = r.finish().unwrap();
    assert_eq!(lines, 2);
    let mut want = Fnv1a::default();
    for w in [7u32, 0x3f80_0000, 0x8000_0000, 0x0040_0000, 3, 8] {
        want.word(w);
    }
    want.bytes(b"refused NonFiniteInput");
    assert_eq!(sum, want.value());
    let got: Vec<&str> = s.lines().collect();
    assert_eq!(
        got,
        [
            "t 7 a=3f800000 b=80000000 c=00400000 flags=3",
            "t 8 event refused NonFiniteInput",
            &format!("sum t lines=2 fnv={:016x}", want.value()),
            &format!("total lines=2 fnv={:016x}", want.value()),
        ]
    );
}

#[test]
fn the_sequence_is_deterministic_and_its_checksum_matches_its_lines() {
    let a = run_to_string();
    let b = run_to_string();
    assert_eq!(a, b);
    let mut summary_sum = None;
    let mut n = 0u32;
    for line in a.lines() {
        if let Some(rest) = line.strip_prefix("total lines=") {
            let (count, fnv) = rest.split_once(" fnv=").expect("total line format");
            assert_eq!(count.parse::<u32>().unwrap(), n);
            summary_sum = Some(u64::from_str_radix(fnv, 16).unwrap());
        } else if !line.starts_with("sum ") {
            n += 1;
        }
    }
    let mut s = String::new();
    let summary = run(&mut s).unwrap();
    assert_eq!(Some(summary.checksum), summary_sum);
    assert_eq!(summary.lines, n);
}

#[test]
fn every_run_has_a_line_for_every_step_in_order() {
    let out = run_to_string();
    let sums: Vec<&str> = out.lines().filter(|l| l.starts_with("sum ")).collect();
    assert!(sums.len() >= 3, "{sums:?}");
    for sum in sums {
        let tag = sum.split(' ').nth(1).unwrap();
        let steps: Vec<u32> = out
            .lines()
            .filter(|l| l.starts_with(&format!("{tag} ")) && !l.contains(" event "))
            .map(|l| l.split(' ').nth(1).unwrap().parse().unwrap())
            .collect();
        assert!(
            steps.len() as u32 >= STEPS,
            "run {tag}: {} lines",
            steps.len()
        );
        assert!(
            steps.iter().enumerate().all(|(i, &s)| s == i as u32),
            "run {tag}"
        );
    }
}

#[test]
fn the_motion_reaches_past_the_tables_and_below_the_minimum_airspeed() {
    let samples: Vec<_> = (0..STEPS).map(motion::sample).collect();
    let max_alpha = samples.iter().map(|s| s.alpha_rad).fold(f32::MIN, f32::max);
    let min_alpha = samples.iter().map(|s| s.alpha_rad).fold(f32::MAX, f32::min);
    assert!(max_alpha > 30f32.to_radians(), "max alpha {max_alpha}");
    assert!(min_alpha < 0.0, "min alpha {min_alpha}");
    let low = samples
        .iter()
        .filter(|s| (s.airspeed_m_s as f64) < hialpha_core::flow::MIN_AIRSPEED_M_S)
        .count();
    assert_eq!(low as u32, motion::LOW_SPEED_STEPS);
    // alpha_dot is the analytic derivative of alpha: compare with a central difference.
    for i in 1..200 {
        let (a, b) = (motion::sample(i - 1), motion::sample(i + 1));
        let fd = (b.alpha_rad - a.alpha_rad) / (2.0 * motion::DT_S);
        let s = motion::sample(i);
        assert!(
            (fd - s.alpha_dot_rad_s).abs() < 2e-3,
            "step {i}: {fd} vs {}",
            s.alpha_dot_rad_s
        );
    }
}

#[test]
fn foundations_flag_the_clamped_lookups_and_the_low_airspeed() {
    let out = run_to_string();
    let flags = |l: &str| u32::from_str_radix(l.rsplit("flags=").next().unwrap(), 16).unwrap();
    let fnd: Vec<&str> = out.lines().filter(|l| l.starts_with("fnd ")).collect();
    let clamped = hialpha_core::Flags::TABLE_CLAMPED.0;
    let low = hialpha_core::Flags::LOW_AIRSPEED.0;
    assert!(fnd.iter().any(|l| flags(l) & clamped != 0));
    assert!(fnd.iter().any(|l| flags(l) & clamped == 0));
    let n_low = fnd.iter().filter(|l| flags(l) & low != 0).count();
    assert_eq!(n_low as u32, motion::LOW_SPEED_STEPS);
}

//! The data screening on the measured campaigns in ../shared/data (read in place, or copied
//! into a temporary folder to plant faults; never into the project).
//!
//! What the data can show: the OSU S809 records are single unaveraged cycles sampled at about
//! 1.2 c/V, where a flow event in deep stall fills one sample, so no lone sample can be called
//! a spike there, and each test point was flown once, so no offset can be told; the screening
//! must find nothing. The Glasgow AHAVAW records are 10-cycle averages; its README names five
//! 550 Hz records (13772, 13832, 13882, 13892, 13952) whose cl carries a sample-to-sample
//! oscillation no aerodynamic cycle explains, and says several 550 Hz records at 7.4-12.5 Hz
//! show it: those must be flagged `noise`, and a `noise` flag anywhere else would be a false
//! alarm unless its record is sampled as fast (the 4.08 Hz cycles, 128 samples each, are).

use hialpha_train::campaign::{read_campaign, write_campaign, Campaign};
use hialpha_train::faults::{screen, FaultKind, Handling};
use std::path::PathBuf;

fn shared_dir(name: &str) -> PathBuf {
    std::env::var_os("HIALPHA_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"))
        .join("data")
        .join(name)
}

fn measured(name: &str) -> Campaign {
    let dir = shared_dir(name);
    read_campaign(&dir).unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
}

fn sample_rate_hz(c: &Campaign, id: &str) -> f64 {
    let r = c.runs.iter().find(|r| r.id == id).expect("run");
    let t = r.data.t_s.as_ref().expect("t_s");
    (t.len() - 1) as f64 / (t[t.len() - 1] - t[0])
}

#[test]
fn osu_s809_has_no_fault() {
    let c = measured("osu-s809");
    for col in &c.coefficients {
        let s = screen(&c, std::slice::from_ref(col), Handling::Weights);
        let found: Vec<String> = s
            .faults
            .iter()
            .map(|f| format!("{} {} {}", f.run, f.kind.as_str(), f.where_))
            .collect();
        assert!(found.is_empty(), "{col}: {found:#?}");
    }
}

#[test]
fn ahavaw_flags_the_noisy_records_of_its_readme() {
    let c = measured("gu-ahavaw");
    let s = screen(&c, &["cl".to_string()], Handling::Weights);
    for f in &s.faults {
        println!("{} {} {} | {}", f.run, f.kind.as_str(), f.where_, f.action);
    }
    let noisy: Vec<&str> = s
        .faults
        .iter()
        .filter(|f| f.kind == FaultKind::Noise)
        .map(|f| f.run.as_str())
        .collect();
    for run in ["13772", "13832", "13882", "13892", "13952"] {
        assert!(
            noisy.iter().any(|id| id.ends_with(run)),
            "{run} not flagged: {noisy:?}"
        );
    }
    for id in &noisy {
        assert!(
            sample_rate_hz(&c, id) > 500.0,
            "{id} flagged noisy but sampled at {:.0} Hz",
            sample_rate_hz(&c, id)
        );
    }
    // nothing of a kind the campaign cannot carry: every record is its own, one per run,
    // without gaps or clipping, and each a single cycle (no drift can show)
    for f in &s.faults {
        assert!(
            matches!(
                f.kind,
                FaultKind::Noise | FaultKind::Spike | FaultKind::Offset
            ),
            "{} {:?}",
            f.run,
            f.kind
        );
    }
    // No offset: each test point was flown once per frequency, and the slowest cycle of a
    // motion, with nothing slower to compare it with, is not judged (the 10 +- 4 deg cycle at
    // 0.233 Hz, k 0.01, reads cl 0.08 below the other frequencies and 0.11 below every clean
    // static polar between 6 and 8 deg: a real anomaly of the data that the screening, by its
    // rule, cannot call an offset).
    assert!(
        s.faults.iter().all(|f| f.kind != FaultKind::Offset),
        "an offset on measured data"
    );
    let spikes = s
        .faults
        .iter()
        .filter(|f| f.kind == FaultKind::Spike)
        .count();
    let samples: usize = c.runs.iter().map(|r| r.data.len()).sum();
    println!("spikes {spikes} in {samples} samples");
}

/// Faults planted in a copy of AHAVAW: each listed with its run and kind, nothing else added.
#[test]
fn ahavaw_copy_with_planted_faults() {
    let c = measured("gu-ahavaw");
    let clean = screen(&c, &["cl".to_string()], Handling::Weights);
    let mut bad = c.clone();
    let pos = |id_end: &str| {
        bad.runs
            .iter()
            .position(|r| r.id.ends_with(id_end))
            .expect("run")
    };
    // a spike in a 2.33 Hz cycle (sampled at 298 Hz, 0.25 c/V), a clipped top, a gap, a run
    // listed twice, and a zero offset of 0.15 on a 10 +- 4 deg cycle: the lower half of its
    // swing, 6-8 deg, is attached, and the clean runs of that motion depart from what their
    // neighbours in k say by 0.02 rms there (0.043 next to the 0.233 Hz cycle, which reads
    // 0.1 low), so 6 x 0.02 is what this data can tell; on 10 +- 8 deg the runs spread by 0.14
    // and an offset of that size cannot be told from the dynamics
    let spiked = pos("_2.33_11871");
    let clipped = pos("_1.165_12401");
    let gapped = pos("_0.582_12171");
    let offset = pos("_1.747_11811");
    let twin = pos("_0.582_12281");
    let planted = [
        (bad.runs[spiked].id.clone(), FaultKind::Spike),
        (bad.runs[clipped].id.clone(), FaultKind::Clipping),
        (bad.runs[gapped].id.clone(), FaultKind::Gap),
        (
            format!("{}_copy", bad.runs[twin].id),
            FaultKind::DuplicateRun,
        ),
        (bad.runs[offset].id.clone(), FaultKind::Offset),
    ];
    bad.runs[spiked]
        .data
        .coefficients
        .get_mut("cl")
        .expect("cl")[60] += 0.5;
    {
        let y = bad.runs[clipped]
            .data
            .coefficients
            .get_mut("cl")
            .expect("cl");
        let top = y.iter().copied().fold(f64::NEG_INFINITY, f64::max) - 0.15;
        y.iter_mut().for_each(|v| *v = v.min(top));
    }
    {
        let d = &mut bad.runs[gapped].data;
        let keep = |v: &mut Vec<f64>| {
            let w: Vec<f64> = v
                .iter()
                .enumerate()
                .filter(|(i, _)| !(40..52).contains(i))
                .map(|(_, x)| *x)
                .collect();
            *v = w;
        };
        if let Some(t) = d.t_s.as_mut() {
            keep(t);
        }
        keep(&mut d.alpha_deg);
        keep(&mut d.q_deg_s);
        keep(&mut d.airspeed_m_s);
        d.coefficients.values_mut().for_each(keep);
        d.extra.values_mut().for_each(keep);
    }
    bad.runs[offset]
        .data
        .coefficients
        .get_mut("cl")
        .expect("cl")
        .iter_mut()
        .for_each(|v| *v += 0.15);
    let mut copy = bad.runs[twin].clone();
    copy.id = format!("{}_copy", copy.id);
    copy.file = PathBuf::from(format!("runs/{}.csv", copy.id));
    bad.runs.push(copy);
    // through the files, as a user's copy would be read
    let tmp = tempfile::tempdir().expect("tmp");
    let dir = tmp.path().join("ahavaw-faults");
    write_campaign(&bad, &dir).expect("write");
    let back = read_campaign(&dir).expect("read back");
    let s = screen(&back, &["cl".to_string()], Handling::Weights);
    let listed: Vec<(String, FaultKind)> =
        s.faults.iter().map(|f| (f.run.clone(), f.kind)).collect();
    let known: Vec<(String, FaultKind)> = clean
        .faults
        .iter()
        .map(|f| (f.run.clone(), f.kind))
        .collect();
    for p in &planted {
        assert!(listed.contains(p), "{p:?} not listed: {listed:#?}");
    }
    for l in &listed {
        assert!(
            planted.contains(l) || known.contains(l),
            "{l:?} is neither planted nor in the clean campaign's list"
        );
    }
}

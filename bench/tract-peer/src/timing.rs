//! Side-by-side timing: every engine runs one round in turn, round after round, so that
//! frequency changes and other load affect all of them alike; the figure is the median over
//! rounds of the mean ns per evaluation within a round.

use std::time::{Duration, Instant};

/// Rounds per engine.
const ROUNDS: usize = 21;
/// Target duration of one round.
const ROUND: Duration = Duration::from_millis(40);

/// The figures of one engine.
#[derive(Debug)]
pub struct Figure {
    pub name: &'static str,
    pub median_ns: f64,
    pub min_ns: f64,
    pub max_ns: f64,
    pub rounds: usize,
}

/// Evaluations of `f` that take about [`ROUND`] (after a warm-up of the same length).
fn calibrate(f: &mut dyn FnMut()) -> u64 {
    let mut n = 1u64;
    loop {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        let el = t.elapsed();
        if el >= ROUND / 4 || n >= 1 << 30 {
            let per = el.as_secs_f64() / n as f64;
            return ((ROUND.as_secs_f64() / per) as u64).max(1);
        }
        n *= 2;
    }
}

/// Times each named closure (one evaluation per call), interleaved round by round.
pub fn interleaved(engines: &mut [(&'static str, &mut dyn FnMut())]) -> Vec<Figure> {
    let counts: Vec<u64> = engines.iter_mut().map(|(_, f)| calibrate(*f)).collect();
    let mut per_eval: Vec<Vec<f64>> = vec![Vec::with_capacity(ROUNDS); engines.len()];
    for _ in 0..ROUNDS {
        for ((_, f), (&n, out)) in engines
            .iter_mut()
            .zip(counts.iter().zip(per_eval.iter_mut()))
        {
            let t = Instant::now();
            for _ in 0..n {
                f();
            }
            out.push(t.elapsed().as_nanos() as f64 / n as f64);
        }
    }
    engines
        .iter()
        .zip(per_eval)
        .map(|((name, _), mut v)| {
            v.sort_by(f64::total_cmp);
            Figure {
                name,
                median_ns: v[v.len() / 2],
                min_ns: v[0],
                max_ns: v[v.len() - 1],
                rounds: v.len(),
            }
        })
        .collect()
}

//! Documented synthetic data sets for tests and benchmarks (the Python peer reads the same
//! set from a CSV the benchmark writes, so both fit identical numbers).

use super::ff::TrainingSet;
use super::rng::SplitMix64;

/// The smooth test function of three features (alpha_rad, alpha_dot_hat, q_hat) used by the
/// benchmark: a pitch-break-like curve in alpha plus rate terms whose weight depends on alpha.
/// f(a, d, q) = 0.8 sin(2.2 a) - 0.35 tanh(4 (a - 0.45)) + (0.6 - 0.8 a^2) d
///              - (1.2 + 0.5 cos(3 a)) q
pub fn bench_function(x: &[f64]) -> f64 {
    use hialpha_core::real::Real;
    let (a, d, q) = (x[0], x[1], x[2]);
    0.8 * Real::sin(2.2 * a) - 0.35 * Real::tanh(4.0 * (a - 0.45)) + (0.6 - 0.8 * a * a) * d
        - (1.2 + 0.5 * Real::cos(3.0 * a)) * q
}

/// `n` samples of [`bench_function`] with inputs uniform in alpha_rad in [-0.2, 1.0],
/// alpha_dot_hat in [-0.05, 0.05] * 10 and q_hat likewise (rates scaled x10 so that they
/// matter), plus Gaussian noise of standard deviation `noise_std`, all from `seed`.
/// One group named "all".
pub fn bench_set(n: usize, noise_std: f64, seed: u64) -> TrainingSet {
    let mut rng = SplitMix64::new(seed);
    let mut set = TrainingSet::new(3, vec!["all".to_string()]);
    for _ in 0..n {
        let x = [
            rng.uniform(-0.2, 1.0),
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
        ];
        let y = bench_function(&x) + noise_std * rng.normal();
        set.push(&x, y, 0).expect("finite synthetic sample");
    }
    set
}

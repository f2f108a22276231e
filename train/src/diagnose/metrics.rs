//! Error measures of a simulated run against the measured one, and residual whiteness.

/// Error of one run.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct RunError {
    /// Root mean square error.
    pub rmse: f64,
    /// RMSE divided by the standard deviation of the measured coefficient in the run.
    pub nrmse: f64,
    /// Theil's inequality coefficient U = |y - s| / (|y| + |s|), 0 = perfect, 1 = useless.
    pub theil_u: f64,
}

/// Errors of `sim` against `meas`.
pub fn run_error(meas: &[f64], sim: &[f64]) -> RunError {
    let n = meas.len().max(1) as f64;
    let se: f64 = meas.iter().zip(sim).map(|(a, b)| (a - b) * (a - b)).sum();
    let rmse = (se / n).sqrt();
    let mean = meas.iter().sum::<f64>() / n;
    let sd = (meas.iter().map(|a| (a - mean) * (a - mean)).sum::<f64>() / n).sqrt();
    let ny = (meas.iter().map(|a| a * a).sum::<f64>() / n).sqrt();
    let ns = (sim.iter().map(|a| a * a).sum::<f64>() / n).sqrt();
    RunError {
        rmse,
        nrmse: if sd > 0.0 { rmse / sd } else { f64::NAN },
        theil_u: if ny + ns > 0.0 { rmse / (ny + ns) } else { 0.0 },
    }
}

/// Autocorrelation of `r` at lags 1..=max_lag (mean removed).
pub fn autocorrelation(r: &[f64], max_lag: usize) -> Vec<f64> {
    let n = r.len();
    let mean = r.iter().sum::<f64>() / n.max(1) as f64;
    let c0: f64 = r.iter().map(|v| (v - mean) * (v - mean)).sum();
    (1..=max_lag)
        .map(|l| {
            if l >= n || c0 <= 0.0 {
                return 0.0;
            }
            (0..n - l)
                .map(|i| (r[i] - mean) * (r[i + l] - mean))
                .sum::<f64>()
                / c0
        })
        .collect()
}

/// Whiteness of a set of residual series: the fraction of autocorrelations at lags 1..=20
/// outside the 95 % band +-1.96/sqrt(n) of white noise, and the mean lag-1 autocorrelation.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct Whiteness {
    /// Fraction of lags outside the band (about 0.05 for white residuals).
    pub fraction_outside: f64,
    /// Mean lag-1 autocorrelation over runs.
    pub lag1: f64,
}

/// Whiteness over several residual series (each at least 30 samples long).
pub fn whiteness(series: &[&[f64]]) -> Whiteness {
    let (mut out, mut total, mut l1, mut nl1) = (0usize, 0usize, 0.0, 0usize);
    for r in series {
        if r.len() < 30 {
            continue;
        }
        let lags = 20.min(r.len() / 3);
        let ac = autocorrelation(r, lags);
        let band = 1.96 / (r.len() as f64).sqrt();
        out += ac.iter().filter(|v| v.abs() > band).count();
        total += ac.len();
        l1 += ac[0];
        nl1 += 1;
    }
    Whiteness {
        fraction_outside: if total > 0 {
            out as f64 / total as f64
        } else {
            0.0
        },
        lag1: if nl1 > 0 { l1 / nl1 as f64 } else { 0.0 },
    }
}

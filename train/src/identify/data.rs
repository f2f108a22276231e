//! Runs prepared for fitting: SI units, the secant alpha rate a simulator's step sees, reduced
//! rates, and the measured coefficients.

use crate::campaign::{Campaign, Run, RunKind};

use super::grid::D2R;

/// One dynamic run, ready for simulation.
#[derive(Debug, Clone)]
pub struct Series {
    /// Index of the run in the campaign.
    pub run: usize,
    /// Run id.
    pub id: String,
    /// Time (s).
    pub t_s: Vec<f64>,
    /// alpha (rad).
    pub alpha_rad: Vec<f64>,
    /// Secant alpha rate (rad/s) over the step ending at each sample (what `AeroModel::step`
    /// uses); 0 at the first sample, as `AeroModel::reset` starts from rest.
    pub alpha_dot_rad_s: Vec<f64>,
    /// Pitch rate (rad/s), from the campaign (measured or derived).
    pub q_rad_s: Vec<f64>,
    /// Airspeed (m/s).
    pub airspeed_m_s: Vec<f64>,
    /// Measured coefficients, in the order asked for.
    pub y: Vec<Vec<f64>>,
}

impl Series {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.alpha_rad.len()
    }
    /// True without samples.
    pub fn is_empty(&self) -> bool {
        self.alpha_rad.is_empty()
    }
}

/// The series of a run with a time column (sweeps, oscillations, free runs).
pub fn series(c: &Campaign, index: usize, coefficients: &[String]) -> Option<Series> {
    let r: &Run = &c.runs[index];
    let t = r.data.t_s.as_ref()?;
    if r.kind == RunKind::Static || t.len() < 2 {
        return None;
    }
    let alpha: Vec<f64> = r.data.alpha_deg.iter().map(|a| a * D2R).collect();
    let mut ad = vec![0.0; alpha.len()];
    for k in 1..alpha.len() {
        ad[k] = (alpha[k] - alpha[k - 1]) / (t[k] - t[k - 1]);
    }
    Some(Series {
        run: index,
        id: r.id.clone(),
        t_s: t.clone(),
        alpha_rad: alpha,
        alpha_dot_rad_s: ad,
        q_rad_s: r.data.q_deg_s.iter().map(|q| q * D2R).collect(),
        airspeed_m_s: r.data.airspeed_m_s.clone(),
        y: coefficients
            .iter()
            .map(|k| r.data.coefficients.get(k).cloned().unwrap_or_default())
            .collect(),
    })
}

/// Root-mean-square of a - b.
pub fn rmse(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    if n == 0 {
        return f64::NAN;
    }
    (a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / n as f64).sqrt()
}

//! An identified model in table form (what model.rs holds) and its predictions, computed by the
//! core's own `CoefficientModel::step`, so the tool's predictions and the compiled model.rs
//! agree to the bit for the same tables.

use super::data::Series;
use super::grid::Grid;
use hialpha_core::model::{CoefficientModel, Dynamics};
use hialpha_core::quasi_steady::QuasiSteadyParams;
use hialpha_core::separation_lag::SeparationLagParams;
use hialpha_core::table::Table1;
use hialpha_core::FlowSample;

/// Tables of one coefficient (functions of alpha on the grid).
#[derive(Debug, Clone, PartialEq)]
pub struct CoefficientTables {
    /// Coefficient name (`cl`, `cd`, `cm`).
    pub name: String,
    /// Static coefficient C_st(alpha).
    pub c_static: Vec<f64>,
    /// Pitch-rate derivative dC/dq_hat.
    pub c_q: Vec<f64>,
    /// Alpha-rate derivative dC/dalphadot_hat (quasi-steady model only).
    pub c_alpha_dot: Vec<f64>,
    /// dC/dx at frozen alpha (separation-lag model only).
    pub c_delta: Vec<f64>,
}

/// The shared separation-lag part.
#[derive(Debug, Clone, PartialEq)]
pub struct LagTables {
    /// x0(alpha) = 1 / (1 + exp((alpha - alpha_star)/width)) sampled on the grid.
    pub x0: Vec<f64>,
    /// tau1 (c/V).
    pub tau1: f64,
    /// tau2 (c/V).
    pub tau2: f64,
    /// alpha_star (rad).
    pub alpha_star_rad: f64,
    /// width (rad).
    pub width_rad: f64,
}

/// Which dynamics the tables drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// C = C_st + C_q q_hat + C_adot adot_hat.
    QuasiSteady,
    /// Goman-Khrabrov.
    SeparationLag,
}

/// A model of one kind for one or more coefficients, on one grid.
#[derive(Debug, Clone, PartialEq)]
pub struct TableModel {
    /// Dynamics.
    pub form: Form,
    /// The alpha grid (rad).
    pub grid: Grid,
    /// Reference length c (m).
    pub reference_length_m: f64,
    /// One entry per coefficient.
    pub coefficients: Vec<CoefficientTables>,
    /// The separation-lag part (SeparationLag form; for QuasiSteady, the separation point
    /// reported as x_sep when known).
    pub lag: Option<LagTables>,
}

/// x0 sampled on the grid for alpha_star, width (rad).
pub fn sigmoid_table(grid: &Grid, alpha_star_rad: f64, width_rad: f64) -> Vec<f64> {
    grid.nodes
        .iter()
        .map(|a| 1.0 / (1.0 + libm::exp((a - alpha_star_rad) / width_rad)))
        .collect()
}

impl TableModel {
    /// The core model of coefficient `j`, borrowing the tables.
    pub fn core_model(&self, j: usize) -> anyhow::Result<CoefficientModel<'_, f64>> {
        let g = &self.grid.nodes;
        let c = &self.coefficients[j];
        let name = &c.name;
        fn t<'b>(g: &'b [f64], y: &'b [f64], name: &str) -> anyhow::Result<Table1<'b, f64>> {
            Table1::new(g, y).map_err(|e| anyhow::anyhow!("invalid table for {name}: {e:?}"))
        }
        Ok(match self.form {
            Form::QuasiSteady => {
                let m = CoefficientModel::new(Dynamics::QuasiSteady(QuasiSteadyParams {
                    c_static: t(g, &c.c_static, name)?,
                    c_q: t(g, &c.c_q, name)?,
                    c_alpha_dot: t(g, &c.c_alpha_dot, name)?,
                }));
                match &self.lag {
                    Some(l) => m.with_x_sep_table(t(g, &l.x0, name)?),
                    None => m,
                }
            }
            Form::SeparationLag => {
                let l = self.lag.as_ref().ok_or_else(|| {
                    anyhow::anyhow!("separation-lag model without its lag tables")
                })?;
                CoefficientModel::new(Dynamics::SeparationLag(SeparationLagParams {
                    x0: t(g, &l.x0, name)?,
                    c_static: t(g, &c.c_static, name)?,
                    c_delta: t(g, &c.c_delta, name)?,
                    c_q: t(g, &c.c_q, name)?,
                    tau1: l.tau1,
                    tau2: l.tau2,
                }))
            }
        })
    }

    /// Simulates coefficient `j` over a run: steady state at the first sample (alpha rate 0, as
    /// `AeroModel::reset`), then one core step a sample with the secant alpha rate.
    pub fn predict(&self, j: usize, s: &Series) -> anyhow::Result<Vec<f64>> {
        let m = self.core_model(j)?;
        predict_with(&m, s, self.reference_length_m)
    }

    /// Index of coefficient `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.coefficients.iter().position(|c| c.name == name)
    }
}

/// The sample a simulator's step sees at k (as `AeroInput::sample` builds it).
pub fn sample(s: &Series, k: usize) -> FlowSample<f64> {
    FlowSample {
        alpha_rad: s.alpha_rad[k],
        alpha_dot_rad_s: s.alpha_dot_rad_s[k],
        q_rad_s: s.q_rad_s[k],
        airspeed_m_s: s.airspeed_m_s[k],
        controls_rad: [0.0; 4],
    }
}

/// Simulates a core model over a run.
pub fn predict_with(
    m: &CoefficientModel<'_, f64>,
    s: &Series,
    c_m: f64,
) -> anyhow::Result<Vec<f64>> {
    let mut out = Vec::with_capacity(s.len());
    let mut st = m
        .initial_state(&sample(s, 0), c_m)
        .map_err(|e| anyhow::anyhow!("run {}: initial state: {e:?}", s.id))?;
    out.push(st.output().value);
    for k in 1..s.len() {
        let dt = s.t_s[k] - s.t_s[k - 1];
        let o = m
            .step(&mut st, &sample(s, k), c_m, dt)
            .map_err(|e| anyhow::anyhow!("run {} sample {k}: step: {e:?}", s.id))?;
        out.push(o.value);
    }
    Ok(out)
}

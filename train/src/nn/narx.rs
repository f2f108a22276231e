//! Recurrent (NARX) network training: open loop (teacher forcing) then closed loop.
//!
//! Model, at a fixed sample period T (`NarxSpec::sample_period_s`), sample index k:
//! ```text
//! r(k) = [u(k), u(k-1), ..., u(k-nu+1), y(k-1), ..., y(k-ny)]     (regressor, raw units)
//! y(k) = MLP(r(k))                                                 (see super::mlp)
//! ```
//! u(k) is the feature vector (n_f values, the core's convention `[alpha_rad,
//! alpha_dot_hat, q_hat, controls_rad...]`), nu = `input_taps` >= 1, ny = `output_taps` >= 1.
//! The first w = max(nu - 1, ny) samples of a run are the warm-up: their outputs are the
//! measured ones (given as initial conditions), predictions start at k = w.
//!
//! Open loop: y(k-j) in r(k) are the measured outputs (a static regression, trained like
//! the feed-forward network). Closed loop: they are the network's own previous outputs, as a
//! simulator runs it. The closed-loop Jacobian is exact, by real-time recurrent learning
//! (forward sensitivities, Williams & Zipser 1989):
//! S(k) = dy(k)/dtheta = df/dtheta|r(k) + sum_j df/dy(k-j) S(k-j), S = 0 in the warm-up.

use serde::{Deserialize, Serialize};

use super::accumulate::ChunkAcc;
use super::ff::{self, TrainingSet};
use super::lm::{self, EpochRecord, LmConfig, LmProblem, TrainingReport};
use super::mlp::{self, MlpWeights, ThetaView};
use super::NnError;

/// The NARX structure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NarxSpec {
    /// Features per sample n_f.
    pub n_features: usize,
    /// Taps of the feature delay line nu (1 = current sample only).
    pub input_taps: usize,
    /// Taps of the fed-back output delay line ny (>= 1).
    pub output_taps: usize,
    /// Sample period T (s) at which the sequences are sampled and the core steps the net.
    pub sample_period_s: f64,
}

impl NarxSpec {
    /// Number of network inputs: n_f nu + ny.
    pub fn n_regressors(&self) -> usize {
        self.n_features * self.input_taps + self.output_taps
    }
    /// Warm-up length w = max(nu - 1, ny).
    pub fn warmup(&self) -> usize {
        (self.input_taps - 1).max(self.output_taps)
    }
    fn validate(&self) -> Result<(), NnError> {
        if self.n_features == 0 || self.input_taps == 0 || self.output_taps == 0 {
            return Err(NnError::BadConfig(
                "NARX needs n_features, input_taps and output_taps >= 1".into(),
            ));
        }
        if !(self.sample_period_s > 0.0 && self.sample_period_s.is_finite()) {
            return Err(NnError::BadConfig(format!(
                "NARX sample period {} s must be positive",
                self.sample_period_s
            )));
        }
        Ok(())
    }
    /// Regressor r(k) into `r`, with `y` the output history to use (measured or own).
    fn regressor(&self, inputs: &[f64], y: &[f64], k: usize, r: &mut [f64]) {
        let nf = self.n_features;
        for j in 0..self.input_taps {
            r[j * nf..(j + 1) * nf].copy_from_slice(&inputs[(k - j) * nf..(k - j + 1) * nf]);
        }
        let base = nf * self.input_taps;
        for j in 1..=self.output_taps {
            r[base + j - 1] = y[k - j];
        }
    }
}

/// One run resampled at the NARX sample period.
#[derive(Debug, Clone, PartialEq)]
pub struct Sequence {
    /// Run name (for error messages and reports).
    pub name: String,
    /// Features, row-major, `n_features` per sample.
    pub inputs: Vec<f64>,
    /// Measured outputs, one per sample.
    pub outputs: Vec<f64>,
    /// Experiment group (index into the group names).
    pub group: usize,
}

impl Sequence {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.outputs.len()
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.outputs.is_empty()
    }
}

/// Settings of NARX training.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NarxConfig {
    /// Structure.
    pub spec: NarxSpec,
    /// LM-BR settings of the open-loop phase (hidden units, seed, regularization, ...).
    pub lm: LmConfig,
    /// Maximum epochs of the closed-loop phase (0: open loop only).
    pub closed_loop_epochs: usize,
}

/// A trained NARX network.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainedNarx {
    /// Structure.
    pub spec: NarxSpec,
    /// The network on the regressor (inputs in the regressor order of the module doc).
    pub weights: MlpWeights,
    /// Open-loop (teacher-forcing) phase.
    pub open_loop: TrainingReport,
    /// Closed-loop phase, when run.
    pub closed_loop: Option<TrainingReport>,
}

impl TrainedNarx {
    /// Closed-loop simulation of a run: `inputs` row-major (n_f per sample);
    /// `initial_outputs` the measured outputs of the warm-up (at least w values; extra
    /// values are ignored). Returns one output per sample (warm-up: the given values).
    /// Uses the core's formula and tanh.
    pub fn simulate(&self, inputs: &[f64], initial_outputs: &[f64]) -> Result<Vec<f64>, NnError> {
        let spec = &self.spec;
        let nf = spec.n_features;
        if inputs.len() % nf != 0 {
            return Err(NnError::Dimension(format!(
                "{} input values are not a multiple of {nf} features",
                inputs.len()
            )));
        }
        let n = inputs.len() / nf;
        let w = spec.warmup();
        if initial_outputs.len() < w.min(n) {
            return Err(NnError::Dimension(format!(
                "{} initial outputs given, the warm-up needs {w}",
                initial_outputs.len()
            )));
        }
        let mut y = vec![0.0; n];
        y[..w.min(n)].copy_from_slice(&initial_outputs[..w.min(n)]);
        let mut r = vec![0.0; spec.n_regressors()];
        for k in w..n {
            spec.regressor(inputs, &y, k, &mut r);
            y[k] = self.weights.predict(&r);
        }
        Ok(y)
    }

    /// One-step-ahead (open-loop) predictions from measured outputs; warm-up samples copy
    /// the measured value.
    pub fn predict_open_loop(&self, seq: &Sequence) -> Vec<f64> {
        let spec = &self.spec;
        let w = spec.warmup();
        let mut r = vec![0.0; spec.n_regressors()];
        (0..seq.len())
            .map(|k| {
                if k < w {
                    seq.outputs[k]
                } else {
                    spec.regressor(&seq.inputs, &seq.outputs, k, &mut r);
                    self.weights.predict(&r)
                }
            })
            .collect()
    }

    /// Closed-loop RMSE over the predicted (non-warm-up) samples of the runs.
    pub fn rmse_closed_loop(&self, runs: &[Sequence]) -> Result<f64, NnError> {
        let w = self.spec.warmup();
        let (mut s, mut c) = (0.0, 0usize);
        for run in runs {
            let y = self.simulate(&run.inputs, &run.outputs)?;
            for (yk, ok) in y.iter().zip(&run.outputs).skip(w) {
                let e = yk - ok;
                s += e * e;
                c += 1;
            }
        }
        Ok((s / c.max(1) as f64).sqrt())
    }
}

fn validate_runs(runs: &[Sequence], spec: &NarxSpec, n_groups: usize) -> Result<(), NnError> {
    if runs.is_empty() {
        return Err(NnError::EmptyData("no sequences".into()));
    }
    let w = spec.warmup();
    for run in runs {
        let nf = spec.n_features;
        if run.inputs.len() != nf * run.len() {
            return Err(NnError::Dimension(format!(
                "sequence {}: {} input values for {} samples of {nf} features",
                run.name,
                run.inputs.len(),
                run.len()
            )));
        }
        if run.len() <= w {
            return Err(NnError::EmptyData(format!(
                "sequence {}: {} samples, the warm-up alone needs {w}",
                run.name,
                run.len()
            )));
        }
        if run.group >= n_groups {
            return Err(NnError::Dimension(format!(
                "sequence {}: group {} but only {n_groups} group names",
                run.name, run.group
            )));
        }
        if let Some(k) = run.inputs.iter().position(|v| !v.is_finite()) {
            return Err(NnError::NonFinite(format!(
                "sequence {}: sample {} feature {} is {}",
                run.name,
                k / nf,
                k % nf,
                run.inputs[k]
            )));
        }
        if let Some(k) = run.outputs.iter().position(|v| !v.is_finite()) {
            return Err(NnError::NonFinite(format!(
                "sequence {}: output {k} is {}",
                run.name, run.outputs[k]
            )));
        }
    }
    Ok(())
}

/// Train a NARX network: LM-BR on the open-loop regression, then (if
/// `closed_loop_epochs > 0`) LM-BR on the closed-loop error with RTRL Jacobians, starting
/// from the open-loop weights and hyperparameters. Deterministic for a seed.
pub fn train_narx(
    runs: &[Sequence],
    group_names: &[String],
    cfg: &NarxConfig,
) -> Result<TrainedNarx, NnError> {
    train_narx_observed(runs, group_names, cfg, &mut |_, _| {})
}

/// [`train_narx`] calling `observer(closed_loop, record)` after every epoch.
pub fn train_narx_observed(
    runs: &[Sequence],
    group_names: &[String],
    cfg: &NarxConfig,
    observer: &mut dyn FnMut(bool, &EpochRecord),
) -> Result<TrainedNarx, NnError> {
    let spec = cfg.spec;
    spec.validate()?;
    cfg.lm.validate()?;
    validate_runs(runs, &spec, group_names.len())?;
    let w = spec.warmup();
    // Open-loop regression set.
    let mut set = TrainingSet::new(spec.n_regressors(), group_names.to_vec());
    let mut r = vec![0.0; spec.n_regressors()];
    for run in runs {
        for k in w..run.len() {
            spec.regressor(&run.inputs, &run.outputs, k, &mut r);
            set.push(&r, run.outputs[k], run.group)?;
        }
    }
    let (mut is, os) = set.scalings();
    // The fed-back taps carry the output: give them the output's scaling, so the closed
    // loop sees the same map whatever value range its own outputs take.
    let base = spec.n_features * spec.input_taps;
    for s in is.iter_mut().skip(base) {
        s.offset = os.offset;
        s.scale = 1.0 / os.gain;
    }
    let init = MlpWeights::nguyen_widrow(set.n_inputs, cfg.lm.hidden, is, os, cfg.lm.seed);
    let (open, hyper) = ff::train_mlp_from(&set, init, &cfg.lm, None, &mut |e| observer(false, e))?;
    let mut weights = open.weights;
    let mut closed = None;
    if cfg.closed_loop_epochs > 0 {
        let lm_cfg = LmConfig {
            max_epochs: cfg.closed_loop_epochs,
            ..cfg.lm.clone()
        };
        let problem = ClosedLoop {
            runs,
            spec,
            weights: &weights,
            n_groups: group_names.len(),
        };
        let mut theta = weights.to_theta();
        let (report, _) = lm::train(
            &problem,
            &mut theta,
            &lm_cfg,
            group_names,
            Some(hyper),
            &mut |e| observer(true, e),
        )?;
        weights.set_theta(&theta);
        closed = Some(report);
    }
    Ok(TrainedNarx {
        spec,
        weights,
        open_loop: open.report,
        closed_loop: closed,
    })
}

/// The closed-loop least-squares problem; one chunk per run (the recursion is sequential).
struct ClosedLoop<'a> {
    runs: &'a [Sequence],
    spec: NarxSpec,
    /// Supplies sizes and scalings (its weights are replaced by theta).
    weights: &'a MlpWeights,
    n_groups: usize,
}

impl ClosedLoop<'_> {
    fn view<'t>(&self, theta: &'t [f64]) -> ThetaView<'t> {
        ThetaView::from_theta(self.weights.n_inputs, self.weights.n_hidden, theta)
    }
}

impl LmProblem for ClosedLoop<'_> {
    fn n_params(&self) -> usize {
        self.weights.n_params()
    }
    fn n_groups(&self) -> usize {
        self.n_groups
    }
    fn n_chunks(&self) -> usize {
        self.runs.len()
    }
    fn accumulate_chunk(&self, theta: &[f64], c: usize, acc: &mut ChunkAcc) {
        let run = &self.runs[c];
        let spec = &self.spec;
        let (n, ny, w) = (self.n_params(), spec.output_taps, spec.warmup());
        let v = self.view(theta);
        let (is, os) = (&self.weights.input_scaling, self.weights.output_scaling);
        let base = spec.n_features * spec.input_taps;
        let mut y = run.outputs[..w].to_vec();
        y.resize(run.len(), 0.0);
        // Sensitivity ring: sens[k % ny] = S(k), zero in the warm-up.
        let mut sens = vec![0.0; ny * n];
        let mut r = vec![0.0; spec.n_regressors()];
        let mut t = vec![0.0; self.weights.n_hidden];
        let mut dydx = vec![0.0; spec.n_regressors()];
        let mut row = vec![0.0; n];
        let g = &mut acc.groups[run.group];
        for k in w..run.len() {
            spec.regressor(&run.inputs, &y, k, &mut r);
            let yk = mlp::eval(&v, is, os, &r, Some(&mut t));
            mlp::jacobian_row(&v, is, os, &r, &t, &mut row, Some(&mut dydx));
            for j in 1..=ny {
                let d = dydx[base + j - 1];
                if k >= w + j {
                    let s = &sens[((k - j) % ny) * n..((k - j) % ny + 1) * n];
                    for (a, b) in row.iter_mut().zip(s) {
                        *a += d * *b;
                    }
                }
            }
            sens[(k % ny) * n..(k % ny + 1) * n].copy_from_slice(&row);
            g.next_row().copy_from_slice(&row);
            g.commit(yk - run.outputs[k]);
            y[k] = yk;
        }
    }
    fn sse_chunk(&self, theta: &[f64], c: usize, sse: &mut [f64]) {
        let run = &self.runs[c];
        let spec = &self.spec;
        let w = spec.warmup();
        let v = self.view(theta);
        let (is, os) = (&self.weights.input_scaling, self.weights.output_scaling);
        let mut y = run.outputs[..w].to_vec();
        y.resize(run.len(), 0.0);
        let mut r = vec![0.0; spec.n_regressors()];
        let mut s = 0.0;
        for k in w..run.len() {
            spec.regressor(&run.inputs, &y, k, &mut r);
            let yk = mlp::eval(&v, is, os, &r, None);
            let e = yk - run.outputs[k];
            s += e * e;
            y[k] = yk;
        }
        sse[run.group] += s;
    }
}

/// Public diagnostic: the closed-loop sensitivities dy(k)/dtheta of a network on one run
/// (row-major, one row of N per sample; warm-up rows are zero), by the same RTRL recursion
/// the training uses, for checks against finite differences of [`TrainedNarx::simulate`].
pub fn closed_loop_jacobian(net: &TrainedNarx, run: &Sequence) -> Vec<f64> {
    let spec = &net.spec;
    let (n, ny, w) = (net.weights.n_params(), spec.output_taps, spec.warmup());
    let theta = net.weights.to_theta();
    let v = ThetaView::from_theta(net.weights.n_inputs, net.weights.n_hidden, &theta);
    let (is, os) = (&net.weights.input_scaling, net.weights.output_scaling);
    let base = spec.n_features * spec.input_taps;
    let mut y = run.outputs[..w].to_vec();
    y.resize(run.len(), 0.0);
    let mut out = vec![0.0; run.len() * n];
    let mut r = vec![0.0; spec.n_regressors()];
    let mut t = vec![0.0; net.weights.n_hidden];
    let mut dydx = vec![0.0; spec.n_regressors()];
    let mut row = vec![0.0; n];
    for k in w..run.len() {
        spec.regressor(&run.inputs, &y, k, &mut r);
        y[k] = mlp::eval(&v, is, os, &r, Some(&mut t));
        mlp::jacobian_row(&v, is, os, &r, &t, &mut row, Some(&mut dydx));
        for j in 1..=ny {
            if k >= w + j {
                let d = dydx[base + j - 1];
                for (a, b) in row.iter_mut().zip(&out[(k - j) * n..(k - j + 1) * n]) {
                    *a += d * *b;
                }
            }
        }
        out[k * n..(k + 1) * n].copy_from_slice(&row);
    }
    out
}

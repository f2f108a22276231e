//! Feed-forward network training: a static map from one feature vector to one coefficient.

use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::accumulate::ChunkAcc;
use super::lm::{self, EpochRecord, Hyper, LmConfig, LmProblem, TrainingReport};
use super::mlp::{self, MlpWeights, OutputScaling, Scaling, ThetaView};
use super::NnError;

/// Training samples: inputs (row-major, `n_inputs` per sample), one target each, and the
/// experiment group of each sample (index into `group_names`).
///
/// Inputs follow the core's feature convention `[alpha_rad, alpha_dot_hat, q_hat,
/// controls_rad...]` (first `n_inputs` used); the target is one coefficient.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainingSet {
    /// Inputs per sample.
    pub n_inputs: usize,
    /// Row-major inputs, `n_inputs * len()` values.
    pub inputs: Vec<f64>,
    /// Targets, one per sample.
    pub targets: Vec<f64>,
    /// Group index of each sample.
    pub groups: Vec<usize>,
    /// Names of the groups (e.g. "static", "small_amplitude", "large_amplitude").
    pub group_names: Vec<String>,
}

impl TrainingSet {
    /// An empty set with `n_inputs` inputs and the given group names.
    pub fn new(n_inputs: usize, group_names: Vec<String>) -> Self {
        TrainingSet {
            n_inputs,
            group_names,
            ..Default::default()
        }
    }

    /// Append one sample. Errors name the sample index and what is wrong.
    pub fn push(&mut self, x: &[f64], target: f64, group: usize) -> Result<(), NnError> {
        let index = self.targets.len();
        if x.len() != self.n_inputs {
            return Err(NnError::Dimension(format!(
                "sample {index}: {} inputs given, the set has {}",
                x.len(),
                self.n_inputs
            )));
        }
        if group >= self.group_names.len() {
            return Err(NnError::Dimension(format!(
                "sample {index}: group {group} but only {} group names",
                self.group_names.len()
            )));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(NnError::NonFinite(format!(
                "sample {index}: input {i} is {}",
                x[i]
            )));
        }
        if !target.is_finite() {
            return Err(NnError::NonFinite(format!(
                "sample {index}: target is {target}"
            )));
        }
        self.inputs.extend_from_slice(x);
        self.targets.push(target);
        self.groups.push(group);
        Ok(())
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.targets.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.targets.is_empty()
    }

    /// Input `i` of sample `s`.
    pub fn input(&self, s: usize) -> &[f64] {
        &self.inputs[s * self.n_inputs..(s + 1) * self.n_inputs]
    }

    /// Check the consistency of a set built field by field.
    pub fn validate(&self) -> Result<(), NnError> {
        if self.is_empty() {
            return Err(NnError::EmptyData("training set has no samples".into()));
        }
        if self.n_inputs == 0 {
            return Err(NnError::Dimension("training set has 0 inputs".into()));
        }
        if self.inputs.len() != self.n_inputs * self.len() {
            return Err(NnError::Dimension(format!(
                "{} input values for {} samples of {} inputs",
                self.inputs.len(),
                self.len(),
                self.n_inputs
            )));
        }
        if self.groups.len() != self.len() {
            return Err(NnError::Dimension(format!(
                "{} group indices for {} samples",
                self.groups.len(),
                self.len()
            )));
        }
        if let Some(s) = self
            .groups
            .iter()
            .position(|&g| g >= self.group_names.len())
        {
            return Err(NnError::Dimension(format!(
                "sample {s}: group {} but only {} group names",
                self.groups[s],
                self.group_names.len()
            )));
        }
        if let Some(k) = self.inputs.iter().position(|v| !v.is_finite()) {
            return Err(NnError::NonFinite(format!(
                "sample {}: input {} is {}",
                k / self.n_inputs,
                k % self.n_inputs,
                self.inputs[k]
            )));
        }
        if let Some(s) = self.targets.iter().position(|v| !v.is_finite()) {
            return Err(NnError::NonFinite(format!(
                "sample {s}: target is {}",
                self.targets[s]
            )));
        }
        Ok(())
    }

    /// Mid-range scalings of every input column and of the target (to [-1, 1]).
    pub fn scalings(&self) -> (Vec<Scaling>, OutputScaling) {
        let ni = self.n_inputs;
        let mut lo = vec![f64::INFINITY; ni];
        let mut hi = vec![f64::NEG_INFINITY; ni];
        for s in 0..self.len() {
            for (i, &v) in self.input(s).iter().enumerate() {
                lo[i] = lo[i].min(v);
                hi[i] = hi[i].max(v);
            }
        }
        let (tlo, thi) = self
            .targets
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
                (a.min(t), b.max(t))
            });
        (
            (0..ni).map(|i| Scaling::from_range(lo[i], hi[i])).collect(),
            OutputScaling::from_range(tlo, thi),
        )
    }
}

/// A trained feed-forward network and its training report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainedMlp {
    /// The weights and scalings.
    pub weights: MlpWeights,
    /// How training went.
    pub report: TrainingReport,
}

impl TrainedMlp {
    /// Prediction for one raw feature vector (same formula and bits as the core's `Mlp`).
    pub fn predict(&self, x: &[f64]) -> f64 {
        self.weights.predict(x)
    }

    /// Root-mean-square error over a data set.
    pub fn rmse(&self, data: &TrainingSet) -> f64 {
        let n = data.len().max(1);
        let s: f64 = (0..data.len())
            .map(|s| {
                let e = self.predict(data.input(s)) - data.targets[s];
                e * e
            })
            .sum();
        (s / n as f64).sqrt()
    }
}

/// The static least-squares problem of a feed-forward network on a training set.
pub(crate) struct MlpProblem<'a> {
    pub data: &'a TrainingSet,
    pub n_hidden: usize,
    pub input_scaling: &'a [Scaling],
    pub output_scaling: OutputScaling,
    pub chunk_size: usize,
    /// Per chunk: the hidden activations and outputs of the last error evaluation, with
    /// the weights they belong to. The accepted trial step is always the last evaluation, so
    /// the next Jacobian pass reuses its forward pass (same arithmetic, same bits).
    pub cache: Vec<Mutex<HiddenCache>>,
}

#[derive(Debug, Default)]
pub(crate) struct HiddenCache {
    theta: Vec<f64>,
    t: Vec<f64>,
    y: Vec<f64>,
}

impl MlpProblem<'_> {
    pub fn empty_cache(n_chunks: usize) -> Vec<Mutex<HiddenCache>> {
        (0..n_chunks)
            .map(|_| Mutex::new(HiddenCache::default()))
            .collect()
    }

    fn range(&self, c: usize) -> std::ops::Range<usize> {
        let start = c * self.chunk_size;
        start..(start + self.chunk_size).min(self.data.len())
    }
}

impl LmProblem for MlpProblem<'_> {
    fn n_params(&self) -> usize {
        mlp::n_params(self.data.n_inputs, self.n_hidden)
    }
    fn n_groups(&self) -> usize {
        self.data.group_names.len()
    }
    fn n_chunks(&self) -> usize {
        self.data.len().div_ceil(self.chunk_size)
    }
    fn accumulate_chunk(&self, theta: &[f64], c: usize, acc: &mut ChunkAcc) {
        let v = ThetaView::from_theta(self.data.n_inputs, self.n_hidden, theta);
        let nh = self.n_hidden;
        let mut sc = mlp::Scratch::new(self.data.n_inputs, nh);
        // A poisoned lock only means another chunk's thread panicked; the data is plain.
        let cache = self.cache[c].lock().unwrap_or_else(|e| e.into_inner());
        let cached = cache.theta.as_slice() == theta;
        for (k, s) in self.range(c).enumerate() {
            let x = self.data.input(s);
            let y = if cached {
                sc.t.copy_from_slice(&cache.t[k * nh..(k + 1) * nh]);
                cache.y[k]
            } else {
                mlp::eval_scratch(&v, self.input_scaling, self.output_scaling, x, &mut sc)
            };
            let g = &mut acc.groups[self.data.groups[s]];
            mlp::jacobian_row(
                &v,
                self.input_scaling,
                self.output_scaling,
                x,
                &sc.t,
                g.next_row(),
                None,
            );
            g.commit(y - self.data.targets[s]);
        }
    }
    fn sse_chunk(&self, theta: &[f64], c: usize, sse: &mut [f64]) {
        let v = ThetaView::from_theta(self.data.n_inputs, self.n_hidden, theta);
        let nh = self.n_hidden;
        let mut sc = mlp::Scratch::new(self.data.n_inputs, nh);
        let mut cache = self.cache[c].lock().unwrap_or_else(|e| e.into_inner());
        let len = self.range(c).len();
        cache.theta.clear();
        cache.t.resize(len * nh, 0.0);
        cache.y.resize(len, 0.0);
        for (k, s) in self.range(c).enumerate() {
            let y = mlp::eval_scratch(
                &v,
                self.input_scaling,
                self.output_scaling,
                self.data.input(s),
                &mut sc,
            );
            cache.t[k * nh..(k + 1) * nh].copy_from_slice(&sc.t);
            cache.y[k] = y;
            let e = y - self.data.targets[s];
            sse[self.data.groups[s]] += e * e;
        }
        cache.theta.extend_from_slice(theta);
    }
}

/// Train a feed-forward network (inputs scaled from `data`, Nguyen-Widrow initialisation
/// from `cfg.seed`) by LM with Bayesian regularization. Deterministic: the same data and
/// config give the same bits on any number of threads.
pub fn train_mlp(data: &TrainingSet, cfg: &LmConfig) -> Result<TrainedMlp, NnError> {
    train_mlp_observed(data, cfg, &mut |_| {})
}

/// [`train_mlp`] calling `observer` after every epoch (for progress bars and logs).
pub fn train_mlp_observed(
    data: &TrainingSet,
    cfg: &LmConfig,
    observer: &mut dyn FnMut(&EpochRecord),
) -> Result<TrainedMlp, NnError> {
    data.validate()?;
    cfg.validate()?;
    let (input_scaling, output_scaling) = data.scalings();
    let init = MlpWeights::nguyen_widrow(
        data.n_inputs,
        cfg.hidden,
        input_scaling,
        output_scaling,
        cfg.seed,
    );
    train_mlp_from(data, init, cfg, None, observer).map(|(t, _)| t)
}

/// Continue training from given weights (their scalings are kept).
pub fn train_mlp_from_weights(
    data: &TrainingSet,
    init: MlpWeights,
    cfg: &LmConfig,
) -> Result<TrainedMlp, NnError> {
    data.validate()?;
    cfg.validate()?;
    train_mlp_from(data, init, cfg, None, &mut |_| {}).map(|(t, _)| t)
}

pub(crate) fn train_mlp_from(
    data: &TrainingSet,
    mut weights: MlpWeights,
    cfg: &LmConfig,
    start: Option<Hyper>,
    observer: &mut dyn FnMut(&EpochRecord),
) -> Result<(TrainedMlp, Hyper), NnError> {
    if weights.n_inputs != data.n_inputs || weights.input_scaling.len() != data.n_inputs {
        return Err(NnError::Dimension(format!(
            "network has {} inputs, data has {}",
            weights.n_inputs, data.n_inputs
        )));
    }
    let cfg = LmConfig {
        hidden: weights.n_hidden,
        ..cfg.clone()
    };
    let scaling = weights.input_scaling.clone();
    let problem = MlpProblem {
        data,
        n_hidden: weights.n_hidden,
        input_scaling: &scaling,
        output_scaling: weights.output_scaling,
        chunk_size: cfg.chunk_size,
        cache: MlpProblem::empty_cache(data.len().div_ceil(cfg.chunk_size)),
    };
    let mut theta = weights.to_theta();
    let (report, hyper) = lm::train(
        &problem,
        &mut theta,
        &cfg,
        &data.group_names,
        start,
        observer,
    )?;
    weights.set_theta(&theta);
    Ok((TrainedMlp { weights, report }, hyper))
}

//! Ignatyev & Khrabrov's two networks, trained by `crate::nn` (Levenberg-Marquardt with Bayesian
//! regularization): a feed-forward MLP on the features `[alpha_rad, alpha_dot_hat, q_hat]` of
//! every training sample (static points with zero rates), and a NARX recurrent network on the
//! dynamic runs resampled at one sample period, trained open loop then closed loop.
//!
//! Experiment groups (for the per-experiment noise precisions beta_i): static, sweep,
//! small-amplitude oscillation (<= 3 deg), large-amplitude oscillation, free.

use super::data::{series, Series};
use super::grid::D2R;
use super::quasi_steady::fourier;
use super::tables::predict_with;
use crate::campaign::{Campaign, RunKind};
use crate::nn::MlpWeights;
use crate::nn::{
    train_mlp, train_narx, LmConfig, NarxConfig, NarxSpec, Regularization, Sequence, TrainedMlp,
    TrainedNarx, TrainingSet,
};
use hialpha_core::model::{CoefficientModel, Dynamics};

/// Hidden units of the feed-forward network.
pub const FF_HIDDEN: usize = 10;
/// Hidden units of the NARX network.
pub const RNN_HIDDEN: usize = 16;
/// Features of the NARX network: `[alpha_rad, alpha_dot_hat]` (on a pitch rig `q_hat` equals
/// `alpha_dot_hat`, so a third feature would be collinear).
pub const RNN_FEATURES: usize = 2;
/// Input taps of the NARX network (current and previous sample).
pub const RNN_INPUT_TAPS: usize = 2;
/// Fed-back output taps of the NARX network.
pub const RNN_OUTPUT_TAPS: usize = 1;
/// Inputs of the NARX network's MLP.
pub const RNN_IN: usize = RNN_FEATURES * RNN_INPUT_TAPS + RNN_OUTPUT_TAPS;

/// Experiment group names.
pub const GROUPS: [&str; 5] = [
    "static",
    "sweep",
    "small_amplitude",
    "large_amplitude",
    "free",
];

/// The experiment group of a run.
pub fn group_of(c: &Campaign, i: usize) -> usize {
    let r = &c.runs[i];
    match r.kind {
        RunKind::Static => 0,
        RunKind::Sweep => 1,
        RunKind::Free => 4,
        RunKind::Oscillation => {
            let amp = r
                .amplitude_deg
                .or_else(|| series(c, i, &[]).and_then(|s| fourier(c, &s)).map(|h| h.1));
            if amp.is_some_and(|a| a <= super::quasi_steady::SMALL_AMPLITUDE_DEG) {
                2
            } else {
                3
            }
        }
    }
}

/// Features of sample k of a series: [alpha_rad, alpha_dot_hat, q_hat].
pub fn features(s: &Series, k: usize, c_m: f64) -> [f64; 3] {
    let v = s.airspeed_m_s[k].abs().max(0.5);
    let h = c_m / (2.0 * v);
    [s.alpha_rad[k], s.alpha_dot_rad_s[k] * h, s.q_rad_s[k] * h]
}

/// Trains the feed-forward network on coefficient `name` of the training runs.
pub fn train_ff(
    c: &Campaign,
    train: &[usize],
    name: &str,
    reg: Regularization,
    hidden: usize,
    seed: u64,
) -> anyhow::Result<TrainedMlp> {
    let mut set = TrainingSet::new(3, GROUPS.iter().map(|s| s.to_string()).collect());
    for &i in train {
        let r = &c.runs[i];
        let g = group_of(c, i);
        match series(c, i, &[name.to_string()]) {
            Some(s) => {
                for k in 0..s.len() {
                    set.push(&features(&s, k, c.reference_length_m), s.y[0][k], g)?;
                }
            }
            None => {
                let y = &r.data.coefficients[name];
                for (a, v) in r.data.alpha_deg.iter().zip(y) {
                    set.push(&[a * D2R, 0.0, 0.0], *v, g)?;
                }
            }
        }
    }
    let cfg = LmConfig {
        hidden,
        seed,
        regularization: reg,
        ..LmConfig::default()
    };
    Ok(train_mlp(&set, &cfg)?)
}

/// FF prediction over a series.
pub fn predict_ff(net: &TrainedMlp, s: &Series, c_m: f64) -> Vec<f64> {
    (0..s.len())
        .map(|k| net.predict(&features(s, k, c_m)))
        .collect()
}

/// The NARX sample period for a campaign: the median sample period of the training runs,
/// rounded to 0.1 ms.
pub fn narx_period(c: &Campaign, train: &[usize]) -> f64 {
    let mut p: Vec<f64> = train
        .iter()
        .filter_map(|&i| c.runs[i].data.t_s.as_ref())
        .filter(|t| t.len() > 1)
        .map(|t| (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64)
        .collect();
    if p.is_empty() {
        return 0.01;
    }
    p.sort_by(f64::total_cmp);
    (p[p.len() / 2] * 1e4).round().max(1.0) / 1e4
}

/// A series resampled at period `t` by linear interpolation (alpha, rates recomputed as the
/// secant over the new step, q interpolated, coefficient interpolated).
pub fn resample(s: &Series, period: f64, c_m: f64, group: usize, j: usize) -> (Sequence, Vec<f64>) {
    let t0 = s.t_s[0];
    let t1 = s.t_s[s.len() - 1];
    let n = ((t1 - t0) / period).floor() as usize + 1;
    let mut idx = 0;
    let mut alpha = Vec::with_capacity(n);
    let mut q = Vec::with_capacity(n);
    let mut y = Vec::with_capacity(n);
    let mut v = Vec::with_capacity(n);
    for k in 0..n {
        let t = t0 + k as f64 * period;
        while idx + 2 < s.len() && s.t_s[idx + 1] < t {
            idx += 1;
        }
        let (ta, tb) = (s.t_s[idx], s.t_s[idx + 1]);
        let w = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
        let at = |x: &[f64]| (1.0 - w) * x[idx] + w * x[idx + 1];
        alpha.push(at(&s.alpha_rad));
        q.push(at(&s.q_rad_s));
        v.push(at(&s.airspeed_m_s));
        y.push(at(&s.y[j]));
    }
    let mut inputs = Vec::with_capacity(RNN_FEATURES * n);
    for k in 0..n {
        let h = c_m / (2.0 * v[k].abs().max(0.5));
        let ad = if k == 0 {
            0.0
        } else {
            (alpha[k] - alpha[k - 1]) / period
        };
        inputs.extend_from_slice(&[alpha[k], ad * h, q[k] * h][..RNN_FEATURES]);
    }
    (
        Sequence {
            name: s.id.clone(),
            inputs,
            outputs: y.clone(),
            group,
        },
        y,
    )
}

fn training_sequences(c: &Campaign, train: &[usize], name: &str) -> anyhow::Result<Vec<Sequence>> {
    let period = narx_period(c, train);
    let seqs: Vec<Sequence> = train
        .iter()
        .filter_map(|&i| {
            series(c, i, &[name.to_string()])
                .map(|s| resample(&s, period, c.reference_length_m, group_of(c, i), 0).0)
        })
        .filter(|s| s.len() > 8)
        .collect();
    if seqs.is_empty() {
        anyhow::bail!("rnn: no dynamic training run");
    }
    Ok(seqs)
}

/// Trains the NARX network on coefficient `name` of the dynamic training runs.
pub fn train_rnn(
    c: &Campaign,
    train: &[usize],
    name: &str,
    reg: Regularization,
    hidden: usize,
    seed: u64,
) -> anyhow::Result<TrainedNarx> {
    let period = narx_period(c, train);
    let seqs = training_sequences(c, train, name)?;
    let cfg = NarxConfig {
        spec: NarxSpec {
            n_features: RNN_FEATURES,
            input_taps: RNN_INPUT_TAPS,
            output_taps: RNN_OUTPUT_TAPS,
            sample_period_s: period,
        },
        lm: LmConfig {
            hidden,
            seed,
            regularization: reg,
            max_epochs: 150,
            ..LmConfig::default()
        },
        closed_loop_epochs: 30,
    };
    let groups: Vec<String> = GROUPS.iter().map(|s| s.to_string()).collect();
    Ok(train_narx(&seqs, &groups, &cfg)?)
}

/// Closed-loop RNN prediction of a run: simulated at the network's period, then interpolated
/// linearly back to the run's own samples; returns (predicted, measured) at the run's samples
/// after the warm-up (which is given the measured outputs).
pub fn predict_rnn(
    net: &TrainedNarx,
    s: &Series,
    c_m: f64,
) -> anyhow::Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let (first, pred) = predict_rnn_aligned(net, s, c_m)?;
    let ks = first..first + pred.len();
    Ok((pred, s.y[0][ks.clone()].to_vec(), s.alpha_rad[ks].to_vec()))
}

/// The closed-loop RNN prediction of [`predict_rnn`] as (index of the run's first predicted
/// sample, prediction of that sample and of each one after it).
pub fn predict_rnn_aligned(
    net: &TrainedNarx,
    s: &Series,
    c_m: f64,
) -> anyhow::Result<(usize, Vec<f64>)> {
    let period = net.spec.sample_period_s;
    let (seq, _) = resample(s, period, c_m, 0, 0);
    let w = net.spec.warmup();
    let p = net.simulate(&seq.inputs, &seq.outputs)?;
    let t0 = s.t_s[0];
    let t_first = t0 + w as f64 * period;
    let first = s.t_s.iter().take_while(|t| **t < t_first).count();
    let mut pred = Vec::new();
    for k in first..s.len() {
        let x = (s.t_s[k] - t0) / period;
        let i = (x.floor() as usize).min(p.len().saturating_sub(2));
        if i + 1 >= p.len() {
            break;
        }
        let f = (x - i as f64).clamp(0.0, 1.0);
        pred.push((1.0 - f) * p[i] + f * p[i + 1]);
    }
    Ok((first, pred))
}

/// Calls `$f::<$in, H>($args)` for the run-time hidden size `$h` (2..=16): the core's networks
/// are const-generic, the trainer's are sized at run time.
macro_rules! dispatch_hidden {
    ($h:expr, $f:ident, $in:expr, $($args:expr),*) => {
        match $h {
            2 => $f::<{ $in }, 2>($($args),*),
            3 => $f::<{ $in }, 3>($($args),*),
            4 => $f::<{ $in }, 4>($($args),*),
            5 => $f::<{ $in }, 5>($($args),*),
            6 => $f::<{ $in }, 6>($($args),*),
            7 => $f::<{ $in }, 7>($($args),*),
            8 => $f::<{ $in }, 8>($($args),*),
            9 => $f::<{ $in }, 9>($($args),*),
            10 => $f::<{ $in }, 10>($($args),*),
            11 => $f::<{ $in }, 11>($($args),*),
            12 => $f::<{ $in }, 12>($($args),*),
            13 => $f::<{ $in }, 13>($($args),*),
            14 => $f::<{ $in }, 14>($($args),*),
            15 => $f::<{ $in }, 15>($($args),*),
            16 => $f::<{ $in }, 16>($($args),*),
            h => anyhow::bail!("network with {h} hidden units: the core form supports 2 to 16"),
        }
    };
}

fn ff_core<const IN: usize, const H: usize>(
    w: &MlpWeights,
    s: &Series,
    c_m: f64,
) -> anyhow::Result<Vec<f64>> {
    let net = w.to_core_mlp::<IN, H>()?;
    let m = CoefficientModel::new(Dynamics::FeedForward(&net));
    predict_with(&m, s, c_m)
}

fn rnn_core<const IN: usize, const H: usize>(
    net: &TrainedNarx,
    s: &Series,
    c_m: f64,
) -> anyhow::Result<Vec<f64>> {
    let narx = net.to_core_narx::<IN, H>()?;
    let m = CoefficientModel::new(Dynamics::Recurrent(&narx));
    predict_with(&m, s, c_m)
}

/// The feed-forward network run by the core (`Dynamics::FeedForward` of the core's `Mlp`,
/// what model.rs compiles in) over a run, one core step a sample.
pub fn predict_ff_core(w: &MlpWeights, s: &Series, c_m: f64) -> anyhow::Result<Vec<f64>> {
    if w.n_inputs != 3 {
        anyhow::bail!(
            "feed-forward network with {} inputs (expected 3)",
            w.n_inputs
        );
    }
    dispatch_hidden!(w.n_hidden, ff_core, 3, w, s, c_m)
}

/// The NARX network run by the core (`Dynamics::Recurrent`, what model.rs compiles in) over
/// a run: steady state at the first sample, then one core step a sample (the core samples
/// the network at its own period), closed loop throughout.
pub fn predict_rnn_core(net: &TrainedNarx, s: &Series, c_m: f64) -> anyhow::Result<Vec<f64>> {
    if net.spec.n_regressors() != RNN_IN {
        anyhow::bail!(
            "NARX with {} regressors (the core form here has {RNN_IN})",
            net.spec.n_regressors()
        );
    }
    dispatch_hidden!(net.weights.n_hidden, rnn_core, RNN_IN, net, s, c_m)
}

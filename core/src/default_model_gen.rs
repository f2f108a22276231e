//! Generator of [`crate::default_model`] (test-only). `cargo test -p hialpha-core
//! default_model_is_up_to_date` fails when the committed file differs from what this code
//! writes; `HIALPHA_REGENERATE=1 cargo test -p hialpha-core default_model_is_up_to_date`
//! rewrites it (temp file + rename). The file's form is documented in its header; this is the
//! reference implementation of that form until `hialpha identify` emits it.
#![allow(clippy::needless_range_loop, clippy::type_complexity)]

use crate::aero::{AeroInput, AeroModel, ModelKind};
use crate::nn::activation::tanh_approx;
use libm::{cos, exp, sin};
use std::fmt::Write as _;
use std::string::String;
use std::vec::Vec;
use std::{format, vec};

pub(crate) const DEG: f64 = core::f64::consts::PI / 180.0;
pub(crate) const ALPHA_STAR: f64 = 31.8 * DEG;
pub(crate) const WIDTH: f64 = 3.0 * DEG;
pub(crate) const TAU1: f64 = 4.9;
pub(crate) const TAU2: f64 = 3.5;
pub(crate) const REFERENCE_LENGTH_M: f64 = 0.273;
/// Airspeed (m/s) of the NARX training runs (its period is in seconds, so it is tied to V).
pub(crate) const NARX_AIRSPEED_M_S: f64 = 30.0;
pub(crate) const NARX_PERIOD_S: f64 = 0.005;

pub(crate) fn alpha_grid() -> Vec<f64> {
    (0..41).map(|i| (-10.0 + 2.5 * i as f64) * DEG).collect()
}

pub(crate) fn x0(a: f64) -> f64 {
    1.0 / (1.0 + exp((a - ALPHA_STAR) / WIDTH))
}

/// (attached, separated) curves of cl, cd, cm.
pub(crate) fn curves(coef: usize, a: f64) -> (f64, f64) {
    match coef {
        0 => (
            0.05 * cos(a) + 2.8 * sin(a) * cos(a),
            0.05 * cos(a) + 1.6 * sin(a) * cos(a),
        ),
        1 => (0.02 + 1.0 * sin(a) * sin(a), 0.05 + 1.6 * sin(a) * sin(a)),
        _ => (0.02 - 0.25 * sin(a), -0.05 - 0.6 * sin(a)),
    }
}

const COEFS: [&str; 3] = ["CL", "CD", "CM"];

/// Every table of the file, in order: (name, values).
pub(crate) fn tables() -> Vec<(String, Vec<f64>)> {
    let al = alpha_grid();
    let f = |g: &dyn Fn(f64) -> f64| -> Vec<f64> { al.iter().map(|&a| g(a)).collect() };
    let mut t = vec![("ALPHA_RAD".into(), al.clone()), ("X0".into(), f(&x0))];
    for (c, name) in COEFS.iter().enumerate() {
        let delta = move |a: f64| {
            let (att, sep) = curves(c, a);
            att - sep
        };
        t.push((
            format!("{name}_STATIC"),
            f(&|a| {
                let (att, sep) = curves(c, a);
                sep + x0(a) * (att - sep)
            }),
        ));
        t.push((format!("{name}_LINEAR"), f(&|a| curves(c, a).0)));
        t.push((format!("{name}_DELTA"), f(&delta)));
        let q: Box<dyn Fn(f64) -> f64> = match c {
            0 => Box::new(|a| 3.0 * (0.4 + 0.6 * x0(a))),
            1 => Box::new(|_| 0.0),
            _ => Box::new(|a| -8.0 * (0.4 + 0.6 * x0(a))),
        };
        t.push((format!("{name}_Q"), f(&*q)));
        t.push((
            format!("{name}_ALPHA_DOT"),
            f(&|a| 2.0 * (TAU1 + TAU2) * delta(a) * x0(a) * (1.0 - x0(a)) / WIDTH),
        ));
    }
    t
}

/// ONERA scalars (lambda, s, sigma, a0, a2, r0, r2, e2) per coefficient.
pub(crate) fn onera_scalars(coef: usize) -> [(&'static str, f64); 8] {
    let (s, sigma) = if coef == 0 { (1.57, 0.0) } else { (0.0, 0.0) };
    [
        ("LAMBDA", 0.17),
        ("S", s),
        ("SIGMA", sigma),
        ("A0", 0.25),
        ("A2", 0.1),
        ("R0", 0.2),
        ("R2", 0.1),
        ("E2", -0.6),
    ]
}

/// SplitMix64: a fixed, documented source of the networks' random hidden layers.
pub(crate) struct SplitMix64(pub u64);

impl SplitMix64 {
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    pub(crate) fn symmetric(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// A network in f64 with one output: the fields of `Mlp<f64, IN, H, 1>` as vectors.
#[derive(Clone, Debug)]
pub(crate) struct Net {
    pub input_offset: Vec<f64>,
    pub input_scale: Vec<f64>,
    pub w1: Vec<Vec<f64>>,
    pub b1: Vec<f64>,
    pub w2: Vec<f64>,
    pub b2: f64,
    pub output_scale: f64,
    pub output_offset: f64,
}

impl Net {
    fn hidden(&self, x: &[f64]) -> Vec<f64> {
        self.w1
            .iter()
            .zip(&self.b1)
            .map(|(row, &b)| {
                let mut acc = b;
                for ((&w, &xi), (&o, &k)) in row
                    .iter()
                    .zip(x)
                    .zip(self.input_offset.iter().zip(&self.input_scale))
                {
                    acc += w * ((xi - o) * k);
                }
                tanh_approx(acc)
            })
            .collect()
    }
    pub(crate) fn eval(&self, x: &[f64]) -> f64 {
        let h = self.hidden(x);
        let mut acc = self.b2;
        for (&w, &hj) in self.w2.iter().zip(&h) {
            acc += w * hj;
        }
        acc * self.output_scale + self.output_offset
    }
}

/// Random hidden layer (weights and biases uniform in [-spread, spread] in scaled units),
/// input scaling mapping `[lo, hi]` of each input to [-1, 1], output scaled by the target's
/// mean and half range; output weights by ridge-regularised linear least squares (normal
/// equations, Cholesky).
pub(crate) fn fit(
    rows: &[Vec<f64>],
    targets: &[f64],
    hidden: usize,
    sharp_alpha: f64,
    spread: f64,
    ridge: f64,
    seed: u64,
) -> Net {
    let n_in = rows[0].len();
    let mut lo = vec![f64::INFINITY; n_in];
    let mut hi = vec![f64::NEG_INFINITY; n_in];
    for r in rows {
        for i in 0..n_in {
            lo[i] = lo[i].min(r[i]);
            hi[i] = hi[i].max(r[i]);
        }
    }
    let input_offset: Vec<f64> = (0..n_in).map(|i| 0.5 * (lo[i] + hi[i])).collect();
    let input_scale: Vec<f64> = (0..n_in)
        .map(|i| {
            if hi[i] > lo[i] {
                2.0 / (hi[i] - lo[i])
            } else {
                1.0
            }
        })
        .collect();
    let (tmin, tmax) = targets
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
            (a.min(t), b.max(t))
        });
    let output_offset = 0.5 * (tmin + tmax);
    let output_scale = if tmax > tmin {
        0.5 * (tmax - tmin)
    } else {
        1.0
    };
    let mut rng = SplitMix64(seed);
    let mut w1: Vec<Vec<f64>> = Vec::new();
    let mut b1: Vec<f64> = Vec::new();
    // First n_in units: nearly linear in one input each (tanh(0.1 s) ~ 0.1 s), so the least
    // squares can form linear terms (for a NARX, the persistence of its fed-back output).
    for i in 0..n_in.min(hidden) {
        let mut w = vec![0.0; n_in];
        w[i] = 0.1;
        w1.push(w);
        b1.push(0.0);
    }
    // The rest: a sharp function of alpha (input 0) at a random place in its range, with
    // random smaller weights on the other inputs.
    while w1.len() < hidden {
        let slope = (0.5 + 0.5 * rng.symmetric()) * sharp_alpha + 1.0;
        let centre = rng.symmetric();
        let mut w = vec![0.0; n_in];
        w[0] = slope;
        for wi in w.iter_mut().skip(1) {
            *wi = spread * rng.symmetric();
        }
        w1.push(w);
        b1.push(-slope * centre + 0.5 * spread * rng.symmetric());
    }
    let mut net = Net {
        input_offset,
        input_scale,
        w1,
        b1,
        w2: vec![0.0; hidden],
        b2: 0.0,
        output_scale,
        output_offset,
    };
    // Normal equations for [w2; b2] on scaled targets.
    let m = hidden + 1;
    let mut ata = vec![vec![0.0; m]; m];
    let mut atb = vec![0.0; m];
    for (r, &t) in rows.iter().zip(targets) {
        let mut phi = net.hidden(r);
        phi.push(1.0);
        let ts = (t - output_offset) / output_scale;
        for i in 0..m {
            atb[i] += phi[i] * ts;
            for j in 0..m {
                ata[i][j] += phi[i] * phi[j];
            }
        }
    }
    let n = rows.len() as f64;
    for (i, row) in ata.iter_mut().enumerate() {
        row[i] += ridge * n;
    }
    let sol = cholesky_solve(&ata, &atb);
    net.w2 = sol[..hidden].to_vec();
    net.b2 = sol[hidden];
    net
}

fn cholesky_solve(a: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let n = b.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = if i == j { libm::sqrt(s) } else { s / l[j][j] };
        }
    }
    let mut y = vec![0.0; n];
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    x
}

/// FF training set: the default quasi-steady model on a grid of alpha (-10..90 deg, 1 deg),
/// alpha_dot_hat and q_hat (each -0.02..0.02 in 5 steps). Inputs [alpha, alpha_dot_hat, q_hat].
pub(crate) fn ff_data(coef: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
    let set = crate::default_model::aero_set_f64();
    let m = set.models[0].unwrap();
    let model = [m.cl, m.cd, m.cm][coef].unwrap();
    let (mut rows, mut t) = (Vec::new(), Vec::new());
    for ia in 0..=100 {
        let a = (-10.0 + ia as f64) * DEG;
        for iad in 0..5 {
            for iq in 0..5 {
                let adh = -0.01 + 0.005 * iad as f64;
                let qh = -0.01 + 0.005 * iq as f64;
                // Rates in rad/s for the sample: hat * 2V/c with V = 30 m/s.
                let k = 2.0 * 30.0 / REFERENCE_LENGTH_M;
                let s = crate::flow::FlowSample {
                    alpha_rad: a,
                    alpha_dot_rad_s: adh * k,
                    q_rad_s: qh * k,
                    airspeed_m_s: 30.0,
                    controls_rad: [0.0; 4],
                };
                let st = model.initial_state(&s, REFERENCE_LENGTH_M).unwrap();
                rows.push(vec![a, adh, qh]);
                t.push(st.output().value);
            }
        }
    }
    (rows, t)
}

/// The separation-lag model flown through `alpha(t) = a0 + amp sin(2 pi f t)` at
/// [`NARX_AIRSPEED_M_S`], sampled at the NARX period: (alpha, alpha_dot_hat, coefficient) per
/// sample; alpha_dot is the secant over the period, as [`AeroModel`] computes it.
pub(crate) fn lag_run(
    coef: usize,
    a0_deg: f64,
    amp_deg: f64,
    f_hz: f64,
    n: usize,
) -> Vec<[f64; 3]> {
    let set = crate::default_model::aero_set_f64();
    let mut m = AeroModel::new(set, ModelKind::StateSpace).unwrap();
    let alpha = |k: usize| {
        (a0_deg + amp_deg * sin(2.0 * core::f64::consts::PI * f_hz * k as f64 * NARX_PERIOD_S))
            * DEG
    };
    let inp = |a: f64| AeroInput {
        alpha_rad: a,
        q_rad_s: 0.0,
        airspeed_m_s: NARX_AIRSPEED_M_S,
        canard_rad: 0.0,
    };
    let o = m.reset(&inp(alpha(0))).unwrap();
    let pick = |o: &crate::aero::AeroOutput<f64>| [o.cl, o.cd, o.cm][coef];
    let mut out = vec![[alpha(0), 0.0, pick(&o)]];
    let half_c_over_v = REFERENCE_LENGTH_M / (2.0 * NARX_AIRSPEED_M_S);
    for k in 1..n {
        let o = m.step(&inp(alpha(k)), NARX_PERIOD_S).unwrap();
        let adh = (alpha(k) - alpha(k - 1)) / NARX_PERIOD_S * half_c_over_v;
        out.push([alpha(k), adh, pick(&o)]);
    }
    out
}

/// NARX training runs: means 10, 25, 35, 50 deg x amplitudes 5, 15 deg x 0.5, 1, 2 Hz, 4 s.
pub(crate) fn narx_training_runs() -> Vec<(f64, f64, f64)> {
    let mut v = Vec::new();
    for a0 in [10.0, 25.0, 35.0, 50.0] {
        for amp in [5.0, 15.0] {
            for f in [0.5, 1.0, 2.0] {
                v.push((a0, amp, f));
            }
        }
    }
    v
}

/// Open-loop NARX rows: [alpha(k), adh(k), alpha(k-1), adh(k-1), y(k-1)] -> y(k).
pub(crate) fn narx_data(coef: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
    let (mut rows, mut t) = (Vec::new(), Vec::new());
    for (a0, amp, f) in narx_training_runs() {
        let run = lag_run(coef, a0, amp, f, 800);
        for k in 1..run.len() {
            let (now, prev) = (run[k], run[k - 1]);
            rows.push(vec![now[0], now[1], prev[0], prev[1], prev[2]]);
            t.push(now[2]);
        }
    }
    (rows, t)
}

pub(crate) const FF_HIDDEN: usize = 16;
pub(crate) const NARX_HIDDEN: usize = 16;
pub(crate) const FF_SHARP: f64 = 5.0;
pub(crate) const FF_SPREAD: f64 = 0.3;
pub(crate) const NARX_SHARP: f64 = 5.0;
pub(crate) const NARX_SPREAD: f64 = 0.3;

pub(crate) fn ff_net(coef: usize) -> Net {
    let (rows, t) = ff_data(coef);
    fit(
        &rows,
        &t,
        FF_HIDDEN,
        FF_SHARP,
        FF_SPREAD,
        1e-9,
        0x00FF_0000 + coef as u64,
    )
}

pub(crate) fn narx_net(coef: usize) -> Net {
    let (rows, t) = narx_data(coef);
    fit(
        &rows,
        &t,
        NARX_HIDDEN,
        NARX_SHARP,
        NARX_SPREAD,
        1e-9,
        0x0A0A_0000 + coef as u64,
    )
}

/// Closed-loop RMSE of a NARX net against the separation-lag model on one run.
pub(crate) fn narx_closed_loop_rmse(net: &Net, coef: usize, run: (f64, f64, f64)) -> f64 {
    let run = lag_run(coef, run.0, run.1, run.2, 800);
    let mut y = run[0][2];
    let mut se = 0.0;
    for k in 1..run.len() {
        let (now, prev) = (run[k], run[k - 1]);
        y = net.eval(&[now[0], now[1], prev[0], prev[1], y]);
        se += (y - now[2]) * (y - now[2]);
    }
    libm::sqrt(se / (run.len() - 1) as f64)
}

/// Validation runs of the NARX nets (not in the training set).
pub(crate) const NARX_VALIDATION_RUNS: [(f64, f64, f64); 3] =
    [(30.0, 20.0, 0.8), (20.0, 25.0, 1.5), (40.0, 10.0, 0.3)];

pub(crate) fn ff_rmse(net: &Net, coef: usize) -> f64 {
    let (rows, t) = ff_data(coef);
    let se: f64 = rows
        .iter()
        .zip(&t)
        .map(|(r, &y)| (net.eval(r) - y) * (net.eval(r) - y))
        .sum();
    libm::sqrt(se / t.len() as f64)
}

// ---------------------------------------------------------------------------------------------
// The emitter.

struct Emit {
    out: String,
}

impl Emit {
    fn line(&mut self, s: &str) {
        self.out.push_str(s);
        self.out.push('\n');
    }
    fn num(v: f64, f32_: bool) -> String {
        if f32_ {
            format!("{:?}", v as f32)
        } else {
            format!("{v:?}")
        }
    }
    fn array(&mut self, indent: &str, v: &[f64], f32_: bool, close: &str) {
        self.line(&format!("{indent}["));
        for &x in v {
            self.line(&format!("{indent}    {},", Self::num(x, f32_)));
        }
        self.line(&format!("{indent}]{close}"));
    }
    fn mlp(&mut self, indent: &str, n: &Net, f32_: bool) {
        let i2 = format!("{indent}    ");
        let fields: [(&str, Vec<f64>); 2] = [
            ("input_offset", n.input_offset.clone()),
            ("input_scale", n.input_scale.clone()),
        ];
        for (name, v) in fields.iter() {
            self.line(&format!("{indent}{name}:"));
            self.array(&i2, v, f32_, ",");
        }
        self.line(&format!("{indent}w1: ["));
        for row in &n.w1 {
            self.array(&i2, row, f32_, ",");
        }
        self.line(&format!("{indent}],"));
        self.line(&format!("{indent}b1:"));
        self.array(&i2, &n.b1, f32_, ",");
        self.line(&format!("{indent}w2: ["));
        self.array(&i2, &n.w2, f32_, ",");
        self.line(&format!("{indent}],"));
        for (name, v) in [
            ("b2", n.b2),
            ("output_scale", n.output_scale),
            ("output_offset", n.output_offset),
        ] {
            self.line(&format!("{indent}{name}: [{}],", Self::num(v, f32_)));
        }
    }
}

const HEADER: &str = include_str!("default_model_header.txt");

/// The complete text of `default_model.rs`.
pub(crate) fn generate() -> String {
    let mut e = Emit { out: String::new() };
    let ff: Vec<Net> = (0..3).map(ff_net).collect();
    let narx: Vec<Net> = (0..3).map(narx_net).collect();
    // Header, with the measured fit quality of the networks filled in.
    let mut header = String::from(HEADER);
    let mut quality = String::new();
    for (c, name) in ["cl", "cd", "cm"].iter().enumerate() {
        let worst = NARX_VALIDATION_RUNS
            .iter()
            .map(|&r| narx_closed_loop_rmse(&narx[c], c, r))
            .fold(0.0, f64::max);
        let _ = writeln!(
            quality,
            "//! | {name} | {:.4} | {:.4} |",
            ff_rmse(&ff[c], c),
            worst
        );
    }
    header = header.replace("//! @QUALITY@\n", &quality);
    e.out.push_str(&header);
    e.line("");
    e.line("use crate::aero::{AeroModelSet, CoefficientSet};");
    e.line("use crate::model::{CoefficientModel, Dynamics};");
    e.line("use crate::nn::mlp::Mlp;");
    e.line("use crate::nn::narx::Narx;");
    e.line("use crate::onera::OneraParams;");
    e.line("use crate::quasi_steady::QuasiSteadyParams;");
    e.line("use crate::separation_lag::SeparationLagParams;");
    e.line("use crate::table::Table1;");
    let mut scalars: Vec<(String, f64)> = vec![
        ("REFERENCE_LENGTH_M".into(), REFERENCE_LENGTH_M),
        ("TAU1".into(), TAU1),
        ("TAU2".into(), TAU2),
        ("NARX_SAMPLE_PERIOD_S".into(), NARX_PERIOD_S),
    ];
    for (c, name) in COEFS.iter().enumerate() {
        for (k, v) in onera_scalars(c) {
            scalars.push((format!("{name}_ONERA_{k}"), v));
        }
    }
    let tabs = tables();
    for (suffix, ty, f32_) in [("F64", "f64", false), ("F32", "f32", true)] {
        e.line("");
        for (name, v) in &scalars {
            e.line(&format!(
                "/// Scalar `{name}` (see the module documentation)."
            ));
            e.line(&format!(
                "pub const {name}_{suffix}: {ty} = {};",
                Emit::num(*v, f32_)
            ));
        }
        for (name, v) in &tabs {
            e.line(&format!(
                "/// Table `{name}` (see the module documentation)."
            ));
            e.line(&format!(
                "pub static {name}_{suffix}: [{ty}; {}] =",
                v.len()
            ));
            e.array("", v, f32_, ";");
        }
        for (c, name) in COEFS.iter().enumerate() {
            let n = &ff[c];
            e.line(&format!(
                "/// Feed-forward network of `{name}` (see the module documentation)."
            ));
            e.line(&format!(
                "pub static {name}_FF_{suffix}: Mlp<{ty}, {}, {}, 1> = Mlp {{",
                n.input_offset.len(),
                n.b1.len()
            ));
            e.mlp("    ", n, f32_);
            e.line("};");
            let n = &narx[c];
            e.line(&format!(
                "/// NARX network of `{name}` (see the module documentation)."
            ));
            e.line(&format!(
                "pub static {name}_NARX_{suffix}: Narx<{ty}, {}, {}> = Narx {{",
                n.input_offset.len(),
                n.b1.len()
            ));
            e.line("    mlp: Mlp {");
            e.mlp("        ", n, f32_);
            e.line("    },");
            e.line("    n_features: 2,");
            e.line("    input_taps: 2,");
            e.line("    output_taps: 1,");
            e.line(&format!(
                "    sample_period_s: NARX_SAMPLE_PERIOD_S_{suffix},"
            ));
            e.line("};");
        }
    }
    for (suffix, ty) in [("F64", "f64"), ("F32", "f32")] {
        let t = |n: &str| format!("Table1::<{ty}>::from_const(&ALPHA_RAD_{suffix}, &{n}_{suffix})");
        e.line("");
        e.line(&format!("/// The default model set in {ty}."));
        e.line(&format!(
            "pub static AERO_SET_{suffix}: AeroModelSet<'static, {ty}> = AeroModelSet {{"
        ));
        e.line("    name: \"hialpha default canard configuration (analytic)\",");
        e.line(&format!(
            "    reference_length_m: REFERENCE_LENGTH_M_{suffix},"
        ));
        e.line("    models: [");
        let kinds: [&dyn Fn(&str) -> Vec<String>; 5] = [
            &|c| {
                vec![
                    "CoefficientModel::new(Dynamics::QuasiSteady(QuasiSteadyParams {".into(),
                    format!("    c_static: {},", t(&format!("{c}_STATIC"))),
                    format!("    c_q: {},", t(&format!("{c}_Q"))),
                    format!("    c_alpha_dot: {},", t(&format!("{c}_ALPHA_DOT"))),
                    "}))".into(),
                    format!(".with_x_sep_table({})", t("X0")),
                ]
            },
            &|c| {
                vec![
                    "CoefficientModel::new(Dynamics::SeparationLag(SeparationLagParams {".into(),
                    format!("    x0: {},", t("X0")),
                    format!("    c_static: {},", t(&format!("{c}_STATIC"))),
                    format!("    c_delta: {},", t(&format!("{c}_DELTA"))),
                    format!("    c_q: {},", t(&format!("{c}_Q"))),
                    format!("    tau1: TAU1_{suffix},"),
                    format!("    tau2: TAU2_{suffix},"),
                    "}))".into(),
                ]
            },
            &|c| {
                vec![
                    format!("CoefficientModel::new(Dynamics::FeedForward(&{c}_FF_{suffix}))"),
                    format!(".with_x_sep_table({})", t("X0")),
                ]
            },
            &|c| {
                vec![
                    format!("CoefficientModel::new(Dynamics::Recurrent(&{c}_NARX_{suffix}))"),
                    format!(".with_x_sep_table({})", t("X0")),
                ]
            },
            &|c| {
                let mut v = vec![
                    "CoefficientModel::new(Dynamics::Onera(OneraParams {".into(),
                    format!("    c_static: {},", t(&format!("{c}_STATIC"))),
                    format!("    c_linear: {},", t(&format!("{c}_LINEAR"))),
                ];
                for (k, _) in onera_scalars(0) {
                    v.push(format!("    {}: {c}_ONERA_{k}_{suffix},", k.to_lowercase()));
                }
                v.push("}))".into());
                v.push(format!(".with_x_sep_table({})", t("X0")));
                v
            },
        ];
        for kind in kinds {
            e.line("        Some(CoefficientSet {");
            for c in COEFS {
                let lines = kind(c);
                e.line(&format!("            {}: Some(", c.to_lowercase()));
                for l in &lines {
                    e.line(&format!("                {l}"));
                }
                e.line("            ),");
            }
            e.line("        }),");
        }
        e.line("    ],");
        e.line("};");
        e.line("");
        e.line(&format!("/// The default model set in {ty}."));
        e.line(&format!(
            "pub fn aero_set_{ty}() -> &'static AeroModelSet<'static, {ty}> {{"
        ));
        e.line(&format!("    &AERO_SET_{suffix}"));
        e.line("}");
    }
    e.out
}

#[test]
fn default_model_is_up_to_date() {
    let text = generate();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/src/default_model.rs");
    if std::env::var_os("HIALPHA_REGENERATE").is_some() {
        let tmp = format!("{path}.tmp");
        std::fs::write(&tmp, &text).unwrap();
        std::fs::rename(&tmp, path).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == text,
        "src/default_model.rs is not what the generator writes; regenerate with \
         HIALPHA_REGENERATE=1 cargo test -p hialpha-core default_model_is_up_to_date"
    );
}

//! `model.rs`: an identified model set as Rust source of `static` tables, in exactly the form
//! the core's `core/src/default_model.rs` documents (its "The `model.rs` form" section): a
//! doc header, the `use` lines, scalar `const`s and `static` tables in f64 then f32 (f32 values
//! are the f64 values rounded to nearest, written with `{:?}`), then the `AERO_SET_F64` /
//! `AERO_SET_F32` literals and their accessor functions. The text depends only on the model,
//! so regenerating from the same campaign gives the same bytes.

use crate::identify::onera::OneraModel;
use crate::identify::tables::TableModel;
use crate::nn::mlp::MlpWeights;
use crate::nn::TrainedNarx;
use std::fmt::Write as _;

/// What a model.rs holds: up to five model kinds of cl, cd, cm. The table models share one
/// grid (the quasi-steady one sharing the lag model's C_q table, its alpha-rate derivative
/// holding the rest of its damping); networks are written as `Mlp` / `Narx` struct literals.
#[derive(Debug, Clone)]
pub struct EmitSet<'a> {
    /// The set's name (`AeroModelSet::name`).
    pub name: String,
    /// Lines of the doc header (without `//! `).
    pub header: Vec<String>,
    /// Quasi-steady model (kind 0).
    pub quasi_steady: Option<&'a TableModel>,
    /// Separation-lag model (kind 1).
    pub state_space: Option<&'a TableModel>,
    /// ONERA model (kind 4).
    pub onera: Option<&'a OneraModel>,
    /// Feed-forward networks (kind 2): (coefficient name, weights).
    pub ff: Vec<(String, &'a MlpWeights)>,
    /// NARX networks (kind 3): (coefficient name, network).
    pub rnn: Vec<(String, &'a TrainedNarx)>,
    /// Reference length c (m) of the set (used when no table model gives it).
    pub reference_length_m: f64,
    /// Blocks after the dynamics, per coefficient (`hialpha identify` has none; the
    /// diagnosis's artefact adds what its findings need). Every kind of that coefficient
    /// gets them.
    pub blocks: Vec<Blocks>,
    /// Condition levels: one more model set per level other than the default, differing in
    /// the static table of one coefficient (`None` for `hialpha identify`).
    pub levels: Option<Levels>,
}

/// Models per level of a run condition the core has no input for: the set itself is the
/// model at `names[default]`; every other level `i` gets `<COEF>_STATIC_LEVEL<i>` and a set
/// `AERO_SET_LEVEL<i>_F64` / `_F32` that uses it, found by name with
/// `aero_set_for_level_f64(name)` (the table `CONDITION_LEVELS` lists them).
#[derive(Debug, Clone, PartialEq)]
pub struct Levels {
    /// Condition key (`surface`, ...).
    pub key: String,
    /// Coefficient whose static table depends on the level.
    pub coefficient: String,
    /// Level names, in the order of `CONDITION_LEVELS`.
    pub names: Vec<String>,
    /// Index of the level the set itself is.
    pub default: usize,
    /// Static table of each level on the set's alpha grid (`statics[default]` must be the
    /// table model's own).
    pub statics: Vec<Vec<f64>>,
    /// With an ONERA model of that coefficient: each level's attached-flow table `C_lin`
    /// (`linears[default]` the ONERA model's own); empty otherwise.
    pub linears: Vec<Vec<f64>>,
}

/// The core blocks (`hialpha_core::blocks`) of one coefficient's models, applied in the core's
/// order: static hysteresis, control increments, damping, pure delay, measurement filter.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Blocks {
    /// Coefficient (`cl`, `cd`, `cm`).
    pub coefficient: String,
    /// Static hysteresis (`HysteresisParams`).
    pub hysteresis: Option<HysteresisBlock>,
    /// Control increments (`ControlIncrement`), summed.
    pub controls: Vec<ControlBlock>,
    /// Pitch-damping increment `C_q(alpha)` on the set's alpha grid, times `q_hat`
    /// (`.with_damping(..)`; for dynamics whose own damping is a constant).
    pub damping: Option<Vec<f64>>,
    /// Pure time delay (s) (`DelayParams`).
    pub delay_s: Option<f64>,
    /// Measurement filter (`FilterParams`): (natural frequency Hz, damping ratio).
    pub filter: Option<(f64, f64)>,
}

impl Blocks {
    /// True when the coefficient gets no block.
    pub fn is_empty(&self) -> bool {
        self.hysteresis.is_none()
            && self.controls.is_empty()
            && self.damping.is_none()
            && self.delay_s.is_none()
            && self.filter.is_none()
    }
}

/// A static hysteresis block: switching angles and the separated-branch increment, tabulated
/// on the set's alpha grid (`ALPHA_RAD`).
#[derive(Debug, Clone, PartialEq)]
pub struct HysteresisBlock {
    /// Attached -> separated, alpha rising (rad).
    pub alpha_up_rad: f64,
    /// Separated -> attached, alpha falling (rad), <= alpha_up_rad.
    pub alpha_down_rad: f64,
    /// Increment on the separated branch at each node of the set's alpha grid.
    pub increment: Vec<f64>,
}

/// A control increment block: `dC = T(alpha, delta)` of `controls_rad[control_index]`, a
/// bilinear table over the set's alpha grid (`ALPHA_RAD`) and its own deflection axis.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlBlock {
    /// Index into `FlowSample::controls_rad` (< MAX_CONTROLS = 4).
    pub control_index: usize,
    /// Deflection axis (rad), strictly increasing.
    pub deflection_rad: Vec<f64>,
    /// Row-major increments: `increment[i * n_deflection + j] = T(alpha_i, delta_j)`.
    pub increment: Vec<f64>,
}

/// The names of block items, added to the header of a model.rs that has blocks (kept apart
/// from [`FORM_DOC`] so a model without blocks, such as the shipped default, keeps its bytes).
pub const BLOCKS_DOC: &[&str] = &[
    "Blocks (after the dynamics, in the core's order): `<COEF>_HYSTERESIS_ALPHA_UP_RAD`,",
    "`<COEF>_HYSTERESIS_ALPHA_DOWN_RAD` (scalars) and `<COEF>_HYSTERESIS_INCREMENT` (table on",
    "`ALPHA_RAD`) for `.with_hysteresis(..)`; `<COEF>_CONTROL<k>_DEFLECTION_RAD` and",
    "`<COEF>_CONTROL<k>_INCREMENT` (row-major over `ALPHA_RAD` x deflection) gathered in",
    "`<COEF>_CONTROLS: [ControlIncrement; N]` for `.with_controls(..)`; `<COEF>_DAMPING` (table",
    "on `ALPHA_RAD`, times q_hat) for `.with_damping(..)`; `<COEF>_DELAY_S` for",
    "`.with_delay(..)`; `<COEF>_FILTER_NATURAL_FREQUENCY_HZ`, `<COEF>_FILTER_DAMPING_RATIO` for",
    "`.with_filter(..)`.",
];

/// The documentation of the form, appended to every header (the core's default_model.rs is
/// such a file, so this is where the form is documented).
pub const FORM_DOC: &[&str] = &[
    "# The `model.rs` form (what `hialpha identify` writes; keep it regular)",
    "1. This doc header (free text: what the model is, its provenance).",
    "2. `use` lines for the core types (`crate::...`: the file is a module of hialpha-core).",
    "3. For `F64`, then `F32`: every scalar as `pub const NAME_F64: f64 = v;`, every table as",
    "   `pub static NAME_F64: [f64; N] = [..];`, every network as `pub static NAME_F64: Mlp<f64,",
    "   IN, H, 1> = Mlp { .. };` or `Narx<f64, IN, H> = Narx { mlp: Mlp { .. }, .. };`, one number",
    "   per line. f64 numbers are Rust's shortest round-trip form (`{:?}`); f32 numbers are the",
    "   f64 values rounded to nearest by the generator, so nothing is converted at run time.",
    "   Names: `ALPHA_RAD` (the abscissa), `X0` (separation point), `TAU1`, `TAU2`,",
    "   `NARX_SAMPLE_PERIOD_S`, then `<COEF>_<WHAT>` with `<COEF>` in CL, CD, CM and `<WHAT>` in",
    "   STATIC, DELTA, Q, ALPHA_DOT, LINEAR (tables), ONERA_<SCALAR>, FF, NARX.",
    "4. For each float type a `pub static AERO_SET_F64` / `AERO_SET_F32: AeroModelSet` literal",
    "   (`models[ModelKind as usize]`: 0 quasi-steady, 1 state space, 2 feed-forward, 3 NARX,",
    "   4 ONERA) built with `Table1::<f64>::from_const` (checked at compile time) and",
    "   `CoefficientModel::new(..)`, and `aero_set_f64()` / `aero_set_f32()` returning them.",
    "",
    "Include it with `#[rustfmt::skip]` and `#[allow(clippy::approx_constant,",
    "clippy::excessive_precision, clippy::unreadable_literal)]` on its `mod` line, so the text",
    "is kept byte for byte. The text depends only on the data and the tool's version: the same",
    "campaign gives the same bytes.",
];

/// Writes the model of one coefficient (by its upper-case name) of one kind, if it has one.
type KindFn<'a> = dyn Fn(&str) -> Option<String> + 'a;

const COEFS: [(&str, &str); 3] = [("cl", "CL"), ("cd", "CD"), ("cm", "CM")];

fn table(out: &mut String, name: &str, v: &[f64], f32_: bool) {
    let ty = if f32_ { "f32" } else { "f64" };
    let suffix = if f32_ { "F32" } else { "F64" };
    let _ = writeln!(
        out,
        "/// Table `{name}_{suffix}` (see the module documentation)."
    );
    let _ = writeln!(out, "pub static {name}_{suffix}: [{ty}; {}] = [", v.len());
    for x in v {
        if f32_ {
            let _ = writeln!(out, "    {:?},", *x as f32);
        } else {
            let _ = writeln!(out, "    {x:?},");
        }
    }
    let _ = writeln!(out, "];");
}

fn scalar(out: &mut String, doc: &str, name: &str, v: f64, f32_: bool) {
    let _ = writeln!(out, "/// {doc}");
    if f32_ {
        let _ = writeln!(out, "pub const {name}_F32: f32 = {:?};", v as f32);
    } else {
        let _ = writeln!(out, "pub const {name}_F64: f64 = {v:?};");
    }
}

/// The tables of one coefficient in the set: (static, delta, q, alpha_dot).
struct Coef {
    upper: &'static str,
    c_static: Vec<f64>,
    c_delta: Option<Vec<f64>>,
    c_q: Vec<f64>,
    c_alpha_dot: Option<Vec<f64>>,
}

fn num(v: f64, f32_: bool) -> String {
    if f32_ {
        format!("{:?}", v as f32)
    } else {
        format!("{v:?}")
    }
}

fn array(out: &mut String, indent: &str, v: &[f64], f32_: bool, close: &str) {
    let _ = writeln!(out, "{indent}[");
    for &x in v {
        let _ = writeln!(out, "{indent}    {},", num(x, f32_));
    }
    let _ = writeln!(out, "{indent}]{close}");
}

/// The fields of a core `Mlp { .. }` literal of `w` (one output).
fn mlp_fields(out: &mut String, indent: &str, w: &MlpWeights, f32_: bool) {
    let i2 = format!("{indent}    ");
    let off: Vec<f64> = w.input_scaling.iter().map(|s| s.offset).collect();
    let sc: Vec<f64> = w.input_scaling.iter().map(|s| s.scale).collect();
    let _ = writeln!(out, "{indent}input_offset:");
    array(out, &i2, &off, f32_, ",");
    let _ = writeln!(out, "{indent}input_scale:");
    array(out, &i2, &sc, f32_, ",");
    let _ = writeln!(out, "{indent}w1: [");
    for row in w.w1.chunks(w.n_inputs) {
        array(out, &i2, row, f32_, ",");
    }
    let _ = writeln!(out, "{indent}],");
    let _ = writeln!(out, "{indent}b1:");
    array(out, &i2, &w.b1, f32_, ",");
    let _ = writeln!(out, "{indent}w2: [");
    array(out, &i2, &w.w2, f32_, ",");
    let _ = writeln!(out, "{indent}],");
    for (name, v) in [
        ("b2", w.b2),
        ("output_scale", w.output_scaling.gain),
        ("output_offset", w.output_scaling.offset),
    ] {
        let _ = writeln!(out, "{indent}{name}: [{}],", num(v, f32_));
    }
}

/// Renders the model.rs text. Errors when the table models do not share a grid and
/// reference length, or when nothing is to be emitted.
pub fn render(set: &EmitSet) -> anyhow::Result<String> {
    let base_grid = set
        .state_space
        .map(|m| &m.grid)
        .or(set.quasi_steady.map(|m| &m.grid))
        .or(set.onera.map(|m| &m.grid));
    if base_grid.is_none() && set.ff.is_empty() && set.rnn.is_empty() {
        anyhow::bail!("model.rs: no model to emit");
    }
    let lengths = [
        set.quasi_steady.map(|m| (&m.grid, m.reference_length_m)),
        set.state_space.map(|m| (&m.grid, m.reference_length_m)),
        set.onera.map(|m| (&m.grid, m.reference_length_m)),
    ];
    for (g, c) in lengths.iter().flatten() {
        if Some(*g) != base_grid || *c != set.reference_length_m {
            anyhow::bail!("model.rs: the table models use different grids or reference lengths");
        }
    }
    let lag = set.state_space.and_then(|s| s.lag.clone());
    let mut coefs = Vec::new();
    for (lower, upper) in COEFS {
        let q = set
            .quasi_steady
            .and_then(|m| m.index_of(lower).map(|j| &m.coefficients[j]));
        let s = set
            .state_space
            .and_then(|m| m.index_of(lower).map(|j| &m.coefficients[j]));
        if q.is_none() && s.is_none() {
            continue;
        }
        // Shared C_q: the lag model's; the quasi-steady model's total damping is kept by
        // putting the difference into its alpha-rate derivative (identical on a pitch rig).
        let c_q = s
            .map(|s| s.c_q.clone())
            .or_else(|| q.map(|q| q.c_q.clone()))
            .unwrap_or_default();
        let c_alpha_dot = q.map(|q| {
            if q.c_q == c_q {
                q.c_alpha_dot.clone()
            } else {
                q.c_q
                    .iter()
                    .zip(&q.c_alpha_dot)
                    .zip(&c_q)
                    .map(|((qq, qa), sq)| qq + qa - sq)
                    .collect()
            }
        });
        coefs.push(Coef {
            upper,
            c_static: s
                .map(|s| s.c_static.clone())
                .or_else(|| q.map(|q| q.c_static.clone()))
                .unwrap_or_default(),
            c_delta: s.map(|s| s.c_delta.clone()),
            c_q,
            c_alpha_dot,
        });
    }
    let onera: Vec<(&str, &crate::identify::onera::OneraCoefficient)> = COEFS
        .iter()
        .filter_map(|(lower, upper)| {
            let m = set.onera?;
            m.index_of(lower).map(|j| (*upper, &m.coefficients[j]))
        })
        .collect();
    let upper_of = |lower: &str| COEFS.iter().find(|c| c.0 == lower).map(|c| c.1);
    for n in set
        .ff
        .iter()
        .map(|(n, _)| n)
        .chain(set.rnn.iter().map(|(n, _)| n))
    {
        if upper_of(n).is_none() {
            anyhow::bail!("model.rs: network of {n:?}: only cl, cd, cm can be emitted");
        }
    }
    let narx_period = match set.rnn.first() {
        Some((_, r)) => {
            let p = r.spec.sample_period_s;
            if set.rnn.iter().any(|(_, o)| o.spec.sample_period_s != p) {
                anyhow::bail!("model.rs: the NARX networks have different sample periods");
            }
            Some(p)
        }
        None => None,
    };

    let blocks = check_blocks(set, base_grid.map(|g| g.nodes.len()))?;
    let levels = match &set.levels {
        Some(l) => {
            let upper = COEFS
                .iter()
                .find(|c| c.0 == l.coefficient)
                .map(|c| c.1)
                .ok_or_else(|| {
                    anyhow::anyhow!("model.rs: levels of {:?}: only cl, cd, cm", l.coefficient)
                })?;
            let g = base_grid
                .map(|g| g.nodes.len())
                .ok_or_else(|| anyhow::anyhow!("model.rs: condition levels need a table model"))?;
            anyhow::ensure!(
                l.names.len() == l.statics.len() && l.default < l.names.len(),
                "model.rs: condition {:?}: {} names, {} static tables, default {}",
                l.key,
                l.names.len(),
                l.statics.len(),
                l.default
            );
            anyhow::ensure!(
                l.statics
                    .iter()
                    .all(|v| v.len() == g && v.iter().all(|x| x.is_finite())),
                "model.rs: condition {:?}: every static table needs {g} finite values",
                l.key
            );
            let has_onera = set
                .onera
                .is_some_and(|m| m.index_of(&l.coefficient).is_some());
            anyhow::ensure!(
                if has_onera {
                    l.linears.len() == l.names.len()
                        && l.linears
                            .iter()
                            .all(|v| v.len() == g && v.iter().all(|x| x.is_finite()))
                } else {
                    l.linears.is_empty()
                },
                "model.rs: condition {:?}: an ONERA model needs one finite C_lin table of {g} values per level (and only then)",
                l.key
            );
            Some((upper, l))
        }
        None => None,
    };
    let has_controls = blocks.iter().any(|(_, b)| !b.controls.is_empty());

    let mut o = String::new();
    for l in &set.header {
        if l.is_empty() {
            let _ = writeln!(o, "//!");
        } else {
            let _ = writeln!(o, "//! {l}");
        }
    }
    let _ = writeln!(o);
    let _ = writeln!(o, "use crate::aero::{{AeroModelSet, CoefficientSet}};");
    if has_controls {
        let _ = writeln!(o, "use crate::blocks::control::ControlIncrement;");
    }
    if blocks.iter().any(|(_, b)| b.delay_s.is_some()) {
        let _ = writeln!(o, "use crate::blocks::delay::DelayParams;");
    }
    if blocks.iter().any(|(_, b)| b.filter.is_some()) {
        let _ = writeln!(o, "use crate::blocks::filter::FilterParams;");
    }
    if blocks.iter().any(|(_, b)| b.hysteresis.is_some()) {
        let _ = writeln!(o, "use crate::blocks::hysteresis::HysteresisParams;");
    }
    let _ = writeln!(o, "use crate::model::{{CoefficientModel, Dynamics}};");
    if !set.ff.is_empty() || !set.rnn.is_empty() {
        let _ = writeln!(o, "use crate::nn::mlp::Mlp;");
    }
    if !set.rnn.is_empty() {
        let _ = writeln!(o, "use crate::nn::narx::Narx;");
    }
    if set.onera.is_some() {
        let _ = writeln!(o, "use crate::onera::OneraParams;");
    }
    if set.quasi_steady.is_some() {
        let _ = writeln!(o, "use crate::quasi_steady::QuasiSteadyParams;");
    }
    if set.state_space.is_some() {
        let _ = writeln!(o, "use crate::separation_lag::SeparationLagParams;");
    }
    if has_controls {
        let _ = writeln!(o, "use crate::table::{{Table1, Table2}};");
    } else if base_grid.is_some() {
        let _ = writeln!(o, "use crate::table::Table1;");
    }
    let _ = writeln!(o);
    for f32_ in [false, true] {
        scalar(
            &mut o,
            "Reference length (m) of the tables.",
            "REFERENCE_LENGTH_M",
            set.reference_length_m,
            f32_,
        );
        if let Some(l) = &lag {
            scalar(
                &mut o,
                "Relaxation time of the separation point (units of c/V).",
                "TAU1",
                l.tau1,
                f32_,
            );
            scalar(
                &mut o,
                "Time delay of the separation point (units of c/V).",
                "TAU2",
                l.tau2,
                f32_,
            );
        }
        if let Some(p) = narx_period {
            scalar(
                &mut o,
                "Sample period (s) of the NARX networks.",
                "NARX_SAMPLE_PERIOD_S",
                p,
                f32_,
            );
        }
        for (upper, c) in &onera {
            for (k, name) in crate::identify::onera::NAMES.iter().enumerate() {
                scalar(
                    &mut o,
                    &format!("ONERA `{name}` of {upper} (per unit reduced time 2Vt/c)."),
                    &format!("{upper}_ONERA_{}", name.to_uppercase()),
                    c.theta[k],
                    f32_,
                );
            }
        }
        for (upper, b) in &blocks {
            block_scalars(&mut o, upper, b, f32_);
        }
    }
    let _ = writeln!(o);
    for f32_ in [false, true] {
        let (ty, suffix) = if f32_ { ("f32", "F32") } else { ("f64", "F64") };
        if let Some(g) = base_grid {
            table(&mut o, "ALPHA_RAD", &g.nodes, f32_);
        }
        if let Some(l) = &lag {
            table(&mut o, "X0", &l.x0, f32_);
        }
        for c in &coefs {
            table(&mut o, &format!("{}_STATIC", c.upper), &c.c_static, f32_);
            if let Some(d) = &c.c_delta {
                table(&mut o, &format!("{}_DELTA", c.upper), d, f32_);
            }
            table(&mut o, &format!("{}_Q", c.upper), &c.c_q, f32_);
            if let Some(d) = &c.c_alpha_dot {
                table(&mut o, &format!("{}_ALPHA_DOT", c.upper), d, f32_);
            }
        }
        for (upper, c) in &onera {
            if !coefs.iter().any(|k| k.upper == *upper) {
                table(&mut o, &format!("{upper}_STATIC"), &c.c_static, f32_);
            }
            table(&mut o, &format!("{upper}_LINEAR"), &c.c_linear, f32_);
        }
        for (upper, b) in &blocks {
            block_tables(&mut o, upper, b, f32_);
        }
        if let Some((upper, l)) = &levels {
            for (i, v) in l
                .statics
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != l.default)
            {
                table(&mut o, &format!("{upper}_STATIC_LEVEL{i}"), v, f32_);
            }
            for (i, v) in l
                .linears
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != l.default)
            {
                table(&mut o, &format!("{upper}_LINEAR_LEVEL{i}"), v, f32_);
            }
        }
        for (n, w) in &set.ff {
            let upper = upper_of(n).unwrap_or("X");
            let _ = writeln!(
                o,
                "/// Feed-forward network of `{n}` (see the module documentation)."
            );
            let _ = writeln!(
                o,
                "pub static {upper}_FF_{suffix}: Mlp<{ty}, {}, {}, 1> = Mlp {{",
                w.n_inputs, w.n_hidden
            );
            mlp_fields(&mut o, "    ", w, f32_);
            let _ = writeln!(o, "}};");
        }
        for (n, r) in &set.rnn {
            let upper = upper_of(n).unwrap_or("X");
            let w = &r.weights;
            let _ = writeln!(
                o,
                "/// NARX network of `{n}` (see the module documentation)."
            );
            let _ = writeln!(
                o,
                "pub static {upper}_NARX_{suffix}: Narx<{ty}, {}, {}> = Narx {{",
                w.n_inputs, w.n_hidden
            );
            let _ = writeln!(o, "    mlp: Mlp {{");
            mlp_fields(&mut o, "        ", w, f32_);
            let _ = writeln!(o, "    }},");
            let _ = writeln!(o, "    n_features: {},", r.spec.n_features);
            let _ = writeln!(o, "    input_taps: {},", r.spec.input_taps);
            let _ = writeln!(o, "    output_taps: {},", r.spec.output_taps);
            let _ = writeln!(o, "    sample_period_s: NARX_SAMPLE_PERIOD_S_{suffix},");
            let _ = writeln!(o, "}};");
        }
    }
    for (ty, suffix) in [("f64", "F64"), ("f32", "F32")] {
        let t = |name: &str| {
            format!("Table1::<{ty}>::from_const(&ALPHA_RAD_{suffix}, &{name}_{suffix})")
        };
        let x_sep = if lag.is_some() {
            format!("\n        .with_x_sep_table({})", t("X0"))
        } else {
            String::new()
        };
        let variants: Vec<usize> = std::iter::once(usize::MAX)
            .chain(
                levels
                    .iter()
                    .flat_map(|(_, l)| (0..l.names.len()).filter(|i| *i != l.default)),
            )
            .collect();
        for variant in variants {
            let ident = if variant == usize::MAX {
                "AERO_SET".to_string()
            } else {
                format!("AERO_SET_LEVEL{variant}")
            };
            let stat = |upper: &str| match &levels {
                Some((u, _)) if *u == upper && variant != usize::MAX => {
                    format!("{upper}_STATIC_LEVEL{variant}")
                }
                _ => format!("{upper}_STATIC"),
            };
            let linear = |upper: &str| match &levels {
                Some((u, l)) if *u == upper && variant != usize::MAX && !l.linears.is_empty() => {
                    format!("{upper}_LINEAR_LEVEL{variant}")
                }
                _ => format!("{upper}_LINEAR"),
            };
            let _ = writeln!(o);
            if variant == usize::MAX {
                let _ = writeln!(o, "/// The identified model set in {ty}.");
            } else if let Some((_, l)) = &levels {
                let _ = writeln!(
                    o,
                    "/// The model set in {ty} at condition {} = {:?}.",
                    l.key, l.names[variant]
                );
            }
            let _ = writeln!(
                o,
                "pub static {ident}_{suffix}: AeroModelSet<'static, {ty}> = AeroModelSet {{"
            );
            let _ = writeln!(o, "    name: {:?},", set.name);
            let _ = writeln!(o, "    reference_length_m: REFERENCE_LENGTH_M_{suffix},");
            let _ = writeln!(o, "    models: [");
            // One closure per kind: the model of coefficient `upper`, if the kind has one.
            let blk = |upper: &str| -> String {
                blocks
                    .iter()
                    .find(|(u, _)| *u == upper)
                    .map(|(_, b)| block_calls(upper, b, ty, suffix))
                    .unwrap_or_default()
            };
            let kind_qs = |upper: &str| -> Option<String> {
                set.quasi_steady?;
                coefs
                    .iter()
                    .find(|c| c.upper == upper && c.c_alpha_dot.is_some())?;
                Some(format!(
                    "Some(CoefficientModel::new(Dynamics::QuasiSteady(QuasiSteadyParams {{\n            c_static: {},\n            c_q: {},\n            c_alpha_dot: {},\n        }})){x_sep}{})",
                    t(&stat(upper)),
                    t(&format!("{upper}_Q")),
                    t(&format!("{upper}_ALPHA_DOT")),
                    blk(upper)
                ))
            };
            let kind_ss = |upper: &str| -> Option<String> {
                coefs
                    .iter()
                    .find(|c| c.upper == upper && c.c_delta.is_some())?;
                Some(format!(
                    "Some(CoefficientModel::new(Dynamics::SeparationLag(SeparationLagParams {{\n            x0: {},\n            c_static: {},\n            c_delta: {},\n            c_q: {},\n            tau1: TAU1_{suffix},\n            tau2: TAU2_{suffix},\n        }})){})",
                    t("X0"),
                    t(&stat(upper)),
                    t(&format!("{upper}_DELTA")),
                    t(&format!("{upper}_Q")),
                    blk(upper)
                ))
            };
            let kind_ff = |upper: &str| -> Option<String> {
                set.ff.iter().find(|(n, _)| upper_of(n) == Some(upper))?;
                Some(format!(
                    "Some(CoefficientModel::new(Dynamics::FeedForward(&{upper}_FF_{suffix})){x_sep}{})",
                    blk(upper)
                ))
            };
            let kind_rnn = |upper: &str| -> Option<String> {
                set.rnn.iter().find(|(n, _)| upper_of(n) == Some(upper))?;
                Some(format!(
                    "Some(CoefficientModel::new(Dynamics::Recurrent(&{upper}_NARX_{suffix})){x_sep}{})",
                    blk(upper)
                ))
            };
            let kind_onera = |upper: &str| -> Option<String> {
                onera.iter().find(|(u, _)| *u == upper)?;
                let mut v = format!(
                    "Some(CoefficientModel::new(Dynamics::Onera(OneraParams {{\n            c_static: {},\n            c_linear: {},\n",
                    t(&stat(upper)),
                    t(&linear(upper))
                );
                for name in crate::identify::onera::NAMES {
                    let _ = writeln!(
                        v,
                        "            {name}: {upper}_ONERA_{}_{suffix},",
                        name.to_uppercase()
                    );
                }
                v.push_str(&format!("        }})){x_sep}{})", blk(upper)));
                Some(v)
            };
            let kinds: [(&KindFn, bool); 5] = [
                (&kind_qs, set.quasi_steady.is_some()),
                (&kind_ss, set.state_space.is_some()),
                (&kind_ff, !set.ff.is_empty()),
                (&kind_rnn, !set.rnn.is_empty()),
                (&kind_onera, set.onera.is_some()),
            ];
            for (kind, present) in kinds {
                if !present {
                    o.push_str("    None,\n");
                    continue;
                }
                o.push_str("    Some(CoefficientSet {\n");
                for (lower, upper) in COEFS {
                    match kind(upper) {
                        Some(m) => {
                            let _ = writeln!(o, "        {lower}: {m},");
                        }
                        None => {
                            let _ = writeln!(o, "        {lower}: None,");
                        }
                    }
                }
                o.push_str("    }),\n");
            }
            let _ = writeln!(o, "    ],");
            let _ = writeln!(o, "}};");
        }
        let _ = writeln!(o);
        let _ = writeln!(o, "/// The identified model set in {ty}.");
        let _ = writeln!(
            o,
            "pub fn aero_set_{ty}() -> &'static AeroModelSet<'static, {ty}> {{"
        );
        let _ = writeln!(o, "    &AERO_SET_{suffix}");
        let _ = writeln!(o, "}}");
        if let Some((_, l)) = &levels {
            let _ = writeln!(o);
            let _ = writeln!(
                o,
                "/// The model set in {ty} at level `level` of condition `CONDITION_KEY` (`None` for a level"
            );
            let _ = writeln!(o, "/// not in `CONDITION_LEVELS`).");
            let _ = writeln!(
                o,
                "pub fn aero_set_for_level_{ty}(level: &str) -> Option<&'static AeroModelSet<'static, {ty}>> {{"
            );
            let _ = writeln!(o, "    match level {{");
            for (i, n) in l.names.iter().enumerate() {
                if i == l.default {
                    let _ = writeln!(o, "        {n:?} => Some(&AERO_SET_{suffix}),");
                } else {
                    let _ = writeln!(o, "        {n:?} => Some(&AERO_SET_LEVEL{i}_{suffix}),");
                }
            }
            let _ = writeln!(o, "        _ => None,");
            let _ = writeln!(o, "    }}");
            let _ = writeln!(o, "}}");
        }
    }
    if let Some((_, l)) = &levels {
        let _ = writeln!(o);
        let _ = writeln!(o, "/// The run condition the model sets differ in.");
        let _ = writeln!(o, "pub const CONDITION_KEY: &str = {:?};", l.key);
        let _ = writeln!(
            o,
            "/// Its levels (`aero_set_for_level_f64` / `_f32` give each one's set); the default"
        );
        let _ = writeln!(
            o,
            "/// set `AERO_SET_F64` is level {:?}.",
            l.names[l.default]
        );
        let _ = writeln!(
            o,
            "pub static CONDITION_LEVELS: [&str; {}] = [",
            l.names.len()
        );
        for n in &l.names {
            let _ = writeln!(o, "    {n:?},");
        }
        let _ = writeln!(o, "];");
    }
    Ok(o)
}

/// Checks the blocks against the set: known coefficients, one entry each, tables that fit the
/// set's alpha grid (`n_alpha` nodes) and valid parameters. Returns them by upper-case name.
fn check_blocks<'b>(
    set: &'b EmitSet,
    n_alpha: Option<usize>,
) -> anyhow::Result<Vec<(&'static str, &'b Blocks)>> {
    let mut out: Vec<(&'static str, &Blocks)> = Vec::new();
    for b in set.blocks.iter().filter(|b| !b.is_empty()) {
        let Some(&(_, upper)) = COEFS.iter().find(|c| c.0 == b.coefficient) else {
            anyhow::bail!(
                "model.rs: blocks of {:?}: only cl, cd, cm can be emitted",
                b.coefficient
            );
        };
        if out.iter().any(|(u, _)| *u == upper) {
            anyhow::bail!("model.rs: two block sets for {:?}", b.coefficient);
        }
        let needs_grid = b.hysteresis.is_some() || !b.controls.is_empty() || b.damping.is_some();
        let g = match (needs_grid, n_alpha) {
            (true, None) => anyhow::bail!(
                "model.rs: blocks of {:?}: hysteresis, control and damping tables need a table model's alpha grid",
                b.coefficient
            ),
            (_, g) => g.unwrap_or(0),
        };
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if let Some(h) = &b.hysteresis {
            anyhow::ensure!(
                h.alpha_up_rad.is_finite()
                    && h.alpha_down_rad.is_finite()
                    && h.alpha_down_rad <= h.alpha_up_rad,
                "model.rs: hysteresis of {:?}: alpha_down {} must be finite and <= alpha_up {}",
                b.coefficient,
                h.alpha_down_rad,
                h.alpha_up_rad
            );
            anyhow::ensure!(
                h.increment.len() == g && finite(&h.increment),
                "model.rs: hysteresis of {:?}: increment has {} values (finite), the alpha grid {g}",
                b.coefficient,
                h.increment.len()
            );
        }
        for (k, c) in b.controls.iter().enumerate() {
            anyhow::ensure!(
                c.control_index < hialpha_core::flow::MAX_CONTROLS,
                "model.rs: control {k} of {:?}: index {} is not below MAX_CONTROLS",
                b.coefficient,
                c.control_index
            );
            let axis_ok = c.deflection_rad.len() >= 2
                && finite(&c.deflection_rad)
                && c.deflection_rad.windows(2).all(|w| w[1] > w[0]);
            anyhow::ensure!(
                axis_ok,
                "model.rs: control {k} of {:?}: the deflection axis must have >= 2 increasing finite values",
                b.coefficient
            );
            anyhow::ensure!(
                c.increment.len() == g * c.deflection_rad.len() && finite(&c.increment),
                "model.rs: control {k} of {:?}: {} increments (finite) for a {g} x {} grid",
                b.coefficient,
                c.increment.len(),
                c.deflection_rad.len()
            );
        }
        if let Some(t) = &b.damping {
            anyhow::ensure!(
                t.len() == g && finite(t),
                "model.rs: damping of {:?}: {} values (finite), the alpha grid {g}",
                b.coefficient,
                t.len()
            );
        }
        if let Some(d) = b.delay_s {
            anyhow::ensure!(
                d.is_finite() && d >= 0.0,
                "model.rs: delay of {:?} must be finite and >= 0, got {d}",
                b.coefficient
            );
        }
        if let Some((f, z)) = b.filter {
            anyhow::ensure!(
                f.is_finite() && f > 0.0 && z.is_finite() && z >= 0.0,
                "model.rs: filter of {:?}: frequency {f} Hz must be > 0, damping {z} >= 0",
                b.coefficient
            );
        }
        out.push((upper, b));
    }
    Ok(out)
}

fn block_scalars(o: &mut String, upper: &str, b: &Blocks, f32_: bool) {
    if let Some(h) = &b.hysteresis {
        scalar(
            o,
            &format!("Static hysteresis of {upper}: attached -> separated, alpha rising (rad)."),
            &format!("{upper}_HYSTERESIS_ALPHA_UP_RAD"),
            h.alpha_up_rad,
            f32_,
        );
        scalar(
            o,
            &format!("Static hysteresis of {upper}: separated -> attached, alpha falling (rad)."),
            &format!("{upper}_HYSTERESIS_ALPHA_DOWN_RAD"),
            h.alpha_down_rad,
            f32_,
        );
    }
    if let Some(d) = b.delay_s {
        scalar(
            o,
            &format!("Pure time delay of {upper} (s)."),
            &format!("{upper}_DELAY_S"),
            d,
            f32_,
        );
    }
    if let Some((f, z)) = b.filter {
        scalar(
            o,
            &format!("Measurement filter of {upper}: natural frequency (Hz)."),
            &format!("{upper}_FILTER_NATURAL_FREQUENCY_HZ"),
            f,
            f32_,
        );
        scalar(
            o,
            &format!("Measurement filter of {upper}: damping ratio."),
            &format!("{upper}_FILTER_DAMPING_RATIO"),
            z,
            f32_,
        );
    }
}

fn block_tables(o: &mut String, upper: &str, b: &Blocks, f32_: bool) {
    let (ty, suffix) = if f32_ { ("f32", "F32") } else { ("f64", "F64") };
    if let Some(h) = &b.hysteresis {
        table(
            o,
            &format!("{upper}_HYSTERESIS_INCREMENT"),
            &h.increment,
            f32_,
        );
    }
    for (k, c) in b.controls.iter().enumerate() {
        table(
            o,
            &format!("{upper}_CONTROL{k}_DEFLECTION_RAD"),
            &c.deflection_rad,
            f32_,
        );
        table(
            o,
            &format!("{upper}_CONTROL{k}_INCREMENT"),
            &c.increment,
            f32_,
        );
    }
    if !b.controls.is_empty() {
        let _ = writeln!(
            o,
            "/// Control increments of {upper} (see the module documentation)."
        );
        let _ = writeln!(
            o,
            "pub static {upper}_CONTROLS_{suffix}: [ControlIncrement<'static, {ty}>; {}] = [",
            b.controls.len()
        );
        for (k, c) in b.controls.iter().enumerate() {
            let _ = writeln!(
                o,
                "    ControlIncrement {{\n        control_index: {},\n        table: Table2::<{ty}>::from_const(&ALPHA_RAD_{suffix}, &{upper}_CONTROL{k}_DEFLECTION_RAD_{suffix}, &{upper}_CONTROL{k}_INCREMENT_{suffix}),\n    }},",
                c.control_index
            );
        }
        let _ = writeln!(o, "];");
    }
    if let Some(t) = &b.damping {
        table(o, &format!("{upper}_DAMPING"), t, f32_);
    }
}

/// The `.with_*(..)` calls of a coefficient's blocks, in the core's order.
fn block_calls(upper: &str, b: &Blocks, ty: &str, suffix: &str) -> String {
    let mut v = String::new();
    if b.hysteresis.is_some() {
        let _ = write!(
            v,
            "\n        .with_hysteresis(HysteresisParams {{\n            alpha_up_rad: {upper}_HYSTERESIS_ALPHA_UP_RAD_{suffix},\n            alpha_down_rad: {upper}_HYSTERESIS_ALPHA_DOWN_RAD_{suffix},\n            increment: Table1::<{ty}>::from_const(&ALPHA_RAD_{suffix}, &{upper}_HYSTERESIS_INCREMENT_{suffix}),\n        }})"
        );
    }
    if !b.controls.is_empty() {
        let _ = write!(v, "\n        .with_controls(&{upper}_CONTROLS_{suffix})");
    }
    if b.damping.is_some() {
        let _ = write!(
            v,
            "\n        .with_damping(Table1::<{ty}>::from_const(&ALPHA_RAD_{suffix}, &{upper}_DAMPING_{suffix}))"
        );
    }
    if b.delay_s.is_some() {
        let _ = write!(
            v,
            "\n        .with_delay(DelayParams {{ delay_s: {upper}_DELAY_S_{suffix} }})"
        );
    }
    if b.filter.is_some() {
        let _ = write!(
            v,
            "\n        .with_filter(FilterParams {{\n            natural_frequency_hz: {upper}_FILTER_NATURAL_FREQUENCY_HZ_{suffix},\n            damping_ratio: {upper}_FILTER_DAMPING_RATIO_{suffix},\n        }})"
        );
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identify::grid::Grid;
    use crate::identify::tables::{CoefficientTables, Form};

    fn qs() -> TableModel {
        TableModel {
            form: Form::QuasiSteady,
            grid: Grid {
                nodes: vec![0.0, 0.5, 1.0],
            },
            reference_length_m: 0.3,
            coefficients: vec![CoefficientTables {
                name: "cm".into(),
                c_static: vec![0.0, -0.1, -0.3],
                c_q: vec![-1.0; 3],
                c_alpha_dot: vec![0.0; 3],
                c_delta: Vec::new(),
            }],
            lag: None,
        }
    }

    fn set<'a>(m: &'a TableModel, b: Blocks) -> EmitSet<'a> {
        EmitSet {
            name: "t".into(),
            header: vec!["test".into()],
            quasi_steady: Some(m),
            state_space: None,
            onera: None,
            ff: Vec::new(),
            rnn: Vec::new(),
            reference_length_m: 0.3,
            blocks: vec![b],
            levels: None,
        }
    }

    #[test]
    fn no_blocks_is_the_plain_form_and_bad_blocks_are_refused_by_name() {
        let m = qs();
        let plain = render(&set(&m, Blocks::default())).unwrap();
        assert!(!plain.contains("crate::blocks") && !plain.contains(".with_"));
        let good = Blocks {
            coefficient: "cm".into(),
            hysteresis: Some(HysteresisBlock {
                alpha_up_rad: 0.6,
                alpha_down_rad: 0.4,
                increment: vec![0.0, -0.1, 0.0],
            }),
            controls: vec![ControlBlock {
                control_index: 0,
                deflection_rad: vec![-0.5, 0.5],
                increment: vec![-0.1, 0.1, -0.2, 0.2, -0.3, 0.3],
            }],
            damping: Some(vec![-6.0, -4.5, -3.0]),
            delay_s: Some(0.02),
            filter: Some((8.0, 0.6)),
        };
        let text = render(&set(&m, good.clone())).unwrap();
        for s in [
            "use crate::blocks::control::ControlIncrement;",
            "use crate::table::{Table1, Table2};",
            "pub static CM_CONTROLS_F32: [ControlIncrement<'static, f32>; 1] = [",
            ".with_hysteresis(HysteresisParams {",
            ".with_controls(&CM_CONTROLS_F64)",
            ".with_delay(DelayParams { delay_s: CM_DELAY_S_F32 })",
            "pub const CM_FILTER_DAMPING_RATIO_F64: f64 = 0.6;",
            ".with_damping(Table1::<f32>::from_const(&ALPHA_RAD_F32, &CM_DAMPING_F32))",
            "pub static CM_DAMPING_F64: [f64; 3] = [",
        ] {
            assert!(text.contains(s), "{s}");
        }
        let bad = |f: &dyn Fn(&mut Blocks), what: &str| {
            let mut b = good.clone();
            f(&mut b);
            let e = render(&set(&m, b)).unwrap_err().to_string();
            assert!(e.contains(what), "{e}");
        };
        bad(&|b| b.controls[0].control_index = 4, "MAX_CONTROLS");
        bad(
            &|b| b.controls[0].increment.pop().map(drop).unwrap_or(()),
            "3 x 2 grid",
        );
        bad(
            &|b| b.hysteresis.as_mut().unwrap().alpha_down_rad = 0.7,
            "alpha_down",
        );
        bad(&|b| b.delay_s = Some(-1.0), "delay");
        bad(&|b| b.damping = Some(vec![-6.0, f64::NAN, -3.0]), "damping");
        bad(&|b| b.coefficient = "cy".into(), "only cl, cd, cm");
    }
}

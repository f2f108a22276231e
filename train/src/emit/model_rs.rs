//! `model.rs`: an identified model set as Rust source of `static` tables, in exactly the form
//! the core's `core/src/default_model.rs` documents (its "The `model.rs` form" section): a
//! doc header, the `use` lines, scalar `const`s and `static` tables in f64 then f32 (f32 values
//! are the f64 values rounded to nearest, written with `{:?}`), then the `AERO_SET_F64` /
//! `AERO_SET_F32` literals and their accessor functions. The text depends only on the model,
//! so regenerating from the same campaign gives the same bytes.

use crate::identify::tables::TableModel;
use std::fmt::Write as _;

/// What a model.rs holds: the quasi-steady and/or separation-lag models of cl, cd, cm on one
/// grid (the quasi-steady one sharing the lag model's C_q table, its alpha-rate derivative
/// holding the rest of its damping), plus free-text provenance.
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
}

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

/// Renders the model.rs text. Errors when the models do not share a grid and reference length.
pub fn render(set: &EmitSet) -> anyhow::Result<String> {
    let base = set.state_space.or(set.quasi_steady).ok_or_else(|| {
        anyhow::anyhow!("model.rs: no quasi-steady or separation-lag model to emit")
    })?;
    if let (Some(q), Some(s)) = (set.quasi_steady, set.state_space) {
        if q.grid != s.grid || q.reference_length_m != s.reference_length_m {
            anyhow::bail!(
                "model.rs: the quasi-steady and separation-lag models use different grids"
            );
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
    let _ = writeln!(o, "use crate::model::{{CoefficientModel, Dynamics}};");
    if set.quasi_steady.is_some() {
        let _ = writeln!(o, "use crate::quasi_steady::QuasiSteadyParams;");
    }
    if set.state_space.is_some() {
        let _ = writeln!(o, "use crate::separation_lag::SeparationLagParams;");
    }
    let _ = writeln!(o, "use crate::table::Table1;");
    let _ = writeln!(o);
    for f32_ in [false, true] {
        scalar(
            &mut o,
            "Reference length (m) of the tables.",
            "REFERENCE_LENGTH_M",
            base.reference_length_m,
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
    }
    let _ = writeln!(o);
    for f32_ in [false, true] {
        table(&mut o, "ALPHA_RAD", &base.grid.nodes, f32_);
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
    }
    for (ty, suffix) in [("f64", "F64"), ("f32", "F32")] {
        let t = |name: &str| {
            format!("Table1::<{ty}>::from_const(&ALPHA_RAD_{suffix}, &{name}_{suffix})")
        };
        let _ = writeln!(o);
        let _ = writeln!(o, "/// The identified model set in {ty}.");
        let _ = writeln!(
            o,
            "pub static AERO_SET_{suffix}: AeroModelSet<'static, {ty}> = AeroModelSet {{"
        );
        let _ = writeln!(o, "    name: {:?},", set.name);
        let _ = writeln!(o, "    reference_length_m: REFERENCE_LENGTH_M_{suffix},");
        let _ = writeln!(o, "    models: [");
        let mut kinds: Vec<Option<String>> = vec![None; 5];
        if set.quasi_steady.is_some() {
            let mut s = String::from("    Some(CoefficientSet {\n");
            for (lower, upper) in COEFS {
                match coefs
                    .iter()
                    .find(|c| c.upper == upper && c.c_alpha_dot.is_some())
                {
                    Some(_) => {
                        let _ = writeln!(s, "        {lower}: Some(CoefficientModel::new(Dynamics::QuasiSteady(QuasiSteadyParams {{");
                        let _ = writeln!(
                            s,
                            "            c_static: {},",
                            t(&format!("{upper}_STATIC"))
                        );
                        let _ = writeln!(s, "            c_q: {},", t(&format!("{upper}_Q")));
                        let _ = writeln!(
                            s,
                            "            c_alpha_dot: {},",
                            t(&format!("{upper}_ALPHA_DOT"))
                        );
                        if lag.is_some() {
                            let _ = writeln!(s, "        }}))");
                            let _ = writeln!(s, "        .with_x_sep_table({})),", t("X0"));
                        } else {
                            let _ = writeln!(s, "        }}))),");
                        }
                    }
                    None => {
                        let _ = writeln!(s, "        {lower}: None,");
                    }
                }
            }
            s.push_str("    }),\n");
            kinds[0] = Some(s);
        }
        if set.state_space.is_some() {
            let mut s = String::from("    Some(CoefficientSet {\n");
            for (lower, upper) in COEFS {
                match coefs
                    .iter()
                    .find(|c| c.upper == upper && c.c_delta.is_some())
                {
                    Some(_) => {
                        let _ = writeln!(s, "        {lower}: Some(CoefficientModel::new(Dynamics::SeparationLag(SeparationLagParams {{");
                        let _ = writeln!(s, "            x0: {},", t("X0"));
                        let _ = writeln!(
                            s,
                            "            c_static: {},",
                            t(&format!("{upper}_STATIC"))
                        );
                        let _ =
                            writeln!(s, "            c_delta: {},", t(&format!("{upper}_DELTA")));
                        let _ = writeln!(s, "            c_q: {},", t(&format!("{upper}_Q")));
                        let _ = writeln!(s, "            tau1: TAU1_{suffix},");
                        let _ = writeln!(s, "            tau2: TAU2_{suffix},");
                        let _ = writeln!(s, "        }}))),");
                    }
                    None => {
                        let _ = writeln!(s, "        {lower}: None,");
                    }
                }
            }
            s.push_str("    }),\n");
            kinds[1] = Some(s);
        }
        for k in kinds {
            match k {
                Some(s) => o.push_str(&s),
                None => o.push_str("    None,\n"),
            }
        }
        let _ = writeln!(o, "    ],");
        let _ = writeln!(o, "}};");
        let _ = writeln!(o);
        let _ = writeln!(o, "/// The identified model set in {ty}.");
        let _ = writeln!(
            o,
            "pub fn aero_set_{ty}() -> &'static AeroModelSet<'static, {ty}> {{"
        );
        let _ = writeln!(o, "    &AERO_SET_{suffix}");
        let _ = writeln!(o, "}}");
    }
    Ok(o)
}

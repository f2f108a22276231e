//! modelDescription.xml for FMI 2.0 and FMI 3.0, generated from [`VARIABLES`], [`UNITS`],
//! the log categories and the token. The committed files under `modelDescription/` must equal
//! what this produces (a test checks it; `cargo xtask model-description` rewrites them).

use std::fmt::Write;

use crate::logger::CATEGORIES;
use crate::plant::Params;
use crate::token::TOKEN;
use crate::variables::{Causality, Start, VarType, Variability, Variable, UNITS, VARIABLES};

/// The model identifier: the binary's file name and the prefix-free function names.
pub const MODEL_IDENTIFIER: &str = "hialpha_aero";

const DESCRIPTION: &str = "Unsteady aerodynamic coefficients (cl, cd, cm) at high angles of attack from hialpha-core: quasi-steady, Goman-Khrabrov separation lag, neural networks";

/// XML-escape an attribute value.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Shortest decimal that reads back to the same f64 (Rust's `{:?}` for floats).
fn num(x: f64) -> String {
    let s = format!("{x:?}");
    s.strip_suffix(".0").map(str::to_owned).unwrap_or(s)
}

fn start_value(v: &Variable, p: &Params) -> Option<String> {
    use crate::variables::vr;
    match v.start {
        Start::None => None,
        Start::Real(x) => Some(num(x)),
        Start::Integer(i) => Some(i.to_string()),
        Start::FromModel => Some(match v.vr {
            vr::MODEL => p.kind.to_string(),
            vr::REFERENCE_LENGTH_M => num(p.reference_length_m),
            vr::TAU1 => num(p.tau1),
            vr::TAU2 => num(p.tau2),
            _ => unreachable!("no model default for {}", v.name),
        }),
    }
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Independent => "independent",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Parameter => "parameter",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// `initial` as FMI wants it written: exact for parameters, calculated for outputs, absent
/// for inputs and the independent variable.
fn initial(v: &Variable) -> Option<&'static str> {
    match v.causality {
        Causality::Parameter => Some("exact"),
        Causality::Output => Some("calculated"),
        _ => None,
    }
}

fn common_attrs(v: &Variable) -> String {
    let mut a = format!(
        "name=\"{}\" valueReference=\"{}\" causality=\"{}\" variability=\"{}\"",
        v.name,
        v.vr,
        causality(v.causality),
        variability(v.variability)
    );
    if let Some(i) = initial(v) {
        let _ = write!(a, " initial=\"{i}\"");
    }
    let description = if v.vr == crate::variables::vr::MODEL {
        let kinds: Vec<String> = crate::plant::available_kinds()
            .iter()
            .map(|k| k.to_string())
            .collect();
        format!(
            "{} This build (model set \"{}\") provides: {}.",
            v.description,
            crate::model_set::aero_set().name,
            kinds.join(", ")
        )
    } else {
        v.description.to_owned()
    };
    let _ = write!(a, " description=\"{}\"", esc(&description));
    a
}

fn type_attrs(v: &Variable, p: &Params) -> String {
    let mut a = String::new();
    if let Some(u) = v.unit {
        let _ = write!(a, " unit=\"{}\"", esc(u));
    }
    let fmt = |x: f64| {
        if v.ty == VarType::Integer {
            (x as i64).to_string()
        } else {
            num(x)
        }
    };
    if let Some(m) = v.min {
        let _ = write!(a, " min=\"{}\"", fmt(m));
    }
    if let Some(m) = v.max {
        let _ = write!(a, " max=\"{}\"", fmt(m));
    }
    if let Some(s) = start_value(v, p) {
        let _ = write!(a, " start=\"{s}\"");
    }
    a
}

fn unit_definitions(out: &mut String) {
    out.push_str("  <UnitDefinitions>\n");
    for u in UNITS {
        let mut base = String::new();
        for (name, e) in [("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                let _ = write!(base, " {name}=\"{e}\"");
            }
        }
        if u.factor != 1.0 {
            let _ = write!(base, " factor=\"{}\"", num(u.factor));
        }
        let _ = writeln!(
            out,
            "    <Unit name=\"{}\">\n      <BaseUnit{base}/>\n    </Unit>",
            esc(u.name)
        );
    }
    out.push_str("  </UnitDefinitions>\n");
}

fn log_categories(out: &mut String) {
    out.push_str("  <LogCategories>\n");
    for (n, d) in CATEGORIES {
        let _ = writeln!(
            out,
            "    <Category name=\"{n}\" description=\"{}\"/>",
            esc(d)
        );
    }
    out.push_str("  </LogCategories>\n");
}

const DEFAULT_EXPERIMENT: &str =
    "  <DefaultExperiment startTime=\"0\" stopTime=\"10\" stepSize=\"0.001\"/>\n";

fn header(out: &mut String, version: &str, token_attr: &str) {
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str("<!-- Generated by hialpha-fmu from its variable table (fmu/src/variables.rs); do not edit: run `cargo xtask model-description`. -->\n");
    let _ = writeln!(
        out,
        "<fmiModelDescription\n  fmiVersion=\"{version}\"\n  modelName=\"{MODEL_IDENTIFIER}\"\n  {token_attr}=\"{TOKEN}\"\n  description=\"{}\"\n  generationTool=\"hialpha-fmu {}\"\n  variableNamingConvention=\"flat\">",
        esc(DESCRIPTION),
        env!("CARGO_PKG_VERSION")
    );
}

/// The FMI 2.0 modelDescription.xml.
pub fn fmi2() -> String {
    let p = Params::default();
    let mut s = String::new();
    header(&mut s, "2.0", "guid");
    let _ = writeln!(
        s,
        "  <CoSimulation\n    modelIdentifier=\"{MODEL_IDENTIFIER}\"\n    canHandleVariableCommunicationStepSize=\"true\"\n    canInterpolateInputs=\"false\"\n    maxOutputDerivativeOrder=\"0\"\n    canRunAsynchronuously=\"false\"\n    canBeInstantiatedOnlyOncePerProcess=\"false\"\n    canNotUseMemoryManagementFunctions=\"true\"\n    canGetAndSetFMUstate=\"true\"\n    canSerializeFMUstate=\"true\"\n    providesDirectionalDerivative=\"false\"/>"
    );
    unit_definitions(&mut s);
    log_categories(&mut s);
    s.push_str(DEFAULT_EXPERIMENT);
    s.push_str("  <ModelVariables>\n");
    for (i, v) in VARIABLES.iter().enumerate() {
        let ty = match v.ty {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
        };
        let _ = writeln!(
            s,
            "    <!-- index {} -->\n    <ScalarVariable {}>\n      <{ty}{}/>\n    </ScalarVariable>",
            i + 1,
            common_attrs(v),
            type_attrs(v, &p)
        );
    }
    s.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    // No `dependencies` attribute: each output depends on all inputs and parameters.
    for (i, v) in VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
    {
        let _ = writeln!(
            s,
            "      <Unknown index=\"{}\"/> <!-- {} -->",
            i + 1,
            v.name
        );
    }
    s.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for (i, v) in VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
    {
        let _ = writeln!(
            s,
            "      <Unknown index=\"{}\"/> <!-- {} -->",
            i + 1,
            v.name
        );
    }
    s.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    s
}

/// The FMI 3.0 modelDescription.xml.
pub fn fmi3() -> String {
    let p = Params::default();
    let mut s = String::new();
    header(&mut s, "3.0", "instantiationToken");
    let _ = writeln!(
        s,
        "  <CoSimulation\n    modelIdentifier=\"{MODEL_IDENTIFIER}\"\n    canHandleVariableCommunicationStepSize=\"true\"\n    canGetAndSetFMUState=\"true\"\n    canSerializeFMUState=\"true\"\n    providesDirectionalDerivatives=\"false\"\n    providesAdjointDerivatives=\"false\"\n    hasEventMode=\"false\"\n    maxOutputDerivativeOrder=\"0\"\n    providesIntermediateUpdate=\"false\"\n    mightReturnEarlyFromDoStep=\"false\"/>"
    );
    unit_definitions(&mut s);
    log_categories(&mut s);
    s.push_str(DEFAULT_EXPERIMENT);
    s.push_str("  <ModelVariables>\n");
    for v in VARIABLES.iter() {
        let ty = match v.ty {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
        };
        let _ = writeln!(s, "    <{ty} {}{}/>", common_attrs(v), type_attrs(v, &p));
    }
    s.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let _ = writeln!(
            s,
            "    <Output valueReference=\"{}\"/> <!-- {} -->",
            v.vr, v.name
        );
    }
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let _ = writeln!(
            s,
            "    <InitialUnknown valueReference=\"{}\"/> <!-- {} -->",
            v.vr, v.name
        );
    }
    s.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    s
}

/// Relative paths (from the repository root) of the committed files and their content.
pub fn committed_files() -> [(&'static str, String); 2] {
    [
        ("modelDescription/fmi2/modelDescription.xml", fmi2()),
        ("modelDescription/fmi3/modelDescription.xml", fmi3()),
    ]
}

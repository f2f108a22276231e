//! `documentation/index.html` of each FMU, generated like modelDescription.xml from the
//! plant's variable table (names, causality, units, ranges, start values, descriptions) and
//! default experiment, with a page of text on the plant's model choices and sources.

use std::fmt::Write;

use crate::fmu_plant::FmuPlant;
use crate::model_description::{causality, esc, num, start_value, variability};
use crate::variables::VarType;

/// What the aerodynamic FMU computes, its model choices and its sources.
pub const AERO_ABOUT: &str = r#"<h2>What it computes</h2>
<p>The lift, drag and pitching-moment coefficients (<code>cl</code>, <code>cd</code>,
<code>cm</code>) of a wing or aircraft at high angles of attack, from the angle of attack, the
pitch rate, the airspeed and the canard deflection held over each communication step. The
coefficients lag the motion near and past stall (flow separation takes time to develop and to
reattach), so a pitch oscillation through stall draws a hysteresis loop instead of the static
polar. <code>x_sep</code> is the separation point's state: 1 attached, 0 fully separated.</p>
<h2>Model choices (parameter <code>model</code>)</h2>
<ul>
<li><b>0 quasi-steady</b>: static tables in alpha plus rate derivatives; no memory.</li>
<li><b>1 state space</b>: the Goman-Khrabrov separation lag,
<code>tau1 dx/dt + x = x0(alpha - tau2 dalpha/dt)</code>: x_sep relaxes towards its static
value x0 with the time constant <code>tau1</code>, its input delayed by <code>tau2</code>
(both in units of c/V, the reference length over the airspeed), and each coefficient is its
static value plus a term in <code>x - x0</code> and a pitch-rate term.</li>
<li><b>2 feed-forward network</b> and <b>3 recurrent (NARX) network</b>: neural networks trained by
Levenberg-Marquardt with Bayesian regularization on forced-oscillation and ramp runs.</li>
<li><b>4 ONERA</b>: the ONERA dynamic-stall model of Tran and Petot (a first-order attached-flow
part and a second-order response of the stall increment, in reduced time 2Vt/c).</li>
</ul>
<p>The models and their tables are compiled in (<code>hialpha identify</code> writes them; the
default set ships with hialpha-core). A kind the compiled-in set lacks is refused at
initialization with an error message.</p>
<h2>Sources</h2>
<ul>
<li>A. N. Goman and A. N. Khrabrov: the state-space representation of aerodynamic
characteristics at high angles of attack (the separation-lag model, parameters tau1 and
tau2).</li>
<li>D. I. Ignatyev and A. N. Khrabrov (TsAGI): neural-network modelling of unsteady aerodynamic
characteristics at high angles of attack, beside the quasi-steady and state-space models (the
model set and its identification).</li>
<li>K. Sibilski: flight dynamics of agile aircraft at high angles of attack (the ONERA
dynamic-stall model as used here).</li>
</ul>"#;

/// What the aircraft FMU computes, its model choices and its sources.
pub const AIRCRAFT_ABOUT: &str = r#"<h2>What it computes</h2>
<p>The six-degree-of-freedom flight of an agile fighter: rigid-body dynamics in quaternions with
engine dynamics, integrated by fixed-step fourth-order Runge-Kutta of at most 5 ms inside each
communication step. The forces come from strip theory over wing, tail and fin. At
initialization the aircraft is trimmed in steady wings-level flight at
<code>trim_airspeed_m_s</code> and <code>trim_altitude_m</code> (heading north); the outputs
<code>trim_elevator_deg</code> and <code>trim_throttle</code> give that trim, and the inputs'
start values are the trim of the default parameters.</p>
<h2>Model choices (parameter <code>aero_model</code>)</h2>
<ul>
<li><b>0 quasi-steady</b>: each strip's coefficients from its static polar.</li>
<li><b>1 unsteady</b>: each strip carries a Goman-Khrabrov separation lag, so a fast pull to high
alpha (the Cobra) overshoots the static stall and the flow reattaches late on the way down.</li>
</ul>
<h2>Sources</h2>
<ul>
<li>K. Sibilski: flight dynamics of agile aircraft at high angles of attack (the aircraft, its
equations of motion and the manoeuvres it is flown through: Cobra, spin, fire pole,
asymmetric store release).</li>
<li>A. N. Goman and A. N. Khrabrov: the state-space separation-lag model applied per strip.</li>
<li>D. I. Ignatyev and A. N. Khrabrov (TsAGI): unsteady aerodynamic characteristics at high
angles of attack (the aerodynamic models of the hialpha core).</li>
</ul>"#;

/// The whole page for plant `P`, with `about` (HTML) after the variable table.
pub fn html_of<P: FmuPlant>(about: &str) -> String {
    let p = P::default_params();
    let mut o = String::new();
    let id = P::MODEL_IDENTIFIER;
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{id}</title>\n\
         <style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}}\
         table{{border-collapse:collapse}}td,th{{border:1px solid #aaa;padding:.2em .5em;text-align:left;vertical-align:top}}</style>\n\
         </head>\n<body>\n<h1>{id}</h1>\n<p>{}</p>\n",
        esc(P::DESCRIPTION)
    );
    let (stop, step) = P::DEFAULT_EXPERIMENT;
    let _ = writeln!(
        o,
        "<p>FMI 2.0 and 3.0 co-simulation; GUID / instantiationToken <code>{}</code>. Default \
         experiment: 0 to {} s, communication step {} s.</p>",
        P::TOKEN,
        num(stop),
        num(step)
    );
    o.push_str("<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>value reference</th><th>causality</th><th>variability</th><th>type</th><th>unit</th><th>range</th><th>start</th><th>description</th></tr>\n");
    for v in P::VARIABLES {
        let ty = match v.ty {
            VarType::Real => "Real / Float64",
            VarType::Integer => "Integer / Int32",
        };
        let bound = |b: Option<f64>| b.map(num).unwrap_or_default();
        let range = match (v.min, v.max) {
            (None, None) => String::new(),
            (lo, hi) => format!("{} .. {}", bound(lo), bound(hi)),
        };
        let _ = writeln!(
            o,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{ty}</td><td>{}</td><td>{range}</td><td>{}</td><td>{}</td></tr>",
            v.name,
            v.vr,
            causality(v.causality),
            variability(v.variability),
            esc(v.unit.unwrap_or("")),
            start_value::<P>(v, &p).unwrap_or_default(),
            esc(&P::xml_description(v))
        );
    }
    o.push_str("</table>\n<h2>Units</h2>\n<table>\n<tr><th>unit</th><th>in SI</th></tr>\n");
    for u in P::UNITS {
        let mut si = Vec::new();
        for (n, e) in [("m", u.m), ("s", u.s), ("rad", u.rad)] {
            match e {
                0 => {}
                1 => si.push(n.to_owned()),
                _ => si.push(format!("{n}^{e}")),
            }
        }
        let factor = if u.factor == 1.0 {
            String::new()
        } else {
            format!("{} ", num(u.factor))
        };
        let _ = writeln!(
            o,
            "<tr><td>{}</td><td>{factor}{}</td></tr>",
            esc(u.name),
            si.join(" ")
        );
    }
    o.push_str("</table>\n");
    o.push_str(about);
    o.push_str("\n</body>\n</html>\n");
    o
}

/// The aerodynamic FMU's page.
pub fn aero() -> String {
    html_of::<crate::plant::Plant>(AERO_ABOUT)
}

/// The aircraft FMU's page.
pub fn aircraft() -> String {
    html_of::<crate::aircraft_plant::Plant>(AIRCRAFT_ABOUT)
}

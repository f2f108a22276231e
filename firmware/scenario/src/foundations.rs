//! Run `fnd`: the core's foundations, before any model — 1-D and 2-D table lookups (inside
//! and beyond the tables), the reduced rates of the flow sample, and the `libm` functions the
//! models use (through [`Real`]), on every sample of the motion.
//!
//! The tables are synthetic test data, not a measured airfoil: a lift curve with slope
//! 0.9 * 2 pi per rad up to 12 deg, a stall break to 0.78 at 18 deg and a slow rise beyond, on
//! -10 .. 30 deg; and a control-increment grid `dC(alpha, delta) = 0.9 delta (1 - alpha/0.6)`
//! on alpha -10..30 deg by delta -20..20 deg.

use core::fmt::Write;

use hialpha_core::table::{Table1, Table2};
use hialpha_core::Real;

use crate::motion::{self, STEPS};
use crate::record::Recorder;
use crate::{Failure, ScenarioError};

/// Printed tag of this run.
pub const TAG: &str = "fnd";

/// Chord (m) used for the reduced rates.
const CHORD_M: f32 = 0.457;

const fn deg_to_rad<const N: usize>(deg: [f32; N]) -> [f32; N] {
    let mut out = [0.0; N];
    let mut i = 0;
    while i < N {
        out[i] = deg[i] * (core::f32::consts::PI / 180.0);
        i += 1;
    }
    out
}

pub(crate) const CL_ALPHA_RAD: [f32; 17] = deg_to_rad([
    -10.0, -7.5, -5.0, -2.5, 0.0, 2.5, 5.0, 7.5, 10.0, 12.0, 14.0, 16.0, 18.0, 21.0, 24.0, 27.0,
    30.0,
]);
pub(crate) const CL_STATIC: [f32; 17] = [
    -0.98, -0.74, -0.49, -0.25, 0.0, 0.25, 0.49, 0.74, 0.98, 1.18, 1.12, 0.92, 0.78, 0.80, 0.86,
    0.93, 1.0,
];
pub(crate) const DC_ALPHA_RAD: [f32; 5] = deg_to_rad([-10.0, 0.0, 10.0, 20.0, 30.0]);
pub(crate) const DC_DELTA_RAD: [f32; 3] = deg_to_rad([-20.0, 0.0, 20.0]);
pub(crate) const DC_GRID: [f32; 15] = {
    let mut z = [0.0; 15];
    let mut i = 0;
    while i < 5 {
        let mut j = 0;
        while j < 3 {
            z[i * 3 + j] = 0.9 * DC_DELTA_RAD[j] * (1.0 - DC_ALPHA_RAD[i] / 0.6);
            j += 1;
        }
        i += 1;
    }
    z
};

/// Runs [`STEPS`] samples through the foundations and records one line per sample.
pub fn run<W: Write>(rec: &mut Recorder<'_, W>) -> Result<(), ScenarioError> {
    let fail = |step, what| ScenarioError {
        run: TAG,
        step,
        what,
    };
    let cl = Table1::new(&CL_ALPHA_RAD, &CL_STATIC).map_err(|e| fail(0, Failure::Table(e)))?;
    let dc = Table2::new(&DC_ALPHA_RAD, &DC_DELTA_RAD, &DC_GRID)
        .map_err(|e| fail(0, Failure::Table(e)))?;
    for i in 0..STEPS {
        let s = motion::sample(i);
        s.check_finite().map_err(|e| fail(i, Failure::Step(e)))?;
        let (red, flags) = s.reduced(CHORD_M);
        let l = cl.eval(s.alpha_rad);
        // A deflection schedule that sweeps past the grid's +-20 deg.
        let delta = 0.4 * Real::sin(0.5 * s.alpha_rad * 10.0);
        let d = dc.eval(s.alpha_rad, delta);
        let mut f = flags.0;
        if l.clamped || d.clamped {
            f |= hialpha_core::Flags::TABLE_CLAMPED.0;
        }
        // The libm functions the models rely on, on arguments spanning their ranges.
        let x = l.value;
        let math = [
            ("exp", Real::exp(-red.c_over_v_s * 40.0)),
            ("expm1", Real::exp_m1(red.alpha_dot_hat)),
            ("tanh", Real::tanh(3.0 * x - 1.0)),
            ("sqrt", Real::sqrt(s.airspeed_m_s)),
            ("ln", Real::ln(1.5 + x)),
            ("atan2", Real::atan2(red.q_hat, x)),
            ("asin", Real::asin(Real::clamp_to(x - 0.2, -1.0, 1.0))),
            ("pow", Real::powf(1.0 + red.c_over_v_s, 2.5)),
            ("floor", Real::floor(s.alpha_rad * 57.0)),
        ];
        let head = [
            ("cl", l.value),
            ("dcl", l.slope),
            ("ctl", d.value),
            ("qh", red.q_hat),
            ("adh", red.alpha_dot_hat),
            ("cv", red.c_over_v_s),
        ];
        let mut values = [("", 0.0f32); 15];
        for (dst, src) in values.iter_mut().zip(head.iter().chain(math.iter())) {
            *dst = *src;
        }
        rec.step(TAG, i, &values, f)
            .map_err(|_| fail(i, Failure::Output))?;
    }
    rec.end_run(TAG).map_err(|_| fail(STEPS, Failure::Output))
}

//! Control-surface increment: `dC = T(alpha, delta)`, a [`Table2`] over alpha (rad) and the
//! deflection (rad) of one control, added to the coefficient. Controls are addressed by their
//! index in [`crate::flow::FlowSample::controls_rad`] (for [`crate::aero::AeroModel`]: 0 is the
//! canard). Outside the grid the table is clamped and the step is flagged `TABLE_CLAMPED`.

use crate::flow::MAX_CONTROLS;
use crate::real::Real;
use crate::table::Table2;

/// One control's increment table.
#[derive(Clone, Copy, Debug)]
pub struct ControlIncrement<'a, F> {
    /// Index of the deflection in the sample's `controls_rad` (< [`MAX_CONTROLS`]).
    pub control_index: usize,
    /// `dC(alpha_rad, deflection_rad)`, x axis alpha, y axis deflection.
    pub table: Table2<'a, F>,
}

impl<'a, F: Real> ControlIncrement<'a, F> {
    /// An increment of control `control_index`; `None` when the index is not below
    /// [`MAX_CONTROLS`].
    pub const fn new(control_index: usize, table: Table2<'a, F>) -> Option<Self> {
        if control_index < MAX_CONTROLS {
            Some(ControlIncrement {
                control_index,
                table,
            })
        } else {
            None
        }
    }

    /// True when the control index is valid.
    pub fn is_valid(&self) -> bool {
        self.control_index < MAX_CONTROLS
    }

    /// The increment for `alpha_rad` and the sample's deflections, and whether it was clamped.
    /// An invalid index (not constructible by [`ControlIncrement::new`]) gives no increment.
    #[inline]
    pub fn eval(&self, alpha_rad: F, controls_rad: &[F; MAX_CONTROLS]) -> (F, bool) {
        match controls_rad.get(self.control_index) {
            Some(&d) => {
                let l = self.table.eval(alpha_rad, d);
                (l.value, l.clamped)
            }
            None => (F::ZERO, false),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_increment_of_the_named_control() {
        let a = [0.0, 1.0];
        let d = [-0.5, 0.5];
        let z = [-0.1, 0.1, -0.3, 0.3]; // dC = (0.2 + 0.4 alpha) delta
        let c = ControlIncrement::new(1, Table2::new(&a, &d, &z).unwrap()).unwrap();
        let (v, clamped) = c.eval(0.5, &[9.0, 0.25, 0.0, 0.0]);
        assert!(!clamped);
        assert!((v - 0.4 * 0.25).abs() < 1e-15);
        assert!(c.eval(0.5, &[0.0, 2.0, 0.0, 0.0]).1);
        assert!(ControlIncrement::new(MAX_CONTROLS, Table2::new(&a, &d, &z).unwrap()).is_none());
    }
}

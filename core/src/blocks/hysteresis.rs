//! Static hysteresis: two flow branches switched by alpha alone, whatever the rate. The flow
//! is attached until alpha reaches `alpha_up` (rising), then separated until alpha falls to
//! `alpha_down` (`alpha_down <= alpha_up`). On the separated branch an increment
//! `dC(alpha)` (a [`Table1`]) is added to the coefficient; `x_sep` is 1 attached, 0 separated.
//! The initial (steady) branch at an alpha inside the bistable band `[alpha_down, alpha_up)` is
//! the attached one (the state reached by a quasi-static increase of alpha from below).

use crate::real::Real;
use crate::serial::Codec;
use crate::table::Table1;

/// Switching angles and the separated-branch increment.
#[derive(Clone, Copy, Debug)]
pub struct HysteresisParams<'a, F> {
    /// Attached -> separated when alpha rises to this angle (rad).
    pub alpha_up_rad: F,
    /// Separated -> attached when alpha falls to this angle (rad), `<= alpha_up_rad`.
    pub alpha_down_rad: F,
    /// Increment of the coefficient on the separated branch, function of alpha (rad).
    pub increment: Table1<'a, F>,
}

/// Which branch the flow is on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HysteresisState {
    /// True on the separated branch.
    pub separated: bool,
}

impl HysteresisState {
    pub(crate) fn codec<F, C: Codec<F>>(&mut self, c: &mut C) {
        c.flag(&mut self.separated);
    }
}

impl<F: Real> HysteresisParams<'_, F> {
    /// True when both angles are finite and `alpha_down <= alpha_up`.
    pub fn is_valid(&self) -> bool {
        self.alpha_up_rad.is_finite()
            && self.alpha_down_rad.is_finite()
            && self.alpha_down_rad <= self.alpha_up_rad
    }

    /// The steady branch at `alpha_rad` (see the module documentation).
    pub fn initial(&self, alpha_rad: F) -> HysteresisState {
        HysteresisState {
            separated: alpha_rad >= self.alpha_up_rad,
        }
    }

    /// Switches the branch for the new `alpha_rad`.
    #[inline]
    pub fn update(&self, st: &mut HysteresisState, alpha_rad: F) {
        if st.separated {
            if alpha_rad <= self.alpha_down_rad {
                st.separated = false;
            }
        } else if alpha_rad >= self.alpha_up_rad {
            st.separated = true;
        }
    }

    /// `(increment, x_sep, clamped)` on the current branch.
    #[inline]
    pub fn output(&self, st: &HysteresisState, alpha_rad: F) -> (F, F, bool) {
        if st.separated {
            let l = self.increment.eval(alpha_rad);
            (l.value, F::ZERO, l.clamped)
        } else {
            (F::ZERO, F::ONE, false)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switches_up_and_down_at_its_two_angles() {
        let x = [0.0, 1.0];
        let y = [-0.2, -0.2];
        let p = HysteresisParams {
            alpha_up_rad: 0.5,
            alpha_down_rad: 0.3,
            increment: Table1::new(&x, &y).unwrap(),
        };
        assert!(p.is_valid());
        let mut st = p.initial(0.4);
        assert!(!st.separated);
        let path = [0.45, 0.49, 0.5, 0.45, 0.31, 0.3, 0.4, 0.49];
        let expect = [false, false, true, true, true, false, false, false];
        for (&a, &e) in path.iter().zip(&expect) {
            p.update(&mut st, a);
            assert_eq!(st.separated, e, "alpha {a}");
            let (inc, x, _) = p.output(&st, a);
            assert_eq!((inc, x), if e { (-0.2, 0.0) } else { (0.0, 1.0) });
        }
        assert!(p.initial(0.5).separated);
    }
}

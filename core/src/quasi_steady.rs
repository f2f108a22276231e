//! Quasi-steady derivative model (Ignatyev & Khrabrov's Eq. 1, with every coefficient tabulated
//! against the angle of attack):
//!
//! `C = C_st(alpha) + C_q(alpha) q_hat + C_alphadot(alpha) alphadot_hat`,
//! `q_hat = q c / (2V)`, `alphadot_hat = alphadot c / (2V)` (dimensionless), alpha in rad.
//!
//! This is the model flight simulators use today: it has no state, so its response to a
//! motion is fixed by the instantaneous alpha and rates. Control-surface effects are added by
//! [`crate::blocks::control`] increments in a [`crate::model::CoefficientModel`].

use crate::real::Real;
use crate::table::Table1;

/// Tables of the quasi-steady model, each a function of alpha (rad).
#[derive(Clone, Copy, Debug)]
pub struct QuasiSteadyParams<'a, F> {
    /// Static coefficient C_st(alpha).
    pub c_static: Table1<'a, F>,
    /// Pitch-rate derivative dC/d(q_hat) (per unit q_hat).
    pub c_q: Table1<'a, F>,
    /// Alpha-rate derivative dC/d(alphadot_hat) (per unit alphadot_hat).
    pub c_alpha_dot: Table1<'a, F>,
}

impl<F: Real> QuasiSteadyParams<'_, F> {
    /// The coefficient at `alpha_rad` with reduced rates `q_hat`, `alpha_dot_hat`; the bool
    /// is true when alpha lay outside a table (each table was then evaluated at its end).
    #[inline]
    pub fn eval(&self, alpha_rad: F, q_hat: F, alpha_dot_hat: F) -> (F, bool) {
        // One search serves every table on the same abscissa.
        let p = self.c_static.position(alpha_rad);
        let st = self.c_static.at(&p);
        let cq = self.c_q.eval_at(&self.c_static, &p, alpha_rad);
        let cad = self.c_alpha_dot.eval_at(&self.c_static, &p, alpha_rad);
        (
            st.value + cq.value * q_hat + cad.value * alpha_dot_hat,
            st.clamped || cq.clamped || cad.clamped,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_the_linear_sum_of_its_tables() {
        let x = [-1.0, 1.0];
        let st = [0.0, 2.0]; // C_st = alpha + 1
        let q = [-3.0, -3.0];
        let ad = [1.0, 3.0]; // 2 + alpha
        let p = QuasiSteadyParams {
            c_static: Table1::new(&x, &st).unwrap(),
            c_q: Table1::new(&x, &q).unwrap(),
            c_alpha_dot: Table1::new(&x, &ad).unwrap(),
        };
        let (c, clamped) = p.eval(0.5, 0.1, 0.2);
        assert!(!clamped);
        assert!((c - (1.5 - 0.3 + 2.5 * 0.2)).abs() < 1e-15);
        assert!(p.eval(2.0, 0.0, 0.0).1);
    }
}

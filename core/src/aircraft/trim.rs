//! Trim: steady wings-level flight and the steady coordinated level turn.
//!
//! Both are root-finding problems on the equilibrium derivative of the aircraft (every strip
//! at its static separation, steady downwash, engine at its steady spool speed), solved by
//! Newton's method with a forward-difference Jacobian and a halving line search, within the
//! unknowns' bounds. A steady turn here: level (gamma = 0), zero sideslip, turn rate
//! `psi_dot` given; body rates `psi_dot (-sin theta, sin phi cos theta, cos phi cos theta)`;
//! pitch from the level-flight condition `tan theta = tan alpha cos phi` (beta = 0).

use super::eom;
use super::{Aircraft, AircraftError, AircraftState, Controls, InitialCondition, STATE_LEN};
use crate::real::Real;

/// Why trim failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrimError {
    /// Newton's method did not bring the residual below tolerance (no trim within the
    /// control limits, or too far from the initial guess); the residual reached is given.
    NotConverged(f64),
    /// The Jacobian was singular (an unknown has no effect, e.g. a saturated control).
    Singular,
    /// The aircraft refused the trimmed state.
    Aircraft(AircraftError),
}

impl core::fmt::Display for TrimError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            TrimError::NotConverged(r) => write!(f, "trim did not converge (residual {r:.3e})"),
            TrimError::Singular => f.write_str("trim Jacobian singular (a control saturated?)"),
            TrimError::Aircraft(e) => write!(f, "trim state refused: {e}"),
        }
    }
}

/// A trimmed flight condition.
#[derive(Clone, Copy, Debug)]
pub struct TrimPoint<F> {
    /// The state (separation and engine at equilibrium).
    pub state: AircraftState<F>,
    /// The trim controls.
    pub controls: Controls<F>,
    /// Largest residual acceleration left (m/s^2 or rad/s^2).
    pub residual: F,
}

/// Solve `r(x) = 0` for N unknowns within `[lo, hi]` by damped Newton iteration.
pub fn newton<F: Real, const N: usize>(
    mut x: [F; N],
    lo: [F; N],
    hi: [F; N],
    mut r: impl FnMut(&[F; N]) -> [F; N],
) -> Result<([F; N], F), TrimError> {
    let tol = F::EPSILON.sqrt();
    let inf_norm = |v: &[F; N]| v.iter().fold(F::ZERO, |m, a| m.max(a.abs()));
    let clamp = |v: &mut [F; N]| {
        for i in 0..N {
            v[i] = v[i].clamp_to(lo[i], hi[i]);
        }
    };
    clamp(&mut x);
    let mut rx = r(&x);
    for _ in 0..60 {
        let n0 = inf_norm(&rx);
        if !n0.is_finite() {
            return Err(TrimError::NotConverged(f64::INFINITY));
        }
        if n0 < tol {
            return Ok((x, n0));
        }
        // Jacobian by forward differences; a step that would leave the bounds goes backwards.
        let mut jac = [[F::ZERO; N]; N];
        for j in 0..N {
            let h = F::from_f64(1e-6) * x[j].abs().max(F::ONE);
            let mut xp = x;
            let step = if x[j] + h > hi[j] { -h } else { h };
            xp[j] += step;
            let rp = r(&xp);
            for i in 0..N {
                jac[i][j] = (rp[i] - rx[i]) / step;
            }
        }
        let dx = solve_linear(jac, rx).ok_or(TrimError::Singular)?;
        let mut lambda = F::ONE;
        let mut accepted = false;
        for _ in 0..12 {
            let mut xn = x;
            for i in 0..N {
                xn[i] -= lambda * dx[i];
            }
            clamp(&mut xn);
            let rn = r(&xn);
            if inf_norm(&rn) < n0 {
                x = xn;
                rx = rn;
                accepted = true;
                break;
            }
            lambda *= F::HALF;
        }
        if !accepted {
            return Err(TrimError::NotConverged(n0.to_f64()));
        }
    }
    let n = inf_norm(&rx);
    if n < tol {
        Ok((x, n))
    } else {
        Err(TrimError::NotConverged(n.to_f64()))
    }
}

/// Gaussian elimination with partial pivoting; `None` when singular.
#[allow(clippy::needless_range_loop)]
fn solve_linear<F: Real, const N: usize>(mut a: [[F; N]; N], mut b: [F; N]) -> Option<[F; N]> {
    for col in 0..N {
        let mut piv = col;
        for row in col + 1..N {
            if a[row][col].abs() > a[piv][col].abs() {
                piv = row;
            }
        }
        if !(a[piv][col].abs() > F::ZERO) || !a[piv][col].is_finite() {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..N {
            let f = a[row][col] / a[col][col];
            for k in col..N {
                let v = a[col][k];
                a[row][k] -= f * v;
            }
            let v = b[col];
            b[row] -= f * v;
        }
    }
    let mut x = [F::ZERO; N];
    for col in (0..N).rev() {
        let mut s = b[col];
        for k in col + 1..N {
            s -= a[col][k] * x[k];
        }
        x[col] = s / a[col][col];
    }
    if x.iter().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}

fn deg<F: Real>(d: f64) -> F {
    F::from_f64(d * core::f64::consts::PI / 180.0)
}

impl<F: Real> Aircraft<F> {
    fn trim_state(
        &self,
        ic: &InitialCondition<F>,
        c: &Controls<F>,
    ) -> Result<AircraftState<F>, TrimError> {
        self.initial_state(ic, c).map_err(TrimError::Aircraft)
    }

    /// Steady wings-level flight at `airspeed_m_s`, `altitude_m`, flight-path angle 0,
    /// heading `psi_rad`, stores `attached`: unknowns alpha, elevator, throttle.
    pub fn trim_level(
        &self,
        airspeed_m_s: F,
        altitude_m: F,
        psi_rad: F,
        attached: u32,
    ) -> Result<TrimPoint<F>, TrimError> {
        let lim = self.data().limits;
        let build = |u: &[F; 3]| {
            let ic = InitialCondition {
                airspeed_m_s,
                alpha_rad: u[0],
                theta_rad: u[0],
                psi_rad,
                altitude_m,
                stores_attached: attached,
                ..Default::default()
            };
            let c = Controls {
                elevator_rad: u[1],
                throttle: u[2],
                ..Default::default()
            };
            (ic, c)
        };
        let mass = self
            .mass_properties(attached)
            .map_err(|e| TrimError::Aircraft(e.into()))?;
        let resid = |u: &[F; 3]| {
            let (ic, c) = build(u);
            match self.trim_state(&ic, &c) {
                Ok(s) => {
                    let d = self.equilibrium_derivative(&s.x, &c, &mass, attached);
                    [d[eom::VEL], d[eom::VEL + 2], d[eom::RATE + 1]]
                }
                Err(_) => [F::MAX; 3],
            }
        };
        let (u, res) = newton(
            [deg(4.0), F::ZERO, F::from_f64(0.5)],
            [deg(-10.0), lim.elevator_rad[0], F::ZERO],
            [deg(40.0), lim.elevator_rad[1], F::ONE],
            resid,
        )?;
        let (ic, c) = build(&u);
        Ok(TrimPoint {
            state: self.trim_state(&ic, &c)?,
            controls: c,
            residual: res,
        })
    }

    /// Steady level turn at turn rate `psi_dot_rad_s` (positive: to the right), zero sideslip:
    /// unknowns alpha, bank, elevator, aileron, rudder, throttle.
    pub fn trim_turn(
        &self,
        airspeed_m_s: F,
        altitude_m: F,
        psi_dot_rad_s: F,
        attached: u32,
    ) -> Result<TrimPoint<F>, TrimError> {
        let lim = self.data().limits;
        let build = |u: &[F; 6]| {
            let (alpha, phi) = (u[0], u[1]);
            let theta = (alpha.sin() * phi.cos()).atan2(alpha.cos());
            let rates = [
                -psi_dot_rad_s * theta.sin(),
                psi_dot_rad_s * phi.sin() * theta.cos(),
                psi_dot_rad_s * phi.cos() * theta.cos(),
            ];
            let ic = InitialCondition {
                airspeed_m_s,
                alpha_rad: alpha,
                phi_rad: phi,
                theta_rad: theta,
                rates_rad_s: rates,
                altitude_m,
                stores_attached: attached,
                ..Default::default()
            };
            let c = Controls {
                elevator_rad: u[2],
                aileron_rad: u[3],
                rudder_rad: u[4],
                throttle: u[5],
            };
            (ic, c)
        };
        let mass = self
            .mass_properties(attached)
            .map_err(|e| TrimError::Aircraft(e.into()))?;
        let resid = |u: &[F; 6]| {
            let (ic, c) = build(u);
            match self.trim_state(&ic, &c) {
                Ok(s) => {
                    let d = self.equilibrium_derivative(&s.x, &c, &mass, attached);
                    let mut out = [F::ZERO; 6];
                    out[..3].copy_from_slice(&d[eom::VEL..eom::VEL + 3]);
                    out[3..].copy_from_slice(&d[eom::RATE..eom::RATE + 3]);
                    out
                }
                Err(_) => [F::MAX; 6],
            }
        };
        let g = F::from_f64(eom::GRAVITY_M_S2);
        let phi0 = (psi_dot_rad_s * airspeed_m_s / g).atan2(F::ONE);
        let (u, res) = newton(
            [deg(6.0), phi0, F::ZERO, F::ZERO, F::ZERO, F::from_f64(0.6)],
            [
                deg(-10.0),
                deg(-85.0),
                lim.elevator_rad[0],
                lim.aileron_rad[0],
                lim.rudder_rad[0],
                F::ZERO,
            ],
            [
                deg(45.0),
                deg(85.0),
                lim.elevator_rad[1],
                lim.aileron_rad[1],
                lim.rudder_rad[1],
                F::ONE,
            ],
            resid,
        )?;
        let (ic, c) = build(&u);
        let _ = STATE_LEN;
        Ok(TrimPoint {
            state: self.trim_state(&ic, &c)?,
            controls: c,
            residual: res,
        })
    }
}

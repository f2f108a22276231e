//! Thrust vectoring: a nozzle (or paddles) that turns the thrust line in pitch and yaw.
//!
//! The flight control system drives the nozzle from the existing elevator and rudder
//! commands, so the pilot's (and the FMU's, the C ABI's) four controls stay as they are:
//!
//! * nozzle pitch `dp = f_e lim_p`, with `f_e = e / |e_max|` for `e >= 0` and
//!   `f_e = e / |e_min|` for `e < 0` (e the limited elevator, so full stick in either
//!   direction is full nozzle travel even when the elevator travel is asymmetric);
//! * nozzle yaw `dy = f_r lim_y`, `f_r` the rudder fraction of its travel likewise.
//!
//! Signs follow the controls: positive `dp` (like a trailing-edge-down elevator) pitches the
//! nose down, positive `dy` (like a positive rudder) yaws the nose right. For a nozzle aft
//! of the cg that is a thrust line turned up and to the left:
//!
//! `t = (cos dp cos dy, -cos dp sin dy, -sin dp)` (unit, body axes),
//!
//! the thrust force is `T t` at the thrust point and its moment about the cg `r x T t`.
//! With both limits zero (the default) the aircraft has no vectoring and the thrust acts
//! along +x body exactly as before (the same floating-point operations: the step does not
//! even evaluate `t`).

use super::vector::Vec3;
use super::ControlLimits;
use crate::real::Real;

/// Largest accepted nozzle deflection limit (rad): 30 deg, beyond any flown nozzle.
pub const MAX_NOZZLE_LIMIT_RAD: f64 = 30.0 * core::f64::consts::PI / 180.0;

/// Nozzle deflection limits (rad, each >= 0). Zero: no thrust vectoring.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ThrustVectoring<F> {
    /// Largest nozzle pitch deflection, either direction (rad).
    pub pitch_limit_rad: F,
    /// Largest nozzle yaw deflection, either direction (rad).
    pub yaw_limit_rad: F,
}

impl<F: Real> ThrustVectoring<F> {
    /// True when the aircraft vectors its thrust at all.
    #[inline]
    pub fn is_active(&self) -> bool {
        self.pitch_limit_rad != F::ZERO || self.yaw_limit_rad != F::ZERO
    }

    /// Both limits finite and in [0, [`MAX_NOZZLE_LIMIT_RAD`]].
    pub fn is_valid(&self) -> bool {
        let max = F::from_f64(MAX_NOZZLE_LIMIT_RAD);
        [self.pitch_limit_rad, self.yaw_limit_rad]
            .iter()
            .all(|l| l.is_finite() && *l >= F::ZERO && *l <= max)
    }

    /// Nozzle (pitch, yaw) deflections (rad) for limited elevator and rudder deflections.
    pub fn deflections(&self, limits: &ControlLimits<F>, elevator_rad: F, rudder_rad: F) -> (F, F) {
        (
            fraction(elevator_rad, &limits.elevator_rad) * self.pitch_limit_rad,
            fraction(rudder_rad, &limits.rudder_rad) * self.yaw_limit_rad,
        )
    }

    /// Unit thrust direction in body axes for limited elevator and rudder deflections.
    pub fn direction(&self, limits: &ControlLimits<F>, elevator_rad: F, rudder_rad: F) -> Vec3<F> {
        let (dp, dy) = self.deflections(limits, elevator_rad, rudder_rad);
        let (cp, sp) = (dp.cos(), dp.sin());
        let (cy, sy) = (dy.cos(), dy.sin());
        [cp * cy, -cp * sy, -sp]
    }
}

/// Fraction of the travel `[min, max]` that `v` uses: `v / max` above zero, `v / |min|`
/// below, 0 for a side with no travel; limited to [-1, 1].
fn fraction<F: Real>(v: F, travel: &[F; 2]) -> F {
    let side = if v >= F::ZERO { travel[1] } else { -travel[0] };
    if !(side > F::ZERO) {
        return F::ZERO;
    }
    (v / side).clamp_to(-F::ONE, F::ONE)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEG: f64 = core::f64::consts::PI / 180.0;

    fn limits() -> ControlLimits<f64> {
        ControlLimits {
            elevator_rad: [-35.0 * DEG, 15.0 * DEG],
            aileron_rad: [-25.0 * DEG, 25.0 * DEG],
            rudder_rad: [-25.0 * DEG, 25.0 * DEG],
        }
    }

    #[test]
    fn full_commands_give_full_nozzle_travel_on_both_sides() {
        let tv = ThrustVectoring {
            pitch_limit_rad: 20.0 * DEG,
            yaw_limit_rad: 15.0 * DEG,
        };
        let l = limits();
        let (p, y) = tv.deflections(&l, -35.0 * DEG, 25.0 * DEG);
        assert!((p + 20.0 * DEG).abs() < 1e-15 && (y - 15.0 * DEG).abs() < 1e-15);
        let (p, y) = tv.deflections(&l, 15.0 * DEG, -12.5 * DEG);
        assert!((p - 20.0 * DEG).abs() < 1e-15 && (y + 7.5 * DEG).abs() < 1e-15);
    }

    #[test]
    fn direction_is_unit_and_turns_the_nose_the_way_the_controls_do() {
        let tv = ThrustVectoring {
            pitch_limit_rad: 20.0 * DEG,
            yaw_limit_rad: 20.0 * DEG,
        };
        let l = limits();
        // Nose-up elevator and right rudder: for a nozzle aft of the cg (r = (-6, 0, 0)),
        // the moment r x t must be nose up (My > 0) and nose right (Mn > 0).
        let t = tv.direction(&l, -20.0 * DEG, 10.0 * DEG);
        let n = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
        assert!((n - 1.0).abs() < 1e-15);
        let r = [-6.0, 0.0, 0.0];
        let m = super::super::vector::cross(r, t);
        assert!(m[1] > 0.0 && m[2] > 0.0, "{m:?}");
        assert!(ThrustVectoring::<f64>::default().direction(&l, 0.1, 0.2) == [1.0, 0.0, 0.0]);
    }

    #[test]
    fn validity() {
        assert!(!ThrustVectoring::<f64>::default().is_active());
        assert!(ThrustVectoring::<f64>::default().is_valid());
        let bad = ThrustVectoring {
            pitch_limit_rad: -0.1,
            yaw_limit_rad: 0.0,
        };
        assert!(!bad.is_valid());
        let nan = ThrustVectoring {
            pitch_limit_rad: 0.1,
            yaw_limit_rad: f64::NAN,
        };
        assert!(!nan.is_valid());
    }
}

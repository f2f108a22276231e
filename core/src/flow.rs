//! The flow a model sees in one sample, and the reduced (dimensionless) rates built from it.
//!
//! Sign conventions: alpha positive nose-up relative to the flow; q positive nose-up (body
//! pitch rate); control deflections positive trailing-edge down. Angles in radians, rates
//! in rad/s, airspeed in m/s. Reduced rates use the reference length c (chord):
//! `q_hat = q c / (2 V)`, `alpha_dot_hat = alpha_dot c / (2 V)`; characteristic times of
//! the separation-lag model are given in units of `c / V`.

use crate::real::Real;
use crate::status::{Flags, StepError};

/// Largest number of control-surface deflections a sample carries.
pub const MAX_CONTROLS: usize = 4;

/// Airspeed below which reduced quantities are computed at this value instead (m/s), and
/// [`Flags::LOW_AIRSPEED`] is raised: c/(2V) is unbounded as V -> 0 (tail slide, tunnel
/// start-up), and a bounded, flagged result is more useful to a simulator than infinity.
pub const MIN_AIRSPEED_M_S: f64 = 0.5;

/// Largest magnitude of a reduced rate (`q c/2V`, `alphadot c/2V`) passed to a model; larger
/// values are limited to it and [`Flags::RATE_LIMITED`] is raised. Real motions stay below
/// about 0.1; the limit only keeps models finite for absurd (but finite) inputs.
pub const MAX_REDUCED_RATE: f64 = 1e3;

/// One sample of the flow about the model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlowSample<F> {
    /// Angle of attack (rad).
    pub alpha_rad: F,
    /// Rate of change of the angle of attack (rad/s).
    pub alpha_dot_rad_s: F,
    /// Body pitch rate (rad/s). On a pure-pitch rig q = alpha_dot.
    pub q_rad_s: F,
    /// Airspeed (m/s).
    pub airspeed_m_s: F,
    /// Control-surface deflections (rad), in the order the model's tables name them.
    pub controls_rad: [F; MAX_CONTROLS],
}

impl<F: Real> FlowSample<F> {
    /// A pure-pitch sample (q = alpha_dot, no control deflection).
    pub fn pitch(alpha_rad: F, alpha_dot_rad_s: F, airspeed_m_s: F) -> Self {
        FlowSample {
            alpha_rad,
            alpha_dot_rad_s,
            q_rad_s: alpha_dot_rad_s,
            airspeed_m_s,
            controls_rad: [F::ZERO; MAX_CONTROLS],
        }
    }

    /// `Err(NonFiniteInput)` when any field is NaN or infinite.
    #[inline]
    pub fn check_finite(&self) -> Result<(), StepError> {
        // `v * 0` is +-0 for a finite v and NaN for an infinite or NaN one, so the sum is 0
        // exactly when every field is finite: one comparison instead of one per field.
        let z = |v: F| v * F::ZERO;
        let c = &self.controls_rad;
        let sum = (z(self.alpha_rad) + z(self.alpha_dot_rad_s))
            + (z(self.q_rad_s) + z(self.airspeed_m_s))
            + c.iter().fold(F::ZERO, |acc, &v| acc + z(v));
        if sum == F::ZERO {
            Ok(())
        } else {
            Err(StepError::NonFiniteInput)
        }
    }

    /// The reduced rates for reference length `c_m` (m). Airspeed is taken as its magnitude
    /// and limited below by [`MIN_AIRSPEED_M_S`] (flagged `LOW_AIRSPEED`); reduced rates are
    /// limited to +-[`MAX_REDUCED_RATE`] (flagged `RATE_LIMITED`).
    #[inline]
    pub fn reduced(&self, c_m: F) -> (Reduced<F>, Flags) {
        let v_min = F::from_f64(MIN_AIRSPEED_M_S);
        let speed = self.airspeed_m_s.abs();
        let mut flags = Flags::NONE;
        flags.set_if(speed < v_min, Flags::LOW_AIRSPEED);
        let v = speed.max(v_min);
        let half_c_over_v = c_m / (F::TWO * v);
        let limit = F::from_f64(MAX_REDUCED_RATE);
        let q_hat = self.q_rad_s * half_c_over_v;
        let alpha_dot_hat = self.alpha_dot_rad_s * half_c_over_v;
        flags.set_if(
            q_hat.abs() > limit || alpha_dot_hat.abs() > limit,
            Flags::RATE_LIMITED,
        );
        (
            Reduced {
                q_hat: q_hat.clamp_to(-limit, limit),
                alpha_dot_hat: alpha_dot_hat.clamp_to(-limit, limit),
                c_over_v_s: c_m / v,
            },
            flags,
        )
    }
}

/// Dimensionless rates and the convective time of one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reduced<F> {
    /// q c / (2 V)
    pub q_hat: F,
    /// alpha_dot c / (2 V)
    pub alpha_dot_hat: F,
    /// c / V (s): the unit of the separation-lag characteristic times.
    pub c_over_v_s: F,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduced_rates_follow_the_definitions() {
        let s = FlowSample::pitch(0.1_f64, 1.0, 20.0);
        let (r, f) = s.reduced(0.5);
        assert!(f.is_empty());
        assert!((r.q_hat - 1.0 * 0.5 / 40.0).abs() < 1e-15);
        assert!((r.c_over_v_s - 0.025).abs() < 1e-15);
    }

    #[test]
    fn zero_airspeed_is_bounded_and_flagged() {
        let s = FlowSample::pitch(0.1_f64, 1.0, 0.0);
        let (r, f) = s.reduced(0.5);
        assert!(f.contains(Flags::LOW_AIRSPEED));
        assert!(r.q_hat.is_finite() && r.c_over_v_s.is_finite());
        assert!(FlowSample::pitch(f64::NAN, 0.0, 1.0)
            .check_finite()
            .is_err());
    }

    #[test]
    fn every_non_finite_field_is_refused_and_every_finite_one_accepted() {
        let base = FlowSample::pitch(0.1_f64, 1.0, 30.0);
        for i in 0..8 {
            let with = |v: f64| {
                let mut s = base;
                match i {
                    0 => s.alpha_rad = v,
                    1 => s.alpha_dot_rad_s = v,
                    2 => s.q_rad_s = v,
                    3 => s.airspeed_m_s = v,
                    _ => s.controls_rad[i - 4] = v,
                }
                s
            };
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(with(bad).check_finite(), Err(StepError::NonFiniteInput));
            }
            for good in [f64::MAX, -f64::MAX, 5e-324, -0.0] {
                assert_eq!(with(good).check_finite(), Ok(()));
            }
        }
        let mut s = FlowSample::pitch(f32::MAX, -f32::MAX, f32::MAX);
        assert_eq!(s.check_finite(), Ok(()));
        s.controls_rad[0] = f32::INFINITY;
        assert_eq!(s.check_finite(), Err(StepError::NonFiniteInput));
    }

    #[test]
    fn absurd_rates_are_limited_and_flagged() {
        let s = FlowSample::pitch(0.1_f64, 1e300, 30.0);
        let (r, f) = s.reduced(0.5);
        assert!(f.contains(Flags::RATE_LIMITED));
        assert_eq!(r.alpha_dot_hat, MAX_REDUCED_RATE);
        assert_eq!(r.q_hat, MAX_REDUCED_RATE);
        assert!(FlowSample::pitch(0.1_f64, 1.0, 30.0)
            .reduced(0.5)
            .1
            .is_empty());
    }
}

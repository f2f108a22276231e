//! The modified wing-section (strip) theory of Sibilski's paper: every lifting surface is cut
//! into spanwise strips; each strip sees its own local flow (aircraft velocity plus
//! rotation, `v + w x r`) and produces a section force and moment from a section model.
//!
//! Simple sweep theory: the section plane of a strip is spanned by its chord axis `e_c`
//! (perpendicular to the strip's quarter-chord line, pointing forward) and its normal axis
//! `e_z` (flow along +e_z is positive angle of attack; +z body for a wing, +y for a fin).
//! Only the velocity components in that plane load the section (spanwise flow does not), so
//! sweep lowers the lift slope by cos(sweep) and sideslip on a swept wing rolls the aircraft.
//!
//! Section model, valid over the whole circle of section angle `a` (sin/cos only):
//! * attached flow: `cl_att = k_a sin a cos a`, `cd_att = cd0 + k_i cl_att^2`;
//! * separated flow (flat plate): normal force `cn_sep = cn_max sin a`,
//!   `cl_sep = cn_sep cos a`, `cd_sep = cd0 + cn_sep sin a`;
//! * Kirchhoff-type blend with the separation variable x (1 attached, 0 separated):
//!   `C = x C_att + (1 - x) C_sep`, i.e. `C = C_st(a) + (C_att - C_sep)(x - x0(a))` in the
//!   core contract's form, C_st the static polar;
//! * pitching moment about the quarter chord: `cm = x cm0 - cn (1 - cos a) / 4`, the centre
//!   of pressure moving from c/4 (attached) to c/2 at 90 deg and 3c/4 in reversed flow;
//! * x0(a): 1 below the stall onset, a smooth step to 0 at full separation (forward and
//!   reversed flow have their own onset/full angles);
//! * unsteady (Goman-Khrabrov): `tau1 dx/dt + x = x0(a - tau2 da/dt)`, tau in c/V of the
//!   strip; quasi-steady: x = x0(a).
//!
//! Control surfaces act as a change of section angle: `a = a_geo + i + g . delta - eps`
//! (incidence, control gains, downwash). For an all-moving stabilator g = 1; for a flap
//! it is the flap effectiveness (a linear-theory figure, used at all angles: an estimate).

use super::vector::{self, Vec3};
use crate::real::Real;

/// Section model parameters of one strip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionParams<F> {
    /// Attached-flow lift slope of the section, per rad (3-D corrected: "modified" theory).
    pub lift_slope_per_rad: F,
    /// Normal-force coefficient of the fully separated section at 90 deg.
    pub normal_force_max: F,
    /// Zero-lift drag coefficient.
    pub drag_zero: F,
    /// Induced-drag factor k_i (cd = cd0 + k_i cl^2 in attached flow).
    pub induced_drag_factor: F,
    /// Pitching moment about the quarter chord at zero lift, attached flow.
    pub moment_zero: F,
    /// Section angle where separation starts (rad), forward flow.
    pub stall_onset_rad: F,
    /// Section angle of full separation (rad), forward flow.
    pub stall_full_rad: F,
    /// Same two angles for reversed flow, measured from 180 deg (rad).
    pub reverse_onset_rad: F,
    /// See `reverse_onset_rad`.
    pub reverse_full_rad: F,
    /// tau1 of the separation lag (units of c/V).
    pub tau1: F,
    /// tau2 of the separation lag (units of c/V).
    pub tau2: F,
}

/// Which control inputs move a strip's section angle, rad per rad of input.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlGains<F> {
    /// Per rad of elevator (positive trailing edge down).
    pub elevator: F,
    /// Per rad of aileron (positive rolls right).
    pub aileron: F,
    /// Per rad of rudder (positive yaws nose right).
    pub rudder: F,
}

/// A spanwise strip of a lifting surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strip<F> {
    /// Quarter-chord point at the strip's mid-span, structural frame (m).
    pub position_m: Vec3<F>,
    /// Chord normal to the quarter-chord line (m).
    pub chord_m: F,
    /// Planform area (m^2).
    pub area_m2: F,
    /// Unit chord axis (forward).
    pub chord_axis: Vec3<F>,
    /// Unit normal axis (flow along it is positive section angle).
    pub normal_axis: Vec3<F>,
    /// Incidence of the section relative to body axes (rad).
    pub incidence_rad: F,
    /// Control gains.
    pub controls: ControlGains<F>,
    /// This strip's lift counts in the wing lift that makes the downwash.
    pub makes_downwash: bool,
    /// This strip sits in the wing's downwash (horizontal tail).
    pub in_downwash: bool,
    /// This strip is blanketed by the wing and forebody wake at high body alpha (fins):
    /// its loads are scaled by [`super::Shielding`].
    pub shielded: bool,
    /// Section model.
    pub section: SectionParams<F>,
}

/// Smooth step from 1 (at `onset`) to 0 (at `full`): `1 - t^2 (3 - 2t)`.
#[inline]
fn fade<F: Real>(angle: F, onset: F, full: F) -> F {
    let span = (full - onset).max(F::from_f64(1e-6));
    let t = ((angle - onset) / span).clamp_to(F::ZERO, F::ONE);
    F::ONE - t * t * (F::from_f64(3.0) - F::TWO * t)
}

/// `a` wrapped into [-pi, pi) (an angle already in (-pi, pi) is returned as it is, without
/// the floor: same value, cheaper).
#[inline]
pub fn wrap_pi<F: Real>(a: F) -> F {
    if a.abs() < F::PI {
        return a;
    }
    let two_pi = F::TWO * F::PI;
    a - two_pi * ((a + F::PI) / two_pi).floor()
}

impl<F: Real> SectionParams<F> {
    /// Static separation x0 at section angle `angle_rad` (any value; wrapped).
    #[inline]
    pub fn x0(&self, angle_rad: F) -> F {
        let a = wrap_pi(angle_rad).abs();
        let half_pi = F::HALF * F::PI;
        if a <= half_pi {
            fade(a, self.stall_onset_rad, self.stall_full_rad)
        } else {
            fade(F::PI - a, self.reverse_onset_rad, self.reverse_full_rad)
        }
    }

    /// (cl, cd, cm) at section angle with sine `s` and cosine `c`, separation state `x`.
    #[inline]
    pub fn coefficients(&self, s: F, c: F, x: F) -> (F, F, F) {
        let cl_att = self.lift_slope_per_rad * s * c;
        let cn_sep = self.normal_force_max * s;
        let y = F::ONE - x;
        let cl = x * cl_att + y * cn_sep * c;
        let cd = self.drag_zero + x * self.induced_drag_factor * cl_att * cl_att + y * cn_sep * s;
        let cn = cl * c + cd * s;
        let cm = x * self.moment_zero - F::from_f64(0.25) * cn * (F::ONE - c);
        (cl, cd, cm)
    }

    /// True when finite, the onset below full separation and the taus non-negative.
    pub fn is_valid(&self) -> bool {
        let v = [
            self.lift_slope_per_rad,
            self.normal_force_max,
            self.drag_zero,
            self.induced_drag_factor,
            self.moment_zero,
            self.stall_onset_rad,
            self.stall_full_rad,
            self.reverse_onset_rad,
            self.reverse_full_rad,
            self.tau1,
            self.tau2,
        ];
        v.iter().all(|a| a.is_finite())
            && self.stall_full_rad > self.stall_onset_rad
            && self.reverse_full_rad > self.reverse_onset_rad
            && self.tau1 >= F::ZERO
            && self.tau2 >= F::ZERO
    }
}

/// In-plane flow components of a strip: (along chord, along normal, in-plane speed).
#[inline]
pub fn inplane<F: Real>(strip: &Strip<F>, v_local: Vec3<F>) -> (F, F, F) {
    let a = vector::dot(v_local, strip.chord_axis);
    let b = vector::dot(v_local, strip.normal_axis);
    (a, b, (a * a + b * b).sqrt())
}

/// Sine and cosine of the section angle: flow angle atan2(b, a) rotated by `shift`
/// (given by its cosine and sine). Zero flow gives angle = shift.
#[inline]
pub fn section_angle_sc<F: Real>(a: F, b: F, speed: F, cos_shift: F, sin_shift: F) -> (F, F) {
    let tiny = F::from_f64(1e-9);
    let (ca, sa) = if speed > tiny {
        let inv = F::ONE / speed;
        (a * inv, b * inv)
    } else {
        (F::ONE, F::ZERO)
    };
    (
        sa * cos_shift + ca * sin_shift,
        ca * cos_shift - sa * sin_shift,
    )
}

/// Force (body axes, N) and moment about the centre of gravity (N m) of one strip.
///
/// `r_m` is the strip position relative to the cg, `(a, b, speed)` its in-plane flow
/// ([`inplane`]), `e_s = e_z x e_c` its span axis (precomputed by the caller), `half_rho` =
/// rho / 2, `x` the separation state to use.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn load<F: Real>(
    strip: &Strip<F>,
    r_m: Vec3<F>,
    e_s: Vec3<F>,
    a: F,
    b: F,
    speed: F,
    sin_angle: F,
    cos_angle: F,
    x: F,
    half_rho: F,
) -> (Vec3<F>, Vec3<F>, F) {
    let (cl, cd, cm) = strip.section.coefficients(sin_angle, cos_angle, x);
    // q A / V: lift and drag directions are built from the unnormalised (a, b).
    let qa_over_v = half_rho * speed * strip.area_m2;
    let e_c = strip.chord_axis;
    let e_z = strip.normal_axis;
    // Lift is perpendicular to the in-plane flow: (b e_c - a e_z) / V; drag along -(a e_c + b e_z) / V.
    let fc = qa_over_v * (cl * b - cd * a);
    let fz = qa_over_v * (-cl * a - cd * b);
    let force = vector::add(vector::scale(e_c, fc), vector::scale(e_z, fz));
    let m_section = vector::scale(e_s, qa_over_v * speed * strip.chord_m * cm);
    let moment = vector::add(vector::cross(r_m, force), m_section);
    (force, moment, cl)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> SectionParams<f64> {
        SectionParams {
            lift_slope_per_rad: 5.0,
            normal_force_max: 1.3,
            drag_zero: 0.01,
            induced_drag_factor: 0.1,
            moment_zero: 0.0,
            stall_onset_rad: 0.3,
            stall_full_rad: 0.6,
            reverse_onset_rad: 0.1,
            reverse_full_rad: 0.3,
            tau1: 10.0,
            tau2: 3.0,
        }
    }

    #[test]
    fn polar_is_flat_plate_when_separated_and_linear_when_attached() {
        let p = params();
        let a: f64 = 0.05;
        let (cl, _, _) = p.coefficients(a.sin(), a.cos(), p.x0(a));
        assert!((cl - 5.0 * a.sin() * a.cos()).abs() < 1e-12);
        let a = core::f64::consts::FRAC_PI_2;
        assert_eq!(p.x0(a), 0.0);
        let (cl, cd, cm) = p.coefficients(a.sin(), a.cos(), 0.0);
        assert!(cl.abs() < 1e-12 && (cd - 1.31).abs() < 1e-12);
        // Centre of pressure at mid-chord: cm = -cn / 4.
        assert!((cm + 1.31 / 4.0).abs() < 1e-12);
        assert_eq!(p.x0(3.1), 1.0);
        assert_eq!(p.x0(-3.1), 1.0);
        assert_eq!(p.x0(2.0 * core::f64::consts::PI + 0.05), 1.0);
    }

    #[test]
    fn wing_strip_lifts_up_and_drags_back() {
        let strip = Strip {
            position_m: [0.0, 2.0, 0.0],
            chord_m: 2.0,
            area_m2: 4.0,
            chord_axis: [1.0, 0.0, 0.0],
            normal_axis: [0.0, 0.0, 1.0],
            incidence_rad: 0.0,
            controls: ControlGains::default(),
            makes_downwash: false,
            in_downwash: false,
            shielded: false,
            section: params(),
        };
        let alpha: f64 = 0.1;
        let v = [100.0 * alpha.cos(), 0.0, 100.0 * alpha.sin()];
        let (a, b, s) = inplane(&strip, v);
        let (sn, cs) = section_angle_sc(a, b, s, 1.0, 0.0);
        assert!((sn - alpha.sin()).abs() < 1e-15 && (cs - alpha.cos()).abs() < 1e-15);
        let e_s = vector::cross(strip.normal_axis, strip.chord_axis);
        let (f, m, cl) = load(&strip, strip.position_m, e_s, a, b, s, sn, cs, 1.0, 0.6);
        let q = 0.6 * 100.0 * 100.0;
        let (l, d) = (
            -f[2] * alpha.cos() + f[0] * alpha.sin(),
            -f[0] * alpha.cos() - f[2] * alpha.sin(),
        );
        assert!((l - q * 4.0 * cl).abs() < 1e-6);
        assert!((d - q * 4.0 * (0.01 + 0.1 * cl * cl)).abs() < 1e-6);
        // Lift on the right wing rolls left (negative L about x).
        assert!(m[0] < 0.0);
    }
}

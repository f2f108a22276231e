//! Rigid-body equations of motion (Sibilski's Eq. 2.1) in body axes, with the
//! attitude as a quaternion and the normalisation correction term.
//!
//! State vector (indices below): position in the local north-east-down frame, attitude
//! quaternion `q = (q0, q1, q2, q3)` rotating body axes into NED, body-axis velocity of the
//! cg `(u, v, w)`, body rates `(p, q, r)`. Integrating `u, v, w` instead of `V, alpha, beta`
//! leaves no singularity at V -> 0 (tail slide) or at alpha, beta = +-90 deg; V, alpha, beta
//! are computed from them for output ([`air_data`]).
//!
//! * `v' = F / m + C^T g_ned - w x v`
//! * `w' = I^-1 (M - w x (I w + h_rotor))` (h_rotor: engine angular momentum, gyroscopic)
//! * `q' = 1/2 q (x) (0, w) + lambda (1 - |q|^2) q` (normalisation correction, Gajda 1990)
//! * `x_ned' = C v`

use super::mass::MassProperties;
use super::vector::{self, Mat3, Vec3};
use crate::real::Real;

/// Index of the north position.
pub const POS: usize = 0;
/// Index of q0 (scalar part of the quaternion).
pub const QUAT: usize = 3;
/// Index of u.
pub const VEL: usize = 7;
/// Index of p.
pub const RATE: usize = 10;
/// Length of the rigid-body part of the state.
pub const RIGID_LEN: usize = 13;

/// Standard gravity (m/s^2), constant (flat, non-rotating Earth).
pub const GRAVITY_M_S2: f64 = 9.80665;

/// Direction cosine matrix body -> NED of a (not necessarily unit) quaternion; the matrix
/// is built from the normalised quaternion so that a slightly denormalised state still
/// gives a rotation.
#[inline]
pub fn dcm<F: Real>(q: [F; 4]) -> Mat3<F> {
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let s = if n2 > F::from_f64(1e-12) {
        F::TWO / n2
    } else {
        F::TWO
    };
    let (a, b, c, d) = (q[0], q[1], q[2], q[3]);
    [
        [
            F::ONE - s * (c * c + d * d),
            s * (b * c - a * d),
            s * (b * d + a * c),
        ],
        [
            s * (b * c + a * d),
            F::ONE - s * (b * b + d * d),
            s * (c * d - a * b),
        ],
        [
            s * (b * d - a * c),
            s * (c * d + a * b),
            F::ONE - s * (b * b + c * c),
        ],
    ]
}

/// Quaternion from roll, pitch, yaw (rad; 3-2-1 sequence).
pub fn quat_from_euler<F: Real>(phi: F, theta: F, psi: F) -> [F; 4] {
    let (sp, cp) = ((phi * F::HALF).sin(), (phi * F::HALF).cos());
    let (st, ct) = ((theta * F::HALF).sin(), (theta * F::HALF).cos());
    let (ss, cs) = ((psi * F::HALF).sin(), (psi * F::HALF).cos());
    [
        cp * ct * cs + sp * st * ss,
        sp * ct * cs - cp * st * ss,
        cp * st * cs + sp * ct * ss,
        cp * ct * ss - sp * st * cs,
    ]
}

/// Roll, pitch, yaw (rad) of a quaternion; pitch from a clamped arcsine (no NaN at +-90 deg).
pub fn euler_from_quat<F: Real>(q: [F; 4]) -> (F, F, F) {
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let inv = if n2 > F::from_f64(1e-12) {
        F::ONE / n2
    } else {
        F::ONE
    };
    let (a, b, c, d) = (q[0], q[1], q[2], q[3]);
    let phi = (F::TWO * (a * b + c * d) * inv).atan2(F::ONE - F::TWO * (b * b + c * c) * inv);
    let theta = (F::TWO * (a * c - d * b) * inv)
        .clamp_to(-F::ONE, F::ONE)
        .asin();
    let psi = (F::TWO * (a * d + b * c) * inv).atan2(F::ONE - F::TWO * (c * c + d * d) * inv);
    (phi, theta, psi)
}

/// Airspeed (m/s), angle of attack and sideslip (rad) of the body velocity (still air):
/// `V = |v|`, `alpha = atan2(w, u)` (full circle), `beta = asin(v / V)` (0 at V = 0).
#[inline]
pub fn air_data<F: Real>(vel: Vec3<F>) -> (F, F, F) {
    let speed = vector::norm(vel);
    let alpha = vel[2].atan2(vel[0]);
    let beta = if speed > F::from_f64(1e-9) {
        (vel[1] / speed).clamp_to(-F::ONE, F::ONE).asin()
    } else {
        F::ZERO
    };
    (speed, alpha, beta)
}

/// Body velocity from airspeed, alpha, beta.
pub fn velocity_from_air_data<F: Real>(speed: F, alpha: F, beta: F) -> Vec3<F> {
    [
        speed * alpha.cos() * beta.cos(),
        speed * beta.sin(),
        speed * alpha.sin() * beta.cos(),
    ]
}

/// Time derivative of the rigid-body state. `force_n` and `moment_n_m` (body axes, moment
/// about the cg) exclude gravity; `rotor_momentum` is the engines' angular momentum (body);
/// `norm_gain` is lambda of the quaternion correction (1/s).
#[inline]
pub fn derivative<F: Real>(
    x: &[F],
    force_n: Vec3<F>,
    moment_n_m: Vec3<F>,
    mass: &MassProperties<F>,
    rotor_momentum: Vec3<F>,
    norm_gain: F,
    out: &mut [F],
) {
    let g = |i: usize| x.get(i).copied().unwrap_or(F::ZERO);
    let q = [g(QUAT), g(QUAT + 1), g(QUAT + 2), g(QUAT + 3)];
    let vel = [g(VEL), g(VEL + 1), g(VEL + 2)];
    let w = [g(RATE), g(RATE + 1), g(RATE + 2)];
    let c = dcm(q);
    let grav = F::from_f64(GRAVITY_M_S2);
    // Gravity in body axes: C^T (0, 0, g) is g times the third row of C.
    let g_body = [c[2][0] * grav, c[2][1] * grav, c[2][2] * grav];
    let inv_m = F::ONE / mass.mass_kg;
    let wxv = vector::cross(w, vel);
    let acc = [
        force_n[0] * inv_m + g_body[0] - wxv[0],
        force_n[1] * inv_m + g_body[1] - wxv[1],
        force_n[2] * inv_m + g_body[2] - wxv[2],
    ];
    let h = vector::add(vector::mat_vec(&mass.inertia_kg_m2, w), rotor_momentum);
    let torque = vector::sub(moment_n_m, vector::cross(w, h));
    let wdot = vector::mat_vec(&mass.inverse_inertia, torque);
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let k = norm_gain * (F::ONE - n2);
    let (p, qq, r) = (w[0], w[1], w[2]);
    let qdot = [
        F::HALF * (-q[1] * p - q[2] * qq - q[3] * r) + k * q[0],
        F::HALF * (q[0] * p + q[2] * r - q[3] * qq) + k * q[1],
        F::HALF * (q[0] * qq - q[1] * r + q[3] * p) + k * q[2],
        F::HALF * (q[0] * r + q[1] * qq - q[2] * p) + k * q[3],
    ];
    let pos_dot = vector::mat_vec(&c, vel);
    let vals = [
        pos_dot[0], pos_dot[1], pos_dot[2], qdot[0], qdot[1], qdot[2], qdot[3], acc[0], acc[1],
        acc[2], wdot[0], wdot[1], wdot[2],
    ];
    for (o, v) in out.iter_mut().zip(vals.iter()) {
        *o = *v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_round_trip_and_dcm_is_rotation() {
        let (phi, theta, psi) = (0.3_f64, -1.2, 2.5);
        let q = quat_from_euler(phi, theta, psi);
        let (a, b, c) = euler_from_quat(q);
        assert!((a - phi).abs() < 1e-12 && (b - theta).abs() < 1e-12 && (c - psi).abs() < 1e-12);
        let m = dcm(q);
        for i in 0..3 {
            for j in 0..3 {
                let s: f64 = (0..3).map(|k| m[i][k] * m[j][k]).sum();
                assert!((s - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        // Pitch up 90 deg: body x points up (-z NED).
        let m = dcm(quat_from_euler(0.0, core::f64::consts::FRAC_PI_2, 0.0));
        assert!((m[2][0] + 1.0).abs() < 1e-12);
        let (v, al, be) = air_data([0.0_f64, 0.0, 0.0]);
        assert!(v == 0.0 && al == 0.0 && be == 0.0);
    }
}

//! Mass properties that change in flight: a basic aircraft plus point-mass stores on pylons.
//!
//! Positions are in the structural body frame (origin at the nominal centre of gravity,
//! x forward, y right, z down, m). Releasing a store removes its mass; the centre of gravity
//! and the inertia tensor about it are recomputed (parallel-axis theorem), so a hung store
//! leaves the lateral cg offset and the products of inertia an asymmetric release causes.

use super::vector::{self, Mat3, Vec3};
use crate::real::Real;

/// Largest number of stores a configuration carries.
pub const MAX_STORES: usize = 8;

/// One store on a pylon, modelled as a point mass with a drag area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Store<F> {
    /// Mass (kg).
    pub mass_kg: F,
    /// Position of the store's centre of mass, structural frame (m).
    pub position_m: Vec3<F>,
    /// Drag area C_D A (m^2), acting at the store position along the local flow.
    pub drag_area_m2: F,
}

/// Mass, centre of gravity and inertia of the aircraft without stores.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BasicMass<F> {
    /// Mass (kg).
    pub mass_kg: F,
    /// Centre of gravity, structural frame (m).
    pub cg_m: Vec3<F>,
    /// Inertia tensor about that centre of gravity, body axes (kg m^2):
    /// [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]].
    pub inertia_kg_m2: Mat3<F>,
    /// Internal fuel included in `mass_kg` (kg), burnt by the engine at Eq. 2.5's flow; a
    /// point mass at `cg_m` (so burning it changes the mass, not the cg or inertia of the
    /// basic aircraft). 0: constant mass.
    pub fuel_kg: F,
}

/// The current mass properties, as the equations of motion use them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties<F> {
    /// Total mass (kg).
    pub mass_kg: F,
    /// Centre of gravity, structural frame (m).
    pub cg_m: Vec3<F>,
    /// Inertia tensor about the centre of gravity (kg m^2).
    pub inertia_kg_m2: Mat3<F>,
    /// Its inverse.
    pub inverse_inertia: Mat3<F>,
}

/// Why mass properties are refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MassError {
    /// Mass not finite and positive, or a store mass negative / not finite.
    BadMass,
    /// The inertia tensor is singular, not finite or not positive definite.
    BadInertia,
}

/// `m (|d|^2 E - d d^T)`: inertia of a point mass `m` at offset `d`.
fn point_inertia<F: Real>(m: F, d: Vec3<F>) -> Mat3<F> {
    let d2 = vector::dot(d, d);
    let mut out = [[F::ZERO; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let e = if i == j { d2 } else { F::ZERO };
            *v = m * (e - d[i] * d[j]);
        }
    }
    out
}

/// Mass properties of `basic` plus the stores of `stores` whose bit is set in `attached`.
pub fn combine<F: Real>(
    basic: &BasicMass<F>,
    stores: &[Store<F>],
    attached: u32,
) -> Result<MassProperties<F>, MassError> {
    if !(basic.mass_kg.is_finite() && basic.mass_kg > F::ZERO) {
        return Err(MassError::BadMass);
    }
    let mut m = basic.mass_kg;
    let mut moment = vector::scale(basic.cg_m, basic.mass_kg);
    let on = |i: usize| i < 32 && attached & (1u32 << i) != 0;
    for (i, s) in stores.iter().enumerate().filter(|(i, _)| on(*i)) {
        let _ = i;
        if !(s.mass_kg.is_finite() && s.mass_kg >= F::ZERO) {
            return Err(MassError::BadMass);
        }
        m += s.mass_kg;
        moment = vector::add(moment, vector::scale(s.position_m, s.mass_kg));
    }
    let cg = vector::scale(moment, F::ONE / m);
    let mut inertia = basic.inertia_kg_m2;
    let add = |acc: &mut Mat3<F>, p: Mat3<F>| {
        for i in 0..3 {
            for j in 0..3 {
                acc[i][j] += p[i][j];
            }
        }
    };
    add(
        &mut inertia,
        point_inertia(basic.mass_kg, vector::sub(basic.cg_m, cg)),
    );
    for (_, s) in stores.iter().enumerate().filter(|(i, _)| on(*i)) {
        add(
            &mut inertia,
            point_inertia(s.mass_kg, vector::sub(s.position_m, cg)),
        );
    }
    // Positive definiteness by Sylvester's criterion (leading minors).
    let m1 = inertia[0][0];
    let m2 = inertia[0][0] * inertia[1][1] - inertia[0][1] * inertia[1][0];
    let m3 = vector::det(&inertia);
    if !(m1 > F::ZERO && m2 > F::ZERO && m3 > F::ZERO) {
        return Err(MassError::BadInertia);
    }
    let inverse_inertia = vector::inverse(&inertia).ok_or(MassError::BadInertia)?;
    Ok(MassProperties {
        mass_kg: m,
        cg_m: cg,
        inertia_kg_m2: inertia,
        inverse_inertia,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn releasing_one_wing_store_leaves_lateral_asymmetry() {
        let basic = BasicMass {
            mass_kg: 1000.0,
            cg_m: [0.0; 3],
            inertia_kg_m2: [[100.0, 0.0, 0.0], [0.0, 200.0, 0.0], [0.0, 0.0, 250.0]],
            fuel_kg: 0.0,
        };
        let stores = [
            Store {
                mass_kg: 100.0,
                position_m: [0.0, -2.0, 0.5],
                drag_area_m2: 0.0,
            },
            Store {
                mass_kg: 100.0,
                position_m: [0.0, 2.0, 0.5],
                drag_area_m2: 0.0,
            },
        ];
        let both = combine(&basic, &stores, 0b11).unwrap();
        assert!((both.mass_kg - 1200.0).abs() < 1e-12);
        assert!(both.cg_m[1].abs() < 1e-12);
        // Ixx gains 2 * 100 * (2^2 + d_z^2) minus the cg shift term.
        let left_only = combine(&basic, &stores, 0b01).unwrap();
        assert!((left_only.mass_kg - 1100.0).abs() < 1e-12);
        assert!((left_only.cg_m[1] - (-200.0 / 1100.0)).abs() < 1e-12);
        // Product of inertia Iyz (entry [1][2] = -Iyz) is nonzero after an asymmetric release.
        assert!(left_only.inertia_kg_m2[1][2].abs() > 1.0);
        // Total inertia about the new cg: check Ixx by hand.
        let dy_b = 200.0 / 1100.0;
        let (dy_s, dz_s) = (-2.0 + dy_b, 0.5 - 100.0 * 0.5 / 1100.0);
        let dz_b = -100.0 * 0.5 / 1100.0;
        let ixx =
            100.0 + 1000.0 * (dy_b * dy_b + dz_b * dz_b) + 100.0 * (dy_s * dy_s + dz_s * dz_s);
        assert!((left_only.inertia_kg_m2[0][0] - ixx).abs() < 1e-9);
        assert!(combine(
            &BasicMass {
                mass_kg: 0.0,
                ..basic
            },
            &stores,
            0
        )
        .is_err());
    }
}

//! Fuselage terms: axial (skin-friction and base) drag and cross-flow drag at body stations.
//!
//! Cross-flow theory (Allen & Perkins, NACA Rep. 1048): a slender body in flow with a
//! component normal to its axis feels, per station, the drag of a cylinder in that normal
//! flow: `F = -rho/2 C_dc |v_n| (A_side v_y, A_plan v_z)` with `v_n = (v_y, v_z)` the local
//! cross-flow (body velocity plus rotation). Stations ahead of the cg give the nose-up,
//! destabilising moment of a forebody at high alpha, stations aft of it pitch and yaw damping.
//! Axial drag: `F_x = -rho/2 (C_D A)_axial |u| u` at the cg.

use super::vector::{self, Vec3};
use crate::real::Real;

/// Largest number of body stations.
pub const MAX_STATIONS: usize = 4;

/// One fuselage station.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyStation<F> {
    /// Station centroid, structural frame (m).
    pub position_m: Vec3<F>,
    /// Planform area of the segment, seen by flow along z (m^2).
    pub plan_area_m2: F,
    /// Side area of the segment, seen by flow along y (m^2).
    pub side_area_m2: F,
    /// Cross-flow drag coefficient (about 1.2 for a circular section, subcritical).
    pub crossflow_drag: F,
}

/// The fuselage: stations plus axial drag.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fuselage<F> {
    /// Stations (the first `station_count` are used).
    pub stations: [BodyStation<F>; MAX_STATIONS],
    /// Number of stations used.
    pub station_count: usize,
    /// Axial drag area (C_D A, m^2).
    pub axial_drag_area_m2: F,
}

impl<F: Real> Fuselage<F> {
    /// Force (body, N) and moment about the cg (N m); `cg_m` structural, `v`, `w` body
    /// velocity (m/s) and rates (rad/s).
    #[inline]
    pub fn load(&self, cg_m: Vec3<F>, v: Vec3<F>, w: Vec3<F>, half_rho: F) -> (Vec3<F>, Vec3<F>) {
        let mut force = [
            -half_rho * self.axial_drag_area_m2 * v[0].abs() * v[0],
            F::ZERO,
            F::ZERO,
        ];
        let mut moment = [F::ZERO; 3];
        for st in self
            .stations
            .iter()
            .take(self.station_count.min(MAX_STATIONS))
        {
            let r = vector::sub(st.position_m, cg_m);
            let vl = vector::add(v, vector::cross(w, r));
            let vn = (vl[1] * vl[1] + vl[2] * vl[2]).sqrt();
            let k = -half_rho * st.crossflow_drag * vn;
            let f = [
                F::ZERO,
                k * st.side_area_m2 * vl[1],
                k * st.plan_area_m2 * vl[2],
            ];
            force = vector::add(force, f);
            moment = vector::add(moment, vector::cross(r, f));
        }
        (force, moment)
    }

    /// True when everything is finite and non-negative where it must be.
    pub fn is_valid(&self) -> bool {
        self.station_count <= MAX_STATIONS
            && self.axial_drag_area_m2.is_finite()
            && self.axial_drag_area_m2 >= F::ZERO
            && self.stations.iter().all(|s| {
                s.position_m.iter().all(|v| v.is_finite())
                    && s.plan_area_m2 >= F::ZERO
                    && s.side_area_m2 >= F::ZERO
                    && s.crossflow_drag >= F::ZERO
                    && s.plan_area_m2.is_finite()
                    && s.side_area_m2.is_finite()
                    && s.crossflow_drag.is_finite()
            })
    }
}

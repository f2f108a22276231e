//! International Standard Atmosphere (ISO 2533 / ICAO Doc 7488): troposphere with a
//! -6.5 K/km lapse rate to 11 km, isothermal stratosphere (216.65 K) from 11 to 20 km.
//!
//! Geopotential altitude is taken equal to geometric altitude (error < 0.3 % below 20 km).
//! Altitudes outside [-1000 m, 20000 m] are evaluated at the nearest end, so a diving or
//! climbing simulation never sees NaN or a negative density.

use crate::real::Real;

/// Sea-level density (kg/m^3).
pub const RHO0_KG_M3: f64 = 1.225;
/// Sea-level pressure (Pa).
pub const P0_PA: f64 = 101_325.0;
/// Sea-level temperature (K).
pub const T0_K: f64 = 288.15;
/// Standard gravity (m/s^2).
pub const G0_M_S2: f64 = 9.80665;
/// Specific gas constant of dry air (J/(kg K)).
pub const R_AIR: f64 = 287.052_87;
/// Ratio of specific heats of air.
pub const GAMMA_AIR: f64 = 1.4;
const LAPSE_K_M: f64 = 0.0065;
const H_TROPOPAUSE_M: f64 = 11_000.0;
const H_MIN_M: f64 = -1000.0;
const H_MAX_M: f64 = 20_000.0;

/// The atmosphere at one altitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtmosphereSample<F> {
    /// Static temperature (K).
    pub temperature_k: F,
    /// Static pressure (Pa).
    pub pressure_pa: F,
    /// Density (kg/m^3).
    pub density_kg_m3: F,
    /// Speed of sound (m/s).
    pub speed_of_sound_m_s: F,
}

/// ISA at geometric altitude `altitude_m` (clamped to [-1000, 20000] m).
pub fn isa<F: Real>(altitude_m: F) -> AtmosphereSample<F> {
    isa_with_thrust_lapse(altitude_m).0
}

/// ISA at `altitude_m` and the density ratio to the power 0.7, `(rho / rho0)^0.7`, of the
/// thrust law (Eq. 2.6 of Sibilski's paper), from one logarithm: with `theta = T / T0`,
/// `ln(p / p0) = n ln theta` in the troposphere (n = g / (L R)) plus `-g (h - h_tp) / (R T_tp)`
/// in the stratosphere, and `ln(rho / rho0) = ln(p / p0) - ln theta`. One `ln` and two `exp`
/// instead of two `pow` (the aircraft evaluates this once per step).
pub fn isa_with_thrust_lapse<F: Real>(altitude_m: F) -> (AtmosphereSample<F>, F) {
    // A NaN altitude fails both comparisons of clamp_to and is replaced by sea level.
    let h = if altitude_m.is_finite() {
        altitude_m.clamp_to(F::from_f64(H_MIN_M), F::from_f64(H_MAX_M))
    } else {
        F::ZERO
    };
    let t0 = F::from_f64(T0_K);
    let g = F::from_f64(G0_M_S2);
    let r = F::from_f64(R_AIR);
    let lapse = F::from_f64(LAPSE_K_M);
    let h_tp = F::from_f64(H_TROPOPAUSE_M);
    // Exponent g / (L R) = 5.2559 of the troposphere's pressure law.
    let n = g / (lapse * r);
    let (t, ln_theta, ln_p) = if h <= h_tp {
        let t = t0 - lapse * h;
        let ln_theta = (t / t0).ln();
        (t, ln_theta, n * ln_theta)
    } else {
        let t_tp = t0 - lapse * h_tp;
        let ln_theta = (t_tp / t0).ln();
        (t_tp, ln_theta, n * ln_theta - (g * (h - h_tp)) / (r * t_tp))
    };
    let p = F::from_f64(P0_PA) * ln_p.exp();
    let lapse_factor = (F::from_f64(0.7) * (ln_p - ln_theta)).exp();
    (
        AtmosphereSample {
            temperature_k: t,
            pressure_pa: p,
            density_kg_m3: p / (r * t),
            speed_of_sound_m_s: (F::from_f64(GAMMA_AIR) * r * t).sqrt(),
        },
        lapse_factor,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    // Reference values from the ISA tables (ICAO Doc 7488, 1993), at geopotential altitude.
    #[test]
    fn matches_isa_tables() {
        let s = isa(0.0_f64);
        assert!((s.density_kg_m3 - 1.225).abs() < 1e-4);
        assert!((s.speed_of_sound_m_s - 340.294).abs() < 1e-2);
        let s = isa(5000.0_f64);
        assert!((s.pressure_pa - 54_019.9).abs() < 5.0);
        assert!((s.density_kg_m3 - 0.736_116).abs() < 1e-4);
        let s = isa(15_000.0_f64);
        assert!((s.temperature_k - 216.65).abs() < 1e-9);
        assert!((s.density_kg_m3 - 0.193_674).abs() < 1e-5);
        assert!((s.pressure_pa - 12_044.6).abs() < 1.0);
        let s = isa(f64::NAN);
        assert!(s.density_kg_m3.is_finite());
        assert!(isa(1e9_f64).density_kg_m3 > 0.0);
        // The thrust lapse equals (rho / rho0)^0.7 computed directly.
        for h in [-500.0, 0.0, 3000.0, 11_000.0, 15_000.0] {
            let (s, f) = isa_with_thrust_lapse(h);
            let direct = (s.density_kg_m3 * T0_K * R_AIR / P0_PA).powf(0.7);
            assert!((f - direct).abs() < 1e-14, "{h}: {f} vs {direct}");
        }
    }
}

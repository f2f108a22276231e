//! Turbofan model of Sibilski's paper, Eqs. 2.4-2.6.
//!
//! * Eq. 2.5, fuel flow from the power lever: `Qp = f_f(delta_F)` (a curve, kg/s).
//! * Eq. 2.4, spool dynamics with the fuel transport delay tau0. The seed prints
//!   `tau1 tau2 w'' + (tau1 + tau2) w' = K [Qp(t - tau0) - Qp0] w`, which has no restoring
//!   term and no equilibrium; we read it as the usual second-order lag of relative spool
//!   speed `n = w / w_max` about the idle point:
//!   `tau1 tau2 n'' + (tau1 + tau2) n' + n = n_idle + K [Qp(t - tau0) - Qp0]`,
//!   Qp0 being the idle fuel flow, so that a fuel-flow step gives the two-pole response
//!   `n(t) = n_0 + dn [1 - (tau1 e^{-t'/tau1} - tau2 e^{-t'/tau2}) / (tau1 - tau2)]`, t' = t - tau0.
//! * Eq. 2.6, thrust: `F = F0(n) (rho / rho0)^0.7 (K0 + K1 Ma + K2 Ma^2)`, limited to >= 0.
//!
//! The delay line ([`FuelDelay`]) holds one fuel-flow sample per step with that step's length,
//! so steps may vary; the delayed flow is read at the middle of each step (for a constant step
//! and tau0 a multiple of it, exactly tau0 back). A delay longer than the stored history is
//! served from the oldest sample and flagged.

#![allow(clippy::neg_cmp_op_on_partial_ord)] // NaN-catching comparisons on purpose

use super::curve::Curve;
use crate::real::Real;
use crate::status::Flags;

/// Capacity of the fuel-flow delay line (steps). At dt = 5 ms this covers tau0 up to 0.32 s.
pub const FUEL_DELAY_CAPACITY: usize = 64;

/// Engine parameters (all engines of the aircraft lumped into one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineParams<F> {
    /// Eq. 2.5: fuel flow (kg/s) against power-lever position (0 idle .. 1 full).
    pub fuel_flow_kg_s: Curve<F, 6>,
    /// Qp0: fuel flow at idle (kg/s).
    pub idle_fuel_flow_kg_s: F,
    /// Relative spool speed at idle.
    pub idle_spool: F,
    /// K: relative spool speed per kg/s of fuel flow above idle.
    pub gain_per_kg_s: F,
    /// tau0: fuel transport delay (s).
    pub tau0_s: F,
    /// tau1 (s).
    pub tau1_s: F,
    /// tau2 (s).
    pub tau2_s: F,
    /// F0(n): static sea-level thrust (N) against relative spool speed.
    pub thrust_n: Curve<F, 8>,
    /// K0, K1, K2 of the Mach polynomial.
    pub mach_coefficients: [F; 3],
    /// Angular momentum of the rotors at n = 1 (kg m^2/s), along +x body (gyroscopic moment).
    pub rotor_momentum_kg_m2_s: F,
    /// Point of thrust application, structural frame (m); thrust acts along +x body.
    pub thrust_point_m: [F; 3],
}

/// The engine's continuous state: relative spool speed and its rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpoolState<F> {
    /// n = w / w_max.
    pub spool: F,
    /// dn/dt (1/s).
    pub spool_rate_1_s: F,
}

impl<F: Real> EngineParams<F> {
    /// Eq. 2.5, the power lever clamped to [0, 1].
    #[inline]
    pub fn fuel_flow(&self, throttle: F) -> F {
        self.fuel_flow_kg_s.eval(throttle.clamp_to(F::ZERO, F::ONE))
    }

    /// The spool speed the delayed fuel flow drives the engine to (right side of Eq. 2.4).
    #[inline]
    pub fn commanded_spool(&self, delayed_fuel_flow_kg_s: F) -> F {
        self.idle_spool + self.gain_per_kg_s * (delayed_fuel_flow_kg_s - self.idle_fuel_flow_kg_s)
    }

    /// Eq. 2.4 as a first-order system: returns (dn/dt, d2n/dt2).
    #[inline]
    pub fn derivative(&self, s: &SpoolState<F>, delayed_fuel_flow_kg_s: F) -> (F, F) {
        let n_cmd = self.commanded_spool(delayed_fuel_flow_kg_s);
        let acc = (n_cmd - s.spool - (self.tau1_s + self.tau2_s) * s.spool_rate_1_s)
            / (self.tau1_s * self.tau2_s);
        (s.spool_rate_1_s, acc)
    }

    /// Eq. 2.6 (N): density ratio to the 0.7 power is passed in (`density_factor`) because it
    /// changes little over a step and `powf` is costly.
    #[inline]
    pub fn thrust(&self, spool: F, density_factor: F, mach: F) -> F {
        let m = mach.clamp_to(F::ZERO, F::from_f64(3.0));
        let [k0, k1, k2] = self.mach_coefficients;
        (self.thrust_n.eval(spool) * density_factor * (k0 + k1 * m + k2 * m * m)).max(F::ZERO)
    }

    /// (rho / rho0)^0.7 of Eq. 2.6.
    #[inline]
    pub fn density_factor(density_ratio: F) -> F {
        density_ratio.max(F::ZERO).powf(F::from_f64(0.7))
    }

    /// True when every number is finite and the time constants are positive.
    pub fn is_valid(&self) -> bool {
        let scalars = [
            self.idle_fuel_flow_kg_s,
            self.idle_spool,
            self.gain_per_kg_s,
            self.tau0_s,
            self.rotor_momentum_kg_m2_s,
        ];
        self.fuel_flow_kg_s.is_valid()
            && self.thrust_n.is_valid()
            && scalars.iter().all(|v| v.is_finite())
            && self.mach_coefficients.iter().all(|v| v.is_finite())
            && self.thrust_point_m.iter().all(|v| v.is_finite())
            && self.tau0_s >= F::ZERO
            && self.tau1_s > F::ZERO
            && self.tau2_s > F::ZERO
            && self.tau1_s.is_finite()
            && self.tau2_s.is_finite()
    }
}

/// Fixed-capacity ring buffer of fuel-flow samples, one per step, each with the length of
/// the step it was commanded over (the tau0 transport delay).
///
/// # Variable steps
/// The fuel flow is held over each step (zero-order hold), so the history is a staircase in
/// time. The flow that reaches the engine during a step `[t, t + h)` is read at the step's
/// middle, `t + h/2 - tau0`: the sample whose interval contains that instant
/// ([`FuelDelay::lookup`]). Every sample carries its own step length, so steps of any and
/// varying length are handled; a sample whose length is unknown (0: pushed with
/// [`FuelDelay::push`], e.g. a history rebuilt from [`FuelDelay::delayed`] values only)
/// counts as one step of the current length, which is exact for a constant step.
/// For a constant step and `tau0 = k h` this is the sample `k` steps back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuelDelay<F> {
    buf: [F; FUEL_DELAY_CAPACITY],
    dur: [F; FUEL_DELAY_CAPACITY],
    head: usize,
}

impl<F: Real> FuelDelay<F> {
    /// A delay line in steady state: every stored sample equals `fuel_flow_kg_s` (lengths
    /// unknown).
    pub fn filled(fuel_flow_kg_s: F) -> Self {
        FuelDelay {
            buf: [fuel_flow_kg_s; FUEL_DELAY_CAPACITY],
            dur: [F::ZERO; FUEL_DELAY_CAPACITY],
            head: 0,
        }
    }

    /// Store the newest sample with an unknown step length (see the type's doc).
    #[inline]
    pub fn push(&mut self, fuel_flow_kg_s: F) {
        self.push_for(fuel_flow_kg_s, F::ZERO);
    }

    /// Store the newest sample, commanded over a step of `dt_s` seconds (0 = unknown).
    #[inline]
    pub fn push_for(&mut self, fuel_flow_kg_s: F, dt_s: F) {
        self.head = (self.head + 1) % FUEL_DELAY_CAPACITY;
        if let Some(slot) = self.buf.get_mut(self.head) {
            *slot = fuel_flow_kg_s;
        }
        if let Some(slot) = self.dur.get_mut(self.head) {
            *slot = if dt_s > F::ZERO && dt_s.is_finite() {
                dt_s
            } else {
                F::ZERO
            };
        }
    }

    /// The sample pushed `steps` pushes ago (0 = newest); beyond the capacity the oldest
    /// sample, with [`Flags::DELAY_HISTORY_SHORT`].
    #[inline]
    pub fn delayed(&self, steps: usize) -> (F, Flags) {
        let (k, flags) = if steps >= FUEL_DELAY_CAPACITY {
            (FUEL_DELAY_CAPACITY - 1, Flags::DELAY_HISTORY_SHORT)
        } else {
            (steps, Flags::NONE)
        };
        let idx = (self.head + FUEL_DELAY_CAPACITY - k) % FUEL_DELAY_CAPACITY;
        (self.buf.get(idx).copied().unwrap_or(F::ZERO), flags)
    }

    /// The step length (s) stored with the sample `steps` pushes ago (0 = unknown).
    #[inline]
    pub fn duration(&self, steps: usize) -> F {
        let k = steps.min(FUEL_DELAY_CAPACITY - 1);
        let idx = (self.head + FUEL_DELAY_CAPACITY - k) % FUEL_DELAY_CAPACITY;
        self.dur.get(idx).copied().unwrap_or(F::ZERO)
    }

    /// The fuel flow reaching the engine over the coming step of `dt_s` when `newest_kg_s`
    /// is commanded over it (not yet pushed): the staircase at `t + dt/2 - tau0` (see the
    /// type's doc). A delay reaching past the stored history gives the oldest sample and
    /// [`Flags::DELAY_HISTORY_SHORT`].
    #[inline]
    pub fn lookup(&self, newest_kg_s: F, tau0_s: F, dt_s: F) -> (F, Flags) {
        let age = tau0_s - F::HALF * dt_s;
        if !(age > F::ZERO) {
            return (newest_kg_s, Flags::NONE);
        }
        let mut covered = F::ZERO;
        for k in 0..FUEL_DELAY_CAPACITY {
            let idx = (self.head + FUEL_DELAY_CAPACITY - k) % FUEL_DELAY_CAPACITY;
            let d = self.dur.get(idx).copied().unwrap_or(F::ZERO);
            covered += if d > F::ZERO { d } else { dt_s };
            if covered >= age {
                return (self.buf.get(idx).copied().unwrap_or(F::ZERO), Flags::NONE);
            }
        }
        let oldest = (self.head + 1) % FUEL_DELAY_CAPACITY;
        (
            self.buf.get(oldest).copied().unwrap_or(F::ZERO),
            Flags::DELAY_HISTORY_SHORT,
        )
    }
}

/// `round(tau0 / dt)` as a step count, saturating (never panics on odd inputs).
#[inline]
pub fn delay_steps<F: Real>(tau0_s: F, dt_s: F) -> usize {
    let k = (tau0_s / dt_s + F::HALF).floor();
    if !(k >= F::ZERO) {
        0
    } else if k > F::from_f64(1e6) {
        1_000_000
    } else {
        k.to_f64() as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delay_line_returns_old_samples() {
        let mut d = FuelDelay::filled(1.0_f64);
        for i in 0..10 {
            d.push(i as f64);
        }
        assert_eq!(d.delayed(0).0, 9.0);
        assert_eq!(d.delayed(3).0, 6.0);
        assert_eq!(d.delayed(12).0, 1.0);
        let (_, f) = d.delayed(1000);
        assert!(f.contains(Flags::DELAY_HISTORY_SHORT));
        assert_eq!(delay_steps(0.1_f64, 0.01), 10);
        assert_eq!(delay_steps(f64::NAN, 0.01), 0);
    }

    #[test]
    fn lookup_follows_time_not_step_count() {
        // Constant step: tau0 = 10 steps reads the sample 10 steps back.
        let mut d = FuelDelay::filled(-1.0_f64);
        for i in 0..30 {
            d.push_for(i as f64, 0.01);
        }
        // Coming step commands 30.0; the sample 10 steps back of it is 20.0.
        assert_eq!(d.lookup(30.0, 0.1, 0.01).0, 20.0);
        assert_eq!(d.lookup(30.0, 0.004, 0.01).0, 30.0);
        // Variable steps: 10 steps of 2 ms, then 18 of 5 ms. Step of 5 ms coming at t:
        // t + 2.5 ms - 100 ms lies 97.5 ms back: 18 samples of 5 ms (90 ms), then the 2 ms
        // ones back to 92, 94, 96, 98 ms: the fourth-newest 2 ms sample (106).
        let mut d = FuelDelay::filled(-1.0_f64);
        for i in 0..10 {
            d.push_for(100.0 + i as f64, 0.002);
        }
        for i in 0..18 {
            d.push_for(200.0 + i as f64, 0.005);
        }
        assert_eq!(d.lookup(300.0, 0.1, 0.005).0, 106.0);
        // Unknown lengths count as the current step; a short history is flagged.
        let d = FuelDelay::filled(7.0_f64);
        let (v, f) = d.lookup(1.0, 10.0, 0.001);
        assert_eq!(v, 7.0);
        assert!(f.contains(Flags::DELAY_HISTORY_SHORT));
        assert!(!d
            .lookup(1.0, 0.01, 0.001)
            .1
            .contains(Flags::DELAY_HISTORY_SHORT));
    }
}

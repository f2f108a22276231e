//! The Goman-Khrabrov separation-lag update used by every strip.
//!
//! The core's `crate::separation_lag::lag_update`, re-exported. Contract: `tau dx/dt + x = u(t)` with `u` varying
//! linearly from `u_start` to `u_end` over the step (first-order hold); the update is the
//! exact solution `x_end = u_end + (x - u_start) E - (u_end - u_start) (tau / dt) (1 - E)`,
//! `E = exp(-dt / tau)`. Stable for any step; tau -> 0 gives `x_end = u_end`.

pub use crate::separation_lag::lag_update;

#[cfg(test)]
mod tests {
    use super::lag_update;

    #[test]
    fn matches_closed_form_for_a_ramp() {
        // u(t) = 2 t, x(0) = 0, tau = 0.5: x(t) = 2 (t - tau) + 2 tau e^{-t/tau}.
        let (tau, dt) = (0.5_f64, 0.01);
        let mut x = 0.0;
        for k in 0..100 {
            let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
            x = lag_update(x, 2.0 * t0, 2.0 * t1, tau, dt);
        }
        let t = 1.0;
        let exact = 2.0 * (t - tau) + 2.0 * tau * (-t / tau).exp();
        assert!((x - exact).abs() < 1e-12, "{x} vs {exact}");
        assert_eq!(lag_update(0.3, 0.0, 1.0, 0.0, 0.01), 1.0);
    }
}

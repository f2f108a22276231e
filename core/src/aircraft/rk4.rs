//! Classical fixed-step fourth-order Runge-Kutta on a state array. It only integrates: the
//! right-hand side (with every input held over the step) is the caller's closure.

use crate::real::Real;

/// One RK4 step of `x' = f(x)` of size `dt`; `f(x, out)` writes the derivative into `out`.
#[inline]
pub fn rk4_step<F: Real, const N: usize>(
    x: &[F; N],
    dt: F,
    mut f: impl FnMut(&[F; N], &mut [F; N]),
) -> [F; N] {
    let mut k1 = [F::ZERO; N];
    let mut k2 = [F::ZERO; N];
    let mut k3 = [F::ZERO; N];
    let mut k4 = [F::ZERO; N];
    let mut tmp = [F::ZERO; N];
    let half = dt * F::HALF;
    f(x, &mut k1);
    for i in 0..N {
        tmp[i] = x[i] + half * k1[i];
    }
    f(&tmp, &mut k2);
    for i in 0..N {
        tmp[i] = x[i] + half * k2[i];
    }
    f(&tmp, &mut k3);
    for i in 0..N {
        tmp[i] = x[i] + dt * k3[i];
    }
    f(&tmp, &mut k4);
    let sixth = dt / F::from_f64(6.0);
    let mut out = [F::ZERO; N];
    for i in 0..N {
        out[i] = x[i] + sixth * (k1[i] + F::TWO * (k2[i] + k3[i]) + k4[i]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fourth_order_on_exponential() {
        // x' = -x: global error of RK4 falls 16x when the step halves.
        let err = |n: usize| {
            let dt = 1.0 / n as f64;
            let mut x = [1.0_f64];
            for _ in 0..n {
                x = rk4_step(&x, dt, |s, o| o[0] = -s[0]);
            }
            (x[0] - (-1.0_f64).exp()).abs()
        };
        let ratio = err(10) / err(20);
        assert!(ratio > 14.0 && ratio < 18.0, "{ratio}");
    }
}

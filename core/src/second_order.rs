//! Exact discretisation of the damped second-order system `y'' + a y' + r y = p(t)` over a step
//! of length `h`, with the forcing `p` linear in time over the step (first-order hold) and
//! constant `a`, `r`. Used by the ONERA stall part and the measurement filter.
//!
//! With `Z = (y, y', p, p')` the system is autonomous, `Z' = B Z`,
//! `B = [[0, 1, 0, 0], [-r, -a, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]]`, so
//! `Z(h) = exp(B h) Z(0)` exactly. `exp(B h)` does not depend on the input, so a caller with
//! constant `a`, `r`, `h` may keep it ([`Propagator`]). The exponential is computed by scaling
//! and squaring of a degree-14 Taylor polynomial (scaled norm <= 1/4: truncation error below
//! 1e-21 relative), which is accurate and finite for every step when `a >= 0` and `r >= 0`.

use crate::real::Real;

type M4<F> = [[F; 4]; 4];

fn mat_mul<F: Real>(a: &M4<F>, b: &M4<F>) -> M4<F> {
    let mut c = [[F::ZERO; 4]; 4];
    for (ci, ai) in c.iter_mut().zip(a.iter()) {
        for (&aik, bk) in ai.iter().zip(b.iter()) {
            for (cij, &bkj) in ci.iter_mut().zip(bk.iter()) {
                *cij += aik * bkj;
            }
        }
    }
    c
}

fn identity<F: Real>() -> M4<F> {
    let mut m = [[F::ZERO; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        if let Some(v) = row.get_mut(i) {
            *v = F::ONE;
        }
    }
    m
}

/// `exp(B)` by scaling and squaring; `None` when the norm of `B` is not finite.
pub(crate) fn expm4<F: Real>(b: &M4<F>) -> Option<M4<F>> {
    let norm = b
        .iter()
        .map(|row| row.iter().fold(F::ZERO, |s, v| s + v.abs()))
        .fold(F::ZERO, |m, v| m.max(v));
    if !norm.is_finite() {
        return None;
    }
    let quarter = F::from_f64(0.25);
    let (mut k, mut scale, mut n) = (0u32, F::ONE, norm);
    // At most ~1030 halvings bring any finite f64 norm below 1/4.
    while n > quarter && k < 1100 {
        n *= F::HALF;
        scale *= F::HALF;
        k += 1;
    }
    let mut a = *b;
    for v in a.iter_mut().flat_map(|row| row.iter_mut()) {
        *v *= scale;
    }
    // Horner: I + A (I + A/2 (I + A/3 (... (I + A/14)))).
    let mut p = identity::<F>();
    for j in (1..=14u32).rev() {
        let inv = F::ONE / F::from_f64(f64::from(j));
        let ap = mat_mul(&a, &p);
        p = identity();
        for (pv, &av) in p
            .iter_mut()
            .flat_map(|r| r.iter_mut())
            .zip(ap.iter().flat_map(|r| r.iter()))
        {
            *pv += av * inv;
        }
    }
    for _ in 0..k {
        p = mat_mul(&p, &p);
    }
    Some(p)
}

/// The first two rows of `exp(B h)`: `y(h) = m[0] . (y, y', p0, p')`, `y'(h) = m[1] . (...)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Propagator<F> {
    /// Rows of the propagator.
    pub m: [[F; 4]; 2],
}

impl<F: Real> Propagator<F> {
    /// The propagator for damping `a`, stiffness `r` over `h` (`h > 0`). `None` when `h a`,
    /// `h r` or `h` overflow (an effectively infinite step) or the result is not finite.
    pub fn new(a: F, r: F, h: F) -> Option<Self> {
        let z = F::ZERO;
        let b = [
            [z, h, z, z],
            [-(r * h), -(a * h), h, z],
            [z, z, z, h],
            [z, z, z, z],
        ];
        let e = expm4(&b)?;
        let [r0, r1, _, _] = e;
        if r0.iter().chain(r1.iter()).all(|v| v.is_finite()) {
            Some(Propagator { m: [r0, r1] })
        } else {
            None
        }
    }

    /// `(y, y')` at the end of the step from `(y, y')` at its start, forcing `p0` at the start
    /// and slope `p_dot` (constant over the step).
    #[inline]
    pub fn apply(&self, y: F, yd: F, p0: F, p_dot: F) -> (F, F) {
        let [m0, m1] = &self.m;
        let dot = |m: &[F; 4]| m[0] * y + m[1] * yd + m[2] * p0 + m[3] * p_dot;
        (dot(m0), dot(m1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use libm::{cos, exp, sin, sqrt};

    #[test]
    fn matrix_exponential_of_a_rotation_and_a_decay() {
        let t = 2.5;
        let b = [
            [0.0, t, 0.0, 0.0],
            [-t, 0.0, 0.0, 0.0],
            [0.0, 0.0, -3.0, 0.0],
            [0.0, 0.0, 0.0, 40.0],
        ];
        let m = expm4(&b).unwrap();
        let (e0, e1) = ((m[0][0] - cos(t)).abs(), (m[0][1] - sin(t)).abs());
        assert!(e0 < 1e-13 && e1 < 1e-13, "{e0} {e1}");
        assert!((m[1][0] + sin(t)).abs() < 1e-13);
        assert!((m[2][2] / exp(-3.0) - 1.0).abs() < 1e-13);
        assert!((m[3][3] / exp(40.0) - 1.0).abs() < 1e-13);
    }

    /// y'' + a y' + r y = r D from rest: `y = D (1 - e^{-zw t} (cos wd t + zw/wd sin wd t))`.
    #[test]
    fn step_response_matches_the_analytic_solution() {
        let (a, r, d) = (0.3, 0.25, 0.4);
        let (zw, wd) = (a / 2.0, sqrt(r - a * a / 4.0));
        let analytic = |t: f64| d * (1.0 - exp(-zw * t) * (cos(wd * t) + zw / wd * sin(wd * t)));
        for &h in &[0.05, 0.7, 3.0] {
            let p = Propagator::new(a, r, h).unwrap();
            let (mut y, mut yd, mut t) = (0.0, 0.0, 0.0);
            for _ in 0..(30.0 / h) as usize {
                (y, yd) = p.apply(y, yd, r * d, 0.0);
                t += h;
                assert!((y - analytic(t)).abs() < 1e-12, "h {h} t {t}: {y}");
            }
        }
        // Critically damped: y = D (1 - (1 + t) e^-t).
        let p = Propagator::new(2.0, 1.0, 0.25).unwrap();
        let (mut y, mut yd) = (0.0, 0.0);
        for i in 1..=40 {
            (y, yd) = p.apply(y, yd, d, 0.0);
            let t = 0.25 * i as f64;
            assert!((y - d * (1.0 - (1.0 + t) * exp(-t))).abs() < 1e-13);
        }
    }

    #[test]
    fn ramp_forcing_against_fine_rk4() {
        let (a, r, h, p0, pd) = (0.5, 0.8, 1.3, 0.4, -0.9);
        let f = |t: f64, y: f64, yd: f64| (yd, -a * yd - r * y + p0 + pd * t);
        let (mut y, mut yd, n) = (0.2, -0.1, 100_000);
        let k = h / n as f64;
        for i in 0..n {
            let t = i as f64 * k;
            let (a1, b1) = f(t, y, yd);
            let (a2, b2) = f(t + k / 2.0, y + k / 2.0 * a1, yd + k / 2.0 * b1);
            let (a3, b3) = f(t + k / 2.0, y + k / 2.0 * a2, yd + k / 2.0 * b2);
            let (a4, b4) = f(t + k, y + k * a3, yd + k * b3);
            y += k / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            yd += k / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        }
        let (ye, yde) = Propagator::new(a, r, h).unwrap().apply(0.2, -0.1, p0, pd);
        assert!(
            (ye - y).abs() < 1e-12 && (yde - yd).abs() < 1e-12,
            "{ye} {y} {yde} {yd}"
        );
    }

    #[test]
    fn any_step_is_stable() {
        for k in (-10..=300).step_by(7) {
            let h = libm::pow(10.0, k as f64);
            match Propagator::new(0.2, 0.5, h) {
                Some(p) => {
                    let (y, yd) = p.apply(1.0, 2.0, 0.5 * 0.3, 0.0);
                    assert!(y.abs() < 10.0 && yd.abs() < 10.0, "h {h}: {y} {yd}");
                }
                None => assert!(h > 1e200, "h {h}"),
            }
        }
        for k in -6..=30 {
            let h = libm::powf(10.0, k as f32);
            if let Some(p) = Propagator::new(0.2f32, 0.5, h) {
                let (y, yd) = p.apply(1.0, 2.0, 0.15, 0.0);
                assert!(y.abs() < 10.0 && yd.abs() < 10.0, "h {h}: {y} {yd}");
            }
        }
    }
}

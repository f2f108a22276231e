//! A fast hyperbolic tangent for the training loops.
//!
//! `libm::tanh` (what the core evaluates, through `Real::tanh`) is careful and slow: it was
//! 60 % of the training time. Training only needs tanh to within a few ulp, so the loops use
//! this version: tanh(x) = m / (m + 2) with m = expm1(2x), and expm1 by range reduction
//! 2x = k ln2 + r, |r| <= ln2 / 2, a degree-13 Taylor polynomial for expm1(r) (truncation
//! below 1e-17 relative), and expm1(2x) = 2^k (expm1(r) + 1) - 1. Only IEEE `+ - * /` and
//! exact power-of-two scaling are used, so the bits are the same on every machine.
//!
//! Trained networks are always *evaluated* for the user with the core's formula and
//! `Real::tanh` ([`super::mlp::MlpWeights::predict`]), so the emitted tables reproduce the
//! tool's predictions exactly; the ~1e-16 relative difference only affects which of many
//! equally good weight vectors the optimiser lands on.

const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
const INV_LN2: f64 = core::f64::consts::LOG2_E;

/// expm1 of r for |r| <= ln2/2 (Taylor series to r^13/13!, Horner form).
#[inline(always)]
fn expm1_small(r: f64) -> f64 {
    const C: [f64; 13] = [
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40320.0,
        1.0 / 362880.0,
        1.0 / 3628800.0,
        1.0 / 39916800.0,
        1.0 / 479001600.0,
        1.0 / 6227020800.0,
    ];
    let mut p = C[12];
    for &c in C[..12].iter().rev() {
        p = p * r + c;
    }
    p * r
}

/// tanh(x) to within a few ulp (checked against `libm::tanh` in the tests). Branch-free
/// (selects only), so loops over many arguments vectorise.
#[inline(always)]
pub fn tanh(x: f64) -> f64 {
    // |tanh| rounds to 1 beyond 19.06, so clamping there changes nothing.
    let ax = x.abs();
    let ax = if ax < 19.0 { ax } else { 19.0 };
    let y = 2.0 * ax;
    // Round y / ln2 to the nearest integer k with the 1.5 * 2^52 trick: the low mantissa
    // bits of `shifted` then hold k (0 <= k <= 55).
    const MAGIC: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
    let shifted = y * INV_LN2 + MAGIC;
    let k = shifted - MAGIC;
    let r = (y - k * LN2_HI) - k * LN2_LO;
    let em = expm1_small(r);
    let k_int = shifted.to_bits().wrapping_sub(MAGIC.to_bits());
    let two_k = f64::from_bits((k_int + 1023) << 52);
    // expm1(y) = 2^k em + (2^k - 1): exact for k = 0, one rounding otherwise.
    let m = two_k * em + (two_k - 1.0);
    let t = m / (m + 2.0);
    let t = t.copysign(x);
    if x.is_nan() {
        x
    } else {
        t
    }
}

/// tanh of every element, in place. With AVX2 available the same loop is compiled for
/// 256-bit vectors; the per-element operations are unchanged, so are the bits.
pub fn tanh_in_place(v: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            unsafe { tanh_avx2(v) };
            return;
        }
    }
    for x in v.iter_mut() {
        *x = tanh(*x);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn tanh_avx2(v: &mut [f64]) {
    for x in v.iter_mut() {
        *x = tanh(*x);
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn agrees_with_libm_to_a_few_ulp() {
        let mut worst = 0.0f64;
        let mut x = -20.0;
        while x < 20.0 {
            let a = super::tanh(x);
            let b = <f64 as hialpha_core::real::Real>::tanh(x);
            let ulp = if b == 0.0 {
                f64::MIN_POSITIVE
            } else {
                (b.abs() * f64::EPSILON).max(f64::MIN_POSITIVE)
            };
            worst = worst.max((a - b).abs() / ulp);
            x += 0.000_731;
        }
        for &x in &[0.0, 1e-300, -1e-20, 1e-9, 0.3465, 0.3466, 19.5, -30.0] {
            let (a, b) = (super::tanh(x), <f64 as hialpha_core::real::Real>::tanh(x));
            assert!(
                (a - b).abs() <= 4.0 * b.abs() * f64::EPSILON,
                "{x}: {a} vs {b}"
            );
        }
        assert!(super::tanh(f64::NAN).is_nan());
        let mut v: Vec<f64> = (0..1000).map(|i| i as f64 * 0.037 - 18.0).collect();
        let w: Vec<f64> = v.iter().map(|&x| super::tanh(x)).collect();
        super::tanh_in_place(&mut v);
        assert_eq!(v, w, "vectorised loop gives the scalar bits");
        assert!(worst <= 4.0, "worst error {worst} ulp");
    }
}

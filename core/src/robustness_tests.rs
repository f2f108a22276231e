//! Property tests: arbitrary inputs (NaN, infinities, zero and negative airspeed, absurd
//! angles, any step size, any bytes) never panic; a refused step leaves the state exactly as it
//! was; accepted steps give finite outputs for any finite input.

use crate::aero::{AeroInput, AeroModel, AeroState, ModelKind};
use crate::default_model::{aero_set_f32, aero_set_f64};
use crate::status::StepError;
use proptest::prelude::*;
use std::vec::Vec;

fn any_input() -> impl Strategy<Value = (f64, f64, f64, f64, f64)> {
    let v = prop_oneof![
        4 => -10.0..10.0f64,
        1 => prop::num::f64::ANY,
        1 => Just(0.0),
        1 => -1e6..1e6f64,
    ];
    let dt = prop_oneof![
        4 => 1e-5..0.1f64,
        1 => prop::num::f64::ANY,
        1 => Just(0.0),
    ];
    (v.clone(), v.clone(), v.clone(), v, dt)
}

fn kinds() -> impl Strategy<Value = ModelKind> {
    (0u32..5).prop_map(|k| ModelKind::from_index(k).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, ..ProptestConfig::default() })]

    #[test]
    fn random_input_sequences_never_panic(
        kind in kinds(),
        steps in prop::collection::vec(any_input(), 1..25),
    ) {
        let mut m = AeroModel::new(aero_set_f64(), kind).unwrap();
        let mut m32 = AeroModel::new(aero_set_f32(), kind).unwrap();
        for (alpha, q, v, canard, dt) in steps {
            let input = AeroInput { alpha_rad: alpha, q_rad_s: q, airspeed_m_s: v, canard_rad: canard };
            let before = m.state();
            match m.step(&input, dt) {
                Ok(o) => {
                    // Every accepted step is finite, whatever the (finite) input magnitude.
                    prop_assert!(o.cl.is_finite() && o.cd.is_finite() && o.cm.is_finite() && o.x_sep.is_finite(), "{o:?}");
                }
                Err(e) => {
                    prop_assert_eq!(m.state(), before);
                    let finite_in = [alpha, q, v, canard].iter().all(|x| x.is_finite());
                    let dt_ok = dt.is_finite() && dt > 0.0;
                    prop_assert!(!(finite_in && dt_ok) || e == StepError::NonFiniteInput);
                    if !dt_ok && finite_in {
                        prop_assert_eq!(e, StepError::InvalidStepSize);
                    }
                }
            }
            let i32_ = AeroInput {
                alpha_rad: alpha as f32, q_rad_s: q as f32, airspeed_m_s: v as f32, canard_rad: canard as f32,
            };
            let before = m32.state();
            match m32.step(&i32_, dt as f32) {
                Ok(o) => prop_assert!(o.cl.is_finite() && o.cd.is_finite() && o.cm.is_finite(), "f32 {o:?}"),
                Err(_) => prop_assert_eq!(m32.state(), before),
            }
            if m.reset(&input).is_err() {
                prop_assert!(![alpha, q, v, canard].iter().all(|x| x.is_finite()));
            }
        }
        // Whatever happened, the state serializes and reads back identically.
        let mut buf = [0u8; AeroState::<f64>::SERIALIZED_LEN];
        m.state().to_bytes(&mut buf).unwrap();
        prop_assert_eq!(AeroState::<f64>::from_bytes(&buf).unwrap(), m.state());
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..4096), cut in 0usize..64) {
        let _ = AeroState::<f64>::from_bytes(&bytes);
        let _ = AeroState::<f32>::from_bytes(&bytes);
        // A valid state with bytes flipped: refused or accepted, never a panic.
        let m = AeroModel::new(aero_set_f64(), ModelKind::Recurrent).unwrap();
        let mut buf: Vec<u8> = std::vec![0u8; AeroState::<f64>::SERIALIZED_LEN];
        m.state().to_bytes(&mut buf).unwrap();
        for (i, b) in bytes.iter().take(cut).enumerate() {
            let at = (usize::from(*b) * 7919 + i * 104_729) % buf.len();
            buf[at] ^= b | 1;
        }
        if let Ok(s) = AeroState::<f64>::from_bytes(&buf) {
            let mut m2 = AeroModel::new(aero_set_f64(), s.kind()).unwrap();
            m2.set_state(&s).unwrap();
            let input = AeroInput { alpha_rad: 0.3, q_rad_s: 0.0, airspeed_m_s: 30.0, canard_rad: 0.0 };
            let _ = m2.step(&input, 1e-3);
        }
    }
}

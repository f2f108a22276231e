//! Checks of the shipped default model ([`crate::default_model`]), which `hialpha identify`
//! generates from the example campaign (the byte-identity of a regeneration and the 1e-12
//! agreement with the tool's own predictions are tested in `train/tests/default_model.rs`).
//! Here: what any identified set must satisfy whatever the data's noise: every kind present for
//! cl, cd, cm in f64 and f32; the f32 tables the rounding of the f64 ones; every model at rest
//! on its static curve; a lift and pitch break where the example's truth puts the stall (a
//! pitch break near 31 deg); a lag hysteresis loop of the right sense; the networks close to
//! the table models; finite outputs for violent inputs.

use crate::aero::{AeroInput, AeroModel, ModelKind};
use crate::default_model::*;
use libm::sin;

const DEG: f64 = core::f64::consts::PI / 180.0;

fn at(m: &mut AeroModel<'_, f64>, deg: f64, v: f64) -> crate::aero::AeroOutput<f64> {
    m.reset(&AeroInput {
        alpha_rad: deg * DEG,
        q_rad_s: 0.0,
        airspeed_m_s: v,
        canard_rad: 0.0,
    })
    .unwrap()
}

#[test]
fn every_kind_and_coefficient_is_present_and_f32_is_the_rounding() {
    for k in ModelKind::ALL {
        let cs = aero_set_f64().models[k.index()].unwrap_or_else(|| panic!("{k:?} missing"));
        let cs32 = aero_set_f32().models[k.index()].unwrap_or_else(|| panic!("{k:?} missing"));
        for (name, m, m32) in [
            ("cl", cs.cl, cs32.cl),
            ("cd", cs.cd, cs32.cd),
            ("cm", cs.cm, cs32.cm),
        ] {
            let m = m.unwrap_or_else(|| panic!("{k:?} {name} missing"));
            let m32 = m32.unwrap_or_else(|| panic!("{k:?} f32 {name} missing"));
            assert_eq!(m.check(), Ok(()), "{k:?} {name}");
            assert_eq!(m32.check(), Ok(()), "{k:?} f32 {name}");
        }
    }
    for k in ModelKind::ALL {
        assert!(AeroModel::new(aero_set_f64(), k).is_ok(), "{k:?}");
        assert!(AeroModel::new(aero_set_f32(), k).is_ok(), "{k:?}");
    }
    assert_eq!(aero_set_f64().reference_length_m, REFERENCE_LENGTH_M_F64);
    assert_eq!(REFERENCE_LENGTH_M_F32, REFERENCE_LENGTH_M_F64 as f32);
    assert_eq!(TAU1_F32, TAU1_F64 as f32);
    assert_eq!(TAU2_F32, TAU2_F64 as f32);
    for (a, b) in [
        (&ALPHA_RAD_F64[..], &ALPHA_RAD_F32[..]),
        (&X0_F64[..], &X0_F32[..]),
        (&CL_STATIC_F64[..], &CL_STATIC_F32[..]),
        (&CM_DELTA_F64[..], &CM_DELTA_F32[..]),
        (&CD_LINEAR_F64[..], &CD_LINEAR_F32[..]),
    ] {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert_eq!(*y, *x as f32);
        }
    }
    assert_eq!(CL_FF_F32.w1[3][1], CL_FF_F64.w1[3][1] as f32);
    assert_eq!(CM_NARX_F32.mlp.b1[2], CM_NARX_F64.mlp.b1[2] as f32);
    // The grid is increasing and the separation point falls from attached to separated.
    assert!(ALPHA_RAD_F64.windows(2).all(|w| w[1] > w[0]));
    assert!(X0_F64[0] > 0.95 && X0_F64[X0_F64.len() - 1] < 0.05);
    assert!(X0_F64.windows(2).all(|w| w[1] <= w[0]));
    assert!(TAU1_F64 > 0.0 && TAU1_F64.is_finite() && TAU2_F64.is_finite());
}

#[test]
fn table_models_at_rest_are_on_the_static_curve() {
    let set = aero_set_f64();
    let stat = crate::table::Table1::new(&ALPHA_RAD_F64, &CL_STATIC_F64).unwrap();
    let stat_cm = crate::table::Table1::new(&ALPHA_RAD_F64, &CM_STATIC_F64).unwrap();
    for kind in [
        ModelKind::QuasiSteady,
        ModelKind::StateSpace,
        ModelKind::Onera,
    ] {
        let mut m = AeroModel::new(set, kind).unwrap();
        for i in 0..=40 {
            let deg = -4.0 + 1.5 * i as f64;
            let o = at(&mut m, deg, 30.0);
            let e = (o.cl - stat.eval(deg * DEG).value).abs();
            let e_m = (o.cm - stat_cm.eval(deg * DEG).value).abs();
            assert!(e < 1e-12 && e_m < 1e-12, "{kind:?} at {deg} deg: {e} {e_m}");
            // Held at rest, it stays there.
            let o2 = m
                .step(
                    &AeroInput {
                        alpha_rad: deg * DEG,
                        q_rad_s: 0.0,
                        airspeed_m_s: 30.0,
                        canard_rad: 0.0,
                    },
                    0.01,
                )
                .unwrap();
            assert!((o2.cl - o.cl).abs() < 1e-12, "{kind:?} at {deg} deg drifts");
        }
    }
}

#[test]
fn lift_and_pitch_break_where_the_campaign_stalls() {
    let set = aero_set_f64();
    let mut m = AeroModel::new(set, ModelKind::QuasiSteady).unwrap();
    // Static lift maximum between 25 and 40 deg (the example's truth stalls near 31 deg).
    let (mut best, mut best_deg) = (f64::MIN, 0.0);
    for i in 0..=100 {
        let deg = 0.5 * i as f64;
        let o = at(&mut m, deg, 30.0);
        if o.cl > best {
            best = o.cl;
            best_deg = deg;
        }
    }
    assert!(
        (25.0..=40.0).contains(&best_deg),
        "cl max at {best_deg} deg"
    );
    let (o10, o20) = (at(&mut m, 10.0, 30.0), at(&mut m, 20.0, 30.0));
    assert!(o20.cl > o10.cl + 0.2, "lift slope {o10:?} {o20:?}");
    // The separation point crosses 1/2 in the same band, and cm breaks nose-down past it.
    let half = X0_F64
        .windows(2)
        .zip(ALPHA_RAD_F64.windows(2))
        .find(|(x, _)| x[0] >= 0.5 && x[1] < 0.5)
        .map(|(_, a)| a[0] / DEG)
        .unwrap();
    assert!((25.0..=40.0).contains(&half), "x0 = 0.5 near {half} deg");
    let (c_before, c_after) = (at(&mut m, half - 8.0, 30.0), at(&mut m, half + 8.0, 30.0));
    assert!(
        c_after.cm < c_before.cm - 0.02,
        "pitch break {c_before:?} {c_after:?}"
    );
    assert!(c_before.x_sep > 0.8 && c_after.x_sep < 0.2);
}

/// A large-amplitude oscillation through stall, flown by every kind: lag hysteresis of the
/// right sense (more lift on the way up) for the state-space model, loops for the ONERA model,
/// the networks within a noise-sized distance of the state-space model, everything finite.
#[test]
fn unsteady_kinds_follow_the_lag_model_through_stall() {
    let set = aero_set_f64();
    let (v, f_hz) = (30.9, 0.8);
    let dt = NARX_SAMPLE_PERIOD_S_F64;
    let input = |t: f64| AeroInput {
        alpha_rad: (30.0 + 15.0 * sin(2.0 * core::f64::consts::PI * f_hz * t)) * DEG,
        q_rad_s: 15.0
            * DEG
            * 2.0
            * core::f64::consts::PI
            * f_hz
            * libm::cos(2.0 * core::f64::consts::PI * f_hz * t),
        airspeed_m_s: v,
        canard_rad: 0.0,
    };
    let mut models: [AeroModel<'_, f64>; 5] =
        ModelKind::ALL.map(|k| AeroModel::new(set, k).unwrap());
    for m in models.iter_mut() {
        m.reset(&input(0.0)).unwrap();
    }
    let n = (4.0 / dt) as usize;
    let mut se = [0.0; 5];
    let mut area = [0.0; 5];
    let (mut up, mut down) = (None, None);
    let mut prev_alpha = input(0.0).alpha_rad;
    for k in 1..=n {
        let t = k as f64 * dt;
        let i = input(t);
        let o: [crate::aero::AeroOutput<f64>; 5] = core::array::from_fn(|j| {
            let o = models[j].step(&i, dt).unwrap();
            assert!(o.cl.is_finite() && o.cd.is_finite() && o.cm.is_finite());
            o
        });
        if t < 1.25 {
            prev_alpha = i.alpha_rad;
            continue;
        }
        let ss = o[ModelKind::StateSpace.index()].cl;
        for j in 0..5 {
            se[j] += (o[j].cl - ss) * (o[j].cl - ss);
            area[j] += o[j].cl * (i.alpha_rad - prev_alpha);
        }
        let ph = (2.0 * core::f64::consts::PI * f_hz * t) % (2.0 * core::f64::consts::PI);
        let a = libm::asin(1.0 / 3.0); // alpha = 35 deg rising at a, falling at pi - a
        if (ph - a).abs() < 0.03 {
            up = Some(ss);
        }
        if (ph - (core::f64::consts::PI - a)).abs() < 0.03 {
            down = Some(ss);
        }
        prev_alpha = i.alpha_rad;
    }
    let (up, down) = (up.unwrap(), down.unwrap());
    assert!(up > down + 0.05, "state space: cl up {up} down {down}");
    let m = n as f64;
    for kind in [
        ModelKind::FeedForward,
        ModelKind::Recurrent,
        ModelKind::Onera,
    ] {
        let rmse = libm::sqrt(se[kind.index()] / m);
        assert!(
            rmse < 0.15,
            "{kind:?} departs from the state-space model by {rmse}"
        );
    }
    // Loop areas (cl d alpha over the cycles): clockwise for a lag, as the state-space one.
    let ss_area = area[ModelKind::StateSpace.index()];
    assert!(ss_area.abs() > 1e-3, "{ss_area}");
    for kind in [ModelKind::Recurrent, ModelKind::Onera] {
        let a = area[kind.index()];
        assert!(
            a * ss_area > 0.0,
            "{kind:?} loop {a} vs state space {ss_area}"
        );
    }
}

#[test]
fn violent_inputs_give_finite_outputs_in_f64_and_f32() {
    let mut seed = 0x1234_5678_9abc_def0_u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for k in ModelKind::ALL {
        let mut m = AeroModel::new(aero_set_f64(), k).unwrap();
        let mut m32 = AeroModel::new(aero_set_f32(), k).unwrap();
        for s in 0..2000 {
            let i = AeroInput {
                alpha_rad: (-40.0 + 160.0 * next()) * DEG,
                q_rad_s: -5.0 + 10.0 * next(),
                airspeed_m_s: 1.0 + 150.0 * next(),
                canard_rad: (-30.0 + 60.0 * next()) * DEG,
            };
            let i32_ = AeroInput {
                alpha_rad: i.alpha_rad as f32,
                q_rad_s: i.q_rad_s as f32,
                airspeed_m_s: i.airspeed_m_s as f32,
                canard_rad: i.canard_rad as f32,
            };
            let dt = 1e-4 + 0.05 * next();
            let (o, o32) = if s == 0 {
                (m.reset(&i).unwrap(), m32.reset(&i32_).unwrap())
            } else {
                (m.step(&i, dt).unwrap(), m32.step(&i32_, dt as f32).unwrap())
            };
            for v in [o.cl, o.cd, o.cm, o.x_sep] {
                assert!(v.is_finite(), "{k:?} step {s}: {o:?}");
            }
            for v in [o32.cl, o32.cd, o32.cm, o32.x_sep] {
                assert!(v.is_finite(), "{k:?} f32 step {s}: {o32:?}");
            }
        }
    }
}

//! Checks that the shipped default model ([`crate::default_model`]) is what its documentation
//! says: the tables are the stated analytic functions, the f32 tables their rounding, and the
//! models behave as documented.

use crate::aero::{AeroInput, AeroModel, ModelKind};
use crate::default_model::*;
use libm::{cos, exp, sin};

const DEG: f64 = core::f64::consts::PI / 180.0;
const ALPHA_STAR: f64 = 31.8 * DEG;
const WIDTH: f64 = 3.0 * DEG;

fn x0(a: f64) -> f64 {
    1.0 / (1.0 + exp((a - ALPHA_STAR) / WIDTH))
}

fn check(name: &str, t64: &[f64], t32: &[f32], f: &dyn Fn(f64) -> f64) {
    assert_eq!(t64.len(), ALPHA_RAD_F64.len(), "{name}");
    for (i, (&v, &w)) in t64.iter().zip(t32).enumerate() {
        let a = (-10.0 + 2.5 * i as f64) * DEG;
        assert_eq!(ALPHA_RAD_F64[i], a, "alpha {i}");
        assert_eq!(v, f(a), "{name}[{i}]");
        assert_eq!(w, v as f32, "{name}_F32[{i}]");
    }
}

#[test]
fn tables_are_the_documented_functions() {
    let (t1, t2) = (TAU1_F64, TAU2_F64);
    let cl = (
        |a: f64| 0.05 * cos(a) + 2.8 * sin(a) * cos(a),
        |a: f64| 0.05 * cos(a) + 1.6 * sin(a) * cos(a),
    );
    let cd = (
        |a: f64| 0.02 + 1.0 * sin(a) * sin(a),
        |a: f64| 0.05 + 1.6 * sin(a) * sin(a),
    );
    let cm = (|a: f64| 0.02 - 0.25 * sin(a), |a: f64| -0.05 - 0.6 * sin(a));
    let blend = |att: f64, sep: f64, a: f64| sep + x0(a) * (att - sep);
    let adot = |d: f64, a: f64| 2.0 * (t1 + t2) * d * x0(a) * (1.0 - x0(a)) / WIDTH;
    check("ALPHA_RAD", &ALPHA_RAD_F64, &ALPHA_RAD_F32, &|a| a);
    check("X0", &X0_F64, &X0_F32, &x0);
    check("CL_STATIC", &CL_STATIC_F64, &CL_STATIC_F32, &|a| {
        blend(cl.0(a), cl.1(a), a)
    });
    check("CL_DELTA", &CL_DELTA_F64, &CL_DELTA_F32, &|a| {
        cl.0(a) - cl.1(a)
    });
    check("CL_Q", &CL_Q_F64, &CL_Q_F32, &|a| 3.0 * (0.4 + 0.6 * x0(a)));
    check("CL_ALPHA_DOT", &CL_ALPHA_DOT_F64, &CL_ALPHA_DOT_F32, &|a| {
        adot(cl.0(a) - cl.1(a), a)
    });
    check("CD_STATIC", &CD_STATIC_F64, &CD_STATIC_F32, &|a| {
        blend(cd.0(a), cd.1(a), a)
    });
    check("CD_DELTA", &CD_DELTA_F64, &CD_DELTA_F32, &|a| {
        cd.0(a) - cd.1(a)
    });
    check("CD_Q", &CD_Q_F64, &CD_Q_F32, &|_| 0.0);
    check("CD_ALPHA_DOT", &CD_ALPHA_DOT_F64, &CD_ALPHA_DOT_F32, &|a| {
        adot(cd.0(a) - cd.1(a), a)
    });
    check("CM_STATIC", &CM_STATIC_F64, &CM_STATIC_F32, &|a| {
        blend(cm.0(a), cm.1(a), a)
    });
    check("CM_DELTA", &CM_DELTA_F64, &CM_DELTA_F32, &|a| {
        cm.0(a) - cm.1(a)
    });
    check("CM_Q", &CM_Q_F64, &CM_Q_F32, &|a| {
        -8.0 * (0.4 + 0.6 * x0(a))
    });
    check("CM_ALPHA_DOT", &CM_ALPHA_DOT_F64, &CM_ALPHA_DOT_F32, &|a| {
        adot(cm.0(a) - cm.1(a), a)
    });
    assert_eq!(TAU1_F32, TAU1_F64 as f32);
    assert_eq!(TAU2_F32, TAU2_F64 as f32);
    assert_eq!(REFERENCE_LENGTH_M_F32, REFERENCE_LENGTH_M_F64 as f32);
}

#[test]
fn pitch_break_and_lag_hysteresis() {
    // Static lift rises, breaks near a*, and cm breaks nose-down.
    let set = aero_set_f64();
    let mut m = AeroModel::new(set, ModelKind::QuasiSteady).unwrap();
    let at = |m: &mut AeroModel<'_, f64>, deg: f64| {
        m.reset(&AeroInput {
            alpha_rad: deg * DEG,
            q_rad_s: 0.0,
            airspeed_m_s: 30.0,
            canard_rad: 0.0,
        })
        .unwrap()
    };
    let (o20, o30, o45) = (at(&mut m, 20.0), at(&mut m, 30.0), at(&mut m, 45.0));
    assert!(
        o30.cl > o20.cl && o45.cl < o30.cl,
        "{o20:?} {o30:?} {o45:?}"
    );
    assert!(o45.cm < o30.cm - 0.1);
    assert!(o20.x_sep > 0.9 && o45.x_sep < 0.1);

    // A large-amplitude oscillation through stall gives a lift hysteresis loop: on the way
    // up the flow stays attached longer, so cl(up) > cl(down) near a*.
    let mut s = AeroModel::new(set, ModelKind::StateSpace).unwrap();
    let (v, f_hz, dt) = (30.0, 1.0, 1e-3);
    let input = |t: f64| AeroInput {
        alpha_rad: (30.0 + 15.0 * sin(2.0 * core::f64::consts::PI * f_hz * t)) * DEG,
        q_rad_s: 0.0,
        airspeed_m_s: v,
        canard_rad: 0.0,
    };
    s.reset(&input(0.0)).unwrap();
    let (mut up, mut down) = (None, None);
    for i in 1..=2000 {
        let t = i as f64 * dt;
        let o = s.step(&input(t), dt).unwrap();
        // alpha crosses 35 deg rising at phase asin(1/3) and falling at pi - asin(1/3).
        let ph = (2.0 * core::f64::consts::PI * f_hz * t) % (2.0 * core::f64::consts::PI);
        if t > 1.0 && (ph - libm::asin(1.0 / 3.0)).abs() < 0.004 {
            up = Some(o.cl);
        }
        if t > 1.0 && (ph - (core::f64::consts::PI - libm::asin(1.0 / 3.0))).abs() < 0.004 {
            down = Some(o.cl);
        }
    }
    let (up, down) = (up.unwrap(), down.unwrap());
    assert!(up > down + 0.05, "up {up} down {down}");
}

#[test]
fn networks_in_the_core_are_the_generator_networks() {
    use crate::default_model_gen::{ff_net, narx_net};
    for (c, (ff, narx)) in [
        (&CL_FF_F64, &CL_NARX_F64),
        (&CD_FF_F64, &CD_NARX_F64),
        (&CM_FF_F64, &CM_NARX_F64),
    ]
    .into_iter()
    .enumerate()
    {
        let (g_ff, g_narx) = (ff_net(c), narx_net(c));
        for i in 0..20 {
            let t = i as f64 * 0.37;
            let x3 = [0.1 + 0.05 * t, 0.003 * sin(t), -0.002 * cos(t)];
            assert_eq!(ff.forward(&x3).0[0], g_ff.eval(&x3));
            let x5 = [x3[0], x3[1], x3[0] - 0.01, x3[2], 0.4 * cos(t)];
            assert_eq!(narx.mlp.forward(&x5).0[0], g_narx.eval(&x5));
        }
    }
}

#[test]
fn recurrent_and_onera_models_follow_the_separation_lag_model() {
    // The NARX was fitted to the state-space model at 30 m/s with a 5 ms period; flown closed
    // loop through an oscillation it did not see, it must stay within its documented error.
    let set = aero_set_f64();
    let mut ss = AeroModel::new(set, ModelKind::StateSpace).unwrap();
    let mut rnn = AeroModel::new(set, ModelKind::Recurrent).unwrap();
    let mut on = AeroModel::new(set, ModelKind::Onera).unwrap();
    let input = |t: f64| AeroInput {
        alpha_rad: (30.0 + 20.0 * sin(2.0 * core::f64::consts::PI * 0.8 * t)) * DEG,
        q_rad_s: 0.0,
        airspeed_m_s: 30.0,
        canard_rad: 0.0,
    };
    for m in [&mut ss, &mut rnn, &mut on] {
        m.reset(&input(0.0)).unwrap();
    }
    let (mut se, mut loop_area_onera) = (0.0, 0.0);
    let n = 800;
    let mut prev_alpha = input(0.0).alpha_rad;
    for k in 1..=n {
        let i = input(k as f64 * 0.005);
        let a = ss.step(&i, 0.005).unwrap();
        let b = rnn.step(&i, 0.005).unwrap();
        let o = on.step(&i, 0.005).unwrap();
        se += (a.cl - b.cl) * (a.cl - b.cl);
        // Signed area of the cl(alpha) loop: nonzero for a model with memory.
        loop_area_onera += o.cl * (i.alpha_rad - prev_alpha);
        prev_alpha = i.alpha_rad;
    }
    let rmse = libm::sqrt(se / n as f64);
    assert!(rmse < 0.03, "NARX closed-loop RMSE {rmse}");
    assert!(
        loop_area_onera.abs() > 1e-3,
        "ONERA loop area {loop_area_onera}"
    );
}

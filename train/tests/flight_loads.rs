//! The core's load breakdown, which the virtual flight test's truth and accelerometers come
//! from: in trimmed level flight the specific force balances gravity, the aerodynamic and
//! thrust moments cancel, and aerodynamics plus thrust is the whole force.

use hialpha_core::aircraft::{data, eom, AeroMode, Aircraft};

#[test]
fn in_trimmed_level_flight_the_loads_balance_gravity() {
    for mode in [AeroMode::QuasiSteady, AeroMode::Unsteady] {
        let ac = Aircraft::<f64>::new(data::generic_fighter::<f64>(), mode).unwrap();
        let t = ac.trim_level(150.0, 3000.0, 0.0, 0).unwrap();
        let lb = ac.load_breakdown(&t.state, &t.controls);
        let o = ac.outputs(&t.state, &t.controls);
        let g = eom::GRAVITY_M_S2;
        let (st, ct) = o.theta_rad.sin_cos();
        // Level, wings level: the accelerometers read -g_body = (g sin theta, 0, -g cos theta).
        let want = [g * st, 0.0, -g * ct];
        for k in 0..3 {
            assert!(
                (lb.specific_force_m_s2[k] - want[k]).abs() < 1e-3,
                "{mode:?}: specific force {:?} against {want:?}",
                lb.specific_force_m_s2
            );
        }
        for k in 0..3 {
            let m = lb.aero_moment_n_m[k] + lb.thrust_moment_n_m[k];
            assert!(m.abs() < 10.0, "{mode:?}: moment {k} {m} N m in trim");
            let f = (lb.aero_force_n[k] + lb.thrust_force_n[k]) / t.state.mass.mass_kg;
            assert!((f - lb.specific_force_m_s2[k]).abs() < 1e-12);
        }
        assert!((lb.thrust_n - o.thrust_n).abs() < 1e-9);
        assert!(lb.thrust_n > 0.0 && lb.dynamic_pressure_pa > 1.0e4);
        // Lift about the weight, drag about the thrust.
        let qs = lb.dynamic_pressure_pa * ac.data().reference_area_m2;
        let cz = lb.aero_force_n[2] / qs;
        assert!(cz < 0.0);
    }
}

//! The aircraft core against analytic solutions: torque-free rigid body, vertical drop with
//! drag, engine step response (Eq. 2.4), linearised short-period and phugoid modes, steady
//! turn radius; plus the data set's Cobra conditions and NaN-freedom under violent inputs.

use hialpha_core::aircraft::{
    data, eom, mass, rk4, AeroMode, Aircraft, AircraftData, Controls, InitialCondition, SPOOL,
    STATE_LEN,
};

const G: f64 = eom::GRAVITY_M_S2;

fn props(inertia: [[f64; 3]; 3]) -> mass::MassProperties<f64> {
    let basic = mass::BasicMass {
        mass_kg: 1000.0,
        cg_m: [0.0; 3],
        inertia_kg_m2: inertia,
        fuel_kg: 0.0,
    };
    mass::combine(&basic, &[], 0).unwrap()
}

fn rigid_state(w: [f64; 3]) -> [f64; eom::RIGID_LEN] {
    let mut x = [0.0; eom::RIGID_LEN];
    x[eom::QUAT..eom::QUAT + 4].copy_from_slice(&eom::quat_from_euler(0.2, -0.4, 1.0));
    x[eom::RATE..eom::RATE + 3].copy_from_slice(&w);
    x
}

fn torque_free_step(
    x: &[f64; eom::RIGID_LEN],
    m: &mass::MassProperties<f64>,
    dt: f64,
) -> [f64; eom::RIGID_LEN] {
    let lam = hialpha_core::aircraft::QUAT_NORM_GAIN_PER_STEP / dt;
    rk4::rk4_step(x, dt, |s, o| {
        eom::derivative(s, [0.0; 3], [0.0; 3], m, [0.0; 3], lam, o)
    })
}

fn mat_vec(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

#[test]
fn torque_free_body_keeps_energy_momentum_and_quaternion_norm() {
    // Triaxial body with a product of inertia; spin mostly about the major axis.
    let inertia = [
        [1000.0, 0.0, -80.0],
        [0.0, 2000.0, 0.0],
        [-80.0, 0.0, 2600.0],
    ];
    let m = props(inertia);
    let mut x = rigid_state([0.3, -0.2, 1.1]);
    let invariants = |x: &[f64; eom::RIGID_LEN]| {
        let w = [x[10], x[11], x[12]];
        let iw = mat_vec(&inertia, w);
        let e = 0.5 * (w[0] * iw[0] + w[1] * iw[1] + w[2] * iw[2]);
        let c = eom::dcm([x[3], x[4], x[5], x[6]]);
        (
            e,
            mat_vec(&c, iw),
            x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6],
        )
    };
    let (e0, h0, _) = invariants(&x);
    let dt = 0.002;
    let mut worst = (0.0_f64, 0.0_f64, 0.0_f64);
    for _ in 0..(100.0 / dt) as usize {
        x = torque_free_step(&x, &m, dt);
        let (e, h, n2) = invariants(&x);
        let dh = ((h[0] - h0[0]).powi(2) + (h[1] - h0[1]).powi(2) + (h[2] - h0[2]).powi(2)).sqrt();
        let h0n = (h0[0].powi(2) + h0[1].powi(2) + h0[2].powi(2)).sqrt();
        worst = (
            worst.0.max(((e - e0) / e0).abs()),
            worst.1.max(dh / h0n),
            worst.2.max((n2 - 1.0).abs()),
        );
    }
    assert!(worst.0 < 1e-9, "relative energy drift {:.3e}", worst.0);
    assert!(
        worst.1 < 1e-9,
        "relative angular momentum drift {:.3e}",
        worst.1
    );
    assert!(worst.2 < 1e-12, "quaternion norm error {:.3e}", worst.2);
}

#[test]
fn axisymmetric_body_precesses_at_the_analytic_rate() {
    // I1 = I2 = 1000, I3 = 1800, w3 = 2 rad/s: body-frame precession (I3 - I1)/I1 w3 = 1.6 rad/s.
    let (i1, i3, w3, a) = (1000.0, 1800.0, 2.0, 0.3);
    let m = props([[i1, 0.0, 0.0], [0.0, i1, 0.0], [0.0, 0.0, i3]]);
    let mut x = rigid_state([a, 0.0, w3]);
    let omega = (i3 - i1) / i1 * w3;
    let dt = 0.002;
    let n = (100.0 / dt) as usize;
    for _ in 0..n {
        x = torque_free_step(&x, &m, dt);
    }
    let t = n as f64 * dt;
    assert!(
        (x[10] - a * (omega * t).cos()).abs() < 1e-8,
        "p {} vs {}",
        x[10],
        a * (omega * t).cos()
    );
    assert!((x[11] - a * (omega * t).sin()).abs() < 1e-8);
    assert!((x[12] - w3).abs() < 1e-12);
}

#[test]
fn vertical_drop_with_drag_follows_tanh_to_terminal_speed() {
    // Quadratic drag at constant density: w(t) = Vt tanh(g t / Vt), Vt = sqrt(2 m g / (rho CdA)).
    let m = props([[100.0, 0.0, 0.0], [0.0, 100.0, 0.0], [0.0, 0.0, 100.0]]);
    let (rho, cda): (f64, f64) = (1.1, 2.0);
    let vt = (2.0 * 1000.0 * G / (rho * cda)).sqrt();
    let mut x = [0.0; eom::RIGID_LEN];
    x[eom::QUAT] = 1.0;
    let dt = 0.01;
    for k in 1..=6000 {
        x = rk4::rk4_step(&x, dt, |s, o| {
            let v: [f64; 3] = [s[7], s[8], s[9]];
            let sp = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let f = v.map(|c| -0.5 * rho * cda * sp * c);
            eom::derivative(s, f, [0.0; 3], &m, [0.0; 3], 50.0, o)
        });
        let t = k as f64 * dt;
        let exact = vt * (G * t / vt).tanh();
        assert!(
            (x[9] - exact).abs() < 1e-7 * vt,
            "t {t}: {} vs {exact}",
            x[9]
        );
        // Distance fallen: (Vt^2 / g) ln cosh(g t / Vt).
        if k % 1000 == 0 {
            let d = vt * vt / G * (G * t / vt).cosh().ln();
            assert!(
                (x[2] - d).abs() < 1e-6 * d.max(1.0),
                "t {t}: z {} vs {d}",
                x[2]
            );
        }
    }
    assert!(
        (x[9] - vt).abs() < 1e-4 * vt,
        "terminal speed {} vs {vt}",
        x[9]
    );
}

fn stable_fighter() -> AircraftData<f64> {
    // The generic fighter with its cg 0.4 m forward (about 11 % MAC of static margin), so that
    // the short period is a damped oscillation that can be measured.
    // No fuel burn: the analytic references below assume a constant mass.
    let mut d = data::generic_fighter::<f64>();
    d.basic_mass.cg_m = [0.4, 0.0, 0.0];
    d.basic_mass.fuel_kg = 0.0;
    d
}

#[test]
fn engine_step_response_matches_eq_2_4() {
    let ac = Aircraft::new(data::generic_fighter::<f64>(), AeroMode::Unsteady).unwrap();
    let trim = ac.trim_level(150.0, 3000.0, 0.0, 0).unwrap();
    let e = ac.data().engine;
    let n0 = trim.state.x[SPOOL];
    let dn = e.commanded_spool(e.fuel_flow(1.0)) - n0;
    let (t1, t2, t0) = (e.tau1_s, e.tau2_s, e.tau0_s);
    let mut s = trim.state;
    let c = Controls {
        throttle: 1.0,
        ..trim.controls
    };
    let dt = 0.005;
    let mut worst: f64 = 0.0;
    for k in 1..=1200 {
        ac.step(&mut s, &c, dt).unwrap();
        let t = k as f64 * dt - t0;
        let exact = if t <= 0.0 {
            n0
        } else {
            n0 + dn * (1.0 - (t1 * (-t / t1).exp() - t2 * (-t / t2).exp()) / (t1 - t2))
        };
        worst = worst.max((s.x[SPOOL] - exact).abs());
    }
    assert!(worst < 1e-7 * dn, "spool error {worst:.3e} of step {dn}");
}

#[test]
fn fuel_delay_follows_time_when_the_step_varies() {
    // Steps alternate 2 ms and 3 ms: the fuel-flow step still reaches the spool exactly tau0
    // after the throttle moved (the delay line keeps each step's length), so the spool follows
    // Eq. 2.4's step response as with a constant step.
    let mut d = data::generic_fighter::<f64>();
    d.basic_mass.fuel_kg = 0.0;
    let ac = Aircraft::new(d, AeroMode::Unsteady).unwrap();
    let trim = ac.trim_level(150.0, 3000.0, 0.0, 0).unwrap();
    let e = ac.data().engine;
    let n0 = trim.state.x[SPOOL];
    let dn = e.commanded_spool(e.fuel_flow(1.0)) - n0;
    let (t1, t2, t0) = (e.tau1_s, e.tau2_s, e.tau0_s);
    let mut s = trim.state;
    let c = Controls {
        throttle: 1.0,
        ..trim.controls
    };
    let mut worst: f64 = 0.0;
    let mut t_abs = 0.0;
    for k in 0..2400 {
        let dt = if k % 2 == 0 { 0.002 } else { 0.003 };
        ac.step(&mut s, &c, dt).unwrap();
        t_abs += dt;
        let t = t_abs - t0;
        let exact = if t <= 1e-12 {
            n0
        } else {
            n0 + dn * (1.0 - (t1 * (-t / t1).exp() - t2 * (-t / t2).exp()) / (t1 - t2))
        };
        worst = worst.max((s.x[SPOOL] - exact).abs());
    }
    assert!(worst < 1e-7 * dn, "spool error {worst:.3e} of step {dn}");
}

#[test]
fn fuel_burn_lowers_the_mass_at_the_fuel_flow_until_the_tanks_are_empty() {
    // 10 kg of fuel at full throttle (7 kg/s, Eq. 2.5): the mass falls linearly, m0 - Qp t,
    // until 10/7 s; then the mass stays, the fuel flow is zero and the engine runs down.
    let mut d = data::generic_fighter::<f64>();
    d.basic_mass.fuel_kg = 10.0;
    let ac = Aircraft::new(d, AeroMode::Unsteady).unwrap();
    let trim = ac.trim_level(150.0, 3000.0, 0.0, 0).unwrap();
    let m0 = trim.state.mass.mass_kg;
    let qp = ac.data().engine.fuel_flow(1.0);
    let c = Controls {
        throttle: 1.0,
        ..trim.controls
    };
    let mut s = trim.state;
    let dt = 0.005;
    let t_empty = 10.0 / qp;
    for k in 1..=1000 {
        ac.step(&mut s, &c, dt).unwrap();
        let t = k as f64 * dt;
        let exact = m0 - qp * t.min(t_empty);
        assert!(
            (s.mass.mass_kg - exact).abs() < 1e-9 * m0,
            "t = {t}: mass {} vs {exact}",
            s.mass.mass_kg
        );
    }
    let o = ac.outputs(&s, &c);
    assert_eq!(o.fuel_flow_kg_s, 0.0);
    assert_eq!(o.fuel_remaining_kg, 0.0);
    assert!(
        s.x[SPOOL] < trim.state.x[SPOOL],
        "no flame-out: spool {}",
        s.x[SPOOL]
    );
    // With stores attached the cg and inertia follow the burnt fuel (a point mass at the
    // basic cg): mass properties equal those recomputed from scratch.
    let mut d = data::generic_fighter::<f64>();
    d.basic_mass.fuel_kg = 500.0;
    let ac = Aircraft::new(d, AeroMode::Unsteady).unwrap();
    let trim = ac.trim_level(150.0, 3000.0, 0.0, 0b0011).unwrap();
    let mut s = trim.state;
    for _ in 0..200 {
        ac.step(&mut s, &c, dt).unwrap();
    }
    let burnt = ac.fuel_burnt_kg(&s);
    assert!((burnt - qp * 1.0).abs() < 1e-9, "burnt {burnt}");
    let mut d2 = data::generic_fighter::<f64>();
    d2.basic_mass.mass_kg -= burnt;
    let ref_mass = mass::combine(&d2.basic_mass, &d2.stores[..4], 0b0011).unwrap();
    for i in 0..3 {
        assert!((s.mass.cg_m[i] - ref_mass.cg_m[i]).abs() < 1e-12);
        for j in 0..3 {
            let (a, b) = (s.mass.inertia_kg_m2[i][j], ref_mass.inertia_kg_m2[i][j]);
            assert!(
                (a - b).abs() < 1e-9 * b.abs().max(1.0),
                "I[{i}][{j}] {a} vs {b}"
            );
        }
    }
    // Releasing a store keeps the fuel burnt so far.
    ac.release_stores(&mut s, 0b0001).unwrap();
    assert!((ac.fuel_burnt_kg(&s) - burnt).abs() < 1e-9);
}

// --- linearised longitudinal modes -------------------------------------------------------

/// Roots of a real polynomial (coefficients, highest power first, leading 1) by Durand-Kerner.
fn poly_roots(c: &[f64]) -> Vec<(f64, f64)> {
    let n = c.len() - 1;
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let mut z: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            let r = (0.4_f64, 0.9_f64);
            let mut p = (1.0, 0.0);
            for _ in 0..k {
                p = mul(p, r);
            }
            p
        })
        .collect();
    for _ in 0..5000 {
        let mut moved: f64 = 0.0;
        for i in 0..n {
            let mut num = (0.0, 0.0);
            for &ci in c {
                num = mul(num, z[i]);
                num.0 += ci;
            }
            let mut den = (1.0, 0.0);
            for j in 0..n {
                if j != i {
                    den = mul(den, (z[i].0 - z[j].0, z[i].1 - z[j].1));
                }
            }
            let d2 = den.0 * den.0 + den.1 * den.1;
            let q = (
                (num.0 * den.0 + num.1 * den.1) / d2,
                (num.1 * den.0 - num.0 * den.1) / d2,
            );
            z[i] = (z[i].0 - q.0, z[i].1 - q.1);
            moved = moved.max(q.0.abs() + q.1.abs());
        }
        if moved < 1e-14 {
            break;
        }
    }
    z
}

/// Characteristic polynomial of a square matrix (Faddeev-LeVerrier).
fn char_poly(a: &[Vec<f64>]) -> Vec<f64> {
    let n = a.len();
    let mut c = vec![1.0];
    let mut m = vec![vec![0.0; n]; n];
    for k in 1..=n {
        // M_k = A M_{k-1} + c_{k-1} I
        let mut am = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..n {
                am[i][j] = (0..n).map(|l| a[i][l] * m[l][j]).sum::<f64>();
            }
            am[i][i] += c[k - 1];
        }
        m = am;
        let tr: f64 = (0..n)
            .map(|i| (0..n).map(|l| a[i][l] * m[l][i]).sum::<f64>())
            .sum();
        c.push(-tr / k as f64);
    }
    c
}

/// Longitudinal state (u, w, q, theta, h) of a wings-level state vector.
fn lon(x: &[f64; STATE_LEN]) -> [f64; 5] {
    let (_, th, _) = eom::euler_from_quat([x[3], x[4], x[5], x[6]]);
    [x[7], x[9], x[11], th, -x[2]]
}

fn with_lon(x0: &[f64; STATE_LEN], l: [f64; 5]) -> [f64; STATE_LEN] {
    let mut x = *x0;
    x[7] = l[0];
    x[9] = l[1];
    x[11] = l[2];
    x[3..7].copy_from_slice(&eom::quat_from_euler(0.0, l[3], 0.0));
    x[2] = -l[4];
    x
}

fn lon_rates(
    ac: &Aircraft<f64>,
    x: &[f64; STATE_LEN],
    c: &Controls<f64>,
    m: &mass::MassProperties<f64>,
) -> [f64; 5] {
    let d = ac.equilibrium_derivative(x, c, m, 0);
    let (_, th, _) = eom::euler_from_quat([x[3], x[4], x[5], x[6]]);
    // theta' = q (wings level); h' = -down'.
    let _ = th;
    [d[7], d[9], d[11], x[11], -d[2]]
}

#[test]
fn short_period_and_phugoid_match_the_linearised_model() {
    // Without the engines' gyroscopic coupling, which ties the short period to the lateral
    // modes and is not in a longitudinal linearisation.
    let mut d = stable_fighter();
    d.engine.rotor_momentum_kg_m2_s = 0.0;
    let ac = Aircraft::new(d, AeroMode::QuasiSteady).unwrap();
    let trim = ac.trim_level(180.0, 3000.0, 0.0, 0).unwrap();
    let m = trim.state.mass;
    let x0 = trim.state.x;
    let l0 = lon(&x0);
    let f0 = lon_rates(&ac, &x0, &trim.controls, &m);
    let steps = [0.01, 0.01, 1e-4, 1e-4, 0.1];
    let mut a = vec![vec![0.0; 5]; 5];
    for j in 0..5 {
        let mut lp = l0;
        let mut lm = l0;
        lp[j] += steps[j];
        lm[j] -= steps[j];
        let fp = lon_rates(&ac, &with_lon(&x0, lp), &trim.controls, &m);
        let fm = lon_rates(&ac, &with_lon(&x0, lm), &trim.controls, &m);
        for i in 0..5 {
            a[i][j] = (fp[i] - fm[i]) / (2.0 * steps[j]);
        }
    }
    assert!(
        f0.iter().take(3).all(|v| v.abs() < 1e-6),
        "not trimmed: {f0:?}"
    );
    let roots = poly_roots(&char_poly(&a));
    let mut osc: Vec<(f64, f64)> = roots.iter().copied().filter(|r| r.1 > 1e-6).collect();
    osc.sort_by(|p, q| q.1.total_cmp(&p.1));
    assert_eq!(
        osc.len(),
        2,
        "expected short period and phugoid pairs, roots {roots:?}"
    );
    let (sp, ph) = (osc[0], osc[1]);
    assert!(sp.0 < 0.0 && ph.0.abs() < 0.1, "modes {sp:?} {ph:?}");

    // Short period: a small vertical-gust-like w perturbation. The linear model x' = A x from
    // the same perturbation gives the reference q(t); its zero crossings and the simulated
    // ones must agree, and the frequency of the crossings must be the eigenvalue's.
    let mut s = trim.state;
    s.x[9] += 1.0;
    let dt = 0.002;
    let n = (6.0 / dt) as usize;
    let zero_crossings = |q: &[f64]| -> Vec<f64> {
        let mut out = Vec::new();
        for k in 1..q.len() {
            if q[k - 1] * q[k] < 0.0 {
                out.push(k as f64 * dt - dt * q[k] / (q[k] - q[k - 1]));
            }
        }
        out
    };
    let mut q_sim = Vec::with_capacity(n);
    for _ in 0..n {
        ac.step(&mut s, &trim.controls, dt).unwrap();
        q_sim.push(s.x[11]);
    }
    let mut dx = [0.0, 1.0, 0.0, 0.0, 0.0];
    let mut q_lin = Vec::with_capacity(n);
    for _ in 0..n {
        dx = rk4::rk4_step(&dx, dt, |x, o| {
            for i in 0..5 {
                o[i] = (0..5).map(|j| a[i][j] * x[j]).sum();
            }
        });
        q_lin.push(dx[2]);
    }
    let (cs, cl) = (zero_crossings(&q_sim), zero_crossings(&q_lin));
    assert!(
        cs.len() >= 2 && cl.len() >= 2,
        "no short-period oscillation: {cs:?} {cl:?}"
    );
    let wd_sim = std::f64::consts::PI / (cs[1] - cs[0]);
    let wd_lin = std::f64::consts::PI / (cl[1] - cl[0]);
    assert!(
        (wd_sim - wd_lin).abs() < 0.01 * wd_lin,
        "short period: simulated {wd_sim:.4} rad/s, linear model {wd_lin:.4}"
    );
    // The crossings of a mode mixed with the phugoid are within 6 % of its damped frequency.
    assert!(
        (wd_lin - sp.1).abs() < 0.06 * sp.1,
        "short period crossings {wd_lin:.4} vs eigenvalue {:.4}",
        sp.1
    );
    let peak = q_lin.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let err = q_sim
        .iter()
        .zip(&q_lin)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        err < 0.03 * peak,
        "q(t) simulated vs linear: max error {err:.3e}, peak {peak:.3e}"
    );

    // Phugoid: a 2 m/s speed perturbation; damped frequency from zero crossings of V - V0.
    let mut s = trim.state;
    s.x[7] += 2.0;
    let v0 = (x0[7] * x0[7] + x0[9] * x0[9]).sqrt();
    let dt = 0.01;
    let mut crossings = Vec::new();
    let mut prev = 0.0;
    for k in 0..(400.0 / dt) as usize {
        ac.step(&mut s, &trim.controls, dt).unwrap();
        let dv = (s.x[7] * s.x[7] + s.x[8] * s.x[8] + s.x[9] * s.x[9]).sqrt() - v0;
        if k > 100 && prev * dv < 0.0 {
            crossings.push(k as f64 * dt);
        }
        prev = dv;
    }
    assert!(crossings.len() >= 4, "no phugoid: {crossings:?}");
    let half = (crossings[crossings.len() - 1] - crossings[1]) / (crossings.len() - 2) as f64;
    let wd_sim = std::f64::consts::PI / half;
    assert!(
        (wd_sim - ph.1).abs() < 0.03 * ph.1,
        "phugoid: simulated {wd_sim:.5} rad/s, linear {:.5}",
        ph.1
    );
    // Lanchester's approximation sqrt(2) g / V within 25 % (it ignores compressibility,
    // thrust and density gradient).
    let lanchester = 2f64.sqrt() * G / v0;
    assert!(
        (ph.1 - lanchester).abs() < 0.25 * lanchester,
        "phugoid {:.4} vs Lanchester {lanchester:.4}",
        ph.1
    );
}

#[test]
fn steady_turn_has_the_analytic_radius() {
    let ac = Aircraft::new(stable_fighter(), AeroMode::Unsteady).unwrap();
    let (v, rate) = (150.0, 12f64.to_radians());
    let trim = ac.trim_turn(v, 3000.0, rate, 0).unwrap();
    let phi = trim.state.x;
    let (bank, _, _) = eom::euler_from_quat([phi[3], phi[4], phi[5], phi[6]]);
    // Coordinated level turn: tan(phi) = V psi' / g (lift alone; thrust and drag tilt it a little).
    let bank_exact = (v * rate / G).atan();
    assert!(
        (bank - bank_exact).abs() < 2f64.to_radians(),
        "bank {} vs {}",
        bank.to_degrees(),
        bank_exact.to_degrees()
    );
    let mut s = trim.state;
    let dt = 0.005;
    let period = 2.0 * std::f64::consts::PI / rate;
    let n = (period / dt).round() as usize;
    let mut pts = Vec::with_capacity(n);
    for _ in 0..n {
        ac.step(&mut s, &trim.controls, dt).unwrap();
        pts.push((s.x[0], s.x[1], -s.x[2]));
    }
    let (cx, cy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (cx, cy) = (cx / n as f64, cy / n as f64);
    let radii: Vec<f64> = pts
        .iter()
        .map(|p| ((p.0 - cx).powi(2) + (p.1 - cy).powi(2)).sqrt())
        .collect();
    let r_mean = radii.iter().sum::<f64>() / n as f64;
    let r_exact = v / rate;
    assert!(
        (r_mean - r_exact).abs() < 0.005 * r_exact,
        "radius {r_mean:.2} vs V/psi' {r_exact:.2}"
    );
    let spread = radii.iter().fold(0.0_f64, |m, r| m.max((r - r_mean).abs()));
    assert!(
        spread < 0.01 * r_exact,
        "not a circle: spread {spread:.2} m"
    );
    let dh = pts.iter().fold(0.0_f64, |m, p| m.max((p.2 - 3000.0).abs()));
    assert!(dh < 3.0, "altitude wandered {dh:.2} m in a trimmed turn");
}

// --- data set ------------------------------------------------------------------------------

#[test]
fn generic_fighter_meets_the_cobra_conditions() {
    let ac = Aircraft::new(data::generic_fighter::<f64>(), AeroMode::QuasiSteady).unwrap();
    let lim = ac.data().limits;
    let cm = |a_deg: f64, de: f64| {
        let c = Controls {
            elevator_rad: de,
            ..Default::default()
        };
        ac.static_coefficients(a_deg.to_radians(), 0.0, &c, 0)[4]
    };
    let cl = |a_deg: f64| {
        let k = ac.static_coefficients(a_deg.to_radians(), 0.0, &Controls::default(), 0);
        let a = a_deg.to_radians();
        -k[2] * a.cos() + k[0] * a.sin()
    };
    // Critical alpha: the maximum of the lift curve.
    let alpha_crit = (0..=60)
        .map(|a| a as f64)
        .max_by(|a, b| cl(*a).total_cmp(&cl(*b)))
        .unwrap();
    assert!(
        (20.0..=40.0).contains(&alpha_crit),
        "critical alpha {alpha_crit}"
    );
    // 1. Statically unstable (dCm/dalpha > 0) somewhere at moderate alpha, neutral controls.
    let unstable = (0..30).any(|a| cm(a as f64 + 1.0, 0.0) > cm(a as f64, 0.0));
    assert!(unstable, "no statically unstable range below 30 deg");
    // 2. A trim point (Cm = 0, dCm/dalpha < 0) above the critical alpha with full nose-up elevator.
    let up = lim.elevator_rad[0];
    let trim_hi = (0..90)
        .map(|a| alpha_crit + a as f64)
        .find(|&a| cm(a, up) > 0.0 && cm(a + 1.0, up) <= 0.0);
    assert!(
        trim_hi.is_some(),
        "no trim point above the critical alpha {alpha_crit}"
    );
    // 3. Nose-down margin with full nose-down elevator for alpha in (30, 60) deg.
    let down = lim.elevator_rad[1];
    for a in 30..=60 {
        assert!(
            cm(a as f64, down) < -0.02,
            "no nose-down margin at {a} deg: {}",
            cm(a as f64, down)
        );
    }
    // 4. Natural nose-down moment beyond 60 deg.
    for a in 60..=90 {
        assert!(
            cm(a as f64, 0.0) < -0.15,
            "weak natural nose-down moment at {a} deg"
        );
    }
}

// --- robustness ------------------------------------------------------------------------------

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn violent_random_inputs_never_produce_nan() {
    let d = f64::to_radians;
    let starts = [
        InitialCondition {
            airspeed_m_s: 250.0,
            alpha_rad: d(2.0),
            theta_rad: d(2.0),
            altitude_m: 3000.0,
            ..Default::default()
        },
        // Tail slide: nose up, almost no speed.
        InitialCondition {
            airspeed_m_s: 2.0,
            alpha_rad: 0.0,
            theta_rad: d(89.0),
            altitude_m: 3000.0,
            ..Default::default()
        },
        // Inverted, sideslipping, rolling fast, backwards flow.
        InitialCondition {
            airspeed_m_s: 60.0,
            alpha_rad: d(170.0),
            beta_rad: d(60.0),
            phi_rad: d(180.0),
            rates_rad_s: [3.0, -2.0, 1.5],
            altitude_m: 500.0,
            ..Default::default()
        },
        // Zero airspeed.
        InitialCondition {
            airspeed_m_s: 0.0,
            altitude_m: 100.0,
            ..Default::default()
        },
    ];
    let mut rng = Lcg(7);
    for mode in [AeroMode::QuasiSteady, AeroMode::Unsteady] {
        let ac = Aircraft::new(data::generic_fighter::<f64>(), mode).unwrap();
        for (k, ic) in starts.iter().enumerate() {
            let mut ic = *ic;
            ic.stores_attached = 0b0101;
            let mut s = ac.initial_state(&ic, &Controls::default()).unwrap();
            let mut c = Controls::default();
            for step in 0..6000 {
                if step % 40 == 0 {
                    // Beyond the limits on purpose: the aircraft clamps.
                    c = Controls {
                        elevator_rad: (rng.next() - 0.5) * 2.0,
                        aileron_rad: (rng.next() - 0.5) * 2.0,
                        rudder_rad: (rng.next() - 0.5) * 2.0,
                        throttle: rng.next() * 1.4 - 0.2,
                    };
                }
                if step == 3000 {
                    ac.release_stores(&mut s, 0b0001).unwrap();
                }
                ac.step(&mut s, &c, 0.005)
                    .unwrap_or_else(|e| panic!("start {k} step {step}: {e}"));
                let o = ac.outputs(&s, &c);
                let vals = [
                    o.airspeed_m_s,
                    o.alpha_rad,
                    o.beta_rad,
                    o.p_rad_s,
                    o.q_rad_s,
                    o.r_rad_s,
                    o.phi_rad,
                    o.theta_rad,
                    o.psi_rad,
                    o.altitude_m,
                    o.nz,
                    o.ny,
                    o.thrust_n,
                    o.mach,
                ];
                assert!(
                    vals.iter().all(|v| v.is_finite()),
                    "start {k} step {step}: {o:?}"
                );
                assert!(s.x.iter().chain(s.separation.iter()).all(|v| v.is_finite()));
            }
        }
    }
}

#[test]
fn bad_inputs_are_refused_and_leave_the_state_untouched() {
    let ac = Aircraft::new(data::generic_fighter::<f64>(), AeroMode::Unsteady).unwrap();
    let t = ac.trim_level(150.0, 2000.0, 0.0, 0).unwrap();
    let mut s = t.state;
    let before = s;
    let nan = Controls {
        elevator_rad: f64::NAN,
        ..t.controls
    };
    assert!(ac.step(&mut s, &nan, 0.01).is_err());
    assert!(ac.step(&mut s, &t.controls, 0.0).is_err());
    assert!(ac.step(&mut s, &t.controls, f64::INFINITY).is_err());
    assert!(ac.step(&mut s, &t.controls, 1.0).is_err());
    assert_eq!(s, before);
    // f32 builds and flies the same aircraft.
    let ac32 = Aircraft::new(data::generic_fighter::<f32>(), AeroMode::Unsteady).unwrap();
    let t32 = ac32.trim_level(150.0, 2000.0, 0.0, 0).unwrap();
    let mut s32 = t32.state;
    for _ in 0..200 {
        ac32.step(&mut s32, &t32.controls, 0.01).unwrap();
    }
    let o = ac32.outputs(&s32, &t32.controls);
    assert!(
        (o.altitude_m - 2000.0).abs() < 5.0 && (o.airspeed_m_s - 150.0).abs() < 1.0,
        "{o:?}"
    );
}

/// Thrust vectoring: the change of the accelerations when the nozzle is turned is exactly that
/// of the thrust vector turned by the deflections the elevator and rudder fractions give,
/// `dF = T (t - x)`, `I dw' = r x dF`, with `t = (cos dp cos dy, -cos dp sin dy, -sin dp)`
/// computed here independently; nose-up stick pitches up, right rudder yaws right.
#[test]
fn thrust_vector_force_and_moment_about_the_cg() {
    use hialpha_core::aircraft::vectoring::ThrustVectoring;
    let plain = Aircraft::new(data::generic_fighter::<f64>(), AeroMode::QuasiSteady).unwrap();
    let mut d = data::generic_fighter::<f64>();
    let lim = 15f64.to_radians();
    d.thrust_vectoring = ThrustVectoring {
        pitch_limit_rad: lim,
        yaw_limit_rad: lim,
    };
    let tv = Aircraft::new(d, AeroMode::QuasiSteady).unwrap();
    let trim = plain.trim_level(120.0, 3000.0, 0.0, 0).unwrap();
    let st = trim.state;
    // Half of the nose-up stabilator travel (-35 deg) and 40 % of the rudder's (25 deg).
    let c = Controls {
        elevator_rad: (-17.5f64).to_radians(),
        rudder_rad: 10f64.to_radians(),
        aileron_rad: 0.0,
        throttle: 1.0,
    };
    let d0 = plain.equilibrium_derivative(&st.x, &c, &st.mass, 0);
    let d1 = tv.equilibrium_derivative(&st.x, &c, &st.mass, 0);
    let thrust = plain.outputs(&st, &c).thrust_n;
    assert!(thrust > 5e3);
    let (dp, dy) = (-0.5 * lim, 0.4 * lim);
    let t = [dp.cos() * dy.cos(), -dp.cos() * dy.sin(), -dp.sin()];
    let df = [thrust * (t[0] - 1.0), thrust * t[1], thrust * t[2]];
    let r = {
        let p = data::generic_fighter::<f64>().engine.thrust_point_m;
        [
            p[0] - st.mass.cg_m[0],
            p[1] - st.mass.cg_m[1],
            p[2] - st.mass.cg_m[2],
        ]
    };
    let dm = [
        r[1] * df[2] - r[2] * df[1],
        r[2] * df[0] - r[0] * df[2],
        r[0] * df[1] - r[1] * df[0],
    ];
    let inv = st.mass.inverse_inertia;
    for k in 0..3 {
        let dv = d1[eom::VEL + k] - d0[eom::VEL + k];
        assert!((dv - df[k] / st.mass.mass_kg).abs() < 1e-9, "v'[{k}] {dv}");
        let dw_expected: f64 = (0..3).map(|j| inv[k][j] * dm[j]).sum();
        let dw = d1[eom::RATE + k] - d0[eom::RATE + k];
        assert!(
            (dw - dw_expected).abs() < 1e-9,
            "w'[{k}] {dw} vs {dw_expected}"
        );
    }
    assert!(
        d1[eom::RATE + 1] - d0[eom::RATE + 1] > 0.0,
        "nose-up stick must pitch up"
    );
    assert!(
        d1[eom::RATE + 2] - d0[eom::RATE + 2] > 0.0,
        "right rudder must yaw right"
    );
    // Zero limits are exactly the plain aircraft; out-of-range limits are refused.
    let mut d = data::generic_fighter::<f64>();
    d.thrust_vectoring = ThrustVectoring::default();
    let zero = Aircraft::new(d, AeroMode::QuasiSteady).unwrap();
    assert_eq!(zero.equilibrium_derivative(&st.x, &c, &st.mass, 0), d0);
    d.thrust_vectoring.yaw_limit_rad = 0.6;
    assert!(Aircraft::new(d, AeroMode::QuasiSteady).is_err());
}

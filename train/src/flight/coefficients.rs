//! The aerodynamic coefficients a flight record implies, from the equations of motion with
//! the aircraft's mass, inertia, reference geometry and thrust, after the flight-path
//! reconstruction has removed the sensor errors.
//!
//! Forces from the accelerometers (specific force at the cg, no differentiation):
//! `F_aero = m a - T`, with `T` along body x (a `thrust_n` column, or the core's engine at
//! the recorded throttle). Moments from the rates, differentiated by a local quadratic
//! fit over +-3 samples (+-30 ms at 100 Hz):
//! `M_aero = I omega' + omega x (I omega + h_rotor) - r_T x T` about the cg.
//! Coefficients with `q_bar = rho(h) V^2 / 2` (ISA density at the reconstructed altitude):
//! `CX, CY, CZ = F / (q_bar S)`, `Cl = L / (q_bar S b)`, `Cm = M / (q_bar S c)`,
//! `Cn = N / (q_bar S b)`, moved to the moment reference `cg_x_m` ahead of the cg;
//! lift and drag in stability axes, `CL = -CZ cos(alpha) + CX sin(alpha)`,
//! `CD = -CX cos(alpha) - CZ sin(alpha)`.

use super::kinematics::Trajectory;
use crate::campaign::{AircraftSpec, ThrustSource};
use hialpha_core::aircraft::atmosphere;
use hialpha_core::aircraft::engine::{EngineParams, SpoolState};
use hialpha_core::aircraft::{eom, vector, Aircraft, Controls, InitialCondition};

/// Half-width (samples) of the local quadratic fit that differentiates the rates.
pub const DERIVATIVE_HALF_WIDTH: usize = 3;

/// The reconstructed aerodynamic coefficients and flight condition of one run.
#[derive(Debug, Clone, Default)]
pub struct Coefficients {
    /// Airspeed (m/s).
    pub airspeed_m_s: Vec<f64>,
    /// Angle of attack at the cg (deg).
    pub alpha_deg: Vec<f64>,
    /// Sideslip (deg).
    pub beta_deg: Vec<f64>,
    /// Corrected body rates (deg/s).
    pub pqr_deg_s: Vec<[f64; 3]>,
    /// Thrust used (N).
    pub thrust_n: Vec<f64>,
    /// `[CX, CY, CZ, Cl, Cm, Cn, CL, CD]`.
    pub c: Vec<[f64; 8]>,
}

/// d/dt of `y(t)` by a local quadratic least-squares fit over `2w + 1` samples, centred on
/// the sample where the record allows.
pub fn smooth_derivative(t: &[f64], y: &[f64], w: usize) -> Vec<f64> {
    let n = t.len();
    (0..n)
        .map(|k| {
            // The same 2w + 1 samples everywhere: off-centre at the ends of the record.
            let lo = k.saturating_sub(w).min(n.saturating_sub(2 * w + 1));
            let hi = (lo + 2 * w).min(n - 1);
            // Fit y = c0 + c1 s + c2 s^2, s = t - t_k: the derivative at t_k is c1.
            let mut m = [[0.0; 3]; 3];
            let mut b = [0.0; 3];
            for j in lo..=hi {
                let s = t[j] - t[k];
                let p = [1.0, s, s * s];
                for r in 0..3 {
                    b[r] += p[r] * y[j];
                    for c in 0..3 {
                        m[r][c] += p[r] * p[c];
                    }
                }
            }
            let mat = nalgebra::Matrix3::from_fn(|r, c| m[r][c]);
            let rhs = nalgebra::Vector3::from_column_slice(&b);
            match mat.lu().solve(&rhs) {
                Some(x) if hi - lo >= 2 => x[1],
                _ => (y[hi] - y[lo]) / (t[hi] - t[lo]).max(1e-12),
            }
        })
        .collect()
}

/// The engine of the aircraft flown on the recorded throttle: the fuel flow of Eq. 2.5 delayed
/// by tau0, the spool of Eq. 2.4 (RK4 between samples, throttle linear), thrust by Eq. 2.6 at
/// the reconstructed altitude and Mach number. Starts at the steady spool of the first
/// throttle (a record that starts in steady flight). Returns `(thrust_n, spool)` per sample.
pub fn engine_thrust(
    engine: &EngineParams<f64>,
    t: &[f64],
    throttle: &[f64],
    altitude_m: &[f64],
    airspeed_m_s: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let n = t.len();
    let thr_at = |ts: f64| {
        let ts = ts.max(t[0]);
        let i = match t.partition_point(|&x| x <= ts) {
            0 => 0,
            k => (k - 1).min(n.saturating_sub(2)),
        };
        if n < 2 {
            return throttle[0];
        }
        let f = ((ts - t[i]) / (t[i + 1] - t[i])).clamp(0.0, 1.0);
        throttle[i] + f * (throttle[i + 1] - throttle[i])
    };
    let fuel = |ts: f64| engine.fuel_flow(thr_at(ts - engine.tau0_s));
    let mut s = SpoolState {
        spool: engine.commanded_spool(engine.fuel_flow(throttle[0])),
        spool_rate_1_s: 0.0,
    };
    let rho0 = atmosphere::isa(0.0).density_kg_m3;
    let mut thrust = Vec::with_capacity(n);
    let mut spool = Vec::with_capacity(n);
    for k in 0..n {
        if k > 0 {
            let (ta, h) = (t[k - 1], t[k] - t[k - 1]);
            let f = |st: &SpoolState<f64>, tt: f64| engine.derivative(st, fuel(tt));
            let step = |st: &SpoolState<f64>, d: (f64, f64), c: f64| SpoolState {
                spool: st.spool + c * d.0,
                spool_rate_1_s: st.spool_rate_1_s + c * d.1,
            };
            let k1 = f(&s, ta);
            let k2 = f(&step(&s, k1, 0.5 * h), ta + 0.5 * h);
            let k3 = f(&step(&s, k2, 0.5 * h), ta + 0.5 * h);
            let k4 = f(&step(&s, k3, h), ta + h);
            s.spool += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            s.spool_rate_1_s += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            s.spool = s.spool.clamp(0.0, 1.2);
        }
        let atm = atmosphere::isa(altitude_m[k]);
        let df = EngineParams::<f64>::density_factor(atm.density_kg_m3 / rho0);
        let mach = airspeed_m_s[k] / atm.speed_of_sound_m_s;
        thrust.push(engine.thrust(s.spool, df, mach));
        spool.push(s.spool);
    }
    (thrust, spool)
}

/// The coefficients of one reconstructed run.
///
/// `tr` is the flight-path reconstruction (corrected rates and accelerations, integrated
/// velocity and altitude); `mass_kg` and `thrust_column_n` are the record's columns where it
/// has them.
pub fn coefficients(
    a: &AircraftSpec,
    t: &[f64],
    tr: &Trajectory,
    throttle: &[f64],
    mass_kg: Option<&[f64]>,
    thrust_column_n: Option<&[f64]>,
) -> Coefficients {
    let n = t.len();
    let speed: Vec<f64> = tr.uvw.iter().map(|v| vector::norm(*v)).collect();
    let (thrust, spool) = match (a.thrust, thrust_column_n) {
        (ThrustSource::Column, Some(c)) => (c.to_vec(), vec![0.0; n]),
        _ => engine_thrust(&a.engine, t, throttle, &tr.altitude, &speed),
    };
    let rates: [Vec<f64>; 3] = std::array::from_fn(|i| tr.pqr.iter().map(|w| w[i]).collect());
    let wdot: [Vec<f64>; 3] =
        std::array::from_fn(|i| smooth_derivative(t, &rates[i], DERIVATIVE_HALF_WIDTH));
    let it = a.inertia_kg_m2;
    let inertia = [
        [it.ixx, 0.0, -it.ixz],
        [0.0, it.iyy, 0.0],
        [-it.ixz, 0.0, it.izz],
    ];
    let (s, b, c) = (a.wing_area_m2, a.span_m, a.mean_chord_m);
    let mut out = Coefficients::default();
    for k in 0..n {
        let m = mass_kg.map_or(a.mass_kg, |v| v[k]);
        let (v, alpha, beta) = eom::air_data(tr.uvw[k]);
        let rho = atmosphere::isa(tr.altitude[k]).density_kg_m3;
        let qs = 0.5 * rho * v * v * s;
        let w = tr.pqr[k];
        let wd = [wdot[0][k], wdot[1][k], wdot[2][k]];
        let tf = [thrust[k], 0.0, 0.0];
        let f = [m * tr.acc[k][0] - tf[0], m * tr.acc[k][1], m * tr.acc[k][2]];
        let h = vector::add(
            vector::mat_vec(&inertia, w),
            [a.rotor_momentum_kg_m2_s * spool[k], 0.0, 0.0],
        );
        let mom = vector::sub(
            vector::add(vector::mat_vec(&inertia, wd), vector::cross(w, h)),
            vector::cross(a.thrust_arm_m, tf),
        );
        let (cx, cy, cz) = (f[0] / qs, f[1] / qs, f[2] / qs);
        // Moments about the reference point, the cg cg_x_m aft of it: M_ref = M_cg + r x F
        // with r = (-x_cg, 0, 0) from the reference to the cg.
        let xr = a.cg_x_m;
        let cll = mom[0] / (qs * b);
        let cm = (mom[1] + xr * f[2]) / (qs * c);
        let cn = (mom[2] - xr * f[1]) / (qs * b);
        out.c
            .push(with_stability_axes([cx, cy, cz, cll, cm, cn], alpha));
        out.airspeed_m_s.push(v);
        out.alpha_deg.push(alpha.to_degrees());
        out.beta_deg.push(beta.to_degrees());
        out.pqr_deg_s.push(w.map(f64::to_degrees));
        out.thrust_n.push(thrust[k]);
    }
    out
}

/// Body coefficients `[CX, CY, CZ, Cl, Cm, Cn]` with lift and drag in stability axes appended,
/// the order of [`Coefficients::c`].
fn with_stability_axes(b: [f64; 6], alpha: f64) -> [f64; 8] {
    let (sa, ca) = alpha.sin_cos();
    let [cx, cy, cz, cll, cm, cn] = b;
    [
        cx,
        cy,
        cz,
        cll,
        cm,
        cn,
        -cz * ca + cx * sa,
        -cx * ca - cz * sa,
    ]
}

/// What the aircraft's quasi-steady model says the controls, the body rates and the sideslip
/// add to each coefficient at every sample of a reconstructed run: the model's coefficients at
/// the reconstructed air data, rates, altitude and recorded controls, minus its static
/// coefficients at the same alpha with zero sideslip, rates and deflections. In the order of
/// [`Coefficients::c`].
///
/// Subtracted from the reconstructed coefficients it leaves the static table of the model plus
/// what the model does not have, which is what a diagnosis of the flight asks about: a
/// tunnel-style baseline of alpha tables alone sees the elevator's large moment (in flight the
/// stick moves with alpha) and the tail's pitch damping (no small-amplitude oscillation in a
/// flight programme to measure it from) as missing, although the simulator has them.
///
/// `controls_rad[k]` is `[elevator, aileron, rudder]` at sample `k`.
pub fn quasi_steady_increments(
    ac: &Aircraft<f64>,
    c: &Coefficients,
    altitude_m: &[f64],
    controls_rad: &[[f64; 3]],
    throttle: &[f64],
) -> Vec<[f64; 8]> {
    let d = ac.data();
    let (s, b, ch) = (d.reference_area_m2, d.reference_span_m, d.reference_chord_m);
    let zero = Controls {
        elevator_rad: 0.0,
        aileron_rad: 0.0,
        rudder_rad: 0.0,
        throttle: 0.0,
    };
    (0..c.alpha_deg.len())
        .map(|k| {
            let alpha = c.alpha_deg[k].to_radians();
            let ctl = Controls {
                elevator_rad: controls_rad[k][0],
                aileron_rad: controls_rad[k][1],
                rudder_rad: controls_rad[k][2],
                throttle: throttle[k].clamp(0.0, 1.0),
            };
            let ic = InitialCondition {
                airspeed_m_s: c.airspeed_m_s[k],
                alpha_rad: alpha,
                beta_rad: c.beta_deg[k].to_radians(),
                rates_rad_s: c.pqr_deg_s[k].map(f64::to_radians),
                altitude_m: altitude_m[k],
                ..InitialCondition::default()
            };
            let Ok(st) = ac.initial_state(&ic, &ctl) else {
                // A state the model refuses (not finite): nothing to remove.
                return [0.0; 8];
            };
            let lb = ac.load_breakdown(&st, &ctl);
            let qs = lb.dynamic_pressure_pa * s;
            let f = lb.aero_force_n;
            let m = lb.aero_moment_n_m;
            let full = with_stability_axes(
                [
                    f[0] / qs,
                    f[1] / qs,
                    f[2] / qs,
                    m[0] / (qs * b),
                    m[1] / (qs * ch),
                    m[2] / (qs * b),
                ],
                alpha,
            );
            let stat = with_stability_axes(ac.static_coefficients(alpha, 0.0, &zero, 0), alpha);
            std::array::from_fn(|i| full[i] - stat[i])
        })
        .collect()
}

//! Flight-path reconstruction: the kinematic equations integrated from the measured rates and
//! accelerations, fitted to the measured attitude, air data and altitude by output error
//! (Levenberg-Marquardt, central-difference Jacobian), with the sensor errors of
//! [`super::sensors`] and each run's initial state as the unknowns.
//!
//! State (calm air, flat non-rotating earth): attitude quaternion `e` (body to NED), body
//! velocity `(u, v, w)` (m/s), altitude `h` (m). Inputs: `omega = omega_m - b_omega` (rad/s),
//! `a = a_m - b_a` (m/s^2, specific force at the cg):
//!
//! ```text
//! e'   = 1/2 e * (0, omega)
//! uvw' = a + C(e)^T (0, 0, g) - omega x uvw
//! h'   = -(C(e) uvw)_z
//! ```
//!
//! integrated by RK4 between samples with the inputs linear over each interval. Outputs: the
//! attitude (compared as the rotation vector of `C_m^T C`, so that no Euler singularity enters
//! a residual, the Cobra's vertical attitude included), the probe's `V_m, alpha_m, beta_m`
//! read at `t - tau` (cubic Hermite interpolation of the predicted series), and `h`.

use super::sensors::{SensorErrors, N_SENSOR};
use hialpha_core::aircraft::eom;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// Initial-state unknowns of a run: u, v, w (m/s), phi, theta, psi (rad), h (m).
pub const N_INITIAL: usize = 7;
/// Residual groups: attitude (3 components, rad), airspeed (m/s), alpha (rad), beta (rad),
/// altitude (m).
pub const GROUPS: [&str; 5] = ["attitude", "airspeed", "alpha", "beta", "altitude"];
/// Residuals per sample: attitude x, y, z, V, alpha, beta, h.
const PER_SAMPLE: usize = 7;
const GROUP_OF: [usize; PER_SAMPLE] = [0, 0, 0, 1, 2, 3, 4];
/// Largest |time skew| the fit allows (s); the air data of this margin at each end of a record
/// are not compared, so that every skew in the range sees the same samples.
pub const MAX_SKEW_S: f64 = 0.2;

/// One record in the units of the equations (rad, rad/s, m/s, m/s^2, m).
#[derive(Debug, Clone)]
pub struct Record {
    /// Run id.
    pub id: String,
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Measured body rates (rad/s).
    pub pqr: Vec<[f64; 3]>,
    /// Measured specific force (m/s^2).
    pub acc: Vec<[f64; 3]>,
    /// Measured attitude phi, theta, psi (rad).
    pub euler: Vec<[f64; 3]>,
    /// Measured airspeed (m/s).
    pub airspeed: Vec<f64>,
    /// Measured alpha (rad).
    pub alpha: Vec<f64>,
    /// Measured beta (rad).
    pub beta: Vec<f64>,
    /// Measured altitude (m).
    pub altitude: Vec<f64>,
    /// Measured attitude as direction-cosine matrices (body to NED), from `euler` by
    /// [`Record::with_attitude_dcm`].
    pub attitude_dcm: Vec<[[f64; 3]; 3]>,
}

impl Record {
    /// Fills `attitude_dcm` from `euler` (once: every residual evaluation uses it).
    pub fn with_attitude_dcm(mut self) -> Record {
        self.attitude_dcm = self
            .euler
            .iter()
            .map(|e| eom::dcm(eom::quat_from_euler(e[0], e[1], e[2])))
            .collect();
        self
    }
}

/// The integrated states of a run at its samples.
#[derive(Debug, Clone)]
pub struct Trajectory {
    /// Body velocity (m/s).
    pub uvw: Vec<[f64; 3]>,
    /// Attitude quaternion.
    pub quat: Vec<[f64; 4]>,
    /// Altitude (m).
    pub altitude: Vec<f64>,
    /// Corrected rates (rad/s).
    pub pqr: Vec<[f64; 3]>,
    /// Corrected specific force (m/s^2).
    pub acc: Vec<[f64; 3]>,
}

/// Sensor parameters in SI units for the integration.
fn si(s: &SensorErrors) -> ([f64; 3], [f64; 3]) {
    let g = s.gyro_bias_deg_s.map(f64::to_radians);
    (g, s.accel_bias_m_s2)
}

fn deriv(x: &[f64; 8], w: [f64; 3], a: [f64; 3]) -> [f64; 8] {
    let q = [x[0], x[1], x[2], x[3]];
    let c = eom::dcm(q);
    let g = eom::GRAVITY_M_S2;
    let v = [x[4], x[5], x[6]];
    let (p, qq, r) = (w[0], w[1], w[2]);
    let wxv = [
        qq * v[2] - r * v[1],
        r * v[0] - p * v[2],
        p * v[1] - qq * v[0],
    ];
    [
        0.5 * (-q[1] * p - q[2] * qq - q[3] * r),
        0.5 * (q[0] * p + q[2] * r - q[3] * qq),
        0.5 * (q[0] * qq - q[1] * r + q[3] * p),
        0.5 * (q[0] * r + q[1] * qq - q[2] * p),
        a[0] + c[2][0] * g - wxv[0],
        a[1] + c[2][1] * g - wxv[1],
        a[2] + c[2][2] * g - wxv[2],
        -(c[2][0] * v[0] + c[2][1] * v[1] + c[2][2] * v[2]),
    ]
}

/// Integrates `rec` from initial state `ic` with sensor errors `s`.
pub fn integrate(rec: &Record, s: &SensorErrors, ic: &[f64]) -> Trajectory {
    let (gb, ab) = si(s);
    let n = rec.t.len();
    let corr = |k: usize| {
        let w = rec.pqr[k];
        let a = rec.acc[k];
        (
            [w[0] - gb[0], w[1] - gb[1], w[2] - gb[2]],
            [a[0] - ab[0], a[1] - ab[1], a[2] - ab[2]],
        )
    };
    let q0 = eom::quat_from_euler(ic[3], ic[4], ic[5]);
    let mut x = [q0[0], q0[1], q0[2], q0[3], ic[0], ic[1], ic[2], ic[6]];
    let mut tr = Trajectory {
        uvw: Vec::with_capacity(n),
        quat: Vec::with_capacity(n),
        altitude: Vec::with_capacity(n),
        pqr: Vec::with_capacity(n),
        acc: Vec::with_capacity(n),
    };
    let push = |tr: &mut Trajectory, x: &[f64; 8], w: [f64; 3], a: [f64; 3]| {
        tr.quat.push([x[0], x[1], x[2], x[3]]);
        tr.uvw.push([x[4], x[5], x[6]]);
        tr.altitude.push(x[7]);
        tr.pqr.push(w);
        tr.acc.push(a);
    };
    let (mut w0, mut a0) = corr(0);
    push(&mut tr, &x, w0, a0);
    for k in 1..n {
        let h = rec.t[k] - rec.t[k - 1];
        let (w1, a1) = corr(k);
        let mid = |u: [f64; 3], v: [f64; 3]| {
            [
                0.5 * (u[0] + v[0]),
                0.5 * (u[1] + v[1]),
                0.5 * (u[2] + v[2]),
            ]
        };
        let (wm, am) = (mid(w0, w1), mid(a0, a1));
        let add = |x: &[f64; 8], d: &[f64; 8], f: f64| {
            let mut o = *x;
            for i in 0..8 {
                o[i] += f * d[i];
            }
            o
        };
        let k1 = deriv(&x, w0, a0);
        let k2 = deriv(&add(&x, &k1, 0.5 * h), wm, am);
        let k3 = deriv(&add(&x, &k2, 0.5 * h), wm, am);
        let k4 = deriv(&add(&x, &k3, h), w1, a1);
        for i in 0..8 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let nq = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]).sqrt();
        for v in x.iter_mut().take(4) {
            *v /= nq;
        }
        push(&mut tr, &x, w1, a1);
        (w0, a0) = (w1, a1);
    }
    tr
}

/// Rotation vector of the small rotation `C_a^T C_b` (rad).
fn rot_err(ca: &[[f64; 3]; 3], cb: &[[f64; 3]; 3]) -> [f64; 3] {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| ca[k][i] * cb[k][j]).sum();
        }
    }
    let tr = m[0][0] + m[1][1] + m[2][2];
    let ang = ((tr - 1.0) * 0.5).clamp(-1.0, 1.0).acos();
    let f = if ang < 1e-8 {
        0.5
    } else {
        0.5 * ang / ang.sin()
    };
    [
        f * (m[2][1] - m[1][2]),
        f * (m[0][2] - m[2][0]),
        f * (m[1][0] - m[0][1]),
    ]
}

/// Cubic Hermite interpolation of `y(t)` at `ts` (slopes by central differences).
fn hermite(t: &[f64], y: &[f64], ts: f64) -> f64 {
    let n = t.len();
    let i = match t.partition_point(|&x| x <= ts) {
        0 => 0,
        k => (k - 1).min(n - 2),
    };
    let slope = |k: usize| {
        let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
        (y[b] - y[a]) / (t[b] - t[a])
    };
    let h = t[i + 1] - t[i];
    let s = ((ts - t[i]) / h).clamp(0.0, 1.0);
    let (m0, m1) = (slope(i) * h, slope(i + 1) * h);
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * y[i]
        + (s3 - 2.0 * s2 + s) * m0
        + (-2.0 * s3 + 3.0 * s2) * y[i + 1]
        + (s3 - s2) * m1
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

/// The residuals (measured minus predicted) of `rec`, `PER_SAMPLE` a sample; air-data
/// residuals outside the compared window are 0 (and not counted, see [`counted`]).
pub fn residuals(rec: &Record, s: &SensorErrors, ic: &[f64]) -> Vec<f64> {
    let tr = integrate(rec, s, ic);
    let n = rec.t.len();
    let (mut vp, mut ap, mut bp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 0..n {
        let (v, a, b) = s.air_data(tr.uvw[k], tr.pqr[k]);
        vp[k] = v;
        ap[k] = a;
        bp[k] = b;
    }
    let mut r = vec![0.0; n * PER_SAMPLE];
    let (t0, t1) = (rec.t[0] + MAX_SKEW_S, rec.t[n - 1] - MAX_SKEW_S);
    let tau = s.air_data_skew_s;
    for k in 0..n {
        let cp = eom::dcm(tr.quat[k]);
        let d = rot_err(&cp, &rec.attitude_dcm[k]);
        let o = k * PER_SAMPLE;
        r[o..o + 3].copy_from_slice(&d);
        let tk = rec.t[k];
        if tk >= t0 && tk <= t1 {
            let ts = tk - tau;
            r[o + 3] = rec.airspeed[k] - hermite(&rec.t, &vp, ts);
            r[o + 4] = wrap(rec.alpha[k] - hermite(&rec.t, &ap, ts));
            r[o + 5] = rec.beta[k] - hermite(&rec.t, &bp, ts);
        }
        r[o + 6] = rec.altitude[k] - tr.altitude[k];
    }
    r
}

/// Whether residual `j` of sample `k` is compared.
fn counted(rec: &Record, k: usize, j: usize) -> bool {
    let n = rec.t.len();
    !(3..6).contains(&j)
        || (rec.t[k] >= rec.t[0] + MAX_SKEW_S && rec.t[k] <= rec.t[n - 1] - MAX_SKEW_S)
}

/// The start of a run's initial-state unknowns from its first samples.
pub fn initial_guess(rec: &Record) -> [f64; N_INITIAL] {
    let v = eom::velocity_from_air_data(rec.airspeed[0], rec.alpha[0], rec.beta[0]);
    let e = rec.euler[0];
    [v[0], v[1], v[2], e[0], e[1], e[2], rec.altitude[0]]
}

/// Central-difference steps of the sensor parameters (their units) and initial states.
const SENSOR_STEP: [f64; N_SENSOR] = [
    1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 1e-4, 1e-5, 1e-4, 1e-5, 1e-4, 1e-5, 1e-3, 1e-4,
];
const INITIAL_STEP: [f64; N_INITIAL] = [1e-3, 1e-3, 1e-3, 1e-5, 1e-5, 1e-5, 1e-2];

/// Which sensor parameters are estimated (the others held at their start).
pub type FreeMask = [bool; N_SENSOR];

/// The result of a fit.
#[derive(Debug, Clone)]
pub struct Fit {
    /// Estimated sensor errors.
    pub sensors: SensorErrors,
    /// Initial states, per record.
    pub initial: Vec<[f64; N_INITIAL]>,
    /// Standard errors of the sensor parameters with the input noise accounted for
    /// ([`monte_carlo_cov`]); 0 for parameters held fixed.
    pub se: [f64; N_SENSOR],
    /// Standard errors as if the residuals were white (the Cramer-Rao bound of the fit).
    pub se_white: [f64; N_SENSOR],
    /// Noise standard deviation of each residual group (estimated).
    pub sigma: [f64; 5],
    /// Per record, per group: residual RMS.
    pub rms: Vec<[f64; 5]>,
    /// LM iterations.
    pub iterations: usize,
    /// Final weighted cost (sum of squared normalized residuals / 2).
    pub cost: f64,
}

fn weighted_cost(rs: &[Vec<f64>], recs: &[&Record], sigma: &[f64; 5]) -> f64 {
    let mut c = 0.0;
    for (r, rec) in rs.iter().zip(recs) {
        for k in 0..rec.t.len() {
            for j in 0..PER_SAMPLE {
                if counted(rec, k, j) {
                    let e = r[k * PER_SAMPLE + j] / sigma[GROUP_OF[j]];
                    c += e * e;
                }
            }
        }
    }
    0.5 * c
}

/// Residual RMS per group of each record.
fn group_rms(rs: &[Vec<f64>], recs: &[&Record]) -> Vec<[f64; 5]> {
    rs.iter()
        .zip(recs)
        .map(|(r, rec)| {
            let mut ss = [0.0; 5];
            let mut nn = [0usize; 5];
            for k in 0..rec.t.len() {
                for j in 0..PER_SAMPLE {
                    if counted(rec, k, j) {
                        let e = r[k * PER_SAMPLE + j];
                        ss[GROUP_OF[j]] += e * e;
                        nn[GROUP_OF[j]] += 1;
                    }
                }
            }
            let mut o = [0.0; 5];
            for g in 0..5 {
                o[g] = (ss[g] / nn[g].max(1) as f64).sqrt();
            }
            o
        })
        .collect()
}

/// Pooled noise per group over records.
fn pooled_sigma(rs: &[Vec<f64>], recs: &[&Record]) -> [f64; 5] {
    let mut ss = [0.0; 5];
    let mut nn = [0usize; 5];
    for (r, rec) in rs.iter().zip(recs) {
        for k in 0..rec.t.len() {
            for j in 0..PER_SAMPLE {
                if counted(rec, k, j) {
                    let e = r[k * PER_SAMPLE + j];
                    ss[GROUP_OF[j]] += e * e;
                    nn[GROUP_OF[j]] += 1;
                }
            }
        }
    }
    let floor = [1e-6, 1e-3, 1e-6, 1e-6, 1e-3];
    let mut o = [0.0; 5];
    for g in 0..5 {
        o[g] = (ss[g] / nn[g].max(1) as f64).sqrt().max(floor[g]);
    }
    o
}

/// Output-error fit of `recs` (one set of sensor errors, one initial state each), starting at
/// `start` with the parameters of `free` estimated.
///
/// With `with_se` the standard errors include what the noise of the rates and accelerometers
/// does (see [`monte_carlo_cov`]); without it they are the white-residual ones (cheaper, for
/// the screening fits).
pub fn fit(recs: &[&Record], start: &SensorErrors, free: &FreeMask, with_se: bool) -> Fit {
    let nr = recs.len();
    let free_idx: Vec<usize> = (0..N_SENSOR).filter(|&i| free[i]).collect();
    let ng = free_idx.len();
    let np = ng + N_INITIAL * nr;
    let mut sens = start.to_vec();
    let mut ics: Vec<[f64; N_INITIAL]> = recs.iter().map(|r| initial_guess(r)).collect();
    // Starting noise levels (rad, m/s, m): re-estimated from the residuals below.
    let mut sigma = [1e-3, 0.3, 2e-3, 2e-3, 1.0];
    let eval = |sens: &[f64; N_SENSOR], ics: &[[f64; N_INITIAL]]| -> Vec<Vec<f64>> {
        let s = SensorErrors::from_slice(sens);
        recs.iter()
            .zip(ics)
            .map(|(r, ic)| residuals(r, &s, ic))
            .collect()
    };
    let mut rs = eval(&sens, &ics);
    let mut iterations = 0;
    let mut jac: Vec<DMatrix<f64>> = Vec::new();
    // Screening fits stop earlier: they only need to see whether a record fits at all.
    let max_iterations = if with_se { 40 } else { 20 };
    for outer in 0..3 {
        if outer > 0 {
            sigma = pooled_sigma(&rs, recs);
        }
        let mut cost = weighted_cost(&rs, recs, &sigma);
        let mut lambda = 1e-3;
        for _ in 0..max_iterations {
            iterations += 1;
            // Jacobian of each record's residuals: its free sensor columns, then its own
            // initial state.
            jac = (0..nr)
                .into_par_iter()
                .map(|ri| {
                    let rec = recs[ri];
                    let m = rec.t.len() * PER_SAMPLE;
                    let mut jm = DMatrix::zeros(m, ng + N_INITIAL);
                    for (c, &pi) in free_idx.iter().enumerate() {
                        let h = SENSOR_STEP[pi];
                        let mut sp = sens;
                        sp[pi] += h;
                        let rp = residuals(rec, &SensorErrors::from_slice(&sp), &ics[ri]);
                        sp[pi] -= 2.0 * h;
                        let rm = residuals(rec, &SensorErrors::from_slice(&sp), &ics[ri]);
                        for i in 0..m {
                            // d(prediction)/dp = -d(residual)/dp; J holds d(residual)/dp.
                            jm[(i, c)] = (rp[i] - rm[i]) / (2.0 * h);
                        }
                    }
                    let s = SensorErrors::from_slice(&sens);
                    for c in 0..N_INITIAL {
                        let h = INITIAL_STEP[c];
                        let mut ip = ics[ri];
                        ip[c] += h;
                        let rp = residuals(rec, &s, &ip);
                        ip[c] -= 2.0 * h;
                        let rm = residuals(rec, &s, &ip);
                        for i in 0..m {
                            jm[(i, ng + c)] = (rp[i] - rm[i]) / (2.0 * h);
                        }
                    }
                    jm
                })
                .collect();
            let (a, g) = normal_equations(&jac, &rs, recs, &sigma, ng, np);
            let mut improved = false;
            for _ in 0..12 {
                let mut damped = a.clone();
                for i in 0..np {
                    damped[(i, i)] += lambda * a[(i, i)].max(1e-12);
                }
                let Some(delta) = damped.cholesky().map(|c| c.solve(&(-&g))) else {
                    lambda *= 10.0;
                    continue;
                };
                let mut s2 = sens;
                for (c, &pi) in free_idx.iter().enumerate() {
                    s2[pi] += delta[c];
                }
                s2[12] = s2[12].clamp(-MAX_SKEW_S, MAX_SKEW_S);
                let mut ic2 = ics.clone();
                for (ri, ic) in ic2.iter_mut().enumerate() {
                    for c in 0..N_INITIAL {
                        ic[c] += delta[ng + ri * N_INITIAL + c];
                    }
                }
                let rs2 = eval(&s2, &ic2);
                let c2 = weighted_cost(&rs2, recs, &sigma);
                if c2.is_finite() && c2 < cost {
                    let rel = (cost - c2) / cost.max(1e-300);
                    sens = s2;
                    ics = ic2;
                    rs = rs2;
                    cost = c2;
                    lambda = (lambda * 0.3).max(1e-9);
                    improved = rel > 1e-10;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
    }
    let sigma_final = pooled_sigma(&rs, recs);
    let (a, _) = normal_equations(&jac, &rs, recs, &sigma, ng, np);
    let cov_white = a
        .clone()
        .try_inverse()
        .unwrap_or_else(|| DMatrix::from_element(np, np, f64::NAN));
    let cov = if with_se {
        monte_carlo_cov(recs, &sens, &ics, &jac, &rs, &sigma, &cov_white, ng, np)
    } else {
        cov_white.clone()
    };
    let mut se = [0.0; N_SENSOR];
    let mut se_white = [0.0; N_SENSOR];
    for (c, &pi) in free_idx.iter().enumerate() {
        se[pi] = cov[(c, c)].max(0.0).sqrt();
        se_white[pi] = cov_white[(c, c)].max(0.0).sqrt();
    }
    let cost = weighted_cost(&rs, recs, &sigma);
    Fit {
        sensors: SensorErrors::from_slice(&sens),
        initial: ics,
        se,
        se_white,
        sigma: sigma_final,
        rms: group_rms(&rs, recs),
        iterations,
        cost,
    }
}

/// Replicates of the linearized estimator's error, `delta = -(J^T W J)^-1 J^T W e`.
pub const SE_REPLICATES: usize = 200;

/// Robust white-noise level of each input channel (p, q, r in rad/s; ax, ay, az in m/s^2)
/// from the second differences of the records: `median |y[k+1] - 2 y[k] + y[k-1]| /
/// (0.6745 sqrt(6))`, which the smooth motion at 100 Hz leaves to the noise except at the
/// input edges, which the median ignores.
pub fn input_noise(recs: &[&Record]) -> [f64; 6] {
    std::array::from_fn(|c| {
        let mut d: Vec<f64> = Vec::new();
        for rec in recs {
            let y = |k: usize| {
                if c < 3 {
                    rec.pqr[k][c]
                } else {
                    rec.acc[k][c - 3]
                }
            };
            for k in 1..rec.t.len().saturating_sub(1) {
                d.push((y(k + 1) - 2.0 * y(k) + y(k - 1)).abs());
            }
        }
        if d.is_empty() {
            return 0.0;
        }
        d.sort_by(f64::total_cmp);
        d[d.len() / 2] / (0.6745 * 6f64.sqrt())
    })
}

/// Covariance of the estimate under the noise the records show. Output error treats the
/// measured rates and accelerations as exact, but their noise, integrated, is a random walk
/// in attitude and velocity that white-residual standard errors do not see (and that
/// dominates a gyro bias's error on records of ten seconds). So the linearized estimator
/// `delta = -(J^T W J)^-1 J^T W e` is replicated with `e` the residual change that white noise
/// of the [`input_noise`] levels on the inputs causes (the records re-integrated with it) plus
/// white output noise of the fit's levels; `SE_REPLICATES` replicates, a fixed seed, summed
/// in order (deterministic).
#[allow(clippy::too_many_arguments)]
fn monte_carlo_cov(
    recs: &[&Record],
    sens: &[f64; N_SENSOR],
    ics: &[[f64; N_INITIAL]],
    jac: &[DMatrix<f64>],
    rs: &[Vec<f64>],
    sigma: &[f64; 5],
    minv: &DMatrix<f64>,
    ng: usize,
    np: usize,
) -> DMatrix<f64> {
    let s = SensorErrors::from_slice(sens);
    let sd_in = input_noise(recs);
    let sd_out = pooled_sigma(rs, recs);
    let base: Vec<Vec<f64>> = recs
        .iter()
        .zip(ics)
        .map(|(r, ic)| residuals(r, &s, ic))
        .collect();
    let deltas: Vec<DVector<f64>> = (0..SE_REPLICATES)
        .into_par_iter()
        .map(|rep| {
            let mut rng = crate::generate::rng::Rng::fork(rep as u64, "flight-standard-errors");
            let mut g = DVector::<f64>::zeros(np);
            for (ri, rec) in recs.iter().enumerate() {
                let mut noisy = (*rec).clone();
                for k in 0..noisy.t.len() {
                    for c in 0..3 {
                        noisy.pqr[k][c] += sd_in[c] * rng.normal();
                        noisy.acc[k][c] += sd_in[3 + c] * rng.normal();
                    }
                }
                let r1 = residuals(&noisy, &s, &ics[ri]);
                let jm = &jac[ri];
                for k in 0..rec.t.len() {
                    for (j, &gr) in GROUP_OF.iter().enumerate() {
                        if !counted(rec, k, j) {
                            continue;
                        }
                        let i = k * PER_SAMPLE + j;
                        let e = r1[i] - base[ri][i] + sd_out[gr] * rng.normal();
                        let w = e / (sigma[gr] * sigma[gr]);
                        for c in 0..ng {
                            g[c] += jm[(i, c)] * w;
                        }
                        for c in 0..N_INITIAL {
                            g[ng + ri * N_INITIAL + c] += jm[(i, ng + c)] * w;
                        }
                    }
                }
            }
            -(minv * g)
        })
        .collect();
    let mut cov = DMatrix::<f64>::zeros(np, np);
    for d in &deltas {
        cov += d * d.transpose();
    }
    cov / SE_REPLICATES as f64
}

/// `J^T W J` and `J^T W r` of the stacked records.
fn normal_equations(
    jac: &[DMatrix<f64>],
    rs: &[Vec<f64>],
    recs: &[&Record],
    sigma: &[f64; 5],
    ng: usize,
    np: usize,
) -> (DMatrix<f64>, DVector<f64>) {
    let mut a = DMatrix::<f64>::zeros(np, np);
    let mut g = DVector::<f64>::zeros(np);
    let nl = ng + N_INITIAL;
    for (ri, rec) in recs.iter().enumerate() {
        let jm = &jac[ri];
        let mut wj = jm.clone();
        let mut wr = DVector::<f64>::zeros(jm.nrows());
        for k in 0..rec.t.len() {
            for j in 0..PER_SAMPLE {
                let i = k * PER_SAMPLE + j;
                let w = if counted(rec, k, j) {
                    1.0 / (sigma[GROUP_OF[j]] * sigma[GROUP_OF[j]])
                } else {
                    0.0
                };
                for c in 0..nl {
                    wj[(i, c)] *= w;
                }
                wr[i] = rs[ri][i] * w;
            }
        }
        let local = jm.transpose() * &wj;
        let lg = jm.transpose() * wr;
        // Map local columns (free sensors, own initial state) to global positions.
        let pos = |c: usize| {
            if c < ng {
                c
            } else {
                ng + ri * N_INITIAL + (c - ng)
            }
        };
        for r in 0..nl {
            g[pos(r)] += lg[r];
            for c in 0..nl {
                a[(pos(r), pos(c))] += local[(r, c)];
            }
        }
    }
    (a, g)
}

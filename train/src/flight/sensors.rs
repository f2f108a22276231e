//! The instrumentation model shared by the virtual flight test (which plants these errors)
//! and the flight-path reconstruction (which estimates them).
//!
//! Inertial channels (rates, accelerometers at the cg) carry constant biases:
//! `p_m = p + b_p`, `a_x,m = a_x + b_ax`, ... The air data come from a nose-boom probe `x_vane`
//! ahead of the cg on the body x axis, so the vanes see the flow at the probe,
//! `v_probe = v + omega x (x_vane, 0, 0) = (u, v + r x_vane, w - q x_vane)`:
//!
//! ```text
//! alpha_m = K_alpha atan2(w - q x_vane, u) + b_alpha
//! beta_m  = K_beta  asin((v + r x_vane) / |v_probe|) + b_beta
//! V_m     = K_V |v|
//! ```
//!
//! (to first order `alpha_vane = alpha - x_vane q / V`: a nose-up rate moves the probe up
//! through the air, which lowers its local angle of attack), and all three lag the inertial
//! data by the time skew `tau`: the air data of sample `t` are those of `t - tau`. Attitude and
//! altitude carry white noise only.

use serde::{Deserialize, Serialize};

/// The sensor errors of one instrumented aircraft (one set for every run it flew).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorErrors {
    /// Rate-gyro biases b_p, b_q, b_r (deg/s).
    pub gyro_bias_deg_s: [f64; 3],
    /// Accelerometer biases b_ax, b_ay, b_az (m/s^2).
    pub accel_bias_m_s2: [f64; 3],
    /// Alpha-vane scale factor K_alpha.
    pub alpha_scale: f64,
    /// Alpha-vane offset b_alpha (deg).
    pub alpha_offset_deg: f64,
    /// Beta-vane scale factor K_beta.
    pub beta_scale: f64,
    /// Beta-vane offset b_beta (deg).
    pub beta_offset_deg: f64,
    /// Airspeed scale factor K_V.
    pub airspeed_scale: f64,
    /// Probe (vane) position ahead of the cg along body x (m).
    pub vane_x_m: f64,
    /// Air-data time skew tau (s): positive when the air data are late.
    pub air_data_skew_s: f64,
}

/// Number of estimated sensor parameters.
pub const N_SENSOR: usize = 13;

/// Names of the parameters in [`SensorErrors::to_vec`] order (with units).
pub const SENSOR_NAMES: [&str; N_SENSOR] = [
    "gyro_bias_p_deg_s",
    "gyro_bias_q_deg_s",
    "gyro_bias_r_deg_s",
    "accel_bias_x_m_s2",
    "accel_bias_y_m_s2",
    "accel_bias_z_m_s2",
    "alpha_scale",
    "alpha_offset_deg",
    "beta_scale",
    "beta_offset_deg",
    "airspeed_scale",
    "vane_x_m",
    "air_data_skew_s",
];

impl SensorErrors {
    /// A perfect instrumentation (no bias, unit scales, probe at the cg, no skew).
    pub fn ideal() -> SensorErrors {
        SensorErrors {
            gyro_bias_deg_s: [0.0; 3],
            accel_bias_m_s2: [0.0; 3],
            alpha_scale: 1.0,
            alpha_offset_deg: 0.0,
            beta_scale: 1.0,
            beta_offset_deg: 0.0,
            airspeed_scale: 1.0,
            vane_x_m: 0.0,
            air_data_skew_s: 0.0,
        }
    }

    /// The parameters in [`SENSOR_NAMES`] order, in the units the names give.
    pub fn to_vec(&self) -> [f64; N_SENSOR] {
        let g = self.gyro_bias_deg_s;
        let a = self.accel_bias_m_s2;
        [
            g[0],
            g[1],
            g[2],
            a[0],
            a[1],
            a[2],
            self.alpha_scale,
            self.alpha_offset_deg,
            self.beta_scale,
            self.beta_offset_deg,
            self.airspeed_scale,
            self.vane_x_m,
            self.air_data_skew_s,
        ]
    }

    /// The inverse of [`SensorErrors::to_vec`].
    pub fn from_slice(v: &[f64]) -> SensorErrors {
        SensorErrors {
            gyro_bias_deg_s: [v[0], v[1], v[2]],
            accel_bias_m_s2: [v[3], v[4], v[5]],
            alpha_scale: v[6],
            alpha_offset_deg: v[7],
            beta_scale: v[8],
            beta_offset_deg: v[9],
            airspeed_scale: v[10],
            vane_x_m: v[11],
            air_data_skew_s: v[12],
        }
    }

    /// What the air-data probe reads for body velocity `uvw` (m/s) and rates `pqr` (rad/s):
    /// `(V_m m/s, alpha_m rad, beta_m rad)`, before the time skew.
    pub fn air_data(&self, uvw: [f64; 3], pqr: [f64; 3]) -> (f64, f64, f64) {
        let x = self.vane_x_m;
        let vp = [uvw[0], uvw[1] + pqr[2] * x, uvw[2] - pqr[1] * x];
        let sp = (vp[0] * vp[0] + vp[1] * vp[1] + vp[2] * vp[2])
            .sqrt()
            .max(1e-9);
        let alpha = vp[2].atan2(vp[0]);
        let beta = (vp[1] / sp).clamp(-1.0, 1.0).asin();
        let v = (uvw[0] * uvw[0] + uvw[1] * uvw[1] + uvw[2] * uvw[2]).sqrt();
        (
            self.airspeed_scale * v,
            self.alpha_scale * alpha + self.alpha_offset_deg.to_radians(),
            self.beta_scale * beta + self.beta_offset_deg.to_radians(),
        )
    }
}

/// White-noise standard deviations of the channels (the units the names give).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NoiseLevels {
    /// Rate gyros (deg/s).
    pub rate_deg_s: f64,
    /// Accelerometers (m/s^2).
    pub accel_m_s2: f64,
    /// Attitude angles (deg).
    pub attitude_deg: f64,
    /// Alpha and beta vanes (deg).
    pub flow_angle_deg: f64,
    /// Airspeed (m/s).
    pub airspeed_m_s: f64,
    /// Pressure altitude (m).
    pub altitude_m: f64,
    /// Control-surface position transducers (deg).
    pub control_deg: f64,
}

/// The virtual flight test's instrumentation noise: a good flight-test installation.
pub const NOISE: NoiseLevels = NoiseLevels {
    rate_deg_s: 0.05,
    accel_m_s2: 0.02,
    attitude_deg: 0.05,
    flow_angle_deg: 0.1,
    airspeed_m_s: 0.3,
    altitude_m: 1.0,
    control_deg: 0.05,
};

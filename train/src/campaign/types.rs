//! The in-memory form of a campaign (`campaign/1`, see docs/campaign-format.md).

use std::collections::BTreeMap;
use std::path::PathBuf;

/// One campaign: what a wind-tunnel or flight-test campaign measured for one model.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// Campaign name (`name`).
    pub name: String,
    /// Free text (`description`).
    pub description: Option<String>,
    /// Reference length c (m): mean aerodynamic chord or airfoil chord.
    pub reference_length_m: f64,
    /// The coefficient columns every run carries (`cl`, `cd`, `cm`, ...).
    pub coefficients: Vec<String>,
    /// The runs, in test order.
    pub runs: Vec<Run>,
    /// The campaign folder (where campaign.toml was read).
    pub root: PathBuf,
    /// SHA-256 (hex) over campaign.toml and every run file, in run order: the data's identity.
    pub data_hash: String,
}

/// What kind of experiment a run is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RunKind {
    /// Steady points, one row a point, in test order.
    Static,
    /// A slow, quasi-static ramp in alpha.
    Sweep,
    /// Forced oscillation, nominally alpha = mean + amplitude sin(2 pi f t).
    Oscillation,
    /// Any other motion.
    Free,
}

impl RunKind {
    /// The spelling in campaign.toml.
    pub fn as_str(self) -> &'static str {
        match self {
            RunKind::Static => "static",
            RunKind::Sweep => "sweep",
            RunKind::Oscillation => "oscillation",
            RunKind::Free => "free",
        }
    }
}

/// A run-level covariate from `[runs.conditions]`.
#[derive(Debug, Clone, PartialEq)]
pub enum ConditionValue {
    /// A number (integers are stored as f64).
    Number(f64),
    /// A string.
    Text(String),
}

/// One run: its plan (from campaign.toml) and its samples (from its CSV).
#[derive(Debug, Clone)]
pub struct Run {
    /// Unique run id.
    pub id: String,
    /// The CSV file, relative to the campaign folder, as written in campaign.toml.
    pub file: PathBuf,
    /// Experiment kind.
    pub kind: RunKind,
    /// The run's nominal airspeed (m/s), when given in campaign.toml.
    pub airspeed_m_s: Option<f64>,
    /// Nominal mean angle of a forced oscillation (deg).
    pub mean_deg: Option<f64>,
    /// Nominal amplitude (deg).
    pub amplitude_deg: Option<f64>,
    /// Nominal frequency (Hz).
    pub frequency_hz: Option<f64>,
    /// Run-level covariates.
    pub conditions: BTreeMap<String, ConditionValue>,
    /// The samples.
    pub data: RunData,
}

/// The samples of one run, one entry per CSV row. Every vector has the same length.
#[derive(Debug, Clone, Default)]
pub struct RunData {
    /// Time (s), strictly increasing; `None` for static runs without a `t_s` column.
    pub t_s: Option<Vec<f64>>,
    /// Angle of attack (deg).
    pub alpha_deg: Vec<f64>,
    /// Pitch rate (deg/s). Where the CSV has no `q_deg_s` column it is d(alpha)/dt computed
    /// from the samples (central differences, one-sided at the ends), and zero for static runs.
    pub q_deg_s: Vec<f64>,
    /// True when `q_deg_s` was measured (a CSV column), false when derived.
    pub q_measured: bool,
    /// Airspeed (m/s): the CSV column, or the run's `airspeed_m_s` repeated.
    pub airspeed_m_s: Vec<f64>,
    /// Sideslip (deg), when the CSV has it.
    pub beta_deg: Option<Vec<f64>>,
    /// Control-surface deflections (deg), keyed by the full column name (`canard_deg`, ...).
    pub controls_deg: BTreeMap<String, Vec<f64>>,
    /// Coefficient columns, keyed by name (`cl`, `cm`, ...): every name in `coefficients`.
    pub coefficients: BTreeMap<String, Vec<f64>>,
    /// Columns the format does not name: kept and reported, not rejected.
    pub extra: BTreeMap<String, Vec<f64>>,
    /// Columns the format does not name and that hold no number at all: kept as text.
    pub extra_text: BTreeMap<String, Vec<String>>,
    /// Weights of a coefficient column's samples, set by the data screening
    /// (`crate::faults`), never by the reader: a column without an entry weighs 1 everywhere.
    pub weights: BTreeMap<String, SampleWeights>,
    /// The flight-record channels of a `free` run in a campaign that names an aircraft
    /// (docs/campaign-format.md, "Flight records"); `None` in tunnel campaigns. The air data
    /// (`alpha_deg`, `beta_deg`, `airspeed_m_s`), `q_deg_s` and the controls stay in the fields
    /// above.
    pub flight: Option<FlightChannels>,
}

/// What an instrumented aircraft records beside the air data, pitch rate and controls.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FlightChannels {
    /// Roll rate (deg/s).
    pub p_deg_s: Vec<f64>,
    /// Yaw rate (deg/s).
    pub r_deg_s: Vec<f64>,
    /// Specific force along body x at the cg (m/s^2).
    pub ax_m_s2: Vec<f64>,
    /// Specific force along body y (m/s^2).
    pub ay_m_s2: Vec<f64>,
    /// Specific force along body z (m/s^2; about -9.8 in level flight).
    pub az_m_s2: Vec<f64>,
    /// Roll attitude (deg).
    pub phi_deg: Vec<f64>,
    /// Pitch attitude (deg).
    pub theta_deg: Vec<f64>,
    /// Heading (deg).
    pub psi_deg: Vec<f64>,
    /// Pressure altitude (m).
    pub altitude_m: Vec<f64>,
    /// Power lever, 0..1.
    pub throttle: Vec<f64>,
    /// Current mass (kg), where recorded.
    pub mass_kg: Option<Vec<f64>>,
    /// Engine thrust along body x (N), where recorded.
    pub thrust_n: Option<Vec<f64>>,
}

/// How much each sample of one coefficient column counts in fits and scores.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleWeights {
    /// The run's weight in fits (1, or less for a run whose noise is far above its kind's).
    pub run: f64,
    /// Each sample's weight in [0, 1]: 0 left out of every fit and score, below 1 a robust
    /// (Huber) down-weighting of an isolated deviation.
    pub sample: Vec<f64>,
}

impl RunData {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.alpha_deg.len()
    }
    /// True when the run has no samples.
    pub fn is_empty(&self) -> bool {
        self.alpha_deg.is_empty()
    }
}

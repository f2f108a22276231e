//! The aerodynamic model that the FMU, the C ABI and firmware call: lift, drag and pitching
//! moment coefficients of one configuration, for a chosen [`ModelKind`].
//!
//! ```
//! use hialpha_core::aero::{AeroInput, AeroModel, ModelKind};
//! use hialpha_core::default_model;
//! let mut m = AeroModel::new(default_model::aero_set_f64(), ModelKind::StateSpace).unwrap();
//! let start = AeroInput { alpha_rad: 0.3, q_rad_s: 0.0, airspeed_m_s: 30.0, canard_rad: 0.0 };
//! m.reset(&start).unwrap();
//! let next = AeroInput { alpha_rad: 0.31, ..start };
//! let out = m.step(&next, 1e-3).unwrap();
//! assert!(out.cl.is_finite());
//! ```
//!
//! ## Conventions
//! Angles in rad, alpha positive nose-up, q positive nose-up (rad/s), airspeed in m/s, canard
//! deflection positive trailing-edge down (rad) and passed to the coefficient models as
//! control 0. Coefficients: `cl` lift (normal to the airspeed, positive up), `cd` drag
//! (positive aft), `cm` pitching moment about the model's reference point (positive nose-up),
//! all made dimensionless with the reference length `reference_length_m`.
//!
//! ## Step
//! [`AeroModel::step`] takes the input at the END of a step of `dt_s` seconds; alpha_dot over
//! the step is the secant `(alpha_end - alpha_start) / dt_s` (alpha_start is remembered from
//! the previous step or reset). On `Err` nothing changes. [`AeroModel::reset`] puts the
//! model in the steady state at an input (alpha_dot = 0).
//!
//! ## State
//! [`AeroState`] is `Copy`, holds no pointers, and round-trips bit-exactly through
//! [`AeroState::to_bytes`] / [`AeroState::from_bytes`]: little-endian, `SERIALIZED_LEN` bytes,
//! header `b"HAAS"`, format version, float width (4 or 8), model kind, a reserved 0 byte, then
//! the fields (alpha at the end of the last step, then the cl, cd, cm coefficient states). A
//! state has exactly one byte form: reading checks every byte (floats finite, booleans 0/1,
//! indices in range, reserved byte 0), so bytes that read back re-serialize identically.

use crate::flow::{FlowSample, MAX_CONTROLS};
use crate::model::{check_dt, CoefficientModel, CoefficientState, ModelError, Tuning};
use crate::real::Real;
use crate::serial::{Codec, Decoder, Encoder, StateBytesError};
use crate::status::{Flags, StepError};

/// Which model of a set runs. The discriminants are the FMU's `model` parameter values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum ModelKind {
    /// Quasi-steady derivative model.
    QuasiSteady = 0,
    /// Goman-Khrabrov separation-lag (state-space) model.
    StateSpace = 1,
    /// Feed-forward neural network.
    FeedForward = 2,
    /// Recurrent (NARX) neural network.
    Recurrent = 3,
    /// ONERA dynamic-stall model.
    Onera = 4,
}

impl ModelKind {
    /// Every kind, in discriminant order.
    pub const ALL: [ModelKind; 5] = [
        ModelKind::QuasiSteady,
        ModelKind::StateSpace,
        ModelKind::FeedForward,
        ModelKind::Recurrent,
        ModelKind::Onera,
    ];

    /// The kind of discriminant `i`, `None` for an unknown value.
    pub const fn from_index(i: u32) -> Option<ModelKind> {
        match i {
            0 => Some(ModelKind::QuasiSteady),
            1 => Some(ModelKind::StateSpace),
            2 => Some(ModelKind::FeedForward),
            3 => Some(ModelKind::Recurrent),
            4 => Some(ModelKind::Onera),
            _ => None,
        }
    }

    /// The discriminant as an index (0..5).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The name used by the command-line tool (`--model`) and in reports.
    pub const fn name(self) -> &'static str {
        match self {
            ModelKind::QuasiSteady => "quasi_steady",
            ModelKind::StateSpace => "state_space",
            ModelKind::FeedForward => "ff",
            ModelKind::Recurrent => "rnn",
            ModelKind::Onera => "onera",
        }
    }
}

/// The three coefficient models of one kind. A missing coefficient outputs 0.
#[derive(Clone, Copy, Debug)]
pub struct CoefficientSet<'a, F> {
    /// Lift coefficient model.
    pub cl: Option<CoefficientModel<'a, F>>,
    /// Drag coefficient model.
    pub cd: Option<CoefficientModel<'a, F>>,
    /// Pitching-moment coefficient model.
    pub cm: Option<CoefficientModel<'a, F>>,
}

impl<'a, F> CoefficientSet<'a, F> {
    fn get(&self, i: usize) -> Option<&CoefficientModel<'a, F>> {
        match i {
            0 => self.cl.as_ref(),
            1 => self.cd.as_ref(),
            2 => self.cm.as_ref(),
            _ => None,
        }
    }
}

/// Everything a configuration's models need: one optional [`CoefficientSet`] per kind
/// (indexed by [`ModelKind::index`]) and the reference length the tables were made for.
#[derive(Clone, Copy, Debug)]
pub struct AeroModelSet<'a, F> {
    /// A short name (e.g. the campaign it was identified from).
    pub name: &'a str,
    /// Reference length c (m) of the reduced rates and c/V: the default of
    /// [`AeroModel::reference_length_m`].
    pub reference_length_m: F,
    /// The models, indexed by `ModelKind as usize`; `None` where the kind is not provided.
    pub models: [Option<CoefficientSet<'a, F>>; 5],
}

impl<'a, F> AeroModelSet<'a, F> {
    /// The models of `kind`, if the set has them.
    pub fn get(&self, kind: ModelKind) -> Option<&CoefficientSet<'a, F>> {
        self.models.get(kind.index()).and_then(Option::as_ref)
    }
}

/// Input at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AeroInput<F> {
    /// Angle of attack (rad).
    pub alpha_rad: F,
    /// Body pitch rate (rad/s).
    pub q_rad_s: F,
    /// Airspeed (m/s); below [`crate::flow::MIN_AIRSPEED_M_S`] the result is flagged.
    pub airspeed_m_s: F,
    /// Canard deflection (rad), positive trailing-edge down.
    pub canard_rad: F,
}

impl<F: Real> AeroInput<F> {
    fn check_finite(&self) -> Result<(), StepError> {
        let all = [
            self.alpha_rad,
            self.q_rad_s,
            self.airspeed_m_s,
            self.canard_rad,
        ];
        if all.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(StepError::NonFiniteInput)
        }
    }

    fn sample(&self, alpha_dot_rad_s: F) -> FlowSample<F> {
        let mut controls_rad = [F::ZERO; MAX_CONTROLS];
        controls_rad[0] = self.canard_rad;
        FlowSample {
            alpha_rad: self.alpha_rad,
            alpha_dot_rad_s,
            q_rad_s: self.q_rad_s,
            airspeed_m_s: self.airspeed_m_s,
            controls_rad,
        }
    }
}

/// Outputs at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AeroOutput<F> {
    /// Lift coefficient.
    pub cl: F,
    /// Drag coefficient.
    pub cd: F,
    /// Pitching-moment coefficient.
    pub cm: F,
    /// Separation state, 1 attached, 0 separated: the `x_sep` of the cl model (of cm, then
    /// cd, when cl is missing; 1 when all are missing).
    pub x_sep: F,
    /// Union of the flags of the three coefficient models.
    pub flags: Flags,
}

/// Complete dynamic state of an [`AeroModel`]: `Copy`, no pointers, serializable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AeroState<F> {
    kind: ModelKind,
    alpha_prev_rad: F,
    coefficients: [CoefficientState<F>; 3],
}

const MAGIC: [u8; 4] = *b"HAAS";
/// Version of the serialized form written by [`AeroState::to_bytes`].
pub const STATE_FORMAT_VERSION: u8 = 1;
const HEADER_LEN: usize = 8;

impl<F: Real> AeroState<F> {
    /// Exact length of the serialized state (bytes) for this float type.
    pub const SERIALIZED_LEN: usize =
        HEADER_LEN + F::BYTES + 3 * CoefficientState::<F>::SERIALIZED_LEN;

    /// The model kind this state belongs to.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    fn codec<C: Codec<F>>(&mut self, c: &mut C) {
        c.real(&mut self.alpha_prev_rad);
        for s in self.coefficients.iter_mut() {
            s.codec(c);
        }
    }

    /// Writes the state into `out[..SERIALIZED_LEN]`; returns the number of bytes written.
    pub fn to_bytes(&self, out: &mut [u8]) -> Result<usize, StateBytesError> {
        let out = out
            .get_mut(..Self::SERIALIZED_LEN)
            .ok_or(StateBytesError::BufferTooSmall)?;
        let (head, body) = out.split_at_mut(HEADER_LEN);
        head.copy_from_slice(&[
            MAGIC[0],
            MAGIC[1],
            MAGIC[2],
            MAGIC[3],
            STATE_FORMAT_VERSION,
            F::BYTES as u8,
            self.kind as u8,
            0,
        ]);
        let mut copy = *self;
        let mut enc = Encoder {
            buf: body,
            pos: 0,
            ok: true,
        };
        copy.codec(&mut enc);
        if enc.ok && enc.pos + HEADER_LEN == Self::SERIALIZED_LEN {
            Ok(Self::SERIALIZED_LEN)
        } else {
            Err(StateBytesError::BufferTooSmall)
        }
    }

    /// Reads a state written by [`AeroState::to_bytes`]; `bytes` must be exactly
    /// `SERIALIZED_LEN` long.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, StateBytesError> {
        if bytes.len() != Self::SERIALIZED_LEN {
            return Err(StateBytesError::WrongLength);
        }
        let (head, body) = bytes.split_at(HEADER_LEN);
        if head.get(..4) != Some(&MAGIC[..]) {
            return Err(StateBytesError::BadMagic);
        }
        if head.get(4) != Some(&STATE_FORMAT_VERSION) {
            return Err(StateBytesError::UnsupportedVersion);
        }
        if head.get(5).copied() != Some(F::BYTES as u8) {
            return Err(StateBytesError::WrongFloatType);
        }
        if head.get(7) != Some(&0) {
            // Reserved: always written as 0, so a state has exactly one byte form.
            return Err(StateBytesError::InvalidContent);
        }
        let kind = head
            .get(6)
            .and_then(|&k| ModelKind::from_index(u32::from(k)))
            .ok_or(StateBytesError::InvalidContent)?;
        let mut st = AeroState {
            kind,
            alpha_prev_rad: F::ZERO,
            coefficients: [CoefficientState::default(); 3],
        };
        let mut dec = Decoder {
            buf: body,
            pos: 0,
            ok: true,
        };
        st.codec(&mut dec);
        if dec.ok && dec.pos == body.len() && st.coefficients.iter().all(|c| c.is_valid()) {
            Ok(st)
        } else {
            Err(StateBytesError::InvalidContent)
        }
    }
}

/// Why an [`AeroModel`] operation other than a step was refused.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Hash)]
pub enum AeroError {
    /// The set does not provide the requested kind.
    KindUnavailable,
    /// A parameter is out of range (see the setter's documentation).
    InvalidParameter,
    /// The state belongs to another model kind.
    StateMismatch,
    /// A coefficient model's parameters are unusable (see [`ModelError`]).
    InvalidModel(ModelError),
}

impl core::fmt::Display for AeroError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            AeroError::KindUnavailable => "the model set does not provide this model kind",
            AeroError::InvalidParameter => "parameter out of range",
            AeroError::StateMismatch => "the state belongs to another model kind",
            AeroError::InvalidModel(_) => "a coefficient model's parameters are unusable",
        })
    }
}

#[cfg(feature = "std")]
impl std::error::Error for AeroError {}

/// A running aerodynamic model: a borrowed [`AeroModelSet`], the chosen kind, run-time
/// parameter overrides and the dynamic state.
#[derive(Clone, Copy, Debug)]
pub struct AeroModel<'a, F> {
    set: &'a AeroModelSet<'a, F>,
    kind: ModelKind,
    models: &'a CoefficientSet<'a, F>,
    tuning: Tuning<F>,
    reference_length_m: F,
    state: AeroState<F>,
}

impl<'a, F: Real> AeroModel<'a, F> {
    /// The `kind` models of `set`, in the steady state at alpha = 0, q = 0, airspeed 0 (call
    /// [`AeroModel::reset`] with the real initial input). `Err(KindUnavailable)` when the set
    /// lacks the kind; `Err(InvalidParameter)` when the set's reference length is not > 0;
    /// `Err(InvalidModel)` when a coefficient model fails [`CoefficientModel::check`].
    pub fn new(set: &'a AeroModelSet<'a, F>, kind: ModelKind) -> Result<Self, AeroError> {
        let models = set.get(kind).ok_or(AeroError::KindUnavailable)?;
        for m in [&models.cl, &models.cd, &models.cm].into_iter().flatten() {
            m.check().map_err(AeroError::InvalidModel)?;
        }
        let c = set.reference_length_m;
        if !(c.is_finite() && c > F::ZERO) {
            return Err(AeroError::InvalidParameter);
        }
        let mut m = AeroModel {
            set,
            kind,
            models,
            tuning: Tuning::NONE,
            reference_length_m: c,
            state: AeroState {
                kind,
                alpha_prev_rad: F::ZERO,
                coefficients: [CoefficientState::default(); 3],
            },
        };
        m.settle(&AeroInput::default(), None);
        Ok(m)
    }

    /// The set this model runs from.
    pub fn set(&self) -> &'a AeroModelSet<'a, F> {
        self.set
    }

    /// The running kind.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    /// Reference length c (m).
    pub fn reference_length_m(&self) -> F {
        self.reference_length_m
    }

    /// Sets the reference length c (m, finite and > 0); the state is kept.
    pub fn set_reference_length_m(&mut self, c_m: F) -> Result<(), AeroError> {
        if c_m.is_finite() && c_m > F::ZERO {
            self.reference_length_m = c_m;
            Ok(())
        } else {
            Err(AeroError::InvalidParameter)
        }
    }

    /// tau1 (units of c/V) in effect: the override, else the first separation-lag model's
    /// own value among cl, cd, cm; `None` when the kind has no separation-lag dynamics.
    pub fn tau1(&self) -> Option<F> {
        self.tuning.tau1.or_else(|| self.lag_times().map(|t| t.0))
    }

    /// tau2 (units of c/V) in effect, as [`AeroModel::tau1`].
    pub fn tau2(&self) -> Option<F> {
        self.tuning.tau2.or_else(|| self.lag_times().map(|t| t.1))
    }

    fn lag_times(&self) -> Option<(F, F)> {
        (0..3).find_map(|i| self.models.get(i).and_then(|m| m.lag_times()))
    }

    /// Overrides tau1 (units of c/V, finite and >= 0) of every separation-lag coefficient
    /// model; no effect on other dynamics. The state is kept.
    pub fn set_tau1(&mut self, tau1: F) -> Result<(), AeroError> {
        if tau1.is_finite() && tau1 >= F::ZERO {
            self.tuning.tau1 = Some(tau1);
            Ok(())
        } else {
            Err(AeroError::InvalidParameter)
        }
    }

    /// Overrides tau2 (units of c/V, finite) as [`AeroModel::set_tau1`].
    pub fn set_tau2(&mut self, tau2: F) -> Result<(), AeroError> {
        if tau2.is_finite() {
            self.tuning.tau2 = Some(tau2);
            Ok(())
        } else {
            Err(AeroError::InvalidParameter)
        }
    }

    /// Back to the models' own tau1 and tau2.
    pub fn clear_tuning(&mut self) {
        self.tuning = Tuning::NONE;
    }

    fn settle(&mut self, input: &AeroInput<F>, branch: Option<bool>) {
        let sample = input.sample(F::ZERO);
        let (r, flags) = sample.reduced(self.reference_length_m);
        for (i, st) in self.state.coefficients.iter_mut().enumerate() {
            *st = match self.models.get(i) {
                Some(m) => m.settle_on(&sample, &r, flags, &self.tuning, branch),
                None => CoefficientState::default(),
            };
        }
        self.state.alpha_prev_rad = input.alpha_rad;
    }

    /// Steady state at `input` (alpha_dot = 0, the given q held); returns its outputs.
    /// `Err(NonFiniteInput)` leaves the state unchanged.
    pub fn reset(&mut self, input: &AeroInput<F>) -> Result<AeroOutput<F>, StepError> {
        input.check_finite()?;
        self.settle(input, None);
        Ok(self.output())
    }

    /// [`AeroModel::reset`] with every static hysteresis block on a chosen branch
    /// (`separated`) where alpha allows it: inside a block's band either branch, outside it the
    /// only one there is (as [`CoefficientModel::initial_state_on_branch`]). A model without
    /// hysteresis resets exactly as [`AeroModel::reset`]; `reset` itself puts a block on its
    /// attached branch inside the band.
    pub fn reset_on_branch(
        &mut self,
        input: &AeroInput<F>,
        separated: bool,
    ) -> Result<AeroOutput<F>, StepError> {
        input.check_finite()?;
        self.settle(input, Some(separated));
        Ok(self.output())
    }

    /// Advances over `dt_s` seconds to `input` (the input at the end of the step).
    /// `Err(NonFiniteInput)` for NaN/inf input (or a secant alpha_dot that overflows),
    /// `Err(InvalidStepSize)` unless `dt_s` is finite and > 0; the state is then unchanged.
    pub fn step(&mut self, input: &AeroInput<F>, dt_s: F) -> Result<AeroOutput<F>, StepError> {
        input.check_finite()?;
        check_dt(dt_s)?;
        let alpha_dot = (input.alpha_rad - self.state.alpha_prev_rad) / dt_s;
        let sample = input.sample(alpha_dot);
        sample.check_finite()?;
        let (r, flags) = sample.reduced(self.reference_length_m);
        for (i, st) in self.state.coefficients.iter_mut().enumerate() {
            if let Some(m) = self.models.get(i) {
                m.advance(st, &sample, &r, flags, dt_s, &self.tuning);
            }
        }
        self.state.alpha_prev_rad = input.alpha_rad;
        Ok(self.output())
    }

    /// The outputs of the last step (or reset).
    pub fn output(&self) -> AeroOutput<F> {
        let [l, d, m] = &self.state.coefficients;
        let (has_l, has_d, has_m) = (
            self.models.cl.is_some(),
            self.models.cd.is_some(),
            self.models.cm.is_some(),
        );
        let x_sep = if has_l {
            l.output.x_sep
        } else if has_m {
            m.output.x_sep
        } else if has_d {
            d.output.x_sep
        } else {
            F::ONE
        };
        AeroOutput {
            cl: l.output.value,
            cd: d.output.value,
            cm: m.output.value,
            x_sep,
            flags: l.output.flags | d.output.flags | m.output.flags,
        }
    }

    /// A copy of the dynamic state.
    pub fn state(&self) -> AeroState<F> {
        self.state
    }

    /// Restores a state taken from a model of the same kind (`Err(StateMismatch)` otherwise,
    /// leaving the state unchanged).
    pub fn set_state(&mut self, state: &AeroState<F>) -> Result<(), AeroError> {
        if state.kind != self.kind {
            return Err(AeroError::StateMismatch);
        }
        self.state = *state;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blocks::hysteresis::HysteresisParams;
    use crate::default_model::{aero_set_f32, aero_set_f64};
    use crate::model::Dynamics;
    use crate::quasi_steady::QuasiSteadyParams;
    use crate::table::Table1;

    fn input(alpha_rad: f64) -> AeroInput<f64> {
        AeroInput {
            alpha_rad,
            q_rad_s: 0.2,
            airspeed_m_s: 30.0,
            canard_rad: 0.01,
        }
    }

    fn run<F: Real>(m: &mut AeroModel<'_, F>, n: usize, t0: f64) {
        for i in 0..n {
            let t = t0 + i as f64 * 1e-3;
            let a = F::from_f64(0.5 + 0.3 * libm::sin(6.0 * t));
            let inp = AeroInput {
                alpha_rad: a,
                q_rad_s: F::ZERO,
                airspeed_m_s: F::from_f64(30.0),
                canard_rad: F::ZERO,
            };
            m.step(&inp, F::from_f64(1e-3)).unwrap();
        }
    }

    static HX: [f64; 2] = [0.0, 1.0];
    static HS: [f64; 2] = [0.0, 1.0]; // C_st = alpha
    static HZ: [f64; 2] = [0.0, 0.0];
    static HJ: [f64; 2] = [-0.2, -0.2];
    const HYST_CM: CoefficientModel<'static, f64> =
        CoefficientModel::new(Dynamics::QuasiSteady(QuasiSteadyParams {
            c_static: Table1::<f64>::from_const(&HX, &HS),
            c_q: Table1::<f64>::from_const(&HX, &HZ),
            c_alpha_dot: Table1::<f64>::from_const(&HX, &HZ),
        }))
        .with_hysteresis(HysteresisParams {
            alpha_up_rad: 0.5,
            alpha_down_rad: 0.3,
            increment: Table1::<f64>::from_const(&HX, &HJ),
        });
    static HYST_SET: AeroModelSet<'static, f64> = AeroModelSet {
        name: "hysteresis test",
        reference_length_m: 0.3,
        models: [
            Some(CoefficientSet {
                cl: None,
                cd: None,
                cm: Some(HYST_CM),
            }),
            None,
            None,
            None,
            None,
        ],
    };

    #[test]
    fn reset_on_branch_chooses_the_hysteresis_branch_inside_the_band() {
        let mut m = AeroModel::new(&HYST_SET, ModelKind::QuasiSteady).unwrap();
        let at = |a: f64| AeroInput {
            q_rad_s: 0.0,
            ..input(a)
        };
        // (alpha, asked separated, cm): the asked branch inside the band, the only one outside
        for (a, sep, cm) in [
            (0.4, true, 0.2),
            (0.4, false, 0.4),
            (0.6, false, 0.4),
            (0.2, true, 0.2),
        ] {
            let o = m.reset_on_branch(&at(a), sep).unwrap();
            assert!(
                (o.cm - cm).abs() < 1e-15,
                "alpha {a} separated {sep}: {o:?}"
            );
        }
        // plain reset: attached inside the band; the chosen branch persists in the band
        assert!((m.reset(&at(0.4)).unwrap().cm - 0.4).abs() < 1e-15);
        m.reset_on_branch(&at(0.4), true).unwrap();
        let o = m.step(&at(0.35), 0.01).unwrap();
        assert!((o.cm - 0.15).abs() < 1e-15, "{o:?}");
        // bad input leaves the state
        let before = m.state();
        assert!(m.reset_on_branch(&at(f64::NAN), false).is_err());
        assert_eq!(m.state(), before);
        // without hysteresis it is reset, bit for bit
        for kind in ModelKind::ALL {
            let mut a = AeroModel::new(aero_set_f64(), kind).unwrap();
            let mut b = AeroModel::new(aero_set_f64(), kind).unwrap();
            assert_eq!(
                a.reset(&input(0.45)).unwrap(),
                b.reset_on_branch(&input(0.45), true).unwrap()
            );
            assert_eq!(a.state(), b.state());
        }
    }

    #[test]
    fn serialization_round_trips_bit_exactly_and_resumes_identically() {
        for kind in ModelKind::ALL {
            let mut m = AeroModel::new(aero_set_f64(), kind).unwrap();
            m.reset(&input(0.5)).unwrap();
            run(&mut m, 300, 0.0);
            let mut buf = [0u8; AeroState::<f64>::SERIALIZED_LEN];
            assert_eq!(m.state().to_bytes(&mut buf), Ok(buf.len()));
            let back = AeroState::<f64>::from_bytes(&buf).unwrap();
            assert_eq!(back, m.state());
            let mut other = AeroModel::new(aero_set_f64(), kind).unwrap();
            other.set_state(&back).unwrap();
            run(&mut m, 200, 0.3);
            run(&mut other, 200, 0.3);
            assert_eq!(m.output(), other.output());
            assert_eq!(m.state(), other.state());
        }
        let mut m = AeroModel::new(aero_set_f32(), ModelKind::StateSpace).unwrap();
        run(&mut m, 100, 0.0);
        let mut buf = [0u8; AeroState::<f32>::SERIALIZED_LEN];
        m.state().to_bytes(&mut buf).unwrap();
        assert_eq!(AeroState::<f32>::from_bytes(&buf).unwrap(), m.state());
        // The f64 reader refuses an f32 state.
        let mut long = [0u8; AeroState::<f64>::SERIALIZED_LEN];
        long[..8].copy_from_slice(&buf[..8]);
        assert_eq!(
            AeroState::<f64>::from_bytes(&long),
            Err(StateBytesError::WrongFloatType)
        );
    }

    #[test]
    fn bad_state_bytes_are_rejected() {
        let m = AeroModel::new(aero_set_f64(), ModelKind::StateSpace).unwrap();
        let mut buf = [0u8; AeroState::<f64>::SERIALIZED_LEN];
        m.state().to_bytes(&mut buf).unwrap();
        let mut short = [0u8; 10];
        assert_eq!(
            m.state().to_bytes(&mut short),
            Err(StateBytesError::BufferTooSmall)
        );
        assert_eq!(
            AeroState::<f64>::from_bytes(&buf[..buf.len() - 1]),
            Err(StateBytesError::WrongLength)
        );
        let mut b = buf;
        b[0] = b'X';
        assert_eq!(
            AeroState::<f64>::from_bytes(&b),
            Err(StateBytesError::BadMagic)
        );
        let mut b = buf;
        b[4] = 99;
        assert_eq!(
            AeroState::<f64>::from_bytes(&b),
            Err(StateBytesError::UnsupportedVersion)
        );
        let mut b = buf;
        b[7] = 1;
        assert_eq!(
            AeroState::<f64>::from_bytes(&b),
            Err(StateBytesError::InvalidContent)
        );
        let mut b = buf;
        b[6] = 9;
        assert_eq!(
            AeroState::<f64>::from_bytes(&b),
            Err(StateBytesError::InvalidContent)
        );
        let mut b = buf;
        b[8..16].copy_from_slice(&f64::NAN.to_le_bytes());
        assert_eq!(
            AeroState::<f64>::from_bytes(&b),
            Err(StateBytesError::InvalidContent)
        );
        // A state of another kind is refused by set_state.
        let mut q = AeroModel::new(aero_set_f64(), ModelKind::QuasiSteady).unwrap();
        assert_eq!(q.set_state(&m.state()), Err(AeroError::StateMismatch));
    }

    #[test]
    fn errors_leave_the_state_and_secant_alpha_dot_is_used() {
        let mut m = AeroModel::new(aero_set_f64(), ModelKind::QuasiSteady).unwrap();
        m.reset(&input(0.4)).unwrap();
        let before = m.state();
        for bad in [f64::NAN, f64::INFINITY] {
            let mut i = input(0.4);
            i.airspeed_m_s = bad;
            assert_eq!(m.step(&i, 1e-3), Err(StepError::NonFiniteInput));
            assert_eq!(m.reset(&i), Err(StepError::NonFiniteInput));
        }
        assert_eq!(m.step(&input(0.4), 0.0), Err(StepError::InvalidStepSize));
        assert_eq!(
            m.step(&input(0.4), f64::NAN),
            Err(StepError::InvalidStepSize)
        );
        // alpha jump over a subnormal step overflows the secant: refused, not inf.
        assert_eq!(m.step(&input(1.0), 1e-320), Err(StepError::NonFiniteInput));
        assert_eq!(m.state(), before);
        // The quasi-steady output uses alpha_dot = (0.41 - 0.4)/0.01 = 1 rad/s.
        let o = m.step(&input(0.41), 0.01).unwrap();
        let cl = aero_set_f64().models[0].unwrap().cl.unwrap();
        let sample = FlowSample {
            alpha_rad: 0.41,
            alpha_dot_rad_s: (0.41 - 0.4) / 0.01,
            q_rad_s: 0.2,
            airspeed_m_s: 30.0,
            controls_rad: [0.01, 0.0, 0.0, 0.0],
        };
        let c_m = crate::default_model::REFERENCE_LENGTH_M_F64;
        let expect = cl.initial_state(&sample, c_m).unwrap().output().value;
        assert_eq!(o.cl, expect);
    }

    #[test]
    fn tuning_and_parameters() {
        let mut m = AeroModel::new(aero_set_f64(), ModelKind::StateSpace).unwrap();
        assert_eq!(m.tau1(), Some(crate::default_model::TAU1_F64));
        assert_eq!(m.tau2(), Some(crate::default_model::TAU2_F64));
        assert_eq!(m.set_tau1(-1.0), Err(AeroError::InvalidParameter));
        assert_eq!(m.set_tau2(f64::NAN), Err(AeroError::InvalidParameter));
        assert_eq!(
            m.set_reference_length_m(0.0),
            Err(AeroError::InvalidParameter)
        );
        m.set_tau1(0.0).unwrap();
        m.set_tau2(0.0).unwrap();
        assert_eq!(m.tau1(), Some(0.0));
        // tau1 = tau2 = 0: x follows x0(alpha) exactly.
        m.reset(&input(0.5)).unwrap();
        let o = m.step(&input(0.6), 0.01).unwrap();
        let p = m.models.cl.unwrap();
        let crate::model::Dynamics::SeparationLag(lag) = p.dynamics else {
            unreachable!()
        };
        assert_eq!(o.x_sep, lag.x0.eval(0.6).value);
        assert_eq!(ModelKind::from_index(3), Some(ModelKind::Recurrent));
        assert_eq!(ModelKind::from_index(5), None);
    }

    #[test]
    fn serialized_sizes() {
        // Documented figures (README, C header): keep in sync when the state changes.
        assert_eq!(AeroState::<f64>::SERIALIZED_LEN, 3859);
        assert_eq!(AeroState::<f32>::SERIALIZED_LEN, 1947);
    }

    #[test]
    fn f32_tracks_f64_for_every_kind() {
        for kind in ModelKind::ALL {
            let mut a = AeroModel::new(aero_set_f64(), kind).unwrap();
            let mut b = AeroModel::new(aero_set_f32(), kind).unwrap();
            run(&mut a, 1000, 0.0);
            run(&mut b, 1000, 0.0);
            let (oa, ob) = (a.output(), b.output());
            for (x, y) in [
                (oa.cl, ob.cl),
                (oa.cd, ob.cd),
                (oa.cm, ob.cm),
                (oa.x_sep, ob.x_sep),
            ] {
                assert!((x - f64::from(y)).abs() < 2e-4, "{kind:?}: {oa:?} {ob:?}");
            }
            assert!(oa.cl.is_finite() && oa.flags.is_empty(), "{kind:?}: {oa:?}");
        }
    }
}

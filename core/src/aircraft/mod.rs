//! Six-degree-of-freedom agile aircraft for flight at extreme attitudes (Sibilski,
//! Sibilski: spin, Cobra, fire pole, asymmetric store release, stall accident).
//!
//! JSBSim-like split, each piece with a plain input struct, wired together only here:
//! [`atmosphere`] (ISA), [`mass`] (mass properties that change with store release),
//! [`engine`] (Eqs. 2.4-2.6), [`strip`] (wing-section theory with Goman-Khrabrov separation
//! lag per strip, or quasi-steady), [`fuselage`] (cross-flow), [`eom`] (rigid body, quaternion),
//! [`rk4`] (integration only), [`trim`] (level flight, steady turn), [`data`] (the generic
//! agile fighter). [`Aircraft`] is the stepper: `Copy` state, plain inputs and outputs.
//!
//! Axes: body x forward, y right, z down; NED earth frame; altitude = -down.
//! Controls: elevator positive trailing edge down (nose down), aileron positive rolls right,
//! rudder positive yaws nose right, throttle 0 (idle) .. 1 (full).
//!
//! Splitting of the step: RK4 integrates the rigid body and the spool with the atmosphere,
//! control deflections, downwash, delayed fuel flow and strip separation states held at
//! their start-of-step values; the separation states are then advanced with the exact
//! exponential (first-order-hold) update over the same step, the section angle rate being
//! the secant over the step (as for `crate::aero`).

// `!(a > b)` is deliberate throughout: it is true for NaN, which is what the guards catch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod atmosphere;
pub mod curve;
pub mod data;
pub mod engine;
pub mod eom;
pub mod fuselage;
mod held;
pub mod lag;
pub mod mass;
pub mod rk4;
pub mod strip;
pub mod trim;
pub mod vector;
pub mod vectoring;

use crate::flow::MIN_AIRSPEED_M_S;
use crate::real::Real;
use crate::status::{Flags, StepError};
use engine::{EngineParams, FuelDelay, SpoolState};
use fuselage::Fuselage;
use held::Held;
use mass::{BasicMass, MassError, MassProperties, Store, MAX_STORES};
use strip::Strip;
use vector::Vec3;
use vectoring::ThrustVectoring;

/// Largest number of strips of a data set.
pub const MAX_STRIPS: usize = 16;
/// Length of the integrated state: 13 rigid-body entries ([`eom`]) plus spool speed and rate.
pub const STATE_LEN: usize = 15;
/// Index of the relative spool speed in the state.
pub const SPOOL: usize = 13;
/// Largest accepted step (s).
pub const MAX_STEP_S: f64 = 0.05;
/// Raised when a guard limited the state (speed above 3000 m/s, rate above 50 rad/s,
/// quaternion re-normalised, spool speed out of [0, 1.2]): the result is bounded, not physical.
pub const STATE_LIMITED: Flags = Flags(1 << 16);

/// lambda dt of the quaternion normalisation correction (see [`eom`]). The RK4 stages see
/// |q| != 1 by O((w dt)^2), which a large lambda turns into a norm bias (1e-7 at
/// lambda dt = 1); 1e-3 keeps the bias near 1e-13 and still removes a drift within
/// about a thousand steps.
pub const QUAT_NORM_GAIN_PER_STEP: f64 = 1e-3;

const MAX_SPEED_M_S: f64 = 3000.0;
const MAX_RATE_RAD_S: f64 = 50.0;
/// Downwash is limited to this magnitude (rad).
const MAX_DOWNWASH_RAD: f64 = 0.35;
/// The tau2 shift of the separation input is limited to this magnitude (rad): at V -> 0 the
/// product tau2 (c/V) alpha_dot is unbounded, and a half radian already means "fully ahead".
const MAX_TAU2_SHIFT_RAD: f64 = 0.5;

/// Aerodynamic model of the strips.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AeroMode {
    /// x = x0(alpha): static polar at every instant.
    QuasiSteady,
    /// Goman-Khrabrov separation lag per strip.
    Unsteady,
}

/// Control travel limits (rad): `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlLimits<F> {
    /// Elevator (stabilator).
    pub elevator_rad: [F; 2],
    /// Aileron.
    pub aileron_rad: [F; 2],
    /// Rudder.
    pub rudder_rad: [F; 2],
}

/// Everything that defines an aircraft. Plain data, `Copy`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AircraftData<F> {
    /// Reference wing area S (m^2), for coefficients in outputs.
    pub reference_area_m2: F,
    /// Mean aerodynamic chord (m).
    pub reference_chord_m: F,
    /// Span (m).
    pub reference_span_m: F,
    /// Mass without stores.
    pub basic_mass: BasicMass<F>,
    /// Stores on pylons (first `store_count` used).
    pub stores: [Store<F>; MAX_STORES],
    /// Number of pylons.
    pub store_count: usize,
    /// Lifting-surface strips (first `strip_count` used).
    pub strips: [Strip<F>; MAX_STRIPS],
    /// Number of strips.
    pub strip_count: usize,
    /// Fuselage.
    pub fuselage: Fuselage<F>,
    /// Engines (lumped).
    pub engine: EngineParams<F>,
    /// Control limits.
    pub limits: ControlLimits<F>,
    /// Wake blanketing of the shielded strips (fins) at high alpha.
    pub fin_shielding: Shielding<F>,
    /// Downwash at the tail per unit wing lift coefficient (rad).
    pub downwash_per_lift_coefficient: F,
    /// Nozzle deflection limits of thrust vectoring driven from the elevator and rudder
    /// commands ([`vectoring`]); zero (the default data set): none.
    pub thrust_vectoring: ThrustVectoring<F>,
}

/// Dynamic-pressure factor of strips in the wake at high body alpha: 1 below `onset_rad`,
/// a smooth step to `factor_min` at `full_rad` (angles of |alpha| folded to [0, 90 deg]
/// through |sin alpha|, so that reversed flow is treated alike).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shielding<F> {
    /// Body alpha where the wake reaches the fins (rad).
    pub onset_rad: F,
    /// Body alpha of full blanketing (rad).
    pub full_rad: F,
    /// Remaining fraction of the loads.
    pub factor_min: F,
}

impl<F: Real> Shielding<F> {
    /// Sines of the onset and full angles (computed once per step).
    pub fn sines(&self) -> (F, F) {
        (self.onset_rad.sin(), self.full_rad.sin())
    }

    /// The factor for body velocity `v`, given [`Shielding::sines`].
    #[inline]
    pub fn factor(&self, v: Vec3<F>, sines: (F, F)) -> F {
        let s2 = v[0] * v[0] + v[2] * v[2];
        if !(s2 > F::from_f64(1e-12)) {
            return F::ONE;
        }
        let sin_a = v[2].abs() / s2.sqrt();
        let (s0, s1) = sines;
        let t = ((sin_a - s0) / (s1 - s0).max(F::from_f64(1e-6))).clamp_to(F::ZERO, F::ONE);
        let smooth = t * t * (F::from_f64(3.0) - F::TWO * t);
        F::ONE - (F::ONE - self.factor_min) * smooth
    }
}

/// Why a data set or initial condition is refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AircraftError {
    /// Mass properties invalid.
    Mass(MassError),
    /// A strip (index) has invalid geometry or section parameters.
    Strip(usize),
    /// Too many strips or stores.
    Count,
    /// Engine parameters invalid.
    Engine,
    /// Fuselage invalid.
    Fuselage,
    /// Reference geometry or limits invalid.
    Reference,
    /// Initial condition not finite.
    InitialCondition,
    /// Thrust vectoring limits negative, not finite or above 30 deg.
    ThrustVectoring,
}

impl From<MassError> for AircraftError {
    fn from(e: MassError) -> Self {
        AircraftError::Mass(e)
    }
}

impl core::fmt::Display for AircraftError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            AircraftError::Mass(MassError::BadMass) => f.write_str("mass not finite and positive"),
            AircraftError::Mass(MassError::BadInertia) => {
                f.write_str("inertia tensor not positive definite")
            }
            AircraftError::Strip(i) => write!(f, "strip {i}: invalid geometry or section"),
            AircraftError::Count => f.write_str("too many strips or stores"),
            AircraftError::Engine => f.write_str("engine parameters invalid"),
            AircraftError::Fuselage => f.write_str("fuselage parameters invalid"),
            AircraftError::Reference => f.write_str("reference geometry or control limits invalid"),
            AircraftError::ThrustVectoring => {
                f.write_str("thrust vectoring limits not finite or outside [0, 30] deg")
            }
            AircraftError::InitialCondition => f.write_str("initial condition not finite"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for AircraftError {}

/// Pilot inputs of one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Controls<F> {
    /// Elevator (rad, positive trailing edge down).
    pub elevator_rad: F,
    /// Aileron (rad, positive rolls right).
    pub aileron_rad: F,
    /// Rudder (rad, positive yaws nose right).
    pub rudder_rad: F,
    /// Power lever, 0..1.
    pub throttle: F,
}

/// Initial condition of a flight.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InitialCondition<F> {
    /// Airspeed (m/s).
    pub airspeed_m_s: F,
    /// Angle of attack (rad).
    pub alpha_rad: F,
    /// Sideslip (rad).
    pub beta_rad: F,
    /// Body rates p, q, r (rad/s).
    pub rates_rad_s: Vec3<F>,
    /// Roll (rad).
    pub phi_rad: F,
    /// Pitch (rad).
    pub theta_rad: F,
    /// Yaw (rad).
    pub psi_rad: F,
    /// North (m).
    pub north_m: F,
    /// East (m).
    pub east_m: F,
    /// Altitude (m).
    pub altitude_m: F,
    /// Bit i set: store i attached.
    pub stores_attached: u32,
}

/// The complete state of a flight. `Copy`, no pointers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AircraftState<F> {
    /// Integrated state: [`eom`] layout plus spool speed and rate.
    pub x: [F; STATE_LEN],
    /// Separation variable of each strip (1 attached .. 0 separated).
    pub separation: [F; MAX_STRIPS],
    /// Section angle of each strip at the end of the last step (rad).
    pub section_angle_rad: [F; MAX_STRIPS],
    /// Lag input x0(a - tau2 a') of each strip at the end of the last step.
    pub lag_input: [F; MAX_STRIPS],
    /// Downwash at the tail (rad), held over the next step.
    pub downwash_rad: F,
    /// Fuel-flow transport delay line.
    pub fuel_delay: FuelDelay<F>,
    /// Bit i set: store i attached.
    pub stores_attached: u32,
    /// Mass properties for `stores_attached`.
    pub mass: MassProperties<F>,
    /// Time (s).
    pub time_s: F,
}

/// What a simulation reports at an instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AircraftOutputs<F> {
    /// Time (s).
    pub time_s: F,
    /// Airspeed (m/s).
    pub airspeed_m_s: F,
    /// Angle of attack (rad).
    pub alpha_rad: F,
    /// Sideslip (rad).
    pub beta_rad: F,
    /// Roll rate (rad/s).
    pub p_rad_s: F,
    /// Pitch rate (rad/s).
    pub q_rad_s: F,
    /// Yaw rate (rad/s).
    pub r_rad_s: F,
    /// Roll (rad).
    pub phi_rad: F,
    /// Pitch (rad).
    pub theta_rad: F,
    /// Yaw (rad).
    pub psi_rad: F,
    /// North (m).
    pub north_m: F,
    /// East (m).
    pub east_m: F,
    /// Altitude (m).
    pub altitude_m: F,
    /// Normal load factor: -(aero + thrust force along z body) / (m g).
    pub nz: F,
    /// Lateral load factor (force along y body) / (m g).
    pub ny: F,
    /// Mach number.
    pub mach: F,
    /// Thrust (N).
    pub thrust_n: F,
    /// Relative spool speed.
    pub spool: F,
    /// Fuel flow commanded now (Eq. 2.5, kg/s; zero once the internal fuel is gone).
    pub fuel_flow_kg_s: F,
    /// Mass (kg).
    pub mass_kg: F,
    /// Internal fuel left (kg).
    pub fuel_remaining_kg: F,
    /// Mean separation variable over the wing strips (1 attached).
    pub wing_separation: F,
    /// Flags of the evaluation.
    pub flags: Flags,
}

/// The loads at one instant, split into aerodynamics and thrust ([`Aircraft::load_breakdown`]).
/// Store drag counts as aerodynamic.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoadBreakdown<F> {
    /// Aerodynamic force, body axes (N).
    pub aero_force_n: Vec3<F>,
    /// Aerodynamic moment about the cg, body axes (N m).
    pub aero_moment_n_m: Vec3<F>,
    /// Thrust magnitude (N).
    pub thrust_n: F,
    /// Thrust force, body axes (N).
    pub thrust_force_n: Vec3<F>,
    /// Thrust moment about the cg, body axes (N m).
    pub thrust_moment_n_m: Vec3<F>,
    /// Specific force at the cg, body axes (m/s^2): what ideal accelerometers read.
    pub specific_force_m_s2: Vec3<F>,
    /// Dynamic pressure rho V^2 / 2 (Pa).
    pub dynamic_pressure_pa: F,
}

/// The aircraft stepper: data plus the aerodynamic mode. Immutable while flying.
#[derive(Clone, Copy, Debug)]
pub struct Aircraft<F> {
    data: AircraftData<F>,
    mode: AeroMode,
    /// The strips' geometry as columns (derived from `data`).
    geom: held::StripGeom<F>,
}

fn finite3<F: Real>(v: &Vec3<F>) -> bool {
    v.iter().all(|a| a.is_finite())
}

impl<F: Real> Aircraft<F> {
    /// Validates the data set.
    pub fn new(data: AircraftData<F>, mode: AeroMode) -> Result<Self, AircraftError> {
        if data.strip_count > MAX_STRIPS || data.store_count > MAX_STORES {
            return Err(AircraftError::Count);
        }
        mass::combine(&data.basic_mass, &data.stores[..data.store_count], u32::MAX)?;
        for (i, s) in data.strips[..data.strip_count].iter().enumerate() {
            let unit = |v: &Vec3<F>| (vector::norm(*v) - F::ONE).abs() < F::from_f64(1e-6);
            let ok = s.section.is_valid()
                && finite3(&s.position_m)
                && unit(&s.chord_axis)
                && unit(&s.normal_axis)
                && vector::dot(s.chord_axis, s.normal_axis).abs() < F::from_f64(1e-6)
                && s.chord_m > F::ZERO
                && s.area_m2 > F::ZERO
                && s.chord_m.is_finite()
                && s.area_m2.is_finite()
                && s.incidence_rad.is_finite()
                && s.controls.elevator.is_finite()
                && s.controls.aileron.is_finite()
                && s.controls.rudder.is_finite();
            if !ok {
                return Err(AircraftError::Strip(i));
            }
        }
        if !data.engine.is_valid() {
            return Err(AircraftError::Engine);
        }
        if !data.fuselage.is_valid() {
            return Err(AircraftError::Fuselage);
        }
        let lim_ok = |l: &[F; 2]| l[0].is_finite() && l[1].is_finite() && l[0] <= l[1];
        let refs = [
            data.reference_area_m2,
            data.reference_chord_m,
            data.reference_span_m,
        ];
        if !(refs.iter().all(|v| v.is_finite() && *v > F::ZERO)
            && lim_ok(&data.limits.elevator_rad)
            && lim_ok(&data.limits.aileron_rad)
            && lim_ok(&data.limits.rudder_rad)
            && data.downwash_per_lift_coefficient.is_finite()
            && data.basic_mass.fuel_kg.is_finite()
            && data.basic_mass.fuel_kg >= F::ZERO
            && data.basic_mass.fuel_kg < data.basic_mass.mass_kg
            && data.stores[..data.store_count]
                .iter()
                .all(|s| s.drag_area_m2.is_finite() && s.drag_area_m2 >= F::ZERO))
        {
            return Err(AircraftError::Reference);
        }
        if !data.thrust_vectoring.is_valid() {
            return Err(AircraftError::ThrustVectoring);
        }
        let geom = held::StripGeom::new(&data.strips[..data.strip_count]);
        Ok(Aircraft { data, mode, geom })
    }

    /// The data set.
    pub fn data(&self) -> &AircraftData<F> {
        &self.data
    }
    /// The aerodynamic mode.
    pub fn mode(&self) -> AeroMode {
        self.mode
    }

    /// Controls limited to their travel (throttle to [0, 1]); NaN-free input assumed.
    pub fn limit_controls(&self, c: &Controls<F>) -> Controls<F> {
        let l = &self.data.limits;
        Controls {
            elevator_rad: c
                .elevator_rad
                .clamp_to(l.elevator_rad[0], l.elevator_rad[1]),
            aileron_rad: c.aileron_rad.clamp_to(l.aileron_rad[0], l.aileron_rad[1]),
            rudder_rad: c.rudder_rad.clamp_to(l.rudder_rad[0], l.rudder_rad[1]),
            throttle: c.throttle.clamp_to(F::ZERO, F::ONE),
        }
    }

    fn strips(&self) -> &[Strip<F>] {
        let n = self.data.strip_count.min(MAX_STRIPS);
        &self.data.strips[..n]
    }

    /// Mass properties with the stores of mask `attached`.
    pub fn mass_properties(&self, attached: u32) -> Result<MassProperties<F>, MassError> {
        let n = self.data.store_count.min(MAX_STORES);
        mass::combine(&self.data.basic_mass, &self.data.stores[..n], attached)
    }

    /// A state at the initial condition with the engine and every strip's separation at
    /// equilibrium for `controls` (separation x = x0, spool at its steady speed).
    pub fn initial_state(
        &self,
        ic: &InitialCondition<F>,
        controls: &Controls<F>,
    ) -> Result<AircraftState<F>, AircraftError> {
        let vals = [
            ic.airspeed_m_s,
            ic.alpha_rad,
            ic.beta_rad,
            ic.phi_rad,
            ic.theta_rad,
            ic.psi_rad,
            ic.north_m,
            ic.east_m,
            ic.altitude_m,
            controls.elevator_rad,
            controls.aileron_rad,
            controls.rudder_rad,
            controls.throttle,
        ];
        if !(vals.iter().all(|v| v.is_finite()) && finite3(&ic.rates_rad_s)) {
            return Err(AircraftError::InitialCondition);
        }
        let c = self.limit_controls(controls);
        let mass = self.mass_properties(ic.stores_attached)?;
        let vel = eom::velocity_from_air_data(ic.airspeed_m_s, ic.alpha_rad, ic.beta_rad);
        let q = eom::quat_from_euler(ic.phi_rad, ic.theta_rad, ic.psi_rad);
        let mut x = [F::ZERO; STATE_LEN];
        x[eom::POS] = ic.north_m;
        x[eom::POS + 1] = ic.east_m;
        x[eom::POS + 2] = -ic.altitude_m;
        x[eom::QUAT..eom::QUAT + 4].copy_from_slice(&q);
        x[eom::VEL..eom::VEL + 3].copy_from_slice(&vel);
        x[eom::RATE..eom::RATE + 3].copy_from_slice(&ic.rates_rad_s);
        let eng = &self.data.engine;
        let qp = eng.fuel_flow(c.throttle);
        x[SPOOL] = eng.commanded_spool(qp);
        let mut s = AircraftState {
            x,
            separation: [F::ONE; MAX_STRIPS],
            section_angle_rad: [F::ZERO; MAX_STRIPS],
            lag_input: [F::ONE; MAX_STRIPS],
            downwash_rad: F::ZERO,
            fuel_delay: FuelDelay::filled(qp),
            stores_attached: ic.stores_attached,
            mass,
            time_s: F::ZERO,
        };
        s.downwash_rad = self.steady_downwash(&s.x, &c, &s.mass);
        // Separation at equilibrium: x = x0(a) of each strip's current section angle.
        let shifts = self.shifts(&c, s.downwash_rad);
        let w = self.rates(&s.x);
        let v = self.vel(&s.x);
        for (i, st) in self.strips().iter().enumerate() {
            let (a, b, sp) = self.strip_flow(st, &s.mass, v, w);
            let (cs, sn) = shifts[i];
            let (sa, ca) = strip::section_angle_sc(a, b, sp, cs, sn);
            let ang = sa.atan2(ca);
            s.section_angle_rad[i] = ang;
            s.separation[i] = st.section.x0(ang);
            s.lag_input[i] = s.separation[i];
        }
        Ok(s)
    }

    #[inline]
    fn vel(&self, x: &[F; STATE_LEN]) -> Vec3<F> {
        [x[eom::VEL], x[eom::VEL + 1], x[eom::VEL + 2]]
    }
    #[inline]
    fn rates(&self, x: &[F; STATE_LEN]) -> Vec3<F> {
        [x[eom::RATE], x[eom::RATE + 1], x[eom::RATE + 2]]
    }

    #[inline]
    fn strip_flow(
        &self,
        st: &Strip<F>,
        mass: &MassProperties<F>,
        v: Vec3<F>,
        w: Vec3<F>,
    ) -> (F, F, F) {
        let r = vector::sub(st.position_m, mass.cg_m);
        strip::inplane(st, vector::add(v, vector::cross(w, r)))
    }

    /// (cos, sin) of each strip's section-angle shift: incidence, controls, downwash.
    fn shifts(&self, c: &Controls<F>, downwash: F) -> [(F, F); MAX_STRIPS] {
        let mut out = [(F::ONE, F::ZERO); MAX_STRIPS];
        let mut last = (F::ZERO, (F::ONE, F::ZERO));
        for (o, st) in out.iter_mut().zip(self.strips()) {
            let g = &st.controls;
            let mut ang = st.incidence_rad
                + g.elevator * c.elevator_rad
                + g.aileron * c.aileron_rad
                + g.rudder * c.rudder_rad;
            if st.in_downwash {
                ang -= downwash;
            }
            // Most strips have no incidence and no control: skip the trigonometry; mirrored
            // strips often share an angle: reuse the last one computed.
            if ang != F::ZERO {
                if ang == last.0 {
                    *o = last.1;
                } else {
                    *o = (ang.cos(), ang.sin());
                    last = (ang, *o);
                }
            }
        }
        out
    }

    /// Downwash of the wing strips' lift at state `x`: eps = k CL_wing (area-weighted).
    fn wing_downwash(
        &self,
        x: &[F; STATE_LEN],
        shifts: &[(F, F); MAX_STRIPS],
        separation: Option<&[F; MAX_STRIPS]>,
        mass: &MassProperties<F>,
    ) -> F {
        let (v, w) = (self.vel(x), self.rates(x));
        let (mut lift_area, mut area) = (F::ZERO, F::ZERO);
        // Zipped and `get`, not indexed: no bounds check (and so no panic path) in flight.
        for (i, (st, &(cs, sn))) in self
            .strips()
            .iter()
            .zip(shifts.iter())
            .enumerate()
            .filter(|(_, (s, _))| s.makes_downwash)
        {
            let (a, b, sp) = self.strip_flow(st, mass, v, w);
            let (sa, ca) = strip::section_angle_sc(a, b, sp, cs, sn);
            let xs = match separation.and_then(|sep| sep.get(i)) {
                Some(&x) => x,
                None => st.section.x0(sa.atan2(ca)),
            };
            let (cl, _, _) = st.section.coefficients(sa, ca, xs);
            lift_area += cl * st.area_m2;
            area += st.area_m2;
        }
        self.downwash_of(lift_area, area)
    }

    /// eps = k (sum cl A) / (sum A), limited.
    fn downwash_of(&self, lift_area: F, area: F) -> F {
        if area <= F::ZERO {
            return F::ZERO;
        }
        let lim = F::from_f64(MAX_DOWNWASH_RAD);
        (self.data.downwash_per_lift_coefficient * lift_area / area).clamp_to(-lim, lim)
    }

    /// Mass of the configuration `attached` with full internal fuel (kg).
    fn full_mass_kg(&self, attached: u32) -> F {
        let n = self.data.store_count.min(MAX_STORES);
        let mut m = self.data.basic_mass.mass_kg;
        for (i, s) in self.data.stores[..n].iter().enumerate() {
            if attached & (1u32 << i) != 0 {
                m += s.mass_kg;
            }
        }
        m
    }

    /// Internal fuel burnt so far (kg): full mass of the configuration minus the mass.
    pub fn fuel_burnt_kg(&self, state: &AircraftState<F>) -> F {
        (self.full_mass_kg(state.stores_attached) - state.mass.mass_kg).max(F::ZERO)
    }

    /// Internal fuel left (kg).
    pub fn fuel_remaining_kg(&self, state: &AircraftState<F>) -> F {
        (self.data.basic_mass.fuel_kg - self.fuel_burnt_kg(state)).max(F::ZERO)
    }

    /// Fuel flow (Eq. 2.5) the tanks can deliver now: zero once the internal fuel is gone.
    fn fuel_flow_available(&self, state: &AircraftState<F>, throttle: F) -> F {
        if self.data.basic_mass.fuel_kg > F::ZERO && !(self.fuel_remaining_kg(state) > F::ZERO) {
            return F::ZERO;
        }
        self.data.engine.fuel_flow(throttle)
    }

    /// Remove the fuel burnt over a step: `dm = Qp dt` (at most what is left). The fuel is a
    /// point mass at the basic aircraft's cg, so without stores only the mass changes; with
    /// stores the cg and inertia of the configuration are recomputed. The small motion of the
    /// cg this causes is not fed back into the velocity (a variable-mass effect of order
    /// dm/m per step, neglected). A data set with `fuel_kg = 0` burns nothing (constant mass).
    fn burn_fuel(&self, state: &mut AircraftState<F>, fuel_flow_kg_s: F, dt_s: F) {
        let cap = self.data.basic_mass.fuel_kg;
        if !(cap > F::ZERO) {
            return;
        }
        let burnt = self.fuel_burnt_kg(state);
        let dm = (fuel_flow_kg_s * dt_s).min(cap - burnt);
        if !(dm > F::ZERO) {
            return;
        }
        if state.stores_attached == 0 {
            state.mass.mass_kg -= dm;
        } else if let Ok(m) = self.mass_with_fuel_burnt(state.stores_attached, burnt + dm) {
            state.mass = m;
        } else {
            state.mass.mass_kg -= dm;
        }
    }

    /// Mass properties of `attached` with `burnt_kg` of the internal fuel gone.
    fn mass_with_fuel_burnt(
        &self,
        attached: u32,
        burnt_kg: F,
    ) -> Result<MassProperties<F>, MassError> {
        let n = self.data.store_count.min(MAX_STORES);
        let basic = BasicMass {
            mass_kg: self.data.basic_mass.mass_kg - burnt_kg,
            ..self.data.basic_mass
        };
        mass::combine(&basic, &self.data.stores[..n], attached)
    }

    fn steady_downwash(&self, x: &[F; STATE_LEN], c: &Controls<F>, mass: &MassProperties<F>) -> F {
        let shifts = self.shifts(c, F::ZERO);
        self.wing_downwash(x, &shifts, None, mass)
    }

    /// Store drag (attached stores only): `-rho/2 (C_D A) |v_l| v_l` at the store.
    #[inline]
    fn store_loads(
        &self,
        x: &[F; STATE_LEN],
        attached: u32,
        half_rho: F,
        mass: &MassProperties<F>,
    ) -> (Vec3<F>, Vec3<F>) {
        let (v, w) = (self.vel(x), self.rates(x));
        let mut force = [F::ZERO; 3];
        let mut moment = [F::ZERO; 3];
        let n_st = self.data.store_count.min(MAX_STORES);
        for (i, s) in self.data.stores[..n_st].iter().enumerate() {
            if attached & (1u32 << i) == 0 || s.drag_area_m2 <= F::ZERO {
                continue;
            }
            let r = vector::sub(s.position_m, mass.cg_m);
            let vl = vector::add(v, vector::cross(w, r));
            let f = vector::scale(vl, -half_rho * s.drag_area_m2 * vector::norm(vl));
            force = vector::add(force, f);
            moment = vector::add(moment, vector::cross(r, f));
        }
        (force, moment)
    }

    #[inline]
    fn derivative(
        &self,
        x: &[F; STATE_LEN],
        h: &Held<F>,
        mass: &MassProperties<F>,
        attached: u32,
        out: &mut [F; STATE_LEN],
    ) {
        let l = self.loads(x, h);
        let (fs, ms) = if attached != 0 {
            self.store_loads(x, attached, h.half_rho, mass)
        } else {
            ([F::ZERO; 3], [F::ZERO; 3])
        };
        let rotor = [
            self.data.engine.rotor_momentum_kg_m2_s * x[SPOOL],
            F::ZERO,
            F::ZERO,
        ];
        eom::derivative(
            x,
            vector::add(l.force, fs),
            vector::add(l.moment, ms),
            mass,
            rotor,
            h.norm_gain,
            &mut out[..eom::RIGID_LEN],
        );
        let sp = SpoolState {
            spool: x[SPOOL],
            spool_rate_1_s: x[SPOOL + 1],
        };
        let (d0, d1) = self.data.engine.derivative(&sp, h.fuel_delayed_kg_s);
        out[SPOOL] = d0;
        out[SPOOL + 1] = d1;
    }

    /// Advance `state` by `dt_s` with `controls` held. On `Err` the state is untouched.
    /// Never panics. Steps may vary from call to call (the fuel delay line keeps each
    /// step's length).
    pub fn step(
        &self,
        state: &mut AircraftState<F>,
        controls: &Controls<F>,
        dt_s: F,
    ) -> Result<Flags, StepError> {
        if !(dt_s.is_finite() && dt_s > F::ZERO && dt_s <= F::from_f64(MAX_STEP_S)) {
            return Err(StepError::InvalidStepSize);
        }
        let cv = [
            controls.elevator_rad,
            controls.aileron_rad,
            controls.rudder_rad,
            controls.throttle,
        ];
        if !cv.iter().all(|v| v.is_finite()) {
            return Err(StepError::NonFiniteInput);
        }
        let c = self.limit_controls(controls);
        let mut flags = Flags::NONE;
        let eng = &self.data.engine;
        let fuel_now = self.fuel_flow_available(state, c.throttle);
        let (fuel_delayed, f_delay) = state.fuel_delay.lookup(fuel_now, eng.tau0_s, dt_s);
        flags |= f_delay;
        let separation = match self.mode {
            AeroMode::QuasiSteady => None,
            AeroMode::Unsteady => Some(&state.separation),
        };
        let mut h = self.held(
            &state.x,
            &c,
            state.downwash_rad,
            fuel_delayed,
            &state.mass,
            separation,
        );
        h.norm_gain = F::from_f64(QUAT_NORM_GAIN_PER_STEP) / dt_s;
        let mass = &state.mass;
        let attached = state.stores_attached;
        let mut xn = rk4::rk4_step(&state.x, dt_s, |x, out| {
            self.derivative(x, &h, mass, attached, out)
        });
        flags |= self.guard(&mut xn);
        if !xn.iter().all(|v| v.is_finite()) {
            return Err(StepError::NonFiniteInput);
        }
        // From here on nothing fails: update the state in place.
        state.x = xn;
        state.fuel_delay.push_for(fuel_now, dt_s);
        // Separation states: exact exponential update over the step (or x0 when quasi-steady),
        // and the wing lift that sets the downwash of the next step.
        let (v, w) = (self.vel(&state.x), self.rates(&state.x));
        let v_min = F::from_f64(MIN_AIRSPEED_M_S);
        let max_shift = F::from_f64(MAX_TAU2_SHIFT_RAD);
        let (mut lift_area, mut area) = (F::ZERO, F::ZERO);
        let flow = self.strip_flows(&h, v, w);
        for (i, st) in self.strips().iter().enumerate() {
            let (sp, sa, ca) = (flow.speed[i], flow.sin[i], flow.cos[i]);
            let ang = sa.atan2(ca);
            let sec = &st.section;
            let xs = if h.quasi {
                let x0 = sec.x0(ang);
                state.lag_input[i] = x0;
                x0
            } else {
                let rate = strip::wrap_pi(ang - state.section_angle_rad[i]) / dt_s;
                flags.set_if(sp < v_min, Flags::LOW_AIRSPEED);
                let c_over_v = st.chord_m / sp.max(v_min);
                let lead = (sec.tau2 * c_over_v * rate).clamp_to(-max_shift, max_shift);
                let u_end = sec.x0(ang - lead);
                // a = dt / (tau1 c / V), from the strip's constant 1 / (tau1 c).
                let a = dt_s * sp.max(v_min) * self.geom.inv_tau1_chord[i];
                let x = lag::lag_step(state.separation[i], state.lag_input[i], u_end, a)
                    .clamp_to(F::ZERO, F::ONE);
                state.lag_input[i] = u_end;
                x
            };
            state.separation[i] = xs;
            state.section_angle_rad[i] = ang;
            if st.makes_downwash {
                let (cl, _, _) = sec.coefficients(sa, ca, xs);
                lift_area += cl * st.area_m2;
                area += st.area_m2;
            }
        }
        state.downwash_rad = self.downwash_of(lift_area, area);
        self.burn_fuel(state, fuel_now, dt_s);
        state.time_s += dt_s;
        Ok(flags)
    }

    /// Bound the state (never triggers in ordinary flight; see [`STATE_LIMITED`]).
    fn guard(&self, x: &mut [F; STATE_LEN]) -> Flags {
        let mut flags = Flags::NONE;
        let q = [
            x[eom::QUAT],
            x[eom::QUAT + 1],
            x[eom::QUAT + 2],
            x[eom::QUAT + 3],
        ];
        let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
        if !(n2 > F::from_f64(0.81) && n2 < F::from_f64(1.21)) {
            flags |= STATE_LIMITED;
            if n2 > F::from_f64(1e-12) && n2.is_finite() {
                let inv = F::ONE / n2.sqrt();
                for k in 0..4 {
                    x[eom::QUAT + k] = q[k] * inv;
                }
            } else {
                x[eom::QUAT] = F::ONE;
                for k in 1..4 {
                    x[eom::QUAT + k] = F::ZERO;
                }
            }
        }
        let v = self.vel(x);
        let sp = vector::norm(v);
        let vmax = F::from_f64(MAX_SPEED_M_S);
        if sp > vmax {
            flags |= STATE_LIMITED;
            for k in 0..3 {
                x[eom::VEL + k] = v[k] * (vmax / sp);
            }
        }
        let rmax = F::from_f64(MAX_RATE_RAD_S);
        for k in 0..3 {
            let r = x[eom::RATE + k];
            if r.abs() > rmax {
                flags |= STATE_LIMITED;
                x[eom::RATE + k] = r.clamp_to(-rmax, rmax);
            }
        }
        let n = x[SPOOL];
        if !(n >= F::ZERO && n <= F::from_f64(1.2)) {
            flags |= STATE_LIMITED;
            x[SPOOL] = n.clamp_to(F::ZERO, F::from_f64(1.2));
            x[SPOOL + 1] = F::ZERO;
        }
        flags
    }

    /// Release the stores of `mask` (bits of attached stores; others ignored). The cg jumps
    /// to that of the remaining aircraft; its velocity and position are those of the
    /// remaining body's cg (`v += w x dr`, `x_ned += C dr`), so the rigid motion is continuous.
    pub fn release_stores(&self, state: &mut AircraftState<F>, mask: u32) -> Result<(), MassError> {
        let remaining = state.stores_attached & !mask;
        let m = self.mass_with_fuel_burnt(remaining, self.fuel_burnt_kg(state))?;
        let dr = vector::sub(m.cg_m, state.mass.cg_m);
        let w = self.rates(&state.x);
        let v = self.vel(&state.x);
        let dv = vector::cross(w, dr);
        let q = [
            state.x[eom::QUAT],
            state.x[eom::QUAT + 1],
            state.x[eom::QUAT + 2],
            state.x[eom::QUAT + 3],
        ];
        let dp = vector::mat_vec(&eom::dcm(q), dr);
        for k in 0..3 {
            state.x[eom::VEL + k] = v[k] + dv[k];
            state.x[eom::POS + k] += dp[k];
        }
        state.stores_attached = remaining;
        state.mass = m;
        Ok(())
    }

    /// Outputs at `state` with `controls` (one extra force evaluation, for the load factors).
    pub fn outputs(&self, state: &AircraftState<F>, controls: &Controls<F>) -> AircraftOutputs<F> {
        let c = self.limit_controls(controls);
        let (fuel_delayed, _) = state.fuel_delay.delayed(0);
        let separation = match self.mode {
            AeroMode::QuasiSteady => None,
            AeroMode::Unsteady => Some(&state.separation),
        };
        let h = self.held(
            &state.x,
            &c,
            state.downwash_rad,
            fuel_delayed,
            &state.mass,
            separation,
        );
        let l = self.loads(&state.x, &h);
        let (fs, _) = self.store_loads(&state.x, state.stores_attached, h.half_rho, &state.mass);
        let f = vector::add(l.force, fs);
        let mg = state.mass.mass_kg * F::from_f64(eom::GRAVITY_M_S2);
        let v = self.vel(&state.x);
        let (speed, alpha, beta) = eom::air_data(v);
        let q = [
            state.x[eom::QUAT],
            state.x[eom::QUAT + 1],
            state.x[eom::QUAT + 2],
            state.x[eom::QUAT + 3],
        ];
        let (phi, theta, psi) = eom::euler_from_quat(q);
        let (mut sep, mut n) = (F::ZERO, F::ZERO);
        for (i, st) in self.strips().iter().enumerate() {
            if st.makes_downwash {
                sep += state.separation[i];
                n += F::ONE;
            }
        }
        let mut flags = Flags::NONE;
        flags.set_if(l.low_speed, Flags::LOW_AIRSPEED);
        AircraftOutputs {
            time_s: state.time_s,
            airspeed_m_s: speed,
            alpha_rad: alpha,
            beta_rad: beta,
            p_rad_s: state.x[eom::RATE],
            q_rad_s: state.x[eom::RATE + 1],
            r_rad_s: state.x[eom::RATE + 2],
            phi_rad: phi,
            theta_rad: theta,
            psi_rad: psi,
            north_m: state.x[eom::POS],
            east_m: state.x[eom::POS + 1],
            altitude_m: -state.x[eom::POS + 2],
            nz: -f[2] / mg,
            ny: f[1] / mg,
            mach: speed * h.inv_speed_of_sound,
            thrust_n: l.thrust,
            spool: state.x[SPOOL],
            fuel_flow_kg_s: self.fuel_flow_available(state, c.throttle),
            fuel_remaining_kg: self.fuel_remaining_kg(state),
            mass_kg: state.mass.mass_kg,
            wing_separation: if n > F::ZERO { sep / n } else { F::ONE },
            flags,
        }
    }

    /// What acts on the aircraft at `state` with `controls`, split as a flight-test engineer
    /// reconstructs it: the aerodynamic force (body axes, N) and moment about the cg (N m)
    /// without the engine's share, the thrust (N) with its force and moment about the cg, and
    /// the specific force the accelerometers at the cg read, `(F_aero + F_thrust + F_stores) / m`
    /// (m/s^2). Evaluated as the next step's first stage sees it (held separation and downwash).
    pub fn load_breakdown(
        &self,
        state: &AircraftState<F>,
        controls: &Controls<F>,
    ) -> LoadBreakdown<F> {
        let c = self.limit_controls(controls);
        let (fuel_delayed, _) = state.fuel_delay.delayed(0);
        let separation = match self.mode {
            AeroMode::QuasiSteady => None,
            AeroMode::Unsteady => Some(&state.separation),
        };
        let h = self.held(
            &state.x,
            &c,
            state.downwash_rad,
            fuel_delayed,
            &state.mass,
            separation,
        );
        let l = self.loads(&state.x, &h);
        let (fs, ms) = self.store_loads(&state.x, state.stores_attached, h.half_rho, &state.mass);
        let thrust_force = match h.thrust_direction {
            None => [l.thrust, F::ZERO, F::ZERO],
            Some(t) => vector::scale(t, l.thrust),
        };
        let thrust_moment = vector::cross(h.thrust_arm, thrust_force);
        let total = vector::add(l.force, fs);
        let inv_m = F::ONE / state.mass.mass_kg;
        let v = self.vel(&state.x);
        let speed = vector::norm(v);
        LoadBreakdown {
            aero_force_n: vector::sub(vector::add(l.force, fs), thrust_force),
            aero_moment_n_m: vector::sub(vector::add(l.moment, ms), thrust_moment),
            thrust_n: l.thrust,
            thrust_force_n: thrust_force,
            thrust_moment_n_m: thrust_moment,
            specific_force_m_s2: vector::scale(total, inv_m),
            dynamic_pressure_pa: h.half_rho * speed * speed,
        }
    }

    /// Time derivative of the integrated state at equilibrium separation (x = x0) with the
    /// steady downwash and the fuel flow of `controls` undelayed: what trim drives to zero.
    pub fn equilibrium_derivative(
        &self,
        x: &[F; STATE_LEN],
        controls: &Controls<F>,
        mass: &MassProperties<F>,
        attached: u32,
    ) -> [F; STATE_LEN] {
        let c = self.limit_controls(controls);
        let eps = self.steady_downwash(x, &c, mass);
        let h = self.held(
            x,
            &c,
            eps,
            self.data.engine.fuel_flow(c.throttle),
            mass,
            None,
        );
        let mut out = [F::ZERO; STATE_LEN];
        self.derivative(x, &h, mass, attached, &mut out);
        out
    }

    /// Static body-axis force and moment coefficients (quasi-steady, no rates, spool and
    /// thrust excluded) at alpha, beta (rad) for `controls`: `[CX, CY, CZ, Cl, Cm, Cn]` with
    /// S, c (pitch) and b (roll, yaw) of the data set, about the cg of `attached`.
    pub fn static_coefficients(
        &self,
        alpha: F,
        beta: F,
        controls: &Controls<F>,
        attached: u32,
    ) -> [F; 6] {
        let c = self.limit_controls(controls);
        let mass = match self.mass_properties(attached) {
            Ok(m) => m,
            Err(_) => return [F::ZERO; 6],
        };
        let speed = F::from_f64(100.0);
        let mut x = [F::ZERO; STATE_LEN];
        x[eom::QUAT] = F::ONE;
        let v = eom::velocity_from_air_data(speed, alpha, beta);
        x[eom::VEL..eom::VEL + 3].copy_from_slice(&v);
        let eps = self.steady_downwash(&x, &c, &mass);
        // At sea level (the coefficients do not depend on density).
        x[eom::POS + 2] = F::ZERO;
        let h = self.held(&x, &c, eps, F::ZERO, &mass, None);
        let l = self.loads(&x, &h);
        let qs = h.half_rho * speed * speed * self.data.reference_area_m2;
        let (cb, cc) = (self.data.reference_span_m, self.data.reference_chord_m);
        let thrust_force = match h.thrust_direction {
            None => [l.thrust, F::ZERO, F::ZERO],
            Some(t) => vector::scale(t, l.thrust),
        };
        let f = vector::sub(l.force, thrust_force);
        let thrust_moment = vector::cross(
            vector::sub(self.data.engine.thrust_point_m, mass.cg_m),
            thrust_force,
        );
        let m = vector::sub(l.moment, thrust_moment);
        [
            f[0] / qs,
            f[1] / qs,
            f[2] / qs,
            m[0] / (qs * cb),
            m[1] / (qs * cc),
            m[2] / (qs * cb),
        ]
    }
}

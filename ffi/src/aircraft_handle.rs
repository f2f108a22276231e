//! What an opaque `HialphaAircraft*` holds: the core's six-degree-of-freedom aircraft (the
//! generic agile fighter of `hialpha_core::aircraft::data`), its flight state and the pilot's
//! controls held until changed. The handle around it (magic word, owner, lifecycle) is
//! [`crate::handle`].

use crate::aircraft_snapshot;
use crate::handle::Instance;
use crate::status::Error;
use hialpha_core::aircraft::data::generic_fighter;
use hialpha_core::aircraft::{
    Aircraft, AircraftOutputs, AircraftState, Controls, InitialCondition,
};
use hialpha_core::Flags;

/// First word of a live aircraft handle: "HAAC".
const AIRCRAFT_MAGIC: u32 = 0x4841_4143;

/// Control deflections in degrees and the throttle, as the C caller gives them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct DegControls {
    pub elevator_deg: f64,
    pub aileron_deg: f64,
    pub rudder_deg: f64,
    pub throttle: f64,
}

impl DegControls {
    /// In the core's units, converted with `f64::to_radians` as the FMU and `hialpha
    /// simulate` do, so the three fly the same bits. Non-finite values are refused.
    fn to_core(self) -> Result<Controls<f64>, Error> {
        let v = [
            self.elevator_deg,
            self.aileron_deg,
            self.rudder_deg,
            self.throttle,
        ];
        if !v.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFiniteInput);
        }
        Ok(Controls {
            elevator_rad: self.elevator_deg.to_radians(),
            aileron_rad: self.aileron_deg.to_radians(),
            rudder_rad: self.rudder_deg.to_radians(),
            throttle: self.throttle,
        })
    }
}

/// An initial condition in the C caller's units (degrees), before conversion.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DegInitialCondition {
    pub airspeed_m_s: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
    pub rates_deg_s: [f64; 3],
    pub euler_deg: [f64; 3],
    pub position_m: [f64; 3],
    pub stores_attached: u32,
}

/// One aircraft instance. `repr(C)` like the handle around it: fields in declaration order, so
/// the storage size a build reports does not depend on the compiler's choice of field order.
#[repr(C)]
#[derive(Debug)]
pub(crate) struct AircraftInstance {
    /// False until the first successful trim, reset or snapshot restore: before that there is
    /// no flight state.
    ready: bool,
    aircraft: Aircraft<f64>,
    state: AircraftState<f64>,
    /// The controls as commanded (rad; throttle 0..1), held over every step until changed.
    controls: Controls<f64>,
    /// Flags raised by the last step (the output's flags add those of the evaluation).
    step_flags: Flags,
}

impl Instance for AircraftInstance {
    const MAGIC: u32 = AIRCRAFT_MAGIC;
    const SNAPSHOT_SIZE: usize = aircraft_snapshot::LEN;

    fn new(aero_mode: i32) -> Result<Self, Error> {
        let mode = aircraft_snapshot::mode_from_code(aero_mode).ok_or(Error::InvalidModelKind)?;
        let aircraft = Aircraft::new(generic_fighter(), mode).map_err(|_| Error::Internal)?;
        // A placeholder state (never flown: `ready` is false until a trim, reset or restore
        // replaces it). Level flight at 150 m/s, 3000 m with the controls at zero is always a
        // valid initial condition of the built-in data set.
        let ic = InitialCondition {
            airspeed_m_s: 150.0,
            altitude_m: 3000.0,
            ..Default::default()
        };
        let controls = Controls::default();
        let state = aircraft
            .initial_state(&ic, &controls)
            .map_err(|_| Error::Internal)?;
        Ok(AircraftInstance {
            ready: false,
            aircraft,
            state,
            controls,
            step_flags: Flags::NONE,
        })
    }

    fn snapshot(&self, buf: &mut [u8]) -> Result<(), Error> {
        if !self.ready {
            return Err(Error::NotReset);
        }
        aircraft_snapshot::write(
            buf,
            self.aircraft.mode(),
            &self.state,
            &self.controls,
            self.step_flags,
        )
    }

    /// Replaces state, controls and step flags.
    fn restore(&mut self, buf: &[u8]) -> Result<(), Error> {
        let (state, controls, flags) = aircraft_snapshot::read(buf, &self.aircraft)?;
        self.start(state, controls);
        self.step_flags = flags;
        Ok(())
    }
}

impl AircraftInstance {
    /// The aerodynamic mode code (`HIALPHA_AIRCRAFT_AERO_*`).
    pub(crate) fn aero_mode(&self) -> i32 {
        aircraft_snapshot::mode_code(self.aircraft.mode())
    }

    /// Number of store stations of the data set.
    pub(crate) fn store_count(&self) -> u32 {
        self.aircraft.data().store_count as u32
    }

    /// `mask` names stores of this aircraft only.
    fn check_stores(&self, mask: u32) -> Result<(), Error> {
        let n = self.store_count();
        let valid = if n >= 32 { u32::MAX } else { (1u32 << n) - 1 };
        if mask & !valid != 0 {
            return Err(Error::InvalidStores);
        }
        Ok(())
    }

    fn start(&mut self, state: AircraftState<f64>, controls: Controls<f64>) {
        self.state = state;
        self.controls = controls;
        self.step_flags = Flags::NONE;
        self.ready = true;
    }

    /// Steady wings-level flight (flight-path angle 0); the trim controls become the held
    /// controls. On error nothing changes.
    pub(crate) fn trim_level(
        &mut self,
        airspeed_m_s: f64,
        altitude_m: f64,
        heading_deg: f64,
        stores_attached: u32,
    ) -> Result<(), Error> {
        if ![airspeed_m_s, altitude_m, heading_deg]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err(Error::NonFiniteInput);
        }
        self.check_stores(stores_attached)?;
        let t = self
            .aircraft
            .trim_level(
                airspeed_m_s,
                altitude_m,
                heading_deg.to_radians(),
                stores_attached,
            )
            .map_err(|_| Error::TrimFailed)?;
        self.start(t.state, t.controls);
        Ok(())
    }

    /// Steady coordinated level turn at `turn_rate_deg_s` (positive to the right). As
    /// [`Self::trim_level`].
    pub(crate) fn trim_turn(
        &mut self,
        airspeed_m_s: f64,
        altitude_m: f64,
        turn_rate_deg_s: f64,
        stores_attached: u32,
    ) -> Result<(), Error> {
        if ![airspeed_m_s, altitude_m, turn_rate_deg_s]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err(Error::NonFiniteInput);
        }
        self.check_stores(stores_attached)?;
        let t = self
            .aircraft
            .trim_turn(
                airspeed_m_s,
                altitude_m,
                turn_rate_deg_s.to_radians(),
                stores_attached,
            )
            .map_err(|_| Error::TrimFailed)?;
        self.start(t.state, t.controls);
        Ok(())
    }

    /// Start from a given flight condition with `controls` held (engine and separation in
    /// equilibrium for them). On error nothing changes.
    pub(crate) fn reset(
        &mut self,
        ic: &DegInitialCondition,
        controls: DegControls,
    ) -> Result<(), Error> {
        let c = controls.to_core()?;
        let r = |d: f64| d.to_radians();
        let floats = [
            ic.airspeed_m_s,
            ic.alpha_deg,
            ic.beta_deg,
            ic.rates_deg_s[0],
            ic.rates_deg_s[1],
            ic.rates_deg_s[2],
            ic.euler_deg[0],
            ic.euler_deg[1],
            ic.euler_deg[2],
            ic.position_m[0],
            ic.position_m[1],
            ic.position_m[2],
        ];
        if !floats.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFiniteInput);
        }
        self.check_stores(ic.stores_attached)?;
        let core_ic = InitialCondition {
            airspeed_m_s: ic.airspeed_m_s,
            alpha_rad: r(ic.alpha_deg),
            beta_rad: r(ic.beta_deg),
            rates_rad_s: [
                r(ic.rates_deg_s[0]),
                r(ic.rates_deg_s[1]),
                r(ic.rates_deg_s[2]),
            ],
            phi_rad: r(ic.euler_deg[0]),
            theta_rad: r(ic.euler_deg[1]),
            psi_rad: r(ic.euler_deg[2]),
            north_m: ic.position_m[0],
            east_m: ic.position_m[1],
            altitude_m: ic.position_m[2],
            stores_attached: ic.stores_attached,
        };
        let s = self
            .aircraft
            .initial_state(&core_ic, &c)
            .map_err(|_| Error::NonFiniteInput)?;
        self.start(s, c);
        Ok(())
    }

    /// Replace the held controls (they act from the next step). On error nothing changes.
    pub(crate) fn set_controls(&mut self, controls: DegControls) -> Result<(), Error> {
        if !self.ready {
            return Err(Error::NotReset);
        }
        self.controls = controls.to_core()?;
        Ok(())
    }

    /// The held controls as commanded (deg; throttle 0..1), before their limits.
    pub(crate) fn controls(&self) -> Result<DegControls, Error> {
        if !self.ready {
            return Err(Error::NotReset);
        }
        let c = &self.controls;
        Ok(DegControls {
            elevator_deg: c.elevator_rad.to_degrees(),
            aileron_deg: c.aileron_rad.to_degrees(),
            rudder_deg: c.rudder_rad.to_degrees(),
            throttle: c.throttle,
        })
    }

    /// One RK4 step of `dt_s` with the held controls. On error nothing changes.
    #[inline]
    pub(crate) fn step(&mut self, dt_s: f64) -> Result<(), Error> {
        if !self.ready {
            return Err(Error::NotReset);
        }
        self.step_flags = self.aircraft.step(&mut self.state, &self.controls, dt_s)?;
        Ok(())
    }

    /// Drop the stores of `mask` (already released ones are ignored). On error nothing
    /// changes.
    pub(crate) fn release_stores(&mut self, mask: u32) -> Result<(), Error> {
        if !self.ready {
            return Err(Error::NotReset);
        }
        self.check_stores(mask)?;
        let mut s = self.state;
        self.aircraft
            .release_stores(&mut s, mask)
            .map_err(|_| Error::InvalidStores)?;
        self.state = s;
        Ok(())
    }

    /// The core's outputs of the current state, with the held controls after their limits
    /// and the flags of the last step added.
    pub(crate) fn output(&self) -> Result<(AircraftOutputs<f64>, Controls<f64>), Error> {
        if !self.ready {
            return Err(Error::NotReset);
        }
        let mut o = self.aircraft.outputs(&self.state, &self.controls);
        o.flags |= self.step_flags;
        Ok((o, self.aircraft.limit_controls(&self.controls)))
    }
}

// The C caller's compile-time bounds hold for this build's handle.
const _: () = {
    use crate::limits::*;
    assert!(AircraftInstance::HANDLE_SIZE <= HIALPHA_AIRCRAFT_STORAGE_MAX_SIZE);
    assert!(AircraftInstance::HANDLE_ALIGN <= HIALPHA_AIRCRAFT_STORAGE_MAX_ALIGN);
    assert!(aircraft_snapshot::LEN == HIALPHA_AIRCRAFT_SNAPSHOT_SIZE);
};

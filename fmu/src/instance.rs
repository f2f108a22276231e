//! One FMU instance, independent of the FMI version: its mode (the state machine), the
//! variable values, the model parameters and state, and every rule about which call is
//! allowed when. The `fmi2` and `fmi3` modules only translate C arguments into these calls.
//!
//! Errors are returned as [`Failure`]s; the caller (the panic boundary in
//! [`crate::boundary`]) logs them and turns them into a status. A refused call never changes
//! anything: setters validate every value before they store any, and a step works on a copy
//! of the state that is committed only on success.

use crate::fmu_plant::FmuPlant;
use crate::logger::{Category, Logger, Status};
use crate::resource::ResourceLocation;
use crate::variables::{self, Causality, VarType, Variability};

/// Value reference of the independent variable `time` in every plant's table.
const VR_TIME: u32 = 0;

/// Relative tolerance with which a master's `currentCommunicationPoint` must equal the FMU's
/// time: `|t_master - t_fmu| <= COMM_POINT_RTOL * max(1 s, |t_fmu|)`. Masters compute time
/// as `t0 + n h` or by summing steps, and either differs from the FMU's own sum by a few
/// ulps; 1000 ulps of relative error still rejects a genuinely skipped or repeated step.
pub const COMM_POINT_RTOL: f64 = 1000.0 * f64::EPSILON;

/// The mode of an instance (FMI 2.0 names in brackets).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// After instantiate or reset (instantiated).
    Instantiated = 0,
    /// Between enter- and exitInitializationMode (initializationMode).
    Initialization = 1,
    /// Ready for doStep (slaveInitialized / Step Mode).
    Step = 2,
    /// After terminate.
    Terminated = 3,
    /// After a fatal error: only freeInstance is allowed.
    Failed = 4,
}

impl Mode {
    /// Name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "Instantiated",
            Mode::Initialization => "Initialization Mode",
            Mode::Step => "Step Mode",
            Mode::Terminated => "Terminated",
            Mode::Failed => "Failed (after a fatal error)",
        }
    }
    fn from_u8(b: u8) -> Option<Mode> {
        Some(match b {
            0 => Mode::Instantiated,
            1 => Mode::Initialization,
            2 => Mode::Step,
            3 => Mode::Terminated,
            _ => return None,
        })
    }
}

/// FMI version of the API an instance was created through (affects only messages).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

/// A refused call: the status to return and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// fmiError or fmiFatal.
    pub status: Status,
    /// What went wrong, naming the variable or argument.
    pub message: String,
}

/// `Err(Failure { Error, message })`.
pub fn error<T>(message: impl Into<String>) -> Result<T, Failure> {
    Err(Failure {
        status: Status::Error,
        message: message.into(),
    })
}

/// Result of an instance call.
pub type Res<T = ()> = Result<T, Failure>;

/// The values of an instance besides the model's dynamic state (which its plant holds).
#[derive(Debug)]
pub struct Values<P: FmuPlant> {
    /// Mode.
    pub mode: Mode,
    /// Current time (s).
    pub time: f64,
    /// Start time of the experiment (s).
    pub start_time: f64,
    /// Stop time, when defined (s).
    pub stop_time: Option<f64>,
    /// Inputs as last set.
    pub inputs: P::Inputs,
    /// Parameters.
    pub params: P::Params,
    /// Outputs of the last step (or of initialization).
    pub outputs: P::Outputs,
}

/// What an FMU state (`fmi2GetFMUstate`) captures and what serialization writes: all values
/// and, from exitInitializationMode on, the model's dynamic state.
#[derive(Debug)]
pub struct Saved<P: FmuPlant> {
    /// The instance's values.
    pub values: Values<P>,
    /// The model state; `None` before exitInitializationMode.
    pub state: Option<P::State>,
}

// By hand: derives would require the plant type itself to be Copy / PartialEq.
impl<P: FmuPlant> Clone for Values<P> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<P: FmuPlant> Copy for Values<P> {}
impl<P: FmuPlant> PartialEq for Values<P> {
    fn eq(&self, o: &Self) -> bool {
        self.mode == o.mode
            && self.time == o.time
            && self.start_time == o.start_time
            && self.stop_time == o.stop_time
            && self.inputs == o.inputs
            && self.params == o.params
            && self.outputs == o.outputs
    }
}
impl<P: FmuPlant> Clone for Saved<P> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<P: FmuPlant> Copy for Saved<P> {}

impl<P: FmuPlant> Values<P> {
    /// The values right after instantiation: start values everywhere.
    pub fn initial() -> Values<P> {
        Values {
            mode: Mode::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            inputs: P::initial_inputs(),
            params: P::default_params(),
            outputs: P::Outputs::default(),
        }
    }
}

/// Marks a live instance (guards against foreign or freed pointers as far as that is possible).
pub const INSTANCE_MAGIC: u64 = u64::from_le_bytes(*b"hiaInst1");

/// One FMU instance. No global state: everything an instance needs is in here.
#[derive(Debug)]
pub struct Instance<P: FmuPlant> {
    magic: u64,
    /// API version it was created through.
    pub version: Version,
    /// Its logger.
    pub logger: Logger,
    /// The resource location given at instantiation.
    pub resources: ResourceLocation,
    /// Simulation values.
    pub v: Values<P>,
    plant: P,
}

impl<P: FmuPlant> Instance<P> {
    /// A new instance with start values.
    pub fn new(version: Version, logger: Logger, resources: ResourceLocation) -> Res<Instance<P>> {
        let v = Values::initial();
        let plant = P::build(&v.params).map_err(|m| Failure {
            status: Status::Error,
            message: format!("the compiled-in model cannot be built with its defaults: {m}"),
        })?;
        Ok(Instance {
            magic: INSTANCE_MAGIC,
            version,
            logger,
            resources,
            v,
            plant,
        })
    }

    /// The instance behind an opaque pointer; `None` for NULL, a misaligned or a foreign
    /// pointer.
    ///
    /// # Safety
    /// `p` must be NULL or a pointer returned by instantiate and not yet freed.
    pub unsafe fn from_ptr<'a>(p: *mut core::ffi::c_void) -> Option<&'a mut Instance<P>> {
        let p = p as *mut Instance<P>;
        if p.is_null() || !p.is_aligned() {
            return None;
        }
        // SAFETY: the caller guarantees `p` came from `Box::into_raw` of an `Instance`.
        let inst = unsafe { &mut *p };
        (inst.magic == INSTANCE_MAGIC).then_some(inst)
    }

    /// Mark as freed (a later call with the dangling pointer then finds no magic, as long as
    /// the allocator has not reused the memory).
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    /// `Ok` when the current mode is one of `allowed`.
    pub fn require(&self, allowed: &[Mode]) -> Res {
        if allowed.contains(&self.v.mode) {
            return Ok(());
        }
        let hint = match self.v.mode {
            Mode::Instantiated => " (initialize the instance first)",
            Mode::Initialization => " (exit Initialization Mode first)",
            Mode::Terminated => " (reset the instance to start again)",
            _ => "",
        };
        error(format!("not allowed in {}{hint}", self.v.mode.name()))
    }

    /// Record the experiment's start and stop time.
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Res {
        if !start_time.is_finite() {
            return error(format!("startTime = {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return error(format!(
                    "stopTime = {stop} is not finite and >= startTime = {start_time}"
                ));
            }
        }
        self.v.start_time = start_time;
        self.v.time = start_time;
        self.v.stop_time = stop_time;
        Ok(())
    }

    /// Instantiated -> Initialization Mode.
    pub fn enter_initialization(&mut self) -> Res {
        self.require(&[Mode::Instantiated])?;
        self.v.mode = Mode::Initialization;
        self.v.time = self.v.start_time;
        self.logger
            .log(Status::Ok, Category::Events, "entered Initialization Mode");
        Ok(())
    }

    /// Initialization Mode -> Step Mode: the model starts in its steady state at the inputs
    /// set so far.
    pub fn exit_initialization(&mut self) -> Res {
        self.require(&[Mode::Initialization])?;
        let out = self.plant.initialize(&self.v.inputs).map_err(|e| Failure {
            status: Status::Error,
            message: format!("the model refused the initial inputs: {e}"),
        })?;
        self.v.outputs = out;
        self.v.time = self.v.start_time;
        self.v.mode = Mode::Step;
        self.report_flags(0, P::flags(&out));
        self.logger.log_with(Status::Ok, Category::Events, || {
            format!(
                "entered Step Mode at t = {} s with {:?}",
                self.v.time, self.v.params
            )
        });
        Ok(())
    }

    /// Step Mode -> Terminated.
    pub fn terminate(&mut self) -> Res {
        self.require(&[Mode::Step])?;
        self.v.mode = Mode::Terminated;
        self.logger.log(Status::Ok, Category::Events, "terminated");
        Ok(())
    }

    /// Any mode -> Instantiated with start values (as after instantiate).
    pub fn reset(&mut self) -> Res {
        let v = Values::initial();
        self.plant = P::build(&v.params).map_err(|m| Failure {
            status: Status::Error,
            message: m,
        })?;
        self.v = v;
        self.logger
            .log(Status::Ok, Category::Events, "reset to Instantiated");
        Ok(())
    }

    /// Advance from `t_c` (which must be the FMU's time) by `h` > 0, with the inputs held
    /// over the step. On error nothing changes.
    pub fn do_step(&mut self, t_c: f64, h: f64) -> Res {
        self.require(&[Mode::Step])?;
        if !(h.is_finite() && h > 0.0) {
            return error(format!(
                "communicationStepSize = {h} must be finite and > 0"
            ));
        }
        let t = self.v.time;
        let tol = COMM_POINT_RTOL * t.abs().max(1.0);
        if !t_c.is_finite() || (t_c - t).abs() > tol {
            return error(format!(
                "currentCommunicationPoint = {t_c} s, but the FMU is at t = {t} s (tolerance {tol:e} s)"
            ));
        }
        let t_end = t_c + h;
        if let Some(stop) = self.v.stop_time {
            if t_end > stop + COMM_POINT_RTOL * stop.abs().max(1.0) {
                return error(format!(
                    "the step to t = {t_end} s goes beyond stopTime = {stop} s"
                ));
            }
        }
        let out = self.plant.advance(&self.v.inputs, h).map_err(|e| Failure {
            status: Status::Error,
            message: format!("the model refused the step from t = {t_c} s: {e}"),
        })?;
        let before = P::flags(&self.v.outputs);
        self.v.outputs = out;
        self.v.time = t_end;
        self.report_flags(before, P::flags(&out));
        Ok(())
    }

    /// Log when the set of raised flags changes (not every step: a clamped table would
    /// otherwise flood the log).
    fn report_flags(&self, before: u32, now: u32) {
        if before != now {
            self.logger
                .log_with(Status::Warning, Category::Warning, || {
                    format!(
                        "t = {} s: status flags changed from {before:#x} to {now:#x}{}",
                        self.v.time,
                        describe_flags(now)
                    )
                });
        }
    }

    /// Outputs as the getters see them: in Initialization Mode, the steady state at the
    /// current inputs (the initial unknowns); afterwards the last step's.
    fn current_outputs(&self) -> Res<P::Outputs> {
        if self.v.mode == Mode::Initialization {
            self.plant
                .initial_outputs(&self.v.inputs)
                .map_err(|e| Failure {
                    status: Status::Error,
                    message: format!("no initial outputs for these inputs: {e}"),
                })
        } else {
            Ok(self.v.outputs)
        }
    }

    fn check_get(&self) -> Res {
        self.require(&[Mode::Initialization, Mode::Step, Mode::Terminated])
    }

    /// Validate that `r` names a variable of type `ty` that may be set now.
    fn check_set(&self, r: u32, ty: VarType) -> Res<&'static variables::Variable> {
        let var = lookup_typed::<P>(r, ty)?;
        match (var.causality, var.variability, self.v.mode) {
            (Causality::Independent | Causality::Output, _, _) => error(format!(
                "{} (value reference {r}) is {}; it cannot be set",
                var.name,
                if var.causality == Causality::Output {
                    "an output"
                } else {
                    "the independent variable"
                }
            )),
            (_, _, Mode::Terminated) => {
                error(format!("{} cannot be set after terminate", var.name))
            }
            (Causality::Parameter, Variability::Fixed, Mode::Step) => error(format!(
                "{} is a fixed parameter; it can only be set before exitInitializationMode",
                var.name
            )),
            _ => Ok(var),
        }
    }

    /// fmiGetReal / fmiGetFloat64.
    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Res {
        self.check_get()?;
        let o = self.current_outputs()?;
        for (&r, slot) in vrs.iter().zip(out.iter_mut()) {
            lookup_typed::<P>(r, VarType::Real)?;
            *slot = if r == VR_TIME {
                self.v.time
            } else {
                match P::get_real(&self.v.inputs, &self.v.params, &o, r) {
                    Some(x) => x,
                    None => return error(format!("value reference {r} has no Real getter")),
                }
            };
        }
        Ok(())
    }

    /// fmiGetInteger / fmiGetInt32.
    pub fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> Res {
        self.check_get()?;
        let o = self.current_outputs()?;
        for (&r, slot) in vrs.iter().zip(out.iter_mut()) {
            lookup_typed::<P>(r, VarType::Integer)?;
            *slot = match P::get_integer(&self.v.inputs, &self.v.params, &o, r) {
                Some(x) => x,
                None => return error(format!("value reference {r} has no Integer getter")),
            };
        }
        Ok(())
    }

    /// fmiSetReal / fmiSetFloat64: all values are checked before any is stored.
    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Res {
        self.require(&[
            Mode::Instantiated,
            Mode::Initialization,
            Mode::Step,
            Mode::Terminated,
        ])?;
        let mut inputs = self.v.inputs;
        let mut params = self.v.params;
        for (&r, &x) in vrs.iter().zip(vals) {
            let var = self.check_set(r, VarType::Real)?;
            if !x.is_finite() {
                return error(format!(
                    "{} = {x} rejected: values must be finite",
                    var.name
                ));
            }
            P::set_real(&mut inputs, &mut params, r, x).map_err(|m| Failure {
                status: Status::Error,
                message: format!("{} = {x} rejected: {m}", var.name),
            })?;
        }
        self.commit(inputs, params)
    }

    /// fmiSetInteger / fmiSetInt32.
    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Res {
        self.require(&[
            Mode::Instantiated,
            Mode::Initialization,
            Mode::Step,
            Mode::Terminated,
        ])?;
        let mut params = self.v.params;
        for (&r, &x) in vrs.iter().zip(vals) {
            let var = self.check_set(r, VarType::Integer)?;
            P::set_integer(&mut params, r, x).map_err(|m| Failure {
                status: Status::Error,
                message: format!("{} = {x} rejected: {m}", var.name),
            })?;
        }
        self.commit(self.v.inputs, params)
    }

    fn commit(&mut self, inputs: P::Inputs, params: P::Params) -> Res {
        if params != self.v.params {
            self.plant
                .update(&self.v.params, &params)
                .map_err(|m| Failure {
                    status: Status::Error,
                    message: m,
                })?;
        }
        self.v.inputs = inputs;
        self.v.params = params;
        Ok(())
    }

    /// Capture the simulation state (fmiGetFMUstate).
    pub fn snapshot(&self) -> Res<Saved<P>> {
        self.require(&[
            Mode::Instantiated,
            Mode::Initialization,
            Mode::Step,
            Mode::Terminated,
        ])?;
        let has_state = matches!(self.v.mode, Mode::Step | Mode::Terminated);
        Ok(Saved {
            values: self.v,
            state: has_state.then(|| self.plant.dynamic_state()),
        })
    }

    /// Restore a captured state (fmiSetFMUstate). It is validated completely before
    /// anything changes.
    pub fn restore(&mut self, s: &Saved<P>) -> Res {
        self.require(&[
            Mode::Instantiated,
            Mode::Initialization,
            Mode::Step,
            Mode::Terminated,
        ])?;
        let v = &s.values;
        if matches!(v.mode, Mode::Step | Mode::Terminated) != s.state.is_some()
            || v.mode == Mode::Failed
        {
            return error("FMU state is inconsistent (mode and model state disagree)");
        }
        let fail = |m: String| Failure {
            status: Status::Error,
            message: m,
        };
        let mut plant = P::build(&v.params).map_err(fail)?;
        if let Some(st) = &s.state {
            plant.restore_state(st).map_err(fail)?;
        }
        self.plant = plant;
        self.v = *v;
        self.logger.log_with(Status::Ok, Category::Events, || {
            format!("FMU state restored (t = {} s)", v.time)
        });
        Ok(())
    }
}

/// The variable with value reference `r` if it has type `ty`.
pub fn lookup_typed<P: FmuPlant>(r: u32, ty: VarType) -> Res<&'static variables::Variable> {
    match P::VARIABLES.get(r as usize) {
        None => error(format!("unknown value reference {r}")),
        Some(v) if v.ty != ty => error(format!(
            "value reference {r} ({}) is of type {:?}, not {ty:?}",
            v.name, v.ty
        )),
        Some(v) => Ok(v),
    }
}

fn describe_flags(f: u32) -> String {
    const NAMES: [&str; 4] = [
        "table clamped",
        "low airspeed",
        "delay history short",
        "network extrapolated",
    ];
    let names: Vec<&str> = NAMES
        .iter()
        .enumerate()
        .filter(|(i, _)| f & (1 << i) != 0)
        .map(|(_, n)| *n)
        .collect();
    if names.is_empty() {
        String::new()
    } else {
        format!(" ({})", names.join(", "))
    }
}

pub(crate) fn mode_from_u8(b: u8) -> Option<Mode> {
    Mode::from_u8(b)
}

//! The 34 functions of FMI 2.0 Co-Simulation. Each body runs through the panic boundary and
//! delegates to [`Instance`]. Functions for capabilities the modelDescription declares absent
//! (directional derivatives, input interpolation, output derivatives, asynchronous steps)
//! return fmi2Error with a message saying so.
//!
//! Safety contract of every function: the arguments follow the FMI 2.0 standard (component
//! pointers from `fmi2Instantiate`, arrays of the announced length). NULL where the standard
//! forbids it is detected and answered with fmi2Error, never dereferenced.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{c_char, c_void};

use crate::fmi2_types::*;

use crate::boundary::{call, guard};
use crate::cargs::{no_variables_of_type, opt_str, out, slice, slice_mut};
use crate::instance::{error, Mode, Version};

type Instance = crate::instance::Instance<crate::Selected>;
type Snapshot = crate::snapshot::Snapshot<crate::Selected>;
use crate::fmu_plant::FmuPlant;
use crate::logger::{Category, Logger, Sink, Status};
use crate::resource::{self, ResourceLocation};
use crate::snapshot;

/// This build's token.
const TOKEN: &str = <crate::Selected as FmuPlant>::TOKEN;

fn st(s: Status) -> fmi2Status {
    s as fmi2Status
}

macro_rules! check_signatures {
    ($($f:ident : $t:ident),* $(,)?) => { $(const _: $t = Some($f);)* };
}

// Every exported function has exactly the type of its typedef in fmi2FunctionTypes.h.
check_signatures!(
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
    fmi2GetVersion: fmi2GetVersionTYPE,
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
    fmi2Instantiate: fmi2InstantiateTYPE,
    fmi2FreeInstance: fmi2FreeInstanceTYPE,
    fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    fmi2Terminate: fmi2TerminateTYPE,
    fmi2Reset: fmi2ResetTYPE,
    fmi2GetReal: fmi2GetRealTYPE,
    fmi2GetInteger: fmi2GetIntegerTYPE,
    fmi2GetBoolean: fmi2GetBooleanTYPE,
    fmi2GetString: fmi2GetStringTYPE,
    fmi2SetReal: fmi2SetRealTYPE,
    fmi2SetInteger: fmi2SetIntegerTYPE,
    fmi2SetBoolean: fmi2SetBooleanTYPE,
    fmi2SetString: fmi2SetStringTYPE,
    fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    fmi2DoStep: fmi2DoStepTYPE,
    fmi2CancelStep: fmi2CancelStepTYPE,
    fmi2GetStatus: fmi2GetStatusTYPE,
    fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    fmi2GetStringStatus: fmi2GetStringStatusTYPE,
);

/// All modes in which the FMU state may be read or written.
const LIVE: [Mode; 4] = [
    Mode::Instantiated,
    Mode::Initialization,
    Mode::Step,
    Mode::Terminated,
];

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: FMI contract (see module docs).
    st(unsafe {
        call(c, "fmi2SetDebugLogging", |i| {
            let ptrs = slice(categories, nCategories, "categories")?;
            let mut names = Vec::with_capacity(ptrs.len());
            for (k, &p) in ptrs.iter().enumerate() {
                match opt_str(p, "category")? {
                    Some(s) => names.push(s),
                    None => return error(format!("categories[{k}] is NULL")),
                }
            }
            i.logger
                .set_debug_logging(loggingOn != 0, &names)
                .map_err(|m| crate::instance::Failure {
                    status: Status::Error,
                    message: m,
                })
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    guard(std::ptr::null_mut(), || {
        // SAFETY: FMI contract; `functions` is checked for NULL before it is read.
        let (sink, name) = unsafe {
            let sink = match functions.as_ref() {
                Some(f) => Sink::Fmi2 {
                    logger: f.logger,
                    env: f.componentEnvironment,
                },
                None => Sink::None,
            };
            (sink, opt_str(instanceName, "instanceName"))
        };
        let name = match name {
            Ok(Some(n)) => n,
            _ => {
                Logger::new(sink, "", true).log(
                    Status::Error,
                    Category::Error,
                    "fmi2Instantiate: instanceName is NULL or not UTF-8",
                );
                return std::ptr::null_mut();
            }
        };
        let logger = Logger::new(sink, name, loggingOn != 0);
        let fail = |m: String| {
            logger.log(
                Status::Error,
                Category::Error,
                &format!("fmi2Instantiate: {m}"),
            );
            std::ptr::null_mut()
        };
        if functions.is_null() {
            return fail("functions is NULL".into());
        }
        if fmuType != fmi2Type_fmi2CoSimulation {
            return fail(
                "this FMU implements Co-Simulation only (fmuType must be fmi2CoSimulation)".into(),
            );
        }
        // SAFETY: FMI contract.
        let guid = unsafe { opt_str(fmuGUID, "fmuGUID") };
        match guid {
            Ok(Some(g)) if g == TOKEN => {}
            Ok(Some(g)) => {
                return fail(format!(
                    "fmuGUID {g} does not match this binary's {TOKEN}: the modelDescription.xml belongs to another build"
                ))
            }
            _ => return fail("fmuGUID is NULL or not UTF-8".into()),
        }
        // SAFETY: FMI contract.
        let res = match unsafe { opt_str(fmuResourceLocation, "fmuResourceLocation") } {
            Ok(uri) => resource::from_fmi2_uri(uri).unwrap_or_else(|m| {
                logger.log(
                    Status::Warning,
                    Category::Warning,
                    &format!("fmi2Instantiate: {m}; ignored"),
                );
                ResourceLocation::Remote(uri.unwrap_or_default().to_owned())
            }),
            Err(_) => ResourceLocation::Absent,
        };
        match Instance::new(Version::Fmi2, logger, res) {
            Ok(inst) => {
                inst.logger.log_with(Status::Ok, Category::Events, || {
                    format!("instantiated (resources: {:?})", inst.resources)
                });
                Box::into_raw(Box::new(inst)) as fmi2Component
            }
            Err(f) => {
                // `logger` moved into Instance::new's failed call; report with a fresh one.
                Logger::new(sink, name, true).log(Status::Error, Category::Error, &f.message);
                std::ptr::null_mut()
            }
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: FMI contract: `c` is NULL or from fmi2Instantiate and not used afterwards.
    guard((), || unsafe { free_instance(c) })
}

/// Free an instance (shared with FMI 3.0).
///
/// # Safety
/// `c` is NULL or a live instance pointer, not used afterwards.
pub unsafe fn free_instance(c: *mut c_void) {
    // SAFETY: caller's guarantee.
    if let Some(inst) = unsafe { Instance::from_ptr(c) } {
        inst.invalidate();
        // SAFETY: `c` came from Box::into_raw(Box<Instance>).
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    // The tolerance is ignored: the model's state update is exact (no internal solver).
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2SetupExperiment", |i| {
            i.require(&[Mode::Instantiated])?;
            i.setup_experiment(startTime, (stopTimeDefined != 0).then_some(stopTime))
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2EnterInitializationMode", |i| {
            i.enter_initialization()
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe { call(c, "fmi2ExitInitializationMode", |i| i.exit_initialization()) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe { call(c, "fmi2Terminate", |i| i.terminate()) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe { call(c, "fmi2Reset", |i| i.reset()) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetReal", |i| {
            let vrs = slice(vr, nvr, "vr")?;
            i.get_real(vrs, slice_mut(value, nvr, "value")?)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetInteger", |i| {
            let vrs = slice(vr, nvr, "vr")?;
            i.get_integer(vrs, slice_mut(value, nvr, "value")?)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetBoolean", |i| {
            i.require(&[Mode::Initialization, Mode::Step, Mode::Terminated])?;
            slice_mut(value, nvr, "value")?;
            no_variables_of_type(slice(vr, nvr, "vr")?, "Boolean")
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetString", |i| {
            i.require(&[Mode::Initialization, Mode::Step, Mode::Terminated])?;
            slice_mut(value, nvr, "value")?;
            no_variables_of_type(slice(vr, nvr, "vr")?, "String")
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2SetReal", |i| {
            let vrs = slice(vr, nvr, "vr")?;
            i.set_real(vrs, slice(value, nvr, "value")?)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2SetInteger", |i| {
            let vrs = slice(vr, nvr, "vr")?;
            i.set_integer(vrs, slice(value, nvr, "value")?)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2SetBoolean", |_| {
            slice(value, nvr, "value")?;
            no_variables_of_type(slice(vr, nvr, "vr")?, "Boolean")
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2SetString", |_| {
            slice(value, nvr, "value")?;
            no_variables_of_type(slice(vr, nvr, "vr")?, "String")
        })
    })
}

/// Store `values` in `*slot`: a new snapshot when `*slot` is NULL, else overwrite ours.
///
/// # Safety
/// `*slot` is NULL or a live snapshot of this FMU.
pub unsafe fn store_snapshot(
    slot: &mut *mut c_void,
    values: crate::instance::Saved<crate::Selected>,
) -> crate::instance::Res {
    if slot.is_null() {
        *slot = Snapshot::boxed(values);
        return Ok(());
    }
    // SAFETY: caller's guarantee.
    match unsafe { Snapshot::from_ptr(*slot) } {
        Some(s) => {
            s.values = values;
            Ok(())
        }
        None => error("the FMU state passed in is not one this FMU created"),
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetFMUstate", |i| {
            let slot = out(FMUstate, "FMUstate")?;
            let v = i.snapshot()?;
            store_snapshot(slot, v)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2SetFMUstate", |i| {
            i.require(&LIVE)?;
            match Snapshot::from_ptr(FMUstate) {
                Some(s) => {
                    let v = s.values;
                    i.restore(&v)
                }
                None => error("FMUstate is NULL or not an FMU state of this FMU"),
            }
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2FreeFMUstate", |_| {
            let slot = out(FMUstate, "FMUstate")?;
            if slot.is_null() {
                return Ok(());
            }
            if !Snapshot::free(*slot) {
                return error("*FMUstate is not an FMU state of this FMU");
            }
            *slot = std::ptr::null_mut();
            Ok(())
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2SerializedFMUstateSize", |_| {
            let size = out(size, "size")?;
            let s = Snapshot::from_ptr(FMUstate).ok_or_else(|| not_ours("FMUstate"))?;
            *size = snapshot::serialized_len(&s.values);
            Ok(())
        })
    })
}

fn not_ours(what: &str) -> crate::instance::Failure {
    crate::instance::Failure {
        status: Status::Error,
        message: format!("{what} is NULL or not an FMU state of this FMU"),
    }
}

/// Write the serialized `values` into `buf` (zero-padded); error when it does not fit.
pub fn write_serialized(
    values: &crate::instance::Saved<crate::Selected>,
    buf: &mut [u8],
) -> crate::instance::Res {
    let bytes = snapshot::serialize(values);
    if buf.len() < bytes.len() {
        return error(format!(
            "size = {} is less than the {} bytes the state needs",
            buf.len(),
            bytes.len()
        ));
    }
    buf[..bytes.len()].copy_from_slice(&bytes);
    buf[bytes.len()..].fill(0);
    Ok(())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2SerializeFMUstate", |_| {
            let s = Snapshot::from_ptr(FMUstate).ok_or_else(|| not_ours("FMUstate"))?;
            let buf = slice_mut(serializedState as *mut u8, size, "serializedState")?;
            write_serialized(&s.values, buf)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2DeSerializeFMUstate", |_| {
            let slot = out(FMUstate, "FMUstate")?;
            let bytes = slice(serializedState as *const u8, size, "serializedState")?;
            let v = snapshot::deserialize(bytes).map_err(|m| crate::instance::Failure {
                status: Status::Error,
                message: m,
            })?;
            store_snapshot(slot, v)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetDirectionalDerivative", |_| {
            error("not supported: the modelDescription declares providesDirectionalDerivative=\"false\"")
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2SetRealInputDerivatives", |_| {
            error("not supported: inputs are held over a step (canInterpolateInputs=\"false\")")
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetRealOutputDerivatives", |_| {
            error("not supported: maxOutputDerivativeOrder=\"0\"")
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2DoStep", |i| {
            i.do_step(currentCommunicationPoint, communicationStepSize)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2CancelStep", |_| {
            error("not supported: fmi2DoStep never returns fmi2Pending (canRunAsynchronuously=\"false\")")
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetStatus", |_| {
            error("not supported: fmi2DoStep never returns fmi2Pending, so there is no status to query")
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetRealStatus", |i| {
            let value = out(value, "value")?;
            if s != fmi2StatusKind_fmi2LastSuccessfulTime {
                return error(format!(
                    "status kind {s} is not a Real status (only fmi2LastSuccessfulTime is)"
                ));
            }
            i.require(&[Mode::Step, Mode::Terminated])?;
            *value = i.v.time;
            Ok(())
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetIntegerStatus", |_| {
            error(format!(
                "status kind {s}: FMI 2.0 defines no Integer status"
            ))
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetBooleanStatus", |i| {
            let value = out(value, "value")?;
            if s != fmi2StatusKind_fmi2Terminated {
                return error(format!(
                    "status kind {s} is not a Boolean status (only fmi2Terminated is)"
                ));
            }
            i.require(&[Mode::Step, Mode::Terminated])?;
            // The FMU never asks the master to end the simulation.
            *value = 0;
            Ok(())
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(c, "fmi2GetStringStatus", |_| {
            error(format!("status kind {s}: fmi2PendingStatus needs an asynchronous doStep, which this FMU does not have"))
        })
    })
}

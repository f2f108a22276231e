//! FMI 3.0 Co-Simulation from the same instance code as FMI 2.0. All 75 functions of
//! fmi3Functions.h are exported; Float64 and Int32 access, the state machine and FMU states
//! work as in FMI 2.0; getters and setters of the other types accept only an empty list (the
//! FMU has no such variables); Model Exchange, Scheduled Execution, Event Mode, clocks,
//! configuration mode and derivatives return fmi3Error with a message saying why.
//!
//! Safety contract of every function: arguments as the FMI 3.0 standard says. NULL where the
//! standard forbids it is detected and answered with fmi3Error, never dereferenced.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::c_char;

use fmi_sys::fmi3::*;

use crate::boundary::{call, guard};
use crate::cargs::{no_variables_of_type, opt_str, out, slice, slice_mut};
use crate::fmi2::{free_instance, store_snapshot, write_serialized};
use crate::instance::{error, Failure, Mode, Res, Version};

type Instance = crate::instance::Instance<crate::Selected>;
type Snapshot = crate::snapshot::Snapshot<crate::Selected>;
use crate::fmu_plant::FmuPlant;
use crate::logger::{Category, Logger, Sink, Status};
use crate::resource;
use crate::snapshot;

/// This build's token.
const TOKEN: &str = <crate::Selected as FmuPlant>::TOKEN;

fn st(s: Status) -> fmi3Status {
    s as fmi3Status
}

const GET_MODES: [Mode; 3] = [Mode::Initialization, Mode::Step, Mode::Terminated];

fn same_len(nvr: usize, n_values: usize) -> Res {
    if nvr != n_values {
        return error(format!(
            "nValues = {n_values} but nValueReferences = {nvr} (every variable of this FMU is a scalar)"
        ));
    }
    Ok(())
}

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: FMI contract (see module docs).
    st(unsafe {
        call(instance, "fmi3SetDebugLogging", |i| {
            let ptrs = slice(categories, nCategories, "categories")?;
            let mut names = Vec::with_capacity(ptrs.len());
            for (k, &p) in ptrs.iter().enumerate() {
                match opt_str(p, "category")? {
                    Some(s) => names.push(s),
                    None => return error(format!("categories[{k}] is NULL")),
                }
            }
            i.logger
                .set_debug_logging(loggingOn, &names)
                .map_err(|m| Failure {
                    status: Status::Error,
                    message: m,
                })
        })
    })
}

fn refuse_instantiate(
    env: fmi3InstanceEnvironment,
    log: fmi3LogMessageCallback,
    name: fmi3String,
    why: &str,
) -> fmi3Instance {
    // SAFETY: FMI contract: name is NULL or a C string.
    let n = unsafe { opt_str(name, "instanceName") }
        .ok()
        .flatten()
        .unwrap_or("");
    Logger::new(Sink::Fmi3 { log, env }, n, true).log(Status::Error, Category::Error, why);
    std::ptr::null_mut()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    guard(std::ptr::null_mut(), || {
        refuse_instantiate(
            instanceEnvironment,
            logMessage,
            instanceName,
            "fmi3InstantiateModelExchange: this FMU implements Co-Simulation only",
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    guard(std::ptr::null_mut(), || {
        refuse_instantiate(
            instanceEnvironment,
            logMessage,
            instanceName,
            "fmi3InstantiateScheduledExecution: this FMU implements Co-Simulation only",
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    guard(std::ptr::null_mut(), || {
        let sink = Sink::Fmi3 {
            log: logMessage,
            env: instanceEnvironment,
        };
        // SAFETY: FMI contract.
        let name = match unsafe { opt_str(instanceName, "instanceName") } {
            Ok(Some(n)) => n,
            _ => {
                return refuse_instantiate(
                    instanceEnvironment,
                    logMessage,
                    std::ptr::null(),
                    "fmi3InstantiateCoSimulation: instanceName is NULL or not UTF-8",
                )
            }
        };
        let logger = Logger::new(sink, name, loggingOn);
        let fail = |m: &str| {
            logger.log(
                Status::Error,
                Category::Error,
                &format!("fmi3InstantiateCoSimulation: {m}"),
            );
            std::ptr::null_mut()
        };
        // SAFETY: FMI contract.
        match unsafe { opt_str(instantiationToken, "instantiationToken") } {
            Ok(Some(t)) if t == TOKEN => {}
            Ok(Some(t)) => {
                return fail(&format!(
                    "instantiationToken {t} does not match this binary's {TOKEN}: the modelDescription.xml belongs to another build"
                ))
            }
            _ => return fail("instantiationToken is NULL or not UTF-8"),
        }
        if eventModeUsed {
            return fail(
                "eventModeUsed = true, but this FMU has no Event Mode (hasEventMode=\"false\")",
            );
        }
        if nRequiredIntermediateVariables > 0 {
            logger.log(
                Status::Warning,
                Category::Warning,
                "fmi3InstantiateCoSimulation: intermediate variables requested, but this FMU never calls intermediateUpdate (providesIntermediateUpdate=\"false\")",
            );
        }
        // SAFETY: FMI contract.
        let res = match unsafe { opt_str(resourcePath, "resourcePath") } {
            Ok(p) => resource::from_fmi3_path(p),
            Err(_) => return fail("resourcePath is not UTF-8"),
        };
        match Instance::new(Version::Fmi3, logger, res) {
            Ok(inst) => {
                inst.logger.log_with(Status::Ok, Category::Events, || {
                    format!("instantiated (resources: {:?})", inst.resources)
                });
                Box::into_raw(Box::new(inst)) as fmi3Instance
            }
            Err(f) => {
                Logger::new(sink, name, true).log(Status::Error, Category::Error, &f.message);
                std::ptr::null_mut()
            }
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: FMI contract.
    guard((), || unsafe { free_instance(instance) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    // The tolerance is ignored: the model's state update is exact (no internal solver).
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3EnterInitializationMode", |i| {
            i.require(&[Mode::Instantiated])?;
            i.setup_experiment(startTime, stopTimeDefined.then_some(stopTime))?;
            i.enter_initialization()
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3ExitInitializationMode", |i| {
            i.exit_initialization()
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe { call(instance, "fmi3Terminate", |i| i.terminate()) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe { call(instance, "fmi3Reset", |i| i.reset()) })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3GetFloat64", |i| {
            same_len(nValueReferences, nValues)?;
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            i.get_real(vrs, slice_mut(values, nValues, "values")?)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3SetFloat64", |i| {
            same_len(nValueReferences, nValues)?;
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            i.set_real(vrs, slice(values, nValues, "values")?)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3GetInt32", |i| {
            same_len(nValueReferences, nValues)?;
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            i.get_integer(vrs, slice_mut(values, nValues, "values")?)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3SetInt32", |i| {
            same_len(nValueReferences, nValues)?;
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            i.set_integer(vrs, slice(values, nValues, "values")?)
        })
    })
}

/// Getters of types without variables: valid only for an empty list.
macro_rules! absent_getter {
    ($($name:ident : $t:ty = $tn:literal),* $(,)?) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *mut $t,
            nValues: usize,
        ) -> fmi3Status {
            // SAFETY: FMI contract.
            st(unsafe {
                call(instance, stringify!($name), |i| {
                    i.require(&GET_MODES)?;
                    slice_mut(values, nValues, "values")?;
                    no_variables_of_type(slice(valueReferences, nValueReferences, "valueReferences")?, $tn)
                })
            })
        }
    )*};
}

/// Setters of types without variables: valid only for an empty list.
macro_rules! absent_setter {
    ($($name:ident : $t:ty = $tn:literal),* $(,)?) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *const $t,
            nValues: usize,
        ) -> fmi3Status {
            // SAFETY: FMI contract.
            st(unsafe {
                call(instance, stringify!($name), |_| {
                    slice(values, nValues, "values")?;
                    no_variables_of_type(slice(valueReferences, nValueReferences, "valueReferences")?, $tn)
                })
            })
        }
    )*};
}

absent_getter!(
    fmi3GetFloat32: fmi3Float32 = "Float32",
    fmi3GetInt8: fmi3Int8 = "Int8",
    fmi3GetUInt8: fmi3UInt8 = "UInt8",
    fmi3GetInt16: fmi3Int16 = "Int16",
    fmi3GetUInt16: fmi3UInt16 = "UInt16",
    fmi3GetUInt32: fmi3UInt32 = "UInt32",
    fmi3GetInt64: fmi3Int64 = "Int64",
    fmi3GetUInt64: fmi3UInt64 = "UInt64",
    fmi3GetBoolean: fmi3Boolean = "Boolean",
    fmi3GetString: fmi3String = "String",
);

absent_setter!(
    fmi3SetFloat32: fmi3Float32 = "Float32",
    fmi3SetInt8: fmi3Int8 = "Int8",
    fmi3SetUInt8: fmi3UInt8 = "UInt8",
    fmi3SetInt16: fmi3Int16 = "Int16",
    fmi3SetUInt16: fmi3UInt16 = "UInt16",
    fmi3SetUInt32: fmi3UInt32 = "UInt32",
    fmi3SetInt64: fmi3Int64 = "Int64",
    fmi3SetUInt64: fmi3UInt64 = "UInt64",
    fmi3SetBoolean: fmi3Boolean = "Boolean",
    fmi3SetString: fmi3String = "String",
);

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    _values: *mut fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3GetBinary", |i| {
            i.require(&GET_MODES)?;
            no_variables_of_type(
                slice(valueReferences, nValueReferences, "valueReferences")?,
                "Binary",
            )
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    _values: *const fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3SetBinary", |_| {
            no_variables_of_type(
                slice(valueReferences, nValueReferences, "valueReferences")?,
                "Binary",
            )
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3GetClock", |_| {
            no_variables_of_type(
                slice(valueReferences, nValueReferences, "valueReferences")?,
                "Clock",
            )
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3SetClock", |_| {
            no_variables_of_type(
                slice(valueReferences, nValueReferences, "valueReferences")?,
                "Clock",
            )
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3GetFMUState", |i| {
            let slot = out(FMUState, "FMUState")?;
            let v = i.snapshot()?;
            store_snapshot(slot, v)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3SetFMUState", |i| {
            match Snapshot::from_ptr(FMUState) {
                Some(s) => {
                    let v = s.values;
                    i.restore(&v)
                }
                None => error("FMUState is NULL or not an FMU state of this FMU"),
            }
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3FreeFMUState", |_| {
            let slot = out(FMUState, "FMUState")?;
            if slot.is_null() {
                return Ok(());
            }
            if !Snapshot::free(*slot) {
                return error("*FMUState is not an FMU state of this FMU");
            }
            *slot = std::ptr::null_mut();
            Ok(())
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3SerializedFMUStateSize", |_| {
            let size = out(size, "size")?;
            match Snapshot::from_ptr(FMUState) {
                Some(s) => {
                    *size = snapshot::serialized_len(&s.values);
                    Ok(())
                }
                None => error("FMUState is NULL or not an FMU state of this FMU"),
            }
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(
            instance,
            "fmi3SerializeFMUState",
            |_| match Snapshot::from_ptr(FMUState) {
                Some(s) => write_serialized(
                    &s.values,
                    slice_mut(serializedState, size, "serializedState")?,
                ),
                None => error("FMUState is NULL or not an FMU state of this FMU"),
            },
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3DeserializeFMUState", |_| {
            let slot = out(FMUState, "FMUState")?;
            let bytes = slice(serializedState, size, "serializedState")?;
            let v = snapshot::deserialize(bytes).map_err(|m| Failure {
                status: Status::Error,
                message: m,
            })?;
            store_snapshot(slot, v)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: FMI contract.
    st(unsafe {
        call(instance, "fmi3DoStep", |i| {
            let ev = out(eventHandlingNeeded, "eventHandlingNeeded")?;
            let term = out(terminateSimulation, "terminateSimulation")?;
            let early = out(earlyReturn, "earlyReturn")?;
            let last = out(lastSuccessfulTime, "lastSuccessfulTime")?;
            *ev = false;
            *term = false;
            *early = false;
            let r = i.do_step(currentCommunicationPoint, communicationStepSize);
            *last = i.v.time;
            r
        })
    })
}

/// Functions of capabilities this FMU declares absent.
macro_rules! unsupported {
    ($($name:ident ( $($arg:ident : $t:ty),* ) => $why:literal;)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, $($arg: $t),*) -> fmi3Status {
            // SAFETY: FMI contract.
            st(unsafe { call(instance, stringify!($name), |_| error(concat!("not supported: ", $why))) })
        }
    )*};
}

unsupported! {
    fmi3EnterEventMode() => "this FMU has no Event Mode (hasEventMode=\"false\")";
    fmi3GetNumberOfVariableDependencies(_vr: fmi3ValueReference, _n: *mut usize)
        => "dependencies are in modelDescription.xml (providesPerElementDependencies=\"false\")";
    fmi3GetVariableDependencies(_dependent: fmi3ValueReference, _ei: *mut usize, _ind: *mut fmi3ValueReference,
        _eii: *mut usize, _kinds: *mut fmi3DependencyKind, _n: usize)
        => "dependencies are in modelDescription.xml (providesPerElementDependencies=\"false\")";
    fmi3GetDirectionalDerivative(_u: *const fmi3ValueReference, _nu: usize, _k: *const fmi3ValueReference,
        _nk: usize, _seed: *const fmi3Float64, _ns: usize, _sens: *mut fmi3Float64, _nsens: usize)
        => "providesDirectionalDerivatives=\"false\"";
    fmi3GetAdjointDerivative(_u: *const fmi3ValueReference, _nu: usize, _k: *const fmi3ValueReference,
        _nk: usize, _seed: *const fmi3Float64, _ns: usize, _sens: *mut fmi3Float64, _nsens: usize)
        => "providesAdjointDerivatives=\"false\"";
    fmi3EnterConfigurationMode() => "this FMU has no structural parameters";
    fmi3ExitConfigurationMode() => "this FMU has no structural parameters";
    fmi3GetIntervalDecimal(_vr: *const fmi3ValueReference, _n: usize, _i: *mut fmi3Float64,
        _q: *mut fmi3IntervalQualifier) => "this FMU has no clocks";
    fmi3GetIntervalFraction(_vr: *const fmi3ValueReference, _n: usize, _c: *mut fmi3UInt64,
        _r: *mut fmi3UInt64, _q: *mut fmi3IntervalQualifier) => "this FMU has no clocks";
    fmi3GetShiftDecimal(_vr: *const fmi3ValueReference, _n: usize, _s: *mut fmi3Float64) => "this FMU has no clocks";
    fmi3GetShiftFraction(_vr: *const fmi3ValueReference, _n: usize, _c: *mut fmi3UInt64, _r: *mut fmi3UInt64)
        => "this FMU has no clocks";
    fmi3SetIntervalDecimal(_vr: *const fmi3ValueReference, _n: usize, _i: *const fmi3Float64) => "this FMU has no clocks";
    fmi3SetIntervalFraction(_vr: *const fmi3ValueReference, _n: usize, _c: *const fmi3UInt64, _r: *const fmi3UInt64)
        => "this FMU has no clocks";
    fmi3SetShiftDecimal(_vr: *const fmi3ValueReference, _n: usize, _s: *const fmi3Float64) => "this FMU has no clocks";
    fmi3SetShiftFraction(_vr: *const fmi3ValueReference, _n: usize, _c: *const fmi3UInt64, _r: *const fmi3UInt64)
        => "this FMU has no clocks";
    fmi3EvaluateDiscreteStates() => "this FMU has no Event Mode (hasEventMode=\"false\")";
    fmi3UpdateDiscreteStates(_a: *mut fmi3Boolean, _b: *mut fmi3Boolean, _c: *mut fmi3Boolean, _d: *mut fmi3Boolean,
        _e: *mut fmi3Boolean, _t: *mut fmi3Float64) => "this FMU has no Event Mode (hasEventMode=\"false\")";
    fmi3EnterContinuousTimeMode() => "Model Exchange is not implemented (Co-Simulation only)";
    fmi3CompletedIntegratorStep(_no: fmi3Boolean, _ev: *mut fmi3Boolean, _term: *mut fmi3Boolean)
        => "Model Exchange is not implemented (Co-Simulation only)";
    fmi3SetTime(_t: fmi3Float64) => "Model Exchange is not implemented (Co-Simulation only)";
    fmi3SetContinuousStates(_x: *const fmi3Float64, _n: usize) => "Model Exchange is not implemented (Co-Simulation only)";
    fmi3GetContinuousStateDerivatives(_d: *mut fmi3Float64, _n: usize)
        => "Model Exchange is not implemented (Co-Simulation only)";
    fmi3GetEventIndicators(_e: *mut fmi3Float64, _n: usize) => "Model Exchange is not implemented (Co-Simulation only)";
    fmi3GetContinuousStates(_x: *mut fmi3Float64, _n: usize) => "Model Exchange is not implemented (Co-Simulation only)";
    fmi3GetNominalsOfContinuousStates(_x: *mut fmi3Float64, _n: usize)
        => "Model Exchange is not implemented (Co-Simulation only)";
    fmi3GetNumberOfEventIndicators(_n: *mut usize) => "Model Exchange is not implemented (Co-Simulation only)";
    fmi3GetNumberOfContinuousStates(_n: *mut usize) => "Model Exchange is not implemented (Co-Simulation only)";
    fmi3EnterStepMode() => "Step Mode is entered by fmi3ExitInitializationMode (no Event Mode)";
    fmi3GetOutputDerivatives(_vr: *const fmi3ValueReference, _n: usize, _o: *const fmi3Int32, _v: *mut fmi3Float64,
        _nv: usize) => "maxOutputDerivativeOrder=\"0\"";
    fmi3ActivateModelPartition(_clock: fmi3ValueReference, _t: fmi3Float64)
        => "Scheduled Execution is not implemented (Co-Simulation only)";
}

// Every exported function has exactly the type of its typedef in fmi3FunctionTypes.h.
const _: fmi3GetVersionTYPE = Some(fmi3GetVersion);
const _: fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
const _: fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
const _: fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
const _: fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
const _: fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
const _: fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
const _: fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
const _: fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
const _: fmi3TerminateTYPE = Some(fmi3Terminate);
const _: fmi3ResetTYPE = Some(fmi3Reset);
const _: fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
const _: fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
const _: fmi3GetInt8TYPE = Some(fmi3GetInt8);
const _: fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
const _: fmi3GetInt16TYPE = Some(fmi3GetInt16);
const _: fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
const _: fmi3GetInt32TYPE = Some(fmi3GetInt32);
const _: fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
const _: fmi3GetInt64TYPE = Some(fmi3GetInt64);
const _: fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
const _: fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
const _: fmi3GetStringTYPE = Some(fmi3GetString);
const _: fmi3GetBinaryTYPE = Some(fmi3GetBinary);
const _: fmi3GetClockTYPE = Some(fmi3GetClock);
const _: fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
const _: fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
const _: fmi3SetInt8TYPE = Some(fmi3SetInt8);
const _: fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
const _: fmi3SetInt16TYPE = Some(fmi3SetInt16);
const _: fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
const _: fmi3SetInt32TYPE = Some(fmi3SetInt32);
const _: fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
const _: fmi3SetInt64TYPE = Some(fmi3SetInt64);
const _: fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
const _: fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
const _: fmi3SetStringTYPE = Some(fmi3SetString);
const _: fmi3SetBinaryTYPE = Some(fmi3SetBinary);
const _: fmi3SetClockTYPE = Some(fmi3SetClock);
const _: fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
const _: fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
const _: fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
const _: fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
const _: fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
const _: fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
const _: fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
const _: fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
const _: fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
const _: fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
const _: fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
const _: fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
const _: fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
const _: fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
const _: fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
const _: fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
const _: fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
const _: fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
const _: fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
const _: fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
const _: fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
const _: fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
const _: fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
const _: fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
const _: fmi3SetTimeTYPE = Some(fmi3SetTime);
const _: fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
const _: fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
const _: fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
const _: fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
const _: fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
const _: fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
const _: fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
const _: fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
const _: fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
const _: fmi3DoStepTYPE = Some(fmi3DoStep);
const _: fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);

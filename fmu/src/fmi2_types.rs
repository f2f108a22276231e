//! The types of the FMI 2.0 headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`) that the
//! co-simulation functions use, written out here instead of taken from fmi-sys: fmi-sys's FMI 2
//! module links an importer-side C logger and exports its `callback_log`, which would put a
//! symbol that is not the standard's into the FMU's export table. The function-pointer types
//! (`*TYPE`) let `fmi2.rs` check each exported function's signature against the header.
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use std::ffi::{c_char, c_int, c_uint, c_void};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;

pub type fmi2Status = c_uint;
pub const fmi2Status_fmi2OK: fmi2Status = 0;
pub const fmi2Status_fmi2Warning: fmi2Status = 1;
pub const fmi2Status_fmi2Discard: fmi2Status = 2;
pub const fmi2Status_fmi2Error: fmi2Status = 3;
pub const fmi2Status_fmi2Fatal: fmi2Status = 4;
pub const fmi2Status_fmi2Pending: fmi2Status = 5;

pub type fmi2Type = c_uint;
pub const fmi2Type_fmi2ModelExchange: fmi2Type = 0;
pub const fmi2Type_fmi2CoSimulation: fmi2Type = 1;

pub type fmi2StatusKind = c_uint;
pub const fmi2StatusKind_fmi2DoStepStatus: fmi2StatusKind = 0;
pub const fmi2StatusKind_fmi2PendingStatus: fmi2StatusKind = 1;
pub const fmi2StatusKind_fmi2LastSuccessfulTime: fmi2StatusKind = 2;
pub const fmi2StatusKind_fmi2Terminated: fmi2StatusKind = 3;

pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

#[repr(C)]
#[derive(Debug, Copy, Clone)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// `pub type NAME = Option<unsafe extern "C" fn(ARGS) -> RET>;` for each function type.
macro_rules! fn_types {
    ($($name:ident = ($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        $(pub type $name = Option<unsafe extern "C" fn($($arg),*) $(-> $ret)?>;)*
    };
}

type C = fmi2Component;
type S = fmi2Status;
type Vr = *const fmi2ValueReference;

fn_types! {
    fmi2GetTypesPlatformTYPE = () -> *const c_char;
    fmi2GetVersionTYPE = () -> *const c_char;
    fmi2SetDebugLoggingTYPE = (C, fmi2Boolean, usize, *const fmi2String) -> S;
    fmi2InstantiateTYPE = (fmi2String, fmi2Type, fmi2String, fmi2String,
        *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> fmi2Component;
    fmi2FreeInstanceTYPE = (C);
    fmi2SetupExperimentTYPE = (C, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> S;
    fmi2EnterInitializationModeTYPE = (C) -> S;
    fmi2ExitInitializationModeTYPE = (C) -> S;
    fmi2TerminateTYPE = (C) -> S;
    fmi2ResetTYPE = (C) -> S;
    fmi2GetRealTYPE = (C, Vr, usize, *mut fmi2Real) -> S;
    fmi2GetIntegerTYPE = (C, Vr, usize, *mut fmi2Integer) -> S;
    fmi2GetBooleanTYPE = (C, Vr, usize, *mut fmi2Boolean) -> S;
    fmi2GetStringTYPE = (C, Vr, usize, *mut fmi2String) -> S;
    fmi2SetRealTYPE = (C, Vr, usize, *const fmi2Real) -> S;
    fmi2SetIntegerTYPE = (C, Vr, usize, *const fmi2Integer) -> S;
    fmi2SetBooleanTYPE = (C, Vr, usize, *const fmi2Boolean) -> S;
    fmi2SetStringTYPE = (C, Vr, usize, *const fmi2String) -> S;
    fmi2GetFMUstateTYPE = (C, *mut fmi2FMUstate) -> S;
    fmi2SetFMUstateTYPE = (C, fmi2FMUstate) -> S;
    fmi2FreeFMUstateTYPE = (C, *mut fmi2FMUstate) -> S;
    fmi2SerializedFMUstateSizeTYPE = (C, fmi2FMUstate, *mut usize) -> S;
    fmi2SerializeFMUstateTYPE = (C, fmi2FMUstate, *mut fmi2Byte, usize) -> S;
    fmi2DeSerializeFMUstateTYPE = (C, *const fmi2Byte, usize, *mut fmi2FMUstate) -> S;
    fmi2GetDirectionalDerivativeTYPE = (C, Vr, usize, Vr, usize, *const fmi2Real, *mut fmi2Real) -> S;
    fmi2SetRealInputDerivativesTYPE = (C, Vr, usize, *const fmi2Integer, *const fmi2Real) -> S;
    fmi2GetRealOutputDerivativesTYPE = (C, Vr, usize, *const fmi2Integer, *mut fmi2Real) -> S;
    fmi2DoStepTYPE = (C, fmi2Real, fmi2Real, fmi2Boolean) -> S;
    fmi2CancelStepTYPE = (C) -> S;
    fmi2GetStatusTYPE = (C, fmi2StatusKind, *mut fmi2Status) -> S;
    fmi2GetRealStatusTYPE = (C, fmi2StatusKind, *mut fmi2Real) -> S;
    fmi2GetIntegerStatusTYPE = (C, fmi2StatusKind, *mut fmi2Integer) -> S;
    fmi2GetBooleanStatusTYPE = (C, fmi2StatusKind, *mut fmi2Boolean) -> S;
    fmi2GetStringStatusTYPE = (C, fmi2StatusKind, *mut fmi2String) -> S;
}

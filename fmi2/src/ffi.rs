//! The C types of the FMI 2.0 API (fmi2TypesPlatform.h, fmi2FunctionTypes.h).
//!
//! Enumerations that arrive *from* the importer (fmi2Type, fmi2StatusKind) are
//! taken as plain `c_int` in the exported functions and decoded here, so an
//! out-of-range value is an error, never undefined behaviour.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::os::raw::{c_char, c_int, c_uint, c_void};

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

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

/// fmi2Status, returned by every function.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi2Status {
    fmi2OK = 0,
    fmi2Warning = 1,
    fmi2Discard = 2,
    fmi2Error = 3,
    fmi2Fatal = 4,
    fmi2Pending = 5,
}

/// fmi2Type (argument of fmi2Instantiate).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum fmi2Type {
    fmi2ModelExchange = 0,
    fmi2CoSimulation = 1,
}

impl fmi2Type {
    pub fn from_c(v: c_int) -> Option<Self> {
        match v {
            0 => Some(fmi2Type::fmi2ModelExchange),
            1 => Some(fmi2Type::fmi2CoSimulation),
            _ => None,
        }
    }
}

/// fmi2StatusKind (argument of the fmi2Get*Status functions).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum fmi2StatusKind {
    fmi2DoStepStatus = 0,
    fmi2PendingStatus = 1,
    fmi2LastSuccessfulTime = 2,
    fmi2Terminated = 3,
}

impl fmi2StatusKind {
    pub fn from_c(v: c_int) -> Option<Self> {
        match v {
            0 => Some(fmi2StatusKind::fmi2DoStepStatus),
            1 => Some(fmi2StatusKind::fmi2PendingStatus),
            2 => Some(fmi2StatusKind::fmi2LastSuccessfulTime),
            3 => Some(fmi2StatusKind::fmi2Terminated),
            _ => None,
        }
    }
}

/// The importer's logger: `logger(env, instanceName, status, category, message, ...)`,
/// `message` a printf format. The layer always passes `"%s"` and the text as
/// its only variadic argument.
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
pub type fmi2StepFinished = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status);

/// fmi2CallbackFunctions. Function pointers may be NULL, hence `Option`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<fmi2CallbackLogger>,
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    pub stepFinished: Option<fmi2StepFinished>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// `fmi2GetTypesPlatform()`.
pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
/// `fmi2GetVersion()`.
pub const VERSION: &std::ffi::CStr = c"2.0";

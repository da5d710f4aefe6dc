//! The C types of the FMI 2.0 API (fmi2TypesPlatform.h, fmi2FunctionTypes.h).
//!
//! Enumerations that arrive *from* the importer (fmi2Type, fmi2StatusKind) are
//! taken as plain `c_int` in the exported functions and decoded here, so an
//! out-of-range value is an error, never undefined behaviour.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::os::raw::{c_char, c_int, c_uint, c_void};

/// An instance, as `fmi2Instantiate` returns it (the layer's `Instance` behind it).
pub type fmi2Component = *mut c_void;
/// The importer's pointer handed back to its logger.
pub type fmi2ComponentEnvironment = *mut c_void;
/// An FMU state, as `fmi2GetFMUstate` returns it.
pub type fmi2FMUstate = *mut c_void;
/// A value reference.
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type fmi2Real = f64;
/// `fmi2Integer`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean`: [`fmi2True`] or [`fmi2False`] (any non-zero value is read as true).
pub type fmi2Boolean = c_int;
/// `fmi2Char`.
pub type fmi2Char = c_char;
/// `fmi2String`: a NUL-terminated UTF-8 string.
pub type fmi2String = *const fmi2Char;
/// `fmi2Byte`, of serialized FMU states.
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False`.
pub const fmi2False: fmi2Boolean = 0;

/// fmi2Status, returned by every function.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi2Status {
    /// All well.
    fmi2OK = 0,
    /// Done, with something to look at in the log.
    fmi2Warning = 1,
    /// The step (or call) was not completed; the instance may go on from an earlier state.
    fmi2Discard = 2,
    /// The call failed; the instance is in the Error state.
    fmi2Error = 3,
    /// Every instance of the FMU is unusable.
    fmi2Fatal = 4,
    /// An asynchronous step is running (never returned by this layer).
    fmi2Pending = 5,
}

/// Declares a C enumeration that arrives from the importer as a plain `c_int`, and its
/// `from_c` (the value of the importer's `c_int`, `None` if out of range).
macro_rules! c_enum {
    ($(#[$meta:meta])* pub enum $name:ident { $($(#[$vmeta:meta])* $v:ident = $n:literal,)* }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name {
            $($(#[$vmeta])* $v = $n,)*
        }

        impl $name {
            /// The value of an importer's `c_int`, `None` if out of range.
            pub fn from_c(v: c_int) -> Option<Self> {
                match v {
                    $($n => Some($name::$v),)*
                    _ => None,
                }
            }
        }
    };
}

c_enum! {
    /// fmi2Type (argument of fmi2Instantiate).
    pub enum fmi2Type {
        /// Model exchange (refused by this layer).
        fmi2ModelExchange = 0,
        /// Co-simulation.
        fmi2CoSimulation = 1,
    }
}

c_enum! {
    /// fmi2StatusKind (argument of the fmi2Get*Status functions).
    pub enum fmi2StatusKind {
        /// The status of an asynchronous `fmi2DoStep` (`fmi2GetStatus`).
        fmi2DoStepStatus = 0,
        /// The text of a pending step (`fmi2GetStringStatus`).
        fmi2PendingStatus = 1,
        /// The last communication point reached without discard (`fmi2GetRealStatus`).
        fmi2LastSuccessfulTime = 2,
        /// Whether the FMU wants the simulation ended (`fmi2GetBooleanStatus`).
        fmi2Terminated = 3,
    }
}

/// The importer's logger: `logger(env, instanceName, status, category, message, ...)`,
/// `message` a printf format. The layer always passes `"%s"` and the text as
/// its only variadic argument.
pub type fmi2CallbackLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
/// The importer's `calloc` (unused: the layer declares `canNotUseMemoryManagementFunctions`).
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
/// The importer's `free` (unused, as `allocateMemory`).
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
/// Called at the end of an asynchronous step (unused: no asynchronous steps).
pub type fmi2StepFinished = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status);

/// fmi2CallbackFunctions. Function pointers may be NULL, hence `Option`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// The logger (required by the layer: `fmi2Instantiate` refuses NULL).
    pub logger: Option<fmi2CallbackLogger>,
    /// See [`fmi2CallbackAllocateMemory`].
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    /// See [`fmi2CallbackFreeMemory`].
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    /// See [`fmi2StepFinished`].
    pub stepFinished: Option<fmi2StepFinished>,
    /// Passed back as the logger's first argument.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

impl fmi2CallbackFunctions {
    /// An importer's callbacks with a logger only: `logger` is called with `env` as its
    /// componentEnvironment; no memory functions (the layer uses none) and no stepFinished
    /// (no asynchronous steps).
    pub fn with_logger(logger: fmi2CallbackLogger, env: fmi2ComponentEnvironment) -> Self {
        fmi2CallbackFunctions {
            logger: Some(logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: env,
        }
    }
}

/// `fmi2GetTypesPlatform()`.
pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
/// `fmi2GetVersion()`.
pub const VERSION: &std::ffi::CStr = c"2.0";

/// fmi2EventInfo: what `fmi2NewDiscreteStates` tells the importer.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct fmi2EventInfo {
    /// Another event iteration is needed.
    pub newDiscreteStatesNeeded: fmi2Boolean,
    /// The FMU asks to end the simulation.
    pub terminateSimulation: fmi2Boolean,
    /// The nominals of the continuous states changed.
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    /// The continuous states changed (the solver must re-read them).
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    /// `nextEventTime` holds the next time event.
    pub nextEventTimeDefined: fmi2Boolean,
    /// The next time event, if `nextEventTimeDefined`.
    pub nextEventTime: fmi2Real,
}

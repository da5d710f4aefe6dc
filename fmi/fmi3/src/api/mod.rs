//! The FMI 3.0 functions, written once, generic over the model. The
//! [`export_fmi3!`](crate::export_fmi3) macro exports each as a thin `extern "C"` wrapper;
//! these functions are the whole behaviour.
//!
//! # Safety
//! Every function here is `unsafe`: its pointer arguments must satisfy the FMI 3.0 standard
//! (NULL where the layer checks for it is handled, anything else must be valid for the
//! documented length).
//!
//! By role: `lifecycle` (instantiation, logging switch, initialization, terminate, reset),
//! `access` (the getters and setters of every FMI 3.0 type) and `step` (fmi3DoStep and the
//! functions the FMU does not support).
#![allow(clippy::missing_safety_doc, clippy::too_many_arguments)] // the contract is the module doc

mod access;
mod lifecycle;
mod step;

pub use access::{
    get_boolean, get_float64, get_int32, get_int64, get_string, no_such_type, set_boolean, set_float64, set_int32,
    set_int64, set_string,
};
pub(crate) use lifecycle::{check_identity, instantiate_with};
pub use lifecycle::{
    enter_initialization_mode, exit_initialization_mode, free_instance, get_version, instantiate_co_simulation,
    instantiate_other, reset, set_debug_logging, terminate,
};
pub use step::{do_step, unsupported};

/// A communication point is "the last one" if it differs from it by at most this times
/// (1 + |t|) (as in the fmi2 layer).
pub const COMMUNICATION_POINT_RTOL: f64 = fmi2::api::COMMUNICATION_POINT_RTOL;

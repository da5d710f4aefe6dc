//! The FMI 2.0 functions, written once, generic over the model. The
//! [`export_fmi2!`](crate::export_fmi2) macro exports each as a thin
//! `extern "C"` wrapper; these functions are the whole behaviour.
//!
//! # Safety
//! Every function here is `unsafe`: its pointer arguments must satisfy the FMI
//! 2.0 standard (NULL where the layer checks for it is handled, anything else
//! must be valid for the documented length).
//!
//! By role: `lifecycle` (instantiation, logging switch, experiment setup, initialization,
//! terminate, reset), `access` (the getters and setters of every FMI 2.0 type) and `step`
//! (fmi2DoStep, fmi2CancelStep, the status queries and the functions behind false capability
//! flags).

#![allow(clippy::missing_safety_doc)] // the contract is the module doc

mod access;
mod lifecycle;
mod step;

pub use access::*;
pub use lifecycle::*;
pub use step::*;

pub use crate::instance::COMMUNICATION_POINT_RTOL;

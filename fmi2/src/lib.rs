//! The shared FMI 2.0 co-simulation layer.
//!
//! An FMU crate implements [`Model`] for its model type and expands
//! [`export_fmi2!`] once; the layer supplies every `fmi2*` function: the
//! state machine of the standard ([`state`]), argument checks and set
//! permissions ([`access`]), logging through the importer's callback
//! ([`logging`]), FMU state get/set/serialize ([`snapshot`]) and panic
//! containment ([`instance`]). All state lives in the instance.
pub mod access;
pub mod api;
mod export;
pub mod ffi;
pub mod instance;
pub mod logging;
pub mod model;
pub mod snapshot;
pub mod state;
pub mod testing;

pub use export::EXPORTED_FUNCTIONS;
pub use logging::{
    LOG_ALL, LOG_CALLS, LOG_EVENTS, LOG_STATUS_DISCARD, LOG_STATUS_ERROR, LOG_STATUS_FATAL, LOG_STATUS_PENDING,
    LOG_STATUS_WARNING, REQUIRED_CATEGORIES,
};
pub use model::*;

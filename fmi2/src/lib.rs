//! The shared FMI 2.0 co-simulation layer (work in progress).
pub mod model;
pub use model::*;

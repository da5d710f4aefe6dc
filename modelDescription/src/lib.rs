//! The typed description of each FMU and its `modelDescription.xml` writer.
mod types;
pub use types::*;
pub mod tables;

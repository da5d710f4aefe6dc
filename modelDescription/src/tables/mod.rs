//! The variable table of each FMU of the project, one module per FMU.
pub mod dahlquist;

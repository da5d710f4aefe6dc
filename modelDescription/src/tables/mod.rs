//! The variable table of each FMU of the project, one module per FMU.
pub mod controller;
pub mod dahlquist;
pub mod plant;
pub mod single_rov;

/// Every FMU's description (the tables' unit tests validate each one).
pub fn all() -> Vec<crate::ModelDescription> {
    vec![dahlquist::description(), plant::description(), controller::lmpc(), controller::mpc(), single_rov::plant(), single_rov::controller()]
}

//! RDMV plant physics (Section 2 of the paper): TROV + MRT + HROV, with the disturbances of
//! Section 4. Plain Rust, no FFI. See `fmu-plant/MODEL.md` for every equation and reading.

pub mod hrov;
pub mod kinematics;
pub mod nominal;
pub mod params;
pub mod soil;
pub mod trov;

pub use params::{Integrator, Param, PlantParams, PLANT_PARAMS};

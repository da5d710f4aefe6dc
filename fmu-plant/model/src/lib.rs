//! RDMV plant physics (Section 2 of the paper): TROV + MRT + HROV, with the disturbances of
//! Section 4. Plain Rust, no FFI. See `fmu-plant/MODEL.md` for every equation and reading.

pub mod disturbance;
pub mod hrov;
pub mod kinematics;
pub mod nominal;
pub mod outputs;
pub mod params;
pub mod plant;
pub mod single_rov;
pub mod soil;
pub mod trov;

pub use disturbance::Case;
pub use outputs::{OutputVar, Outputs, OUTPUTS};
pub use params::{Integrator, Param, PlantParams, PLANT_PARAMS};
pub use plant::{default_trim, Initial, Plant, PlantError, NX};

//! `rdmv_plant.fmu`'s shared library: the 34 `fmi2*` functions for `fmu_plant::PlantFmu`.
//!
//! A crate of its own so that the FMU crate `fmu-plant` exports nothing and links into build-fmu
//! and into tests beside other FMU crates (two sets of these unmangled symbols in one binary
//! do not link).
fmi2::export_fmi2!(fmu_plant::PlantFmu);

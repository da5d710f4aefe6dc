//! `rdmv_plant.fmu`'s FMI 3.0 shared library: the `fmi3*` functions for `fmu_plant::PlantFmu`,
//! beside the FMI 2.0 one (`../cdylib`): each library exports one version's symbols.
fmi3::export_fmi3!(fmu_plant::PlantFmu);

//! `rdmv_single_rov_lmpc.fmu`'s FMI 3.0 shared library: the `fmi3*` functions for
//! `rdmv_single_rov_lmpc::SingleRovLmpcFmu`, beside the FMI 2.0 one (`../cdylib`).
fmi3::export_fmi3!(rdmv_single_rov_lmpc::SingleRovLmpcFmu);

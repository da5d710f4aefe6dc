//! `rdmv_single_rov_lmpc.fmu`'s shared library: the 34 `fmi2*` functions for `rdmv_single_rov_lmpc::SingleRovLmpcFmu`.
//!
//! A crate of its own so that the FMU crate `rdmv-single-rov-lmpc` exports nothing and links into build-fmu
//! and into tests beside other FMU crates (two sets of these unmangled symbols in one binary
//! do not link).
fmi2::export_fmi2!(rdmv_single_rov_lmpc::SingleRovLmpcFmu);

//! `dahlquist.fmu`'s FMI 3.0 shared library: the 75 `fmi3*` functions for `dahlquist::Dahlquist`.
//!
//! Beside the FMI 2.0 one (`../cdylib`): each library exports one version's symbols.
fmi3::export_fmi3!(dahlquist::Dahlquist);

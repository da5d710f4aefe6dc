//! `rdmv_lmpc.fmu`'s FMI 3.0 shared library: the controller, Lmpc variant, through the `fmi3*`
//! functions, beside the FMI 2.0 one (`../lmpc`): the same variant and description, one
//! version's symbols per library.
fmu_controller::controller_spec!(Lmpc, rdmv_control::Variant::Lmpc, fmu_controller::description::lmpc);
/// This FMU's model (the FMI 2.0 library's).
pub type Fmu = fmu_controller::ControllerFmu<Lmpc>;
fmi3::export_fmi3!(Fmu);

//! `rdmv_mpc.fmu`'s FMI 3.0 shared library: the controller, Mpc variant, through the `fmi3*`
//! functions, beside the FMI 2.0 one (`../mpc`): the same variant and description, one
//! version's symbols per library.
fmu_controller::controller_spec!(Mpc, rdmv_control::Variant::Mpc, fmu_controller::description::mpc);
/// This FMU's model (the FMI 2.0 library's).
pub type Fmu = fmu_controller::ControllerFmu<Mpc>;
fmi3::export_fmi3!(Fmu);

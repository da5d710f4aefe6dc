//! The FMUs build-fmu packs: one line each.
use model_description::{tables, ModelDescription};

/// One FMU: the cargo package of its cdylib, the library's file stem
/// (`lib<stem>.so`), its description and the documents shipped with it.
pub struct Fmu {
    pub package: &'static str,
    pub lib: &'static str,
    pub description: fn() -> ModelDescription,
    /// Repository-relative paths copied into `documentation/`.
    pub docs: &'static [&'static str],
}

/// Every FMU of the project. Adding one is one line, e.g.
/// `Fmu { package: "fmu-plant", lib: "rdmv_plant", description: tables::plant::description, docs: &["fmu-plant/MODEL.md"] },`
pub const FMUS: &[Fmu] = &[
    Fmu { package: "dahlquist-cdylib", lib: "dahlquist_cdylib", description: tables::dahlquist::description, docs: &[] },
    Fmu { package: "fmu-plant-cdylib", lib: "fmu_plant_cdylib", description: tables::plant::description, docs: &["fmu-plant/MODEL.md"] },
    Fmu { package: "rdmv-lmpc", lib: "rdmv_lmpc", description: tables::controller::lmpc, docs: &["fmu-controller/CONTROLLER.md"] },
    Fmu { package: "rdmv-mpc", lib: "rdmv_mpc", description: tables::controller::mpc, docs: &["fmu-controller/CONTROLLER.md"] },
    Fmu { package: "rdmv-single-rov-cdylib", lib: "rdmv_single_rov_cdylib", description: tables::single_rov::plant, docs: &["fmu-plant/MODEL.md"] },
    Fmu { package: "rdmv-single-rov-lmpc-cdylib", lib: "rdmv_single_rov_lmpc_cdylib", description: tables::single_rov::controller, docs: &["fmu-controller/CONTROLLER.md"] },
];

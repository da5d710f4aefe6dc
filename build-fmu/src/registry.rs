//! The FMUs build-fmu packs: one line each, the one list of them.
use model_description::ModelDescription;

/// One FMU: its modelIdentifier, the cargo package of its shared library (the one-line cdylib
/// crate over its FMU crate) and the library's file stem (`lib<stem>.so`), the FMU crate's
/// description function, and the documents shipped with it.
pub struct Fmu {
    pub id: &'static str,
    pub package: &'static str,
    pub lib: &'static str,
    pub description: fn() -> ModelDescription,
    /// Repository-relative paths copied into `documentation/`.
    pub docs: &'static [&'static str],
}

/// Every FMU of the workspace. Adding one is one line here (and the FMU crate in
/// build-fmu's dependencies), e.g.
/// `Fmu { id: "dahlquist", package: "dahlquist-cdylib", lib: "dahlquist_cdylib", description: dahlquist::description::description, docs: &[] },`
#[rustfmt::skip]
pub const FMUS: &[Fmu] = &[
    Fmu { id: "dahlquist", package: "dahlquist-cdylib", lib: "dahlquist_cdylib", description: dahlquist::description::description, docs: &[] },
    Fmu { id: "rdmv_plant", package: "fmu-plant-cdylib", lib: "fmu_plant_cdylib", description: fmu_plant::description::description, docs: &["fmu-plant/MODEL.md"] },
    Fmu { id: "rdmv_lmpc", package: "rdmv-lmpc", lib: "rdmv_lmpc", description: fmu_controller::description::lmpc, docs: &["fmu-controller/CONTROLLER.md"] },
    Fmu { id: "rdmv_mpc", package: "rdmv-mpc", lib: "rdmv_mpc", description: fmu_controller::description::mpc, docs: &["fmu-controller/CONTROLLER.md"] },
    Fmu { id: "rdmv_single_rov", package: "rdmv-single-rov-cdylib", lib: "rdmv_single_rov_cdylib", description: rdmv_single_rov::description::description, docs: &["fmu-plant/MODEL.md"] },
    Fmu { id: "rdmv_single_rov_lmpc", package: "rdmv-single-rov-lmpc-cdylib", lib: "rdmv_single_rov_lmpc_cdylib", description: rdmv_single_rov_lmpc::description::description, docs: &["fmu-controller/CONTROLLER.md"] },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fmu_is_listed_once_with_its_own_description() {
        for (i, f) in FMUS.iter().enumerate() {
            let md = (f.description)();
            assert_eq!(md.model_identifier, f.id, "the registry's id is the description's modelIdentifier");
            assert_eq!(md.validate(), Ok(()), "{}", f.id);
            roxmltree::Document::parse(&md.to_xml()).unwrap_or_else(|e| panic!("{}: {e}", f.id));
            assert_eq!(f.lib, f.package.replace('-', "_"), "{}: the library is named after its package", f.id);
            for g in &FMUS[..i] {
                assert!(g.id != f.id && g.package != f.package, "{} listed twice", f.id);
            }
        }
    }
}

//! The variable table of each FMU of the project, one module per FMU.
pub mod controller;
pub mod dahlquist;
pub mod plant;
pub mod single_rov;

/// A [`crate::Builder`] with the project's identity: author and version, generation tool and
/// GUID namespace (the GUIDs of the project's FMUs are those they had before the identity
/// became settable).
pub(crate) fn builder(model_name: &'static str, model_identifier: &'static str, description: &'static str) -> crate::Builder {
    let mut b = crate::Builder::new(model_name, model_identifier, description);
    b.author("rdmv-fmu")
        .version(env!("CARGO_PKG_VERSION"))
        .generation_tool(concat!("rdmv-fmu model-description ", env!("CARGO_PKG_VERSION")))
        .guid_namespace("urn:rdmv-fmu:modelDescription");
    b
}

/// Every FMU's description (the tables' unit tests validate each one).
pub fn all() -> Vec<crate::ModelDescription> {
    vec![dahlquist::description(), plant::description(), controller::lmpc(), controller::mpc(), single_rov::plant(), single_rov::controller()]
}

/// Appends documented parameter rows (the physics and control crates' tables: name, symbol,
/// unit, default, source) as fixed Real parameters named `<prefix><name>`; `what` starts
/// each description. Unit "1" or "-" means dimensionless (no unit).
pub(crate) fn parameter_rows<'a>(
    b: &mut crate::Builder,
    rows: impl IntoIterator<Item = &'a rdmv_plant::Param>,
    prefix: &str,
    what: &str,
) {
    for p in rows {
        let unit = if p.unit == "1" || p.unit == "-" { "" } else { p.unit };
        b.parameter_real(
            &format!("{prefix}{}", p.name),
            p.default,
            unit,
            &format!("{what}{} [{}; {}]", p.description, p.symbol, p.source),
            crate::Variability::Fixed,
        );
    }
}

//! What every rdmv FMU's variable table shares, so that the FMU crates depend on this and the
//! generic layer, not on each other: the project's identity ([`builder`]: author, version,
//! generation tool, the GUID namespace the GUIDs have always been derived in) and the
//! documented parameter rows of rdmv-model's tables as typed FMI parameters
//! ([`parameter_rows`]: a row's [`Domain`] gives its type and `min`/`max`), the parts the
//! controllers' tables share ([`controller_outputs`], [`finish_controller`]) and the glue's
//! lookup of its value references in its table ([`value_references`]).
#![warn(missing_docs)]
use model_description::{Builder, ModelDescription, Variability};
use rdmv_model::{Domain, Param, PLANT_PARAMS};
use std::borrow::Borrow;
use std::sync::OnceLock;

/// A [`Builder`] with the project's identity, for every rdmv FMU's table: author and version,
/// generation tool and GUID namespace (the one the GUIDs have always been derived in).
pub fn builder(model_name: &'static str, model_identifier: &'static str, description: &'static str) -> Builder {
    let mut b = Builder::new(model_name, model_identifier, description);
    b.author("rdmv-fmu")
        .version(env!("CARGO_PKG_VERSION"))
        .generator(concat!("rdmv-fmu model-description ", env!("CARGO_PKG_VERSION")), "urn:rdmv-fmu:modelDescription");
    b
}

/// Appends documented parameter rows (the physics and control crates' tables: name, symbol,
/// unit, default, domain, source) as fixed parameters named `<prefix><name>`, typed by their
/// domain: a Real with its `min`/`max`, an Integer with its range, a Boolean (a row's
/// description reads "1: ..." as true). `what` starts each description. Unit "1" or "-" means
/// dimensionless (no unit).
pub fn parameter_rows<'a>(b: &mut Builder, rows: impl IntoIterator<Item = &'a Param>, prefix: &str, what: &str) {
    for p in rows {
        let unit = if p.unit == "1" || p.unit == "-" { "" } else { p.unit };
        let name = format!("{prefix}{}", p.name);
        let description = format!("{what}{} [{}; {}]", p.description, p.symbol, p.source);
        match p.domain {
            Domain::Real { .. } => {
                let vr = b.parameter_real(&name, p.default, unit, &description, Variability::Fixed);
                let (lo, hi) = p.domain.bounds();
                b.bounds(vr, lo, hi);
            }
            Domain::Integer { min, max } => {
                let vr = b.parameter_integer(&name, p.default as i32, &description, Variability::Fixed);
                b.range_integer(vr, min, max);
            }
            Domain::Boolean => {
                b.parameter_boolean(&name, p.default != 0.0, &description, Variability::Fixed);
            }
        }
    }
}

/// A controller's outputs, in the order its glue writes them: the plant inputs it drives
/// (name, unit, description), then its Real diagnostics (name, unit, description), then its
/// Integer diagnostics (name, description).
pub fn controller_outputs(
    b: &mut Builder,
    drives: &[(&str, &'static str, &str)],
    reals: &[(&str, &'static str, &str)],
    integers: &[(&str, &str)],
) {
    for (name, unit, desc) in drives.iter().chain(reals) {
        b.output_real(name, unit, desc);
    }
    for (name, desc) in integers {
        b.output_integer(name, desc);
    }
}

/// The end of a controller's table, after its own variables: its nominal model's parameters
/// `model.<name>` (the plant's [`PLANT_PARAMS`]), then `time` (last of the model's variables, so
/// that the value references above do not depend on it), then the FMI layer's own settings
/// ([`fmi2::policy::declare`]).
pub fn finish_controller(mut b: Builder) -> ModelDescription {
    parameter_rows(&mut b, PLANT_PARAMS, "model.", "controller's model: ");
    b.time();
    fmi2::policy::declare(&mut b);
    b.build()
}

/// The glue's value references, resolved by name once and kept in `cell`: `resolve` gets its
/// FMU's table (made by `table`) and the lookup `vr(name)`, a value reference as an index of
/// the layer's value arrays (panicking on a name the table lacks: glue and table disagree).
pub fn value_references<T: Send + Sync, D: Borrow<ModelDescription>>(
    cell: &'static OnceLock<T>,
    table: impl FnOnce() -> D,
    resolve: impl FnOnce(&ModelDescription, &dyn Fn(&str) -> usize) -> T,
) -> &'static T {
    cell.get_or_init(|| {
        let md = table();
        let md = md.borrow();
        resolve(md, &|n: &str| md.vr(n) as usize)
    })
}

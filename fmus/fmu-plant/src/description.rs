//! The variable table of `rdmv_plant`: the RDMV dynamic model of Section 2 with the
//! disturbances of Section 4; the source of the glue's value references and of the FMU's
//! `modelDescription.xml`.
//!
//! Inputs are the control inputs of eq. 27; outputs and parameters come from
//! the plant crate's own tables (`rdmv_plant::OUTPUTS`, `rdmv_plant::PLANT_PARAMS`),
//! the single source of truth for names, units, defaults and symbols.
//!
//! The coupling signals and the parameter table come from rdmv-model (what plant and
//! controllers agree on); this module also holds what the other rdmv FMUs' tables share with it:
//! the `Case` enumeration, the parameter rows and the project's identity ([`builder`]).
use model_description::{Builder, ModelDescription, Variability};
use rdmv_plant::{Case, Integrator, OUTPUTS, PLANT_PARAMS};

/// The project's identity and the parameter rows, shared by every rdmv FMU's table, and the
/// glue's lookup of its value references in its table.
pub use rdmv_description::{builder, parameter_rows, value_references};

/// The control inputs (eq. 27): name, unit, description: the coupling contract, written once in
/// rdmv-model.
pub use rdmv_model::CONTROL_INPUTS as INPUTS;

/// Default disturbance case: the paper's main scenario (Tables 7-8).
pub const DEFAULT_CASE: Case = Case::OcdRan;
/// Default seed of the noise stream.
pub const DEFAULT_SEED: i32 = 1;

/// The disturbance cases of Fig. 7 as items (name, code, what): the plants' `case` parameter.
pub const CASE_ITEMS: [(&str, i32, &str); 4] = [
    ("NoOcdRan", Case::NoOcdRan as i32, "no ocean current, no noise: parametric mismatch only"),
    ("Ocd", Case::Ocd as i32, "ocean current of eq. 76"),
    ("OcdRan", Case::OcdRan as i32, "ocean current + uniform bounded process noise"),
    ("OcdRanGs", Case::OcdRanGs as i32, "ocean current + non-zero-mean Gaussian noise clipped to the bound"),
];

/// The plants' `case` parameter: an Integer with the case items (not an Enumeration, which
/// masters on the FMI Library ignore).
pub fn case_parameter(b: &mut Builder) -> u32 {
    b.parameter_integer_items("case", DEFAULT_CASE.code() as i32, "Disturbance case of Fig. 7", &CASE_ITEMS)
}

/// The plants' `seed` parameter: the seed of the noise stream, 0..=i32::MAX.
pub fn seed_parameter(b: &mut Builder) -> u32 {
    let vr =
        b.parameter_integer("seed", DEFAULT_SEED, "Seed of the process-noise stream (ChaCha8)", Variability::Fixed);
    b.range_integer(vr, 0, i32::MAX);
    vr
}

/// The description of `rdmv_plant`.
pub fn description() -> ModelDescription {
    let mut b = builder(
        "rdmv_plant",
        "rdmv_plant",
        "RDMV plant (TROV + MRT + HROV, steel frame, two-force member, soil interaction) of Section 2, \
         with the ocean current, parametric uncertainty and process noise of Section 4",
    );
    b.log_category("logPhysics", "Plant diagnostics: refused states, integration details");
    b.default_experiment(0.0, Some(150.0), 0.05);
    b.time();
    // inputs start at the trim that holds the default initial state (no current, no noise):
    // the plant run on its own holds its initial state, with zero thrust the HROV would let go
    let (_, tau2, tau3) = rdmv_plant::default_trim();
    for ((name, unit, desc), start) in INPUTS.into_iter().zip(tau2.into_iter().chain(tau3)) {
        b.input_real(name, start, unit, &format!("{desc}; starts at the trim of the default initial state"));
    }
    for o in OUTPUTS.iter().filter(|o| o.name != "time") {
        b.output_real(o.name, o.unit, o.description);
    }
    case_parameter(&mut b);
    seed_parameter(&mut b);
    b.parameter_integer_items(
        "integrator",
        Integrator::Discrete.code() as i32,
        "Integration option",
        &[
            (
                "discrete",
                Integrator::Discrete.code() as i32,
                "the paper's discrete model (eq. 27), explicit Euler substeps",
            ),
            ("rk4", Integrator::Rk4.code() as i32, "continuous-time model, fixed-step RK4 substeps"),
        ],
    );
    parameter_rows(&mut b, PLANT_PARAMS, "", "");
    model_exchange(&mut b);
    b.build()
}

/// The boundaries of the validity domain as event indicators (name, unit, what), in the order
/// of `rdmv_plant::Plant::boundary_indicators`.
pub const BOUNDARY_INDICATORS: [(&str, &str, &str); 5] = [
    ("boundary.phi_upper", "rad", "max_link_angle - phi: zero where the two-force member reaches +max_link_angle"),
    ("boundary.phi_lower", "rad", "max_link_angle + phi: zero where the two-force member reaches -max_link_angle"),
    ("boundary.theta_upper", "rad", "max_link_angle - theta: zero where theta reaches +max_link_angle"),
    ("boundary.theta_lower", "rad", "max_link_angle + theta: zero where theta reaches -max_link_angle"),
    ("boundary.buried", "m", "h - sinkage: zero where the MRT is buried (sinkage = h)"),
];

/// The Model Exchange interface: the 17 continuous states of `rdmv_model::state` (named,
/// documented, with nominals), their derivatives and the domain boundaries as event
/// indicators; `needsCompletedIntegratorStep` so that a fixed-step solver that steps past a
/// boundary is stopped there. Appended after every other variable (their value references
/// are those of the Co-Simulation table).
fn model_exchange(b: &mut Builder) {
    b.model_exchange(true);
    for s in rdmv_model::state::STATE_VARIABLES {
        let x = b.local_real(s.name, s.unit, s.description);
        b.continuous_state(x, s.derivative_unit, &format!("time derivative of {}", s.name), s.nominal);
    }
    for (name, unit, what) in BOUNDARY_INDICATORS {
        b.event_indicator(name, unit, what);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::Causality;

    #[test]
    fn table_is_valid_and_carries_the_contract() {
        let md = description();
        for (name, _, _) in INPUTS {
            let v = md.variable(name).unwrap();
            assert_eq!(v.causality, Causality::Input);
        }
        // the plant's outputs are the controllers' measured values (the contract's names)
        for name in rdmv_model::coupling::MEASURED_NAMES {
            assert_eq!(md.variable(name).unwrap().causality, Causality::Output, "{name}");
        }
        assert_eq!(md.variables.iter().filter(|v| v.causality == Causality::Parameter).count(), PLANT_PARAMS.len() + 3);
    }
}

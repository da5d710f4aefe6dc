//! The variable table of `rdmv_single_rov_lmpc`, the single-ROV depth and yaw controller of
//! Section 4.1 (Table 2): its inputs are the outputs of the plant `rdmv_single_rov`
//! (`rdmv_model::coupling::single_rov::STATE_VARS`), its outputs the plant's inputs
//! (`rdmv_model::coupling::single_rov::CONTROL_INPUTS`), coupled by names.
use model_description::{ModelDescription, Variability};
use rdmv_description::{builder, controller_outputs, finish_controller};
use rdmv_model::coupling::single_rov::CONTROL_INPUTS as INPUTS;
use rdmv_model::coupling::single_rov::STATE_VARS;

/// The controller's Real diagnostics: name, unit, description (in the order the glue writes them).
pub const DIAGNOSTICS: [(&str, &str, &str); 2] = [
    ("ref.z", "m", "depth reference z_r = z_amp sin(z_omega t) at the last sample"),
    ("ref.psi", "rad", "yaw reference psi_r = atan(0.25 cos(0.05 t)) at the last sample"),
];

/// The controller's Integer diagnostics: name, description.
pub const INT_DIAGNOSTICS: [(&str, &str); 2] = [
    ("fallbacks", "number of QP failures answered with the safe fallback input"),
    ("samples", "number of control samples taken"),
];

/// The description of `rdmv_single_rov_lmpc` (the controller).
pub fn description() -> ModelDescription {
    let mut b = builder(
        "rdmv_single_rov_lmpc",
        "rdmv_single_rov_lmpc",
        "Single-ROV depth and yaw controller of Section 4.1 (Table 2): OCP-43-like yaw planner + \
         OCP-58-like LMPC with Kinky Inference (eqs. 47-52), or the nominal MPC (eq. 78)",
    );
    b.log_category("logSolver", "QP solver diagnostics: fallbacks");
    b.default_experiment(0.0, Some(150.0), 0.05);
    for (name, unit, desc) in STATE_VARS {
        b.input_real(name, 0.0, unit, &format!("measured: {desc}"));
    }
    controller_outputs(&mut b, &INPUTS, &DIAGNOSTICS, &INT_DIAGNOSTICS);
    b.parameter_integer_items(
        "variant",
        0,
        "learned term of the controller's model",
        &[
            ("lmpc", 0, "LMPC with the Kinky-Inference f_hat, eqs. 47-52"),
            ("mpc", 1, "nominal MPC: f = T g of the nominal model, eq. 78"),
        ],
    );
    b.parameter_real(
        "ref.z_amp",
        0.5,
        "m",
        "depth reference amplitude z_amp (our choice; 0 = hold depth)",
        Variability::Fixed,
    );
    b.parameter_real(
        "ref.z_omega",
        0.05,
        "rad/s",
        "depth reference angular frequency z_omega (our choice)",
        Variability::Fixed,
    );
    // the layer's own settings: the Warning status of DoStep
    finish_controller(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::Causality;

    #[test]
    fn the_pair_couples_by_names() {
        let (p, c) = (rdmv_single_rov::description::description(), description());
        for v in c.variables.iter().filter(|v| v.causality == Causality::Input) {
            assert_eq!(p.variable(&v.name).unwrap().causality, Causality::Output, "{}", v.name);
        }
        for (n, _, _) in INPUTS {
            assert_eq!(p.variable(n).unwrap().causality, Causality::Input);
            assert_eq!(c.variable(n).unwrap().causality, Causality::Output);
        }
        assert_ne!(p.guid(), c.guid());
    }
}

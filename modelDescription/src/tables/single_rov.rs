//! `rdmv_single_rov` and `rdmv_single_rov_lmpc`: the single-ROV case of Section 4.1 (Table 2),
//! a plant FMU (the HROV without the link, `rdmv_plant::single_rov`) and its controller FMU
//! (`rdmv_control::single_rov`), coupled by names: the controller's inputs are the plant's
//! outputs (`rov.*`), its outputs `tau.*` the plant's inputs.
use crate::{Causality, ModelDescription, Type, Variability};
use rdmv_plant::single_rov::STATE_VARS;
use rdmv_plant::{Case, PLANT_PARAMS};

/// The plant's inputs, the controller's outputs (eq. 27's U3 of the HROV): name, unit, description.
pub const INPUTS: [(&str, &str, &str); 4] = [
    ("tau.FX", "N", "surge thrust F_X (eq. 27's U3)"),
    ("tau.FY", "N", "sway thrust F_Y"),
    ("tau.FZ", "N", "heave thrust F_Z, upward"),
    ("tau.TN", "N.m", "yaw moment T_N"),
];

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

/// Start values of the initial heading and depth: on the references at t = 0 (psi_r(0) = atan 0.25).
pub fn psi0_default() -> f64 {
    0.25f64.atan()
}

/// The description of `rdmv_single_rov` (the plant).
pub fn plant() -> ModelDescription {
    let mut b = super::builder(
        "rdmv_single_rov",
        "rdmv_single_rov",
        "Single ROV of Section 4.1 (Table 2): the HROV of eqs. 23, 29, 33 without the two-force member, \
         with the ocean current and process noise of Section 4",
    );
    b.log_category("logPhysics", "Plant diagnostics: refused states and steps");
    super::plant::case_enumeration(&mut b);
    b.default_experiment(0.0, Some(150.0), 0.05);
    b.add("time", "Simulation time", Causality::Independent, Variability::Continuous, None, Type::Real { start: None, unit: Some("s"), min: None, max: None });
    for (name, unit, desc) in INPUTS {
        b.input_real(name, 0.0, unit, desc);
    }
    for (name, unit, desc) in STATE_VARS {
        b.output_real(name, unit, desc);
    }
    b.parameter_enum("case", "Case", Case::OcdRan.code() as i32, "Disturbance case of Fig. 7");
    b.parameter_integer("seed", 1, "Seed of the process-noise stream (ChaCha8)", Variability::Fixed);
    b.parameter_real("z0", 0.0, "m", "initial depth coordinate z(0) (on z_r(0) = 0)", Variability::Fixed);
    b.parameter_real("psi0", psi0_default(), "rad", "initial heading psi(0) (on psi_r(0) = atan 0.25)", Variability::Fixed);
    super::parameter_rows(&mut b, PLANT_PARAMS, "", "");
    b.build()
}

/// The description of `rdmv_single_rov_lmpc` (the controller).
pub fn controller() -> ModelDescription {
    let mut b = super::builder(
        "rdmv_single_rov_lmpc",
        "rdmv_single_rov_lmpc",
        "Single-ROV depth and yaw controller of Section 4.1 (Table 2): OCP-43-like yaw planner + \
         OCP-58-like LMPC with Kinky Inference (eqs. 47-52), or the nominal MPC (eq. 78)",
    );
    b.log_category("logSolver", "QP solver diagnostics: fallbacks");
    b.enumeration(
        "Variant",
        &[
            ("lmpc", 0, "LMPC with the Kinky-Inference f_hat (eqs. 47-52)"),
            ("mpc", 1, "nominal MPC: f = T g of the nominal model (eq. 78)"),
        ],
    );
    b.default_experiment(0.0, Some(150.0), 0.05);
    for (name, unit, desc) in STATE_VARS {
        b.input_real(name, 0.0, unit, &format!("measured: {desc}"));
    }
    for (name, unit, desc) in INPUTS {
        b.output_real(name, unit, desc);
    }
    for (name, unit, desc) in DIAGNOSTICS {
        b.output_real(name, unit, desc);
    }
    for (name, desc) in INT_DIAGNOSTICS {
        b.output_integer(name, desc);
    }
    b.parameter_enum("variant", "Variant", 0, "learned term of the controller's model");
    b.parameter_real("ref.z_amp", 0.5, "m", "depth reference amplitude z_amp (our choice; 0 = hold depth)", Variability::Fixed);
    b.parameter_real("ref.z_omega", 0.05, "rad/s", "depth reference angular frequency z_omega (our choice)", Variability::Fixed);
    super::parameter_rows(&mut b, PLANT_PARAMS, "model.", "controller's model: ");
    b.build()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pair_couples_by_names() {
        let (p, c) = (plant(), controller());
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

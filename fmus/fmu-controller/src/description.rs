//! The variable tables of `rdmv_lmpc` and `rdmv_mpc`: the cooperative controller of Section 3
//! (DMPC + LMPC with Kinky Inference) and the nominal-MPC baseline (eq. 78), with one interface.
//!
//! Both tables are built by [`build`] from the controller crate's parameter table
//! (`rdmv_control::param_table`: Table 4 for the LMPC, Table 6 where the MPC differs) and the
//! plant crate's tables (inputs = the plant's outputs, outputs = the plant's inputs, and the
//! nominal model's parameters `model.<name>` = `rdmv_model::PLANT_PARAMS`; input start values from
//! `rdmv_model::state::default_trim`). Only start values
//! differ between the two: a master swaps them without rewiring.
use model_description::ModelDescription;
use rdmv_control::{param_table, Variant, MEASURED_NAMES};
use rdmv_description::{builder, controller_outputs, finish_controller, parameter_rows};
use rdmv_model::CONTROL_INPUTS as PLANT_INPUTS;
use rdmv_model::OUTPUTS as PLANT_OUTPUTS;

/// Real diagnostic outputs: name, unit, description (in the order the glue writes them).
pub const DIAGNOSTICS: &[(&str, &str, &str)] = &[
    ("ref.x", "m", "reference x_r (eq. 77)"),
    ("ref.y", "m", "reference y_r (eq. 77)"),
    ("ref.psi", "rad", "reference psi_r (eq. 77)"),
    ("ref.sinkage", "m", "reference sinkage dz_r (eq. 77)"),
    ("ref.z", "m", "HROV height reference OCP 58 tracked at the last sample: z_r = L1 cos(theta) cos(phi) + h - dz_r at the measured link angles (eq. 2, ref.z_link = 1), or L1 + h - dz_r"),
    ("nu1_bar[1]", "m/s", "MRT virtual surge speed u1_bar (eq. 45)"),
    ("nu1_bar[2]", "m/s", "MRT virtual sway speed v1_bar (eq. 45)"),
    ("nu1_bar[3]", "rad/s", "MRT virtual yaw rate w1_bar (eq. 45)"),
    ("nu2_bar[1]", "m/s", "TROV virtual surge speed u2_bar (eq. 46)"),
    ("nu2_bar[2]", "m/s", "TROV virtual sway speed v2_bar (eq. 46)"),
    ("nu2_bar[3]", "rad", "TROV virtual frame angle delta_bar (eq. 46)"),
    ("nu3_bar[1]", "m/s", "HROV virtual surge speed u3_bar (eq. 45)"),
    ("nu3_bar[2]", "m/s", "HROV virtual sway speed v3_bar (eq. 45)"),
    ("nu3_bar[3]", "rad/s", "HROV virtual yaw rate w3_bar (eq. 45)"),
    ("fhat2[1]", "m/s", "f_hat of the TROV, u2 row (eq. 48; eq. 78's nominal g for the MPC), per period"),
    ("fhat2[2]", "m/s", "f_hat of the TROV, v2 row, per period"),
    ("fhat2[3]", "rad/s", "f_hat of the TROV, w2 row, per period"),
    ("fhat2[4]", "rad", "f_hat of the TROV, delta row, per period"),
    ("fhat3[1]", "m/s", "f_hat of the HROV, u3 row (eq. 48; eq. 78 for the MPC), per period"),
    ("fhat3[2]", "m/s", "f_hat of the HROV, v3 row, per period"),
    ("fhat3[3]", "rad/s", "f_hat of the HROV, w3 row, per period"),
    ("fhat3[4]", "m/s", "f_hat of the HROV, heave row, per period"),
    ("fhat3[5]", "m", "f_hat of the HROV, z row, per period"),
    ("ftilde2[1]", "m/s", "measured f~ of the TROV (eq. 47), u2 row, recorded at the last sample (LMPC; 0 for the MPC)"),
    ("ftilde2[2]", "m/s", "measured f~ of the TROV, v2 row"),
    ("ftilde2[3]", "rad/s", "measured f~ of the TROV, w2 row"),
    ("ftilde2[4]", "rad", "measured f~ of the TROV, delta row"),
    ("ftilde3[1]", "m/s", "measured f~ of the HROV (eq. 47), u3 row, recorded at the last sample (LMPC; 0 for the MPC)"),
    ("ftilde3[2]", "m/s", "measured f~ of the HROV, v3 row"),
    ("ftilde3[3]", "rad/s", "measured f~ of the HROV, w3 row"),
    ("ftilde3[4]", "m/s", "measured f~ of the HROV, heave row"),
    ("ftilde3[5]", "m", "measured f~ of the HROV, z row"),
    ("solve.dmpc1.time", "s", "solve time of OCP 43 (DMPC, MRT) at the last sample"),
    ("solve.dmpc3.time", "s", "solve time of OCP 44 (DMPC, HROV) at the last sample"),
    ("solve.lmpc2.time", "s", "solve time of OCP 55 (LMPC, TROV) at the last sample"),
    ("solve.lmpc3.time", "s", "solve time of OCP 58 (LMPC, HROV) at the last sample"),
    ("authority.tau2.FX", "1", "fraction of the last diag.window samples at which tau2.FX was at an input bound (box or increment, eq. 54; tolerance diag.sat_tol x dU_max)"),
    ("authority.tau2.FY", "1", "fraction of the last diag.window samples at which tau2.FY was at an input bound (eq. 54)"),
    ("authority.tau2.TN", "1", "fraction of the last diag.window samples at which tau2.TN was at an input bound (eq. 54)"),
    ("authority.tau3.FX", "1", "fraction of the last diag.window samples at which tau3.FX was at an input bound (box or increment, eq. 57)"),
    ("authority.tau3.FY", "1", "fraction of the last diag.window samples at which tau3.FY was at an input bound (eq. 57)"),
    ("authority.tau3.FZ", "1", "fraction of the last diag.window samples at which tau3.FZ was at an input bound (eq. 57)"),
    ("authority.tau3.TN", "1", "fraction of the last diag.window samples at which tau3.TN was at an input bound (eq. 57)"),
];

/// Integer diagnostic outputs: name, description.
pub const INT_DIAGNOSTICS: &[(&str, &str)] = &[
    ("solve.dmpc1.status", "clarabel status of OCP 43 at the last sample (1 Solved, 2 AlmostSolved, else failed)"),
    ("solve.dmpc3.status", "clarabel status of OCP 44 at the last sample"),
    ("solve.lmpc2.status", "clarabel status of OCP 55 at the last sample"),
    ("solve.lmpc3.status", "clarabel status of OCP 58 at the last sample"),
    ("ki.window2", "samples in the TROV's KI data set (eq. 51)"),
    ("ki.window3", "samples in the HROV's KI data set (eq. 51)"),
    ("fallbacks", "number of QP failures answered with the safe fallback input"),
    ("samples", "number of control samples taken"),
];

/// The description of `rdmv_lmpc`.
pub fn lmpc() -> ModelDescription {
    build(Variant::Lmpc)
}

/// The description of `rdmv_mpc`.
pub fn mpc() -> ModelDescription {
    build(Variant::Mpc)
}

/// Either controller's description (identical variables; defaults per variant).
pub fn build(variant: Variant) -> ModelDescription {
    let (id, what) = match variant {
        Variant::Lmpc => {
            ("rdmv_lmpc", "DMPC (OCPs 43, 44) + LMPC (OCPs 55, 58) with Kinky Inference (eqs. 47-52), Table 4")
        }
        Variant::Mpc => ("rdmv_mpc", "DMPC (OCPs 43, 44) + nominal MPC (OCPs 55, 58 with eq. 78), Table 6"),
    };
    let mut b = builder(id, id, what);
    b.log_category("logSolver", "QP solver diagnostics: statuses, fallbacks, timing");
    b.default_experiment(0.0, Some(150.0), 0.05);
    // inputs start at the default plant's initial outputs (a Jacobi master's first step, taken
    // before any exchange, then sees the plant as it starts)
    let (initial, _, _) = rdmv_model::state::default_trim();
    for (name, start) in MEASURED_NAMES.into_iter().zip(initial.to_array()) {
        let o = PLANT_OUTPUTS.iter().find(|o| o.name == name).expect("a measured value is a plant output");
        let start = start + 0.0;
        b.input_real(
            name,
            start,
            o.unit,
            &format!("measured: {}; starts at the default plant's initial value", o.description),
        );
    }
    controller_outputs(&mut b, &PLANT_INPUTS, DIAGNOSTICS, INT_DIAGNOSTICS);
    parameter_rows(&mut b, &param_table(variant), "", "");
    // the layer's own settings: the Warning status of DoStep
    finish_controller(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::{Causality, Type};

    #[test]
    fn the_two_controllers_have_one_interface() {
        let (l, m) = (lmpc(), mpc());
        assert_eq!(l.variables.len(), m.variables.len());
        for (a, b) in l.variables.iter().zip(&m.variables) {
            assert_eq!(
                (&a.name, a.value_reference, a.causality, a.variability),
                (&b.name, b.value_reference, b.causality, b.variability)
            );
            assert_eq!(std::mem::discriminant(&a.ty), std::mem::discriminant(&b.ty));
        }
        assert_ne!(l.guid(), m.guid());
        // Table 6 differs from Table 4 in the start values only
        let start = |md: &ModelDescription, n: &str| match md.variable(n).unwrap().ty {
            Type::Real { start, .. } => start.unwrap(),
            _ => unreachable!(),
        };
        assert_eq!(start(&l, "Q_z"), 310.0);
        assert_eq!(start(&m, "Q_z"), 610.0);
    }

    #[test]
    fn controller_inputs_are_plant_outputs_and_outputs_plant_inputs() {
        let plant = fmu_plant::description::description();
        let c = lmpc();
        for v in c.variables.iter().filter(|v| v.causality == Causality::Input) {
            assert_eq!(plant.variable(&v.name).unwrap().causality, Causality::Output, "{}", v.name);
        }
        for (n, _, _) in PLANT_INPUTS {
            assert_eq!(c.variable(n).unwrap().causality, Causality::Output);
        }
    }
}

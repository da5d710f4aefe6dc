//! The controller's parameters: ONE documented table (Table 4 for the LMPC, Table 6 where the
//! nominal MPC differs), names in the FMI structured grammar, and the typed struct read from it.

use crate::qp::QpBackend;
pub use rdmv_model::params::Param;
use serde::{Deserialize, Serialize};

/// Which controller: the paper's LMPC (learned f, Table 4) or the nominal MPC baseline (eq. 78, Table 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Variant {
    Lmpc,
    Mpc,
}

const fn p(
    name: &'static str,
    symbol: &'static str,
    unit: &'static str,
    default: f64,
    description: &'static str,
    source: &'static str,
) -> Param {
    Param { name, symbol, unit, default, description, source }
}

const T4: &str = "Table 4";
const T6: &str = "Table 6";
const NOTE_BOUND: &str = "Table 4, our reading (NOTES): the printed signs are garbled, read as |U| <= value per step";

/// Every controller parameter with its LMPC default (Table 4 and our documented readings).
pub const CONTROL_PARAMS: &[Param] = &[
    // sampling and horizons
    p("T_l", "T_l", "s", 0.05, "sampling period of the DMPC (eq. 37)", T4),
    p("T_n", "T_n", "s", 0.05, "sampling period of the LMPC and of its model (eqs. 28, 29, 52)", T4),
    p("N_l", "N_l", "1", 6.0, "DMPC prediction horizon (eqs. 41, 42)", T4),
    p("N_n", "N_n", "1", 7.0, "LMPC prediction horizon (eqs. 53, 56)", T4),
    // DMPC MRT (OCP 43): e_eta1 = (e_x1, e_y1, e_psi1, e_u1)
    p("Q_l1[1]", "Q_l1", "1/m2", 44.0, "DMPC MRT stage weight on e_x1 (eq. 41)", T4),
    p("Q_l1[2]", "Q_l1", "1/m2", 112.0, "DMPC MRT stage weight on e_y1 (eq. 41)", T4),
    p("Q_l1[3]", "Q_l1", "1/rad2", 1595.0, "DMPC MRT stage weight on e_psi1 (eq. 41)", T4),
    p("Q_l1[4]", "Q_l1", "s2/m2", 305.0, "DMPC MRT stage weight on e_u1 (eq. 41)", T4),
    p("P_l1[1]", "P_l1", "1/m2", 84.0, "DMPC MRT terminal weight on e_x1 (eq. 41)", T4),
    p("P_l1[2]", "P_l1", "1/m2", 272.0, "DMPC MRT terminal weight on e_y1 (eq. 41)", T4),
    p("P_l1[3]", "P_l1", "1/rad2", 1895.0, "DMPC MRT terminal weight on e_psi1 (eq. 41)", T4),
    p("P_l1[4]", "P_l1", "s2/m2", 355.0, "DMPC MRT terminal weight on e_u1 (eq. 41)", T4),
    p("R_l1[1]", "R_l1", "s2/m2", 500.0, "DMPC MRT weight on du1 (eq. 41)", T4),
    p("R_l1[2]", "R_l1", "s2/m2", 400.0, "DMPC MRT weight on dv1 (eq. 41)", T4),
    p("R_l1[3]", "R_l1", "s2/rad2", 100.0, "DMPC MRT weight on dw1 (eq. 41)", T4),
    // DMPC HROV (OCP 44): e_eta3 = (e_x3, e_y3, e_psi3, e_u3) w.r.t. the MRT
    p("Q_l3[1]", "Q_l3", "1/m2", 384.0, "DMPC HROV stage weight on e_x3 (eq. 42)", "Table 4 (printed as Q_l2, NOTES)"),
    p("Q_l3[2]", "Q_l3", "1/m2", 252.0, "DMPC HROV stage weight on e_y3 (eq. 42)", "Table 4 (printed as Q_l2, NOTES)"),
    p("Q_l3[3]", "Q_l3", "1/rad2", 5595.0, "DMPC HROV stage weight on e_psi3 (eq. 42)", "Table 4 (printed as Q_l2, NOTES)"),
    p("Q_l3[4]", "Q_l3", "s2/m2", 8005.0, "DMPC HROV stage weight on e_u3 (eq. 42)", "Table 4 (printed as Q_l2, NOTES)"),
    p("P_l3[1]", "P_l3", "1/m2", 564.0, "DMPC HROV terminal weight on e_x3 (eq. 42)", "Table 4 (printed as P_l2, NOTES)"),
    p("P_l3[2]", "P_l3", "1/m2", 472.0, "DMPC HROV terminal weight on e_y3 (eq. 42)", "Table 4 (printed as P_l2, NOTES)"),
    p("P_l3[3]", "P_l3", "1/rad2", 7895.0, "DMPC HROV terminal weight on e_psi3 (eq. 42)", "Table 4 (printed as P_l2, NOTES)"),
    p("P_l3[4]", "P_l3", "s2/m2", 9355.0, "DMPC HROV terminal weight on e_u3 (eq. 42)", "Table 4 (printed as P_l2, NOTES)"),
    p("R_l3[1]", "R_l3", "s2/m2", 500.0, "DMPC HROV weight on du3 (eq. 42)", "our choice: missing in Table 4; = R_l1 (the MRT's; closed-loop study over seeds 1-5 with the default DMPC readings, checked on 6-8, CONTROLLER.md)"),
    p("R_l3[2]", "R_l3", "s2/m2", 400.0, "DMPC HROV weight on dv3 (eq. 42)", "our choice: missing in Table 4; = R_l1 (the MRT's; closed-loop study over seeds 1-5 with the default DMPC readings, checked on 6-8, CONTROLLER.md)"),
    p("R_l3[3]", "R_l3", "s2/rad2", 100.0, "DMPC HROV weight on dw3 (eq. 42)", "our choice: missing in Table 4; = R_l1 (the MRT's; closed-loop study over seeds 1-5 with the default DMPC readings, checked on 6-8, CONTROLLER.md)"),
    // DMPC speed-increment bounds (eq. 35)
    p("dnu1_max[1]", "U_1max", "m/s", 0.05, "bound |du1| per step (eq. 35)", NOTE_BOUND),
    p("dnu1_max[2]", "U_1max", "m/s", 0.01, "bound |dv1| per step (eq. 35)", NOTE_BOUND),
    p("dnu1_max[3]", "U_1max", "rad/s", 0.002, "bound |dw1| per step (eq. 35)", NOTE_BOUND),
    p("dnu3_max[1]", "U_3max", "m/s", 0.01, "bound |du3| per step (eq. 35)", NOTE_BOUND),
    p("dnu3_max[2]", "U_3max", "m/s", 0.03, "bound |dv3| per step (eq. 35)", NOTE_BOUND),
    p("dnu3_max[3]", "U_3max", "rad/s", 0.005, "bound |dw3| per step (eq. 35)", NOTE_BOUND),
    // LMPC TROV (OCP 55): e_nu2 = (u2 - u2_bar, v2 - v2_bar, delta - delta_bar)
    p("Q_n2[1]", "Q_n2", "s2/m2", 61.0, "TROV LMPC stage weight on e_u2 (eq. 53)", T4),
    p("Q_n2[2]", "Q_n2", "s2/m2", 90.0, "TROV LMPC stage weight on e_v2 (eq. 53)", T4),
    p("Q_n2[3]", "Q_n2", "1/rad2", 355.0, "TROV LMPC stage weight on e_delta (eq. 53)", T4),
    p("P_n2[1]", "P_n2", "s2/m2", 81.0, "TROV LMPC terminal weight on e_u2 (eq. 53)", T4),
    p("P_n2[2]", "P_n2", "s2/m2", 98.0, "TROV LMPC terminal weight on e_v2 (eq. 53)", T4),
    p("P_n2[3]", "P_n2", "1/rad2", 443.0, "TROV LMPC terminal weight on e_delta (eq. 53)", T4),
    p("R_n2[1]", "R_n2", "1", 61.0, "TROV LMPC weight on dFX2 (eq. 53), applied to the speed change T*M2^-1*dU (see lmpc.R_speed_units)", T4),
    p("R_n2[2]", "R_n2", "1", 200.0, "TROV LMPC weight on dFY2 (eq. 53), see lmpc.R_speed_units", T4),
    p("R_n2[3]", "R_n2", "1", 150.0, "TROV LMPC weight on dTN2 (eq. 53), see lmpc.R_speed_units", T4),
    // LMPC HROV (OCP 58): e_nu3 = (u3 - u3_bar, v3 - v3_bar, w3 - w3_bar), e_z = z - z_r
    p("Q_n3[1]", "Q_n3", "s2/m2", 610.0, "HROV LMPC stage weight on e_u3 (eq. 56)", "Table 4 (second Q_n2 row, NOTES)"),
    p("Q_n3[2]", "Q_n3", "s2/m2", 900.0, "HROV LMPC stage weight on e_v3 (eq. 56)", "Table 4 (second Q_n2 row, NOTES)"),
    p("Q_n3[3]", "Q_n3", "s2/rad2", 3555.0, "HROV LMPC stage weight on e_w3 (yaw rate) (eq. 56)", "Table 4 (second Q_n2 row, NOTES)"),
    p("P_n3[1]", "P_n3", "s2/m2", 810.0, "HROV LMPC terminal weight on e_u3 (eq. 56)", "Table 4 (second P_n2 row, NOTES)"),
    p("P_n3[2]", "P_n3", "s2/m2", 985.0, "HROV LMPC terminal weight on e_v3 (eq. 56)", "Table 4 (second P_n2 row, NOTES)"),
    p("P_n3[3]", "P_n3", "s2/rad2", 4435.0, "HROV LMPC terminal weight on e_w3 (eq. 56)", "Table 4 (second P_n2 row, NOTES)"),
    p("Q_z", "Q_z", "1/m2", 310.0, "HROV LMPC stage weight on e_z = z - z_r (eq. 56)", T4),
    p("P_z", "P_z", "1/m2", 510.0, "HROV LMPC terminal weight on e_z (eq. 56)", T4),
    p("R_n3[1]", "R_n3", "1", 61.0, "HROV LMPC weight on dFX3 (eq. 56), see lmpc.R_speed_units", "our choice: missing in Table 4; = R_n2 surge (HROV hydrodynamics = TROV's)"),
    p("R_n3[2]", "R_n3", "1", 200.0, "HROV LMPC weight on dFY3 (eq. 56)", "our choice: missing in Table 4; = R_n2 sway"),
    p("R_n3[3]", "R_n3", "1", 200.0, "HROV LMPC weight on dFZ (eq. 56)", "our choice: missing in Table 4; heave thruster weighted like sway"),
    p("R_n3[4]", "R_n3", "1", 150.0, "HROV LMPC weight on dTN3 (eq. 56)", "our choice: missing in Table 4; = R_n2 yaw"),
    p("lmpc.R_speed_units", "-", "1", 1.0, "1: the increment weights R_n2, R_n3 act on the speed change the increment commands in one period, ||T*M^-1*dU||_R (same units as Q on the speeds); 0: on dU in N, N.m as printed", "our reading (NOTES: the printed R does not fit the units of Q)"),
    // input and increment bounds (eqs. 54, 57)
    p("tau2_min[1]", "U_2min", "N", -40.0, "lower bound FX2 (eq. 54)", T4),
    p("tau2_min[2]", "U_2min", "N", -80.0, "lower bound FY2 (eq. 54)", T4),
    p("tau2_min[3]", "U_2min", "N.m", -85.0, "lower bound TN2 (eq. 54)", T4),
    p("tau2_max[1]", "U_2max", "N", 30.0, "upper bound FX2 (eq. 54)", T4),
    p("tau2_max[2]", "U_2max", "N", 80.0, "upper bound FY2 (eq. 54)", T4),
    p("tau2_max[3]", "U_2max", "N.m", 85.0, "upper bound TN2 (eq. 54)", T4),
    p("dtau2_max[1]", "dU_2max", "N", 10.0, "bound |dFX2| per step (eq. 54)", T4),
    p("dtau2_max[2]", "dU_2max", "N", 3.0, "bound |dFY2| per step (eq. 54)", T4),
    p("dtau2_max[3]", "dU_2max", "N.m", 5.0, "bound |dTN2| per step (eq. 54)", T4),
    p("tau3_min[1]", "U_3min", "N", -40.0, "lower bound FX3 (eq. 57)", T4),
    p("tau3_min[2]", "U_3min", "N", -80.0, "lower bound FY3 (eq. 57)", T4),
    p("tau3_min[3]", "U_3min", "N", -85.0, "lower bound FZ (eq. 57)", T4),
    p("tau3_min[4]", "U_3min", "N.m", -80.0, "lower bound TN3 (eq. 57)", T4),
    p("tau3_max[1]", "U_3max", "N", 30.0, "upper bound FX3 (eq. 57)", T4),
    p("tau3_max[2]", "U_3max", "N", 70.0, "upper bound FY3 (eq. 57)", T4),
    p("tau3_max[3]", "U_3max", "N", 85.0, "upper bound FZ (eq. 57)", T4),
    p("tau3_max[4]", "U_3max", "N.m", 80.0, "upper bound TN3 (eq. 57)", T4),
    p("dtau3_max[1]", "dU_3max", "N", 10.0, "bound |dFX3| per step (eq. 57)", T4),
    p("dtau3_max[2]", "dU_3max", "N", 2.0, "bound |dFY3| per step (eq. 57)", T4),
    p("dtau3_max[3]", "dU_3max", "N", 3.0, "bound |dFZ| per step (eq. 57)", T4),
    p("dtau3_max[4]", "dU_3max", "N.m", 15.0, "bound |dTN3| per step (eq. 57)", T4),
    // Kinky Inference (eqs. 47-51)
    p("ki.method", "-", "1", 0.0, "0: the paper's sliding window of the latest N samples (eq. 51); 1: the comparative NPL with distance-based data selection ([18])", "Section 3.2"),
    p("N_ki2", "N_S2", "1", 5.0, "KI window size of the TROV (eq. 51)", "Section 4.2"),
    p("N_ki3", "N_S3", "1", 5.0, "KI window size of the HROV (eq. 51)", "Section 4.2"),
    p("L_n2", "L_n2", "1", 0.5578, "Lipschitz constant of the TROV's KI (eqs. 49, 50)", "Section 4.2"),
    p("L_n3", "L_n3", "1", 0.7957, "Lipschitz constant of the HROV's KI (eqs. 49, 50)", "Section 4.2"),
    p("e_bar2", "e_bar", "1", 0.0025, "KI noise bound of the TROV (eqs. 49, 50)", "our reading (NOTES): T*0.05 per step, the uniform noise bound of eq. 76"),
    p("e_bar3", "e_bar", "1", 0.0025, "KI noise bound of the HROV (eqs. 49, 50)", "our reading (NOTES): T*0.05"),
    p("ki.dist_eps", "epsilon", "1", 0.05, "comparative NPL: a new sample is stored when its inf-norm distance to every stored one exceeds this, else it replaces the nearest", "our choice ([18] distance rule)"),
    p("ki.dist_cap", "-", "1", 13.0, "comparative NPL: maximum number of stored samples", "our choice (Table 5 reports 13 samples)"),
    // reference path (eq. 77)
    p("ref.amplitude", "-", "m", 5.0, "sine amplitude of y_r (eq. 77)", "eq. 77"),
    p("ref.omega", "-", "rad/s", 0.05, "angular frequency of y_r (eq. 77)", "eq. 77"),
    p("ref.speed", "u_r", "m/s", 1.0, "speed of x_r = speed*t (eq. 77)", "eq. 77"),
    p("ref.u_from_path", "-", "1", 1.0, "1: u_r = |d(x_r, y_r)/dt| (fits the path); 0: u_r = ref.speed as printed", "our reading (NOTES: u_r = 1 alone leaves ~0.3 m path error)"),
    p("ref.dz_r", "dz_r", "m", 0.04, "reference body sinkage of the MRT (eq. 77); z_r = L1 + h - dz_r (Section 3.1)", "eq. 77"),
    // guards and solver
    p("u1_min", "-", "m/s", 0.05, "guard of eq. 46: |u1_bar| below this is replaced by this (with its sign)", "our choice"),
    p("delta_max", "-", "rad", 0.5, "clamp of delta_bar from eq. 46", "our choice"),
    p("dmpc.share_mrt_plan", "-", "1", 1.0, "1: OCP 44 predicts the MRT with OCP 43's optimal plan, chi1(i+1) = A1 chi1(i) + B1 U1*(i) (the distributed-MPC exchange); 0: with zero increments, chi1(i+1) = A1 chi1(i), as printed", "our reading of eq. 44 (the printed line drops B1 U1*; CONTROLLER.md)"),
    p("qp.max_iter", "-", "1", 100.0, "iteration limit per QP: clarabel's interior-point iterations, or the active set's working-set changes", "our choice"),
    p("qp.tol", "-", "1", 1e-9, "per QP: clarabel's gap and feasibility tolerance (abs and rel); the active set's accepted violation of a row g_i x <= h_i, relative to |g_i| + |h_i|", "our choice (measured, tests/qp_tolerance.rs: inputs of OCPs 55/58 within 0.003 N (3e-5 of the bound) of a 1e-11 solve; 1e-7 left them loose by 0.055 N (6e-4); clarabel's default 1e-8)"),
    p("qp.backend", "-", "1", 0.0, "QP solver of OCPs 43, 44, 55, 58: 0 clarabel (interior point); 1 dual active set (Goldfarb-Idnani 1983), warm-started from the previous sample's active set", "our choice (issue 14, CONTROLLER.md \"QP backends\")"),
    p("input_delay", "-", "1", 0.0, "samples between the controller's output and its application to the plant: 0 Gauss-Seidel master (controller, then plant), 1 Jacobi master (the plant steps on the previous exchange); with 1 the KI samples (eq. 47) use the input actually applied over the last period (the output before the last)", "our choice (co-simulation masters, issue 4)"),
    p("init.balance_link", "-", "1", 2.0, "the first previous HROV heave input FZ: 2 the model's static balance of the link at the reference sinkage (T_link of the model's soil closure at dz_r, link vertical); 1 the balance of the measured link force T_link cos(phi) cos(theta); 0 zero", "our choice (the scenario starts at the heave equilibrium); 2 by default: a Jacobi master's first step can come before any exchange (fmpy's simulate_ssp feeds zeros), and with the plastic soil closure a heave thrust ramped up from 0 at 3 N/step lets the MRT sink 0.16 m"),
    // f_hat support of OCPs 55/58 (eq. 52) and authority diagnostics (issue 11, items 4 and 5)
    p("lmpc.fhat_per_stage", "-", "1", 0.0, "0: f_hat (eq. 48) evaluated once per horizon at s(k) = (X(k), U(k-1)) and held over the horizon of eq. 52; 1: per stage, f_hat(s(i|k)) at the predicted (X(i|k), U(i|k)), solved by sequential QPs (LMPC only; the MPC's eq. 78 stays held)", "our reading (Conclusion: 'calculated once per prediction horizon'; OCPs 55/58 solved with fmincon, Section 4.2; CONTROLLER.md)"),
    p("lmpc.sqp_max", "-", "1", 2.0, "per-stage f_hat: at most this many re-solves of OCP 55/58 after the held solve (re-evaluate f_hat along the predicted trajectory, re-solve)", "our choice (measured: CONTROLLER.md)"),
    p("lmpc.sqp_tol", "-", "1", 1e-6, "per-stage f_hat: stop re-solving when f_hat along the trajectory moved less than this (inf-norm, per period) since the last solve", "our choice"),
    p("diag.window", "-", "1", 20.0, "authority diagnostics: number of recent control samples over which the fraction of samples at an input bound is taken (20 = 1 s at T_n = 0.05 s)", "our choice"),
    p("diag.sat_tol", "-", "1", 0.01, "authority diagnostics: an input counts as at a bound when it is within this fraction of its increment bound dU_max (eqs. 54, 57) of the box bound, or its change from the last input is within it of dU_max", "our choice (above the QP's input accuracy, CONTROLLER.md)"),
    p("diag.warn_fraction", "-", "1", 0.5, "authority diagnostics: an actuator at a bound in at least this fraction of the window is saturated for the warning", "our choice"),
    p("diag.warn_growth", "-", "m", 0.05, "authority diagnostics: the warning needs the MRT path error e_p1 (Section 4) to have grown by more than this over the window while an actuator is saturated", "our choice (the LMPC's path max on the paper's path is 0.016 m)"),
    // readings of issue 11 (DMPC speed state, sway synchronization, delay compensation)
    p("dmpc.speed_state1", "-", "1", 2.0, "speed state of OCP 43's model (eq. 36): 0 the measured speed nu1(k), virtual law nu1_bar = U1*(0) + nu1(k) (eq. 45 read literally); 1 the DMPC's own last virtual law, nu1_bar(k) = nu1_bar(k-1) + U1*(0|k), the pose measured; 2 as 1, the last law held within dmpc.speed_band*dnu1_max of the measured speed (anti-windup when the inner loop cannot follow)", "our reading of eqs. 36/45 (CONTROLLER.md, issue 11)"),
    p("dmpc.speed_state3", "-", "1", 0.0, "speed state of OCP 44's model (eq. 36), as dmpc.speed_state1 for the HROV: 0 measured nu3(k); 1 the last virtual law nu3_bar(k-1); 2 the last law held within dmpc.speed_band*dnu3_max of nu3(k)", "our reading of eqs. 36/45 (CONTROLLER.md, issue 11)"),
    p("dmpc.sync_sway", "-", "1", 0.0, "1: cost 42 also tracks the MRT's velocity on the HROV's sway axis, e_v3 = v3 - v3r, weighted as the surge term (Q_l3[4], P_l3[4]); 0: e_eta3 = (e_x3, e_y3, e_psi3, e_u3) as printed", "our reading of eq. 42 (synchronization of the HROV's velocity with the MRT's); off: it raised the sync error (CONTROLLER.md)"),
    p("delay.predict", "-", "1", 3.0, "with input_delay = 1, what plans from the state predicted at the instant of application t + T (the input applied meanwhile known): 3 both; 1 the LMPCs only (X2, X3 by eq. 52 with f_hat, or eq. 78's nominal g for the MPC; eq. 46 at the predicted delta); 2 the DMPC only (poses by eq. 36 at the measured speeds, references at t + T); 0 neither", "our choice (the standard one-sample-delay treatment in MPC, issue 11)"),
    p("dmpc.speed_band", "-", "1", 6.0, "dmpc.speed_state 2: the band, in DMPC increments (dnu1_max, dnu3_max per step, eq. 35), within which the last virtual law is held of the measured speed; 6 = N_l at Table 4's horizon, the change the DMPC may plan over one horizon", "our choice (CONTROLLER.md, issue 11: no band holds every seed, master and plant option; 6 lets the MPC's law run ahead of its biased inner loop)"),
];

/// Rows of Table 6 (nominal MPC) that differ from Table 4.
pub const MPC_OVERRIDES: &[Param] = &[
    p("Q_n2[1]", "Q_n2", "s2/m2", 43.0, "TROV MPC stage weight on e_u2 (eq. 53)", T6),
    p("Q_n2[2]", "Q_n2", "s2/m2", 30.0, "TROV MPC stage weight on e_v2 (eq. 53)", T6),
    p("Q_n2[3]", "Q_n2", "1/rad2", 355.0, "TROV MPC stage weight on e_delta (eq. 53)", T6),
    p("P_n2[1]", "P_n2", "s2/m2", 34.0, "TROV MPC terminal weight on e_u2 (eq. 53)", T6),
    p("P_n2[2]", "P_n2", "s2/m2", 58.0, "TROV MPC terminal weight on e_v2 (eq. 53)", T6),
    p("P_n2[3]", "P_n2", "1/rad2", 843.0, "TROV MPC terminal weight on e_delta (eq. 53)", T6),
    p("R_n2[1]", "R_n2", "1", 31.0, "TROV MPC weight on dFX2 (eq. 53)", T6),
    p("R_n2[2]", "R_n2", "1", 100.0, "TROV MPC weight on dFY2 (eq. 53)", T6),
    p("R_n2[3]", "R_n2", "1", 452.0, "TROV MPC weight on dTN2 (eq. 53)", T6),
    p("Q_n3[1]", "Q_n3", "s2/m2", 513.0, "HROV MPC stage weight on e_u3 (eq. 56)", "Table 6 (second Q_n2 row)"),
    p("Q_n3[2]", "Q_n3", "s2/m2", 700.0, "HROV MPC stage weight on e_v3 (eq. 56)", "Table 6 (second Q_n2 row)"),
    p("Q_n3[3]", "Q_n3", "s2/rad2", 5555.0, "HROV MPC stage weight on e_w3 (eq. 56)", "Table 6 (second Q_n2 row)"),
    p("P_n3[1]", "P_n3", "s2/m2", 412.0, "HROV MPC terminal weight on e_u3 (eq. 56)", "Table 6 (second P_n2 row)"),
    p("P_n3[2]", "P_n3", "s2/m2", 751.0, "HROV MPC terminal weight on e_v3 (eq. 56)", "Table 6 (second P_n2 row)"),
    p("P_n3[3]", "P_n3", "s2/rad2", 4612.0, "HROV MPC terminal weight on e_w3 (eq. 56)", "Table 6 (second P_n2 row)"),
    p("Q_z", "Q_z", "1/m2", 610.0, "HROV MPC stage weight on e_z (eq. 56)", T6),
    p("P_z", "P_z", "1/m2", 1010.0, "HROV MPC terminal weight on e_z (eq. 56)", T6),
    p("R_n3[1]", "R_n3", "1", 31.0, "HROV MPC weight on dFX3 (eq. 56)", "our choice: missing in Table 6; = R_n2 surge"),
    p("R_n3[2]", "R_n3", "1", 100.0, "HROV MPC weight on dFY3 (eq. 56)", "our choice: missing in Table 6; = R_n2 sway"),
    p("R_n3[3]", "R_n3", "1", 100.0, "HROV MPC weight on dFZ (eq. 56)", "our choice: missing in Table 6; like sway"),
    p("R_n3[4]", "R_n3", "1", 452.0, "HROV MPC weight on dTN3 (eq. 56)", "our choice: missing in Table 6; = R_n2 yaw"),
    p("delay.predict", "-", "1", 2.0, "with input_delay = 1, the DMPC only plans from the predicted state (see the LMPC row)", "our choice: the nominal model's one-step prediction is biased (10 % mismatch, current); with 3 the MPC left the path on 4 of seeds 1-8 under Jacobi (CONTROLLER.md)"),
];

/// The full table of one variant: CONTROL_PARAMS with the variant's overrides applied.
pub fn param_table(variant: Variant) -> Vec<Param> {
    CONTROL_PARAMS
        .iter()
        .map(|row| match variant {
            Variant::Mpc => MPC_OVERRIDES.iter().find(|o| o.name == row.name).unwrap_or(row).clone(),
            Variant::Lmpc => row.clone(),
        })
        .collect()
}

/// Default value of a named parameter in a variant (None: unknown name).
pub fn default_of(variant: Variant, name: &str) -> Option<f64> {
    let over = match variant {
        Variant::Mpc => MPC_OVERRIDES.iter().find(|o| o.name == name),
        Variant::Lmpc => None,
    };
    over.or_else(|| CONTROL_PARAMS.iter().find(|o| o.name == name)).map(|r| r.default)
}

/// Typed controller parameters (read from the table by name).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControlParams {
    pub t_l: f64,
    pub t_n: f64,
    pub n_l: usize,
    pub n_n: usize,
    pub q_l1: [f64; 4],
    pub p_l1: [f64; 4],
    pub r_l1: [f64; 3],
    pub q_l3: [f64; 4],
    pub p_l3: [f64; 4],
    pub r_l3: [f64; 3],
    pub dnu1_max: [f64; 3],
    pub dnu3_max: [f64; 3],
    pub q_n2: [f64; 3],
    pub p_n2: [f64; 3],
    pub r_n2: [f64; 3],
    pub q_n3: [f64; 3],
    pub p_n3: [f64; 3],
    pub q_z: f64,
    pub p_z: f64,
    pub r_n3: [f64; 4],
    pub r_speed_units: bool,
    pub tau2_min: [f64; 3],
    pub tau2_max: [f64; 3],
    pub dtau2_max: [f64; 3],
    pub tau3_min: [f64; 4],
    pub tau3_max: [f64; 4],
    pub dtau3_max: [f64; 4],
    pub ki_method: u32,
    pub n_ki2: usize,
    pub n_ki3: usize,
    pub l_n2: f64,
    pub l_n3: f64,
    pub e_bar2: f64,
    pub e_bar3: f64,
    pub ki_dist_eps: f64,
    pub ki_dist_cap: usize,
    pub ref_amplitude: f64,
    pub ref_omega: f64,
    pub ref_speed: f64,
    pub ref_u_from_path: bool,
    pub ref_sinkage: f64,
    pub u1_min: f64,
    pub delta_max: f64,
    pub dmpc_share_mrt_plan: bool,
    pub qp_max_iter: u32,
    pub qp_tol: f64,
    /// `qp.backend`: 0 clarabel, 1 active set ([`ControlParams::backend`]).
    pub qp_backend: u32,
    pub input_delay: u32,
    pub init_balance_link: u8,
    pub fhat_per_stage: bool,
    pub sqp_max: u32,
    pub sqp_tol: f64,
    pub diag_window: usize,
    pub diag_sat_tol: f64,
    pub diag_warn_fraction: f64,
    pub diag_warn_growth: f64,
    pub dmpc_speed_state1: u32,
    pub dmpc_speed_state3: u32,
    pub dmpc_sync_sway: bool,
    pub delay_predict: u32,
    pub dmpc_speed_band: f64,
}

fn arr<const K: usize>(get: &impl Fn(&str) -> f64, base: &str) -> [f64; K] {
    core::array::from_fn(|j| get(&format!("{base}[{}]", j + 1)))
}

impl ControlParams {
    /// The variant's defaults (Table 4 / Table 6 and our readings).
    pub fn defaults(variant: Variant) -> Self {
        Self::from_fn(|n| default_of(variant, n).unwrap_or(f64::NAN))
    }

    /// Read every parameter by its table name (the caller supplies values, e.g. FMU parameters).
    pub fn from_fn(get: impl Fn(&str) -> f64) -> Self {
        let g = &get;
        Self {
            t_l: g("T_l"),
            t_n: g("T_n"),
            n_l: g("N_l").round().max(0.0) as usize,
            n_n: g("N_n").round().max(0.0) as usize,
            q_l1: arr(g, "Q_l1"),
            p_l1: arr(g, "P_l1"),
            r_l1: arr(g, "R_l1"),
            q_l3: arr(g, "Q_l3"),
            p_l3: arr(g, "P_l3"),
            r_l3: arr(g, "R_l3"),
            dnu1_max: arr(g, "dnu1_max"),
            dnu3_max: arr(g, "dnu3_max"),
            q_n2: arr(g, "Q_n2"),
            p_n2: arr(g, "P_n2"),
            r_n2: arr(g, "R_n2"),
            q_n3: arr(g, "Q_n3"),
            p_n3: arr(g, "P_n3"),
            q_z: g("Q_z"),
            p_z: g("P_z"),
            r_n3: arr(g, "R_n3"),
            r_speed_units: g("lmpc.R_speed_units") != 0.0,
            tau2_min: arr(g, "tau2_min"),
            tau2_max: arr(g, "tau2_max"),
            dtau2_max: arr(g, "dtau2_max"),
            tau3_min: arr(g, "tau3_min"),
            tau3_max: arr(g, "tau3_max"),
            dtau3_max: arr(g, "dtau3_max"),
            ki_method: g("ki.method").round().max(0.0) as u32,
            n_ki2: g("N_ki2").round().max(0.0) as usize,
            n_ki3: g("N_ki3").round().max(0.0) as usize,
            l_n2: g("L_n2"),
            l_n3: g("L_n3"),
            e_bar2: g("e_bar2"),
            e_bar3: g("e_bar3"),
            ki_dist_eps: g("ki.dist_eps"),
            ki_dist_cap: g("ki.dist_cap").round().max(0.0) as usize,
            ref_amplitude: g("ref.amplitude"),
            ref_omega: g("ref.omega"),
            ref_speed: g("ref.speed"),
            ref_u_from_path: g("ref.u_from_path") != 0.0,
            ref_sinkage: g("ref.dz_r"),
            u1_min: g("u1_min"),
            delta_max: g("delta_max"),
            dmpc_share_mrt_plan: g("dmpc.share_mrt_plan") != 0.0,
            qp_max_iter: g("qp.max_iter").round().clamp(0.0, 1e6) as u32,
            qp_tol: g("qp.tol"),
            qp_backend: g("qp.backend").round().clamp(0.0, 1e6) as u32,
            input_delay: g("input_delay").round().clamp(0.0, 10.0) as u32,
            init_balance_link: g("init.balance_link").round().clamp(0.0, 2.0) as u8,
            fhat_per_stage: g("lmpc.fhat_per_stage") != 0.0,
            sqp_max: g("lmpc.sqp_max").round().clamp(0.0, 1e6) as u32,
            sqp_tol: g("lmpc.sqp_tol"),
            diag_window: g("diag.window").round().clamp(0.0, 1e9) as usize,
            diag_sat_tol: g("diag.sat_tol"),
            diag_warn_fraction: g("diag.warn_fraction"),
            diag_warn_growth: g("diag.warn_growth"),
            dmpc_speed_state1: g("dmpc.speed_state1").round().clamp(0.0, 10.0) as u32,
            dmpc_speed_state3: g("dmpc.speed_state3").round().clamp(0.0, 10.0) as u32,
            dmpc_sync_sway: g("dmpc.sync_sway") != 0.0,
            delay_predict: g("delay.predict").round().clamp(0.0, 10.0) as u32,
            dmpc_speed_band: g("dmpc.speed_band"),
        }
    }

    /// The QP solver of `qp.backend` (clarabel for an invalid code, which `validate` refuses).
    pub fn backend(&self) -> QpBackend {
        QpBackend::from_code(self.qp_backend).unwrap_or_default()
    }

    /// The same parameters with the QP solver `backend`.
    pub fn with_backend(mut self, backend: QpBackend) -> Self {
        self.qp_backend = backend.code();
        self
    }

    /// Check ranges; the message names the offending parameter.
    pub fn validate(&self) -> Result<(), String> {
        let pos = |n: &str, v: f64| if v.is_finite() && v > 0.0 { Ok(()) } else { Err(format!("{n} must be finite and > 0, got {v}")) };
        let nonneg = |n: &str, v: &[f64]| {
            v.iter().try_for_each(|&x| if x.is_finite() && x >= 0.0 { Ok(()) } else { Err(format!("{n} must be finite and >= 0, got {x}")) })
        };
        pos("T_l", self.t_l)?;
        pos("T_n", self.t_n)?;
        if !(1..=50).contains(&self.n_l) { return Err(format!("N_l must be in 1..=50, got {}", self.n_l)); }
        if !(1..=50).contains(&self.n_n) { return Err(format!("N_n must be in 1..=50, got {}", self.n_n)); }
        if !(1..=1000).contains(&self.n_ki2) || !(1..=1000).contains(&self.n_ki3) {
            return Err("N_ki2, N_ki3 must be in 1..=1000".into());
        }
        for (n, v) in [("Q_l1", &self.q_l1[..]), ("P_l1", &self.p_l1), ("R_l1", &self.r_l1), ("Q_l3", &self.q_l3),
            ("P_l3", &self.p_l3), ("R_l3", &self.r_l3), ("Q_n2", &self.q_n2), ("P_n2", &self.p_n2), ("R_n2", &self.r_n2),
            ("Q_n3", &self.q_n3), ("P_n3", &self.p_n3), ("R_n3", &self.r_n3), ("Q_z", &[self.q_z]), ("P_z", &[self.p_z]),
            ("dnu1_max", &self.dnu1_max), ("dnu3_max", &self.dnu3_max), ("dtau2_max", &self.dtau2_max),
            ("dtau3_max", &self.dtau3_max), ("L_n2", &[self.l_n2]), ("L_n3", &[self.l_n3]), ("e_bar2", &[self.e_bar2]),
            ("e_bar3", &[self.e_bar3]), ("ki.dist_eps", &[self.ki_dist_eps]), ("ref.dz_r", &[self.ref_sinkage])]
        {
            nonneg(n, v)?;
        }
        for (n, lo, hi) in [("tau2", &self.tau2_min[..], &self.tau2_max[..]), ("tau3", &self.tau3_min, &self.tau3_max)] {
            for (a, b) in lo.iter().zip(hi) {
                if !(a.is_finite() && b.is_finite() && a <= b) { return Err(format!("{n}_min must be <= {n}_max (finite), got {a} > {b}")); }
            }
        }
        for (n, v) in [("ref.amplitude", self.ref_amplitude), ("ref.omega", self.ref_omega), ("ref.speed", self.ref_speed)] {
            if !v.is_finite() { return Err(format!("{n} must be finite, got {v}")); }
        }
        pos("u1_min", self.u1_min)?;
        pos("delta_max", self.delta_max)?;
        if self.ki_method > 1 { return Err(format!("ki.method must be 0 or 1, got {}", self.ki_method)); }
        if self.ki_method == 1 && self.ki_dist_cap == 0 { return Err("ki.dist_cap must be >= 1".into()); }
        if !(self.qp_tol.is_finite() && self.qp_tol > 0.0 && self.qp_tol < 1e-2) { return Err(format!("qp.tol must be in (0, 1e-2), got {}", self.qp_tol)); }
        if self.input_delay > 1 { return Err(format!("input_delay must be 0 or 1, got {}", self.input_delay)); }
        if self.qp_max_iter == 0 { return Err("qp.max_iter must be >= 1".into()); }
        if QpBackend::from_code(self.qp_backend).is_none() { return Err(format!("qp.backend must be 0 (clarabel) or 1 (active set), got {}", self.qp_backend)); }
        if self.sqp_max > 20 { return Err(format!("lmpc.sqp_max must be in 0..=20, got {}", self.sqp_max)); }
        if !(self.sqp_tol.is_finite() && self.sqp_tol >= 0.0) { return Err(format!("lmpc.sqp_tol must be finite and >= 0, got {}", self.sqp_tol)); }
        if !(1..=100_000).contains(&self.diag_window) { return Err(format!("diag.window must be in 1..=100000, got {}", self.diag_window)); }
        if !(self.diag_sat_tol.is_finite() && (0.0..1.0).contains(&self.diag_sat_tol)) { return Err(format!("diag.sat_tol must be in [0, 1), got {}", self.diag_sat_tol)); }
        if !(self.diag_warn_fraction.is_finite() && self.diag_warn_fraction > 0.0 && self.diag_warn_fraction <= 1.0) { return Err(format!("diag.warn_fraction must be in (0, 1], got {}", self.diag_warn_fraction)); }
        if !(self.diag_warn_growth.is_finite() && self.diag_warn_growth >= 0.0) { return Err(format!("diag.warn_growth must be finite and >= 0, got {}", self.diag_warn_growth)); }
        for (n, v) in [("dmpc.speed_state1", self.dmpc_speed_state1), ("dmpc.speed_state3", self.dmpc_speed_state3)] {
            if v > 2 { return Err(format!("{n} must be 0, 1 or 2, got {v}")); }
        }
        if !(self.dmpc_speed_band.is_finite() && self.dmpc_speed_band >= 0.0) { return Err(format!("dmpc.speed_band must be finite and >= 0, got {}", self.dmpc_speed_band)); }
        if self.delay_predict > 3 { return Err(format!("delay.predict must be 0..=3, got {}", self.delay_predict)); }
        Ok(())
    }
}

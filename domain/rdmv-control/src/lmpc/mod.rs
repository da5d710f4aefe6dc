//! The LMPC OCPs of Section 3.3: OCP 55 (TROV, cost 53, constraint 54) and OCP 58 (HROV,
//! cost 56, constraint 57) with the transition model eq. 52, f_hat held over the horizon
//! (computed once per horizon), condensed into a QP over the inputs U(0..N); or, as an option
//! (`lmpc.fhat_per_stage`), with f_hat evaluated along the predicted trajectory by sequential QPs.
//! The nominal MPC uses the same OCP with f_hat replaced by the nominal g of eq. 78.
//!
//! The parts: `ocp` (the OCP built from its specification: the condensed H, G, or the stages),
//! `linear_terms` (q and h of a sample), `solve` (the held and the stage-varying solves),
//! `per_stage` (the rollout and the sequential QPs of the per-stage reading), `input` (the
//! applied input, the fallback after a failed solve).

mod input;
mod linear_terms;
mod ocp;
mod per_stage;
mod solve;

pub use input::{fallback_input, lmpc_input};
pub use per_stage::PerStage;

use crate::condense::Condensed;
use crate::qp::{Qp, QpBackend, QpSolver, StageOcp};
use nalgebra::{DMatrix, DVector};

/// Setup of one tracking OCP.
#[derive(Clone, Debug)]
pub struct LmpcSpec {
    pub n: usize,
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    /// Selects the tracked outputs y = C X (eq. 53: (u2, v2, delta); eq. 56: (u3, v3, w3, z)).
    pub c: DMatrix<f64>,
    pub q: Vec<f64>,
    pub p: Vec<f64>,
    /// Increment weights as printed (per input channel).
    pub r: Vec<f64>,
    /// Apply R to the speed change T*M^-1*dU (= B dU) instead of dU (our reading of the units).
    pub r_speed_units: bool,
    pub u_min: Vec<f64>,
    pub u_max: Vec<f64>,
    pub du_max: Vec<f64>,
    pub max_iter: u32,
    /// clarabel's gap and feasibility tolerance (the active set's accepted violation).
    pub tol: f64,
    /// The QP solver (`qp.backend`).
    pub backend: QpBackend,
}

impl LmpcSpec {
    /// OCP 55's specification for the TROV (cost 53, constraint 54) from the parameters, on the
    /// model (a, b) with the output selection c of (u2, v2, delta) (eq. 53).
    pub fn trov(p: &crate::params::ControlParams, a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>) -> Self {
        LmpcSpec {
            n: p.n_n,
            a,
            b,
            c,
            q: p.q_n2.to_vec(),
            p: p.p_n2.to_vec(),
            r: p.r_n2.to_vec(),
            r_speed_units: p.r_speed_units,
            u_min: p.tau2_min.to_vec(),
            u_max: p.tau2_max.to_vec(),
            du_max: p.dtau2_max.to_vec(),
            max_iter: p.qp_max_iter,
            tol: p.qp_tol,
            backend: p.backend(),
        }
    }

    /// OCP 58's specification for the HROV (cost 56, constraint 57) from the parameters, on the
    /// model (a, b) with the output selection c of (u3, v3, w3, z) (eq. 56).
    pub fn hrov(p: &crate::params::ControlParams, a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>) -> Self {
        LmpcSpec {
            n: p.n_n,
            a,
            b,
            c,
            q: vec![p.q_n3[0], p.q_n3[1], p.q_n3[2], p.q_z],
            p: vec![p.p_n3[0], p.p_n3[1], p.p_n3[2], p.p_z],
            r: p.r_n3.to_vec(),
            r_speed_units: p.r_speed_units,
            u_min: p.tau3_min.to_vec(),
            u_max: p.tau3_max.to_vec(),
            du_max: p.dtau3_max.to_vec(),
            max_iter: p.qp_max_iter,
            tol: p.qp_tol,
            backend: p.backend(),
        }
    }
}

/// One LMPC OCP: condensed into a QP over U(0..N), or (`qp.backend = 2`) solved on its stages.
pub struct Lmpc {
    pub spec: LmpcSpec,
    pub r_eff: Vec<f64>,
    cd: Condensed,
    /// The condensed H (empty with the stage-wise backend: `qp_data` builds it).
    h: DMatrix<f64>,
    /// The penalized increments dU(i)_j as rows over U, and their (stage i, channel j).
    d_pen: DMatrix<f64>,
    pen_rows: Vec<(usize, usize)>,
    g: DMatrix<f64>,
    solver: LmpcQp,
    /// Buffers of the per-sample linear terms (no allocation per sample).
    work: LinearWork,
}

/// The solver of an LMPC OCP: a condensed QP, or the OCP on its stages.
enum LmpcQp {
    Condensed(Qp),
    Stagewise(Box<StageOcp>),
}

/// The per-sample vectors of `Lmpc::linear_terms_into`: the output offset of f_hat, the weighted
/// free-response error, the projected previous input, q and h.
#[derive(Clone, Debug)]
struct LinearWork {
    off: Vec<f64>,
    e0: Vec<f64>,
    up: Vec<f64>,
    rd0: Vec<f64>,
    dr: Vec<f64>,
    q: DVector<f64>,
    hb: DVector<f64>,
    /// The stage-wise path's references y_ref(1..N) and offsets f(0..N-1), stacked.
    yr: Vec<f64>,
    fs: Vec<f64>,
}

impl Default for LinearWork {
    fn default() -> Self {
        Self {
            off: Vec::new(),
            e0: Vec::new(),
            up: Vec::new(),
            rd0: Vec::new(),
            dr: Vec::new(),
            q: DVector::zeros(0),
            hb: DVector::zeros(0),
            yr: Vec::new(),
            fs: Vec::new(),
        }
    }
}

impl Lmpc {
    /// How many independent QPs a solve is (the channels, where the backend splits them).
    pub fn blocks(&self) -> usize {
        match &self.solver {
            LmpcQp::Condensed(qp) => qp.blocks(),
            LmpcQp::Stagewise(ocp) => ocp.blocks(),
        }
    }

    pub fn nu(&self) -> usize {
        self.spec.b.ncols()
    }

    /// The QP's warm-start state (its active set; empty for clarabel), for the caller's snapshot.
    pub fn warm_start(&self) -> &[u16] {
        match &self.solver {
            LmpcQp::Condensed(qp) => qp.warm_start(),
            LmpcQp::Stagewise(ocp) => ocp.warm_start(),
        }
    }

    /// Restore the QP's warm-start state (from a snapshot).
    pub fn set_warm_start(&mut self, rows: &[u16]) {
        match &mut self.solver {
            LmpcQp::Condensed(qp) => qp.set_warm_start(rows),
            LmpcQp::Stagewise(ocp) => ocp.set_warm_start(rows),
        }
    }

    /// The previous input projected onto the input box (keeps the QP feasible: U = u_prev is).
    pub fn project_prev(&self, u_prev: &[f64]) -> Vec<f64> {
        u_prev.iter().enumerate().map(|(j, u)| u.clamp(self.spec.u_min[j], self.spec.u_max[j])).collect()
    }
}

#[cfg(test)]
mod tests;

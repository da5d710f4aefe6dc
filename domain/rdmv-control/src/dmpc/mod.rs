//! The DMPC (Section 3.1): one planar kinematic OCP per body, OCP 43 (MRT, cost 41) and
//! OCP 44 (HROV, cost 42), each condensed into a QP over the speed increments.
//!
//! The parts: `kinematics` (the model of eqs. 36-38 and the tracked outputs), `ocp` (the OCP
//! built, condensed or on its stages, and solved per sample), `condensing` (the per-sample
//! condensing in closed form, Remark 1), `virtual_speed` (the virtual speed laws, eqs. 45, 46).

mod condensing;
mod kinematics;
mod ocp;
mod virtual_speed;

pub use kinematics::{kinematic_ab, kinematic_step, tracked_c, Chi};
pub use virtual_speed::{trov_virtual_law, virtual_speed};

use crate::condense::{condense, gtwg};
use crate::qp::{Qp, QpBackend, QpSolver, StageOcp};
use condensing::Condensing;
use nalgebra::{DMatrix, DVector};

/// Setup of one DMPC OCP (43 or 44), as the parameters give it (`DmpcSpec::mrt`, `DmpcSpec::hrov`).
#[derive(Clone, Debug)]
pub struct DmpcSpec {
    /// Horizon N_l and period T_l.
    pub n: usize,
    pub t: f64,
    /// The weights Q (stages 1..N-1) and P (stage N) of eq. 41/42, one per tracked output: 4 for
    /// (x, y, psi, u) as printed, 5 with the sway speed v (equal lengths).
    pub q: Vec<f64>,
    pub p: Vec<f64>,
    /// The increment weights R.
    pub r: [f64; 3],
    /// The increment bounds U_max of eq. 35.
    pub u_max: [f64; 3],
    pub max_iter: u32,
    /// clarabel's gap and feasibility tolerance (the active set's accepted violation).
    pub tol: f64,
    /// The QP solver (`qp.backend`).
    pub backend: QpBackend,
}

impl DmpcSpec {
    /// OCP 43 of the MRT (cost 41) from the parameters; with `dmpc.mrt_sway` > 0 the sway speed
    /// (reference 0) is a fifth tracked output, weighted in units of the surge weights (our reading).
    pub fn mrt(p: &crate::params::ControlParams) -> Self {
        let (mut q, mut pw) = (p.q_l1.to_vec(), p.p_l1.to_vec());
        if p.dmpc_mrt_sway > 0.0 {
            q.push(p.dmpc_mrt_sway * p.q_l1[3]);
            pw.push(p.dmpc_mrt_sway * p.p_l1[3]);
        }
        Self::from_params(p, q, pw, p.r_l1, p.dnu1_max)
    }

    /// OCP 44 of the HROV (cost 42) from the parameters; with `dmpc.sync_sway` the sway
    /// synchronization speed is a fifth tracked output, weighted as the surge one (our reading).
    pub fn hrov(p: &crate::params::ControlParams) -> Self {
        let (mut q, mut pw) = (p.q_l3.to_vec(), p.p_l3.to_vec());
        if p.dmpc_sync_sway {
            q.push(p.q_l3[3]);
            pw.push(p.p_l3[3]);
        }
        Self::from_params(p, q, pw, p.r_l3, p.dnu3_max)
    }

    fn from_params(p: &crate::params::ControlParams, q: Vec<f64>, pw: Vec<f64>, r: [f64; 3], u_max: [f64; 3]) -> Self {
        DmpcSpec {
            n: p.n_l,
            t: p.t_l,
            q,
            p: pw,
            r,
            u_max,
            max_iter: p.qp_max_iter,
            tol: p.qp_tol,
            backend: p.backend(),
        }
    }

    /// The stacked weights W of the outputs y(1..N).
    pub(super) fn weights(&self) -> Vec<f64> {
        stacked_weights(self.n, &self.q, &self.p)
    }

    /// H of the condensed cost at the linearization heading psi (the generic `condense`; the
    /// construction's canonical H and pattern, and the reference the per-sample path is tested
    /// against).
    pub(super) fn hessian(&self, psi: f64) -> (DMatrix<f64>, crate::condense::Condensed) {
        let (a, b) = kinematic_ab(psi, self.t);
        let cd = condense(&a, &b, &tracked_c(self.q.len()), self.n);
        let mut h = gtwg(&cd.gamma, &self.weights());
        for i in 0..3 * self.n {
            h[(i, i)] += self.r[i % 3];
        }
        (h * 2.0, cd)
    }
}

/// One DMPC OCP (43 or 44): min sum_{i<N} |e(i)|_Q^2 + |U(i)|_R^2 + |e(N)|_P^2, |U(i)| <= U_max (eq. 35).
pub struct PlanarDmpc {
    spec: DmpcSpec,
    solver: DmpcQp,
    g: DMatrix<f64>,
    hb: DVector<f64>,
}

/// The solver of a DMPC OCP: a condensed QP with the buffers of its per-sample condensing, or the
/// OCP on its stages with its stacked references and (zero) offsets.
enum DmpcQp {
    Condensed { qp: Qp, work: Box<Condensing> },
    Stagewise { ocp: Box<StageOcp>, yr: Vec<f64>, offset: Vec<f64> },
}

impl PlanarDmpc {
    /// The QP's warm-start state (its active set; empty for clarabel), for the caller's snapshot.
    pub fn warm_start(&self) -> &[u16] {
        match &self.solver {
            DmpcQp::Condensed { qp, .. } => qp.warm_start(),
            DmpcQp::Stagewise { ocp, .. } => ocp.warm_start(),
        }
    }

    /// Restore the QP's warm-start state (from a snapshot).
    pub fn set_warm_start(&mut self, rows: &[u16]) {
        match &mut self.solver {
            DmpcQp::Condensed { qp, .. } => qp.set_warm_start(rows),
            DmpcQp::Stagewise { ocp, .. } => ocp.set_warm_start(rows),
        }
    }

    /// The QP backend in use.
    pub fn backend(&self) -> QpBackend {
        match &self.solver {
            DmpcQp::Condensed { qp, .. } => qp.backend(),
            DmpcQp::Stagewise { .. } => QpBackend::Riccati,
        }
    }

    /// How many independent QPs a solve is.
    pub fn blocks(&self) -> usize {
        match &self.solver {
            DmpcQp::Condensed { qp, .. } => qp.blocks(),
            DmpcQp::Stagewise { ocp, .. } => ocp.blocks(),
        }
    }

    /// Number of tracked outputs.
    pub fn ny(&self) -> usize {
        self.spec.q.len()
    }
}

/// The diagonal W of costs 41/42 stacked over the outputs y(1..N): `q` at stages 1..N-1, `p` at N.
fn stacked_weights(n: usize, q: &[f64], p: &[f64]) -> Vec<f64> {
    (0..n).flat_map(|i| if i + 1 == n { p.to_vec() } else { q.to_vec() }).collect()
}

#[cfg(test)]
mod tests;

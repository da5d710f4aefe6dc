//! OCP 43/44 built (condensed into a QP or on its stages) and solved per sample.

use super::{kinematic_ab, tracked_c, Chi, Condensing, DmpcQp, DmpcSpec, PlanarDmpc};
use crate::qp::{Qp, QpSolution, QpSolver, StageOcp, StageOcpData, StageOcpSpec};
use nalgebra::{DMatrix, DVector};

impl PlanarDmpc {
    /// The OCP of `spec`, its QP solved by `spec.backend`. The active set solves it as two QPs
    /// (`Qp::new` finds them in H's pattern): the yaw increments dw decouple from (du, dv) in H
    /// at every heading (eq. 38: psi and r are moved by w alone, x, y, u, v by u and v alone) and
    /// the bounds are per variable, so the (du, dv) block (2N variables, refactorized per sample:
    /// it depends on psi) and the dw block (N, constant: factorized once) are independent QPs.
    pub fn new(spec: DmpcSpec) -> Self {
        assert!(spec.q.len() == spec.p.len() && (4..=5).contains(&spec.q.len()), "4 or 5 tracked outputs");
        let (n, nv) = (spec.n, 3 * spec.n);
        let mut g = DMatrix::zeros(2 * nv, nv);
        g.view_mut((0, 0), (nv, nv)).fill_with_identity();
        g.view_mut((nv, 0), (nv, nv)).copy_from(&(-DMatrix::<f64>::identity(nv, nv)));
        let hb = DVector::from_fn(2 * nv, |i, _| spec.u_max[i % 3]);
        if spec.backend.stagewise() {
            // on its stages: chi(i+1) = A(psi) chi(i) + B(psi) U(i) (eq. 37), the tracked outputs
            // weighted Q at stages 1..N-1 and P at N, U weighted R, G's box rows; A's and B's
            // nonzeros over every heading split (x, y, u, v | du, dv) from (psi, r | dw)
            let (mut ap, mut bp) = (DMatrix::zeros(6, 6), DMatrix::zeros(6, 3));
            for psi in [0.0, 0.3, 0.7, 1.3, 2.1, 2.9, -0.5, -1.7, -2.6] {
                let (a, b) = kinematic_ab(psi, spec.t);
                ap += a.abs();
                bp += b.abs();
            }
            let ocp = StageOcp::new(StageOcpSpec {
                n,
                c: tracked_c(spec.q.len()),
                w_mid: spec.q.clone(),
                w_end: spec.p.clone(),
                r_input: spec.r.to_vec(),
                rate: None,
                a_pattern: ap,
                b_pattern: bp,
                max_iter: spec.max_iter,
                tol: spec.tol,
            });
            let solver = DmpcQp::Stagewise { ocp: Box::new(ocp), yr: Vec::new(), offset: vec![0.0; 6 * n] };
            return Self { spec, solver, g, hb };
        }
        let canonical_h = spec.hessian(0.0).0;
        // H's structural pattern over every heading (Remark 1: H depends on psi through J(psi));
        // the entries are trigonometric polynomials in psi, so their union of nonzeros over a few
        // generic headings is the structure (dw couples only with itself: the yaw rows)
        let mut pattern = canonical_h.abs();
        for psi in [0.3, 0.7, 1.3, 2.1, 2.9, -0.5, -1.7, -2.6] {
            pattern += spec.hessian(psi).0.abs();
        }
        let qp = Qp::new(spec.backend, nv, &g, Some(&pattern), &canonical_h, spec.max_iter, spec.tol);
        let work = Box::new(Condensing::new(n, spec.t, &spec.q, &spec.p, &spec.r));
        Self { spec, solver: DmpcQp::Condensed { qp, work }, g, hb }
    }

    /// The condensed cost 1/2 U'HU + q'U of eq. 41/42 at chi0 (linearized at its psi) for refs,
    /// through the generic `condense` (allocating; the reference of `Condensing::cost`).
    #[cfg(test)]
    pub(super) fn cost_reference<R: AsRef<[f64]>>(&self, chi0: &Chi, refs: &[R]) -> (DMatrix<f64>, DVector<f64>) {
        let (h, cd) = self.spec.hessian(chi0[2]);
        let w = self.spec.weights();
        let ny = self.ny();
        let x0 = DVector::from_row_slice(chi0);
        let r = DVector::from_iterator(ny * self.spec.n, refs.iter().flat_map(|r| r.as_ref()[..ny].iter().copied()));
        let mut e0 = &cd.phi * x0 - r;
        for (i, v) in e0.iter_mut().enumerate() {
            *v *= w[i];
        }
        let q = cd.gamma.transpose() * e0 * 2.0;
        (h, q)
    }

    /// Solve for the increments U(0..N) from chi(0) = chi0, linearized at chi0's psi, tracking
    /// refs[i-1] = (x, y, psi, u[, v]) at i = 1..N (at least `ny` entries each). Returns the plan
    /// and the raw solution.
    pub fn solve<R: AsRef<[f64]>>(&mut self, chi0: &Chi, refs: &[R]) -> (Vec<[f64; 3]>, QpSolution) {
        assert_eq!(refs.len(), self.spec.n);
        let sol = match &mut self.solver {
            DmpcQp::Condensed { qp, work } => {
                work.cost(chi0, refs);
                qp.solve(&work.h, &work.qv, &self.hb)
            }
            DmpcQp::Stagewise { ocp, yr, offset } => {
                // a new sample: its stage i is the last one's i + 1
                ocp.shift_warm_start();
                let ny = self.spec.q.len();
                yr.clear();
                for r in refs {
                    yr.extend_from_slice(&r.as_ref()[..ny]);
                }
                let (a, b) = kinematic_ab(chi0[2], self.spec.t);
                ocp.solve(&StageOcpData {
                    a: &a,
                    b: &b,
                    x0: chi0,
                    u_prev: &[],
                    y_ref: yr,
                    offset,
                    hb: self.hb.as_slice(),
                })
            }
        };
        let plan = (0..self.spec.n).map(|i| [sol.x[3 * i], sol.x[3 * i + 1], sol.x[3 * i + 2]]).collect();
        (plan, sol)
    }

    /// The QP data of the last call's shape, for tests: (H, q, G, h) at chi0/refs.
    pub fn qp_data<R: AsRef<[f64]>>(
        &self,
        chi0: &Chi,
        refs: &[R],
    ) -> (DMatrix<f64>, DVector<f64>, DMatrix<f64>, DVector<f64>) {
        let s = &self.spec;
        let mut w = Condensing::new(s.n, s.t, &s.q, &s.p, &s.r);
        w.cost(chi0, refs);
        (w.h, w.qv, self.g.clone(), self.hb.clone())
    }
}

//! OCP 55/58 built from its specification: the condensed H (cost 53/56, hold rows), G (54/57), or the stages.

use super::{LinearWork, Lmpc, LmpcQp, LmpcSpec};
use crate::condense::{condense, gtwg};
use crate::qp::{Qp, QpBackend, StageOcp, StageOcpSpec};
use nalgebra::DMatrix;

impl Lmpc {
    pub fn new(spec: LmpcSpec) -> Self {
        let (n, nu) = (spec.n, spec.b.ncols());
        let nv = n * nu;
        let cd = condense(&spec.a, &spec.b, &spec.c, n);
        let r_eff: Vec<f64> = (0..nu)
            .map(|j| if spec.r_speed_units { spec.r[j] * spec.b.column(j).norm_squared() } else { spec.r[j] })
            .collect();
        // rows i = 0..N-2 of dU(i) = U(i) - U(i-1), U(-1) = previous input (cost 53/56)
        let npen = n.saturating_sub(1);
        let mut d_pen = DMatrix::zeros(npen * nu, nv);
        // rows i = 0..N-1 for the increment constraint (54/57)
        let mut d_all = DMatrix::zeros(nv, nv);
        for i in 0..n {
            for j in 0..nu {
                d_all[(i * nu + j, i * nu + j)] = 1.0;
                if i > 0 {
                    d_all[(i * nu + j, (i - 1) * nu + j)] = -1.0;
                }
            }
        }
        d_pen.copy_from(&d_all.rows(0, npen * nu));
        let mut pen_rows: Vec<(usize, usize)> = (0..npen * nu).map(|k| (k / nu, k % nu)).collect();
        let w: Vec<f64> = (0..n).flat_map(|i| if i + 1 == n { spec.p.clone() } else { spec.q.clone() }).collect();
        let rbar: Vec<f64> = (0..npen * nu).map(|k| r_eff[k % nu]).collect();
        // the stage-wise backend needs no condensed H (O(N^3) to build)
        let stagewise = spec.backend.stagewise();
        let mut h = if stagewise { DMatrix::zeros(0, 0) } else { (gtwg(&cd.gamma, &w) + gtwg(&d_pen, &rbar)) * 2.0 };
        // A channel whose last input U(N-1)_j reaches no tracked output within the horizon (TN2:
        // torque -> r -> delta one period later; FZ: thrust -> w -> z) is left out of cost 53/56,
        // which penalizes dU(i) for i <= N-2 only: H is singular there and the OCP's optimal set
        // a segment along U(N-1)_j, on which nothing else depends (U(N-1)_j = U(N-2)_j is always
        // feasible and costs nothing). For the active set, which needs H strictly positive
        // definite, the point that holds the input is selected by the channel's increment weight
        // on dU(N-1)_j: the same optimal value and U(0..N-2). clarabel (interior point) solves
        // the singular H as printed and picks a point of the segment itself; giving it the hold
        // term too changed its closed loop only in the 5th digit under Gauss-Seidel, but moved
        // the Jacobi loop near its stability margin (OcdRan seed 2 no longer left the path), so
        // clarabel's QPs stay as they were (CONTROLLER.md, "QP backends").
        // (H's diagonal at U(N-1)_j: a sum of nonnegative terms, zero iff Gamma's column is, where
        // weighted: dU(i) for i <= N-2 does not involve U(N-1))
        let free: Vec<usize> = (0..nu)
            .filter(|&j| {
                let c = (n - 1) * nu + j;
                if stagewise {
                    (0..cd.gamma.nrows()).all(|r| cd.gamma[(r, c)] * w[r] * cd.gamma[(r, c)] == 0.0)
                } else {
                    h[(c, c)] == 0.0
                }
            })
            .collect();
        if spec.backend != QpBackend::Clarabel && !free.is_empty() {
            let mut extra = DMatrix::zeros(free.len(), nv);
            for (r, &j) in free.iter().enumerate() {
                extra.row_mut(r).copy_from(&d_all.row((n - 1) * nu + j));
                pen_rows.push((n - 1, j));
            }
            let wx: Vec<f64> = free.iter().map(|&j| r_eff[j]).collect();
            if !stagewise {
                h += gtwg(&extra, &wx) * 2.0;
            }
            d_pen = DMatrix::from_fn(pen_rows.len(), nv, |r, c| {
                if r < npen * nu {
                    d_pen[(r, c)]
                } else {
                    extra[(r - npen * nu, c)]
                }
            });
        }
        // G = [I; -I; D; -D] with D the increment rows i = 1..N-1: the increment from the applied
        // input (i = 0) bounds U(0) alone, so it is merged into U(0)'s box rows (same feasible set,
        // 2 nu rows fewer)
        let ninc = nv - nu;
        let mut g = DMatrix::zeros(2 * nv + 2 * ninc, nv);
        g.view_mut((0, 0), (nv, nv)).fill_with_identity();
        g.view_mut((nv, 0), (nv, nv)).copy_from(&(-DMatrix::<f64>::identity(nv, nv)));
        g.view_mut((2 * nv, 0), (ninc, nv)).copy_from(&d_all.rows(nu, ninc));
        g.view_mut((2 * nv + ninc, 0), (ninc, nv)).copy_from(&(-d_all.rows(nu, ninc)));
        // H is constant: its own nonzeros are the pattern (with the diagonal A, B of eqs. 28-29
        // the input channels decouple, H is block diagonal per channel after permutation). The
        // active set then solves the OCP as nu independent QPs, one per channel j over the
        // variables U(i)_j = x[i nu + j] (G's rows each bound one channel), when H and G show it;
        // clarabel solves the whole QP (`Qp::new` finds the channels from H's and G's pattern)
        //
        // The stage-wise backend: the same OCP on its stages, x(i+1) = A x(i) + B U(i) + f(i), the
        // outputs' weights Q (stages 1..N-1) and P (N), the increment weights of the penalized
        // rows (`pen_rows`, the hold rows included), G's rows from the same h; the channels are
        // its blocks (A, B and C couple no two)
        let solver = if stagewise {
            let mut rate = vec![0.0; nv];
            for &(i, j) in &pen_rows {
                rate[i * nu + j] = r_eff[j];
            }
            LmpcQp::Stagewise(Box::new(StageOcp::new(StageOcpSpec {
                n,
                c: spec.c.clone(),
                w_mid: spec.q.clone(),
                w_end: spec.p.clone(),
                r_input: vec![0.0; nu],
                rate: Some(rate),
                a_pattern: spec.a.clone(),
                b_pattern: spec.b.clone(),
                max_iter: spec.max_iter,
                tol: spec.tol,
            })))
        } else {
            LmpcQp::Condensed(Qp::new(spec.backend, nv, &g, Some(&h), &h, spec.max_iter, spec.tol))
        };
        Self { spec, r_eff, cd, h, d_pen, pen_rows, g, solver, work: LinearWork::default() }
    }

    /// The condensed H (the stage-wise backend's built here: 2 (Gamma' W Gamma + D' R D)).
    pub(super) fn hessian(&self) -> DMatrix<f64> {
        if self.h.nrows() > 0 {
            return self.h.clone();
        }
        let n = self.spec.n;
        let w: Vec<f64> =
            (0..n).flat_map(|i| if i + 1 == n { self.spec.p.clone() } else { self.spec.q.clone() }).collect();
        let rbar: Vec<f64> = self.pen_rows.iter().map(|&(_, j)| self.r_eff[j]).collect();
        (gtwg(&self.cd.gamma, &w) + gtwg(&self.d_pen, &rbar)) * 2.0
    }
}

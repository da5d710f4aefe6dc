//! The per-sample linear terms of OCP 55/58: q of cost 53/56 and h of constraint 54/57.

use super::{LinearWork, Lmpc};
use nalgebra::{DMatrix, DVector};

impl Lmpc {
    /// QP data (H, q, G, h) of OCP 55/58 at X(0) = x0, f_hat, output reference y_ref, previous input.
    pub fn qp_data(
        &self,
        x0: &[f64],
        f_hat: &[f64],
        y_ref: &[f64],
        u_prev: &[f64],
    ) -> (DMatrix<f64>, DVector<f64>, DMatrix<f64>, DVector<f64>) {
        let (q, hb) = self.linear_terms(x0, f_hat, y_ref, u_prev);
        (self.hessian(), q, self.g.clone(), hb)
    }

    pub(super) fn linear_terms(
        &self,
        x0: &[f64],
        f_hat: &[f64],
        y_ref: &[f64],
        u_prev: &[f64],
    ) -> (DVector<f64>, DVector<f64>) {
        let mut w = LinearWork::default();
        self.held_offset(f_hat, &mut w.off);
        self.linear_terms_into(x0, y_ref, u_prev, &mut w);
        (w.q, w.hb)
    }

    /// The stacked output offset Psi f of f_hat held over the horizon (eq. 52), summed as
    /// nalgebra's matrix-vector product (column 0 first, then the others added in order).
    pub(super) fn held_offset(&self, f_hat: &[f64], off: &mut Vec<f64>) {
        let psi = self.cd.psi.as_slice();
        let nr = self.cd.psi.nrows();
        off.clear();
        off.extend((0..nr).map(|r| {
            let mut v = psi[r] * f_hat[0];
            for (l, f) in f_hat.iter().enumerate().take(self.cd.psi.ncols()).skip(1) {
                v += psi[r + l * nr] * f;
            }
            v
        }));
    }

    /// As `linear_terms`, with the stacked output offset of f_hat (Psi f held, or Psi_stage F).
    pub(super) fn linear_terms_offset(
        &self,
        x0: &[f64],
        offset: DVector<f64>,
        y_ref: &[f64],
        u_prev: &[f64],
    ) -> (DVector<f64>, DVector<f64>) {
        let mut w = LinearWork { off: offset.as_slice().to_vec(), ..LinearWork::default() };
        self.linear_terms_into(x0, y_ref, u_prev, &mut w);
        (w.q, w.hb)
    }

    /// q and h (in `w.q`, `w.hb`) of OCP 55/58 at X(0) = x0 with the output offset `w.off`, the
    /// output reference y_ref and the previous input: the cost's linear term
    /// q = 2 Gamma' W (Phi x0 + offset - y_ref) - 2 D' R dU(-1) (cost 53/56) and the rows of
    /// constraint 54/57. The matrix-vector products are summed in nalgebra's order (column 0
    /// first, the others added in order), as before they were written out, without allocating.
    pub(super) fn linear_terms_into(&self, x0: &[f64], y_ref: &[f64], u_prev: &[f64], w: &mut LinearWork) {
        let (n, nu) = (self.spec.n, self.nu());
        let nv = n * nu;
        let ny = self.spec.c.nrows();
        let nx = self.cd.phi.ncols();
        self.bounds_into(u_prev, w);
        let up = &w.up;
        let nr = n * ny;
        let phi = self.cd.phi.as_slice();
        w.e0.clear();
        for i in 0..n {
            let wt = if i + 1 == n { &self.spec.p } else { &self.spec.q };
            for (o, (y, wo)) in (0..ny).zip(y_ref.iter().zip(wt)) {
                let r = i * ny + o;
                let mut v = phi[r] * x0[0];
                for (l, x) in x0.iter().enumerate().take(nx).skip(1) {
                    v += phi[r + l * nr] * x;
                }
                let e = v + w.off[r] - y;
                w.e0.push(e * wo);
            }
        }
        if w.q.len() != nv {
            w.q = DVector::zeros(nv);
        }
        crate::condense::tr_mul_vec(self.cd.gamma.as_slice(), nr, &w.e0, w.q.as_mut_slice());
        w.q.as_mut_slice().iter_mut().for_each(|v| *v *= 2.0);
        if !self.pen_rows.is_empty() {
            // dU(0) = U(0) - U(-1): its rows carry the previous input
            let np = self.pen_rows.len();
            w.rd0.clear();
            w.rd0.extend(self.pen_rows.iter().map(|&(i, j)| if i == 0 { self.r_eff[j] * up[j] } else { 0.0 }));
            w.dr.resize(nv, 0.0);
            crate::condense::tr_mul_vec(self.d_pen.as_slice(), np, &w.rd0, &mut w.dr);
            for (q, v) in w.q.as_mut_slice().iter_mut().zip(&w.dr) {
                *q -= v * 2.0;
            }
        }
    }

    /// The projected previous input (`w.up`) and h of constraint 54/57 (`w.hb`).
    pub(super) fn bounds_into(&self, u_prev: &[f64], w: &mut LinearWork) {
        let (n, nu) = (self.spec.n, self.nu());
        let nv = n * nu;
        w.up.clear();
        w.up.extend(u_prev.iter().enumerate().map(|(j, u)| u.clamp(self.spec.u_min[j], self.spec.u_max[j])));
        let up = &w.up;
        // rows as in `new`: box (U(0)'s intersected with |U(0) - U(-1)| <= dU_max), then the
        // increments i = 1..N-1
        let ninc = nv - nu;
        if w.hb.len() != 2 * nv + 2 * ninc {
            w.hb = DVector::zeros(2 * nv + 2 * ninc);
        }
        let hb = &mut w.hb;
        for k in 0..nv {
            let j = k % nu;
            let (lo, hi, du) = (self.spec.u_min[j], self.spec.u_max[j], self.spec.du_max[j]);
            if k < nu {
                hb[k] = hi.min(up[j] + du);
                hb[nv + k] = -lo.max(up[j] - du);
            } else {
                hb[k] = hi;
                hb[nv + k] = -lo;
                hb[2 * nv + k - nu] = du;
                hb[2 * nv + ninc + k - nu] = du;
            }
        }
    }
}

//! The LMPC OCPs of Section 3.3: OCP 55 (TROV, cost 53, constraint 54) and OCP 58 (HROV,
//! cost 56, constraint 57) with the transition model eq. 52, f_hat held over the horizon
//! (computed once per horizon), condensed into a QP over the inputs U(0..N); or, as an option
//! (`lmpc.fhat_per_stage`), with f_hat evaluated along the predicted trajectory by sequential QPs.
//! The nominal MPC uses the same OCP with f_hat replaced by the nominal g of eq. 78.

use crate::condense::{condense, gtwg, Condensed};
use crate::qp::{Qp, QpBackend, QpSolution, QpSolver, StageOcp, StageOcpData, StageOcpSpec};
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

    /// How many independent QPs a solve is (the channels, where the backend splits them).
    pub fn blocks(&self) -> usize {
        match &self.solver {
            LmpcQp::Condensed(qp) => qp.blocks(),
            LmpcQp::Stagewise(ocp) => ocp.blocks(),
        }
    }

    /// The condensed H (the stage-wise backend's built here: 2 (Gamma' W Gamma + D' R D)).
    fn hessian(&self) -> DMatrix<f64> {
        if self.h.nrows() > 0 {
            return self.h.clone();
        }
        let n = self.spec.n;
        let w: Vec<f64> =
            (0..n).flat_map(|i| if i + 1 == n { self.spec.p.clone() } else { self.spec.q.clone() }).collect();
        let rbar: Vec<f64> = self.pen_rows.iter().map(|&(_, j)| self.r_eff[j]).collect();
        (gtwg(&self.cd.gamma, &w) + gtwg(&self.d_pen, &rbar)) * 2.0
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

    fn linear_terms(&self, x0: &[f64], f_hat: &[f64], y_ref: &[f64], u_prev: &[f64]) -> (DVector<f64>, DVector<f64>) {
        let mut w = LinearWork::default();
        self.held_offset(f_hat, &mut w.off);
        self.linear_terms_into(x0, y_ref, u_prev, &mut w);
        (w.q, w.hb)
    }

    /// The stacked output offset Psi f of f_hat held over the horizon (eq. 52), summed as
    /// nalgebra's matrix-vector product (column 0 first, then the others added in order).
    fn held_offset(&self, f_hat: &[f64], off: &mut Vec<f64>) {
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
    fn linear_terms_offset(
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
    fn linear_terms_into(&self, x0: &[f64], y_ref: &[f64], u_prev: &[f64], w: &mut LinearWork) {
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
    fn bounds_into(&self, u_prev: &[f64], w: &mut LinearWork) {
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

    /// Solve OCP 55/58; returns the input plan U(0..N) and the raw solution.
    pub fn solve(&mut self, x0: &[f64], f_hat: &[f64], y_ref: &[f64], u_prev: &[f64]) -> (Vec<Vec<f64>>, QpSolution) {
        let mut w = std::mem::take(&mut self.work);
        let sol = match &mut self.solver {
            LmpcQp::Condensed(_) => {
                self.held_offset(f_hat, &mut w.off);
                self.linear_terms_into(x0, y_ref, u_prev, &mut w);
                let LmpcQp::Condensed(qp) = &mut self.solver else { unreachable!() };
                qp.solve(&self.h, &w.q, &w.hb)
            }
            LmpcQp::Stagewise(ocp) => {
                // a new sample: its stage i is the last one's i + 1
                ocp.shift_warm_start();
                w.fs.clear();
                for _ in 0..self.spec.n {
                    w.fs.extend_from_slice(f_hat);
                }
                self.solve_stagewise(x0, y_ref, u_prev, &mut w)
            }
        };
        self.work = w;
        let nu = self.nu();
        let plan = (0..self.spec.n).map(|i| sol.x[i * nu..(i + 1) * nu].to_vec()).collect();
        (plan, sol)
    }

    /// Solve OCP 55/58 with a stage-varying f_hat: X(i+1) = A X(i) + B U(i) + f(i), i = 0..N-1
    /// (eq. 52 with f_hat(s(i|k)) per stage); `f_stages` holds N vectors of length nx.
    pub fn solve_stages(
        &mut self,
        x0: &[f64],
        f_stages: &[Vec<f64>],
        y_ref: &[f64],
        u_prev: &[f64],
    ) -> (Vec<Vec<f64>>, QpSolution) {
        let fs: Vec<f64> = f_stages.iter().flat_map(|f| f.iter().copied()).collect();
        self.solve_stages_flat(x0, &fs, y_ref, u_prev)
    }

    /// `solve_stages` with the offsets stacked (f(i) at `fs[i nx..]`).
    fn solve_stages_flat(
        &mut self,
        x0: &[f64],
        fs: &[f64],
        y_ref: &[f64],
        u_prev: &[f64],
    ) -> (Vec<Vec<f64>>, QpSolution) {
        let sol = match &self.solver {
            LmpcQp::Condensed(_) => {
                let fs = DVector::from_row_slice(fs);
                let (q, hb) = self.linear_terms_offset(x0, &self.cd.psi_stage * fs, y_ref, u_prev);
                let LmpcQp::Condensed(qp) = &mut self.solver else { unreachable!() };
                qp.solve(&self.h, &q, &hb)
            }
            LmpcQp::Stagewise(_) => {
                let mut w = std::mem::take(&mut self.work);
                w.fs.clear();
                w.fs.extend_from_slice(fs);
                let sol = self.solve_stagewise(x0, y_ref, u_prev, &mut w);
                self.work = w;
                sol
            }
        };
        let nu = self.nu();
        let plan = (0..self.spec.n).map(|i| sol.x[i * nu..(i + 1) * nu].to_vec()).collect();
        (plan, sol)
    }

    /// The stage-wise solve with the offsets f(0..N-1) in `w.fs`: x(i+1) = A x(i) + B U(i) + f(i),
    /// the constant output reference y_ref, the rows' h of `bounds_into`.
    fn solve_stagewise(&mut self, x0: &[f64], y_ref: &[f64], u_prev: &[f64], w: &mut LinearWork) -> QpSolution {
        self.bounds_into(u_prev, w);
        w.yr.clear();
        for _ in 0..self.spec.n {
            w.yr.extend_from_slice(y_ref);
        }
        let LmpcQp::Stagewise(ocp) = &mut self.solver else { unreachable!("the stage-wise backend") };
        ocp.solve(&StageOcpData {
            a: &self.spec.a,
            b: &self.spec.b,
            x0,
            u_prev: &w.up,
            y_ref: &w.yr,
            offset: &w.fs,
            hb: w.hb.as_slice(),
        })
    }

    /// The predicted states X(0..N-1) of a plan under the stage-varying model of eq. 52.
    pub fn rollout(&self, x0: &[f64], f_stages: &[Vec<f64>], plan: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let nx = x0.len();
        let fs: Vec<f64> = f_stages.iter().flatten().copied().collect();
        let mut xs = Vec::new();
        self.rollout_into(x0, &fs, plan, &mut xs);
        xs.chunks(nx).map(|c| c.to_vec()).collect()
    }

    /// `rollout` into one stacked buffer (X(i) at `xs[i nx..]`; the offsets f(i) stacked alike),
    /// without allocating: each product summed over the columns in order, as nalgebra's
    /// matrix-vector product (A X + B U, then + f).
    fn rollout_into(&self, x0: &[f64], fs: &[f64], plan: &[Vec<f64>], xs: &mut Vec<f64>) {
        let (nx, nu) = (x0.len(), self.nu());
        let (a, b) = (self.spec.a.as_slice(), self.spec.b.as_slice());
        xs.clear();
        xs.extend_from_slice(x0);
        for (i, u) in plan.iter().enumerate().take(plan.len().saturating_sub(1)) {
            let x = i * nx;
            for r in 0..nx {
                let mut ax = a[r] * xs[x];
                for c in 1..nx {
                    ax += a[r + c * nx] * xs[x + c];
                }
                let mut bu = b[r] * u[0];
                for (c, uc) in u.iter().enumerate().take(nu).skip(1) {
                    bu += b[r + c * nx] * uc;
                }
                xs.push(ax + bu + fs[i * nx + r]);
            }
        }
    }

    /// The per-stage reading of eq. 52 (`lmpc.fhat_per_stage = 1`): starting from the held
    /// solve's plan (`plan`, `sol`, solved with `f_held` at every stage), evaluate f_hat at the
    /// predicted s(i|k) = (X(i|k), U(i|k)) along the plan, re-solve with it, and repeat at most
    /// `max_resolves` times, stopping when f_hat along the trajectory moved by less than `tol`
    /// (inf-norm). A re-solve that fails (status not usable, or a non-finite input) or a
    /// non-finite f_hat ends the iteration with the last usable plan. The returned solution's
    /// time and iterations are summed over all the solves; `resolves` counts the re-solves.
    #[allow(clippy::too_many_arguments)]
    pub fn refine_per_stage(
        &mut self,
        x0: &[f64],
        f_held: &[f64],
        f_hat: &dyn Fn(&[f64], &mut [f64]),
        y_ref: &[f64],
        u_prev: &[f64],
        plan: Vec<Vec<f64>>,
        sol: QpSolution,
        max_resolves: u32,
        tol: f64,
    ) -> PerStage {
        let n = self.spec.n;
        let nx = self.spec.a.nrows();
        let (mut plan, mut sol) = (plan, sol);
        let (mut seconds, mut iterations) = (sol.seconds, sol.iterations);
        // f(i) stacked (n x nx), the predicted states, the query s(i|k) = (X(i|k), U(i|k))
        let mut fs: Vec<f64> = (0..n).flat_map(|_| f_held.iter().copied()).collect();
        let (mut xs, mut next, mut query) = (Vec::with_capacity(n * nx), vec![0.0; n * nx], Vec::new());
        let mut resolves = 0;
        for _ in 0..max_resolves {
            self.rollout_into(x0, &fs, &plan, &mut xs);
            for i in 0..n {
                query.clear();
                query.extend_from_slice(&xs[i * nx..(i + 1) * nx]);
                query.extend_from_slice(&plan[i]);
                f_hat(&query, &mut next[i * nx..(i + 1) * nx]);
            }
            if next.iter().any(|v| !v.is_finite()) {
                break;
            }
            let moved = fs.iter().zip(&next).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            if moved < tol {
                break;
            }
            let (p2, s2) = self.solve_stages_flat(x0, &next, y_ref, u_prev);
            seconds += s2.seconds;
            iterations += s2.iterations;
            resolves += 1;
            if !s2.status.usable() || p2.iter().flatten().any(|v| !v.is_finite()) {
                break;
            }
            std::mem::swap(&mut fs, &mut next);
            plan = p2;
            sol = s2;
        }
        sol.seconds = seconds;
        sol.iterations = iterations;
        PerStage { plan, sol, resolves, f0: fs[..nx].to_vec() }
    }

    /// Predicted outputs y(1..N) of a plan (for tests and diagnostics).
    pub fn predict(&self, x0: &[f64], f_hat: &[f64], plan: &[Vec<f64>]) -> Vec<f64> {
        let u = DVector::from_iterator(plan.len() * self.nu(), plan.iter().flat_map(|p| p.iter().copied()));
        let y = &self.cd.phi * DVector::from_row_slice(x0)
            + &self.cd.gamma * u
            + &self.cd.psi * DVector::from_row_slice(f_hat);
        y.iter().copied().collect()
    }
}

/// The outcome of the per-stage (sequential-QP) reading of eq. 52.
#[derive(Clone, Debug)]
pub struct PerStage {
    /// The plan of the last usable solve.
    pub plan: Vec<Vec<f64>>,
    /// Its solution, with `seconds` and `iterations` summed over every solve.
    pub sol: QpSolution,
    /// Re-solves after the held solve.
    pub resolves: u32,
    /// f_hat at stage 0 used by the returned plan.
    pub f0: Vec<f64>,
}

/// The safe input after a failed solve: the previous plan shifted by one step (else the last
/// input), clamped to the box and to the increment bound around the last input.
pub fn fallback_input(
    prev_plan: Option<&[Vec<f64>]>,
    u_last: &[f64],
    u_min: &[f64],
    u_max: &[f64],
    du_max: &[f64],
) -> Vec<f64> {
    let cand: Vec<f64> = match prev_plan {
        Some(p) if p.len() > 1 => p[1].clone(),
        _ => u_last.to_vec(),
    };
    cand.iter()
        .enumerate()
        .map(|(j, &c)| {
            let c = if c.is_finite() { c } else { u_last[j] };
            let lo = (u_last[j] - du_max[j]).max(u_min[j]);
            let hi = (u_last[j] + du_max[j]).min(u_max[j]);
            if lo <= hi {
                c.clamp(lo, hi)
            } else {
                u_last[j].clamp(u_min[j], u_max[j])
            }
        })
        .collect()
}

/// The LMPC's input (eqs. 55/58): the accepted plan's first input clamped to the bounds, the plan
/// kept; or, with no plan, the fallback input from the previous plan, which is shifted by one.
pub fn lmpc_input(
    kept: &mut Option<Vec<Vec<f64>>>,
    plan: Option<Vec<Vec<f64>>>,
    last: &[f64],
    lo: &[f64],
    hi: &[f64],
    du: &[f64],
) -> Vec<f64> {
    match plan {
        Some(plan) => {
            let u = clamp_input(&plan[0], last, lo, hi, du);
            *kept = Some(plan);
            u
        }
        None => {
            let u = fallback_input(kept.as_deref(), last, lo, hi, du);
            *kept = kept.take().map(shift_plan);
            u
        }
    }
}

/// The solver output clamped to the box and to the increment bound around the last input
/// (interior-point solutions can sit a hair outside).
pub(crate) fn clamp_input(u: &[f64], last: &[f64], lo: &[f64], hi: &[f64], du: &[f64]) -> Vec<f64> {
    let lastc: Vec<f64> = last.iter().enumerate().map(|(j, v)| v.clamp(lo[j], hi[j])).collect();
    u.iter()
        .enumerate()
        .map(|(j, &v)| {
            let a = (lastc[j] - du[j]).max(lo[j]);
            let b = (lastc[j] + du[j]).min(hi[j]);
            v.clamp(a.min(b), b.max(a))
        })
        .collect()
}

pub(crate) fn shift_plan(mut plan: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    if plan.len() > 1 {
        plan.remove(0);
        let last = plan.last().cloned().unwrap_or_default();
        plan.push(last);
    }
    plan
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{ControlParams, Variant};

    /// The allocating formulation the written-out linear terms replace (nalgebra products).
    fn reference(l: &Lmpc, x0: &[f64], f_hat: &[f64], y_ref: &[f64], u_prev: &[f64]) -> DVector<f64> {
        let (n, nu) = (l.spec.n, l.nu());
        let ny = l.spec.c.nrows();
        let up = l.project_prev(u_prev);
        let offset = &l.cd.psi * DVector::from_row_slice(f_hat);
        let yr = DVector::from_fn(n * ny, |k, _| y_ref[k % ny]);
        let mut e0 = &l.cd.phi * DVector::from_row_slice(x0) + offset - yr;
        for (k, v) in e0.iter_mut().enumerate() {
            *v *= if k / ny + 1 == n { l.spec.p[k % ny] } else { l.spec.q[k % ny] };
        }
        let mut q = l.cd.gamma.transpose() * e0 * 2.0;
        let rd0 = DVector::from_iterator(
            l.pen_rows.len(),
            l.pen_rows.iter().map(|&(i, j)| if i == 0 { l.r_eff[j] * up[j] } else { 0.0 }),
        );
        q -= l.d_pen.transpose() * rd0 * 2.0;
        let _ = nu;
        q
    }

    /// q of OCP 55/58 (both backends' H: the active set's extra hold rows) bit for bit that of
    /// the nalgebra formulation.
    #[test]
    fn linear_terms_are_the_nalgebra_ones_bit_for_bit() {
        let p = ControlParams::defaults(Variant::Lmpc);
        let pp = rdmv_model::params::PlantParams::default();
        for backend in crate::qp::QpBackend::ALL {
            let p = p.clone().with_backend(backend);
            let (a2, b2) = rdmv_model::nominal::trov_ab(&pp, p.t_n);
            let (a3, b3) = rdmv_model::nominal::hrov_ab(&pp, p.t_n);
            let dm = |m: &dyn Fn(usize, usize) -> f64, r, c| DMatrix::from_fn(r, c, m);
            let sel =
                |rows: &[usize], nx| DMatrix::from_fn(rows.len(), nx, |i, j| if rows[i] == j { 1.0 } else { 0.0 });
            let l2 = Lmpc::new(LmpcSpec::trov(
                &p,
                dm(&|i, j| a2[(i, j)], 4, 4),
                dm(&|i, j| b2[(i, j)], 4, 3),
                sel(&[0, 1, 3], 4),
            ));
            let l3 = Lmpc::new(LmpcSpec::hrov(
                &p,
                dm(&|i, j| a3[(i, j)], 5, 5),
                dm(&|i, j| b3[(i, j)], 5, 4),
                sel(&[0, 1, 2, 4], 5),
            ));
            // the active set solves OCP 55/58 per input channel, clarabel the whole QP
            let split = backend != crate::qp::QpBackend::Clarabel;
            assert_eq!((l2.blocks(), l3.blocks()), if split { (3, 4) } else { (1, 1) }, "{backend:?}");
            for k in 0..20 {
                let s = k as f64;
                let x2 = [1.0 + 0.01 * s, -0.02 * s, 0.003 - 1e-4 * s, 0.1 * (0.3 * s).sin()];
                let f2 = [1e-3 * s, -2e-4, 3e-5 * s, -1e-3];
                let (q2, _) =
                    l2.linear_terms(&x2, &f2, &[1.0, 0.01, -0.05 + 0.01 * s], &[10.0 * s - 50.0, -3.0, 0.5 * s]);
                assert_eq!(
                    q2.as_slice(),
                    reference(&l2, &x2, &f2, &[1.0, 0.01, -0.05 + 0.01 * s], &[10.0 * s - 50.0, -3.0, 0.5 * s])
                        .as_slice()
                );
                let x3 = [1.0, 0.01 * s, -0.001, 0.002 * s, 3.0 - 0.01 * s];
                let f3 = [1e-3, -2e-4 * s, 3e-5, -1e-3 * s, 2e-4];
                let y3 = [1.0, 0.0, 0.01, 2.96];
                let u3 = [5.0 * s, -2.0, 82.0 + s, 0.1];
                let (q3, _) = l3.linear_terms(&x3, &f3, &y3, &u3);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(q3.as_slice()), bits(reference(&l3, &x3, &f3, &y3, &u3).as_slice()), "{backend:?} {k}");
            }
        }
    }

    /// The allocation-free rollout is the nalgebra one (A X + B U + f per stage) bit for bit.
    #[test]
    fn rollout_is_the_nalgebra_one_bit_for_bit() {
        let p = ControlParams::defaults(Variant::Lmpc);
        let pp = rdmv_model::params::PlantParams::default();
        let (a3, b3) = rdmv_model::nominal::hrov_ab(&pp, p.t_n);
        let a = DMatrix::from_fn(5, 5, |i, j| a3[(i, j)]);
        let b = DMatrix::from_fn(5, 4, |i, j| b3[(i, j)]);
        let sel = DMatrix::from_fn(4, 5, |i, j| if [0, 1, 2, 4][i] == j { 1.0 } else { 0.0 });
        let l = Lmpc::new(LmpcSpec::hrov(&p, a.clone(), b.clone(), sel));
        let n = l.spec.n;
        let x0 = [1.0, 0.01, -0.001, 0.002, 3.0];
        let fs: Vec<Vec<f64>> = (0..n).map(|i| (0..5).map(|k| 1e-3 * ((i * 5 + k) as f64).sin()).collect()).collect();
        let plan: Vec<Vec<f64>> = (0..n).map(|i| (0..4).map(|k| 10.0 * ((i + 7 * k) as f64).cos()).collect()).collect();
        let mut x = DVector::from_row_slice(&x0);
        let mut want = Vec::new();
        for (i, u) in plan.iter().enumerate() {
            want.extend(x.iter().copied());
            x = &a * &x + &b * DVector::from_row_slice(u) + DVector::from_row_slice(&fs[i]);
        }
        let got: Vec<f64> = l.rollout(&x0, &fs, &plan).concat();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&got), bits(&want));
    }
}

//! The DMPC (Section 3.1): one planar kinematic OCP per body, OCP 43 (MRT, cost 41) and
//! OCP 44 (HROV, cost 42), each condensed into a QP over the speed increments.

use crate::condense::{condense, gtwg};
use crate::qp::{Qp, QpBackend, QpSolution, QpSolver};
use nalgebra::{DMatrix, DVector};

/// Kinematic state chi = (x, y, psi, u, v, r) of eq. 36.
pub type Chi = [f64; 6];

/// Eq. 37 with eq. 38 linearized at psi (Remark 1): A = [I, T J(psi); 0, I], B = [T J(psi); I].
pub fn kinematic_ab(psi: f64, t: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let (s, c) = psi.sin_cos();
    // eq. 38
    let j = DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]);
    let mut a = DMatrix::identity(6, 6);
    a.view_mut((0, 3), (3, 3)).copy_from(&(&j * t));
    let mut b = DMatrix::zeros(6, 3);
    b.view_mut((0, 0), (3, 3)).copy_from(&(&j * t));
    b.view_mut((3, 0), (3, 3)).fill_with_identity();
    (a, b)
}

/// One step of eq. 36.
pub fn kinematic_step(chi: &Chi, du: &[f64; 3], psi_lin: f64, t: f64) -> Chi {
    let (a, b) = kinematic_ab(psi_lin, t);
    let x = DVector::from_row_slice(chi);
    let u = DVector::from_row_slice(du);
    let y = a * x + b * u;
    core::array::from_fn(|i| y[i])
}

/// The tracked error e = (x, y, psi, u) - reference (eqs. 41, 42), with `ny` = 5 also the sway
/// speed v (the HROV's sway synchronization, `dmpc.sync_sway`).
pub fn tracked_c(ny: usize) -> DMatrix<f64> {
    let mut c = DMatrix::zeros(ny, 6);
    for i in 0..ny {
        c[(i, i)] = 1.0;
    }
    c
}

/// One DMPC OCP (43 or 44): min sum_{i<N} |e(i)|_Q^2 + |U(i)|_R^2 + |e(N)|_P^2, |U(i)| <= U_max (eq. 35).
/// `q`, `p` have one weight per tracked output: 4 for (x, y, psi, u) as printed, 5 with the sway speed.
pub struct PlanarDmpc {
    pub n: usize,
    pub t: f64,
    pub q: Vec<f64>,
    pub p: Vec<f64>,
    pub r: [f64; 3],
    pub u_max: [f64; 3],
    qp: Qp,
    canonical_h: DMatrix<f64>,
    /// H's structural pattern over every heading (clarabel's sparsity).
    pattern: DMatrix<f64>,
    hb: DVector<f64>,
    max_iter: u32,
    tol: f64,
}

impl PlanarDmpc {
    pub fn new(n: usize, t: f64, q: [f64; 4], p: [f64; 4], r: [f64; 3], u_max: [f64; 3], max_iter: u32, tol: f64) -> Self {
        Self::with_outputs(n, t, q.to_vec(), p.to_vec(), r, u_max, max_iter, tol)
    }

    /// As `new` with 4 or 5 tracked outputs (the length of `q` and `p`, equal).
    #[allow(clippy::too_many_arguments)]
    pub fn with_outputs(n: usize, t: f64, q: Vec<f64>, p: Vec<f64>, r: [f64; 3], u_max: [f64; 3], max_iter: u32, tol: f64) -> Self {
        assert!(q.len() == p.len() && (4..=5).contains(&q.len()), "4 or 5 tracked outputs");
        let nv = 3 * n;
        let mut g = DMatrix::zeros(2 * nv, nv);
        g.view_mut((0, 0), (nv, nv)).fill_with_identity();
        g.view_mut((nv, 0), (nv, nv)).copy_from(&(-DMatrix::<f64>::identity(nv, nv)));
        let hb = DVector::from_fn(2 * nv, |i, _| u_max[i % 3]);
        let qp = Qp::new(QpBackend::Clarabel, nv, &g, None, &DMatrix::identity(nv, nv), max_iter, tol);
        let mut me = Self { n, t, q, p, r, u_max, qp, canonical_h: DMatrix::zeros(0, 0), pattern: DMatrix::zeros(0, 0), hb, max_iter, tol };
        me.canonical_h = me.hessian(0.0).0;
        // H's structural pattern over every heading (Remark 1: H depends on psi through J(psi));
        // the entries are trigonometric polynomials in psi, so their union of nonzeros over a few
        // generic headings is the structure (dw couples only with itself: the yaw rows)
        let mut pattern = me.canonical_h.abs();
        for psi in [0.3, 0.7, 1.3, 2.1, 2.9, -0.5, -1.7, -2.6] {
            pattern += me.hessian(psi).0.abs();
        }
        me.qp = Qp::new(QpBackend::Clarabel, nv, &g, Some(&pattern), &me.canonical_h, max_iter, tol);
        me.pattern = pattern;
        me
    }

    /// The same OCP solved by `backend` (`qp.backend`; `new` gives clarabel).
    pub fn with_backend(mut self, backend: QpBackend) -> Self {
        if backend != self.qp.backend() {
            let g = self.qp.g().clone();
            self.qp = Qp::new(backend, 3 * self.n, &g, Some(&self.pattern), &self.canonical_h, self.max_iter, self.tol);
        }
        self
    }

    /// The QP's warm-start state (its active set; empty for clarabel), for the caller's snapshot.
    pub fn warm_start(&self) -> &[u16] {
        self.qp.warm_start()
    }

    /// Restore the QP's warm-start state (from a snapshot).
    pub fn set_warm_start(&mut self, rows: &[u16]) {
        self.qp.set_warm_start(rows);
    }

    /// The QP backend in use.
    pub fn backend(&self) -> QpBackend {
        self.qp.backend()
    }

    /// Number of tracked outputs.
    pub fn ny(&self) -> usize {
        self.q.len()
    }

    fn weights(&self) -> Vec<f64> {
        (0..self.n).flat_map(|i| if i + 1 == self.n { self.p.clone() } else { self.q.clone() }).collect()
    }

    fn hessian(&self, psi: f64) -> (DMatrix<f64>, crate::condense::Condensed) {
        let (a, b) = kinematic_ab(psi, self.t);
        let cd = condense(&a, &b, &tracked_c(self.ny()), self.n);
        let mut h = gtwg(&cd.gamma, &self.weights());
        for i in 0..3 * self.n {
            h[(i, i)] += self.r[i % 3];
        }
        (h * 2.0, cd)
    }

    /// The condensed cost 1/2 U'HU + q'U of eq. 41/42 at chi0 (linearized at its psi) for refs.
    fn cost<R: AsRef<[f64]>>(&self, chi0: &Chi, refs: &[R]) -> (DMatrix<f64>, DVector<f64>) {
        let (h, cd) = self.hessian(chi0[2]);
        let w = self.weights();
        let ny = self.ny();
        let x0 = DVector::from_row_slice(chi0);
        let r = DVector::from_iterator(ny * self.n, refs.iter().flat_map(|r| r.as_ref()[..ny].iter().copied()));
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
        assert_eq!(refs.len(), self.n);
        let (h, q) = self.cost(chi0, refs);
        let sol = self.qp.solve(&h, &q, &self.hb);
        let plan = (0..self.n).map(|i| [sol.x[3 * i], sol.x[3 * i + 1], sol.x[3 * i + 2]]).collect();
        (plan, sol)
    }

    /// The QP data of the last call's shape, for tests: (H, q, G, h) at chi0/refs.
    pub fn qp_data<R: AsRef<[f64]>>(&self, chi0: &Chi, refs: &[R]) -> (DMatrix<f64>, DVector<f64>, DMatrix<f64>, DVector<f64>) {
        let (h, q) = self.cost(chi0, refs);
        (h, q, self.qp.g().clone(), self.hb.clone())
    }
}

/// Eq. 45: the virtual speed law nu_bar = U*(0|k) + nu(k).
pub fn virtual_speed(u0: &[f64; 3], nu: &[f64; 3]) -> [f64; 3] {
    [u0[0] + nu[0], u0[1] + nu[1], u0[2] + nu[2]]
}

/// Eq. 46: the TROV's virtual law (u2_bar, v2_bar, delta_bar) from the MRT's (u1_bar, v1_bar, w1_bar)
/// at the measured delta; |u1_bar| < u1_min is replaced by u1_min with its sign, delta_bar clamped.
pub fn trov_virtual_law(nu1_bar: &[f64; 3], delta: f64, l2: f64, u1_min: f64, delta_max: f64) -> [f64; 3] {
    let (u1, v1, w1) = (nu1_bar[0], nu1_bar[1], nu1_bar[2]);
    let (s, c) = delta.sin_cos();
    let ug = if u1.abs() < u1_min { if u1 < 0.0 { -u1_min } else { u1_min } } else { u1 };
    let delta_bar = (w1 / ug * l2).clamp(-delta_max, delta_max);
    [u1 * c + v1 * s, v1 * c - u1 * s, delta_bar]
}

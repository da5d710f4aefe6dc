//! The DMPC (Section 3.1): one planar kinematic OCP per body, OCP 43 (MRT, cost 41) and
//! OCP 44 (HROV, cost 42), each condensed into a QP over the speed increments.

use crate::condense::{atwb, condense, gtwg};
#[cfg(test)]
use crate::qp::QpStatus;
use crate::qp::{Qp, QpBackend, QpSolution, QpSolver, StageOcp, StageOcpData, StageOcpSpec};
use nalgebra::{DMatrix, DVector};

/// Kinematic state chi = (x, y, psi, u, v, r) of eq. 36.
pub type Chi = [f64; 6];

/// Eq. 37 with eq. 38 linearized at psi (Remark 1): A = [I, T J(psi); 0, I], B = [T J(psi); I].
pub fn kinematic_ab(psi: f64, t: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let (a, b) = kinematic_ab_fixed(psi, t);
    (DMatrix::from_fn(6, 6, |i, j| a[i][j]), DMatrix::from_fn(6, 3, |i, j| b[i][j]))
}

/// `kinematic_ab` as fixed-size row-major arrays (no allocation): T J(psi) of eq. 38 is
/// `j[i][k] * t`, the rest of A, B is 0 and 1.
fn kinematic_ab_fixed(psi: f64, t: f64) -> ([[f64; 6]; 6], [[f64; 3]; 6]) {
    let (s, c) = psi.sin_cos();
    // eq. 38
    let j = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
    let mut a = [[0.0; 6]; 6];
    let mut b = [[0.0; 3]; 6];
    for i in 0..3 {
        a[i][i] = 1.0;
        a[i + 3][i + 3] = 1.0;
        b[i + 3][i] = 1.0;
        for k in 0..3 {
            a[i][k + 3] = j[i][k] * t;
            b[i][k] = j[i][k] * t;
        }
    }
    (a, b)
}

/// One step of eq. 36: chi(k+1) = A chi(k) + B U(k), each product summed over the columns in
/// order (as nalgebra's matrix-vector product, which this replaces without allocating).
pub fn kinematic_step(chi: &Chi, du: &[f64; 3], psi_lin: f64, t: f64) -> Chi {
    let (a, b) = kinematic_ab_fixed(psi_lin, t);
    core::array::from_fn(|i| {
        let mut ax = a[i][0] * chi[0];
        for l in 1..6 {
            ax += a[i][l] * chi[l];
        }
        let mut bu = b[i][0] * du[0];
        for l in 1..3 {
            bu += b[i][l] * du[l];
        }
        ax + bu
    })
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
    fn weights(&self) -> Vec<f64> {
        stacked_weights(self.n, &self.q, &self.p)
    }

    /// H of the condensed cost at the linearization heading psi (the generic `condense`; the
    /// construction's canonical H and pattern, and the reference the per-sample path is tested
    /// against).
    fn hessian(&self, psi: f64) -> (DMatrix<f64>, crate::condense::Condensed) {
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

    /// The condensed cost 1/2 U'HU + q'U of eq. 41/42 at chi0 (linearized at its psi) for refs,
    /// through the generic `condense` (allocating; the reference of `Condensing::cost`).
    #[cfg(test)]
    fn cost_reference<R: AsRef<[f64]>>(&self, chi0: &Chi, refs: &[R]) -> (DMatrix<f64>, DVector<f64>) {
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

/// The diagonal W of costs 41/42 stacked over the outputs y(1..N): `q` at stages 1..N-1, `p` at N.
fn stacked_weights(n: usize, q: &[f64], p: &[f64]) -> Vec<f64> {
    (0..n).flat_map(|i| if i + 1 == n { p.to_vec() } else { q.to_vec() }).collect()
}

/// The per-sample condensing of OCP 43/44 in closed form. Remark 1: A, B of eq. 37 depend on
/// the measured psi through J(psi) of eq. 38, so H and q change at every sample; but they do so
/// only through c = cos psi and s = sin psi. With A = [I, T J; 0, I], B = [T J; I] we have
/// A^k = [I, k T J; 0, I], so Gamma's block C A^k B = C [(k+1) T J; I] and Phi's C A^i are
/// linear in J = J0 + c Jc + s Js (J0 = e3 e3', Jc = diag(1, 1, 0), Js the rotation generator):
/// Gamma = Gamma0 + c GammaC + s GammaS, and
///
///   H = 2 (Gamma' W Gamma + R) = K0 + c Kc + s Ks + c^2 Kcc + s^2 Kss + c s Kcs,
///   q = 2 Gamma' W (Phi x0 - r) = 2 (Gamma0' + c GammaC' + s GammaS') W (Phi x0 - r),
///
/// with the K (and the three Gammas) built once, at construction; Phi x0 is x0's positions
/// plus i T J nu0 at stage i, nu0 at the speeds. Per sample that is a few weighted sums of
/// constant matrices instead of the product Gamma' W Gamma (tested against the generic
/// `condense` path to rounding). (Kc, Ks are 0 here, the psi and speed rows of Gamma0 being
/// apart from the x, y rows of GammaC, GammaS; they are kept for generality only if nonzero.)
struct Condensing {
    n: usize,
    ny: usize,
    t: f64,
    /// The stacked weights W (diagonal, ny N: stages 1..N-1 `q`, stage N `p`).
    w: Vec<f64>,
    /// The nonzero terms of H: (which coefficient of (1, c, s, c^2, s^2, c s), its K).
    k: Vec<(usize, Vec<f64>)>,
    /// [Gamma0, GammaC, GammaS] side by side ((ny N) x (9 N), column-major).
    gammas: Vec<f64>,
    /// H (3N x 3N), q, the weighted free-response error W (Phi x0 - r), Gammas' W e0.
    h: DMatrix<f64>,
    qv: DVector<f64>,
    e0: Vec<f64>,
    g3: Vec<f64>,
}

impl Condensing {
    fn new(n: usize, t: f64, q: &[f64], p: &[f64], r: &[f64; 3]) -> Self {
        let ny = q.len();
        let (nr, nv) = (ny * n, 3 * n);
        // J0, Jc, Js of eq. 38 (J = J0 + cos psi Jc + sin psi Js), row-major
        let jparts: [[[f64; 3]; 3]; 3] = [
            [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]],
            [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]],
        ];
        let gam: Vec<DMatrix<f64>> = (0..3)
            .map(|part| {
                let mut g = DMatrix::zeros(nr, nv);
                for j in 0..n {
                    for i in j..n {
                        // block (i, j): C A^(i-j) B = C [(i-j+1) T J; I]
                        let f = (i - j + 1) as f64 * t;
                        for rr in 0..ny {
                            for m in 0..3 {
                                g[(i * ny + rr, 3 * j + m)] = if rr < 3 {
                                    f * jparts[part][rr][m]
                                } else if part == 0 && rr - 3 == m {
                                    1.0
                                } else {
                                    0.0
                                };
                            }
                        }
                    }
                }
                g
            })
            .collect();
        let w = stacked_weights(n, q, p);
        let atwb = |a: &DMatrix<f64>, b: &DMatrix<f64>| atwb(a, b, &w);
        let mut rdiag = DMatrix::zeros(nv, nv);
        for i in 0..nv {
            rdiag[(i, i)] = r[i % 3];
        }
        let (g0, gc, gs) = (&gam[0], &gam[1], &gam[2]);
        let terms = [
            (atwb(g0, g0) + rdiag) * 2.0,
            (atwb(g0, gc) + atwb(gc, g0)) * 2.0,
            (atwb(g0, gs) + atwb(gs, g0)) * 2.0,
            atwb(gc, gc) * 2.0,
            atwb(gs, gs) * 2.0,
            (atwb(gc, gs) + atwb(gs, gc)) * 2.0,
        ];
        let k = terms
            .into_iter()
            .enumerate()
            .filter(|(i, m)| *i == 0 || m.iter().any(|v| *v != 0.0))
            // exactly symmetric, so that H is
            .map(|(i, m)| (i, ((&m + m.transpose()) * 0.5).as_slice().to_vec()))
            .collect();
        let mut gammas = Vec::with_capacity(3 * nr * nv);
        for g in &gam {
            gammas.extend_from_slice(g.as_slice());
        }
        Self {
            n,
            ny,
            t,
            w,
            k,
            gammas,
            h: DMatrix::zeros(nv, nv),
            qv: DVector::zeros(nv),
            e0: vec![0.0; nr],
            g3: vec![0.0; 3 * nv],
        }
    }

    /// H and q (in `h`, `qv`) of eq. 41/42 at chi0, linearized at its psi, for refs.
    // stage i indexes the reference, the stacked outputs and the weights together (eq. 41's sum)
    #[allow(clippy::needless_range_loop)]
    fn cost<R: AsRef<[f64]>>(&mut self, chi0: &Chi, refs: &[R]) {
        let (n, ny, nv) = (self.n, self.ny, 3 * self.n);
        let (s, c) = chi0[2].sin_cos();
        let coef = [1.0, c, s, c * c, s * s, c * s];
        let hs = self.h.as_mut_slice();
        for (first, (i, km)) in self.k.iter().enumerate() {
            let a = coef[*i];
            if first == 0 {
                hs.iter_mut().zip(km).for_each(|(h, k)| *h = a * k);
            } else {
                hs.iter_mut().zip(km).for_each(|(h, k)| *h += a * k);
            }
        }
        // Phi x0 at stage i (1..N): positions x0 + i T J nu0, speeds nu0
        let (u, v, r) = (chi0[3], chi0[4], chi0[5]);
        let jn = [c * u - s * v, s * u + c * v, r];
        for i in 0..n {
            let f = (i + 1) as f64 * self.t;
            let rf = refs[i].as_ref();
            for rr in 0..ny {
                let y = if rr < 3 { chi0[rr] + f * jn[rr] } else { chi0[rr] };
                self.e0[i * ny + rr] = (y - rf[rr]) * self.w[i * ny + rr];
            }
        }
        crate::condense::tr_mul_vec(&self.gammas, ny * n, &self.e0, &mut self.g3);
        for (j, q) in self.qv.as_mut_slice().iter_mut().enumerate() {
            *q = 2.0 * (self.g3[j] + c * self.g3[nv + j] + s * self.g3[2 * nv + j]);
        }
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
    let ug = if u1.abs() < u1_min {
        if u1 < 0.0 {
            -u1_min
        } else {
            u1_min
        }
    } else {
        u1
    };
    let delta_bar = (w1 / ug * l2).clamp(-delta_max, delta_max);
    [u1 * c + v1 * s, v1 * c - u1 * s, delta_bar]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The active set solves OCP 43/44 as the (du, dv) and dw QPs, with the whole QP's solution.
    #[test]
    fn active_set_splits_yaw_from_surge_and_sway() {
        let (q, p) = (vec![44.0, 112.0, 1595.0, 305.0, 76.25], vec![440.0, 1120.0, 159.0, 30.5, 88.75]);
        let spec = |backend| DmpcSpec {
            n: 6,
            t: 0.05,
            q: q.clone(),
            p: p.clone(),
            r: [25.0, 40.0, 9.0],
            u_max: [0.002, 0.002, 0.003],
            max_iter: 100,
            tol: 1e-9,
            backend,
        };
        let mut split = PlanarDmpc::new(spec(QpBackend::ActiveSet));
        assert_eq!(split.blocks(), 2);
        let mut whole = PlanarDmpc::new(spec(QpBackend::ActiveSet));
        let qp = Qp::new(QpBackend::ActiveSet, 18, &whole.g, None, &whole.spec.hessian(0.0).0, 100, 1e-9);
        let DmpcQp::Condensed { qp: whole_qp, .. } = &mut whole.solver else { unreachable!() };
        *whole_qp = qp;
        let mut active = 0;
        for k in 0..30 {
            let psi = -2.9 + 0.2 * k as f64;
            let chi = [0.1 * k as f64, 0.3, psi, 0.2, 0.01, -0.02];
            // references far enough ahead that some increments sit at their bounds
            let refs: Vec<[f64; 5]> = (1..=6)
                .map(|i| {
                    [
                        chi[0] + 0.02 * i as f64 * (1 + k % 3) as f64,
                        0.3 - 0.01 * i as f64,
                        psi + 0.004 * i as f64,
                        0.25,
                        0.0,
                    ]
                })
                .collect();
            let (a, sa) = split.solve(&chi, &refs);
            let (b, sb) = whole.solve(&chi, &refs);
            assert_eq!((sa.status, sb.status), (QpStatus::Solved, QpStatus::Solved));
            active += sa.z.iter().filter(|z| **z > 0.0).count();
            for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
                assert!((x - y).abs() <= 1e-12, "heading {psi}: {x} vs {y}");
            }
        }
        assert!(active > 0, "no bound was active: the test would not check the working sets");
    }

    /// The per-sample condensing (closed form in cos psi, sin psi) gives the generic path's H and
    /// q to rounding (4 and 5 tracked outputs, headings around the circle, horizons 1..12), and
    /// `kinematic_step` nalgebra's A chi + B U bit for bit.
    #[test]
    fn per_sample_condensing_is_the_generic_one() {
        for (ny, n) in [(4, 6), (5, 6), (4, 1), (5, 3), (4, 12)] {
            let q: Vec<f64> = [44.0, 112.0, 1595.0, 305.0, 305.0][..ny].to_vec();
            let p: Vec<f64> = [440.0, 1120.0, 159.0, 30.5, 7.0][..ny].to_vec();
            let mut d = PlanarDmpc::new(DmpcSpec {
                n,
                t: 0.05,
                q,
                p,
                r: [25.0, 40.0, 9.0],
                u_max: [0.002, 0.002, 0.003],
                max_iter: 100,
                tol: 1e-9,
                backend: QpBackend::Clarabel,
            });
            for k in 0..40 {
                let psi = -3.3 + 0.17 * k as f64 + 1e-3 * (k * k) as f64;
                let chi = [
                    0.3 * k as f64,
                    -1.7 + 0.01 * k as f64,
                    psi,
                    1.0 + 1e-3 * k as f64,
                    -0.02,
                    0.004 * k as f64 - 0.05,
                ];
                let refs: Vec<[f64; 5]> = (1..=n)
                    .map(|i| [chi[0] + 0.05 * i as f64, chi[1] - 0.01 * i as f64, psi + 0.001 * i as f64, 1.01, 0.003])
                    .collect();
                let (h0, q0) = d.cost_reference(&chi, &refs);
                let DmpcQp::Condensed { work, .. } = &mut d.solver else { unreachable!() };
                work.cost(&chi, &refs);
                let (dh, dq) = ((&h0 - &work.h).amax(), (&q0 - &work.qv).amax());
                assert!(dh <= 1e-13 * h0.amax(), "H, ny {ny} n {n} psi {psi}: {dh:e}");
                assert!(dq <= 1e-12 * q0.amax(), "q, ny {ny} n {n} psi {psi}: {dq:e} of {:e}", q0.amax());
                assert_eq!(work.h, work.h.transpose(), "H exactly symmetric");
                let du = [1e-3, -2e-3, 5e-4];
                let bits = |m: &[f64]| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                let (a, b) = kinematic_ab(psi, 0.05);
                let y = a * DVector::from_row_slice(&chi) + b * DVector::from_row_slice(&du);
                assert_eq!(bits(y.as_slice()), bits(&kinematic_step(&chi, &du, psi, 0.05)), "kinematic_step");
            }
        }
    }
}

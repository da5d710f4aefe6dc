//! The per-sample condensing of OCP 43/44 in closed form (Remark 1: H and q through cos psi, sin psi).

use super::{stacked_weights, Chi};
use crate::condense::atwb;
use nalgebra::{DMatrix, DVector};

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
pub(super) struct Condensing {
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
    pub(super) h: DMatrix<f64>,
    pub(super) qv: DVector<f64>,
    e0: Vec<f64>,
    g3: Vec<f64>,
}

impl Condensing {
    pub(super) fn new(n: usize, t: f64, q: &[f64], p: &[f64], r: &[f64; 3]) -> Self {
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
    pub(super) fn cost<R: AsRef<[f64]>>(&mut self, chi0: &Chi, refs: &[R]) {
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

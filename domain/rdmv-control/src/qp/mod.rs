//! The condensed dense QPs `min 1/2 x'Hx + q'x  s.t.  G x <= h` of the OCPs (G constant per
//! OCP; H, q, h change between solves), as a role, [`QpSolver`] ([`backend`]), with the backends
//! chosen by the parameter `qp.backend` ([`QpBackend`]):
//! - [`ClarabelQp`] ([`clarabel`]): clarabel's interior-point method, built once, then updated;
//! - [`ActiveSetQp`] ([`active_set`]): the dual active-set method of Goldfarb and Idnani (1983),
//!   warm-started from the previous solve's active set, which the caller keeps in its serialized
//!   state ([`QpSolver::warm_start`]) so that a restored controller continues bit for bit;
//! - [`SplitQp`] ([`split`]): the active set on a QP that is independent QPs over disjoint blocks
//!   of variables, one [`ActiveSetQp`] per block, each with its own warm start;
//! - [`StageOcp`] ([`stagewise`]): the OCP not condensed, on its stages: the same dual active set
//!   ([`stage_active_set`]) with each equality-constrained QP a Riccati recursion ([`riccati`]),
//!   O(N) per working-set change (`qp.backend = 2`; the OCPs hold it instead of a [`Qp`]).
//!
//! [`Qp`] is the one the OCPs hold. All report the same [`QpSolution`] ([`solution`]: x, the
//! duals z >= 0 of `G x <= h`, s = h - G x, a [`QpStatus`], time, iterations); [`record`] keeps
//! a thread's solved QPs for the benchmarks.

pub mod active_set;
pub mod backend;
pub mod clarabel;
pub mod record;
pub mod riccati;
pub mod solution;
pub mod split;
pub mod stage_active_set;
pub mod stagewise;

pub use active_set::ActiveSetQp;
pub use backend::{QpBackend, QpSolver};
pub use clarabel::ClarabelQp;
pub use record::{record_qps, take_recorded_qps, RecordedQp};
pub use solution::{QpSolution, QpStatus};
pub use split::{independent_blocks, SplitQp};
pub use stagewise::{StageOcp, StageOcpData, StageOcpSpec};

use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

/// Whether two slices are equal bit for bit (one pass without early exit, which vectorizes: the
/// backends check every solve's H or A, B against the last one's).
pub(crate) fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u64, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits())) == 0
}

/// The QP an OCP holds: one of the backends behind the [`QpSolver`] role.
pub struct Qp {
    solver: QpImpl,
    g: Arc<DMatrix<f64>>,
}

enum QpImpl {
    Clarabel { qp: Box<ClarabelQp>, canonical_h: DMatrix<f64> },
    ActiveSet(Box<ActiveSetQp>),
    Split(Box<SplitQp>),
}

impl Qp {
    /// A QP of n variables and the constant G with the given backend. `pattern`: H's sparsity
    /// (clarabel only, see [`ClarabelQp::with_pattern`]); `canonical_h`: the H clarabel's solver is
    /// built from once (its equilibration; [`ClarabelQp::solve`]). `max_iter`: clarabel's iteration
    /// limit or the active set's limit on working-set changes; `tol`: clarabel's gap and
    /// feasibility tolerance, or the active set's accepted row violation (relative to |g_i| + |h_i|).
    pub fn new(
        backend: QpBackend,
        n: usize,
        g: &DMatrix<f64>,
        pattern: Option<&DMatrix<f64>>,
        canonical_h: &DMatrix<f64>,
        max_iter: u32,
        tol: f64,
    ) -> Self {
        let solver = match backend {
            QpBackend::Clarabel => QpImpl::Clarabel {
                qp: Box::new(ClarabelQp::with_pattern(n, g, pattern, max_iter, tol)),
                canonical_h: canonical_h.clone(),
            },
            // a condensed QP has no stages: the stage-wise backend's method on it is the dense one
            QpBackend::ActiveSet | QpBackend::Riccati => {
                // a QP whose variables fall into groups that neither H (its pattern) nor a row of G
                // couples is that many independent QPs: the active set solves them apart (SplitQp)
                let split = pattern.and_then(|p| {
                    let blocks = independent_blocks(g, p);
                    (blocks.len() >= 2).then(|| SplitQp::new(n, g, p, &blocks, max_iter, tol)).flatten()
                });
                match split {
                    Some(split) => QpImpl::Split(Box::new(split)),
                    None => QpImpl::ActiveSet(Box::new(ActiveSetQp::new(n, g, max_iter, tol))),
                }
            }
        };
        Self { solver, g: Arc::new(g.clone()) }
    }

    /// The constant constraint matrix G.
    pub fn g(&self) -> &DMatrix<f64> {
        &self.g
    }

    /// How many independent QPs a solve is: the blocks of a [`SplitQp`], else 1.
    pub fn blocks(&self) -> usize {
        match &self.solver {
            QpImpl::Split(qp) => qp.blocks(),
            _ => 1,
        }
    }
}

impl QpSolver for Qp {
    fn n(&self) -> usize {
        match &self.solver {
            QpImpl::Clarabel { qp, .. } => qp.n(),
            QpImpl::ActiveSet(qp) => qp.n(),
            QpImpl::Split(qp) => qp.n(),
        }
    }

    fn m(&self) -> usize {
        match &self.solver {
            QpImpl::Clarabel { qp, .. } => qp.m(),
            QpImpl::ActiveSet(qp) => qp.m(),
            QpImpl::Split(qp) => qp.m(),
        }
    }

    fn solve(&mut self, h: &DMatrix<f64>, q: &DVector<f64>, hb: &DVector<f64>) -> QpSolution {
        let sol = match &mut self.solver {
            QpImpl::Clarabel { qp, canonical_h } => qp.solve(canonical_h, h, q, hb),
            QpImpl::ActiveSet(qp) => qp.solve(h, q, hb),
            QpImpl::Split(qp) => qp.solve(h, q, hb),
        };
        record::record(|| RecordedQp {
            h: h.clone(),
            q: q.clone(),
            g: self.g.clone(),
            hb: hb.clone(),
            solution: sol.clone(),
            backend: self.backend(),
        });
        sol
    }

    fn warm_start(&self) -> &[u16] {
        match &self.solver {
            QpImpl::Clarabel { .. } => &[],
            QpImpl::ActiveSet(qp) => qp.warm_start(),
            QpImpl::Split(qp) => qp.warm_start(),
        }
    }

    fn set_warm_start(&mut self, rows: &[u16]) {
        match &mut self.solver {
            QpImpl::Clarabel { .. } => {}
            QpImpl::ActiveSet(qp) => qp.set_warm_start(rows),
            QpImpl::Split(qp) => qp.set_warm_start(rows),
        }
    }

    fn backend(&self) -> QpBackend {
        match &self.solver {
            QpImpl::Clarabel { .. } => QpBackend::Clarabel,
            QpImpl::ActiveSet(_) | QpImpl::Split(_) => QpBackend::ActiveSet,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stage-major QP of `nu` decoupled channels over `n` stages (channel j: x[i nu + j]):
    /// H block diagonal per channel, G the box and increment rows; and a uniform draw in [-1, 1).
    fn channel_qp(nu: usize, n: usize, seed: &mut u64) -> (DMatrix<f64>, DMatrix<f64>) {
        let nv = nu * n;
        let mut h = DMatrix::zeros(nv, nv);
        for j in 0..nu {
            let f = DMatrix::from_fn(n, n, |_, _| draw(seed));
            let b = &f * f.transpose() + DMatrix::identity(n, n) * 0.5;
            for (a, c) in (0..n).flat_map(|a| (0..n).map(move |c| (a, c))) {
                h[(a * nu + j, c * nu + j)] = b[(a, c)];
            }
        }
        let ninc = nv - nu;
        let mut g = DMatrix::zeros(2 * nv + 2 * ninc, nv);
        for k in 0..nv {
            g[(k, k)] = 1.0;
            g[(nv + k, k)] = -1.0;
        }
        for k in nu..nv {
            for (r, sg) in [(2 * nv + k - nu, 1.0), (2 * nv + ninc + k - nu, -1.0)] {
                g[(r, k)] = sg;
                g[(r, k - nu)] = -sg;
            }
        }
        (h, g)
    }

    fn draw(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// On decoupled channels the split active set gives the whole QP's solution along a warm-started
    /// sequence (here bit for bit: the whole QP's steps each touch one channel and add exact zeros
    /// elsewhere), and a split QP restored from `warm_start` continues bit for bit.
    #[test]
    fn split_active_set_solves_like_the_whole_qp_and_restores_its_warm_start() {
        let (nu, n) = (3, 6);
        let mut seed = 7;
        let (h, g) = channel_qp(nu, n, &mut seed);
        let channels: Vec<Vec<usize>> = (0..nu).map(|j| (0..n).map(|i| i * nu + j).collect()).collect();
        let mut whole = Qp::new(QpBackend::ActiveSet, nu * n, &g, None, &h, 200, 1e-9);
        let mut split = SplitQp::new(nu * n, &g, &h, &channels, 200, 1e-9).expect("decoupled");
        assert_eq!((split.blocks(), whole.blocks(), split.backend()), (nu, 1, QpBackend::ActiveSet));
        let mut restored: Option<SplitQp> = None;
        let mut active = 0;
        for k in 0..40 {
            let q = DVector::from_fn(nu * n, |_, _| 8.0 * draw(&mut seed));
            let hb = DVector::from_fn(g.nrows(), |_, _| 0.5 + 0.4 * draw(&mut seed));
            let (a, b) = (whole.solve(&h, &q, &hb), split.solve(&h, &q, &hb));
            assert_eq!((a.status, b.status), (QpStatus::Solved, QpStatus::Solved), "{k}");
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!((bits(&a.x), bits(&a.z), bits(&a.s)), (bits(&b.x), bits(&b.z), bits(&b.s)), "{k}");
            let mut wa = whole.warm_start().to_vec();
            let mut wb = split.warm_start().to_vec();
            active += wb.len();
            wa.sort();
            wb.sort();
            assert_eq!(wa, wb, "{k}: the same active rows");
            if let Some(r) = &mut restored {
                let c = r.solve(&h, &q, &hb);
                assert_eq!(
                    (bits(&c.x), c.iterations, r.warm_start()),
                    (bits(&b.x), b.iterations, split.warm_start()),
                    "{k}"
                );
            }
            if k == 10 {
                let mut r = SplitQp::new(nu * n, &g, &h, &channels, 200, 1e-9).unwrap();
                r.set_warm_start(split.warm_start());
                assert_eq!(r.warm_start(), split.warm_start());
                restored = Some(r);
            }
        }
        assert!(active > 40, "constraints active: {active}");
        // coupled: an H entry or a row of G across channels, or no partition
        let mut hc = h.clone();
        hc[(0, 1)] = 1e-3;
        hc[(1, 0)] = 1e-3;
        assert!(SplitQp::new(nu * n, &g, &hc, &channels, 200, 1e-9).is_none());
        let mut gc = g.clone();
        gc[(0, 1)] = 1.0;
        assert!(SplitQp::new(nu * n, &gc, &h, &channels, 200, 1e-9).is_none());
        assert!(SplitQp::new(nu * n, &g, &h, &channels[..2], 200, 1e-9).is_none());
        // a solve's H that couples them is refused
        let q = DVector::zeros(nu * n);
        let hb = DVector::from_element(g.nrows(), 1.0);
        assert_eq!(split.solve(&hc, &q, &hb).status, QpStatus::SetupError);
        // Qp::new finds the channels in the pattern (and G), and no split where they couple
        assert_eq!(independent_blocks(&g, &h), channels);
        assert_eq!(Qp::new(QpBackend::ActiveSet, nu * n, &g, Some(&h), &h, 200, 1e-9).blocks(), nu);
        assert_eq!(independent_blocks(&g, &hc).len(), nu - 1);
        assert_eq!(independent_blocks(&gc, &h).len(), nu - 1);
        // channels 0-1 coupled by H, 1-2 by a row of G: one QP
        let mut g12 = g.clone();
        let row1 = (0..g.nrows()).find(|&r| g[(r, 1)] != 0.0).unwrap();
        g12[(row1, 2)] = 1.0;
        assert_eq!(independent_blocks(&g12, &hc).len(), 1);
        assert_eq!(Qp::new(QpBackend::ActiveSet, nu * n, &g12, Some(&hc), &hc, 200, 1e-9).blocks(), 1);
        assert_eq!(Qp::new(QpBackend::Clarabel, nu * n, &g, Some(&h), &h, 200, 1e-9).blocks(), 1);
    }
}

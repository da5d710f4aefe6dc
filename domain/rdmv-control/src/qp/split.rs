//! A QP that is independent QPs over disjoint blocks of variables (H block diagonal, each row of
//! G in one block: the LMPC's input channels, the DMPC's yaw against surge and sway), solved by
//! the active set block by block: [`SplitQp`], one [`ActiveSetQp`] and warm start per block.

use super::active_set::ActiveSetQp;
use super::backend::{QpBackend, QpSolver};
use super::same_bits;
use super::solution::{QpSolution, QpStatus};
use nalgebra::{DMatrix, DVector};
use std::time::Instant;

/// The groups of variables that neither a nonzero of `pattern` (H's) nor a row of G couples: the
/// connected components of the graph joining i, j when pattern[(i, j)] != 0 or one row of G has
/// both; each sorted, in the order of their smallest variable (one group: nothing to split).
pub fn independent_blocks(g: &DMatrix<f64>, pattern: &DMatrix<f64>) -> Vec<Vec<usize>> {
    let n = pattern.ncols();
    if pattern.nrows() != n || g.ncols() != n {
        return Vec::new();
    }
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut join = |a: usize, b: usize| {
        let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
        if ra != rb {
            parent[ra.max(rb)] = ra.min(rb);
        }
    };
    for c in 0..n {
        for r in 0..n {
            if pattern[(r, c)] != 0.0 {
                join(r, c);
            }
        }
    }
    for row in g.row_iter() {
        let mut first = None;
        for (c, v) in row.iter().enumerate() {
            if *v != 0.0 {
                match first {
                    None => first = Some(c),
                    Some(f) => join(f, c),
                }
            }
        }
    }
    let mut blocks: Vec<Vec<usize>> = Vec::new();
    let mut index = vec![usize::MAX; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        if index[r] == usize::MAX {
            index[r] = blocks.len();
            blocks.push(Vec::new());
        }
        blocks[index[r]].push(i);
    }
    blocks
}

/// Whether H (column-major) is nonzero at one of the `cross` entries (between two blocks).
fn couples(cross: &[usize], hs: &[f64]) -> bool {
    cross.iter().any(|&k| hs[k] != 0.0)
}

/// The active set on a QP that decouples over disjoint blocks of variables (H zero between blocks,
/// each row of G in one block): one [`ActiveSetQp`] per block, each with its own warm start.
pub struct SplitQp {
    n: usize,
    m: usize,
    blocks: Vec<Block>,
    /// (block, row within the block) of each row of G.
    row_block: Vec<(usize, usize)>,
    /// The blocks' warm starts as rows of G: block 0's (in its order), then block 1's, ...
    warm: Vec<u16>,
    /// The H last checked and copied into the blocks (column-major; empty: none yet): the
    /// LMPC's H is constant, so a solve with the same H (bit for bit) skips both.
    h_last: Vec<f64>,
    /// The entries of H (column-major index) between two blocks: each must be 0.
    cross: Vec<usize>,
}

/// One block of a [`SplitQp`]: its variables and rows in the whole QP, its solver, its H, q, h.
struct Block {
    vars: Vec<usize>,
    rows: Vec<usize>,
    qp: ActiveSetQp,
    h: DMatrix<f64>,
    q: DVector<f64>,
    hb: DVector<f64>,
}

impl SplitQp {
    /// The QP split into `blocks` (a partition of 0..n, >= 2 blocks); None unless `h` is exactly 0
    /// between blocks and every row of G has its nonzeros (at least one) in one block.
    pub fn new(
        n: usize,
        g: &DMatrix<f64>,
        h: &DMatrix<f64>,
        blocks: &[Vec<usize>],
        max_iter: u32,
        tol: f64,
    ) -> Option<Self> {
        if blocks.len() < 2 || g.ncols() != n || h.shape() != (n, n) {
            return None;
        }
        let mut var_block = vec![usize::MAX; n];
        for (b, vars) in blocks.iter().enumerate() {
            for &v in vars {
                if v >= n || var_block[v] != usize::MAX {
                    return None;
                }
                var_block[v] = b;
            }
        }
        if var_block.contains(&usize::MAX) {
            return None;
        }
        let cross: Vec<usize> = (0..n * n).filter(|k| var_block[k % n] != var_block[k / n]).collect();
        if couples(&cross, h.as_slice()) {
            return None;
        }
        let m = g.nrows();
        let mut rows: Vec<Vec<usize>> = vec![Vec::new(); blocks.len()];
        let mut row_block = Vec::with_capacity(m);
        for i in 0..m {
            let mut touched = (0..n).filter(|&c| g[(i, c)] != 0.0).map(|c| var_block[c]);
            let b = touched.next()?;
            if touched.any(|o| o != b) {
                return None;
            }
            row_block.push((b, rows[b].len()));
            rows[b].push(i);
        }
        let blocks = blocks
            .iter()
            .zip(rows)
            .map(|(vars, rows)| {
                let gb = DMatrix::from_fn(rows.len(), vars.len(), |r, c| g[(rows[r], vars[c])]);
                let (nb, mb) = (vars.len(), rows.len());
                Block {
                    qp: ActiveSetQp::new(nb, &gb, max_iter, tol),
                    vars: vars.clone(),
                    rows,
                    h: DMatrix::zeros(nb, nb),
                    q: DVector::zeros(nb),
                    hb: DVector::zeros(mb),
                }
            })
            .collect();
        Some(Self { n, m, blocks, row_block, warm: Vec::new(), h_last: Vec::new(), cross })
    }

    /// How many independent QPs a solve is.
    pub fn blocks(&self) -> usize {
        self.blocks.len()
    }

    /// The whole QP's warm start: the blocks' active rows as rows of G, block after block.
    fn merge_warm(&mut self) {
        self.warm.clear();
        for b in &self.blocks {
            self.warm.extend(b.qp.warm_start().iter().map(|&r| b.rows[r as usize] as u16));
        }
    }
}

impl QpSolver for SplitQp {
    fn n(&self) -> usize {
        self.n
    }

    fn m(&self) -> usize {
        self.m
    }

    /// Each block on its part of H, q, h, merged: x, z, s in the whole QP's order, the first status
    /// not Solved, iterations summed, the total time; an H coupling blocks is QpStatus::SetupError.
    fn solve(&mut self, h: &DMatrix<f64>, q: &DVector<f64>, hb: &DVector<f64>) -> QpSolution {
        let t0 = Instant::now();
        let (n, m) = (self.n, self.m);
        let mut sol = QpSolution {
            x: vec![0.0; n],
            z: vec![0.0; m],
            s: vec![0.0; m],
            status: QpStatus::Solved,
            seconds: 0.0,
            iterations: 0,
        };
        let hs = h.as_slice();
        let same_h = same_bits(&self.h_last, hs);
        if h.shape() != (n, n) || q.len() != n || hb.len() != m || (!same_h && couples(&self.cross, hs)) {
            sol.status = QpStatus::SetupError;
        } else {
            if !same_h {
                for b in &mut self.blocks {
                    for (c, &vc) in b.vars.iter().enumerate() {
                        for (r, &vr) in b.vars.iter().enumerate() {
                            b.h[(r, c)] = h[(vr, vc)];
                        }
                    }
                }
                self.h_last.clear();
                self.h_last.extend_from_slice(hs);
            }
            for b in &mut self.blocks {
                for (c, &vc) in b.vars.iter().enumerate() {
                    b.q[c] = q[vc];
                }
                for (r, &i) in b.rows.iter().enumerate() {
                    b.hb[r] = hb[i];
                }
                let (status, iterations) = b.qp.run(&b.h, &b.q, &b.hb);
                sol.iterations += iterations;
                if status != QpStatus::Solved {
                    if sol.status == QpStatus::Solved {
                        sol.status = status;
                    }
                    continue;
                }
                for (&vc, x) in b.vars.iter().zip(b.qp.x()) {
                    sol.x[vc] = *x;
                }
                for (&i, s) in b.rows.iter().zip(b.qp.slacks()) {
                    sol.s[i] = *s;
                }
                let rows = &b.rows;
                b.qp.for_each_dual(|r, z| sol.z[rows[r]] = z);
            }
            self.merge_warm();
        }
        if sol.status != QpStatus::Solved {
            // as the whole QP's active set reports a failure: no point, no duals
            sol.x.iter_mut().chain(&mut sol.z).chain(&mut sol.s).for_each(|v| *v = 0.0);
        }
        sol.seconds = t0.elapsed().as_secs_f64();
        sol
    }

    fn warm_start(&self) -> &[u16] {
        &self.warm
    }

    /// Each block gets its own rows of `rows`, in their order (the inverse of `warm_start`).
    fn set_warm_start(&mut self, rows: &[u16]) {
        let mut per: Vec<Vec<u16>> = vec![Vec::new(); self.blocks.len()];
        for &i in rows.iter().filter(|&&i| (i as usize) < self.m) {
            let (b, r) = self.row_block[i as usize];
            per[b].push(r as u16);
        }
        for (b, w) in self.blocks.iter_mut().zip(&per) {
            b.qp.set_warm_start(w);
        }
        self.merge_warm();
    }

    fn backend(&self) -> QpBackend {
        QpBackend::ActiveSet
    }
}

//! A dense dual active-set QP solver: the method of Goldfarb and Idnani,
//!
//! > D. Goldfarb, A. Idnani, "A numerically stable dual method for solving strictly convex
//! > quadratic programs", Mathematical Programming 27 (1983) 1-33,
//!
//! for `min 1/2 x'Hx + q'x  s.t.  G x <= h` with H strictly positive definite, written from the
//! paper (nalgebra for the data, plain loops on column-major slices inside).
//!
//! The method keeps a *dual feasible* pair: x minimizes the cost on the working set A of
//! constraints held as equalities, with multipliers u >= 0. It starts at the unconstrained
//! minimum `x = -H^-1 q` (A empty), then repeatedly picks the most violated constraint p and
//! moves x and u along the primal and dual step directions until p holds with equality (a *full
//! step*: p joins A) or a multiplier of A reaches 0 first (a *partial step*: that constraint
//! leaves A, then p is tried again). The dual objective grows at every step, so no working set
//! repeats and the method ends after finitely many changes; if no step can make p feasible (no
//! primal direction and no multiplier to decrease) the QP is infeasible.
//!
//! Numerics as in the paper (section 4): with `H = L L'` (Cholesky) the matrix
//! `J = L^-T Q` and the upper triangular R of `L^-1 N_A = Q [R; 0]` (N_A: the normals of A)
//! are updated by Givens rotations when a constraint is added or dropped (O(n^2) each), never
//! refactored. Then `z = J2 J2' n_p` is the primal step direction and `r = R^-1 J1' n_p` the dual
//! one (J1 = the first |A| columns of J, J2 the others).
//!
//! Warm start (the MPC use: the active set of the previous sample is usually the next one's, or
//! close): given a working set W, its constraints are factorized into J, R one by one (skipping
//! any that is linearly dependent on those before), x and u are the equality-constrained
//! minimizer on W and its multipliers, and while some multiplier is negative the most negative
//! one is dropped (each a counted iteration). That is a dual feasible start, from which the
//! method goes on as above: the same optimum (unique, H > 0), reached in fewer changes when W is
//! close to the optimal active set. The set W is the active set of the last Solved call, so the
//! result depends on the solve history: a caller that snapshots its state must keep it
//! (`warm_start` / `set_warm_start`), and with the same W the same data give the same bits.
//!
//! G is constant (given at construction) and stored by rows with its nonzeros only: the MPC
//! rows are +-e_i (box) and +-(e_i - e_j) (increments), so `G x`, `J' n_p` cost O(n) per row.
//! H is factorized when it differs from the last one (bit for bit): the LMPC's constant H once.
//! A non positive definite (or non-finite) H, q or h gives NumericalError.
//!
//! The parts: `factor` (H = L L', J0 = L^-T), `updates` (a row added to or dropped from the
//! factors, the minimizer on the working set), `working_set` (the method's steps).

mod factor;
mod updates;
mod working_set;

use super::same_bits;
use super::solution::{QpSolution, QpStatus};
use nalgebra::{DMatrix, DVector};
use std::time::Instant;

/// The Goldfarb-Idnani solver of one QP shape (n variables, the constant m x n matrix G).
#[derive(Clone, Debug)]
pub struct ActiveSetQp {
    n: usize,
    m: usize,
    /// G by rows: row i's nonzeros are cols/vals[rp[i]..rp[i + 1]].
    rp: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
    /// Euclidean norm of each row (violations are compared as distances).
    row_norm: Vec<f64>,
    max_iter: u32,
    tol: f64,
    /// The H last factorized (row-major copy, symmetrized) and its L^-T (column-major, upper).
    h_last: Vec<f64>,
    linv_t: Vec<f64>,
    factor_ok: bool,
    /// Working storage of the factorization: L (column-major, lower).
    l: Vec<f64>,
    /// The H given to the last factorization, as given (column-major).
    h_raw: Vec<f64>,
    /// Per row, the violation accepted in this solve (`-tol (|g_i| + |h_i|)`); J' q.
    thr: Vec<f64>,
    jq: Vec<f64>,
    // working storage (column-major n x n)
    j: Vec<f64>,
    r: Vec<f64>,
    active: Vec<usize>,
    in_active: Vec<bool>,
    u: Vec<f64>,
    x: Vec<f64>,
    d: Vec<f64>,
    z: Vec<f64>,
    rv: Vec<f64>,
    s: Vec<f64>,
    /// The active set of the last Solved call (the next call's warm start), in the order added.
    warm: Vec<u16>,
}

impl ActiveSetQp {
    /// A QP with n variables and the constant constraint matrix G (rows = inequalities);
    /// `max_iter` bounds the working-set changes per solve, `tol` the accepted violation of a
    /// row, relative to `|g_i| + |h_i|`.
    pub fn new(n: usize, g: &DMatrix<f64>, max_iter: u32, tol: f64) -> Self {
        assert_eq!(g.ncols(), n);
        let m = g.nrows();
        assert!(m < u16::MAX as usize, "at most 65534 rows");
        let (mut rp, mut cols, mut vals, mut row_norm) = (vec![0], Vec::new(), Vec::new(), Vec::with_capacity(m));
        for i in 0..m {
            let mut nn = 0.0;
            for k in 0..n {
                let v = g[(i, k)];
                if v != 0.0 {
                    cols.push(k);
                    vals.push(v);
                    nn += v * v;
                }
            }
            rp.push(cols.len());
            row_norm.push(nn.sqrt());
        }
        Self {
            n,
            m,
            rp,
            cols,
            vals,
            row_norm,
            max_iter,
            tol,
            h_last: Vec::new(),
            linv_t: vec![0.0; n * n],
            factor_ok: false,
            l: vec![0.0; n * n],
            h_raw: Vec::new(),
            thr: Vec::with_capacity(m),
            jq: vec![0.0; n],
            j: vec![0.0; n * n],
            r: vec![0.0; n * n],
            active: Vec::with_capacity(n),
            in_active: vec![false; m],
            u: Vec::with_capacity(n),
            x: vec![0.0; n],
            d: vec![0.0; n],
            z: vec![0.0; n],
            rv: vec![0.0; n],
            s: vec![0.0; m],
            warm: Vec::new(),
        }
    }

    pub fn n(&self) -> usize {
        self.n
    }

    pub fn m(&self) -> usize {
        self.m
    }

    /// The active set of the last Solved call (rows of G, in the order they were added): the
    /// next solve's warm start.
    pub fn warm_start(&self) -> &[u16] {
        &self.warm
    }

    /// Set the next solve's warm start (rows of G; out-of-range rows are ignored).
    pub fn set_warm_start(&mut self, rows: &[u16]) {
        self.warm.clear();
        self.warm.extend(rows.iter().copied().filter(|&i| (i as usize) < self.m));
    }

    /// Solve with H (strictly positive definite), q, h.
    pub fn solve(&mut self, h: &DMatrix<f64>, q: &DVector<f64>, hb: &DVector<f64>) -> QpSolution {
        let t0 = Instant::now();
        let (status, iterations) = self.run(h, q, hb);
        let (n, m) = (self.n, self.m);
        let mut sol = QpSolution { iterations, ..QpSolution::failed(n, m, status, 0.0) };
        if status == QpStatus::Solved {
            sol.x.copy_from_slice(&self.x);
            sol.s.copy_from_slice(&self.s);
            self.for_each_dual(|i, z| sol.z[i] = z);
        }
        sol.seconds = t0.elapsed().as_secs_f64();
        sol
    }

    /// The primal point of the last `run` (meaningful when it returned Solved).
    pub(super) fn x(&self) -> &[f64] {
        &self.x
    }

    /// The slacks h - G x of the last `run` (when Solved).
    pub(super) fn slacks(&self) -> &[f64] {
        &self.s
    }

    /// The nonzero duals of the last `run` (when Solved): f(row, z_row) for each working-set row.
    pub(super) fn for_each_dual(&self, mut f: impl FnMut(usize, f64)) {
        for (k, &i) in self.active.iter().enumerate() {
            f(i, self.u[k].max(0.0));
        }
    }
}

#[cfg(test)]
mod tests;

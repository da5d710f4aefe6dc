//! A dense QP `min 1/2 x'Hx + q'x  s.t.  G x <= h` solved by clarabel; the solver object is
//! built once from canonical data and then only updated (data-update API), so that a solver
//! rebuilt after a snapshot restore behaves bit for bit like the one it replaces.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector};
use std::time::Instant;

/// Status code reported to the caller: 0 = not run, 1 Solved, 2 PrimalInfeasible, 3 DualInfeasible,
/// 4 AlmostSolved, 5 AlmostPrimalInfeasible, 6 AlmostDualInfeasible, 7 MaxIterations, 8 MaxTime,
/// 9 NumericalError, 10 InsufficientProgress, 11 CallbackTerminated, 12 setup/update error.
pub fn status_code(s: SolverStatus) -> i32 {
    match s {
        SolverStatus::Unsolved => 0,
        SolverStatus::Solved => 1,
        SolverStatus::PrimalInfeasible => 2,
        SolverStatus::DualInfeasible => 3,
        SolverStatus::AlmostSolved => 4,
        SolverStatus::AlmostPrimalInfeasible => 5,
        SolverStatus::AlmostDualInfeasible => 6,
        SolverStatus::MaxIterations => 7,
        SolverStatus::MaxTime => 8,
        SolverStatus::NumericalError => 9,
        SolverStatus::InsufficientProgress => 10,
        SolverStatus::CallbackTerminated => 11,
    }
}

/// clarabel's iterative refinement of each KKT solve, off: on these small dense, well-scaled QPs
/// (<= 28 variables, <= 112 rows) the refinement's residual products cost ~40 % of the solve time
/// and change the closed-loop figures only in the fourth significant digit (the 1e-7 stopping
/// tolerance `qp.tol` dominates the solution's error). Measured (bench `step`, LMPC, same session):
/// whole step median 0.85 ms with refinement, 0.52 ms without; the same iteration counts.
pub const ITERATIVE_REFINEMENT: bool = false;

/// Code for a failure before clarabel ran (setup or data update refused).
pub const STATUS_SETUP_ERROR: i32 = 12;

/// Only Solved and AlmostSolved give a usable input.
pub fn status_usable(code: i32) -> bool {
    code == 1 || code == 4
}

/// One solve's outcome.
#[derive(Clone, Debug)]
pub struct QpSolution {
    pub x: Vec<f64>,
    /// Dual of `G x <= h` (z >= 0) and slack s = h - G x (s >= 0).
    pub z: Vec<f64>,
    pub s: Vec<f64>,
    pub status: i32,
    pub seconds: f64,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// A QP of fixed size and fixed constraint matrix G; H, q, h change between solves.
pub struct DenseQp {
    n: usize,
    g: CscMatrix<f64>,
    h_pattern: CscMatrix<f64>,
    settings: DefaultSettings<f64>,
    solver: Option<DefaultSolver<f64>>,
    vals: Vec<f64>,
}

fn upper_dense_pattern(n: usize) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::with_capacity(n * (n + 1) / 2);
    colptr.push(0);
    for j in 0..n {
        for i in 0..=j {
            rowval.push(i);
        }
        colptr.push(rowval.len());
    }
    let nnz = rowval.len();
    CscMatrix::new(n, n, colptr, rowval, vec![0.0; nnz])
}

fn dense_to_csc(m: &DMatrix<f64>) -> CscMatrix<f64> {
    let (r, c) = m.shape();
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..c {
        for i in 0..r {
            if m[(i, j)] != 0.0 {
                rowval.push(i);
                nzval.push(m[(i, j)]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(r, c, colptr, rowval, nzval)
}

impl DenseQp {
    /// A QP with n variables and the constant constraint matrix G (rows = inequalities).
    pub fn new(n: usize, g: &DMatrix<f64>, max_iter: u32, tol: f64) -> Self {
        assert_eq!(g.ncols(), n);
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .max_iter(max_iter)
            .tol_gap_abs(tol)
            .tol_gap_rel(tol)
            .tol_feas(tol)
            .tol_ktratio(tol.sqrt().min(1e-6))
            .iterative_refinement_enable(ITERATIVE_REFINEMENT)
            .build()
            .expect("valid clarabel settings");
        Self { n, g: dense_to_csc(g), h_pattern: upper_dense_pattern(n), settings, solver: None, vals: Vec::new() }
    }

    pub fn n(&self) -> usize {
        self.n
    }

    pub fn m(&self) -> usize {
        self.g.m
    }

    fn upper_vals(&mut self, h: &DMatrix<f64>) {
        self.vals.clear();
        for j in 0..self.n {
            for i in 0..=j {
                self.vals.push(0.5 * (h[(i, j)] + h[(j, i)]));
            }
        }
    }

    /// Solve with H (symmetric positive semidefinite), q, h. `canonical_h` is used once to build
    /// the solver (its equilibration is computed from it and kept).
    pub fn solve(&mut self, canonical_h: &DMatrix<f64>, h: &DMatrix<f64>, q: &DVector<f64>, hb: &DVector<f64>) -> QpSolution {
        let t0 = Instant::now();
        let m = self.g.m;
        let fail = |t0: Instant, n: usize| QpSolution {
            x: vec![0.0; n],
            z: vec![0.0; m],
            s: vec![0.0; m],
            status: STATUS_SETUP_ERROR,
            seconds: t0.elapsed().as_secs_f64(),
            iterations: 0,
        };
        if self.solver.is_none() {
            self.upper_vals(canonical_h);
            let mut p = self.h_pattern.clone();
            p.nzval.copy_from_slice(&self.vals);
            let zq = vec![0.0; self.n];
            let cones = [SupportedConeT::NonnegativeConeT(m)];
            let b0: Vec<f64> = hb.iter().map(|v| v.abs().max(1.0)).collect();
            match DefaultSolver::new(&p, &zq, &self.g, &b0, &cones, self.settings.clone()) {
                Ok(s) => self.solver = Some(s),
                Err(_) => return fail(t0, self.n),
            }
        }
        self.upper_vals(h);
        let solver = self.solver.as_mut().expect("built above");
        if solver.update_P(&self.vals).is_err() || solver.update_q(&q.as_slice().to_vec()).is_err() || solver.update_b(&hb.as_slice().to_vec()).is_err() {
            return fail(t0, self.n);
        }
        solver.solve();
        let status = status_code(solver.solution.status);
        QpSolution {
            x: solver.solution.x.clone(),
            z: solver.solution.z.clone(),
            s: solver.solution.s.clone(),
            status,
            seconds: t0.elapsed().as_secs_f64(),
            iterations: solver.info.iterations,
        }
    }
}

//! The dual active-set method of Goldfarb and Idnani on one block of a stage-wise OCP, its
//! equality-constrained QPs solved by the Riccati recursion of [`Riccati`]: O(N) per working-set
//! change instead of the dense method's O(N^2) (and its O(N^3) factorization when H changes).
//!
//! Rows (as the condensed QP's G, per input component k and stage i): `u_ik <= hi` (kind 0),
//! `-u_ik <= -lo` (1), and with increments, for i >= 1, `u_ik - u_(i-1)k <= inc_hi` (2) and
//! `-(u_ik - u_(i-1)k) <= -inc_lo` (3). Local row r = kind N nu + i nu + k.
//!
//! The method is the one of [`ActiveSetQp`](super::active_set::ActiveSetQp) (dual feasible
//! working set W, the most violated row p added along the primal and dual directions, a
//! multiplier reaching 0 first dropped), written with solves instead of factor updates: the
//! minimizer on W with p's row held at a value b is affine in b, so one solve on W + {p} (p at its
//! bound) gives the whole path from the current point; a partial step moves along it to the first
//! multiplier of W that reaches 0 and drops that row; a full step adds p. Rows of W + {p} that are
//! linearly dependent form a chain on one component (two rows fixing u_ik, joined by increment
//! rows): the relation is known in closed form, and the step is GI's pure dual step along it.
//!
//! Warm start: the last active set (moved one stage earlier by the caller for a new sample),
//! made dual feasible by dropping every negative multiplier at once (and again, until none is);
//! then, in at most `BULK_ROUNDS` rounds, every violated row added at once and the negative
//! multipliers dropped again. Any dual feasible working set is a valid start of the method, which
//! then reaches the same optimum: these rounds only make a change of many rows (a saturation
//! over the whole horizon that comes or goes) a few solves instead of one per row.
//!
//! Before each solve the working set is reduced to one equality per component and stage
//! ([`Mode`]): a box row fixes u_ik; an increment row links u_ik to u_(i-1)k; both at one (i, k)
//! fix u_ik and, through the increment, u_(i-1)k (and so on down a chain of increment rows). The
//! multipliers of the reduced equalities map back onto the rows along the chains.
//!
//! The parts: `reduction` (the rows' h and slacks, the working set reduced to [`Mode`]s, the
//! minimizer on it), `working_set` (the method's steps, the dual feasible warm start).

mod reduction;
mod working_set;

use super::riccati::{BlockCost, Mode, Riccati};

/// The bounds of one block's rows (each n x nu, stage-major; the increment bounds of stage 0
/// unused: its increment from u(-1) is part of its box).
#[derive(Clone, Debug, Default)]
pub struct Bounds {
    pub hi: Vec<f64>,
    pub lo: Vec<f64>,
    pub inc_hi: Vec<f64>,
    pub inc_lo: Vec<f64>,
}

/// Where the fixed value of a component comes from in the reduction of the working set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Source {
    None,
    /// A box row of this stage.
    Row(usize),
    /// The fix of stage i + 1 carried down through its increment row (this row).
    Carried(usize),
}

/// The Goldfarb-Idnani method on one block, warm-started from its last active set.
#[derive(Clone, Debug)]
pub struct StageActiveSet {
    ric: Riccati,
    n: usize,
    nu: usize,
    rows: usize,
    max_iter: u32,
    tol: f64,
    /// The working set (rows, in the order added), membership, multipliers per row.
    active: Vec<usize>,
    in_active: Vec<bool>,
    mult: Vec<f64>,
    warm: Vec<u16>,
    // the reduction
    modes: Vec<Mode>,
    t: Vec<f64>,
    box_at: Vec<usize>,
    inc_at: Vec<usize>,
    source: Vec<Source>,
    link: Vec<usize>,
    /// The solve's multipliers per row (rows of the solved set), the current point, the row values.
    z: Vec<f64>,
    x: Vec<f64>,
    slack: Vec<f64>,
    /// Whether the next inner solve has the data of the one before (a later step of one QP).
    same_data: bool,
    /// Per row, this solve's h (+inf for the rows that do not exist: stage 0's increments), its
    /// accepted violation -tol (|n_r| + |h_r|) and 1 / |n_r|.
    h: Vec<f64>,
    thr: Vec<f64>,
    inv_norm: Vec<f64>,
}

const NONE: usize = usize::MAX;

/// Rounds of the bulk warm start (every violated row added at once, then the negative
/// multipliers dropped) before the method proper.
const BULK_ROUNDS: usize = 2;

/// The linear relation sum c_r n_r = 0 among dependent rows.
type Relation = Vec<(usize, f64)>;

enum Eqp {
    Solved,
    Dependent(Relation),
    Failed,
}

impl StageActiveSet {
    /// The method on a block of `cost`; `inc`: the block has increment rows (a rate block).
    pub fn new(cost: BlockCost, inc: bool, max_iter: u32, tol: f64) -> Self {
        let (n, nu) = (cost.n, cost.nu);
        assert!(!inc || cost.rate, "increment rows need the previous input in the state");
        let rows = if inc { 4 } else { 2 } * n * nu;
        Self {
            ric: Riccati::new(cost),
            n,
            nu,
            rows,
            max_iter,
            tol,
            active: Vec::new(),
            in_active: vec![false; rows],
            mult: vec![0.0; rows],
            warm: Vec::new(),
            modes: vec![Mode::Free; n * nu],
            t: vec![0.0; n * nu],
            box_at: vec![NONE; n * nu],
            inc_at: vec![NONE; n * nu],
            source: vec![Source::None; n * nu],
            link: vec![NONE; n * nu],
            z: vec![0.0; rows],
            x: vec![0.0; n * nu],
            slack: vec![0.0; rows],
            same_data: false,
            h: vec![0.0; rows],
            thr: vec![0.0; rows],
            inv_norm: (0..rows).map(|r| if r < 2 * n * nu { 1.0 } else { std::f64::consts::FRAC_1_SQRT_2 }).collect(),
        }
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The point of the last Solved call (n x nu).
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The slacks h - G x of the last Solved call, per row.
    pub fn slacks(&self) -> &[f64] {
        &self.slack
    }

    /// f(row, z_row) for each working-set row of the last Solved call.
    pub fn for_each_dual(&self, mut f: impl FnMut(usize, f64)) {
        for &r in &self.active {
            f(r, self.mult[r].max(0.0));
        }
    }

    /// The active set of the last Solved call (local rows, in the order added).
    pub fn warm_start(&self) -> &[u16] {
        &self.warm
    }

    /// The next solve's warm start (local rows; invalid ones ignored).
    pub fn set_warm_start(&mut self, rows: &[u16]) {
        let warm: Vec<u16> = rows.iter().copied().filter(|&r| self.valid(r as usize)).collect();
        self.warm = warm;
    }

    /// Move the warm start one stage earlier, for the next sample's QP (whose stage i is this
    /// one's i + 1): each row of stage i >= 1 to stage i - 1, an increment row of stage 1 to
    /// stage 0's box row (its increment from the applied input is part of that box), stage 0's
    /// rows dropped, the last stage's kept for the new last stage too.
    pub fn shift_warm_start(&mut self) {
        let (n, nu) = (self.n, self.nu);
        let nn = n * nu;
        let mut out: Vec<u16> = Vec::with_capacity(self.warm.len() + nu);
        let mut push = |r: usize| {
            if !out.contains(&(r as u16)) {
                out.push(r as u16);
            }
        };
        for &w in &self.warm {
            let (kind, i, k) = self.split(w as usize);
            if i == 0 {
                continue;
            }
            let kind_to = if kind >= 2 && i == 1 { kind - 2 } else { kind };
            push(kind_to * nn + (i - 1) * nu + k);
            if i + 1 == n {
                push(w as usize);
            }
        }
        self.warm = out;
    }

    fn valid(&self, r: usize) -> bool {
        let nn = self.n * self.nu;
        r < self.rows && (r < 2 * nn || (r % nn) / self.nu >= 1)
    }

    /// (kind, stage, component) of a row.
    fn split(&self, r: usize) -> (usize, usize, usize) {
        let nn = self.n * self.nu;
        (r / nn, (r % nn) / self.nu, r % self.nu)
    }

    /// +1 for an upper-bound row, -1 for a lower one.
    fn sigma(&self, r: usize) -> f64 {
        if self.split(r).0.is_multiple_of(2) {
            1.0
        } else {
            -1.0
        }
    }
}

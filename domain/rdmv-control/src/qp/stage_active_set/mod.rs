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

use super::riccati::{BlockCost, BlockData, Mode, Riccati};
use super::solution::QpStatus;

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

    /// This solve's h per row and accepted violations.
    fn prepare_rows(&mut self, b: &Bounds) {
        let nn = self.n * self.nu;
        for j in 0..nn {
            self.h[j] = b.hi[j];
            self.h[nn + j] = -b.lo[j];
        }
        if self.rows > 2 * nn {
            for j in 0..nn {
                let first = j < self.nu;
                self.h[2 * nn + j] = if first { f64::INFINITY } else { b.inc_hi[j] };
                self.h[3 * nn + j] = if first { f64::INFINITY } else { -b.inc_lo[j] };
            }
        }
        for r in 0..self.rows {
            self.thr[r] = -self.tol * (1.0 / self.inv_norm[r] + self.h[r].abs());
        }
    }

    /// The slacks h - G x of every row at x (`in_solution`: the inner solve's point, else `x`;
    /// +inf for the rows that do not exist).
    fn slacks_at(&mut self, in_solution: bool) {
        let (nn, nu) = (self.n * self.nu, self.nu);
        let (h, s) = (&self.h, &mut self.slack);
        let x = if in_solution { self.ric.u() } else { &self.x };
        for j in 0..nn {
            s[j] = h[j] - x[j];
            s[nn + j] = h[nn + j] + x[j];
        }
        if self.rows > 2 * nn {
            for j in 0..nn {
                let d = if j < nu { 0.0 } else { x[j] - x[j - nu] };
                s[2 * nn + j] = h[2 * nn + j] - d;
                s[3 * nn + j] = h[3 * nn + j] + d;
            }
        }
    }

    /// Reduce the rows `set` to one equality per component and stage (`modes`, `t`), or the
    /// relation of the rows that are dependent.
    fn reduce(&mut self, set: &[usize], b: &Bounds) -> Result<(), Relation> {
        let (n, nu) = (self.n, self.nu);
        self.box_at.iter_mut().for_each(|v| *v = NONE);
        self.inc_at.iter_mut().for_each(|v| *v = NONE);
        for &r in set {
            let (kind, i, k) = self.split(r);
            let slot = if kind < 2 { &mut self.box_at[i * nu + k] } else { &mut self.inc_at[i * nu + k] };
            if *slot != NONE {
                // two rows on the same u_ik (or the same increment): n_r = +-n_other
                let o = *slot;
                return Err(vec![(o, self.sigma(o)), (r, -self.sigma(r))]);
            }
            *slot = r;
        }
        for k in 0..nu {
            // a fix carried down from stage i + 1: (value, the increment row that carried it)
            let mut carried: Option<(f64, usize)> = None;
            for i in (0..n).rev() {
                let j = i * nu + k;
                let (bx, ic) = (self.box_at[j], self.inc_at[j]);
                let fix = match (bx, carried) {
                    (NONE, None) => None,
                    (NONE, Some((v, l))) => Some((v, Source::Carried(l))),
                    (r, None) => Some((if self.split(r).0 == 0 { b.hi[j] } else { b.lo[j] }, Source::Row(r))),
                    (r, Some(_)) => return Err(self.chain_relation(r, i, k)),
                };
                self.link[j] = ic;
                let d = |me: &Self| if me.split(ic).0 == 2 { b.inc_hi[j] } else { b.inc_lo[j] };
                carried = None;
                match (fix, ic) {
                    (Some((v, src)), NONE) => {
                        (self.modes[j], self.t[j], self.source[j]) = (Mode::Fixed, v, src);
                    }
                    (Some((v, src)), _) => {
                        // u_ik fixed and linked to u_(i-1)k: that one is fixed too
                        (self.modes[j], self.t[j], self.source[j]) = (Mode::Fixed, v, src);
                        carried = Some((v - d(self), ic));
                    }
                    (None, NONE) => {
                        (self.modes[j], self.t[j], self.source[j]) = (Mode::Free, 0.0, Source::None);
                    }
                    (None, _) => {
                        (self.modes[j], self.t[j], self.source[j]) = (Mode::Linked, d(self), Source::None);
                    }
                }
            }
            debug_assert!(carried.is_none(), "stage 0 has no increment rows");
        }
        Ok(())
    }

    /// The relation of a box row `r` at (i, k) with the fix carried down to it: the chain's top
    /// box row, the increment rows from stage i + 1 up to it, and r (sum c n = 0).
    fn chain_relation(&self, r: usize, i: usize, k: usize) -> Relation {
        let nu = self.nu;
        let mut rel = vec![(r, -self.sigma(r))];
        let mut s = i + 1;
        loop {
            let j = s * nu + k;
            let l = self.link[j];
            rel.push((l, -self.sigma(l)));
            match self.source[j] {
                Source::Carried(_) => s += 1,
                Source::Row(top) => {
                    rel.push((top, self.sigma(top)));
                    return rel;
                }
                Source::None => unreachable!("a carried fix starts at a box row"),
            }
        }
    }

    /// The minimizer on the rows `set` (into the Riccati solution) and their multipliers (`z`).
    fn eqp(&mut self, set: &[usize], data: &BlockData, b: &Bounds) -> Eqp {
        if let Err(rel) = self.reduce(set, b) {
            return Eqp::Dependent(rel);
        }
        let same_data = std::mem::replace(&mut self.same_data, true);
        if !self.ric.solve(data, &self.modes, &self.t, same_data) {
            return Eqp::Failed;
        }
        let (n, nu) = (self.n, self.nu);
        let nm = &self.ric.nu_mult();
        for k in 0..nu {
            // up each chain: a carried fix's multiplier also acts on the rows above it
            let mut acc = 0.0;
            for i in 0..n {
                let j = i * nu + k;
                match (self.modes[j], self.source[j]) {
                    (Mode::Fixed, Source::Carried(l)) => {
                        acc += nm[j];
                        self.z[l] = -self.sigma(l) * acc;
                    }
                    (Mode::Fixed, Source::Row(r)) => {
                        self.z[r] = self.sigma(r) * (acc + nm[j]);
                        acc = 0.0;
                    }
                    (Mode::Linked, _) => {
                        let l = self.link[j];
                        self.z[l] = self.sigma(l) * nm[j];
                    }
                    _ => {}
                }
            }
        }
        Eqp::Solved
    }

    /// Solve the block's QP; the result stays in the solver (`x`, `slacks`, `for_each_dual`):
    /// (status, working-set changes).
    pub fn solve(&mut self, data: &BlockData, b: &Bounds) -> (QpStatus, u32) {
        let fin = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(fin(&data.a) && fin(&data.b) && fin(&data.x0) && fin(&data.u_prev) && fin(&data.gx) && fin(&data.c))
            || !(fin(&b.hi) && fin(&b.lo) && fin(&b.inc_hi) && fin(&b.inc_lo))
        {
            self.warm.clear();
            return (QpStatus::NumericalError, 0);
        }
        self.same_data = false;
        self.prepare_rows(b);
        let status = self.run(data, b);
        if status.0 != QpStatus::Solved {
            self.warm.clear();
        }
        status
    }

    fn run(&mut self, data: &BlockData, b: &Bounds) -> (QpStatus, u32) {
        let mut iterations = 0u32;
        self.in_active.iter_mut().for_each(|v| *v = false);
        // warm start: the last active set (shifted by the caller for a new sample)
        let mut active: Vec<usize> = Vec::with_capacity(self.warm.len() + 1);
        for &w in &self.warm {
            let r = w as usize;
            if self.valid(r) && !self.in_active[r] {
                self.in_active[r] = true;
                active.push(r);
            }
        }
        if let Err(status) = self.dual_feasible(&mut active, data, b, &mut iterations) {
            return (status, iterations);
        }
        // then, in bulk, every violated row at once, and again the negative multipliers dropped:
        // a dual feasible start as good as its rows are (a saturation over the whole horizon
        // that comes or goes in one sample is one solve, not one per stage); the method proper
        // goes on from it to the same optimum
        for _ in 0..BULK_ROUNDS {
            let mut violated: Vec<(f64, usize)> = Vec::new();
            self.slacks_at(true);
            for r in 0..self.rows {
                let s = self.slack[r];
                if s < self.thr[r] && !self.in_active[r] {
                    violated.push((s * self.inv_norm[r], r));
                }
            }
            if violated.len() < 2 {
                break;
            }
            violated.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            if iterations >= self.max_iter {
                return (QpStatus::MaxIterations, iterations);
            }
            iterations += 1;
            for &(_, r) in &violated {
                self.in_active[r] = true;
                active.push(r);
            }
            if let Err(status) = self.dual_feasible(&mut active, data, b, &mut iterations) {
                return (status, iterations);
            }
        }
        self.x.copy_from_slice(self.ric.u());
        for &r in &active {
            self.mult[r] = self.z[r];
            self.in_active[r] = true;
        }
        loop {
            // step 1: the most violated row (as a distance), ties to the lowest index
            let (mut p, mut worst) = (NONE, 0.0);
            self.slacks_at(false);
            for r in 0..self.rows {
                let s = self.slack[r];
                if s < self.thr[r] && s * self.inv_norm[r] < worst && !self.in_active[r] {
                    worst = s * self.inv_norm[r];
                    p = r;
                }
            }
            if p == NONE {
                self.active = active;
                if !self.x.iter().all(|v| v.is_finite()) {
                    return (QpStatus::NumericalError, iterations);
                }
                self.warm.clear();
                self.warm.extend(self.active.iter().map(|&r| r as u16));
                return (QpStatus::Solved, iterations);
            }
            // step 2: move along the path to p's bound, dropping the rows whose multiplier reaches 0
            // (p's own multiplier only grows on the way: not needed for the steps)
            loop {
                if iterations >= self.max_iter {
                    self.active = active;
                    return (QpStatus::MaxIterations, iterations);
                }
                iterations += 1;
                active.push(p);
                let solved = self.eqp(&active, data, b);
                active.pop();
                match solved {
                    Eqp::Failed => {
                        self.active = active;
                        return (QpStatus::NumericalError, iterations);
                    }
                    Eqp::Dependent(rel) => {
                        // no primal direction: p's normal is a combination of the working set's,
                        // n_p = sum r_a n_a; the dual step drops the first row whose multiplier
                        // reaches 0 along u_a - t r_a
                        let cp = rel.iter().find(|(r, _)| *r == p).map(|(_, c)| *c);
                        let Some(cp) = cp else {
                            self.active = active;
                            return (QpStatus::NumericalError, iterations);
                        };
                        let (mut t, mut kdrop) = (f64::INFINITY, NONE);
                        for &(a, c) in rel.iter().filter(|(a, _)| *a != p) {
                            let ra = -c / cp;
                            if ra > 0.0 && self.mult[a] / ra < t {
                                t = self.mult[a] / ra;
                                kdrop = a;
                            }
                        }
                        if kdrop == NONE {
                            self.active = active;
                            return (QpStatus::PrimalInfeasible, iterations);
                        }
                        for &(a, c) in rel.iter().filter(|(a, _)| *a != p) {
                            self.mult[a] -= t * (-c / cp);
                        }
                        self.drop_row(&mut active, kdrop);
                    }
                    Eqp::Solved => {
                        // the path from the current point (tau = 0) to the minimizer on W + {p} (1)
                        let zmax = active.iter().chain([&p]).fold(0.0f64, |m, &r| m.max(self.z[r].abs()));
                        let (mut tau, mut kdrop) = (1.0, NONE);
                        for &a in &active {
                            let za = self.z[a];
                            if za < -1e-13 * zmax {
                                let ta = self.mult[a] / (self.mult[a] - za);
                                if ta < tau {
                                    tau = ta;
                                    kdrop = a;
                                }
                            }
                        }
                        if kdrop == NONE {
                            self.x.copy_from_slice(self.ric.u());
                            for &a in &active {
                                self.mult[a] = self.z[a];
                            }
                            self.mult[p] = self.z[p];
                            self.in_active[p] = true;
                            active.push(p);
                            break;
                        }
                        for (x, xn) in self.x.iter_mut().zip(self.ric.u()) {
                            *x += tau * (xn - *x);
                        }
                        for &a in &active {
                            self.mult[a] += tau * (self.z[a] - self.mult[a]);
                        }
                        self.drop_row(&mut active, kdrop);
                    }
                }
            }
        }
    }

    /// Make `active` (flagged in `in_active`) a dual feasible working set: without the rows that
    /// make it dependent (the later of each dependent group), solved, and while some multiplier
    /// is negative, every negative one dropped and solved again (each solve one iteration).
    fn dual_feasible(
        &mut self,
        active: &mut Vec<usize>,
        data: &BlockData,
        b: &Bounds,
        iterations: &mut u32,
    ) -> Result<(), QpStatus> {
        loop {
            loop {
                match self.eqp(active, data, b) {
                    Eqp::Solved => break,
                    Eqp::Failed => return Err(QpStatus::NumericalError),
                    Eqp::Dependent(rel) => {
                        let last = rel.iter().filter_map(|(r, _)| active.iter().position(|s| s == r)).max();
                        match last {
                            Some(pos) => {
                                let r = active.remove(pos);
                                self.in_active[r] = false;
                            }
                            None => return Err(QpStatus::NumericalError),
                        }
                    }
                }
            }
            if active.iter().all(|&r| self.z[r] >= 0.0) {
                return Ok(());
            }
            if *iterations >= self.max_iter {
                return Err(QpStatus::MaxIterations);
            }
            *iterations += 1;
            let z = &self.z;
            let in_active = &mut self.in_active;
            active.retain(|&r| {
                let keep = z[r] >= 0.0;
                in_active[r] = keep;
                keep
            });
        }
    }

    fn drop_row(&mut self, active: &mut Vec<usize>, r: usize) {
        if let Some(pos) = active.iter().position(|&a| a == r) {
            active.remove(pos);
        }
        self.in_active[r] = false;
        self.mult[r] = 0.0;
    }
}

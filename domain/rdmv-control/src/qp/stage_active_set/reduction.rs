//! The working set reduced to one equality per component and stage ([`Mode`]) and the minimizer on it.

use super::{Bounds, Eqp, Relation, Source, StageActiveSet, NONE};
use crate::qp::riccati::{BlockData, Mode};

impl StageActiveSet {
    /// This solve's h per row and accepted violations.
    pub(super) fn prepare_rows(&mut self, b: &Bounds) {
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
    pub(super) fn slacks_at(&mut self, in_solution: bool) {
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
    pub(super) fn eqp(&mut self, set: &[usize], data: &BlockData, b: &Bounds) -> Eqp {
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
}

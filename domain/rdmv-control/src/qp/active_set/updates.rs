//! The working set's factors and its equality-constrained minimizer: J' n of a row, a row added
//! to or dropped from J, R by Givens rotations (O(n^2) each, never refactored), and x, u on the
//! working set.

use super::ActiveSetQp;
use crate::condense::tr_mul_vec;

/// A constraint normal counts as linearly dependent on the working set's when the part of
/// `J' n` outside the working set's columns is below this fraction of `|J' n|`.
const DEPENDENT: f64 = 1e-10;

impl ActiveSetQp {
    /// d = J' n_i for the normal n_i = -g_i of row i.
    pub(super) fn j_t_normal(&mut self, i: usize) {
        let n = self.n;
        for c in 0..n {
            let col = &self.j[c * n..(c + 1) * n];
            let mut v = 0.0;
            for k in self.rp[i]..self.rp[i + 1] {
                v -= self.vals[k] * col[self.cols[k]];
            }
            self.d[c] = v;
        }
    }

    /// g_i' x.
    #[inline(always)]
    pub(super) fn row_dot(&self, i: usize, x: &[f64]) -> f64 {
        (self.rp[i]..self.rp[i + 1]).map(|k| self.vals[k] * x[self.cols[k]]).sum()
    }

    /// Whether the normal whose J' n is in `d` is linearly dependent on the working set's.
    pub(super) fn dependent(&self) -> bool {
        let q = self.active.len();
        let all: f64 = self.d.iter().map(|v| v * v).sum();
        let outside: f64 = self.d[q..].iter().map(|v| v * v).sum();
        outside <= DEPENDENT * DEPENDENT * all
    }

    /// Add row i (its J' n in `d`) to the working set with multiplier ui: Givens rotations zero
    /// d[q+1..n] into d[q] (applied to J's columns), d[0..=q] becomes R's new column.
    pub(super) fn add(&mut self, i: usize, ui: f64) {
        let (n, q) = (self.n, self.active.len());
        for c in (q + 1..n).rev() {
            let (a, b) = (self.d[c - 1], self.d[c]);
            if b == 0.0 {
                continue;
            }
            let hyp = a.hypot(b);
            let (cs, sn) = (a / hyp, b / hyp);
            self.d[c - 1] = hyp;
            self.d[c] = 0.0;
            let (left, right) = self.j.split_at_mut(c * n);
            let (cl, cr) = (&mut left[(c - 1) * n..c * n], &mut right[..n]);
            for (pl, rl) in cl.iter_mut().zip(cr.iter_mut()) {
                let (p, r) = (*pl, *rl);
                *pl = cs * p + sn * r;
                *rl = -sn * p + cs * r;
            }
        }
        for k in 0..=q {
            self.r[k + q * n] = self.d[k];
        }
        self.active.push(i);
        self.in_active[i] = true;
        self.u.push(ui);
    }

    /// Drop the working set's entry at position k: R's columns after k shift left and the
    /// subdiagonal they bring is rotated away (the same rotations on J's columns).
    pub(super) fn drop(&mut self, k: usize) {
        let (n, q) = (self.n, self.active.len());
        for c in k..q - 1 {
            for row in 0..=c + 1 {
                self.r[row + c * n] = self.r[row + (c + 1) * n];
            }
        }
        for row in 0..q {
            self.r[row + (q - 1) * n] = 0.0;
        }
        for c in k..q - 1 {
            let (a, b) = (self.r[c + c * n], self.r[c + 1 + c * n]);
            if b == 0.0 {
                continue;
            }
            let hyp = a.hypot(b);
            let (cs, sn) = (a / hyp, b / hyp);
            self.r[c + c * n] = hyp;
            self.r[c + 1 + c * n] = 0.0;
            for jc in c + 1..q - 1 {
                let (p, r) = (self.r[c + jc * n], self.r[c + 1 + jc * n]);
                self.r[c + jc * n] = cs * p + sn * r;
                self.r[c + 1 + jc * n] = -sn * p + cs * r;
            }
            let (left, right) = self.j.split_at_mut((c + 1) * n);
            let (cl, cr) = (&mut left[c * n..], &mut right[..n]);
            for (pl, rl) in cl.iter_mut().zip(cr.iter_mut()) {
                let (p, r) = (*pl, *rl);
                *pl = cs * p + sn * r;
                *rl = -sn * p + cs * r;
            }
        }
        let i = self.active.remove(k);
        self.in_active[i] = false;
        self.u.remove(k);
    }

    /// x and u of the equality-constrained minimizer on the working set (n_j'x = -h_j):
    /// v = R^-T b, x = J1 v - J2 J2' q, u = R^-1 (v + J1' q), b_j = -h_{A_j}.
    // the loops index R, J and the working set by the algorithm's row and column numbers (R and J
    // stored by columns), as Goldfarb-Idnani write them; iterators would hide which entry each reads
    #[allow(clippy::needless_range_loop)]
    pub(super) fn eqp(&mut self, q: &[f64], hb: &[f64]) {
        let (n, na) = (self.n, self.active.len());
        let v = &mut self.rv;
        for i in 0..na {
            let mut t = -hb[self.active[i]];
            for k in 0..i {
                t -= self.r[k + i * n] * v[k];
            }
            v[i] = t / self.r[i + i * n];
        }
        // J' q: one sum per column, in k order (J by columns: J' q is `tr_mul_vec`)
        tr_mul_vec(&self.j, n, q, &mut self.jq);
        self.x.iter_mut().for_each(|x| *x = 0.0);
        for c in 0..n {
            let col = &self.j[c * n..(c + 1) * n];
            let jq = self.jq[c];
            let w = if c < na {
                self.z[c] = v[c] + jq; // u's right-hand side, kept in z for the back substitution
                v[c]
            } else {
                -jq
            };
            for (x, a) in self.x.iter_mut().zip(col) {
                *x += w * a;
            }
        }
        for i in (0..na).rev() {
            let mut t = self.z[i];
            for k in i + 1..na {
                t -= self.r[i + k * n] * self.u[k];
            }
            self.u[i] = t / self.r[i + i * n];
        }
    }
}

//! The method's steps on the working set: the warm start's factorization and its negative
//! multipliers dropped, then step 1 (the most violated row) and step 2 (primal and dual steps
//! until that row joins the working set, each blocking row dropped), to optimality,
//! infeasibility or the iteration limit.

use super::super::solution::QpStatus;
use super::ActiveSetQp;
use nalgebra::{DMatrix, DVector};

impl ActiveSetQp {
    /// The method on H, q, h, its result left in the solver (`x`, `slacks`, `for_each_dual`):
    /// (status, working-set changes).
    // row i of G, its slack s_i and its flags are indexed together, as the algorithm's step 1 reads them
    #[allow(clippy::needless_range_loop)]
    pub(in crate::qp) fn run(&mut self, h: &DMatrix<f64>, q: &DVector<f64>, hb: &DVector<f64>) -> (QpStatus, u32) {
        let (n, m) = (self.n, self.m);
        if h.shape() != (n, n) || q.len() != n || hb.len() != m {
            self.warm.clear();
            return (QpStatus::SetupError, 0);
        }
        if !q.as_slice().iter().chain(hb.as_slice()).all(|v| v.is_finite()) || !self.factorize(h) {
            self.warm.clear();
            return (QpStatus::NumericalError, 0);
        }
        let (q, hb) = (q.as_slice(), hb.as_slice());
        // the accepted violation of each row, -tol (|g_i| + |h_i|), for this solve's h
        self.thr.clear();
        self.thr.extend(self.row_norm.iter().zip(hb).map(|(r, h)| -self.tol * (r + h.abs())));
        self.j.copy_from_slice(&self.linv_t);
        self.r.iter_mut().for_each(|v| *v = 0.0);
        for &i in &self.active {
            self.in_active[i] = false;
        }
        self.active.clear();
        self.u.clear();
        let mut iterations = 0u32;
        // warm start: factorize W (independent rows only), x and u on it, negative u dropped
        let warm = std::mem::take(&mut self.warm);
        for &w in &warm {
            let i = w as usize;
            if self.in_active[i] || self.active.len() == n {
                continue;
            }
            self.j_t_normal(i);
            if !self.dependent() {
                self.add(i, 0.0);
            }
        }
        self.warm = warm;
        self.eqp(q, hb);
        loop {
            let (k, umin) = self
                .u
                .iter()
                .enumerate()
                .fold((usize::MAX, 0.0), |(k, m), (j, &v)| if v < m { (j, v) } else { (k, m) });
            if umin >= 0.0 {
                break;
            }
            if iterations >= self.max_iter {
                self.warm.clear();
                return (QpStatus::MaxIterations, iterations);
            }
            self.drop(k);
            iterations += 1;
            self.eqp(q, hb);
        }
        loop {
            // step 1: the most violated row (as a distance), ties to the lowest index
            let mut p = usize::MAX;
            let mut worst = 0.0;
            for i in 0..m {
                let si = hb[i] - self.row_dot(i, &self.x);
                self.s[i] = si;
                // skip: in the working set, or a zero row (its threshold is NaN there)
                if self.in_active[i] || self.row_norm[i] == 0.0 {
                    continue;
                }
                if si < self.thr[i] && si / self.row_norm[i] < worst {
                    worst = si / self.row_norm[i];
                    p = i;
                }
            }
            if p == usize::MAX {
                if !self.x.iter().all(|v| v.is_finite()) {
                    self.warm.clear();
                    return (QpStatus::NumericalError, iterations);
                }
                self.warm.clear();
                self.warm.extend(self.active.iter().map(|&i| i as u16));
                return (QpStatus::Solved, iterations);
            }
            let mut sp = self.s[p];
            let mut up = 0.0;
            // step 2: move along the primal/dual directions until p is added
            loop {
                if iterations >= self.max_iter {
                    self.warm.clear();
                    return (QpStatus::MaxIterations, iterations);
                }
                let na = self.active.len();
                self.j_t_normal(p);
                // z = J2 d2, r = R^-1 d1
                self.z.iter_mut().for_each(|v| *v = 0.0);
                for c in na..n {
                    let dc = self.d[c];
                    if dc != 0.0 {
                        for (zk, a) in self.z.iter_mut().zip(&self.j[c * n..(c + 1) * n]) {
                            *zk += dc * a;
                        }
                    }
                }
                for i in (0..na).rev() {
                    let mut t = self.d[i];
                    for k in i + 1..na {
                        t -= self.r[i + k * n] * self.rv[k];
                    }
                    self.rv[i] = t / self.r[i + i * n];
                }
                // partial step length: the first multiplier of A to reach 0
                let rmax = self.rv[..na].iter().fold(0.0f64, |a, v| a.max(v.abs()));
                let (mut t1, mut kdrop) = (f64::INFINITY, usize::MAX);
                for jx in 0..na {
                    let rj = self.rv[jx];
                    if rj > 1e-13 * rmax {
                        let tj = self.u[jx] / rj;
                        if tj < t1 {
                            t1 = tj;
                            kdrop = jx;
                        }
                    }
                }
                // full step length: p satisfied with equality (z'n_p = |d2|^2)
                let t2 = if self.dependent() {
                    f64::INFINITY
                } else {
                    -sp / self.d[na..].iter().map(|v| v * v).sum::<f64>()
                };
                if !t1.is_finite() && !t2.is_finite() {
                    self.warm.clear();
                    return (QpStatus::PrimalInfeasible, iterations);
                }
                iterations += 1;
                if !t2.is_finite() {
                    // dual step only: p's normal is in the span of A's; drop the blocking one
                    for jx in 0..na {
                        self.u[jx] -= t1 * self.rv[jx];
                    }
                    up += t1;
                    self.drop(kdrop);
                    continue;
                }
                let t = t1.min(t2);
                for (xk, zk) in self.x.iter_mut().zip(&self.z) {
                    *xk += t * zk;
                }
                for jx in 0..na {
                    self.u[jx] -= t * self.rv[jx];
                }
                up += t;
                if t2 <= t1 {
                    self.add(p, up);
                    break;
                }
                self.drop(kdrop);
                sp = hb[p] - self.row_dot(p, &self.x);
            }
        }
    }
}

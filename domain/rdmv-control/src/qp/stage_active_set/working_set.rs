//! The dual active-set method's steps on a block (Goldfarb-Idnani): partial and full steps, the warm start.

use super::{Bounds, Eqp, StageActiveSet, BULK_ROUNDS, NONE};
use crate::qp::riccati::BlockData;
use crate::qp::solution::QpStatus;

impl StageActiveSet {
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

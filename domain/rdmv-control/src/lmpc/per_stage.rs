//! The per-stage reading of eq. 52: the rollout along a plan, the sequential QPs on f_hat(s(i|k)).

use super::Lmpc;
use crate::qp::QpSolution;
use nalgebra::DVector;

impl Lmpc {
    /// The predicted states X(0..N-1) of a plan under the stage-varying model of eq. 52.
    pub fn rollout(&self, x0: &[f64], f_stages: &[Vec<f64>], plan: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let nx = x0.len();
        let fs: Vec<f64> = f_stages.iter().flatten().copied().collect();
        let mut xs = Vec::new();
        self.rollout_into(x0, &fs, plan, &mut xs);
        xs.chunks(nx).map(|c| c.to_vec()).collect()
    }

    /// `rollout` into one stacked buffer (X(i) at `xs[i nx..]`; the offsets f(i) stacked alike),
    /// without allocating: each product summed over the columns in order, as nalgebra's
    /// matrix-vector product (A X + B U, then + f).
    fn rollout_into(&self, x0: &[f64], fs: &[f64], plan: &[Vec<f64>], xs: &mut Vec<f64>) {
        let (nx, nu) = (x0.len(), self.nu());
        let (a, b) = (self.spec.a.as_slice(), self.spec.b.as_slice());
        xs.clear();
        xs.extend_from_slice(x0);
        for (i, u) in plan.iter().enumerate().take(plan.len().saturating_sub(1)) {
            let x = i * nx;
            for r in 0..nx {
                let mut ax = a[r] * xs[x];
                for c in 1..nx {
                    ax += a[r + c * nx] * xs[x + c];
                }
                let mut bu = b[r] * u[0];
                for (c, uc) in u.iter().enumerate().take(nu).skip(1) {
                    bu += b[r + c * nx] * uc;
                }
                xs.push(ax + bu + fs[i * nx + r]);
            }
        }
    }

    /// The per-stage reading of eq. 52 (`lmpc.fhat_per_stage = 1`): starting from the held
    /// solve's plan (`plan`, `sol`, solved with `f_held` at every stage), evaluate f_hat at the
    /// predicted s(i|k) = (X(i|k), U(i|k)) along the plan, re-solve with it, and repeat at most
    /// `max_resolves` times, stopping when f_hat along the trajectory moved by less than `tol`
    /// (inf-norm). A re-solve that fails (status not usable, or a non-finite input) or a
    /// non-finite f_hat ends the iteration with the last usable plan. The returned solution's
    /// time and iterations are summed over all the solves; `resolves` counts the re-solves.
    #[allow(clippy::too_many_arguments)]
    pub fn refine_per_stage(
        &mut self,
        x0: &[f64],
        f_held: &[f64],
        f_hat: &dyn Fn(&[f64], &mut [f64]),
        y_ref: &[f64],
        u_prev: &[f64],
        plan: Vec<Vec<f64>>,
        sol: QpSolution,
        max_resolves: u32,
        tol: f64,
    ) -> PerStage {
        let n = self.spec.n;
        let nx = self.spec.a.nrows();
        let (mut plan, mut sol) = (plan, sol);
        let (mut seconds, mut iterations) = (sol.seconds, sol.iterations);
        // f(i) stacked (n x nx), the predicted states, the query s(i|k) = (X(i|k), U(i|k))
        let mut fs: Vec<f64> = (0..n).flat_map(|_| f_held.iter().copied()).collect();
        let (mut xs, mut next, mut query) = (Vec::with_capacity(n * nx), vec![0.0; n * nx], Vec::new());
        let mut resolves = 0;
        for _ in 0..max_resolves {
            self.rollout_into(x0, &fs, &plan, &mut xs);
            for i in 0..n {
                query.clear();
                query.extend_from_slice(&xs[i * nx..(i + 1) * nx]);
                query.extend_from_slice(&plan[i]);
                f_hat(&query, &mut next[i * nx..(i + 1) * nx]);
            }
            if next.iter().any(|v| !v.is_finite()) {
                break;
            }
            let moved = fs.iter().zip(&next).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            if moved < tol {
                break;
            }
            let (p2, s2) = self.solve_stages_flat(x0, &next, y_ref, u_prev);
            seconds += s2.seconds;
            iterations += s2.iterations;
            resolves += 1;
            if !s2.status.usable() || p2.iter().flatten().any(|v| !v.is_finite()) {
                break;
            }
            std::mem::swap(&mut fs, &mut next);
            plan = p2;
            sol = s2;
        }
        sol.seconds = seconds;
        sol.iterations = iterations;
        PerStage { plan, sol, resolves, f0: fs[..nx].to_vec() }
    }

    /// Predicted outputs y(1..N) of a plan (for tests and diagnostics).
    pub fn predict(&self, x0: &[f64], f_hat: &[f64], plan: &[Vec<f64>]) -> Vec<f64> {
        let u = DVector::from_iterator(plan.len() * self.nu(), plan.iter().flat_map(|p| p.iter().copied()));
        let y = &self.cd.phi * DVector::from_row_slice(x0)
            + &self.cd.gamma * u
            + &self.cd.psi * DVector::from_row_slice(f_hat);
        y.iter().copied().collect()
    }
}

/// The outcome of the per-stage (sequential-QP) reading of eq. 52.
#[derive(Clone, Debug)]
pub struct PerStage {
    /// The plan of the last usable solve.
    pub plan: Vec<Vec<f64>>,
    /// Its solution, with `seconds` and `iterations` summed over every solve.
    pub sol: QpSolution,
    /// Re-solves after the held solve.
    pub resolves: u32,
    /// f_hat at stage 0 used by the returned plan.
    pub f0: Vec<f64>,
}

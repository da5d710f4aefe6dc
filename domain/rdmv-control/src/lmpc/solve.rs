//! OCP 55/58 solved: with f_hat held over the horizon, or with a stage-varying f_hat (eq. 52).

use super::{LinearWork, Lmpc, LmpcQp};
use crate::qp::{QpSolution, QpSolver, StageOcpData};
use nalgebra::DVector;

impl Lmpc {
    /// Solve OCP 55/58; returns the input plan U(0..N) and the raw solution.
    pub fn solve(&mut self, x0: &[f64], f_hat: &[f64], y_ref: &[f64], u_prev: &[f64]) -> (Vec<Vec<f64>>, QpSolution) {
        let mut w = std::mem::take(&mut self.work);
        let sol = match &mut self.solver {
            LmpcQp::Condensed(_) => {
                self.held_offset(f_hat, &mut w.off);
                self.linear_terms_into(x0, y_ref, u_prev, &mut w);
                let LmpcQp::Condensed(qp) = &mut self.solver else { unreachable!() };
                qp.solve(&self.h, &w.q, &w.hb)
            }
            LmpcQp::Stagewise(ocp) => {
                // a new sample: its stage i is the last one's i + 1
                ocp.shift_warm_start();
                w.fs.clear();
                for _ in 0..self.spec.n {
                    w.fs.extend_from_slice(f_hat);
                }
                self.solve_stagewise(x0, y_ref, u_prev, &mut w)
            }
        };
        self.work = w;
        let nu = self.nu();
        let plan = (0..self.spec.n).map(|i| sol.x[i * nu..(i + 1) * nu].to_vec()).collect();
        (plan, sol)
    }

    /// Solve OCP 55/58 with a stage-varying f_hat: X(i+1) = A X(i) + B U(i) + f(i), i = 0..N-1
    /// (eq. 52 with f_hat(s(i|k)) per stage); `f_stages` holds N vectors of length nx.
    pub fn solve_stages(
        &mut self,
        x0: &[f64],
        f_stages: &[Vec<f64>],
        y_ref: &[f64],
        u_prev: &[f64],
    ) -> (Vec<Vec<f64>>, QpSolution) {
        let fs: Vec<f64> = f_stages.iter().flat_map(|f| f.iter().copied()).collect();
        self.solve_stages_flat(x0, &fs, y_ref, u_prev)
    }

    /// `solve_stages` with the offsets stacked (f(i) at `fs[i nx..]`).
    pub(super) fn solve_stages_flat(
        &mut self,
        x0: &[f64],
        fs: &[f64],
        y_ref: &[f64],
        u_prev: &[f64],
    ) -> (Vec<Vec<f64>>, QpSolution) {
        let sol = match &self.solver {
            LmpcQp::Condensed(_) => {
                let fs = DVector::from_row_slice(fs);
                let (q, hb) = self.linear_terms_offset(x0, &self.cd.psi_stage * fs, y_ref, u_prev);
                let LmpcQp::Condensed(qp) = &mut self.solver else { unreachable!() };
                qp.solve(&self.h, &q, &hb)
            }
            LmpcQp::Stagewise(_) => {
                let mut w = std::mem::take(&mut self.work);
                w.fs.clear();
                w.fs.extend_from_slice(fs);
                let sol = self.solve_stagewise(x0, y_ref, u_prev, &mut w);
                self.work = w;
                sol
            }
        };
        let nu = self.nu();
        let plan = (0..self.spec.n).map(|i| sol.x[i * nu..(i + 1) * nu].to_vec()).collect();
        (plan, sol)
    }

    /// The stage-wise solve with the offsets f(0..N-1) in `w.fs`: x(i+1) = A x(i) + B U(i) + f(i),
    /// the constant output reference y_ref, the rows' h of `bounds_into`.
    pub(super) fn solve_stagewise(
        &mut self,
        x0: &[f64],
        y_ref: &[f64],
        u_prev: &[f64],
        w: &mut LinearWork,
    ) -> QpSolution {
        self.bounds_into(u_prev, w);
        w.yr.clear();
        for _ in 0..self.spec.n {
            w.yr.extend_from_slice(y_ref);
        }
        let LmpcQp::Stagewise(ocp) = &mut self.solver else { unreachable!("the stage-wise backend") };
        ocp.solve(&StageOcpData {
            a: &self.spec.a,
            b: &self.spec.b,
            x0,
            u_prev: &w.up,
            y_ref: &w.yr,
            offset: &w.fs,
            hb: w.hb.as_slice(),
        })
    }
}

//! The four OCPs of one sample solved or fallen back: the LMPC sample, the DMPC's speed state and shifted plan.

use super::Output;
use crate::kinky_inference::{Learner, Npl};
use crate::lmpc::{lmpc_input, Lmpc};
use crate::qp::QpSolution;

/// The four OCPs of one sample, in the order of `Output::status` (43, 44, 55, 58).
#[derive(Clone, Copy)]
pub(super) enum Ocp {
    Dmpc1,
    Dmpc3,
    Lmpc2,
    Lmpc3,
}

impl Ocp {
    /// Index in `Output::{solve_time, status, iterations}`, name and fallback for the log.
    fn describe(self) -> (usize, &'static str, &'static str) {
        match self {
            Ocp::Dmpc1 => (0, "OCP 43 (DMPC MRT)", "shifted previous plan used"),
            Ocp::Dmpc3 => (1, "OCP 44 (DMPC HROV)", "shifted previous plan used"),
            Ocp::Lmpc2 => (2, "OCP 55 (TROV)", "fallback input"),
            Ocp::Lmpc3 => (3, "OCP 58 (HROV)", "fallback input"),
        }
    }
}

/// One LMPC sample (OCP 55 of the TROV or 58 of the HROV): solve with f_hat held over the
/// horizon (eq. 52) from `[x, f, y, u_last]`; with a `learner` (lmpc.fhat_per_stage, LMPC only)
/// refine it per stage by sequential QPs (at most `sqp.0` re-solves, tolerance `sqp.1`); accept
/// the plan or count the fallback ([`accept`]); the input within `[u_min, u_max, du_max]` of
/// eqs. 54/57 ([`lmpc_input`]). Returns the input and, when refined, (re-solves, f_hat at stage 0).
#[allow(clippy::too_many_arguments)]
pub(super) fn lmpc_sample(
    ocp: Ocp,
    lmpc: &mut Lmpc,
    learner: Option<&Learner>,
    sqp: (u32, f64),
    [x, f, y, last]: [&[f64]; 4],
    [lo, hi, du]: [&[f64]; 3],
    kept: &mut Option<Vec<Vec<f64>>>,
    out: &mut Output,
    warn: &mut Vec<String>,
    fallbacks: &mut u64,
) -> (Vec<f64>, Option<(u32, Vec<f64>)>) {
    let (plan, sol) = lmpc.solve(x, f, y, last);
    let mut refined = None;
    let (plan, sol) = match learner {
        Some(l) if sol.status.usable() && plan.iter().flatten().all(|v| v.is_finite()) => {
            let r = lmpc.refine_per_stage(x, f, &|s, o| l.predict(s, o), y, last, plan, sol, sqp.0, sqp.1);
            refined = Some((r.resolves, r.f0));
            (r.plan, r.sol)
        }
        _ => (plan, sol),
    };
    let finite = plan[0].iter().all(|v| v.is_finite());
    let plan = accept(ocp, plan, &sol, finite, out, warn, fallbacks);
    (lmpc_input(kept, plan, last, lo, hi, du), refined)
}

/// Solve or fall back: record one OCP's solve (time, status, iterations) in `out`, and give its
/// plan if the solve is usable (status Solved/AlmostSolved and `finite`); else `None`, with the
/// failure warned and counted (the caller applies the OCP's fallback).
pub(super) fn accept<P>(
    ocp: Ocp,
    plan: P,
    sol: &QpSolution,
    finite: bool,
    out: &mut Output,
    warn: &mut Vec<String>,
    fallbacks: &mut u64,
) -> Option<P> {
    let (j, name, fallback) = ocp.describe();
    out.solve_time[j] = sol.seconds;
    out.status[j] = sol.status;
    out.iterations[j] = sol.iterations;
    if sol.status.usable() && finite {
        Some(plan)
    } else {
        warn.push(format!("{name} failed with status {}: {fallback}", sol.status));
        *fallbacks += 1;
        None
    }
}

/// The DMPC's speed state (eq. 36) under the reading `mode` (dmpc.speed_state1/3): 0 the measured
/// speed; 1 the last virtual law (the measured speed before the first sample); 2 the last virtual
/// law held within `band * bound` (dmpc.speed_band DMPC increments, eq. 35) of the measured speed
/// (anti-windup when the inner loop cannot follow).
pub(super) fn speed_state(mode: u32, last: Option<[f64; 3]>, meas: [f64; 3], bound: &[f64; 3], band: f64) -> [f64; 3] {
    match (mode, last) {
        (1, Some(v)) => v,
        (2, Some(v)) => core::array::from_fn(|j| {
            let b = bound[j] * band;
            v[j].clamp(meas[j] - b, meas[j] + b)
        }),
        _ => meas,
    }
}

/// DMPC fallback: the previous increment plan shifted by one step (zero at the end), else zeros.
pub(super) fn shifted_increments(prev: Option<&[[f64; 3]]>, n: usize, bound: &[f64; 3]) -> Vec<[f64; 3]> {
    let mut out = vec![[0.0; 3]; n];
    if let Some(pv) = prev {
        for (o, u) in out.iter_mut().zip(pv.iter().skip(1)) {
            *o = core::array::from_fn(|j| if u[j].is_finite() { u[j].clamp(-bound[j], bound[j]) } else { 0.0 });
        }
    }
    out
}

//! The LMPC's input (eqs. 55/58): the plan's first input clamped, or the fallback after a failed solve.

/// The safe input after a failed solve: the previous plan shifted by one step (else the last
/// input), clamped to the box and to the increment bound around the last input.
pub fn fallback_input(
    prev_plan: Option<&[Vec<f64>]>,
    u_last: &[f64],
    u_min: &[f64],
    u_max: &[f64],
    du_max: &[f64],
) -> Vec<f64> {
    let cand: Vec<f64> = match prev_plan {
        Some(p) if p.len() > 1 => p[1].clone(),
        _ => u_last.to_vec(),
    };
    cand.iter()
        .enumerate()
        .map(|(j, &c)| {
            let c = if c.is_finite() { c } else { u_last[j] };
            let lo = (u_last[j] - du_max[j]).max(u_min[j]);
            let hi = (u_last[j] + du_max[j]).min(u_max[j]);
            if lo <= hi {
                c.clamp(lo, hi)
            } else {
                u_last[j].clamp(u_min[j], u_max[j])
            }
        })
        .collect()
}

/// The LMPC's input (eqs. 55/58): the accepted plan's first input clamped to the bounds, the plan
/// kept; or, with no plan, the fallback input from the previous plan, which is shifted by one.
pub fn lmpc_input(
    kept: &mut Option<Vec<Vec<f64>>>,
    plan: Option<Vec<Vec<f64>>>,
    last: &[f64],
    lo: &[f64],
    hi: &[f64],
    du: &[f64],
) -> Vec<f64> {
    match plan {
        Some(plan) => {
            let u = clamp_input(&plan[0], last, lo, hi, du);
            *kept = Some(plan);
            u
        }
        None => {
            let u = fallback_input(kept.as_deref(), last, lo, hi, du);
            *kept = kept.take().map(shift_plan);
            u
        }
    }
}

/// The solver output clamped to the box and to the increment bound around the last input
/// (interior-point solutions can sit a hair outside).
pub(crate) fn clamp_input(u: &[f64], last: &[f64], lo: &[f64], hi: &[f64], du: &[f64]) -> Vec<f64> {
    let lastc: Vec<f64> = last.iter().enumerate().map(|(j, v)| v.clamp(lo[j], hi[j])).collect();
    u.iter()
        .enumerate()
        .map(|(j, &v)| {
            let a = (lastc[j] - du[j]).max(lo[j]);
            let b = (lastc[j] + du[j]).min(hi[j]);
            v.clamp(a.min(b), b.max(a))
        })
        .collect()
}

pub(crate) fn shift_plan(mut plan: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    if plan.len() > 1 {
        plan.remove(0);
        let last = plan.last().cloned().unwrap_or_default();
        plan.push(last);
    }
    plan
}

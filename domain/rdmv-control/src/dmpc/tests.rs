//! The DMPC's QPs: the active set's (du, dv) and dw QPs, the closed-form condensing against `condense`.

use super::*;
use crate::qp::QpStatus;

/// The active set solves OCP 43/44 as the (du, dv) and dw QPs, with the whole QP's solution.
#[test]
fn active_set_splits_yaw_from_surge_and_sway() {
    let (q, p) = (vec![44.0, 112.0, 1595.0, 305.0, 76.25], vec![440.0, 1120.0, 159.0, 30.5, 88.75]);
    let spec = |backend| DmpcSpec {
        n: 6,
        t: 0.05,
        q: q.clone(),
        p: p.clone(),
        r: [25.0, 40.0, 9.0],
        u_max: [0.002, 0.002, 0.003],
        max_iter: 100,
        tol: 1e-9,
        backend,
    };
    let mut split = PlanarDmpc::new(spec(QpBackend::ActiveSet));
    assert_eq!(split.blocks(), 2);
    let mut whole = PlanarDmpc::new(spec(QpBackend::ActiveSet));
    let qp = Qp::new(QpBackend::ActiveSet, 18, &whole.g, None, &whole.spec.hessian(0.0).0, 100, 1e-9);
    let DmpcQp::Condensed { qp: whole_qp, .. } = &mut whole.solver else { unreachable!() };
    *whole_qp = qp;
    let mut active = 0;
    for k in 0..30 {
        let psi = -2.9 + 0.2 * k as f64;
        let chi = [0.1 * k as f64, 0.3, psi, 0.2, 0.01, -0.02];
        // references far enough ahead that some increments sit at their bounds
        let refs: Vec<[f64; 5]> = (1..=6)
            .map(|i| {
                [
                    chi[0] + 0.02 * i as f64 * (1 + k % 3) as f64,
                    0.3 - 0.01 * i as f64,
                    psi + 0.004 * i as f64,
                    0.25,
                    0.0,
                ]
            })
            .collect();
        let (a, sa) = split.solve(&chi, &refs);
        let (b, sb) = whole.solve(&chi, &refs);
        assert_eq!((sa.status, sb.status), (QpStatus::Solved, QpStatus::Solved));
        active += sa.z.iter().filter(|z| **z > 0.0).count();
        for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
            assert!((x - y).abs() <= 1e-12, "heading {psi}: {x} vs {y}");
        }
    }
    assert!(active > 0, "no bound was active: the test would not check the working sets");
}

/// The per-sample condensing (closed form in cos psi, sin psi) gives the generic path's H and
/// q to rounding (4 and 5 tracked outputs, headings around the circle, horizons 1..12), and
/// `kinematic_step` nalgebra's A chi + B U bit for bit.
#[test]
fn per_sample_condensing_is_the_generic_one() {
    for (ny, n) in [(4, 6), (5, 6), (4, 1), (5, 3), (4, 12)] {
        let q: Vec<f64> = [44.0, 112.0, 1595.0, 305.0, 305.0][..ny].to_vec();
        let p: Vec<f64> = [440.0, 1120.0, 159.0, 30.5, 7.0][..ny].to_vec();
        let mut d = PlanarDmpc::new(DmpcSpec {
            n,
            t: 0.05,
            q,
            p,
            r: [25.0, 40.0, 9.0],
            u_max: [0.002, 0.002, 0.003],
            max_iter: 100,
            tol: 1e-9,
            backend: QpBackend::Clarabel,
        });
        for k in 0..40 {
            let psi = -3.3 + 0.17 * k as f64 + 1e-3 * (k * k) as f64;
            let chi =
                [0.3 * k as f64, -1.7 + 0.01 * k as f64, psi, 1.0 + 1e-3 * k as f64, -0.02, 0.004 * k as f64 - 0.05];
            let refs: Vec<[f64; 5]> = (1..=n)
                .map(|i| [chi[0] + 0.05 * i as f64, chi[1] - 0.01 * i as f64, psi + 0.001 * i as f64, 1.01, 0.003])
                .collect();
            let (h0, q0) = d.cost_reference(&chi, &refs);
            let DmpcQp::Condensed { work, .. } = &mut d.solver else { unreachable!() };
            work.cost(&chi, &refs);
            let (dh, dq) = ((&h0 - &work.h).amax(), (&q0 - &work.qv).amax());
            assert!(dh <= 1e-13 * h0.amax(), "H, ny {ny} n {n} psi {psi}: {dh:e}");
            assert!(dq <= 1e-12 * q0.amax(), "q, ny {ny} n {n} psi {psi}: {dq:e} of {:e}", q0.amax());
            assert_eq!(work.h, work.h.transpose(), "H exactly symmetric");
            let du = [1e-3, -2e-3, 5e-4];
            let bits = |m: &[f64]| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            let (a, b) = kinematic_ab(psi, 0.05);
            let y = a * DVector::from_row_slice(&chi) + b * DVector::from_row_slice(&du);
            assert_eq!(bits(y.as_slice()), bits(&kinematic_step(&chi, &du, psi, 0.05)), "kinematic_step");
        }
    }
}

//! The written-out linear terms and rollout of the LMPC checked against nalgebra's products, bit for bit.

use super::*;
use crate::params::{ControlParams, Variant};

/// The allocating formulation the written-out linear terms replace (nalgebra products).
fn reference(l: &Lmpc, x0: &[f64], f_hat: &[f64], y_ref: &[f64], u_prev: &[f64]) -> DVector<f64> {
    let (n, nu) = (l.spec.n, l.nu());
    let ny = l.spec.c.nrows();
    let up = l.project_prev(u_prev);
    let offset = &l.cd.psi * DVector::from_row_slice(f_hat);
    let yr = DVector::from_fn(n * ny, |k, _| y_ref[k % ny]);
    let mut e0 = &l.cd.phi * DVector::from_row_slice(x0) + offset - yr;
    for (k, v) in e0.iter_mut().enumerate() {
        *v *= if k / ny + 1 == n { l.spec.p[k % ny] } else { l.spec.q[k % ny] };
    }
    let mut q = l.cd.gamma.transpose() * e0 * 2.0;
    let rd0 = DVector::from_iterator(
        l.pen_rows.len(),
        l.pen_rows.iter().map(|&(i, j)| if i == 0 { l.r_eff[j] * up[j] } else { 0.0 }),
    );
    q -= l.d_pen.transpose() * rd0 * 2.0;
    let _ = nu;
    q
}

/// q of OCP 55/58 (both backends' H: the active set's extra hold rows) bit for bit that of
/// the nalgebra formulation.
#[test]
fn linear_terms_are_the_nalgebra_ones_bit_for_bit() {
    let p = ControlParams::defaults(Variant::Lmpc);
    let pp = rdmv_model::params::PlantParams::default();
    for backend in crate::qp::QpBackend::ALL {
        let p = p.clone().with_backend(backend);
        let (a2, b2) = rdmv_model::nominal::trov_ab(&pp, p.t_n);
        let (a3, b3) = rdmv_model::nominal::hrov_ab(&pp, p.t_n);
        let dm = |m: &dyn Fn(usize, usize) -> f64, r, c| DMatrix::from_fn(r, c, m);
        let sel = |rows: &[usize], nx| DMatrix::from_fn(rows.len(), nx, |i, j| if rows[i] == j { 1.0 } else { 0.0 });
        let l2 = Lmpc::new(LmpcSpec::trov(
            &p,
            dm(&|i, j| a2[(i, j)], 4, 4),
            dm(&|i, j| b2[(i, j)], 4, 3),
            sel(&[0, 1, 3], 4),
        ));
        let l3 = Lmpc::new(LmpcSpec::hrov(
            &p,
            dm(&|i, j| a3[(i, j)], 5, 5),
            dm(&|i, j| b3[(i, j)], 5, 4),
            sel(&[0, 1, 2, 4], 5),
        ));
        // the active set solves OCP 55/58 per input channel, clarabel the whole QP
        let split = backend != crate::qp::QpBackend::Clarabel;
        assert_eq!((l2.blocks(), l3.blocks()), if split { (3, 4) } else { (1, 1) }, "{backend:?}");
        for k in 0..20 {
            let s = k as f64;
            let x2 = [1.0 + 0.01 * s, -0.02 * s, 0.003 - 1e-4 * s, 0.1 * (0.3 * s).sin()];
            let f2 = [1e-3 * s, -2e-4, 3e-5 * s, -1e-3];
            let (q2, _) = l2.linear_terms(&x2, &f2, &[1.0, 0.01, -0.05 + 0.01 * s], &[10.0 * s - 50.0, -3.0, 0.5 * s]);
            assert_eq!(
                q2.as_slice(),
                reference(&l2, &x2, &f2, &[1.0, 0.01, -0.05 + 0.01 * s], &[10.0 * s - 50.0, -3.0, 0.5 * s]).as_slice()
            );
            let x3 = [1.0, 0.01 * s, -0.001, 0.002 * s, 3.0 - 0.01 * s];
            let f3 = [1e-3, -2e-4 * s, 3e-5, -1e-3 * s, 2e-4];
            let y3 = [1.0, 0.0, 0.01, 2.96];
            let u3 = [5.0 * s, -2.0, 82.0 + s, 0.1];
            let (q3, _) = l3.linear_terms(&x3, &f3, &y3, &u3);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(q3.as_slice()), bits(reference(&l3, &x3, &f3, &y3, &u3).as_slice()), "{backend:?} {k}");
        }
    }
}

/// The allocation-free rollout is the nalgebra one (A X + B U + f per stage) bit for bit.
#[test]
fn rollout_is_the_nalgebra_one_bit_for_bit() {
    let p = ControlParams::defaults(Variant::Lmpc);
    let pp = rdmv_model::params::PlantParams::default();
    let (a3, b3) = rdmv_model::nominal::hrov_ab(&pp, p.t_n);
    let a = DMatrix::from_fn(5, 5, |i, j| a3[(i, j)]);
    let b = DMatrix::from_fn(5, 4, |i, j| b3[(i, j)]);
    let sel = DMatrix::from_fn(4, 5, |i, j| if [0, 1, 2, 4][i] == j { 1.0 } else { 0.0 });
    let l = Lmpc::new(LmpcSpec::hrov(&p, a.clone(), b.clone(), sel));
    let n = l.spec.n;
    let x0 = [1.0, 0.01, -0.001, 0.002, 3.0];
    let fs: Vec<Vec<f64>> = (0..n).map(|i| (0..5).map(|k| 1e-3 * ((i * 5 + k) as f64).sin()).collect()).collect();
    let plan: Vec<Vec<f64>> = (0..n).map(|i| (0..4).map(|k| 10.0 * ((i + 7 * k) as f64).cos()).collect()).collect();
    let mut x = DVector::from_row_slice(&x0);
    let mut want = Vec::new();
    for (i, u) in plan.iter().enumerate() {
        want.extend(x.iter().copied());
        x = &a * &x + &b * DVector::from_row_slice(u) + DVector::from_row_slice(&fs[i]);
    }
    let got: Vec<f64> = l.rollout(&x0, &fs, &plan).concat();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&got), bits(&want));
}

//! The dense active set on small QPs with known solutions, infeasible or not positive definite
//! data, and warm starts.

use super::super::solution::QpStatus;
use super::ActiveSetQp;
use nalgebra::{DMatrix, DVector};

/// The two-variable example of the quadprog documentation: min 1/2 (x^2 + y^2) + x
/// s.t. x + 2y >= 1: x = -0.6, y = 0.8, multiplier 0.4.
#[test]
fn small_example() {
    let g = DMatrix::from_row_slice(1, 2, &[-1.0, -2.0]);
    let mut qp = ActiveSetQp::new(2, &g, 50, 1e-12);
    let h = DMatrix::identity(2, 2);
    let s = qp.solve(&h, &DVector::from_row_slice(&[1.0, 0.0]), &DVector::from_row_slice(&[-1.0]));
    assert_eq!(s.status, QpStatus::Solved);
    assert!((s.x[0] + 0.6).abs() < 1e-14 && (s.x[1] - 0.8).abs() < 1e-14, "{:?}", s.x);
    assert!((s.z[0] - 0.4).abs() < 1e-14, "{:?}", s.z);
    assert_eq!(qp.warm_start(), &[0]);
    // warm: the same answer, no working-set change
    let w = qp.solve(&h, &DVector::from_row_slice(&[1.0, 0.0]), &DVector::from_row_slice(&[-1.0]));
    assert_eq!(w.iterations, 0);
    assert!((w.x[0] + 0.6).abs() < 1e-14 && (w.x[1] - 0.8).abs() < 1e-14);
}

#[test]
fn infeasible_and_not_positive_definite() {
    let g = DMatrix::from_row_slice(2, 1, &[1.0, -1.0]);
    let mut qp = ActiveSetQp::new(1, &g, 50, 1e-9);
    let h = DMatrix::from_element(1, 1, 1.0);
    let s = qp.solve(&h, &DVector::from_element(1, 0.0), &DVector::from_row_slice(&[-1.0, -1.0]));
    assert_eq!(s.status, QpStatus::PrimalInfeasible);
    let s = qp.solve(&h, &DVector::from_element(1, 0.0), &DVector::from_row_slice(&[2.0, 1.0]));
    assert_eq!(s.status, QpStatus::Solved);
    assert_eq!(s.x, vec![0.0]);
    for bad in [0.0, -1.0, f64::NAN] {
        let s = qp.solve(
            &DMatrix::from_element(1, 1, bad),
            &DVector::from_element(1, 0.0),
            &DVector::from_row_slice(&[2.0, 1.0]),
        );
        assert_eq!(s.status, QpStatus::NumericalError, "H = {bad}");
    }
    let s = qp.solve(&h, &DVector::from_element(1, f64::INFINITY), &DVector::from_row_slice(&[2.0, 1.0]));
    assert_eq!(s.status, QpStatus::NumericalError);
}

/// A warm start far from the optimum (every row) still gives the cold solution, dropping
/// the wrong rows, and a warm start at the optimum needs no change.
#[test]
fn warm_start_reaches_the_cold_optimum() {
    let n = 6;
    let mut g = DMatrix::zeros(2 * n, n);
    for i in 0..n {
        g[(i, i)] = 1.0;
        g[(n + i, i)] = -1.0;
    }
    let h = DMatrix::from_fn(n, n, |i, j| if i == j { 4.0 } else { 1.0 / (1.0 + (i as f64 - j as f64).abs()) });
    let q = DVector::from_fn(n, |i, _| if i % 2 == 0 { 3.0 } else { -5.0 });
    let hb = DVector::from_element(2 * n, 0.5);
    let mut cold = ActiveSetQp::new(n, &g, 100, 1e-12);
    let a = cold.solve(&h, &q, &hb);
    assert_eq!(a.status, QpStatus::Solved);
    let mut warm = ActiveSetQp::new(n, &g, 100, 1e-12);
    warm.set_warm_start(&(0..2 * n as u16).collect::<Vec<_>>());
    let b = warm.solve(&h, &q, &hb);
    assert_eq!(b.status, QpStatus::Solved);
    for k in 0..n {
        assert!((a.x[k] - b.x[k]).abs() < 1e-12, "{:?} {:?}", a.x, b.x);
    }
    // warm from its own optimum: no change, the same point (to rounding: W is refactorized)
    let c = cold.solve(&h, &q, &hb);
    assert_eq!(c.iterations, 0);
    for k in 0..n {
        assert!((a.x[k] - c.x[k]).abs() < 1e-14, "{:?} {:?}", a.x, c.x);
    }
}

//! The kinematic model: eq. 36, eqs. 37-38 linearized at psi (Remark 1), the tracked outputs of costs 41, 42.

use nalgebra::DMatrix;

/// Kinematic state chi = (x, y, psi, u, v, r) of eq. 36.
pub type Chi = [f64; 6];

/// Eq. 37 with eq. 38 linearized at psi (Remark 1): A = [I, T J(psi); 0, I], B = [T J(psi); I].
pub fn kinematic_ab(psi: f64, t: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let (a, b) = kinematic_ab_fixed(psi, t);
    (DMatrix::from_fn(6, 6, |i, j| a[i][j]), DMatrix::from_fn(6, 3, |i, j| b[i][j]))
}

/// `kinematic_ab` as fixed-size row-major arrays (no allocation): T J(psi) of eq. 38 is
/// `j[i][k] * t`, the rest of A, B is 0 and 1.
fn kinematic_ab_fixed(psi: f64, t: f64) -> ([[f64; 6]; 6], [[f64; 3]; 6]) {
    let (s, c) = psi.sin_cos();
    // eq. 38
    let j = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
    let mut a = [[0.0; 6]; 6];
    let mut b = [[0.0; 3]; 6];
    for i in 0..3 {
        a[i][i] = 1.0;
        a[i + 3][i + 3] = 1.0;
        b[i + 3][i] = 1.0;
        for k in 0..3 {
            a[i][k + 3] = j[i][k] * t;
            b[i][k] = j[i][k] * t;
        }
    }
    (a, b)
}

/// One step of eq. 36: chi(k+1) = A chi(k) + B U(k), each product summed over the columns in
/// order (as nalgebra's matrix-vector product, which this replaces without allocating).
pub fn kinematic_step(chi: &Chi, du: &[f64; 3], psi_lin: f64, t: f64) -> Chi {
    let (a, b) = kinematic_ab_fixed(psi_lin, t);
    core::array::from_fn(|i| {
        let mut ax = a[i][0] * chi[0];
        for l in 1..6 {
            ax += a[i][l] * chi[l];
        }
        let mut bu = b[i][0] * du[0];
        for l in 1..3 {
            bu += b[i][l] * du[l];
        }
        ax + bu
    })
}

/// The tracked error e = (x, y, psi, u) - reference (eqs. 41, 42), with `ny` = 5 also the sway
/// speed v (the HROV's sway synchronization, `dmpc.sync_sway`).
pub fn tracked_c(ny: usize) -> DMatrix<f64> {
    let mut c = DMatrix::zeros(ny, 6);
    for i in 0..ny {
        c[(i, i)] = 1.0;
    }
    c
}

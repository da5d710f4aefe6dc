//! Condensing of a linear prediction model x(i+1) = A x(i) + B u(i) + c over N steps into
//! y(i) = C x(i) = Phi x0 + Gamma U + Psi c (rows stacked for i = 1..N).

use nalgebra::DMatrix;

/// The stacked prediction matrices (rows: y(1), ..., y(N)).
#[derive(Clone, Debug)]
pub struct Condensed {
    pub phi: DMatrix<f64>,
    pub gamma: DMatrix<f64>,
    pub psi: DMatrix<f64>,
}

/// Condense (A, B, C) over N steps.
pub fn condense(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>, n: usize) -> Condensed {
    let nx = a.nrows();
    let nu = b.ncols();
    let ny = c.nrows();
    let mut phi = DMatrix::zeros(n * ny, nx);
    let mut gamma = DMatrix::zeros(n * ny, n * nu);
    let mut psi = DMatrix::zeros(n * ny, nx);
    // powers A^k, k = 0..n
    let mut pw = vec![DMatrix::<f64>::identity(nx, nx)];
    for k in 1..=n {
        let next = a * &pw[k - 1];
        pw.push(next);
    }
    let cb: Vec<DMatrix<f64>> = (0..n).map(|k| c * &pw[k] * b).collect();
    let mut sum = DMatrix::<f64>::zeros(nx, nx);
    for i in 1..=n {
        let r = (i - 1) * ny;
        phi.view_mut((r, 0), (ny, nx)).copy_from(&(c * &pw[i]));
        sum += &pw[i - 1];
        psi.view_mut((r, 0), (ny, nx)).copy_from(&(c * &sum));
        for j in 0..i {
            gamma.view_mut((r, j * nu), (ny, nu)).copy_from(&cb[i - 1 - j]);
        }
    }
    Condensed { phi, gamma, psi }
}

/// Gamma' W Gamma for a diagonal W given as a vector.
pub fn gtwg(g: &DMatrix<f64>, w: &[f64]) -> DMatrix<f64> {
    let mut wg = g.clone();
    for (i, mut row) in wg.row_iter_mut().enumerate() {
        row *= w[i];
    }
    g.transpose() * wg
}

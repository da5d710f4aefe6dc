//! Condensing of a linear prediction model x(i+1) = A x(i) + B u(i) + c over N steps into
//! y(i) = C x(i) = Phi x0 + Gamma U + Psi c (rows stacked for i = 1..N).

use nalgebra::DMatrix;

/// The stacked prediction matrices (rows: y(1), ..., y(N)).
#[derive(Clone, Debug)]
pub struct Condensed {
    pub phi: DMatrix<f64>,
    pub gamma: DMatrix<f64>,
    pub psi: DMatrix<f64>,
    /// The per-stage offset map: y(i) = ... + sum_{j < i} C A^(i-1-j) c(j) for a stage-varying
    /// c(0..N-1) stacked (rows y(1..N), columns c(0), ..., c(N-1)); with c(j) = c for all j it
    /// equals `psi` c (eq. 52 with f_hat(s(i|k)) per stage).
    pub psi_stage: DMatrix<f64>,
}

/// Condense (A, B, C) over N steps.
pub fn condense(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>, n: usize) -> Condensed {
    let nx = a.nrows();
    let nu = b.ncols();
    let ny = c.nrows();
    let mut phi = DMatrix::zeros(n * ny, nx);
    let mut gamma = DMatrix::zeros(n * ny, n * nu);
    let mut psi = DMatrix::zeros(n * ny, nx);
    let mut psi_stage = DMatrix::zeros(n * ny, n * nx);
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
            psi_stage.view_mut((r, j * nx), (ny, nx)).copy_from(&(c * &pw[i - 1 - j]));
        }
    }
    Condensed { phi, gamma, psi, psi_stage }
}

/// Gamma' W Gamma for a diagonal W given as a vector.
pub fn gtwg(g: &DMatrix<f64>, w: &[f64]) -> DMatrix<f64> {
    atwb(g, g, w)
}

/// A' W B for a diagonal W given as a vector (`gtwg` is A = B).
pub fn atwb(a: &DMatrix<f64>, b: &DMatrix<f64>, w: &[f64]) -> DMatrix<f64> {
    let mut wb = b.clone();
    for (i, mut row) in wb.row_iter_mut().enumerate() {
        row *= w[i];
    }
    a.transpose() * wb
}

/// out[c] = sum_r m[r, c] x[r] (M' x) for a column-major M with `nr` rows, each sum in
/// nalgebra's matrix-vector order (`M.transpose() * x`: the r = 0 product first, then each next
/// product added to the sum, r = 1, 2, ...), without the transpose; four columns at a time, so
/// that their independent sums overlap.
pub fn tr_mul_vec(m: &[f64], nr: usize, x: &[f64], out: &mut [f64]) {
    let nc = out.len();
    assert!(m.len() >= nr * nc && x.len() >= nr && (nr > 0 || nc == 0));
    let mut c = 0;
    while c + 4 <= nc {
        let (c0, c1, c2, c3) = (
            &m[c * nr..(c + 1) * nr],
            &m[(c + 1) * nr..(c + 2) * nr],
            &m[(c + 2) * nr..(c + 3) * nr],
            &m[(c + 3) * nr..(c + 4) * nr],
        );
        let (mut s0, mut s1, mut s2, mut s3) = (c0[0] * x[0], c1[0] * x[0], c2[0] * x[0], c3[0] * x[0]);
        for r in 1..nr {
            let xr = x[r];
            s0 += c0[r] * xr;
            s1 += c1[r] * xr;
            s2 += c2[r] * xr;
            s3 += c3[r] * xr;
        }
        out[c..c + 4].copy_from_slice(&[s0, s1, s2, s3]);
        c += 4;
    }
    for (c, o) in out.iter_mut().enumerate().skip(c) {
        let col = &m[c * nr..(c + 1) * nr];
        let mut v = col[0] * x[0];
        for (a, xr) in col[1..].iter().zip(&x[1..nr]) {
            v += a * xr;
        }
        *o = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// `tr_mul_vec` is nalgebra's `M.transpose() * x` bit for bit.
    #[test]
    fn tr_mul_vec_is_nalgebra_bit_for_bit() {
        for (nr, nc) in [(1, 1), (5, 3), (24, 18), (28, 28), (7, 9)] {
            let m = DMatrix::from_fn(nr, nc, |i, j| {
                ((i * 31 + j * 17) as f64).sin() * 1e3f64.powf(((i + j) % 5) as f64 - 2.0)
            });
            let x = DVector::from_fn(nr, |i, _| ((i * 7) as f64).cos() - 0.3);
            let want = m.transpose() * &x;
            let mut got = vec![0.0; nc];
            tr_mul_vec(m.as_slice(), nr, x.as_slice(), &mut got);
            let bits = |v: &[f64]| v.iter().map(|a| a.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(want.as_slice()), bits(&got), "{nr} x {nc}");
        }
    }

    /// The per-stage offset map equals the held one for a constant offset, and a stage-varying
    /// offset gives the outputs of the step-by-step recursion (eq. 52 per stage).
    #[test]
    fn psi_stage_matches_the_recursion() {
        let a = DMatrix::from_row_slice(2, 2, &[0.9, 0.1, 0.0, 0.8]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 0.5]);
        let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        let n = 4;
        let cd = condense(&a, &b, &c, n);
        let f = DVector::from_row_slice(&[0.01, -0.02]);
        let fs = DVector::from_iterator(2 * n, (0..n).flat_map(|_| f.iter().copied()));
        assert!((&cd.psi_stage * &fs - &cd.psi * &f).amax() < 1e-15);
        let fv: Vec<DVector<f64>> =
            (0..n).map(|i| DVector::from_row_slice(&[0.01 * i as f64, 0.02 - 0.003 * i as f64])).collect();
        let u = DVector::from_row_slice(&[1.0, -0.5, 0.2, 0.3]);
        let x0 = DVector::from_row_slice(&[0.3, -0.1]);
        let mut x = x0.clone();
        let mut y = Vec::new();
        for i in 0..n {
            x = &a * &x + &b * u[i] + &fv[i];
            y.push((&c * &x)[0]);
        }
        let fs = DVector::from_iterator(2 * n, fv.iter().flat_map(|f| f.iter().copied()));
        let yc = &cd.phi * x0 + &cd.gamma * u + &cd.psi_stage * fs;
        for i in 0..n {
            assert!((yc[i] - y[i]).abs() < 1e-14, "{i}: {} vs {}", yc[i], y[i]);
        }
    }
}

//! A stage's dense kernels on its free components: the Schur complement (W, K, P_i) and the
//! feedforward (k, p_i), with their Cholesky solve.

/// The Schur complement over the free components `free(0..nf)` of the folded stage matrix `mf`
/// (nz x nz): W = M~_ww^-1 (Cholesky L, then W's columns), M~_sw, K = -W M~_ws and
/// P_i = M~_ss + M~_sw K (symmetric). False if M~_ww is not positive definite or P not finite.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn schur(
    mf: &[f64],
    free: impl Fn(usize) -> usize,
    (nf, ns, nz): (usize, usize, usize),
    l: &mut [f64],
    w: &mut [f64],
    msw: &mut [f64],
    kk: &mut [f64],
    p: &mut [f64],
) -> bool {
    for c in 0..nf {
        for r in c..nf {
            let mut v = mf[(ns + free(r)) + (ns + free(c)) * nz];
            for k in 0..c {
                v -= l[r + k * nf] * l[c + k * nf];
            }
            if r == c {
                if !(v > 0.0 && v.is_finite()) {
                    return false;
                }
                l[r + c * nf] = v.sqrt();
            } else {
                l[r + c * nf] = v / l[c + c * nf];
            }
        }
    }
    for c in 0..nf {
        let col = &mut w[c * nf..(c + 1) * nf];
        col.iter_mut().enumerate().for_each(|(r, v)| *v = if r == c { 1.0 } else { 0.0 });
        chol_solve(l, nf, col);
    }
    for f in 0..nf {
        for r in 0..ns {
            msw[r + f * ns] = mf[r + (ns + free(f)) * nz];
        }
    }
    for c in 0..ns {
        for r in 0..nf {
            let mut v = 0.0;
            for f in 0..nf {
                v -= w[r + f * nf] * mf[(ns + free(f)) + c * nz];
            }
            kk[r + c * nf] = v;
        }
    }
    for c in 0..ns {
        for r in 0..=c {
            let mut v = mf[r + c * nz];
            for f in 0..nf {
                v += msw[r + f * ns] * kk[f + c * nf];
            }
            p[r + c * ns] = v;
        }
    }
    for c in 0..ns {
        for r in c + 1..ns {
            p[r + c * ns] = p[c + r * ns];
        }
    }
    p.iter().all(|v| v.is_finite())
}

/// The feedforward of the free components `free(0..nf)`, k = -W v_w (into `ff`), and
/// p_i = v_s + M~_sw k (into `pv`).
#[inline(always)]
pub(super) fn feedforward(
    v: &[f64],
    free: impl Fn(usize) -> usize,
    (nf, ns): (usize, usize),
    w: &[f64],
    msw: &[f64],
    ff: &mut [f64],
    pv: &mut [f64],
) {
    for (r, out) in ff.iter_mut().enumerate().take(nf) {
        let mut x = 0.0;
        for f in 0..nf {
            x -= w[r + f * nf] * v[ns + free(f)];
        }
        *out = x;
    }
    for (r, out) in pv.iter_mut().enumerate().take(ns) {
        let mut x = v[r];
        for (f, k) in ff.iter().enumerate().take(nf) {
            x += msw[r + f * ns] * k;
        }
        *out = x;
    }
}

/// Solve L L' y = b in place (L lower, nf x nf column-major).
#[inline(always)]
fn chol_solve(l: &[f64], nf: usize, b: &mut [f64]) {
    for r in 0..nf {
        let mut v = b[r];
        for k in 0..r {
            v -= l[r + k * nf] * b[k];
        }
        b[r] = v / l[r + r * nf];
    }
    for r in (0..nf).rev() {
        let mut v = b[r];
        for k in r + 1..nf {
            v -= l[k + r * nf] * b[k];
        }
        b[r] = v / l[r + r * nf];
    }
}

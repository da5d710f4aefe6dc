//! The factorization a solve starts from: Cholesky H = L L' and J0 = L^-T (section 4 of the
//! paper), redone only when H differs from the last one.

use super::{same_bits, ActiveSetQp};
use nalgebra::DMatrix;

impl ActiveSetQp {
    /// Cholesky H = L L' of the symmetrized H and J0 = L^-T; false if H is not (numerically)
    /// positive definite or not finite.
    pub(super) fn factorize(&mut self, h: &DMatrix<f64>) -> bool {
        let n = self.n;
        // column-major: h[(i, j)] = hs[i + j n]; the symmetrized H is kept row-major, at i n + j
        let hs = h.as_slice();
        // the very H of the last factorization (the LMPC's constant H): one contiguous compare
        let raw_same = same_bits(&self.h_raw, hs);
        if self.factor_ok && raw_same {
            return true;
        }
        self.h_raw.clear();
        self.h_raw.extend_from_slice(hs);
        if self.factor_ok && self.h_last.len() == n * n {
            let same = (0..n).all(|i| {
                let row = &self.h_last[i * n..(i + 1) * n];
                (0..n).all(|j| (0.5 * (hs[i + j * n] + hs[j + i * n])).to_bits() == row[j].to_bits())
            });
            if same {
                return true;
            }
        }
        self.factor_ok = false;
        self.h_last.clear();
        for i in 0..n {
            self.h_last.extend((0..n).map(|j| 0.5 * (hs[i + j * n] + hs[j + i * n])));
        }
        // Every entry below is the sum of the textbook (left-looking) formulas, term by term in
        // ascending k from its own starting value, L[i, j] = (H[i, j] - sum_k<j L[i, k] L[j, k])
        // / L[j, j] and (L^-1)[i, c] = -(sum_c<=k<i L[i, k] (L^-1)[k, c]) / L[i, i]; the loops
        // are ordered so that the innermost one runs over independent entries (an axpy the
        // compiler vectorizes) instead of along one sum: the same operations in the same order
        // per entry, so the same bits, several times faster.
        //
        // Cholesky, right-looking on the lower triangle kept column-major (l[j n + i] = H[i, j],
        // overwritten by L[i, j]): column k is finished, then subtracted from the columns after it.
        let l = &mut self.l;
        let hl = &self.h_last;
        let dmax = (0..n).fold(0.0f64, |a, i| a.max(hl[i * n + i].abs()));
        for j in 0..n {
            for i in j..n {
                l[j * n + i] = hl[i * n + j];
            }
        }
        for k in 0..n {
            let dk = l[k * n + k];
            // strictly positive definite, with a margin for rounding (relative to H's diagonal)
            if !(dk.is_finite() && dk > 1e-14 * dmax.max(f64::MIN_POSITIVE)) {
                return false;
            }
            let lkk = dk.sqrt();
            l[k * n + k] = lkk;
            for v in &mut l[k * n + k + 1..(k + 1) * n] {
                *v /= lkk;
            }
            let (head, tail) = l.split_at_mut((k + 1) * n);
            let colk = &head[k * n..];
            for j in k + 1..n {
                let ljk = colk[j];
                let cj = &mut tail[(j - k - 1) * n + j..(j - k) * n];
                for (v, lik) in cj.iter_mut().zip(&colk[j..]) {
                    *v -= lik * ljk;
                }
            }
        }
        // L^-1 by rows, stored as J0 = L^-T (upper triangular, column-major): J0's column i,
        // linv_t[i n..], is L^-1's row i, the combination of the rows before it
        for i in 0..n {
            let (prev, cur) = self.linv_t.split_at_mut(i * n);
            let v = &mut cur[..n];
            v.iter_mut().for_each(|x| *x = 0.0);
            for k in 0..i {
                let lik = l[k * n + i];
                for (vc, x) in v[..=k].iter_mut().zip(&prev[k * n..k * n + k + 1]) {
                    *vc -= lik * x;
                }
            }
            let d = l[i * n + i];
            for vc in &mut v[..i] {
                *vc /= d;
            }
            v[i] = 1.0 / d;
        }
        if self.linv_t.iter().any(|v| !v.is_finite()) {
            return false;
        }
        self.factor_ok = true;
        true
    }
}

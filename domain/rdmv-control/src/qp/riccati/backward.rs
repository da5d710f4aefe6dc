//! The backward recursion of one block from P_{i+1}, p_{i+1}: per stage the matrix part (M, the
//! fold of the linked components, the inverse of the free block, the gain K and P_i) and the
//! vector part (p_i and the feedforward of the free components).

use super::dense::{feedforward, schur};
use super::dims::Dims;
use super::{BlockData, Mode, Stages};

impl<D: Dims> Stages<D> {
    /// The matrix part of stage i from P_{i+1}: M, the fold of the linked components, the
    /// inverse of the free block, K and P_i.
    pub(super) fn matrix_stage(&mut self, i: usize, modes: &[Mode]) -> bool {
        let (nx, nu, ns, nz) = (self.d.nx(), self.d.nu(), self.d.ns(), self.d.nz());
        let pn = &self.p[(i + 1) * ns * ns..(i + 2) * ns * ns];
        let (a, b) = self.ab_kept.split_at(nx * nx);
        let (a, b) = (&a[..nx * nx], &b[..nx * nu]);
        let rate = self.cost.rate;
        // P E with E = [A 0 B; 0 0 I] (the identity rows with rate only): the x columns P_x A,
        // the previous-input columns 0, the input columns P_x B (+ P_up)
        let pe = &mut self.pe[..ns * nz];
        for c in 0..nx {
            for r in 0..ns {
                let mut v = 0.0;
                for k in 0..nx {
                    v += pn[r + k * ns] * a[k + c * nx];
                }
                pe[r + c * ns] = v;
            }
        }
        pe[nx * ns..ns * ns].iter_mut().for_each(|v| *v = 0.0);
        for j in 0..nu {
            let c = ns + j;
            for r in 0..ns {
                let mut v = if rate { pn[r + (nx + j) * ns] } else { 0.0 };
                for k in 0..nx {
                    v += pn[r + k * ns] * b[k + j * nx];
                }
                pe[r + c * ns] = v;
            }
        }
        // M = H_i + E' P E (the upper triangle, mirrored; the previous-input rows of E' P E are 0;
        // H_i: the state cost at stages >= 1, the input and rate costs)
        let m = &mut self.m[i * nz * nz..(i + 1) * nz * nz];
        for c in 0..nz {
            for r in 0..=c {
                let v = if r < nx {
                    let mut v = 0.0;
                    for k in 0..nx {
                        v += a[k + r * nx] * pe[k + c * ns];
                    }
                    v
                } else if r < ns {
                    0.0
                } else {
                    let j = r - ns;
                    let mut v = if rate { pe[nx + j + c * ns] } else { 0.0 };
                    for k in 0..nx {
                        v += b[k + j * nx] * pe[k + c * ns];
                    }
                    v
                };
                m[r + c * nz] = v;
                m[c + r * nz] = v;
            }
        }
        if i > 0 {
            for c in 0..nx {
                for r in 0..nx {
                    m[r + c * nz] += self.cost.qx_mid[r + c * nx];
                }
            }
        }
        for j in 0..nu {
            let uj = ns + j;
            m[uj + uj * nz] += self.cost.ru[j];
            if self.cost.rate {
                let rho = self.cost.rho[i * nu + j];
                let pj = nx + j;
                m[pj + pj * nz] += rho;
                m[uj + uj * nz] += rho;
                m[pj + uj * nz] -= rho;
                m[uj + pj * nz] -= rho;
            }
        }
        // fold: u_k = s_(up k) + t for the linked components (rows, then columns)
        let mf = &mut self.mf[..nz * nz];
        mf.copy_from_slice(m);
        for (j, &md) in modes.iter().enumerate() {
            if md == Mode::Linked {
                let (uj, pj) = (ns + j, nx + j);
                for c in 0..nz {
                    mf[pj + c * nz] += mf[uj + c * nz];
                }
                for r in 0..nz {
                    mf[r + pj * nz] += mf[r + uj * nz];
                }
            }
        }
        let free = &mut self.free[i];
        free.clear();
        free.extend((0..nu).filter(|&j| modes[j] == Mode::Free));
        let nf = free.len();
        let p = &mut self.p[i * ns * ns..(i + 1) * ns * ns];
        // every input free (most stages): the same operations with the block's constant sizes
        if nf == nu {
            schur(
                mf,
                |f| f,
                (nu, ns, nz),
                &mut self.chol[..nu * nu],
                &mut self.winv[i * nu * nu..(i + 1) * nu * nu],
                &mut self.msw[i * ns * nu..(i + 1) * ns * nu],
                &mut self.k[i * nu * ns..(i + 1) * nu * ns],
                p,
            )
        } else {
            schur(
                mf,
                |f| free[f],
                (nf, ns, nz),
                &mut self.chol[..nf * nf],
                &mut self.winv[i * nu * nu..i * nu * nu + nf * nf],
                &mut self.msw[i * ns * nu..i * ns * nu + ns * nf],
                &mut self.k[i * nu * ns..i * nu * ns + nf * ns],
                p,
            )
        }
    }

    /// The vector part backwards from stage `top - 1`: p_i, per stage the unfolded gradient
    /// m(i) (in `mv`) and the feedforward of the free components (in `ff`).
    pub(super) fn vectors(&mut self, data: &BlockData, modes: &[Mode], t: &[f64], top: usize) {
        let (n, nx, nu, ns, nz) = (self.cost.n, self.d.nx(), self.d.nu(), self.d.ns(), self.d.nz());
        if top == n {
            for r in 0..ns {
                self.pv[n * ns + r] = if r < nx { data.gx[n * nx + r] } else { 0.0 };
            }
        }
        for i in (0..top).rev() {
            // lambda_c = P_{i+1} cbar + p_{i+1} (into v's first ns entries)
            let pn = &self.p[(i + 1) * ns * ns..(i + 2) * ns * ns];
            let v = &mut self.v[..nz];
            let ci = &data.c[i * nx..(i + 1) * nx];
            let pvn = &self.pv[(i + 1) * ns..(i + 2) * ns];
            for r in 0..ns {
                let mut x = pvn[r];
                for k in 0..nx {
                    x += pn[r + k * ns] * ci[k];
                }
                v[r] = x;
            }
            // m = h_i + E' lambda_c: A' lambda_x (+ the stage's linear state cost), 0, B' lambda_x
            // (+ lambda_up)
            let mv = &mut self.mv[i * nz..(i + 1) * nz];
            let (a, b) = (&data.a[..nx * nx], &data.b[..nx * nu]);
            let gx = &data.gx[i * nx..(i + 1) * nx];
            for c in 0..nx {
                let mut x = 0.0;
                for k in 0..nx {
                    x += a[k + c * nx] * v[k];
                }
                mv[c] = if i > 0 { x + gx[c] } else { x };
            }
            mv[nx..ns].iter_mut().for_each(|x| *x = 0.0);
            for j in 0..nu {
                let mut x = if self.cost.rate { v[nx + j] } else { 0.0 };
                for k in 0..nx {
                    x += b[k + j * nx] * v[k];
                }
                mv[ns + j] = x;
            }
            // v = m + M e0 (e0: t at the determined components), folded
            let m = &self.m[i * nz * nz..(i + 1) * nz * nz];
            v.copy_from_slice(mv);
            for j in 0..nu {
                if modes[i * nu + j] != Mode::Free {
                    let tj = t[i * nu + j];
                    for r in 0..nz {
                        v[r] += m[r + (ns + j) * nz] * tj;
                    }
                }
            }
            for j in 0..nu {
                if modes[i * nu + j] == Mode::Linked {
                    v[nx + j] += v[ns + j];
                }
            }
            // k = -W v_w, p_i = v_s + M~_sw k (every input free: with the constant sizes)
            let free = &self.free[i];
            let nf = free.len();
            let pv = &mut self.pv[i * ns..(i + 1) * ns];
            if nf == nu {
                let w = &self.winv[i * nu * nu..(i + 1) * nu * nu];
                let msw = &self.msw[i * ns * nu..(i + 1) * ns * nu];
                feedforward(v, |f| f, (nu, ns), w, msw, &mut self.ff[i * nu..(i + 1) * nu], pv);
            } else {
                let w = &self.winv[i * nu * nu..i * nu * nu + nf * nf];
                let msw = &self.msw[i * ns * nu..i * ns * nu + ns * nf];
                feedforward(v, |f| free[f], (nf, ns), w, msw, &mut self.ff[i * nu..i * nu + nf], pv);
            }
        }
    }
}

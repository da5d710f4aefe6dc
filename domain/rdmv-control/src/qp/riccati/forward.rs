//! The forward pass of one block: the solution from s(0) through the gains, and the multiplier
//! of each fixed or linked component (minus the stage Hamiltonian's gradient in it).

use super::dims::Dims;
use super::{BlockData, Mode, Stages};

impl<D: Dims> Stages<D> {
    /// The solution forwards from s(0), and the multipliers of the determined components.
    pub(super) fn forward(&mut self, data: &BlockData, modes: &[Mode], t: &[f64]) {
        let (n, nx, nu, ns, nz) = (self.cost.n, self.d.nx(), self.d.nu(), self.d.ns(), self.d.nz());
        for r in 0..ns {
            self.s[r] = if r < nx { data.x0[r] } else { data.u_prev[r - nx] };
        }
        let z = &mut self.v;
        for i in 0..n {
            let free = &self.free[i];
            let nf = free.len();
            let kk = &self.k[i * nu * ns..i * nu * ns + nf * ns];
            let (head, rest) = self.s.split_at_mut((i + 1) * ns);
            let s = &head[i * ns..];
            z[..ns].copy_from_slice(s);
            // free: w = K s + k (every input free: with the constant sizes)
            if nf == nu {
                let kk = &kk[..nu * ns];
                for r in 0..nu {
                    let mut w = self.ff[i * nu + r];
                    for c in 0..ns {
                        w += kk[r + c * nu] * s[c];
                    }
                    z[ns + r] = w;
                }
            } else {
                for (r, &fj) in free.iter().enumerate() {
                    let mut w = self.ff[i * nu + r];
                    for c in 0..ns {
                        w += kk[r + c * nf] * s[c];
                    }
                    z[ns + fj] = w;
                }
            }
            for j in 0..nu {
                match modes[i * nu + j] {
                    Mode::Free => {}
                    Mode::Fixed => z[ns + j] = t[i * nu + j],
                    Mode::Linked => z[ns + j] = s[nx + j] + t[i * nu + j],
                }
                self.u[i * nu + j] = z[ns + j];
            }
            // the gradient in u, (M z + m)_u; a determined component's multiplier is its negative
            let m = &self.m[i * nz * nz..(i + 1) * nz * nz];
            let mv = &self.mv[i * nz..(i + 1) * nz];
            for j in 0..nu {
                let r = ns + j;
                self.nu_mult[i * nu + j] = if modes[i * nu + j] == Mode::Free {
                    0.0
                } else {
                    let mut g = mv[r];
                    for c in 0..nz {
                        g += m[r + c * nz] * z[c];
                    }
                    -g
                };
            }
            // s(i+1) = E z + cbar: A x + B u + c, and the input as the next previous input
            let sn = &mut rest[..ns];
            let (a, b) = (&data.a[..nx * nx], &data.b[..nx * nu]);
            let ci = &data.c[i * nx..(i + 1) * nx];
            for r in 0..nx {
                let mut x = ci[r];
                for k in 0..nx {
                    x += a[r + k * nx] * z[k];
                }
                for j in 0..nu {
                    x += b[r + j * nx] * z[ns + j];
                }
                sn[r] = x;
            }
            if self.cost.rate {
                sn[nx..].copy_from_slice(&z[ns..ns + nu]);
            }
        }
    }
}

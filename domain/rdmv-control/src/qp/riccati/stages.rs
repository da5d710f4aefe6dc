//! A solve of one block: which stages' matrix and vector parts are kept from the last solve (the
//! same inputs give the same bits) and which are recomputed, from the last stage whose modes,
//! values or A, B changed down to stage 0; and the terminal cost P_N.

use super::super::same_bits;
use super::dims::Dims;
use super::{BlockCost, BlockData, Mode, Stages};

impl<D: Dims> Stages<D> {
    pub(super) fn new(cost: BlockCost, d: D) -> Self {
        let (n, ns, nu, nz) = (cost.n, d.ns(), d.nu(), d.nz());
        debug_assert!(d.nx() == cost.nx && nu == cost.nu && nz == ns + nu);
        Self {
            d,
            m: vec![0.0; n * nz * nz],
            free: vec![Vec::with_capacity(nu); n],
            winv: vec![0.0; n * nu * nu],
            k: vec![0.0; n * nu * ns],
            msw: vec![0.0; n * ns * nu],
            p: vec![0.0; (n + 1) * ns * ns],
            modes_kept: Vec::new(),
            t_kept: Vec::new(),
            ab_kept: Vec::new(),
            matrices_valid: false,
            vectors_valid: false,
            pe: vec![0.0; ns * nz],
            mf: vec![0.0; nz * nz],
            chol: vec![0.0; nu * nu],
            pv: vec![0.0; (n + 1) * ns],
            mv: vec![0.0; n * nz],
            ff: vec![0.0; n * nu],
            v: vec![0.0; nz],
            s: vec![0.0; (n + 1) * ns],
            u: vec![0.0; n * nu],
            nu_mult: vec![0.0; n * nu],
            cost,
        }
    }

    pub(super) fn solve(&mut self, data: &BlockData, modes: &[Mode], t: &[f64], same_data: bool) -> bool {
        let (n, nu) = (self.cost.n, self.d.nu());
        debug_assert!(modes.len() == n * nu && t.len() == n * nu);
        // the matrix part depends on A, B and the modes; the vector part also on the values and
        // the rest of the data; each is kept for the stages after the last one that changed
        let (na, nb) = (data.a.len(), data.b.len());
        let same_ab = self.ab_kept.len() == na + nb
            && same_bits(&self.ab_kept[..na], &data.a)
            && same_bits(&self.ab_kept[na..], &data.b);
        let kept = self.modes_kept.len() == modes.len();
        let changed = |i: usize, me: &Self, values: bool| {
            me.modes_kept[i * nu..(i + 1) * nu] != modes[i * nu..(i + 1) * nu]
                || (values && !same_bits(&me.t_kept[i * nu..(i + 1) * nu], &t[i * nu..(i + 1) * nu]))
        };
        let top_m = if same_ab && self.matrices_valid && kept {
            (0..n).rev().find(|&i| changed(i, self, false)).map_or(0, |i| i + 1)
        } else {
            self.ab_kept.clear();
            self.ab_kept.extend_from_slice(&data.a);
            self.ab_kept.extend_from_slice(&data.b);
            self.terminal();
            n
        };
        let top_v = if same_data && same_ab && self.vectors_valid && kept {
            (0..n).rev().find(|&i| changed(i, self, true)).map_or(0, |i| i + 1).max(top_m)
        } else {
            n
        };
        self.modes_kept.clear();
        self.modes_kept.extend_from_slice(modes);
        self.t_kept.clear();
        self.t_kept.extend_from_slice(t);
        self.matrices_valid = false;
        self.vectors_valid = false;
        for i in (0..top_m).rev() {
            if !self.matrix_stage(i, &modes[i * nu..(i + 1) * nu]) {
                return false;
            }
        }
        self.matrices_valid = true;
        self.vectors(data, modes, t, top_v);
        self.vectors_valid = true;
        self.forward(data, modes, t);
        self.u.iter().chain(&self.nu_mult).all(|v| v.is_finite())
    }

    /// P_N: the terminal state cost (the previous-input part costs nothing at N).
    fn terminal(&mut self) {
        let (n, nx, ns) = (self.cost.n, self.d.nx(), self.d.ns());
        let pn = &mut self.p[n * ns * ns..(n + 1) * ns * ns];
        pn.iter_mut().for_each(|v| *v = 0.0);
        for c in 0..nx {
            for r in 0..nx {
                pn[r + c * ns] = self.cost.qx_end[r + c * nx];
            }
        }
    }
}

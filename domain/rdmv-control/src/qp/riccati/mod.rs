//! The equality-constrained QP of one block of a stage-wise OCP, solved by a Riccati recursion:
//! the inner solve of [`StageActiveSet`](super::stage_active_set::StageActiveSet).
//!
//! The block: states x (nx), inputs u (nu), stages i = 0..N-1, dynamics x(i+1) = A x(i) + B u(i)
//! + c(i) from the given x(0), cost
//!
//!   sum_{i=1..N} 1/2 x(i)' Qx(i) x(i) + gx(i)' x(i) + sum_{i=0..N-1} 1/2 u(i)' Ru u(i)
//!     + 1/2 (u(i) - u(i-1))' Rho(i) (u(i) - u(i-1)),       u(-1) given,
//!
//! (Ru, Rho(i) diagonal Hessians; Qx(i) = Qx_mid for i < N, Qx_end at N). With rate terms the
//! state is augmented by the previous input, s(i) = (x(i), u(i-1)) (ns = nx + nu), else s = x.
//!
//! Each input component of each stage is [`Mode::Free`], [`Mode::Fixed`] (u_k = t) or
//! [`Mode::Linked`] (u_k = u(i-1)_k + t, through the augmented state): the working set's
//! equalities after [`StageActiveSet`](super::stage_active_set::StageActiveSet) has reduced it to
//! at most one per component and stage. Substituting u = T s + t + Pi w (w the free components)
//! into the stage, the cost-to-go V_i(s) = 1/2 s' P_i s + p_i' s follows backwards from V_N
//! (P_N = Qx_end) by the Schur complement over w; the solution forwards from s(0); and the
//! multiplier of each fixed or linked component is minus the stage Hamiltonian's gradient in it
//! (with the costate lambda(i+1) = P_{i+1} s(i+1) + p_{i+1}). O(N (ns + nu)^3) per solve, and the
//! matrix part (P_i, the factors) depends only on A, B, the cost and the modes: it is kept, and
//! recomputed only from the last stage whose modes changed down to stage 0 (the same inputs give
//! the same bits, so keeping it changes no result).
//!
//! The parts: `dims` (the block's sizes, as constants or at run time), `stages` (what a solve
//! keeps and recomputes), `backward` (the matrix and vector parts, stage N-1 down to 0),
//! `forward` (the solution and the multipliers from s(0)), `dense` (a stage's Schur complement
//! and feedforward).

mod backward;
mod dense;
mod dims;
mod forward;
mod stages;

use dims::{Dims, Dynamic, Fixed};

/// How one input component of one stage is determined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Free,
    /// u_k = t.
    Fixed,
    /// u_k = u(i-1)_k + t (rate blocks only).
    Linked,
}

/// The constant structure and cost of one block (matrices column-major).
#[derive(Clone, Debug)]
pub struct BlockCost {
    pub n: usize,
    pub nx: usize,
    pub nu: usize,
    /// Whether the state carries the previous input (rate terms or increment constraints).
    pub rate: bool,
    /// Hessians of the state cost at stages 1..N-1 and at N (nx x nx).
    pub qx_mid: Vec<f64>,
    pub qx_end: Vec<f64>,
    /// Diagonal Hessian of the input cost (nu).
    pub ru: Vec<f64>,
    /// Diagonal Hessian of the rate cost at each stage (n x nu, stage-major).
    pub rho: Vec<f64>,
}

/// The per-solve data of one block: A, B (column-major), x(0), u(-1) (rate blocks), the linear
/// state cost gx(i) for i = 0..N ((N + 1) x nx; row 0 unused) and the offsets c(i) (N x nx).
#[derive(Clone, Debug, Default)]
pub struct BlockData {
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub x0: Vec<f64>,
    pub u_prev: Vec<f64>,
    pub gx: Vec<f64>,
    pub c: Vec<f64>,
}

/// The Riccati solver of one block: the kernel for its dimensions.
#[derive(Clone, Debug)]
pub struct Riccati(Kernel);

macro_rules! kernels {
    ($($name:ident = ($nx:literal, $ns:literal, $nu:literal, $nz:literal)),* $(,)?) => {
        #[derive(Clone, Debug)]
        enum Kernel {
            $($name(Box<Stages<Fixed<$nx, $ns, $nu, $nz>>>),)*
            Dynamic(Box<Stages<Dynamic>>),
        }

        impl Riccati {
            pub fn new(cost: BlockCost) -> Self {
                let ns = cost.nx + if cost.rate { cost.nu } else { 0 };
                Riccati(match (cost.nx, ns, cost.nu) {
                    $(($nx, $ns, $nu) => Kernel::$name(Box::new(Stages::new(cost, Fixed::<$nx, $ns, $nu, $nz>))),)*
                    (nx, ns, nu) => Kernel::Dynamic(Box::new(Stages::new(cost, Dynamic { nx, ns, nu }))),
                })
            }

            /// Solve the block's QP with each component's `modes[i nu + k]` and value
            /// `t[i nu + k]`; the solution in [`Riccati::u`], the multipliers of the determined
            /// components in [`Riccati::nu_mult`]. `same_data`: the data are those of the last
            /// call (a later step of the same QP), so the parts of the stages after the last one
            /// whose modes or values changed are kept. False if a reduced stage Hessian is not
            /// positive definite or a result not finite.
            pub fn solve(&mut self, data: &BlockData, modes: &[Mode], t: &[f64], same_data: bool) -> bool {
                match &mut self.0 {
                    $(Kernel::$name(k) => k.solve(data, modes, t, same_data),)*
                    Kernel::Dynamic(k) => k.solve(data, modes, t, same_data),
                }
            }

            /// The solution u (N x nu, stage-major).
            pub fn u(&self) -> &[f64] {
                match &self.0 {
                    $(Kernel::$name(k) => &k.u,)*
                    Kernel::Dynamic(k) => &k.u,
                }
            }

            /// The multipliers -dH/du of the determined components (N x nu; 0 for the free ones).
            pub fn nu_mult(&self) -> &[f64] {
                match &self.0 {
                    $(Kernel::$name(k) => &k.nu_mult,)*
                    Kernel::Dynamic(k) => &k.nu_mult,
                }
            }

        }
    };
}

// the blocks of OCPs 43/44 ((x, y, u, v | du, dv), (psi, r | dw)), 55/58 (one or two states and
// the previous input per channel) and the single ROV's (three states per channel)
kernels! {
    Lmpc1 = (1, 2, 1, 3),
    Lmpc2 = (2, 3, 1, 4),
    Lmpc3 = (3, 4, 1, 5),
    DmpcYaw = (2, 2, 1, 3),
    DmpcSurgeSway = (4, 4, 2, 6),
}

/// The Riccati recursion of one block, with its kept matrix and vector parts.
#[derive(Clone, Debug)]
struct Stages<D: Dims> {
    d: D,
    cost: BlockCost,
    /// Per stage: the stage Hessian plus E' P_{i+1} E over z (nz x nz, unfolded).
    m: Vec<f64>,
    /// Per stage: the free components, the inverse W of their reduced Hessian (nf x nf), the
    /// gain K = -W M~_ws (nf x ns) and M~_sw (ns x nf).
    free: Vec<Vec<usize>>,
    winv: Vec<f64>,
    k: Vec<f64>,
    msw: Vec<f64>,
    /// P_i for i = 0..N (ns x ns each).
    p: Vec<f64>,
    /// The modes, values and A, B the kept parts were computed for; whether they are valid.
    modes_kept: Vec<Mode>,
    t_kept: Vec<f64>,
    ab_kept: Vec<f64>,
    matrices_valid: bool,
    vectors_valid: bool,
    // buffers
    pe: Vec<f64>,
    mf: Vec<f64>,
    chol: Vec<f64>,
    pv: Vec<f64>,
    mv: Vec<f64>,
    ff: Vec<f64>,
    v: Vec<f64>,
    s: Vec<f64>,
    /// The solution: u (N x nu) and the multipliers -dH/du of the determined components.
    u: Vec<f64>,
    nu_mult: Vec<f64>,
}

//! The cooperative controller of Fig. 3: DMPC (OCP 43, 44) -> virtual speed laws (eqs. 45, 46)
//! -> LMPC (OCP 55, 58) with the KI-learned f_hat (eq. 52), or the nominal MPC (eq. 78).
//!
//! The parts: `sample` (one control sample, [`Controller::step`]), `ocps` (the four OCPs of a
//! sample solved or fallen back), `sediment` (what the sediment leaves of the actuators' authority).

mod ocps;
mod sample;
mod sediment;

use crate::dmpc::{DmpcSpec, PlanarDmpc};
use crate::kinky_inference::{DistanceNpl, KiWindow, Learner};
use crate::lmpc::{Lmpc, LmpcSpec};
use crate::params::{ControlParams, Variant};
use crate::qp::QpStatus;
use crate::reference::Reference;
use nalgebra::DMatrix;
use rdmv_model::params::PlantParams;
use serde::{Deserialize, Serialize};

/// A transition model's (A, B) (eq. 27).
pub type ModelAb = (DMatrix<f64>, DMatrix<f64>);

/// One control sample's result.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Output {
    /// TROV input (FX2, FY2, TN2).
    pub tau2: [f64; 3],
    /// HROV input (FX3, FY3, FZ, TN3).
    pub tau3: [f64; 4],
    pub ref_x: f64,
    pub ref_y: f64,
    pub ref_psi: f64,
    pub ref_sinkage: f64,
    /// The HROV's height reference OCP 58 tracked (link vertical, or eq. 2 at the measured link
    /// angles with `ref.z_link`).
    pub ref_z: f64,
    /// MRT virtual speed law (u1, v1, w1) (eq. 45).
    pub nu1_bar: [f64; 3],
    /// TROV virtual law (u2, v2, delta) (eq. 46).
    pub nu2_bar: [f64; 3],
    /// HROV virtual speed law (u3, v3, w3) (eq. 45).
    pub nu3_bar: [f64; 3],
    /// f_hat of the TROV and the HROV (eq. 48), or the nominal increment (eq. 78) for the MPC.
    pub f_hat2: [f64; 4],
    pub f_hat3: [f64; 5],
    /// The measured nonlinear dynamics f~ of eq. 47 recorded at this sample (the increment over
    /// the last period); LMPC only, zero for the MPC and before the first record.
    pub f_tilde2: [f64; 4],
    pub f_tilde3: [f64; 5],
    /// Solve time in s of OCP 43, 44, 55, 58.
    pub solve_time: [f64; 4],
    /// QP status of OCP 43, 44, 55, 58.
    pub status: [QpStatus; 4],
    /// Iterations of OCP 43, 44, 55, 58 (clarabel's interior-point iterations, the dense active
    /// set's working-set changes, or the stage-wise one's Riccati solves after the first).
    pub iterations: [u32; 4],
    /// KI window sizes (TROV, HROV).
    pub ki_window: [usize; 2],
    /// Total fallbacks so far.
    pub fallbacks: u64,
    /// Warnings of this sample (for the caller to log).
    pub warnings: Vec<String>,
    /// Re-solves of OCP 55 and OCP 58 after the held solve (`lmpc.fhat_per_stage = 1`; 0 else).
    pub resolves: [u32; 2],
    /// Per actuator (tau2.FX, FY, TN, tau3.FX, FY, FZ, TN), the fraction of the last
    /// `diag.window` samples at an input bound of eqs. 54/57 (`authority`).
    pub saturation: [f64; 7],
}

/// A step refused.
#[derive(Clone, Debug, PartialEq)]
pub enum ControlError {
    NonFinite(String),
}

impl std::fmt::Display for ControlError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ControlError::NonFinite(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for ControlError {}

/// The dynamic state (everything a snapshot needs).
#[derive(Clone, Debug, Serialize, Deserialize)]
struct State {
    k: u64,
    tau2_last: Option<[f64; 3]>,
    tau3_last: Option<[f64; 4]>,
    /// Outputs of the sample before the last (input_delay = 1).
    tau2_last2: Option<[f64; 3]>,
    tau3_last2: Option<[f64; 4]>,
    x2_prev: Option<[f64; 4]>,
    x3_prev: Option<[f64; 5]>,
    plan1: Option<Vec<[f64; 3]>>,
    plan3d: Option<Vec<[f64; 3]>>,
    plan2: Option<Vec<Vec<f64>>>,
    plan3: Option<Vec<Vec<f64>>>,
    learner2: Learner,
    learner3: Learner,
    fallbacks: u64,
    /// Authority diagnostics (window of samples at a bound; absent in older snapshots).
    #[serde(default)]
    authority: crate::authority::Authority,
    /// The last virtual speed laws nu1_bar, nu3_bar (eq. 45), the DMPC's speed state with
    /// dmpc.speed_state1/3 = 1.
    #[serde(default)]
    nu1_bar_last: Option<[f64; 3]>,
    #[serde(default)]
    nu3_bar_last: Option<[f64; 3]>,
    /// The QPs' warm starts (active sets of OCP 43, 44, 55, 58; empty with clarabel): part of
    /// the state so that a restored controller's rebuilt QPs start where the originals would.
    #[serde(default)]
    qp_warm: [Vec<u16>; 4],
}

/// Derived objects (QP solvers, model matrices); rebuilt lazily, never serialized.
struct Cache {
    dmpc1: PlanarDmpc,
    dmpc3: PlanarDmpc,
    lmpc2: Lmpc,
    lmpc3: Lmpc,
}

impl Cache {
    fn warm_starts(&self) -> [&[u16]; 4] {
        [self.dmpc1.warm_start(), self.dmpc3.warm_start(), self.lmpc2.warm_start(), self.lmpc3.warm_start()]
    }

    fn set_warm_starts(&mut self, w: &[Vec<u16>; 4]) {
        self.dmpc1.set_warm_start(&w[0]);
        self.dmpc3.set_warm_start(&w[1]);
        self.lmpc2.set_warm_start(&w[2]);
        self.lmpc3.set_warm_start(&w[3]);
    }
}

/// The cooperative controller (LMPC or nominal MPC variant).
#[derive(Serialize, Deserialize)]
pub struct Controller {
    variant: Variant,
    params: ControlParams,
    plant: PlantParams,
    reference: Reference,
    state: State,
    #[serde(skip)]
    cache: Option<Box<Cache>>,
}

impl std::fmt::Debug for Controller {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Controller")
            .field("variant", &self.variant)
            .field("k", &self.state.k)
            .field("fallbacks", &self.state.fallbacks)
            .finish_non_exhaustive()
    }
}

impl Clone for Controller {
    fn clone(&self) -> Self {
        Self {
            variant: self.variant,
            params: self.params.clone(),
            plant: self.plant.clone(),
            reference: self.reference,
            state: self.state.clone(),
            cache: None,
        }
    }
}

fn learner(p: &ControlParams, cap: usize, l: f64, e_bar: f64) -> Learner {
    if p.ki_method == 1 {
        Learner::Distance(DistanceNpl::new(p.ki_dist_cap, p.ki_dist_eps, l, e_bar))
    } else {
        Learner::Window(KiWindow::new(cap, l, e_bar))
    }
}

fn to_dm<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_fn(R, C, |i, j| m[(i, j)])
}

fn select(rows: &[usize], nx: usize) -> DMatrix<f64> {
    let mut c = DMatrix::zeros(rows.len(), nx);
    for (i, &r) in rows.iter().enumerate() {
        c[(i, r)] = 1.0;
    }
    c
}

impl Controller {
    /// A controller of the given variant; Err names the invalid parameter.
    pub fn new(variant: Variant, params: ControlParams, plant_params: PlantParams) -> Result<Self, String> {
        params.validate()?;
        plant_params.validate()?;
        let reference = Reference {
            amplitude: params.ref_amplitude,
            omega: params.ref_omega,
            speed: params.ref_speed,
            u_from_path: params.ref_u_from_path,
            sinkage: params.ref_sinkage,
        };
        let state = State {
            k: 0,
            tau2_last: None,
            tau3_last: None,
            tau2_last2: None,
            tau3_last2: None,
            x2_prev: None,
            x3_prev: None,
            plan1: None,
            plan3d: None,
            plan2: None,
            plan3: None,
            learner2: learner(&params, params.n_ki2, params.l_n2, params.e_bar2),
            learner3: learner(&params, params.n_ki3, params.l_n3, params.e_bar3),
            fallbacks: 0,
            authority: Default::default(),
            nu1_bar_last: None,
            nu3_bar_last: None,
            qp_warm: Default::default(),
        };
        Ok(Self { variant, params, plant: plant_params, reference, state, cache: None })
    }

    pub fn variant(&self) -> Variant {
        self.variant
    }

    pub fn params(&self) -> &ControlParams {
        &self.params
    }

    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// Total fallbacks so far.
    pub fn fallbacks(&self) -> u64 {
        self.state.fallbacks
    }

    /// The TROV's and HROV's model matrices (eqs. 28, 29) used by the LMPC, each (A, B).
    pub fn trov_hrov_ab(&self) -> (ModelAb, ModelAb) {
        let (a2, b2) = rdmv_model::nominal::trov_ab(&self.plant, self.params.t_n);
        let (a3, b3) = rdmv_model::nominal::hrov_ab(&self.plant, self.params.t_n);
        ((to_dm(&a2), to_dm(&b2)), (to_dm(&a3), to_dm(&b3)))
    }

    fn build_cache(&self) -> Cache {
        let p = &self.params;
        let dmpc1 = PlanarDmpc::new(DmpcSpec::mrt(p));
        let dmpc3 = PlanarDmpc::new(DmpcSpec::hrov(p));
        let ((a2, b2), (a3, b3)) = self.trov_hrov_ab();
        let lmpc2 = Lmpc::new(LmpcSpec::trov(p, a2, b2, select(&[0, 1, 3], 4)));
        let lmpc3 = Lmpc::new(LmpcSpec::hrov(p, a3, b3, select(&[0, 1, 2, 4], 5)));
        Cache { dmpc1, dmpc3, lmpc2, lmpc3 }
    }

    /// The z reference z_r = L1 + h - dz_r (Section 3.1).
    pub fn z_ref(&self) -> f64 {
        self.reference.z_ref(self.plant.l1, self.plant.h)
    }

    /// Force the next solves to fail (tests of the fallback path): rebuilds the QPs with the
    /// given iteration limit.
    pub fn set_qp_max_iter(&mut self, max_iter: u32) {
        self.params.qp_max_iter = max_iter.max(1);
        self.cache = None;
    }
}

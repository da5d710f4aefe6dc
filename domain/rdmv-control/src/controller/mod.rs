//! The cooperative controller of Fig. 3: DMPC (OCP 43, 44) -> virtual speed laws (eqs. 45, 46)
//! -> LMPC (OCP 55, 58) with the KI-learned f_hat (eq. 52), or the nominal MPC (eq. 78).

use crate::dmpc::{kinematic_step, trov_virtual_law, virtual_speed, Chi, DmpcSpec, PlanarDmpc};
use crate::kinky_inference::{measured_f, DistanceNpl, KiWindow, Learner, Npl, Sample};
use crate::lmpc::{lmpc_input, Lmpc, LmpcSpec};
use crate::measured::Measured;
use crate::params::{ControlParams, Variant};
use crate::qp::{QpSolution, QpStatus};
use crate::reference::{wrap_angle, Reference};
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

/// m x, summed as nalgebra's matrix-vector product sums it (column 0 first, the others added
/// in order), without the two temporary vectors of that product.
fn mat_vec(m: &DMatrix<f64>, x: &[f64]) -> Vec<f64> {
    let (r, c) = m.shape();
    let s = m.as_slice();
    (0..r)
        .map(|i| {
            let mut v = s[i] * x[0];
            for (l, xl) in x.iter().enumerate().take(c).skip(1) {
                v += s[i + l * r] * xl;
            }
            v
        })
        .collect()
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

    /// One control sample at time t with the measurement m.
    /// The HROV input before the first sample (`init.balance_link`): FZ balancing the link,
    /// 1 its measured force T_link cos(phi) cos(theta), 2 the model's at the reference sinkage
    /// with the link vertical (eq. 2, MODEL.md 3.3), 0 zero; clamped to FZ's box, 0 if not finite.
    fn first_tau3(&self, m: &Measured) -> [f64; 4] {
        let p = &self.params;
        let fz = match p.init_balance_link {
            1 => m.link_tension * m.link_phi.cos() * m.link_theta.cos(),
            2 => rdmv_model::soil::tension_from_sinkage(&self.plant, p.ref_sinkage, 0.0, 0.0),
            _ => 0.0,
        };
        [0.0, 0.0, if fz.is_finite() { fz.clamp(p.tau3_min[2], p.tau3_max[2]) } else { 0.0 }, 0.0]
    }

    /// What the model's sediment leaves of the actuators' authority at the reference sinkage,
    /// the link vertical (MODEL.md 3.3, 3.11): a warning where the trim needs FZ beyond its bounds
    /// (eq. 57), where F_R with the TROV's drag needs FX2 beyond its bound at the initial speed
    /// (eq. 54), or where the turning resistance M_o2 (eq. 14) with the model's stated uncertainty
    /// `model.mismatch` exceeds TN2's bound (eq. 54), so the TROV cannot turn the MRT along the path.
    pub fn sediment_warnings(&self) -> Vec<String> {
        let (pp, p) = (&self.plant, &self.params);
        let dz = p.ref_sinkage;
        let soil = rdmv_model::soil::describe(pp);
        let mut w = Vec::new();
        // the trim at the reference sinkage and speed, with the model's uncertainty (eq. 27 solved for U)
        let mut at_ref = rdmv_model::state::Initial::from_params(pp);
        at_ref.sinkage = dz;
        let (tau2, tau3) = rdmv_model::state::equilibrium_inputs(pp, &at_ref.state(pp));
        if !(p.tau3_min[2]..=p.tau3_max[2]).contains(&tau3[2]) {
            w.push(format!(
                "the sediment ({soil}) needs a heave thrust FZ = {:.2} N to hold the MRT at the reference sinkage {dz} m, \
                 outside FZ's bounds [{}, {}] N (eq. 57): the sinkage cannot be held at its reference",
                tau3[2], p.tau3_min[2], p.tau3_max[2]
            ));
        }
        if tau2[0] > p.tau2_max[0] {
            w.push(format!(
                "the sediment's longitudinal resistance at the reference sinkage {dz} m ({soil}), F_R = {:.2} N (eqs. 16-22), \
                 with the TROV's drag needs FX2 = {:.2} N at the initial speed, beyond FX2's bound {} N (eq. 54): \
                 the MRT cannot keep the reference speed",
                rdmv_model::soil::longitudinal_resistance(pp, dz),
                tau2[0],
                p.tau2_max[0]
            ));
        }
        let m_o2 =
            (1.0 + pp.mismatch.abs()) * rdmv_model::soil::turning_moment(pp, rdmv_model::soil::support(pp, dz), 0.0);
        if m_o2 > p.tau2_max[2] {
            // the most support TN2 can turn, and the sinkage at which the sediment carries it
            let support_max = p.tau2_max[2]
                / ((1.0 + pp.mismatch.abs()) * rdmv_model::soil::lateral_friction_coef(pp, 0.0) * pp.l / 4.0);
            let hint = match rdmv_model::soil::sinkage_from_support(pp, support_max) {
                Some(d) => format!("a reference sinkage (ref.dz_r, and the plant's init.sinkage) of at most {d:.4} m, where the sediment carries {support_max:.1} N,"),
                None => "a shallower reference sinkage (less support)".to_string(),
            };
            w.push(format!(
                "the sediment's turning resistance at the reference sinkage {dz} m ({soil}), M_o2 = {m_o2:.2} N m with the \
                 model's uncertainty of {} %, exceeds TN2's bound {} N m (eq. 54): the TROV cannot turn the MRT along the path; \
                 {hint} or a larger TN2 bound restores the authority",
                100.0 * pp.mismatch.abs(),
                p.tau2_max[2]
            ));
        }
        w
    }

    pub fn step(&mut self, t: f64, m: &Measured) -> Result<Output, ControlError> {
        if !t.is_finite() {
            return Err(ControlError::NonFinite(format!("time {t} is not finite")));
        }
        m.check_finite().map_err(ControlError::NonFinite)?;
        // A Jacobi master whose connectors start at 0 (fmpy's simulate_ssp) gives the first sample
        // an all-zero measurement, no state of the RDMV (HROV height and link tension 0): with
        // input_delay = 1 that sample is skipped: it outputs the initial trim (tau2 = 0, FZ of
        // init.balance_link) and records it as the input applied over the next period; nothing is
        // planned or learned from it, and the next sample plans as the first.
        if self.params.input_delay == 1
            && self.state.k == 0
            && self.state.tau2_last.is_none()
            && m.to_array().iter().all(|v| *v == 0.0)
        {
            let tau3 = self.first_tau3(m); // init.balance_link 1: the measured link force, zero here
            self.state.tau2_last = Some([0.0; 3]);
            self.state.tau3_last = Some(tau3);
            return Ok(Output {
                tau3,
                ref_z: self.z_ref(),
                warnings: vec!["first measurement all zero (a Jacobi master's unset connectors): sample skipped, the initial trim output".into()],
                ..Output::default()
            });
        }
        if self.cache.is_none() {
            let mut cache = self.build_cache();
            cache.set_warm_starts(&self.state.qp_warm);
            self.cache = Some(Box::new(cache));
        }
        let p = self.params.clone();
        let mut cache = self.cache.take().expect("built above");
        let mut out = Output::default();
        let mut warn = Vec::new();

        // ---- reference (eq. 77)
        let r0 = self.reference.at(t);
        out.ref_x = r0.x;
        out.ref_y = r0.y;
        out.ref_psi = r0.psi;
        out.ref_sinkage = r0.sinkage;

        // ---- previous inputs (first sample: zero, the HROV's heave balancing the link force)
        let tau2_last = self.state.tau2_last.unwrap_or([0.0; 3]);
        let tau3_last = self.state.tau3_last.unwrap_or_else(|| self.first_tau3(m));
        let x2 = m.x2();
        let x3 = m.x3();
        let delayed = p.input_delay == 1;

        // ---- f_hat: KI (eqs. 47-52) or the nominal g (eq. 78)
        let mut f2 = [0.0; 4];
        let mut f3 = [0.0; 5];
        match self.variant {
            Variant::Lmpc => {
                // the input applied over the last period: the last output, or with a one-sample
                // delay the one before it (zero before the first exchange)
                let applied2 = if delayed {
                    self.state.tau2_last.map(|_| self.state.tau2_last2.unwrap_or([0.0; 3]))
                } else {
                    self.state.tau2_last
                };
                let applied3 = if delayed {
                    self.state.tau3_last.map(|_| self.state.tau3_last2.unwrap_or([0.0; 4]))
                } else {
                    self.state.tau3_last
                };
                if let (Some(x2p), Some(t2p)) = (self.state.x2_prev, applied2) {
                    let (ax, bu) = (mat_vec(&cache.lmpc2.spec.a, &x2p), mat_vec(&cache.lmpc2.spec.b, &t2p));
                    let f = measured_f(&x2, &ax, &bu);
                    out.f_tilde2.copy_from_slice(&f);
                    self.state.learner2.record(Sample { s: [&x2p[..], &t2p[..]].concat(), f });
                }
                if let (Some(x3p), Some(t3p)) = (self.state.x3_prev, applied3) {
                    let (ax, bu) = (mat_vec(&cache.lmpc3.spec.a, &x3p), mat_vec(&cache.lmpc3.spec.b, &t3p));
                    let f = measured_f(&x3, &ax, &bu);
                    out.f_tilde3.copy_from_slice(&f);
                    self.state.learner3.record(Sample { s: [&x3p[..], &t3p[..]].concat(), f });
                }
                // query at s(k) = (X(k), U(k-1)): U(k) is the decision, the last input stands in
                // (with a one-sample delay U(k-1) is also the input applied over [k, k+1])
                let s2: [f64; 7] = core::array::from_fn(|i| if i < 4 { x2[i] } else { tau2_last[i - 4] });
                let s3: [f64; 9] = core::array::from_fn(|i| if i < 5 { x3[i] } else { tau3_last[i - 5] });
                self.state.learner2.predict(&s2, &mut f2);
                self.state.learner3.predict(&s3, &mut f3);
            }
            Variant::Mpc => {
                let g2 = rdmv_model::nominal::trov_f_nominal(&self.plant, m, p.t_n);
                let g3 = rdmv_model::nominal::hrov_f_nominal(&self.plant, m, p.t_n);
                f2.copy_from_slice(g2.as_slice());
                f3.copy_from_slice(g3.as_slice());
            }
        }
        if f2.iter().chain(f3.iter()).any(|v| !v.is_finite()) {
            warn.push("f_hat not finite: replaced by 0".into());
            f2 = [0.0; 4];
            f3 = [0.0; 5];
        }
        out.f_hat2 = f2;
        out.f_hat3 = f3;
        out.ki_window = [self.state.learner2.len(), self.state.learner3.len()];

        // ---- one-sample delay compensation (input_delay = 1, delay.predict = 1): the output of
        // this sample is applied over [k+1, k+2]; over [k, k+1] the plant applies the last output
        // (zero before the first exchange). Predict the state at the instant of application with
        // the model, eq. 52 (LMPC: A X + B U + f_hat) or eq. 78 (MPC: nominal g), and the planar
        // kinematics of eq. 36 (measured speeds) for the poses, and plan from there at t + T.
        let (pred_lmpc, pred_dmpc) = (delayed && p.delay_predict & 1 != 0, delayed && p.delay_predict & 2 != 0);
        let pose1_m = [m.mrt_x, m.mrt_y, m.mrt_psi];
        let pose3_m = [m.hrov_x, m.hrov_y, m.hrov_psi];
        let (x2, x3) = if pred_lmpc {
            let a2 = self.state.tau2_last.unwrap_or([0.0; 3]);
            let a3 = self.state.tau3_last.unwrap_or([0.0; 4]);
            let step = |a: &DMatrix<f64>, b: &DMatrix<f64>, x: &[f64], u: &[f64], f: &[f64]| -> Vec<f64> {
                let y = a * nalgebra::DVector::from_row_slice(x) + b * nalgebra::DVector::from_row_slice(u);
                y.iter().zip(f).map(|(v, fi)| v + fi).collect()
            };
            let y2 = step(&cache.lmpc2.spec.a, &cache.lmpc2.spec.b, &x2, &a2, &f2);
            let y3 = step(&cache.lmpc3.spec.a, &cache.lmpc3.spec.b, &x3, &a3, &f3);
            if y2.iter().chain(y3.iter()).all(|v| v.is_finite()) {
                (core::array::from_fn(|i| y2[i]), core::array::from_fn(|i| y3[i]))
            } else {
                warn.push("delay compensation: predicted state not finite, measured state used".into());
                (x2, x3)
            }
        } else {
            (x2, x3)
        };
        let (t_plan, pose1, pose3) = if pred_dmpc {
            let c1 =
                kinematic_step(&[m.mrt_x, m.mrt_y, m.mrt_psi, m.mrt_u, m.mrt_v, m.mrt_r], &[0.0; 3], m.mrt_psi, p.t_l);
            let c3 = kinematic_step(
                &[m.hrov_x, m.hrov_y, m.hrov_psi, m.hrov_u, m.hrov_v, m.hrov_r],
                &[0.0; 3],
                m.hrov_psi,
                p.t_l,
            );
            (t + p.t_l, [c1[0], c1[1], c1[2]], [c3[0], c3[1], c3[2]])
        } else {
            (t, pose1_m, pose3_m)
        };

        // ---- DMPC, OCP 43 (MRT). Speed state of eq. 36 (dmpc.speed_state1): 0 the measured
        // speed (eq. 45: nu1_bar = U1*(0) + nu1(k)); 1 the DMPC's own last virtual law
        // (nu1_bar(k) = nu1_bar(k-1) + U1*(0|k)), the pose measured (or predicted)
        let nu1_meas = [m.mrt_u, m.mrt_v, m.mrt_r];
        let nu1 = speed_state(p.dmpc_speed_state1, self.state.nu1_bar_last, nu1_meas, &p.dnu1_max, p.dmpc_speed_band);
        let chi1: Chi = [pose1[0], pose1[1], pose1[2], nu1[0], nu1[1], nu1[2]];
        let rp = self.reference.at(t_plan);
        let psi_off = chi1[2] - wrap_angle(chi1[2] - rp.psi) - rp.psi; // multiple of 2 pi
        let ny1 = if p.dmpc_mrt_sway > 0.0 { 5 } else { 4 };
        let refs1: Vec<[f64; 5]> = (1..=p.n_l)
            .map(|i| {
                let r = self.reference.at(t_plan + i as f64 * p.t_l);
                [r.x, r.y, r.psi + psi_off, r.u, 0.0]
            })
            .collect();
        let refs1: Vec<&[f64]> = refs1.iter().map(|r| &r[..ny1]).collect();
        let (plan1, sol1) = cache.dmpc1.solve(&chi1, &refs1);
        let plan1 = accept(Ocp::Dmpc1, plan1, &sol1, true, &mut out, &mut warn, &mut self.state.fallbacks)
            .unwrap_or_else(|| shifted_increments(self.state.plan1.as_deref(), p.n_l, &p.dnu1_max));
        let nu1_bar = virtual_speed(&plan1[0], &nu1);

        // ---- DMPC, OCP 44 (HROV): MRT predicted by chi1(i+1) = A1 chi1(i) (+ B1 U1* if shared);
        // speed state as OCP 43's (dmpc.speed_state3); with dmpc.sync_sway = 1 the cost 42 also
        // tracks the MRT's velocity on the HROV's sway axis (weight Q_l3[4]/P_l3[4], as surge)
        let nu3_meas = [m.hrov_u, m.hrov_v, m.hrov_r];
        let nu3 = speed_state(p.dmpc_speed_state3, self.state.nu3_bar_last, nu3_meas, &p.dnu3_max, p.dmpc_speed_band);
        let chi3: Chi = [pose3[0], pose3[1], pose3[2], nu3[0], nu3[1], nu3[2]];
        let mut c1 = chi1;
        let psi_off3 = chi3[2] - wrap_angle(chi3[2] - chi1[2]) - chi1[2];
        let refs3: Vec<[f64; 5]> = (0..p.n_l)
            .map(|i| {
                let du = if p.dmpc_share_mrt_plan { plan1[i] } else { [0.0; 3] };
                c1 = kinematic_step(&c1, &du, chi1[2], p.t_l);
                let dpsi = c1[2] - (chi3[2] - psi_off3);
                // MRT velocity on the HROV's surge and sway axes (synchronization speeds)
                let (s, c) = dpsi.sin_cos();
                let u3r = c1[3] * c - c1[4] * s;
                let v3r = c1[3] * s + c1[4] * c;
                [c1[0], c1[1], c1[2] + psi_off3, u3r, v3r]
            })
            .collect();
        let (plan3d, sol3) = cache.dmpc3.solve(&chi3, &refs3);
        let plan3d = accept(Ocp::Dmpc3, plan3d, &sol3, true, &mut out, &mut warn, &mut self.state.fallbacks)
            .unwrap_or_else(|| shifted_increments(self.state.plan3d.as_deref(), p.n_l, &p.dnu3_max));
        let nu3_bar = virtual_speed(&plan3d[0], &nu3);

        // ---- eq. 46 (at the measured, or predicted, delta)
        let nu2_bar = trov_virtual_law(&nu1_bar, x2[3], self.plant.l2, p.u1_min, p.delta_max);
        out.nu1_bar = nu1_bar;
        out.nu2_bar = nu2_bar;
        out.nu3_bar = nu3_bar;

        // ---- LMPC, OCP 55 (TROV), then OCP 58 (HROV)
        let per_stage = p.fhat_per_stage && self.variant == Variant::Lmpc;
        let sqp = (p.sqp_max, p.sqp_tol);
        let (tau2, refined2) = lmpc_sample(
            Ocp::Lmpc2,
            &mut cache.lmpc2,
            per_stage.then_some(&self.state.learner2),
            sqp,
            [&x2, &f2, &nu2_bar, &tau2_last],
            [&p.tau2_min, &p.tau2_max, &p.dtau2_max],
            &mut self.state.plan2,
            &mut out,
            &mut warn,
            &mut self.state.fallbacks,
        );
        if let Some((n, f0)) = refined2 {
            (out.resolves[0], out.f_hat2) = (n, f0.try_into().expect("f_hat2 has 4 rows"));
        }
        // z reference (eq. 2): the link vertical, or (ref.z_link) at the measured link angles
        out.ref_z = if p.ref_z_link {
            self.reference.z_ref_tilted(self.plant.l1, self.plant.h, m.link_theta, m.link_phi)
        } else {
            self.z_ref()
        };
        let y3 = [nu3_bar[0], nu3_bar[1], nu3_bar[2], out.ref_z];
        let (tau3, refined3) = lmpc_sample(
            Ocp::Lmpc3,
            &mut cache.lmpc3,
            per_stage.then_some(&self.state.learner3),
            sqp,
            [&x3, &f3, &y3, &tau3_last],
            [&p.tau3_min, &p.tau3_max, &p.dtau3_max],
            &mut self.state.plan3,
            &mut out,
            &mut warn,
            &mut self.state.fallbacks,
        );
        if let Some((n, f0)) = refined3 {
            (out.resolves[1], out.f_hat3) = (n, f0.try_into().expect("f_hat3 has 5 rows"));
        }

        out.tau2.copy_from_slice(&tau2);
        out.tau3.copy_from_slice(&tau3);

        // ---- authority diagnostics: inputs at a bound of eqs. 54/57, path error e_p1 (Section 4)
        {
            let cat = |a: &[f64; 3], b: &[f64; 4]| -> [f64; 7] {
                core::array::from_fn(|j| if j < 3 { a[j] } else { b[j - 3] })
            };
            let last = cat(&tau2_last, &tau3_last);
            let lo = cat(&p.tau2_min, &p.tau3_min);
            let hi = cat(&p.tau2_max, &p.tau3_max);
            let du = cat(&p.dtau2_max, &p.dtau3_max);
            let last: [f64; 7] = core::array::from_fn(|j| last[j].clamp(lo[j], hi[j]));
            let e_p1 = ((m.mrt_x - r0.x).powi(2) + (m.mrt_y - r0.y).powi(2)).sqrt();
            let (frac, w) = self.state.authority.record(&cat(&out.tau2, &out.tau3), &last, &lo, &hi, &du, e_p1, &p);
            out.saturation = frac;
            if let Some(w) = w {
                warn.push(w);
            }
        }
        self.state.plan1 = Some(plan1);
        self.state.plan3d = Some(plan3d);
        self.state.nu1_bar_last = Some(nu1_bar);
        self.state.nu3_bar_last = Some(nu3_bar);
        self.state.tau2_last2 = self.state.tau2_last;
        self.state.tau3_last2 = self.state.tau3_last;
        self.state.tau2_last = Some(out.tau2);
        self.state.tau3_last = Some(out.tau3);
        self.state.x2_prev = Some(m.x2());
        self.state.x3_prev = Some(m.x3());
        self.state.k += 1;
        for (w, c) in self.state.qp_warm.iter_mut().zip(cache.warm_starts()) {
            w.clear();
            w.extend_from_slice(c);
        }
        out.fallbacks = self.state.fallbacks;
        if self.state.k == 1 {
            warn.extend(self.sediment_warnings());
        }
        out.warnings = warn;
        self.cache = Some(cache);
        Ok(out)
    }

    /// Force the next solves to fail (tests of the fallback path): rebuilds the QPs with the
    /// given iteration limit.
    pub fn set_qp_max_iter(&mut self, max_iter: u32) {
        self.params.qp_max_iter = max_iter.max(1);
        self.cache = None;
    }
}

/// The four OCPs of one sample, in the order of `Output::status` (43, 44, 55, 58).
#[derive(Clone, Copy)]
enum Ocp {
    Dmpc1,
    Dmpc3,
    Lmpc2,
    Lmpc3,
}

impl Ocp {
    /// Index in `Output::{solve_time, status, iterations}`, name and fallback for the log.
    fn describe(self) -> (usize, &'static str, &'static str) {
        match self {
            Ocp::Dmpc1 => (0, "OCP 43 (DMPC MRT)", "shifted previous plan used"),
            Ocp::Dmpc3 => (1, "OCP 44 (DMPC HROV)", "shifted previous plan used"),
            Ocp::Lmpc2 => (2, "OCP 55 (TROV)", "fallback input"),
            Ocp::Lmpc3 => (3, "OCP 58 (HROV)", "fallback input"),
        }
    }
}

/// One LMPC sample (OCP 55 of the TROV or 58 of the HROV): solve with f_hat held over the
/// horizon (eq. 52) from `[x, f, y, u_last]`; with a `learner` (lmpc.fhat_per_stage, LMPC only)
/// refine it per stage by sequential QPs (at most `sqp.0` re-solves, tolerance `sqp.1`); accept
/// the plan or count the fallback ([`accept`]); the input within `[u_min, u_max, du_max]` of
/// eqs. 54/57 ([`lmpc_input`]). Returns the input and, when refined, (re-solves, f_hat at stage 0).
#[allow(clippy::too_many_arguments)]
fn lmpc_sample(
    ocp: Ocp,
    lmpc: &mut Lmpc,
    learner: Option<&Learner>,
    sqp: (u32, f64),
    [x, f, y, last]: [&[f64]; 4],
    [lo, hi, du]: [&[f64]; 3],
    kept: &mut Option<Vec<Vec<f64>>>,
    out: &mut Output,
    warn: &mut Vec<String>,
    fallbacks: &mut u64,
) -> (Vec<f64>, Option<(u32, Vec<f64>)>) {
    let (plan, sol) = lmpc.solve(x, f, y, last);
    let mut refined = None;
    let (plan, sol) = match learner {
        Some(l) if sol.status.usable() && plan.iter().flatten().all(|v| v.is_finite()) => {
            let r = lmpc.refine_per_stage(x, f, &|s, o| l.predict(s, o), y, last, plan, sol, sqp.0, sqp.1);
            refined = Some((r.resolves, r.f0));
            (r.plan, r.sol)
        }
        _ => (plan, sol),
    };
    let finite = plan[0].iter().all(|v| v.is_finite());
    let plan = accept(ocp, plan, &sol, finite, out, warn, fallbacks);
    (lmpc_input(kept, plan, last, lo, hi, du), refined)
}

/// Solve or fall back: record one OCP's solve (time, status, iterations) in `out`, and give its
/// plan if the solve is usable (status Solved/AlmostSolved and `finite`); else `None`, with the
/// failure warned and counted (the caller applies the OCP's fallback).
fn accept<P>(
    ocp: Ocp,
    plan: P,
    sol: &QpSolution,
    finite: bool,
    out: &mut Output,
    warn: &mut Vec<String>,
    fallbacks: &mut u64,
) -> Option<P> {
    let (j, name, fallback) = ocp.describe();
    out.solve_time[j] = sol.seconds;
    out.status[j] = sol.status;
    out.iterations[j] = sol.iterations;
    if sol.status.usable() && finite {
        Some(plan)
    } else {
        warn.push(format!("{name} failed with status {}: {fallback}", sol.status));
        *fallbacks += 1;
        None
    }
}

/// The DMPC's speed state (eq. 36) under the reading `mode` (dmpc.speed_state1/3): 0 the measured
/// speed; 1 the last virtual law (the measured speed before the first sample); 2 the last virtual
/// law held within `band * bound` (dmpc.speed_band DMPC increments, eq. 35) of the measured speed
/// (anti-windup when the inner loop cannot follow).
fn speed_state(mode: u32, last: Option<[f64; 3]>, meas: [f64; 3], bound: &[f64; 3], band: f64) -> [f64; 3] {
    match (mode, last) {
        (1, Some(v)) => v,
        (2, Some(v)) => core::array::from_fn(|j| {
            let b = bound[j] * band;
            v[j].clamp(meas[j] - b, meas[j] + b)
        }),
        _ => meas,
    }
}

/// DMPC fallback: the previous increment plan shifted by one step (zero at the end), else zeros.
fn shifted_increments(prev: Option<&[[f64; 3]]>, n: usize, bound: &[f64; 3]) -> Vec<[f64; 3]> {
    let mut out = vec![[0.0; 3]; n];
    if let Some(pv) = prev {
        for (o, u) in out.iter_mut().zip(pv.iter().skip(1)) {
            *o = core::array::from_fn(|j| if u[j].is_finite() { u[j].clamp(-bound[j], bound[j]) } else { 0.0 });
        }
    }
    out
}

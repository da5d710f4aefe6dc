//! One control sample of Fig. 3: DMPC (OCP 43, 44), virtual speed laws (eqs. 45, 46), LMPC (OCP 55, 58) or MPC.

use super::ocps::{accept, lmpc_sample, shifted_increments, speed_state, Ocp};
use super::{ControlError, Controller, Output};
use crate::dmpc::{kinematic_step, trov_virtual_law, virtual_speed, Chi};
use crate::kinky_inference::{measured_f, Npl, Sample};
use crate::measured::Measured;
use crate::params::Variant;
use crate::reference::wrap_angle;
use nalgebra::DMatrix;

impl Controller {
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

    /// One control sample at time t with the measurement m.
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

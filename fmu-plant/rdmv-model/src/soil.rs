//! MRT-sediment interaction (eqs. 13-22) and the closure of the link tension through the
//! pressure-sinkage law (our reading of the garbled eq. 17, see MODEL.md).
//!
//! Pressures, `e`, `tau` are in kPa and `f~` in kPa/m as the empirical eqs. 18-20 require; the
//! sinkage is in m; forces are returned in N.

use crate::params::PlantParams;

/// Pressure below which eq. 19 sets e = 0 (kPa).
const TAU_E_MIN: f64 = 5.0;

/// Eq. 20: shear strength tau = c + p tan(Phi) (kPa).
pub fn shear_strength(pp: &PlantParams, p_kpa: f64) -> f64 {
    pp.c + p_kpa * pp.phi_soil.tan()
}

/// Eq. 19: empirical pressure-sinkage constant e(tau) (kPa).
pub fn e_coef(tau: f64) -> f64 {
    if tau >= TAU_E_MIN {
        6.725 - 2.568 * tau + 0.245 * tau * tau
    } else {
        0.0
    }
}

fn e_coef_dtau(tau: f64) -> f64 {
    if tau >= TAU_E_MIN {
        -2.568 + 0.49 * tau
    } else {
        0.0
    }
}

/// Eq. 18: empirical pressure-sinkage slope f~(tau) (kPa/m), floored at a small positive value.
pub fn f_coef(tau: f64) -> f64 {
    (1.99 - 0.112 * tau).max(1e-6)
}

/// Normal pressure of the MRT on the soil from its support force, p = F/(b l) (eq. 17 text), kPa.
pub fn pressure_from_support(pp: &PlantParams, support: f64) -> f64 {
    support.max(0.0) / (pp.b * pp.l) / 1000.0
}

/// Pressure-sinkage law p = e(tau(p)) + f~(tau(p)) dz solved for p at a given sinkage (kPa, >= 0).
/// Fixed number of Newton iterations (deterministic; converges to rounding in 3-4).
pub fn pressure_from_sinkage(pp: &PlantParams, dz: f64) -> f64 {
    let tphi = pp.phi_soil.tan();
    let mut p = (e_coef(pp.c) + f_coef(pp.c) * dz).max(0.0);
    for _ in 0..8 {
        let tau = pp.c + p * tphi;
        let r = p - e_coef(tau) - f_coef(tau) * dz;
        let df = if 1.99 - 0.112 * tau > 1e-6 { -0.112 } else { 0.0 };
        let dr = 1.0 - (e_coef_dtau(tau) + df * dz) * tphi;
        p = (p - r / dr).max(0.0);
    }
    p
}

/// Support force of the soil on the MRT at sinkage dz (N): F = p b l.
pub fn support_from_sinkage(pp: &PlantParams, dz: f64) -> f64 {
    1000.0 * pressure_from_sinkage(pp, dz) * pp.b * pp.l
}

/// Inverse law: sinkage under a support force F (m), dz = (p - e)/f~ with tau = tau(p).
pub fn sinkage_from_support(pp: &PlantParams, support: f64) -> f64 {
    let p = pressure_from_support(pp, support);
    let tau = shear_strength(pp, p);
    (p - e_coef(tau)) / f_coef(tau)
}

/// Free (static) sinkage of the MRT with zero link tension under the elastic closure (m).
pub fn static_sinkage(pp: &PlantParams) -> f64 {
    sinkage_from_support(pp, pp.w_mrt)
}

/// The vertical soil closure (`soil.closure`, MODEL.md 3.3): how the sediment's support on the
/// MRT depends on the sinkage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Closure {
    /// 0: the quasi-static pressure-sinkage law, support b l p(dz) (a stiff spring on the heave).
    Elastic,
    /// 1: the sediment under the sliding MRT yields: support b l p(dz_0) + k_y (dz - dz_0).
    Plastic,
}

impl Closure {
    /// The closure a parameter set chooses (validated to 0 or 1).
    pub fn of(pp: &PlantParams) -> Self {
        if pp.soil_closure == 0.0 { Closure::Elastic } else { Closure::Plastic }
    }
}

/// Depth factor of the bearing capacity from the paper's N_c (eq. 22): N_q = 1 + N_c tan(Phi),
/// Prandtl's relation N_c = (N_q - 1) cot(Phi) solved for N_q.
pub fn depth_bearing_factor(pp: &PlantParams) -> f64 {
    1.0 + pp.n_c * pp.phi_soil.tan()
}

/// Plastic closure: the yielding sediment's support grows with depth only through the
/// overburden, k_y = soil.force_scale b l r_s N_q (N/m), scaled like eq. 21's soil forces.
pub fn plastic_hardening(pp: &PlantParams) -> f64 {
    pp.soil_force_scale * pp.b * pp.l * pp.r_s * depth_bearing_factor(pp)
}

/// Support force of the sediment on the MRT at sinkage dz under the chosen closure (N, >= 0).
/// Plastic: b l p(dz_0) + k_y (dz - dz_0) in contact (dz > 0), 0 once the MRT is lifted out.
pub fn support(pp: &PlantParams, dz: f64) -> f64 {
    match Closure::of(pp) {
        Closure::Elastic => support_from_sinkage(pp, dz),
        Closure::Plastic if dz <= 0.0 => 0.0,
        Closure::Plastic => {
            let dz0 = pp.soil_settled_sinkage;
            (support_from_sinkage(pp, dz0) + plastic_hardening(pp) * (dz - dz0)).max(0.0)
        }
    }
}

/// Link tension closure: W - T cos(phi) cos(theta) = support(dz) (N). Negative = compression.
pub fn tension_from_sinkage(pp: &PlantParams, dz: f64, phi: f64, theta: f64) -> f64 {
    (pp.w_mrt - support(pp, dz)) / (phi.cos() * theta.cos())
}

/// Support force from the link tension (eq. 17 text): F = W - T cos(phi) cos(theta) (N, >= 0).
pub fn support_from_tension(pp: &PlantParams, t_link: f64, phi: f64, theta: f64) -> f64 {
    (pp.w_mrt - t_link * phi.cos() * theta.cos()).max(0.0)
}

/// Eq. 17 (our reading): compaction resistance F_Rc = b * integral_0^dz (e + f~ z) dz (N),
/// times `soil.compaction_scale`.
pub fn compaction_resistance(pp: &PlantParams, p_kpa: f64, dz: f64) -> f64 {
    if dz <= 0.0 {
        return 0.0;
    }
    let tau = shear_strength(pp, p_kpa);
    pp.soil_compaction_scale * 1000.0 * pp.b * (e_coef(tau) * dz + 0.5 * f_coef(tau) * dz * dz)
}

/// Eq. 22: passive earth pressure coefficients (k_pr, k_pc).
pub fn earth_pressure_coefs(pp: &PlantParams) -> (f64, f64) {
    let (t, c2) = (pp.phi_soil.tan(), pp.phi_soil.cos().powi(2));
    ((2.0 * pp.n_gamma / t + 1.0) * c2, (pp.n_c - t) * c2)
}

/// Eq. 21: bulldozing resistance F_Rb = (r_s dz^2 k_pr / 2 + c dz k_pc) b (N), times `soil.force_scale`.
pub fn bulldozing_resistance(pp: &PlantParams, dz: f64) -> f64 {
    if dz <= 0.0 {
        return 0.0;
    }
    let (k_pr, k_pc) = earth_pressure_coefs(pp);
    pp.soil_force_scale * (0.5 * pp.r_s * dz * dz * k_pr + 1000.0 * pp.c * dz * k_pc) * pp.b
}

/// Eq. 16: longitudinal resistance F_R = F_Rc + F_Rb (N).
pub fn longitudinal_resistance(pp: &PlantParams, p_kpa: f64, dz: f64) -> f64 {
    compaction_resistance(pp, p_kpa, dz) + bulldozing_resistance(pp, dz)
}

/// Eq. 13: lateral friction coefficient mu_y, turning radius r = L2/|delta| (bicycle model).
pub fn lateral_friction_coef(pp: &PlantParams, delta: f64) -> f64 {
    let k = pp.c_i * pp.b * pp.l / pp.m1;
    let f1 = 1.0 - (k * pp.e2).clamp(-700.0, 700.0).exp();
    let f2 = if delta == 0.0 {
        if pp.e3 < 0.0 { 1.0 } else { 1.0 - (700.0f64).exp() }
    } else {
        let r = pp.l2 / delta.abs();
        1.0 - (k * pp.e3 * r).clamp(-700.0, 700.0).exp()
    };
    pp.e1 * f1 * f2
}

/// Eq. 14 with the support force (NOTES' steering-authority reading): M_o2 = mu_y F l / 4 (N m).
pub fn turning_moment(pp: &PlantParams, support: f64, delta: f64) -> f64 {
    lateral_friction_coef(pp, delta) * support.max(0.0) * pp.l / 4.0
}

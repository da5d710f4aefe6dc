//! What the model's sediment leaves of the actuators' authority at the reference sinkage (eqs. 14, 16-22, 54, 57).

use super::Controller;

impl Controller {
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
}

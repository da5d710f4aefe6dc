//! The plant's parameters: the single source of truth (Table 3 of the paper and our documented
//! choices). Every entry carries its FMI name, the paper's symbol, its unit, default and source.

use serde::{Deserialize, Serialize};

/// One documented parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Param {
    /// FMI name (structured grammar), e.g. "m1", "X_udot", "soil.force_scale".
    pub name: &'static str,
    /// Paper symbol, e.g. "m_1".
    pub symbol: &'static str,
    /// SI unit string ("1" for dimensionless).
    pub unit: &'static str,
    pub default: f64,
    pub description: &'static str,
    /// "Table 3", "our reading: <reason>", ...
    pub source: &'static str,
}

/// Integration option of the plant (FMU parameter `integrator`, an integer code).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Integrator {
    /// The paper's discrete model (eq. 27: explicit Euler structure), advanced in Euler substeps.
    #[default]
    Discrete = 0,
    /// Continuous-time model, fixed-step classical RK4 with the same substep.
    Rk4 = 1,
}

impl Integrator {
    pub fn from_code(code: i64) -> Result<Self, String> {
        match code {
            0 => Ok(Integrator::Discrete),
            1 => Ok(Integrator::Rk4),
            _ => Err(format!("integrator = {code} is unknown (0 = discrete, 1 = rk4)")),
        }
    }
    pub fn code(self) -> i64 {
        self as i64
    }
}

const DEG: f64 = std::f64::consts::PI / 180.0;
const CHOSEN_HROV_HYDRO: &str =
    "our reading: Sec. 4.2 'hydrodynamic parameters of the TROV and HROV are set as the same'";

macro_rules! define_params {
    ($( ($field:ident, $name:literal, $sym:literal, $unit:literal, $def:expr, $desc:literal, $src:expr) ),* $(,)?) => {
        /// Typed parameters (all Real). `Default` = the table defaults of [`PLANT_PARAMS`].
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        pub struct PlantParams {
            $( #[doc = $desc] pub $field: f64, )*
            /// Integration option (not a Real: the FMU exposes it as an Integer `integrator`).
            pub integrator: Integrator,
        }

        /// Every Real parameter of the plant, in a fixed order.
        pub const PLANT_PARAMS: &[Param] = &[
            $( Param { name: $name, symbol: $sym, unit: $unit, default: $def, description: $desc, source: $src }, )*
        ];

        impl Default for PlantParams {
            fn default() -> Self {
                PlantParams { $( $field: $def, )* integrator: Integrator::Discrete }
            }
        }

        impl PlantParams {
            /// Build from a lookup by FMI name (the FMU layer passes its parameter values).
            pub fn from_fn(get: impl Fn(&str) -> f64) -> Self {
                PlantParams { $( $field: get($name), )* integrator: Integrator::Discrete }
            }
            /// Value by FMI name.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name { $( $name => Some(self.$field), )* _ => None }
            }
            /// Set by FMI name; false for an unknown name.
            pub fn set(&mut self, name: &str, value: f64) -> bool {
                match name { $( $name => { self.$field = value; true } )* _ => false }
            }
        }
    };
}

define_params! {
    // ---- Table 3: geometry and masses ----
    (l2, "L2", "L_2", "m", 0.5, "horizontal projection length of the steel frame (TROV-MRT)", "Table 3"),
    (l, "l", "l", "m", 2.0, "length of the MRT", "Table 3 (cell printed '1 2 m', NOTES)"),
    (b, "b", "b", "m", 1.4, "width of the MRT", "Table 3"),
    (m1, "m1", "m_1", "kg", 40.5, "mass of the MRT", "Table 3"),
    (m2, "m2", "m_2", "kg", 48.85, "mass of the TROV", "Table 3"),
    (i2, "I2", "I_2", "kg.m2", 11.6, "yaw inertia of the TROV", "Table 3"),
    (i1, "I1", "I_1", "kg.m2", 45.85, "yaw inertia of the MRT", "Table 3"),
    (m_delta, "m_delta", "m_delta", "kg", 4.12, "added mass of the MRT in the delta DOF (eq. 7), held constant", "Table 3 (Sec. 2.3: simplified as a constant)"),
    (l1, "L1", "L_1", "m", 0.4, "length of the two-force member (MRT-HROV)", "Table 3 (unit missing in print: m)"),
    (w_mrt, "W", "W", "N", 244.5, "underwater weight of the MRT", "Table 3"),
    // ---- Table 3: TROV hydrodynamics (Fossen sign: negative coefficients on the right-hand side) ----
    (x_udot, "X_udot", "X_udot", "kg", -3.9, "TROV surge added mass", "Table 3"),
    (y_vdot, "Y_vdot", "Y_vdot", "kg", -149.9, "TROV sway added mass", "Table 3"),
    (n_rdot, "N_rdot", "N_rdot", "kg.m2", -53.87, "TROV yaw added inertia", "Table 3 (first 'N_r' cell, NOTES)"),
    (x_u, "X_u", "X_u", "kg/s", -4.1, "TROV linear surge damping", "Table 3 (printed kg/m, read kg/s)"),
    (y_v, "Y_v", "Y_v", "kg/s", -285.7, "TROV linear sway damping", "Table 3 (printed kg/m, read kg/s)"),
    (n_r, "N_r", "N_r", "kg.m2/s", -547.0, "TROV linear yaw damping", "Table 3 (second 'N_r' cell)"),
    (x_uu, "X_uu", "X_uu", "kg/m", -8.2, "TROV quadratic surge damping", "Table 3"),
    (y_vv, "Y_vv", "Y_vv", "kg/m", -553.4, "TROV quadratic sway damping", "Table 3"),
    (n_rr, "N_rr", "N_rr", "kg.m2", -1037.0, "TROV quadratic yaw damping", "Table 3"),
    (x_vr, "X_vr", "X_vr", "kg", -149.9, "TROV Coriolis/centripetal coefficient (eq. 11)", "Table 3"),
    (x_rr, "X_rr", "X_rr", "kg.m", -13.18, "TROV Coriolis/centripetal coefficient (eq. 11)", "Table 3"),
    (y_uv, "Y_uv", "Y_uv", "kg/m", -120.8, "TROV Coriolis/centripetal coefficient (eq. 11)", "Table 3 (printed kg)"),
    (y_ur, "Y_ur", "Y_ur", "kg", -120.8, "TROV Coriolis/centripetal coefficient (eq. 11)", "Table 3"),
    (n_uv, "N_uv", "N_uv", "kg", -163.9, "TROV Coriolis/centripetal coefficient (eq. 11)", "Table 3"),
    (n_ur, "N_ur", "N_ur", "kg.m", -13.6, "TROV Coriolis/centripetal coefficient (eq. 11)", "Table 3 (printed kg)"),
    // ---- Table 3: HROV heave hydrodynamics ----
    (z_wdot, "Z_wdot", "Z_wdot", "kg", -149.9, "HROV heave added mass", "Table 3"),
    (z_w, "Z_w", "Z_w", "kg/s", -233.7, "HROV linear heave damping", "Table 3 (printed kg/m, read kg/s)"),
    (z_ww, "Z_ww", "Z_ww", "kg/m", -533.4, "HROV quadratic heave damping", "Table 3"),
    (z_uw, "Z_uw", "Z_uw", "kg/m", -22.05, "HROV surge-heave coupling coefficient (eq. 23, C3)", "Table 3 (printed kg)"),
    // ---- Table 3: soil (eqs. 13-22) ----
    (e1, "E1", "E_1", "1", 0.95, "empirical coefficient of the lateral friction coefficient (eq. 13)", "Table 3"),
    (e2, "E2", "E_2", "1", -0.1, "empirical coefficient (eq. 13)", "Table 3"),
    (e3, "E3", "E_3", "1", -0.1, "empirical coefficient (eq. 13), multiplies the turning radius in m", "Table 3"),
    (c_i, "C_I", "C_I", "kPa", 420.0, "terrain cone index (eq. 13, used as the printed number)", "Table 3"),
    (c, "c", "c", "kPa", 5.4, "apparent cohesion of the sediment (eqs. 20, 21)", "Table 3"),
    (phi_soil, "Phi", "Phi", "rad", 6.2 * DEG, "angle of internal shearing resistance (6.2 deg)", "Table 3 (6.2 deg)"),
    (n_gamma, "N_gamma", "N_gamma", "1", 0.1, "bearing capacity factor of eq. 22", "Table 3 (third 'N_r' cell, NOTES)"),
    (n_c, "N_c", "N_c", "1", 6.36, "bearing capacity factor of eq. 22", "Table 3"),
    (r_s, "r_s", "r_s", "N/m3", 12200.0, "unit weight of the sediment (eq. 21; 12.2 kN/m3)", "Table 3 (12.2 kN/m3)"),
    // ---- chosen: HROV mass and inertia ----
    (m3, "m3", "m_3", "kg", 48.85, "mass of the HROV", "our reading: missing in the paper; m3 = m2 (identical ROVs, NOTES)"),
    (i3, "I3", "I_3", "kg.m2", 11.6, "yaw inertia of the HROV", "our reading: missing in the paper; I3 = I2 (identical ROVs, NOTES)"),
    (h, "h", "h", "m", 0.5, "height of the MRT (joint of the two-force member above the sediment surface at zero sinkage)", "our choice: missing in the paper; only offsets z (z_r = L1 + h - dz_r)"),
    // ---- chosen: HROV hydrodynamics = TROV's ----
    (hx_udot, "hrov.X_udot", "X'_udot", "kg", -3.9, "HROV surge added mass", CHOSEN_HROV_HYDRO),
    (hy_vdot, "hrov.Y_vdot", "Y'_vdot", "kg", -149.9, "HROV sway added mass", CHOSEN_HROV_HYDRO),
    (hn_rdot, "hrov.N_rdot", "N'_rdot", "kg.m2", -53.87, "HROV yaw added inertia", CHOSEN_HROV_HYDRO),
    (hx_u, "hrov.X_u", "X'_u", "kg/s", -4.1, "HROV linear surge damping", CHOSEN_HROV_HYDRO),
    (hy_v, "hrov.Y_v", "Y'_v", "kg/s", -285.7, "HROV linear sway damping", CHOSEN_HROV_HYDRO),
    (hn_r, "hrov.N_r", "N'_r", "kg.m2/s", -547.0, "HROV linear yaw damping", CHOSEN_HROV_HYDRO),
    (hx_uu, "hrov.X_uu", "X'_uu", "kg/m", -8.2, "HROV quadratic surge damping", CHOSEN_HROV_HYDRO),
    (hy_vv, "hrov.Y_vv", "Y'_vv", "kg/m", -553.4, "HROV quadratic sway damping", CHOSEN_HROV_HYDRO),
    (hn_rr, "hrov.N_rr", "N'_rr", "kg.m2", -1037.0, "HROV quadratic yaw damping", CHOSEN_HROV_HYDRO),
    (hx_vr, "hrov.X_vr", "X'_vr", "kg", -149.9, "HROV Coriolis coefficient (C3)", CHOSEN_HROV_HYDRO),
    (hx_rr, "hrov.X_rr", "X'_rr", "kg.m", -13.18, "HROV Coriolis coefficient (C3)", CHOSEN_HROV_HYDRO),
    (hy_uv, "hrov.Y_uv", "Y'_uv", "kg/m", -120.8, "HROV Coriolis coefficient (C3)", CHOSEN_HROV_HYDRO),
    (hy_ur, "hrov.Y_ur", "Y'_ur", "kg", -120.8, "HROV Coriolis coefficient (C3)", CHOSEN_HROV_HYDRO),
    (hn_uv, "hrov.N_uv", "N'_uv", "kg", -163.9, "HROV Coriolis coefficient (C3)", CHOSEN_HROV_HYDRO),
    (hn_ur, "hrov.N_ur", "N'_ur", "kg.m", -13.6, "HROV Coriolis coefficient (C3)", CHOSEN_HROV_HYDRO),
    // ---- chosen: soil scaling ----
    (soil_force_scale, "soil.force_scale", "-", "1", 1e-3, "scale on the bulldozing resistance F_Rb of eq. 21 (full-scale sediment constants onto the scale model)", "our reading: with SI units eq. 21 gives ~1.9 kN at dz = 0.04 m, 60x the TROV thrust limit; 1e-3 reads the printed numbers in N (NOTES)"),
    (soil_closure, "soil.closure", "-", "1", 1.0, "vertical soil closure (MODEL.md 3.3): 0 elastic, the quasi-static pressure-sinkage law p(dz) of eqs. 17-20 (support b l p(dz), a 3.9 kN/m spring on the heave); 1 plastic, the sediment under the sliding MRT yields: support b l p(dz_0) at the settled sinkage, hardening only with the overburden, soil.force_scale b l r_s N_q (58 N/m)", "our reading (issue 10): with the elastic law the sediment holds the sinkage by itself (0.3 mm under the heave disturbances with FZ frozen), the paper's MPC sinkage max 0.08 m is unreachable; a towed MRT slides (Sec. 2, assumption 3), so the sediment under it is at shear failure (eq. 20's tau mobilized) and has no elastic reserve"),
    (soil_settled_sinkage, "soil.settled_sinkage", "dz_0", "m", 0.04, "plastic closure: the sinkage at which the MRT has settled in the sediment at the start; the support there is the pressure-sinkage law's b l p(dz_0)", "eq. 77 (dz_r = 0.04 m): the scenario starts settled at its reference sinkage"),
    (trov_yaw_damping_rate, "trov.yaw_damping_rate", "-", "1", 0.0, "rate the TROV's yaw damping N_r, N_rr acts on: 0 delta' = omega2 (eqs. 4, 10 as printed), 1 the TROV's yaw rate relative to the water psi1' + delta'", "the paper (eqs. 4, 10); 1 is the physical reading (MODEL.md 3.10): at the path's peak curvature it adds 6.8 N m against a TN2 margin of 8.4 N m"),
    (soil_compaction_scale, "soil.compaction_scale", "-", "1", 1.0, "scale on the compaction resistance F_Rc (eq. 17 read as b * integral of p)", "our choice: the pressure-sinkage law is already the scale model's own (p from W/(b l)), ~1.7 N at dz = 0.04 m"),
    // ---- chosen: regularization of sg() and the integrator ----
    (eps_w1, "reg.eps_w1", "eps_omega", "rad/s", 5e-3, "regularization of sg(omega1) in eq. 15: sg(x) ~ tanh(x/eps)", "our choice: well below the path's peak MRT yaw rate 0.0125 rad/s, so M_o2 acts nearly as Coulomb friction, yet stable with 5 ms Euler substeps"),
    (eps_u1, "reg.eps_u1", "eps_u", "m/s", 1e-2, "regularization of the direction of the longitudinal soil resistance F_R: F_R * tanh(u1/eps)", "our choice: F_R opposes the MRT's motion (the paper writes -F_R for forward motion); 1 % of the reference speed"),
    (t_period, "T", "T", "s", 0.05, "sampling period of the paper's discrete model (disturbance grid, f outputs)", "Sec. 4 (T = 0.05 s)"),
    (substep, "substep", "-", "s", 5e-3, "internal integration step (Euler substeps of the discrete model, RK4 step of the continuous one)", "our choice: NOTES, explicit Euler at T = 0.05 s is unstable with the stiff sg() regularization; 5 ms works"),
    (max_link_angle, "max_link_angle", "-", "rad", 1.3, "the plant stops with an error when |phi| or |theta| of the two-force member exceeds this", "our choice: eqs. 24-26 are singular at 90 deg"),
    // ---- Section 4: disturbances and uncertainty ----
    (mismatch, "mismatch", "g~/g", "1", 0.1, "parametric uncertainty g~ = mismatch * g on the hydrodynamics and soil (not on the link force)", "Sec. 4 (g~2 = 0.1 g2, g~3 = 0.1 g3); NOTES for the link force"),
    (current_scale, "current_scale", "-", "1", 1.0, "factor on the ocean current disturbance h_e of eq. 76 (cases Ocd, OcdRan, OcdRanGs)", "our choice: 1 = the paper's eq. 76"),
    (noise_bound, "noise_bound", "-", "m/s2", 0.05, "process noise bound: w in T*[-b, b] on the surge, sway and yaw rows (rad/s2 on yaw)", "Sec. 4 (T*[-0.05, 0.05])"),
    (noise_bound_heave, "noise_bound_heave", "-", "m/s2", 0.01, "process noise bound on the HROV's heave row: w3 in T*[-b, b]", "Sec. 4 (T*[-0.01, 0.01])"),
    (gauss_mean, "gauss_mean", "-", "1", 0.2, "OcdRanGs: mean of the Gaussian noise as a fraction of each row's bound", "our choice: the paper says 'non-zero mean', gives no value"),
    (gauss_sigma, "gauss_sigma", "-", "1", 0.577_350_269_189_625_8, "OcdRanGs: standard deviation as a fraction of each row's bound; samples are clipped to the bound", "our choice: 1/sqrt(3), the standard deviation of the uniform noise of OcdRan, so the two noise cases carry the same power and differ in distribution and mean; clipping keeps the noise bounded as the paper requires"),
    // ---- initial state (default: on the reference of eq. 77 at t = 0) ----
    (init_x1, "init.x1", "x_1(0)", "m", 0.0, "initial MRT x", "eq. 77 at t = 0"),
    (init_y1, "init.y1", "y_1(0)", "m", 0.0, "initial MRT y", "eq. 77 at t = 0"),
    (init_psi1, "init.psi1", "psi_1(0)", "rad", 0.24497866312686414, "initial MRT heading (atan 0.25)", "eq. 77 at t = 0"),
    (init_u1, "init.u1", "u_1(0)", "m/s", 1.0307764064044151, "initial MRT surge speed (TROV at delta = 0 has the same)", "our reading: |d(x_r, y_r)/dt| at t = 0 = sqrt(1 + 0.25^2) (NOTES), not u_r = 1"),
    (init_delta, "init.delta", "delta(0)", "rad", 0.0, "initial frame angle", "eq. 77: psi_r' = 0 at t = 0"),
    (init_sinkage, "init.sinkage", "dz(0)", "m", 0.04, "initial MRT sinkage (the HROV starts above the MRT at the tension that holds it)", "eq. 77 (dz_r = 0.04 m)"),
}

impl PlantParams {
    /// Refuse physically meaningless parameters (with a message naming the parameter).
    pub fn validate(&self) -> Result<(), String> {
        for p in PLANT_PARAMS {
            let v = self.get(p.name).unwrap_or(f64::NAN);
            if !v.is_finite() {
                return Err(format!("parameter {} = {v} is not finite", p.name));
            }
        }
        let positive = [
            ("L2", self.l2), ("l", self.l), ("b", self.b), ("m1", self.m1), ("m2", self.m2),
            ("I1", self.i1), ("I2", self.i2), ("L1", self.l1), ("W", self.w_mrt), ("m3", self.m3),
            ("I3", self.i3), ("h", self.h), ("C_I", self.c_i), ("T", self.t_period),
            ("substep", self.substep), ("reg.eps_w1", self.eps_w1), ("reg.eps_u1", self.eps_u1),
            ("max_link_angle", self.max_link_angle), ("Phi", self.phi_soil),
        ];
        for (n, v) in positive {
            if v <= 0.0 {
                return Err(format!("parameter {n} = {v} must be > 0"));
            }
        }
        let non_negative = [
            ("m_delta", self.m_delta), ("c", self.c), ("N_gamma", self.n_gamma), ("N_c", self.n_c),
            ("r_s", self.r_s), ("soil.force_scale", self.soil_force_scale),
            ("soil.compaction_scale", self.soil_compaction_scale),
            ("current_scale", self.current_scale), ("noise_bound", self.noise_bound),
            ("noise_bound_heave", self.noise_bound_heave), ("gauss_sigma", self.gauss_sigma),
            ("init.sinkage", self.init_sinkage), ("init.u1", self.init_u1),
        ];
        for (n, v) in non_negative {
            if v < 0.0 {
                return Err(format!("parameter {n} = {v} must be >= 0"));
            }
        }
        for (n, v) in [("soil.closure", self.soil_closure), ("trov.yaw_damping_rate", self.trov_yaw_damping_rate)] {
            if v != 0.0 && v != 1.0 {
                return Err(format!("parameter {n} = {v} must be 0 or 1"));
            }
        }
        if self.soil_settled_sinkage <= 0.0 {
            return Err(format!("parameter soil.settled_sinkage = {} must be > 0 (the MRT settled in the sediment)", self.soil_settled_sinkage));
        }
        if self.phi_soil >= std::f64::consts::FRAC_PI_2 {
            return Err(format!("parameter Phi = {} rad must be below pi/2", self.phi_soil));
        }
        if self.max_link_angle >= std::f64::consts::FRAC_PI_2 {
            return Err(format!("parameter max_link_angle = {} must be below pi/2", self.max_link_angle));
        }
        if self.substep > self.t_period {
            return Err(format!("parameter substep = {} must not exceed T = {}", self.substep, self.t_period));
        }
        if self.mismatch <= -1.0 {
            return Err(format!("parameter mismatch = {} must be > -1 (g + g~ = (1 + mismatch) g)", self.mismatch));
        }
        if self.gauss_mean.abs() > 1.0 {
            return Err(format!("parameter gauss_mean = {} must lie in [-1, 1] (fraction of the bound)", self.gauss_mean));
        }
        if self.init_delta.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(format!("parameter init.delta = {} must be below pi/2 in magnitude", self.init_delta));
        }
        // total masses seen by the integrator must be positive (added mass coefficients are negative)
        let masses = [
            ("m1 + m2 + m_delta - X_udot", self.m1 + self.m2 + self.m_delta - self.x_udot),
            ("m1 + m2 - Y_vdot", self.m1 + self.m2 - self.y_vdot),
            ("I2 - N_rdot", self.i2 - self.n_rdot),
            ("m3 - hrov.X_udot", self.m3 - self.hx_udot),
            ("m3 - hrov.Y_vdot", self.m3 - self.hy_vdot),
            ("I3 - hrov.N_rdot", self.i3 - self.hn_rdot),
            ("m3 - Z_wdot", self.m3 - self.z_wdot),
        ];
        for (n, v) in masses {
            if v <= 0.0 {
                return Err(format!("total inertia {n} = {v} must be > 0"));
            }
        }
        Ok(())
    }
}

/// The row of a parameter in MODEL.md's parameter table (a test keeps the document in step).
pub fn markdown_row(p: &Param) -> String {
    format!("| `{}` | {} | {} | {} | {} | {} |", p.name, p.symbol, p.unit, p.default, p.description, p.source)
}

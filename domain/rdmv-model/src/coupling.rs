//! The coupling between the plant FMU and the controller FMUs, written once: what the
//! controllers measure (22 of the plant's outputs, [`Measured`]) and what they command (the
//! plant's 7 inputs, [`CONTROL_INPUTS`]). Both sides' variable tables and the runner read the
//! names from here.

use crate::outputs::Outputs;
use serde::{Deserialize, Serialize};

macro_rules! define_measured {
    ($( ($field:ident, $name:literal) ),* $(,)?) => {
        /// The plant outputs in the order of [`MEASURED_NAMES`].
        #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
        pub struct Measured { $( pub $field: f64, )* }

        /// FMI names of the measured values (= the plant's outputs), in field order.
        pub const MEASURED_NAMES: [&str; 22] = [ $( $name, )* ];

        impl Measured {
            pub fn to_array(&self) -> [f64; 22] {
                [ $( self.$field, )* ]
            }

            pub fn from_array(a: &[f64; 22]) -> Self {
                let [ $( $field, )* ] = *a;
                Self { $( $field, )* }
            }
        }

        impl Outputs {
            /// The coupling signals `m` in the outputs of the same name, every other output 0
            /// (the plant's outputs fill those in).
            pub fn from_measured(m: &Measured) -> Self {
                Outputs { $( $field: m.$field, )* ..Outputs::default() }
            }
        }
    };
}

// the measured values: the field of [`Measured`] and of [`Outputs`], and the plant output's FMI name
define_measured! {
    (mrt_x, "mrt.x"),
    (mrt_y, "mrt.y"),
    (mrt_psi, "mrt.psi"),
    (mrt_u, "mrt.u"),
    (mrt_v, "mrt.v"),
    (mrt_r, "mrt.r"),
    (mrt_sinkage, "mrt.sinkage"),
    (trov_u, "trov.u"),
    (trov_v, "trov.v"),
    (trov_r, "trov.r"),
    (trov_delta, "trov.delta"),
    (hrov_x, "hrov.x"),
    (hrov_y, "hrov.y"),
    (hrov_z, "hrov.z"),
    (hrov_psi, "hrov.psi"),
    (hrov_u, "hrov.u"),
    (hrov_v, "hrov.v"),
    (hrov_w, "hrov.w"),
    (hrov_r, "hrov.r"),
    (link_phi, "link.phi"),
    (link_theta, "link.theta"),
    (link_tension, "link.tension"),
}

impl Measured {
    /// Read by FMI name.
    pub fn from_fn(get: impl Fn(&str) -> f64) -> Self {
        let a: [f64; 22] = core::array::from_fn(|i| get(MEASURED_NAMES[i]));
        Self::from_array(&a)
    }

    /// Err with the first non-finite value's name.
    pub fn check_finite(&self) -> Result<(), String> {
        for (n, v) in MEASURED_NAMES.iter().zip(self.to_array()) {
            if !v.is_finite() {
                return Err(format!("measured {n} is not finite ({v})"));
            }
        }
        Ok(())
    }

    /// TROV state X2 = (u2, v2, w2, delta) (eq. 27).
    pub fn x2(&self) -> [f64; 4] {
        [self.trov_u, self.trov_v, self.trov_r, self.trov_delta]
    }

    /// HROV state X3 = (u3, v3, w3, w, z) (eq. 27).
    pub fn x3(&self) -> [f64; 5] {
        [self.hrov_u, self.hrov_v, self.hrov_r, self.hrov_w, self.hrov_z]
    }
}

/// The plant's inputs, the controllers' outputs: FMI name, SI unit, description (U2 then U3 of
/// eq. 27), in the order of (tau2, tau3).
pub const CONTROL_INPUTS: [(&str, &str, &str); 7] = [
    ("tau2.FX", "N", "TROV surge thrust F_X2 (U2, eq. 27)"),
    ("tau2.FY", "N", "TROV sway thrust F_Y2 (U2, eq. 27)"),
    ("tau2.TN", "N.m", "TROV yaw moment T_N2 (U2, eq. 27)"),
    ("tau3.FX", "N", "HROV surge thrust F_X3 (U3, eq. 27)"),
    ("tau3.FY", "N", "HROV sway thrust F_Y3 (U3, eq. 27)"),
    ("tau3.FZ", "N", "HROV heave thrust F_Z, upward (U3, eq. 27)"),
    ("tau3.TN", "N.m", "HROV yaw moment T_N3 (U3, eq. 27)"),
];

/// The single ROV of Section 4.1 (Table 2): its state, which its plant FMU outputs and its
/// controller FMU measures.
pub mod single_rov {
    /// Indices of the single ROV's state.
    pub const U: usize = 0;
    pub const V: usize = 1;
    pub const R: usize = 2;
    pub const W: usize = 3;
    pub const Z: usize = 4;
    pub const PSI: usize = 5;

    /// The single ROV's state names (the FMU's outputs), units and descriptions, in state order.
    pub const STATE_VARS: [(&str, &str, &str); 6] = [
        ("rov.u", "m/s", "surge speed u (eq. 29, HROV without the link)"),
        ("rov.v", "m/s", "sway speed v (eq. 29)"),
        ("rov.r", "rad/s", "yaw rate r (eq. 29)"),
        ("rov.w", "m/s", "heave speed w, upward (eq. 29)"),
        ("rov.z", "m", "depth coordinate z, upward (eq. 29: z' = w)"),
        ("rov.psi", "rad", "heading psi (psi' = r)"),
    ];

    /// The single ROV's control inputs (the plant's inputs, the controller's outputs; eq. 27's
    /// U3 of the HROV): name, unit, description.
    pub const CONTROL_INPUTS: [(&str, &str, &str); 4] = [
        ("tau.FX", "N", "surge thrust F_X (eq. 27's U3)"),
        ("tau.FY", "N", "sway thrust F_Y"),
        ("tau.FZ", "N", "heave thrust F_Z, upward"),
        ("tau.TN", "N.m", "yaw moment T_N"),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_measured_signal_is_a_plant_output() {
        for n in MEASURED_NAMES {
            assert!(crate::OUTPUTS.iter().any(|o| o.name == n), "{n} is not a plant output");
        }
    }
}

//! Plant + controller through the C ABI ([`ClosedLoop`]), and the names that couple them.

use crate::load::Instance;
use crate::v2::Inst;
use crate::{Kind, St, OK, WARNING};
use model_description::BaseType;

/// The closed loop plant + controller through the C ABI, Gauss-Seidel as the project's master:
/// the controller steps with the plant's outputs at t, then the plant with its new inputs.
pub struct Loop {
    pub plant: Inst,
    pub ctrl: Inst,
    pub t: f64,
    pub h: f64,
    meas_plant: Vec<u32>,
    meas_ctrl: Vec<u32>,
    tau_ctrl: Vec<u32>,
    tau_plant: Vec<u32>,
    buf: Vec<f64>,
}

/// The closed loop plant + controller through either ABI, FMI 2.0 ([`Loop`]) or FMI 3.0
/// ([`v3::Loop3`]).
pub trait ClosedLoop: Sized {
    /// The plant (its noise seeded with `plant_seed`) and the controller `ctrl`, instantiated.
    fn new(ctrl: Kind, plant_seed: i32, logging_on: bool) -> Self;
    /// Both initialized at `t0`.
    fn init(&mut self, t0: f64);
    /// One communication step; the worst status of the two.
    fn step(&mut self) -> St;
    /// Every Real (Float64) of both instances in the FMI 2.0 table's order (plant first), the
    /// wall-clock diagnostics left out if asked.
    fn snapshot(&self, skip_wall_clock: bool) -> Vec<f64>;

    /// `steps` communication steps, each accepted; after each, the bits of the snapshot without
    /// the wall-clock diagnostics.
    fn run_bits(&mut self, steps: usize) -> Vec<Vec<u64>> {
        (0..steps)
            .map(|_| {
                assert!(self.step() <= WARNING);
                self.snapshot(true).iter().map(|x| x.to_bits()).collect()
            })
            .collect()
    }

    /// [`ClosedLoop::run_bits`] of a new loop (logging off) from t = 0.
    fn trajectory_bits(ctrl: Kind, plant_seed: i32, steps: usize) -> Vec<Vec<u64>> {
        let mut l = Self::new(ctrl, plant_seed, false);
        l.init(0.0);
        l.run_bits(steps)
    }
}

impl ClosedLoop for Loop {
    fn new(ctrl: Kind, plant_seed: i32, logging_on: bool) -> Loop {
        let plant = Inst::new(Kind::Plant, "plant", logging_on).expect("plant instantiates");
        let c = Inst::new(ctrl, "ctrl", logging_on).expect("controller instantiates");
        assert_eq!(plant.set_integers(&[Kind::Plant.vr("seed")], &[plant_seed]), OK);
        let names = rdmv_names();
        let meas_plant = names.measured.iter().map(|n| Kind::Plant.vr(n)).collect();
        let meas_ctrl = names.measured.iter().map(|n| ctrl.vr(n)).collect();
        let tau_ctrl = names.tau.iter().map(|n| ctrl.vr(n)).collect();
        let tau_plant = names.tau.iter().map(|n| Kind::Plant.vr(n)).collect();
        Loop { plant, ctrl: c, t: 0.0, h: 0.05, meas_plant, meas_ctrl, tau_ctrl, tau_plant, buf: Vec::new() }
    }

    fn init(&mut self, t0: f64) {
        assert_eq!(self.plant.init(t0), OK);
        assert_eq!(self.ctrl.init(t0), OK);
        self.t = t0;
    }

    fn step(&mut self) -> St {
        let (s, m) = self.plant.get_reals(&self.meas_plant);
        assert_eq!(s, OK);
        assert_eq!(self.ctrl.set_reals(&self.meas_ctrl, &m), OK);
        let sc = self.ctrl.step(self.t, self.h);
        if sc > WARNING {
            return sc;
        }
        let (s, tau) = self.ctrl.get_reals(&self.tau_ctrl);
        assert_eq!(s, OK);
        assert_eq!(self.plant.set_reals(&self.tau_plant, &tau), OK);
        self.buf = tau;
        let sp = self.plant.step(self.t, self.h);
        if sp <= WARNING {
            self.t += self.h;
        }
        sc.max(sp)
    }

    /// In VR order.
    fn snapshot(&self, skip_wall_clock: bool) -> Vec<f64> {
        let mut out = self.plant.get_reals(&Kind::Plant.vrs_of(BaseType::Real)).1;
        let ck = self.ctrl.kind;
        let vrs: Vec<u32> = ck
            .description()
            .variables
            .iter()
            .filter(|v| v.base_type() == BaseType::Real && !(skip_wall_clock && is_wall_clock(&v.name)))
            .map(|v| v.value_reference)
            .collect();
        out.extend(self.ctrl.get_reals(&vrs).1);
        out
    }
}

/// Diagnostics that measure wall-clock time (solve times): not part of the trajectory.
pub fn is_wall_clock(name: &str) -> bool {
    name.starts_with("solve.") && name.ends_with(".time")
}

/// The coupling names: the plant outputs the controller measures, the inputs it computes.
pub struct Names {
    pub measured: Vec<String>,
    pub tau: Vec<String>,
}

pub fn rdmv_names() -> Names {
    let ctrl = Kind::Lmpc.description();
    let plant = Kind::Plant.description();
    use model_description::Causality;
    let measured = ctrl.variables.iter().filter(|v| v.causality == Causality::Input).map(|v| v.name.clone()).collect();
    let tau = plant.variables.iter().filter(|v| v.causality == Causality::Input).map(|v| v.name.clone()).collect();
    Names { measured, tau }
}

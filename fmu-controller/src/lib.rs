//! Glue of the controller FMUs: `rdmv_control::Controller` behind the shared FMI layer.
//!
//! One generic model, [`ControllerFmu`], serves both FMUs; each cdylib crate names its
//! variant and description with [`export_controller!`]. Timing: the controller samples at
//! `t0 + k*T_n`. A `fmi2DoStep(t, h)` whose communication point `t` reaches the next sample
//! instant computes a new input from the inputs set at `t` (the plant's outputs at `t`) and
//! holds it until the next sample. On the grid the controller's clock is the exact instant
//! `t0 + k*T_n` (not the accumulated communication point). Communication points off the grid
//! take each sample at the first point at or after its instant (late, warned once); a step
//! longer than `T_n` skips the instants it cannot see (warned once).
pub mod description;

use description as table;
use fmi2::{Log, Model, Severity, StepOutcome, Values};
use rdmv_model::CONTROL_INPUTS as INPUTS;
use model_description::ModelDescription;
use rdmv_control::{ControlParams, Controller, Measured, Output, Variant, CONTROL_PARAMS, MEASURED_NAMES};
use rdmv_model::{PlantParams, PLANT_PARAMS};
use std::marker::PhantomData;
use std::sync::OnceLock;

/// Category of the glue's warnings: a status category, so that importers see them with
/// `loggingOn = false` too (a model category such as `logSolver` starts off then).
const WARN: &str = fmi2::logging::LOG_STATUS_WARNING;

/// What distinguishes the two controller FMUs.
pub trait Spec: Clone + Send + 'static {
    const VARIANT: Variant;
    fn description() -> &'static ModelDescription;
}

/// Defines a [`Spec`] type for a variant and its description (no symbols exported: tests
/// that link several FMUs into one binary use this).
#[macro_export]
macro_rules! controller_spec {
    ($name:ident, $variant:expr, $description:path) => {
        /// The controller variant of this FMU.
        #[derive(Debug, Clone, Copy)]
        pub struct $name;
        impl $crate::Spec for $name {
            const VARIANT: ::rdmv_control::Variant = $variant;
            fn description() -> &'static ::model_description::ModelDescription {
                static MD: ::std::sync::OnceLock<::model_description::ModelDescription> = ::std::sync::OnceLock::new();
                MD.get_or_init($description)
            }
        }
    };
}

/// Defines the variant's [`Spec`] and exports the FMI functions of its cdylib (once per cdylib).
#[macro_export]
macro_rules! export_controller {
    ($name:ident, $variant:expr, $description:path) => {
        $crate::controller_spec!($name, $variant, $description);
        /// This FMU's model.
        pub type Fmu = $crate::ControllerFmu<$name>;
        ::fmi2::export_fmi2!(Fmu);
    };
}

/// Value references, resolved once by name. The two tables share them (a table test checks).
struct Vrs {
    measured: [usize; 22],
    tau: [usize; 7],
    diag: Vec<usize>,
    int_diag: Vec<usize>,
}

fn vrs() -> &'static Vrs {
    static V: OnceLock<Vrs> = OnceLock::new();
    V.get_or_init(|| {
        let md = table::build(Variant::Lmpc);
        let vr = |n: &str| md.vr(n) as usize;
        Vrs {
            measured: MEASURED_NAMES.map(vr),
            tau: INPUTS.map(|(n, _, _)| vr(n)),
            diag: table::DIAGNOSTICS.iter().map(|(n, _, _)| vr(n)).collect(),
            int_diag: table::INT_DIAGNOSTICS.iter().map(|(n, _)| vr(n)).collect(),
        }
    })
}

/// The controller FMU's model.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
#[serde(bound = "")]
pub struct ControllerFmu<S: Spec> {
    ctrl: Option<Controller>,
    /// Start time of the experiment (sample k is at t0 + k*T_n).
    t0: f64,
    /// Index of the next sample.
    k_next: u64,
    samples: i32,
    skip_warned: bool,
    /// Whether a sample taken after its instant (communication points off the grid) was warned.
    late_warned: bool,
    #[serde(skip)]
    _spec: PhantomData<S>,
}

/// Controller and model parameters from the FMU's parameter values (by table name).
fn build<S: Spec>(values: &Values) -> Result<Controller, String> {
    let md = S::description();
    let get = |n: &str| values.number_of(md, n).expect("a parameter of the table");
    debug_assert!(CONTROL_PARAMS.iter().all(|p| md.variable(p.name).is_some()));
    let params = ControlParams::try_from_fn(get)?;
    let mut plant = PlantParams::from_fn(|n| get(&format!("model.{n}")));
    plant.integrator = rdmv_model::Integrator::Discrete;
    debug_assert!(PLANT_PARAMS.iter().all(|p| md.variable(&format!("model.{}", p.name)).is_some()));
    Controller::new(S::VARIANT, params, plant)
}

fn write_reference(ctrl: &Controller, t: f64, values: &mut Values) {
    let r = ctrl.reference().at(t);
    let d = &vrs().diag;
    for (i, x) in [r.x, r.y, r.psi, r.sinkage, ctrl.z_ref()].into_iter().enumerate() {
        values.real[d[i]] = x;
    }
}

fn write_output(out: &Output, z_ref: f64, samples: i32, values: &mut Values) {
    let v = vrs();
    for (vr, x) in v.tau.iter().zip(out.tau2.iter().chain(&out.tau3)) {
        values.real[*vr] = *x;
    }
    let reals = [out.ref_x, out.ref_y, out.ref_psi, out.ref_sinkage, z_ref]
        .into_iter()
        .chain(out.nu1_bar)
        .chain(out.nu2_bar)
        .chain(out.nu3_bar)
        .chain(out.f_hat2)
        .chain(out.f_hat3)
        .chain(out.f_tilde2)
        .chain(out.f_tilde3)
        .chain(out.solve_time)
        .chain(out.saturation)
        .collect::<Vec<f64>>();
    debug_assert_eq!(reals.len(), v.diag.len(), "one value per Real diagnostic of the table");
    for (vr, x) in v.diag.iter().zip(reals) {
        values.real[*vr] = x;
    }
    let ints = out
        .status
        .into_iter()
        .chain(out.ki_window.map(|n| n.min(i32::MAX as usize) as i32))
        .chain([out.fallbacks.min(i32::MAX as u64) as i32, samples])
        .collect::<Vec<i32>>();
    debug_assert_eq!(ints.len(), v.int_diag.len(), "one value per Integer diagnostic of the table");
    for (vr, x) in v.int_diag.iter().zip(ints) {
        values.integer[*vr] = x;
    }
}

impl<S: Spec> Model for ControllerFmu<S> {
    fn description() -> &'static ModelDescription {
        S::description()
    }

    fn new(_values: &Values) -> Self {
        ControllerFmu { ctrl: None, t0: 0.0, k_next: 0, samples: 0, skip_warned: false, late_warned: false, _spec: PhantomData }
    }

    fn calculate(&mut self, values: &mut Values, _log: &mut dyn Log) -> Result<(), String> {
        let ctrl = build::<S>(values)?;
        write_reference(&ctrl, self.t0, values);
        Ok(())
    }

    fn exit_initialization(&mut self, values: &mut Values, start_time: f64, log: &mut dyn Log) -> Result<(), String> {
        let ctrl = build::<S>(values)?;
        write_reference(&ctrl, start_time, values);
        log.log(
            Severity::Ok,
            "logSolver",
            &format!("{:?} controller ready: sample period T_n = {} s, horizons N_l = {}, N_n = {}", S::VARIANT, ctrl.params().t_n, ctrl.params().n_l, ctrl.params().n_n),
        );
        *self = ControllerFmu { ctrl: Some(ctrl), t0: start_time, k_next: 0, samples: 0, skip_warned: false, late_warned: false, _spec: PhantomData };
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, log: &mut dyn Log) -> StepOutcome {
        let Some(ctrl) = self.ctrl.as_mut() else {
            return StepOutcome::Error("controller not initialized".into());
        };
        let ts = ctrl.params().t_n;
        let eps = 1e-9 * ts;
        let sample_time = |k: u64| self.t0 + k as f64 * ts;
        let mut outcome = StepOutcome::Ok;
        if t + eps >= sample_time(self.k_next) {
            let m = Measured::from_array(&vrs().measured.map(|vr| values.real[vr]));
            // the controller's clock is the sample instant t0 + k*T_n when t is on it: a
            // communication point accumulated from smaller steps (15 * 0.01 vs 3 * 0.05) differs
            // from it in the last bits, which would change the reference and the inputs
            let k = ((t - self.t0) / ts).round().max(0.0) as u64;
            let on_grid = (t - sample_time(k)).abs() <= eps;
            let tk = if on_grid { sample_time(k) } else { t };
            if !on_grid && !self.late_warned {
                log.log(
                    Severity::Warning,
                    WARN,
                    &format!(
                        "control sample of t0 + k*T_n = {} s taken late at the communication point t = {t} s: the communication points are not on the sample grid (T_n = {ts} s); samples are taken at the first point at or after their instant (warned once)",
                        sample_time(self.k_next)
                    ),
                );
                self.late_warned = true;
                outcome = StepOutcome::Warning;
            }
            match ctrl.step(tk, &m) {
                Ok(out) => {
                    self.samples = self.samples.saturating_add(1);
                    for w in &out.warnings {
                        log.log(Severity::Warning, WARN, &format!("t = {t}: {w}"));
                        outcome = StepOutcome::Warning;
                    }
                    if log.enabled(Severity::Ok, "logSolver") {
                        log.log(Severity::Ok, "logSolver", &format!("t = {t}: statuses {:?}, solve times {:?} s", out.status, out.solve_time));
                    }
                    write_output(&out, ctrl.z_ref(), self.samples, values);
                }
                Err(e) => return StepOutcome::Error(format!("control sample at t = {t} refused: {e}")),
            }
            self.k_next = (((t - self.t0) / ts + 1e-9).floor().max(0.0) as u64).saturating_add(1);
        }
        // of the sample instants in (t, t + h], the last is taken at t + h (late if it lies before);
        // the others cannot see a measurement of their own: they are skipped
        let t_end = t + h;
        let k_end = ((t_end - self.t0) / ts + 1e-9).floor().max(0.0) as u64;
        if k_end > self.k_next {
            if !self.skip_warned {
                log.log(
                    Severity::Warning,
                    WARN,
                    &format!(
                        "communication step h = {h} s is longer than the sample period T_n = {ts} s: {} control sample(s) skipped in [{}, {t_end}) s; the controller samples at most once per communication step (warned once)",
                        k_end - self.k_next,
                        sample_time(self.k_next)
                    ),
                );
                self.skip_warned = true;
                outcome = StepOutcome::Warning;
            }
            self.k_next = k_end;
        }
        outcome
    }
}

//! Glue of the controller FMUs: `rdmv_control::Controller` behind the shared FMI layer.
//!
//! One generic model, [`ControllerFmu`], serves both FMUs; each shared-library crate names its
//! variant and description with [`export_controller!`]. Timing is the layer's sample-and-hold
//! adapter [`fmi2::Sampled`] (every controller FMU uses it): the controller samples at
//! `t0 + k*T_n` from the inputs set at that communication point (the plant's outputs at `t`)
//! and holds its outputs until the next sample; late and skipped samples are warned once.
pub mod description;

use description as table;
use fmi2::{Log, SampledModel, Severity, StepOutcome, Values};
use model_description::ModelDescription;
use rdmv_control::{ControlParams, Controller, Measured, Output, Variant, CONTROL_PARAMS, MEASURED_NAMES};
use rdmv_model::CONTROL_INPUTS as INPUTS;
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

/// Defines the variant's [`Spec`] and exports the `fmi2*` and `fmi3*` functions of its shared
/// library (once per library; the library depends on `fmi2` and `fmi3`).
#[macro_export]
macro_rules! export_controller {
    ($name:ident, $variant:expr, $description:path) => {
        $crate::controller_spec!($name, $variant, $description);
        /// This FMU's model.
        pub type Fmu = $crate::ControllerFmu<$name>;
        ::fmi2::export_fmi2!(Fmu);
        ::fmi3::export_fmi3!(Fmu);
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
    rdmv_description::value_references(
        &V,
        || table::build(Variant::Lmpc),
        |_, vr| Vrs {
            measured: MEASURED_NAMES.map(vr),
            tau: INPUTS.map(|(n, _, _)| vr(n)),
            diag: table::DIAGNOSTICS.iter().map(|(n, _, _)| vr(n)).collect(),
            int_diag: table::INT_DIAGNOSTICS.iter().map(|(n, _)| vr(n)).collect(),
        },
    )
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

fn write_output(out: &Output, samples: i32, values: &mut Values) {
    let v = vrs();
    for (vr, x) in v.tau.iter().zip(out.tau2.iter().chain(&out.tau3)) {
        values.real[*vr] = *x;
    }
    let reals = [out.ref_x, out.ref_y, out.ref_psi, out.ref_sinkage, out.ref_z]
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
        .map(|s| s.code())
        .into_iter()
        .chain(out.ki_window.map(|n| n.min(i32::MAX as usize) as i32))
        .chain([out.fallbacks.min(i32::MAX as u64) as i32, samples])
        .collect::<Vec<i32>>();
    debug_assert_eq!(ints.len(), v.int_diag.len(), "one value per Integer diagnostic of the table");
    for (vr, x) in v.int_diag.iter().zip(ints) {
        values.integer[*vr] = x;
    }
}

/// The sampled controller of a variant: [`rdmv_control::Controller`] once initialized; the
/// adapter [`fmi2::Sampled`] owns the clock, the hold and the timing warnings.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
#[serde(bound = "")]
pub struct RdmvController<S: Spec> {
    ctrl: Controller,
    #[serde(skip)]
    _spec: PhantomData<S>,
}

/// The controller FMU's model: the variant's controller behind the sample-and-hold adapter.
pub type ControllerFmu<S> = fmi2::Sampled<RdmvController<S>>;

impl<S: Spec> SampledModel for RdmvController<S> {
    fn description() -> &'static ModelDescription {
        S::description()
    }

    fn preview(values: &mut Values, start_time: f64, _log: &mut dyn Log) -> Result<(), String> {
        let ctrl = build::<S>(values)?;
        write_reference(&ctrl, start_time, values);
        Ok(())
    }

    fn start(values: &mut Values, start_time: f64, log: &mut dyn Log) -> Result<Self, String> {
        let ctrl = build::<S>(values)?;
        write_reference(&ctrl, start_time, values);
        log.log(
            Severity::Ok,
            "logSolver",
            &format!(
                "{:?} controller ready: sample period T_n = {} s, horizons N_l = {}, N_n = {}",
                S::VARIANT,
                ctrl.params().t_n,
                ctrl.params().n_l,
                ctrl.params().n_n
            ),
        );
        Ok(RdmvController { ctrl, _spec: PhantomData })
    }

    fn period(&self) -> f64 {
        self.ctrl.params().t_n
    }

    fn sample(&mut self, tk: f64, t: f64, samples: i32, values: &mut Values, log: &mut dyn Log) -> StepOutcome {
        let ctrl = &mut self.ctrl;
        let m = Measured::from_array(&vrs().measured.map(|vr| values.real[vr]));
        match ctrl.step(tk, &m) {
            Ok(out) => {
                let mut outcome = StepOutcome::Ok;
                for w in &out.warnings {
                    log.log(Severity::Warning, WARN, &format!("t = {t}: {w}"));
                    outcome = StepOutcome::Warning;
                }
                if log.enabled(Severity::Ok, "logSolver") {
                    log.log(
                        Severity::Ok,
                        "logSolver",
                        &format!("t = {t}: statuses {:?}, solve times {:?} s", out.status, out.solve_time),
                    );
                }
                write_output(&out, samples, values);
                outcome
            }
            Err(e) => StepOutcome::Error(format!("control sample at t = {t} refused: {e}")),
        }
    }
}

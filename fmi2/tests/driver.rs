//! The layer's paths a well-behaved Dahlquist model does not reach, through
//! [`fmi2::testing::Driver`] and a small misbehaving model: a step with a
//! warning, a model error, a NaN output caught by the layer, a failing
//! `calculate`, a panic in `Model::new` at fmi2Instantiate.
use fmi2::ffi::fmi2Status::*;
use fmi2::testing::Driver;
use fmi2::{Log, Model, Severity, StepOutcome, Values};
use model_description::{Builder, ModelDescription, Variability};
use std::sync::OnceLock;

#[derive(Clone, serde::Serialize, serde::Deserialize)]
struct Odd {
    n: i32,
}

const MODE: u32 = 0; // 0 ok, 1 warning, 2 error, 3 NaN output, 4 calculate fails
const Y: u32 = 1;
const PANIC_NEW: u32 = 2;

impl Model for Odd {
    fn description() -> &'static ModelDescription {
        static MD: OnceLock<ModelDescription> = OnceLock::new();
        MD.get_or_init(|| {
            let mut b = Builder::new("Odd", "odd", "misbehaving test model");
            assert_eq!(b.parameter_integer("mode", 0, "what the step does", Variability::Tunable), MODE);
            assert_eq!(b.output_real("y", "", "output"), Y);
            assert_eq!(b.parameter_boolean("panicInNew", false, "panic in Model::new", Variability::Fixed), PANIC_NEW);
            b.build()
        })
    }
    fn new(values: &Values) -> Self {
        // start values: false; set true only by a test before fmi2Reset
        assert!(!values.boolean[PANIC_NEW as usize], "panicInNew");
        Odd { n: 0 }
    }
    fn calculate(&mut self, values: &mut Values, _log: &mut dyn Log) -> Result<(), String> {
        if values.integer[MODE as usize] == 4 {
            return Err("calculate refuses mode 4".into());
        }
        Ok(())
    }
    fn exit_initialization(&mut self, values: &mut Values, _t0: f64, _log: &mut dyn Log) -> Result<(), String> {
        values.real[Y as usize] = 0.0;
        Ok(())
    }
    fn do_step(&mut self, values: &mut Values, _t: f64, _h: f64, log: &mut dyn Log) -> StepOutcome {
        self.n += 1;
        match values.integer[MODE as usize] {
            1 => {
                log.log(Severity::Warning, "logStatusWarning", "a warning from the model");
                StepOutcome::Warning
            }
            2 => StepOutcome::Error("the model gave up".into()),
            3 => {
                values.real[Y as usize] = f64::NAN;
                StepOutcome::Ok
            }
            _ => {
                values.real[Y as usize] = self.n as f64;
                StepOutcome::Ok
            }
        }
    }
}

#[test]
fn warning_step_returns_warning_and_advances() {
    let d = Driver::<Odd>::new(false).unwrap();
    assert_eq!(d.set_integer(&[MODE], &[1]), fmi2OK);
    d.init(0.0);
    assert_eq!(d.step(0.0, 1.0), fmi2Warning);
    assert!(d.logs().iter().any(|r| r.status == fmi2Warning && r.message == "a warning from the model"));
    assert_eq!(d.set_integer(&[MODE], &[0]), fmi2OK);
    assert_eq!(d.step(1.0, 1.0), fmi2OK, "the time advanced on the warning step");
}

#[test]
fn model_error_is_fmi2_error_with_log() {
    let d = Driver::<Odd>::new(false).unwrap();
    d.init(0.0);
    assert_eq!(d.set_integer(&[MODE], &[2]), fmi2OK);
    assert_eq!(d.step(0.0, 1.0), fmi2Error);
    assert!(d.logged("fmi2DoStep: step from t = 0 by h = 1 failed: the model gave up"));
    assert_eq!(d.step(0.0, 1.0), fmi2Error);
    assert!(d.logged("not allowed in state Error"));
}

#[test]
fn a_nan_output_is_never_passed_on_as_ok() {
    let d = Driver::<Odd>::new(false).unwrap();
    d.init(0.0);
    let y_before = d.get_real(&[Y]).unwrap()[0];
    assert_eq!(d.set_integer(&[MODE], &[3]), fmi2OK);
    assert_eq!(d.step(0.0, 1.0), fmi2Discard);
    assert!(d.logged("non-finite output \"y\""));
    // the master reads the output of the last good point, never the NaN
    let y = d.get_real(&[Y]).unwrap()[0];
    assert!(y.is_finite() && y.to_bits() == y_before.to_bits(), "y = {y}, before {y_before}");
    let mut t = f64::NAN;
    let st = unsafe {
        fmi2::api::get_real_status::<Odd>(d.c, fmi2::ffi::fmi2StatusKind::fmi2LastSuccessfulTime as i32, &mut t)
    };
    assert_eq!((st, t), (fmi2OK, 0.0));
}

#[test]
fn a_failing_calculate_refuses_the_read() {
    let d = Driver::<Odd>::new(false).unwrap();
    assert_eq!(d.setup(0.0), fmi2OK);
    assert_eq!(d.enter(), fmi2OK);
    assert_eq!(d.set_integer(&[MODE], &[4]), fmi2OK);
    assert_eq!(d.get_real(&[Y]), Err(fmi2Error));
    assert!(d.logged("fmi2GetReal: calculate refuses mode 4"));
}

#[test]
fn reset_rebuilds_from_start_values_not_current_ones() {
    let d = Driver::<Odd>::new(false).unwrap();
    assert_eq!(d.set_boolean(&[PANIC_NEW], &[true]), fmi2OK);
    // reset rebuilds from start values (panicInNew = false): fine
    assert_eq!(d.reset(), fmi2OK);
    d.init(0.0);
    assert_eq!(d.step(0.0, 0.5), fmi2OK);
    assert_eq!(d.get_real(&[Y]).unwrap(), [1.0]);
}

#[test]
fn the_driver_sees_well_formed_log_calls() {
    let d = Driver::<Odd>::new(true).unwrap();
    d.init(0.0);
    assert_eq!(d.step(0.0, 0.5), fmi2OK);
    let logs = d.logs();
    assert!(!logs.is_empty());
    assert!(logs.iter().all(|r| r.well_formed && r.name == "test"));
    let s = d.get_state().unwrap();
    let bytes = d.serialize(s).unwrap();
    let s2 = d.deserialize(&bytes).unwrap();
    assert_eq!(d.step(0.5, 0.5), fmi2OK);
    assert_eq!(d.set_state(s2), fmi2OK);
    assert_eq!(d.step(0.5, 0.5), fmi2OK);
    assert_eq!(d.get_real(&[Y]).unwrap(), [2.0]);
    assert_eq!(d.free_state(s), fmi2OK);
    assert_eq!(d.free_state(s2), fmi2OK);
}

/// A model whose constructor always panics.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
struct Broken;

impl Model for Broken {
    fn description() -> &'static ModelDescription {
        Odd::description()
    }
    fn new(_values: &Values) -> Self {
        panic!("Broken::new always panics")
    }
    fn exit_initialization(&mut self, _v: &mut Values, _t0: f64, _log: &mut dyn Log) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _v: &mut Values, _t: f64, _h: f64, _log: &mut dyn Log) -> StepOutcome {
        StepOutcome::Ok
    }
}

#[test]
fn a_panic_at_instantiate_gives_null_with_a_log_line() {
    let logs = Driver::<Broken>::new(false).err().expect("NULL");
    assert!(logs.iter().any(|r| r.status == fmi2Error
        && r.message.contains("fmi2Instantiate: internal error (panic: Broken::new always panics)")));
}

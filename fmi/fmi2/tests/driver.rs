//! The layer's paths a well-behaved Dahlquist model does not reach, through
//! [`fmi2::testing::Driver`] and a small misbehaving model: a step with a
//! warning, a model error, a NaN output caught by the layer, a failing
//! `calculate`, a panic in `Model::new` at fmi2Instantiate, and the two kinds of
//! discard (`Discard`: fmi2Terminated = false; `Terminate`: true) with what the state
//! machine allows after each.
use fmi2::ffi::fmi2Status::*;
use fmi2::testing::{Driver, Misuse};
use fmi2::{Log, Model, Severity, StepOutcome, Values};
use model_description::{Builder, ModelDescription, Variability};
use std::sync::OnceLock;

#[derive(Clone, serde::Serialize, serde::Deserialize)]
struct Odd {
    n: i32,
}

const MODE: u32 = 0; // 0 ok, 1 warning, 2 error, 3 NaN output, 4 calculate fails, 5 discard, 6 terminate
const Y: u32 = 1;
const PANIC_NEW: u32 = 2;
const WARNINGS_AS_STATUS: u32 = 3;

impl Model for Odd {
    fn description() -> &'static ModelDescription {
        static MD: OnceLock<ModelDescription> = OnceLock::new();
        MD.get_or_init(|| {
            let mut b = Builder::new("Odd", "odd", "misbehaving test model");
            assert_eq!(b.parameter_integer("mode", 0, "what the step does", Variability::Tunable), MODE);
            assert_eq!(b.output_real("y", "", "output"), Y);
            assert_eq!(b.parameter_boolean("panicInNew", false, "panic in Model::new", Variability::Fixed), PANIC_NEW);
            assert_eq!(fmi2::policy::declare(&mut b), WARNINGS_AS_STATUS);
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
            5 => {
                self.n -= 1; // state kept
                StepOutcome::Discard("too long a step, take a shorter one".into())
            }
            6 => {
                self.n -= 1; // state kept
                StepOutcome::Terminate("the model left its validity domain".into())
            }
            _ => {
                values.real[Y as usize] = self.n as f64;
                StepOutcome::Ok
            }
        }
    }
}

#[test]
fn a_warning_step_returns_ok_by_default_logs_the_warning_and_advances() {
    let d = Driver::<Odd>::new(false).unwrap();
    assert_eq!(d.set_integer(&[MODE], &[1]), fmi2OK);
    d.init(0.0);
    assert_eq!(d.step(0.0, 1.0), fmi2OK, "fmi.warnings_as_status = false: the step's status is OK");
    // the message is still logged, with the Warning status, with loggingOn = false too
    assert!(d.logs().iter().any(|r| r.status == fmi2Warning
        && r.category == "logStatusWarning"
        && r.message == "a warning from the model"));
    assert_eq!(d.set_integer(&[MODE], &[0]), fmi2OK);
    assert_eq!(d.step(1.0, 1.0), fmi2OK, "the time advanced on the warning step");
}

#[test]
fn warnings_as_status_true_returns_warning_and_advances() {
    let d = Driver::<Odd>::new(false).unwrap();
    assert_eq!(d.set_integer(&[MODE], &[1]), fmi2OK);
    assert_eq!(d.set_boolean(&[WARNINGS_AS_STATUS], &[true]), fmi2OK);
    d.init(0.0);
    assert_eq!(d.step(0.0, 1.0), fmi2Warning);
    assert!(d.logs().iter().any(|r| r.status == fmi2Warning && r.message == "a warning from the model"));
    assert_eq!(d.set_integer(&[MODE], &[0]), fmi2OK);
    assert_eq!(d.step(1.0, 1.0), fmi2OK, "the time advanced on the warning step");
    // a fixed parameter: not switched in step mode
    assert_eq!(d.set_boolean(&[WARNINGS_AS_STATUS], &[false]), fmi2Error);
}

#[test]
fn the_layer_parameter_is_in_the_xml_as_a_fixed_boolean() {
    let xml = Odd::description().to_xml();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let v = doc.descendants().find(|n| n.attribute("name") == Some("fmi.warnings_as_status")).expect("declared");
    assert_eq!((v.attribute("causality"), v.attribute("variability")), (Some("parameter"), Some("fixed")));
    assert_eq!(v.children().find(|c| c.has_tag_name("Boolean")).and_then(|b| b.attribute("start")), Some("false"));
    assert!(v.attribute("description").unwrap().contains("returns fmi2Warning / fmi3Warning"));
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
    // the layer cannot tell whether a shorter step would avoid it: it ends the simulation
    assert_eq!(d.terminated(), Ok(true));
    assert!(d.logged("the simulation cannot continue"));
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

/// An instance that stepped once (y = 1 at t = 0.5) and then had its step from 0.5 by 0.25
/// ended by the model with `mode` (5 discard, 6 terminate).
fn discarded(mode: i32) -> Driver<Odd> {
    let d = Driver::<Odd>::new(false).unwrap();
    d.init(0.0);
    assert_eq!(d.step(0.0, 0.5), fmi2OK);
    assert_eq!(d.set_integer(&[MODE], &[mode]), fmi2OK);
    assert_eq!(d.step(0.5, 0.25), fmi2Discard);
    d
}

#[test]
fn terminate_is_a_discard_with_fmi2_terminated_and_its_reason_logged() {
    let d = discarded(6);
    // logged with loggingOn = false (logStatusDiscard is on whatever loggingOn says)
    let msgs: Vec<_> = d.logs().into_iter().filter(|r| r.status == fmi2Discard).collect();
    assert_eq!(msgs.len(), 1, "{msgs:#?}");
    assert_eq!(msgs[0].category, "logStatusDiscard");
    assert_eq!(
        msgs[0].message,
        "fmi2DoStep: step from t = 0.5 by h = 0.25 discarded and the simulation cannot continue \
         (fmi2Terminated = true, last successful time 0.5): the model left its validity domain"
    );
    assert_eq!(d.terminated(), Ok(true));
    assert_eq!(d.last_successful_time(), Ok(0.5));
    // the values of the last good point
    assert_eq!(d.get_real(&[Y]).unwrap(), [1.0]);
}

#[test]
fn a_plain_discard_keeps_fmi2_terminated_false() {
    let d = discarded(5);
    assert_eq!(d.terminated(), Ok(false));
    assert_eq!(d.last_successful_time(), Ok(0.5));
    assert!(d.logged("fmi2DoStep: step from t = 0.5 by h = 0.25 discarded: too long a step, take a shorter one"));
    assert!(!d.logged("cannot continue"));
    // a master that goes on anyway is told what happened
    assert_eq!(d.set_integer(&[MODE], &[0]), fmi2Error);
    assert!(d.logged("fmi2SetInteger: not allowed in state StepFailed"));
    assert!(d.logged("fmi2Terminated = false: restore an FMU state or reset"));
}

#[test]
fn after_terminate_the_reads_status_fmu_state_terminate_and_free_are_allowed() {
    let d = discarded(6);
    assert_eq!(d.get_real(&[Y]).unwrap(), [1.0]);
    assert_eq!(d.get_integer(&[MODE]).unwrap(), [6]);
    assert_eq!(d.get_boolean(&[PANIC_NEW]).unwrap(), [false]);
    assert_eq!(d.terminated(), Ok(true));
    assert_eq!(d.last_successful_time(), Ok(0.5));
    // the FMU-state functions: a state taken now keeps fmi2Terminated
    let s = d.get_state().unwrap();
    let bytes = d.serialize(s).unwrap();
    let s2 = d.deserialize(&bytes).unwrap();
    assert_eq!(d.set_state(s2), fmi2OK);
    assert_eq!(d.terminated(), Ok(true));
    assert_eq!(d.free_state(s), fmi2OK);
    assert_eq!(d.free_state(s2), fmi2OK);
    // fmi2Terminate, then the reads and status queries still work
    assert_eq!(d.terminate(), fmi2OK);
    assert_eq!(d.get_real(&[Y]).unwrap(), [1.0]);
    assert_eq!(d.terminated(), Ok(true));
    assert_eq!(d.last_successful_time(), Ok(0.5));
    assert_eq!(d.step(0.75, 0.25), fmi2Error);
    assert!(d.logged("fmi2DoStep: not allowed in state Terminated"));
}

#[test]
fn free_instance_is_allowed_right_after_terminate() {
    let d = discarded(6);
    unsafe { fmi2::api::free_instance::<Odd>(d.c) };
    assert!(!d.logged("fmi2FreeInstance: not allowed"), "{:#?}", d.logs());
    std::mem::forget(d); // freed above: the driver's Drop must not free it again
}

#[test]
fn after_terminate_stepping_and_setting_are_refused_with_the_reason_named() {
    for call in ["step", "set", "exit"] {
        let d = discarded(6);
        let st = match call {
            "step" => d.step(0.5, 0.25),
            "set" => d.set_integer(&[MODE], &[0]),
            _ => d.exit(),
        };
        assert_eq!(st, fmi2Error, "{call}");
        let refusal = d.logs().into_iter().find(|r| r.status == fmi2Error).expect("a refusal is logged");
        assert!(refusal.message.contains("not allowed in state StepFailed"), "{call}: {}", refusal.message);
        assert!(
            refusal.message.contains("discarded with fmi2Terminated = true: the simulation cannot continue"),
            "{call}: {}",
            refusal.message
        );
    }
}

#[test]
fn reset_after_terminate_clears_fmi2_terminated_and_runs_again() {
    let d = discarded(6);
    assert_eq!(d.reset(), fmi2OK);
    // mode is back at its start value 0
    d.init(0.0);
    assert_eq!(d.terminated(), Ok(false));
    assert_eq!(d.last_successful_time(), Ok(0.0));
    assert_eq!(d.step(0.0, 0.5), fmi2OK);
    assert_eq!(d.get_real(&[Y]).unwrap(), [1.0]);
    // and after fmi2Terminate too
    let d = discarded(6);
    assert_eq!(d.terminate(), fmi2OK);
    assert_eq!(d.reset(), fmi2OK);
    d.init(0.0);
    assert_eq!(d.terminated(), Ok(false));
}

#[test]
fn restoring_a_state_from_before_the_terminate_goes_on() {
    let d = Driver::<Odd>::new(false).unwrap();
    d.init(0.0);
    assert_eq!(d.step(0.0, 0.5), fmi2OK);
    let before = d.get_state().unwrap();
    assert_eq!(d.set_integer(&[MODE], &[6]), fmi2OK);
    assert_eq!(d.step(0.5, 0.25), fmi2Discard);
    assert_eq!(d.terminated(), Ok(true));
    assert_eq!(d.set_state(before), fmi2OK);
    assert_eq!(d.terminated(), Ok(false));
    assert_eq!(d.get_integer(&[MODE]).unwrap(), [0]);
    assert_eq!(d.step(0.5, 0.25), fmi2OK);
    assert_eq!(d.get_real(&[Y]).unwrap(), [2.0]);
    assert_eq!(d.free_state(before), fmi2OK);
}

/// The FMU-state functions given a state where the standard passes a pointer to one (what the
/// C fmusim 0.0.39 does in `fmi2FreeFMUstate`), a pointer to a state where it passes the
/// state, and pointers that are no state at all: each refused with fmi2Error and a log line
/// naming the mistake, nothing read through the bad pointer; the correct calls still work.
#[test]
fn fmu_state_pointer_confusions_are_refused_with_the_mistake_named() {
    use fmi2::snapshot::*;
    let d = Driver::<Odd>::new(false).unwrap();
    d.init(0.0);
    assert_eq!(d.step(0.0, 1.0), fmi2OK);
    let mut s = d.get_state().unwrap();
    let bytes = d.serialize(s).unwrap();
    let as_pointer = s as *mut fmi2::ffi::fmi2FMUstate; // the state where &state belongs
    let to_state = &mut s as *mut fmi2::ffi::fmi2FMUstate as fmi2::ffi::fmi2FMUstate; // &state where the state belongs
    let itself = "argument FMUstate = ";
    let named =
        "is an FMU state itself, where the standard passes a pointer to one (fmi2FMUstate* FMUstate: call with &state)";
    let not_live = "is not an FMU state of this FMU, or was freed (nothing was read through it; this function takes the state itself, not a pointer to it)";
    let mut size = 0usize;
    let mut buf = vec![0u8; bytes.len()];
    let (size_p, buf_p) = (&mut size as *mut usize, buf.as_mut_ptr());
    let cases: Vec<Misuse<_>> = vec![
        ("fmi2FreeFMUstate", Box::new(|| unsafe { free_fmu_state::<Odd>(d.c, as_pointer) }), named),
        ("fmi2GetFMUstate", Box::new(|| unsafe { get_fmu_state::<Odd>(d.c, as_pointer) }), named),
        (
            "fmi2DeSerializeFMUstate",
            Box::new(|| unsafe {
                deserialize_fmu_state::<Odd>(d.c, bytes.as_ptr() as *const _, bytes.len(), as_pointer)
            }),
            named,
        ),
        ("fmi2SetFMUstate", Box::new(|| unsafe { set_fmu_state::<Odd>(d.c, to_state) }), not_live),
        (
            "fmi2SerializedFMUstateSize",
            Box::new(|| unsafe { serialized_fmu_state_size::<Odd>(d.c, to_state, size_p) }),
            not_live,
        ),
        (
            "fmi2SerializeFMUstate",
            Box::new(|| unsafe { serialize_fmu_state::<Odd>(d.c, to_state, buf_p as *mut _, bytes.len()) }),
            not_live,
        ),
        // an address that would crash if it were read: never read
        ("fmi2SetFMUstate", Box::new(|| unsafe { set_fmu_state::<Odd>(d.c, 8 as fmi2::ffi::fmi2FMUstate) }), not_live),
        (
            "fmi2FreeFMUstate",
            Box::new(|| unsafe { free_fmu_state::<Odd>(d.c, std::ptr::null_mut()) }),
            "argument FMUstate is NULL",
        ),
    ];
    d.recorder().assert_each_refused(cases, |fname, why, logs| {
        if why == named {
            assert!(logs.iter().any(|r| r.message.contains(itself)), "{logs:#?}");
        }
        // the state is untouched and still live: the correct calls work (and recover Error)
        assert_eq!(d.set_state(s), fmi2OK, "{fname}");
        assert_eq!(d.serialize(s).unwrap(), bytes, "{fname}");
    });
    assert_eq!(d.step(1.0, 1.0), fmi2OK);
    // a correct in-place get and free; afterwards the freed state is refused
    let mut again = s;
    assert_eq!(unsafe { get_fmu_state::<Odd>(d.c, &mut again) }, fmi2OK);
    assert_eq!(again, s, "updated in place");
    let stale = s;
    assert_eq!(d.free_state(s), fmi2OK);
    d.clear_logs();
    assert_eq!(d.set_state(stale), fmi2Error);
    assert!(d.logged(not_live), "{:#?}", d.logs());
}

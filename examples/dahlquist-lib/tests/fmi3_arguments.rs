//! Bad arguments and refused values: each is fmi3Error with a log line, the value unchanged;
//! instantiation refusals return NULL with the reason logged.
#[path = "fmi3/common.rs"]
mod common;
use common::*;
use dahlquist::description::vr;
use dahlquist_lib::*;
use std::ffi::CString;

#[test]
fn instantiation_refuses_bad_arguments_with_a_log_line() {
    let wrong = CString::new("{not-the-token}").unwrap();
    let cases: Vec<(Args, &str)> = vec![
        (Args { name: None, ..Args::default() }, "instanceName is NULL or blank"),
        (Args { name: Some("  "), ..Args::default() }, "instanceName is NULL or blank"),
        (Args { token: Some(&wrong), ..Args::default() }, "wrong instantiationToken {not-the-token}"),
        (Args { event_mode_used: true, ..Args::default() }, "hasEventMode = false"),
        (Args { required: &[vr::U], ..Args::default() }, "providesIntermediateUpdate = false"),
    ];
    for (args, text) in cases {
        let logs = Fmu::try_new(args).err().expect("refused");
        assert!(logs.iter().any(|r| r.status == fmi3Error && r.message.contains(text)), "{text}: {logs:#?}");
    }
    // without a logMessage callback (allowed by the standard) the refusal is silent, not a crash
    assert!(Fmu::try_new(Args { name: None, log: false, ..Args::default() }).is_err());
    // and a good instance logs nowhere
    let f = Fmu::try_new(Args { log: false, logging_on: true, ..Args::default() }).expect("instantiates");
    f.init(0.0);
    assert_eq!(f.step(0.0, -1.0).status, fmi3Error);
}

#[test]
fn model_exchange_instantiates_and_scheduled_execution_returns_null_logged() {
    let env = Env::default();
    let e = &env as *const Env as *mut std::ffi::c_void;
    let tok = token();
    let me = unsafe {
        fmi3InstantiateModelExchange(c"me".as_ptr(), tok.as_ptr(), std::ptr::null(), false, true, e, Some(recorder))
    };
    let se = unsafe {
        fmi3InstantiateScheduledExecution(
            c"se".as_ptr(),
            tok.as_ptr(),
            std::ptr::null(),
            false,
            true,
            e,
            Some(recorder),
            None,
            None,
            None,
        )
    };
    assert!(!me.is_null() && se.is_null());
    unsafe { fmi3FreeInstance(me) };
    let recs = env.recs.lock().unwrap();
    assert!(!recs.iter().any(|r| r.message.contains("fmi3InstantiateModelExchange: dahlquist supports")));
    assert!(recs
        .iter()
        .any(|r| r.message.contains("fmi3InstantiateScheduledExecution: dahlquist supports Co-Simulation only")));
}

#[test]
fn null_instance_is_refused_without_a_crash() {
    let n = std::ptr::null_mut();
    unsafe {
        assert_eq!(fmi3EnterInitializationMode(n, false, 0.0, 0.0, false, 0.0), fmi3Error);
        assert_eq!(fmi3GetFloat64(n, [vr::X].as_ptr(), 1, [0.0].as_mut_ptr(), 1), fmi3Error);
        assert_eq!(fmi3Reset(n), fmi3Error);
        fmi3FreeInstance(n);
    }
    // a pointer that is not one of our instances
    let mut junk = [0u64; 64];
    assert_eq!(unsafe { fmi3Reset(junk.as_mut_ptr() as *mut _) }, fmi3Error);
}

/// A refusal case: whether the instance is initialized first, the call, the log line it gives.
type Refusal = (bool, fn(&Fmu) -> Status, &'static str);

/// Each case on a fresh instance (loggingOn = true): fmi3Error and an error log line.
fn each_refused(cases: &[Refusal]) {
    for &(init, call, text) in cases {
        let f = Fmu::new(true);
        if init {
            f.init(0.0);
        }
        f.assert_refused(call(&f), text);
    }
}

#[test]
fn null_arrays_and_wrong_sizes_are_refused() {
    each_refused(&[
        (
            true,
            |f| unsafe { fmi3GetFloat64(f.c, std::ptr::null(), 1, [0.0; 4].as_mut_ptr(), 1) },
            "argument valueReferences is NULL",
        ),
        (
            true,
            |f| unsafe { fmi3GetFloat64(f.c, [vr::X].as_ptr(), 1, std::ptr::null_mut(), 1) },
            "argument values is NULL",
        ),
        (
            true,
            |f| unsafe { fmi3GetFloat64(f.c, [vr::X].as_ptr(), 1, [0.0; 4].as_mut_ptr(), 2) },
            "nValues = 2, but the 1 value reference(s) cover 1 value(s)",
        ),
        (
            false,
            |f| unsafe { fmi3SetFloat64(f.c, [vr::U, vr::K].as_ptr(), 2, [1.0].as_ptr(), 1) },
            "nValues = 1, but the 2 value reference(s) cover 2 value(s)",
        ),
        (
            true,
            |f| {
                let (mut e, mut t) = (false, 0.0);
                unsafe { fmi3DoStep(f.c, 0.0, 0.1, false, &mut e, std::ptr::null_mut(), &mut e.clone(), &mut t) }
            },
            "argument terminateSimulation is NULL",
        ),
        (false, |f| unsafe { fmi3SetDebugLogging(f.c, true, 1, [std::ptr::null()].as_ptr()) }, "categories[0] is NULL"),
        (
            false,
            |f| unsafe { fmi3SetDebugLogging(f.c, true, 1, [c"logNope".as_ptr()].as_ptr()) },
            "unknown log category \"logNope\"",
        ),
    ]);
}

#[test]
fn value_references_and_types_are_checked() {
    each_refused(&[
        (false, |f| f.get_float64(&[999]).unwrap_err(), "invalid value reference 999"),
        (
            false,
            |f| f.get_float64(&[vr::STEPS]).unwrap_err(),
            "is \"steps\" of type Int32, not accessed with fmi3GetFloat64",
        ),
        (false, |f| f.set_int32(&[vr::K], &[1]), "is \"k\" of type Float64, not accessed with fmi3SetInt32"),
        (
            false,
            |f| unsafe { fmi3GetInt64(f.c, [vr::STEPS].as_ptr(), 1, [0i64].as_mut_ptr(), 1) },
            "not accessed with fmi3GetInt64",
        ),
        (
            false,
            |f| unsafe { fmi3GetFloat32(f.c, [vr::X].as_ptr(), 1, [0f32].as_mut_ptr(), 1) },
            "is \"x\" of type Float64; the FMU has no Float32 variables",
        ),
        (
            false,
            |f| unsafe { fmi3SetUInt8(f.c, [vr::STEPS].as_ptr(), 1, [0u8].as_ptr(), 1) },
            "the FMU has no UInt8 variables",
        ),
        (
            false,
            |f| unsafe { fmi3GetClock(f.c, [vr::X].as_ptr(), 1, [0u8].as_mut_ptr()) },
            "the FMU has no Clock variables",
        ),
    ]);
}

#[test]
fn values_are_refused_whole_and_left_unchanged() {
    let f = Fmu::new(true);
    f.assert_refused(
        f.set_float64(&[vr::U, vr::K], &[2.0, f64::NAN]),
        "values[1] = NaN for \"k\" is not finite; value unchanged",
    );
    let f2 = Fmu::new(true);
    f2.assert_refused(f2.set_float64(&[vr::X], &[1.0]), "is an output");
    let f3 = Fmu::new(true);
    f3.init(0.0);
    f3.assert_refused(f3.set_float64(&[vr::X0], &[2.0]), "is a fixed parameter and may not be set in state StepMode");
    // nothing of the refused set was written
    let g = Fmu::new(true);
    g.init(0.0);
    assert_eq!(g.set_float64(&[vr::U], &[3.0]), fmi3OK);
    assert_eq!(g.get_float64(&[vr::U]).unwrap(), vec![3.0]);
    let bad = [0xffu8];
    assert_eq!(unsafe { fmi3SetBoolean(g.c, [vr::PANIC_ON_STEP].as_ptr(), 1, bad.as_ptr(), 1) }, fmi3OK); // any non-zero byte is true
    assert_eq!(g.get_boolean(&[vr::PANIC_ON_STEP]).unwrap(), vec![true]);
    assert_eq!(g.set_boolean(&[vr::PANIC_ON_STEP], &[false]), fmi3OK);
    let s = Fmu::new(true);
    s.assert_refused(
        unsafe { fmi3SetString(s.c, [vr::LABEL].as_ptr(), 1, [std::ptr::null()].as_ptr(), 1) },
        "values[0] for \"label\" is NULL",
    );
    let s = Fmu::new(true);
    assert_eq!(s.set_string(&[vr::LABEL], &["renamed"]), fmi3OK);
    assert_eq!(s.get_string(&[vr::LABEL]).unwrap(), vec!["renamed".to_string()]);
    let t = Fmu::new(true);
    t.assert_refused(t.set_float64(&[vr::TIME], &[1.0]), "is the independent variable");
}

#[test]
fn start_values_are_readable_in_instantiated() {
    let f = Fmu::new(false);
    assert_eq!(f.get_float64(&[vr::X0, vr::K]).unwrap(), vec![1.0, 1.0]);
    assert_eq!(f.get_string(&[vr::LABEL]).unwrap(), vec!["dahlquist".to_string()]);
}

#[test]
fn do_step_checks_its_arguments_and_the_stop_time() {
    let f = Fmu::new(true);
    f.init(0.0);
    f.assert_refused(f.step(0.0, 0.0).status, "communicationStepSize = 0 must be positive and finite");
    let f = Fmu::new(true);
    f.init(0.0);
    f.assert_refused(
        f.step(0.5, 0.1).status,
        "currentCommunicationPoint = 0.50000000000000000 but the last communication point is 0.00000000000000000",
    );
    let f = Fmu::new(true);
    assert_eq!(unsafe { fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, true, 0.25) }, fmi3OK);
    assert_eq!(f.exit(), fmi3OK);
    assert_eq!(f.step(0.0, 0.125).status, fmi3OK);
    assert_eq!(f.step(0.125, 0.125).status, fmi3OK);
    f.assert_refused(f.step(0.25, 0.125).status, "goes past stopTime = 0.25");
    let f = Fmu::new(true);
    f.assert_refused(
        unsafe { fmi3EnterInitializationMode(f.c, false, 0.0, 1.0, true, 0.5) },
        "stopTime = 0.5 must be finite and >= startTime = 1",
    );
}

#[test]
fn a_discarded_step_leaves_the_instance_as_before_and_a_shorter_one_goes_on() {
    let f = Fmu::new(true);
    start_unstable(&f);
    let x0 = f.x();
    let s = f.step(0.0, 1.0);
    assert_eq!(
        (s.status, s.terminate_simulation, s.last_successful_time),
        (fmi3Discard, false, 0.0),
        "{:#?}",
        f.logs()
    );
    assert!(f
        .logs()
        .iter()
        .any(|r| r.status == fmi3Discard && r.category == "logStatusDiscard" && r.message.contains("discarded")));
    assert_eq!(f.x().to_bits(), x0.to_bits());
    // still in StepMode at t = 0: a shorter step is taken
    let s = f.step(0.0, 0.1);
    assert_eq!((s.status, s.last_successful_time), (fmi3OK, 0.1), "{:#?}", f.logs());
}

#[test]
fn logging_follows_fmi3_rules() {
    // loggingOn = false: no callback at all, errors included
    let f = Fmu::new(false);
    assert_eq!(f.step(0.0, 0.1).status, fmi3Error);
    assert!(f.logs().is_empty(), "{:#?}", f.logs());
    // switched on for one category: only that one
    let f = Fmu::new(false);
    assert_eq!(unsafe { fmi3SetDebugLogging(f.c, true, 1, [c"logStatusError".as_ptr()].as_ptr()) }, fmi3OK);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1).status, fmi3OK);
    assert!(f.logs().is_empty());
    assert_eq!(f.step(0.0, 0.1).status, fmi3Error);
    assert!(f.logs().iter().all(|r| r.category == "logStatusError") && !f.logs().is_empty());
    // loggingOn = true: the model's own category and logCalls too
    let f = Fmu::new(true);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1).status, fmi3OK);
    assert!(f.logs().iter().any(|r| r.category == "logSolver" && r.message.contains("[dahlquist] step 1")));
    assert!(f.logs().iter().any(|r| r.category == "logCalls" && r.message.starts_with("fmi3DoStep(")));
    // all off again
    assert_eq!(unsafe { fmi3SetDebugLogging(f.c, false, 0, std::ptr::null()) }, fmi3OK);
    f.clear_logs();
    assert_eq!(f.step(0.1, 0.1).status, fmi3OK);
    assert!(f.logs().is_empty());
}

#[test]
fn a_panic_is_contained_and_reset_recovers() {
    let f = Fmu::new(true);
    f.init(0.0);
    assert_eq!(f.set_boolean(&[vr::PANIC_ON_STEP], &[true]), fmi3OK);
    f.assert_refused(f.step(0.0, 0.1).status, "internal error (panic: panicOnStep is set");
    f.assert_refused(f.step(0.0, 0.1).status, "not allowed in state Terminated");
    assert_reset_recovers(&f);
}

#[test]
fn the_model_error_is_an_fmi3_error() {
    let f = Fmu::new(true);
    assert_eq!(f.set_int32(&[vr::LOG_EVERY], &[0]), fmi3OK);
    assert_eq!(f.enter(0.0), fmi3OK);
    f.assert_refused(f.exit(), "fmi3ExitInitializationMode: logEvery = 0 must be >= 1");
}

//! Instantiation, logging, stepping, discard, panic containment, reset and
//! many instances in many threads.
mod common;
use common::*;
use dahlquist::description::vr;
use dahlquist_lib::*;
use fmi2::ffi::*;
use std::ffi::{CStr, CString};

#[test]
fn platform_and_version() {
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(), "default");
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
    }
}

#[test]
fn wrong_guid_type_or_name_gives_null_with_a_log_line() {
    let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    // dahlquist has both interfaces: fmuType 0 (Model Exchange) instantiates (tests/me_*.rs)
    assert!(Fmu::try_new("inst", 0, &guid(), false).is_ok());
    let cases: [(&str, i32, &CStr, &str); 4] = [
        ("inst", 1, &bad, "wrong GUID {00000000-0000-0000-0000-000000000000}"),
        ("inst", 0, &bad, "wrong GUID {00000000-0000-0000-0000-000000000000}"),
        ("inst", 7, &guid(), "unknown fmuType 7"),
        ("", 1, &guid(), "instanceName is NULL or empty"),
    ];
    for (name, ty, g, text) in cases {
        let recs = Fmu::try_new(name, ty, g, false).err().expect("NULL component");
        assert!(
            recs.iter().any(|r| r.status == fmi2Status::fmi2Error && r.message.contains(text) && r.format == "%s"),
            "{text}: {recs:#?}"
        );
        assert!(recs.iter().all(|r| r.message.starts_with("fmi2Instantiate: ")));
    }
}

#[test]
fn missing_callbacks_or_null_arguments_give_null() {
    let name = CString::new("inst").unwrap();
    let g = guid();
    unsafe {
        assert!(fmi2Instantiate(name.as_ptr(), 1, g.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0).is_null());
        let no_logger = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        assert!(fmi2Instantiate(name.as_ptr(), 1, g.as_ptr(), std::ptr::null(), &no_logger, 0, 0).is_null());
    }
    // NULL name / NULL GUID with a logger: NULL and a log line
    let env = Env { recs: std::sync::Mutex::new(Vec::new()) };
    let fns = fmi2CallbackFunctions {
        logger: Some(logger()),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &env as *const Env as *mut std::ffi::c_void,
    };
    unsafe {
        assert!(fmi2Instantiate(std::ptr::null(), 1, g.as_ptr(), std::ptr::null(), &fns, 0, 0).is_null());
        assert!(fmi2Instantiate(name.as_ptr(), 1, std::ptr::null(), std::ptr::null(), &fns, 0, 0).is_null());
    }
    let recs = env.recs.lock().unwrap();
    assert!(recs[0].message.contains("instanceName is NULL") && recs[0].name == "?");
    assert!(recs[1].message.contains("fmuGUID is NULL") && recs[1].name == "inst");
}

#[test]
fn logger_gets_the_environment_and_the_instances_own_name_copy() {
    let f = Fmu::new(true);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK);
    let logs = f.logs();
    assert!(!logs.is_empty());
    // the name given to fmi2Instantiate was freed right after the call: every
    // record carries "inst" from the FMU's own copy, one stable pointer
    let ptrs: std::collections::HashSet<usize> = logs.iter().map(|r| r.name_ptr).collect();
    assert_eq!(ptrs.len(), 1);
    assert!(logs.iter().all(|r| r.env == f.env_ptr() && r.name == "inst" && r.format == "%s"));
}

#[test]
fn a_percent_sign_reaches_the_logger_as_an_argument() {
    let f = Fmu::new(true);
    assert_eq!(f.set_string(&[vr::LABEL], &["100%s %n %d"]), fmi2Status::fmi2OK);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK);
    let solver: Vec<Rec> = f.logs().into_iter().filter(|r| r.category == "logSolver").collect();
    assert_eq!(solver.len(), 1);
    assert!(solver[0].message.starts_with("[100%s %n %d] step 1"), "{:?}", solver[0]);
    assert_eq!(solver[0].format, "%s");
}

fn categories(f: &Fmu) -> std::collections::BTreeSet<String> {
    f.logs().into_iter().map(|r| r.category).collect()
}

fn set_logging(f: &Fmu, on: bool, cats: &[&str]) {
    let cs: Vec<CString> = cats.iter().map(|c| CString::new(*c).unwrap()).collect();
    let ps: Vec<_> = cs.iter().map(|c| c.as_ptr()).collect();
    let p = if ps.is_empty() { std::ptr::null() } else { ps.as_ptr() };
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, on as i32, ps.len(), p) }, fmi2Status::fmi2OK);
}

#[test]
fn debug_logging_is_honoured_per_category() {
    // loggingOn = false: no debug lines, errors still reported
    let f = Fmu::new(false);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK);
    assert!(f.logs().is_empty(), "{:#?}", f.logs());
    f.assert_refused(f.step(0.0, 0.1), "steps must follow each other");

    // only logSolver
    let f = Fmu::new(false);
    set_logging(&f, true, &["logSolver"]);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK);
    assert_eq!(categories(&f), ["logSolver".to_string()].into());
    // switched off again
    f.clear_logs();
    set_logging(&f, false, &["logSolver"]);
    assert_eq!(f.step(0.1, 0.1), fmi2Status::fmi2OK);
    assert!(f.logs().is_empty());

    // logCalls only: one line per call, no solver lines
    let f = Fmu::new(false);
    set_logging(&f, true, &["logCalls"]);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK);
    assert_eq!(categories(&f), ["logCalls".to_string()].into());
    assert!(f.logged("fmi2DoStep(currentCommunicationPoint=0"));

    // logAll: everything
    let f = Fmu::new(false);
    set_logging(&f, true, &["logAll"]);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK);
    assert!(categories(&f).contains("logSolver") && categories(&f).contains("logCalls"));

    // loggingOn = false for all categories silences errors too (Reference FMUs' convention)
    let f = Fmu::new(true);
    set_logging(&f, false, &[]);
    f.clear_logs(); // the instantiate line of loggingOn = true
    f.init(0.0);
    assert_eq!(f.step(9.0, 0.1), fmi2Status::fmi2Error);
    assert!(f.logs().is_empty(), "{:#?}", f.logs());

    // logEvery thins the solver lines
    let f = Fmu::new(true);
    assert_eq!(f.set_integer(&[vr::LOG_EVERY], &[4]), fmi2Status::fmi2OK);
    f.init(0.0);
    let mut t = 0.0;
    for _ in 0..8 {
        assert_eq!(f.step(t, 0.25), fmi2Status::fmi2OK);
        t += 0.25;
    }
    assert_eq!(f.logs().iter().filter(|r| r.category == "logSolver").count(), 2);
}

#[test]
fn steps_follow_the_exact_solution() {
    let f = Fmu::new(false);
    assert_eq!(f.set_real(&[vr::X0, vr::K], &[3.0, 0.8]), fmi2Status::fmi2OK);
    f.init(1.0);
    assert_eq!(f.x(), 3.0);
    assert_eq!(f.set_real(&[vr::U], &[0.4]), fmi2Status::fmi2OK);
    let (mut t, h) = (1.0, 0.05);
    for _ in 0..200 {
        assert_eq!(f.step(t, h), fmi2Status::fmi2OK);
        t += h;
    }
    // x(t) = u/k + (x0 - u/k) e^{-k (t - t0)}
    let expected = 0.5 + 2.5 * (-0.8f64 * 10.0).exp();
    assert!((f.x() - expected).abs() < 1e-12, "{} vs {expected}", f.x());
    assert_eq!(f.get_integer(&[vr::STEPS]).unwrap(), [200]);
    assert!((f.get_real(&[vr::TIME]).unwrap()[0] - 11.0).abs() < 1e-12);
    // the tunable k may change between steps
    assert_eq!(f.set_real(&[vr::K], &[0.0]), fmi2Status::fmi2OK);
    let x = f.x();
    assert_eq!(f.step(t, 0.5), fmi2Status::fmi2OK);
    assert_eq!(f.x(), x + 0.4 * 0.5);
}

#[test]
fn initialization_mode_reads_calculated_values_and_strings() {
    let f = Fmu::new(false);
    assert_eq!(f.setup(0.0), fmi2Status::fmi2OK);
    assert_eq!(f.enter(), fmi2Status::fmi2OK);
    assert_eq!(f.set_real(&[vr::X0], &[7.0]), fmi2Status::fmi2OK);
    assert_eq!(f.x(), 7.0, "x = x0 is an initial unknown");
    assert_eq!(f.get_string(&[vr::LABEL]).unwrap(), ["dahlquist"]);
    assert_eq!(f.set_string(&[vr::LABEL], &["zwei"]), fmi2Status::fmi2OK);
    assert_eq!(f.get_boolean(&[vr::PANIC_ON_STEP]).unwrap(), [false]);
    // two strings in one call: both pointers alive until the next call
    let mut out = [std::ptr::null(); 2];
    let vrs = [vr::LABEL, vr::LABEL];
    assert_eq!(unsafe { fmi2GetString(f.c, vrs.as_ptr(), 2, out.as_mut_ptr()) }, fmi2Status::fmi2OK);
    assert_eq!(f.get_real(&[vr::X0]).unwrap(), [7.0]); // another call in between
    for p in out {
        assert_eq!(unsafe { CStr::from_ptr(p) }.to_str().unwrap(), "zwei");
    }
}

#[test]
fn a_discarded_step_answers_the_status_queries() {
    let f = Fmu::new(false);
    start_unstable(&f);
    assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK); // e^{100}: still finite
    assert_eq!(f.step(0.1, 1.0), fmi2Status::fmi2Discard);
    assert!(f.logs().iter().any(|r| r.status == fmi2Status::fmi2Discard
        && r.category == "logStatusDiscard"
        && r.message.contains("discarded: x would leave the finite range")));
    assert_eq!(f.last_successful_time(), (fmi2Status::fmi2OK, 0.1));
    let mut term = 7;
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(f.c, fmi2StatusKind::fmi2Terminated as i32, &mut term) },
        fmi2Status::fmi2OK
    );
    assert_eq!(term, 0);
    // values after a discarded step are still finite (the model did not write inf)
    assert!(f.x().is_finite());
    f.assert_refused(f.step(0.1, 0.1), "not allowed in state StepFailed");
}

#[test]
fn a_discarded_step_can_be_retried_from_a_saved_state() {
    let f = Fmu::new(false);
    start_unstable(&f);
    let s = f.get_state();
    assert_eq!(f.step(0.0, 1.0), fmi2Status::fmi2Discard);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, fmi2Status::fmi2OK);
    assert_eq!(f.step(0.0, 0.5), fmi2Status::fmi2OK, "smaller step works");
    f.free_state(s);
}

#[test]
fn a_panic_is_contained_logged_and_recoverable() {
    let f = Fmu::new(false);
    let other = Fmu::new(false);
    f.init(0.0);
    other.init(0.0);
    assert_eq!(f.set_boolean(&[vr::PANIC_ON_STEP], &[true]), fmi2Status::fmi2OK);
    f.assert_refused(f.step(0.0, 0.1), "fmi2DoStep: internal error (panic: panicOnStep is set");
    assert!(f.logged("fmi2Reset or fmi2SetFMUstate recovers it"));
    // the instance is in Error: stepping refused, reading allowed
    f.assert_refused(f.step(0.0, 0.1), "not allowed in state Error");
    assert!(f.get_real(&[vr::X]).is_ok());
    // the other instance is untouched
    assert_eq!(other.step(0.0, 0.1), fmi2Status::fmi2OK);
    // reset recovers with start values
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2Status::fmi2OK);
    f.init(0.0);
    assert_eq!(f.get_boolean(&[vr::PANIC_ON_STEP]).unwrap(), [false]);
    assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK);
    assert_eq!(f.x().to_bits(), other.x().to_bits());
}

#[test]
fn reset_returns_to_start_values_and_runs_like_a_fresh_instance() {
    let f = Fmu::new(false);
    assert_eq!(f.set_real(&[vr::X0, vr::K], &[5.0, 2.0]), fmi2Status::fmi2OK);
    f.init(3.0);
    assert_eq!(f.step(3.0, 0.2), fmi2Status::fmi2OK);
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2Status::fmi2OK);
    // Instantiated again: reads refused, setup allowed
    f.assert_refused(f.get_real(&[vr::X]).unwrap_err(), "fmi2GetReal: not allowed in state Instantiated");
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2Status::fmi2OK);
    f.init(0.0);
    let fresh = Fmu::new(false);
    fresh.init(0.0);
    assert_eq!(f.get_real(&[vr::X0, vr::K, vr::TIME]).unwrap(), [1.0, 1.0, 0.0]);
    for k in 0..10 {
        let t = 0.1 * k as f64;
        assert_eq!(f.step(t, 0.1), fmi2Status::fmi2OK);
        assert_eq!(fresh.step(t, 0.1), fmi2Status::fmi2OK);
        assert_eq!(f.x().to_bits(), fresh.x().to_bits());
    }
}

fn trajectory(k: f64, n: usize) -> Vec<u64> {
    let f = Fmu::new(false);
    assert_eq!(f.set_real(&[vr::K], &[k]), fmi2Status::fmi2OK);
    f.init(0.0);
    (0..n)
        .map(|i| {
            assert_eq!(f.set_real(&[vr::U], &[(i as f64 * 0.01).sin()]), fmi2Status::fmi2OK);
            assert_eq!(f.step(i as f64 * 0.01, 0.01), fmi2Status::fmi2OK);
            f.x().to_bits()
        })
        .collect()
}

#[test]
fn eight_threads_give_the_same_results_as_one() {
    let ks: Vec<f64> = (0..8).map(|i| 0.1 + 0.3 * i as f64).collect();
    let serial: Vec<Vec<u64>> = ks.iter().map(|k| trajectory(*k, 2000)).collect();
    let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
        let hs: Vec<_> = ks.iter().map(|k| s.spawn(move || trajectory(*k, 2000))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(serial, parallel);
}

#[test]
fn a_thousand_instantiate_free_cycles() {
    for i in 0..1000 {
        let f = Fmu::new(i % 2 == 0);
        if i % 3 == 0 {
            f.init(0.0);
            assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK);
        }
        drop(f);
    }
}

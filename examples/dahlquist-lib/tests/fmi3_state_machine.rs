//! Every cell of the FMI 3.0 co-simulation state machine (sections 2.3 and 4.2) for every
//! exported function that takes an instance, in every reachable state: allowed calls are not
//! refused for their state; refused ones return fmi3Error and log the function, the state and
//! why. The expected table is written from the standard, independently of the layer's masks.
//!
//! Reachable with this FMU (no Event Mode, no clocks, no structural parameters): Instantiated,
//! InitializationMode, StepMode, Terminated (after fmi3Terminate) and Terminated after an
//! fmi3Error (2.3.1: an error moves the instance to Terminated).
#[path = "fmi3/common.rs"]
mod common;
#[path = "shared/state_table.rs"]
mod state_table;
use common::*;
use dahlquist::description::vr;
use dahlquist_lib::*;
use fmi3::ffi::*;
use state_table::{
    deserialize_donor_bytes, free_donor_state, serialize_donor_state, set_donor_state, size_donor_state, take_state,
    Row, Table, S,
};
use std::ffi::CString;

const STATES: [S; 5] = [S::Instantiated, S::InitializationMode, S::StepMode, S::Terminated, S::Failed];

/// A fresh instance in state `s`, log cleared.
fn reach(s: S) -> Fmu {
    let f = Fmu::new(true);
    match s {
        S::Instantiated => {}
        S::InitializationMode => assert_eq!(f.enter(0.0), fmi3OK),
        S::StepMode => f.init(0.0),
        S::Terminated => {
            f.init(0.0);
            assert_eq!(f.terminate(), fmi3OK);
        }
        S::Failed => {
            f.init(0.0);
            assert_eq!(f.step(0.0, -1.0).status, fmi3Error);
        }
        s => unreachable!("{s:?}: not a state of this table"),
    }
    f.clear_logs();
    f
}

type Call = fn(&Fmu) -> fmi3Status;

/// An fmi3GetDirectionalDerivative / fmi3GetAdjointDerivative (the same arguments).
type Derivative = unsafe extern "C" fn(
    fmi3Instance,
    *const fmi3ValueReference,
    usize,
    *const fmi3ValueReference,
    usize,
    *const f64,
    usize,
    *mut f64,
    usize,
) -> fmi3Status;

/// The derivative of x by u for the seed 1.
fn seeded_derivative(f: &Fmu, derivative: Derivative) -> fmi3Status {
    let mut out = [0.0];
    unsafe { derivative(f.c, [vr::X].as_ptr(), 1, [vr::U].as_ptr(), 1, [1.0].as_ptr(), 1, out.as_mut_ptr(), 1) }
}

const NO: *const u32 = std::ptr::null();

/// (function, allowed in [Instantiated, InitializationMode, StepMode, Terminated, Terminated
/// after an error], the status of an allowed call, the call).
fn rows() -> Vec<Row> {
    let mut r: Vec<Row> = vec![
        ("fmi3SetDebugLogging", "xxxxx", fmi3OK, |f| {
            let cat = CString::new("logSolver").unwrap();
            unsafe { fmi3SetDebugLogging(f.c, true, 1, [cat.as_ptr()].as_ptr()) }
        }),
        ("fmi3EnterInitializationMode", "x....", fmi3OK, |f| f.enter(0.0)),
        ("fmi3ExitInitializationMode", ".x...", fmi3OK, |f| f.exit()),
        ("fmi3EnterEventMode", "..x..", fmi3Error, |f| unsafe { fmi3EnterEventMode(f.c) }),
        ("fmi3Terminate", "..x..", fmi3OK, |f| f.terminate()),
        ("fmi3Reset", "xxxxx", fmi3OK, |f| f.reset()),
        ("fmi3GetFloat64", "xxxxx", fmi3OK, |f| f.get_float64(&[vr::X]).err().unwrap_or(fmi3OK)),
        ("fmi3GetInt32", "xxxxx", fmi3OK, |f| f.get_int32(&[vr::STEPS]).err().unwrap_or(fmi3OK)),
        ("fmi3GetBoolean", "xxxxx", fmi3OK, |f| f.get_boolean(&[vr::PANIC_ON_STEP]).err().unwrap_or(fmi3OK)),
        ("fmi3GetString", "xxxxx", fmi3OK, |f| f.get_string(&[vr::LABEL]).err().unwrap_or(fmi3OK)),
        // no Enumeration in dahlquist: nValueReferences = 0 isolates the state rule
        ("fmi3GetInt64", "xxxxx", fmi3OK, |f| unsafe { fmi3GetInt64(f.c, NO, 0, std::ptr::null_mut(), 0) }),
        ("fmi3GetFloat32", "xxxxx", fmi3OK, |f| unsafe { fmi3GetFloat32(f.c, NO, 0, std::ptr::null_mut(), 0) }),
        ("fmi3GetInt8", "xxxxx", fmi3OK, |f| unsafe { fmi3GetInt8(f.c, NO, 0, std::ptr::null_mut(), 0) }),
        ("fmi3GetUInt8", "xxxxx", fmi3OK, |f| unsafe { fmi3GetUInt8(f.c, NO, 0, std::ptr::null_mut(), 0) }),
        ("fmi3GetInt16", "xxxxx", fmi3OK, |f| unsafe { fmi3GetInt16(f.c, NO, 0, std::ptr::null_mut(), 0) }),
        ("fmi3GetUInt16", "xxxxx", fmi3OK, |f| unsafe { fmi3GetUInt16(f.c, NO, 0, std::ptr::null_mut(), 0) }),
        ("fmi3GetUInt32", "xxxxx", fmi3OK, |f| unsafe { fmi3GetUInt32(f.c, NO, 0, std::ptr::null_mut(), 0) }),
        ("fmi3GetUInt64", "xxxxx", fmi3OK, |f| unsafe { fmi3GetUInt64(f.c, NO, 0, std::ptr::null_mut(), 0) }),
        ("fmi3GetBinary", "xxxxx", fmi3OK, |f| unsafe {
            fmi3GetBinary(f.c, NO, 0, std::ptr::null_mut(), std::ptr::null_mut(), 0)
        }),
        ("fmi3GetClock", "xxxxx", fmi3OK, |f| unsafe { fmi3GetClock(f.c, NO, 0, std::ptr::null_mut()) }),
        ("fmi3SetFloat64", "xxx..", fmi3OK, |f| f.set_float64(&[vr::U], &[0.5])),
        ("fmi3SetInt32", "xxx..", fmi3OK, |f| f.set_int32(&[vr::LOG_EVERY], &[2])),
        ("fmi3SetBoolean", "xxx..", fmi3OK, |f| f.set_boolean(&[vr::PANIC_ON_STEP], &[false])),
        // per-variable permissions are tested apart; nValueReferences = 0 isolates the state rule
        ("fmi3SetString", "xxx..", fmi3OK, |f| f.set_string(&[], &[])),
        ("fmi3SetInt64", "xxx..", fmi3OK, |f| unsafe { fmi3SetInt64(f.c, NO, 0, std::ptr::null(), 0) }),
        ("fmi3SetFloat32", "xxx..", fmi3OK, |f| unsafe { fmi3SetFloat32(f.c, NO, 0, std::ptr::null(), 0) }),
        ("fmi3SetInt8", "xxx..", fmi3OK, |f| unsafe { fmi3SetInt8(f.c, NO, 0, std::ptr::null(), 0) }),
        ("fmi3SetUInt8", "xxx..", fmi3OK, |f| unsafe { fmi3SetUInt8(f.c, NO, 0, std::ptr::null(), 0) }),
        ("fmi3SetInt16", "xxx..", fmi3OK, |f| unsafe { fmi3SetInt16(f.c, NO, 0, std::ptr::null(), 0) }),
        ("fmi3SetUInt16", "xxx..", fmi3OK, |f| unsafe { fmi3SetUInt16(f.c, NO, 0, std::ptr::null(), 0) }),
        ("fmi3SetUInt32", "xxx..", fmi3OK, |f| unsafe { fmi3SetUInt32(f.c, NO, 0, std::ptr::null(), 0) }),
        ("fmi3SetUInt64", "xxx..", fmi3OK, |f| unsafe { fmi3SetUInt64(f.c, NO, 0, std::ptr::null(), 0) }),
        ("fmi3SetBinary", "xxx..", fmi3OK, |f| unsafe {
            fmi3SetBinary(f.c, NO, 0, std::ptr::null(), std::ptr::null(), 0)
        }),
        ("fmi3SetClock", "xxx..", fmi3OK, |f| unsafe { fmi3SetClock(f.c, NO, 0, std::ptr::null()) }),
        ("fmi3GetNumberOfVariableDependencies", "xxxxx", fmi3Error, |f| unsafe {
            let mut n = 0;
            fmi3GetNumberOfVariableDependencies(f.c, vr::X, &mut n)
        }),
        ("fmi3GetVariableDependencies", "xxxxx", fmi3Error, |f| unsafe {
            let p = std::ptr::null_mut();
            fmi3GetVariableDependencies(f.c, vr::X, p, std::ptr::null_mut(), p, std::ptr::null_mut(), 0)
        }),
        ("fmi3GetFMUState", "xxxxx", fmi3OK, |f| take_state(f, fmi3GetFMUState)),
        ("fmi3SetFMUState", "xxxxx", fmi3OK, |f| set_donor_state(f, fmi3SetFMUState)),
        ("fmi3FreeFMUState", "xxxxx", fmi3OK, |f| free_donor_state(f, fmi3FreeFMUState)),
        ("fmi3SerializedFMUStateSize", "xxxxx", fmi3OK, |f| size_donor_state(f, fmi3SerializedFMUStateSize)),
        ("fmi3SerializeFMUState", "xxxxx", fmi3OK, |f| serialize_donor_state(f, fmi3SerializeFMUState)),
        ("fmi3DeserializeFMUState", "xxxxx", fmi3OK, deserialize_donor_bytes),
        ("fmi3GetDirectionalDerivative", ".xxxx", fmi3Error, |f| seeded_derivative(f, fmi3GetDirectionalDerivative)),
        ("fmi3GetAdjointDerivative", ".xxxx", fmi3Error, |f| seeded_derivative(f, fmi3GetAdjointDerivative)),
        ("fmi3EnterConfigurationMode", "x.x..", fmi3Error, |f| unsafe { fmi3EnterConfigurationMode(f.c) }),
        ("fmi3ExitConfigurationMode", ".....", fmi3Error, |f| unsafe { fmi3ExitConfigurationMode(f.c) }),
        ("fmi3GetIntervalDecimal", "xxxxx", fmi3OK, |f| unsafe {
            fmi3GetIntervalDecimal(f.c, NO, 0, std::ptr::null_mut(), std::ptr::null_mut())
        }),
        ("fmi3GetIntervalFraction", "xxxxx", fmi3OK, |f| unsafe {
            fmi3GetIntervalFraction(f.c, NO, 0, std::ptr::null_mut(), std::ptr::null_mut(), std::ptr::null_mut())
        }),
        ("fmi3GetShiftDecimal", "xxxxx", fmi3OK, |f| unsafe { fmi3GetShiftDecimal(f.c, NO, 0, std::ptr::null_mut()) }),
        ("fmi3GetShiftFraction", "xxxxx", fmi3OK, |f| unsafe {
            fmi3GetShiftFraction(f.c, NO, 0, std::ptr::null_mut(), std::ptr::null_mut())
        }),
        ("fmi3SetIntervalDecimal", "xxx..", fmi3OK, |f| unsafe {
            fmi3SetIntervalDecimal(f.c, NO, 0, std::ptr::null())
        }),
        ("fmi3SetIntervalFraction", "xxx..", fmi3OK, |f| unsafe {
            fmi3SetIntervalFraction(f.c, NO, 0, std::ptr::null(), std::ptr::null())
        }),
        ("fmi3SetShiftDecimal", "xxx..", fmi3OK, |f| unsafe { fmi3SetShiftDecimal(f.c, NO, 0, std::ptr::null()) }),
        ("fmi3SetShiftFraction", "xxx..", fmi3OK, |f| unsafe {
            fmi3SetShiftFraction(f.c, NO, 0, std::ptr::null(), std::ptr::null())
        }),
        ("fmi3EvaluateDiscreteStates", ".....", fmi3Error, |f| unsafe { fmi3EvaluateDiscreteStates(f.c) }),
        ("fmi3UpdateDiscreteStates", ".....", fmi3Error, |f| unsafe {
            let (mut a, mut b, mut c, mut d, mut e, mut t) = (false, false, false, false, false, 0.0);
            fmi3UpdateDiscreteStates(f.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t)
        }),
        ("fmi3EnterStepMode", ".....", fmi3Error, |f| unsafe { fmi3EnterStepMode(f.c) }),
        ("fmi3GetOutputDerivatives", "..xxx", fmi3Error, |f| unsafe {
            let mut out = [0.0];
            fmi3GetOutputDerivatives(f.c, [vr::X].as_ptr(), 1, [1].as_ptr(), out.as_mut_ptr(), 1)
        }),
        ("fmi3DoStep", "..x..", fmi3OK, |f| f.step(0.0, 0.1).status),
    ];
    // Model Exchange and Scheduled Execution: no state of a Co-Simulation instance (the Model
    // Exchange state table is tests/me_state_machine.rs)
    let other: Vec<(&'static str, Call)> = vec![
        ("fmi3EnterContinuousTimeMode", |f| unsafe { fmi3EnterContinuousTimeMode(f.c) }),
        ("fmi3CompletedIntegratorStep", |f| unsafe {
            let (mut a, mut b) = (false, false);
            fmi3CompletedIntegratorStep(f.c, false, &mut a, &mut b)
        }),
        ("fmi3SetTime", |f| unsafe { fmi3SetTime(f.c, 0.0) }),
        ("fmi3SetContinuousStates", |f| unsafe { fmi3SetContinuousStates(f.c, [1.0].as_ptr(), 1) }),
        ("fmi3GetContinuousStateDerivatives", |f| unsafe {
            fmi3GetContinuousStateDerivatives(f.c, [0.0].as_mut_ptr(), 1)
        }),
        ("fmi3GetEventIndicators", |f| unsafe { fmi3GetEventIndicators(f.c, [0.0].as_mut_ptr(), 1) }),
        ("fmi3GetContinuousStates", |f| unsafe { fmi3GetContinuousStates(f.c, [0.0].as_mut_ptr(), 1) }),
        ("fmi3GetNominalsOfContinuousStates", |f| unsafe {
            fmi3GetNominalsOfContinuousStates(f.c, [0.0].as_mut_ptr(), 1)
        }),
        ("fmi3GetNumberOfEventIndicators", |f| unsafe {
            let mut n = 0;
            fmi3GetNumberOfEventIndicators(f.c, &mut n)
        }),
        ("fmi3GetNumberOfContinuousStates", |f| unsafe {
            let mut n = 0;
            fmi3GetNumberOfContinuousStates(f.c, &mut n)
        }),
        ("fmi3ActivateModelPartition", |f| unsafe { fmi3ActivateModelPartition(f.c, 0, 0.0) }),
    ];
    r.extend(other.into_iter().map(|(n, c)| (n, "!!!!!", fmi3Error, c)));
    r
}

#[test]
fn every_cell_of_the_state_table() {
    let rows = rows();
    // with fmi3GetVersion, the three instantiation functions and fmi3FreeInstance (tested
    // below), every exported function has its row
    let mut named: Vec<&str> = rows.iter().map(|r| r.0).collect();
    named.extend([
        "fmi3GetVersion",
        "fmi3InstantiateModelExchange",
        "fmi3InstantiateCoSimulation",
        "fmi3InstantiateScheduledExecution",
        "fmi3FreeInstance",
    ]);
    named.sort();
    let mut all = fmi3::EXPORTED_FUNCTIONS.to_vec();
    all.sort();
    assert_eq!(named, all);
    let table = Table { rows, states: &STATES, reach, other_interface };
    let cells = table.run(|c| {
        let (fname, s, f) = (c.function, c.state, c.f);
        if c.mark == b'x' && c.ok == fmi3Error {
            f.assert_refused(c.status, &format!("{fname}: not supported ("));
        }
        if c.status == fmi3Error {
            assert!(
                f.logged("illegal call sequence") || f.logged("not supported"),
                "{fname} in {s:?}: the log says why"
            );
            // an error moves the instance to Terminated (2.3.1)
            f.clear_logs();
            f.assert_refused(f.step(0.0, 0.1).status, "fmi3DoStep: not allowed in state Terminated");
        }
    });
    assert_eq!(cells, 70 * 5);
}

/// The log line of a function of no state of a Co-Simulation instance: dahlquist has Model
/// Exchange too, so its functions name the instance's interface.
fn other_interface(fname: &str) -> String {
    if fname == "fmi3ActivateModelPartition" {
        format!("{fname}: not a Co-Simulation function")
    } else {
        format!("{fname}: a Model Exchange function, but this instance was instantiated for Co-Simulation")
    }
}

#[test]
fn free_instance_is_allowed_in_every_state_and_logs_no_error() {
    Table { rows: vec![], states: &STATES, reach, other_interface }.free_instance_in_every_state();
    unsafe { fmi3FreeInstance(std::ptr::null_mut()) }; // ignored
}

#[test]
fn exit_initialization_goes_to_step_mode_without_enter_step_mode() {
    let f = Fmu::new(true);
    f.init(0.0);
    // no Event Mode: fmi3EnterStepMode only leaves EventMode
    f.assert_refused(
        unsafe { fmi3EnterStepMode(f.c) },
        "fmi3EnterStepMode: not allowed in state StepMode (allowed in: EventMode)",
    );
    assert_reset_recovers(&f);
}

#[test]
fn an_error_moves_the_instance_to_terminated_and_reset_recovers() {
    let f = reach(S::Instantiated);
    f.assert_refused(f.step(0.0, 0.1).status, "fmi3DoStep: not allowed in state Instantiated (allowed in: StepMode)");
    f.clear_logs();
    f.assert_refused(f.enter(0.0), "fmi3EnterInitializationMode: not allowed in state Terminated");
    assert!(f.logged("entered by an earlier fmi3Error"), "{:#?}", f.logs());
    // reads stay allowed (for debugging)
    assert!(f.get_float64(&[vr::X]).is_ok());
    assert_reset_recovers(&f);
}

#[test]
fn transitions_follow_the_standard() {
    let f = Fmu::new(true);
    f.init(2.0);
    let s = f.step(2.0, 0.5);
    assert_eq!(
        (s.status, s.last_successful_time, s.terminate_simulation, s.early_return, s.event_handling_needed),
        (fmi3OK, 2.5, false, false, false)
    );
    assert_eq!(f.terminate(), fmi3OK);
    assert!(f.get_float64(&[vr::X]).is_ok());
    f.assert_refused(f.step(2.5, 0.5).status, "not allowed in state Terminated");
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(fmi3GetVersion()) }.to_str(), Ok("3.0"));
}

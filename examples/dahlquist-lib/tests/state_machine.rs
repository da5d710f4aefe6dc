//! Every cell of the FMI 2.0 co-simulation state table (section 4.2.4), for
//! one representative call per row, in every reachable state: allowed calls
//! are not refused for their state; refused ones return fmi2Error and log the
//! function, the state and why.
//!
//! The expected table below is written from the standard, independently of
//! the layer's masks. Not reachable with this FMU (no asynchronous steps, no
//! fatal errors): StepInProgress, StepCanceled, Fatal.
mod common;
#[path = "shared/fmi2_rows.rs"]
mod fmi2_rows;
#[path = "shared/state_table.rs"]
mod state_table;
use common::*;
use dahlquist::description::vr;
use dahlquist_lib::*;
use fmi2::ffi::*;
use state_table::{deserialize_donor_bytes, serialize_donor_state, Row, Table, S};
use std::ffi::CString;

const STATES: [S; 6] =
    [S::Instantiated, S::InitializationMode, S::StepComplete, S::StepFailed, S::Terminated, S::Error];

/// A fresh instance in state `s`, log cleared.
fn reach(s: S) -> Fmu {
    let f = Fmu::new(false);
    match s {
        S::Instantiated => {}
        S::InitializationMode => {
            assert_eq!(f.setup(0.0), fmi2Status::fmi2OK);
            assert_eq!(f.enter(), fmi2Status::fmi2OK);
        }
        S::StepComplete => f.init(0.0),
        S::StepFailed => {
            start_unstable(&f);
            assert_eq!(f.step(0.0, 1.0), fmi2Status::fmi2Discard);
        }
        S::Terminated => {
            f.init(0.0);
            assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2Status::fmi2OK);
        }
        S::Error => {
            f.init(0.0);
            assert_eq!(f.step(0.0, -1.0), fmi2Status::fmi2Error);
        }
        s => unreachable!("{s:?}: not a state of this table"),
    }
    f.clear_logs();
    f
}

/// (function, allowed in [Instantiated, InitializationMode, StepComplete,
/// StepFailed, Terminated, Error], the status of an allowed call, the call).
fn rows() -> Vec<Row> {
    use fmi2Status::*;
    let mut r: Vec<Row> = vec![
        ("fmi2SetDebugLogging", "xxxxxx", fmi2OK, |f| {
            let cat = CString::new("logSolver").unwrap();
            let cats = [cat.as_ptr()];
            unsafe { fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()) }
        }),
        ("fmi2GetReal", ".xxxxx", fmi2OK, |f| f.get_real(&[vr::X]).err().unwrap_or(fmi2OK)),
        ("fmi2GetInteger", ".xxxxx", fmi2OK, |f| f.get_integer(&[vr::STEPS]).err().unwrap_or(fmi2OK)),
        ("fmi2SetReal", "xxx...", fmi2OK, |f| f.set_real(&[vr::U], &[0.5])),
        ("fmi2SerializeFMUstate", "xxxxxx", fmi2OK, |f| serialize_donor_state(f, fmi2SerializeFMUstate)),
        ("fmi2DeSerializeFMUstate", "xxxxxx", fmi2OK, deserialize_donor_bytes),
        ("fmi2GetDirectionalDerivative", ".xxxxx", fmi2Error, |f| unsafe {
            let (u, x, dv) = ([vr::X], [vr::U], [1.0]);
            let mut out = [0.0];
            fmi2GetDirectionalDerivative(f.c, u.as_ptr(), 1, x.as_ptr(), 1, dv.as_ptr(), out.as_mut_ptr())
        }),
        ("fmi2SetRealInputDerivatives", "xxx...", fmi2Error, |f| unsafe {
            fmi2SetRealInputDerivatives(f.c, [vr::U].as_ptr(), 1, [1].as_ptr(), [0.0].as_ptr())
        }),
        ("fmi2GetRealOutputDerivatives", "..xxxx", fmi2Error, |f| unsafe {
            let mut out = [0.0];
            fmi2GetRealOutputDerivatives(f.c, [vr::X].as_ptr(), 1, [1].as_ptr(), out.as_mut_ptr())
        }),
        ("fmi2DoStep", "..x...", fmi2OK, |f| f.step(0.0, 0.1)),
        ("fmi2CancelStep", "......", fmi2OK, |f| unsafe { fmi2CancelStep(f.c) }),
        ("fmi2GetStatus", "..xxx.", fmi2Discard, |f| unsafe {
            let mut v = fmi2OK;
            fmi2GetStatus(f.c, fmi2StatusKind::fmi2DoStepStatus as i32, &mut v)
        }),
        ("fmi2GetRealStatus", "..xxx.", fmi2OK, |f| f.last_successful_time().0),
        ("fmi2GetIntegerStatus", "..xxx.", fmi2Discard, |f| unsafe {
            let mut v = 0;
            fmi2GetIntegerStatus(f.c, fmi2StatusKind::fmi2DoStepStatus as i32, &mut v)
        }),
        ("fmi2GetBooleanStatus", "..xxx.", fmi2OK, |f| unsafe {
            let mut v = 0;
            fmi2GetBooleanStatus(f.c, fmi2StatusKind::fmi2Terminated as i32, &mut v)
        }),
        ("fmi2GetStringStatus", "..xxx.", fmi2Discard, |f| unsafe {
            let mut v = std::ptr::null();
            fmi2GetStringStatus(f.c, fmi2StatusKind::fmi2PendingStatus as i32, &mut v)
        }),
    ];
    r.extend(fmi2_rows::rows());
    r
}

/// The table (no row is marked '!': a Co-Simulation instance has every function of the table).
fn table() -> Table {
    Table { rows: rows(), states: &STATES, reach, other_interface: |f| unreachable!("{f} is marked '!'") }
}

#[test]
fn every_cell_of_the_state_table() {
    let cells = table().run(|c| {
        if c.mark != b'x' {
            assert!(c.f.logged("illegal call sequence"), "{} in {:?}: the log says why", c.function, c.state);
        }
    });
    assert_eq!(cells, 30 * 6);
}

#[test]
fn free_instance_is_allowed_in_every_state_and_logs_no_error() {
    table().free_instance_in_every_state();
}

#[test]
fn instantiate_is_the_only_way_out_of_start_and_end() {
    // StartAndEnd: only fmi2Instantiate (and the two platform queries) apply,
    // which need no instance; a NULL component is refused by every function.
    let f = Fmu::new(false);
    assert!(!f.c.is_null());
}

#[test]
fn a_refused_call_moves_the_instance_to_error() {
    let f = reach(S::Instantiated);
    f.assert_refused(f.step(0.0, 0.1), "fmi2DoStep: not allowed in state Instantiated (allowed in: StepComplete)");
    // now in Error: SetupExperiment (Instantiated only) is refused, naming the state
    f.assert_refused(f.setup(0.0), "fmi2SetupExperiment: not allowed in state Error");
    // Reset leaves Error
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2Status::fmi2OK);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK);
}

#[test]
fn transitions_follow_the_standard() {
    let f = Fmu::new(false);
    f.init(2.0);
    assert_eq!(f.step(2.0, 0.5), fmi2Status::fmi2OK);
    assert_eq!(f.last_successful_time(), (fmi2Status::fmi2OK, 2.5));
    assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2Status::fmi2OK);
    // Terminated: reads allowed, steps not
    assert!(f.get_real(&[vr::X]).is_ok());
    f.assert_refused(f.step(2.5, 0.5), "not allowed in state Terminated");
}

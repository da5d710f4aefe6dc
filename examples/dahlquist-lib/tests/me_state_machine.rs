//! Every cell of the FMI 2.0 Model Exchange state table (section 3.2.3) for one representative
//! call per row, in every reachable state of a Model Exchange instance: allowed calls are not
//! refused for their state; refused ones return fmi2Error and log the function, the state and
//! why; the Co-Simulation functions are refused in every state, naming the interface. The
//! expected table is written from the standard, independently of the layer's masks.
mod common;
#[path = "shared/fmi2_rows.rs"]
mod fmi2_rows;
#[path = "shared/state_table.rs"]
mod state_table;
use common::*;
use dahlquist::description::vr;
use dahlquist_lib::*;
use fmi2::ffi::*;
use state_table::{Row, Table, S};
use std::ffi::CString;

const STATES: [S; 6] =
    [S::Instantiated, S::InitializationMode, S::EventMode, S::ContinuousTimeMode, S::Terminated, S::Error];

/// Instantiated -> InitializationMode -> EventMode.
fn to_event_mode(f: &Fmu) {
    assert_eq!(f.setup(0.0), fmi2Status::fmi2OK);
    assert_eq!(f.enter(), fmi2Status::fmi2OK);
    assert_eq!(f.exit(), fmi2Status::fmi2OK);
}

/// A fresh Model Exchange instance in state `s`, log cleared.
fn reach(s: S) -> Fmu {
    let f = Fmu::new_model_exchange(false);
    match s {
        S::Instantiated => {}
        S::InitializationMode => {
            assert_eq!(f.setup(0.0), fmi2Status::fmi2OK);
            assert_eq!(f.enter(), fmi2Status::fmi2OK);
        }
        S::EventMode => to_event_mode(&f),
        S::ContinuousTimeMode => {
            to_event_mode(&f);
            assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2Status::fmi2OK);
        }
        S::Terminated => {
            to_event_mode(&f);
            assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2Status::fmi2OK);
        }
        S::Error => {
            to_event_mode(&f);
            assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2Error);
        }
        s => unreachable!("{s:?}: not a state of this table"),
    }
    f.clear_logs();
    f
}

/// (function, allowed in [Instantiated, InitializationMode, EventMode, ContinuousTimeMode,
/// Terminated, Error] ('x'), or '!' in none, refused as a Co-Simulation function; the status of
/// an allowed call; the call).
fn rows() -> Vec<Row> {
    use fmi2Status::*;
    let mut r: Vec<Row> = vec![
        ("fmi2SetDebugLogging", "xxxxxx", fmi2OK, |f| {
            let cat = CString::new("logEvents").unwrap();
            let cats = [cat.as_ptr()];
            unsafe { fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()) }
        }),
        ("fmi2GetReal", ".xxxxx", fmi2OK, |f| f.get_real(&[vr::X, vr::DER_X, vr::Z]).err().unwrap_or(fmi2OK)),
        ("fmi2GetInteger", ".xxxxx", fmi2OK, |f| f.get_integer(&[vr::STEPS, vr::EVENTS]).err().unwrap_or(fmi2OK)),
        // u is a continuous input: settable in Continuous-Time Mode too (note 4 of the table)
        ("fmi2SetReal", "xxxx..", fmi2OK, |f| f.set_real(&[vr::U], &[0.5])),
        ("fmi2GetDirectionalDerivative", ".xxxxx", fmi2Error, |f| unsafe {
            let (u, x, dv) = ([vr::DER_X], [vr::X], [1.0]);
            let mut out = [0.0];
            fmi2GetDirectionalDerivative(f.c, u.as_ptr(), 1, x.as_ptr(), 1, dv.as_ptr(), out.as_mut_ptr())
        }),
        // the Model Exchange functions
        ("fmi2EnterEventMode", "..xx..", fmi2OK, |f| unsafe { fmi2EnterEventMode(f.c) }),
        ("fmi2NewDiscreteStates", "..x...", fmi2OK, |f| unsafe {
            let mut info = fmi2EventInfo::default();
            fmi2NewDiscreteStates(f.c, &mut info)
        }),
        ("fmi2EnterContinuousTimeMode", "..x...", fmi2OK, |f| unsafe { fmi2EnterContinuousTimeMode(f.c) }),
        ("fmi2CompletedIntegratorStep", "...x..", fmi2OK, |f| unsafe {
            let (mut e, mut t) = (0, 0);
            fmi2CompletedIntegratorStep(f.c, 1, &mut e, &mut t)
        }),
        ("fmi2SetTime", "..xx..", fmi2OK, |f| unsafe { fmi2SetTime(f.c, 0.5) }),
        ("fmi2SetContinuousStates", "...x..", fmi2OK, |f| unsafe { fmi2SetContinuousStates(f.c, [0.7].as_ptr(), 1) }),
        ("fmi2GetEventIndicators", ".xxxxx", fmi2OK, |f| unsafe { fmi2GetEventIndicators(f.c, [0.0].as_mut_ptr(), 1) }),
        ("fmi2GetContinuousStates", ".xxxxx", fmi2OK, |f| unsafe {
            fmi2GetContinuousStates(f.c, [0.0].as_mut_ptr(), 1)
        }),
        ("fmi2GetDerivatives", "..xxxx", fmi2OK, |f| unsafe { fmi2GetDerivatives(f.c, [0.0].as_mut_ptr(), 1) }),
        ("fmi2GetNominalsOfContinuousStates", "x.xxxx", fmi2OK, |f| unsafe {
            fmi2GetNominalsOfContinuousStates(f.c, [0.0].as_mut_ptr(), 1)
        }),
        // the Co-Simulation functions: none in a Model Exchange instance
        ("fmi2DoStep", "!!!!!!", fmi2Error, |f| f.step(0.0, 0.1)),
        ("fmi2CancelStep", "!!!!!!", fmi2Error, |f| unsafe { fmi2CancelStep(f.c) }),
        ("fmi2GetStatus", "!!!!!!", fmi2Error, |f| unsafe {
            let mut v = fmi2OK;
            fmi2GetStatus(f.c, fmi2StatusKind::fmi2DoStepStatus as i32, &mut v)
        }),
        ("fmi2GetRealStatus", "!!!!!!", fmi2Error, |f| f.last_successful_time().0),
        ("fmi2GetBooleanStatus", "!!!!!!", fmi2Error, |f| unsafe {
            let mut v = 0;
            fmi2GetBooleanStatus(f.c, fmi2StatusKind::fmi2Terminated as i32, &mut v)
        }),
        ("fmi2SetRealInputDerivatives", "!!!!!!", fmi2Error, |f| unsafe {
            fmi2SetRealInputDerivatives(f.c, [vr::U].as_ptr(), 1, [1].as_ptr(), [0.0].as_ptr())
        }),
        ("fmi2GetRealOutputDerivatives", "!!!!!!", fmi2Error, |f| unsafe {
            let mut out = [0.0];
            fmi2GetRealOutputDerivatives(f.c, [vr::X].as_ptr(), 1, [1].as_ptr(), out.as_mut_ptr())
        }),
    ];
    r.extend(fmi2_rows::rows());
    r
}

fn table() -> Table {
    Table {
        rows: rows(),
        states: &STATES,
        reach,
        other_interface: |fname| {
            format!("{fname}: a Co-Simulation function, but this instance was instantiated for Model Exchange")
        },
    }
}

#[test]
fn every_cell_of_the_model_exchange_state_table() {
    let table = table();
    let cells = table.run(|c| {
        if c.mark == b'.' {
            let (fname, s, f) = (c.function, c.state, c.f);
            assert!(f.logged("illegal call sequence"), "{fname} in {s:?}: the log says why");
            // the allowed states named are Model Exchange states only
            assert!(!f.logged("StepComplete"), "{fname} in {s:?}: {:#?}", f.logs());
        }
    });
    assert_eq!(cells, table.rows.len() * 6);
}

#[test]
fn free_instance_is_allowed_in_every_state_and_logs_no_error() {
    table().free_instance_in_every_state();
}

#[test]
fn exit_initialization_enters_event_mode_and_the_event_loop_runs() {
    let f = Fmu::new_model_exchange(false);
    assert_eq!(f.set_real(&[vr::EVENT_PERIOD], &[0.25]), fmi2Status::fmi2OK);
    to_event_mode(&f);
    let mut info = fmi2EventInfo::default();
    assert_eq!(unsafe { fmi2NewDiscreteStates(f.c, &mut info) }, fmi2Status::fmi2OK);
    assert_eq!((info.newDiscreteStatesNeeded, info.terminateSimulation), (0, 0));
    assert_eq!((info.nextEventTimeDefined, info.nextEventTime), (1, 0.25));
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2Status::fmi2OK);
    // the derivative at x = 1, k = 1, u = 0 and the indicator x - level
    let mut dx = [0.0];
    assert_eq!(unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 1) }, fmi2Status::fmi2OK);
    assert_eq!(dx, [-1.0]);
    assert_eq!(unsafe { fmi2SetContinuousStates(f.c, [0.25].as_ptr(), 1) }, fmi2Status::fmi2OK);
    assert_eq!(unsafe { fmi2SetTime(f.c, 0.25) }, fmi2Status::fmi2OK);
    let mut z = [0.0];
    assert_eq!(unsafe { fmi2GetEventIndicators(f.c, z.as_mut_ptr(), 1) }, fmi2Status::fmi2OK);
    assert_eq!(z, [0.25 - 0.5]);
    // the getters see the state, its derivative and the indicator
    assert_eq!(f.get_real(&[vr::X, vr::DER_X, vr::Z, vr::TIME]).unwrap(), vec![0.25, -0.25, -0.25, 0.25]);
    // at the time event (and the crossing): two events counted
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, fmi2Status::fmi2OK);
    assert_eq!(unsafe { fmi2NewDiscreteStates(f.c, &mut info) }, fmi2Status::fmi2OK);
    assert_eq!((info.nextEventTimeDefined, info.nextEventTime), (1, 0.5));
    assert_eq!(f.get_integer(&[vr::EVENTS]).unwrap(), vec![2]);
}

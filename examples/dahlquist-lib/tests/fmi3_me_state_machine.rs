//! Every cell of the FMI 3.0 Model Exchange state machine (section 3.2) for the functions of a
//! Model Exchange instance, in every reachable state: allowed calls are not refused for their
//! state; refused ones return fmi3Error and log the function, the state and why (and move the
//! instance to Terminated, 2.3.1); fmi3DoStep is refused in every state, naming the interface.
//! The expected table is written from the standard, independently of the layer's masks.
#[path = "fmi3/common.rs"]
mod common;
#[path = "shared/state_table.rs"]
mod state_table;
use common::*;
use dahlquist::description::vr;
use dahlquist_lib::*;
use fmi3::ffi::*;
use state_table::{Row, Table, S};

const STATES: [S; 6] =
    [S::Instantiated, S::InitializationMode, S::EventMode, S::ContinuousTimeMode, S::Terminated, S::Failed];

fn reach(s: S) -> Fmu {
    let f = Fmu::new_model_exchange(true);
    let to_event = |f: &Fmu| {
        assert_eq!(f.enter(0.0), fmi3OK);
        assert_eq!(f.exit(), fmi3OK);
    };
    match s {
        S::Instantiated => {}
        S::InitializationMode => assert_eq!(f.enter(0.0), fmi3OK),
        S::EventMode => to_event(&f),
        S::ContinuousTimeMode => {
            to_event(&f);
            assert_eq!(unsafe { fmi3EnterContinuousTimeMode(f.c) }, fmi3OK);
        }
        S::Terminated => {
            to_event(&f);
            assert_eq!(f.terminate(), fmi3OK);
        }
        S::Failed => {
            to_event(&f);
            assert_eq!(f.step(0.0, 0.1).status, fmi3Error);
        }
        s => unreachable!("{s:?}: not a state of this table"),
    }
    f.clear_logs();
    f
}

/// (function, allowed in [Instantiated, InitializationMode, EventMode, ContinuousTimeMode,
/// Terminated, Terminated after an error] ('x'), '!' refused as a Co-Simulation function in
/// every state; the status of an allowed call; the call).
fn rows() -> Vec<Row> {
    vec![
        ("fmi3EnterInitializationMode", "x.....", fmi3OK, |f| f.enter(0.0)),
        ("fmi3ExitInitializationMode", ".x....", fmi3OK, |f| f.exit()),
        ("fmi3EnterEventMode", "...x..", fmi3OK, |f| unsafe { fmi3EnterEventMode(f.c) }),
        ("fmi3Terminate", "..xx..", fmi3OK, |f| f.terminate()),
        ("fmi3Reset", "xxxxxx", fmi3OK, |f| f.reset()),
        ("fmi3GetFloat64", "xxxxxx", fmi3OK, |f| f.get_float64(&[vr::X, vr::DER_X, vr::Z]).err().unwrap_or(fmi3OK)),
        // u: a continuous input, settable in Continuous-Time Mode too
        ("fmi3SetFloat64", "xxxx..", fmi3OK, |f| f.set_float64(&[vr::U], &[0.5])),
        // logEvery: a tunable parameter, not in Continuous-Time Mode
        ("fmi3SetInt32", "xxx...", fmi3OK, |f| f.set_int32(&[vr::LOG_EVERY], &[2])),
        ("fmi3SetBoolean", "xxx...", fmi3OK, |f| f.set_boolean(&[vr::PANIC_ON_STEP], &[false])),
        ("fmi3GetFMUState", "xxxxxx", fmi3OK, |f| {
            let mut s: fmi3FMUState = std::ptr::null_mut();
            let st = unsafe { fmi3GetFMUState(f.c, &mut s) };
            if !s.is_null() {
                unsafe { fmi3FreeFMUState(f.c, &mut s) };
            }
            st
        }),
        ("fmi3UpdateDiscreteStates", "..x...", fmi3OK, |f| unsafe {
            let (mut a, mut b, mut c, mut d, mut e, mut t) = (false, false, false, false, false, 0.0);
            fmi3UpdateDiscreteStates(f.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t)
        }),
        ("fmi3EnterContinuousTimeMode", "..x...", fmi3OK, |f| unsafe { fmi3EnterContinuousTimeMode(f.c) }),
        ("fmi3CompletedIntegratorStep", "...x..", fmi3OK, |f| unsafe {
            let (mut a, mut b) = (false, false);
            fmi3CompletedIntegratorStep(f.c, true, &mut a, &mut b)
        }),
        ("fmi3SetTime", "..xx..", fmi3OK, |f| unsafe { fmi3SetTime(f.c, 0.5) }),
        ("fmi3SetContinuousStates", "...x..", fmi3OK, |f| unsafe { fmi3SetContinuousStates(f.c, [0.7].as_ptr(), 1) }),
        ("fmi3GetContinuousStateDerivatives", ".xxxxx", fmi3OK, |f| unsafe {
            fmi3GetContinuousStateDerivatives(f.c, [0.0].as_mut_ptr(), 1)
        }),
        ("fmi3GetEventIndicators", ".xxxxx", fmi3OK, |f| unsafe { fmi3GetEventIndicators(f.c, [0.0].as_mut_ptr(), 1) }),
        ("fmi3GetContinuousStates", ".xxxxx", fmi3OK, |f| unsafe {
            fmi3GetContinuousStates(f.c, [0.0].as_mut_ptr(), 1)
        }),
        ("fmi3GetNominalsOfContinuousStates", ".xxxxx", fmi3OK, |f| unsafe {
            fmi3GetNominalsOfContinuousStates(f.c, [0.0].as_mut_ptr(), 1)
        }),
        ("fmi3GetNumberOfContinuousStates", "xxxxxx", fmi3OK, |f| unsafe {
            let mut n = 0;
            let st = fmi3GetNumberOfContinuousStates(f.c, &mut n);
            assert!(st != fmi3OK || n == 1);
            st
        }),
        ("fmi3GetNumberOfEventIndicators", "xxxxxx", fmi3OK, |f| unsafe {
            let mut n = 0;
            let st = fmi3GetNumberOfEventIndicators(f.c, &mut n);
            assert!(st != fmi3OK || n == 1);
            st
        }),
        ("fmi3DoStep", "!!!!!!", fmi3Error, |f| f.step(0.0, 0.1).status),
    ]
}

#[test]
fn every_cell_of_the_model_exchange_state_machine() {
    let table = Table {
        rows: rows(),
        states: &STATES,
        reach,
        other_interface: |fname| {
            format!("{fname}: a Co-Simulation function, but this instance was instantiated for Model Exchange")
        },
    };
    let cells = table.run(|c| {
        let (fname, s, f) = (c.function, c.state, c.f);
        if c.mark == b'.' {
            assert!(!f.logged("StepMode"), "{fname} in {s:?}: Model Exchange states only: {:#?}", f.logs());
        }
        if c.status == fmi3Error {
            // an error moves the instance to Terminated (2.3.1)
            f.clear_logs();
            f.assert_refused(
                unsafe { fmi3EnterContinuousTimeMode(f.c) },
                "fmi3EnterContinuousTimeMode: not allowed in state Terminated",
            );
        }
    });
    assert_eq!(cells, table.rows.len() * 6);
}

#[test]
fn a_co_simulation_state_is_refused_by_a_model_exchange_instance() {
    let cs = Fmu::new(false);
    cs.init(0.0);
    let s = cs.get_state();
    let me = reach(S::EventMode);
    me.assert_refused(
        unsafe { fmi3SetFMUState(me.c, s) },
        "taken in state StepMode, which a Model Exchange instance has not",
    );
    let bytes = cs.serialize(s);
    let (st, _) = me.deserialize(&bytes);
    assert_eq!(st, fmi3Error);
    assert!(me.logged("serialized FMU state refused"));
    cs.free_state(s);
}

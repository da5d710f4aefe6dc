//! The rows the FMI 2.0 Model Exchange (3.2.3) and Co-Simulation (4.2.4) state tables give
//! alike, over the columns [Instantiated, InitializationMode, the two running states (EventMode
//! and ContinuousTimeMode; StepComplete and StepFailed), Terminated, Error]: both tables
//! (tests/state_machine.rs, tests/me_state_machine.rs) take them.
use crate::state_table::{free_donor_state, set_donor_state, size_donor_state, take_state, Row};
use dahlquist::description::vr;
use dahlquist_lib::*;
use fmi2::ffi::*;

pub fn rows() -> Vec<Row> {
    use fmi2Status::*;
    vec![
        ("fmi2SetupExperiment", "x.....", fmi2OK, |f| f.setup(0.0)),
        ("fmi2EnterInitializationMode", "x.....", fmi2OK, |f| f.enter()),
        ("fmi2ExitInitializationMode", ".x....", fmi2OK, |f| f.exit()),
        ("fmi2Terminate", "..xx..", fmi2OK, |f| unsafe { fmi2Terminate(f.c) }),
        ("fmi2Reset", "xxxxxx", fmi2OK, |f| unsafe { fmi2Reset(f.c) }),
        ("fmi2GetBoolean", ".xxxxx", fmi2OK, |f| f.get_boolean(&[vr::PANIC_ON_STEP]).err().unwrap_or(fmi2OK)),
        ("fmi2GetString", ".xxxxx", fmi2OK, |f| f.get_string(&[vr::LABEL]).err().unwrap_or(fmi2OK)),
        // logEvery is a tunable parameter: not in Continuous-Time Mode
        ("fmi2SetInteger", "xxx...", fmi2OK, |f| f.set_integer(&[vr::LOG_EVERY], &[2])),
        ("fmi2SetBoolean", "xxx...", fmi2OK, |f| f.set_boolean(&[vr::PANIC_ON_STEP], &[false])),
        // per-variable permissions are tested apart; nvr = 0 isolates the state rule
        ("fmi2SetString", "xxx...", fmi2OK, |f| f.set_string(&[], &[])),
        ("fmi2GetFMUstate", "xxxxxx", fmi2OK, |f| take_state(f, fmi2GetFMUstate)),
        ("fmi2SetFMUstate", "xxxxxx", fmi2OK, |f| set_donor_state(f, fmi2SetFMUstate)),
        ("fmi2FreeFMUstate", "xxxxxx", fmi2OK, |f| free_donor_state(f, fmi2FreeFMUstate)),
        ("fmi2SerializedFMUstateSize", "xxxxxx", fmi2OK, |f| size_donor_state(f, fmi2SerializedFMUstateSize)),
    ]
}

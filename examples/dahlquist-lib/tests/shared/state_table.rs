//! What the four state-table tests (FMI 2.0 and 3.0, Co-Simulation and Model Exchange) share,
//! compiled into each against its version's harness `common` (`Fmu`, `Status`, `State`): a
//! table of rows, every cell run on a fresh instance in its state with the checks every table
//! makes, and the FMU-state donor of the FMU-state rows.
#![allow(dead_code)]
use crate::common::{Byte, Fmu, State, Status};
use fmi2::testing::Message;
use std::ffi::c_void;

/// The states the tables visit (each table lists its own), in the standards' names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum S {
    Instantiated,
    InitializationMode,
    /// Model Exchange.
    EventMode,
    /// Model Exchange.
    ContinuousTimeMode,
    /// FMI 2.0 Co-Simulation.
    StepComplete,
    /// FMI 2.0 Co-Simulation.
    StepFailed,
    /// FMI 3.0 Co-Simulation.
    StepMode,
    Terminated,
    /// FMI 2.0: entered by an fmi2Error.
    Error,
    /// FMI 3.0: Terminated, entered by an fmi3Error (2.3.1).
    Failed,
}

/// One row: the function; its mark in each state ('x' allowed, '.' refused for the state, '!'
/// refused in every state as a function of the other interface); the status of an allowed
/// call; the call.
pub type Row = (&'static str, &'static str, Status, fn(&Fmu) -> Status);

/// One cell as run: the row's function, the state, its mark, the row's status of an allowed
/// call, the instance after the call and the call's status.
pub struct Cell<'a> {
    pub function: &'static str,
    pub state: S,
    pub mark: u8,
    pub ok: Status,
    pub f: &'a Fmu,
    pub status: Status,
}

impl Cell<'_> {
    /// The log line of a call refused for its state: the function and the state as the layer
    /// names it (FMI 3.0's `Failed`, Terminated by an fmi3Error (2.3.1), is `Terminated`).
    pub fn refusal(&self) -> String {
        let state = format!("{:?}", self.state);
        let state = if state == "Failed" { "Terminated" } else { &state };
        format!("{}: not allowed in state {state}", self.function)
    }
}

/// A state table: its rows over its states.
pub struct Table {
    pub rows: Vec<Row>,
    pub states: &'static [S],
    /// A fresh instance in a state, log cleared.
    pub reach: fn(S) -> Fmu,
    /// The log line of a '!' cell of the function.
    pub other_interface: fn(&str) -> String,
}

impl Table {
    /// Runs every cell: an allowed call is not refused for its state and returns the row's
    /// status; a refused one returns the error status and logs the refusal; then `more(cell)`,
    /// the table's own checks. The number of cells run.
    pub fn run(&self, mut more: impl FnMut(&Cell)) -> usize {
        let mut cells = 0;
        for &(function, allowed, ok, call) in &self.rows {
            for (i, &state) in self.states.iter().enumerate() {
                let f = (self.reach)(state);
                let status = call(&f);
                let cell = Cell { function, state, mark: allowed.as_bytes()[i], ok, f: &f, status };
                match cell.mark {
                    b'x' => {
                        assert!(
                            !f.logged(&cell.refusal()),
                            "{function} in {state:?} must be allowed; log: {:#?}",
                            f.logs()
                        );
                        assert_eq!(status, ok, "{function} in {state:?}; log: {:#?}", f.logs());
                    }
                    b'!' => f.assert_refused(status, &(self.other_interface)(function)),
                    _ => f.assert_refused(status, &cell.refusal()),
                }
                more(&cell);
                cells += 1;
            }
        }
        cells
    }

    /// fmi2FreeInstance / fmi3FreeInstance in every state: allowed, no error logged.
    pub fn free_instance_in_every_state(&self) {
        for &s in self.states {
            let logs = (self.reach)(s).free();
            assert!(logs.iter().all(|r| !r.is_error()), "{s:?}: {logs:#?}");
        }
    }
}

/// An exported fmi2/fmi3 FMU-state function taking a pointer to a state (Get, Free).
pub type StateOut = unsafe extern "C" fn(*mut c_void, *mut State) -> Status;

/// The status `body` returns for a snapshot of another instance of the same interface as `f`
/// (the donor), which frees it unless `body` says it did.
fn with_donor_state(f: &Fmu, body: impl FnOnce(State) -> (Status, bool)) -> Status {
    let donor = f.sibling();
    let s = donor.get_state();
    let (status, freed) = body(s);
    if !freed {
        donor.free_state(s);
    }
    status
}

/// The FMU-state rows' calls. `get` (fmi2GetFMUstate / fmi3GetFMUState) into a new snapshot,
/// which a sibling frees.
pub fn take_state(f: &Fmu, get: StateOut) -> Status {
    let mut s: State = std::ptr::null_mut();
    let st = unsafe { get(f.c, &mut s) };
    if !s.is_null() {
        f.sibling().free_state(s);
    }
    st
}

/// `set` (fmi2SetFMUstate / fmi3SetFMUState) to a donor's snapshot.
pub fn set_donor_state(f: &Fmu, set: unsafe extern "C" fn(*mut c_void, State) -> Status) -> Status {
    with_donor_state(f, |s| (unsafe { set(f.c, s) }, false))
}

/// `free` (fmi2FreeFMUstate / fmi3FreeFMUState) of a donor's snapshot.
pub fn free_donor_state(f: &Fmu, free: StateOut) -> Status {
    with_donor_state(f, |mut s| {
        let st = unsafe { free(f.c, &mut s) };
        (st, s.is_null())
    })
}

/// `size` (fmi2SerializedFMUstateSize / fmi3SerializedFMUStateSize) of a donor's snapshot.
pub fn size_donor_state(f: &Fmu, size: unsafe extern "C" fn(*mut c_void, State, *mut usize) -> Status) -> Status {
    with_donor_state(f, |s| {
        let mut n = 0;
        (unsafe { size(f.c, s, &mut n) }, false)
    })
}

/// `serialize` (fmi2SerializeFMUstate / fmi3SerializeFMUState) of a donor's snapshot into 4 KiB.
pub fn serialize_donor_state(
    f: &Fmu,
    serialize: unsafe extern "C" fn(*mut c_void, State, *mut Byte, usize) -> Status,
) -> Status {
    with_donor_state(f, |s| {
        let mut buf = vec![0u8; 4096];
        (unsafe { serialize(f.c, s, buf.as_mut_ptr() as *mut Byte, buf.len()) }, false)
    })
}

/// The harness's deserialize (fmi2DeSerializeFMUstate / fmi3DeserializeFMUState) of a donor's
/// serialized snapshot.
pub fn deserialize_donor_bytes(f: &Fmu) -> Status {
    let donor = f.sibling();
    let s = donor.get_state();
    let bytes = donor.serialize(s);
    donor.free_state(s);
    let (st, s2) = f.deserialize(&bytes);
    if !s2.is_null() {
        donor.free_state(s2);
    }
    st
}

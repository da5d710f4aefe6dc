//! FMU state: get/set/free a heap snapshot of an instance (values, model, times, state), and
//! its serialization, framed as the fmi2 layer frames its own ([`fmi2::snapshot::encode`]):
//! magic `fmi3STAT`, format version, FNV-1a hash of the instantiation token (which tells one
//! FMU's states from another's, and an FMI 3.0 state from an FMI 2.0 one), payload length and
//! checksum, then the snapshot in postcard. Truncated, corrupt, foreign or other-version
//! buffers are refused with a log line. f64 values round-trip bit for bit, so a restored state
//! continues bit-identically.
//!
//! # Safety
//! As in [`crate::api`]: pointer arguments as the FMI 3.0 standard says.
#![allow(clippy::missing_safety_doc)]

use crate::ffi::*;
use crate::instance::{guard_of, Instance};
use crate::state::{self, State};
use fmi2::access::values_fit;
use fmi2::snapshot::{taken_in, CoreSnapshot, FmuStates, StateBoxes};
use fmi2::Model;

const MAGIC: [u8; 8] = *b"fmi3STAT";
/// Bump when the snapshot layout changes.
pub const FORMAT_VERSION: u32 = 2;
/// First word of a live in-memory snapshot ("fmi3SNAP").
const BOX_MAGIC: u64 = u64::from_le_bytes(*b"fmi3SNAP");

/// An FMI 3.0 FMU state: the state, the shared [`CoreSnapshot`], the stop time and the flags.
#[derive(Clone)]
pub struct Snapshot<M> {
    state: State,
    core: CoreSnapshot<M>,
    stop_time: Option<f64>,
    terminate_simulation: bool,
    failed: bool,
}

// The serialized payload, field after field (format version 2).
fmi2::snapshot_payload! {
    Snapshot { state: own, values: core, model: core, start_time: core, stop_time: own, time: core,
        last_successful_time: core, terminate_simulation: own, failed: own, dirty: core, terminate_reason: core }
}

impl<M: Model> FmuStates<M> for Instance<M> {
    type Snapshot = Snapshot<M>;
    const STATE_MAGIC: [u8; 8] = MAGIC;
    const STATE_FORMAT: u32 = FORMAT_VERSION;

    fn boxes(&self) -> StateBoxes {
        StateBoxes { magic: BOX_MAGIC, hash: self.layout.token_hash, arg: "FMUState", pointer_type: "fmi3FMUState*" }
    }
    fn take(&self) -> Snapshot<M> {
        Snapshot {
            state: self.state,
            core: CoreSnapshot::take(&self.core),
            stop_time: self.stop_time,
            terminate_simulation: self.terminate_simulation,
            failed: self.failed,
        }
    }
    fn fits(&self, snap: &Snapshot<M>) -> bool {
        values_fit(self.core.md, &snap.core.values) && snap.state != State::StartAndEnd
    }
    fn check_interface(&self, snap: &Snapshot<M>) -> Result<(), String> {
        use fmi2::state::MachineState;
        let states = state::states_of(self.core.interface());
        taken_in(snap.state.name(), self.core.interface(), states.contains(snap.state))
    }
    fn restore(&mut self, snap: &Snapshot<M>) {
        self.state = snap.state;
        snap.core.restore(&mut self.core);
        self.stop_time = snap.stop_time;
        self.terminate_simulation = snap.terminate_simulation;
        self.failed = snap.failed;
    }
}

fmi2::fmu_state_functions! {
    guard: guard_of, instance: fmi3Instance, status: fmi3Status, state: fmi3FMUState, byte: fmi3Byte;
    mask: state::FMU_STATE;
    names: "fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState",
        "fmi3SerializedFMUStateSize", "fmi3SerializeFMUState", "fmi3DeserializeFMUState";
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2::snapshot::{decode, encode};
    use fmi2::Values;
    use serde::Serialize;

    /// The payload as format version 2 writes it: one flat struct.
    #[derive(Serialize)]
    struct FlatV2 {
        state: State,
        values: Values,
        model: String,
        start_time: f64,
        stop_time: Option<f64>,
        time: f64,
        last_successful_time: f64,
        terminate_simulation: bool,
        failed: bool,
        dirty: bool,
        terminate_reason: Option<String>,
    }

    #[test]
    fn the_payload_keeps_the_layout_of_format_version_2() {
        let values = Values {
            real: vec![1.5, -0.0],
            integer: vec![-3, 7],
            boolean: vec![true, false],
            string: vec!["a".into(), "".into()],
        };
        let core = CoreSnapshot {
            values: values.clone(),
            model: "m".to_string(),
            start_time: 0.25,
            time: 1.0,
            last_successful_time: 0.75,
            dirty: true,
            terminate_reason: None,
        };
        let snap = Snapshot {
            state: State::Terminated,
            core,
            stop_time: Some(9.0),
            terminate_simulation: true,
            failed: false,
        };
        let flat = FlatV2 {
            state: State::Terminated,
            values,
            model: "m".to_string(),
            start_time: 0.25,
            stop_time: Some(9.0),
            time: 1.0,
            last_successful_time: 0.75,
            terminate_simulation: true,
            failed: false,
            dirty: true,
            terminate_reason: None,
        };
        let bytes = fmi2_postcard(&snap);
        assert_eq!(bytes, fmi2_postcard(&flat));
        let back: Snapshot<String> =
            decode(&MAGIC, FORMAT_VERSION, 7, &encode(&MAGIC, FORMAT_VERSION, 7, &snap).unwrap()).unwrap();
        assert_eq!(fmi2_postcard(&back), bytes);
    }

    /// The payload bytes (fmi3 has no postcard of its own: the framing's payload).
    fn fmi2_postcard<T: Serialize>(v: &T) -> Vec<u8> {
        encode(&MAGIC, FORMAT_VERSION, 7, v).unwrap()[fmi2::snapshot::HEADER_LEN..].to_vec()
    }
}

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
use crate::instance::{guard, Instance};
use crate::state::{self, State};
use fmi2::access::values_fit;
use fmi2::instance::slice;
use fmi2::snapshot::{decode, encode};
use fmi2::{Model, Values};
use serde::{Deserialize, Serialize};

const MAGIC: [u8; 8] = *b"fmi3STAT";
/// Bump when the snapshot layout changes.
pub const FORMAT_VERSION: u32 = 1;
/// First word of a live in-memory snapshot ("fmi3SNAP").
const BOX_MAGIC: u64 = u64::from_le_bytes(*b"fmi3SNAP");

#[derive(Clone, Serialize, Deserialize)]
pub(crate) struct Snapshot<M> {
    state: State,
    values: Values,
    model: M,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    last_successful_time: f64,
    terminate_simulation: bool,
    failed: bool,
    dirty: bool,
}

/// What an `fmi3FMUState` points to.
#[repr(C)]
pub(crate) struct StateBox<M> {
    magic: u64,
    token_hash: u64,
    snap: Snapshot<M>,
}

impl<M: Model> Snapshot<M> {
    fn take(inst: &Instance<M>) -> Self {
        Snapshot {
            state: inst.state,
            values: inst.values.clone(),
            model: inst.model.clone(),
            start_time: inst.start_time,
            stop_time: inst.stop_time,
            time: inst.time,
            last_successful_time: inst.last_successful_time,
            terminate_simulation: inst.terminate_simulation,
            failed: inst.failed,
            dirty: inst.dirty,
        }
    }

    fn restore(&self, inst: &mut Instance<M>) {
        inst.state = self.state;
        inst.values = self.values.clone();
        inst.model = self.model.clone();
        inst.start_time = self.start_time;
        inst.stop_time = self.stop_time;
        inst.time = self.time;
        inst.last_successful_time = self.last_successful_time;
        inst.terminate_simulation = self.terminate_simulation;
        inst.failed = self.failed;
        inst.dirty = self.dirty;
    }
}

/// Our snapshot behind `s`, checked to be one of this FMU's.
unsafe fn state_box<'a, M: Model>(inst: &Instance<M>, s: fmi3FMUState) -> Result<&'a mut StateBox<M>, String> {
    if s.is_null() {
        return Err("argument FMUState is NULL".to_string());
    }
    let b = &mut *(s as *mut StateBox<M>);
    if b.magic != BOX_MAGIC || b.token_hash != inst.layout.token_hash {
        return Err("FMUState is not an FMU state of this FMU (or was freed)".to_string());
    }
    Ok(b)
}

fn new_box<M: Model>(inst: &Instance<M>, snap: Snapshot<M>) -> fmi3FMUState {
    Box::into_raw(Box::new(StateBox { magic: BOX_MAGIC, token_hash: inst.layout.token_hash, snap })) as fmi3FMUState
}

/// The snapshot in `bytes`, or why it is refused.
fn deserialize<M: Model>(inst: &Instance<M>, bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let snap: Snapshot<M> = decode(&MAGIC, FORMAT_VERSION, inst.layout.token_hash, bytes)?;
    if !values_fit(inst.md, &snap.values) || snap.state == State::StartAndEnd {
        return Err("serialized FMU state refused: its values do not fit this FMU's variables".to_string());
    }
    Ok(snap)
}

/// `fmi3GetFMUState`: a copy of the instance (a new one, or the given one updated in place).
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
    guard::<M>(c, "fmi3GetFMUState", state::FMU_STATE, |inst| {
        inst.log.call(|| "fmi3GetFMUState".to_string());
        if s.is_null() {
            return Err("argument FMUState is NULL".to_string());
        }
        let snap = Snapshot::take(inst);
        if (*s).is_null() {
            *s = new_box(inst, snap);
        } else {
            // a non-NULL *FMUState is updated in place
            state_box(inst, *s)?.snap = snap;
        }
        Ok(fmi3Status::fmi3OK)
    })
}

/// `fmi3SetFMUState`: the instance as it was when the state was taken.
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
    guard::<M>(c, "fmi3SetFMUState", state::FMU_STATE, |inst| {
        inst.log.call(|| "fmi3SetFMUState".to_string());
        let b = state_box(inst, s)?;
        b.snap.restore(inst);
        Ok(fmi3Status::fmi3OK)
    })
}

/// `fmi3FreeFMUState` (a NULL state is ignored).
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
    guard::<M>(c, "fmi3FreeFMUState", state::FMU_STATE, |inst| {
        inst.log.call(|| "fmi3FreeFMUState".to_string());
        if s.is_null() {
            return Err("argument FMUState is NULL".to_string());
        }
        if (*s).is_null() {
            return Ok(fmi3Status::fmi3OK);
        }
        let b = state_box(inst, *s)?;
        b.magic = 0;
        drop(Box::from_raw(b as *mut StateBox<M>));
        *s = std::ptr::null_mut();
        Ok(fmi3Status::fmi3OK)
    })
}

/// `fmi3SerializedFMUStateSize`: the length of the serialized form (module doc).
pub unsafe fn serialized_fmu_state_size<M: Model>(c: fmi3Instance, s: fmi3FMUState, size: *mut usize) -> fmi3Status {
    guard::<M>(c, "fmi3SerializedFMUStateSize", state::FMU_STATE, |inst| {
        if size.is_null() {
            return Err("argument size is NULL".to_string());
        }
        let b = state_box(inst, s)?;
        *size = encode(&MAGIC, FORMAT_VERSION, inst.layout.token_hash, &b.snap)?.len();
        Ok(fmi3Status::fmi3OK)
    })
}

/// `fmi3SerializeFMUState`: the state in the serialized form (module doc).
pub unsafe fn serialize_fmu_state<M: Model>(c: fmi3Instance, s: fmi3FMUState, buf: *mut fmi3Byte, size: usize) -> fmi3Status {
    guard::<M>(c, "fmi3SerializeFMUState", state::FMU_STATE, |inst| {
        let b = state_box(inst, s)?;
        let bytes = encode(&MAGIC, FORMAT_VERSION, inst.layout.token_hash, &b.snap)?;
        if buf.is_null() {
            return Err("argument serializedState is NULL".to_string());
        }
        if size < bytes.len() {
            return Err(format!("buffer of {size} bytes, the state needs {} (fmi3SerializedFMUStateSize)", bytes.len()));
        }
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf, bytes.len());
        Ok(fmi3Status::fmi3OK)
    })
}

/// `fmi3DeserializeFMUState`: a state from its serialized form, checked (magic, version, this
/// FMU's token, length, checksum, fitting values) before it is used.
pub unsafe fn deserialize_fmu_state<M: Model>(c: fmi3Instance, buf: *const fmi3Byte, size: usize, s: *mut fmi3FMUState) -> fmi3Status {
    guard::<M>(c, "fmi3DeserializeFMUState", state::FMU_STATE, |inst| {
        if s.is_null() {
            return Err("argument FMUState is NULL".to_string());
        }
        if buf.is_null() {
            return Err("argument serializedState is NULL".to_string());
        }
        let bytes = slice(buf, size, "serializedState")?;
        let snap = deserialize(inst, bytes)?;
        if (*s).is_null() {
            *s = new_box(inst, snap);
        } else {
            state_box(inst, *s)?.snap = snap;
        }
        Ok(fmi3Status::fmi3OK)
    })
}

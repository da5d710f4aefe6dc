//! FMU state: get/set/free a heap snapshot of an instance (values, model,
//! times, state), and its serialization.
//!
//! Serialized form (little endian): magic `fmi2STAT` (8 bytes, the layer's own,
//! the same for every FMU), format version (u32), FNV-1a hash of the FMU's GUID
//! (u64, which tells one FMU's states from another's), payload length (u64),
//! FNV-1a checksum of the payload (u64), then the payload: the snapshot in postcard.
//! A buffer that is truncated, corrupt, of another version or of another FMU
//! is refused with a log line. f64 values round-trip bit for bit, so a
//! restored state continues bit-identically.
//!
//! # Safety
//! As in [`crate::api`]: pointer arguments as the FMI 2.0 standard says.
#![allow(clippy::missing_safety_doc)]

use crate::access::values_fit;
use crate::ffi::*;
use crate::instance::{fnv1a, guard, slice, Instance};
use crate::model::{Model, Values};
use crate::state::{self, State};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

const MAGIC: [u8; 8] = *b"fmi2STAT";
/// Bump when the snapshot layout changes.
pub const FORMAT_VERSION: u32 = 1;
/// Length of the serialized header: magic, version, GUID hash, payload length, checksum.
pub const HEADER_LEN: usize = 8 + 4 + 8 + 8 + 8;
/// First word of a live in-memory snapshot ("fmi2SNAP").
const BOX_MAGIC: u64 = u64::from_le_bytes(*b"fmi2SNAP");

#[derive(Clone, Serialize, Deserialize)]
pub(crate) struct Snapshot<M> {
    state: State,
    values: Values,
    model: M,
    start_time: f64,
    time: f64,
    last_successful_time: f64,
    terminated: bool,
    dirty: bool,
}

/// What an `fmi2FMUstate` points to.
#[repr(C)]
pub(crate) struct StateBox<M> {
    magic: u64,
    guid_hash: u64,
    snap: Snapshot<M>,
}

impl<M: Model> Snapshot<M> {
    fn take(inst: &Instance<M>) -> Self {
        Snapshot {
            state: inst.state,
            values: inst.values.clone(),
            model: inst.model.clone(),
            start_time: inst.start_time,
            time: inst.time,
            last_successful_time: inst.last_successful_time,
            terminated: inst.terminated,
            dirty: inst.dirty,
        }
    }

    fn restore(&self, inst: &mut Instance<M>) {
        inst.state = self.state;
        inst.values = self.values.clone();
        inst.model = self.model.clone();
        inst.start_time = self.start_time;
        inst.time = self.time;
        inst.last_successful_time = self.last_successful_time;
        inst.terminated = self.terminated;
        inst.dirty = self.dirty;
    }
}

/// Our snapshot behind `s`, checked to be one of this FMU's.
unsafe fn state_box<'a, M: Model>(inst: &Instance<M>, s: fmi2FMUstate) -> Result<&'a mut StateBox<M>, String> {
    if s.is_null() {
        return Err("argument FMUstate is NULL".to_string());
    }
    let b = &mut *(s as *mut StateBox<M>);
    if b.magic != BOX_MAGIC || b.guid_hash != inst.guid_hash {
        return Err("FMUstate is not an FMU state of this FMU (or was freed)".to_string());
    }
    Ok(b)
}

fn new_box<M: Model>(inst: &Instance<M>, snap: Snapshot<M>) -> fmi2FMUstate {
    Box::into_raw(Box::new(StateBox { magic: BOX_MAGIC, guid_hash: inst.guid_hash, snap })) as fmi2FMUstate
}

/// The serialized form of any payload (version-independent; the FMI 3.0 layer frames its
/// snapshots the same way under its own magic): `magic`, `version`, `guid_hash`, the payload
/// length and FNV-1a checksum, then the payload in postcard (module doc).
pub fn encode<T: Serialize>(magic: &[u8; 8], version: u32, guid_hash: u64, value: &T) -> Result<Vec<u8>, String> {
    let payload = postcard::to_stdvec(value).map_err(|e| format!("cannot serialize the FMU state: {e}"))?;
    let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
    out.extend_from_slice(magic);
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&guid_hash.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(out)
}

/// The payload of `bytes` written by [`encode`] with the same `magic`, `version` and
/// `guid_hash`, or why it is refused (truncated, bad magic, other version, other FMU, length,
/// checksum, undecodable, trailing bytes).
pub fn decode<T: DeserializeOwned>(magic: &[u8; 8], version: u32, guid_hash: u64, bytes: &[u8]) -> Result<T, String> {
    let refuse = |why: &str| Err(format!("serialized FMU state refused: {why}"));
    if bytes.len() < HEADER_LEN {
        return refuse(&format!("{} bytes, shorter than the {HEADER_LEN}-byte header", bytes.len()));
    }
    let u64_at = |i: usize| u64::from_le_bytes(bytes[i..i + 8].try_into().expect("8 bytes"));
    if bytes[..8] != magic[..] {
        return refuse("not an FMU state of this layer (bad magic)");
    }
    let found = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if found != version {
        return refuse(&format!("format version {found}, this FMU reads {version}"));
    }
    if u64_at(12) != guid_hash {
        return refuse("it belongs to another FMU (GUID differs)");
    }
    let payload = &bytes[HEADER_LEN..];
    if u64_at(20) != payload.len() as u64 {
        return refuse(&format!("payload of {} bytes, header says {} (truncated or extended)", payload.len(), u64_at(20)));
    }
    if u64_at(28) != fnv1a(payload) {
        return refuse("checksum mismatch (corrupt)");
    }
    let (value, rest): (T, &[u8]) = match postcard::take_from_bytes(payload) {
        Ok(x) => x,
        Err(e) => return refuse(&format!("cannot decode: {e}")),
    };
    if !rest.is_empty() {
        return refuse(&format!("{} trailing bytes", rest.len()));
    }
    Ok(value)
}

/// The serialized bytes of a snapshot.
fn serialize<M: Model>(guid_hash: u64, snap: &Snapshot<M>) -> Result<Vec<u8>, String> {
    encode(&MAGIC, FORMAT_VERSION, guid_hash, snap)
}

/// The snapshot in `bytes`, or why it is refused.
fn deserialize<M: Model>(inst: &Instance<M>, bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let snap: Snapshot<M> = decode(&MAGIC, FORMAT_VERSION, inst.guid_hash, bytes)?;
    if !values_fit(inst.md, &snap.values) || snap.state == State::StartAndEnd {
        return Err("serialized FMU state refused: its values do not fit this FMU's variables".to_string());
    }
    Ok(snap)
}

/// `fmi2GetFMUstate`: a copy of the instance (a new one, or the given one updated in place).
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    guard::<M>(c, "fmi2GetFMUstate", state::GET_FMU_STATE, |inst| {
        inst.log.call(|| "fmi2GetFMUstate".to_string());
        if s.is_null() {
            return Err("argument FMUstate is NULL".to_string());
        }
        let snap = Snapshot::take(inst);
        if (*s).is_null() {
            *s = new_box(inst, snap);
        } else {
            // standard: a non-NULL *FMUstate is updated in place
            state_box(inst, *s)?.snap = snap;
        }
        Ok(fmi2Status::fmi2OK)
    })
}

/// `fmi2SetFMUstate`: the instance as it was when the state was taken.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
    guard::<M>(c, "fmi2SetFMUstate", state::SET_FMU_STATE, |inst| {
        inst.log.call(|| "fmi2SetFMUstate".to_string());
        let b = state_box(inst, s)?;
        b.snap.restore(inst);
        Ok(fmi2Status::fmi2OK)
    })
}

/// `fmi2FreeFMUstate` (a NULL state is ignored).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    guard::<M>(c, "fmi2FreeFMUstate", state::FREE_FMU_STATE, |inst| {
        inst.log.call(|| "fmi2FreeFMUstate".to_string());
        if s.is_null() {
            return Err("argument FMUstate is NULL".to_string());
        }
        if (*s).is_null() {
            return Ok(fmi2Status::fmi2OK); // standard: NULL *FMUstate is ignored
        }
        let b = state_box(inst, *s)?;
        b.magic = 0;
        drop(Box::from_raw(b as *mut StateBox<M>));
        *s = std::ptr::null_mut();
        Ok(fmi2Status::fmi2OK)
    })
}

/// `fmi2SerializedFMUstateSize`: the length of the serialized form (module doc).
pub unsafe fn serialized_fmu_state_size<M: Model>(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    guard::<M>(c, "fmi2SerializedFMUstateSize", state::SERIALIZED_FMU_STATE_SIZE, |inst| {
        if size.is_null() {
            return Err("argument size is NULL".to_string());
        }
        let b = state_box(inst, s)?;
        *size = serialize(inst.guid_hash, &b.snap)?.len();
        Ok(fmi2Status::fmi2OK)
    })
}

/// `fmi2SerializeFMUstate`: the state in the serialized form (module doc).
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    s: fmi2FMUstate,
    buf: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    guard::<M>(c, "fmi2SerializeFMUstate", state::SERIALIZE_FMU_STATE, |inst| {
        let b = state_box(inst, s)?;
        let bytes = serialize(inst.guid_hash, &b.snap)?;
        if buf.is_null() {
            return Err("argument serializedState is NULL".to_string());
        }
        if size < bytes.len() {
            return Err(format!("buffer of {size} bytes, the state needs {} (fmi2SerializedFMUstateSize)", bytes.len()));
        }
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf as *mut u8, bytes.len());
        Ok(fmi2Status::fmi2OK)
    })
}

/// `fmi2DeSerializeFMUstate`: a state from its serialized form, checked (magic, version,
/// this FMU's GUID, length, checksum, fitting values) before it is used.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    buf: *const fmi2Byte,
    size: usize,
    s: *mut fmi2FMUstate,
) -> fmi2Status {
    guard::<M>(c, "fmi2DeSerializeFMUstate", state::DESERIALIZE_FMU_STATE, |inst| {
        if s.is_null() {
            return Err("argument FMUstate is NULL".to_string());
        }
        if buf.is_null() {
            return Err("argument serializedState is NULL".to_string());
        }
        let bytes = slice(buf as *const u8, size, "serializedState")?;
        let snap = deserialize(inst, bytes)?;
        if (*s).is_null() {
            *s = new_box(inst, snap);
        } else {
            // re-use a previous state (as fmpy and the Reference FMUs do)
            state_box(inst, *s)?.snap = snap;
        }
        Ok(fmi2Status::fmi2OK)
    })
}

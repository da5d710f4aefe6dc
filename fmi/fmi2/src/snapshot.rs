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
use crate::guard::guard_of;
use crate::instance::{fnv1a, slice, Instance, Interface};
use crate::layer::{LayerInstance, Status};
use crate::logging::Emit;
use crate::model::Model;
use crate::state::{self, MachineState, State};
use serde::{de::DeserializeOwned, Serialize};
use std::collections::BTreeMap;
use std::os::raw::c_void;
use std::sync::Mutex;

const MAGIC: [u8; 8] = *b"fmi2STAT";
/// Bump when the snapshot layout changes.
pub const FORMAT_VERSION: u32 = 2;
/// Length of the serialized header: magic, version, GUID hash, payload length, checksum.
pub const HEADER_LEN: usize = 8 + 4 + 8 + 8 + 8;
/// First word of a live in-memory snapshot ("fmi2SNAP").
const BOX_MAGIC: u64 = u64::from_le_bytes(*b"fmi2SNAP");

pub use crate::instance::CoreSnapshot;

/// What an FMU-state pointer of either layer points to.
#[repr(C)]
struct StateBox<S> {
    magic: u64,
    hash: u64,
    snap: S,
}

/// The FMU states this library handed out and has not freed, both layers: the box's address,
/// its layer's magic and its FMU's hash. A pointer is read through only once found here, so a
/// stale, foreign or confused pointer is refused without touching the memory it points to. It
/// is per library (per process), not per instance: a state may be set into another instance of
/// the same FMU, as importers do to fork a run.
static LIVE: Mutex<BTreeMap<usize, (u64, u64)>> = Mutex::new(BTreeMap::new());

fn live() -> std::sync::MutexGuard<'static, BTreeMap<usize, (u64, u64)>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// A layer's in-memory FMU states (the pointers its Get/Set/FreeFMUState functions hand out):
/// boxes marked with the layer's `magic` and the FMU's `hash`, registered while they live, so
/// a foreign or freed pointer is refused, and so is the state itself passed where the standard
/// passes a pointer to it (fmi2FreeFMUstate(c, state) for fmi2FreeFMUstate(c, &state)). `arg`
/// is the argument's name in the messages ("FMUstate", "FMUState").
pub struct StateBoxes {
    /// The first word of a live box.
    pub magic: u64,
    /// The FMU's hash (GUID or instantiation token).
    pub hash: u64,
    /// The argument's name in the messages.
    pub arg: &'static str,
    /// The C type of a pointer to a state, for the messages ("fmi2FMUstate*").
    pub pointer_type: &'static str,
}

impl StateBoxes {
    /// Whether `p` is a live FMU state of this layer and FMU (checked without reading `p`).
    pub fn is_live(&self, p: *const c_void) -> bool {
        live().get(&(p as usize)) == Some(&(self.magic, self.hash))
    }

    /// The refusal of `p` (given as a pointer to a state) if `p` is itself a live state of this
    /// library: the importer passed the state where the standard passes its address.
    fn refuse_state_for_pointer(&self, p: *const c_void) -> Result<(), String> {
        if live().contains_key(&(p as usize)) {
            return Err(format!(
                "argument {arg} = {p:p} is an FMU state itself, where the standard passes a pointer to \
                 one ({ty} {arg}: call with &state); refused, nothing was read or changed",
                arg = self.arg,
                ty = self.pointer_type,
            ));
        }
        Ok(())
    }

    /// The snapshot behind `s` (the state itself), checked to be a live state of this layer
    /// and this FMU before it is read.
    ///
    /// # Safety
    /// If `s` is a live state of this layer and FMU (see [`StateBoxes::is_live`]), it must
    /// hold a snapshot of type `S` (each layer boxes one type per FMU).
    pub unsafe fn get<'a, S>(&self, s: *mut c_void) -> Result<&'a mut S, String> {
        if s.is_null() {
            return Err(format!("argument {} is NULL", self.arg));
        }
        match live().get(&(s as usize)) {
            Some(&(m, h)) if (m, h) == (self.magic, self.hash) => {}
            Some(&(m, _)) if m == self.magic => {
                return Err(format!("{} {s:p} is an FMU state of another FMU", self.arg));
            }
            Some(_) => return Err(format!("{} {s:p} is an FMU state of the other FMI version's layer", self.arg)),
            None => {
                return Err(format!(
                    "{} {s:p} is not an FMU state of this FMU, or was freed (nothing was read through it; \
                     this function takes the state itself, not a pointer to it)",
                    self.arg
                ))
            }
        }
        let b = &mut *(s as *mut StateBox<S>);
        debug_assert!(b.magic == self.magic && b.hash == self.hash);
        Ok(&mut b.snap)
    }

    /// Stores `snap` at `*s`: in a new box if `*s` is NULL, else in the live box there, updated
    /// in place (as the standards say; fmpy and the Reference FMUs re-use states so). Refused:
    /// a NULL `s`, and an `s` that is a state itself (checked before `*s` is read).
    ///
    /// # Safety
    /// `s` must be NULL, a live state of this library, or a valid pointer to a pointer; `*s`
    /// as for [`StateBoxes::get`].
    pub unsafe fn put<S>(&self, s: *mut *mut c_void, snap: S) -> Result<(), String> {
        if s.is_null() {
            return Err(format!("argument {} is NULL", self.arg));
        }
        self.refuse_state_for_pointer(s as *const c_void)?;
        if (*s).is_null() {
            let b = Box::into_raw(Box::new(StateBox { magic: self.magic, hash: self.hash, snap }));
            live().insert(b as usize, (self.magic, self.hash));
            *s = b as *mut c_void;
        } else {
            *self.get::<S>(*s)? = snap;
        }
        Ok(())
    }

    /// Frees the live box at `*s` and sets `*s` to NULL (a NULL `*s` is ignored). Refused: a
    /// NULL `s`, an `s` that is a state itself (checked before `*s` is read), a `*s` that is not
    /// a live state of this FMU.
    ///
    /// # Safety
    /// As [`StateBoxes::put`].
    pub unsafe fn free<S>(&self, s: *mut *mut c_void) -> Result<(), String> {
        if s.is_null() {
            return Err(format!("argument {} is NULL", self.arg));
        }
        self.refuse_state_for_pointer(s as *const c_void)?;
        if (*s).is_null() {
            return Ok(()); // the standards: a NULL *FMUstate is ignored
        }
        self.get::<S>(*s)?;
        let b = *s as *mut StateBox<S>;
        live().remove(&(b as usize));
        (*b).magic = 0;
        drop(Box::from_raw(b));
        *s = std::ptr::null_mut();
        Ok(())
    }
}

/// Copies a serialized state into the importer's buffer of `size` bytes (`size_fn`: the
/// function that tells the size needed).
///
/// # Safety
/// A non-NULL `buf` must point to `size` writable bytes.
pub unsafe fn copy_serialized(bytes: &[u8], buf: *mut u8, size: usize, size_fn: &str) -> Result<(), String> {
    if buf.is_null() {
        return Err("argument serializedState is NULL".to_string());
    }
    if size < bytes.len() {
        return Err(format!("buffer of {size} bytes, the state needs {} ({size_fn})", bytes.len()));
    }
    std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf, bytes.len());
    Ok(())
}

/// An FMI 2.0 FMU state: the state, the [`CoreSnapshot`] and fmi2Terminated.
#[derive(Clone)]
pub struct Snapshot<M> {
    state: State,
    core: CoreSnapshot<M>,
    terminated: bool,
}

// The serialized payload, field after field (format version 2).
crate::snapshot_payload! {
    Snapshot { state: own, values: core, model: core, start_time: core, time: core, last_successful_time: core,
        terminated: own, dirty: core, terminate_reason: core }
}

/// Implements `Serialize` and `Deserialize` of a version's snapshot type `$snap<M>` (fields
/// `core`, a [`CoreSnapshot`], and the version's own): the payload is the flat tuple of the
/// fields in the order listed, each marked `core` (a field of the [`CoreSnapshot`]) or `own`.
/// Used by this module and by `fmi3::snapshot`.
#[macro_export]
macro_rules! snapshot_payload {
    ($snap:ident { $($field:ident: $place:ident),* $(,)? }) => {
        impl<M: ::serde::Serialize> ::serde::Serialize for $snap<M> {
            fn serialize<S: ::serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                let snap = self;
                ::serde::Serialize::serialize(&($($crate::snapshot_payload!(@field snap, $place, $field),)*), s)
            }
        }

        impl<'de, M: ::serde::de::DeserializeOwned> ::serde::Deserialize<'de> for $snap<M> {
            fn deserialize<D: ::serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let ($($field,)*) = ::serde::Deserialize::deserialize(d)?;
                Ok($crate::snapshot_payload!(@build $snap [] [] $($field: $place),*))
            }
        }
    };
    (@field $snap:ident, core, $field:ident) => {
        &$snap.core.$field
    };
    (@field $snap:ident, own, $field:ident) => {
        &$snap.$field
    };
    // sorts the fields into the CoreSnapshot's and the own ones, then builds the snapshot
    (@build $snap:ident [$($c:ident),*] [$($o:ident),*] $f:ident: core $(, $rf:ident: $rp:ident)*) => {
        $crate::snapshot_payload!(@build $snap [$($c,)* $f] [$($o),*] $($rf: $rp),*)
    };
    (@build $snap:ident [$($c:ident),*] [$($o:ident),*] $f:ident: own $(, $rf:ident: $rp:ident)*) => {
        $crate::snapshot_payload!(@build $snap [$($c),*] [$($o,)* $f] $($rf: $rp),*)
    };
    (@build $snap:ident [$($c:ident),*] [$($o:ident),*]) => {
        $snap { core: $crate::snapshot::CoreSnapshot { $($c),* }, $($o),* }
    };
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
        return refuse(&format!(
            "payload of {} bytes, header says {} (truncated or extended)",
            payload.len(),
            u64_at(20)
        ));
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

/// An instance of either version whose FMU state the bodies below take, restore and serialize
/// (framed by [`encode`] under the version's magic).
pub trait FmuStates<M: Model>: LayerInstance<M> {
    /// The version's FMU state.
    type Snapshot: Clone + Serialize + DeserializeOwned;
    /// The magic of the version's serialized form.
    const STATE_MAGIC: [u8; 8];
    /// The version's format version of the serialized form.
    const STATE_FORMAT: u32;
    /// The version's in-memory states of this FMU (its hash also frames the serialized form).
    fn boxes(&self) -> StateBoxes;
    /// A copy of the instance.
    fn take(&self) -> Self::Snapshot;
    /// Whether the snapshot's values fit the FMU's variables and its state has an instance.
    fn fits(&self, snap: &Self::Snapshot) -> bool;
    /// Refused if the state was taken in a state of the other interface.
    fn check_interface(&self, snap: &Self::Snapshot) -> Result<(), String>;
    /// The instance as it was when `snap` was taken.
    fn restore(&mut self, snap: &Self::Snapshot);

    /// The serialized bytes of a snapshot.
    fn serialize(&self, snap: &Self::Snapshot) -> Result<Vec<u8>, String> {
        encode(&Self::STATE_MAGIC, Self::STATE_FORMAT, self.boxes().hash, snap)
    }

    /// The snapshot in `bytes`, or why it is refused.
    fn deserialize(&self, bytes: &[u8]) -> Result<Self::Snapshot, String> {
        let snap: Self::Snapshot = decode(&Self::STATE_MAGIC, Self::STATE_FORMAT, self.boxes().hash, bytes)?;
        if !self.fits(&snap) {
            return Err("serialized FMU state refused: its values do not fit this FMU's variables".to_string());
        }
        self.check_interface(&snap).map_err(|e| format!("serialized FMU state refused: {e}"))?;
        Ok(snap)
    }

    // The FMU-state functions' bodies (FMI 2.0, 2.1.8; FMI 3.0, 2.2.6), run inside each
    // version's guard: `fname` is the version's function name, for the log.

    /// GetFMUState: a copy of the instance (a new one, or the given one updated in place).
    ///
    /// # Safety
    /// As [`StateBoxes::put`].
    unsafe fn get_fmu_state(&mut self, fname: &str, s: *mut *mut c_void) -> Result<Self::Status, String> {
        self.log().call(|| fname.to_string());
        let boxes = self.boxes();
        if s.is_null() {
            return Err(format!("argument {} is NULL", boxes.arg));
        }
        boxes.put(s, self.take())?;
        Ok(Status::OK)
    }

    /// SetFMUState: the instance as it was when the state was taken.
    ///
    /// # Safety
    /// As [`StateBoxes::get`].
    unsafe fn set_fmu_state(&mut self, fname: &str, s: *mut c_void) -> Result<Self::Status, String> {
        self.log().call(|| fname.to_string());
        let snap = self.boxes().get::<Self::Snapshot>(s)?;
        self.check_interface(snap)?;
        self.restore(snap);
        Ok(Status::OK)
    }

    /// FreeFMUState (a NULL state is ignored).
    ///
    /// # Safety
    /// As [`StateBoxes::free`].
    unsafe fn free_fmu_state(&mut self, fname: &str, s: *mut *mut c_void) -> Result<Self::Status, String> {
        self.log().call(|| fname.to_string());
        self.boxes().free::<Self::Snapshot>(s)?;
        Ok(Status::OK)
    }

    /// SerializedFMUStateSize: the length of the serialized form.
    ///
    /// # Safety
    /// As [`StateBoxes::get`]; `size` NULL or writable.
    unsafe fn serialized_fmu_state_size(
        &mut self,
        _: &str,
        s: *mut c_void,
        size: *mut usize,
    ) -> Result<Self::Status, String> {
        if size.is_null() {
            return Err("argument size is NULL".to_string());
        }
        let snap = self.boxes().get::<Self::Snapshot>(s)?;
        *size = self.serialize(snap)?.len();
        Ok(Status::OK)
    }

    /// SerializeFMUState: the state in the serialized form into the `size` bytes at `buf`
    /// (`size_fn`: the version's SerializedFMUStateSize, for the message of a short buffer).
    ///
    /// # Safety
    /// As [`StateBoxes::get`] and [`copy_serialized`].
    unsafe fn serialize_fmu_state<B>(
        &mut self,
        _: &str,
        s: *mut c_void,
        buf: *mut B,
        size: usize,
        size_fn: &str,
    ) -> Result<Self::Status, String> {
        let snap = self.boxes().get::<Self::Snapshot>(s)?;
        let bytes = self.serialize(snap)?;
        copy_serialized(&bytes, buf.cast::<u8>(), size, size_fn)?;
        Ok(Status::OK)
    }

    /// DeserializeFMUState: a state from its serialized form (the `size` bytes at `buf`),
    /// checked (magic, version, this FMU's hash, length, checksum, fitting values) before it
    /// is used.
    ///
    /// # Safety
    /// `buf` NULL or `size` readable bytes; `s` as [`StateBoxes::put`].
    unsafe fn deserialize_fmu_state<B>(
        &mut self,
        _: &str,
        buf: *const B,
        size: usize,
        s: *mut *mut c_void,
    ) -> Result<Self::Status, String> {
        let boxes = self.boxes();
        if s.is_null() {
            return Err(format!("argument {} is NULL", boxes.arg));
        }
        if buf.is_null() {
            return Err("argument serializedState is NULL".to_string());
        }
        let bytes = slice(buf.cast::<u8>(), size, "serializedState")?;
        let snap = self.deserialize(bytes)?;
        boxes.put(s, snap)?;
        Ok(Status::OK)
    }
}

/// [`FmuStates::check_interface`]'s refusal: a state taken in the state `name`, which an
/// instance of `interface` has (`has`) or has not.
pub fn taken_in(name: &str, interface: Interface, has: bool) -> Result<(), String> {
    if has {
        return Ok(());
    }
    Err(format!(
        "the FMU state was taken in state {name}, which a {} instance has not; refused, nothing was changed",
        interface.name()
    ))
}

impl<M: Model> FmuStates<M> for Instance<M> {
    type Snapshot = Snapshot<M>;
    const STATE_MAGIC: [u8; 8] = MAGIC;
    const STATE_FORMAT: u32 = FORMAT_VERSION;

    fn boxes(&self) -> StateBoxes {
        StateBoxes { magic: BOX_MAGIC, hash: self.guid_hash, arg: "FMUstate", pointer_type: "fmi2FMUstate*" }
    }
    fn take(&self) -> Snapshot<M> {
        Snapshot { state: self.state, core: CoreSnapshot::take(&self.core), terminated: self.terminated }
    }
    fn fits(&self, snap: &Snapshot<M>) -> bool {
        values_fit(self.core.md, &snap.core.values) && snap.state != State::StartAndEnd
    }
    fn check_interface(&self, snap: &Snapshot<M>) -> Result<(), String> {
        let states = crate::instance::states_of(self.core.interface());
        taken_in(snap.state.name(), self.core.interface(), states.contains(snap.state))
    }
    fn restore(&mut self, snap: &Snapshot<M>) {
        self.state = snap.state;
        snap.core.restore(&mut self.core);
        self.terminated = snap.terminated;
    }
}

// the six functions' masks are one set (FMI 2.0's table allows them in the same states)
const _: () = assert!(
    state::GET_FMU_STATE.bits() == state::SET_FMU_STATE.bits()
        && state::GET_FMU_STATE.bits() == state::FREE_FMU_STATE.bits()
        && state::GET_FMU_STATE.bits() == state::SERIALIZED_FMU_STATE_SIZE.bits()
        && state::GET_FMU_STATE.bits() == state::SERIALIZE_FMU_STATE.bits()
        && state::GET_FMU_STATE.bits() == state::DESERIALIZE_FMU_STATE.bits()
);

crate::fmu_state_functions! {
    guard: guard_of, instance: fmi2Component, status: fmi2Status, state: fmi2FMUstate, byte: fmi2Byte;
    mask: state::GET_FMU_STATE;
    names: "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
        "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate";
}

/// Defines a version's six FMU-state functions (`get_fmu_state` .. `deserialize_fmu_state`),
/// each the [`FmuStates`] body of the same name run inside the version's `guard_of` with the
/// version's function name (`names`, in that order) and `mask` (the same for all six); the
/// version's C types name the arguments. Used by this
/// module and by `fmi3::snapshot`.
#[macro_export]
macro_rules! fmu_state_functions {
    (
        guard: $guard:ident, instance: $c:ty, status: $st:ty, state: $s:ty, byte: $byte:ty;
        mask: $mask:expr;
        names: $get:literal, $set:literal, $free:literal, $size:literal, $ser:literal, $de:literal;
    ) => {
        $crate::guarded_functions! {
            guard: $guard, instance: $c, status: $st, model: $crate::Model;
            #[doc = concat!("`", $get, "`: a copy of the instance (a new one, or the given one updated in place).")]
            fn get_fmu_state(s: *mut $s) = get_fmu_state(), $get, None, $mask;
            #[doc = concat!("`", $set, "`: the instance as it was when the state was taken.")]
            fn set_fmu_state(s: $s) = set_fmu_state(), $set, None, $mask;
            #[doc = concat!("`", $free, "` (a NULL state is ignored).")]
            fn free_fmu_state(s: *mut $s) = free_fmu_state(), $free, None, $mask;
            #[doc = concat!("`", $size, "`: the length of the serialized form (module doc).")]
            fn serialized_fmu_state_size(s: $s, size: *mut usize) = serialized_fmu_state_size(), $size, None, $mask;
            #[doc = concat!("`", $ser, "`: the state in the serialized form (module doc).")]
            fn serialize_fmu_state(s: $s, buf: *mut $byte, size: usize) = serialize_fmu_state($size), $ser, None, $mask;
            #[doc = concat!("`", $de, "`: a state from its serialized form, checked (magic, version, this")]
            #[doc = "FMU's GUID or instantiation token, length, checksum, fitting values) before it is used."]
            fn deserialize_fmu_state(buf: *const $byte, size: usize, s: *mut $s) = deserialize_fmu_state(), $de, None, $mask;
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Values;

    /// The payload as format version 2 writes it: one flat struct.
    #[derive(Serialize)]
    struct FlatV2 {
        state: State,
        values: Values,
        model: String,
        start_time: f64,
        time: f64,
        last_successful_time: f64,
        terminated: bool,
        dirty: bool,
        terminate_reason: Option<String>,
    }

    #[test]
    fn the_payload_keeps_the_layout_of_format_version_2() {
        let values = Values {
            real: vec![1.5, f64::MIN_POSITIVE],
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
            dirty: false,
            terminate_reason: Some("why".into()),
        };
        let snap = Snapshot { state: State::StepFailed, core, terminated: true };
        let flat = FlatV2 {
            state: State::StepFailed,
            values,
            model: "m".to_string(),
            start_time: 0.25,
            time: 1.0,
            last_successful_time: 0.75,
            terminated: true,
            dirty: false,
            terminate_reason: Some("why".into()),
        };
        let bytes = postcard::to_stdvec(&snap).unwrap();
        assert_eq!(bytes, postcard::to_stdvec(&flat).unwrap());
        let back: Snapshot<String> = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(postcard::to_stdvec(&back).unwrap(), bytes);
    }
}

//! The six FMU-state functions: their bodies ([`FmuStates`]), FMI 2.0's instance, the macro defining them.

use super::{copy_serialized, decode, encode, CoreSnapshot, Snapshot, StateBoxes, BOX_MAGIC, FORMAT_VERSION, MAGIC};
use crate::access::values_fit;
use crate::ffi::*;
use crate::guard::guard_of;
use crate::instance::{slice, Instance, Interface};
use crate::layer::{LayerInstance, Status};
use crate::logging::Emit;
use crate::model::Model;
use crate::state::{self, MachineState, State};
use serde::{de::DeserializeOwned, Serialize};
use std::os::raw::c_void;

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

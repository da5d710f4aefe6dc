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
//! By role: this module holds the serialized form ([`encode`], [`decode`]) and the FMI 2.0
//! [`Snapshot`]; `boxes` the in-memory FMU-state pointers ([`StateBoxes`]); `states` the
//! bodies of the six FMU-state functions ([`FmuStates`]) and the functions themselves.
//!
//! # Safety
//! As in [`crate::api`]: pointer arguments as the FMI 2.0 standard says.
#![allow(clippy::missing_safety_doc)]

use crate::instance::fnv1a;
use crate::state::State;
use serde::{de::DeserializeOwned, Serialize};

mod boxes;
mod states;
#[cfg(test)]
mod tests;

pub use boxes::*;
pub use states::*;

const MAGIC: [u8; 8] = *b"fmi2STAT";
/// Bump when the snapshot layout changes.
pub const FORMAT_VERSION: u32 = 2;
/// Length of the serialized header: magic, version, GUID hash, payload length, checksum.
pub const HEADER_LEN: usize = 8 + 4 + 8 + 8 + 8;
/// First word of a live in-memory snapshot ("fmi2SNAP").
const BOX_MAGIC: u64 = u64::from_le_bytes(*b"fmi2SNAP");

pub use crate::instance::CoreSnapshot;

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

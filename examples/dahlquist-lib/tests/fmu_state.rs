//! FMU state: get/set/free and serialize/deserialize; a restored state
//! continues bit-identically; bad buffers are refused with a log line.
mod common;
use common::*;
use dahlquist::description::vr;
use dahlquist_lib::*;
use fmi2::ffi::*;

/// Steps from `t` n times by h, returns the bits of x after each step.
fn run(f: &Fmu, mut t: f64, h: f64, n: usize) -> Vec<u64> {
    (0..n)
        .map(|_| {
            assert_eq!(f.step(t, h), fmi2Status::fmi2OK, "{:#?}", f.logs());
            t += h;
            f.x().to_bits()
        })
        .collect()
}

fn started() -> Fmu {
    let f = Fmu::new(false);
    assert_eq!(f.set_real(&[vr::K, vr::X0], &[0.37, 2.5]), fmi2Status::fmi2OK);
    f.init(0.0);
    assert_eq!(f.set_real(&[vr::U], &[0.9]), fmi2Status::fmi2OK);
    run(&f, 0.0, 0.125, 8);
    f
}

/// A started instance (at t = 1), its snapshot there and the snapshot's serialized bytes.
fn snapshot_at_one() -> (Fmu, fmi2FMUstate, Vec<u8>) {
    let f = started();
    let s = f.get_state();
    let bytes = f.serialize(s);
    (f, s, bytes)
}

#[test]
fn get_set_continues_bit_identically() {
    let f = started();
    let s = f.get_state();
    let first = run(&f, 1.0, 0.125, 8);
    let steps_first = f.get_integer(&[vr::STEPS]).unwrap();
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, fmi2Status::fmi2OK);
    assert_eq!(f.last_successful_time(), (fmi2Status::fmi2OK, 1.0));
    let again = run(&f, 1.0, 0.125, 8);
    assert_eq!(first, again);
    assert_eq!(f.get_integer(&[vr::STEPS]).unwrap(), steps_first);
    assert_eq!(steps_first, [16]);
    f.free_state(s);
}

#[test]
fn serialize_deserialize_continues_bit_identically_in_another_instance() {
    let (f, s, bytes) = snapshot_at_one();
    let reference = run(&f, 1.0, 0.125, 8);

    let g = Fmu::new(false);
    let (st, s2) = g.deserialize(&bytes);
    assert_eq!(st, fmi2Status::fmi2OK, "{:#?}", g.logs());
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, s2) }, fmi2Status::fmi2OK);
    assert_eq!(run(&g, 1.0, 0.125, 8), reference);
    // serialization is deterministic: the same state gives the same bytes
    assert_eq!(g.serialize(s2), bytes);
    g.free_state(s2);
    f.free_state(s);
}

#[test]
fn get_state_updates_an_existing_state_in_place() {
    let f = started();
    let mut s = f.get_state();
    let before = s;
    run(&f, 1.0, 0.125, 2);
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s) }, fmi2Status::fmi2OK);
    assert_eq!(s, before, "same snapshot object, new content");
    let next = run(&f, 1.25, 0.125, 3);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, fmi2Status::fmi2OK);
    assert_eq!(run(&f, 1.25, 0.125, 3), next);
    f.free_state(s);
}

#[test]
fn deserialize_reuses_a_given_state() {
    let (f, s, bytes) = snapshot_at_one();
    let later = run(&f, 1.0, 0.125, 4);
    let mut other = f.get_state(); // a different snapshot object, taken later
    let before = other;
    let st = unsafe { fmi2DeSerializeFMUstate(f.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut other) };
    assert_eq!(st, fmi2Status::fmi2OK);
    assert_eq!(other, before, "re-used in place");
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, other) }, fmi2Status::fmi2OK);
    assert_eq!(run(&f, 1.0, 0.125, 4), later);
    f.free_state(s);
    f.free_state(other);
}

#[test]
fn set_state_recovers_from_error_and_restores_the_machine_state() {
    let f = Fmu::new(false);
    let s_inst = f.get_state(); // taken in Instantiated
    f.init(0.0);
    let s_run = f.get_state();
    f.assert_refused(f.step(5.0, 0.1), "steps must follow each other"); // -> Error
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s_run) }, fmi2Status::fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2Status::fmi2OK, "{:#?}", f.logs());
    // back to Instantiated: stepping is refused, setup allowed
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s_inst) }, fmi2Status::fmi2OK);
    f.assert_refused(f.step(0.1, 0.1), "not allowed in state Instantiated");
    f.free_state(s_inst);
    f.free_state(s_run);
}

#[test]
fn free_null_state_is_ignored() {
    let f = Fmu::new(false);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2FreeFMUstate(f.c, &mut s) }, fmi2Status::fmi2OK);
    f.assert_refused(unsafe { fmi2FreeFMUstate(f.c, std::ptr::null_mut()) }, "FMUstate is NULL");
    let f = Fmu::new(false);
    f.assert_refused(unsafe { fmi2SetFMUstate(f.c, std::ptr::null_mut()) }, "FMUstate is NULL");
    let f = Fmu::new(false);
    f.assert_refused(unsafe { fmi2GetFMUstate(f.c, std::ptr::null_mut()) }, "FMUstate is NULL");
}

#[test]
fn a_component_pointer_is_not_accepted_as_a_state() {
    let f = Fmu::new(false);
    let g = Fmu::new(false);
    f.assert_refused(unsafe { fmi2SetFMUstate(f.c, g.c) }, "not an FMU state of this FMU");
}

fn refused_bytes(bytes: &[u8], text: &str) {
    let g = Fmu::new(false);
    let (st, s) = g.deserialize(bytes);
    assert!(s.is_null());
    g.assert_refused(st, text);
}

#[test]
fn corrupt_truncated_and_foreign_buffers_are_refused() {
    let (f, s, good) = snapshot_at_one();
    f.free_state(s);
    assert!(good.len() > 36);

    refused_bytes(&good[..10], "shorter than the 36-byte header");
    refused_bytes(&good[..good.len() - 1], "truncated");
    refused_bytes(&[], "shorter than");
    let mut b = good.clone();
    b[0] ^= 1;
    refused_bytes(&b, "bad magic");
    let mut b = good.clone();
    b[8] = 9;
    refused_bytes(&b, "format version 9");
    let mut b = good.clone();
    b[12] ^= 0x40; // GUID hash
    refused_bytes(&b, "another FMU");
    for i in 36..good.len() {
        let mut b = good.clone();
        b[i] ^= 0x10;
        refused_bytes(&b, "checksum mismatch");
    }
    let mut b = good.clone();
    b.extend_from_slice(&[0, 0]);
    refused_bytes(&b, "truncated");
    // a valid header around garbage that passes the checksum
    let mut b = good[..36].to_vec();
    let junk = [0xffu8; 5];
    b[20..28].copy_from_slice(&(junk.len() as u64).to_le_bytes());
    b[28..36].copy_from_slice(&fnv1a(&junk).to_le_bytes());
    b.extend_from_slice(&junk);
    refused_bytes(&b, "cannot decode");
}

/// The same 64-bit FNV-1a as the layer (to forge a consistent header).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[test]
fn serialize_refuses_a_small_buffer_and_null_arguments() {
    let f = Fmu::new(false);
    let s = f.get_state();
    let mut n = 0usize;
    assert_eq!(unsafe { fmi2SerializedFMUstateSize(f.c, s, &mut n) }, fmi2Status::fmi2OK);
    let mut buf = vec![0u8; n - 1];
    f.assert_refused(
        unsafe { fmi2SerializeFMUstate(f.c, s, buf.as_mut_ptr() as *mut fmi2Byte, n - 1) },
        "the state needs",
    );
    let g = Fmu::new(false);
    g.assert_refused(unsafe { fmi2SerializedFMUstateSize(g.c, s, std::ptr::null_mut()) }, "size is NULL");
    let g = Fmu::new(false);
    g.assert_refused(unsafe { fmi2SerializeFMUstate(g.c, s, std::ptr::null_mut(), n) }, "serializedState is NULL");
    let g = Fmu::new(false);
    let mut out: fmi2FMUstate = std::ptr::null_mut();
    g.assert_refused(unsafe { fmi2DeSerializeFMUstate(g.c, std::ptr::null(), n, &mut out) }, "serializedState is NULL");
    let h = Fmu::new(false);
    h.free_state(s);
}

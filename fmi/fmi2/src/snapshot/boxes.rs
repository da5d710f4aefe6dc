//! The in-memory FMU states of both layers: boxes registered while they live, so a stale or foreign pointer is refused.

use std::collections::BTreeMap;
use std::os::raw::c_void;
use std::sync::Mutex;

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

//! Loading an FMU library and the [`Instance`] trait both ABIs' instances implement.

use crate::{Kind, St, C, OK};
use std::ffi::{c_void, CStr};
use std::os::raw::c_char;
use std::path::PathBuf;
use std::sync::Mutex;

/// Where the FMU libraries are.
pub fn lib_path(stem: &str) -> PathBuf {
    let file = format!("lib{stem}.so");
    let mut dirs = Vec::new();
    if let Some(d) = std::env::var_os("RDMV_FMU_LIB_DIR") {
        dirs.push(PathBuf::from(d));
    }
    if let Ok(exe) = std::env::current_exe() {
        if let Some(d) = exe.parent() {
            dirs.push(d.to_path_buf());
            if let Some(p) = d.parent() {
                dirs.push(p.to_path_buf());
            }
        }
    }
    for d in &dirs {
        let p = d.join(&file);
        if p.exists() {
            return p;
        }
    }
    panic!("{file} not found in {dirs:?} (build with cargo test -p robustness --release, or set RDMV_FMU_LIB_DIR)");
}

/// The FMU library `lib<stem>.so` ([`lib_path`]) loaded, with its path (both symbol tables
/// load their libraries so).
pub fn open_library(stem: &str) -> (PathBuf, libloading::Library) {
    let path = lib_path(stem);
    // SAFETY: our own FMU library; its initializers are Rust statics only
    let lib = unsafe { libloading::Library::new(&path) }.unwrap_or_else(|e| panic!("loading {path:?}: {e}"));
    (path, lib)
}

/// The symbol `name` (NUL-terminated) of `lib`, loaded from `path`; panics if it is missing.
///
/// # Safety
/// `T` must be the symbol's type.
pub unsafe fn symbol<T: Copy>(lib: &libloading::Library, path: &std::path::Path, name: &[u8]) -> T {
    *lib.get::<T>(name).unwrap_or_else(|e| panic!("{path:?}: {e}"))
}

/// The text of a C string the FMU passed to a recorder (`"<NULL>"` for NULL).
///
/// # Safety
/// `p` must be NULL or a NUL-terminated string.
pub unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".to_string()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

/// The records of a recorder from the `n`-th on.
pub fn recs_since<R: Clone>(recs: &Mutex<Vec<R>>, n: usize) -> Vec<R> {
    recs.lock().unwrap()[n..].to_vec()
}

/// The six FMU-state functions of a symbol table (the same in FMI 2.0 and 3.0; `B` the byte
/// type of their serialized buffers), for the round trips both instance types make.
pub struct StateFns<B> {
    pub get: unsafe extern "C" fn(C, *mut *mut c_void) -> St,
    pub set: unsafe extern "C" fn(C, *mut c_void) -> St,
    pub free: unsafe extern "C" fn(C, *mut *mut c_void) -> St,
    pub size: unsafe extern "C" fn(C, *mut c_void, *mut usize) -> St,
    pub serialize: unsafe extern "C" fn(C, *mut c_void, *mut B, usize) -> St,
    pub deserialize: unsafe extern "C" fn(C, *const B, usize, *mut *mut c_void) -> St,
}

impl<B> StateFns<B> {
    /// The serialized FMU state of the instance `c` now.
    ///
    /// # Safety
    /// `c` must be a live instance of the library the functions come from.
    pub unsafe fn serialize(&self, c: C) -> Vec<u8> {
        unsafe {
            let mut s: *mut c_void = std::ptr::null_mut();
            assert_eq!((self.get)(c, &mut s), OK);
            let mut n = 0usize;
            assert_eq!((self.size)(c, s, &mut n), OK);
            let mut buf = vec![0u8; n];
            assert_eq!((self.serialize)(c, s, buf.as_mut_ptr() as *mut B, n), OK);
            assert_eq!((self.free)(c, &mut s), OK);
            buf
        }
    }

    /// Restores a serialized FMU state into `c` (status of the deserialize or of the set).
    ///
    /// # Safety
    /// As [`StateFns::serialize`].
    pub unsafe fn restore(&self, c: C, bytes: &[u8]) -> St {
        unsafe {
            let mut s: *mut c_void = std::ptr::null_mut();
            let st = (self.deserialize)(c, bytes.as_ptr() as *const B, bytes.len(), &mut s);
            if st != OK {
                return st;
            }
            let st = (self.set)(c, s);
            assert_eq!((self.free)(c, &mut s), OK);
            st
        }
    }
}

/// An FMU instance through either ABI, FMI 2.0 ([`Inst`]) or FMI 3.0 ([`v3::Inst3`]): what the
/// checks made alike on both use. Freed on drop.
pub trait Instance: Sized {
    /// One logged message.
    type Record: Clone;
    /// The byte type of serialized FMU states in the ABI.
    type Byte;
    /// Co-Simulation instantiation with valid arguments; `None` if it returns NULL.
    fn new(kind: Kind, name: &str, logging_on: bool) -> Option<Self>;
    /// Initialization at `t0` (no tolerance, no stop time: as fmusim); the first status worse
    /// than Warning, else the last.
    fn init(&self, t0: f64) -> St;
    /// The status of the communication step from `t` to `t + h`.
    fn step_status(&self, t: f64, h: f64) -> St;
    /// The instance's log.
    fn recs(&self) -> &Mutex<Vec<Self::Record>>;
    /// The instance's handle in the C ABI.
    fn handle(&self) -> C;
    /// fmi2Reset or fmi3Reset.
    fn reset(&self) -> St;
    /// The FMU-state functions of the table.
    fn state_fns(&self) -> StateFns<Self::Byte>;

    /// How many records the log holds.
    fn log_len(&self) -> usize {
        self.recs().lock().unwrap().len()
    }

    /// The records from the `n`-th on.
    fn recs_since(&self, n: usize) -> Vec<Self::Record> {
        recs_since(self.recs(), n)
    }

    /// The serialized FMU state of the instance now.
    fn serialize(&self) -> Vec<u8> {
        // SAFETY: the instance is live until it is dropped
        unsafe { self.state_fns().serialize(self.handle()) }
    }

    /// Restores a serialized FMU state (status of the deserialize or of the set).
    fn restore(&self, bytes: &[u8]) -> St {
        // SAFETY: as above
        unsafe { self.state_fns().restore(self.handle(), bytes) }
    }
}

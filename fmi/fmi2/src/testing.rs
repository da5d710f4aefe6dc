//! A test driver for any [`Model`]: runs it through the whole layer (the same
//! generic functions the exported symbols call) with a logger that records
//! every message. For the FMU crates' own tests, e.g.
//!
//! ```
//! # use fmi2::testing::Driver;
//! # fn demo<M: fmi2::Model>() {
//! let d = Driver::<M>::new(true).expect("instantiate");
//! d.init(0.0);
//! assert_eq!(d.step(0.0, 0.1), fmi2::ffi::fmi2Status::fmi2OK, "{:#?}", d.logs());
//! # }
//! ```
//!
//! The importer's logger is C-variadic, which stable Rust cannot define. The
//! layer always calls it as `(env, name, status, category, "%s", message)`, so
//! the recorder is a fixed 6-argument `extern "C"` function transmuted to the
//! variadic pointer type; on the x86_64 System V and AArch64 Linux ABIs such a
//! variadic call passes these arguments exactly as a non-variadic one.
//! TEST-ONLY: real importers supply a true variadic function.
//!
//! The `fmi2FMUstate` arguments must come from the same driver's
//! `get_state`/`deserialize` (the layer checks their magic, but reads them).
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use crate::api;
use crate::ffi::*;
use crate::model::Model;
use crate::snapshot;
use model_description::BaseType;
use std::ffi::{c_void, CStr, CString};
use std::marker::PhantomData;
use std::os::raw::c_char;
use std::sync::Mutex;

/// One recorded log call.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The status the FMU passed.
    pub status: fmi2Status,
    /// The category the FMU passed.
    pub category: String,
    /// The message (the `"%s"` argument).
    pub message: String,
    /// The instance name the FMU passed.
    pub name: String,
    /// The address of that name (the FMU's own copy, not the importer's).
    pub name_ptr: usize,
    /// The componentEnvironment pointer the FMU passed back.
    pub env: usize,
    /// The printf format the FMU passed (the layer always passes "%s").
    pub format: String,
    /// Whether the format was "%s".
    pub well_formed: bool,
}

/// A recorded log call with a message (both layers' records), for [`Recorder::logged`].
pub trait Message {
    /// The message.
    fn message(&self) -> &str;
    /// Whether the FMU logged it with the error status.
    fn is_error(&self) -> bool;
}

impl Message for Record {
    fn message(&self) -> &str {
        &self.message
    }
    fn is_error(&self) -> bool {
        self.status == fmi2Status::fmi2Error
    }
}

/// What a test passes as the environment pointer of a recording log callback: the records
/// land here, in order. Both layers' test drivers use it, each with the record of its
/// callback (FMI 2.0: [`Record`], FMI 3.0: `fmi3::testing::Record`).
pub struct Recorder<R> {
    /// Every log call, in order.
    pub recs: Mutex<Vec<R>>,
}

impl<R> Default for Recorder<R> {
    fn default() -> Self {
        Recorder { recs: Mutex::new(Vec::new()) }
    }
}

impl<R: Clone + Message> Recorder<R> {
    /// Records one call (from the callback).
    pub fn push(&self, rec: R) {
        if let Ok(mut v) = self.recs.lock() {
            v.push(rec);
        }
    }

    /// Every log call so far.
    pub fn logs(&self) -> Vec<R> {
        self.recs.lock().map(|r| r.clone()).unwrap_or_default()
    }

    /// Forgets the log calls so far.
    pub fn clear(&self) {
        if let Ok(mut r) = self.recs.lock() {
            r.clear();
        }
    }

    /// Whether some message contains `text`.
    pub fn logged(&self, text: &str) -> bool {
        self.logs().iter().any(|r| r.message().contains(text))
    }
}

impl<R: Clone + Message + std::fmt::Debug> Recorder<R> {
    /// Asserts that a call returned the error status and that an error was logged with a
    /// message containing `text` (the log in the panic message).
    #[track_caller]
    pub fn assert_refused<S: Status + std::fmt::Debug>(&self, status: S, text: &str) {
        assert_eq!(status, S::ERROR, "expected {:?}; log: {:#?}", S::ERROR, self.logs());
        assert!(
            self.logs().iter().any(|r| r.is_error() && r.message().contains(text)),
            "no error log containing {text:?}; log: {:#?}",
            self.logs()
        );
    }
}

/// A call made wrongly on purpose: the function the log must name, the call, what the log line
/// must say.
pub type Misuse<'a, S> = (&'a str, Box<dyn Fn() -> S + 'a>, &'a str);

impl<R: Clone + Message + std::fmt::Debug> Recorder<R> {
    /// Runs each case on a cleared log: the call returns the error status and an error log line
    /// starts with the case's function and contains its text; then `after(function, text, log)`.
    #[track_caller]
    pub fn assert_each_refused<S: Status + std::fmt::Debug>(
        &self,
        cases: Vec<Misuse<S>>,
        mut after: impl FnMut(&str, &str, &[R]),
    ) {
        for (function, call, why) in cases {
            self.clear();
            assert_eq!(call(), S::ERROR, "{function}");
            let logs = self.logs();
            assert!(
                logs.iter().any(|r| r.is_error() && r.message().starts_with(function) && r.message().contains(why)),
                "{function}: {logs:#?}"
            );
            after(function, why, &logs);
        }
    }
}

/// The FMU-state methods of a test driver of the model `M` whose field `c` is the instance: the
/// layer's `snapshot` functions in scope (both layers name them alike) with the layer's state,
/// status and byte types. Both layers' drivers share them.
#[doc(hidden)]
#[macro_export]
macro_rules! driver_fmu_state_methods {
    ($state:ty, $status:ty, $byte:ty) => {
        /// fmi2GetFMUstate / fmi3GetFMUState into a new snapshot.
        pub fn get_state(&self) -> Result<$state, $status> {
            $crate::testing::new_state(|s| unsafe { snapshot::get_fmu_state::<M>(self.c, s) })
        }
        /// `fmi2SetFMUstate` / `fmi3SetFMUState`.
        pub fn set_state(&self, s: $state) -> $status {
            unsafe { snapshot::set_fmu_state::<M>(self.c, s) }
        }
        /// `fmi2FreeFMUstate` / `fmi3FreeFMUState`.
        pub fn free_state(&self, mut s: $state) -> $status {
            unsafe { snapshot::free_fmu_state::<M>(self.c, &mut s) }
        }
        /// The serialized bytes of a snapshot.
        pub fn serialize(&self, s: $state) -> Result<Vec<u8>, $status> {
            $crate::testing::serialized(
                |n| unsafe { snapshot::serialized_fmu_state_size::<M>(self.c, s, n) },
                |buf| unsafe {
                    snapshot::serialize_fmu_state::<M>(self.c, s, buf.as_mut_ptr() as *mut $byte, buf.len())
                },
            )
        }
        /// A new snapshot from serialized bytes.
        pub fn deserialize(&self, bytes: &[u8]) -> Result<$state, $status> {
            $crate::testing::new_state(|s| unsafe {
                snapshot::deserialize_fmu_state::<M>(self.c, bytes.as_ptr() as *const $byte, bytes.len(), s)
            })
        }
    };
}

/// The log accessors of a test driver whose field `env` is a [`Recorder`] of `$record`: both
/// layers' drivers (and the test FMU's own harnesses) share them.
#[doc(hidden)]
#[macro_export]
macro_rules! recorded_log_methods {
    ($record:ty) => {
        /// The recorder of the log calls.
        pub fn recorder(&self) -> &$crate::testing::Recorder<$record> {
            &self.env
        }

        /// The address of the recorder: the environment pointer every log call must pass back.
        pub fn env_ptr(&self) -> usize {
            self.recorder() as *const $crate::testing::Recorder<$record> as usize
        }

        /// Every log call so far.
        pub fn logs(&self) -> Vec<$record> {
            self.env.logs()
        }

        /// Forgets the log calls so far.
        pub fn clear_logs(&self) {
            self.env.clear()
        }

        /// Whether some message contains `text`.
        pub fn logged(&self, text: &str) -> bool {
            self.env.logged(text)
        }

        /// Asserts the error status and an error log line containing `text`.
        #[track_caller]
        pub fn assert_refused<S: $crate::testing::Status + std::fmt::Debug>(&self, status: S, text: &str) {
            self.env.assert_refused(status, text)
        }
    };
}

/// The text of a C string a recorder was passed (empty for NULL).
///
/// # Safety
/// `p` must be NULL or a NUL-terminated string.
pub unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

/// A status type of a layer's C API (`fmi2Status`, `fmi3Status`): which value means OK.
pub trait Status: Copy + PartialEq {
    /// `fmi2OK` / `fmi3OK`.
    const OK: Self;
    /// `fmi2Error` / `fmi3Error`.
    const ERROR: Self;
}

impl Status for fmi2Status {
    const OK: Self = fmi2Status::fmi2OK;
    const ERROR: Self = fmi2Status::fmi2Error;
}

/// `Ok(value)` if a call returned OK, else `Err(status)`: what both layers' drivers return
/// from the calls with output arguments.
pub fn checked<T, S: Status>(status: S, value: T) -> Result<T, S> {
    if status == S::OK {
        Ok(value)
    } else {
        Err(status)
    }
}

/// The FMU state a call returns through its out argument (`fmi2GetFMUstate`,
/// `fmi3DeserializeFMUState`, ...), which starts as NULL (a new snapshot).
pub fn new_state<S: Status>(call: impl FnOnce(&mut *mut c_void) -> S) -> Result<*mut c_void, S> {
    let mut s = std::ptr::null_mut();
    let status = call(&mut s);
    checked(status, s)
}

/// The serialized bytes of an FMU state, by the two calls both versions take: the size
/// (`size(&mut n)`), then the state into a buffer of that size (`write(buffer)`).
pub fn serialized<S: Status>(
    size: impl FnOnce(&mut usize) -> S,
    write: impl FnOnce(&mut [u8]) -> S,
) -> Result<Vec<u8>, S> {
    let mut n = 0usize;
    checked(size(&mut n), ())?;
    let mut buf = vec![0u8; n];
    let status = write(&mut buf);
    checked(status, buf)
}

/// The texts of the strings a getter wrote (empty for NULL).
///
/// # Safety
/// Each pointer must be NULL or a NUL-terminated string.
pub unsafe fn texts(ps: &[*const c_char]) -> Vec<String> {
    ps.iter().map(|p| text(*p)).collect()
}

/// What a test passes as componentEnvironment to [`recording_logger`]: the records land here.
pub type Env = Recorder<Record>;

unsafe extern "C" fn recorder(
    env: *mut c_void,
    name: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    let e = &*(env as *const Env);
    let rec = Record {
        status,
        category: text(category),
        message: text(message),
        name: text(name),
        name_ptr: name as usize,
        env: env as usize,
        format: text(format),
        well_formed: text(format) == "%s",
    };
    e.push(rec);
}

/// The recorder as the importer's logger type (test-only, see the module doc).
pub fn recording_logger() -> fmi2CallbackLogger {
    type Fixed =
        unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char, *const c_char);
    // SAFETY: see the module doc; the layer always passes exactly these six arguments.
    unsafe { std::mem::transmute::<Fixed, fmi2CallbackLogger>(recorder) }
}

/// One instance of `M` driven through the layer, with its recorded log.
pub struct Driver<M: Model> {
    /// The instance, for calling [`crate::api`] functions the driver does not wrap.
    pub c: fmi2Component,
    env: Box<Env>,
    _functions: Box<fmi2CallbackFunctions>,
    _m: PhantomData<M>,
}

// The layer allows an instance to move between threads (one at a time).
unsafe impl<M: Model> Send for Driver<M> {}

impl<M: Model> Driver<M> {
    /// fmi2Instantiate with the description's GUID; `Err(log)` if it gives NULL.
    pub fn new(logging_on: bool) -> Result<Self, Vec<Record>> {
        let env = Box::<Env>::default();
        let functions =
            Box::new(fmi2CallbackFunctions::with_logger(recording_logger(), &*env as *const Env as *mut c_void));
        let guid = CString::new(M::description().guid()).expect("GUID without NUL");
        let c = unsafe {
            api::instantiate::<M>(
                c"test".as_ptr(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                &*functions,
                0,
                logging_on as i32,
            )
        };
        let recs = env.logs();
        if c.is_null() {
            return Err(recs);
        }
        Ok(Driver { c, env, _functions: functions, _m: PhantomData })
    }

    crate::recorded_log_methods!(Record);

    /// The value reference of `name` (panics if absent).
    pub fn vr(name: &str) -> u32 {
        M::description().vr(name)
    }

    /// `fmi2SetupExperiment` at `t0` (no tolerance, no stop time).
    pub fn setup(&self, t0: f64) -> fmi2Status {
        unsafe { api::setup_experiment::<M>(self.c, 0, 0.0, t0, 0, 0.0) }
    }
    /// `fmi2EnterInitializationMode`.
    pub fn enter(&self) -> fmi2Status {
        unsafe { api::enter_initialization_mode::<M>(self.c) }
    }
    /// `fmi2ExitInitializationMode`.
    pub fn exit(&self) -> fmi2Status {
        unsafe { api::exit_initialization_mode::<M>(self.c) }
    }
    /// Setup at `t0`, enter and exit initialization; panics with the log on failure.
    pub fn init(&self, t0: f64) {
        assert_eq!(self.setup(t0), fmi2Status::fmi2OK, "{:#?}", self.logs());
        assert_eq!(self.enter(), fmi2Status::fmi2OK, "{:#?}", self.logs());
        assert_eq!(self.exit(), fmi2Status::fmi2OK, "{:#?}", self.logs());
    }
    /// `fmi2DoStep(t, h)`.
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { api::do_step::<M>(self.c, t, h, 0) }
    }
    /// `fmi2Reset`.
    pub fn reset(&self) -> fmi2Status {
        unsafe { api::reset::<M>(self.c) }
    }
    /// `fmi2Terminate`.
    pub fn terminate(&self) -> fmi2Status {
        unsafe { api::terminate::<M>(self.c) }
    }
    /// `fmi2SetReal`.
    pub fn set_real(&self, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), vals.len());
        unsafe { api::set_real::<M>(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    /// `fmi2SetInteger`.
    pub fn set_integer(&self, vrs: &[u32], vals: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), vals.len());
        unsafe { api::set_integer::<M>(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    /// `fmi2SetBoolean`.
    pub fn set_boolean(&self, vrs: &[u32], vals: &[bool]) -> fmi2Status {
        assert_eq!(vrs.len(), vals.len());
        let v: Vec<i32> = vals.iter().map(|b| *b as i32).collect();
        unsafe { api::set_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    /// Sets the variable `name` to the number `v` through the setter of its declared type
    /// (`fmi2SetReal`, `fmi2SetInteger` with `v as i32`, `fmi2SetBoolean` with `v != 0`);
    /// panics for an unknown name or a String.
    pub fn set_number(&self, name: &str, v: f64) -> fmi2Status {
        let var = M::description().variable(name).unwrap_or_else(|| panic!("no variable {name:?}"));
        let vr = [var.value_reference];
        match var.base_type() {
            BaseType::Real => self.set_real(&vr, &[v]),
            BaseType::Integer => self.set_integer(&vr, &[v as i32]),
            BaseType::Boolean => self.set_boolean(&vr, &[v != 0.0]),
            BaseType::String => panic!("{name:?} is a String"),
        }
    }
    /// `fmi2SetString`.
    pub fn set_string(&self, vrs: &[u32], vals: &[&str]) -> fmi2Status {
        assert_eq!(vrs.len(), vals.len());
        let cs: Vec<CString> = vals.iter().map(|s| CString::new(*s).expect("no NUL")).collect();
        let ps: Vec<*const c_char> = cs.iter().map(|c| c.as_ptr()).collect();
        unsafe { api::set_string::<M>(self.c, vrs.as_ptr(), vrs.len(), ps.as_ptr()) }
    }
    /// `fmi2GetReal`: the values, or the status if not fmi2OK.
    pub fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let mut out = vec![f64::NAN; vrs.len()];
        checked(unsafe { api::get_real::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }, out)
    }
    /// `fmi2GetInteger`: the values, or the status if not fmi2OK.
    pub fn get_integer(&self, vrs: &[u32]) -> Result<Vec<i32>, fmi2Status> {
        let mut out = vec![0; vrs.len()];
        checked(unsafe { api::get_integer::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }, out)
    }
    /// `fmi2GetBoolean`: the values, or the status if not fmi2OK.
    pub fn get_boolean(&self, vrs: &[u32]) -> Result<Vec<bool>, fmi2Status> {
        let mut out = vec![0; vrs.len()];
        let status = unsafe { api::get_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        checked(status, out.iter().map(|b| *b != 0).collect())
    }
    /// `fmi2GetString`: the values, or the status if not fmi2OK.
    pub fn get_string(&self, vrs: &[u32]) -> Result<Vec<String>, fmi2Status> {
        let mut out = vec![std::ptr::null(); vrs.len()];
        let status = unsafe { api::get_string::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        checked(status, unsafe { texts(&out) })
    }
    /// `fmi2GetBooleanStatus(fmi2Terminated)`: the value, or the status if not fmi2OK.
    pub fn terminated(&self) -> Result<bool, fmi2Status> {
        let mut v: fmi2Boolean = 0;
        let status = unsafe { api::get_boolean_status::<M>(self.c, fmi2StatusKind::fmi2Terminated as i32, &mut v) };
        checked(status, v != 0)
    }
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`: the value, or the status if not fmi2OK.
    pub fn last_successful_time(&self) -> Result<f64, fmi2Status> {
        let mut v = f64::NAN;
        let status =
            unsafe { api::get_real_status::<M>(self.c, fmi2StatusKind::fmi2LastSuccessfulTime as i32, &mut v) };
        checked(status, v)
    }
    crate::driver_fmu_state_methods!(fmi2FMUstate, fmi2Status, fmi2Byte);
}

impl<M: Model> Drop for Driver<M> {
    fn drop(&mut self) {
        unsafe { api::free_instance::<M>(self.c) }
    }
}

//! A test driver for any [`Model`] through the FMI 3.0 layer (the same generic functions the
//! exported symbols call), with a logger that records every message. FMI 3.0's `logMessage` is
//! not variadic, so the recorder is a plain `extern "C"` function (no ABI shim, unlike
//! `fmi2::testing`).
//!
//! ```
//! # use fmi3::testing::Driver;
//! # fn demo<M: fmi2::Model>() {
//! let d = Driver::<M>::new(true).expect("instantiate");
//! d.init(0.0);
//! assert_eq!(d.step(0.0, 0.1).status, fmi3::ffi::fmi3Status::fmi3OK, "{:#?}", d.logs());
//! # }
//! ```
//!
//! The `fmi3FMUState` arguments must come from the same driver's `get_state`/`deserialize`.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use crate::api;
use crate::ffi::*;
use crate::layout::Layout;
use crate::snapshot;
use fmi2::testing::{checked, text, texts, Message, Recorder, Status};
use fmi2::Model;
use std::ffi::{c_void, CString};
use std::marker::PhantomData;
use std::os::raw::c_char;

/// One recorded log call.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The status the FMU passed.
    pub status: fmi3Status,
    /// The category the FMU passed.
    pub category: String,
    /// The message.
    pub message: String,
    /// The instanceEnvironment pointer the FMU passed back.
    pub env: usize,
}

impl Message for Record {
    fn message(&self) -> &str {
        &self.message
    }
    fn is_error(&self) -> bool {
        self.status == fmi3Status::fmi3Error
    }
}

/// What a test passes as instanceEnvironment to [`recorder`]: the records land here
/// ([`fmi2::testing::Recorder`] of this layer's records).
pub type Env = Recorder<Record>;

/// The recording `logMessage` callback.
///
/// # Safety
/// `env` must be NULL (ignored) or point to an [`Env`]; the strings NULL or NUL-terminated.
pub unsafe extern "C" fn recorder(env: *mut c_void, status: fmi3Status, category: fmi3String, message: fmi3String) {
    if env.is_null() {
        return;
    }
    let e = &*(env as *const Env);
    e.push(Record { status, category: text(category), message: text(message), env: env as usize });
}

/// The output arguments of one `fmi3DoStep`, and its status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The returned status.
    pub status: fmi3Status,
    /// `eventHandlingNeeded`.
    pub event_handling_needed: bool,
    /// `terminateSimulation`.
    pub terminate_simulation: bool,
    /// `earlyReturn`.
    pub early_return: bool,
    /// `lastSuccessfulTime`.
    pub last_successful_time: f64,
}

impl Step {
    /// Runs one `fmi3DoStep` given its output arguments (`eventHandlingNeeded`,
    /// `terminateSimulation`, `earlyReturn`, `lastSuccessfulTime`), preset to values the FMU
    /// must overwrite, and collects them with the status.
    pub fn of(do_step: impl FnOnce(&mut bool, &mut bool, &mut bool, &mut f64) -> fmi3Status) -> Step {
        let (mut e, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        let status = do_step(&mut e, &mut term, &mut early, &mut last);
        Step {
            status,
            event_handling_needed: e,
            terminate_simulation: term,
            early_return: early,
            last_successful_time: last,
        }
    }
}

impl Status for fmi3Status {
    const OK: Self = fmi3Status::fmi3OK;
    const ERROR: Self = fmi3Status::fmi3Error;
}

/// One instance of `M` driven through the layer, with its recorded log.
pub struct Driver<M: Model> {
    /// The instance, for calling [`crate::api`] functions the driver does not wrap.
    pub c: fmi3Instance,
    env: Box<Env>,
    _m: PhantomData<M>,
}

// The layer allows an instance to move between threads (one at a time).
unsafe impl<M: Model> Send for Driver<M> {}

impl<M: Model> Driver<M> {
    /// The description's FMI 3.0 instantiation token.
    pub fn token() -> String {
        Layout::of(M::description()).expect("FMI 3.0 layout").token.clone()
    }

    /// fmi3InstantiateCoSimulation with the right token; `Err(log)` if it gives NULL.
    pub fn new(logging_on: bool) -> Result<Self, Vec<Record>> {
        Self::with(logging_on, false)
    }

    /// As [`Driver::new`], with `earlyReturnAllowed`.
    pub fn with(logging_on: bool, early_return_allowed: bool) -> Result<Self, Vec<Record>> {
        let env = Box::<Env>::default();
        let token = CString::new(Self::token()).expect("token without NUL");
        let c = unsafe {
            api::instantiate_co_simulation::<M>(
                c"test".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                logging_on,
                false,
                early_return_allowed,
                std::ptr::null(),
                0,
                &*env as *const Env as *mut c_void,
                Some(recorder),
                None,
            )
        };
        let recs = env.logs();
        if c.is_null() {
            return Err(recs);
        }
        Ok(Driver { c, env, _m: PhantomData })
    }

    fmi2::recorded_log_methods!(Record);

    /// The FMI 3.0 value reference of the FMI 3.0 variable `name` (panics if absent).
    pub fn vr(name: &str) -> u32 {
        let l = Layout::of(M::description()).expect("FMI 3.0 layout");
        l.vars.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no FMI 3.0 variable {name:?}")).value_reference
    }

    /// The number of values the value references `vrs` cover (their elements).
    pub fn n_values(vrs: &[u32]) -> usize {
        let l = Layout::of(M::description()).expect("FMI 3.0 layout");
        vrs.iter().map(|vr| l.variable(*vr).map(|v| v.elements.len()).unwrap_or(1)).sum()
    }

    /// `fmi3EnterInitializationMode` at `t0` (no tolerance, no stop time).
    pub fn enter(&self, t0: f64) -> fmi3Status {
        unsafe { api::enter_initialization_mode::<M>(self.c, false, 0.0, t0, false, 0.0) }
    }
    /// `fmi3ExitInitializationMode`.
    pub fn exit(&self) -> fmi3Status {
        unsafe { api::exit_initialization_mode::<M>(self.c) }
    }
    /// Enter and exit initialization at `t0`; panics with the log on failure.
    pub fn init(&self, t0: f64) {
        assert_eq!(self.enter(t0), fmi3Status::fmi3OK, "{:#?}", self.logs());
        assert_eq!(self.exit(), fmi3Status::fmi3OK, "{:#?}", self.logs());
    }
    /// `fmi3DoStep(t, h)` and its output arguments.
    pub fn step(&self, t: f64, h: f64) -> Step {
        Step::of(|e, term, early, last| unsafe { api::do_step::<M>(self.c, t, h, false, e, term, early, last) })
    }
    /// `fmi3Reset`.
    pub fn reset(&self) -> fmi3Status {
        unsafe { api::reset::<M>(self.c) }
    }
    /// `fmi3Terminate`.
    pub fn terminate(&self) -> fmi3Status {
        unsafe { api::terminate::<M>(self.c) }
    }
    /// `fmi3SetFloat64` (nValues = `vals.len()`).
    pub fn set_float64(&self, vrs: &[u32], vals: &[f64]) -> fmi3Status {
        unsafe { api::set_float64::<M>(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len()) }
    }
    /// `fmi3SetInt32`.
    pub fn set_int32(&self, vrs: &[u32], vals: &[i32]) -> fmi3Status {
        unsafe { api::set_int32::<M>(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len()) }
    }
    /// `fmi3SetInt64`.
    pub fn set_int64(&self, vrs: &[u32], vals: &[i64]) -> fmi3Status {
        unsafe { api::set_int64::<M>(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len()) }
    }
    /// `fmi3SetBoolean`.
    pub fn set_boolean(&self, vrs: &[u32], vals: &[bool]) -> fmi3Status {
        let v: Vec<u8> = vals.iter().map(|b| *b as u8).collect();
        unsafe { api::set_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }
    /// `fmi3SetString`.
    pub fn set_string(&self, vrs: &[u32], vals: &[&str]) -> fmi3Status {
        let cs: Vec<CString> = vals.iter().map(|s| CString::new(*s).expect("no NUL")).collect();
        let ps: Vec<*const c_char> = cs.iter().map(|c| c.as_ptr()).collect();
        unsafe { api::set_string::<M>(self.c, vrs.as_ptr(), vrs.len(), ps.as_ptr(), ps.len()) }
    }
    /// `fmi3GetFloat64` of every element of `vrs`: the values, or the status if not fmi3OK.
    pub fn get_float64(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi3Status> {
        let mut out = vec![f64::NAN; Self::n_values(vrs)];
        checked(unsafe { api::get_float64::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }, out)
    }
    /// `fmi3GetInt32`.
    pub fn get_int32(&self, vrs: &[u32]) -> Result<Vec<i32>, fmi3Status> {
        let mut out = vec![0; Self::n_values(vrs)];
        checked(unsafe { api::get_int32::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }, out)
    }
    /// `fmi3GetInt64`.
    pub fn get_int64(&self, vrs: &[u32]) -> Result<Vec<i64>, fmi3Status> {
        let mut out = vec![0; Self::n_values(vrs)];
        checked(unsafe { api::get_int64::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }, out)
    }
    /// `fmi3GetBoolean`.
    pub fn get_boolean(&self, vrs: &[u32]) -> Result<Vec<bool>, fmi3Status> {
        let mut out = vec![false; Self::n_values(vrs)];
        checked(unsafe { api::get_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }, out)
    }
    /// `fmi3GetString`.
    pub fn get_string(&self, vrs: &[u32]) -> Result<Vec<String>, fmi3Status> {
        let mut out = vec![std::ptr::null(); Self::n_values(vrs)];
        let status = unsafe { api::get_string::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        checked(status, unsafe { texts(&out) })
    }
    fmi2::driver_fmu_state_methods!(fmi3FMUState, fmi3Status, fmi3Byte);
}

impl<M: Model> Drop for Driver<M> {
    fn drop(&mut self) {
        unsafe { api::free_instance::<M>(self.c) }
    }
}

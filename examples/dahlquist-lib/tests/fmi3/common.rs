//! Test harness: calls the exported `fmi3*` functions of dahlquist.fmu's FMI 3.0 library
//! (`dahlquist-lib`) directly, with the layer's recording logger.
#![allow(dead_code)]

use dahlquist::description::vr;
use dahlquist_lib::*;
use fmi2::testing::{checked, new_state, texts};
use fmi3::ffi::*;
/// This version's status, FMU-state and byte types (for tests/shared).
#[allow(unused_imports)]
pub use fmi3::ffi::{fmi3Byte as Byte, fmi3FMUState as State, fmi3Status as Status};
pub use fmi3::testing::{recorder, Env, Record as Rec, Step};
use std::ffi::{c_void, CStr, CString};
use std::os::raw::c_char;

pub use fmi3::ffi::fmi3Status::*;

pub fn token() -> CString {
    CString::new(fmi3::testing::Driver::<dahlquist::Dahlquist>::token()).unwrap()
}

/// One instance plus its recorded log.
pub struct Fmu {
    pub c: fmi3Instance,
    pub env: Box<Env>,
    /// Whether it is a Model Exchange instance (else Co-Simulation).
    pub model_exchange: bool,
}

unsafe impl Send for Fmu {}

/// The arguments of fmi3InstantiateCoSimulation a test varies.
pub struct Args<'a> {
    pub name: Option<&'a str>,
    pub token: Option<&'a CStr>,
    pub logging_on: bool,
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    pub required: &'a [u32],
    pub log: bool,
}

impl Default for Args<'_> {
    fn default() -> Self {
        Args {
            name: Some("inst"),
            token: None,
            logging_on: false,
            event_mode_used: false,
            early_return_allowed: false,
            required: &[],
            log: true,
        }
    }
}

impl Fmu {
    pub fn new(logging_on: bool) -> Fmu {
        Self::try_new(Args { logging_on, ..Args::default() }).expect("instantiate")
    }

    /// A Model Exchange instance (fmi3InstantiateModelExchange).
    pub fn new_model_exchange(logging_on: bool) -> Fmu {
        let env = Box::<Env>::default();
        let tok = token();
        let c = unsafe {
            fmi3InstantiateModelExchange(
                c"inst".as_ptr(),
                tok.as_ptr(),
                c"/tmp/resources/".as_ptr(),
                false,
                logging_on,
                &*env as *const Env as *mut c_void,
                Some(recorder),
            )
        };
        assert!(!c.is_null(), "{:#?}", env.logs());
        Fmu { c, env, model_exchange: true }
    }

    pub fn try_new(a: Args) -> Result<Fmu, Vec<Rec>> {
        let env = Box::<Env>::default();
        let name = a.name.map(|n| CString::new(n).unwrap());
        let tok = token();
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                name.as_ref().map_or(std::ptr::null(), |n| n.as_ptr()),
                a.token.unwrap_or(&tok).as_ptr(),
                c"/tmp/resources/".as_ptr(),
                false,
                a.logging_on,
                a.event_mode_used,
                a.early_return_allowed,
                a.required.as_ptr(),
                a.required.len(),
                &*env as *const Env as *mut c_void,
                if a.log { Some(recorder) } else { None },
                None,
            )
        };
        drop(name); // the FMU must not keep it
        if c.is_null() {
            Err(env.logs())
        } else {
            Ok(Fmu { c, env, model_exchange: false })
        }
    }

    /// Another instance of the same interface (loggingOn = false).
    pub fn sibling(&self) -> Fmu {
        if self.model_exchange {
            Fmu::new_model_exchange(false)
        } else {
            Fmu::new(false)
        }
    }

    /// fmi3FreeInstance now; returns the log.
    pub fn free(mut self) -> Vec<Rec> {
        unsafe { fmi3FreeInstance(self.c) };
        self.c = std::ptr::null_mut();
        self.logs()
    }

    fmi2::recorded_log_methods!(Rec);

    pub fn enter(&self, t0: f64) -> fmi3Status {
        unsafe { fmi3EnterInitializationMode(self.c, false, 0.0, t0, false, 0.0) }
    }
    pub fn exit(&self) -> fmi3Status {
        unsafe { fmi3ExitInitializationMode(self.c) }
    }
    pub fn init(&self, t0: f64) {
        assert_eq!(self.enter(t0), fmi3OK, "{:#?}", self.logs());
        assert_eq!(self.exit(), fmi3OK, "{:#?}", self.logs());
    }
    pub fn step(&self, t: f64, h: f64) -> Step {
        Step::of(|e, term, early, last| unsafe { fmi3DoStep(self.c, t, h, false, e, term, early, last) })
    }
    pub fn terminate(&self) -> fmi3Status {
        unsafe { fmi3Terminate(self.c) }
    }
    pub fn reset(&self) -> fmi3Status {
        unsafe { fmi3Reset(self.c) }
    }
    pub fn set_float64(&self, vrs: &[u32], vals: &[f64]) -> fmi3Status {
        unsafe { fmi3SetFloat64(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len()) }
    }
    pub fn set_int32(&self, vrs: &[u32], vals: &[i32]) -> fmi3Status {
        unsafe { fmi3SetInt32(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len()) }
    }
    pub fn set_boolean(&self, vrs: &[u32], vals: &[bool]) -> fmi3Status {
        let v: Vec<u8> = vals.iter().map(|b| *b as u8).collect();
        unsafe { fmi3SetBoolean(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }
    pub fn set_string(&self, vrs: &[u32], vals: &[&str]) -> fmi3Status {
        let cs: Vec<CString> = vals.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ps: Vec<*const c_char> = cs.iter().map(|c| c.as_ptr()).collect();
        unsafe { fmi3SetString(self.c, vrs.as_ptr(), vrs.len(), ps.as_ptr(), ps.len()) }
    }
    pub fn get_float64(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi3Status> {
        let mut out = vec![f64::NAN; vrs.len()];
        checked(unsafe { fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }, out)
    }
    pub fn get_int32(&self, vrs: &[u32]) -> Result<Vec<i32>, fmi3Status> {
        let mut out = vec![-1; vrs.len()];
        checked(unsafe { fmi3GetInt32(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }, out)
    }
    pub fn get_boolean(&self, vrs: &[u32]) -> Result<Vec<bool>, fmi3Status> {
        let mut out = vec![false; vrs.len()];
        checked(unsafe { fmi3GetBoolean(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }, out)
    }
    pub fn get_string(&self, vrs: &[u32]) -> Result<Vec<String>, fmi3Status> {
        let mut out = vec![std::ptr::null(); vrs.len()];
        let status = unsafe { fmi3GetString(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        checked(status, unsafe { texts(&out) })
    }
    pub fn x(&self) -> f64 {
        self.get_float64(&[vr::X]).expect("get x")[0]
    }
    pub fn get_state(&self) -> fmi3FMUState {
        new_state(|s| unsafe { fmi3GetFMUState(self.c, s) }).unwrap_or_else(|st| panic!("{st:?}: {:#?}", self.logs()))
    }
    pub fn serialize(&self, s: fmi3FMUState) -> Vec<u8> {
        fmi2::testing::serialized(
            |n| unsafe { fmi3SerializedFMUStateSize(self.c, s, n) },
            |buf| unsafe { fmi3SerializeFMUState(self.c, s, buf.as_mut_ptr(), buf.len()) },
        )
        .expect("serialize")
    }
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi3Status, fmi3FMUState) {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        let st = unsafe { fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut s) };
        (st, s)
    }
    pub fn free_state(&self, mut s: fmi3FMUState) {
        assert_eq!(unsafe { fmi3FreeFMUState(self.c, &mut s) }, fmi3OK);
        assert!(s.is_null());
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        if std::thread::panicking() {
            unsafe { fmi3FreeInstance(self.c) };
            return;
        }
        for r in self.logs() {
            assert_eq!(r.env, self.env_ptr(), "every log call passes the instanceEnvironment pointer");
        }
        unsafe { fmi3FreeInstance(self.c) };
    }
}

/// fmi3Reset brings the instance back: it initializes at 0 and steps again.
#[track_caller]
pub fn assert_reset_recovers(f: &Fmu) {
    assert_eq!(f.reset(), fmi3OK);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1).status, fmi3OK);
}

/// Initializes `fmu` at t = 0 with k = -1000: x e^{1000 h} overflows in a step of h = 1, which
/// dahlquist discards.
pub fn start_unstable(fmu: &Fmu) {
    assert_eq!(fmu.set_float64(&[vr::K], &[-1000.0]), fmi3OK);
    fmu.init(0.0);
}

//! Test harness: calls the exported `fmi2*` functions of dahlquist.fmu's library
//! (`dahlquist-lib`) directly, with the layer's recording logger (`fmi2::testing`, whose module doc
//! explains the test-only ABI shim for the variadic logger).
#![allow(dead_code)]

use dahlquist::description::vr;
use dahlquist_lib::*;
use fmi2::ffi::*;
use fmi2::testing::{checked, new_state, texts};
use std::ffi::{c_void, CStr, CString};
use std::os::raw::c_char;

// the layer's own test recorder (module doc of fmi2::testing: the same ABI shim)
/// This version's status, FMU-state and byte types (for tests/shared).
#[allow(unused_imports)]
pub use fmi2::ffi::{fmi2Byte as Byte, fmi2FMUstate as State, fmi2Status as Status};
pub use fmi2::testing::{recording_logger as logger, Env, Record as Rec};

pub fn guid() -> CString {
    use fmi2::Model;
    CString::new(dahlquist::Dahlquist::description().guid()).unwrap()
}

/// One instance plus its recorded log.
pub struct Fmu {
    pub c: fmi2Component,
    pub env: Box<Env>,
    pub functions: Box<fmi2CallbackFunctions>,
    /// The fmuType it was instantiated with.
    pub ty: i32,
}

unsafe impl Send for Fmu {}

impl Fmu {
    pub fn new(logging_on: bool) -> Fmu {
        Self::try_new("inst", fmi2Type::fmi2CoSimulation as i32, &guid(), logging_on).expect("instantiate")
    }

    /// A Model Exchange instance (fmuType fmi2ModelExchange).
    pub fn new_model_exchange(logging_on: bool) -> Fmu {
        Self::try_new("inst", fmi2Type::fmi2ModelExchange as i32, &guid(), logging_on).expect("instantiate")
    }

    pub fn try_new(name: &str, ty: i32, guid: &CStr, logging_on: bool) -> Result<Fmu, Vec<Rec>> {
        let env = Box::<Env>::default();
        let functions = Box::new(fmi2CallbackFunctions::with_logger(logger(), &*env as *const Env as *mut c_void));
        let name = CString::new(name).unwrap();
        let c = unsafe {
            fmi2Instantiate(name.as_ptr(), ty, guid.as_ptr(), std::ptr::null(), &*functions, 0, logging_on as i32)
        };
        drop(name); // the FMU must have copied it
        if c.is_null() {
            Err(env.logs())
        } else {
            Ok(Fmu { c, env, functions, ty })
        }
    }

    /// Another instance of the same fmuType (loggingOn = false).
    pub fn sibling(&self) -> Fmu {
        Self::try_new("inst", self.ty, &guid(), false).expect("instantiate")
    }

    /// fmi2FreeInstance now; returns the log.
    pub fn free(mut self) -> Vec<Rec> {
        unsafe { fmi2FreeInstance(self.c) };
        self.c = std::ptr::null_mut();
        self.logs()
    }

    fmi2::recorded_log_methods!(Rec);

    pub fn setup(&self, t0: f64) -> fmi2Status {
        unsafe { fmi2SetupExperiment(self.c, 0, 0.0, t0, 0, 0.0) }
    }
    pub fn enter(&self) -> fmi2Status {
        unsafe { fmi2EnterInitializationMode(self.c) }
    }
    pub fn exit(&self) -> fmi2Status {
        unsafe { fmi2ExitInitializationMode(self.c) }
    }
    /// Setup at t0, enter and exit initialization.
    pub fn init(&self, t0: f64) {
        assert_eq!(self.setup(t0), fmi2Status::fmi2OK);
        assert_eq!(self.enter(), fmi2Status::fmi2OK);
        assert_eq!(self.exit(), fmi2Status::fmi2OK, "{:#?}", self.logs());
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, 0) }
    }
    pub fn set_real(&self, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    pub fn set_integer(&self, vrs: &[u32], vals: &[i32]) -> fmi2Status {
        unsafe { fmi2SetInteger(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    pub fn set_boolean(&self, vrs: &[u32], vals: &[bool]) -> fmi2Status {
        let v: Vec<i32> = vals.iter().map(|b| *b as i32).collect();
        unsafe { fmi2SetBoolean(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    pub fn set_string(&self, vrs: &[u32], vals: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = vals.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ps: Vec<*const c_char> = cs.iter().map(|c| c.as_ptr()).collect();
        unsafe { fmi2SetString(self.c, vrs.as_ptr(), vrs.len(), ps.as_ptr()) }
    }
    pub fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let mut out = vec![f64::NAN; vrs.len()];
        checked(unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }, out)
    }
    pub fn get_integer(&self, vrs: &[u32]) -> Result<Vec<i32>, fmi2Status> {
        let mut out = vec![-1; vrs.len()];
        checked(unsafe { fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }, out)
    }
    pub fn get_boolean(&self, vrs: &[u32]) -> Result<Vec<bool>, fmi2Status> {
        let mut out = vec![-1; vrs.len()];
        let status = unsafe { fmi2GetBoolean(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        checked(status, out.iter().map(|b| *b != 0).collect())
    }
    pub fn get_string(&self, vrs: &[u32]) -> Result<Vec<String>, fmi2Status> {
        let mut out = vec![std::ptr::null(); vrs.len()];
        let status = unsafe { fmi2GetString(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        checked(status, unsafe { texts(&out) })
    }
    pub fn x(&self) -> f64 {
        self.get_real(&[vr::X]).expect("get x")[0]
    }
    pub fn get_state(&self) -> fmi2FMUstate {
        new_state(|s| unsafe { fmi2GetFMUstate(self.c, s) }).unwrap_or_else(|st| panic!("{st:?}: {:#?}", self.logs()))
    }
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        fmi2::testing::serialized(
            |n| unsafe { fmi2SerializedFMUstateSize(self.c, s, n) },
            |buf| unsafe { fmi2SerializeFMUstate(self.c, s, buf.as_mut_ptr() as *mut fmi2Byte, buf.len()) },
        )
        .expect("serialize")
    }
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut s) };
        (st, s)
    }
    pub fn free_state(&self, mut s: fmi2FMUstate) {
        assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut s) }, fmi2Status::fmi2OK);
        assert!(s.is_null());
    }
    pub fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        let s = unsafe { fmi2GetRealStatus(self.c, fmi2StatusKind::fmi2LastSuccessfulTime as i32, &mut t) };
        (s, t)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        if std::thread::panicking() {
            unsafe { fmi2FreeInstance(self.c) };
            return;
        }
        for r in self.logs() {
            assert_eq!(r.format, "%s", "every log call uses a \"%s\" format");
            assert_eq!(r.env, self.env_ptr(), "every log call passes the environment pointer");
            assert_eq!(r.name, "inst", "every log call passes the instance name");
        }
        unsafe { fmi2FreeInstance(self.c) };
    }
}

/// Initializes `fmu` at t = 0 in a state in which the step is discarded: k = -1000, so
/// x e^{1000 h} overflows to infinity in a step of h = 1.
pub fn start_unstable(fmu: &Fmu) {
    assert_eq!(fmu.set_real(&[vr::K], &[-1000.0]), fmi2Status::fmi2OK);
    fmu.init(0.0);
}

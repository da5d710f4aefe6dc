//! The FMI 2.0 ABI: the `fmi2*` symbol table ([`Api`]), the recording logger and the instance ([`Inst`]).

use crate::load::{text, Instance};
use crate::{Kind, St, C, KINDS, WARNING};
use fmi2::ffi::{fmi2CallbackFunctions, fmi2CallbackLogger};
use std::ffi::{c_void, CString};
use std::os::raw::{c_char, c_int};
use std::sync::{Mutex, OnceLock};

impl Kind {
    pub fn api(self) -> &'static Api {
        static APIS: OnceLock<[Api; 3]> = OnceLock::new();
        &APIS.get_or_init(|| KINDS.map(Api::load))[self as usize]
    }
}

type Vr = *const u32;
symbol_table! {
    /// The `fmi2*` functions of one loaded library. Statuses are read as `c_int`, so a value
    /// outside the enumeration is seen, never undefined behaviour.
    Api {
        get_types_platform: b"fmi2GetTypesPlatform\0" => fn() -> *const c_char;
        get_version: b"fmi2GetVersion\0" => fn() -> *const c_char;
        set_debug_logging: b"fmi2SetDebugLogging\0" => fn(C, c_int, usize, *const *const c_char) -> St;
        instantiate: b"fmi2Instantiate\0" => fn(*const c_char, c_int, *const c_char, *const c_char, *const fmi2CallbackFunctions, c_int, c_int) -> C;
        free_instance: b"fmi2FreeInstance\0" => fn(C);
        setup_experiment: b"fmi2SetupExperiment\0" => fn(C, c_int, f64, f64, c_int, f64) -> St;
        enter_initialization_mode: b"fmi2EnterInitializationMode\0" => fn(C) -> St;
        exit_initialization_mode: b"fmi2ExitInitializationMode\0" => fn(C) -> St;
        terminate: b"fmi2Terminate\0" => fn(C) -> St;
        reset: b"fmi2Reset\0" => fn(C) -> St;
        get_real: b"fmi2GetReal\0" => fn(C, Vr, usize, *mut f64) -> St;
        get_integer: b"fmi2GetInteger\0" => fn(C, Vr, usize, *mut c_int) -> St;
        get_boolean: b"fmi2GetBoolean\0" => fn(C, Vr, usize, *mut c_int) -> St;
        get_string: b"fmi2GetString\0" => fn(C, Vr, usize, *mut *const c_char) -> St;
        set_real: b"fmi2SetReal\0" => fn(C, Vr, usize, *const f64) -> St;
        set_integer: b"fmi2SetInteger\0" => fn(C, Vr, usize, *const c_int) -> St;
        set_boolean: b"fmi2SetBoolean\0" => fn(C, Vr, usize, *const c_int) -> St;
        set_string: b"fmi2SetString\0" => fn(C, Vr, usize, *const *const c_char) -> St;
        get_fmu_state: b"fmi2GetFMUstate\0" => fn(C, *mut *mut c_void) -> St;
        set_fmu_state: b"fmi2SetFMUstate\0" => fn(C, *mut c_void) -> St;
        free_fmu_state: b"fmi2FreeFMUstate\0" => fn(C, *mut *mut c_void) -> St;
        serialized_fmu_state_size: b"fmi2SerializedFMUstateSize\0" => fn(C, *mut c_void, *mut usize) -> St;
        serialize_fmu_state: b"fmi2SerializeFMUstate\0" => fn(C, *mut c_void, *mut c_char, usize) -> St;
        deserialize_fmu_state: b"fmi2DeSerializeFMUstate\0" => fn(C, *const c_char, usize, *mut *mut c_void) -> St;
        get_directional_derivative: b"fmi2GetDirectionalDerivative\0" => fn(C, Vr, usize, Vr, usize, *const f64, *mut f64) -> St;
        set_real_input_derivatives: b"fmi2SetRealInputDerivatives\0" => fn(C, Vr, usize, *const c_int, *const f64) -> St;
        get_real_output_derivatives: b"fmi2GetRealOutputDerivatives\0" => fn(C, Vr, usize, *const c_int, *mut f64) -> St;
        do_step: b"fmi2DoStep\0" => fn(C, f64, f64, c_int) -> St;
        cancel_step: b"fmi2CancelStep\0" => fn(C) -> St;
        get_status: b"fmi2GetStatus\0" => fn(C, c_int, *mut c_int) -> St;
        get_real_status: b"fmi2GetRealStatus\0" => fn(C, c_int, *mut f64) -> St;
        get_integer_status: b"fmi2GetIntegerStatus\0" => fn(C, c_int, *mut c_int) -> St;
        get_boolean_status: b"fmi2GetBooleanStatus\0" => fn(C, c_int, *mut c_int) -> St;
        get_string_status: b"fmi2GetStringStatus\0" => fn(C, c_int, *mut *const c_char) -> St;
    }
}

/// One logged message.
#[derive(Debug, Clone)]
pub struct Rec {
    pub status: c_int,
    pub category: String,
    pub format: String,
    pub message: String,
}

/// What an instance gets as componentEnvironment: its log.
#[derive(Default)]
pub struct Env {
    pub recs: Mutex<Vec<Rec>>,
    /// Messages seen in all (kept when `recs` is drained).
    pub count: std::sync::atomic::AtomicUsize,
    /// Keep no text (long runs): only count.
    pub count_only: std::sync::atomic::AtomicBool,
}

unsafe extern "C" fn recorder(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    use std::sync::atomic::Ordering::Relaxed;
    // never panic here: an unwind would cross the FMU's C frames
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            return;
        }
        let e = &*(env as *const Env);
        e.count.fetch_add(1, Relaxed);
        if e.count_only.load(Relaxed) {
            return;
        }
        let rec = Rec { status, category: text(category), format: text(format), message: text(message) };
        let mut g = e.recs.lock().unwrap_or_else(|p| p.into_inner());
        g.push(rec);
    });
}

/// The recording logger as the importer's variadic type (see the module doc).
pub fn logger() -> fmi2CallbackLogger {
    type Fixed = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char);
    // SAFETY: test-only ABI shim, see the module doc
    unsafe { std::mem::transmute::<Fixed, fmi2CallbackLogger>(recorder as Fixed) }
}

/// One instance, its callbacks and its log. Freed on drop.
pub struct Inst {
    pub kind: Kind,
    pub api: &'static Api,
    pub c: C,
    pub env: Box<Env>,
    pub functions: Box<fmi2CallbackFunctions>,
    _name: CString,
}

// an instance is used by one thread at a time (moved into it)
unsafe impl Send for Inst {}

impl Instance for Inst {
    type Record = Rec;

    /// fmi2Instantiate with valid arguments; `None` if it returns NULL.
    fn new(kind: Kind, name: &str, logging_on: bool) -> Option<Inst> {
        let api = kind.api();
        let env = Box::<Env>::default();
        let functions = Box::new(fmi2CallbackFunctions::with_logger(logger(), &*env as *const Env as *mut c_void));
        let name = CString::new(name).unwrap();
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                1,
                kind.guid().as_ptr(),
                c"file:///tmp".as_ptr(),
                &*functions,
                0,
                logging_on as c_int,
            )
        };
        (!c.is_null()).then(|| Inst { kind, api, c, env, functions, _name: name })
    }

    /// fmi2SetupExperiment, enter and exit initialization.
    fn init(&self, t0: f64) -> St {
        unsafe {
            let s = (self.api.setup_experiment)(self.c, 0, 0.0, t0, 0, 0.0);
            if s > WARNING {
                return s;
            }
            let s = (self.api.enter_initialization_mode)(self.c);
            if s > WARNING {
                return s;
            }
            (self.api.exit_initialization_mode)(self.c)
        }
    }

    fn step_status(&self, t: f64, h: f64) -> St {
        self.step(t, h)
    }

    instance_of_table!(c_char);
}

impl Inst {
    pub fn take_log(&self) -> Vec<Rec> {
        std::mem::take(&mut *self.env.recs.lock().unwrap())
    }

    pub fn step(&self, t: f64, h: f64) -> St {
        unsafe { (self.api.do_step)(self.c, t, h, 1) }
    }

    pub fn get_reals(&self, vrs: &[u32]) -> (St, Vec<f64>) {
        let mut v = vec![0.0; vrs.len()];
        let s = unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn get_integers(&self, vrs: &[u32]) -> (St, Vec<c_int>) {
        let mut v = vec![0; vrs.len()];
        let s = unsafe { (self.api.get_integer)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn set_reals(&self, vrs: &[u32], vals: &[f64]) -> St {
        assert_eq!(vrs.len(), vals.len());
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }

    pub fn set_integers(&self, vrs: &[u32], vals: &[c_int]) -> St {
        assert_eq!(vrs.len(), vals.len());
        unsafe { (self.api.set_integer)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
}

impl Drop for Inst {
    fn drop(&mut self) {
        unsafe { (self.api.free_instance)(self.c) }
    }
}

//! Harness of the robustness suite: each FMU's shared library loaded with `libloading` and
//! called through its `fmi2*` symbols (and, in [`v3`], its `fmi3*` ones), as an importer does,
//! with a recording logger.
//!
//! The libraries are the cdylibs cargo builds for this crate's (unused) dependencies:
//! `librdmv_plant_lib.so`, `librdmv_lmpc_lib.so`, `librdmv_mpc_lib.so`, looked up in
//! `$RDMV_FMU_LIB_DIR`, else next to the test executable (`target/release/deps`) and its
//! parent (`target/release`). The GUID and the variables come from the description tables
//! the libraries are built from.
//!
//! The importer's logger is C-variadic, which stable Rust cannot define. The layer always
//! calls it as `(env, name, status, category, "%s", message)`, so the recorder is a fixed
//! 6-argument `extern "C"` function cast to the variadic type: on x86_64 System V and
//! AArch64 Linux a variadic call passes these six arguments as a non-variadic one does.
//! TEST-ONLY (a real importer supplies a true variadic function).
#![allow(clippy::missing_safety_doc)]

/// A symbol table: the struct `$table` of one loaded FMU library ([`open_library`]) and its
/// functions (field `$field`: symbol `$sym`, of that C type), loaded by `$table::load(kind)`,
/// which panics on a missing symbol; `$table::SYMBOLS` names them.
macro_rules! symbol_table {
    ($(#[$doc:meta])* $table:ident { $($field:ident : $sym:literal => fn($($a:ty),*) $(-> $r:ty)?;)* }) => {
        $(#[$doc])*
        pub struct $table {
            _lib: libloading::Library,
            $(pub $field: unsafe extern "C" fn($($a),*) $(-> $r)?,)*
        }
        impl $table {
            /// The symbol names the table loads.
            pub const SYMBOLS: &[&str] =
                &[$(unsafe { std::str::from_utf8_unchecked($sym.split_last().unwrap().1) }),*];

            fn load(kind: $crate::Kind) -> $table {
                let (path, lib) = $crate::open_library(kind.lib_stem());
                unsafe {
                    $(let $field = $crate::symbol::<unsafe extern "C" fn($($a),*) $(-> $r)?>(&lib, &path, $sym);)*
                    $table { _lib: lib, $($field,)* }
                }
            }
        }
    };
}

/// The [`Instance`] methods both instance types have alike, in their `impl Instance`: the type's
/// fields `api` (a symbol table with `reset` and the six FMU-state functions), `c` and `env`
/// (its `recs`), `$b` the byte type of the serialized buffers.
macro_rules! instance_of_table {
    ($b:ty) => {
        type Byte = $b;

        fn recs(&self) -> &std::sync::Mutex<Vec<Self::Record>> {
            &self.env.recs
        }

        fn handle(&self) -> $crate::C {
            self.c
        }

        fn reset(&self) -> $crate::St {
            // SAFETY: the instance is live until it is dropped
            unsafe { (self.api.reset)(self.c) }
        }

        fn state_fns(&self) -> $crate::StateFns<$b> {
            let a = self.api;
            $crate::StateFns {
                get: a.get_fmu_state,
                set: a.set_fmu_state,
                free: a.free_fmu_state,
                size: a.serialized_fmu_state_size,
                serialize: a.serialize_fmu_state,
                deserialize: a.deserialize_fmu_state,
            }
        }
    };
}

pub mod memory_checks;
pub mod v3;

use fmi2::ffi::{fmi2CallbackFunctions, fmi2CallbackLogger};
use model_description::{BaseType, ModelDescription};
use std::ffi::{c_void, CStr, CString};
use std::os::raw::{c_char, c_int};
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

pub type C = *mut c_void;
pub type St = c_int;
pub const OK: St = 0;
pub const WARNING: St = 1;
pub const DISCARD: St = 2;
pub const ERROR: St = 3;
pub const FATAL: St = 4;

/// The three FMUs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    Plant,
    Lmpc,
    Mpc,
}

pub const KINDS: [Kind; 3] = [Kind::Plant, Kind::Lmpc, Kind::Mpc];

impl Kind {
    pub fn lib_stem(self) -> &'static str {
        match self {
            Kind::Plant => "rdmv_plant_lib",
            Kind::Lmpc => "rdmv_lmpc_lib",
            Kind::Mpc => "rdmv_mpc_lib",
        }
    }

    pub fn description(self) -> &'static ModelDescription {
        static MD: OnceLock<[ModelDescription; 3]> = OnceLock::new();
        let all = MD.get_or_init(|| {
            use fmu_controller::description::{lmpc, mpc};
            [fmu_plant::description::description(), lmpc(), mpc()]
        });
        &all[self as usize]
    }

    pub fn guid(self) -> &'static CStr {
        static G: OnceLock<[CString; 3]> = OnceLock::new();
        &G.get_or_init(|| KINDS.map(|k| CString::new(k.description().guid()).unwrap()))[self as usize]
    }

    pub fn api(self) -> &'static Api {
        static APIS: OnceLock<[Api; 3]> = OnceLock::new();
        &APIS.get_or_init(|| KINDS.map(Api::load))[self as usize]
    }

    pub fn vr(self, name: &str) -> u32 {
        self.description().vr(name)
    }

    /// The value references of one base type.
    pub fn vrs_of(self, ty: BaseType) -> Vec<u32> {
        self.description().variables.iter().filter(|v| v.base_type() == ty).map(|v| v.value_reference).collect()
    }
}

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

/// The value of the environment variable `name` (a size or seed of a run), else `default`.
pub fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// Resident set size of this process in bytes (/proc/self/statm).
pub fn rss_bytes() -> u64 {
    let s = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = s.split_whitespace().nth(1).expect("rss field").parse().expect("pages");
    pages * 4096
}

/// CPU time of the calling thread in seconds (insensitive to other processes' load).
pub fn thread_cpu_seconds() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: a valid out-pointer
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// One process-wide lock: tests that measure memory or time run alone.
pub fn exclusive() -> std::sync::MutexGuard<'static, ()> {
    static L: Mutex<()> = Mutex::new(());
    L.lock().unwrap_or_else(|p| p.into_inner())
}

/// A small seeded generator (SplitMix64): sequences are reproducible from one u64 forever.
#[derive(Clone, Debug)]
pub struct Gen(pub u64);

impl Gen {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in 0..n (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
    /// One of `xs`, each as often as its weight: the same draw as [`Gen::pick`] from the list
    /// with each value repeated weight times, in order.
    pub fn pick_weighted<T: Copy>(&mut self, xs: &[(T, usize)]) -> T {
        let mut k = self.below(xs.iter().map(|(_, w)| w).sum());
        for &(x, w) in xs {
            if k < w {
                return x;
            }
            k -= w;
        }
        unreachable!("k < the sum of the weights")
    }
}

/// The closed loop plant + controller through the C ABI, Gauss-Seidel as the project's master:
/// the controller steps with the plant's outputs at t, then the plant with its new inputs.
pub struct Loop {
    pub plant: Inst,
    pub ctrl: Inst,
    pub t: f64,
    pub h: f64,
    meas_plant: Vec<u32>,
    meas_ctrl: Vec<u32>,
    tau_ctrl: Vec<u32>,
    tau_plant: Vec<u32>,
    buf: Vec<f64>,
}

/// The closed loop plant + controller through either ABI, FMI 2.0 ([`Loop`]) or FMI 3.0
/// ([`v3::Loop3`]).
pub trait ClosedLoop: Sized {
    /// The plant (its noise seeded with `plant_seed`) and the controller `ctrl`, instantiated.
    fn new(ctrl: Kind, plant_seed: i32, logging_on: bool) -> Self;
    /// Both initialized at `t0`.
    fn init(&mut self, t0: f64);
    /// One communication step; the worst status of the two.
    fn step(&mut self) -> St;
    /// Every Real (Float64) of both instances in the FMI 2.0 table's order (plant first), the
    /// wall-clock diagnostics left out if asked.
    fn snapshot(&self, skip_wall_clock: bool) -> Vec<f64>;

    /// `steps` communication steps, each accepted; after each, the bits of the snapshot without
    /// the wall-clock diagnostics.
    fn run_bits(&mut self, steps: usize) -> Vec<Vec<u64>> {
        (0..steps)
            .map(|_| {
                assert!(self.step() <= WARNING);
                self.snapshot(true).iter().map(|x| x.to_bits()).collect()
            })
            .collect()
    }

    /// [`ClosedLoop::run_bits`] of a new loop (logging off) from t = 0.
    fn trajectory_bits(ctrl: Kind, plant_seed: i32, steps: usize) -> Vec<Vec<u64>> {
        let mut l = Self::new(ctrl, plant_seed, false);
        l.init(0.0);
        l.run_bits(steps)
    }
}

impl ClosedLoop for Loop {
    fn new(ctrl: Kind, plant_seed: i32, logging_on: bool) -> Loop {
        let plant = Inst::new(Kind::Plant, "plant", logging_on).expect("plant instantiates");
        let c = Inst::new(ctrl, "ctrl", logging_on).expect("controller instantiates");
        assert_eq!(plant.set_integers(&[Kind::Plant.vr("seed")], &[plant_seed]), OK);
        let names = rdmv_names();
        let meas_plant = names.measured.iter().map(|n| Kind::Plant.vr(n)).collect();
        let meas_ctrl = names.measured.iter().map(|n| ctrl.vr(n)).collect();
        let tau_ctrl = names.tau.iter().map(|n| ctrl.vr(n)).collect();
        let tau_plant = names.tau.iter().map(|n| Kind::Plant.vr(n)).collect();
        Loop { plant, ctrl: c, t: 0.0, h: 0.05, meas_plant, meas_ctrl, tau_ctrl, tau_plant, buf: Vec::new() }
    }

    fn init(&mut self, t0: f64) {
        assert_eq!(self.plant.init(t0), OK);
        assert_eq!(self.ctrl.init(t0), OK);
        self.t = t0;
    }

    fn step(&mut self) -> St {
        let (s, m) = self.plant.get_reals(&self.meas_plant);
        assert_eq!(s, OK);
        assert_eq!(self.ctrl.set_reals(&self.meas_ctrl, &m), OK);
        let sc = self.ctrl.step(self.t, self.h);
        if sc > WARNING {
            return sc;
        }
        let (s, tau) = self.ctrl.get_reals(&self.tau_ctrl);
        assert_eq!(s, OK);
        assert_eq!(self.plant.set_reals(&self.tau_plant, &tau), OK);
        self.buf = tau;
        let sp = self.plant.step(self.t, self.h);
        if sp <= WARNING {
            self.t += self.h;
        }
        sc.max(sp)
    }

    /// In VR order.
    fn snapshot(&self, skip_wall_clock: bool) -> Vec<f64> {
        let mut out = self.plant.get_reals(&Kind::Plant.vrs_of(BaseType::Real)).1;
        let ck = self.ctrl.kind;
        let vrs: Vec<u32> = ck
            .description()
            .variables
            .iter()
            .filter(|v| v.base_type() == BaseType::Real && !(skip_wall_clock && is_wall_clock(&v.name)))
            .map(|v| v.value_reference)
            .collect();
        out.extend(self.ctrl.get_reals(&vrs).1);
        out
    }
}

/// Diagnostics that measure wall-clock time (solve times): not part of the trajectory.
pub fn is_wall_clock(name: &str) -> bool {
    name.starts_with("solve.") && name.ends_with(".time")
}

/// The coupling names: the plant outputs the controller measures, the inputs it computes.
pub struct Names {
    pub measured: Vec<String>,
    pub tau: Vec<String>,
}

pub fn rdmv_names() -> Names {
    let ctrl = Kind::Lmpc.description();
    let plant = Kind::Plant.description();
    use model_description::Causality;
    let measured = ctrl.variables.iter().filter(|v| v.causality == Causality::Input).map(|v| v.name.clone()).collect();
    let tau = plant.variables.iter().filter(|v| v.causality == Causality::Input).map(|v| v.name.clone()).collect();
    Names { measured, tau }
}

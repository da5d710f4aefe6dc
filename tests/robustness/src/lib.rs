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
//!
//! By role: the crate root holds the FMUs ([`Kind`]) and the statuses; `load` the library
//! loading and the [`Instance`] trait both ABIs implement; `v2` the FMI 2.0 symbol table
//! ([`Api`]), recording logger and instance ([`Inst`]); [`v3`] the FMI 3.0 ones; `closed_loop`
//! plant + controller through the C ABI ([`ClosedLoop`]); `util` the seeded generator ([`Gen`])
//! and the process measurements.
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

mod closed_loop;
mod load;
pub mod memory_checks;
mod util;
mod v2;
pub mod v3;

pub use closed_loop::*;
pub use load::*;
pub use util::*;
pub use v2::*;

use model_description::{BaseType, ModelDescription};
use std::ffi::{c_void, CStr, CString};
use std::os::raw::c_int;
use std::sync::OnceLock;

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

    pub fn vr(self, name: &str) -> u32 {
        self.description().vr(name)
    }

    /// The value references of one base type.
    pub fn vrs_of(self, ty: BaseType) -> Vec<u32> {
        self.description().variables.iter().filter(|v| v.base_type() == ty).map(|v| v.value_reference).collect()
    }
}

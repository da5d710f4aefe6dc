//! A generic FMI 3.0 co-simulation export layer: the C ABI and everything behind it, for the
//! models of the [`fmi2`] crate.
//!
//! An FMU's model is its `fmi2::Model` (or `fmi2::Sampled<C>`), unchanged: the same values
//! ([`fmi2::Values`], one slot per variable of the description), the same initialization and
//! step. This layer supplies every `fmi3*` function over it: the FMI 3.0 co-simulation state
//! machine ([`state`]), FMI 3.0 variables that may be arrays ([`layout`]: a value reference
//! names `elements` consecutive slots of `Values`), the set permissions of the fmi2 layer
//! ([`fmi2::access`]) in the FMI 3.0 states, logging through the instance's `logMessage`
//! ([`logging`]), FMU state get/set/serialize framed as in the fmi2 layer ([`snapshot`]) and
//! panic containment ([`instance`]). All state lives in the instance (no globals). What is the
//! same in both versions is fmi2's and used here, not repeated: the instance core
//! ([`fmi2::instance::Core`]), its FMU-state copy and boxes ([`fmi2::snapshot`]), the state set
//! ([`fmi2::state::Mask`]), the logger helpers ([`fmi2::logging::Emit`]) and the argument
//! readers (README, "What is shared with fmi2").
//!
//! The two versions' functions share no name, so one library exports both: an FMU crate's
//! one-line library crate expands both macros, and the FMI 2.0 and FMI 3.0 FMUs ship it:
//!
//! ```ignore
//! // my-fmu-lib/src/lib.rs (crate-type = ["cdylib", "rlib"])
//! fmi2::export_fmi2!(my_fmu::MyModel);
//! fmi3::export_fmi3!(my_fmu::MyModel);
//! ```
//!
//! and its `modelDescription.xml` from the same table (`ModelDescription::to_fmi3_xml`).
//!
//! # What the functions do
//!
//! - **State machine**: Instantiated -> (fmi3EnterInitializationMode) InitializationMode ->
//!   (fmi3ExitInitializationMode) StepMode -> (fmi3Terminate) Terminated. No Event Mode
//!   (`hasEventMode = false`; `eventModeUsed = true` is refused at instantiation), so
//!   fmi3EnterStepMode is never allowed. A call outside its states returns fmi3Error and logs
//!   `fmi3X: not allowed in state S (allowed in: ...); illegal call sequence`. Every fmi3Error
//!   moves the instance to Terminated (FMI 3.0, 2.3.1), from which reads, fmi3Reset,
//!   fmi3SetFMUState and fmi3FreeInstance are allowed.
//! - **Values**: fmi3Get/SetFloat64 (Real), Int32 (Integer), Int64 (Enumeration), Boolean,
//!   String. `nValues` must be the sum of the elements the value references cover. A set is
//!   checked whole (permission per element, finite Float64, declared min/max, Enumeration
//!   items, non-NULL UTF-8 strings) before anything is written. Accessors of other types
//!   (Float32, Int8 .. UInt64, Binary, Clock) refuse any value reference.
//! - **fmi3DoStep** ([`api::do_step`]): the communication point must be the last one; a
//!   [`fmi2::StepOutcome::Discard`] returns fmi3Discard with the instance as before the call; a
//!   [`fmi2::StepOutcome::Terminate`] returns, where the importer allowed early return, fmi3OK
//!   with `earlyReturn = true`, `terminateSimulation = true` and `lastSuccessfulTime` at the last
//!   good point, else fmi3Discard with the instance as before the call; each logs the reason
//!   with the status it returns. A step done with a warning returns fmi3OK unless the FMU's
//!   layer parameter `fmi.warnings_as_status` ([`fmi2::policy`]) is true.
//! - **Unsupported functions** (Event Mode, Configuration Mode, clocks, variable
//!   dependencies, directional/adjoint and output derivatives): fmi3Error with a log line
//!   naming the capability. The Model Exchange and Scheduled Execution functions are exported
//!   (fmpy binds them all) and refuse: see [`export_fmi3!`].
//! - **Logging**: FMI 3.0's rule, `loggingOn = fmi3False` calls no callback (see [`logging`]).
//! - **Panics**: caught at every entry; logged, the instance to Terminated, fmi3Error.
#![warn(missing_docs)]

pub mod api;
mod export;
pub mod ffi;
pub mod instance;
pub mod layout;
pub mod logging;
pub mod model_exchange;
pub mod snapshot;
pub mod state;
pub mod testing;

pub use export::EXPORTED_FUNCTIONS;

/// The fmi2 crate, for the macros `export_fmi3!` expands.
#[doc(hidden)]
pub use fmi2 as __fmi2;

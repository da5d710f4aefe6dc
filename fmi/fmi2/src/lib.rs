//! A generic FMI 2.0 co-simulation export layer: the C ABI and everything behind it.
//!
//! An FMU crate implements [`Model`] for its model type (a description from the
//! `model-description` crate, a constructor, initialization and a step) and expands
//! [`export_fmi2!`] once in its shared library; the layer supplies every `fmi2*` function:
//! the state machine of the standard ([`state`]), argument checks and set permissions
//! ([`access`]), logging through the importer's callback ([`logging`]), FMU state
//! get/set/serialize ([`snapshot`]) and panic containment ([`guard`]). All state lives in
//! the instance (no globals: many instances, in many threads). The layer knows no particular
//! model. A discrete controller implements [`SampledModel`] instead (take a sample at an
//! instant, write the outputs to hold) and exports [`Sampled`]`<its type>`: the adapter owns
//! the sample clock, the hold and the timing warnings ([`sampled`]).
//!
//! A model with a continuous-time form implements [`ContinuousModel`] too and is exported with
//! `export_fmi2!(M, model_exchange)`: the same library then serves Model Exchange instances
//! (the importer's solver integrates the model's states; [`continuous`], [`model_exchange`]).
//!
//! # A complete minimal FMU
//!
//! The decay x' = -k x, solved exactly per step, with one parameter and one output. Its law
//! holds down to x = 0.01 only: a step that would go below ends the simulation (a
//! [`StepOutcome::Terminate`]: fmi2Discard with fmi2Terminated = true, the reason logged).
//!
//! ```
//! use fmi2::{Log, Model, StepOutcome, Values};
//! use model_description::{Builder, ModelDescription, Variability};
//! use std::sync::OnceLock;
//!
//! // value references: the variables' indices in the table
//! const K: usize = 0;
//! const X: usize = 1;
//! /// Below this the decay law no longer holds: the model's validity domain is x >= X_MIN.
//! const X_MIN: f64 = 0.01;
//!
//! fn description() -> ModelDescription {
//!     let mut b = Builder::new("Decay", "decay", "x' = -k x, x(0) = 1");
//!     b.default_experiment(0.0, Some(10.0), 0.1);
//!     assert_eq!(b.parameter_real("k", 1.0, "1/s", "decay rate", Variability::Fixed), K as u32);
//!     assert_eq!(b.output_real("x", "", "the state"), X as u32);
//!     b.build()
//! }
//!
//! /// Everything the next step depends on: the layer clones it for fmi2GetFMUstate and
//! /// serializes it for fmi2SerializeFMUstate.
//! #[derive(Clone, serde::Serialize, serde::Deserialize)]
//! pub struct Decay {
//!     x: f64,
//! }
//!
//! impl Model for Decay {
//!     fn description() -> &'static ModelDescription {
//!         static MD: OnceLock<ModelDescription> = OnceLock::new();
//!         MD.get_or_init(description)
//!     }
//!
//!     fn new(_values: &Values) -> Self {
//!         Decay { x: 1.0 }
//!     }
//!
//!     // x is an initial unknown: what an importer reads in initialization mode
//!     fn calculate(&mut self, values: &mut Values, _log: &mut dyn Log) -> Result<(), String> {
//!         values.real[X] = 1.0;
//!         Ok(())
//!     }
//!
//!     fn exit_initialization(&mut self, values: &mut Values, _t0: f64, _log: &mut dyn Log) -> Result<(), String> {
//!         let k = values.real[K];
//!         if k < 0.0 {
//!             return Err(format!("k = {k} must be >= 0")); // fmi2Error, logged
//!         }
//!         self.x = 1.0;
//!         values.real[X] = self.x;
//!         Ok(())
//!     }
//!
//!     fn do_step(&mut self, values: &mut Values, t: f64, h: f64, _log: &mut dyn Log) -> StepOutcome {
//!         let x = self.x * (-values.real[K] * h).exp();
//!         if x < X_MIN {
//!             // outside the domain, and a shorter step only gets there later: state kept,
//!             // fmi2Discard with fmi2Terminated = true (a plain `Discard` is for a step that a
//!             // shorter one would avoid: fmi2Terminated = false)
//!             return StepOutcome::Terminate(format!("x = {x:.4} at t = {:.4} is below {X_MIN}, where the decay law ends", t + h));
//!         }
//!         self.x = x;
//!         values.real[X] = self.x;
//!         StepOutcome::Ok
//!     }
//! }
//!
//! // the 34 fmi2* functions of the FMU's shared library (crate-type = ["cdylib"])
//! fmi2::export_fmi2!(Decay);
//!
//! fn main() {
//!     // what the FMU's zip carries: modelDescription.xml and binaries/<platform>/decay.so
//!     let xml = Decay::description().to_xml();
//!     assert!(xml.contains(r#"modelIdentifier="decay""#));
//!
//!     // the functions above, called as an importer calls them
//!     use fmi2::ffi::fmi2Status::fmi2OK;
//!     let fmu = fmi2::testing::Driver::<Decay>::new(false).expect("fmi2Instantiate");
//!     fmu.init(0.0);
//!     assert_eq!(fmu.set_real(&[K as u32], &[2.0]), fmi2::ffi::fmi2Status::fmi2Error); // fixed
//!     assert_eq!(fmu.reset(), fmi2OK);
//!     assert_eq!(fmu.set_real(&[K as u32], &[2.0]), fmi2OK); // before initialization
//!     fmu.init(0.0);
//!     assert_eq!(fmu.step(0.0, 0.1), fmi2OK);
//!     let x = fmu.get_real(&[X as u32]).unwrap()[0];
//!     assert!((x - (-0.2f64).exp()).abs() < 1e-15);
//!
//!     // stepping on until x leaves the domain (x = e^{-2t} < 0.01 after t = 2.30 s)
//!     use fmi2::ffi::fmi2Status::fmi2Discard;
//!     let mut t = 0.1;
//!     while fmu.step(t, 0.1) == fmi2OK {
//!         t += 0.1;
//!     }
//!     assert!((t - 2.3).abs() < 1e-9); // the step from 2.3 to 2.4 is the one refused
//!     assert_eq!(fmu.terminated(), Ok(true)); // fmi2GetBooleanStatus(fmi2Terminated)
//!     assert_eq!(fmu.last_successful_time(), Ok(t));
//!     assert!(fmu.logs().iter().any(|r| r.status == fmi2Discard
//!         && r.message.contains("the simulation cannot continue")
//!         && r.message.contains("where the decay law ends")));
//!     assert!(fmu.get_real(&[X as u32]).unwrap()[0] >= X_MIN); // the values of t = 2.3
//!     assert_eq!(fmu.reset(), fmi2OK); // fmi2Reset clears fmi2Terminated
//!     fmu.init(0.0);
//!     assert_eq!(fmu.terminated(), Ok(false));
//! }
//! ```
//!
//! # One binary, one set of symbols
//!
//! The exported functions are unmangled C symbols, so two crates that expand
//! [`export_fmi2!`] cannot be linked into one binary. Where a tool or a test links several FMU
//! crates (to read their descriptions, or to drive them through [`testing::Driver`]), keep the
//! model and its description in a library crate that exports nothing, and expand
//! [`export_fmi2!`] (and `fmi3::export_fmi3!`) in a one-line library crate beside it
//! (crate-type cdylib). The crate's README has the rules the
//! layer enforces (states, set permissions, arguments, logging, FMU state).
//!
//! # What the FMI 3.0 layer (crate `fmi3`) builds on
//!
//! Besides the model contract, the pieces that are the same in both versions live here and
//! both layers use them: the instance core [`instance::Core`] (values, model, times, dirty
//! flag, the strings handed out; reset, time synchronization, refresh, the start and the
//! exit of initialization, the step's argument check and the model's step with the
//! non-finite-output rule), its FMU-state copy [`snapshot::CoreSnapshot`], the FMU-state boxes
//! [`snapshot::StateBoxes`] and the serialized framing ([`snapshot::encode`],
//! [`snapshot::decode`], [`snapshot::copy_serialized`]), the generic state set
//! [`state::Mask`] over a [`state::MachineState`], the logger helpers [`logging::Emit`] and
//! the log category switches [`logging::Categories`], the argument readers
//! ([`instance::slice`], [`instance::slice_mut`], [`instance::c_strings`]), the instance
//! lookup by its first word ([`instance::by_magic`]), the set permissions ([`access`]) and,
//! for tests, the recording store of the drivers' log callbacks ([`testing::Recorder`]).
//! What differs in meaning stays per version: the state machines and their masks, the
//! instance's own fields and flags, the guard's messages, the status codes and logging rules,
//! DoStep's outcomes and outputs, the C types and the symbols.
#![warn(missing_docs)]

pub mod access;
pub mod api;
pub mod continuous;
mod export;
pub mod ffi;
pub mod guard;
pub mod instance;
pub mod layer;
pub mod logging;
pub mod model;
pub mod model_exchange;
pub mod policy;
pub mod sampled;
pub mod snapshot;
pub mod state;
pub mod testing;

pub use continuous::{ContinuousModel, EventUpdate};
pub use export::EXPORTED_FUNCTIONS;
pub use logging::{
    LOG_ALL, LOG_CALLS, LOG_EVENTS, LOG_STATUS_DISCARD, LOG_STATUS_ERROR, LOG_STATUS_FATAL, LOG_STATUS_PENDING,
    LOG_STATUS_WARNING, REQUIRED_CATEGORIES,
};
pub use model::*;
pub use model_exchange::MODEL_EXCHANGE_FUNCTIONS;
pub use sampled::{Sampled, SampledModel};

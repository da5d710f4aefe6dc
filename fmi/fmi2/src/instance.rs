//! One FMU instance (everything per instance, no globals): the version-independent [`Core`],
//! the FMI 2.0 [`Instance`] around it, and the argument readers. The guard every entry point
//! runs through is [`crate::guard`]'s.

use crate::access;
use crate::logging::Logger;
use crate::model::{Log, Model, StepOutcome, Values};
use crate::state::{Mask, State};
use model_description::{BaseType, Causality, ModelDescription};
use std::any::Any;
use std::ffi::{CStr, CString};
use std::os::raw::c_char;

/// A communication point is "the last one" if it differs from it by at most
/// this times (1 + |t|): far above rounding of t + h, far below any real step.
pub const COMMUNICATION_POINT_RTOL: f64 = 1e-12;

/// First word of every live instance ("fmi2INST"): a cheap guard against a
/// pointer that is not one of our instances (e.g. an fmi2FMUstate).
pub(crate) const INSTANCE_MAGIC: u64 = u64::from_le_bytes(*b"fmi2INST");

/// Declares [`Core`] and its FMU-state copy [`CoreSnapshot`] from one list of fields: the
/// `saved` ones, which an FMU state takes and restores, then the others.
macro_rules! core_and_snapshot {
    (
        $(#[$meta:meta])*
        pub struct Core<M: Model> {
            saved { $($(#[$sdoc:meta])* pub $s:ident: $st:ty,)* }
            $($(#[$odoc:meta])* $ovis:vis $o:ident: $ot:ty,)*
        }
    ) => {
        $(#[$meta])*
        pub struct Core<M: Model> {
            $($(#[$sdoc])* pub $s: $st,)*
            $($(#[$odoc])* $ovis $o: $ot,)*
        }

        /// The version-independent part of an FMU state: a copy of the saved fields of an
        /// instance's [`Core`] (not the strings handed out, which stay alive until the next
        /// String getter). Both layers' snapshots hold one and take and restore it here.
        #[derive(Clone)]
        pub struct CoreSnapshot<M> {
            $(#[doc = concat!("[`Core::", stringify!($s), "`].")] pub $s: $st,)*
        }

        impl<M: Model> CoreSnapshot<M> {
            /// A copy of `core`.
            pub fn take(core: &Core<M>) -> Self {
                CoreSnapshot { $($s: Clone::clone(&core.$s),)* }
            }

            /// `core` as it was when the copy was taken.
            pub fn restore(&self, core: &mut Core<M>) {
                $(core.$s = Clone::clone(&self.$s);)*
            }
        }
    };
}

core_and_snapshot! {
    /// The part of an instance that is the same in every FMI version: the description, the
    /// values, the model, the times and the strings last handed out. The FMI 2.0 [`Instance`] and
    /// the FMI 3.0 one (crate `fmi3`) embed it beside their own state machine, logger and flags.
    pub struct Core<M: Model> {
        saved {
            /// Every variable's current value.
            pub values: Values,
            /// The model.
            pub model: M,
            /// The start time of the experiment.
            pub start_time: f64,
            /// The current communication point.
            pub time: f64,
            /// The end of the last step that was taken.
            pub last_successful_time: f64,
            /// Parameters/inputs changed since the last `Model::calculate`.
            pub dirty: bool,
            /// Model Exchange: why the FMU returned `terminateSimulation = true`, if it did (the
            /// simulation cannot continue; cleared by Reset, carried by the FMU state).
            pub terminate_reason: Option<String>,
        }
        /// The model's description.
        pub md: &'static ModelDescription,
        /// The strings last returned by the String getter, alive until its next call.
        pub strings: Vec<CString>,
        /// The Boolean slot of the layer parameter [`crate::policy::WARNINGS_AS_STATUS`], if the
        /// description declares it.
        warnings_as_status: Option<usize>,
        /// Model Exchange instances: recomputes the values shown in Event and Continuous-Time
        /// Mode from the model's states ([`crate::continuous`]); `None` for Co-Simulation.
        pub continuous: Option<RefreshContinuous<M>>,
    }
}

/// The function that recomputes a Model Exchange instance's values ([`Core::continuous`]).
pub type RefreshContinuous<M> = fn(&mut Core<M>, &mut dyn Log) -> Result<(), String>;

/// The interface an instance was instantiated for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Co-Simulation: the FMU integrates itself between communication points.
    CoSimulation,
    /// Model Exchange: the importer's solver integrates the FMU's continuous states.
    ModelExchange,
}

impl Interface {
    /// The standard's name, e.g. "Model Exchange".
    pub fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        }
    }
}

impl<M: Model> Core<M> {
    /// Start values, a fresh model, time 0, the independent variable synchronized.
    pub fn new() -> Self {
        let md = M::description();
        let values = access::start_values(md);
        let model = M::new(&values);
        let warnings_as_status = md
            .variable(crate::policy::WARNINGS_AS_STATUS)
            .filter(|v| v.base_type() == BaseType::Boolean)
            .map(|v| v.value_reference as usize);
        let mut core = Core {
            md,
            values,
            model,
            start_time: 0.0,
            time: 0.0,
            last_successful_time: 0.0,
            dirty: true,
            strings: Vec::new(),
            warnings_as_status,
            continuous: None,
            terminate_reason: None,
        };
        core.sync_time();
        core
    }

    /// Back to start values, a fresh model and time 0 (the Reset functions).
    pub fn reset(&mut self) {
        self.values = access::start_values(self.md);
        self.model = M::new(&self.values);
        self.start_time = 0.0;
        self.time = 0.0;
        self.last_successful_time = 0.0;
        self.dirty = true;
        self.strings.clear();
        self.terminate_reason = None;
        self.sync_time();
    }

    /// The interface this core's instance was instantiated for.
    pub fn interface(&self) -> Interface {
        if self.continuous.is_some() {
            Interface::ModelExchange
        } else {
            Interface::CoSimulation
        }
    }

    /// Writes the current time into the independent variable, if any.
    pub fn sync_time(&mut self) {
        for (i, v) in self.md.variables.iter().enumerate() {
            if v.causality == Causality::Independent && v.base_type() == BaseType::Real {
                self.values.real[i] = self.time;
            }
        }
    }

    /// The experiment starts at `t0` (finite, checked by the caller): start time, current
    /// communication point and last successful time.
    pub fn start_at(&mut self, t0: f64) {
        self.start_time = t0;
        self.time = t0;
        self.last_successful_time = t0;
        self.sync_time();
    }

    /// [`Model::exit_initialization`] at the start time; the instance then steps from there.
    pub fn exit_initialization(&mut self, log: &mut dyn Log) -> Result<(), String> {
        let t0 = self.start_time;
        self.model.exit_initialization(&mut self.values, t0, log)?;
        self.time = t0;
        self.last_successful_time = t0;
        // Model Exchange: the states' and derivatives' variables are computed on the next read
        self.dirty = self.continuous.is_some();
        self.sync_time();
        Ok(())
    }

    /// Checks a step's arguments: `h` positive and finite, `current` the last communication
    /// point (within [`COMMUNICATION_POINT_RTOL`]).
    pub fn check_step(&self, current: f64, h: f64) -> Result<(), String> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("communicationStepSize = {h} must be positive and finite"));
        }
        let tol = COMMUNICATION_POINT_RTOL * (1.0 + self.time.abs());
        if !current.is_finite() || (current - self.time).abs() > tol {
            return Err(format!(
                "currentCommunicationPoint = {current:.17} but the last communication point is {:.17}: \
                 steps must follow each other",
                self.time
            ));
        }
        Ok(())
    }

    /// The model's step from `current` by `h` (time is not advanced: see [`Core::advance`]).
    /// A done step whose Real outputs come out non-finite is turned into
    /// [`StepOutcome::Terminate`] with the Real values as before the step, so a master never
    /// reads a NaN. A done step with a warning stays [`StepOutcome::Warning`] only if
    /// [`Core::warnings_as_status`] says so, else it is [`StepOutcome::Ok`] (the model logged
    /// the warning itself).
    pub fn step(&mut self, current: f64, h: f64, log: &mut dyn Log) -> StepOutcome {
        let reals_before = self.values.real.clone();
        let outcome = self.model.do_step(&mut self.values, current, h, log);
        match outcome {
            StepOutcome::Ok | StepOutcome::Warning => match self.non_finite_output() {
                Some(name) => {
                    self.values.real = reals_before;
                    StepOutcome::Terminate(format!(
                        "the model produced a non-finite output \"{name}\" (the outputs keep their values of t = {current})"
                    ))
                }
                None if outcome == StepOutcome::Warning && !self.warnings_as_status() => StepOutcome::Ok,
                None => outcome,
            },
            other => other,
        }
    }

    /// Whether a step done with a warning returns the Warning status: the layer parameter
    /// [`crate::policy::WARNINGS_AS_STATUS`] if the description declares it, else its default.
    pub fn warnings_as_status(&self) -> bool {
        match self.warnings_as_status {
            Some(i) => self.values.boolean[i],
            None => crate::policy::LAYER_PARAMETERS[0].default,
        }
    }

    /// A step to `t` was taken: the new communication point and last successful time.
    pub fn advance(&mut self, t: f64) {
        self.time = t;
        self.last_successful_time = t;
        self.sync_time();
    }

    /// The name of the first Real output that is NaN or infinite, if any.
    fn non_finite_output(&self) -> Option<&'static str> {
        let md = self.md;
        md.variables.iter().enumerate().find_map(|(i, v)| {
            (v.causality == Causality::Output && v.base_type() == BaseType::Real && !self.values.real[i].is_finite())
                .then_some(v.name.as_str())
        })
    }

    /// Lets the model compute calculated values, if anything changed since (before a read in
    /// initialization mode: the caller checks the state).
    pub fn refresh(&mut self, log: &mut dyn Log) -> Result<(), String> {
        if self.dirty {
            self.model.calculate(&mut self.values, log)?;
            self.dirty = false;
        }
        Ok(())
    }

    /// Model Exchange, in Event and Continuous-Time Mode: recomputes the values shown from the
    /// time, the states and the inputs, if anything changed since (before a read).
    pub fn refresh_continuous(&mut self, log: &mut dyn Log) -> Result<(), String> {
        if let (true, Some(f)) = (self.dirty, self.continuous) {
            f(self, log)?;
            self.dirty = false;
        }
        Ok(())
    }
}

impl<M: Model> Default for Core<M> {
    fn default() -> Self {
        Self::new()
    }
}

/// What an `fmi2Component` points to.
#[repr(C)]
pub struct Instance<M: Model> {
    pub(crate) magic: u64,
    /// Hash of the description's GUID, for the FMU-state header.
    pub(crate) guid_hash: u64,
    pub(crate) log: Logger,
    pub(crate) state: State,
    /// Values, model, times, strings (the version-independent part).
    pub(crate) core: Core<M>,
    /// fmi2Terminated status: a step ended with [`crate::StepOutcome::Terminate`] (the model,
    /// or the layer on a non-finite output, says the simulation cannot continue). Cleared by
    /// fmi2Reset; saved and restored with the FMU state.
    pub(crate) terminated: bool,
}

impl<M: Model> Instance<M> {
    pub(crate) fn new(log: Logger, guid_hash: u64, core: Core<M>) -> Self {
        Instance { magic: INSTANCE_MAGIC, guid_hash, log, state: State::Instantiated, core, terminated: false }
    }
}

/// The states an instance of `interface` can be in.
pub fn states_of(interface: Interface) -> Mask {
    match interface {
        Interface::CoSimulation => crate::state::CO_SIMULATION_STATES,
        Interface::ModelExchange => crate::state::MODEL_EXCHANGE_STATES,
    }
}

/// The text of a panic payload.
pub fn panic_message(p: &(dyn Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "(non-text panic payload)".to_string()
    }
}

/// The `T` behind a C pointer whose first word is `magic` (both layers' instances are
/// `#[repr(C)]` with their magic first), or `None` for NULL or another first word.
///
/// # Safety
/// `p` must be NULL or point to a readable word; if that word is `magic`, to a live `T`.
pub unsafe fn by_magic<'a, T>(p: *mut std::os::raw::c_void, magic: u64) -> Option<&'a mut T> {
    if p.is_null() {
        return None;
    }
    (*(p as *const u64) == magic).then(|| &mut *(p as *mut T))
}

/// A slice from a C array; NULL is refused unless `n == 0`.
///
/// # Safety
/// A non-NULL `p` must point to `n` valid elements.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("argument {what} is NULL but nvr = {n}"))
    } else {
        Ok(std::slice::from_raw_parts(p, n))
    }
}

/// As [`slice`], mutable.
///
/// # Safety
/// A non-NULL `p` must point to `n` valid, writable elements.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("argument {what} is NULL but nvr = {n}"))
    } else {
        Ok(std::slice::from_raw_parts_mut(p, n))
    }
}

/// Refuses the first of the named pointer arguments that is NULL (`(p.is_null(), "name")`):
/// "argument name is NULL".
pub fn non_null(args: &[(bool, &str)]) -> Result<(), String> {
    match args.iter().find(|(null, _)| *null) {
        Some((_, name)) => Err(format!("argument {name} is NULL")),
        None => Ok(()),
    }
}

/// The `n` strings of a C array of C strings (e.g. the category names of SetDebugLogging),
/// read lossily; a NULL array is refused unless `n == 0`, a NULL element always
/// (`"<what>[i] is NULL"`).
///
/// # Safety
/// A non-NULL `p` must point to `n` pointers, each NULL or to a NUL-terminated string.
pub unsafe fn c_strings(p: *const *const c_char, n: usize, what: &str) -> Result<Vec<String>, String> {
    let ptrs = slice(p, n, what)?;
    let mut names = Vec::with_capacity(n);
    for (i, p) in ptrs.iter().enumerate() {
        if p.is_null() {
            return Err(format!("{what}[{i}] is NULL"));
        }
        names.push(CStr::from_ptr(*p).to_string_lossy().into_owned());
    }
    Ok(names)
}

/// 64-bit FNV-1a: a stable hash (same in every process and Rust version) for
/// the FMU-state header and its checksum.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

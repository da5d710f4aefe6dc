//! What the FMI 2.0 and the FMI 3.0 layers do alike, written once: an instance of either
//! version as [`LayerInstance`] (its status type, its logger, its state machine), and the
//! bodies of the Model Exchange functions over it ([`ModelExchange`]). Each version keeps its
//! C signatures, its state masks and its function names; the names are passed in, so the log
//! lines read as before in both versions.

use crate::continuous::{ContinuousModel, Refusal};
use crate::instance::{non_null, slice, slice_mut, Core, Interface};
use crate::logging::Emit;
use crate::model::{Log, Model, Severity};
use crate::state::ModeState;
use crate::{LOG_EVENTS, LOG_STATUS_WARNING};

/// The status type of a version: its OK and Discard.
pub trait Status: Copy {
    /// All well.
    const OK: Self;
    /// Not done; the instance is as before the call.
    const DISCARD: Self;
    /// The call failed (the instance moves to the version's error state).
    const ERROR: Self;
}

/// The version's names of the Model Exchange array arguments, for the messages.
pub struct ArgNames {
    /// The number of continuous states (`nx`, `nContinuousStates`).
    pub n_states: &'static str,
    /// The number of event indicators (`ni`, `nEventIndicators`).
    pub n_indicators: &'static str,
    /// The state vector (`x`, `continuousStates`).
    pub states: &'static str,
    /// The nominals (`x_nominal`, `nominals`).
    pub nominals: &'static str,
}

/// An instance of one FMI version, as the functions written for both versions see it.
pub trait LayerInstance<M: Model> {
    /// The version's status type (`fmi2Status`, `fmi3Status`).
    type Status: Status;
    /// The version's state machine.
    type State: ModeState;
    /// The version's names of the array arguments.
    const NAMES: ArgNames;

    /// The version-independent part, the logger and the state.
    fn parts(&mut self) -> (&mut Core<M>, &mut (impl Emit + Log), &mut Self::State);

    /// Back to Instantiated with start values and a fresh model (the version's flags cleared).
    fn reset(&mut self);

    /// The version-independent part.
    fn core(&mut self) -> &mut Core<M> {
        self.parts().0
    }
    /// The logger.
    fn log(&mut self) -> &mut (impl Emit + Log) {
        self.parts().1
    }
    /// Whether the instance is in InitializationMode.
    fn initializing(&mut self) -> bool {
        *self.parts().2 == ModeState::INITIALIZATION
    }
    /// Lets the model compute the values shown before a read, if anything changed since: in
    /// InitializationMode its calculated values, in Event and Continuous-Time Mode the values
    /// of its states.
    fn refresh(&mut self) -> Result<(), String> {
        let (core, log, state) = self.parts();
        if *state == ModeState::INITIALIZATION {
            core.refresh(log)
        } else if *state == ModeState::EVENT || *state == ModeState::CONTINUOUS_TIME {
            core.refresh_continuous(log)
        } else {
            Ok(())
        }
    }

    /// ExitInitializationMode: [`Core::exit_initialization`] at the start time; then a
    /// Co-Simulation instance steps ([`ModeState::STEP`]), a Model Exchange one is in Event Mode.
    fn exit_initialization_mode(&mut self, fname: &str) -> Result<Self::Status, String> {
        let (core, log, state) = self.parts();
        log.call(|| fname.to_string());
        core.exit_initialization(log)?;
        *state = match core.interface() {
            Interface::CoSimulation => ModeState::STEP,
            Interface::ModelExchange => ModeState::EVENT,
        };
        Ok(Status::OK)
    }

    /// Reset: back to Instantiated with the start values and a new [`Model::new`].
    fn reset_instance(&mut self, fname: &str) -> Result<Self::Status, String> {
        self.log().call(|| fname.to_string());
        self.reset();
        Ok(Status::OK)
    }
}

/// A C array of `n` elements named `array`, whose length is the argument `count`.
unsafe fn array<'a, T>(p: *mut T, n: usize, count: &str, array: &str) -> Result<&'a mut [T], String> {
    slice_mut(p, n, array).map_err(|_| format!("argument {array} is NULL but {count} = {n}"))
}

/// The bodies of the Model Exchange functions (FMI 2.0, 3.2; FMI 3.0, 3), run inside each
/// version's guard: `fname` is the version's function name, for the log. Pointer arguments as
/// the standards say (NULL is refused with the reason).
#[allow(clippy::missing_safety_doc)]
pub trait ModelExchange<M: ContinuousModel>: LayerInstance<M> {
    /// A refusal as its status: Error is returned as `Err` (the guard logs it), a Discard is
    /// logged here (logStatusDiscard) and returned as the Discard status, the state kept.
    fn discard_or_error(&mut self, fname: &str, r: Result<(), Refusal>) -> Result<Self::Status, String> {
        match r {
            Ok(()) => Ok(Status::OK),
            Err(Refusal::Error(e)) => Err(e),
            Err(Refusal::Discard(why)) => {
                self.log().discard(&format!("{fname}: {why}"));
                Ok(Status::DISCARD)
            }
        }
    }

    /// Logs why the FMU asks to end the simulation: with the Warning status, so that an
    /// importer that shows only problems (the layer's convention: logStatusWarning is on
    /// whatever `loggingOn` says) sees why the run stopped.
    fn log_termination(&mut self, fname: &str, why: &str) {
        let t = self.core().time;
        let m = format!("{fname}: terminateSimulation = true at t = {t}: the simulation cannot continue: {why}");
        self.log().emit(Severity::Warning, LOG_STATUS_WARNING, &m);
    }

    /// The `logCalls` line "`fname` at t = ..." (of EnterEventMode, the event update,
    /// EnterContinuousTimeMode).
    fn log_call_at_time(&mut self, fname: &str) {
        let (core, log, _) = self.parts();
        log.call(|| format!("{fname} at t = {}", core.time));
    }

    /// Moves to Event Mode (`continuous_time` false) or Continuous-Time Mode.
    fn enter(&mut self, fname: &str, continuous_time: bool) -> Result<Self::Status, String> {
        self.log_call_at_time(fname);
        if continuous_time {
            self.core().check_may_continue()?;
        }
        let state = self.parts().2;
        *state = if continuous_time { ModeState::CONTINUOUS_TIME } else { ModeState::EVENT };
        Ok(Status::OK)
    }

    /// The event update at the current time (after the caller's [`Self::log_call_at_time`] and
    /// argument checks): a new termination and the next time event logged.
    fn event_update(&mut self, fname: &str) -> crate::EventUpdate {
        let (core, log, _) = self.parts();
        let already = core.terminated_because().is_some();
        let u = core.update_discrete_states(log);
        if let (Some(why), false) = (&u.terminate, already) {
            self.log_termination(fname, why);
        }
        if let Some(t) = u.next_event_time {
            self.log().emit(Severity::Ok, LOG_EVENTS, &format!("{fname}: next time event at t = {t}"));
        }
        u
    }

    /// CompletedIntegratorStep: `enterEventMode` always false (no step events),
    /// `terminateSimulation` true if the model cannot go on (reason logged); `B` the version's
    /// Boolean.
    unsafe fn completed_integrator_step<B: std::fmt::Display + From<bool>>(
        &mut self,
        fname: &str,
        no_set_prior: B,
        enter_event_mode: *mut B,
        terminate_simulation: *mut B,
    ) -> Result<Self::Status, String> {
        let (core, log, _) = self.parts();
        log.call(|| format!("{fname}(noSetFMUStatePriorToCurrentPoint={no_set_prior}) at t = {}", core.time));
        non_null(&[
            (enter_event_mode.is_null(), "enterEventMode"),
            (terminate_simulation.is_null(), "terminateSimulation"),
        ])?;
        let why = self.core().completed_integrator_step()?;
        *enter_event_mode = B::from(false);
        *terminate_simulation = B::from(why.is_some());
        if let Some(w) = why {
            self.log_termination(fname, &w);
        }
        Ok(Status::OK)
    }

    /// SetTime: finite, not before the start time.
    fn set_time(&mut self, fname: &str, time: f64) -> Result<Self::Status, String> {
        self.log().call(|| format!("{fname}({time})"));
        self.core().set_time(time)?;
        Ok(Status::OK)
    }

    /// SetContinuousStates: `n` the number of states, every value finite.
    unsafe fn set_continuous_states(&mut self, fname: &str, x: *const f64, n: usize) -> Result<Self::Status, String> {
        let ArgNames { n_states: count, states: arg, .. } = Self::NAMES;
        self.log().call(|| format!("{fname}({count}={n})"));
        let x = slice(x, n, arg).map_err(|_| format!("argument {arg} is NULL but {count} = {n}"))?;
        self.core().set_continuous_states(x)?;
        Ok(Status::OK)
    }

    /// GetDerivatives: the Discard status (reason logged) where the model cannot evaluate
    /// them; in InitializationMode (where the version allows it) the derivatives' variables as
    /// `Model::calculate` wrote them.
    unsafe fn derivatives(&mut self, fname: &str, dx: *mut f64, n: usize) -> Result<Self::Status, String> {
        let count = Self::NAMES.n_states;
        let (core, log, _) = self.parts();
        log.call(|| format!("{fname}({count}={n}) at t = {}", core.time));
        let dx = array(dx, n, count, "derivatives")?;
        if self.initializing() {
            self.refresh()?;
            let core = self.core();
            let me = core.md.model_exchange.as_ref().ok_or("no continuous states")?;
            if dx.len() != me.states.len() {
                return Err(format!("{count} = {n}, but the FMU has {} continuous states", me.states.len()));
            }
            for (s, d) in me.states.iter().zip(dx.iter_mut()) {
                *d = core.values.real[s.derivative as usize];
            }
            return Ok(Status::OK);
        }
        let r = self.core().derivatives(dx);
        self.discard_or_error(fname, r)
    }

    /// The `logCalls` line "`fname`(`count`=`n`)" and the array `arg` of `n` values (refreshed
    /// first in InitializationMode): the array and whether the instance is initializing.
    unsafe fn read_array<'a>(
        &mut self,
        fname: &str,
        (p, n): (*mut f64, usize),
        (count, arg): (&str, &str),
    ) -> Result<(&'a mut [f64], bool), String> {
        self.log().call(|| format!("{fname}({count}={n})"));
        let x = array(p, n, count, arg)?;
        let init = self.initializing();
        if init {
            self.refresh()?;
        }
        Ok((x, init))
    }

    /// GetEventIndicators: `n` the number of event indicators.
    unsafe fn event_indicators(&mut self, fname: &str, z: *mut f64, n: usize) -> Result<Self::Status, String> {
        let (z, init) = self.read_array(fname, (z, n), (Self::NAMES.n_indicators, "eventIndicators"))?;
        let r = self.core().event_indicators(z, init);
        self.discard_or_error(fname, r)
    }

    /// GetContinuousStates.
    unsafe fn continuous_states(&mut self, fname: &str, x: *mut f64, n: usize) -> Result<Self::Status, String> {
        let (x, init) = self.read_array(fname, (x, n), (Self::NAMES.n_states, Self::NAMES.states))?;
        self.core().continuous_states(x, init)?;
        Ok(Status::OK)
    }

    /// GetNominalsOfContinuousStates: the description's nominals.
    unsafe fn nominals(&mut self, fname: &str, x: *mut f64, n: usize) -> Result<Self::Status, String> {
        let count = Self::NAMES.n_states;
        self.log().call(|| format!("{fname}({count}={n})"));
        let out = array(x, n, count, Self::NAMES.nominals)?;
        self.core().nominals(out)?;
        Ok(Status::OK)
    }
}

impl<M: ContinuousModel, I: LayerInstance<M>> ModelExchange<M> for I {}

/// Defines functions of a version whose whole body is one method of its instance (mostly a
/// [`ModelExchange`] body) run inside the version's `guard_of` with the function's C name,
/// interface and mask. An entry `fn name(args) = method(extra), "fmiXName", interface, mask;`
/// defines `name` calling `inst.method("fmiXName", args.., extra..)`. Used by the Model Exchange
/// functions of this crate and of `fmi3`.
#[macro_export]
macro_rules! guarded_functions {
    (
        guard: $guard:ident, instance: $c:ty, status: $st:ty, model: $bound:path;
        $(
            $(#[$doc:meta])*
            fn $fn:ident($($arg:ident: $ty:ty),*) = $method:ident($($extra:expr),*), $name:literal, $iface:expr, $mask:expr;
        )*
    ) => {
        $(
            $(#[$doc])*
            pub unsafe fn $fn<M: $bound>(c: $c, $($arg: $ty),*) -> $st {
                $guard::<M>(c, $name, $iface, $mask, |inst| inst.$method($name, $($arg,)* $($extra),*))
            }
        )*
    };
}

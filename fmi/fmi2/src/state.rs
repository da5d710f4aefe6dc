//! The co-simulation state machine of FMI 2.0 (section 4.2.4): the states and,
//! per function, the set of states in which it may be called.
//!
//! The masks follow the standard's table of allowed calls (as the Reference
//! FMUs' `fmi2Functions.c` does). One deliberate deviation: `fmi2FreeInstance`
//! is also accepted in `Fatal`, since refusing it would only leak the instance
//! (our memory is never corrupted: a panic is caught before it unwinds out).

use std::marker::PhantomData;

/// Declares the state machine of an FMI version from its list of states: the `#[repr(u16)]`
/// enum (one bit per state, in the standard's order, each named as the standard names it),
/// `ALL_STATES` in that order, its [`MachineState`] and [`ModeState`] impls (`co_simulation_step`
/// the state a Co-Simulation instance steps in), and the const fn
/// `m` that makes a [`Mask`] of a list of its states. Used by this module and by `fmi3::state`.
#[macro_export]
macro_rules! machine_states {
    (
        $(#[$meta:meta])*
        pub enum $name:ident { $($(#[$vmeta:meta])* $v:ident = $bit:expr,)* }
        $(#[$all_meta:meta])*
        all: ALL_STATES;
        co_simulation_step: $step:ident;
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, ::serde::Serialize, ::serde::Deserialize)]
        #[repr(u16)]
        pub enum $name {
            $($(#[$vmeta])* $v = $bit,)*
        }

        $(#[$all_meta])*
        pub const ALL_STATES: [$name; [$(stringify!($v)),*].len()] = [$($name::$v),*];

        impl $crate::state::MachineState for $name {
            const ALL: &'static [$name] = &ALL_STATES;

            fn bit(self) -> u16 {
                self as u16
            }

            /// The standard's name of the state, e.g. `"InitializationMode"`.
            fn name(self) -> &'static str {
                match self {
                    $($name::$v => stringify!($v),)*
                }
            }
        }

        impl $crate::state::ModeState for $name {
            const INITIALIZATION: $name = $name::InitializationMode;
            const EVENT: $name = $name::EventMode;
            const CONTINUOUS_TIME: $name = $name::ContinuousTimeMode;
            const STEP: $name = $name::$step;
            const FATAL: $name = $name::Fatal;
        }

        /// The set of `states`.
        const fn m(states: &[$name]) -> $crate::state::Mask<$name> {
            let mut bits = 0u16;
            let mut i = 0;
            while i < states.len() {
                bits |= states[i] as u16;
                i += 1;
            }
            $crate::state::Mask::from_bits(bits)
        }
    };
}

crate::machine_states! {
    /// One state of the co-simulation state machine. `StartAndEnd` has no
    /// instance; `StepInProgress`/`StepCanceled` are never reached (no
    /// asynchronous steps) but are kept so the masks read like the table.
    pub enum State {
        /// No instance (before `fmi2Instantiate`, after `fmi2FreeInstance`).
        StartAndEnd = 1 << 0,
        /// After `fmi2Instantiate` or `fmi2Reset`: start values may be set.
        Instantiated = 1 << 1,
        /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
        InitializationMode = 1 << 2,
        /// Ready for the next `fmi2DoStep`.
        StepComplete = 1 << 3,
        /// During an asynchronous step (never reached).
        StepInProgress = 1 << 4,
        /// After a discarded step: read, reset, restore a state or terminate.
        StepFailed = 1 << 5,
        /// After `fmi2CancelStep` (never reached).
        StepCanceled = 1 << 6,
        /// After `fmi2Terminate`.
        Terminated = 1 << 7,
        /// After an fmi2Error: only reads, `fmi2Reset`, `fmi2SetFMUstate` and `fmi2FreeInstance`.
        Error = 1 << 8,
        /// After an fmi2Fatal: only `fmi2FreeInstance`.
        Fatal = 1 << 9,
        /// Model Exchange (FMI 2.0, 3.2.3): between `fmi2ExitInitializationMode` or
        /// `fmi2EnterEventMode` and `fmi2EnterContinuousTimeMode`: event iteration.
        EventMode = 1 << 10,
        /// Model Exchange: the importer's solver integrates the continuous states.
        ContinuousTimeMode = 1 << 11,
    }
    /// All states: the co-simulation table's, in its order, then the two of Model Exchange.
    all: ALL_STATES;
    co_simulation_step: StepComplete;
}

/// A state of an FMI state machine, for [`Mask`]: its bit, its name, and every state in the
/// standard's order. The FMI 2.0 [`State`] and the FMI 3.0 one (crate `fmi3`) implement it.
pub trait MachineState: Copy + 'static {
    /// All states, in the order of the standard's table.
    const ALL: &'static [Self];
    /// The state's bit in a [`Mask`].
    fn bit(self) -> u16;
    /// The standard's name of the state.
    fn name(self) -> &'static str;
}

/// A state machine that has the Model Exchange modes of both versions.
pub trait ModeState: MachineState + PartialEq {
    /// InitializationMode.
    const INITIALIZATION: Self;
    /// Event Mode: event iteration.
    const EVENT: Self;
    /// Continuous-Time Mode: the importer's solver integrates the continuous states.
    const CONTINUOUS_TIME: Self;
    /// Co-Simulation: ready for the next step (after initialization).
    const STEP: Self;
    /// After a Fatal status: only FreeInstance.
    const FATAL: Self;
}

/// A set of states of the state machine `S` (bit mask): where a function may be called.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask<S = State> {
    bits: u16,
    states: PhantomData<S>,
}

impl<S: MachineState> Mask<S> {
    /// The set of the states whose [`MachineState::bit`]s are `bits`.
    pub const fn from_bits(bits: u16) -> Self {
        Mask { bits, states: PhantomData }
    }

    /// The [`MachineState::bit`]s of the states in the set.
    pub const fn bits(self) -> u16 {
        self.bits
    }

    /// This set and the states of `other`.
    pub const fn union(self, other: Self) -> Self {
        Self::from_bits(self.bits | other.bits)
    }

    /// The states of this set that are not in `other`.
    pub const fn without(self, other: Self) -> Self {
        Self::from_bits(self.bits & !other.bits)
    }

    /// The states of this set that are also in `other`.
    pub const fn intersect(self, other: Self) -> Self {
        Self::from_bits(self.bits & other.bits)
    }

    /// Whether `s` is in the set.
    pub fn contains(self, s: S) -> bool {
        self.bits & s.bit() != 0
    }

    /// The names of the states in the mask, in the standard's order, e.g.
    /// "StepComplete, StepFailed".
    pub fn names(self) -> String {
        let v: Vec<&str> = S::ALL.iter().filter(|s| self.contains(**s)).map(|s| s.name()).collect();
        if v.is_empty() {
            "no state".to_string()
        } else {
            v.join(", ")
        }
    }
}

use State::*;

/// The two Model Exchange states (a Co-Simulation instance never reaches them, so a mask that
/// holds them still allows nothing more for Co-Simulation).
const ME: Mask = m(&[EventMode, ContinuousTimeMode]);
/// Every state in which an instance exists and is not fatal.
const ALIVE: Mask =
    m(&[Instantiated, InitializationMode, StepComplete, StepInProgress, StepFailed, StepCanceled, Terminated, Error])
        .union(ME);
/// fmi2FreeInstance, fmi2Reset and the FMU-state functions.
const FREE_LIKE: Mask =
    m(&[Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]).union(ME);
/// The getters (values in StepFailed/StepCanceled/Error are for debugging only).
const GET_LIKE: Mask = m(&[InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]).union(ME);

/// The states a Co-Simulation instance can be in.
pub const CO_SIMULATION_STATES: Mask = m(&[
    StartAndEnd,
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
]);
/// The states a Model Exchange instance can be in (FMI 2.0, 3.2.3).
pub const MODEL_EXCHANGE_STATES: Mask =
    m(&[StartAndEnd, Instantiated, InitializationMode, Terminated, Error, Fatal]).union(ME);

/// Where `fmi2SetDebugLogging` may be called.
pub const SET_DEBUG_LOGGING: Mask = ALIVE;
/// Where `fmi2FreeInstance` may be called; our deviation: FREE_LIKE plus Fatal (see the
/// module doc).
pub const FREE_INSTANCE: Mask = FREE_LIKE.union(m(&[Fatal]));
/// Where `fmi2SetupExperiment` may be called.
pub const SETUP_EXPERIMENT: Mask = m(&[Instantiated]);
/// Where `fmi2EnterInitializationMode` may be called.
pub const ENTER_INITIALIZATION_MODE: Mask = m(&[Instantiated]);
/// Where `fmi2ExitInitializationMode` may be called.
pub const EXIT_INITIALIZATION_MODE: Mask = m(&[InitializationMode]);
/// Where `fmi2Terminate` may be called (Co-Simulation: StepComplete, StepFailed; Model
/// Exchange: EventMode, ContinuousTimeMode).
pub const TERMINATE: Mask = m(&[StepComplete, StepFailed]).union(ME);
/// Where `fmi2Reset` may be called.
pub const RESET: Mask = FREE_LIKE;
/// Where the `fmi2Get{Real,Integer,Boolean,String}` functions may be called.
pub const GET: Mask = GET_LIKE;
/// Where the `fmi2Set{Real,Integer,Boolean,String}` functions may be called; which variables
/// may be set in which of these states is decided per variable by [`crate::access::may_set`].
/// Model Exchange adds EventMode (all four setters) and, for `fmi2SetReal` only
/// ([`SET_REAL`]), ContinuousTimeMode (continuous inputs).
pub const SET: Mask = m(&[Instantiated, InitializationMode, StepComplete, EventMode]);
/// Where `fmi2SetReal` may be called: [`SET`] and ContinuousTimeMode.
pub const SET_REAL: Mask = SET.union(m(&[ContinuousTimeMode]));
/// Where `fmi2GetFMUstate` may be called.
pub const GET_FMU_STATE: Mask = FREE_LIKE;
/// Where `fmi2SetFMUstate` may be called.
pub const SET_FMU_STATE: Mask = FREE_LIKE;
/// Where `fmi2FreeFMUstate` may be called.
pub const FREE_FMU_STATE: Mask = FREE_LIKE;
/// Where `fmi2SerializedFMUstateSize` may be called.
pub const SERIALIZED_FMU_STATE_SIZE: Mask = FREE_LIKE;
/// Where `fmi2SerializeFMUstate` may be called.
pub const SERIALIZE_FMU_STATE: Mask = FREE_LIKE;
/// Where `fmi2DeSerializeFMUstate` may be called.
pub const DESERIALIZE_FMU_STATE: Mask = FREE_LIKE;
/// Where `fmi2GetDirectionalDerivative` may be called.
pub const GET_DIRECTIONAL_DERIVATIVE: Mask = GET_LIKE;
/// Where `fmi2SetRealInputDerivatives` may be called.
pub const SET_REAL_INPUT_DERIVATIVES: Mask = m(&[Instantiated, InitializationMode, StepComplete]);
/// Where `fmi2GetRealOutputDerivatives` may be called.
pub const GET_REAL_OUTPUT_DERIVATIVES: Mask = m(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
/// Where `fmi2DoStep` may be called.
pub const DO_STEP: Mask = m(&[StepComplete]);
/// Where `fmi2CancelStep` may be called.
pub const CANCEL_STEP: Mask = m(&[StepInProgress]);
/// Where the `fmi2Get*Status` functions may be called.
pub const GET_STATUS: Mask = m(&[StepComplete, StepInProgress, StepFailed, Terminated]);

// Model Exchange (FMI 2.0, 3.2.3, the table of allowed calls)

/// Where `fmi2EnterEventMode` may be called.
pub const ENTER_EVENT_MODE: Mask = ME;
/// Where `fmi2NewDiscreteStates` may be called.
pub const NEW_DISCRETE_STATES: Mask = m(&[EventMode]);
/// Where `fmi2EnterContinuousTimeMode` may be called.
pub const ENTER_CONTINUOUS_TIME_MODE: Mask = m(&[EventMode]);
/// Where `fmi2CompletedIntegratorStep` may be called.
pub const COMPLETED_INTEGRATOR_STEP: Mask = m(&[ContinuousTimeMode]);
/// Where `fmi2SetTime` may be called.
pub const SET_TIME: Mask = ME;
/// Where `fmi2SetContinuousStates` may be called.
pub const SET_CONTINUOUS_STATES: Mask = m(&[ContinuousTimeMode]);
/// Where `fmi2GetEventIndicators` and `fmi2GetContinuousStates` may be called.
pub const GET_EVENT_INDICATORS: Mask = m(&[InitializationMode, Terminated, Error]).union(ME);
/// Where `fmi2GetContinuousStates` may be called.
pub const GET_CONTINUOUS_STATES: Mask = GET_EVENT_INDICATORS;
/// Where `fmi2GetDerivatives` may be called.
pub const GET_DERIVATIVES: Mask = m(&[Terminated, Error]).union(ME);
/// Where `fmi2GetNominalsOfContinuousStates` may be called.
pub const GET_NOMINALS: Mask = m(&[Instantiated, Terminated, Error]).union(ME);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_list_the_states_in_table_order() {
        assert_eq!(TERMINATE.intersect(CO_SIMULATION_STATES).names(), "StepComplete, StepFailed");
        assert_eq!(TERMINATE.intersect(MODEL_EXCHANGE_STATES).names(), "EventMode, ContinuousTimeMode");
        assert_eq!(m(&[]).names(), "no state");
        assert!(FREE_INSTANCE.contains(Fatal) && !RESET.contains(Fatal));
        assert!(!DO_STEP.contains(StepFailed));
    }
}

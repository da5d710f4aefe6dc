//! The co-simulation state machine of FMI 3.0 (sections 2.3 and 4.2): the states and, per
//! function, the set of states in which it may be called.
//!
//! Without Event Mode (`hasEventMode = false`, so `eventModeUsed` must be false),
//! `fmi3ExitInitializationMode` goes straight to StepMode and `fmi3EnterStepMode` (which only
//! leaves EventMode) is never allowed in a reachable state. EventMode, ConfigurationMode,
//! ReconfigurationMode and IntermediateUpdateMode are never reached (no events, no structural
//! parameters, no intermediate update) but are kept so the masks read like the standard.
//!
//! Errors (2.3.1, super state FMUStateSettable): a function that returns fmi3Error moves the
//! instance to Terminated, where values may be read (for debugging), and fmi3Reset,
//! fmi3SetFMUState and fmi3FreeInstance recover or end it. There is no separate error state;
//! the instance remembers that Terminated was entered by an error, for its messages.
//! `fmi3FreeInstance` is accepted in Fatal too (never reached: refusing would only leak).

pub use fmi2::state::{MachineState, ModeState};

fmi2::machine_states! {
    /// One state of the FMI 3.0 co-simulation state machine.
    pub enum State {
        /// No instance.
        StartAndEnd = 1 << 0,
        /// After `fmi3InstantiateCoSimulation` or `fmi3Reset`: start values may be set.
        Instantiated = 1 << 1,
        /// After `fmi3EnterConfigurationMode` (never reached: no structural parameters).
        ConfigurationMode = 1 << 2,
        /// Between `fmi3EnterInitializationMode` and `fmi3ExitInitializationMode`.
        InitializationMode = 1 << 3,
        /// Event handling (never reached: `hasEventMode = false`).
        EventMode = 1 << 4,
        /// Ready for the next `fmi3DoStep`.
        StepMode = 1 << 5,
        /// Inside an intermediate update callback (never reached).
        IntermediateUpdateMode = 1 << 6,
        /// After `fmi3EnterConfigurationMode` in StepMode (never reached).
        ReconfigurationMode = 1 << 7,
        /// After `fmi3Terminate` or an fmi3Error.
        Terminated = 1 << 8,
        /// After an fmi3Fatal (never reached).
        Fatal = 1 << 9,
        /// Model Exchange (FMI 3.0, 3.2): the importer's solver integrates the continuous states.
        ContinuousTimeMode = 1 << 10,
    }
    /// All states, in the order of the standard's chapters (Model Exchange's Continuous-Time Mode
    /// last).
    all: ALL_STATES;
    co_simulation_step: StepMode;
}

impl State {
    /// The FMI 2.0 state whose set permissions ([`fmi2::access::may_set_named`]) this state
    /// has: Instantiated and InitializationMode as in FMI 2.0, StepMode as StepComplete
    /// (inputs and tunable parameters); no variable may be set in the others.
    pub fn fmi2_equivalent(self) -> fmi2::state::State {
        use fmi2::state::State as S2;
        match self {
            State::Instantiated => S2::Instantiated,
            State::InitializationMode => S2::InitializationMode,
            State::StepMode => S2::StepComplete,
            State::EventMode => S2::EventMode,
            State::ContinuousTimeMode => S2::ContinuousTimeMode,
            State::Terminated => S2::Terminated,
            _ => S2::Error,
        }
    }
}

/// A set of FMI 3.0 states (bit mask, [`fmi2::state::Mask`] over this machine): where a
/// function may be called.
pub type Mask = fmi2::state::Mask<State>;

use State::*;

/// The states of a live, not fatal Co-Simulation instance.
const CO_SIMULATION_LIVE: Mask = m(&[
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    EventMode,
    StepMode,
    IntermediateUpdateMode,
    ReconfigurationMode,
    Terminated,
]);
/// Super state FMUStateSettable: every state of a live, not fatal instance.
const SETTABLE: Mask = CO_SIMULATION_LIVE.union(m(&[ContinuousTimeMode]));

/// The states a Co-Simulation instance can be in.
pub const CO_SIMULATION_STATES: Mask = CO_SIMULATION_LIVE.union(m(&[StartAndEnd, Fatal]));
/// The states a Model Exchange instance can be in (FMI 3.0, 3.2).
pub const MODEL_EXCHANGE_STATES: Mask = m(&[
    StartAndEnd,
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    ReconfigurationMode,
    Terminated,
    Fatal,
]);

/// The states an instance of `interface` can be in.
pub fn states_of(interface: fmi2::instance::Interface) -> Mask {
    match interface {
        fmi2::instance::Interface::CoSimulation => CO_SIMULATION_STATES,
        fmi2::instance::Interface::ModelExchange => MODEL_EXCHANGE_STATES,
    }
}

/// Where `fmi3SetDebugLogging` may be called.
pub const SET_DEBUG_LOGGING: Mask = SETTABLE;
/// Where `fmi3FreeInstance` may be called (Fatal included, see the module doc).
pub const FREE_INSTANCE: Mask = SETTABLE.union(m(&[Fatal]));
/// Where `fmi3EnterInitializationMode` may be called.
pub const ENTER_INITIALIZATION_MODE: Mask = m(&[Instantiated]);
/// Where `fmi3ExitInitializationMode` may be called.
pub const EXIT_INITIALIZATION_MODE: Mask = m(&[InitializationMode]);
/// Where `fmi3EnterEventMode` may be called (Co-Simulation: from StepMode; refused there,
/// `hasEventMode = false`).
pub const ENTER_EVENT_MODE: Mask = m(&[StepMode]);
/// Where `fmi3Terminate` may be called (super state Initialized: Co-Simulation's EventMode and
/// StepMode, Model Exchange's EventMode and ContinuousTimeMode).
pub const TERMINATE: Mask = m(&[EventMode, StepMode, ContinuousTimeMode]);
/// Where `fmi3Reset` may be called.
pub const RESET: Mask = SETTABLE;
/// Where the `fmi3Get{VariableType}` functions may be called (start values in Instantiated;
/// in Terminated after an error, for debugging only).
pub const GET: Mask = SETTABLE;
/// Where the `fmi3Set{VariableType}` functions may be called; which variables may be set in
/// which state is decided per element by [`fmi2::access::may_set_named`].
pub const SET: Mask = CO_SIMULATION_LIVE.without(m(&[Terminated]));
/// Where `fmi3SetFloat64` may be called: [`SET`] and, for continuous inputs, Model Exchange's
/// ContinuousTimeMode.
pub const SET_FLOAT64: Mask = SET.union(m(&[ContinuousTimeMode]));
/// Where `fmi3GetNumberOfVariableDependencies` and `fmi3GetVariableDependencies` may be called.
pub const VARIABLE_DEPENDENCIES: Mask = SETTABLE;
/// Where the FMU-state functions may be called.
pub const FMU_STATE: Mask = SETTABLE;
/// Where `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative` may be called.
pub const DERIVATIVES: Mask = m(&[InitializationMode, EventMode, StepMode, ContinuousTimeMode, Terminated]);
/// Where `fmi3EnterConfigurationMode` may be called.
pub const ENTER_CONFIGURATION_MODE: Mask = m(&[Instantiated, EventMode, StepMode]);
/// Where `fmi3ExitConfigurationMode` may be called.
pub const EXIT_CONFIGURATION_MODE: Mask = m(&[ConfigurationMode, ReconfigurationMode]);
/// Where `fmi3GetClock` and the clock interval/shift getters may be called (as the getters).
pub const GET_CLOCK: Mask = GET;
/// Where `fmi3SetClock` and the clock interval/shift setters may be called (as the setters).
pub const SET_CLOCK: Mask = SET;
/// Where `fmi3EvaluateDiscreteStates` and `fmi3UpdateDiscreteStates` may be called.
pub const DISCRETE_STATES: Mask = m(&[EventMode]);
/// Where `fmi3EnterStepMode` may be called: it leaves EventMode only.
pub const ENTER_STEP_MODE: Mask = m(&[EventMode]);
/// Where `fmi3GetOutputDerivatives` may be called.
pub const GET_OUTPUT_DERIVATIVES: Mask = m(&[StepMode, Terminated]);
/// Where `fmi3DoStep` may be called.
pub const DO_STEP: Mask = m(&[StepMode]);
/// The Model Exchange and Scheduled Execution functions: no state of a Co-Simulation instance.
pub const OTHER_INTERFACE: Mask = Mask::from_bits(0);

// Model Exchange (FMI 3.0, 3.2, as the Reference FMUs' masks)

/// Where a Model Exchange instance may call `fmi3EnterEventMode`.
pub const ME_ENTER_EVENT_MODE: Mask = m(&[ContinuousTimeMode]);
/// Where a Model Exchange instance may call `fmi3UpdateDiscreteStates`.
pub const ME_UPDATE_DISCRETE_STATES: Mask = m(&[EventMode]);
/// Where `fmi3EnterContinuousTimeMode` may be called.
pub const ENTER_CONTINUOUS_TIME_MODE: Mask = m(&[EventMode]);
/// Where `fmi3CompletedIntegratorStep` may be called.
pub const COMPLETED_INTEGRATOR_STEP: Mask = m(&[ContinuousTimeMode]);
/// Where `fmi3SetTime` may be called.
pub const SET_TIME: Mask = m(&[EventMode, ContinuousTimeMode]);
/// Where `fmi3SetContinuousStates` may be called.
pub const SET_CONTINUOUS_STATES: Mask = m(&[ContinuousTimeMode]);
/// Where `fmi3GetContinuousStateDerivatives`, `fmi3GetEventIndicators`,
/// `fmi3GetContinuousStates` and `fmi3GetNominalsOfContinuousStates` may be called.
pub const EVALUATE: Mask = m(&[InitializationMode, EventMode, ContinuousTimeMode, Terminated]);
/// Where `fmi3GetNumberOfContinuousStates` and `fmi3GetNumberOfEventIndicators` may be called.
pub const NUMBER_OF: Mask = SETTABLE;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_masks() {
        assert_eq!(TERMINATE.intersect(CO_SIMULATION_STATES).names(), "EventMode, StepMode");
        assert_eq!(TERMINATE.intersect(MODEL_EXCHANGE_STATES).names(), "EventMode, ContinuousTimeMode");
        assert_eq!(OTHER_INTERFACE.names(), "no state");
        assert!(FREE_INSTANCE.contains(Fatal) && !RESET.contains(Fatal));
        assert!(!SET.contains(Terminated) && GET.contains(Instantiated));
        assert!(!ENTER_STEP_MODE.contains(InitializationMode) && !ENTER_STEP_MODE.contains(StepMode));
    }
}

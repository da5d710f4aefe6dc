//! The FMI 2.0 Model Exchange functions (section 3.2), generic over a [`ContinuousModel`], and
//! the instantiation that accepts `fmi2ModelExchange`. The
//! [`export_fmi2!`](crate::export_fmi2)`(M, model_exchange)` form exports them beside the
//! common and Co-Simulation functions; the behaviour is [`crate::continuous`]'s.
//!
//! # Safety
//! As in [`crate::api`]: pointer arguments as the FMI 2.0 standard says.
#![allow(clippy::missing_safety_doc)]

use crate::continuous::ContinuousModel;
use crate::ffi::*;
use crate::guard::guard_of;
use crate::instance::{Core, Instance, Interface};
use crate::layer::{ArgNames, LayerInstance, ModelExchange, Status};
use crate::logging::Emit;
use crate::model::{Log, Model};
use crate::state;

/// The names of the Model Exchange functions `export_fmi2!(M, model_exchange)` adds.
pub const MODEL_EXCHANGE_FUNCTIONS: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

const ME: Option<Interface> = Some(Interface::ModelExchange);

impl Status for fmi2Status {
    const OK: fmi2Status = fmi2Status::fmi2OK;
    const DISCARD: fmi2Status = fmi2Status::fmi2Discard;
    const ERROR: fmi2Status = fmi2Status::fmi2Error;
}

/// The FMI 2.0 instance as the bodies written for both versions ([`crate::layer`]) see it.
impl<M: Model> LayerInstance<M> for Instance<M> {
    type Status = fmi2Status;
    type State = crate::state::State;
    const NAMES: ArgNames = ArgNames { n_states: "nx", n_indicators: "ni", states: "x", nominals: "x_nominal" };
    fn parts(&mut self) -> (&mut Core<M>, &mut (impl Emit + Log), &mut crate::state::State) {
        (&mut self.core, &mut self.log, &mut self.state)
    }
    /// fmi2Reset: fmi2Terminated cleared too.
    fn reset(&mut self) {
        self.core.reset();
        self.state = crate::state::State::Instantiated;
        self.terminated = false;
    }
}

/// `fmi2NewDiscreteStates`: the model's event update at the current time.
pub unsafe fn new_discrete_states<M: ContinuousModel>(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status {
    guard_of::<M>(c, "fmi2NewDiscreteStates", ME, state::NEW_DISCRETE_STATES, |inst| {
        inst.log_call_at_time("fmi2NewDiscreteStates");
        if info.is_null() {
            return Err("argument eventInfo is NULL".to_string());
        }
        let u = inst.event_update("fmi2NewDiscreteStates");
        *info = fmi2EventInfo {
            newDiscreteStatesNeeded: u.new_discrete_states_needed as fmi2Boolean,
            terminateSimulation: u.terminate.is_some() as fmi2Boolean,
            nominalsOfContinuousStatesChanged: u.nominals_changed as fmi2Boolean,
            valuesOfContinuousStatesChanged: u.states_changed as fmi2Boolean,
            nextEventTimeDefined: u.next_event_time.is_some() as fmi2Boolean,
            nextEventTime: u.next_event_time.unwrap_or(0.0),
        };
        Ok(fmi2Status::fmi2OK)
    })
}

crate::guarded_functions! {
    guard: guard_of, instance: fmi2Component, status: fmi2Status, model: ContinuousModel;
    /// `fmi2EnterEventMode`.
    fn enter_event_mode() = enter(false), "fmi2EnterEventMode", ME, state::ENTER_EVENT_MODE;
    /// `fmi2EnterContinuousTimeMode`: refused once the FMU asked to terminate.
    fn enter_continuous_time_mode() = enter(true), "fmi2EnterContinuousTimeMode", ME, state::ENTER_CONTINUOUS_TIME_MODE;
    /// `fmi2CompletedIntegratorStep`: `enterEventMode` is always false (no step events),
    /// `terminateSimulation` true if the model cannot go on (reason logged).
    fn completed_integrator_step(no_set_prior: fmi2Boolean, enter_event_mode: *mut fmi2Boolean, terminate_simulation: *mut fmi2Boolean)
        = completed_integrator_step(), "fmi2CompletedIntegratorStep", ME, state::COMPLETED_INTEGRATOR_STEP;
    /// `fmi2SetTime`: finite, not before the start time.
    fn set_time(time: fmi2Real) = set_time(), "fmi2SetTime", ME, state::SET_TIME;
    /// `fmi2SetContinuousStates`: `nx` the number of states, every value finite.
    fn set_continuous_states(x: *const fmi2Real, nx: usize)
        = set_continuous_states(), "fmi2SetContinuousStates", ME, state::SET_CONTINUOUS_STATES;
    /// `fmi2GetDerivatives`: fmi2Discard (reason logged) where the model cannot evaluate them.
    fn get_derivatives(dx: *mut fmi2Real, nx: usize) = derivatives(), "fmi2GetDerivatives", ME, state::GET_DERIVATIVES;
    /// `fmi2GetEventIndicators`: `ni` the number of event indicators.
    fn get_event_indicators(z: *mut fmi2Real, ni: usize)
        = event_indicators(), "fmi2GetEventIndicators", ME, state::GET_EVENT_INDICATORS;
    /// `fmi2GetContinuousStates`.
    fn get_continuous_states(x: *mut fmi2Real, nx: usize)
        = continuous_states(), "fmi2GetContinuousStates", ME, state::GET_CONTINUOUS_STATES;
    /// `fmi2GetNominalsOfContinuousStates`: the description's nominals.
    fn get_nominals_of_continuous_states(x_nominal: *mut fmi2Real, nx: usize)
        = nominals(), "fmi2GetNominalsOfContinuousStates", ME, state::GET_NOMINALS;
}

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
use crate::instance::{guard_of, Core, Instance, Interface};
use crate::layer::{ArgNames, LayerInstance, ModelExchange, Status};
use crate::logging::Emit;
use crate::model::{Log, Model};
use crate::state;
use std::os::raw::c_int;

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
}

/// fmi2Instantiate of an FMU with both interfaces: `fmuType` fmi2CoSimulation or
/// fmi2ModelExchange, otherwise as [`crate::api::instantiate`].
pub unsafe fn instantiate<M: ContinuousModel>(
    instance_name: fmi2String,
    fmu_type: c_int,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    crate::api::instantiate_as::<M>(
        instance_name,
        fmu_type,
        fmu_guid,
        fmu_resource_location,
        functions,
        visible,
        logging_on,
        Some(Core::<M>::new_continuous),
    )
}

/// `fmi2EnterEventMode`.
pub unsafe fn enter_event_mode<M: ContinuousModel>(c: fmi2Component) -> fmi2Status {
    guard_of::<M>(c, "fmi2EnterEventMode", ME, state::ENTER_EVENT_MODE, |inst| inst.enter("fmi2EnterEventMode", false))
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

/// `fmi2EnterContinuousTimeMode`: refused once the FMU asked to terminate.
pub unsafe fn enter_continuous_time_mode<M: ContinuousModel>(c: fmi2Component) -> fmi2Status {
    guard_of::<M>(c, "fmi2EnterContinuousTimeMode", ME, state::ENTER_CONTINUOUS_TIME_MODE, |inst| {
        inst.enter("fmi2EnterContinuousTimeMode", true)
    })
}

/// `fmi2CompletedIntegratorStep`: `enterEventMode` is always false (no step events),
/// `terminateSimulation` true if the model cannot go on (reason logged).
pub unsafe fn completed_integrator_step<M: ContinuousModel>(
    c: fmi2Component,
    no_set_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    guard_of::<M>(c, "fmi2CompletedIntegratorStep", ME, state::COMPLETED_INTEGRATOR_STEP, |inst| {
        let args = (no_set_prior, enter_event_mode, terminate_simulation);
        inst.completed_integrator_step("fmi2CompletedIntegratorStep", args, |b| b as fmi2Boolean)
    })
}

/// `fmi2SetTime`: finite, not before the start time.
pub unsafe fn set_time<M: ContinuousModel>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    guard_of::<M>(c, "fmi2SetTime", ME, state::SET_TIME, |inst| inst.set_time("fmi2SetTime", time))
}

/// `fmi2SetContinuousStates`: `nx` the number of states, every value finite.
pub unsafe fn set_continuous_states<M: ContinuousModel>(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    guard_of::<M>(c, "fmi2SetContinuousStates", ME, state::SET_CONTINUOUS_STATES, |inst| {
        inst.set_continuous_states("fmi2SetContinuousStates", x, nx)
    })
}

/// `fmi2GetDerivatives`: fmi2Discard (reason logged) where the model cannot evaluate them.
pub unsafe fn get_derivatives<M: ContinuousModel>(c: fmi2Component, dx: *mut fmi2Real, nx: usize) -> fmi2Status {
    guard_of::<M>(c, "fmi2GetDerivatives", ME, state::GET_DERIVATIVES, |inst| {
        inst.derivatives("fmi2GetDerivatives", dx, nx)
    })
}

/// `fmi2GetEventIndicators`: `ni` the number of event indicators.
pub unsafe fn get_event_indicators<M: ContinuousModel>(c: fmi2Component, z: *mut fmi2Real, ni: usize) -> fmi2Status {
    guard_of::<M>(c, "fmi2GetEventIndicators", ME, state::GET_EVENT_INDICATORS, |inst| {
        inst.event_indicators("fmi2GetEventIndicators", z, ni)
    })
}

/// `fmi2GetContinuousStates`.
pub unsafe fn get_continuous_states<M: ContinuousModel>(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    guard_of::<M>(c, "fmi2GetContinuousStates", ME, state::GET_CONTINUOUS_STATES, |inst| {
        inst.continuous_states("fmi2GetContinuousStates", x, nx)
    })
}

/// `fmi2GetNominalsOfContinuousStates`: the description's nominals.
pub unsafe fn get_nominals_of_continuous_states<M: ContinuousModel>(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    guard_of::<M>(c, "fmi2GetNominalsOfContinuousStates", ME, state::GET_NOMINALS, |inst| {
        inst.nominals("fmi2GetNominalsOfContinuousStates", x_nominal, nx)
    })
}

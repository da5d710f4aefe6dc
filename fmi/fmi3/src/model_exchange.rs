//! The FMI 3.0 Model Exchange functions (section 3), in two sets of the same signatures: for a
//! Co-Simulation-only FMU ([`co_simulation_only`]: instantiation refused, every function
//! refused with the reason) and for an FMU whose model is a [`ContinuousModel`] (this module's
//! own functions: the state machine Instantiated, InitializationMode, EventMode,
//! ContinuousTimeMode, Terminated, with the behaviour of [`fmi2::continuous`]).
//! [`export_fmi3!`](crate::export_fmi3) routes the symbols to one set or the other.
//!
//! On a Co-Simulation instance of an FMU that has both interfaces, `fmi3EnterEventMode` and
//! `fmi3UpdateDiscreteStates` behave as on a Co-Simulation-only FMU (no Event Mode in
//! Co-Simulation); the other Model Exchange functions are refused naming the interface.
//!
//! # Safety
//! As in [`crate::api`]: pointer arguments as the FMI 3.0 standard says.
#![allow(clippy::missing_safety_doc, clippy::too_many_arguments)]

use crate::api::{check_identity, instantiate_with};
use crate::ffi::*;
use crate::instance::{guard_of, interface_of, Instance};
use crate::logging::Logger;
use crate::state;
use fmi2::continuous::ContinuousModel;
use fmi2::guarded_functions;
use fmi2::instance::{non_null, Core, Interface};
use fmi2::layer::ModelExchange;
use fmi2::logging::Emit;

const ME: Option<Interface> = Some(Interface::ModelExchange);

/// The Model Exchange functions of a Co-Simulation-only FMU: what they answer.
pub mod co_simulation_only {
    use crate::api::{instantiate_other, unsupported};
    use crate::ffi::*;
    use crate::state as st;
    use fmi2::Model;

    const ME: &str = "Model Exchange";

    /// Model Exchange functions that are not Co-Simulation functions: refused naming the
    /// interface, whatever the arguments.
    macro_rules! other_interface {
        ($($(#[$doc:meta])* fn $fn:ident($($arg:ident: $ty:ty),*) = $name:literal;)*) => {
            $(
                $(#[$doc])*
                pub unsafe fn $fn<M: Model>(c: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
                    unsupported::<M>(c, $name, st::OTHER_INTERFACE, ME)
                }
            )*
        };
    }

    /// `fmi3InstantiateModelExchange`: NULL, logged.
    pub unsafe fn instantiate_model_exchange<M: Model>(
        _instance_name: fmi3String,
        _instantiation_token: fmi3String,
        _resource_path: fmi3String,
        _visible: fmi3Boolean,
        _logging_on: fmi3Boolean,
        instance_environment: fmi3InstanceEnvironment,
        log_message: Option<fmi3LogMessageCallback>,
    ) -> fmi3Instance {
        instantiate_other::<M>("fmi3InstantiateModelExchange", ME, instance_environment, log_message)
    }
    /// `fmi3EnterEventMode`: refused (`hasEventMode = false`).
    pub unsafe fn enter_event_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
        unsupported::<M>(c, "fmi3EnterEventMode", st::ENTER_EVENT_MODE, NO_EVENT_MODE)
    }
    /// `fmi3UpdateDiscreteStates`: refused (`hasEventMode = false`).
    pub unsafe fn update_discrete_states<M: Model>(
        c: fmi3Instance,
        _discrete_states_need_update: *mut fmi3Boolean,
        _terminate_simulation: *mut fmi3Boolean,
        _nominals_changed: *mut fmi3Boolean,
        _values_changed: *mut fmi3Boolean,
        _next_event_time_defined: *mut fmi3Boolean,
        _next_event_time: *mut fmi3Float64,
    ) -> fmi3Status {
        unsupported::<M>(c, "fmi3UpdateDiscreteStates", st::DISCRETE_STATES, NO_EVENT_MODE)
    }

    /// Why Event Mode functions are refused.
    const NO_EVENT_MODE: &str = "hasEventMode = false: the FMU has no Event Mode";

    other_interface! {
        /// `fmi3EnterContinuousTimeMode`: not a Co-Simulation function.
        fn enter_continuous_time_mode() = "fmi3EnterContinuousTimeMode";
        /// `fmi3CompletedIntegratorStep`: not a Co-Simulation function.
        fn completed_integrator_step(_no_set_prior: fmi3Boolean, _enter_event_mode: *mut fmi3Boolean, _terminate_simulation: *mut fmi3Boolean)
            = "fmi3CompletedIntegratorStep";
        /// `fmi3SetTime`: not a Co-Simulation function.
        fn set_time(_time: fmi3Float64) = "fmi3SetTime";
        /// `fmi3SetContinuousStates`: not a Co-Simulation function.
        fn set_continuous_states(_x: *const fmi3Float64, _n: usize) = "fmi3SetContinuousStates";
        /// `fmi3GetContinuousStateDerivatives`: not a Co-Simulation function.
        fn get_continuous_state_derivatives(_dx: *mut fmi3Float64, _n: usize) = "fmi3GetContinuousStateDerivatives";
        /// `fmi3GetEventIndicators`: not a Co-Simulation function.
        fn get_event_indicators(_z: *mut fmi3Float64, _n: usize) = "fmi3GetEventIndicators";
        /// `fmi3GetContinuousStates`: not a Co-Simulation function.
        fn get_continuous_states(_x: *mut fmi3Float64, _n: usize) = "fmi3GetContinuousStates";
        /// `fmi3GetNominalsOfContinuousStates`: not a Co-Simulation function.
        fn get_nominals_of_continuous_states(_x: *mut fmi3Float64, _n: usize) = "fmi3GetNominalsOfContinuousStates";
        /// `fmi3GetNumberOfEventIndicators`: not a Co-Simulation function.
        fn get_number_of_event_indicators(_n: *mut usize) = "fmi3GetNumberOfEventIndicators";
        /// `fmi3GetNumberOfContinuousStates`: not a Co-Simulation function.
        fn get_number_of_continuous_states(_n: *mut usize) = "fmi3GetNumberOfContinuousStates";
    }
}

/// `fmi3InstantiateModelExchange`: NULL, with the reason logged through `logMessage` (if not
/// NULL, whatever `loggingOn` says), on a NULL/blank name or a wrong instantiation token.
pub unsafe fn instantiate_model_exchange<M: ContinuousModel>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    instantiate_with(log_message, instance_environment, "fmi3InstantiateModelExchange", || {
        let layout = check_identity::<M>(instance_name, instantiation_token)?;
        let md = M::description();
        let log = Logger::new(log_message, instance_environment, md, logging_on);
        let mut inst = Box::new(Instance::<M>::new(log, layout, false, Core::<M>::new_continuous()));
        inst.log.call(|| {
            format!("fmi3InstantiateModelExchange: {} instantiationToken {}", md.model_identifier, layout.token)
        });
        Ok(inst)
    })
}

/// `fmi3EnterEventMode`: from ContinuousTimeMode (a Co-Simulation instance: as
/// [`co_simulation_only::enter_event_mode`]).
pub unsafe fn enter_event_mode<M: ContinuousModel>(c: fmi3Instance) -> fmi3Status {
    if interface_of::<M>(c) == Some(Interface::CoSimulation) {
        return co_simulation_only::enter_event_mode::<M>(c);
    }
    guard_of::<M>(c, "fmi3EnterEventMode", ME, state::ME_ENTER_EVENT_MODE, |inst| {
        inst.enter("fmi3EnterEventMode", false)
    })
}

/// `fmi3UpdateDiscreteStates`: the model's event update at the current time (a Co-Simulation
/// instance: as [`co_simulation_only::update_discrete_states`]).
pub unsafe fn update_discrete_states<M: ContinuousModel>(
    c: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    if interface_of::<M>(c) == Some(Interface::CoSimulation) {
        return co_simulation_only::update_discrete_states::<M>(
            c,
            discrete_states_need_update,
            terminate_simulation,
            nominals_changed,
            values_changed,
            next_event_time_defined,
            next_event_time,
        );
    }
    guard_of::<M>(c, "fmi3UpdateDiscreteStates", ME, state::ME_UPDATE_DISCRETE_STATES, |inst| {
        inst.log_call_at_time("fmi3UpdateDiscreteStates");
        non_null(&[
            (discrete_states_need_update.is_null(), "discreteStatesNeedUpdate"),
            (terminate_simulation.is_null(), "terminateSimulation"),
            (nominals_changed.is_null(), "nominalsOfContinuousStatesChanged"),
            (values_changed.is_null(), "valuesOfContinuousStatesChanged"),
            (next_event_time_defined.is_null(), "nextEventTimeDefined"),
            (next_event_time.is_null(), "nextEventTime"),
        ])?;
        let u = inst.event_update("fmi3UpdateDiscreteStates");
        *discrete_states_need_update = u.new_discrete_states_needed;
        *terminate_simulation = u.terminate.is_some();
        *nominals_changed = u.nominals_changed;
        *values_changed = u.states_changed;
        *next_event_time_defined = u.next_event_time.is_some();
        *next_event_time = u.next_event_time.unwrap_or(0.0);
        Ok(fmi3Status::fmi3OK)
    })
}

guarded_functions! {
    guard: guard_of, instance: fmi3Instance, status: fmi3Status, model: ContinuousModel;
    /// `fmi3EnterContinuousTimeMode`: refused once the FMU asked to terminate.
    fn enter_continuous_time_mode() = enter(true), "fmi3EnterContinuousTimeMode", ME, state::ENTER_CONTINUOUS_TIME_MODE;
    /// `fmi3CompletedIntegratorStep`: `enterEventMode` always false, `terminateSimulation` true if
    /// the model cannot go on (reason logged).
    fn completed_integrator_step(no_set_prior: fmi3Boolean, enter_event_mode: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean)
        = completed_integrator_step(), "fmi3CompletedIntegratorStep", ME, state::COMPLETED_INTEGRATOR_STEP;
    /// `fmi3SetTime`: finite, not before the start time. A time past a defined stop time is
    /// accepted: a variable-step solver evaluates the model beyond its last output point and
    /// interpolates back (fmpy's CVode does), so refusing it would end every such run.
    fn set_time(time: fmi3Float64) = set_time(), "fmi3SetTime", ME, state::SET_TIME;
    /// `fmi3SetContinuousStates`: `nContinuousStates` the number of states, every value finite.
    fn set_continuous_states(x: *const fmi3Float64, n: usize)
        = set_continuous_states(), "fmi3SetContinuousStates", ME, state::SET_CONTINUOUS_STATES;
    /// `fmi3GetContinuousStateDerivatives`: fmi3Discard (reason logged) where the model cannot
    /// evaluate them. In InitializationMode the model is not built yet: refused.
    fn get_continuous_state_derivatives(dx: *mut fmi3Float64, n: usize)
        = derivatives(), "fmi3GetContinuousStateDerivatives", ME, state::EVALUATE;
    /// `fmi3GetEventIndicators`.
    fn get_event_indicators(z: *mut fmi3Float64, n: usize) = event_indicators(), "fmi3GetEventIndicators", ME, state::EVALUATE;
    /// `fmi3GetContinuousStates`.
    fn get_continuous_states(x: *mut fmi3Float64, n: usize)
        = continuous_states(), "fmi3GetContinuousStates", ME, state::EVALUATE;
    /// `fmi3GetNominalsOfContinuousStates`: the description's nominals.
    fn get_nominals_of_continuous_states(x: *mut fmi3Float64, n: usize)
        = nominals(), "fmi3GetNominalsOfContinuousStates", ME, state::EVALUATE;
    /// `fmi3GetNumberOfEventIndicators`.
    fn get_number_of_event_indicators(n: *mut usize)
        = number_of("nEventIndicators", Core::number_of_event_indicators), "fmi3GetNumberOfEventIndicators", ME, state::NUMBER_OF;
    /// `fmi3GetNumberOfContinuousStates`.
    fn get_number_of_continuous_states(n: *mut usize)
        = number_of("nContinuousStates", Core::number_of_states), "fmi3GetNumberOfContinuousStates", ME, state::NUMBER_OF;
}

impl<M: ContinuousModel> Instance<M> {
    /// GetNumberOf...: `count` of the core into `*n` (`arg` the argument's name, for the
    /// refusal of a NULL `n`).
    unsafe fn number_of(
        &mut self,
        _fname: &str,
        n: *mut usize,
        arg: &str,
        count: fn(&Core<M>) -> usize,
    ) -> Result<fmi3Status, String> {
        if n.is_null() {
            return Err(format!("argument {arg} is NULL"));
        }
        *n = count(&self.core);
        Ok(fmi3Status::fmi3OK)
    }
}

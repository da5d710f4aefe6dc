//! The FMI 3.0 life cycle: version, instantiation, free, debug logging, initialization, terminate, reset.

use crate::ffi::*;
use crate::instance::{guard, guard_of, Instance};
use crate::layout::Layout;
use crate::logging::{log_without_instance, Logger};
use crate::state::{self, State};
use fmi2::instance::{c_strings, panic_message, Core};
use fmi2::layer::LayerInstance;
use fmi2::logging::Emit;
use fmi2::Model;
use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `fmi3GetVersion`: `"3.0"`.
pub fn get_version() -> *const c_char {
    VERSION.as_ptr()
}

/// `fmi3InstantiateCoSimulation`: NULL, with the reason logged through `logMessage` (if not
/// NULL, whatever `loggingOn` says), on a NULL/blank name, a wrong instantiation token,
/// `eventModeUsed = true` (the FMU has no Event Mode) or required intermediate variables
/// (it provides no intermediate update). `resourcePath`, `visible` and `intermediateUpdate`
/// are not used.
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _intermediate_update: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance {
    instantiate_with(log_message, instance_environment, "fmi3InstantiateCoSimulation", || {
        let layout = check_identity::<M>(instance_name, instantiation_token)?;
        let md = M::description();
        let expected = &layout.token;
        if event_mode_used {
            return Err(format!(
                "eventModeUsed = true, but {} has no Event Mode (hasEventMode = false): pass eventModeUsed = false",
                md.model_identifier
            ));
        }
        if n_required_intermediate_variables > 0 {
            return Err(format!(
                "nRequiredIntermediateVariables = {n_required_intermediate_variables}, but {} provides no \
                 intermediate update (providesIntermediateUpdate = false, no variable has intermediateUpdate)",
                md.model_identifier
            ));
        }
        let log = Logger::new(log_message, instance_environment, md, logging_on);
        let mut inst = Box::new(Instance::<M>::new(log, layout, early_return_allowed, Core::new()));
        inst.log.call(|| format!("fmi3InstantiateCoSimulation: {} instantiationToken {expected}", md.model_identifier));
        Ok(inst)
    })
}

/// The frame of the instantiation functions: `make` (panics caught) builds the instance; its
/// refusal or a panic is logged through `logMessage` (if not NULL) as "`fname`: reason" and
/// gives NULL.
pub(crate) unsafe fn instantiate_with<M: Model>(
    log_message: Option<fmi3LogMessageCallback>,
    instance_environment: fmi3InstanceEnvironment,
    fname: &str,
    make: impl FnOnce() -> Result<Box<Instance<M>>, String>,
) -> fmi3Instance {
    let msg = match catch_unwind(AssertUnwindSafe(make)) {
        Ok(Ok(inst)) => return Box::into_raw(inst) as fmi3Instance,
        Ok(Err(msg)) => msg,
        Err(p) => format!("internal error (panic: {})", panic_message(&*p)),
    };
    let _ = catch_unwind(AssertUnwindSafe(|| {
        log_without_instance(log_message, instance_environment, &format!("{fname}: {msg}"))
    }));
    std::ptr::null_mut()
}

/// The FMU's layout, after checking an instantiation's name (not NULL or blank) and token (this
/// FMU's).
///
/// # Safety
/// Each argument NULL or a NUL-terminated string.
pub(crate) unsafe fn check_identity<M: Model>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
) -> Result<&'static Layout, String> {
    if instance_name.is_null() || CStr::from_ptr(instance_name).to_string_lossy().trim().is_empty() {
        return Err("instanceName is NULL or blank".to_string());
    }
    let md = M::description();
    let layout = Layout::of(md)?;
    let expected = &layout.token;
    if instantiation_token.is_null() {
        return Err(format!("instantiationToken is NULL, expected {expected}"));
    }
    let given = CStr::from_ptr(instantiation_token).to_string_lossy();
    if given != expected.as_str() {
        return Err(format!(
            "wrong instantiationToken {given}: this is {} with instantiationToken {expected} \
             (modelDescription.xml and binary differ?)",
            md.model_identifier
        ));
    }
    Ok(layout)
}

/// `fmi3InstantiateModelExchange` / `fmi3InstantiateScheduledExecution`: NULL, logged (the FMU
/// is Co-Simulation only).
pub unsafe fn instantiate_other<M: Model>(
    fname: &str,
    interface: &str,
    instance_environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let id = M::description().model_identifier;
        log_without_instance(
            log_message,
            instance_environment,
            &format!("{fname}: {id} supports Co-Simulation only, not {interface} (use fmi3InstantiateCoSimulation)"),
        )
    }));
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`: frees everything the instance owns (NULL is ignored).
pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    fmi2::guard::free::<M, Instance<M>>(c, "fmi3FreeInstance", state::FREE_INSTANCE)
}

/// `fmi3SetDebugLogging`: switches log categories (all with `n` = 0, else the named ones; an
/// unknown name is refused). See [`crate::logging`].
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    guard::<M>(c, "fmi3SetDebugLogging", state::SET_DEBUG_LOGGING, |inst| {
        let names = c_strings(categories, n, "categories")?;
        inst.log.categories.set_debug_logging(logging_on, &names)?;
        inst.log.call(|| format!("fmi3SetDebugLogging(loggingOn={logging_on}, categories={names:?})"));
        Ok(fmi3Status::fmi3OK)
    })
}

/// `fmi3EnterInitializationMode`: the start time and, if defined, the stop time (a step past
/// it is refused, FMI 3.0 2.3.2); the tolerance is not used.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    guard::<M>(c, "fmi3EnterInitializationMode", state::ENTER_INITIALIZATION_MODE, |inst| {
        inst.log.call(|| {
            format!(
                "fmi3EnterInitializationMode(toleranceDefined={tolerance_defined}, tolerance={tolerance}, \
                 startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time})"
            )
        });
        if !start_time.is_finite() {
            return Err(format!("startTime = {start_time} is not finite"));
        }
        if stop_time_defined && !(stop_time.is_finite() && stop_time >= start_time) {
            return Err(format!("stopTime = {stop_time} must be finite and >= startTime = {start_time}"));
        }
        inst.core.start_at(start_time);
        inst.stop_time = stop_time_defined.then_some(stop_time);
        inst.state = State::InitializationMode;
        inst.core.dirty = true;
        Ok(fmi3Status::fmi3OK)
    })
}

/// `fmi3Terminate`.
pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    guard::<M>(c, "fmi3Terminate", state::TERMINATE, |inst| {
        inst.log.call(|| "fmi3Terminate".to_string());
        inst.state = State::Terminated;
        inst.failed = false;
        Ok(fmi3Status::fmi3OK)
    })
}

fmi2::guarded_functions! {
    guard: guard_of, instance: fmi3Instance, status: fmi3Status, model: Model;
    /// `fmi3ExitInitializationMode`: [`Model::exit_initialization`] at the start time; then a
    /// Co-Simulation instance is in StepMode (no Event Mode), a Model Exchange one in EventMode.
    fn exit_initialization_mode()
        = exit_initialization_mode(), "fmi3ExitInitializationMode", None, state::EXIT_INITIALIZATION_MODE;
    /// `fmi3Reset`: back to Instantiated with the start values and a new [`Model::new`].
    fn reset() = reset_instance(), "fmi3Reset", None, state::RESET;
}

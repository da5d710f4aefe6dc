//! The FMI 2.0 life cycle: instantiation, free, debug logging, experiment, initialization, terminate, reset.

use crate::ffi::*;
use crate::guard::{guard, guard_of};
use crate::instance::{c_strings, fnv1a, panic_message, Core, Instance};
use crate::layer::LayerInstance;
use crate::logging::{log_without_instance, Emit, Logger};
use crate::model::Model;
use crate::state::{self, State};
use std::ffi::CStr;
use std::os::raw::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `fmi2GetTypesPlatform`: `"default"`.
pub fn get_types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
pub fn get_version() -> *const c_char {
    VERSION.as_ptr()
}

/// fmi2Instantiate of a Co-Simulation-only FMU: NULL (with a log line where a logger exists) on
/// missing callbacks, a NULL/empty name, a wrong GUID or an interface type other than
/// co-simulation.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: c_int,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    instantiate_as::<M>(instance_name, fmu_type, fmu_guid, fmu_resource_location, functions, visible, logging_on, None)
}

/// fmi2Instantiate for either interface: `model_exchange` makes the core of a Model Exchange
/// instance (`None`: the FMU is Co-Simulation only and refuses fmi2ModelExchange;
/// `export_fmi2!(M, model_exchange)` passes `Some(Core::new_continuous)`).
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_as<M: Model>(
    instance_name: fmi2String,
    fmu_type: c_int,
    fmu_guid: fmi2String,
    _fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
    model_exchange: Option<fn() -> Core<M>>,
) -> fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    let f = *functions;
    let Some(logger) = f.logger else {
        return std::ptr::null_mut();
    };
    let env = f.componentEnvironment;
    let refuse = |msg: String| {
        log_without_instance(logger, env, instance_name, &format!("fmi2Instantiate: {msg}"));
        std::ptr::null_mut()
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        if instance_name.is_null() || *instance_name == 0 {
            return Err("instanceName is NULL or empty".to_string());
        }
        let md = M::description();
        let expected = guid_of(md);
        if fmu_guid.is_null() {
            return Err(format!("fmuGUID is NULL, expected {expected}"));
        }
        let given = CStr::from_ptr(fmu_guid).to_string_lossy();
        if given != expected {
            return Err(format!(
                "wrong GUID {given}: this is {} with GUID {expected} (modelDescription.xml and binary differ?)",
                md.model_identifier
            ));
        }
        let core = match (fmi2Type::from_c(fmu_type), model_exchange) {
            (Some(fmi2Type::fmi2CoSimulation), _) => Core::new(),
            (Some(fmi2Type::fmi2ModelExchange), Some(me)) => me(),
            (Some(fmi2Type::fmi2ModelExchange), None) => {
                return Err(format!("{} supports co-simulation only, not model exchange", md.model_identifier))
            }
            (None, _) => return Err(format!("unknown fmuType {fmu_type}")),
        };
        let name = CStr::from_ptr(instance_name);
        let log = Logger::new(logger, env, name, md, logging_on != fmi2False);
        let interface = core.interface();
        let mut inst = Box::new(Instance::<M>::new(log, fnv1a(expected.as_bytes()), core));
        inst.log.call(|| format!("fmi2Instantiate: {} GUID {expected}, {}", md.model_identifier, interface.name()));
        Ok(Box::into_raw(inst) as fmi2Component)
    }));
    match result {
        Ok(Ok(c)) => c,
        Ok(Err(msg)) => refuse(msg),
        Err(p) => refuse(format!("internal error (panic: {})", panic_message(&*p))),
    }
}

/// The GUID of a model's description, computed once per process: it hashes the whole XML,
/// too slow to redo at every fmi2Instantiate. Descriptions are `'static`, so their address
/// identifies them.
fn guid_of(md: &'static model_description::ModelDescription) -> &'static str {
    use std::sync::Mutex;
    static CACHE: Mutex<Vec<(usize, &'static str)>> = Mutex::new(Vec::new());
    let key = md as *const _ as usize;
    let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, g)) = cache.iter().find(|(k, _)| *k == key) {
        return g;
    }
    let g: &'static str = Box::leak(md.guid().into_boxed_str());
    cache.push((key, g));
    g
}

/// fmi2FreeInstance: frees everything the instance owns.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    crate::guard::free::<M, Instance<M>>(c, "fmi2FreeInstance", state::FREE_INSTANCE)
}

/// `fmi2SetDebugLogging`: switches log categories (all with `n` = 0, else the named ones;
/// an unknown name is refused). See [`crate::logging`].
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    guard::<M>(c, "fmi2SetDebugLogging", state::SET_DEBUG_LOGGING, |inst| {
        let names = c_strings(categories, n, "categories")?;
        inst.log.set_debug_logging(logging_on != fmi2False, &names)?;
        inst.log.call(|| format!("fmi2SetDebugLogging(loggingOn={logging_on}, categories={names:?})"));
        Ok(fmi2Status::fmi2OK)
    })
}

/// `fmi2SetupExperiment`: the start time (nothing depends on the tolerance or the stop time).
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    guard::<M>(c, "fmi2SetupExperiment", state::SETUP_EXPERIMENT, |inst| {
        inst.log.call(|| {
            format!(
                "fmi2SetupExperiment(toleranceDefined={tolerance_defined}, tolerance={tolerance}, \
                 startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time})"
            )
        });
        if !start_time.is_finite() {
            return Err(format!("startTime = {start_time} is not finite"));
        }
        // nothing depends on the stop time (importers often leave it undefined)
        inst.core.start_at(start_time);
        Ok(fmi2Status::fmi2OK)
    })
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2EnterInitializationMode", state::ENTER_INITIALIZATION_MODE, |inst| {
        inst.log.call(|| "fmi2EnterInitializationMode".to_string());
        inst.state = State::InitializationMode;
        inst.core.dirty = true;
        Ok(fmi2Status::fmi2OK)
    })
}

/// `fmi2Terminate`.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2Terminate", state::TERMINATE, |inst| {
        inst.log.call(|| "fmi2Terminate".to_string());
        inst.state = State::Terminated;
        Ok(fmi2Status::fmi2OK)
    })
}

crate::guarded_functions! {
    guard: guard_of, instance: fmi2Component, status: fmi2Status, model: Model;
    /// `fmi2ExitInitializationMode`: [`Model::exit_initialization`] at the start time; then a
    /// Co-Simulation instance steps (StepComplete), a Model Exchange one is in EventMode.
    fn exit_initialization_mode()
        = exit_initialization_mode(), "fmi2ExitInitializationMode", None, state::EXIT_INITIALIZATION_MODE;
    /// `fmi2Reset`: back to Instantiated with the start values and a new [`Model::new`].
    fn reset() = reset_instance(), "fmi2Reset", None, state::RESET;
}

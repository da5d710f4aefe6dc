//! The FMI 2.0 functions, written once, generic over the model. The
//! [`export_fmi2!`](crate::export_fmi2) macro exports each as a thin
//! `extern "C"` wrapper; these functions are the whole behaviour.
//!
//! # Safety
//! Every function here is `unsafe`: its pointer arguments must satisfy the FMI
//! 2.0 standard (NULL where the layer checks for it is handled, anything else
//! must be valid for the documented length).

#![allow(clippy::missing_safety_doc)] // the contract is the module doc

use crate::access::{lookup, may_set};
use crate::ffi::*;
use crate::guard::{guard, guard_of};
use crate::instance::{c_strings, fnv1a, panic_message, slice, slice_mut, Core, Instance, Interface};
use crate::layer::LayerInstance;
use crate::logging::{cstring, log_without_instance, Emit, Logger};
use crate::model::{Model, Severity, StepOutcome, Values};
use crate::state::{self, Mask, State};
use model_description::{BaseType, Type, Variable};
use std::ffi::CStr;
use std::os::raw::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub use crate::instance::COMMUNICATION_POINT_RTOL;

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

/// Checks every value reference of a get for existence and base type.
fn check_vrs<M: Model>(inst: &Instance<M>, vrs: &[fmi2ValueReference], ty: BaseType) -> Result<(), String> {
    for (k, vr) in vrs.iter().enumerate() {
        lookup(inst.core.md, *vr, ty).map_err(|e| format!("vr[{k}]: {e}"))?;
    }
    Ok(())
}

/// Checks every value reference of a set: existence, base type, permission.
fn check_set<M: Model>(inst: &Instance<M>, vrs: &[fmi2ValueReference], ty: BaseType) -> Result<(), String> {
    for (k, vr) in vrs.iter().enumerate() {
        let v = lookup(inst.core.md, *vr, ty).map_err(|e| format!("vr[{k}]: {e}"))?;
        may_set(v, inst.state).map_err(|e| format!("vr[{k}]: {e}"))?;
    }
    Ok(())
}

/// `Ok` if `x` lies in the variable's declared `[min, max]` (FMI 2.0, 2.2.7: a value outside
/// is not allowed), else the refusal quoting the value given.
fn in_range<T: PartialOrd + Copy + std::fmt::Display>(
    k: usize,
    v: &Variable,
    x: T,
    min: Option<T>,
    max: Option<T>,
) -> Result<(), String> {
    let below = min.is_some_and(|m| x < m);
    let above = max.is_some_and(|m| x > m);
    if below || above {
        let end = |e: Option<T>| e.map_or_else(|| "none".to_string(), |e| e.to_string());
        return Err(format!(
            "value[{k}] = {x} for \"{}\" (vr {}) is outside its declared range min = {}, max = {}; value unchanged",
            v.name,
            v.value_reference,
            end(min),
            end(max)
        ));
    }
    Ok(())
}

macro_rules! getter {
    ($name:ident, $fname:literal, $cty:ty, $base:ident, $field:ident, $conv:expr) => {
        #[doc = concat!("`", $fname, "`: the values of `nvr` variables of this base type (in initialization mode")]
        #[doc = "computed first by [`Model::calculate`] if anything was set since)."]
        pub unsafe fn $name<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $cty,
        ) -> fmi2Status {
            guard::<M>(c, $fname, state::GET, |inst| {
                inst.log.call(|| format!("{}(nvr={nvr})", $fname));
                let vrs = slice(vr, nvr, "vr")?;
                let out = slice_mut(value, nvr, "value")?;
                check_vrs(inst, vrs, BaseType::$base)?;
                inst.refresh()?;
                for (o, r) in out.iter_mut().zip(vrs) {
                    *o = $conv(&inst.core.values.$field[*r as usize]);
                }
                Ok(fmi2Status::fmi2OK)
            })
        }
    };
}

getter!(get_real, "fmi2GetReal", fmi2Real, Real, real, |v: &f64| *v);
getter!(get_integer, "fmi2GetInteger", fmi2Integer, Integer, integer, |v: &i32| *v);
getter!(get_boolean, "fmi2GetBoolean", fmi2Boolean, Boolean, boolean, |v: &bool| *v as fmi2Boolean);

/// `fmi2GetString`: the returned pointers stay valid until the next
/// `fmi2GetString` (or `fmi2Reset`/`fmi2FreeInstance`) of this instance.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    guard::<M>(c, "fmi2GetString", state::GET, |inst| {
        inst.log.call(|| format!("fmi2GetString(nvr={nvr})"));
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        check_vrs(inst, vrs, BaseType::String)?;
        inst.refresh()?;
        inst.core.strings = vrs.iter().map(|r| cstring(&inst.core.values.string[*r as usize])).collect();
        for (o, s) in out.iter_mut().zip(&inst.core.strings) {
            *o = s.as_ptr();
        }
        Ok(fmi2Status::fmi2OK)
    })
}

/// A setter: checked whole (value references, base type, permission in the state, then each
/// value by `check`, which gives what is written) before anything is written.
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<M: Model, T: Copy, V>(
    c: fmi2Component,
    fname: &'static str,
    mask: Mask,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    ty: BaseType,
    check: impl Fn(usize, fmi2ValueReference, &Variable, T) -> Result<V, String>,
    write: impl Fn(&mut Values, usize, V),
) -> fmi2Status {
    guard::<M>(c, fname, mask, |inst| {
        inst.log.call(|| format!("{fname}(nvr={nvr})"));
        let vrs = slice(vr, nvr, "vr")?;
        let vals = slice(value, nvr, "value")?;
        check_set(inst, vrs, ty)?;
        let mut checked = Vec::with_capacity(nvr);
        for (k, (r, x)) in vrs.iter().zip(vals).enumerate() {
            checked.push(check(k, *r, &inst.core.md.variables[*r as usize], *x)?);
        }
        for (r, x) in vrs.iter().zip(checked) {
            write(&mut inst.core.values, *r as usize, x);
        }
        inst.core.dirty = true;
        Ok(fmi2Status::fmi2OK)
    })
}

/// Defines the setter of one base type: [`set_values`] with the check of each value (which
/// gives the value written to `Values::$field`).
macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $cty:ty, $mask:expr, $base:ident, $field:ident, $check:expr) => {
        $(#[$doc])*
        pub unsafe fn $name<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $cty,
        ) -> fmi2Status {
            set_values::<M, _, _>(c, $fname, $mask, vr, nvr, value, BaseType::$base, $check, |vals, i, x| {
                vals.$field[i] = x
            })
        }
    };
}

setter!(
    /// `fmi2SetReal`: checked whole (value references, base type, permission, finite values)
    /// before anything is written.
    set_real, "fmi2SetReal", fmi2Real, state::SET_REAL, Real, real, real_value
);
setter!(
    /// `fmi2SetInteger`: checked whole before anything is written (also Enumerations).
    set_integer, "fmi2SetInteger", fmi2Integer, state::SET, Integer, integer, integer_value
);
setter!(
    /// `fmi2SetBoolean`: checked whole before anything is written.
    set_boolean, "fmi2SetBoolean", fmi2Boolean, state::SET, Boolean, boolean, |_, _, _, x| Ok(x != fmi2False)
);
setter!(
    /// `fmi2SetString`: checked whole (non-NULL UTF-8 strings) before anything is written.
    set_string, "fmi2SetString", fmi2String, state::SET, String, string, |k, _, _, p: fmi2String| {
        if p.is_null() {
            return Err(format!("value[{k}] is NULL"));
        }
        match CStr::from_ptr(p).to_str() {
            Ok(s) => Ok(s.to_string()),
            Err(_) => Err(format!("value[{k}] is not valid UTF-8")),
        }
    }
);

/// A Real to set: finite and in the declared range.
fn real_value(k: usize, r: fmi2ValueReference, v: &Variable, x: f64) -> Result<f64, String> {
    if !x.is_finite() {
        return Err(format!("value[{k}] = {x} for \"{}\" (vr {r}) is not finite; value unchanged", v.name));
    }
    if let Type::Real { min, max, .. } = v.ty {
        in_range(k, v, x, min, max)?;
    }
    Ok(x)
}

/// An Integer to set: in the declared range.
fn integer_value(k: usize, _: fmi2ValueReference, v: &Variable, x: i32) -> Result<i32, String> {
    if let Type::Integer { min, max, .. } = v.ty {
        in_range(k, v, x, min, max)?;
    }
    Ok(x)
}

/// `fmi2DoStep`: [`Model::do_step`] from the last communication point (checked) by `h` > 0.
///
/// A discarded step leaves the instance in StepFailed with fmi2LastSuccessfulTime at the last
/// communication point and the reason logged (logStatusDiscard): [`StepOutcome::Discard`] with
/// fmi2Terminated = false (another step may work), [`StepOutcome::Terminate`] with
/// fmi2Terminated = true (the model cannot go on). A step that the model reports done but whose
/// Real outputs are not all finite is the layer's own discard, with the outputs restored: it is
/// a [`StepOutcome::Terminate`] (fmi2Terminated = true), since the layer cannot tell whether a
/// shorter step would avoid it, and a model that can tell returns its own `Discard` first; a
/// master that keeps FMU states may still restore one and retry.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    current: fmi2Real,
    h: fmi2Real,
    no_set_prior: fmi2Boolean,
) -> fmi2Status {
    guard_of::<M>(c, "fmi2DoStep", Some(Interface::CoSimulation), state::DO_STEP, |inst| {
        inst.log.call(|| {
            format!(
                "fmi2DoStep(currentCommunicationPoint={current}, communicationStepSize={h}, \
                 noSetFMUStatePriorToCurrentPoint={no_set_prior})"
            )
        });
        inst.core.check_step(current, h)?;
        let outcome = inst.core.step(current, h, &mut inst.log);
        match outcome {
            StepOutcome::Ok | StepOutcome::Warning => {
                inst.core.advance(current + h);
                Ok(if outcome == StepOutcome::Ok { fmi2Status::fmi2OK } else { fmi2Status::fmi2Warning })
            }
            StepOutcome::Discard(why) => {
                inst.log.discard(&format!("fmi2DoStep: step from t = {current} by h = {h} discarded: {why}"));
                inst.core.last_successful_time = inst.core.time;
                inst.state = State::StepFailed;
                Ok(fmi2Status::fmi2Discard)
            }
            StepOutcome::Terminate(why) => {
                inst.log.discard(&format!(
                    "fmi2DoStep: step from t = {current} by h = {h} discarded and the simulation cannot continue \
                     (fmi2Terminated = true, last successful time {}): {why}",
                    inst.core.time
                ));
                inst.core.last_successful_time = inst.core.time;
                inst.terminated = true;
                inst.state = State::StepFailed;
                Ok(fmi2Status::fmi2Discard)
            }
            StepOutcome::Error(why) => Err(format!("step from t = {current} by h = {h} failed: {why}")),
        }
    })
}

/// `fmi2CancelStep`: always refused (no asynchronous steps).
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // CANCEL_STEP holds only StepInProgress, which is never reached
    // (canRunAsynchronuously = false): the guard always refuses and logs.
    guard_of::<M>(c, "fmi2CancelStep", Some(Interface::CoSimulation), state::CANCEL_STEP, |_| {
        Err("no asynchronous step to cancel (canRunAsynchronuously = false)".to_string())
    })
}

/// A status kind the function cannot answer: fmi2Discard (standard, 4.2.3)
/// with a log line; an unknown kind: fmi2Error.
fn unavailable<M: Model>(inst: &mut Instance<M>, fname: &str, kind: c_int) -> Result<fmi2Status, String> {
    match fmi2StatusKind::from_c(kind) {
        None => Err(format!("unknown fmi2StatusKind {kind}")),
        Some(k) => {
            inst.log.emit(
                Severity::Discard,
                crate::logging::LOG_STATUS_DISCARD,
                &format!("{fname}: status {k:?} is not available (no asynchronous steps, no such status of this type)"),
            );
            Ok(fmi2Status::fmi2Discard)
        }
    }
}

/// The status of `answered` read from the instance, if the function answers one.
type Answer<M, T> = Option<(fmi2StatusKind, fn(&Instance<M>) -> T)>;

impl<M: Model> Instance<M> {
    /// The body of the fmi2Get*Status functions: `*value` the status `kind` if it is the one
    /// the function answers, else [`unavailable`].
    unsafe fn status<T>(
        &mut self,
        fname: &str,
        kind: c_int,
        value: *mut T,
        answer: Answer<M, T>,
    ) -> Result<fmi2Status, String> {
        if value.is_null() {
            return Err("argument value is NULL".to_string());
        }
        match answer {
            Some((k, read)) if fmi2StatusKind::from_c(kind) == Some(k) => {
                *value = read(self);
                Ok(fmi2Status::fmi2OK)
            }
            _ => unavailable(self, fname, kind),
        }
    }
}

const CS: Option<Interface> = Some(Interface::CoSimulation);

crate::guarded_functions! {
    guard: guard_of, instance: fmi2Component, status: fmi2Status, model: Model;
    /// `fmi2GetStatus`: no status of this type is available (fmi2Discard).
    fn get_status(kind: c_int, value: *mut fmi2Status) = status(None), "fmi2GetStatus", CS, state::GET_STATUS;
    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
    fn get_real_status(kind: c_int, value: *mut fmi2Real)
        = status(Some((fmi2StatusKind::fmi2LastSuccessfulTime, |i| i.core.last_successful_time))), "fmi2GetRealStatus", CS, state::GET_STATUS;
    /// `fmi2GetIntegerStatus`: no status of this type is available (fmi2Discard).
    fn get_integer_status(kind: c_int, value: *mut fmi2Integer) = status(None), "fmi2GetIntegerStatus", CS, state::GET_STATUS;
    /// `fmi2GetBooleanStatus`: `fmi2Terminated`: true after a step the model ended with
    /// [`StepOutcome::Terminate`] (or the layer's non-finite-output discard), until fmi2Reset (or
    /// fmi2SetFMUstate to a state taken before).
    fn get_boolean_status(kind: c_int, value: *mut fmi2Boolean)
        = status(Some((fmi2StatusKind::fmi2Terminated, |i| i.terminated as fmi2Boolean))), "fmi2GetBooleanStatus", CS, state::GET_STATUS;
    /// `fmi2GetStringStatus`: no status of this type is available (fmi2Discard).
    fn get_string_status(kind: c_int, value: *mut fmi2String) = status(None), "fmi2GetStringStatus", CS, state::GET_STATUS;
}

/// A function behind a capability flag that is false: state-checked, then fmi2Error with the
/// reason.
unsafe fn unsupported<M: Model>(
    c: fmi2Component,
    fname: &'static str,
    interface: Option<Interface>,
    mask: Mask,
    why: &str,
) -> fmi2Status {
    guard_of::<M>(c, fname, interface, mask, |_| Err(format!("not supported ({why})")))
}

/// `fmi2GetDirectionalDerivative`: refused (`providesDirectionalDerivative` = false).
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    let why = "providesDirectionalDerivative = false";
    unsupported::<M>(c, "fmi2GetDirectionalDerivative", None, state::GET_DIRECTIONAL_DERIVATIVE, why)
}

/// `fmi2SetRealInputDerivatives`: refused (`canInterpolateInputs` = false).
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    let why = "canInterpolateInputs = false";
    unsupported::<M>(c, "fmi2SetRealInputDerivatives", CS, state::SET_REAL_INPUT_DERIVATIVES, why)
}

/// `fmi2GetRealOutputDerivatives`: refused (`maxOutputDerivativeOrder` = 0).
pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    let why = "maxOutputDerivativeOrder = 0";
    unsupported::<M>(c, "fmi2GetRealOutputDerivatives", CS, state::GET_REAL_OUTPUT_DERIVATIVES, why)
}

//! The FMI 3.0 functions, written once, generic over the model. The
//! [`export_fmi3!`](crate::export_fmi3) macro exports each as a thin `extern "C"` wrapper;
//! these functions are the whole behaviour.
//!
//! # Safety
//! Every function here is `unsafe`: its pointer arguments must satisfy the FMI 3.0 standard
//! (NULL where the layer checks for it is handled, anything else must be valid for the
//! documented length).
#![allow(clippy::missing_safety_doc, clippy::too_many_arguments)] // the contract is the module doc

use crate::ffi::*;
use crate::instance::{guard, guard_of, Instance};
use crate::layout::{type_name, Layout};
use crate::logging::{log_without_instance, Logger};
use crate::state::{self, MachineState, Mask, State};
use fmi2::access::may_set_named;
use fmi2::instance::{c_strings, non_null, panic_message, slice, slice_mut, Core, Interface};
use fmi2::layer::LayerInstance;
use fmi2::logging::cstring;
use fmi2::logging::Emit;
use fmi2::{Model, Severity, StepOutcome, Values, LOG_EVENTS};
use model_description::Fmi3Type;
use model_description::{Type, Variable};
use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A communication point is "the last one" if it differs from it by at most this times
/// (1 + |t|) (as in the fmi2 layer).
pub const COMMUNICATION_POINT_RTOL: f64 = fmi2::api::COMMUNICATION_POINT_RTOL;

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

/// The element ranges of `vrs`, checked to be FMI 3.0 value references of the accessor's type,
/// and the number of values they cover.
fn resolve<M: Model>(
    inst: &Instance<M>,
    vrs: &[fmi3ValueReference],
    accepts: fn(&Fmi3Type) -> bool,
    accessor: &str,
) -> Result<(Vec<std::ops::Range<usize>>, usize), String> {
    let mut ranges = Vec::with_capacity(vrs.len());
    let mut total = 0;
    for (k, vr) in vrs.iter().enumerate() {
        let v = inst.layout.variable(*vr).map_err(|e| format!("valueReferences[{k}]: {e}"))?;
        if !accepts(&v.ty) {
            return Err(format!(
                "valueReferences[{k}] = {vr} is \"{}\" of type {}, not accessed with {accessor}",
                v.name,
                type_name(&v.ty)
            ));
        }
        total += v.elements.len();
        ranges.push(v.elements.clone());
    }
    Ok((ranges, total))
}

fn check_count(n_values: usize, nvr: usize, total: usize) -> Result<(), String> {
    if n_values != total {
        return Err(format!("nValues = {n_values}, but the {nvr} value reference(s) cover {total} value(s)"));
    }
    Ok(())
}

/// The indices in `Values` of the elements the `nvr` value references at `vr` cover, checked
/// to be of the accessor's type and to number `nValues`.
///
/// # Safety
/// `vr` NULL or `nvr` readable value references.
unsafe fn elements<M: Model>(
    inst: &Instance<M>,
    fname: &str,
    (vr, nvr): (*const fmi3ValueReference, usize),
    n_values: usize,
    accepts: fn(&Fmi3Type) -> bool,
) -> Result<Vec<usize>, String> {
    let vrs = slice(vr, nvr, "valueReferences")?;
    let (ranges, total) = resolve(inst, vrs, accepts, fname)?;
    check_count(n_values, nvr, total)?;
    Ok(ranges.into_iter().flatten().collect())
}

/// A getter: resolve, check nValues, refresh in initialization mode, copy element by element.
unsafe fn get_values<M: Model, T>(
    c: fmi3Instance,
    fname: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    accepts: fn(&Fmi3Type) -> bool,
    read: impl Fn(&mut Instance<M>, &[usize], &mut [T]),
) -> fmi3Status {
    guard::<M>(c, fname, state::GET, |inst| {
        inst.log.call(|| format!("{fname}(nValueReferences={nvr}, nValues={n_values})"));
        let idx = elements(inst, fname, (vr, nvr), n_values, accepts)?;
        let out = slice_mut(values, n_values, "values")
            .map_err(|_| format!("argument values is NULL but nValues = {n_values}"))?;
        inst.refresh()?;
        read(inst, &idx, out);
        Ok(fmi3Status::fmi3OK)
    })
}

/// A setter: resolve, check nValues, check every element (permission in the state, then
/// `check`), then write all: nothing is written if anything is refused.
unsafe fn set_values<M: Model, T: Copy>(
    c: fmi3Instance,
    fname: &'static str,
    mask: Mask,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    accepts: fn(&Fmi3Type) -> bool,
    check: impl Fn(&Instance<M>, usize, &Variable, T) -> Result<(), String>,
    write: impl Fn(&mut Values, usize, T),
) -> fmi3Status {
    guard::<M>(c, fname, mask, |inst| {
        inst.log.call(|| format!("{fname}(nValueReferences={nvr}, nValues={n_values})"));
        let idx = elements(inst, fname, (vr, nvr), n_values, accepts)?;
        let vals = slice(values, n_values, "values")
            .map_err(|_| format!("argument values is NULL but nValues = {n_values}"))?;
        let (s2, name) = (inst.state.fmi2_equivalent(), inst.state.name());
        for (j, (i, x)) in idx.iter().zip(vals).enumerate() {
            let v = &inst.core.md.variables[*i];
            may_set_named(v, s2, name).map_err(|e| format!("values[{j}]: {e}"))?;
            check(inst, j, v, *x)?;
        }
        for (i, x) in idx.iter().zip(vals) {
            write(&mut inst.core.values, *i, *x);
        }
        inst.core.dirty = true;
        Ok(fmi3Status::fmi3OK)
    })
}

/// `Ok` if `x` lies in `[min, max]` (a value outside is not allowed), else the refusal
/// quoting the value given.
fn in_range<T: PartialOrd + Copy + std::fmt::Display>(
    j: usize,
    v: &Variable,
    x: T,
    min: Option<T>,
    max: Option<T>,
) -> Result<(), String> {
    if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
        let end = |e: Option<T>| e.map_or_else(|| "none".to_string(), |e| e.to_string());
        return Err(format!(
            "values[{j}] = {x} for \"{}\" is outside its declared range min = {}, max = {}; value unchanged",
            v.name,
            end(min),
            end(max)
        ));
    }
    Ok(())
}

fn is_float64(t: &Fmi3Type) -> bool {
    matches!(t, Fmi3Type::Float64)
}
fn is_int32(t: &Fmi3Type) -> bool {
    matches!(t, Fmi3Type::Int32)
}
fn is_enumeration(t: &Fmi3Type) -> bool {
    matches!(t, Fmi3Type::Enumeration)
}
fn is_boolean(t: &Fmi3Type) -> bool {
    matches!(t, Fmi3Type::Boolean)
}
fn is_string(t: &Fmi3Type) -> bool {
    matches!(t, Fmi3Type::String)
}

/// Defines a getter of one FMI 3.0 type: [`get_values`] over the variables `accepts` takes,
/// each element read from `Values::$field` and converted losslessly (`From`).
macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $cty:ty, $accepts:ident, $field:ident) => {
        $(#[$doc])*
        pub unsafe fn $name<M: Model>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: *mut $cty,
            n: usize,
        ) -> fmi3Status {
            get_values::<M, _>(c, $fname, vr, nvr, values, n, $accepts, |inst, idx, out| {
                for (o, i) in out.iter_mut().zip(idx) {
                    *o = <$cty>::from(inst.core.values.$field[*i]);
                }
            })
        }
    };
}

getter!(
    /// `fmi3GetFloat64` (in initialization mode computed first by [`Model::calculate`] if
    /// anything was set since).
    get_float64, "fmi3GetFloat64", fmi3Float64, is_float64, real
);
getter!(
    /// `fmi3GetInt32`.
    get_int32, "fmi3GetInt32", fmi3Int32, is_int32, integer
);
getter!(
    /// `fmi3GetInt64`: the Enumeration variables (FMI 3.0 accesses them as Int64).
    get_int64, "fmi3GetInt64", fmi3Int64, is_enumeration, integer
);
getter!(
    /// `fmi3GetBoolean`.
    get_boolean, "fmi3GetBoolean", fmi3Boolean, is_boolean, boolean
);

/// `fmi3GetString`: the returned pointers stay valid until the next `fmi3GetString` (or
/// `fmi3Reset`/`fmi3FreeInstance`) of this instance.
pub unsafe fn get_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    n: usize,
) -> fmi3Status {
    get_values::<M, _>(c, "fmi3GetString", vr, nvr, values, n, is_string, |inst, idx, out| {
        inst.core.strings = idx.iter().map(|i| cstring(&inst.core.values.string[*i])).collect();
        for (o, s) in out.iter_mut().zip(&inst.core.strings) {
            *o = s.as_ptr();
        }
    })
}

/// Defines the setter of one FMI 3.0 type: [`set_values`] over the variables `accepts` takes,
/// each element checked by `check`, then written by `write`.
macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $cty:ty, $mask:expr, $accepts:ident, $check:expr, $write:expr) => {
        $(#[$doc])*
        pub unsafe fn $name<M: Model>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: *const $cty,
            n: usize,
        ) -> fmi3Status {
            set_values::<M, _>(c, $fname, $mask, vr, nvr, values, n, $accepts, $check, $write)
        }
    };
}

setter!(
    /// `fmi3SetFloat64`: checked whole (value references, type, nValues, permission, finite
    /// values, declared ranges) before anything is written.
    set_float64, "fmi3SetFloat64", fmi3Float64, state::SET_FLOAT64, is_float64,
    |_, j, v, x| {
        if !x.is_finite() {
            return Err(format!("values[{j}] = {x} for \"{}\" is not finite; value unchanged", v.name));
        }
        match v.ty {
            Type::Real { min, max, .. } => in_range(j, v, x, min, max),
            _ => Ok(()),
        }
    },
    |vals, i, x| vals.real[i] = x
);
setter!(
    /// `fmi3SetInt32`: checked whole (declared ranges included) before anything is written.
    set_int32, "fmi3SetInt32", fmi3Int32, state::SET, is_int32,
    |_, j, v, x| match v.ty {
        Type::Integer { min, max, .. } => in_range(j, v, x, min, max),
        _ => Ok(()),
    },
    |vals, i, x| vals.integer[i] = x
);
setter!(
    /// `fmi3SetInt64`: Enumerations; a value must be one of the type's items.
    set_int64, "fmi3SetInt64", fmi3Int64, state::SET, is_enumeration, enumeration_item,
    |vals, i, x| vals.integer[i] = x as i32
);
setter!(
    /// `fmi3SetBoolean`: checked whole before anything is written (any non-zero byte is true).
    set_boolean, "fmi3SetBoolean", fmi3BooleanByte, state::SET, is_boolean, |_, _, _, _| Ok(()),
    |vals, i, x| vals.boolean[i] = x != 0
);
setter!(
    /// `fmi3SetString`: checked whole (non-NULL UTF-8 strings) before anything is written: the
    /// texts are checked per element, then copied in the write.
    set_string, "fmi3SetString", fmi3String, state::SET, is_string,
    |_, j, v, p| match text(p) {
        Some(_) => Ok(()),
        None if p.is_null() => Err(format!("values[{j}] for \"{}\" is NULL", v.name)),
        None => Err(format!("values[{j}] for \"{}\" is not valid UTF-8", v.name)),
    },
    |vals, i, p| vals.string[i] = text(p).unwrap_or_default().to_string()
);

/// The UTF-8 text of a C string, `None` for NULL or invalid UTF-8.
///
/// # Safety
/// `p` NULL or a NUL-terminated string.
unsafe fn text<'a>(p: fmi3String) -> Option<&'a str> {
    (!p.is_null()).then(|| CStr::from_ptr(p).to_str().ok()).flatten()
}

/// An Enumeration value to set: one of the items of the variable's type (a choice's, an
/// Integer in FMI 2.0, or the declared Enumeration type's).
fn enumeration_item<M: Model>(inst: &Instance<M>, j: usize, v: &Variable, x: i64) -> Result<(), String> {
    let i = v.value_reference;
    let (type_name, items): (String, Vec<(String, i32)>) =
        match (&v.ty, inst.core.md.choices.iter().find(|c| c.value_reference == i)) {
            (_, Some(c)) => (format!("{}Type", v.name), c.items.iter().map(|(n, val, _)| (n.clone(), *val)).collect()),
            (Type::Enumeration { declared_type, .. }, None) => (
                declared_type.to_string(),
                inst.core
                    .md
                    .enum_types
                    .iter()
                    .find(|e| e.name == *declared_type)
                    .map(|e| e.items.iter().map(|(n, val, _)| (n.to_string(), *val)).collect())
                    .unwrap_or_default(),
            ),
            _ => return Ok(()),
        };
    if items.iter().any(|(_, val)| *val as i64 == x) {
        return Ok(());
    }
    let known: Vec<String> = items.iter().map(|(n, val)| format!("{val} = {n}")).collect();
    Err(format!(
        "values[{j}] = {x} for \"{}\" is not an item of {type_name} ({}); value unchanged",
        v.name,
        known.join(", ")
    ))
}

/// The accessors of types no variable of the FMU has (Float32, Int8 .. UInt64, Binary,
/// Clock), and Int64 on a non-Enumeration: state-checked; no value references is fmi3OK, any
/// value reference is refused naming its variable's type.
pub unsafe fn no_such_type<M: Model>(
    c: fmi3Instance,
    fname: &'static str,
    mask: Mask,
    vr: *const fmi3ValueReference,
    nvr: usize,
    accessed: &'static str,
) -> fmi3Status {
    guard::<M>(c, fname, mask, |inst| {
        inst.log.call(|| format!("{fname}(nValueReferences={nvr})"));
        let vrs = slice(vr, nvr, "valueReferences")?;
        if let Some((k, vr)) = vrs.iter().enumerate().next() {
            let v = inst.layout.variable(*vr).map_err(|e| format!("valueReferences[{k}]: {e}"))?;
            return Err(format!(
                "valueReferences[{k}] = {vr} is \"{}\" of type {}; the FMU has no {accessed} variables",
                v.name,
                type_name(&v.ty)
            ));
        }
        Ok(fmi3Status::fmi3OK)
    })
}

/// A function the FMU does not support: state-checked, then fmi3Error with the reason.
pub unsafe fn unsupported<M: Model>(c: fmi3Instance, fname: &'static str, mask: Mask, why: &'static str) -> fmi3Status {
    guard::<M>(c, fname, mask, |_| Err(format!("not supported ({why})")))
}

/// `fmi3DoStep`: [`Model::do_step`] from the last communication point (checked) by `h` > 0.
///
/// - done: fmi3OK (fmi3Warning if the model warned), `lastSuccessfulTime` = t + h;
/// - [`StepOutcome::Discard`] (another, e.g. shorter, step would go on): fmi3Discard, the
///   reason logged (logStatusDiscard), the instance as before the call (StepMode at t): a
///   master may retry from t;
/// - [`StepOutcome::Terminate`] (the model cannot go on), or a Real output that came out
///   non-finite (outputs restored): the step cannot be completed and the FMU stays at t. What
///   the standard's fmi3DoStep asks then depends on `earlyReturnAllowed` of the instantiation:
///   - true: an early return, fmi3OK with `earlyReturn = true`, `terminateSimulation = true`,
///     `lastSuccessfulTime` = t, the reason logged with status fmi3OK (category logEvents). A
///     further fmi3DoStep is refused (fmi3Error); values stay readable; fmi3Terminate,
///     fmi3Reset and the FMU-state functions stay allowed;
///   - false: `earlyReturn = true` is not allowed, and a step not completed is fmi3Discard
///     ("the FMU is in the same state as before the call"): fmi3Discard, the reason logged
///     with status fmi3Discard (logStatusDiscard), the instance as before the call (the output
///     arguments, undefined by the standard, say `terminateSimulation = true`,
///     `earlyReturn = false`, `lastSuccessfulTime` = t). A master treats it as the end of the
///     run (fmusim does; fmpy raises).
///
/// `eventHandlingNeeded` is always false (no Event Mode).
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    current: fmi3Float64,
    h: fmi3Float64,
    no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    guard_of::<M>(c, "fmi3DoStep", Some(Interface::CoSimulation), state::DO_STEP, |inst| {
        inst.log.call(|| {
            format!(
                "fmi3DoStep(currentCommunicationPoint={current}, communicationStepSize={h}, \
                 noSetFMUStatePriorToCurrentPoint={no_set_prior})"
            )
        });
        non_null(&[
            (event_handling_needed.is_null(), "eventHandlingNeeded"),
            (terminate_simulation.is_null(), "terminateSimulation"),
            (early_return.is_null(), "earlyReturn"),
            (last_successful_time.is_null(), "lastSuccessfulTime"),
        ])?;
        *event_handling_needed = false;
        *terminate_simulation = inst.terminate_simulation;
        *early_return = false;
        *last_successful_time = inst.core.time;
        if inst.terminate_simulation {
            return Err(format!(
                "an earlier fmi3DoStep returned terminateSimulation = true at t = {}: the simulation cannot \
                 continue (its logEvents message says why; fmi3Reset, or fmi3SetFMUState to an earlier state)",
                inst.core.time
            ));
        }
        inst.core.check_step(current, h)?;
        if let Some(stop) = inst.stop_time {
            if current + h > stop + 1e-9 * (1.0 + stop.abs()) {
                return Err(format!(
                    "a step from t = {current} by h = {h} goes past stopTime = {stop} of fmi3EnterInitializationMode"
                ));
            }
        }
        let outcome = inst.core.step(current, h, &mut inst.log);
        match outcome {
            StepOutcome::Ok | StepOutcome::Warning => {
                inst.core.advance(current + h);
                *last_successful_time = inst.core.time;
                Ok(if outcome == StepOutcome::Ok { fmi3Status::fmi3OK } else { fmi3Status::fmi3Warning })
            }
            StepOutcome::Discard(why) => {
                inst.log.discard(&format!(
                    "fmi3DoStep: step from t = {current} by h = {h} discarded: {why} (the FMU is at t = {} as \
                     before the call: retry, e.g. with a shorter step)",
                    inst.core.time
                ));
                Ok(fmi3Status::fmi3Discard)
            }
            StepOutcome::Terminate(why) => {
                // the step cannot be completed and no step can go on from t (FMI 3.0, fmi3DoStep:
                // earlyReturn only where earlyReturnAllowed, else fmi3Discard with the FMU as
                // before the call); logged with the status returned
                *terminate_simulation = true;
                let t = inst.core.time;
                if inst.early_return_allowed {
                    inst.log.emit(
                        Severity::Ok,
                        LOG_EVENTS,
                        &format!(
                            "fmi3DoStep: step from t = {current} by h = {h} returned early at t = {t} and the simulation \
                             cannot continue (terminateSimulation = true, earlyReturn = true, lastSuccessfulTime = {t}): {why}"
                        ),
                    );
                    inst.terminate_simulation = true;
                    *early_return = true;
                    Ok(fmi3Status::fmi3OK)
                } else {
                    inst.log.discard(&format!(
                        "fmi3DoStep: step from t = {current} by h = {h} discarded and the simulation cannot continue \
                         past t = {t}, where the FMU stays as before the call (it cannot return early: \
                         earlyReturnAllowed = false): {why}"
                    ));
                    Ok(fmi3Status::fmi3Discard)
                }
            }
            StepOutcome::Error(why) => Err(format!("step from t = {current} by h = {h} failed: {why}")),
        }
    })
}

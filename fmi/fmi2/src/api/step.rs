//! `fmi2DoStep`, `fmi2CancelStep`, the status queries and the functions behind false capability flags.

use crate::ffi::*;
use crate::guard::guard_of;
use crate::instance::{Instance, Interface};
use crate::logging::Emit;
use crate::model::{Model, Severity, StepOutcome};
use crate::state::{self, Mask, State};
use std::os::raw::c_int;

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

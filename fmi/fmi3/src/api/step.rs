//! `fmi3DoStep` and the functions the FMU does not support.

use crate::ffi::*;
use crate::instance::{guard, guard_of};
use crate::state::{self, Mask};
use fmi2::instance::{non_null, Interface};
use fmi2::logging::Emit;
use fmi2::{Model, Severity, StepOutcome, LOG_EVENTS};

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

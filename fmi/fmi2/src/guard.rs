//! The entry guard of both versions: every exported function runs through [`guarded`]
//! (null/foreign instance check, interface and state mask, panic containment, a failed call
//! moving the instance to the version's error state), and FreeInstance through [`free`]. An
//! instance of either version is a [`Guarded`]; each version's typed `guard` and `guard_of`
//! come from [`version_guards!`](crate::version_guards).

use crate::ffi::{fmi2Component, fmi2Status};
use crate::instance::{by_magic, panic_message, states_of, Instance, Interface, INSTANCE_MAGIC};
use crate::layer::{LayerInstance, Status};
use crate::logging::Emit;
use crate::model::Model;
use crate::state::{MachineState, Mask, ModeState, State};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// An instance of either version as the entry guard ([`guarded`]) sees it: its magic, its
/// state, what a failed call does to it and the version's messages.
pub trait Guarded<M: Model>: LayerInstance<M> + Sized {
    /// The first word of a live instance (the struct is `#[repr(C)]` with it first).
    const MAGIC: u64;
    /// The end of the log line of a panic: "the instance is now in state ...".
    const AFTER_PANIC: &'static str;
    /// The current state.
    fn state(&mut self) -> Self::State {
        *self.parts().2
    }
    /// The state a failed call moves the instance to (FMI 2.0: Error; FMI 3.0: Terminated).
    const ERROR_STATE: Self::State;
    /// What else a failed call records (nothing unless the version says so).
    fn on_fail(&mut self) {}
    /// Moves to [`Guarded::ERROR_STATE`] after an error (Fatal stays Fatal).
    fn fail(&mut self) {
        let state = self.parts().2;
        if *state != ModeState::FATAL {
            *state = Self::ERROR_STATE;
            self.on_fail();
        }
    }
    /// The log line of `fname` called in a state outside `mask`.
    fn not_allowed(&self, fname: &str, mask: Mask<Self::State>) -> String;
    /// Clears the magic before the instance is dropped (a stale pointer used afterwards then
    /// fails the check while the memory is not reused).
    fn retire(&mut self);
}

/// FreeInstance of either version: frees everything the instance behind `c` owns; NULL or a
/// foreign pointer is ignored, a state outside `mask` refused with a log line.
///
/// # Safety
/// As [`guarded`]; `c` is dangling afterwards.
pub unsafe fn free<M: Model, I: Guarded<M>>(c: *mut std::os::raw::c_void, fname: &str, mask: Mask<I::State>) {
    let Some(inst) = by_magic::<I>(c, I::MAGIC) else { return };
    let state = inst.state();
    if !mask.contains(state) {
        inst.log().error(&format!("{fname}: not allowed in state {}", state.name()));
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        inst.log().call(|| fname.to_string());
        inst.retire();
        drop(Box::from_raw(c as *mut I));
    }));
}

/// Runs `body` for the function `fname` on the instance behind `c`, for both versions.
///
/// NULL or foreign `c` -> the Error status without a log (there is nobody to log to); a
/// function of the other interface (`interface` given and not the instance's) or a state
/// outside `mask` -> logged, [`Guarded::fail`], Error; `Err(msg)` from `body` -> log
/// "fname: msg", fail, Error; a panic in `body` -> logged, fail, Error (a panic stays inside
/// its instance, which Reset or SetFMUState recovers, so it is an instance error, not Fatal).
///
/// # Safety
/// `c` must be NULL or a pointer to a live instance of some layer (its first word a magic),
/// one of type `I` if that word is [`Guarded::MAGIC`].
pub unsafe fn guarded<M: Model, I: Guarded<M>>(
    c: *mut std::os::raw::c_void,
    fname: &'static str,
    interface: Option<Interface>,
    mask: Mask<I::State>,
    body: impl FnOnce(&mut I) -> Result<I::Status, String>,
) -> I::Status {
    let Some(inst) = by_magic::<I>(c, I::MAGIC) else {
        return Status::ERROR;
    };
    let own = inst.core().interface();
    let refusal = match interface.filter(|i| *i != own) {
        Some(i) => Some(format!(
            "{fname}: a {} function, but this instance was instantiated for {}; illegal call sequence",
            i.name(),
            own.name()
        )),
        None => (!mask.contains(inst.state())).then(|| inst.not_allowed(fname, mask)),
    };
    if let Some(msg) = refusal {
        inst.log().error(&msg);
        inst.fail();
        return Status::ERROR;
    }
    let result = catch_unwind(AssertUnwindSafe(|| body(&mut *inst)));
    // re-borrow: the closure's borrow ended with the unwind
    let inst = &mut *(c as *mut I);
    let msg = match result {
        Ok(Ok(status)) => return status,
        Ok(Err(msg)) => format!("{fname}: {msg}"),
        Err(payload) => format!(
            "{fname}: internal error (panic: {}); the instance is now in state {}",
            panic_message(&*payload),
            I::AFTER_PANIC
        ),
    };
    let _ = catch_unwind(AssertUnwindSafe(|| inst.log().error(&msg)));
    inst.fail();
    Status::ERROR
}

impl<M: Model> Guarded<M> for Instance<M> {
    const MAGIC: u64 = INSTANCE_MAGIC;
    const AFTER_PANIC: &'static str = "Error, fmi2Reset or fmi2SetFMUstate recovers it";
    const ERROR_STATE: State = State::Error;

    fn retire(&mut self) {
        self.magic = 0;
    }

    /// The states allowed of this instance's interface only; in StepFailed also whether
    /// fmi2Terminated is set.
    fn not_allowed(&self, fname: &str, mask: Mask) -> String {
        let states = states_of(self.core.interface());
        let mut msg = format!(
            "{fname}: not allowed in state {} (allowed in: {}); illegal call sequence",
            self.state.name(),
            mask.intersect(states).names()
        );
        if self.state == State::StepFailed {
            // what a master that went on after the discard needs to know
            msg.push_str(if self.terminated {
                "; the last fmi2DoStep was discarded with fmi2Terminated = true: the simulation cannot \
                 continue (its logStatusDiscard message says why)"
            } else {
                "; the last fmi2DoStep was discarded (fmi2Terminated = false: restore an FMU state or \
                 reset, and retry, e.g. with a shorter step)"
            });
        }
        msg
    }
}

crate::version_guards!(Instance, fmi2Component, fmi2Status, Mask);

/// Defines a version's `guard` (for a function of both interfaces) and `guard_of` (of the
/// interface given, if any): [`guarded`] for the version's instance type `$inst`, its C handle,
/// status and mask. Used by this module and by `fmi3::instance`.
#[macro_export]
macro_rules! version_guards {
    ($inst:ident, $c:ty, $st:ty, $mask:ty) => {
        /// `fmi2::guard::guarded` for a function of both interfaces.
        ///
        /// # Safety
        /// `c` NULL, or a pointer this layer instantiated for `M` and has not freed.
        pub(crate) unsafe fn guard<M: $crate::Model>(
            c: $c,
            fname: &'static str,
            mask: $mask,
            body: impl FnOnce(&mut $inst<M>) -> Result<$st, String>,
        ) -> $st {
            $crate::guard::guarded(c, fname, None, mask, body)
        }

        /// As [`guard`], for a function of one interface only (`Some(interface)`): called on an
        /// instance of the other interface it is refused (logged, the instance failed) whatever
        /// its state.
        ///
        /// # Safety
        /// `c` NULL, or a pointer this layer instantiated for `M` and has not freed.
        pub(crate) unsafe fn guard_of<M: $crate::Model>(
            c: $c,
            fname: &'static str,
            interface: Option<$crate::instance::Interface>,
            mask: $mask,
            body: impl FnOnce(&mut $inst<M>) -> Result<$st, String>,
        ) -> $st {
            $crate::guard::guarded(c, fname, interface, mask, body)
        }
    };
}

//! One FMU instance (everything per instance, no globals) and the guard every entry point runs
//! through: null/foreign instance check, state mask, panic containment, error -> Terminated.

use crate::ffi::{fmi3Instance, fmi3Status};
use crate::layout::Layout;
use crate::logging::Logger;
use crate::state::{MachineState, Mask, State};
use fmi2::guard::Guarded;
use fmi2::instance::{by_magic, Core, Interface};
use fmi2::layer::{ArgNames, LayerInstance, Status};
use fmi2::logging::Emit;
use fmi2::{Log, Model};

/// First word of every live instance ("fmi3INST"): a cheap guard against a pointer that is not
/// one of our instances (e.g. an fmi3FMUState, or an fmi2 instance).
pub(crate) const INSTANCE_MAGIC: u64 = u64::from_le_bytes(*b"fmi3INST");

/// What an `fmi3Instance` points to.
#[repr(C)]
pub struct Instance<M: Model> {
    magic: u64,
    pub(crate) layout: &'static Layout,
    pub(crate) log: Logger,
    pub(crate) state: State,
    /// Values, model, times, strings: the part shared with the fmi2 layer ([`fmi2::instance::Core`]).
    pub(crate) core: Core<M>,
    /// `stopTime` of fmi3EnterInitializationMode, if defined: no step may go past it.
    pub(crate) stop_time: Option<f64>,
    /// A step ended with [`fmi2::StepOutcome::Terminate`]: `terminateSimulation` was returned
    /// true and no step goes on. Cleared by fmi3Reset; saved with the FMU state.
    pub(crate) terminate_simulation: bool,
    /// Terminated was entered by an fmi3Error (the values are for debugging only).
    pub(crate) failed: bool,
    /// `earlyReturnAllowed` of the instantiation.
    pub(crate) early_return_allowed: bool,
}

impl<M: Model> Instance<M> {
    pub(crate) fn new(log: Logger, layout: &'static Layout, early_return_allowed: bool, core: Core<M>) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            layout,
            log,
            state: State::Instantiated,
            core,
            stop_time: None,
            terminate_simulation: false,
            failed: false,
            early_return_allowed,
        }
    }
}

impl Status for fmi3Status {
    const OK: fmi3Status = fmi3Status::fmi3OK;
    const DISCARD: fmi3Status = fmi3Status::fmi3Discard;
    const ERROR: fmi3Status = fmi3Status::fmi3Error;
}

/// The FMI 3.0 instance as the bodies written for both versions ([`fmi2::layer`]) see it.
impl<M: Model> LayerInstance<M> for Instance<M> {
    type Status = fmi3Status;
    type State = State;
    const NAMES: ArgNames = ArgNames {
        n_states: "nContinuousStates",
        n_indicators: "nEventIndicators",
        states: "continuousStates",
        nominals: "nominals",
    };
    fn parts(&mut self) -> (&mut Core<M>, &mut (impl Emit + Log), &mut State) {
        (&mut self.core, &mut self.log, &mut self.state)
    }
    /// fmi3Reset: no stop time, the flags cleared.
    fn reset(&mut self) {
        self.core.reset();
        self.state = State::Instantiated;
        self.stop_time = None;
        self.terminate_simulation = false;
        self.failed = false;
    }
}

/// The instance behind `c`, or `None` for NULL or a foreign pointer.
///
/// # Safety
/// `c` must be NULL or a pointer returned by our fmi3InstantiateCoSimulation for `M` and not
/// yet freed.
pub(crate) unsafe fn instance<'a, M: Model>(c: fmi3Instance) -> Option<&'a mut Instance<M>> {
    by_magic(c, INSTANCE_MAGIC)
}

impl<M: Model> Guarded<M> for Instance<M> {
    const MAGIC: u64 = INSTANCE_MAGIC;
    const AFTER_PANIC: &'static str = "Terminated, fmi3Reset or fmi3SetFMUState recovers it";

    /// To Terminated after an fmi3Error (FMI 3.0, 2.3.1).
    const ERROR_STATE: State = State::Terminated;

    /// Terminated was entered by an error.
    fn on_fail(&mut self) {
        self.failed = true;
    }

    fn retire(&mut self) {
        self.magic = 0;
    }

    fn not_allowed(&self, fname: &str, mask: Mask) -> String {
        let mut msg = if mask == crate::state::OTHER_INTERFACE {
            format!(
                "{fname}: not a Co-Simulation function (Model Exchange / Scheduled Execution only; \
                 this FMU is Co-Simulation only); illegal call sequence"
            )
        } else {
            let states = crate::state::states_of(self.core.interface());
            format!(
                "{fname}: not allowed in state {} (allowed in: {}); illegal call sequence",
                self.state.name(),
                mask.intersect(states).names()
            )
        };
        if self.state == State::Terminated && self.failed {
            msg.push_str("; Terminated was entered by an earlier fmi3Error (fmi3Reset or fmi3SetFMUState recovers)");
        }
        msg
    }
}

// `guard` and `guard_of`: a refused call or an error moves the instance to Terminated (the
// other instances are unaffected; fmi3Reset or fmi3SetFMUState recovers it).
fmi2::version_guards!(Instance, fmi3Instance, fmi3Status, Mask);

/// The interface the instance behind `c` was instantiated for, `None` for NULL or a foreign
/// pointer.
///
/// # Safety
/// As [`instance`].
pub(crate) unsafe fn interface_of<M: Model>(c: fmi3Instance) -> Option<Interface> {
    instance::<M>(c).map(|i| i.core.interface())
}

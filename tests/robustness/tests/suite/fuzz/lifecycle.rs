//! The state transitions a sequence draws, its call mix and its recovery.

use super::*;
use fmi2::state::{self as sm, State};
use model_description::{BaseType, Causality};
use std::os::raw::c_int;

impl Seq {
    pub(super) fn lifecycle(&mut self) -> R {
        let Call { state, before, c, api } = self.start();
        match self.g.below(5) {
            0 => {
                let t0 = *self.g.pick(&STARTS);
                let st = unsafe {
                    (api.setup_experiment)(c, self.g.below(2) as c_int, 1e-6, t0, self.g.below(2) as c_int, t0 + 1.0)
                };
                let legal = sm::SETUP_EXPERIMENT.contains(state) && t0.is_finite();
                self.setup_experiment_checked(&format!("SetupExperiment({t0:e}) in {state:?}"), st, legal, t0, before)?;
            }
            1 => {
                let st = unsafe { (api.enter_initialization_mode)(c) };
                let exp = Exp::legal(sm::ENTER_INITIALIZATION_MODE.contains(state));
                let what = format!("EnterInitializationMode in {state:?}");
                self.transition(&what, st, exp, before, State::InitializationMode)?;
            }
            2 => {
                let st = unsafe { (api.exit_initialization_mode)(c) };
                let exp = self.exit_initialization_expectation(sm::EXIT_INITIALIZATION_MODE.contains(state));
                self.transition(&format!("ExitInitializationMode in {state:?}"), st, exp, before, State::StepComplete)?;
            }
            3 => {
                let st = unsafe { (api.terminate)(c) };
                let exp = Exp::legal(sm::TERMINATE.contains(state));
                self.transition(&format!("Terminate in {state:?}"), st, exp, before, State::Terminated)?;
            }
            _ => {
                let st = unsafe { (api.reset)(c) };
                let legal = sm::RESET.contains(state);
                self.check_in("Reset", st, legal, before)?;
                if st <= WARNING {
                    self.sh.s = Saved::INSTANTIATED;
                }
            }
        }
        Ok(())
    }

    /// Checks a life-cycle call; accepted, it moved the instance to `to`.
    pub(super) fn transition(&mut self, what: &str, st: St, exp: Exp, before: usize, to: State) -> R {
        self.check(what, st, exp, before)?;
        if st <= WARNING {
            self.sh.s.state = to;
        }
        Ok(())
    }

    /// Checks an fmi2SetupExperiment with startTime `t0`; accepted, the instance starts at `t0`
    /// (hostile beyond 1e8 s).
    pub(super) fn setup_experiment_checked(&mut self, what: &str, st: St, legal: bool, t0: f64, before: usize) -> R {
        self.check(what, st, Exp::legal(legal), before)?;
        if st <= WARNING {
            self.sh.s.time = t0;
            self.sh.s.last_ok = t0;
            if t0.abs() > 1e8 {
                self.sh.s.hostile = true;
            }
        }
        Ok(())
    }

    /// fmi2ExitInitializationMode: refused if illegal; with hostile or crafted parameters the
    /// calculated values may be refused.
    pub(super) fn exit_initialization_expectation(&self, legal: bool) -> Exp {
        match (legal, self.sh.s.hostile || self.sh.s.crafted) {
            (false, _) => Exp::Refuse,
            (true, true) => Exp::Any,
            (true, false) => Exp::Accept,
        }
    }

    pub(super) fn one_call(&mut self) -> R {
        let s = self.sh.s.state;
        // bias towards progress so sequences reach the deep states
        let r = self.g.below(100);
        if s == State::Error && self.g.chance(0.3) {
            return if self.g.chance(0.7) || self.states.is_empty() { self.force_reset() } else { self.fmu_state() };
        }
        match (s, r) {
            (State::Instantiated, 0..=34) | (State::InitializationMode, 0..=34) => self.lifecycle_progress(),
            (State::StepComplete, 0..=39) => self.do_step(),
            (_, 0..=4) => self.lifecycle(),
            (_, 5..=29) => self.set_any(),
            (_, 30..=49) => self.get_any(),
            (_, 50..=53) => self.do_step(),
            (_, 54..=75) => self.fmu_state(),
            (_, 76..=81) => self.logging(),
            (_, 82..=88) => self.status_queries(),
            (_, 89..=91) => self.unsupported(),
            _ => self.bad_component(),
        }?;
        if self.trace.last().is_some_and(|t| t.ends_with("-> 0") || t.ends_with("-> 1")) {
            self.probe()?;
        }
        Ok(())
    }

    pub(super) fn force_reset(&mut self) -> R {
        self.accepted("Reset (from Error)", |i| unsafe { (i.api.reset)(i.c) })?;
        self.sh.s = Saved::INSTANTIATED;
        Ok(())
    }

    pub(super) fn lifecycle_progress(&mut self) -> R {
        let Call { before, c, api, .. } = self.start();
        if self.sh.s.state == State::Instantiated {
            if self.g.chance(0.5) {
                let t0 = if self.g.chance(0.8) { 0.0 } else { *self.g.pick(&STARTS) };
                let st = unsafe { (api.setup_experiment)(c, 0, 0.0, t0, 0, 0.0) };
                return self.setup_experiment_checked(
                    &format!("SetupExperiment({t0:e})"),
                    st,
                    t0.is_finite(),
                    t0,
                    before,
                );
            }
            let st = unsafe { (api.enter_initialization_mode)(c) };
            self.transition("EnterInitializationMode", st, Exp::Accept, before, State::InitializationMode)
        } else {
            let st = unsafe { (api.exit_initialization_mode)(c) };
            let exp = self.exit_initialization_expectation(true);
            self.transition("ExitInitializationMode", st, exp, before, State::StepComplete)
        }
    }

    /// The end of every sequence: free the states, reset, a clean default run, terminate.
    pub(super) fn recover(&mut self) -> R {
        for (mut p, _) in std::mem::take(&mut self.states) {
            self.accepted("recover: FreeFMUstate", |i| unsafe { (i.api.free_fmu_state)(i.c, &mut p) })?;
        }
        self.accepted("recover: Reset", |i| unsafe { (i.api.reset)(i.c) })?;
        self.accepted("recover: setup + enter + exit", |i| i.init(0.0))?;
        let outs: Vec<u32> = self
            .md()
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.base_type() == BaseType::Real)
            .map(|v| v.value_reference)
            .collect();
        for k in 0..2 {
            self.accepted("recover: DoStep", |i| i.step(k as f64 * 0.05, 0.05))?;
            let (st, v) = self.inst.get_reals(&outs);
            ensure!(st == OK && v.iter().all(|x| x.is_finite()), "recover: outputs {st} {v:?}");
        }
        self.accepted("recover: Terminate", |i| unsafe { (i.api.terminate)(i.c) })
    }
}

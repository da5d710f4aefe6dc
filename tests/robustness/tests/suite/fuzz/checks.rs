//! The check every call of a sequence goes through (status, log line, shadow) and the drawing of its arguments.

use super::*;
use fmi2::access::{lookup, may_set};
use fmi2::state::{self as sm, State};
use model_description::{BaseType, Causality};

impl Seq {
    pub(super) fn md(&self) -> &'static model_description::ModelDescription {
        self.kind.description()
    }

    /// The [`Call`] of the call about to be made.
    pub(super) fn start(&self) -> Call {
        Call { state: self.sh.s.state, before: self.inst.log_len(), c: self.inst.c, api: self.inst.api }
    }

    /// One call that must be accepted, checked.
    pub(super) fn accepted(&mut self, what: &str, call: impl FnOnce(&Inst) -> St) -> R {
        let before = self.inst.log_len();
        let st = call(&self.inst);
        self.check(what, st, Exp::Accept, before)
    }

    /// Checks one call's status against the expectation and the log, updates the shadow.
    pub(super) fn check(&mut self, what: &str, st: St, exp: Exp, before: usize) -> R {
        self.stats.calls += 1;
        self.trace.push(format!("{what} -> {st}"));
        if st == ERROR && std::env::var_os("RDMV_FUZZ_REFUSALS").is_some() {
            eprintln!("REFUSED {}", what.split(['(', ' ']).next().unwrap_or(""));
        }
        ensure!((OK..=ERROR).contains(&st), "{what}: status {st} (Fatal or outside the enumeration)");
        match exp {
            Exp::Refuse => ensure!(st == ERROR, "{what}: must be refused with fmi2Error, got {st}"),
            Exp::Accept => ensure!(st <= WARNING, "{what}: must be accepted, got {st}"),
            Exp::Exactly(s) => ensure!(st == s, "{what}: expected status {s}, got {st}"),
            Exp::Any => {}
        }
        let recs = self.inst.recs_since(before);
        for r in &recs {
            ensure!(r.format == "%s", "{what}: logger format {:?}, not \"%s\"", r.format);
        }
        let logged = |s: St| recs.iter().any(|r| r.status == s && !r.message.is_empty());
        match st {
            ERROR => {
                self.stats.refused += 1;
                if self.sh.err_on || self.sh.log_all {
                    ensure!(logged(ERROR), "{what}: fmi2Error without an Error log line ({recs:?})");
                }
                self.sh.s.state = State::Error;
            }
            DISCARD => {
                self.stats.discarded += 1;
                if self.sh.discard_on || self.sh.log_all {
                    ensure!(logged(DISCARD), "{what}: fmi2Discard without a Discard log line ({recs:?})");
                }
            }
            WARNING => self.stats.warnings += 1,
            _ => {}
        }
        Ok(())
    }

    /// [`Seq::check`] of a call that is legal (accepted) or not (refused with fmi2Error), its
    /// trace line naming the shadow's state.
    pub(super) fn check_in(&mut self, what: &str, st: St, legal: bool, before: usize) -> R {
        let what = format!("{what} in {:?}", self.sh.s.state);
        self.check(&what, st, Exp::legal(legal), before)
    }

    /// After an accepted call: the instance still answers, with finite values.
    pub(super) fn probe(&mut self) -> R {
        let s = self.sh.s.state;
        if self.sh.s.crafted || !matches!(s, State::StepComplete | State::StepFailed | State::Terminated) {
            return Ok(());
        }
        let vrs = self.kind.vrs_of(BaseType::Real);
        let n = self.inst.log_len();
        let (st, v) = self.inst.get_reals(&vrs);
        self.check("probe GetReal(all)", st, Exp::Accept, n)?;
        for (vr, x) in vrs.iter().zip(&v) {
            ensure!(x.is_finite(), "probe: {} = {x} in state {s:?}", self.md().variables[*vr as usize].name);
        }
        Ok(())
    }

    pub(super) fn random_vrs(&mut self, ty: BaseType) -> (Vec<u32>, bool) {
        let n_vars = self.md().variables.len() as u32;
        let own = self.kind.vrs_of(ty);
        let all: Vec<u32> = (0..n_vars).collect();
        let settable: Vec<u32> = own
            .iter()
            .copied()
            .filter(|r| may_set(&self.md().variables[*r as usize], self.sh.s.state).is_ok())
            .collect();
        let n = match self.g.below(6) {
            0 => 0,
            1 => 1 + self.g.below(40),
            _ => 1 + self.g.below(4),
        };
        let mut v = Vec::with_capacity(n);
        for _ in 0..n {
            let r = if self.g.chance(self.bad) {
                match self.g.below(4) {
                    0 => n_vars + self.g.below(10) as u32,
                    1 => u32::MAX,
                    _ => *self.g.pick(&all),
                }
            } else if !settable.is_empty() && self.g.chance(0.7) {
                *self.g.pick(&settable)
            } else if !own.is_empty() {
                *self.g.pick(&own)
            } else {
                *self.g.pick(&all)
            };
            v.push(r);
        }
        let valid = v.iter().all(|r| lookup(self.md(), *r, ty).is_ok());
        (v, valid)
    }

    pub(super) fn settable(&self, vrs: &[u32], ty: BaseType) -> bool {
        sm::SET.contains(self.sh.s.state)
            && vrs
                .iter()
                .all(|r| lookup(self.md(), *r, ty).map(|v| may_set(v, self.sh.s.state).is_ok()).unwrap_or(false))
    }

    /// Marks the instance hostile if a parameter gets a value other than its start.
    pub(super) fn note_params(&mut self, vrs: &[u32], differs: impl Fn(usize) -> bool) {
        for (k, r) in vrs.iter().enumerate() {
            if self.md().variables[*r as usize].causality == Causality::Parameter && differs(k) {
                self.sh.s.hostile = true;
            }
        }
    }

    /// A base type drawn with the weights of Real, Integer, Boolean, String.
    pub(super) fn pick_type(&mut self, weights: [usize; 4]) -> BaseType {
        let types = [BaseType::Real, BaseType::Integer, BaseType::Boolean, BaseType::String];
        self.g.pick_weighted(&types.into_iter().zip(weights).collect::<Vec<_>>())
    }
}

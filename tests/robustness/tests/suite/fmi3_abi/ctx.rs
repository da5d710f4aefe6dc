//! A sequence's context: the symbol table, the check after every call and the Float64 setter.

use super::*;
use fmi3::state::{self as sm, State};
use model_description::{Fmi3Type, Type};

impl Ctx<'_> {
    pub(super) fn api(&self) -> &'static Api3 {
        self.inst.api
    }

    /// Checks a call's status against the mask of the state it was made in; updates the shadow
    /// on an error (Terminated, 2.3.1) and checks its log line.
    pub(super) fn after(&mut self, what: &str, mask: sm::Mask, log0: usize, s: St) -> Result<bool, String> {
        self.stats.calls += 1;
        check_status(s, what)?;
        let recs = self.inst.recs_since(log0);
        if !self.sh.logging && !recs.is_empty() {
            return Err(format!("{what}: logged with all categories off: {recs:?}"));
        }
        if !mask.contains(self.sh.state) && s != ERROR {
            return Err(format!("{what} in {:?} returned {s}, the state machine refuses it", self.sh.state));
        }
        if s == ERROR {
            self.stats.refused += 1;
            if self.sh.logging && !recs.iter().any(|r| r.status == ERROR && r.category == "logStatusError") {
                return Err(format!("{what}: fmi3Error without an error log line: {recs:?}"));
            }
            self.sh.state = State::Terminated;
            self.sh.failed = true;
            return Ok(false);
        }
        Ok(true)
    }

    pub(super) fn float64_finite(&mut self, what: &str) -> R {
        if !matches!(self.sh.state, State::StepMode | State::Terminated) || self.sh.failed {
            return Ok(());
        }
        let vrs: Vec<u32> = self.inst.kind.vrs3_of(Fmi3Type::Float64).iter().map(|v| v.0).collect();
        let (s, vals) = self.inst.get_float64(&vrs);
        if s != OK {
            return Err(format!("after {what}: fmi3GetFloat64 of every Float64 returned {s}"));
        }
        if let Some(k) = vals.iter().position(|v| !v.is_finite()) {
            return Err(format!("after {what}: a Float64 value {} is not finite (element {k})", vals[k]));
        }
        Ok(())
    }

    pub(super) fn set_float64(&mut self, log0: usize) -> R {
        let api = self.api();
        let kind = self.inst.kind;
        let fl = kind.vrs3_of(Fmi3Type::Float64);
        let &(vr, n) = self.g.pick(&fl);
        let v = kind.vars3().iter().find(|v| v.value_reference == vr).unwrap();
        let md = kind.description();
        let before = if sm::GET.contains(self.sh.state) {
            // a read in InitializationMode computes first (Model::calculate), which may refuse
            let (s, b) = self.inst.get_float64(&[vr]);
            if !self.after("fmi3GetFloat64 (before a set)", sm::GET, log0, s)? {
                return Ok(());
            }
            Some(b)
        } else {
            None
        };
        let log0 = self.inst.log_len();
        let kind_of = self.g.below(6);
        let mut vals: Vec<f64> = v
            .elements
            .clone()
            .map(|i| match &md.variables[i].ty {
                Type::Real { start, min, max, .. } => {
                    start.unwrap_or(min.unwrap_or(0.0).max(max.unwrap_or(0.0).min(0.0)))
                }
                _ => 0.0,
            })
            .collect();
        let mut n_values = n;
        let mut null = false;
        let bad = match kind_of {
            0 => {
                let k = self.g.below(n);
                vals[k] = *self.g.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
                true
            }
            1 => {
                n_values = n + 1;
                vals.push(0.0);
                true
            }
            2 => {
                null = true;
                true
            }
            3 => {
                let k = self.g.below(n);
                vals[k] = *self.g.pick(&[1e300, -1e300, f64::MAX]);
                false // may be inside an open range
            }
            _ => false,
        };
        let s = unsafe {
            (api.set_float64)(
                self.inst.c,
                [vr].as_ptr(),
                1,
                if null { std::ptr::null() } else { vals.as_ptr() },
                n_values,
            )
        };
        let accepted = self.after("fmi3SetFloat64", sm::SET, log0, s)?;
        if accepted && bad {
            return Err(format!("fmi3SetFloat64 of {} accepted a bad call (case {kind_of})", v.name));
        }
        if !accepted {
            if let Some(b) = before {
                // refused: the value unchanged (Terminated now: reads are for debugging, still the values)
                let (_, after) = self.inst.get_float64(&[vr]);
                if b.iter().map(|x| x.to_bits()).ne(after.iter().map(|x| x.to_bits())) {
                    return Err(format!("refused fmi3SetFloat64 of {} changed its value", v.name));
                }
            }
        }
        Ok(())
    }
}

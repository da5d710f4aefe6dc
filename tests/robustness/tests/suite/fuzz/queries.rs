//! Logging, status queries, unsupported functions and foreign components in a sequence.

use super::*;
use fmi2::state as sm;
use std::ffi::CStr;
use std::os::raw::{c_char, c_int};

impl Seq {
    pub(super) fn logging(&mut self) -> R {
        let Call { before, c, api, .. } = self.start();
        let on = self.g.below(2) as c_int;
        let cats: &[&CStr] = match self.g.below(8) {
            0 | 1 => &[],
            2 => &[c"logStatusError"],
            3 => &[c"logAll", c"logCalls"],
            4 => &[c"logStatusDiscard", c"logStatusWarning"],
            5 => &[c"noSuchCategory"],
            6 => &[c"logEvents"],
            _ => &[c"logCalls"],
        };
        let mut ptrs: Vec<*const c_char> = cats.iter().map(|s| s.as_ptr()).collect();
        let bad = self.g.below(12);
        let (n, p) = match bad {
            0 => (3, std::ptr::null()),
            1 => {
                ptrs.push(std::ptr::null());
                (ptrs.len(), ptrs.as_ptr())
            }
            _ => (ptrs.len(), if ptrs.is_empty() { std::ptr::null() } else { ptrs.as_ptr() }),
        };
        let declared = |c: &&CStr| self.md().log_categories.iter().any(|d| d.name.as_bytes() == c.to_bytes());
        let legal = bad > 1 && cats.iter().all(declared);
        let st = unsafe { (api.set_debug_logging)(c, on, n, p) };
        // the log line of a refusal is emitted with the settings before the call
        self.check(&format!("SetDebugLogging({on}, {cats:?}, bad {bad})"), st, Exp::legal(legal), before)?;
        if st <= WARNING {
            let on = on != 0;
            if cats.is_empty() {
                self.sh.err_on = on;
                self.sh.discard_on = on;
                self.sh.log_all = on;
            }
            for c in cats {
                match c.to_bytes() {
                    b"logStatusError" => self.sh.err_on = on,
                    b"logStatusDiscard" => self.sh.discard_on = on,
                    b"logAll" => self.sh.log_all = on,
                    _ => {}
                }
            }
        }
        Ok(())
    }

    pub(super) fn status_queries(&mut self) -> R {
        let Call { state, before, c, api } = self.start();
        let kind = self.g.below(7) as c_int - 1; // -1..=5
        let null = self.g.chance(0.1);
        let legal = sm::GET_STATUS.contains(state) && !null && (0..=3).contains(&kind);
        let which = self.g.below(5);
        let special = (which == 1 && kind == 2) || (which == 3 && kind == 3);
        let exp = if !legal {
            Exp::Refuse
        } else if special {
            Exp::Accept
        } else {
            Exp::Exactly(DISCARD)
        };
        let (mut s, mut r, mut i, mut b, mut p) =
            (0 as c_int, 0.0f64, 0 as c_int, 7 as c_int, std::ptr::null::<c_char>());
        let st = unsafe {
            match which {
                0 => (api.get_status)(c, kind, if null { std::ptr::null_mut() } else { &mut s }),
                1 => (api.get_real_status)(c, kind, if null { std::ptr::null_mut() } else { &mut r }),
                2 => (api.get_integer_status)(c, kind, if null { std::ptr::null_mut() } else { &mut i }),
                3 => (api.get_boolean_status)(c, kind, if null { std::ptr::null_mut() } else { &mut b }),
                _ => (api.get_string_status)(c, kind, if null { std::ptr::null_mut() } else { &mut p }),
            }
        };
        self.check(&format!("Get*Status(which {which}, kind {kind}, null {null}) in {state:?}"), st, exp, before)?;
        if st == OK && which == 1 {
            ensure!(r == self.sh.s.last_ok, "LastSuccessfulTime {r} != {}", self.sh.s.last_ok);
        }
        if st == OK && which == 3 && kind == 3 {
            match self.sh.s.terminated {
                Some(t) => ensure!(b == t as c_int, "Terminated = {b}, expected {t}"),
                None => {
                    ensure!(b == 0 || b == 1, "Terminated = {b}");
                    self.sh.s.terminated = Some(b == 1);
                }
            }
        }
        Ok(())
    }

    pub(super) fn unsupported(&mut self) -> R {
        let Call { state, before, c, api } = self.start();
        let vr = [0u32];
        let mut x = [0.0f64];
        let order = [1 as c_int];
        let st = unsafe {
            match self.g.below(4) {
                0 => (api.get_directional_derivative)(c, vr.as_ptr(), 1, vr.as_ptr(), 1, x.as_ptr(), x.as_mut_ptr()),
                1 => (api.set_real_input_derivatives)(c, vr.as_ptr(), 1, order.as_ptr(), x.as_ptr()),
                2 => (api.get_real_output_derivatives)(c, vr.as_ptr(), 1, order.as_ptr(), x.as_mut_ptr()),
                _ => (api.cancel_step)(c),
            }
        };
        self.check(&format!("unsupported function in {state:?}"), st, Exp::Refuse, before)
    }

    /// Calls with a NULL or foreign component: fmi2Error, nothing else happens.
    pub(super) fn bad_component(&mut self) -> R {
        let api = self.inst.api;
        let mut foreign = vec![0u64; 64];
        let c = if self.g.chance(0.5) { std::ptr::null_mut() } else { foreign.as_mut_ptr() as C };
        let mut x = [0.0f64; 2];
        let vr = [0u32, 1];
        let st = unsafe {
            match self.g.below(6) {
                0 => (api.do_step)(c, 0.0, 0.05, 0),
                1 => (api.get_real)(c, vr.as_ptr(), 2, x.as_mut_ptr()),
                2 => (api.set_real)(c, vr.as_ptr(), 2, x.as_ptr()),
                3 => (api.reset)(c),
                4 => {
                    (api.free_instance)(c);
                    ERROR
                }
                _ => (api.set_debug_logging)(c, 1, 0, std::ptr::null()),
            }
        };
        self.stats.calls += 1;
        self.trace.push(format!("bad component -> {st}"));
        ensure!(st == ERROR, "a call with a NULL/foreign component returned {st}");
        Ok(())
    }
}

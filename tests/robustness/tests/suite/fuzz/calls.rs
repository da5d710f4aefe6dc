//! The getters, setters and steps a sequence draws, each checked against the shadow.

use super::*;
use fmi2::state::{self as sm, State};
use model_description::{BaseType, Type};
use std::ffi::CStr;
use std::os::raw::{c_char, c_int};

impl Seq {
    pub(super) fn get_any(&mut self) -> R {
        let ty = self.pick_type([4, 2, 1, 1]);
        let (vrs, valid) = self.random_vrs(ty);
        let null_vr = !vrs.is_empty() && self.g.chance(0.2 * self.bad);
        let null_val = !vrs.is_empty() && self.g.chance(0.2 * self.bad);
        let n = vrs.len();
        let vp = if null_vr || (n == 0 && self.g.chance(0.5)) { std::ptr::null() } else { vrs.as_ptr() };
        let Call { state, before, c, api } = self.start();
        let legal = sm::GET.contains(state) && valid && !null_vr && !null_val;
        let exp = if !legal {
            Exp::Refuse
        } else if state == State::InitializationMode && (self.sh.s.hostile || self.sh.s.crafted) {
            Exp::Any // calculated values from hostile parameters may be refused
        } else {
            Exp::Accept
        };
        let st;
        let mut reals = vec![0.0f64; n];
        let mut strs: Vec<*const c_char> = vec![std::ptr::null(); n];
        unsafe {
            match ty {
                BaseType::Real => {
                    let p = if null_val { std::ptr::null_mut() } else { reals.as_mut_ptr() };
                    st = (api.get_real)(c, vp, n, p);
                }
                BaseType::Integer => {
                    let mut v = vec![0; n];
                    let p = if null_val { std::ptr::null_mut() } else { v.as_mut_ptr() };
                    st = (api.get_integer)(c, vp, n, p);
                }
                BaseType::Boolean => {
                    let mut v = vec![0; n];
                    let p = if null_val { std::ptr::null_mut() } else { v.as_mut_ptr() };
                    st = (api.get_boolean)(c, vp, n, p);
                    if st <= WARNING {
                        ensure!(v.iter().all(|b| *b == 0 || *b == 1), "GetBoolean: not 0/1: {v:?}");
                    }
                }
                BaseType::String => {
                    let p = if null_val { std::ptr::null_mut() } else { strs.as_mut_ptr() };
                    st = (api.get_string)(c, vp, n, p);
                    if st <= WARNING {
                        for s in &strs {
                            ensure!(!s.is_null(), "GetString: NULL string");
                            let _ = CStr::from_ptr(*s).to_str().map_err(|e| format!("GetString: {e}"))?;
                        }
                    }
                }
            }
        }
        self.check(&format!("Get{ty:?}(n={n}, null_vr={null_vr}, null_val={null_val}) in {state:?}"), st, exp, before)?;
        if st <= WARNING && ty == BaseType::Real && !self.sh.s.crafted {
            for (r, x) in vrs.iter().zip(&reals) {
                ensure!(x.is_finite(), "GetReal: {} = {x}", self.md().variables[*r as usize].name);
            }
        }
        Ok(())
    }

    pub(super) fn set_any(&mut self) -> R {
        let ty = self.pick_type([3, 1, 1, 1]);
        let (vrs, _) = self.random_vrs(ty);
        let n = vrs.len();
        let null_vr = n > 0 && self.g.chance(0.2 * self.bad);
        let null_val = n > 0 && self.g.chance(0.2 * self.bad);
        let vp = if null_vr || (n == 0 && self.g.chance(0.5)) { std::ptr::null() } else { vrs.as_ptr() };
        let Call { state, before, c, api } = self.start();
        let mut legal = !null_vr && !null_val && self.settable(&vrs, ty);
        let md = self.md();
        let start_real = |r: u32| match md.variables.get(r as usize).map(|v| &v.ty) {
            Some(Type::Real { start, .. }) => start.unwrap_or(0.0),
            _ => 0.0,
        };
        let st = unsafe {
            match ty {
                BaseType::Real => {
                    let vals: Vec<f64> = vrs
                        .iter()
                        .map(|r| {
                            if self.g.chance(self.bad) {
                                *self.g.pick(&REALS)
                            } else if self.g.chance(0.5) {
                                start_real(*r)
                            } else {
                                start_real(*r) * (1.0 + 0.1 * (self.g.unit() - 0.5)) + 0.1 * (self.g.unit() - 0.5)
                            }
                        })
                        .collect();
                    legal &= vals.iter().all(|x| x.is_finite());
                    let st = (api.set_real)(c, vp, n, if null_val { std::ptr::null() } else { vals.as_ptr() });
                    if st <= WARNING {
                        self.note_params(&vrs, |k| vals[k].to_bits() != start_real(vrs[k]).to_bits());
                    }
                    st
                }
                BaseType::Integer => {
                    let vals: Vec<c_int> = vrs.iter().map(|_| *self.g.pick(&INTS)).collect();
                    let st = (api.set_integer)(c, vp, n, if null_val { std::ptr::null() } else { vals.as_ptr() });
                    if st <= WARNING {
                        self.note_params(&vrs, |_| true);
                    }
                    st
                }
                BaseType::Boolean => {
                    let vals: Vec<c_int> = vrs.iter().map(|_| *self.g.pick(&[0, 1, 2, -1])).collect();
                    (api.set_boolean)(c, vp, n, if null_val { std::ptr::null() } else { vals.as_ptr() })
                }
                BaseType::String => {
                    let texts =
                        [c"".as_ptr(), c"text".as_ptr(), c"%s%n%x".as_ptr(), c"\xff\xfe".as_ptr(), std::ptr::null()];
                    let vals: Vec<*const c_char> = vrs.iter().map(|_| *self.g.pick(&texts)).collect();
                    legal &= vals.iter().all(|p| !p.is_null() && CStr::from_ptr(*p).to_str().is_ok());
                    (api.set_string)(c, vp, n, if null_val { std::ptr::null() } else { vals.as_ptr() })
                }
            }
        };
        let exp = Exp::legal(legal);
        self.check(
            &format!("Set{ty:?}(vrs={vrs:?}, null_vr={null_vr}, null_val={null_val}) in {state:?}"),
            st,
            exp,
            before,
        )
    }

    pub(super) fn do_step(&mut self) -> R {
        let t = self.sh.s.time;
        let h = if self.g.chance(self.bad) { *self.g.pick(&STEPS) } else { 0.05 };
        let cur = if !self.g.chance(self.bad) {
            t
        } else {
            match self.g.below(5) {
                0 => t - 0.05,
                1 => t + 0.05,
                2 => f64::NAN,
                3 => t + 1e-14 * (1.0 + t.abs()), // within the tolerance
                _ => t,
            }
        };
        let state = self.sh.s.state;
        let legal = sm::DO_STEP.contains(state)
            && h > 0.0
            && h.is_finite()
            && cur.is_finite()
            && (cur - t).abs() <= 1e-12 * (1.0 + t.abs());
        let before = self.inst.log_len();
        let st = self.inst.step(cur, h);
        self.check(
            &format!("DoStep({cur:e}, {h:e}) in {state:?} at t = {t:e}"),
            st,
            if legal { Exp::Any } else { Exp::Refuse },
            before,
        )?;
        match st {
            OK | WARNING => {
                self.stats.steps_ok += 1;
                self.sh.s.time = cur + h;
                self.sh.s.last_ok = cur + h;
            }
            DISCARD => {
                self.sh.s.state = State::StepFailed;
                self.sh.s.last_ok = t;
                self.sh.s.terminated = if self.sh.discard_on || self.sh.log_all {
                    let recs = self.inst.recs_since(before);
                    Some(
                        recs.iter()
                            .any(|r| r.status == DISCARD && r.message.contains("the simulation cannot continue")),
                    )
                } else {
                    None
                };
            }
            _ => {}
        }
        Ok(())
    }
}

//! One call of an FMI 3.0 sequence, drawn from the whole API with valid and hostile arguments.

use super::*;
use fmi3::state::{self as sm, State};
use model_description::Fmi3Type;
use std::ffi::c_void;
use std::os::raw::c_char;

impl Ctx<'_> {
    pub(super) fn op(&mut self) -> R {
        let api = self.api();
        let c = self.inst.c;
        let kind = self.inst.kind;
        let log0 = self.inst.log_len();
        // drive the life cycle forward often enough to reach StepMode and step there
        let drive = match self.sh.state {
            State::Instantiated => Some(0),
            State::InitializationMode => Some(1),
            State::StepMode => Some(4),
            State::Terminated => Some(3),
            _ => None,
        };
        let choice = match drive {
            Some(d) if self.g.chance(0.35) => d,
            _ => self.g.below(22),
        };
        match choice {
            0 => {
                let t0 = *self.g.pick(&[0.0, 0.0, 0.0, 0.0, 1.5, -3.0, f64::NAN, 1e300]);
                let stop = self.g.chance(0.3);
                let s = unsafe { (api.enter_initialization_mode)(c, false, 0.0, t0, stop, t0 + 10.0) };
                if self.after("fmi3EnterInitializationMode", sm::ENTER_INITIALIZATION_MODE, log0, s)? {
                    if !t0.is_finite() {
                        return Err(format!("fmi3EnterInitializationMode accepted startTime {t0}"));
                    }
                    self.sh.state = State::InitializationMode;
                    self.sh.time = t0;
                }
            }
            1 => {
                let s = unsafe { (api.exit_initialization_mode)(c) };
                if self.after("fmi3ExitInitializationMode", sm::EXIT_INITIALIZATION_MODE, log0, s)? {
                    self.sh.state = State::StepMode;
                }
            }
            2 => {
                let s = unsafe { (api.terminate)(c) };
                if self.after("fmi3Terminate", sm::TERMINATE, log0, s)? {
                    self.sh.state = State::Terminated;
                    self.sh.failed = false;
                }
            }
            3 => {
                let s = unsafe { (api.reset)(c) };
                if self.after("fmi3Reset", sm::RESET, log0, s)? {
                    self.sh = Shadow {
                        state: State::Instantiated,
                        time: 0.0,
                        terminate_simulation: false,
                        failed: false,
                        logging: self.sh.logging,
                    };
                }
            }
            4..=7 => {
                let hostile = self.g.chance(0.2);
                let h = if hostile {
                    *self.g.pick(&[0.0, -0.05, f64::NAN, f64::INFINITY, 1e300])
                } else {
                    *self.g.pick(&[0.05, 0.05, 0.01, 0.2])
                };
                let t = if self.g.chance(0.1) { self.sh.time + 1.0 } else { self.sh.time };
                let st = self.inst.step(t, h);
                let illegal_args = !(h > 0.0 && h.is_finite()) || t != self.sh.time || self.sh.terminate_simulation;
                if self.after("fmi3DoStep", sm::DO_STEP, log0, st.status)? {
                    if illegal_args && st.status != ERROR {
                        return Err(format!("fmi3DoStep(t = {t}, h = {h}) accepted (shadow time {})", self.sh.time));
                    }
                    if st.event_handling_needed {
                        return Err("eventHandlingNeeded = true without Event Mode".into());
                    }
                    if st.status == DISCARD {
                        self.stats.discarded += 1;
                        if st.last_successful_time != self.sh.time {
                            return Err(format!(
                                "discarded step: lastSuccessfulTime {} != {}",
                                st.last_successful_time, self.sh.time
                            ));
                        }
                    } else if st.terminate_simulation {
                        self.sh.terminate_simulation = true;
                        if st.last_successful_time != self.sh.time || st.early_return {
                            return Err(format!(
                                "terminating step: lastSuccessfulTime {} (t = {}), earlyReturn {}",
                                st.last_successful_time, self.sh.time, st.early_return
                            ));
                        }
                    } else {
                        self.stats.steps_ok += 1;
                        self.sh.time = t + h;
                        if st.last_successful_time != t + h {
                            return Err(format!("lastSuccessfulTime {} != t + h = {}", st.last_successful_time, t + h));
                        }
                    }
                }
            }
            8..=10 => self.set_float64(log0)?,
            11 => {
                // a getter of a random type on a random FMI 3.0 variable
                let v = self.g.pick(kind.vars3());
                let vr = [if self.g.chance(0.1) { v.value_reference + 1 } else { v.value_reference }];
                let n = v.elements.len();
                let mut buf = vec![0u64; n.max(1)];
                let which = self.g.below(5);
                let s = unsafe {
                    match which {
                        0 => (api.get_float64)(c, vr.as_ptr(), 1, buf.as_mut_ptr() as *mut f64, n),
                        1 => (api.get_int32)(c, vr.as_ptr(), 1, buf.as_mut_ptr() as *mut i32, n),
                        2 => (api.get_int64)(c, vr.as_ptr(), 1, buf.as_mut_ptr() as *mut i64, n),
                        3 => (api.get_boolean)(c, vr.as_ptr(), 1, buf.as_mut_ptr() as *mut u8, n),
                        _ => (api.get_float32)(c, vr.as_ptr(), 1, buf.as_mut_ptr() as *mut f32, n),
                    }
                };
                // right: vr names a variable of the getter's type with n elements
                let right = kind.vars3().iter().find(|w| w.value_reference == vr[0]).is_some_and(|w| {
                    w.elements.len() == n
                        && matches!(
                            (which, &w.ty),
                            (0, Fmi3Type::Float64)
                                | (1, Fmi3Type::Int32)
                                | (2, Fmi3Type::Enumeration)
                                | (3, Fmi3Type::Boolean)
                        )
                });
                if self.after("fmi3Get*", sm::GET, log0, s)? && !right {
                    return Err(format!("getter {which} accepted vr {} of type {:?}", vr[0], v.ty));
                }
            }
            12 => {
                // an Int32/Int64/Boolean set with a value from the valid range, or not
                let v = self.g.pick(kind.vars3());
                let vr = [v.value_reference];
                let n = v.elements.len();
                let x = *self.g.pick(&[0i64, 1, 2, -1, 1000, i32::MAX as i64]);
                let s = unsafe {
                    match v.ty {
                        Fmi3Type::Int32 => (api.set_int32)(c, vr.as_ptr(), 1, vec![x as i32; n].as_ptr(), n),
                        Fmi3Type::Enumeration => (api.set_int64)(c, vr.as_ptr(), 1, vec![x; n].as_ptr(), n),
                        Fmi3Type::Boolean => {
                            (api.set_boolean)(c, vr.as_ptr(), 1, vec![(x & 0xff) as u8; n].as_ptr(), n)
                        }
                        _ => (api.set_int8)(c, vr.as_ptr(), 1, vec![x as i8; n].as_ptr(), n),
                    }
                };
                self.after("fmi3Set{Int32,Int64,Boolean,Int8}", sm::SET, log0, s)?;
            }
            13 => {
                let s = self.inst.get_float64(&[u32::MAX]).0;
                if self.after("fmi3GetFloat64(invalid vr)", sm::GET, log0, s)? {
                    return Err("an invalid value reference was accepted".into());
                }
            }
            14 => {
                let mut st: *mut c_void = std::ptr::null_mut();
                let s = unsafe { (api.get_fmu_state)(c, &mut st) };
                if self.after("fmi3GetFMUState", sm::FMU_STATE, log0, s)? {
                    self.saved.push((st, self.sh.state, self.sh.time, self.sh.terminate_simulation, self.sh.failed));
                }
            }
            15 => {
                if let Some(&(st, state, time, term, failed)) = self.saved.last() {
                    let s = unsafe { (api.set_fmu_state)(c, st) };
                    if self.after("fmi3SetFMUState", sm::FMU_STATE, log0, s)? {
                        self.sh.state = state;
                        self.sh.time = time;
                        self.sh.terminate_simulation = term;
                        self.sh.failed = failed;
                    }
                }
            }
            16 => {
                if let Some(&(st, ..)) = self.saved.last() {
                    let mut n = 0usize;
                    let s = unsafe { (api.serialized_fmu_state_size)(c, st, &mut n) };
                    if self.after("fmi3SerializedFMUStateSize", sm::FMU_STATE, log0, s)? {
                        let mut buf = vec![0u8; n];
                        let log1 = self.inst.log_len();
                        let s = unsafe { (api.serialize_fmu_state)(c, st, buf.as_mut_ptr(), n) };
                        if self.after("fmi3SerializeFMUState", sm::FMU_STATE, log1, s)? {
                            let damaged = match self.g.below(4) {
                                0 => false,
                                1 => {
                                    buf.truncate(self.g.below(n));
                                    true
                                }
                                2 => {
                                    let k = self.g.below(n);
                                    buf[k] ^= 1 << self.g.below(8);
                                    true
                                }
                                _ => {
                                    buf.push(0);
                                    true
                                }
                            };
                            let mut out: *mut c_void = std::ptr::null_mut();
                            let log2 = self.inst.log_len();
                            let s = unsafe { (api.deserialize_fmu_state)(c, buf.as_ptr(), buf.len(), &mut out) };
                            let ok = self.after("fmi3DeserializeFMUState", sm::FMU_STATE, log2, s)?;
                            if ok && damaged {
                                return Err("a damaged serialized state was accepted".into());
                            }
                            if ok {
                                let log3 = self.inst.log_len();
                                let s = unsafe { (api.free_fmu_state)(c, &mut out) };
                                self.after("fmi3FreeFMUState", sm::FMU_STATE, log3, s)?;
                            }
                        }
                    }
                }
            }
            17 => {
                // unsupported functions: refused (in or out of their states)
                let which = self.g.below(6);
                let (name, mask, s) = unsafe {
                    match which {
                        0 => ("fmi3EnterEventMode", sm::ENTER_EVENT_MODE, (api.enter_event_mode)(c)),
                        1 => ("fmi3EnterStepMode", sm::ENTER_STEP_MODE, (api.enter_step_mode)(c)),
                        2 => (
                            "fmi3EnterConfigurationMode",
                            sm::ENTER_CONFIGURATION_MODE,
                            (api.enter_configuration_mode)(c),
                        ),
                        3 => ("fmi3SetTime", sm::OTHER_INTERFACE, (api.set_time)(c, 1.0)),
                        4 => ("fmi3GetDirectionalDerivative", sm::DERIVATIVES, {
                            let mut out = [0.0];
                            (api.get_directional_derivative)(
                                c,
                                [0u32].as_ptr(),
                                1,
                                [0u32].as_ptr(),
                                1,
                                [1.0].as_ptr(),
                                1,
                                out.as_mut_ptr(),
                                1,
                            )
                        }),
                        _ => (
                            "fmi3ActivateModelPartition",
                            sm::OTHER_INTERFACE,
                            (api.activate_model_partition)(c, 0, 0.0),
                        ),
                    }
                };
                if self.after(name, mask, log0, s)? {
                    return Err(format!("{name} is not supported but returned {s}"));
                }
            }
            18 => {
                let on = self.g.chance(0.5);
                let s = unsafe { (api.set_debug_logging)(c, on, 0, std::ptr::null()) };
                // the switch applies before the call's own logCalls line
                let was = std::mem::replace(&mut self.sh.logging, on);
                if !self.after("fmi3SetDebugLogging", sm::SET_DEBUG_LOGGING, log0, s)? {
                    self.sh.logging = was;
                }
            }
            19 => {
                let s = unsafe { (api.set_debug_logging)(c, true, 1, [c"logNoSuchCategory".as_ptr()].as_ptr()) };
                if self.after("fmi3SetDebugLogging(unknown)", sm::SET_DEBUG_LOGGING, log0, s)? {
                    return Err("an unknown log category was accepted".into());
                }
            }
            20 => {
                // NULL and foreign instances: refused without a crash, nothing changes
                let mut junk = [0u64; 32];
                let who: *mut c_void =
                    if self.g.chance(0.5) { std::ptr::null_mut() } else { junk.as_mut_ptr() as *mut c_void };
                let s = unsafe { (api.reset)(who) };
                self.stats.calls += 1;
                if s != ERROR {
                    return Err(format!("fmi3Reset of a NULL/foreign instance returned {s}"));
                }
                unsafe { (api.free_instance)(who) };
            }
            _ => {
                let v = self.g.pick(kind.vars3());
                let vr = [v.value_reference];
                let mut p: Vec<*const c_char> = vec![std::ptr::null(); v.elements.len()];
                let s = unsafe { (api.get_string)(c, vr.as_ptr(), 1, p.as_mut_ptr(), p.len()) };
                if self.after("fmi3GetString", sm::GET, log0, s)? && v.ty != Fmi3Type::String {
                    return Err(format!("fmi3GetString accepted {}", v.name));
                }
            }
        }
        self.float64_finite(&format!("op {choice}"))
    }
}

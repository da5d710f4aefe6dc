//! (7) The same robustness checks on the FMI 3.0 libraries, through their `fmi3*` symbols
//! (the harness's second symbol table, `robustness::v3`): the exports, fuzzed call
//! sequences against a shadow of the FMI 3.0 state machine, memory (RSS over cycles, valgrind
//! memcheck of fuzzed sequences), threads, and FMU-state continuation; and the FMI 3.0 closed
//! loop equal to the FMI 2.0 one bit for bit.
//!
//! CI: `cargo test -p robustness --release -- fmi3`. Long:
//! `RDMV_FUZZ3_SEQUENCES=100000 RDMV_FUZZ_SEED=<u64> cargo test -p robustness --release -- fmi3_abi::fuzz --nocapture`.
use fmi3::state::{self as sm, State};
use model_description::{Fmi3Type, Type};
use robustness::memory_checks::{cycles_keep_rss_flat, valgrind_cycles};
use robustness::v3::*;
use robustness::*;
use std::ffi::{c_void, CString};
use std::os::raw::c_char;
use std::time::{Duration, Instant};

#[test]
fn each_library_exports_every_fmi3_function_beside_every_fmi2_one() {
    let mut table: Vec<&str> = Api3::SYMBOLS.to_vec();
    table.sort();
    let mut all = fmi3::EXPORTED_FUNCTIONS.to_vec();
    all.sort();
    assert_eq!(table, all, "the harness's table is fmi3Functions.h's");
    for kind in KINDS {
        let api = kind.api3(); // loads every fmi3* symbol or panics
        assert_eq!(unsafe { std::ffi::CStr::from_ptr((api.get_version)()) }.to_str(), Ok("3.0"));
        let lib = unsafe { libloading::Library::new(lib_path(kind.lib_stem())) }.unwrap();
        // one library serves the FMU's FMI 2.0 and FMI 3.0 versions
        for f in fmi2::EXPORTED_FUNCTIONS {
            let sym = CString::new(f).unwrap();
            assert!(
                unsafe { lib.get::<unsafe extern "C" fn()>(sym.as_bytes_with_nul()) }.is_ok(),
                "{kind:?}: {f} missing beside the fmi3* functions"
            );
        }
    }
}

/// What the test knows about the instance.
struct Shadow {
    state: State,
    time: f64,
    terminate_simulation: bool,
    failed: bool,
    logging: bool,
}

#[derive(Default, Debug, Clone)]
pub struct Stats3 {
    pub sequences: u64,
    pub calls: u64,
    pub refused: u64,
    pub discarded: u64,
    pub steps_ok: u64,
}

type R = Result<(), String>;

fn check_status(s: St, what: &str) -> R {
    if !(OK..=ERROR).contains(&s) {
        return Err(format!("{what}: status {s} (Fatal or outside fmi3Status)"));
    }
    Ok(())
}

struct Ctx<'a> {
    g: Gen,
    inst: &'a Inst3,
    sh: Shadow,
    stats: Stats3,
    saved: Vec<(*mut c_void, State, f64, bool, bool)>,
}

impl Ctx<'_> {
    fn api(&self) -> &'static Api3 {
        self.inst.api
    }

    /// Checks a call's status against the mask of the state it was made in; updates the shadow
    /// on an error (Terminated, 2.3.1) and checks its log line.
    fn after(&mut self, what: &str, mask: sm::Mask, log0: usize, s: St) -> Result<bool, String> {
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

    fn float64_finite(&mut self, what: &str) -> R {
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

    fn op(&mut self) -> R {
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

    fn set_float64(&mut self, log0: usize) -> R {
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

/// Refused instantiations: wrong token, NULL name, event mode, intermediate variables, ME/SE.
fn refused_instantiations(g: &mut Gen, kind: Kind) -> R {
    let api = kind.api3();
    let env = Box::<Env3>::default();
    let e = &*env as *const Env3 as *mut c_void;
    let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    for _ in 0..g.below(3) {
        let (name, tok, ev, nreq) = match g.below(4) {
            0 => (std::ptr::null(), kind.token().as_ptr(), false, 0),
            1 => (c"x".as_ptr(), bad.as_ptr(), false, 0),
            2 => (c"x".as_ptr(), kind.token().as_ptr(), true, 0),
            _ => (c"x".as_ptr(), kind.token().as_ptr(), false, 1),
        };
        let c = unsafe {
            (api.instantiate_cs)(
                name,
                tok,
                std::ptr::null(),
                false,
                false,
                ev,
                false,
                [0u32].as_ptr(),
                nreq,
                e,
                Some(recorder3),
                std::ptr::null(),
            )
        };
        if !c.is_null() {
            unsafe { (api.free_instance)(c) };
            return Err("a bad fmi3InstantiateCoSimulation returned an instance".into());
        }
    }
    let me = unsafe {
        // logging off: the plant's Model Exchange instance is accepted and logs nothing
        (api.instantiate_me)(c"x".as_ptr(), kind.token().as_ptr(), std::ptr::null(), false, false, e, Some(recorder3))
    };
    let se = unsafe {
        (api.instantiate_se)(
            c"x".as_ptr(),
            kind.token().as_ptr(),
            std::ptr::null(),
            false,
            true,
            e,
            Some(recorder3),
            std::ptr::null(),
            std::ptr::null(),
            std::ptr::null(),
        )
    };
    // the plant has Model Exchange too (tests/suite/model_exchange.rs); the controllers have not
    if me.is_null() == (kind == Kind::Plant) {
        return Err(format!("{kind:?}: fmi3InstantiateModelExchange returned {me:p}"));
    }
    if !me.is_null() {
        unsafe { (api.free_instance)(me) };
    }
    if !se.is_null() {
        return Err("Scheduled Execution instantiation returned an instance".into());
    }
    let recs = env.recs.lock().unwrap();
    // at least the Scheduled Execution refusal, and for the controllers the Model Exchange one
    let least = if kind == Kind::Plant { 1 } else { 2 };
    if recs.iter().any(|r| r.status != ERROR) || recs.len() < least {
        return Err(format!("refused instantiations: {recs:?}"));
    }
    Ok(())
}

pub fn run_sequence3(seed: u64) -> Result<Stats3, String> {
    let mut g = Gen(seed);
    let kind = *g.pick(&KINDS);
    refused_instantiations(&mut g, kind)?;
    let logging = g.chance(0.5);
    let inst =
        Inst3::new(kind, "fuzz3", logging).ok_or("fmi3InstantiateCoSimulation with valid arguments returned NULL")?;
    let mut cx = Ctx {
        g,
        inst: &inst,
        sh: Shadow { state: State::Instantiated, time: 0.0, terminate_simulation: false, failed: false, logging },
        stats: Stats3 { sequences: 1, ..Stats3::default() },
        saved: Vec::new(),
    };
    let n = 20 + cx.g.below(60);
    let mut result = Ok(());
    for _ in 0..n {
        if let Err(e) = cx.op() {
            result = Err(e);
            break;
        }
    }
    // the saved states are freed (in any state: FMU_STATE covers every live state)
    for (mut s, ..) in std::mem::take(&mut cx.saved) {
        unsafe { (inst.api.free_fmu_state)(inst.c, &mut s) };
    }
    result.map_err(|e| format!("seed {seed} ({kind:?}): {e}"))?;
    // recovery: reset, a default run of two steps, finite outputs, terminate
    let api = inst.api;
    let ok = |s: St, what: &str| {
        if s == OK {
            Ok(())
        } else {
            Err(format!("seed {seed} ({kind:?}): recovery {what} returned {s}"))
        }
    };
    ok(unsafe { (api.reset)(inst.c) }, "fmi3Reset")?;
    ok(inst.init(0.0), "initialization")?;
    for k in 0..2 {
        let st = inst.step(k as f64 * 0.05, 0.05);
        if st.status > WARNING || st.terminate_simulation {
            return Err(format!("seed {seed} ({kind:?}): recovery step {k}: {st:?}"));
        }
    }
    cx.sh.state = State::StepMode;
    cx.float64_finite("recovery").map_err(|e| format!("seed {seed}: {e}"))?;
    ok(unsafe { (api.terminate)(inst.c) }, "fmi3Terminate")?;
    Ok(cx.stats)
}

pub fn run_many3(base: u64, n: usize, limit: Duration) -> Result<Stats3, String> {
    let t = Instant::now();
    let mut total = Stats3::default();
    for i in 0..n {
        let seed = base.wrapping_add(i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let s = run_sequence3(seed)?;
        total.sequences += s.sequences;
        total.calls += s.calls;
        total.refused += s.refused;
        total.discarded += s.discarded;
        total.steps_ok += s.steps_ok;
        if t.elapsed() > limit {
            return Err(format!("fuzz3: {} sequences took over {limit:?}", i + 1));
        }
    }
    Ok(total)
}

#[test]
fn fuzz_call_sequences() {
    let _x = exclusive();
    let n = env_or("RDMV_FUZZ3_SEQUENCES", 1500);
    let base = env_or("RDMV_FUZZ_SEED", 0x5EED_0015u64);
    let t = Instant::now();
    let s = run_many3(base, n, Duration::from_secs(3600)).unwrap_or_else(|e| panic!("{e}"));
    println!(
        "fmi3 fuzz: {} sequences, {} calls, {} refused with fmi3Error, {} fmi3Discard, {} accepted steps in {:.1} s",
        s.sequences,
        s.calls,
        s.refused,
        s.discarded,
        s.steps_ok,
        t.elapsed().as_secs_f64()
    );
    assert!(s.refused > 0 && s.steps_ok > 0);
}

#[test]
fn instantiate_free_cycles_keep_rss_flat() {
    cycles_keep_rss_flat::<Inst3>("fmi3 memory");
}

#[test]
fn memcheck_under_valgrind() {
    robustness::memory_checks::memcheck_under_valgrind(
        "fmi3 memcheck",
        "fmi3_abi::valgrind_child",
        "fmi3 valgrind child:",
    );
}

/// Runs inside valgrind (started by `memcheck_under_valgrind`).
#[test]
#[ignore]
fn valgrind_child() {
    let n = env_or("RDMV_VALGRIND_SEQUENCES", 30);
    let s = run_many3(0x000A_11C3, n, Duration::from_secs(900)).unwrap_or_else(|e| panic!("{e}"));
    valgrind_cycles::<Inst3>(20, 2);
    println!(
        "fmi3 valgrind child: {} sequences, {} calls, {} refused, 60 instantiate/free + 6 full cycles",
        s.sequences, s.calls, s.refused
    );
}

#[test]
fn fmi3_closed_loop_equals_fmi2_bit_for_bit_and_threads_equal_serial() {
    let _x = exclusive();
    const STEPS: usize = 40;
    for ctrl in [Kind::Lmpc, Kind::Mpc] {
        let serial = Loop3::trajectory_bits(ctrl, 3, STEPS);
        // the FMI 2.0 libraries of the same FMUs, same master
        let fmi2 = Loop::trajectory_bits(ctrl, 3, STEPS);
        for (k, (r2, row)) in fmi2.iter().zip(&serial).enumerate() {
            assert_eq!(r2, row, "{ctrl:?}: FMI 3.0 and FMI 2.0 differ at step {k}");
        }
        let hs: Vec<_> = (0..8).map(|_| std::thread::spawn(move || Loop3::trajectory_bits(ctrl, 3, STEPS))).collect();
        for h in hs {
            assert_eq!(h.join().unwrap(), serial, "{ctrl:?}: a thread differs from the serial run");
        }
    }
}

#[test]
fn fmu_state_continuation_is_bit_for_bit() {
    let _x = exclusive();
    let mut l = Loop3::new(Kind::Lmpc, 2, false);
    l.init(0.0);
    for _ in 0..20 {
        assert!(l.step() <= WARNING);
    }
    let (bp, bc, t) = (l.plant.serialize(), l.ctrl.serialize(), l.t);
    let run = |l: &mut Loop3| l.run_bits(15);
    let a = run(&mut l);
    // restored in place
    assert_eq!(l.plant.restore(&bp), OK);
    assert_eq!(l.ctrl.restore(&bc), OK);
    l.t = t;
    assert_eq!(run(&mut l), a, "restored in place");
    // restored into fresh instances
    let mut f = Loop3::new(Kind::Lmpc, 2, false);
    assert_eq!(f.plant.restore(&bp), OK);
    assert_eq!(f.ctrl.restore(&bc), OK);
    f.t = t;
    assert_eq!(run(&mut f), a, "restored into fresh instances");
    // another FMU's state is refused
    assert_eq!(f.plant.restore(&bc), ERROR);
}

//! (1) Randomized call sequences over the exported C ABI of each FMU.
//!
//! A sequence (one u64 seed, reproducible forever) instantiates one FMU (after a few
//! refused instantiations), then makes 20-80 calls drawn from the whole API with valid and
//! hostile arguments, then checks recovery: fmi2Reset, a default run of two steps, finite
//! outputs, fmi2Terminate, fmi2FreeInstance. A shadow of the state machine (the layer's
//! masks and set permissions, `fmi2::state` / `fmi2::access`, whose cells the layer's own
//! tests check one by one) says which calls must be refused.
//!
//! Asserted on every call: the status is OK, Warning, Discard or Error (never Fatal, never
//! a value outside the enumeration); a call the shadow says is illegal returns fmi2Error;
//! every fmi2Error/fmi2Discard comes with a log line of that status (when the problem
//! categories are on) passed as the argument of a "%s" format; after an accepted call
//! in StepComplete/StepFailed/Terminated every Real reads back finite; no panic escapes
//! (it would abort the process); no call hangs (a watchdog aborts after 30 s, naming the
//! seed).
//!
//! Failing seeds are appended to `tests/robustness/regressions.txt` and replayed first.
//! CI: `cargo test -p robustness --release -- fuzz` (2,400 sequences).
//! Long: `RDMV_FUZZ_SEQUENCES=200000 RDMV_FUZZ_SEED=<any u64> cargo test -p robustness
//! --release -- fuzz --nocapture`.
use fmi2::access::{lookup, may_set};
use fmi2::state::{self as sm, State};
use model_description::{BaseType, Causality, Type};
use robustness::*;
use std::ffi::{c_void, CStr};
use std::os::raw::{c_char, c_int};
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::time::{Duration, Instant};

const DEFAULT_SEQUENCES: usize = 2400;
const DEFAULT_SEED: u64 = 0x5EED_0006;

fn regressions_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("regressions.txt")
}

fn regression_seeds() -> Vec<u64> {
    std::fs::read_to_string(regressions_path())
        .unwrap_or_default()
        .lines()
        .filter_map(|l| l.split('#').next().and_then(|s| s.trim().parse().ok()))
        .collect()
}

fn save_regression(seed: u64, why: &str) {
    use std::io::Write;
    if regression_seeds().contains(&seed) {
        return;
    }
    if let Ok(mut f) = std::fs::OpenOptions::new().create(true).append(true).open(regressions_path()) {
        let why: String = why.chars().take(160).filter(|c| *c != '\n').collect();
        let _ = writeln!(f, "{seed} # {why}");
    }
}

#[derive(Default, Debug, Clone)]
pub struct Stats {
    pub sequences: u64,
    pub calls: u64,
    pub refused: u64,
    pub discarded: u64,
    pub warnings: u64,
    pub steps_ok: u64,
}

impl Stats {
    fn add(&mut self, s: &Stats) {
        self.sequences += s.sequences;
        self.calls += s.calls;
        self.refused += s.refused;
        self.discarded += s.discarded;
        self.warnings += s.warnings;
        self.steps_ok += s.steps_ok;
    }
}

#[derive(Clone, Copy, Debug)]
struct Saved {
    state: State,
    time: f64,
    last_ok: f64,
    hostile: bool,
    crafted: bool,
    /// fmi2Terminated: false until a discard; after one, what its log line said ("the
    /// simulation cannot continue": true), or `None` where the discard category was off (the
    /// first status query then tells).
    terminated: Option<bool>,
}

impl Saved {
    /// A fresh (or reset) instance: Instantiated at t = 0, no discard yet.
    const INSTANTIATED: Saved = Saved {
        state: State::Instantiated,
        time: 0.0,
        last_ok: 0.0,
        hostile: false,
        crafted: false,
        terminated: Some(false),
    };
}

/// What the test knows about the instance.
#[derive(Clone, Copy, Debug)]
struct Shadow {
    s: Saved,
    err_on: bool,
    discard_on: bool,
    log_all: bool,
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Exp {
    Refuse,
    Accept,
    Exactly(St),
    Any,
}

impl Exp {
    /// Accepted if the call is legal, refused with fmi2Error if not.
    fn legal(legal: bool) -> Exp {
        if legal {
            Exp::Accept
        } else {
            Exp::Refuse
        }
    }
}

struct Seq {
    g: Gen,
    kind: Kind,
    inst: Inst,
    sh: Shadow,
    states: Vec<(*mut c_void, Saved)>,
    bufs: Vec<(Vec<u8>, Saved)>,
    trace: Vec<String>,
    stats: Stats,
    /// Probability that an argument is hostile (per sequence: 0.03, 0.1 or 0.3).
    bad: f64,
}

type R = Result<(), String>;

/// The start of one call: the shadow's state, the log's length (the call's records follow it),
/// the instance and its symbol table.
struct Call {
    state: State,
    before: usize,
    c: C,
    api: &'static Api,
}

macro_rules! ensure {
    ($c:expr, $($m:tt)*) => { if !$c { return Err(format!($($m)*)); } };
}

const REALS: [f64; 17] = [
    0.0,
    1.0,
    -1.0,
    1e6,
    -1e6,
    1e12,
    -1e12,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.5,
    -2.5,
];
const INTS: [c_int; 11] = [0, 1, 2, 3, 4, -1, 7, 100, i32::MAX, i32::MIN, 42];
const STEPS: [f64; 20] = [
    0.05,
    0.05,
    0.05,
    0.05,
    0.05,
    0.05,
    0.01,
    0.025,
    0.1,
    0.2,
    1.0,
    3.7,
    0.0,
    -0.05,
    -0.0,
    f64::NAN,
    f64::INFINITY,
    1e-300,
    5e-324,
    1e300,
];
const STARTS: [f64; 10] = [0.0, 0.0, 0.0, 10.5, -3.0, 1e6, 1e9, 1e300, f64::NAN, f64::NEG_INFINITY];

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl Seq {
    fn md(&self) -> &'static model_description::ModelDescription {
        self.kind.description()
    }

    /// The [`Call`] of the call about to be made.
    fn start(&self) -> Call {
        Call { state: self.sh.s.state, before: self.inst.log_len(), c: self.inst.c, api: self.inst.api }
    }

    /// One call that must be accepted, checked.
    fn accepted(&mut self, what: &str, call: impl FnOnce(&Inst) -> St) -> R {
        let before = self.inst.log_len();
        let st = call(&self.inst);
        self.check(what, st, Exp::Accept, before)
    }

    /// Checks one call's status against the expectation and the log, updates the shadow.
    fn check(&mut self, what: &str, st: St, exp: Exp, before: usize) -> R {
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
    fn check_in(&mut self, what: &str, st: St, legal: bool, before: usize) -> R {
        let what = format!("{what} in {:?}", self.sh.s.state);
        self.check(&what, st, Exp::legal(legal), before)
    }

    /// After an accepted call: the instance still answers, with finite values.
    fn probe(&mut self) -> R {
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

    fn random_vrs(&mut self, ty: BaseType) -> (Vec<u32>, bool) {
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

    fn settable(&self, vrs: &[u32], ty: BaseType) -> bool {
        sm::SET.contains(self.sh.s.state)
            && vrs
                .iter()
                .all(|r| lookup(self.md(), *r, ty).map(|v| may_set(v, self.sh.s.state).is_ok()).unwrap_or(false))
    }

    /// Marks the instance hostile if a parameter gets a value other than its start.
    fn note_params(&mut self, vrs: &[u32], differs: impl Fn(usize) -> bool) {
        for (k, r) in vrs.iter().enumerate() {
            if self.md().variables[*r as usize].causality == Causality::Parameter && differs(k) {
                self.sh.s.hostile = true;
            }
        }
    }

    /// A base type drawn with the weights of Real, Integer, Boolean, String.
    fn pick_type(&mut self, weights: [usize; 4]) -> BaseType {
        let types = [BaseType::Real, BaseType::Integer, BaseType::Boolean, BaseType::String];
        self.g.pick_weighted(&types.into_iter().zip(weights).collect::<Vec<_>>())
    }

    fn get_any(&mut self) -> R {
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

    fn set_any(&mut self) -> R {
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

    fn do_step(&mut self) -> R {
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

    fn lifecycle(&mut self) -> R {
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
    fn transition(&mut self, what: &str, st: St, exp: Exp, before: usize, to: State) -> R {
        self.check(what, st, exp, before)?;
        if st <= WARNING {
            self.sh.s.state = to;
        }
        Ok(())
    }

    /// Checks an fmi2SetupExperiment with startTime `t0`; accepted, the instance starts at `t0`
    /// (hostile beyond 1e8 s).
    fn setup_experiment_checked(&mut self, what: &str, st: St, legal: bool, t0: f64, before: usize) -> R {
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
    fn exit_initialization_expectation(&self, legal: bool) -> Exp {
        match (legal, self.sh.s.hostile || self.sh.s.crafted) {
            (false, _) => Exp::Refuse,
            (true, true) => Exp::Any,
            (true, false) => Exp::Accept,
        }
    }

    fn fmu_state(&mut self) -> R {
        let Call { state, before, c, api } = self.start();
        let legal_state = sm::GET_FMU_STATE.contains(state);
        let op = self.g.below(10);
        unsafe {
            match op {
                0 | 1 => {
                    // get: new, in place, or NULL argument
                    let mode = self.g.below(6);
                    if mode == 0 {
                        let st = (api.get_fmu_state)(c, std::ptr::null_mut());
                        return self.check("GetFMUstate(NULL)", st, Exp::Refuse, before);
                    }
                    if mode == 1 && !self.states.is_empty() {
                        let i = self.g.below(self.states.len());
                        let mut p = self.states[i].0;
                        let st = (api.get_fmu_state)(c, &mut p);
                        self.check_in("GetFMUstate(in place)", st, legal_state, before)?;
                        ensure!(p == self.states[i].0, "GetFMUstate in place moved the state");
                        if st <= WARNING {
                            self.states[i].1 = self.sh.s;
                        }
                        return Ok(());
                    }
                    let mut p: *mut c_void = std::ptr::null_mut();
                    let st = (api.get_fmu_state)(c, &mut p);
                    self.check_in("GetFMUstate", st, legal_state, before)?;
                    if st <= WARNING {
                        ensure!(!p.is_null(), "GetFMUstate: OK but NULL");
                        self.states.push((p, self.sh.s));
                    }
                }
                2 | 3 => {
                    // set: a live state, NULL, or a foreign pointer
                    let mut foreign = [0u64; 8];
                    let (p, saved) = match self.g.below(8) {
                        0 => (std::ptr::null_mut(), None),
                        1 => (foreign.as_mut_ptr() as *mut c_void, None),
                        _ if !self.states.is_empty() => {
                            let i = self.g.below(self.states.len());
                            (self.states[i].0, Some(self.states[i].1))
                        }
                        _ => (std::ptr::null_mut(), None),
                    };
                    let st = (api.set_fmu_state)(c, p);
                    let legal = legal_state && saved.is_some();
                    self.check_in(&format!("SetFMUstate({})", saved.map_or("bad", |_| "live")), st, legal, before)?;
                    if st <= WARNING {
                        self.sh.s = saved.expect("accepted only a live state");
                    }
                }
                4 => {
                    // free: a live state, a NULL state, a NULL argument
                    match self.g.below(5) {
                        0 => {
                            let st = (api.free_fmu_state)(c, std::ptr::null_mut());
                            self.check("FreeFMUstate(NULL)", st, Exp::Refuse, before)?;
                        }
                        1 => {
                            let mut p: *mut c_void = std::ptr::null_mut();
                            let st = (api.free_fmu_state)(c, &mut p);
                            self.check_in("FreeFMUstate(&NULL)", st, legal_state, before)?;
                        }
                        _ if !self.states.is_empty() => {
                            let i = self.g.below(self.states.len());
                            let mut p = self.states[i].0;
                            let st = (api.free_fmu_state)(c, &mut p);
                            self.check_in("FreeFMUstate(live)", st, legal_state, before)?;
                            if st <= WARNING {
                                ensure!(p.is_null(), "FreeFMUstate did not clear the pointer");
                                self.states.swap_remove(i);
                            }
                        }
                        _ => {}
                    }
                }
                5 | 6 => {
                    // size + serialize (exact, short, NULL buffer, NULL size)
                    let (p, saved) = if !self.states.is_empty() && self.g.chance(0.9) {
                        let i = self.g.below(self.states.len());
                        (self.states[i].0, Some(self.states[i].1))
                    } else {
                        (std::ptr::null_mut(), None)
                    };
                    if self.g.chance(0.05) {
                        let st = (api.serialized_fmu_state_size)(c, p, std::ptr::null_mut());
                        return self.check("SerializedFMUstateSize(size NULL)", st, Exp::Refuse, before);
                    }
                    let mut n = 0usize;
                    let st = (api.serialized_fmu_state_size)(c, p, &mut n);
                    let legal = legal_state && saved.is_some();
                    self.check_in("SerializedFMUstateSize", st, legal, before)?;
                    if st > WARNING {
                        return Ok(());
                    }
                    let before = self.inst.log_len();
                    let mode = self.g.below(8);
                    let size = if mode == 0 { n.saturating_sub(1 + self.g.below(n.max(1))) } else { n };
                    let mut buf = vec![0u8; n + 8];
                    let bp = if mode == 1 { std::ptr::null_mut() } else { buf.as_mut_ptr() as *mut c_char };
                    let st = (api.serialize_fmu_state)(c, p, bp, size);
                    let legal = mode > 1;
                    self.check(
                        &format!("SerializeFMUstate(size {size} of {n}, mode {mode})"),
                        st,
                        Exp::legal(legal),
                        before,
                    )?;
                    ensure!(buf[n..].iter().all(|b| *b == 0), "SerializeFMUstate wrote past the size it gave");
                    if st <= WARNING {
                        buf.truncate(n);
                        self.bufs.push((buf, saved.unwrap()));
                    }
                }
                _ => self.deserialize()?,
            }
        }
        Ok(())
    }

    unsafe fn deserialize(&mut self) -> R {
        let Call { state, before, c, api } = self.start();
        let legal_state = sm::DESERIALIZE_FMU_STATE.contains(state);
        let Some((good, saved)) = (!self.bufs.is_empty()).then(|| self.bufs[self.g.below(self.bufs.len())].clone())
        else {
            return Ok(());
        };
        let mut bytes = good.clone();
        // 0 intact, 1 truncated, 2 extended, 3 one byte flipped, 4 garbage, 5 empty, 6 NULL buffer,
        // 7 NULL FMUstate argument, 8 payload mutated with a recomputed checksum (may decode)
        let mode = self.g.below(10).min(9);
        let mut null_buf = false;
        let mut null_arg = false;
        match mode {
            1 => bytes.truncate(self.g.below(bytes.len())),
            2 => bytes.push(self.g.next_u64() as u8),
            3 => {
                let i = self.g.below(bytes.len());
                bytes[i] ^= 1 + self.g.below(255) as u8;
            }
            4 => {
                let n = self.g.below(200);
                bytes = (0..n).map(|_| self.g.next_u64() as u8).collect();
            }
            5 => bytes.clear(),
            6 => null_buf = true,
            7 => null_arg = true,
            8 | 9 if bytes.len() > 36 => {
                for _ in 0..1 + self.g.below(4) {
                    let i = 36 + self.g.below(bytes.len() - 36);
                    bytes[i] = self.g.next_u64() as u8;
                }
                let sum = fnv1a(&bytes[36..]);
                bytes[28..36].copy_from_slice(&sum.to_le_bytes());
            }
            _ => {}
        }
        let crafted = matches!(mode, 8 | 9) && bytes != good;
        let in_place = !self.states.is_empty() && self.g.chance(0.3);
        let idx = if in_place { self.g.below(self.states.len()) } else { 0 };
        let mut p: *mut c_void = if in_place { self.states[idx].0 } else { std::ptr::null_mut() };
        let bp = if null_buf { std::ptr::null() } else { bytes.as_ptr() as *const c_char };
        let arg = if null_arg { std::ptr::null_mut() } else { &mut p as *mut *mut c_void };
        let st = (api.deserialize_fmu_state)(c, bp, bytes.len(), arg);
        let exp = match (legal_state, mode) {
            (false, _) => Exp::Refuse,
            (true, 0) => Exp::Accept,
            (true, 8 | 9) if crafted => Exp::Any,
            (true, 8 | 9) => Exp::Accept,
            _ => Exp::Refuse,
        };
        self.check(
            &format!(
                "DeSerializeFMUstate(mode {mode}, {} of {} bytes, in_place {in_place}) in {state:?}",
                bytes.len(),
                good.len()
            ),
            st,
            exp,
            before,
        )?;
        if st <= WARNING {
            let s = Saved { crafted: saved.crafted || crafted, ..saved };
            if in_place {
                ensure!(p == self.states[idx].0, "DeSerializeFMUstate in place moved the state");
                self.states[idx].1 = s;
            } else {
                ensure!(!p.is_null(), "DeSerializeFMUstate: OK but NULL");
                self.states.push((p, s));
            }
        }
        Ok(())
    }

    fn logging(&mut self) -> R {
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

    fn status_queries(&mut self) -> R {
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

    fn unsupported(&mut self) -> R {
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
    fn bad_component(&mut self) -> R {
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

    fn one_call(&mut self) -> R {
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

    fn force_reset(&mut self) -> R {
        self.accepted("Reset (from Error)", |i| unsafe { (i.api.reset)(i.c) })?;
        self.sh.s = Saved::INSTANTIATED;
        Ok(())
    }

    fn lifecycle_progress(&mut self) -> R {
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
    fn recover(&mut self) -> R {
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

/// Instantiations that must return NULL (with a log line when there is a logger).
fn refused_instantiations(g: &mut Gen, kind: Kind, stats: &mut Stats) -> R {
    let api = kind.api();
    let env = Box::<Env>::default();
    let mut f = fmi2::ffi::fmi2CallbackFunctions::with_logger(logger(), &*env as *const Env as *mut c_void);
    let guid = kind.guid().as_ptr();
    let other = KINDS[(kind as usize + 1) % 3].guid().as_ptr();
    for _ in 0..g.below(3) {
        let case = g.below(7);
        let (name, ty, gd, fp): (*const c_char, c_int, *const c_char, *const fmi2::ffi::fmi2CallbackFunctions) =
            match case {
                0 => (std::ptr::null(), 1, guid, &f),
                1 => (c"".as_ptr(), 1, guid, &f),
                2 => (c"x".as_ptr(), 1, other, &f),
                // Model Exchange: refused by the controllers (Co-Simulation only); the plant has
                // it (tests/suite/model_exchange.rs), so there with another FMU's GUID
                3 => (c"x".as_ptr(), 0, if kind == Kind::Plant { other } else { guid }, &f),
                4 => (c"x".as_ptr(), 9, guid, &f),
                5 => (c"x".as_ptr(), 1, std::ptr::null(), &f),
                _ => (c"x".as_ptr(), 1, guid, std::ptr::null()),
            };
        let n0 = env.recs.lock().unwrap().len();
        let c = unsafe { (api.instantiate)(name, ty, gd, std::ptr::null(), fp, 0, g.below(2) as c_int) };
        stats.calls += 1;
        stats.refused += 1;
        ensure!(c.is_null(), "fmi2Instantiate case {case} must return NULL");
        if case < 6 {
            let recs = env.recs.lock().unwrap();
            ensure!(
                recs.len() > n0 && recs[n0..].iter().all(|r| r.format == "%s"),
                "refused fmi2Instantiate case {case} without a log line"
            );
        }
    }
    // no logger at all: NULL, and nothing to call
    f.logger = None;
    if g.chance(0.2) {
        let c = unsafe { (api.instantiate)(c"x".as_ptr(), 1, guid, std::ptr::null(), &f, 0, 1) };
        stats.calls += 1;
        stats.refused += 1;
        ensure!(c.is_null(), "fmi2Instantiate without a logger must return NULL");
    }
    let v = unsafe { CStr::from_ptr((api.get_version)()) };
    let p = unsafe { CStr::from_ptr((api.get_types_platform)()) };
    ensure!(v.to_bytes() == b"2.0" && p.to_bytes() == b"default", "version {v:?}, platform {p:?}");
    Ok(())
}

/// One sequence; its statistics, or the failure with the call trace.
pub fn run_sequence(seed: u64) -> Result<Stats, String> {
    let mut g = Gen(seed);
    let kind = KINDS[g.below(3)];
    let mut stats = Stats { sequences: 1, ..Stats::default() };
    refused_instantiations(&mut g, kind, &mut stats)?;
    let logging_on = g.chance(0.5);
    let inst = Inst::new(kind, "fuzz", logging_on).ok_or("fmi2Instantiate with valid arguments returned NULL")?;
    let len = 20 + g.below(60);
    let mut seq = Seq {
        g,
        kind,
        inst,
        sh: Shadow { s: Saved::INSTANTIATED, err_on: true, discard_on: true, log_all: logging_on },
        states: Vec::new(),
        bufs: Vec::new(),
        trace: Vec::new(),
        stats,
        bad: [0.03, 0.1, 0.3][(seed % 3) as usize],
    };
    let mut result = (0..len).try_for_each(|_| {
        let r = seq.one_call();
        // keep memory bounded with logging on
        if seq.inst.log_len() > 10_000 {
            seq.inst.take_log();
        }
        r
    });
    if result.is_ok() {
        result = seq.recover();
    }
    match result {
        Ok(()) => Ok(seq.stats),
        Err(e) => {
            // free what we hold anyway (the instance is freed on drop)
            for (mut p, _) in std::mem::take(&mut seq.states) {
                unsafe { (seq.inst.api.free_fmu_state)(seq.inst.c, &mut p) };
            }
            let tail: Vec<&String> = seq.trace.iter().rev().take(12).collect();
            Err(format!("{kind:?}: {e}\n  last calls (newest first): {tail:#?}"))
        }
    }
}

static CURRENT_SEED: AtomicU64 = AtomicU64::new(u64::MAX);
static CURRENT_START: AtomicU64 = AtomicU64::new(0);

/// Aborts the process if one sequence runs longer than `limit` (a hang in the FMU).
fn watchdog(limit: Duration) -> std::sync::Arc<std::sync::atomic::AtomicBool> {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let s2 = stop.clone();
    let t0 = Instant::now();
    std::thread::spawn(move || {
        while !s2.load(Relaxed) {
            std::thread::sleep(Duration::from_millis(200));
            let seed = CURRENT_SEED.load(Relaxed);
            let started = CURRENT_START.load(Relaxed);
            let now = t0.elapsed().as_millis() as u64;
            if seed != u64::MAX && now.saturating_sub(started) > limit.as_millis() as u64 {
                save_regression(seed, "hang: the sequence ran longer than the watchdog limit");
                eprintln!("fuzz: sequence with seed {seed} hangs (> {limit:?}); saved to regressions.txt; aborting");
                std::process::abort();
            }
        }
    });
    let _ = t0;
    stop
}

/// Runs `n` sequences from `base` (plus the regression seeds first); the stats.
pub fn run_many(base: u64, n: usize, watchdog_limit: Duration) -> Result<Stats, String> {
    let stop = watchdog(watchdog_limit);
    let clock = Instant::now();
    let mut total = Stats::default();
    let mut g = Gen(base);
    let seeds: Vec<u64> = regression_seeds().into_iter().chain((0..n).map(|_| g.next_u64())).collect();
    let mut failure = None;
    for seed in seeds {
        CURRENT_START.store(clock.elapsed().as_millis() as u64, Relaxed);
        CURRENT_SEED.store(seed, Relaxed);
        match run_sequence(seed) {
            Ok(s) => total.add(&s),
            Err(e) => {
                save_regression(seed, e.lines().next().unwrap_or(""));
                failure = Some(format!(
                    "seed {seed}: {e}\n(replay: the seed is in tests/robustness/regressions.txt and runs first)"
                ));
                break;
            }
        }
    }
    CURRENT_SEED.store(u64::MAX, Relaxed);
    stop.store(true, Relaxed);
    match failure {
        Some(f) => Err(f),
        None => Ok(total),
    }
}

#[test]
fn fuzz_call_sequences() {
    let _x = exclusive();
    let n = env_or("RDMV_FUZZ_SEQUENCES", DEFAULT_SEQUENCES);
    let base = env_or("RDMV_FUZZ_SEED", DEFAULT_SEED);
    let t = Instant::now();
    match run_many(base, n, Duration::from_secs(30)) {
        Ok(s) => println!(
            "fuzz: {} sequences, {} calls, {} refused (fmi2Error), {} discarded, {} warnings, {} accepted steps, base seed {base}, {:.1} s",
            s.sequences,
            s.calls,
            s.refused,
            s.discarded,
            s.warnings,
            s.steps_ok,
            t.elapsed().as_secs_f64()
        ),
        Err(e) => panic!("{e}"),
    }
}

/// FMU states across instances and FMUs: another FMU's state or buffer is refused with a
/// log line; another instance of the same FMU may take it (and continues bit for bit).
#[test]
fn fmu_states_across_instances_and_fmus() {
    let _x = exclusive();
    let insts: Vec<Inst> = KINDS.iter().map(|k| Inst::new(*k, "x", false).unwrap()).collect();
    let mut states = Vec::new();
    let mut bufs = Vec::new();
    for i in &insts {
        assert_eq!(i.init(0.0), OK);
        assert!(i.step(0.0, 0.05) <= WARNING);
        let mut s: *mut c_void = std::ptr::null_mut();
        unsafe { assert_eq!((i.api.get_fmu_state)(i.c, &mut s), OK) };
        states.push(s);
        bufs.push(i.serialize());
    }
    for (a, ia) in insts.iter().enumerate() {
        for b in 0..3 {
            if a == b {
                continue;
            }
            let n = ia.log_len();
            let st = unsafe { (ia.api.set_fmu_state)(ia.c, states[b]) };
            assert_eq!(st, ERROR, "{:?} took a {:?} state", ia.kind, insts[b].kind);
            assert_eq!(ia.restore(&bufs[b]), ERROR, "{:?} took a {:?} buffer", ia.kind, insts[b].kind);
            assert!(ia.recs_since(n).iter().filter(|r| r.status == ERROR).count() >= 2, "refusals without log lines");
            unsafe { assert_eq!((ia.api.reset)(ia.c), OK) };
        }
    }
    for (i, mut s) in insts.iter().zip(states) {
        // a second instance of the same FMU continues from the first one's state
        let twin = Inst::new(i.kind, "twin", false).unwrap();
        unsafe { assert_eq!((twin.api.set_fmu_state)(twin.c, s), OK) };
        let mut a = Inst::new(i.kind, "a", false).unwrap();
        unsafe { assert_eq!((a.api.set_fmu_state)(a.c, s), OK) };
        assert!(twin.step(0.05, 0.05) <= WARNING && a.step(0.05, 0.05) <= WARNING);
        let vrs: Vec<u32> = i
            .kind
            .description()
            .variables
            .iter()
            .filter(|v| v.base_type() == BaseType::Real && !is_wall_clock(&v.name))
            .map(|v| v.value_reference)
            .collect();
        let bits = |x: &Inst| x.get_reals(&vrs).1.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&twin), bits(&a));
        unsafe { assert_eq!((i.api.free_fmu_state)(i.c, &mut s), OK) };
        a = twin;
        drop(a);
    }
}

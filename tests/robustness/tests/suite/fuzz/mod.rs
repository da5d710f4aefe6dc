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
//!
//! By role: this module holds a sequence's shadow ([`Seq`]), the argument pools and the tests;
//! `checks` the check every call goes through and the drawing of arguments; `calls` the
//! getters, setters and steps; `lifecycle` the state transitions, the call mix and the
//! recovery; `fmu_state` the FMU-state calls; `queries` logging, status queries, unsupported
//! functions and foreign components; `run` the sequences, the watchdog and the runs of many.
use fmi2::state::State;
use model_description::BaseType;
use robustness::*;
use std::ffi::c_void;
use std::os::raw::c_int;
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

mod calls;
mod checks;
mod fmu_state;
mod lifecycle;
mod queries;
mod run;

pub use run::run_many;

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

//! (7) The same robustness checks on the FMI 3.0 libraries, through their `fmi3*` symbols
//! (the harness's second symbol table, `robustness::v3`): the exports, fuzzed call
//! sequences against a shadow of the FMI 3.0 state machine, memory (RSS over cycles, valgrind
//! memcheck of fuzzed sequences), threads, and FMU-state continuation; and the FMI 3.0 closed
//! loop equal to the FMI 2.0 one bit for bit.
//!
//! CI: `cargo test -p robustness --release -- fmi3`. Long:
//! `RDMV_FUZZ3_SEQUENCES=100000 RDMV_FUZZ_SEED=<u64> cargo test -p robustness --release -- fmi3_abi::fuzz --nocapture`.
//!
//! By role: this module holds the shadow, the statistics, a sequence's context (`Ctx`) and the
//! tests; `ctx` the check after every call and the Float64 setter; `ops` the call a sequence
//! draws; `run` the refused instantiations, one sequence and runs of many.
use fmi3::state::State;
use robustness::memory_checks::{cycles_keep_rss_flat, valgrind_cycles};
use robustness::v3::*;
use robustness::*;
use std::ffi::{c_void, CString};
use std::time::{Duration, Instant};

mod ctx;
mod ops;
mod run;

pub use run::run_many3;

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

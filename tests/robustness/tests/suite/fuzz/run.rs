//! Refused instantiations, one sequence, the watchdog and runs of many sequences.

use super::*;
use std::ffi::{c_void, CStr};
use std::os::raw::{c_char, c_int};
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::time::{Duration, Instant};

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

//! Refused instantiations, one FMI 3.0 sequence and runs of many.

use super::*;
use fmi3::state::State;
use std::ffi::{c_void, CString};
use std::time::{Duration, Instant};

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

//! The plant's Model Exchange interface under hostile importers (FMI 2.0 symbols, and the FMI
//! 3.0 ones in `fmi3_sequences`): fuzzed call sequences against the standard's state machine
//! (section 3.2.3; FMI 3.0 section 3.2) with valid and hostile arguments (wrong nx/ni, NULL
//! arrays, NaN/inf states and times, times before the start, states far outside the domain,
//! random inputs, FMU states of the other interface, NULL eventInfo), valgrind memcheck of a
//! share of them, and instances in threads equal to the serial run bit for bit.
//!
//! Asserted after every call: the status is one of the standard's and never Fatal; a call
//! outside its states is fmi2Error with a `"%s"` log line naming the state; every fmi2Error
//! and fmi2Discard is logged; an fmi2Error moves the instance to Error, from which only Reset,
//! SetFMUstate, FreeInstance, the getters and SetDebugLogging help; accepted state reads are
//! finite; a sequence ends with a reset and a clean integration.
use robustness::memory_checks::memcheck_under_valgrind;
use robustness::v3::*;
use robustness::*;
use std::ffi::c_void;
use std::os::raw::c_int;
use std::time::{Duration, Instant};

type C = *mut c_void;
type St = c_int;

/// The ten Model Exchange functions of the plant's library.
struct Me {
    _lib: libloading::Library,
    enter_event_mode: unsafe extern "C" fn(C) -> St,
    new_discrete_states: unsafe extern "C" fn(C, *mut [c_int; 5]) -> St,
    enter_continuous_time_mode: unsafe extern "C" fn(C) -> St,
    completed_integrator_step: unsafe extern "C" fn(C, c_int, *mut c_int, *mut c_int) -> St,
    set_time: unsafe extern "C" fn(C, f64) -> St,
    set_continuous_states: unsafe extern "C" fn(C, *const f64, usize) -> St,
    get_derivatives: unsafe extern "C" fn(C, *mut f64, usize) -> St,
    get_event_indicators: unsafe extern "C" fn(C, *mut f64, usize) -> St,
    get_continuous_states: unsafe extern "C" fn(C, *mut f64, usize) -> St,
    get_nominals: unsafe extern "C" fn(C, *mut f64, usize) -> St,
}

/// fmi2EventInfo as the C struct lays it out: five fmi2Booleans, then the fmi2Real.
#[repr(C)]
#[derive(Default, Clone, Copy)]
struct EventInfo {
    flags: [c_int; 5],
    next_event_time: f64,
}

fn me() -> &'static Me {
    static ME: std::sync::OnceLock<Me> = std::sync::OnceLock::new();
    ME.get_or_init(|| {
        let (path, lib) = open_library(Kind::Plant.lib_stem());
        unsafe {
            Me {
                enter_event_mode: symbol(&lib, &path, b"fmi2EnterEventMode\0"),
                new_discrete_states: symbol(&lib, &path, b"fmi2NewDiscreteStates\0"),
                enter_continuous_time_mode: symbol(&lib, &path, b"fmi2EnterContinuousTimeMode\0"),
                completed_integrator_step: symbol(&lib, &path, b"fmi2CompletedIntegratorStep\0"),
                set_time: symbol(&lib, &path, b"fmi2SetTime\0"),
                set_continuous_states: symbol(&lib, &path, b"fmi2SetContinuousStates\0"),
                get_derivatives: symbol(&lib, &path, b"fmi2GetDerivatives\0"),
                get_event_indicators: symbol(&lib, &path, b"fmi2GetEventIndicators\0"),
                get_continuous_states: symbol(&lib, &path, b"fmi2GetContinuousStates\0"),
                get_nominals: symbol(&lib, &path, b"fmi2GetNominalsOfContinuousStates\0"),
                _lib: lib,
            }
        }
    })
}

const NX: usize = 17;
const NZ: usize = 5;

/// A Model Exchange instance of the plant (fmuType 0), its callbacks and its log.
struct MeInst {
    api: &'static Api,
    c: C,
    env: Box<Env>,
    _functions: Box<fmi2::ffi::fmi2CallbackFunctions>,
}

impl MeInst {
    fn new(logging_on: bool) -> MeInst {
        let api = Kind::Plant.api();
        let env = Box::<Env>::default();
        let functions =
            Box::new(fmi2::ffi::fmi2CallbackFunctions::with_logger(logger(), &*env as *const Env as *mut c_void));
        let c = unsafe {
            (api.instantiate)(
                c"me".as_ptr(),
                0,
                Kind::Plant.guid().as_ptr(),
                c"file:///tmp".as_ptr(),
                &*functions,
                0,
                logging_on as c_int,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate(fmi2ModelExchange) returned NULL: {:?}", env.recs.lock().unwrap());
        MeInst { api, c, env, _functions: functions }
    }

    fn log_len(&self) -> usize {
        self.env.recs.lock().unwrap().len()
    }

    fn since(&self, n: usize) -> Vec<Rec> {
        recs_since(&self.env.recs, n)
    }

    /// Instantiated -> Event Mode, the initial event iteration, Continuous-Time Mode.
    fn start(&self) -> EventInfo {
        let m = me();
        let mut info = EventInfo::default();
        unsafe {
            assert_eq!((self.api.setup_experiment)(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((self.api.enter_initialization_mode)(self.c), OK);
            assert_eq!((self.api.exit_initialization_mode)(self.c), OK);
            assert_eq!((m.new_discrete_states)(self.c, &mut info as *mut EventInfo as *mut [c_int; 5]), OK);
            assert_eq!((m.enter_continuous_time_mode)(self.c), OK);
        }
        info
    }

    /// Explicit Euler at 5 ms for `steps` steps from t = 0 with the plant's time events, as
    /// fmpy's Euler runs it; the states at the end.
    fn euler(&self, steps: usize) -> Vec<f64> {
        let m = me();
        let mut info = self.start();
        let (mut x, mut dx) = ([0.0; NX], [0.0; NX]);
        let h = 5e-3;
        unsafe {
            assert_eq!((m.get_continuous_states)(self.c, x.as_mut_ptr(), NX), OK);
            for n in 0..steps {
                assert_eq!((m.get_derivatives)(self.c, dx.as_mut_ptr(), NX), OK);
                for (xi, d) in x.iter_mut().zip(dx) {
                    *xi += h * d;
                }
                let t = (n + 1) as f64 * h;
                assert_eq!((m.set_time)(self.c, t), OK);
                assert_eq!((m.set_continuous_states)(self.c, x.as_ptr(), NX), OK);
                let (mut e, mut term) = (0, 0);
                assert_eq!((m.completed_integrator_step)(self.c, 1, &mut e, &mut term), OK);
                assert_eq!(term, 0);
                if info.flags[4] != 0 && t >= info.next_event_time - 1e-12 {
                    assert_eq!((m.enter_event_mode)(self.c), OK);
                    assert_eq!((m.new_discrete_states)(self.c, &mut info as *mut EventInfo as *mut [c_int; 5]), OK);
                    assert_eq!((m.enter_continuous_time_mode)(self.c), OK);
                }
            }
        }
        x.to_vec()
    }
}

impl Drop for MeInst {
    fn drop(&mut self) {
        unsafe { (self.api.free_instance)(self.c) };
    }
}

/// The Model Exchange state machine as the fuzzer predicts it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum S {
    Instantiated,
    Init,
    Event,
    Continuous,
    Terminated,
    Error,
}

/// (name, states where allowed) of the calls the fuzzer makes, from the standard's table.
fn allowed(call: usize) -> (&'static str, &'static [S]) {
    use S::*;
    match call {
        0 => ("fmi2SetupExperiment", &[Instantiated]),
        1 => ("fmi2EnterInitializationMode", &[Instantiated]),
        2 => ("fmi2ExitInitializationMode", &[Init]),
        3 => ("fmi2EnterEventMode", &[Event, Continuous]),
        4 => ("fmi2NewDiscreteStates", &[Event]),
        5 => ("fmi2EnterContinuousTimeMode", &[Event]),
        6 => ("fmi2CompletedIntegratorStep", &[Continuous]),
        7 => ("fmi2SetTime", &[Event, Continuous]),
        8 => ("fmi2SetContinuousStates", &[Continuous]),
        9 => ("fmi2GetDerivatives", &[Event, Continuous, Terminated, Error]),
        10 => ("fmi2GetEventIndicators", &[Init, Event, Continuous, Terminated, Error]),
        11 => ("fmi2GetContinuousStates", &[Init, Event, Continuous, Terminated, Error]),
        12 => ("fmi2GetNominalsOfContinuousStates", &[Instantiated, Event, Continuous, Terminated, Error]),
        13 => ("fmi2Terminate", &[Event, Continuous]),
        14 => ("fmi2Reset", &[Instantiated, Init, Event, Continuous, Terminated, Error]),
        15 => ("fmi2SetReal", &[Instantiated, Init, Event, Continuous]),
        16 => ("fmi2GetReal", &[Init, Event, Continuous, Terminated, Error]),
        17 => ("fmi2DoStep", &[]),
        18 => ("fmi2GetFMUstate", &[Instantiated, Init, Event, Continuous, Terminated, Error]),
        _ => unreachable!(),
    }
}

const CALLS: usize = 19;

/// Hostile and valid Reals.
fn real(g: &mut Gen) -> f64 {
    *g.pick(&[0.0, 1.0, -1.0, 0.05, 1e-300, 1e300, -1e300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 150.0, 1e9])
}

#[derive(Default, Debug)]
struct Tally {
    sequences: usize,
    calls: usize,
    refused: usize,
    discards: usize,
    terminations: usize,
}

/// One fuzzed sequence (seed), checked call by call; Err names the seed, the call and why.
fn sequence(seed: u64, tally: &mut Tally) -> Result<(), String> {
    let m = me();
    let f = MeInst::new(seed.is_multiple_of(3));
    let api = f.api;
    let mut g = Gen(seed);
    let mut s = S::Instantiated;
    let inputs: Vec<u32> = fmu_plant::description::INPUTS.iter().map(|(n, _, _)| Kind::Plant.vr(n)).collect();
    let outputs = Kind::Plant.vrs_of(model_description::BaseType::Real);
    let max_link_angle = Kind::Plant.vr("max_link_angle");
    let mut state: *mut c_void = std::ptr::null_mut();
    for _ in 0..(20 + g.below(60)) {
        // half the calls follow the standard's path onwards (so that sequences get deep),
        // half are any call in any state
        let call = if g.chance(0.5) {
            match s {
                S::Instantiated => *g.pick(&[15, 0, 1]),
                S::Init => *g.pick(&[2, 16, 11]),
                S::Event => *g.pick(&[4, 5, 7]),
                S::Continuous => *g.pick(&[8, 8, 6, 9, 10, 7]),
                S::Terminated | S::Error => 14,
            }
        } else {
            g.below(CALLS)
        };
        let (name, ok_in) = allowed(call);
        let n0 = f.log_len();
        let nx = if g.chance(0.15) { *g.pick(&[0usize, 1, 16, 18, 1000]) } else { NX };
        let ni = if g.chance(0.15) { *g.pick(&[0usize, 4, 6, 99]) } else { NZ };
        let null = g.chance(0.08);
        let mut x = [0.0; NX + 1000];
        let mut info = EventInfo::default();
        let st = unsafe {
            match call {
                0 => (api.setup_experiment)(f.c, 0, 0.0, real(&mut g).clamp(-1e6, 1e6), 0, 0.0),
                1 => (api.enter_initialization_mode)(f.c),
                2 => (api.exit_initialization_mode)(f.c),
                3 => (m.enter_event_mode)(f.c),
                4 => (m.new_discrete_states)(
                    f.c,
                    if null { std::ptr::null_mut() } else { &mut info as *mut EventInfo as *mut [c_int; 5] },
                ),
                5 => (m.enter_continuous_time_mode)(f.c),
                6 => {
                    let (mut e, mut t) = (0, 0);
                    let st = (m.completed_integrator_step)(f.c, 1, &mut e, &mut t);
                    if st == OK && t != 0 {
                        tally.terminations += 1;
                    }
                    st
                }
                7 => (m.set_time)(f.c, if g.chance(0.5) { g.unit() * 10.0 } else { real(&mut g) }),
                8 => {
                    let mut v = [0.0; NX + 1000];
                    (m.get_continuous_states)(f.c, v.as_mut_ptr(), NX);
                    for xi in v.iter_mut().take(NX) {
                        if g.chance(0.2) {
                            *xi = real(&mut g);
                        } else {
                            *xi += 0.01 * (g.unit() - 0.5);
                        }
                    }
                    (m.set_continuous_states)(f.c, if null { std::ptr::null() } else { v.as_ptr() }, nx)
                }
                9 => (m.get_derivatives)(f.c, if null { std::ptr::null_mut() } else { x.as_mut_ptr() }, nx),
                10 => (m.get_event_indicators)(f.c, if null { std::ptr::null_mut() } else { x.as_mut_ptr() }, ni),
                11 => (m.get_continuous_states)(f.c, if null { std::ptr::null_mut() } else { x.as_mut_ptr() }, nx),
                12 => (m.get_nominals)(f.c, if null { std::ptr::null_mut() } else { x.as_mut_ptr() }, nx),
                13 => (api.terminate)(f.c),
                14 => (api.reset)(f.c),
                15 if g.chance(0.3) => {
                    // a narrow domain (a fixed parameter: before initialization only), so that
                    // perturbed states cross its boundary and the plant asks to terminate
                    (api.set_real)(f.c, [max_link_angle].as_ptr(), 1, [1e-3].as_ptr())
                }
                15 => {
                    let vr = *g.pick(&inputs);
                    (api.set_real)(f.c, [vr].as_ptr(), 1, [real(&mut g) * g.unit()].as_ptr())
                }
                16 => {
                    let vr = *g.pick(&outputs);
                    (api.get_real)(f.c, [vr].as_ptr(), 1, x.as_mut_ptr())
                }
                17 => (api.do_step)(f.c, 0.0, 0.05, 1),
                18 => {
                    if state.is_null() {
                        (api.get_fmu_state)(f.c, &mut state)
                    } else {
                        let st = (api.set_fmu_state)(f.c, state);
                        if st == OK {
                            // restored: the state machine is where the state was taken
                            s = S::Instantiated;
                            if (api.free_fmu_state)(f.c, &mut state) != OK {
                                return Err(format!("seed {seed}: fmi2FreeFMUstate refused"));
                            }
                            // unknown state of the machine: reset to know it again
                            let r = (api.reset)(f.c);
                            if r != OK {
                                return Err(format!("seed {seed}: reset after a restore returned {r}"));
                            }
                        }
                        st
                    }
                }
                _ => unreachable!(),
            }
        };
        tally.calls += 1;
        let recs = f.since(n0);
        if !(0..=3).contains(&st) {
            return Err(format!("seed {seed}: {name} returned {st} (Fatal or outside fmi2Status)"));
        }
        for r in &recs {
            if r.format != "%s" {
                return Err(format!("seed {seed}: {name} logged with format {:?}", r.format));
            }
        }
        if st >= DISCARD && !recs.iter().any(|r| r.status == st) {
            return Err(format!("seed {seed}: {name} returned {st} without a log line of that status: {recs:?}"));
        }
        let in_state = ok_in.contains(&s);
        if !in_state {
            if st != ERROR {
                return Err(format!("seed {seed}: {name} in {s:?} returned {st}, expected fmi2Error"));
            }
            let expected = if call == 17 { "a Co-Simulation function" } else { "not allowed in state" };
            if !recs.iter().any(|r| r.message.contains(expected)) {
                return Err(format!("seed {seed}: {name} in {s:?} refused without saying why: {recs:?}"));
            }
        }
        if st == ERROR {
            tally.refused += 1;
            s = S::Error;
            continue;
        }
        if st == DISCARD {
            tally.discards += 1;
            continue;
        }
        if call == 4 && info.flags[1] != 0 {
            tally.terminations += 1;
        }
        s = match (call, s) {
            (1, _) => S::Init,
            (2, _) => S::Event,
            (3, _) => S::Event,
            (5, _) => S::Continuous,
            (13, _) => S::Terminated,
            (14, _) => S::Instantiated,
            (_, s) => s,
        };
        if call == 11 && in_state && !x[..NX].iter().all(|v| v.is_finite()) {
            return Err(format!("seed {seed}: fmi2GetContinuousStates accepted but not finite: {:?}", &x[..NX]));
        }
    }
    if !state.is_null() {
        unsafe { (api.free_fmu_state)(f.c, &mut state) };
    }
    // a clean run after a reset
    unsafe {
        if (api.reset)(f.c) != OK {
            return Err(format!("seed {seed}: the final fmi2Reset failed"));
        }
    }
    let x = f.euler(20);
    if !x.iter().all(|v| v.is_finite()) {
        return Err(format!("seed {seed}: the clean run after reset is not finite"));
    }
    tally.sequences += 1;
    Ok(())
}

fn run(base: u64, n: usize) -> Result<Tally, String> {
    let mut tally = Tally::default();
    for i in 0..n as u64 {
        let seed = base.wrapping_add(i.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| sequence(seed, &mut tally)));
        match r {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(e),
            Err(_) => return Err(format!("seed {seed}: the test panicked")),
        }
    }
    Ok(tally)
}

#[test]
fn fuzzed_model_exchange_sequences() {
    let n = env_or("RDMV_FUZZ_ME_SEQUENCES", 1500);
    let base = env_or("RDMV_FUZZ_SEED", 0x00ED_0ACE_2026);
    let t = Instant::now();
    let tally = run(base, n).unwrap_or_else(|e| panic!("{e}"));
    println!(
        "Model Exchange fuzz: {} sequences, {} calls, {} refused with fmi2Error, {} fmi2Discard, {} terminateSimulation, {:.1} s",
        tally.sequences,
        tally.calls,
        tally.refused,
        tally.discards,
        tally.terminations,
        t.elapsed().as_secs_f64()
    );
    assert_eq!(tally.sequences, n);
    assert!(tally.refused > n, "the fuzzer reaches refusals");
    assert!(tally.terminations > 0, "the fuzzer reaches the domain's boundaries");
}

#[test]
fn instances_in_threads_equal_the_serial_run() {
    let serial = MeInst::new(false).euler(400);
    let handles: Vec<_> = (0..8).map(|_| std::thread::spawn(|| MeInst::new(false).euler(400))).collect();
    for h in handles {
        let x = h.join().expect("thread");
        assert_eq!(
            x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            serial.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
    // and beside Co-Simulation instances of the same library
    let cs = std::thread::spawn(|| {
        let p = Inst::new(Kind::Plant, "cs", false).expect("instantiate");
        assert_eq!(p.init(0.0), OK);
        for k in 0..40 {
            assert_eq!(p.step(k as f64 * 0.05, 0.05), OK);
        }
    });
    let x = MeInst::new(false).euler(400);
    cs.join().unwrap();
    assert_eq!(x, serial);
}

#[test]
fn a_state_beyond_the_domain_ends_the_run_with_the_reason() {
    let f = MeInst::new(false);
    let m = me();
    f.start();
    let mut x = [0.0; NX];
    unsafe {
        assert_eq!((m.get_continuous_states)(f.c, x.as_mut_ptr(), NX), OK);
        x[13] = 1.31; // phi beyond max_link_angle = 1.3
        assert_eq!((m.set_continuous_states)(f.c, x.as_ptr(), NX), OK);
        let mut z = [0.0; NZ];
        assert_eq!((m.get_event_indicators)(f.c, z.as_mut_ptr(), NZ), OK);
        assert!(z[0] < 0.0, "{z:?}");
        let (mut e, mut t) = (0, 0);
        let n0 = f.log_len();
        assert_eq!((m.completed_integrator_step)(f.c, 1, &mut e, &mut t), OK);
        assert_eq!(t, 1);
        let recs = f.since(n0);
        assert!(
            recs.iter().any(|r| r.status == WARNING
                && r.message.contains("terminateSimulation = true")
                && r.message.contains("beyond max_link_angle = 1.3")),
            "{recs:?}"
        );
        let n0 = f.log_len();
        assert_eq!((m.set_time)(f.c, 1.0), ERROR);
        assert!(f.since(n0).iter().any(|r| r.message.contains("the simulation cannot continue")));
    }
}

#[test]
fn fmi3_model_exchange_sequences() {
    // the FMI 3.0 symbols of the same library: a shorter fuzz of the Model Exchange calls
    let api = Kind::Plant.api3();
    let tok = Kind::Plant.token();
    let mut g = Gen(0x3E3E);
    let mut calls = 0;
    for _ in 0..300 {
        let env = Box::<Env3>::default();
        let c = unsafe {
            (api.instantiate_me)(
                c"me3".as_ptr(),
                tok.as_ptr(),
                std::ptr::null(),
                false,
                true,
                &*env as *const Env3 as *mut c_void,
                Some(recorder3),
            )
        };
        assert!(!c.is_null());
        for _ in 0..(10 + g.below(40)) {
            let n0 = env.recs.lock().unwrap().len();
            let mut buf = [0.0; 64];
            let n = if g.chance(0.2) { g.below(30) } else { NX };
            let st = unsafe {
                match g.below(12) {
                    0 => (api.enter_initialization_mode)(c, false, 0.0, 0.0, g.chance(0.3), 10.0),
                    1 => (api.exit_initialization_mode)(c),
                    2 => (api.enter_event_mode)(c),
                    3 => {
                        let (mut a, mut b, mut d, mut e, mut f) = (false, false, false, false, false);
                        let mut t = 0.0;
                        (api.update_discrete_states)(c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut t)
                    }
                    4 => (api.enter_continuous_time_mode)(c),
                    5 => (api.set_time)(c, real(&mut g)),
                    6 => {
                        (api.get_continuous_states)(c, buf.as_mut_ptr(), NX);
                        if g.chance(0.3) {
                            buf[g.below(NX)] = real(&mut g);
                        }
                        (api.set_continuous_states)(c, buf.as_ptr(), n)
                    }
                    7 => (api.get_continuous_state_derivatives)(c, buf.as_mut_ptr(), n),
                    8 => (api.get_event_indicators)(c, buf.as_mut_ptr(), if n == NX { NZ } else { n }),
                    9 => {
                        let (mut a, mut b) = (false, false);
                        (api.completed_integrator_step)(c, true, &mut a, &mut b)
                    }
                    10 => (api.terminate)(c),
                    _ => (api.reset)(c),
                }
            };
            calls += 1;
            assert!((0..=3).contains(&st), "fmi3 Model Exchange call returned {st}");
            if st >= 2 {
                let recs = env.recs.lock().unwrap();
                assert!(recs[n0..].iter().any(|r| r.status == st), "status {st} without its log line");
            }
        }
        unsafe { (api.free_instance)(c) };
    }
    println!("FMI 3.0 Model Exchange fuzz: 300 sequences, {calls} calls");
}

#[test]
fn memcheck_model_exchange_under_valgrind() {
    memcheck_under_valgrind("Model Exchange memcheck", "model_exchange::valgrind_me_child", "valgrind me child");
}

#[test]
#[ignore]
fn valgrind_me_child() {
    let n = env_or("RDMV_VALGRIND_SEQUENCES", 40);
    let t = run(0x0BAD_CAFE, n).unwrap_or_else(|e| panic!("{e}"));
    println!("valgrind me child: {} sequences, {} calls, {} refused", t.sequences, t.calls, t.refused);
}

#[test]
fn a_time_far_past_the_time_events_ends_the_run_promptly() {
    // found by the fuzzer: fmi2SetTime(1e300) then fmi2NewDiscreteStates drew noise period after
    // period and never returned; the plant now says why it cannot go on
    for t in [1e300, 1e6] {
        let f = MeInst::new(false);
        let m = me();
        f.start();
        let started = Instant::now();
        let mut info = EventInfo::default();
        unsafe {
            assert_eq!((m.set_time)(f.c, t), OK);
            assert_eq!((m.enter_event_mode)(f.c), OK);
            let n0 = f.log_len();
            assert_eq!((m.new_discrete_states)(f.c, &mut info as *mut EventInfo as *mut [c_int; 5]), OK);
            assert_eq!(info.flags[1], 1, "terminateSimulation");
            assert!(f.since(n0).iter().any(|r| r.status == WARNING
                && (r.message.contains("did not stop at the time events")
                    || r.message.contains("disturbance periods"))));
        }
        assert!(started.elapsed() < Duration::from_secs(2), "t = {t}: {:?}", started.elapsed());
    }
}

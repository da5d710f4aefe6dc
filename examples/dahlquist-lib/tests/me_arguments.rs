//! Bad arguments and misbehaviour in Model Exchange (FMI 2.0): every refusal is fmi2Error (or
//! fmi2Discard where the standard asks for a shorter step) with the reason logged, values
//! unchanged; panics are contained; the end of a simulation is kept.
mod common;
use common::*;
use dahlquist::description::vr;
use dahlquist_lib::*;
use fmi2::ffi::fmi2Status::*;
use fmi2::ffi::*;

fn continuous_time(f: &Fmu) {
    assert_eq!(f.setup(0.0), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    let mut info = fmi2EventInfo::default();
    assert_eq!(unsafe { fmi2NewDiscreteStates(f.c, &mut info) }, fmi2OK);
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    f.clear_logs();
}

fn states(f: &Fmu) -> Vec<f64> {
    let mut x = [0.0];
    assert_eq!(unsafe { fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 1) }, fmi2OK);
    x.to_vec()
}

#[test]
fn array_lengths_and_null_arrays_are_refused() {
    type Call = fn(&Fmu) -> fmi2Status;
    let cases: [(&str, Call, &str); 6] = [
        ("set nx", |f| unsafe { fmi2SetContinuousStates(f.c, [1.0, 2.0].as_ptr(), 2) }, "nx = 2, but the FMU has 1"),
        ("get nx", |f| unsafe { fmi2GetDerivatives(f.c, [0.0; 3].as_mut_ptr(), 3) }, "nx = 3, but the FMU has 1"),
        ("ni", |f| unsafe { fmi2GetEventIndicators(f.c, [0.0; 2].as_mut_ptr(), 2) }, "ni = 2, but the FMU has 1"),
        ("null x", |f| unsafe { fmi2SetContinuousStates(f.c, std::ptr::null(), 1) }, "argument x is NULL but nx = 1"),
        ("null dx", |f| unsafe { fmi2GetDerivatives(f.c, std::ptr::null_mut(), 1) }, "argument derivatives is NULL"),
        ("null info", |f| unsafe { fmi2NewDiscreteStates(f.c, std::ptr::null_mut()) }, "not allowed in state"),
    ];
    for (what, call, text) in cases {
        let f = Fmu::new_model_exchange(false);
        continuous_time(&f);
        f.assert_refused(call(&f), text);
        assert!(f.logged(text), "{what}");
    }
    let f = Fmu::new_model_exchange(false);
    assert_eq!(f.setup(0.0), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    f.assert_refused(unsafe { fmi2NewDiscreteStates(f.c, std::ptr::null_mut()) }, "argument eventInfo is NULL");
}

#[test]
fn non_finite_states_and_times_are_refused_unchanged() {
    for bad in [f64::NAN, f64::INFINITY] {
        let f = Fmu::new_model_exchange(false);
        continuous_time(&f);
        let before = states(&f);
        f.assert_refused(unsafe { fmi2SetContinuousStates(f.c, [bad].as_ptr(), 1) }, "x[0] (\"x\")");
        assert!(f.logged("is not finite; states unchanged"));
        assert_eq!(states(&f), before);
        let f = Fmu::new_model_exchange(false);
        continuous_time(&f);
        f.assert_refused(unsafe { fmi2SetTime(f.c, bad) }, "is not finite");
    }
    let f = Fmu::new_model_exchange(false);
    continuous_time(&f);
    f.assert_refused(unsafe { fmi2SetTime(f.c, -1.0) }, "before the start time 0");
}

#[test]
fn a_non_finite_derivative_is_a_discard_with_the_reason_and_the_solver_may_go_on() {
    let f = Fmu::new_model_exchange(false);
    assert_eq!(f.set_real(&[vr::K], &[1e308]), fmi2OK);
    continuous_time(&f);
    assert_eq!(unsafe { fmi2SetContinuousStates(f.c, [10.0].as_ptr(), 1) }, fmi2OK);
    let mut dx = [0.0];
    assert_eq!(unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 1) }, fmi2Discard);
    assert!(f.logs().iter().any(|r| r.status == fmi2Discard
        && r.category == "logStatusDiscard"
        && r.message.contains("the derivative of x[0] (\"x\") is -inf")
        && r.message.contains("retry with a shorter step")));
    // a shorter step: a smaller state, and the model evaluates
    assert_eq!(unsafe { fmi2SetContinuousStates(f.c, [1e-10].as_ptr(), 1) }, fmi2OK);
    assert_eq!(unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 1) }, fmi2OK);
}

#[test]
fn set_permissions_in_continuous_time_mode() {
    let f = Fmu::new_model_exchange(false);
    continuous_time(&f);
    assert_eq!(f.set_real(&[vr::U], &[0.3]), fmi2OK); // continuous input
    f.assert_refused(f.set_real(&[vr::K], &[2.0]), "may not be set in state ContinuousTimeMode");
    let f = Fmu::new_model_exchange(false);
    continuous_time(&f);
    f.assert_refused(f.set_integer(&[vr::LOG_EVERY], &[3]), "fmi2SetInteger: not allowed in state ContinuousTimeMode");
    // in Event Mode a tunable parameter may change
    let f = Fmu::new_model_exchange(false);
    continuous_time(&f);
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, fmi2OK);
    assert_eq!(f.set_real(&[vr::K], &[2.0]), fmi2OK);
    assert_eq!(f.get_real(&[vr::DER_X]).unwrap(), vec![-2.0]);
}

#[test]
fn a_panic_in_the_derivatives_is_contained_and_reset_recovers() {
    let f = Fmu::new_model_exchange(false);
    continuous_time(&f);
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, fmi2OK);
    assert_eq!(f.set_boolean(&[vr::PANIC_ON_STEP], &[true]), fmi2OK);
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    let mut dx = [0.0];
    f.assert_refused(unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 1) }, "internal error (panic: panicOnStep");
    f.assert_refused(unsafe { fmi2SetTime(f.c, 0.1) }, "not allowed in state Error");
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    continuous_time(&f);
    assert_eq!(unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 1) }, fmi2OK);
}

#[test]
fn terminate_simulation_is_logged_and_kept() {
    let f = Fmu::new_model_exchange(false);
    assert_eq!(f.set_boolean(&[vr::TERMINATE_AT_LEVEL], &[true]), fmi2OK);
    continuous_time(&f);
    // the solver found the root of z = x - 0.5 at t = ln 2
    let t = std::f64::consts::LN_2;
    assert_eq!(unsafe { fmi2SetTime(f.c, t) }, fmi2OK);
    assert_eq!(unsafe { fmi2SetContinuousStates(f.c, [0.5].as_ptr(), 1) }, fmi2OK);
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, fmi2OK);
    let mut info = fmi2EventInfo::default();
    assert_eq!(unsafe { fmi2NewDiscreteStates(f.c, &mut info) }, fmi2OK);
    assert_eq!(info.terminateSimulation, 1);
    // logged whatever loggingOn says (logStatusWarning)
    assert!(f.logs().iter().any(|r| r.status == fmi2Warning
        && r.message.contains("fmi2NewDiscreteStates: terminateSimulation = true at t = 0.69")
        && r.message.contains("reached the level 0.5")));
    // the simulation cannot go on: refused, saying why; the FMU state carries it
    let s = f.get_state();
    f.assert_refused(unsafe { fmi2EnterContinuousTimeMode(f.c) }, "the simulation cannot continue (x = 0.5 reached");
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, fmi2OK);
    assert_eq!(unsafe { fmi2NewDiscreteStates(f.c, &mut info) }, fmi2OK);
    assert_eq!(info.terminateSimulation, 1);
    assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2OK);
    assert!(f.get_real(&[vr::X]).is_ok());
    f.free_state(s);
    // Reset clears it
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    continuous_time(&f);
}

#[test]
fn the_fmu_state_restores_a_model_exchange_instance_bit_for_bit() {
    let f = Fmu::new_model_exchange(false);
    continuous_time(&f);
    assert_eq!(unsafe { fmi2SetTime(f.c, 0.3) }, fmi2OK);
    assert_eq!(unsafe { fmi2SetContinuousStates(f.c, [0.123456789].as_ptr(), 1) }, fmi2OK);
    let s = f.get_state();
    let bytes = f.serialize(s);
    let before = f.get_real(&[vr::X, vr::DER_X, vr::Z, vr::TIME]).unwrap();
    assert_eq!(unsafe { fmi2SetTime(f.c, 0.9) }, fmi2OK);
    assert_eq!(unsafe { fmi2SetContinuousStates(f.c, [0.9].as_ptr(), 1) }, fmi2OK);
    let other = Fmu::new_model_exchange(false);
    let (st, s2) = other.deserialize(&bytes);
    assert_eq!(st, fmi2OK);
    assert_eq!(unsafe { fmi2SetFMUstate(other.c, s2) }, fmi2OK);
    let after = other.get_real(&[vr::X, vr::DER_X, vr::Z, vr::TIME]).unwrap();
    assert_eq!(
        before.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        after.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    // Continuous-Time Mode was restored with it
    assert_eq!(unsafe { fmi2SetContinuousStates(other.c, [0.2].as_ptr(), 1) }, fmi2OK);
    other.free_state(s2);
    f.free_state(s);
}

#[test]
fn a_state_of_the_other_interface_is_refused() {
    let cs = Fmu::new(false);
    cs.init(0.0);
    let s = cs.get_state();
    let me = Fmu::new_model_exchange(false);
    continuous_time(&me);
    me.assert_refused(
        unsafe { fmi2SetFMUstate(me.c, s) },
        "taken in state StepComplete, which a Model Exchange instance has not",
    );
    let (st, _) = me.deserialize(&cs.serialize(s));
    assert_eq!(st, fmi2Error);
    cs.free_state(s);
    let me = Fmu::new_model_exchange(false);
    continuous_time(&me);
    let s = me.get_state();
    let cs = Fmu::new(false);
    cs.assert_refused(
        unsafe { fmi2SetFMUstate(cs.c, s) },
        "taken in state ContinuousTimeMode, which a Co-Simulation instance has not",
    );
    me.free_state(s);
}

#[test]
fn instances_of_both_interfaces_live_side_by_side_in_threads() {
    let handles: Vec<_> = (0..8)
        .map(|i| {
            std::thread::spawn(move || {
                let f = if i % 2 == 0 { Fmu::new_model_exchange(false) } else { Fmu::new(false) };
                if i % 2 == 0 {
                    continuous_time(&f);
                    // explicit Euler by hand, 1000 steps of 1 ms: x(1) ~ e^-1
                    let mut x = [1.0];
                    let mut dx = [0.0];
                    for n in 0..1000 {
                        unsafe {
                            assert_eq!(fmi2SetTime(f.c, n as f64 * 1e-3), fmi2OK);
                            assert_eq!(fmi2SetContinuousStates(f.c, x.as_ptr(), 1), fmi2OK);
                            assert_eq!(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 1), fmi2OK);
                        }
                        x[0] += 1e-3 * dx[0];
                    }
                    assert!((x[0] - (-1.0f64).exp()).abs() < 1e-3);
                } else {
                    f.init(0.0);
                    for n in 0..100 {
                        assert_eq!(f.step(n as f64 * 0.01, 0.01), fmi2OK);
                    }
                }
            })
        })
        .collect();
    for h in handles {
        h.join().unwrap();
    }
}

//! Closed loop rdmv_plant::Plant + Controller, 150 s at T = 0.05 s (Section 4): the Section 4
//! metrics against the bounds of issue 5 and beside the paper's Tables 7 and 8.
//! The full study runs in release (`cargo test --release -p rdmv-control`): in a debug build it
//! is ignored, and a 30 s NoOcdRan run checks the loop instead.

mod common;

use common::{run, run_plant, Metrics};
use rdmv_control::{ControlParams, Variant};
use rdmv_plant::{Case, PlantParams};

fn show(v: Variant, case: Case, seed: u64, m: &Metrics) {
    println!(
        "{v:?} {:9} seed {seed}: path {:.4}/{:.4} sink {:.4}/{:.4} sync {:.4}/{:.4} fallbacks {}",
        case.name(), m.path.0, m.path.1, m.sink.0, m.sink.1, m.sync.0, m.sync.1, m.fallbacks
    );
    assert!(m.error.is_none(), "{:?}", m.error);
}

#[test]
fn short_noocdran_loop_tracks() {
    let m = run(Variant::Lmpc, Case::NoOcdRan, 1, 30.0, ControlParams::defaults(Variant::Lmpc));
    show(Variant::Lmpc, Case::NoOcdRan, 1, &m);
    assert_eq!(m.fallbacks, 0);
    assert!(m.path.0 <= 0.005 && m.path.1 <= 0.02, "{m:?}");
    assert!(m.sink.1 <= 0.02 && m.sync.1 <= 0.02, "{m:?}");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "150 s x 12 runs: run with cargo test --release")]
fn paper_scenario_lmpc_vs_mpc() {
    println!("paper Tables 7/8: LMPC path 0.01/0.02 sink 0.01/0.02 sync <0.01/0.01 | MPC path 0.09/0.26 sink 0.02/0.04 sync 0.08/0.24");
    let lp = ControlParams::defaults(Variant::Lmpc);
    let mp = ControlParams::defaults(Variant::Mpc);
    // NoOcdRan: essentially zero (issue 5: path average at most 0.005 m)
    let m0 = run(Variant::Lmpc, Case::NoOcdRan, 1, 150.0, lp.clone());
    show(Variant::Lmpc, Case::NoOcdRan, 1, &m0);
    assert!(m0.path.0 <= 0.005, "NoOcdRan path avg {}", m0.path.0);
    let mm0 = run(Variant::Mpc, Case::NoOcdRan, 1, 150.0, mp.clone());
    show(Variant::Mpc, Case::NoOcdRan, 1, &mm0);
    let mut failures = Vec::new();
    for seed in 1..=5 {
        let l = run(Variant::Lmpc, Case::OcdRan, seed, 150.0, lp.clone());
        show(Variant::Lmpc, Case::OcdRan, seed, &l);
        let m = run(Variant::Mpc, Case::OcdRan, seed, 150.0, mp.clone());
        show(Variant::Mpc, Case::OcdRan, seed, &m);
        let checks = [
            ("LMPC path avg <= 0.02", l.path.0 <= 0.02),
            ("LMPC path max <= 0.05", l.path.1 <= 0.05),
            ("LMPC sinkage avg <= 0.01", l.sink.0 <= 0.01),
            ("LMPC sinkage max <= 0.02", l.sink.1 <= 0.02),
            ("LMPC sync avg <= 0.01", l.sync.0 <= 0.01),
            ("LMPC sync max <= 0.02", l.sync.1 <= 0.02),
            ("MPC path avg >= 3 x LMPC", m.path.0 >= 3.0 * l.path.0),
            ("MPC sync avg >= 3 x LMPC", m.sync.0 >= 3.0 * l.sync.0),
            ("no fallback", l.fallbacks == 0 && m.fallbacks == 0),
        ];
        for (name, ok) in checks {
            if !ok {
                failures.push(format!("seed {seed}: {name}"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "150 s x 12 runs: run with cargo test --release")]
fn heave_control_holds_the_sinkage_the_plastic_sediment_does_not() {
    // issue 10: under the default (plastic) soil closure the sediment does not hold the sinkage:
    // with the HROV's heave thrust frozen at its trim the sinkage drifts by centimetres under
    // eq. 76's heave current and noise; the LMPC's heave control holds it. Under the elastic
    // closure the soil spring holds it either way (printed for comparison).
    println!("paper Table 8 sinkage avg/max: LMPC 0.01/0.02, MPC 0.02/0.04");
    let lp = ControlParams::defaults(Variant::Lmpc);
    let plastic = PlantParams::default();
    assert_eq!(plastic.soil_closure, 1.0);
    let mut elastic = PlantParams::default();
    elastic.soil_closure = 0.0;
    let mut failures = Vec::new();
    for seed in 1..=5 {
        let c = run_plant(Variant::Lmpc, Case::OcdRan, seed, 150.0, lp.clone(), false, plastic.clone(), false);
        let f = run_plant(Variant::Lmpc, Case::OcdRan, seed, 150.0, lp.clone(), false, plastic.clone(), true);
        assert!(c.error.is_none() && f.error.is_none(), "{:?} {:?}", c.error, f.error);
        println!(
            "plastic, seed {seed}: sinkage controlled {:.4}/{:.4} m, FZ frozen at trim {:.4}/{:.4} m (ratio {:.0}x)",
            c.sink.0, c.sink.1, f.sink.0, f.sink.1, f.sink.0 / c.sink.0.max(1e-12)
        );
        if !(f.sink.0 >= 0.005 && f.sink.0 >= 10.0 * c.sink.0) {
            failures.push(format!("seed {seed}: frozen {:.4} vs controlled {:.4}", f.sink.0, c.sink.0));
        }
        if !(c.sink.0 <= 0.02 && c.sink.1 <= 0.04) {
            failures.push(format!("seed {seed}: LMPC sinkage {:.4}/{:.4} above 0.02/0.04", c.sink.0, c.sink.1));
        }
    }
    let c = run_plant(Variant::Lmpc, Case::OcdRan, 1, 150.0, lp.clone(), false, elastic.clone(), false);
    let f = run_plant(Variant::Lmpc, Case::OcdRan, 1, 150.0, lp, false, elastic, true);
    println!(
        "elastic, seed 1: sinkage controlled {:.4}/{:.4} m, FZ frozen at trim {:.4}/{:.4} m (the soil spring holds it)",
        c.sink.0, c.sink.1, f.sink.0, f.sink.1
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

//! (5) Determinism: the same parameters and seed give bit-identical outputs across runs,
//! and across FMU state save/restore (in memory and serialized into fresh instances) at
//! any step. The controllers' wall-clock solve times (`solve.*.time`) are diagnostics of
//! the machine, not of the trajectory, and are left out.
use robustness::*;

const STEPS: usize = 80;

fn trajectory(kind: Kind, seed: i32) -> Vec<Vec<u64>> {
    Loop::trajectory_bits(kind, seed, STEPS)
}

#[test]
fn same_seed_same_trajectory_bit_for_bit() {
    let _x = exclusive(); // RSS and timings are measured process-wide
    for kind in [Kind::Lmpc, Kind::Mpc] {
        let a = trajectory(kind, 3);
        let b = trajectory(kind, 3);
        assert_eq!(a, b, "{kind:?}: two runs differ");
        assert_ne!(a, trajectory(kind, 4), "{kind:?}: the seed has no effect");
    }
    println!("determinism: 2 x {STEPS} closed-loop steps per controller bit-identical, another seed differs");
}

#[test]
fn save_restore_at_any_step_continues_bit_for_bit() {
    let _x = exclusive(); // RSS and timings are measured process-wide
    let mut g = Gen(6);
    let mut checks = 0;
    for kind in [Kind::Lmpc, Kind::Mpc] {
        let reference = trajectory(kind, 2);
        let cuts = [0, 1, g.below(STEPS - 2) + 1, g.below(STEPS - 2) + 1, STEPS - 1];
        for k in cuts {
            let mut l = Loop::new(kind, 2, false);
            l.init(0.0);
            for _ in 0..k {
                assert!(l.step() <= WARNING);
            }
            let (sp, sc, t) = (l.plant.serialize(), l.ctrl.serialize(), l.t);
            // steps k.. of `l` equal the reference bit for bit
            let run_on = |l: &mut Loop, what: &str| {
                for (i, want) in reference.iter().enumerate().take(STEPS).skip(k) {
                    assert!(l.step() <= WARNING);
                    assert_eq!(
                        l.snapshot(true).iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                        *want,
                        "{kind:?}: {what} at step {k} differs at {i}"
                    );
                }
            };
            // run on, then restore in place and run again
            run_on(&mut l, "the run");
            assert_eq!(l.plant.restore(&sp), OK);
            assert_eq!(l.ctrl.restore(&sc), OK);
            l.t = t;
            run_on(&mut l, "restore");
            // into fresh instances (another "process" of the importer)
            let mut f = Loop::new(kind, 99, false);
            assert_eq!(f.plant.restore(&sp), OK);
            assert_eq!(f.ctrl.restore(&sc), OK);
            f.t = t;
            run_on(&mut f, "fresh restore");
            checks += 3;
        }
    }
    println!("determinism: {checks} continuations after save/restore (5 cut points per controller, in place and into fresh instances) bit-identical");
}

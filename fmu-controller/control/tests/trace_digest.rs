//! The closed loop's trajectory, bit for bit: LMPC and MPC, OcdRan seed 1, 150 s, Gauss-Seidel and
//! Jacobi (input_delay = 1), on the default plant. A refactoring leaves these digests unchanged; a
//! change of behaviour updates them in the same commit and says why.
//! Print the digests: `cargo test --release -p rdmv-control --test trace_digest -- --nocapture`.

mod common;

use common::run_master;
use rdmv_control::{ControlParams, Variant};
use rdmv_plant::Case;

/// (variant, Jacobi, digest). Set at the merge of issue 11's readings (dmpc.speed_band = 6,
/// qp.tol 1e-9, the plastic soil of issue 10), before issue 12's redesign.
const DIGESTS: &[(Variant, bool, u64)] = &[
    (Variant::Lmpc, false, 0x4802f87547db5ab3),
    (Variant::Mpc, false, 0x7c01e50545a83bb7),
    (Variant::Lmpc, true, 0xe72e2a732b6ac5a7),
    (Variant::Mpc, true, 0x6f073ff4528e83cf),
];

#[test]
#[cfg_attr(debug_assertions, ignore = "4 x 150 s loops: run with cargo test --release")]
fn closed_loop_traces_are_unchanged() {
    let mut wrong = Vec::new();
    for &(variant, jacobi, want) in DIGESTS {
        let mut cp = ControlParams::defaults(variant);
        if jacobi {
            cp.input_delay = 1;
        }
        let m = run_master(variant, Case::OcdRan, 1, 150.0, cp, jacobi);
        assert!(m.error.is_none(), "{:?}", m.error);
        println!("{variant:?} jacobi {jacobi}: digest {:#018x} (path {:.4}/{:.4})", m.digest, m.path.0, m.path.1);
        if m.digest != want {
            wrong.push(format!("{variant:?} jacobi {jacobi}: {:#018x}, stored {want:#018x}", m.digest));
        }
    }
    assert!(wrong.is_empty(), "closed-loop trajectories changed: {wrong:?}");
}

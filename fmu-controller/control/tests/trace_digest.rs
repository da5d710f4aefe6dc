//! The closed loop's trajectory, bit for bit: LMPC and MPC, OcdRan seed 1, 150 s, Gauss-Seidel and
//! Jacobi (input_delay = 1), both QP backends, on the default plant. A refactoring leaves these digests unchanged; a
//! change of behaviour updates them in the same commit and says why.
//! Print the digests: `cargo test --release -p rdmv-control --test trace_digest -- --nocapture`.

mod common;

use common::run_master;
use rdmv_control::qp::QpBackend;
use rdmv_control::{ControlParams, Variant};
use rdmv_plant::Case;

/// (variant, Jacobi, QP backend, digest). clarabel's set at the merge of issue 11's readings
/// (dmpc.speed_band = 6, qp.tol 1e-9, the plastic soil of issue 10), before issue 12's redesign;
/// the active set's (`qp.backend = 1`) after issue 14's speed work, which left both unchanged.
const DIGESTS: &[(Variant, bool, QpBackend, u64)] = &[
    (Variant::Lmpc, false, QpBackend::Clarabel, 0x4802f87547db5ab3),
    (Variant::Mpc, false, QpBackend::Clarabel, 0x7c01e50545a83bb7),
    (Variant::Lmpc, true, QpBackend::Clarabel, 0xe72e2a732b6ac5a7),
    (Variant::Mpc, true, QpBackend::Clarabel, 0x6f073ff4528e83cf),
    (Variant::Lmpc, false, QpBackend::ActiveSet, 0xee6fdde82500b870),
    (Variant::Mpc, false, QpBackend::ActiveSet, 0x9e3e6ef56a94966c),
    (Variant::Lmpc, true, QpBackend::ActiveSet, 0x965115c7ea34fb0a),
    (Variant::Mpc, true, QpBackend::ActiveSet, 0x7d425053d980d225),
];

#[test]
#[cfg_attr(debug_assertions, ignore = "8 x 150 s loops: run with cargo test --release")]
fn closed_loop_traces_are_unchanged() {
    let mut wrong = Vec::new();
    for &(variant, jacobi, backend, want) in DIGESTS {
        let mut cp = ControlParams::defaults(variant).with_backend(backend);
        if jacobi {
            cp.input_delay = 1;
        }
        let m = run_master(variant, Case::OcdRan, 1, 150.0, cp, jacobi);
        assert!(m.error.is_none(), "{:?}", m.error);
        println!("{variant:?} jacobi {jacobi} {backend:?}: digest {:#018x} (path {:.4}/{:.4})", m.digest, m.path.0, m.path.1);
        if m.digest != want {
            wrong.push(format!("{variant:?} jacobi {jacobi} {backend:?}: {:#018x}, stored {want:#018x}", m.digest));
        }
    }
    assert!(wrong.is_empty(), "closed-loop trajectories changed: {wrong:?}");
}

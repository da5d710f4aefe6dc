//! (2) Memory: instantiate/free cycles keep the resident set flat; the fuzz sequences and
//! the cycles under valgrind memcheck report no leak and no invalid access.
//!
//! CI: `cargo test -p robustness --release -- memory` (valgrind must be installed;
//! without it the memcheck test says so and passes unless RDMV_REQUIRE_VALGRIND=1).
//! Long: `RDMV_VALGRIND_SEQUENCES=600 RDMV_REQUIRE_VALGRIND=1 cargo test -p robustness
//! --release -- memory --nocapture`.
use robustness::memory_checks::{cycles_keep_rss_flat, valgrind_cycles};
use robustness::*;
use std::time::Duration;

#[test]
fn instantiate_free_cycles_keep_rss_flat() {
    cycles_keep_rss_flat::<Inst>("memory");
}

#[test]
fn memcheck_under_valgrind() {
    robustness::memory_checks::memcheck_under_valgrind("memcheck", "memory::valgrind_child", "valgrind child:");
}

/// Runs inside valgrind (started by `memcheck_under_valgrind`).
#[test]
#[ignore]
fn valgrind_child() {
    let n = env_or("RDMV_VALGRIND_SEQUENCES", 45);
    let s = crate::fuzz::run_many(0x000A_11C0, n, Duration::from_secs(900)).unwrap_or_else(|e| panic!("{e}"));
    valgrind_cycles::<Inst>(30, 3);
    println!(
        "valgrind child: {} sequences, {} calls, {} refused, 90 instantiate/free + 9 full cycles",
        s.sequences, s.calls, s.refused
    );
}

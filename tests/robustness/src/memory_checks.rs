//! The memory checks made alike through both ABIs (the modules `memory`, `fmi3_abi` and
//! `model_exchange` of the suite): the resident set over instantiate/free and full-life cycles,
//! and valgrind memcheck of a test of the suite run in a child process.
use crate::{exclusive, rss_bytes, Instance, Kind, ERROR, KINDS, OK, WARNING};
use std::time::Instant;

/// Instantiate/free cycles per FMU whose RSS growth is bounded.
pub const CYCLES: usize = 10_000;
/// Full lives per FMU whose RSS growth is bounded.
pub const FULL_CYCLES: usize = 600;

/// A full life: instantiate, initialize, step, serialize, step, restore (and a truncated buffer
/// refused), reset, free.
pub fn full_cycle<I: Instance>(kind: Kind) {
    let i = I::new(kind, "m", false).expect("instantiate");
    assert_eq!(i.init(0.0), OK);
    assert!(i.step_status(0.0, 0.05) <= WARNING);
    let bytes = i.serialize();
    assert!(i.step_status(0.05, 0.05) <= WARNING);
    assert_eq!(i.restore(&bytes), OK);
    assert_eq!(i.restore(&bytes[..bytes.len() / 2]), ERROR);
    assert_eq!(i.reset(), OK);
}

/// [`CYCLES`] instantiate/free cycles and [`FULL_CYCLES`] full lives per FMU (after a warm-up of
/// allocator pools and lazily built tables) each keep the RSS within 512 KiB; the figures
/// printed after `label`.
pub fn cycles_keep_rss_flat<I: Instance>(label: &str) {
    let _x = exclusive();
    for kind in KINDS {
        for _ in 0..1000 {
            drop(I::new(kind, "m", true).expect("instantiate"));
        }
        let r0 = rss_bytes();
        let t = Instant::now();
        for _ in 0..CYCLES {
            drop(I::new(kind, "m", true).expect("instantiate"));
        }
        let r1 = rss_bytes();
        for _ in 0..FULL_CYCLES / 10 {
            full_cycle::<I>(kind);
        }
        let r2 = rss_bytes();
        for _ in 0..FULL_CYCLES {
            full_cycle::<I>(kind);
        }
        let r3 = rss_bytes();
        let kib = |a: u64, b: u64| (b as i64 - a as i64) as f64 / 1024.0;
        println!(
            "{label} {kind:?}: {CYCLES} instantiate/free cycles in {:.2} s, RSS {:+.0} KiB; {FULL_CYCLES} full cycles (init, steps, serialize, restore, reset), RSS {:+.0} KiB",
            t.elapsed().as_secs_f64(),
            kib(r0, r1),
            kib(r2, r3)
        );
        // a leak of 64 bytes per cycle would show as +625 KiB
        assert!(
            r1 <= r0 + 512 * 1024,
            "{kind:?}: RSS grew {:.0} KiB over {CYCLES} instantiate/free cycles",
            kib(r0, r1)
        );
        assert!(r3 <= r2 + 512 * 1024, "{kind:?}: RSS grew {:.0} KiB over {FULL_CYCLES} full cycles", kib(r2, r3));
    }
}

/// The cycles a valgrind child makes beside its fuzz sequences: per FMU `instantiate_free`
/// instantiate/free cycles and `full` full lives.
pub fn valgrind_cycles<I: Instance>(instantiate_free: usize, full: usize) {
    for kind in KINDS {
        for _ in 0..instantiate_free {
            drop(I::new(kind, "m", true).expect("instantiate"));
        }
        for _ in 0..full {
            full_cycle::<I>(kind);
        }
    }
}

/// Runs the ignored test `child` of this test executable under valgrind memcheck and asserts
/// that it passed with no definite or indirect leak and no invalid access and printed its line
/// starting `tag`; prints that line and valgrind's summary after `label`. Without valgrind it
/// says SKIPPED (and fails if `RDMV_REQUIRE_VALGRIND` is set); inside valgrind
/// (`RDMV_UNDER_VALGRIND`) it does nothing.
pub fn memcheck_under_valgrind(label: &str, child: &str, tag: &str) {
    if std::env::var_os("RDMV_UNDER_VALGRIND").is_some() {
        return;
    }
    let have = std::process::Command::new("valgrind").arg("--version").output().is_ok_and(|o| o.status.success());
    if !have {
        assert!(
            std::env::var_os("RDMV_REQUIRE_VALGRIND").is_none(),
            "valgrind not found but RDMV_REQUIRE_VALGRIND is set"
        );
        println!("{label}: SKIPPED, valgrind not installed (apt-get install -y valgrind)");
        return;
    }
    let _x = exclusive();
    let t = Instant::now();
    let out = std::process::Command::new("valgrind")
        .args([
            "--error-exitcode=97",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--show-leak-kinds=definite,indirect",
            "--track-origins=no",
        ])
        .arg(std::env::current_exe().unwrap())
        .args(["--exact", child, "--ignored", "--test-threads=1", "--nocapture"])
        .env("RDMV_UNDER_VALGRIND", "1")
        .output()
        .expect("run valgrind");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let summary: Vec<&str> =
        stderr.lines().filter(|l| l.contains("ERROR SUMMARY") || l.contains("lost") || l.contains("Invalid")).collect();
    let figures: Vec<&str> = stdout.lines().filter_map(|l| l.find(tag).map(|i| &l[i..])).collect();
    println!("{label} ({:.0} s): {figures:?} {summary:?}", t.elapsed().as_secs_f64());
    assert!(
        out.status.success() && !figures.is_empty(),
        "valgrind memcheck failed (exit {:?}):\n{stdout}\n{}",
        out.status.code(),
        stderr.lines().rev().take(80).collect::<Vec<_>>().into_iter().rev().collect::<Vec<_>>().join("\n")
    );
}

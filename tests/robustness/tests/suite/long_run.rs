//! (6) A long run: the closed loop plant + LMPC along the sine reference of eq. 77 (x_r = V t,
//! y_r = A sin(omega t), for as long as the run lasts) stays bounded, with flat memory and per-step time.
//!
//! CI: 10 simulated minutes (12,000 steps of 0.05 s, ~30 s). Full: `RDMV_LONG_HOURS=24
//! cargo test -p robustness --release -- long_run --nocapture` (1.73 million steps,
//! ~1 h at ~2 ms per step). Per-step time is the thread's CPU time (other load does not count).
use robustness::*;
use std::sync::atomic::Ordering::Relaxed;
use std::time::Instant;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

#[test]
fn closed_loop_long_run_stays_bounded_with_flat_memory_and_step_time() {
    let _x = exclusive();
    let hours: f64 = env_or("RDMV_LONG_HOURS", 1.0 / 6.0);
    let mut l = Loop::new(Kind::Lmpc, 1, false);
    l.plant.env.count_only.store(true, Relaxed);
    l.ctrl.env.count_only.store(true, Relaxed);
    l.init(0.0);
    let n = (hours * 3600.0 / l.h).round() as usize;
    const BLOCK: usize = 200;
    let blocks = n / BLOCK;
    assert!(blocks >= 8, "run too short");
    let v = |k: Kind, name: &str| k.vr(name);
    let pos = [
        v(Kind::Plant, "mrt.x"),
        v(Kind::Plant, "mrt.y"),
        v(Kind::Plant, "hrov.x"),
        v(Kind::Plant, "hrov.y"),
        v(Kind::Plant, "link.tension"),
    ];
    let refs = [v(Kind::Lmpc, "ref.x"), v(Kind::Lmpc, "ref.y")];
    let ints = [v(Kind::Lmpc, "ki.window2"), v(Kind::Lmpc, "ki.window3"), v(Kind::Lmpc, "fallbacks")];
    let (mut block_ms, mut rss) = (Vec::with_capacity(blocks), Vec::with_capacity(blocks));
    let (mut max_err, mut max_hrov_gap, mut max_tension, mut max_window) = (0.0f64, 0.0f64, 0.0f64, 0);
    let clock = Instant::now();
    for _ in 0..blocks {
        let t0 = thread_cpu_seconds();
        for _ in 0..BLOCK {
            let s = l.step();
            assert!(s <= WARNING, "step at t = {} returned {s}", l.t);
        }
        block_ms.push((thread_cpu_seconds() - t0) * 1e3 / BLOCK as f64);
        rss.push(rss_bytes());
        let (_, p) = l.plant.get_reals(&pos);
        let (_, r) = l.ctrl.get_reals(&refs);
        let (_, k) = l.ctrl.get_integers(&ints);
        assert!(p.iter().all(|x| x.is_finite()), "non-finite plant output at t = {}", l.t);
        max_err = max_err.max(((p[0] - r[0]).powi(2) + (p[1] - r[1]).powi(2)).sqrt());
        max_hrov_gap = max_hrov_gap.max(((p[0] - p[2]).powi(2) + (p[1] - p[3]).powi(2)).sqrt());
        max_tension = max_tension.max(p[4].abs());
        max_window = max_window.max(k[0].max(k[1]));
    }
    let q = blocks / 4;
    let quarters: Vec<f64> = (0..4).map(|i| median(&mut block_ms[i * q..(i + 1) * q].to_vec())).collect();
    let (first, last) = (quarters[0], quarters[3]);
    let rss_first = rss[q - 1];
    let rss_last = *rss.last().unwrap();
    let (_, k) = l.ctrl.get_integers(&ints);
    println!(
        "long run: {:.2} simulated hours ({} steps) in {:.0} s; per-step CPU time, median by quarter {quarters:.3?} ms; \
         RSS {:.1} MiB -> {:.1} MiB; max position error to the reference {max_err:.3} m, MRT-HROV gap {max_hrov_gap:.2} m, \
         |tension| <= {max_tension:.0} N, KI window <= {max_window}, fallbacks {}, log lines {}",
        l.t / 3600.0,
        blocks * BLOCK,
        clock.elapsed().as_secs_f64(),
        rss_first as f64 / 1048576.0,
        rss_last as f64 / 1048576.0,
        k[2],
        l.ctrl.env.count.load(Relaxed) + l.plant.env.count.load(Relaxed),
    );
    assert!(last <= 1.5 * first + 0.3, "per-step time grew: {first:.3} ms -> {last:.3} ms");
    assert!(
        rss_last <= rss_first + 2 * 1048576,
        "RSS grew {} KiB between the first quarter and the end",
        (rss_last - rss_first) / 1024
    );
    assert!(max_err < 5.0, "the MRT left the reference by {max_err} m");
}

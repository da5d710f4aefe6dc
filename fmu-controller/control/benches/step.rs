//! Controller step timing along the paper's closed loop (case OcdRan, seed 1, 150 s), with each
//! QP backend (`qp.backend`: clarabel, the Goldfarb-Idnani active set): per-OCP solve time and
//! the whole step (two DMPC QPs, KI, two LMPC QPs), median and p99, printed beside the paper's
//! Table 9; then a Criterion measurement of the whole step per variant and backend.

use criterion::{criterion_group, criterion_main, Criterion};
use rdmv_control::qp::QpBackend;
use rdmv_control::{ControlParams, Controller, Measured, Variant};
use rdmv_plant::{Case, Initial, Plant, PlantParams};
use std::time::{Duration, Instant};

/// CPU time of this thread (immune to preemption by other processes on a loaded machine).
fn thread_cpu() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes into the timespec we own.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

fn pct(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

struct Loop {
    plant: Plant,
    ctl: Controller,
    k: usize,
}

impl Loop {
    fn new(variant: Variant, backend: QpBackend) -> Self {
        let pp = PlantParams::default();
        let plant = Plant::new(pp.clone(), Case::OcdRan, 1, &Initial::from_params(&pp)).unwrap();
        let ctl = Controller::new(variant, ControlParams::defaults(variant).with_backend(backend), pp).unwrap();
        Self { plant, ctl, k: 0 }
    }
    /// One sample; returns (whole step seconds, per-OCP seconds, iterations, step CPU seconds).
    fn step(&mut self, variant: Variant) -> (f64, [f64; 4], [u32; 4], f64) {
        if self.k >= 3000 {
            *self = Loop::new(variant, self.ctl.params().backend());
        }
        let o = self.plant.outputs();
        let m = Measured::from_fn(|n| o.get(n).unwrap());
        let c0 = thread_cpu();
        let t0 = Instant::now();
        let out = self.ctl.step(self.k as f64 * 0.05, &m).unwrap();
        let dt = t0.elapsed().as_secs_f64();
        let dc = thread_cpu() - c0;
        self.plant.step(out.tau2, out.tau3, 0.05).unwrap();
        self.k += 1;
        (dt, out.solve_time, out.iterations, dc)
    }
}

fn report() {
    println!("paper Table 9 (MATLAB fmincon, Threadripper 3995WX), per OCP avg/max: MPC-2 11.38/14.74 ms, LMPC-2 12.14/15.85 ms, MPC-3 12.87/15.21 ms, LMPC-3 13.14/15.85 ms");
    let mut summary = Vec::new();
    for (backend, variant) in QpBackend::ALL.into_iter().flat_map(|b| [(b, Variant::Lmpc), (b, Variant::Mpc)]) {
        println!("--- qp.backend = {} ({})", backend.code(), backend.name());
        let mut l = Loop::new(variant, backend);
        let mut whole = Vec::new();
        let mut cpu = Vec::new();
        // the step outside the four QP solves (condensing, KI, eqs. 45-47, bookkeeping)
        let mut non_qp = Vec::new();
        let mut ocp: [Vec<f64>; 4] = Default::default();
        let mut its: [Vec<f64>; 4] = Default::default();
        for _ in 0..3000 {
            let (w, s, it, c) = l.step(variant);
            whole.push(w);
            cpu.push(c);
            non_qp.push(w - s.iter().sum::<f64>());
            for i in 0..4 {
                ocp[i].push(s[i]);
                its[i].push(it[i] as f64);
            }
        }
        let names = ["OCP 43 (DMPC MRT)", "OCP 44 (DMPC HROV)", "OCP 55 (TROV)", "OCP 58 (HROV)"];
        // Table 9 (avg/max ms) lists the TROV (-2) and HROV (-3) OCPs of each variant; the DMPC is not timed there
        let paper: [&str; 4] = match variant {
            Variant::Lmpc => ["-", "-", "LMPC-2 12.14/15.85", "LMPC-3 13.14/15.85"],
            Variant::Mpc => ["-", "-", "MPC-2 11.38/14.74", "MPC-3 12.87/15.21"],
        };
        let mut medians = [0.0; 4];
        for i in 0..4 {
            let mean = ocp[i].iter().sum::<f64>() / 3000.0;
            medians[i] = pct(&mut ocp[i], 0.5);
            println!("{variant:?} {:20} median {:.3} ms  p99 {:.3} ms  mean {:.3} ms  max {:.3} ms  iterations median {} max {}  | paper Table 9 avg/max ms: {}", names[i],
                medians[i] * 1e3, pct(&mut ocp[i], 0.99) * 1e3, mean * 1e3, pct(&mut ocp[i], 1.0) * 1e3, pct(&mut its[i], 0.5), pct(&mut its[i], 1.0), paper[i]);
        }
        let (wm, wp) = (pct(&mut whole, 0.5), pct(&mut whole, 0.99));
        let (cm, cp) = (pct(&mut cpu, 0.5), pct(&mut cpu, 0.99));
        println!("{variant:?} whole step           median {:.3} ms  p99 {:.3} ms  max {:.3} ms  (issue 14 target with the faster backend: median <= 0.1 ms, p99 <= 0.3 ms)",
            wm * 1e3, wp * 1e3, pct(&mut whole, 1.0) * 1e3);
        println!("{variant:?} whole step CPU time median {:.3} ms  p99 {:.3} ms (thread CPU clock: what an idle machine would show)", cm * 1e3, cp * 1e3);
        let (nm, np) = (pct(&mut non_qp, 0.5), pct(&mut non_qp, 0.99));
        println!("{variant:?} outside the QPs      median {:.3} ms  p99 {:.3} ms (whole step wall time minus the four solve times)", nm * 1e3, np * 1e3);
        summary.push(format!("| {} | {variant:?} | {:.3} / {:.3} | {:.3} / {:.3} | {:.1} / {:.1} / {:.1} / {:.1} | {:.1} / {:.1} |", backend.name(), wm * 1e3, wp * 1e3, cm * 1e3, cp * 1e3,
            medians[0] * 1e6, medians[1] * 1e6, medians[2] * 1e6, medians[3] * 1e6, nm * 1e6, np * 1e6));
    }
    println!("| backend | variant | step wall median / p99 (ms) | step CPU median / p99 (ms) | per-QP median OCP 43 / 44 / 55 / 58 (us) | outside the QPs median / p99 (us) |");
    println!("|---|---|---|---|---|---|");
    for l in summary {
        println!("{l}");
    }
}

fn bench(c: &mut Criterion) {
    report();
    for (name, variant, backend) in QpBackend::ALL.into_iter().flat_map(|b| [("lmpc_step", Variant::Lmpc, b), ("mpc_step", Variant::Mpc, b)]) {
        let mut l = Loop::new(variant, backend);
        c.bench_function(&format!("{name}/{}", backend.name()), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    total += Duration::from_secs_f64(l.step(variant).0);
                }
                total
            })
        });
    }
}

criterion_group! { name = benches; config = Criterion::default().sample_size(30).measurement_time(Duration::from_secs(5)); targets = bench }
criterion_main!(benches);

//! The stage-wise backend (`qp.backend = 2`, `StageOcp`: the dual active set on Riccati solves)
//! against the dense active set and clarabel on the condensed QP of the same OCP: random stable
//! LTI OCPs of the LMPC's shape (decoupled channels, increment rows and rate weights) and of the
//! DMPC's (coupled inputs, box rows only), horizons 1 to 60, along warm-started sequences. Each
//! solution satisfies the condensed QP's KKT conditions and equals the other backends' to
//! their tolerance; a restored warm start continues bit for bit.

use nalgebra::{DMatrix, DVector};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rdmv_control::qp::{
    ClarabelQp, Qp, QpBackend, QpSolution, QpSolver, QpStatus, StageOcp, StageOcpData, StageOcpSpec,
};

/// A random OCP: `channels` decoupled input channels of 1-2 states each (rate: the LMPC's shape)
/// or one coupled block (the DMPC's: nx states, nu inputs, input weights, no rate).
struct Case {
    spec: StageOcpSpec,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
}

impl Case {
    /// The OCP of x(i+1) = A x(i) + B u(i), outputs C, output weights (stages 1..N-1, N), input
    /// weights and rate weights; A's and B's nonzeros as their patterns, qp.tol 1e-9.
    fn new(
        n: usize,
        [a, b, c]: [DMatrix<f64>; 3],
        [w_mid, w_end, r_input]: [Vec<f64>; 3],
        rate: Option<Vec<f64>>,
        max_iter: u32,
    ) -> Self {
        let (a_pattern, b_pattern) = (a.abs(), b.abs());
        let spec = StageOcpSpec { n, c, w_mid, w_end, r_input, rate, a_pattern, b_pattern, max_iter, tol: 1e-9 };
        Case { spec, a, b }
    }
}

fn lmpc_like(rng: &mut ChaCha8Rng, n: usize, nu: usize) -> Case {
    // channel j: state j (first-order), channel 0 also drives an integrator (state nu)
    let nx = nu + 1;
    let mut a = DMatrix::zeros(nx, nx);
    let mut b = DMatrix::zeros(nx, nu);
    for j in 0..nu {
        a[(j, j)] = rng.random_range(0.5..1.0);
        b[(j, j)] = rng.random_range(0.05..1.0) * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    }
    a[(nx - 1, nx - 1)] = 1.0;
    a[(nx - 1, 0)] = rng.random_range(0.02..0.2);
    // outputs: every channel's state but channel 0's, then the integrator
    let ny = nu;
    let mut c = DMatrix::zeros(ny, nx);
    for o in 0..ny - 1 {
        c[(o, o + 1)] = 1.0;
    }
    c[(ny - 1, nx - 1)] = 1.0;
    let w_mid: Vec<f64> = (0..ny).map(|_| rng.random_range(1.0..100.0)).collect();
    let w_end: Vec<f64> = w_mid.iter().map(|w| w * rng.random_range(1.0..10.0)).collect();
    let rw: Vec<f64> = (0..nu).map(|_| rng.random_range(0.01..1.0)).collect();
    let rate = (0..n).flat_map(|_| rw.clone()).collect();
    Case::new(n, [a, b, c], [w_mid, w_end, vec![0.0; nu]], Some(rate), 400)
}

fn dmpc_like(rng: &mut ChaCha8Rng, n: usize) -> Case {
    // a planar double integrator rotated by psi: states (x, y, u, v), inputs (du, dv)
    let (s, c) = rng.random_range(-3.0f64..3.0).sin_cos();
    let t = 0.05;
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[1.0, 0.0, t * c, -t * s, 0.0, 1.0, t * s, t * c, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    );
    let b = DMatrix::from_row_slice(4, 2, &[t * c, -t * s, t * s, t * c, 1.0, 0.0, 0.0, 1.0]);
    let cm = DMatrix::from_row_slice(3, 4, &[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let spec = StageOcpSpec {
        n,
        c: cm,
        w_mid: vec![44.0, 112.0, 305.0],
        w_end: vec![84.0, 272.0, 355.0],
        r_input: vec![rng.random_range(10.0..500.0), rng.random_range(10.0..500.0)],
        rate: None,
        a_pattern: DMatrix::from_element(4, 4, 1.0),
        b_pattern: DMatrix::from_element(4, 2, 1.0),
        max_iter: 400,
        tol: 1e-9,
    };
    Case { spec, a, b }
}

/// The data of one sample: x0, u_prev, references, offsets and the rows' bounds.
struct Sample {
    x0: Vec<f64>,
    u_prev: Vec<f64>,
    y_ref: Vec<f64>,
    offset: Vec<f64>,
    hb: Vec<f64>,
}

fn sample(rng: &mut ChaCha8Rng, case: &Case, scale: f64) -> Sample {
    let (n, nx, nu) = (case.spec.n, case.a.nrows(), case.b.ncols());
    let ny = case.spec.c.nrows();
    let rate = case.spec.rate.is_some();
    let lo: Vec<f64> = (0..nu).map(|_| -rng.random_range(0.2..1.0)).collect();
    let hi: Vec<f64> = (0..nu).map(|_| rng.random_range(0.2..1.0)).collect();
    let du: Vec<f64> = (0..nu).map(|_| rng.random_range(0.02..0.3)).collect();
    let u_prev: Vec<f64> = (0..nu).map(|j| rng.random_range(lo[j]..hi[j])).collect();
    let nv = n * nu;
    let m = if rate { 4 * nv - 2 * nu } else { 2 * nv };
    let mut hb = vec![0.0; m];
    for i in 0..n {
        for j in 0..nu {
            let k = i * nu + j;
            if rate && i == 0 {
                hb[k] = hi[j].min(u_prev[j] + du[j]);
                hb[nv + k] = -lo[j].max(u_prev[j] - du[j]);
            } else {
                hb[k] = hi[j];
                hb[nv + k] = -lo[j];
            }
            if rate && i > 0 {
                hb[2 * nv + k - nu] = du[j];
                hb[3 * nv - nu + k - nu] = du[j];
            }
        }
    }
    let yr: Vec<f64> = (0..ny).map(|_| rng.random_range(-scale..scale)).collect();
    let y_ref = (0..n).flat_map(|i| yr.iter().map(move |v| v * (1.0 + 0.01 * i as f64))).collect();
    let offset = (0..n * nx).map(|_| rng.random_range(-0.01..0.01)).collect();
    let x0 = (0..nx).map(|_| rng.random_range(-0.5..0.5)).collect();
    Sample { x0, u_prev, y_ref, offset, hb }
}

fn data<'a>(case: &'a Case, s: &'a Sample) -> StageOcpData<'a> {
    StageOcpData { a: &case.a, b: &case.b, x0: &s.x0, u_prev: &s.u_prev, y_ref: &s.y_ref, offset: &s.offset, hb: &s.hb }
}

/// KKT residuals of a solution of `min 1/2 x'Hx + q'x, G x <= h`, relative to the data's scale.
fn kkt(h: &DMatrix<f64>, q: &DVector<f64>, g: &DMatrix<f64>, hb: &DVector<f64>, sol: &QpSolution) -> f64 {
    let x = DVector::from_row_slice(&sol.x);
    let z = DVector::from_row_slice(&sol.z);
    let scale = 1.0 + q.amax() + h.amax();
    let slack = hb - g * &x;
    let primal = (-slack.min()).max(0.0);
    let dual = (-z.min()).max(0.0);
    let stat = (h * &x + q + g.transpose() * &z).amax();
    let comp = z.iter().zip(slack.iter()).fold(0.0f64, |m, (a, b)| m.max((a * b).abs()));
    (primal + dual + stat + comp) / scale
}

#[test]
fn stagewise_solves_like_the_dense_active_set_and_clarabel() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut active_rows, mut solves, mut dependent_like) = (0usize, 0usize, 0usize);
    for n in [1usize, 2, 3, 7, 12, 25, 60] {
        for kind in 0..3 {
            let case = match kind {
                0 => lmpc_like(&mut rng, n, 1),
                1 => lmpc_like(&mut rng, n, 3),
                _ => dmpc_like(&mut rng, n),
            };
            let mut stage = StageOcp::new(case.spec.clone());
            let s0 = sample(&mut rng, &case, 1.0);
            let (h0, _, g) = stage.condensed(&data(&case, &s0));
            let nv = stage.n_vars();
            let mut dense = Qp::new(QpBackend::ActiveSet, nv, &g, None, &h0, 5000, 1e-9);
            let mut clarabel = ClarabelQp::new(nv, &g, 200, 1e-10);
            for k in 0..25 {
                let s = sample(&mut rng, &case, if k % 3 == 0 { 20.0 } else { 3.0 });
                let d = data(&case, &s);
                let (h, q, _) = stage.condensed(&d);
                let hb = DVector::from_row_slice(&s.hb);
                let a = stage.solve(&d);
                let b = dense.solve(&h, &q, &hb);
                let c = clarabel.solve(&h0, &h, &q, &hb);
                assert_eq!((a.status, b.status), (QpStatus::Solved, QpStatus::Solved), "n {n} kind {kind} sample {k}");
                assert!(c.status.usable(), "clarabel {:?}", c.status);
                let r = kkt(&h, &q, &g, &hb, &a);
                assert!(r < 1e-9, "n {n} kind {kind} sample {k}: KKT residual {r:e}");
                let dx = a.x.iter().zip(&b.x).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                assert!(dx < 1e-8, "n {n} kind {kind} sample {k}: dense active set differs by {dx:e}");
                // clarabel: optimal to its gap tolerance, the same objective and a small H-distance
                let (xa, xc) = (DVector::from_row_slice(&a.x), DVector::from_row_slice(&c.x));
                let f = |x: &DVector<f64>| 0.5 * x.dot(&(&h * x)) + q.dot(x);
                let (fa, fc) = (f(&xa), f(&xc));
                let dxc = &xc - &xa;
                let hd = 0.5 * dxc.dot(&(&h * &dxc));
                assert!(
                    (fa - fc).abs() <= 1e-7 * (1.0 + fa.abs()),
                    "n {n} kind {kind} sample {k}: objective {fa} vs clarabel {fc}"
                );
                assert!(hd <= 1e-7 * (1.0 + fa.abs()), "n {n} kind {kind} sample {k}: H-distance to clarabel {hd:e}");
                let act = a.z.iter().filter(|z| **z > 0.0).count();
                active_rows += act;
                dependent_like += usize::from(act > nv / 2);
                solves += 1;
            }
        }
    }
    println!("{solves} solves, {active_rows} active rows, {dependent_like} with most rows active");
    assert!(active_rows > 5 * solves, "too few active rows to test the working sets: {active_rows}");
}

/// The warm start is the whole state: a solver restored from another's `warm_start` continues
/// bit for bit; a cold solve reaches the same point to rounding.
#[test]
fn stagewise_warm_start_restores_bit_for_bit() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for case in [lmpc_like(&mut rng, 30, 3), dmpc_like(&mut rng, 30)] {
        let mut a = StageOcp::new(case.spec.clone());
        let mut restored: Option<StageOcp> = None;
        for k in 0..30 {
            let s = sample(&mut rng, &case, 5.0);
            let d = data(&case, &s);
            let x = a.solve(&d);
            assert_eq!(x.status, QpStatus::Solved);
            if let Some(r) = &mut restored {
                let y = r.solve(&d);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!((bits(&x.x), bits(&x.z), x.iterations), (bits(&y.x), bits(&y.z), y.iterations), "{k}");
            }
            let mut cold = StageOcp::new(case.spec.clone());
            let c = cold.solve(&d);
            let dx = c.x.iter().zip(&x.x).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
            assert!(dx < 1e-9, "{k}: cold {dx:e}");
            if k == 10 {
                let mut r = StageOcp::new(case.spec.clone());
                r.set_warm_start(a.warm_start());
                assert_eq!(r.warm_start(), a.warm_start());
                restored = Some(r);
            }
        }
    }
}

/// Rate-limited ramps into the box: references far above reach, the increment bound small, so
/// that the working set forms chains of increment rows from stage 0's bound up to a box row
/// (dependent rows: the method's pure dual step) and the chains' multipliers add up along them.
#[test]
fn stagewise_ramps_into_the_box_like_the_dense_active_set() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut checked = 0;
    for n in [3usize, 5, 9, 20, 40] {
        let a = DMatrix::from_row_slice(1, 1, &[0.9]);
        let b = DMatrix::from_row_slice(1, 1, &[1.0]);
        let weights = [vec![10.0], vec![50.0], vec![0.0]];
        let case = Case::new(n, [a, b, DMatrix::identity(1, 1)], weights, Some(vec![0.05; n]), 1000);
        let mut stage = StageOcp::new(case.spec.clone());
        for k in 0..40 {
            let mut s = sample(&mut rng, &case, 1.0);
            let (hi, du) = (rng.random_range(0.5..1.5), rng.random_range(0.05..0.4));
            let up = rng.random_range(-1.0..hi);
            let nv = n;
            s.u_prev = vec![up];
            for i in 0..n {
                s.hb[i] = if i == 0 { hi.min(up + du) } else { hi };
                s.hb[nv + i] = if i == 0 { 2.0f64.min(du - up) } else { 2.0 };
                if i > 0 {
                    s.hb[2 * nv + i - 1] = du;
                    s.hb[3 * nv - 1 + i - 1] = du;
                }
            }
            let target = if k % 2 == 0 { 30.0 } else { -30.0 };
            s.y_ref.iter_mut().for_each(|y| *y = target * rng.random_range(0.5..1.5));
            let d = data(&case, &s);
            let (h, q, g) = stage.condensed(&d);
            let hb = DVector::from_row_slice(&s.hb);
            let x = stage.solve(&d);
            let mut dense = Qp::new(QpBackend::ActiveSet, nv, &g, None, &h, 5000, 1e-9);
            let y = dense.solve(&h, &q, &hb);
            assert_eq!((x.status, y.status), (QpStatus::Solved, QpStatus::Solved), "n {n} sample {k}");
            let r = kkt(&h, &q, &g, &hb, &x);
            assert!(r < 1e-9, "n {n} sample {k}: KKT {r:e}");
            let dx = x.x.iter().zip(&y.x).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
            assert!(dx < 1e-8, "n {n} sample {k}: {dx:e}");
            checked += usize::from(x.z.iter().filter(|z| **z > 0.0).count() >= 2);
        }
    }
    assert!(checked > 50, "{checked}");
}

/// A block of no size the kernel is compiled for (three coupled states, two inputs, rate rows):
/// the run-time-sized kernel, against the dense active set.
#[test]
fn stagewise_any_block_size_solves_like_the_dense_active_set() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for n in [4usize, 15, 40] {
        let a = DMatrix::from_fn(3, 3, |i, j| if i == j { 0.9 } else { rng.random_range(-0.05..0.05) });
        let b = DMatrix::from_fn(3, 2, |_, _| rng.random_range(-0.5..0.5));
        let c = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.5, 0.0, 1.0, 0.0]);
        let weights = [vec![20.0, 5.0], vec![80.0, 20.0], vec![0.01, 0.02]];
        let case = Case::new(n, [a, b, c], weights, Some(vec![0.1; 2 * n]), 1000);
        let mut stage = StageOcp::new(case.spec.clone());
        assert_eq!(stage.blocks(), 1);
        for k in 0..20 {
            let s = sample(&mut rng, &case, 10.0);
            let d = data(&case, &s);
            let (h, q, g) = stage.condensed(&d);
            let hb = DVector::from_row_slice(&s.hb);
            let x = stage.solve(&d);
            let mut dense = Qp::new(QpBackend::ActiveSet, stage.n_vars(), &g, None, &h, 5000, 1e-9);
            let y = dense.solve(&h, &q, &hb);
            assert_eq!((x.status, y.status), (QpStatus::Solved, QpStatus::Solved), "n {n} sample {k}");
            assert!(kkt(&h, &q, &g, &hb, &x) < 1e-9, "n {n} sample {k}");
            let dx = x.x.iter().zip(&y.x).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
            assert!(dx < 1e-8, "n {n} sample {k}: {dx:e}");
        }
    }
}

/// The QPs the stage-wise backend solved along a closed loop (LMPC, OcdRan seed 1, 20 s, long
/// horizons N_l = N_n = 30, f_hat per stage), recorded as condensed QPs: each recorded solution
/// satisfies its QP's KKT conditions, and the dense active set and clarabel re-solving it agree.
#[test]
fn recorded_stagewise_qps_satisfy_kkt_and_agree_with_the_other_backends() {
    use rdmv_control::params::{ControlParams, Variant};
    use rdmv_control::qp::{record_qps, take_recorded_qps};
    use rdmv_control::{Controller, Measured};
    use rdmv_plant::{Case as PlantCase, Initial, Plant, PlantParams};
    let pp = PlantParams::default();
    let mut cp = ControlParams::defaults(Variant::Lmpc).with_backend(QpBackend::Riccati);
    (cp.n_l, cp.n_n, cp.fhat_per_stage) = (30, 30, true);
    let mut plant = Plant::new(pp.clone(), PlantCase::OcdRan, 1, &Initial::from_params(&pp)).unwrap();
    let mut ctl = Controller::new(Variant::Lmpc, cp.clone(), pp).unwrap();
    record_qps(true);
    for k in 0..(20.0 / cp.t_n) as usize {
        let o = plant.outputs();
        let m = Measured::from_fn(|n| o.get(n).unwrap());
        let out = ctl.step(k as f64 * cp.t_n, &m).unwrap();
        plant.step(out.tau2, out.tau3, cp.t_n).unwrap();
    }
    record_qps(false);
    let qps = take_recorded_qps();
    assert!(qps.len() >= 4 * 400, "{} QPs recorded", qps.len());
    let (mut worst_kkt, mut worst_dense, mut worst_obj, mut active) = (0.0f64, 0.0f64, 0.0f64, 0usize);
    for (k, r) in qps.iter().enumerate().step_by(7) {
        assert_eq!(r.backend, QpBackend::Riccati);
        assert_eq!(r.solution.status, QpStatus::Solved, "QP {k}");
        worst_kkt = worst_kkt.max(kkt(&r.h, &r.q, &r.g, &r.hb, &r.solution));
        active += r.solution.z.iter().filter(|z| **z > 0.0).count();
        let n = r.q.len();
        let mut dense = Qp::new(QpBackend::ActiveSet, n, &r.g, None, &r.h, 5000, 1e-9);
        let a = dense.solve(&r.h, &r.q, &r.hb);
        assert_eq!(a.status, QpStatus::Solved, "QP {k}");
        let scale = 1.0 + a.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let dx = a.x.iter().zip(&r.solution.x).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        worst_dense = worst_dense.max(dx / scale);
        let mut clarabel = ClarabelQp::new(n, &r.g, 200, 1e-10);
        let c = clarabel.solve(&r.h, &r.h, &r.q, &r.hb);
        if c.status.usable() {
            let f = |x: &[f64]| {
                let x = DVector::from_row_slice(x);
                0.5 * x.dot(&(&r.h * &x)) + r.q.dot(&x)
            };
            let (fr, fc) = (f(&r.solution.x), f(&c.x));
            worst_obj = worst_obj.max((fr - fc).abs() / (1.0 + fr.abs()));
        }
    }
    println!(
        "{} recorded QPs: KKT residual {worst_kkt:.1e}, dense active set {worst_dense:.1e} (relative), clarabel's objective {worst_obj:.1e}, {active} active rows checked",
        qps.len()
    );
    assert!(worst_kkt < 1e-9, "KKT residual {worst_kkt:e}");
    assert!(worst_dense < 1e-8, "dense active set differs by {worst_dense:e}");
    assert!(worst_obj < 1e-7, "clarabel's objective differs by {worst_obj:e}");
    assert!(active > 100, "too few active rows: {active}");
}

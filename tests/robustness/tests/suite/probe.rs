use rdmv_robustness::*;
use std::time::Instant;

#[test]
#[ignore]
fn probe_step_time() {
    for k in [Kind::Lmpc, Kind::Mpc] {
        let mut l = Loop::new(k, 1, false);
        l.init(0.0);
        let t = Instant::now();
        let n = 2000;
        for _ in 0..n {
            let s = l.step();
            assert!(s <= WARNING, "{s}");
        }
        println!("{k:?}: {:.3} ms per closed-loop step", t.elapsed().as_secs_f64() * 1e3 / n as f64);
    }
    let p = Inst::new(Kind::Plant, "p", false).unwrap();
    assert_eq!(p.init(0.0), OK);
    for h in [1.0, 10.0, 100.0] {
        let t = Instant::now();
        let (_, tt) = p.get_reals(&[Kind::Plant.vr("time")]);
        let s = p.step(tt[0], h);
        println!("plant h = {h}: status {s}, {:.3} s", t.elapsed().as_secs_f64());
    }
}

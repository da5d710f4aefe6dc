//! Rest, static sinkage and the pressure-sinkage law (elastic soil closure), and the plastic
//! closure's statics and heave step response (MODEL.md 3.3).
mod common;
use common::*;
use rdmv_plant::{soil, Case, Integrator};

/// The free sinkage computed by hand from eqs. 18-20 and the linear pressure-sinkage law.
fn hand_static_sinkage() -> f64 {
    let p_kpa = 244.5 / (1.4 * 2.0) / 1000.0; // W/(b l) in kPa
    let tau = 5.4 + p_kpa * (6.2f64.to_radians()).tan(); // eq. 20
    let e = 6.725 - 2.568 * tau + 0.245 * tau * tau; // eq. 19
    let f = 1.99 - 0.112 * tau; // eq. 18
    (p_kpa - e) / f
}

/// The elastic soil closure (`soil.closure` = 0): the free sinkage and rest at it are its notions.
fn elastic() -> rdmv_plant::PlantParams {
    let mut p = params();
    p.soil_closure = 0.0;
    p
}

#[test]
fn static_sinkage_equals_pressure_sinkage_law() {
    let p = elastic();
    let dz0 = soil::static_sinkage(&p);
    let hand = hand_static_sinkage();
    println!("static sinkage: model {dz0:.9} m, by hand {hand:.9} m");
    assert!((dz0 - hand).abs() < 1e-12);
    assert!((dz0 - 0.0611).abs() < 5e-4, "NOTES: about 0.06 m");
    // the law solved the other way round gives back the weight
    assert!((soil::support_from_sinkage(&p, dz0) - p.w_mrt).abs() < 1e-9);
    assert!(soil::tension_from_sinkage(&p, dz0, 0.0, 0.0).abs() < 1e-9);
}

#[test]
fn rest_with_zero_input_stays_at_rest_at_static_sinkage() {
    for integ in [Integrator::Discrete, Integrator::Rk4] {
        let mut p = elastic();
        p.integrator = integ;
        let dz0 = soil::static_sinkage(&p);
        let mut pl = plant(&p, Case::NoOcdRan, 1, &initial(&p, 0.3, 0.0, dz0));
        let x0 = *pl.state();
        run(&mut pl, 60.0, 0.05, |_| ([0.0; 3], [0.0; 4]));
        let o = pl.outputs();
        for (i, (a, b)) in x0.iter().zip(pl.state().iter()).enumerate() {
            assert!((a - b).abs() < 1e-12, "{integ:?}: state {i} moved from {a} to {b}");
        }
        assert!((o.mrt_sinkage - dz0).abs() < 1e-12);
        assert!(o.link_tension.abs() < 1e-9);
    }
}

#[test]
fn rest_from_reference_sinkage_settles_to_static_sinkage() {
    // zero input: the HROV lets go (FZ = 0), the MRT sinks to its free sinkage, nothing moves horizontally
    let p = elastic();
    let dz0 = soil::static_sinkage(&p);
    let mut pl = plant(&p, Case::NoOcdRan, 1, &initial(&p, 0.3, 0.0, 0.04));
    let tr = run(&mut pl, 60.0, 0.05, |_| ([0.0; 3], [0.0; 4]));
    let o = pl.outputs();
    println!("after 60 s: sinkage {:.6} (static {dz0:.6}), tension {:.3e} N, trajectory points {}", o.mrt_sinkage, o.link_tension, tr.len());
    assert!((o.mrt_sinkage - dz0).abs() < 1e-6);
    assert!(o.link_tension.abs() < 1e-2);
    for v in [o.mrt_x, o.mrt_y, o.trov_u, o.trov_v, o.trov_r, o.hrov_u, o.hrov_v, o.link_phi, o.link_theta] {
        assert!(v.abs() < 1e-12, "horizontal motion {v}");
    }
    assert!((o.mrt_psi - 0.3).abs() < 1e-12);
}

/// Plastic closure by hand: N_q = 1 + N_c tan(Phi), k_y = 1e-3 b l r_s N_q, support
/// b l p(dz_0) + k_y (dz - dz_0) with p(dz_0) of the pressure-sinkage law (162.06 N at 0.04 m).
fn hand_plastic_hardening() -> f64 {
    let n_q = 1.0 + 6.36 * (6.2f64.to_radians()).tan();
    1e-3 * 1.4 * 2.0 * 12200.0 * n_q
}

#[test]
fn plastic_closure_statics_by_hand() {
    let p = params();
    assert_eq!(p.soil_closure, 1.0, "the plastic closure is the default");
    let k = soil::plastic_hardening(&p);
    println!("k_y = {k:.4} N/m (hand {:.4}), N_q = {:.4}", hand_plastic_hardening(), soil::depth_bearing_factor(&p));
    assert!((k - hand_plastic_hardening()).abs() < 1e-9);
    assert!((k - 57.76).abs() < 0.01);
    // at the settled sinkage both closures carry the same support: the trim tension is unchanged
    let f0 = soil::support_from_sinkage(&p, 0.04);
    assert!((soil::support(&p, 0.04) - f0).abs() < 1e-12);
    assert!((soil::tension_from_sinkage(&p, 0.04, 0.0, 0.0) - 82.44).abs() < 0.01);
    // the equilibrium sinkage under a lift T: W - T = F0 + k (dz - dz0)
    for t_lift in [70.0, 82.44, 84.0] {
        let dz = 0.04 + (p.w_mrt - t_lift - f0) / k;
        assert!((soil::tension_from_sinkage(&p, dz, 0.0, 0.0) - t_lift).abs() < 1e-9, "T = {t_lift}");
        println!("lift {t_lift} N -> equilibrium sinkage {dz:.5} m (elastic closure: {:.5} m)",
            soil::sinkage_from_support(&p, p.w_mrt - t_lift));
    }
    // lifted out of the sediment: no support, the MRT hangs on the member
    assert_eq!(soil::support(&p, 0.0), 0.0);
    assert_eq!(soil::tension_from_sinkage(&p, -0.01, 0.0, 0.0), p.w_mrt);
}

#[test]
fn plastic_closure_heave_step_response_by_hand() {
    // at rest (no current, no noise, no horizontal motion), FZ steps from the trim 82.44 N to
    // 1 N less: the heave m z'' = -c z' - k (dz - dz0) + dFZ with m = m3 - Z_wdot = 198.75 kg,
    // c = -Z_w = 233.7 kg/s, k = k_y; the new equilibrium is 1 N / k_y = 17.3 mm deeper, reached
    // overdamped (roots -0.353 and -0.823 1/s). The quadratic damping Z_ww |w| w is below 0.02 N.
    let p = params();
    let mut pl = plant(&p, Case::NoOcdRan, 1, &initial(&p, 0.0, 0.0, 0.04));
    let (t2, t3) = pl.equilibrium_inputs();
    assert!((t3[2] - 82.44).abs() < 0.01);
    let fz = t3[2] - 1.0;
    let (m, c, k) = (p.m3 - p.z_wdot, -p.z_w, soil::plastic_hardening(&p));
    let disc = (c * c - 4.0 * m * k).sqrt();
    let (s1, s2) = ((-c + disc) / (2.0 * m), (-c - disc) / (2.0 * m));
    let dz_inf = 1.0 / k;
    // x(t) = dz_inf (1 - (s2 e^{s1 t} - s1 e^{s2 t}) / (s2 - s1)), x = dz - dz0, x(0) = x'(0) = 0
    let hand = |t: f64| dz_inf * (1.0 - (s2 * (s1 * t).exp() - s1 * (s2 * t).exp()) / (s2 - s1));
    let mut worst: f64 = 0.0;
    for i in 1..=600 {
        pl.step(t2, [t3[0], t3[1], fz, t3[3]], 0.05).unwrap();
        let t = i as f64 * 0.05;
        let x = pl.outputs().mrt_sinkage - 0.04;
        worst = worst.max((x - hand(t)).abs());
        if i % 100 == 0 {
            println!("t = {t:4.1} s: sinkage step {x:.6} m, by hand {:.6} m", hand(t));
        }
    }
    println!("worst deviation {worst:.2e} m of a {dz_inf:.5} m step");
    assert!((dz_inf - 0.01731).abs() < 1e-4);
    assert!(worst < 0.01 * dz_inf, "worst {worst}");
    // the elastic closure holds the same step to 1 N / 3.9 kN/m = 0.26 mm
    let pe = elastic();
    let mut pl = plant(&pe, Case::NoOcdRan, 1, &initial(&pe, 0.0, 0.0, 0.04));
    let (t2, t3) = pl.equilibrium_inputs();
    run(&mut pl, 30.0, 0.05, |_| (t2, [t3[0], t3[1], t3[2] - 1.0, t3[3]]));
    let xe = pl.outputs().mrt_sinkage - 0.04;
    println!("elastic closure: the same step moves the sinkage by {xe:.6} m");
    assert!(xe > 0.0 && xe < 3e-4);
}

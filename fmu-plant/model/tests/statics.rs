//! Rest, static sinkage and the pressure-sinkage law.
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

#[test]
fn static_sinkage_equals_pressure_sinkage_law() {
    let p = params();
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
        let mut p = params();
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
    let p = params();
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

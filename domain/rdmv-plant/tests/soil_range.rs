//! The soil model over the range of real deep-sea sediments (MODEL.md 3.11): every soil force
//! continuous and monotonic in each soil parameter, the trim tension smooth, a plant with any
//! sediment of the range starting at rest or refused with the limit named, and the open-loop
//! plant running its default experiment at the ends of the range.
mod common;
use common::*;
use rdmv_plant::{soil, Case, Outputs, PlantError, PlantParams, NX};

/// The modelling range of each soil parameter (MODEL.md 3.11): (name, low, high).
const RANGES: [(&str, f64, f64); 3] = [("c", 2.7, 10.8), ("Phi", 3.1 * DEG, 12.4 * DEG), ("r_s", 11_000.0, 15_000.0)];
const DEG: f64 = std::f64::consts::PI / 180.0;
/// Grid points per range: a 2 % jump of c is 8 grid steps wide.
const N: usize = 401;

fn with(name: &str, v: f64) -> PlantParams {
    let mut p = params();
    assert!(p.set(name, v), "{name}");
    p
}

fn grid(lo: f64, hi: f64) -> impl Iterator<Item = f64> {
    (0..N).map(move |i| lo + (hi - lo) * i as f64 / (N - 1) as f64)
}

/// The soil forces at the sinkage dz: support, F_Rc, F_Rb, M_o2 (at the support, delta = 0).
fn forces(p: &PlantParams, dz: f64) -> [f64; 4] {
    let f = soil::support(p, dz);
    [f, soil::compaction_resistance(p, dz), soil::bulldozing_resistance(p, dz), soil::turning_moment(p, f, 0.0)]
}

/// Monotonic in one direction (`sign` +1 increasing, -1 decreasing) with every step of the
/// grid no larger than its neighbours' allow for a smooth function (a jump stands out as one
/// step far from the next).
fn assert_smooth_monotonic(what: &str, ys: &[f64], sign: f64) {
    let steps: Vec<f64> = ys.windows(2).map(|w| sign * (w[1] - w[0])).collect();
    for (i, s) in steps.iter().enumerate() {
        assert!(*s > 0.0, "{what}: not monotonic at grid point {i}: {} -> {}", ys[i], ys[i + 1]);
    }
    for (i, w) in steps.windows(2).enumerate() {
        let r = w[1] / w[0];
        assert!((r - 1.0).abs() < 0.05, "{what}: step {i} is {} against its neighbour's {}: a jump", w[1], w[0]);
    }
}

#[test]
fn every_soil_force_is_continuous_and_monotonic_in_each_soil_parameter() {
    // the sediment's direction: a stronger sediment (c, Phi, r_s up) carries and resists more,
    // except the bulldozing coefficients of eq. 22 at fixed N_c, N_gamma, which fall with Phi
    let names = ["support", "F_Rc", "F_Rb", "M_o2"];
    for (name, lo, hi) in RANGES {
        for dz in [0.003, 0.01, 0.02, 0.04, 0.08, 0.2] {
            let rows: Vec<[f64; 4]> = grid(lo, hi).map(|v| forces(&with(name, v), dz)).collect();
            for (j, force) in names.iter().enumerate() {
                let sign = if name == "Phi" && *force == "F_Rb" { -1.0 } else { 1.0 };
                let ys: Vec<f64> = rows.iter().map(|r| r[j]).collect();
                assert_smooth_monotonic(&format!("{force} at dz = {dz} over {name}"), &ys, sign);
            }
        }
    }
}

#[test]
fn every_soil_force_is_continuous_and_nondecreasing_in_the_sinkage() {
    let h = 75e-6;
    for (name, lo, hi) in RANGES {
        for v in [lo, 0.5 * (lo + hi), hi] {
            let p = with(name, v);
            // Lipschitz bounds on [-0.01, 0.3] m, by hand: the support rises at most by
            // capacity(dz_c)/dz_c + k_y per metre in the contact ramp and by k_y below it; F_Rc
            // by b p = support / l; F_Rb by lambda (r_s dz k_pr + c k_pc) b; M_o2 by mu_y l / 4 x support's
            let (k_pr, k_pc) = soil::earth_pressure_coefs(&p);
            let l_support =
                soil::capacity(&p, p.soil_contact_sinkage) / p.soil_contact_sinkage + soil::plastic_hardening(&p);
            let lips = [
                l_support,
                soil::support(&p, 0.3) / p.l,
                p.soil_force_scale * (p.r_s * 0.3 * k_pr + 1000.0 * p.c * k_pc) * p.b,
                soil::lateral_friction_coef(&p, 0.0) * p.l / 4.0 * l_support,
            ];
            let mut last = forces(&p, -0.01);
            for i in 1..=4000 {
                let dz = -0.01 + h * i as f64;
                let f = forces(&p, dz);
                for j in 0..4 {
                    assert!(f[j] >= last[j], "{name} = {v}: force {j} falls at dz = {dz}");
                    assert!(
                        f[j] - last[j] <= lips[j] * h * (1.0 + 1e-9),
                        "{name} = {v}: force {j} jumps at dz = {dz}: {} -> {}",
                        last[j],
                        f[j]
                    );
                }
                last = f;
            }
        }
    }
}

#[test]
fn the_trim_tension_is_smooth_and_falls_with_the_sediments_strength() {
    for (name, lo, hi) in RANGES {
        let ys: Vec<f64> = grid(lo, hi).map(|v| t_eq(&with(name, v), 0.04)).collect();
        assert_smooth_monotonic(&format!("trim tension over {name}"), &ys, -1.0);
    }
    // the table of the cohesions a user tries first, around Table 3's
    let cs = [4.86, 5.0, 5.13, 5.3, 5.4, 5.45, 5.51, 5.6, 5.67];
    let ts: Vec<f64> = cs.iter().map(|&c| t_eq(&with("c", c), 0.04)).collect();
    println!("c (kPa)  {}", cs.map(|c| format!("{c:7.2}")).join(""));
    println!("T (N)    {}", ts.iter().map(|t| format!("{t:7.2}")).collect::<String>());
    assert!((ts[4] - 82.44).abs() < 0.01, "Table 3's trim is kept");
}

/// The plant with parameters `p` at its default initial state, run `periods` periods T under
/// its trim inputs (no current, no noise), or refused: it starts exactly when the trim tension
/// is within `hrov.FZ_max`, and then keeps its sinkage. `what` names the case in the messages.
/// The initial state, the trim inputs and the final outputs, or the refusal.
fn held_at_rest(p: &PlantParams, what: &str, periods: usize) -> Result<([f64; NX], [f64; 4], Outputs), PlantError> {
    let needs = t_eq(p, p.init_sinkage);
    match rdmv_plant::Plant::new(p.clone(), Case::NoOcdRan, 1, &rdmv_plant::Initial::from_params(p)) {
        Ok(mut pl) => {
            assert!(needs.abs() <= p.hrov_fz_max, "{what}: started with a trim tension {needs} N beyond the reach");
            let x0 = *pl.state();
            let (t2, t3) = pl.equilibrium_inputs();
            for _ in 0..periods {
                pl.step(t2, t3, 0.05).unwrap();
            }
            let o = pl.outputs();
            assert!((o.mrt_sinkage - p.init_sinkage).abs() < 1e-9, "{what}: sinkage moved to {}", o.mrt_sinkage);
            Ok((x0, t3, o))
        }
        Err(e) => {
            assert!(needs.abs() > p.hrov_fz_max, "{what}: refused within reach: {e}");
            Err(e)
        }
    }
}

/// Every sediment of the range, at the default initial state: either the plant holds it at rest
/// under its trim inputs (no motion beyond rounding over 150 s without current and noise), or
/// it is refused because its trim needs more heave thrust than `hrov.FZ_max`, and says so.
#[test]
fn a_plant_in_any_sediment_of_the_range_starts_at_rest_or_is_refused_with_the_limit() {
    let (mut started, mut refused) = (0, 0);
    for c in grid(2.7, 10.8).step_by(25) {
        for phi in [3.1 * DEG, 6.2 * DEG, 12.4 * DEG] {
            for r_s in [11_000.0, 15_000.0] {
                let mut p = with("c", c);
                p.phi_soil = phi;
                p.r_s = r_s;
                match held_at_rest(&p, &format!("c = {c}, Phi = {phi}, r_s = {r_s}"), 3000) {
                    Ok((x0, _, o)) => {
                        assert!((o.mrt_u - x0[0]).abs() < 1e-9 && o.link_phi.abs() < 1e-9 && o.link_theta.abs() < 1e-9);
                        started += 1;
                    }
                    Err(e) => {
                        assert!(e.message.contains("hrov.FZ_max") && e.message.contains("init.sinkage"), "{e}");
                        refused += 1;
                    }
                }
            }
        }
    }
    println!("{started} sediments start at rest, {refused} are refused (their trim beyond hrov.FZ_max)");
    assert!(started > 0 && refused > 0);
}

#[test]
fn the_refusal_names_where_the_hrov_can_hold_the_mrt() {
    // a softer sediment: the HROV can hold the MRT only deeper than the reference sinkage
    let p = with("c", 5.0);
    let e = rdmv_plant::Plant::new(p.clone(), Case::NoOcdRan, 1, &rdmv_plant::Initial::from_params(&p)).unwrap_err();
    println!("{e}");
    let (shallowest, deepest) = soil::reachable_sinkage(&p);
    let (shallowest, deepest) = (shallowest.unwrap(), deepest.unwrap());
    assert!(shallowest > 0.04 && deepest > shallowest);
    assert!(e.message.contains(&format!("{shallowest:.4} m")), "{e}");
    // set there, it starts at rest with the full lift
    let mut q = p.clone();
    q.init_sinkage = shallowest + 1e-6;
    let pl = rdmv_plant::Plant::new(q.clone(), Case::NoOcdRan, 1, &rdmv_plant::Initial::from_params(&q)).unwrap();
    let fz = pl.equilibrium_inputs().1[2];
    assert!(fz <= q.hrov_fz_max && fz > q.hrov_fz_max - 0.01, "FZ = {fz}");
    // the weakest sediment of the range cannot be held out of burial at all: named as such
    let p = with("c", 2.7);
    let e = rdmv_plant::Plant::new(p.clone(), Case::NoOcdRan, 1, &rdmv_plant::Initial::from_params(&p)).unwrap_err();
    assert!(e.message.contains("buried"), "{e}");
}

/// The open-loop plant at the ends of the range: the default experiment (OcdRan, 150 s, the
/// trim inputs held) stays in the model's domain. The MRT starts where the sediment carries it
/// under the default trim's lift (a stronger sediment: shallower), or, where that would bury it,
/// at the reference sinkage under a HROV strong enough to hold it there (`hrov.FZ_max` raised:
/// the model's range, not the paper's vehicle's).
#[test]
fn the_open_loop_plant_runs_its_default_experiment_at_the_ends_of_the_range() {
    let lift = t_eq(&params(), 0.04);
    for (name, lo, hi) in RANGES {
        for v in [lo, hi] {
            let mut p = with(name, v);
            match soil::sinkage_from_support(&p, p.w_mrt - lift) {
                Some(d) if d < 0.5 * p.h => p.init_sinkage = d,
                _ => p.hrov_fz_max = 300.0,
            }
            for seed in [1, 2] {
                let mut pl = plant(&p, Case::OcdRan, seed, &rdmv_plant::Initial::from_params(&p));
                let (t2, t3) = pl.equilibrium_inputs();
                let (mut dz_lo, mut dz_hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for k in 0..3000 {
                    pl.step(t2, t3, 0.05)
                        .unwrap_or_else(|e| panic!("{name} = {v}, seed {seed}: stopped at step {k}: {e}"));
                    let dz = pl.outputs().mrt_sinkage;
                    dz_lo = dz_lo.min(dz);
                    dz_hi = dz_hi.max(dz);
                }
                let o = pl.outputs();
                println!(
                    "{name} = {v:.4}, seed {seed}: start at {:.4} m, trim FZ {:.2} N; after 150 s x {:.2} m, sinkage {dz_lo:.4}..{dz_hi:.4} m, phi {:.3}, theta {:.3}",
                    p.init_sinkage, t3[2], o.mrt_x, o.link_phi, o.link_theta
                );
            }
        }
    }
}

/// The start follows the vehicle's parameters too: with the MRT's weight W, its base b x l, the
/// member's length L1 and the MRT's height h varied over factors 0.5-2 (each alone, the rest at
/// Table 3's), the plant either holds its initial state at rest under its trim inputs or is
/// refused because the trim needs more heave thrust than `hrov.FZ_max`.
#[test]
fn the_start_follows_the_vehicles_parameters_or_is_refused_with_the_limit() {
    let (mut started, mut refused) = (0, 0);
    for name in ["W", "b", "l", "L1", "h"] {
        for f in [0.5, 0.8, 0.95, 1.05, 1.25, 2.0] {
            let mut p = params();
            let v = p.get(name).unwrap() * f;
            assert!(p.set(name, v));
            let needs = t_eq(&p, p.init_sinkage);
            match held_at_rest(&p, &format!("{name} x {f}"), 1200) {
                Ok((_, t3, o)) => {
                    assert!(
                        (t3[2] - needs).abs() < 1e-9,
                        "{name} x {f}: FZ trim {} against the tension {needs}",
                        t3[2]
                    );
                    assert!(
                        (o.link_tension - needs).abs() < 1e-6 && o.link_phi.abs() < 1e-9 && o.link_theta.abs() < 1e-9
                    );
                    started += 1;
                }
                Err(e) => {
                    assert!(e.message.contains("hrov.FZ_max"), "{e}");
                    refused += 1;
                }
            }
        }
    }
    println!("{started} vehicles start at rest, {refused} are refused (their trim beyond hrov.FZ_max)");
    assert!(started > 0 && refused > 0);
}

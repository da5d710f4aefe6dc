use rdmv_plant::{Case, Initial, Plant, PlantParams};
fn main() {
    let p = PlantParams::default();
    let mut pl = Plant::new(p.clone(), Case::Ocd, 7, &Initial::from_params(&p)).unwrap();
    let (t2, t3) = pl.equilibrium_inputs();
    for k in 0..3000 {
        if k % 100 == 0 {
            let o = pl.outputs();
            println!("t {:6.2} u2 {:.4} v2 {:.4} r2 {:.5} d {:.5} u3 {:.4} v3 {:.4} r3 {:.4} psi1 {:.4} psi3 {:.4} phi {:.4} th {:.4} dz {:.4} FR {:.3} Mo2 {:.3}", o.time, o.trov_u, o.trov_v, o.trov_r, o.trov_delta, o.hrov_u, o.hrov_v, o.hrov_r, o.mrt_psi, o.hrov_psi, o.link_phi, o.link_theta, o.mrt_sinkage, o.soil_f_r, o.soil_m_o2);
        }
        pl.step(t2, t3, 0.05).unwrap();
    }
}

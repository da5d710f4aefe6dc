use rdmv_plant::{soil, PlantParams};
fn main() {
    let p = PlantParams::default();
    p.validate().unwrap();
    println!("static sinkage {:.6}", soil::static_sinkage(&p));
    let t = soil::tension_from_sinkage(&p, 0.04, 0.0, 0.0);
    println!("tension at 0.04: {:.4}", t);
    let f = p.w_mrt - t;
    let pk = soil::pressure_from_support(&p, f);
    println!("FR at 0.04 = {:.4} (Rc {:.4}, Rb {:.4})", soil::longitudinal_resistance(&p, pk, 0.04), soil::compaction_resistance(&p, pk, 0.04), soil::bulldozing_resistance(&p, 0.04));
    println!("M_o2 support {:.3}, W {:.3}", soil::turning_moment(&p, f, 0.0), soil::turning_moment(&p, p.w_mrt, 0.0));
    println!("kp {:?}", soil::earth_pressure_coefs(&p));
}

use tailsit_aero::*;
fn main() {
    let p = Propeller::from_file("data/propellers/ts11x7.csv").unwrap();
    let m = Motor::default();
    for v in [4.0, 6.0, 8.0, 9.5] {
        // static: find omega where motor torque = prop torque
        let (mut lo, mut hi) = (10.0, m.no_load_speed_rad_s(v));
        for _ in 0..60 { let mid = 0.5*(lo+hi); let q = p.solve(1.225, mid, 0.0, 0.0).torque_nm; if m.eval(v, mid).torque_nm > q { lo = mid } else { hi = mid } }
        let o = p.solve(1.225, lo, 0.0, 0.0);
        println!("V={v} omega={lo:.0} T={:.2} Q={:.3} v0={:.2} I={:.1}", o.thrust_n, o.torque_nm, o.induced_velocity_m_s, m.eval(v, lo).current_a);
    }
    for (u, w) in [(0.0, 5.0), (10.0, 0.0), (10.0, 10.0), (20.0, 5.0), (-3.0, 0.0)] {
        let o = p.solve(1.225, 800.0, u, w);
        println!("u={u} w={w}: {:?}", o);
    }
    let t = std::time::Instant::now();
    let mut s = 0.0; for i in 0..10000 { s += p.solve(1.225, 700.0 + i as f64 * 0.01, 5.0, 3.0).thrust_n; }
    println!("bemt {:.2} us {s}", t.elapsed().as_secs_f64() / 1e4 * 1e6);
    let t = std::time::Instant::now();
    let mm = PropellerMetamodel::train(&p, &MetamodelSettings{spread: std::env::var("SP").unwrap().parse().unwrap(), max_centres: std::env::var("NC").unwrap().parse().unwrap(), samples: std::env::var("NS").unwrap().parse().unwrap(), ..Default::default()}).unwrap();
    println!("train {:.3} s, {} centres", t.elapsed().as_secs_f64(), mm.n_centres());
    let x = rbf::latin_hypercube::<3>(500, 5);
    let s = mm.settings().clone();
    let (mut emax, mut tmax, mut e2) = (0.0f64, 0.0f64, 0.0);
    for q in &x { let om = s.omega_rad_s[0] + q[0]*(s.omega_rad_s[1]-s.omega_rad_s[0]); let u = s.u_p_m_s[0]+q[1]*(s.u_p_m_s[1]-s.u_p_m_s[0]); let w = (2.0*q[2]-1.0)*s.w_p_max_m_s;
      let a = p.solve(1.225, om, u, w); let b = mm.eval(om, u, w); emax = emax.max((a.thrust_n-b.thrust_n).abs()); tmax = tmax.max(a.thrust_n.abs()); e2 += (a.thrust_n-b.thrust_n).powi(2);}
    println!("meta max err {emax:.3} N rms {:.3} of Tmax {tmax:.2}", (e2/500.0).sqrt());
    let t = std::time::Instant::now();
    let mut s2 = 0.0; for i in 0..100000 { s2 += mm.eval(700.0 + i as f64 * 0.001, 5.0, 3.0).thrust_n; }
    println!("meta {:.3} us {s2}", t.elapsed().as_secs_f64() / 1e5 * 1e6);
}

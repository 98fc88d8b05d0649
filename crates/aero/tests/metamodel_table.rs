//! The tabulated metamodel (`PropellerMetamodel::tabulated`) against the network it
//! tabulates, over the whole training box: the interpolation error of each output as
//! a fraction of that output's largest magnitude, the agreement of its exact
//! derivatives with differences of itself, and its cost.
use tailsit_aero::real::{gradient, DualSVec64};
use tailsit_aero::{MetamodelSettings, Propeller, PropellerMetamodel};

fn metamodel() -> PropellerMetamodel {
    let p = Propeller::from_file(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/propellers/ts11x7.csv"),
    )
    .unwrap();
    PropellerMetamodel::train(&p, &MetamodelSettings::default()).unwrap()
}

/// A deterministic sequence of points in the box (a Weyl sequence).
fn points(n: usize, s: &MetamodelSettings) -> Vec<(f64, f64, f64)> {
    let a = [
        0.754_877_666_246_692_7,
        0.569_840_290_998_053_3,
        0.438_149_230_623_630_4,
    ];
    (0..n)
        .map(|k| {
            let f = |d: usize| ((k as f64 + 0.5) * a[d]).fract();
            (
                s.omega_rad_s[0] + f(0) * (s.omega_rad_s[1] - s.omega_rad_s[0]),
                s.u_p_m_s[0] + f(1) * (s.u_p_m_s[1] - s.u_p_m_s[0]),
                (2.0 * f(2) - 1.0) * s.w_p_max_m_s,
            )
        })
        .collect()
}

#[test]
fn tabulated_metamodel_matches_the_network() {
    let m = metamodel();
    let t = m.tabulated([32, 32, 16]).unwrap();
    assert!(t.is_tabulated() && !m.is_tabulated());
    let s = *m.settings();
    let pts = points(20_000, &s);
    let out = |o: &tailsit_aero::propeller::PropellerOutput<f64>| {
        [
            o.thrust_n,
            o.torque_nm,
            o.induced_velocity_m_s,
            o.inplane_force_n,
        ]
    };
    let mut big = [0.0f64; 4];
    let mut err = [0.0f64; 4];
    for &(om, u, w) in &pts {
        let a = out(&m.eval(om, u, w));
        let b = out(&t.eval(om, u, w));
        for k in 0..4 {
            big[k] = big[k].max(a[k].abs());
            err[k] = err[k].max((a[k] - b[k]).abs());
        }
    }
    let rel: Vec<f64> = (0..4).map(|k| err[k] / big[k]).collect();
    println!("table 32x32x16 vs network, largest error / largest output: thrust {:.1e}, torque {:.1e}, v0 {:.1e}, H {:.1e}", rel[0], rel[1], rel[2], rel[3]);
    // the network itself is within 1.85 % of the BEMT; the table must add far less
    assert!(rel.iter().all(|r| *r < 1e-3), "{rel:?}");
    // exact derivatives of the interpolant against central differences of itself
    for &(om, u, w) in pts.iter().take(200) {
        let d = t.eval(
            DualSVec64::<3>::from_re(om).derivative(0),
            DualSVec64::<3>::from_re(u).derivative(1),
            DualSVec64::<3>::from_re(w).derivative(2),
        );
        let g = gradient(&d.thrust_n);
        let h = [1e-4, 1e-5, 1e-5];
        let fd = |k: usize| {
            let mut p = [om, u, w];
            let mut q = [om, u, w];
            p[k] += h[k];
            q[k] -= h[k];
            (t.eval(p[0], p[1], p[2]).thrust_n - t.eval(q[0], q[1], q[2]).thrust_n) / (2.0 * h[k])
        };
        for k in 0..3 {
            let f = fd(k);
            assert!(
                (g[k] - f).abs() <= 1e-5 * (1.0 + f.abs()),
                "d thrust/d x{k} at {om},{u},{w}: {} vs {f}",
                g[k]
            );
        }
    }
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for &(om, u, w) in &pts {
        acc += t.eval(om, u, w).thrust_n;
    }
    let tt = t0.elapsed().as_secs_f64() / pts.len() as f64;
    let t0 = std::time::Instant::now();
    for &(om, u, w) in &pts {
        acc += m.eval(om, u, w).thrust_n;
    }
    let tn = t0.elapsed().as_secs_f64() / pts.len() as f64;
    println!(
        "evaluation: table {:.0} ns, network {:.0} ns ({acc:.1})",
        tt * 1e9,
        tn * 1e9
    );
}

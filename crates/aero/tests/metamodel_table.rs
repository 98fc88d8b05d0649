//! The tabulated metamodel (`PropellerMetamodel::tabulated`) against the network it
//! tabulates, over the whole training box: the interpolation error of each output as
//! a fraction of that output's largest magnitude, the agreement of its exact
//! derivatives with differences of itself, and its cost.
use tailsit_aero::propeller::PropellerOutput;
use tailsit_aero::real::{gradient, DualSVec64};
use tailsit_aero::{MetamodelSettings, Propeller, PropellerMetamodel};

fn prop() -> Propeller {
    Propeller::from_file(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/propellers/ts11x7.csv"),
    )
    .unwrap()
}

fn metamodel() -> PropellerMetamodel {
    PropellerMetamodel::train(&prop(), &MetamodelSettings::default()).unwrap()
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
    let t = m.tabulated([32, 32, 32]).unwrap();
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
    println!("table 32x32x32 vs network, largest error / largest output: thrust {:.1e}, torque {:.1e}, v0 {:.1e}, H {:.1e}", rel[0], rel[1], rel[2], rel[3]);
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

/// The tabulated BEMT (`PropellerMetamodel::tabulated_bemt`) passes through the BEMT
/// at its nodes (an interpolant), and between them, over the whole box, stays within
/// 1 % of the largest thrust and torque (0.03 % at the trims:
/// `tests/metamodel_operating_points.rs`), closer to the BEMT than the RBF network in
/// every output.
#[test]
fn tabulated_bemt_interpolates_the_bemt() {
    let p = prop();
    let m = metamodel();
    let t = m.tabulated_bemt(&p, [32, 32, 32]).unwrap();
    let s = *m.settings();
    // a node: omega at the 8th of 32 intervals, U_p at the 20th, (W_p/W_max)^2 = 9/16
    let om = s.omega_rad_s[0] + 8.0 / 32.0 * (s.omega_rad_s[1] - s.omega_rad_s[0]);
    let u = s.u_p_m_s[0] + 20.0 / 32.0 * (s.u_p_m_s[1] - s.u_p_m_s[0]);
    let w = s.w_p_max_m_s * 0.75;
    let (a, b) = (p.solve(s.rho_kg_m3, om, u, w), t.eval(om, u, w));
    for (x, y) in [
        (a.thrust_n, b.thrust_n),
        (a.torque_nm, b.torque_nm),
        (a.inplane_force_n, b.inplane_force_n),
    ] {
        assert!(
            (x - y).abs() <= 1e-9 * x.abs().max(1e-3),
            "at a node: BEMT {x} against the table {y}"
        );
    }
    // between the nodes, over the box (both signs of W_p, through W_p = 0)
    let pts = points(2000, &s);
    let exact: Vec<_> = pts
        .iter()
        .map(|&(o, u, w)| p.solve(s.rho_kg_m3, o, u, w))
        .collect();
    let tab: Vec<_> = pts.iter().map(|&(o, u, w)| t.eval(o, u, w)).collect();
    let net: Vec<_> = pts.iter().map(|&(o, u, w)| m.eval(o, u, w)).collect();
    // the largest error of each output (thrust, torque, H) over the points, as a
    // fraction of the output's largest magnitude
    let worst = |approx: &[PropellerOutput<f64>]| -> [f64; 3] {
        let parts = |o: &PropellerOutput<f64>| [o.thrust_n, o.torque_nm, o.inplane_force_n];
        std::array::from_fn(|k| {
            let big = exact.iter().map(|e| parts(e)[k].abs()).fold(0.0, f64::max);
            let err = exact
                .iter()
                .zip(approx)
                .map(|(e, a)| (parts(e)[k] - parts(a)[k]).abs());
            err.fold(0.0, f64::max) / big
        })
    };
    let [et, eq, eh] = worst(&tab);
    println!(
        "tabulated BEMT over the box: largest error thrust {:.3} %, torque {:.3} %, H {:.3} %",
        100.0 * et,
        100.0 * eq,
        100.0 * eh
    );
    // the network's own errors at the same points, for comparison
    let [nt, nq, nh] = worst(&net);
    println!(
        "the RBF network at the same points: thrust {:.3} %, torque {:.3} %, H {:.3} %",
        100.0 * nt,
        100.0 * nq,
        100.0 * nh
    );
    let k = (0..pts.len())
        .max_by(|&a, &b| {
            (exact[a].inplane_force_n - tab[a].inplane_force_n)
                .abs()
                .total_cmp(&(exact[b].inplane_force_n - tab[b].inplane_force_n).abs())
        })
        .unwrap();
    println!(
        "largest H error at omega {:.0} rad/s, U_p {:.2}, W_p {:.2} m/s: {:.4} against {:.4} N",
        pts[k].0, pts[k].1, pts[k].2, tab[k].inplane_force_n, exact[k].inplane_force_n
    );
    // thrust and torque: issue 16's 1 % target; H (a small force whose BEMT has a
    // kink near U_p 18 m/s at low shaft speed, where the worst point is) pinned as
    // measured, 1.68 %, against the network's 15.3 % at the same points
    assert!(et <= 0.01 && eq <= 0.01, "thrust {et}, torque {eq}");
    assert!(eh <= 0.02 && eh < nh && et < nt && eq < nq, "H {eh}");
}

#[test]
fn the_range_is_the_box_cut_at_the_inflow_ratio() {
    let p = prop();
    let m = metamodel();
    let s = *m.settings();
    let lam = s.inflow_ratio_max.expect("the default cut");
    let t = m.tabulated([8, 8, 8]).unwrap();
    let b = m.tabulated_bemt(&p, [8, 8, 8]).unwrap();
    for om in [300.0, 400.0, 500.0] {
        // the cut inside the box's axial range at these shaft speeds
        let u = lam * p.radius_m() * om;
        assert!(u + 0.01 < s.u_p_m_s[1], "{om}: {u}");
        for net in [&m, &t] {
            assert!(net.in_range(om, u - 0.01, 1.0), "{om}");
            assert!(!net.in_range(om, u + 0.01, 1.0), "{om}");
        }
        // the tabulated BEMT holds over the whole box
        assert!(b.in_range(om, u + 0.01, 1.0), "{om}");
    }
    // a cut that leaves too few samples, and one that is no ratio, are errors that name it
    let few = MetamodelSettings {
        u_p_m_s: [10.0, 24.0],
        inflow_ratio_max: Some(0.01),
        ..s
    };
    let e = PropellerMetamodel::train(&p, &few).unwrap_err().to_string();
    assert!(e.contains("inflow_ratio_max"), "{e}");
    let bad = MetamodelSettings {
        inflow_ratio_max: Some(-1.0),
        ..s
    };
    let e = PropellerMetamodel::train(&p, &bad).unwrap_err().to_string();
    assert!(e.contains("inflow_ratio_max"), "{e}");
}

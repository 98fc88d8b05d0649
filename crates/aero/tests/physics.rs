//! Physical invariants of the aero models: NACA 0012 symmetry, momentum balance
//! of the BEMT, thrust falling with advance ratio, metamodel accuracy.
use proptest::prelude::*;
use std::path::PathBuf;
use std::sync::OnceLock;
use tailsit_aero::rbf::latin_hypercube;
use tailsit_aero::*;

fn data(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(p)
}

fn naca0012() -> &'static SectionData {
    static S: OnceLock<SectionData> = OnceLock::new();
    S.get_or_init(|| SectionData::from_file(data("airfoils/naca0012_re150k.csv")).unwrap())
}

fn prop() -> &'static Propeller {
    static P: OnceLock<Propeller> = OnceLock::new();
    P.get_or_init(|| Propeller::from_file(data("propellers/ts11x7.csv")).unwrap())
}

proptest! {
    #[test]
    fn naca0012_is_symmetric(a in -400.0f64..400.0) {
        let s = naca0012();
        let (p, m) = (s.coeffs(a.to_radians()), s.coeffs((-a).to_radians()));
        prop_assert!((p.cl + m.cl).abs() < 1e-9, "cl odd: {} {}", p.cl, m.cl);
        prop_assert!((p.cd - m.cd).abs() < 1e-9, "cd even");
        prop_assert!((p.cm + m.cm).abs() < 1e-9, "cm odd");
        prop_assert!(p.cd > 0.0);
    }

    #[test]
    fn bemt_satisfies_momentum_balance(om in 100.0f64..1000.0, u in -4.0f64..25.0, w in -20.0f64..20.0) {
        let p = prop();
        let o = p.solve(1.225, om, u, w);
        let mom = p.momentum_thrust(1.225, u, w, o.induced_velocity_m_s);
        prop_assert!(o.thrust_n.is_finite() && o.torque_nm.is_finite() && o.inplane_force_n.is_finite());
        // balance holds except where the windmill branch is clamped at v0 = -U_p/2
        if o.induced_velocity_m_s > -0.5 * u.max(0.0) + 1e-6 {
            prop_assert!((o.thrust_n - mom).abs() < 1e-6 * (1.0 + o.thrust_n.abs()), "T_BE {} T_mom {}", o.thrust_n, mom);
        }
        // a driven propeller (absorbing torque) has H along the in-plane wind
        if o.torque_nm > 0.0 && o.thrust_n > 0.0 {
            prop_assert!(o.inplane_force_n * w >= 0.0, "H {} for W_p {}", o.inplane_force_n, w);
        }
    }
}

#[test]
fn bemt_is_finite_everywhere_including_zero_speed() {
    let p = prop();
    for om in [0.0f64, 1.0, 300.0, 1200.0] {
        for u in [-15.0, -5.0, 0.0, 5.0, 40.0] {
            for w in [0.0, 10.0, 40.0] {
                let o = p.solve(1.225, om, u, w);
                assert!(
                    o.thrust_n.is_finite() && o.induced_velocity_m_s.is_finite(),
                    "{om} {u} {w}: {o:?}"
                );
            }
        }
    }
    let still = p.solve(1.225, 0.0, 0.0, 0.0);
    assert_eq!(still.thrust_n, 0.0);
}

#[test]
fn thrust_falls_with_advance_ratio() {
    let p = prop();
    let mut last = f64::INFINITY;
    for i in 0..25 {
        let u = i as f64;
        let t = p.solve(1.225, 700.0, u, 0.0).thrust_n;
        assert!(t < last, "thrust {t} at U_p {u} not below {last}");
        last = t;
    }
    // and it goes negative (windmill brake) at a high enough advance ratio
    assert!(p.solve(1.225, 300.0, 24.0, 0.0).thrust_n < 0.0);
}

#[test]
fn metamodel_error_against_direct_bemt_on_held_out_sample() {
    let p = prop();
    let t0 = std::time::Instant::now();
    let s = MetamodelSettings::default();
    let m = PropellerMetamodel::train(p, &s).unwrap();
    println!(
        "trained {} centres in {:.3} s",
        m.n_centres(),
        t0.elapsed().as_secs_f64()
    );
    let held = latin_hypercube::<3>(600, 424242);
    let (mut e_max, mut e2, mut t_max, mut q_max, mut eq_max, mut ev_max) =
        (0.0f64, 0.0, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut n = 0usize;
    for x in &held {
        let om = s.omega_rad_s[0] + x[0] * (s.omega_rad_s[1] - s.omega_rad_s[0]);
        let u = s.u_p_m_s[0] + x[1] * (s.u_p_m_s[1] - s.u_p_m_s[0]);
        let w = (2.0 * x[2] - 1.0) * s.w_p_max_m_s;
        // the model's domain: the box, cut at the inflow ratio `inflow_ratio_max`
        if !m.in_range(om, u, w) {
            continue;
        }
        n += 1;
        let a = p.solve(s.rho_kg_m3, om, u, w);
        let b = m.eval(om, u, w);
        let e = (a.thrust_n - b.thrust_n).abs();
        e_max = e_max.max(e);
        e2 += e * e;
        t_max = t_max.max(a.thrust_n.abs());
        q_max = q_max.max(a.torque_nm.abs());
        eq_max = eq_max.max((a.torque_nm - b.torque_nm).abs());
        ev_max = ev_max.max((a.induced_velocity_m_s - b.induced_velocity_m_s).abs());
    }
    assert!(n >= held.len() * 3 / 4, "{n} held-out points in range");
    let rms = (e2 / n as f64).sqrt();
    print!(
        "{n} of {} held-out points in the model's range; ",
        held.len()
    );
    println!(
        "metamodel thrust error: max {:.3} N ({:.2} % of T_max {:.1} N), rms {:.3} N ({:.2} %); torque max err {:.4} N m of {:.3}; v0 max err {:.3} m/s",
        e_max, 100.0 * e_max / t_max, t_max, rms, 100.0 * rms / t_max, eq_max, q_max, ev_max
    );
    assert!(
        rms <= 0.01 * t_max,
        "rms thrust error {rms} N above 1 % of {t_max} N"
    );
    assert!(
        e_max <= 0.02 * t_max,
        "max thrust error {e_max} N above 2 % of {t_max} N"
    );
    // deterministic: the same seed gives the same network
    let m2 = PropellerMetamodel::train(p, &s).unwrap();
    assert_eq!(m.eval(600.0, 3.0, 2.0), m2.eval(600.0, 3.0, 2.0));
}

#[test]
fn blade_file_errors_name_file_and_field() {
    let dir = std::env::temp_dir().join("tailsit_blade_test");
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bad.csv");
    std::fs::write(&f, "# diameter_m: 11\n# blades: 2\n# airfoil: x.csv\nr_over_R,c_over_R,beta_deg\n0.2,0.1,30\n0.9,0.1,10\n").unwrap();
    let e = Propeller::from_file(&f).unwrap_err().to_string();
    assert!(
        e.contains("bad.csv") && e.contains("diameter_m") && e.contains("metres"),
        "{e}"
    );
    std::fs::write(&f, "# diameter_m: 0.28\n# blades: 2\n# airfoil: x.csv\nr_over_R,c_over_R,beta_deg\n0.2,0.1,30\n0.1,0.1,10\n").unwrap();
    let e = Propeller::from_file(&f).unwrap_err().to_string();
    assert!(e.contains("bad.csv:6") && e.contains("r_over_R"), "{e}");
}

/// The blade file's `# reynolds_airfoils:` tables: `Sections::Reynolds` is the same
/// propeller as `with_reynolds_sections` of those tables, `Single` is the blade file's
/// one table, and a list of fewer than two tables, two at one Reynolds number, or a
/// propeller without the list asked for Reynolds sections is refused naming the header.
#[test]
fn blade_file_reynolds_tables_select_the_reynolds_sections() {
    use std::sync::Arc;
    use tailsit_aero::propeller::Sections;
    let p = prop();
    assert_eq!(p.sections(), Sections::Single);
    let by_re = p.clone().with_sections(Sections::Reynolds).unwrap();
    assert_eq!(by_re.sections(), Sections::Reynolds);
    let tables = [20, 30, 45, 65, 100, 140, 200]
        .map(|k| {
            Arc::new(
                SectionData::from_file(data(&format!("airfoils/naca4412_re{k}k_n6.csv"))).unwrap(),
            )
        })
        .to_vec();
    let by_hand = p.clone().with_reynolds_sections(tables).unwrap();
    let back = by_re.clone().with_sections(Sections::Single).unwrap();
    for (om, u, w) in [
        (300.0f64, 0.0f64, 0.0f64),
        (650.0, 6.0, 3.0),
        (950.0, 15.0, -8.0),
    ] {
        let t = |q: &Propeller| q.solve(1.225, om, u, w).thrust_n;
        assert_eq!(t(&by_re), t(&by_hand));
        assert_eq!(t(&back), t(p));
        println!(
            "omega {om}, U_p {u}, W_p {w}: thrust single table {:.4} N, by Reynolds {:.4} N",
            t(p),
            t(&by_re)
        );
        assert!((t(&by_re) - t(p)).abs() > 1e-6, "the sections must matter");
    }
    assert_ne!(by_re.fingerprint(), p.fingerprint());
    assert_eq!(back.fingerprint(), p.fingerprint());
    let dir = std::env::temp_dir().join("tailsit_blade_reynolds_test");
    std::fs::create_dir_all(&dir).unwrap();
    let foil = data("airfoils/naca4412_re100k_n6.csv");
    let foil20 = data("airfoils/naca4412_re20k_n6.csv");
    let blade = |list: &str| {
        format!(
            "# diameter_m: 0.28\n# blades: 2\n# airfoil: {}\n{list}r_over_R,c_over_R,beta_deg\n0.2,0.1,30\n0.9,0.1,10\n",
            foil.display()
        )
    };
    let f = dir.join("blade.csv");
    for (list, what) in [
        (
            format!("# reynolds_airfoils: {}\n", foil.display()),
            "need two",
        ),
        (
            format!("# reynolds_airfoils: {0}, {0}\n", foil.display()),
            "same Reynolds",
        ),
    ] {
        std::fs::write(&f, blade(&list)).unwrap();
        let e = Propeller::from_file(&f).unwrap_err().to_string();
        assert!(
            e.contains("blade.csv") && e.contains("reynolds_airfoils") && e.contains(what),
            "{e}"
        );
    }
    std::fs::write(
        &f,
        blade(&format!(
            "# reynolds_airfoils: {}, {}\n",
            foil20.display(),
            foil.display()
        )),
    )
    .unwrap();
    assert!(Propeller::from_file(&f)
        .unwrap()
        .with_sections(Sections::Reynolds)
        .is_ok());
    std::fs::write(&f, blade("")).unwrap();
    let e = Propeller::from_file(&f)
        .unwrap()
        .with_sections(Sections::Reynolds)
        .unwrap_err()
        .to_string();
    assert!(e.contains("reynolds_airfoils"), "{e}");
}

#[test]
fn metamodel_second_order_taylor_remainder_shrinks_as_h_cubed() {
    // the Gaussian sum is smooth: r(h) = y(p + h d) - y - h g.d - h^2/2 d'Hd falls by 8
    // when h halves (a wrong Hessian would leave an h^2 term, a ratio of 4; the
    // fourth-order term still adds to the ratio at these steps, hence up to 12), for
    // every output, at operating points across the box
    use tailsit_aero::real::{gradient_hessian, Dual2SVec64};
    use tailsit_aero::{MetamodelSettings, PropellerMetamodel};
    let p = prop();
    let m = PropellerMetamodel::train(p, &MetamodelSettings::default()).unwrap();
    for (om, u, w) in [(400.0, 2.0, 3.0), (700.0, 12.0, 8.0), (900.0, -2.0, 15.0)] {
        let d = [40.0, 1.5, -1.0];
        let s: [Dual2SVec64<3>; 3] =
            std::array::from_fn(|i| Dual2SVec64::from_re([om, u, w][i]).derivative(i));
        let o = m.eval(s[0], s[1], s[2]);
        for (k, y) in [
            o.thrust_n,
            o.torque_nm,
            o.induced_velocity_m_s,
            o.inplane_force_n,
        ]
        .iter()
        .enumerate()
        {
            let (g, h) = gradient_hessian(y);
            let gd: f64 = (0..3).map(|i| g[i] * d[i]).sum();
            let dhd: f64 = (0..9)
                .map(|ij| d[ij / 3] * h[(ij / 3, ij % 3)] * d[ij % 3])
                .sum();
            let f = |t: f64| {
                let o = m.eval(om + t * d[0], u + t * d[1], w + t * d[2]);
                [
                    o.thrust_n,
                    o.torque_nm,
                    o.induced_velocity_m_s,
                    o.inplane_force_n,
                ][k]
            };
            let r = |t: f64| (f(t) - f(0.0) - t * gd - 0.5 * t * t * dhd).abs();
            let (r1, r2, r3) = (r(0.04), r(0.02), r(0.01));
            let (q1, q2) = (r1 / r2, r2 / r3);
            assert!(
                (6.0..12.0).contains(&q1) && (6.0..12.0).contains(&q2),
                "output {k} at {om} {u} {w}: remainders {r1:e} {r2:e} {r3:e}"
            );
        }
    }
}

#[test]
fn resized_blade_keeps_its_named_pitch_and_scales_by_similarity() {
    let p = prop();
    // the 11x7 blade (tools/propellers/make_blade.py --pitch-in 7): 7 in at 0.75 R
    assert!((p.pitch_m() - 7.0 * 0.0254).abs() < 2e-4, "{}", p.pitch_m());
    // geometric similarity: a blade scaled by s at the same tip speed and inflow has
    // the same C_T and C_P (one section polar, no Reynolds number), so the thrust
    // grows as s^2 and the torque as s^3
    let s = 12.0 / 11.0;
    let big = p.clone().resized(Some(p.diameter_m * s), None).unwrap();
    assert!(
        (big.pitch_m() / p.pitch_m() - s).abs() < 1e-12,
        "pitch/diameter kept"
    );
    for (om, u, w) in [(700.0, 0.0, 0.0), (600.0, 8.0, 0.0), (500.0, 4.0, 3.0)] {
        let a = p.solve(1.225, om, u, w);
        let b = big.solve(1.225, om / s, u, w);
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(1e-9);
        assert!(
            rel(b.thrust_n, a.thrust_n * s * s) < 1e-6,
            "{} vs {}",
            b.thrust_n,
            a.thrust_n * s * s
        );
        assert!(rel(b.torque_nm, a.torque_nm * s.powi(3)) < 1e-6);
    }
    // pitch: the requested value is met; more pitch, more static thrust at the same
    // shaft speed (below stall) and a higher zero-thrust speed
    let same = p.clone().resized(None, Some(p.pitch_m())).unwrap();
    assert_eq!(
        same.solve(1.225, 700.0, 5.0, 1.0).thrust_n,
        p.solve(1.225, 700.0, 5.0, 1.0).thrust_n
    );
    let coarse = p.clone().resized(None, Some(0.2032)).unwrap();
    assert!((coarse.pitch_m() - 0.2032).abs() < 1e-12);
    assert!(
        coarse.solve(1.225, 700.0, 0.0, 0.0).thrust_n > p.solve(1.225, 700.0, 0.0, 0.0).thrust_n
    );
    let zero_thrust_speed = |q: &Propeller| {
        let (mut lo, mut hi) = (0.0, 60.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if q.solve(1.225, 500.0, mid, 0.0).thrust_n > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        lo
    };
    let (v7, v8) = (zero_thrust_speed(p), zero_thrust_speed(&coarse));
    // about in proportion to the pitch (8/7 = 1.143)
    assert!(v8 / v7 > 1.08 && v8 / v7 < 1.2, "{v7} -> {v8}");
    // bad dimensions are refused, naming the field
    let e = p.clone().resized(Some(-0.2), None).unwrap_err().to_string();
    assert!(e.contains("diameter_m"), "{e}");
    let e = p
        .clone()
        .resized(None, Some(f64::NAN))
        .unwrap_err()
        .to_string();
    assert!(e.contains("pitch_m"), "{e}");
}

/// Sections at each station's own Reynolds number (`Propeller::with_reynolds_sections`):
/// two copies of one table give the single-table propeller (the interpolation adds
/// nothing), a station below the lowest table is held at it, the thrust of a sweep
/// lies between those of the sweep's end tables used alone, and the dual-number
/// derivatives through `ln Re` equal central differences.
#[test]
fn reynolds_dependent_sections_interpolate_and_differentiate() {
    use num_dual::Dual64;
    use std::sync::Arc;
    let table = |re_k: u32| {
        Arc::new(
            SectionData::from_file(data(&format!("airfoils/naca4412_re{re_k}k_n6.csv"))).unwrap(),
        )
    };
    let single = |re_k: u32| {
        let mut p = prop().clone();
        // the single-table propeller with that table: one "sweep" of a single Re,
        // written as two copies at Re and 2 Re (both the same table)
        let t = table(re_k);
        let mut t2 = (*t).clone();
        t2.reynolds *= 2.0;
        p = p.with_reynolds_sections(vec![t, Arc::new(t2)]).unwrap();
        p
    };
    let sweep = prop()
        .clone()
        .with_reynolds_sections([20, 45, 100, 200].map(table).to_vec())
        .unwrap();
    for (om, u, w) in [
        (300.0f64, 0.0f64, 0.0f64),
        (600.0, 5.0, 2.0),
        (900.0, 12.0, -3.0),
    ] {
        let t = |p: &Propeller| p.solve(1.225, om, u, w).thrust_n;
        let (lo, hi) = (t(&single(20)), t(&single(200)));
        let mid = t(&sweep);
        println!("omega {om}: thrust Re 20k {lo:.4} N, by Reynolds {mid:.4} N, Re 200k {hi:.4} N");
        assert!(mid > lo.min(hi) - 1e-9 && mid < lo.max(hi) + 1e-9);
    }
    // held at the ends: a tiny propeller turning slowly sits below 20k everywhere
    let slow = |p: &Propeller| p.solve(1.225, 20.0f64, 0.0, 0.0).thrust_n;
    approx::assert_relative_eq!(slow(&sweep), slow(&single(20)), max_relative = 1e-12);
    // too few tables, or two at one Reynolds number, are refused
    assert!(prop()
        .clone()
        .with_reynolds_sections(vec![table(20)])
        .is_err());
    assert!(prop()
        .clone()
        .with_reynolds_sections(vec![table(20), table(20)])
        .is_err());
    // derivatives through ln Re: d thrust / d omega against central differences
    for (om, u, w) in [(450.0, 3.0, 1.0), (800.0, 10.0, 0.0)] {
        let d = sweep
            .solve(
                1.225,
                Dual64::from_re(om).derivative(),
                Dual64::from(u),
                Dual64::from(w),
            )
            .thrust_n;
        let h = 1e-4;
        let fd = (sweep.solve(1.225, om + h, u, w).thrust_n
            - sweep.solve(1.225, om - h, u, w).thrust_n)
            / (2.0 * h);
        println!(
            "omega {om}: dT/domega exact {:.9e}, central {fd:.9e}",
            d.eps
        );
        assert!((d.eps - fd).abs() <= 1e-6 * fd.abs(), "{} vs {fd}", d.eps);
        assert_eq!(d.re, sweep.solve(1.225, om, u, w).thrust_n);
    }
}

//! Physics of the vehicle model: continuity through 0, 90 and 180 deg, cancelling
//! torque reactions, elevator sign, ballistic flight with the forces off, and the
//! vehicle-file loader's errors.
use std::path::Path;
use std::sync::OnceLock;
use tailsit_aero::HldConfig;
use tailsit_dynamics::model::{reference_vehicle_path, ModelSwitches};
use tailsit_dynamics::sim::{simulate, ControlSchedule, SimSettings};
use tailsit_dynamics::*;

fn vehicle() -> &'static Vehicle {
    static V: OnceLock<Vehicle> = OnceLock::new();
    V.get_or_init(|| Vehicle::reference(HldConfig::None).unwrap())
}

#[test]
fn forces_are_continuous_through_0_90_and_180_deg() {
    let v = vehicle();
    let u = Control::new(0.0, 7.0);
    for speed in [3.0, 10.0] {
        let eval = |a: f64| {
            let d = v.forces(
                &State::new(speed * a.cos(), speed * a.sin(), 0.3, 0.0, 0.0, 0.0, 600.0),
                &u,
            );
            [d.x_force_n, d.z_force_n, d.pitch_moment_nm]
        };
        let step = 0.01f64.to_radians();
        let mut prev = eval(-std::f64::consts::PI);
        let mut worst = 0.0f64;
        let mut a = -std::f64::consts::PI + step;
        while a <= std::f64::consts::PI {
            let cur = eval(a);
            for k in 0..3 {
                worst = worst.max((cur[k] - prev[k]).abs());
            }
            prev = cur;
            a += step;
        }
        println!("V = {speed} m/s: largest change of X, Z or M over a 0.01 deg step of alpha: {worst:.4}");
        // a jump would show as a change far above the smooth variation (forces ~ 10 N over ~ 1 rad)
        assert!(worst < 0.05, "discontinuity: {worst}");
    }
}

#[test]
fn counter_rotating_propellers_cancel_torque_reactions() {
    let v = vehicle();
    // loaded propellers (the low-pitch 11x4.7 at 16 m/s needs ~950 rad/s for thrust)
    for (uu, ww, om) in [(0.0, 0.0, 650.0), (8.0, 3.0, 650.0), (16.0, 0.5, 950.0)] {
        let d = v.forces(
            &State::new(uu, ww, 0.5, 0.0, 0.0, 0.0, om),
            &Control::new(0.0, 7.0),
        );
        assert!(d.prop_torque_nm > 0.05, "{}", d.prop_torque_nm);
        assert!(
            d.roll_torque_reaction_nm.abs() < 1e-12,
            "net roll torque {}",
            d.roll_torque_reaction_nm
        );
    }
}

#[test]
fn elevator_trailing_edge_down_pitches_nose_down() {
    let v = vehicle();
    for x in [
        State::new(0.0, 0.0, 1.4, 0.0, 0.0, 0.0, 600.0),
        State::new(14.0, 1.0, 0.1, 0.0, 0.0, 0.0, 500.0),
    ] {
        let m = |de: f64| {
            v.forces(&x, &Control::new(de.to_radians(), 6.5))
                .pitch_moment_nm
        };
        assert!(
            m(5.0) < m(0.0) && m(0.0) < m(-5.0),
            "M(+5) {} M(0) {} M(-5) {}",
            m(5.0),
            m(0.0),
            m(-5.0)
        );
    }
}

#[test]
fn ballistic_flight_with_forces_off_is_exact() {
    let mut v = vehicle().clone();
    v.switches = ModelSwitches {
        aerodynamics: false,
        propulsion: false,
    };
    let g = v.spec.environment.g_m_s2;
    let (theta, u0, w0) = (0.4f64, 12.0, -2.0);
    let x0 = State::new(u0, w0, theta, 0.0, 0.0, 100.0, 300.0);
    let mut last = x0;
    let t_end = 3.0;
    simulate(
        &v,
        &x0,
        &ControlSchedule::constant(Control::new(0.0, 5.0)),
        &SimSettings {
            duration_s: t_end,
            step_s: 0.01,
            ..Default::default()
        },
        &mut |s| last = s.state,
    )
    .unwrap();
    let (vx, vz) = (
        u0 * theta.cos() + w0 * theta.sin(),
        u0 * theta.sin() - w0 * theta.cos(),
    );
    let (x, h) = (vx * t_end, 100.0 + vz * t_end - 0.5 * g * t_end * t_end);
    println!(
        "ballistic: X error {:.2e} m, H error {:.2e} m",
        (last.x_m() - x).abs(),
        (last.h_m() - h).abs()
    );
    assert!((last.x_m() - x).abs() < 1e-10 && (last.h_m() - h).abs() < 1e-10);
    assert_eq!(last.omega_rad_s(), 300.0);
    // with a pitch rate the body axes rotate; energy is conserved to RK4 accuracy
    let x0 = State::new(u0, w0, theta, 0.8, 0.0, 100.0, 300.0);
    let e = |s: &State| 0.5 * (s.u_m_s().powi(2) + s.w_m_s().powi(2)) + g * s.h_m();
    let mut worst = 0.0f64;
    let e0 = e(&x0);
    simulate(
        &v,
        &x0,
        &ControlSchedule::constant(Control::new(0.0, 5.0)),
        &SimSettings {
            duration_s: t_end,
            step_s: 0.005,
            ..Default::default()
        },
        &mut |s| worst = worst.max((e(&s.state) - e0).abs() / e0),
    )
    .unwrap();
    println!("relative energy drift with Q = 0.8 rad/s: {worst:.2e}");
    assert!(worst < 1e-9);
}

#[test]
fn vehicle_file_errors_name_file_field_and_value() {
    let text = tailsit_aero::table::read_text(&reference_vehicle_path()).unwrap();
    let p = Path::new("my_vehicle.toml");
    let check = |t: &str, needles: &[&str]| {
        let e = VehicleSpec::from_toml_str(t, p).unwrap_err().to_string();
        for n in needles {
            assert!(e.contains(n), "'{n}' not in: {e}");
        }
    };
    check(
        &text.replace("mass_kg = 2.0", "mass_kg = -2.0"),
        &["my_vehicle.toml", "mass.mass_kg", "-2"],
    );
    check(
        &text.replace("span_m = 1.0 ", "span_m = 0.0 "),
        &["my_vehicle.toml", "wing.span_m", "positive"],
    );
    check(
        &text.replace("span_m = 1.0 ", "span_m = 100.0 "),
        &["wing.span_m", "100", "unit"],
    );
    check(
        &text.replace("chord_m = 0.25", "chord_m = \"wide\""),
        &["my_vehicle.toml", "chord_m"],
    );
    check(
        &text.replace("chord_m = 0.25", "cord_m = 0.25"),
        &["my_vehicle.toml", "cord_m"],
    );
    check(
        &text.replace("mass_kg = 2.0", "# no mass"),
        &["my_vehicle.toml", "mass.mass_kg", "missing"],
    );
    check(
        &text.replace("hld = \"none\"", "hld = \"fowler\""),
        &["my_vehicle.toml", "fowler"],
    );
    check(
        &text.replace("spin = -1.0", "spin = 0.5"),
        &["propulsion.mounts[1].spin"],
    );
    check(
        &format!("{text}\n[propulsion.metamodel]\ntail_degree = 3\n"),
        &["my_vehicle.toml", "propulsion.metamodel.tail_degree", "3"],
    );
    assert!(VehicleSpec::from_toml_str(
        &format!("{text}\n[propulsion.metamodel]\ntail_degree = 1\n"),
        p
    )
    .is_ok());
    assert!(VehicleSpec::from_toml_str(&text, p).is_ok());
}

/// The vehicle file's `propulsion.model` takes the names the CLI's `--propeller`, the
/// wheel and the docs use (`bemt_table` was `bemttable` in files only), and writes them
/// back the same way.
#[test]
fn vehicle_file_propeller_model_names_are_the_cli_names() {
    use tailsit_dynamics::spec::PropellerModelKind as K;
    let path = reference_vehicle_path();
    let text = tailsit_aero::table::read_text(&path).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("model = "))
        .expect("the reference names its propeller model");
    for k in [K::Metamodel, K::Bemt, K::Table, K::BemtTable] {
        let t = text.replace(line, &format!("model = \"{}\"", k.name()));
        let spec =
            VehicleSpec::from_toml_str(&t, &path).unwrap_or_else(|e| panic!("{}: {e}", k.name()));
        assert_eq!(spec.propulsion.model, k);
        assert_eq!(k.name().parse::<K>().unwrap(), k);
        let written = toml::to_string(&spec.propulsion).unwrap();
        assert!(
            written.contains(&format!("model = \"{}\"", k.name())),
            "{written}"
        );
    }
    // the earlier file spelling is still read
    let t = text.replace(line, "model = \"bemttable\"");
    assert_eq!(
        VehicleSpec::from_toml_str(&t, &path)
            .unwrap()
            .propulsion
            .model,
        K::BemtTable
    );
}

#[test]
fn metamodel_and_bemt_agree_on_the_vehicle() {
    let v = vehicle();
    let b = v
        .clone()
        .with_propeller_model(spec::PropellerModelKind::Bemt)
        .unwrap();
    let x = State::new(9.0, 3.0, 0.6, 0.0, 0.0, 0.0, 520.0);
    let u = Control::new(-0.1, 5.5);
    let (dm, db) = (v.forces(&x, &u), b.forces(&x, &u));
    println!(
        "thrust metamodel {:.3} N, BEMT {:.3} N",
        dm.thrust_n, db.thrust_n
    );
    assert!((dm.thrust_n - db.thrust_n).abs() < 0.15);
    assert!((dm.z_force_n - db.z_force_n).abs() < 0.3);
}

/// The reference vehicle with the slipstream carried by the crossflow (and nothing
/// else changed).
fn skewed_vehicle() -> Vehicle {
    use tailsit_aero::slipstream::SlipstreamPath;
    use tailsit_dynamics::spec::VehicleSpec;
    let path = reference_vehicle_path();
    let mut spec = VehicleSpec::from_file(&path).unwrap();
    spec.propulsion.slipstream = SlipstreamPath::Skewed;
    Vehicle::build(spec, &path).unwrap()
}

#[test]
fn skewed_slipstream_leaves_the_wing_at_high_incidence_and_not_at_zero() {
    let skewed = skewed_vehicle();
    let straight = vehicle();
    let u = Control::new(0.0, 7.0);
    let frac = |v: &Vehicle, speed: f64, alpha_deg: f64| {
        let a = alpha_deg.to_radians();
        v.forces(
            &State::new(speed * a.cos(), speed * a.sin(), a, 0.0, 0.0, 0.0, 650.0),
            &u,
        )
        .immersed_fraction
    };
    // no crossflow: the same immersion
    let (s0, k0) = (frac(straight, 10.0, 0.0), frac(&skewed, 10.0, 0.0));
    assert!((s0 - k0).abs() < 1e-12, "{s0} vs {k0}");
    // with crossflow the stream is carried off the wing: less of it is immersed (the
    // wing is 0.21 m behind the disks, so the effect is small there; the tail, 0.71 m
    // behind, leaves the stream first)
    for ad in [20.0, 45.0, 70.0] {
        let (s, k) = (frac(straight, 4.0, ad), frac(&skewed, 4.0, ad));
        println!("wing immersed fraction at 4 m/s, {ad} deg: straight {s:.3}, skewed {k:.3}");
        assert!(k < s, "{ad} deg: {k} vs {s}");
    }
    // and the immersion falls monotonically with incidence at low speed
    let mut prev = 2.0;
    for ad in [0.0, 10.0, 20.0, 30.0, 45.0, 60.0] {
        let f = frac(&skewed, 4.0, ad);
        assert!(f <= prev + 1e-9, "{ad} deg: {f} after {prev}");
        prev = f;
    }
}

#[test]
fn skewed_slipstream_leaves_the_tail_before_the_wing() {
    let skewed = skewed_vehicle();
    let straight = vehicle();
    let u = Control::new(0.0, 7.0);
    let fracs = |v: &Vehicle, speed: f64, alpha_deg: f64| {
        let a = alpha_deg.to_radians();
        let d = v.forces(
            &State::new(speed * a.cos(), speed * a.sin(), a, 0.0, 0.0, 0.0, 650.0),
            &u,
        );
        (d.immersed_fraction, d.tail_immersed_fraction)
    };
    // the straight stream (the paper's) keeps the tail immersed at every incidence (its
    // share changes only with the tube's contraction); at zero incidence both paths
    // immerse the same share, and it is a share (0..1)
    let (_, t0) = fracs(straight, 8.0, 0.0);
    assert!(t0 > 0.1 && t0 <= 1.0, "{t0}");
    for k in 0..=18 {
        let ad = 5.0 * k as f64;
        let (t, ts) = (fracs(straight, 8.0, ad).1, fracs(&skewed, 8.0, ad).1);
        println!("tail at 8 m/s, {ad} deg: straight {t:.3}, skewed {ts:.3}");
        assert!(t > 0.5 * t0 && t <= 1.0, "straight, {ad} deg: {t} vs {t0}");
        assert!(ts <= t + 1e-12, "{ad} deg: skewed {ts}, straight {t}");
    }
    assert!((fracs(&skewed, 8.0, 0.0).1 - t0).abs() < 1e-12);
    // carried by the crossflow: the tail's share falls monotonically with incidence,
    // is gone by 45 deg at 8 m/s, and falls faster than the wing's (0.71 m behind the
    // disks against 0.21 m)
    let mut prev = 2.0;
    for k in 0..=18 {
        let ad = 5.0 * k as f64;
        let (w, t) = fracs(&skewed, 8.0, ad);
        println!("8 m/s, {ad} deg: wing {w:.3}, tail {t:.3}");
        assert!(t <= prev + 1e-9, "{ad} deg: {t} after {prev}");
        prev = t;
        let (w0, _) = fracs(&skewed, 8.0, 0.0);
        if ad > 0.0 && w > 0.0 {
            assert!(t / t0 < w / w0, "{ad} deg: tail {t} wing {w}");
        }
    }
    assert!(fracs(&skewed, 8.0, 45.0).1 < 1e-9);
}

#[test]
fn model_sets_set_their_fields_and_nothing_else() {
    use tailsit_aero::propeller::Inflow;
    use tailsit_aero::slipstream::SlipstreamPath;
    use tailsit_dynamics::spec::ModelSet;
    let paper = vehicle().clone();
    // the reference vehicle is the paper's set; asking for it changes nothing
    assert_eq!(paper.models(), Some(ModelSet::Paper));
    let same = paper.clone().with_models(ModelSet::Paper).unwrap();
    assert_eq!(same.spec, paper.spec);
    let val = paper
        .clone()
        .with_hld(tailsit_aero::HldConfig::Slats)
        .with_models(ModelSet::Validated)
        .unwrap();
    assert_eq!(val.models(), Some(ModelSet::Validated));
    assert_eq!(
        val.hld(),
        tailsit_aero::HldConfig::Slats,
        "configuration kept"
    );
    assert_eq!(val.spec.propulsion.inflow, Inflow::AnnularPrandtl);
    assert_eq!(val.spec.propulsion.slipstream, SlipstreamPath::Skewed);
    assert_eq!(
        val.spec.propulsion.sections,
        tailsit_aero::propeller::Sections::Reynolds
    );
    assert_eq!(val.propeller().sections(), val.spec.propulsion.sections);
    // the surrogate: the network in both sets (the rule in ModelSet's docs, with the
    // measured propeller); the direct BEMT is kept by both
    use tailsit_dynamics::spec::PropellerModelKind as K;
    assert_eq!(paper.spec.propulsion.model, K::Metamodel);
    assert_eq!(val.spec.propulsion.model, K::Metamodel);
    let mut direct = paper.spec.propulsion.clone();
    direct.model = K::Bemt;
    for set in ModelSet::ALL {
        let mut d = direct.clone();
        set.apply(&mut d);
        assert_eq!(d.model, K::Bemt, "{set} replaced the direct BEMT");
    }
    let mut back = val.spec.clone();
    ModelSet::Paper.apply(&mut back.propulsion);
    back.wing.hld = paper.spec.wing.hld;
    assert_eq!(back, paper.spec, "only the set's fields differ");
    // the physics moves: tip loss lowers the static thrust at a shaft speed, and at
    // 45 deg the skewed stream has left the tail
    let u = Control::new(0.0, 7.0);
    let hover = State::new(0.0, 0.0, 1.57, 0.0, 0.0, 0.0, 650.0);
    let (tp, tv) = (
        paper.forces(&hover, &u).thrust_n,
        val.forces(&hover, &u).thrust_n,
    );
    println!("static thrust at 650 rad/s: paper {tp:.3} N, validated {tv:.3} N");
    assert!(tv < tp, "{tv} vs {tp}");
    let a = 45f64.to_radians();
    let x = State::new(8.0 * a.cos(), 8.0 * a.sin(), a, 0.0, 0.0, 0.0, 650.0);
    assert!(paper.forces(&x, &u).tail_immersed_fraction > 0.5);
    assert!(val.forces(&x, &u).tail_immersed_fraction < 1e-9);
    assert!("exact"
        .parse::<ModelSet>()
        .unwrap_err()
        .contains("paper or validated"));
    for m in ModelSet::ALL {
        assert_eq!(m.name().parse::<ModelSet>().unwrap(), m);
    }
}

/// The gear and other components' drag (the paper's `C_Dg`, Section III.G): built up
/// from the vehicle file's components, given directly, or the paper's 0.01; it acts
/// through the CG against the airflow, so two vehicles that differ only in it differ
/// at any state by `q S_w dC_Dg` along the air velocity and not at all in moment.
#[test]
fn gear_drag_is_built_up_from_its_components_and_acts_through_the_cg() {
    use tailsit_dynamics::spec::{GearSpec, VehicleSpec, PAPER_GEAR_CD_ON_WING_AREA};
    let v = vehicle();
    let s_w = v.wing_area_m2();
    // the reference's build-up, by hand from its file's table
    let sum = 4.0 * 6.0e-4 * 1.0 + 2.0 * 6.16e-4 * 0.5 + 2.0 * 1.44e-4 * 0.8;
    let built = v.spec.gear.cd_on_wing_area(s_w);
    approx::assert_relative_eq!(built, 1.1 * sum / s_w, max_relative = 1e-12);
    assert_eq!(
        GearSpec::default().cd_on_wing_area(s_w),
        PAPER_GEAR_CD_ON_WING_AREA
    );
    assert_eq!(GearSpec::coefficient(0.02).cd_on_wing_area(s_w), 0.02);

    let path = reference_vehicle_path();
    let mut spec = v.spec.clone();
    spec.gear = GearSpec::coefficient(built + 0.01);
    let draggier = Vehicle::build(spec, &path).unwrap();
    let rho = v.spec.environment.rho_kg_m3;
    for (u, w, q) in [(12.0, 1.5, 0.2), (3.0, -4.0, -0.5), (-2.0, 6.0, 0.0)] {
        let x = State::new(u, w, 0.3, q, 0.0, 0.0, 600.0);
        let c = Control::new(0.05, 7.0);
        let (a, b) = (v.forces(&x, &c), draggier.forces(&x, &c));
        let qbar = 0.5 * rho * (u * u + w * w);
        let dd = qbar * s_w * 0.01;
        let speed = (u * u + w * w).sqrt();
        approx::assert_relative_eq!(
            a.x_force_n - b.x_force_n,
            dd * u / speed,
            max_relative = 1e-9
        );
        approx::assert_relative_eq!(
            a.z_force_n - b.z_force_n,
            dd * w / speed,
            max_relative = 1e-9
        );
        assert_eq!(a.pitch_moment_nm, b.pitch_moment_nm);
    }

    // a file with both forms, and bad components, are refused naming the field
    let text = tailsit_aero::table::read_text(&path).unwrap();
    let both = text.replace("[gear]\n", "[gear]\ncd_on_wing_area = 0.01\n");
    let e = VehicleSpec::from_toml_str(&both, &path)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("gear.cd_on_wing_area") && e.contains("not both"),
        "{e}"
    );
    let negative = text.replace("area_m2 = 6.0e-4, cd = 1.0", "area_m2 = -6.0e-4, cd = 1.0");
    let e = VehicleSpec::from_toml_str(&negative, &path)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("gear.components[0] (support gear legs).area_m2"),
        "{e}"
    );
    let lp = text.replace("leakage_protuberance = 0.10", "leakage_protuberance = 1.5");
    let e = VehicleSpec::from_toml_str(&lp, &path)
        .unwrap_err()
        .to_string();
    assert!(e.contains("gear.leakage_protuberance"), "{e}");
}

/// The angles the stall limits constrain stay continuous as the skewed slipstream
/// leaves the tail: over incidence at 4, 8 and 12 m/s (650 rad/s), the largest change of
/// the tail's constrained angle between neighbouring samples halves when the sampling
/// step halves (a jump would stay: before the blend the angle jumped from the immersed
/// mean to the free angle, by ~20 deg, where the last immersed area vanished); the angle
/// equals the free angle with no immersed area; and the straight slipstream (the paper
/// set) keeps more than the blend's 10 % of the tail and wing immersed over the whole
/// incidence range, so the blend never acts there.
#[test]
fn constrained_angles_are_continuous_where_the_slipstream_leaves_the_surface() {
    use tailsit_dynamics::forces::IMMERSED_BLEND_FRACTION;
    let skewed = skewed_vehicle();
    let u = Control::new(0.0, 7.0);
    for speed in [4.0, 8.0, 12.0] {
        let at = |v: &Vehicle, ad: f64| {
            let a = ad.to_radians();
            v.forces(
                &State::new(speed * a.cos(), speed * a.sin(), a, 0.0, 0.0, 0.0, 650.0),
                &u,
            )
        };
        // largest change between neighbours over -90..90 deg at a step (deg), for the
        // tail's and the immersed wing's constrained angles
        let sweep = |step: f64| {
            let (mut tail, mut wing, mut left, mut blended) = (0.0f64, 0.0f64, false, 0usize);
            let mut prev = at(&skewed, -90.0);
            let n = (180.0 / step).round() as usize;
            for k in 1..=n {
                let ad = -90.0 + step * k as f64;
                let d = at(&skewed, ad);
                tail = tail.max((d.alpha_tail_rad - prev.alpha_tail_rad).to_degrees().abs());
                wing = wing.max(
                    (d.alpha_wing_immersed_rad - prev.alpha_wing_immersed_rad)
                        .to_degrees()
                        .abs(),
                );
                let f = d.tail_immersed_fraction;
                if f == 0.0 {
                    left = true;
                    assert_eq!(d.alpha_tail_rad, d.alpha_tail_free_rad, "{ad} deg");
                } else if f < IMMERSED_BLEND_FRACTION {
                    blended += 1;
                }
                prev = d;
            }
            (tail, wing, left, blended)
        };
        let (t1, w1, left, blended) = sweep(0.01);
        let (t2, w2, _, _) = sweep(0.005);
        println!(
            "{speed} m/s: tail leaves the skewed stream: {left}; {blended} samples blended; largest step of the tail's angle {t1:.4} deg per 0.01 deg, {t2:.4} per 0.005 deg; wing {w1:.4}, {w2:.4}"
        );
        assert!(
            left && blended > 0,
            "{speed} m/s: the case is not exercised"
        );
        assert!(
            t2 < 0.6 * t1 && t1 < 1.0,
            "{speed} m/s: tail {t1} -> {t2} deg"
        );
        assert!(
            w2 < 0.6 * w1 && w1 < 1.0,
            "{speed} m/s: wing {w1} -> {w2} deg"
        );
        // the paper's straight stream: never below the blend's fraction
        for k in 0..=180 {
            let d = at(vehicle(), -90.0 + k as f64);
            assert!(
                d.tail_immersed_fraction > IMMERSED_BLEND_FRACTION
                    && d.immersed_fraction > IMMERSED_BLEND_FRACTION,
                "{speed} m/s: straight stream immerses {} of the tail",
                d.tail_immersed_fraction
            );
        }
    }
}

/// Mounts at one position share one slipstream computation and one immersed portion
/// per surface (and one fin drag): the same forces, to round-off, as when every
/// mount is evaluated on its own (the mounts 1 nm apart in x, which the grouping
/// treats as distinct), on both slipstream paths and at states across the circle.
#[test]
fn mounts_at_one_position_give_the_forces_of_separate_mounts() {
    use tailsit_aero::slipstream::SlipstreamPath;
    let base = Vehicle::reference(HldConfig::Slats).unwrap();
    for path in [SlipstreamPath::Straight, SlipstreamPath::Skewed] {
        let mut spec = base.spec.clone();
        spec.propulsion.slipstream = path;
        let grouped = Vehicle::build(spec.clone(), &base.source).unwrap();
        spec.propulsion.mounts[1].x_m += 1e-9;
        let separate = Vehicle::build(spec, &base.source).unwrap();
        let u = Control::new(0.1, 7.0);
        for (a_deg, speed, q) in [
            (0.0, 12.0, 0.0),
            (8.0, 6.0, 0.3),
            (35.0, 4.0, -0.5),
            (80.0, 9.0, 0.1),
            (-120.0, 5.0, 0.0),
            (170.0, 3.0, 0.2),
        ] {
            let a = f64::to_radians(a_deg);
            let x = State::new(speed * a.cos(), speed * a.sin(), 0.4, q, 0.0, 0.0, 650.0);
            let (dg, ds) = (grouped.forces(&x, &u), separate.forces(&x, &u));
            for (name, g, s) in [
                ("X", dg.x_force_n, ds.x_force_n),
                ("Z", dg.z_force_n, ds.z_force_n),
                ("M", dg.pitch_moment_nm, ds.pitch_moment_nm),
                ("tail alpha", dg.alpha_tail_rad, ds.alpha_tail_rad),
                (
                    "immersed fraction",
                    dg.immersed_fraction,
                    ds.immersed_fraction,
                ),
            ] {
                assert!(
                    (g - s).abs() <= 1e-7 * s.abs().max(1e-2),
                    "{path:?} at {a_deg} deg, {speed} m/s: {name} {g} grouped vs {s} separate"
                );
            }
        }
    }
}

#[test]
fn a_counted_model_counts_each_kind_and_answers_as_the_model() {
    use tailsit_dynamics::{Counted, Dual1, Dual2, Dual4, Dynamics};
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let c = Counted::new(v.clone());
    let x = State::new(9.0, 3.0, 0.6, 0.01, 0.0, 0.0, 520.0);
    let u = Control::new(-0.1, 5.5);
    assert_eq!(c.derivative(&x, &u).0 .0, v.derivative(&x, &u).0 .0);
    let x1: [Dual1; 7] = std::array::from_fn(|i| Dual1::from_re(x.0[i]));
    let u1: [Dual1; 2] = std::array::from_fn(|i| Dual1::from_re(u.0[i]));
    let _ = c.derivative_dual(&x1, &u1);
    let _ = c.state_derivative_dual(&x1, &u1);
    let ja = c.jacobians(&x, &u);
    assert_eq!(ja.a, v.jacobians(&x, &u).a);
    let x4: [Dual4; 7] = std::array::from_fn(|i| Dual4::from_re(x.0[i]));
    let u4: [Dual4; 2] = std::array::from_fn(|i| Dual4::from_re(u.0[i]));
    let _ = c.derivative_dual4(&x4, &u4);
    let x2: [Dual2; 7] = std::array::from_fn(|i| Dual2::from_re(x.0[i]));
    let u2: [Dual2; 2] = std::array::from_fn(|i| Dual2::from_re(u.0[i]));
    let _ = c.derivative_dual2(&x2, &u2);
    let _ = c.state_derivative_dual2(&x2, &u2);
    assert_eq!(
        (c.values(), c.duals(), c.duals4(), c.duals2()),
        (1, 3, 1, 2)
    );
    assert_eq!(c.limits(), v.limits());
    c.reset();
    assert_eq!(
        (c.values(), c.duals(), c.duals4(), c.duals2()),
        (0, 0, 0, 0)
    );
}

/// The model's dense four-direction dual (`Dual4`) against num-dual's `DualSVec64<4>`
/// through the whole build-up (the same generic source), at seeded states of both model
/// sets and a vehicle of many propellers (the build-up's large copy): the real parts bit
/// for bit, the derivatives the same numbers (a zero may differ in sign).
#[test]
fn the_dense_four_direction_dual_gives_num_duals_numbers() {
    use tailsit_aero::real::{gradient, DualSVec64};
    use tailsit_dynamics::Dual4;
    let mut s = 99u64;
    let mut uni = |lo: f64, hi: f64| {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
    };
    let base = Vehicle::reference(HldConfig::Slats).unwrap();
    let mut many = base.spec.clone();
    let m0 = many.propulsion.mounts[0];
    many.propulsion.mounts = (0..6)
        .map(|i| {
            let mut m = m0;
            m.y_m = -0.5 + 0.2 * i as f64;
            m
        })
        .collect();
    let vehicles = [
        Vehicle::reference(HldConfig::None).unwrap(),
        Vehicle::reference(HldConfig::FlapsSlats)
            .unwrap()
            .with_models("validated".parse().unwrap())
            .unwrap(),
        Vehicle::build(many, &base.source).unwrap(),
    ];
    for v in &vehicles {
        for _ in 0..200 {
            let x = [
                uni(-5.0, 25.0),
                uni(-15.0, 15.0),
                uni(-3.2, 3.2),
                uni(-3.0, 3.0),
                0.0,
                uni(0.0, 10.0),
                uni(100.0, 1100.0),
            ];
            let c = [uni(-0.6, 0.6), uni(3.0, 10.0)];
            let g: [[f64; 4]; 9] = std::array::from_fn(|_| std::array::from_fn(|_| uni(-1.0, 1.0)));
            let dense_in = |i: usize, val: f64| Dual4::with_gradient(val, g[i]);
            let nd_in = |i: usize, val: f64| {
                let mut z = DualSVec64::<4>::from_re(val);
                z.eps = num_dual::Derivative::some(g[i].into());
                z
            };
            let (fd, dd) = v.derivative_generic(
                &std::array::from_fn(|i| dense_in(i, x[i])),
                &std::array::from_fn(|i| dense_in(7 + i, c[i])),
            );
            let (fn4, dn) = v.derivative_generic(
                &std::array::from_fn(|i| nd_in(i, x[i])),
                &std::array::from_fn(|i| nd_in(7 + i, c[i])),
            );
            let mut pairs: Vec<(Dual4, DualSVec64<4>)> = fd.into_iter().zip(fn4).collect();
            pairs.extend([
                (dd.thrust_n, dn.thrust_n),
                (dd.alpha_tail_rad, dn.alpha_tail_rad),
                (dd.q_immersed_pa, dn.q_immersed_pa),
                (dd.pitch_moment_nm, dn.pitch_moment_nm),
                (dd.motor_current_a, dn.motor_current_a),
                (dd.tail_immersed_fraction, dn.tail_immersed_fraction),
            ]);
            for (a, b) in pairs {
                assert_eq!(a.re.to_bits(), b.re.to_bits(), "at {x:?} {c:?}");
                assert_eq!(gradient(&a), gradient(&b), "at {x:?} {c:?}");
            }
        }
    }
}

#[test]
fn the_propeller_range_flag_follows_the_selected_model() {
    use tailsit_dynamics::spec::PropellerModelKind as K;
    let net = vehicle();
    let bemt = net.clone().with_propeller_model(K::Bemt).unwrap();
    let control = Control::new(0.0, 6.0);
    let at = |v: &Vehicle, omega: f64| {
        v.derivative(&State::new(8.0, 0.5, 0.1, 0.0, 0.0, 0.0, omega), &control)
            .1
            .in_model_range
    };
    // the network holds over its training box (250..1000 rad/s) and is clamped to the
    // box's faces outside it; the direct BEMT describes any turning propeller
    assert!(at(net, 500.0) && at(&bemt, 500.0));
    assert!(!at(net, 100.0) && at(&bemt, 100.0));
    assert!(!at(net, 5000.0) && at(&bemt, 5000.0));
    for omega in [0.0, -100.0] {
        assert!(!at(net, omega) && !at(&bemt, omega), "{omega}");
    }
    assert!(!net.propeller_in_range(100.0, 0.0, 0.0));
    assert!(net.propeller_in_range(600.0, 2.0, 1.0));
    assert_eq!(
        bemt.propeller_in_range(0.0, 0.0, 0.0),
        Vehicle::bemt_in_range(0.0)
    );
}

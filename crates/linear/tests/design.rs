//! The design summary of the reference vehicle against the design checks written in
//! its file's comments (data/vehicles/reference.toml): geometry, thrust-to-weight,
//! hover throttle, and the static margin. The file's textbook estimate of the static
//! margin (28 % c, from V_H, a_t/a_w and d eps/d alpha) holds in the model at speed
//! only, and the comment says why and gives the model's values; the summary, which
//! computes the margin from the model (neutral point where dM/d alpha = 0 with thrust
//! held), must reproduce those stated values to 0.5 % c. The CG is the one the file's
//! design rule places (`reference_cg_is_the_most_aft_meeting_its_margin_rule`).
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_linear::design::{design_summary, DesignSettings};
use tailsit_linear::ModeKind;

#[test]
fn reference_vehicle_summary_matches_its_design_checks() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let d = design_summary(&v, &DesignSettings::default()).unwrap();
    approx::assert_relative_eq!(d.aspect_ratio, 4.0, max_relative = 1e-12);
    assert!(
        (d.wing_loading_n_m2 - 78.0).abs() < 0.5,
        "{}",
        d.wing_loading_n_m2
    );
    assert!((d.tail_volume - 0.62).abs() < 0.005, "{}", d.tail_volume);
    // comment: T/W 1.89 (the vehicle's metamodel, as the summary)
    assert!(
        (d.thrust_to_weight - 1.89).abs() < 0.01,
        "{}",
        d.thrust_to_weight
    );
    assert!(d.static_thrust_in_model_range);
    // comment: hover trims at 6.70 V, theta 78.6 deg
    assert!(
        (d.hover_throttle_v - 6.70).abs() < 0.01,
        "{}",
        d.hover_throttle_v
    );
    assert!(
        (d.hover_pitch_deg - 78.6).abs() < 0.1,
        "{}",
        d.hover_pitch_deg
    );
    // comment: the model's margin is 4.9 % at 10 m/s, 14.3 % at 12, 29.0 % at 14, 23.0 %
    // at 16, 25.4 % at 18 and 28.3 % at 20 m/s
    let sm = |s: f64| {
        d.static_margin
            .iter()
            .find(|m| (m.airspeed_m_s - s).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no margin at {s}: {:?}", d.static_margin))
            .static_margin
    };
    for (v, m) in [
        (10.0, 0.049),
        (12.0, 0.143),
        (14.0, 0.290),
        (16.0, 0.230),
        (18.0, 0.254),
        (20.0, 0.283),
    ] {
        assert!((sm(v) - m).abs() < 0.005, "{v} m/s: {}", sm(v));
    }
    // the comment's explanation: near the textbook 28 % at 14..20 m/s, smaller at low
    // speed where the slipstream carries much of the lift
    let textbook = 0.28;
    assert!((sm(20.0) - textbook).abs() < 0.05 && sm(10.0) < textbook / 2.0);
    // comment: the gear and other components built up to C_Dg = 0.0143
    assert!(
        (d.gear_cd_on_wing_area - 0.0143).abs() < 5e-5,
        "{}",
        d.gear_cd_on_wing_area
    );
    assert_eq!(d.gear_components.len(), 3);
    // Fig. 2's clean stall band (declared constraint of the reconstruction): level
    // flight infeasible somewhere in 4..8 m/s, and the gap reported
    assert!(!d.level_range_continuous);
    assert!(
        d.level_gaps_m_s.iter().any(|g| g[0] < 8.0 && g[1] > 4.0),
        "{:?}",
        d.level_gaps_m_s
    );
    // the table starts where the free wing flies
    assert!(d.static_margin[0].airspeed_m_s >= d.free_wing_stall_speed_m_s);
    // the modes the summary reports: hover unstable, cruise stable
    assert!(d
        .hover_modes
        .iter()
        .any(|m| m.kind == ModeKind::HoverPitchDivergence));
    assert!(d
        .cruise_modes
        .iter()
        .any(|m| m.kind == ModeKind::ShortPeriod));
    // glide: faster than the free wing's stall, descending
    assert!(d.best_glide_ratio > 1.0 && d.best_glide_gamma_deg < 0.0);
    assert!(d.best_glide_speed_m_s >= d.free_wing_stall_speed_m_s);
    println!("{d:#?}");
}

/// The reference's CG is where its design rule puts it (data/vehicles/README.md): the
/// static margin in clean level flight is at least 5 % c from 1.2 V_s to 20 m/s every
/// 0.5 m/s, and 5 mm further aft it is not (the most aft CG on the rule's 5 mm grid).
#[test]
fn reference_cg_is_the_most_aft_meeting_its_margin_rule() {
    use tailsit_linear::{margin_check, MarginRule};
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let rule = MarginRule::default();
    let here = margin_check(&v, &rule).unwrap();
    let mut spec = v.spec.clone();
    spec.move_cg_forward(-0.005);
    let aft = margin_check(&Vehicle::build(spec, &v.source).unwrap(), &rule).unwrap();
    println!(
        "file's CG: V_s {} m/s, smallest margin {:.4} from {} m/s; 5 mm aft: V_s {} m/s, smallest {:.4}",
        here.free_wing_stall_speed_m_s,
        here.min_static_margin,
        here.margins[0].airspeed_m_s,
        aft.free_wing_stall_speed_m_s,
        aft.min_static_margin
    );
    assert!(here.met && here.min_static_margin >= 0.05);
    assert!(here.margins[0].airspeed_m_s >= 1.2 * here.free_wing_stall_speed_m_s - 1e-9);
    assert_eq!(here.margins.last().unwrap().airspeed_m_s, 20.0);
    assert!(
        !aft.met && aft.min_static_margin < 0.05,
        "{}",
        aft.min_static_margin
    );
    // a rule nobody can meet is reported as not met, not as an error
    let strict = MarginRule {
        min_static_margin: 2.0,
        ..rule
    };
    assert!(!margin_check(&v, &strict).unwrap().met);
    assert!(margin_check(
        &v,
        &MarginRule {
            step_m_s: 0.0,
            ..rule
        }
    )
    .is_err());
}

#[test]
fn glide_ratio_is_lift_over_drag_of_the_glide_trim() {
    // at the best glide the flight-path angle is -atan(D/L): the summary's ratio and
    // angle are one number
    let v = Vehicle::reference(HldConfig::Flaps).unwrap();
    let d = design_summary(&v, &DesignSettings::default()).unwrap();
    approx::assert_relative_eq!(
        d.best_glide_ratio,
        -1.0 / d.best_glide_gamma_deg.to_radians().tan(),
        max_relative = 1e-12
    );
    assert_eq!(d.hld, "flaps");
    assert!(DesignSettings {
        airspeed_max_m_s: 0.5,
        ..Default::default()
    }
    .validate()
    .is_err());
}

/// Issue 16's propeller question, measured: with the validated BEMT (annular momentum,
/// Prandtl tip and hub loss) the reference's measured APC Slow Flyer 11x4.7 (the variant
/// file) hovers at 6.86 V (T/W 1.79) and level flight is feasible at every airspeed:
/// Fig. 2's clean stall band, a declared constraint of the reconstruction, is gone; so it
/// is for the earlier reconstruction's synthetic 11x7 with the same BEMT. With the paper's
/// uniform inflow (the model of the paper's figures) both propellers have the band.
/// Pinned so that a change of either shows.
#[test]
fn the_tip_loss_bemt_removes_the_clean_stall_band_of_the_reconstruction() {
    use tailsit_aero::propeller::Inflow;
    use tailsit_dynamics::spec::VehicleSpec;
    let variant = Vehicle::from_file(tailsit_aero::bundle::path(
        "vehicles/variant_apcsf11x4.7_tiploss.toml",
    ))
    .unwrap();
    let d = design_summary(&variant, &DesignSettings::default()).unwrap();
    println!(
        "APC SF 11x4.7, tip-loss BEMT: hover {:.3} V, T/W {:.3}, level gaps {:?}",
        d.hover_throttle_v, d.thrust_to_weight, d.level_gaps_m_s
    );
    assert!(
        (d.hover_throttle_v - 6.86).abs() < 0.03,
        "{}",
        d.hover_throttle_v
    );
    assert!(
        (d.thrust_to_weight - 1.79).abs() < 0.02,
        "{}",
        d.thrust_to_weight
    );
    assert!(d.level_range_continuous && d.level_gaps_m_s.is_empty());
    let path = tailsit_dynamics::model::reference_vehicle_path();
    for blade in ["../propellers/apcsf_11x4.7.csv", "../propellers/ts11x7.csv"] {
        for (inflow, band) in [(Inflow::Uniform, true), (Inflow::AnnularPrandtl, false)] {
            let mut spec = VehicleSpec::from_file(&path).unwrap();
            spec.propulsion.blade = blade.into();
            spec.propulsion.inflow = inflow;
            let v = Vehicle::build(spec, &path).unwrap();
            let d = design_summary(&v, &DesignSettings::default()).unwrap();
            println!("{blade}, {inflow:?}: level gaps {:?}", d.level_gaps_m_s);
            assert_eq!(!d.level_gaps_m_s.is_empty(), band, "{blade} {inflow:?}");
        }
    }
}

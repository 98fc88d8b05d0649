//! The design summary of the reference vehicle against the design checks written in
//! its file's comments (data/vehicles/reference.toml): geometry, thrust-to-weight,
//! hover throttle, and the static margin. The file's textbook estimate of the static
//! margin (16 % c, from V_H, a_t/a_w and d eps/d alpha) does not hold in the model,
//! and the comment says why and gives the model's values; the summary, which
//! computes the margin from the model (neutral point where dM/d alpha = 0 with thrust
//! held), must reproduce those stated values to 1.5 % c.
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
    // comment: T/W 2.3 (direct BEMT); the summary uses the vehicle's metamodel
    assert!(
        (d.thrust_to_weight - 2.3).abs() < 0.05,
        "{}",
        d.thrust_to_weight
    );
    assert!(d.static_thrust_in_model_range);
    // comment: hover trims at 5.9 V, theta 77 deg
    assert!(
        (d.hover_throttle_v - 5.9).abs() < 0.1,
        "{}",
        d.hover_throttle_v
    );
    assert!(
        (d.hover_pitch_deg - 77.0).abs() < 1.0,
        "{}",
        d.hover_pitch_deg
    );
    // comment: the model's margin is -5.7 % at 10 m/s, 6.1 % at 12, 17.4 % at 14, 10.2 %
    // at 16 and 14..15 % at 18..20 m/s
    let sm = |s: f64| {
        d.static_margin
            .iter()
            .find(|m| (m.airspeed_m_s - s).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no margin at {s}: {:?}", d.static_margin))
            .static_margin
    };
    for (v, m) in [
        (10.0, -0.057),
        (12.0, 0.061),
        (14.0, 0.174),
        (16.0, 0.102),
        (18.0, 0.153),
        (20.0, 0.139),
    ] {
        assert!((sm(v) - m).abs() < 0.005, "{v} m/s: {}", sm(v));
    }
    // the comment's explanation: near the textbook 16 % at 14..20 m/s, unstable below
    // 12 m/s where the slipstream carries much of the lift
    let textbook = 0.16;
    assert!((sm(20.0) - textbook).abs() < 0.05 && sm(10.0) < 0.0);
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
/// Prandtl tip and hub loss) the measured APC Slow Flyer 11x4.7 of the variant file
/// hovers at 6.86 V (T/W 1.79) and level flight is feasible at every airspeed: Fig. 2's
/// clean stall band, a declared constraint of the reconstruction, is gone; so it is
/// for the reference's synthetic 11x7 with the same BEMT (with the paper's uniform
/// inflow it has the band). Pinned so that a change of either shows.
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
    for (inflow, band) in [(Inflow::Uniform, true), (Inflow::AnnularPrandtl, false)] {
        let mut spec = VehicleSpec::from_file(&path).unwrap();
        spec.propulsion.inflow = inflow;
        let v = Vehicle::build(spec, &path).unwrap();
        let d = design_summary(&v, &DesignSettings::default()).unwrap();
        println!(
            "synthetic 11x7, {inflow:?}: level gaps {:?}",
            d.level_gaps_m_s
        );
        assert_eq!(!d.level_gaps_m_s.is_empty(), band, "{inflow:?}");
    }
}

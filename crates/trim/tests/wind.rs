//! Hover and vertical descent over a point in a steady headwind: the trims are the
//! no-wind trims at the air-relative velocity (hover in a headwind w = level flight at
//! w; descent at d = flight at sqrt(w^2 + d^2), gamma = -atan(d/w)), and the wind
//! limits per configuration are printed (a prediction, no verdict).
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_trim::*;

#[test]
fn hover_in_wind_is_the_air_relative_trim() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let ts = TrimSettings::default();
    let calm = hover_in_wind(&v, 0.0, 0.0, &ts);
    assert_eq!(calm.airspeed_m_s, 0.0);
    assert!(calm.feasible);
    let w6 = hover_in_wind(&v, 6.0, 0.0, &ts);
    assert_eq!((w6.airspeed_m_s, w6.gamma_deg), (6.0, 0.0));
    let level = trim_from_hover(&v, 6.0, 0.0, &ts);
    assert_eq!(
        w6.feasible,
        level.converged() && Margins::at(&v, &level).feasible()
    );
    let d = hover_in_wind(&v, 0.0, 2.0, &ts);
    approx::assert_relative_eq!(d.gamma_deg, -90.0, max_relative = 1e-12);
    let dw = hover_in_wind(&v, 4.0, 2.0, &ts);
    approx::assert_relative_eq!(dw.airspeed_m_s, 20f64.sqrt(), max_relative = 1e-12);
    approx::assert_relative_eq!(
        dw.gamma_deg,
        -(0.5f64.atan().to_degrees()),
        max_relative = 1e-12
    );
}

#[test]
fn wind_limits_per_configuration() {
    let ts = TrimSettings::default();
    for h in HldConfig::ALL {
        let v = Vehicle::reference(h).unwrap();
        let lim = wind_limits(&v, &[0.0, 1.0, 2.0], 20.0, 0.5, &ts);
        for l in &lim {
            println!(
                "{h}: descent {} m/s: feasible up to a {} m/s headwind (then {:?}); infeasible bands {:?}",
                l.descent_rate_m_s, l.largest_wind_m_s, l.limited_by.map(|k| k.name()), l.infeasible_bands_m_s
            );
            assert_eq!(l.points.len(), 41);
            // the limit is the last feasible step before the first infeasible one
            if let Some(i) = l.points.iter().position(|p| !p.feasible) {
                assert!(l.points[..i].iter().all(|p| p.feasible));
                if i > 0 {
                    assert_eq!(l.largest_wind_m_s, l.points[i - 1].headwind_m_s);
                }
            }
        }
        // calm hover is feasible in every configuration (the hover trims)
        assert!(lim[0].points[0].feasible);
    }
}

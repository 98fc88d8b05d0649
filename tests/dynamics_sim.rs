//! Simulation from trims: a trimmed hover held for 10 s stays put, a step in
//! elevator pitches the vehicle the right way, and a level trim at 16 m/s is steady.
mod common;
use tailsit::aero::HldConfig;
use tailsit::dynamics::sim::{simulate, ControlSchedule, SimSettings};
use tailsit::dynamics::{Control, Vehicle};
use tailsit::trim::grid::{GridSettings, TrimGrid};
use tailsit::trim::solver::{solve_trim, TrimSettings};
use tailsit::trim::TrimPoint;

fn trim(v: &Vehicle, speed: f64) -> TrimPoint {
    let g = TrimGrid::solve(
        v,
        &GridSettings {
            airspeed_m_s: [0.0, speed],
            airspeed_step_m_s: 0.5,
            gamma_deg: [0.0, 0.0],
            gamma_step_deg: 1.0,
            ..Default::default()
        },
    )
    .unwrap();
    let p = g.points.last().unwrap().trim;
    assert!(p.converged(), "{:?}", p.status);
    p
}

#[test]
fn trimmed_hover_held_for_10_s_stays_put() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    // the open-loop hover is unstable, so the drift grows from the trim residual: refine
    // the trim to 5e-12 (a residual of 1e-9, the grid default, drifts ~ 1e-3 m in 10 s)
    let p0 = trim(&v, 0.0);
    let p = solve_trim(
        &v,
        0.0,
        0.0,
        p0.guess(),
        &TrimSettings {
            tol: 5e-12,
            ..Default::default()
        },
    );
    assert!(p.converged(), "{:?} {}", p.status, p.residual);
    let mut last = p.state;
    let t = std::time::Instant::now();
    simulate(
        &v,
        &p.state,
        &ControlSchedule::constant(p.control),
        &SimSettings::default(),
        &mut |s| last = s.state,
    )
    .unwrap();
    let wall = t.elapsed().as_secs_f64();
    let drift = last.x_m().hypot(last.h_m());
    println!(
        "hover held 10 s at 1 ms: drift {drift:.2e} m, speed {:.2e} m/s, pitch change {:.2e} deg ({:.0} x real time); trim residual {:.1e}",
        last.airspeed_m_s(), (last.theta_rad() - p.state.theta_rad()).to_degrees(), 10.0 / wall, p.residual
    );
    assert!(drift < 1e-4, "hover drifted {drift} m");
    assert!(last.airspeed_m_s() < 1e-4);
}

#[test]
fn level_flight_trim_at_16_m_s_is_steady() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let p = trim(&v, 16.0);
    let mut last = p.state;
    simulate(
        &v,
        &p.state,
        &ControlSchedule::constant(p.control),
        &SimSettings {
            duration_s: 5.0,
            ..Default::default()
        },
        &mut |s| last = s.state,
    )
    .unwrap();
    println!(
        "16 m/s level trim after 5 s: height change {:.2e} m, speed change {:.2e} m/s",
        last.h_m(),
        last.airspeed_m_s() - 16.0
    );
    assert!(last.h_m().abs() < 1e-4 && (last.airspeed_m_s() - 16.0).abs() < 1e-4);
    assert!((last.x_m() - 80.0).abs() < 1e-3);
}

#[test]
fn elevator_step_pitches_the_right_way() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    for speed in [0.0, 12.0] {
        let p = trim(&v, speed);
        let run = |de_deg: f64| {
            let u = Control::new(
                p.control.elevator_rad() + de_deg.to_radians(),
                p.control.throttle_v(),
            );
            let mut last = p.state;
            simulate(
                &v,
                &p.state,
                &ControlSchedule::constant(u),
                &SimSettings {
                    duration_s: 0.3,
                    ..Default::default()
                },
                &mut |s| last = s.state,
            )
            .unwrap();
            last.theta_rad() - p.state.theta_rad()
        };
        let (down, up) = (run(5.0), run(-5.0));
        println!("V {speed} m/s: +5 deg elevator (trailing edge down) -> dtheta {:.2} deg in 0.3 s; -5 deg -> {:.2} deg", down.to_degrees(), up.to_degrees());
        assert!(down < -1e-3 && up > 1e-3);
    }
}

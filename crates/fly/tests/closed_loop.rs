//! Closed-loop checks: the LQR holds the (open-loop unstable) hover for 60 s where the
//! open loop diverges; it stabilises every feasible trim of the grid; it flies the
//! optimal outbound transition and a trim-family ramp without wind within the verdict's
//! rules; Monte Carlo in turbulence is bit-identical on 1 and 2 threads.
use std::sync::OnceLock;
use tailsit_aero::HldConfig;
use tailsit_dynamics::sim::{simulate, ControlSchedule, SimSettings};
use tailsit_dynamics::wind::{Intensity, Turbulence, TurbulenceSettings, Wind};
use tailsit_dynamics::Vehicle;
use tailsit_fly::*;

fn vehicle() -> &'static Vehicle {
    static V: OnceLock<Vehicle> = OnceLock::new();
    V.get_or_init(|| Vehicle::reference(HldConfig::None).unwrap())
}
fn schedule() -> &'static GainSchedule {
    static S: OnceLock<GainSchedule> = OnceLock::new();
    S.get_or_init(|| GainSchedule::level(vehicle(), 16.0).unwrap())
}

#[test]
fn lqr_holds_the_hover_for_a_minute_where_the_open_loop_diverges() {
    let sched = schedule();
    let (mut x0, u0) = sched.trim(0.0);
    x0.0[3] = 0.05; // a small pitch-rate kick
                    // open loop: the trim controls held
    let mut last = x0;
    let r = simulate(
        vehicle(),
        &x0,
        &ControlSchedule::constant(u0),
        &SimSettings {
            duration_s: 10.0,
            ..Default::default()
        },
        &mut |s| last = s.state,
    );
    let diverged = r.is_err() || (last.theta_rad() - x0.theta_rad()).abs() > 0.5;
    assert!(diverged, "open loop stayed put: theta {}", last.theta_rad());
    let res = fly(
        vehicle(),
        sched,
        &mut Controller::Lqr,
        &Reference::Hold { airspeed_m_s: 0.0 },
        &Wind::default(),
        &x0,
        &FlySettings {
            duration_s: 60.0,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    let end = res.samples.last().unwrap().state;
    println!(
        "hover after 60 s: theta {:.4} deg, H {:.4} m, X {:.4} m, V {:.4}",
        end.theta_rad().to_degrees(),
        end.h_m(),
        end.x_m(),
        end.airspeed_m_s()
    );
    assert!(res.verdict.success, "{:?}", res.verdict);
    assert!((end.theta_rad() - x0.theta_rad()).abs() < 1e-3);
    assert!(end.h_m().abs() < 0.01 && end.airspeed_m_s() < 0.01);
}

#[test]
fn lqr_stabilises_every_feasible_trim_of_the_grid() {
    let s = tailsit_trim::GridSettings {
        airspeed_m_s: [0.0, 20.0],
        airspeed_step_m_s: 1.0,
        gamma_deg: [-90.0, 90.0],
        gamma_step_deg: 5.0,
        ..Default::default()
    };
    for hld in HldConfig::ALL {
        let v = vehicle().clone().with_hld(hld);
        let grid = tailsit_trim::TrimGrid::solve(&v, &s).unwrap();
        let mut n = 0;
        for p in grid.points.iter().filter(|p| p.feasible()) {
            let m = tailsit_linear::linearize(&v, &p.trim).unwrap();
            let l = tailsit_linear::lqr_model(&m, &tailsit_linear::LqrWeights::default_for(&m))
                .unwrap_or_else(|e| {
                    panic!(
                        "{hld} V {} gamma {}: {e}",
                        p.trim.airspeed_m_s,
                        p.trim.gamma_rad.to_degrees()
                    )
                });
            assert!(l.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
            n += 1;
        }
        println!("{hld}: {n} feasible trims, every closed loop stable");
        assert!(n > 100);
    }
}

/// The trim-family ramp 0 -> 16 m/s at 2 m/s^2, no wind, 14 s.
fn fly_ramp(controller: &mut Controller) -> FlightResult {
    let sched = schedule();
    let (x0, _) = sched.trim(0.0);
    fly(
        vehicle(),
        sched,
        controller,
        &Reference::Ramp {
            from_m_s: 0.0,
            to_m_s: 16.0,
            rate_m_s2: 2.0,
        },
        &Wind::default(),
        &x0,
        &FlySettings {
            duration_s: 14.0,
            ..Default::default()
        },
        None,
    )
    .unwrap()
}

#[test]
fn lqr_flies_the_outbound_ramp_without_wind() {
    let res = fly_ramp(&mut Controller::Lqr);
    println!(
        "ramp: {:?}; min H {:.2} m, final H {:.2} m, V {:.2} m/s, peak wing alpha {:.1} deg, settle {:.2} s",
        res.verdict, res.min_altitude_m, res.final_altitude_m, res.final_airspeed_m_s, res.peak_alpha_wing_deg, res.settle_time_s
    );
    assert!(res.verdict.success, "{:?}", res.verdict);
}

#[test]
fn lqr_tracks_the_optimal_outbound_transition() {
    let v = vehicle();
    let sched = schedule();
    let opt = tailsit_transition::solve_transition(
        v,
        tailsit_transition::TransitionSettings::default(),
        tailsit_transition::SqpSettings::default(),
        &mut |_| {},
    )
    .unwrap();
    assert!(
        matches!(
            opt.status,
            tailsit_transition::SqpStatus::Optimal | tailsit_transition::SqpStatus::Acceptable
        ),
        "{:?}",
        opt.status
    );
    let reference = Reference::optimal(&opt);
    let x0 = opt.nodes[0].state;
    let res = fly(
        v,
        sched,
        &mut Controller::Lqr,
        &reference,
        &Wind::default(),
        &x0,
        &FlySettings {
            duration_s: opt.t_f_s + 3.0,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    // tracking error against the optimal trajectory over the manoeuvre
    let mut worst_h = 0.0f64;
    let mut worst_v = 0.0f64;
    for s in res.samples.iter().filter(|s| s.time_s <= opt.t_f_s) {
        worst_h = worst_h.max((s.state.h_m() - s.reference.h_m()).abs());
        worst_v = worst_v.max((s.state.airspeed_m_s() - s.reference.airspeed_m_s()).abs());
    }
    println!("optimal outbound t_f {:.2} s: worst altitude error {worst_h:.3} m, airspeed error {worst_v:.3} m/s; {:?}", opt.t_f_s, res.verdict);
    // stated bounds: within 0.5 m of the optimal altitude and 0.5 m/s of its airspeed
    assert!(worst_h < 0.5 && worst_v < 0.5);
    assert!(res.verdict.success, "{:?}", res.verdict);
}

#[test]
fn monte_carlo_is_bit_identical_on_any_thread_count() {
    let sched = schedule();
    let (x0, _) = sched.trim(0.0);
    let reference = Reference::Ramp {
        from_m_s: 0.0,
        to_m_s: 16.0,
        rate_m_s2: 2.0,
    };
    let make = |i: usize| -> Result<Wind, FlyError> {
        Ok(Wind {
            steady_m_s: [-2.0, 0.0],
            turbulence: Some(Turbulence::generate(&TurbulenceSettings {
                intensity: Intensity::Light,
                altitude_m: 10.0,
                airspeed_m_s: 10.0,
                seed: 1000 + i as u64,
                duration_s: 3.0,
                step_s: 0.01,
            })?),
            ..Default::default()
        })
    };
    let s = FlySettings {
        duration_s: 3.0,
        ..Default::default()
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                monte_carlo(
                    vehicle(),
                    sched,
                    &Controller::Lqr,
                    &reference,
                    &make,
                    &x0,
                    6,
                    &s,
                    &|_| {},
                    None,
                )
                .unwrap()
            })
    };
    let (a, b) = (run(1), run(2));
    // Debug prints every f64 in its shortest round-trip form: equal text = equal bits
    // (NaN, a settle time never reached, compares equal here, unlike PartialEq)
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(a.per_run.len(), 6);
    // different seeds give different flights
    assert!(a
        .per_run
        .windows(2)
        .any(|w| w[0].min_altitude_m != w[1].min_altitude_m));
}

#[test]
fn baseline_flies_the_outbound_ramp_without_wind() {
    let sched = schedule();
    let (x0, _) = sched.trim(0.0);
    let res = fly(
        vehicle(),
        sched,
        &mut Controller::Baseline(Baseline::new(BaselineSettings::default())),
        &Reference::Ramp {
            from_m_s: 0.0,
            to_m_s: 16.0,
            rate_m_s2: 2.0,
        },
        &Wind::default(),
        &x0,
        &FlySettings {
            duration_s: 20.0,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    println!(
        "baseline ramp: {:?}; min H {:.2} m, final H {:.2} m, V {:.2} m/s, peak wing alpha {:.1} deg, settle {:.2} s, saturated {:.2}",
        res.verdict, res.min_altitude_m, res.final_altitude_m, res.final_airspeed_m_s, res.peak_alpha_wing_deg, res.settle_time_s, res.saturated_fraction
    );
    assert!(res.verdict.success, "{:?}", res.verdict);
}

#[test]
fn lqi_removes_the_altitude_offset_of_a_steady_updraft_that_lqr_leaves() {
    // hover over a point in a steady 1 m/s updraft for 40 s: the LQR (no integral
    // state) settles at an altitude offset, the LQI's altitude integral removes it
    let sched = schedule();
    let (x0, _) = sched.trim(0.0);
    let settle = |c: &mut Controller| {
        let r = fly(
            vehicle(),
            sched,
            c,
            &Reference::Hold { airspeed_m_s: 0.0 },
            &Wind::steady(0.0, 1.0),
            &x0,
            &FlySettings {
                duration_s: 40.0,
                ..Default::default()
            },
            None,
        )
        .unwrap();
        // (the verdict's airspeed rule does not apply: holding a point in a 1 m/s
        // updraft is flying at 1 m/s airspeed) the flight lasts and stays upright
        let last = r.samples.last().unwrap();
        assert!(last.time_s > 39.9, "ended at {}", last.time_s);
        assert!((last.state.theta_rad() - x0.theta_rad()).abs() < 0.2);
        let h: Vec<f64> = r.samples.iter().map(|s| s.state.h_m()).collect();
        // mean altitude over the last 5 s
        let tail = &h[h.len() - h.len() / 8..];
        tail.iter().sum::<f64>() / tail.len() as f64
    };
    let h_lqr = settle(&mut Controller::Lqr);
    let h_lqi = settle(&mut Controller::Lqi {
        int_h: 0.0,
        int_v: 0.0,
    });
    println!("1 m/s updraft, altitude offset after 40 s: LQR {h_lqr:.3} m, LQI {h_lqi:.3} m");
    assert!(h_lqr.abs() > 0.5, "LQR offset {h_lqr}");
    assert!(h_lqi.abs() < 0.1, "LQI offset {h_lqi}");
}

#[test]
fn lqi_flies_the_outbound_ramp_without_wind() {
    let r = fly_ramp(&mut Controller::Lqi {
        int_h: 0.0,
        int_v: 0.0,
    });
    let end = r.samples.last().unwrap().state;
    println!(
        "LQI outbound ramp: success {}, end airspeed {:.2} m/s, altitude {:.3} m",
        r.verdict.success,
        end.airspeed_m_s(),
        end.h_m()
    );
    assert!(r.verdict.success, "{:?}", r.verdict);
    assert!((end.airspeed_m_s() - 16.0).abs() < 0.5 && end.h_m().abs() < 0.5);
}

//! One continuation from hover for every consumer: where the continuation converges,
//! `trim_from_hover` at a grid airspeed gives the grid's level-row trim bit for bit;
//! where it loses the branch, its multistart finds the trim the grid found (to the
//! solver's tolerance); `trim_family` is the transition's trim family.
use tailsit_aero::HldConfig;
use tailsit_dynamics::Counted;
use tailsit_dynamics::Vehicle;
use tailsit_trim::grid::{trim_family, trim_from_hover, GridSettings, TrimGrid};
use tailsit_trim::solver::{TrimPoint, TrimSettings, TrimStatus};

#[test]
fn single_point_equals_the_grid_level_row_bit_for_bit() {
    let v = Vehicle::reference(HldConfig::Slats).unwrap();
    let s = GridSettings {
        airspeed_m_s: [0.0, 12.0],
        gamma_deg: [-10.0, 10.0],
        gamma_step_deg: 10.0,
        ..Default::default()
    };
    let g = TrimGrid::solve(&v, &s).unwrap();
    let j0 = 1; // gamma = 0
    let (mut same, mut recovered) = (0, 0);
    for i in 0..s.n_airspeed() {
        let a = g.at(i, j0).trim;
        let ts = TrimSettings::default();
        let b = trim_from_hover(&v, s.airspeed(i), 0.0, &ts);
        let by_continuation = trim_family(&v, s.airspeed(i), 0.0, &ts)
            .last()
            .is_some_and(|p| p.converged());
        if by_continuation {
            assert_eq!(a.status, b.status, "V = {}", s.airspeed(i));
            assert_eq!(a.state, b.state, "V = {}", s.airspeed(i));
            assert_eq!(a.control, b.control, "V = {}", s.airspeed(i));
            same += 1;
        } else if a.converged() {
            assert!(b.converged(), "V = {}: {:?}", s.airspeed(i), b.status);
            let d = (a.state.to_vector() - b.state.to_vector()).abs().max()
                + (a.control.to_vector() - b.control.to_vector()).abs().max();
            assert!(d < 1e-5, "V = {}: differs by {d}", s.airspeed(i));
            recovered += 1;
        }
    }
    println!("{same} points by the continuation, {recovered} recovered by the multistart");
    assert!(same >= s.n_airspeed() / 2);
}

#[test]
fn family_ends_at_the_asked_airspeed_and_bad_input_is_a_status() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let f = trim_family(&v, 16.1, 0.0, &TrimSettings::default());
    assert_eq!(f.len(), 66); // 0, 0.25, ..., 16.0, 16.1
    assert!(f[0].hover);
    let last = f.last().unwrap();
    assert!((last.airspeed_m_s - 16.1).abs() < 1e-12 && last.converged());
    assert!(f.windows(2).all(|w| w[1].airspeed_m_s > w[0].airspeed_m_s));
    for bad in [f64::NAN, -1.0, f64::INFINITY] {
        let p = trim_from_hover(&v, bad, 0.0, &TrimSettings::default());
        assert!(!p.converged(), "{bad}: {:?}", p.status);
    }
}

/// `TrimJacobian::Broyden` (not the default, see its docs) reaches the trims the exact
/// Newton iteration reaches: single points (hover, level, climbing and descending, every
/// configuration) from a start displaced from the exact trim, and a small grid, where
/// each point starts from its neighbour's Jacobian, to the tolerance in every unknown.
/// (From the default guess the two iterations take different paths and need not end
/// alike: see `TrimJacobian`'s docs.)
#[test]
fn broyden_updates_reach_the_exact_newton_trims() {
    use tailsit_trim::solver::{default_guess, solve_trim, TrimGuess, TrimJacobian};
    let exact = TrimSettings::default();
    let broyden = TrimSettings {
        jacobian: TrimJacobian::Broyden,
        ..exact
    };
    let scales = [1.0, 1000.0, 1.0, 10.0];
    let mut compared = 0;
    for cfg in HldConfig::ALL {
        let v = Vehicle::reference(cfg).unwrap();
        for (speed, gamma_deg) in [
            (0.0, 0.0),
            (6.0, 0.0),
            (12.0, 0.0),
            (12.0, 10.0),
            (9.0, -20.0),
        ] {
            let g = f64::to_radians(gamma_deg);
            let a = solve_trim(&v, speed, g, default_guess(&v, speed), &exact);
            if !a.converged() {
                continue;
            }
            // 3 % of each unknown's scale away, alternating in sign: several Broyden
            // updates before convergence
            let mut start = a.guess().0;
            for k in 0..4 {
                start[k] += if k % 2 == 0 { 0.03 } else { -0.03 } * scales[k];
            }
            let b = solve_trim(&v, speed, g, TrimGuess(start), &broyden);
            assert!(
                b.converged(),
                "{cfg:?} V {speed} gamma {gamma_deg}: {:?}",
                b.status
            );
            let d = scaled_apart(&a, &b);
            assert!(
                d < 1e-8,
                "{cfg:?} V {speed} gamma {gamma_deg}: apart by {d}"
            );
            assert!(b.residual <= exact.tol && b.iterations >= 2);
            compared += 1;
        }
    }
    assert!(compared > 10, "{compared} of 20 points converged");
    // a grid: every point starts from its neighbour's Jacobian
    let v = Vehicle::reference(HldConfig::Slats).unwrap();
    let mut s = GridSettings {
        airspeed_m_s: [0.0, 16.0],
        airspeed_step_m_s: 2.0,
        gamma_deg: [-40.0, 40.0],
        gamma_step_deg: 5.0,
        ..Default::default()
    };
    let ge = TrimGrid::solve(&v, &s).unwrap();
    s.trim = broyden;
    let gb = TrimGrid::solve(&v, &s).unwrap();
    let mut both = 0;
    for (a, b) in ge.points.iter().zip(&gb.points) {
        if a.trim.converged() {
            assert!(
                b.trim.converged(),
                "{} {}",
                a.trim.airspeed_m_s,
                a.trim.gamma_rad
            );
            let d = scaled_apart(&a.trim, &b.trim);
            assert!(
                d < 1e-8,
                "V {} gamma {}: apart by {d}",
                a.trim.airspeed_m_s,
                a.trim.gamma_rad
            );
            both += 1;
        }
    }
    assert!(both > ge.points.len() / 2, "{both} of {}", ge.points.len());
}

/// The largest difference of two trims' unknowns in the solver's scales (rad,
/// rad/s / 1000, rad, V / 10).
fn scaled_apart(a: &TrimPoint, b: &TrimPoint) -> f64 {
    let scales = [1.0, 1000.0, 1.0, 10.0];
    let (ga, gb) = (a.guess().0, b.guess().0);
    (0..4)
        .map(|k| (ga[k] - gb[k]).abs() / scales[k])
        .fold(0.0f64, f64::max)
}

/// A 13 x 41 grid: 0..18 m/s by 1.5, -60..60 deg by 3 (the default settings otherwise).
fn small_grid() -> GridSettings {
    GridSettings {
        airspeed_m_s: [0.0, 18.0],
        airspeed_step_m_s: 1.5,
        gamma_deg: [-60.0, 60.0],
        gamma_step_deg: 3.0,
        ..Default::default()
    }
}

/// The grid of `v` with settings `a` and with `b`, each on its own counted copy; checks
/// that both converge the same points, each pair within `within` (scaled) and equally
/// feasible, and returns the number of such pairs and the two counted models.
fn same_converged_points(
    v: Vehicle,
    a: &GridSettings,
    b: &GridSettings,
    within: f64,
    mut each: impl FnMut(&TrimPoint, &TrimPoint),
) -> (usize, Counted<Vehicle>, Counted<Vehicle>) {
    let (ca, cb) = (Counted::new(v.clone()), Counted::new(v));
    let (ga, gb) = (
        TrimGrid::solve(&ca, a).unwrap(),
        TrimGrid::solve(&cb, b).unwrap(),
    );
    let mut both = 0;
    for (p, q) in ga.points.iter().zip(&gb.points) {
        let at = format!("V {} gamma {}", p.trim.airspeed_m_s, p.trim.gamma_rad);
        assert_eq!(p.trim.converged(), q.trim.converged(), "{at}");
        each(&p.trim, &q.trim);
        if p.trim.converged() {
            let d = scaled_apart(&p.trim, &q.trim);
            assert!(d < within, "{at}: apart by {d}");
            assert_eq!(p.feasible(), q.feasible(), "{at}");
            both += 1;
        }
    }
    assert!(both > 300, "{both} converged points");
    (both, ca, cb)
}

/// The rows' chord steps (`GridSettings::row_chord_residual`, on by default) reach the
/// trims exact Newton reaches, point for point, with fewer four-direction evaluations;
/// the level row (the spine) is the same bit for bit either way.
#[test]
fn the_rows_chord_steps_reach_the_exact_newton_trims_with_fewer_jacobians() {
    let on = small_grid();
    assert!(on.row_chord_residual > 0.0);
    let off = GridSettings {
        row_chord_residual: 0.0,
        ..on
    };
    let (level, mut level_points) = (0.0, 0);
    let (both, c_on, c_off) = same_converged_points(
        Vehicle::reference(HldConfig::FlapsSlats).unwrap(),
        &on,
        &off,
        1e-8,
        |a, b| {
            if a.gamma_rad == level {
                level_points += 1;
                assert_eq!(a.state, b.state, "level row, V {}", a.airspeed_m_s);
                assert_eq!(a.control, b.control, "level row, V {}", a.airspeed_m_s);
            }
        },
    );
    assert_eq!(level_points, on.n_airspeed());
    println!(
        "{both} converged points; duals {} against {}, values {} against {}",
        c_on.duals4(),
        c_off.duals4(),
        c_on.values(),
        c_off.values()
    );
    assert!(c_on.duals4() < c_off.duals4() * 9 / 10);
}

/// The rows' trims end at the tolerance, unpolished (`GridSettings::row_polish`, off by
/// default): the same converged and feasible points as polished rows, within 1e-6 in
/// every unknown, each with its residual within the tolerance, for fewer evaluations.
#[test]
fn unpolished_rows_end_within_the_tolerance_at_the_polished_trims() {
    let off = small_grid();
    assert!(!off.row_polish);
    let on = GridSettings {
        row_polish: true,
        ..off
    };
    let tol = off.trim.tol;
    let (_, c_off, c_on) = same_converged_points(
        Vehicle::reference(HldConfig::Flaps).unwrap(),
        &off,
        &on,
        1e-6,
        |a, _| {
            if a.converged() {
                assert!(a.residual <= tol, "{}", a.residual);
            }
        },
    );
    assert!(
        c_off.values() < c_on.values(),
        "{} values against {}",
        c_off.values(),
        c_on.values()
    );
    assert_eq!(c_off.duals4(), c_on.duals4());
}

/// A probe stride of 2 (`GridSettings::probe_stride`, not the default) leaves every
/// other descending point beyond a row's envelope unsearched: those points say so
/// (`not_searched`, infinite residual, never feasible) and cost nothing, the climbing
/// half of every row is the default grid's bit for bit, and the grid takes fewer
/// evaluations; a stride of 0 is refused.
#[test]
fn a_probe_stride_of_two_leaves_half_the_probes_unsearched_and_says_so() {
    let every = small_grid();
    assert_eq!(every.probe_stride, 1);
    let half = GridSettings {
        probe_stride: 2,
        ..every
    };
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let (ca, cb) = (Counted::new(v.clone()), Counted::new(v.clone()));
    let (ga, gb) = (
        TrimGrid::solve(&ca, &every).unwrap(),
        TrimGrid::solve(&cb, &half).unwrap(),
    );
    let mut unsearched = 0;
    for (p, q) in ga.points.iter().zip(&gb.points) {
        assert_ne!(p.trim.status, TrimStatus::NotSearched);
        if q.trim.status == TrimStatus::NotSearched {
            unsearched += 1;
            assert!(!q.feasible() && q.trim.residual == f64::INFINITY);
            assert_eq!((q.trim.iterations, q.trim.evaluations), (0, 0));
            // only descending points beyond a failed one
            assert!(q.trim.gamma_rad < 0.0 && !p.feasible());
        }
        // climbing, every point is searched as by default
        if p.trim.gamma_rad >= 0.0 {
            assert_eq!(p.trim.state, q.trim.state);
            assert_eq!(p.trim.status, q.trim.status);
        }
    }
    println!(
        "{unsearched} unsearched points; weighted evaluations {:.0} against {:.0}",
        cb.values() as f64 + 2.6 * cb.duals4() as f64,
        ca.values() as f64 + 2.6 * ca.duals4() as f64
    );
    assert!(unsearched > 20, "{unsearched}");
    assert!(cb.duals4() < ca.duals4());
    let zero = GridSettings {
        probe_stride: 0,
        ..every
    };
    let e = TrimGrid::solve(&v, &zero).unwrap_err().to_string();
    assert!(e.contains("probe_stride"), "{e}");
}

#[test]
fn grids_of_several_vehicles_in_one_pool_are_each_vehicles_own_bit_for_bit() {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use tailsit_dynamics::Dynamics;
    use tailsit_trim::grid::{GridError, RunControl};
    let vs: Vec<Vehicle> = HldConfig::ALL
        .iter()
        .map(|c| Vehicle::reference(*c).unwrap())
        .collect();
    let dyns: Vec<&dyn Dynamics> = vs.iter().map(|v| v as &dyn Dynamics).collect();
    let s = GridSettings {
        airspeed_step_m_s: 1.0,
        gamma_step_deg: 5.0,
        threads: 2,
        ..Default::default()
    };
    let rows = AtomicUsize::new(0);
    let ctl = RunControl {
        progress: &|_| {
            rows.fetch_add(1, Ordering::Relaxed);
        },
        cancel: None,
    };
    let all = TrimGrid::solve_all(&dyns, &s, ctl).unwrap();
    assert_eq!(all.len(), 4);
    assert_eq!(rows.load(Ordering::Relaxed), 4 * s.n_airspeed());
    let one_thread = GridSettings { threads: 1, ..s };
    for (v, g) in vs.iter().zip(&all) {
        let own = TrimGrid::solve(v, &one_thread).unwrap();
        assert_eq!(g.points.len(), own.points.len());
        let converged = own.points.iter().filter(|p| p.trim.converged()).count();
        assert!(converged > own.points.len() / 4, "{converged} converged");
        // Debug prints every f64 to the shortest text that reads back to its bits
        for (a, b) in g.points.iter().zip(&own.points) {
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
    }
    // no vehicles: no grids; a raised cancel flag: Cancelled; bad settings: their error
    assert!(TrimGrid::solve_all(&[], &s, RunControl::default())
        .unwrap()
        .is_empty());
    let stop = AtomicBool::new(true);
    let ctl = RunControl {
        progress: &|_| {},
        cancel: Some(&stop),
    };
    assert!(matches!(
        TrimGrid::solve_all(&dyns, &s, ctl),
        Err(GridError::Cancelled)
    ));
    let bad = GridSettings {
        gamma_step_deg: 0.0,
        ..s
    };
    assert!(TrimGrid::solve_all(&dyns, &bad, RunControl::default()).is_err());
}

//! The paper's transition findings (Section V, Fig. 4-6) on the reconstructed
//! reference vehicle at the default node count, each printing what it measures.
//! Where a finding is not reproduced, the test name says so and the message
//! explains; no physics is tuned per finding.
mod common;
use tailsit::aero::HldConfig;
use tailsit::dynamics::spec::PropellerModelKind;
use tailsit::dynamics::Vehicle;
use tailsit::transition::findings::{
    finding6_outbound_level, finding7_inbound_climbs, finding8_flat_inbound, Verdict,
};
use tailsit::transition::problem::TransitionError;
use tailsit::transition::solve::replay_end_difference;
use tailsit::transition::{
    solve_transition, Direction, SqpSettings, TransitionResult, TransitionSettings, Weights,
};

fn solve(hld: HldConfig, direction: Direction, weights: Weights) -> (Vehicle, TransitionResult) {
    try_solve(hld, direction, weights).unwrap()
}

fn try_solve(
    hld: HldConfig,
    direction: Direction,
    weights: Weights,
) -> Result<(Vehicle, TransitionResult), TransitionError> {
    let v = Vehicle::reference(hld).unwrap();
    let r = solve_transition(
        &v,
        TransitionSettings {
            direction,
            weights,
            ..Default::default()
        },
        SqpSettings::default(),
        &mut |_| {},
    )?;
    for st in &r.starts {
        println!(
            "  start {}: {} objective {:.5} t_f {:.3} s, {} iterations",
            st.name,
            st.status.name(),
            st.objective,
            st.t_f_s,
            st.iterations
        );
    }
    let replay = replay_end_difference(&v, &r, 10).unwrap();
    println!(
        "{direction:?} {hld} {:?}: {} in {} iterations, {:.2} s; t_f {:.3} s, largest altitude change {:.3} m, highest climb {:.3} m, smallest climb rate {:.4} m/s, mean throttle {:.2} V, max pitch {:.1} deg; replay end difference {:.2e}",
        weights.0, r.status.name(), r.iterations, r.time_s, r.t_f_s, r.max_altitude_change_m(), r.max_climb_m(), r.min_climb_rate_m_s(), r.mean_throttle_v(),
        r.nodes.iter().map(|n| n.state.theta_rad().to_degrees()).fold(f64::NEG_INFINITY, f64::max), replay
    );
    assert!(r.status.success(), "{:?}", r.status);
    // the optimum stays where the propeller model is valid (the metamodel's box)
    let out: Vec<usize> = (0..r.nodes.len())
        .filter(|&k| !r.nodes[k].diag.in_model_range)
        .collect();
    assert!(out.is_empty(), "nodes outside the metamodel's box: {out:?}");
    // issue 16's metamodel target where the transitions fly: the network's thrust
    // against the direct BEMT at every node's operating point. Measured with the
    // polynomial-tailed network on the earlier reconstruction's synthetic 11x7: at most
    // 0.175 N over the five paper cases, 1.4 to 1.8 % of an inbound transition's own
    // largest thrust (~10 N). With the measured 11x4.7 (session 26): outbound clean
    // fastest 1.02 %, inbound clean fastest 1.14 %, the flat inbounds clean 2.66 %,
    // slats 3.37 %, flaps+slats 2.75 % of their own largest thrust (0.29..0.35 N; the
    // flat inbounds fly near the 4 V throttle floor, where the low-pitch blade's
    // network is least accurate; issue 16's 1 % target not met there). Since the network's
    // training samples on the operating slab and its domain cut at the inflow ratio 0.3
    // (session 28, the eighth rule of `tests/metamodel_operating_points.rs`; measured at
    // the mount's inflow since then): 0.27 %, 0.61 %, and the flat inbounds 0.92 %,
    // 1.14 % (slats, 0.113 N of 9.93 N), 0.92 %; over all five transitions' nodes
    // 0.76 % of their largest thrust (15.85 N), the measure (asserted with
    // finding 8 below). Pinned below 1.25 %, so that a change shows
    let (e_max, t_max) = network_thrust_error(&v, &r);
    println!(
        "{direction:?} {hld}: metamodel thrust error at the {} nodes: max {:.3} N ({:.2} % of the largest thrust {:.2} N; target 1 %)",
        r.nodes.len(),
        e_max,
        100.0 * e_max / t_max,
        t_max
    );
    assert!(e_max <= 0.0125 * t_max);
    Ok((v, r))
}

/// The network's largest thrust error against the direct BEMT over the nodes of `r`, N,
/// and the largest thrust there: at each node's propeller inflow (the body velocity at
/// the first mount, as the force build-up sees it).
fn network_thrust_error(v: &Vehicle, r: &TransitionResult) -> (f64, f64) {
    let bemt = v
        .clone()
        .with_propeller_model(PropellerModelKind::Bemt)
        .unwrap();
    let mt = &v.spec.propulsion.mounts[0];
    let (mut e_max, mut t_max) = (0.0f64, 0.0f64);
    for n in &r.nodes {
        let x = &n.state;
        let (om, q) = (x.omega_rad_s(), x.q_rad_s());
        let (u, w) = (x.u_m_s() + q * mt.z_m, x.w_m_s() - q * mt.x_m);
        let exact = bemt.propeller_forces(om, u, w).0.thrust_n;
        e_max = e_max.max((v.propeller_forces(om, u, w).0.thrust_n - exact).abs());
        t_max = t_max.max(exact.abs());
    }
    (e_max, t_max)
}

#[test]
fn finding1_outbound_clean_fastest_is_level_at_high_throttle() {
    let (v, r) = solve(HldConfig::None, Direction::Outbound, Weights::FASTEST);
    let hover_thr = r.nodes[0].control.throttle_v();
    let full = v.spec.limits.throttle_v[1];
    let at_full = r
        .nodes
        .iter()
        .filter(|n| n.control.throttle_v() > full - 0.05)
        .count() as f64
        / r.nodes.len() as f64;
    println!("finding 1: outbound t_f {:.3} s; {:.0} % of the nodes at full throttle; altitude change {:.3} m over {:.1} m", r.t_f_s, 100.0 * at_full, r.max_altitude_change_m(), r.nodes.last().unwrap().state.x_m());
    assert!(
        r.min_climb_rate_m_s() >= -1e-5,
        "H' >= 0 violated: {}",
        r.min_climb_rate_m_s()
    );
    // level: the library's verdict (altitude change under 2 % of the distance flown)
    let j = finding6_outbound_level(&r);
    println!("finding 6 verdict: {} ({})", j.verdict.text(), j.measured);
    assert_eq!(j.verdict, Verdict::Reproduced, "{}", j.measured);
    // high throttle: above the hover throttle on average, full throttle over half the time
    assert!(r.mean_throttle_v() > hover_thr && at_full > 0.5);
    // and the immersed wing never stalls although level trims at 5.5..7.5 m/s are stalled
    let (_, hi) = v.wing_stall_rad();
    assert!(r
        .nodes
        .iter()
        .all(|n| n.diag.alpha_wing_immersed_rad <= hi + 1e-6));
}

#[test]
fn finding2_inbound_clean_fastest_pitches_up_and_climbs() {
    let (_, r) = solve(HldConfig::None, Direction::Inbound, Weights::FASTEST);
    let max_theta = r
        .nodes
        .iter()
        .map(|n| n.state.theta_rad().to_degrees())
        .fold(f64::NEG_INFINITY, f64::max);
    let end_theta = r.nodes.last().unwrap().state.theta_rad().to_degrees();
    println!("finding 2: inbound t_f {:.3} s, climbs {:.2} m, pitches to {:.1} deg (hover attitude {:.1} deg)", r.t_f_s, r.max_climb_m(), max_theta, end_theta);
    let j = finding7_inbound_climbs(&r);
    println!("finding 7 verdict: {} ({})", j.verdict.text(), j.measured);
    assert_eq!(j.verdict, Verdict::Reproduced, "{}", j.measured);
    assert!(
        max_theta > end_theta + 5.0,
        "no pitch-up beyond the hover attitude"
    );
}

/// Finding 8, pinned as it comes out. On the earlier reconstruction (the synthetic 11x7)
/// it was not reproduced: the slatted vehicles climbed 5.7 m (slats) and 3.6 m
/// (flaps+slats) with the tail at its +15 deg limit in the pitch-up to hover. With the
/// measured 11x4.7 (session 26, the verdict rule unchanged): **partly reproduced**; the
/// clean vehicle climbs (2.87 m, less than the fastest inbound's 12.39 m), the slatted
/// ones need not (slats 0.14 m, flaps+slats 0.23 m, below the rule's 0.5 m, in 13.9 s and
/// 12.8 s near the 4 V throttle floor); flaps have no transition (their 16 m/s level trim
/// violates Table 2's pitch limit), so the first half is not shown. With the propeller
/// network trained on the operating slab and cut at the inflow ratio 0.3 (session 28, its
/// thrust error at the trims 1.40 -> 0.47 %, the verdict rule unchanged): **not
/// reproduced**; the clean vehicle climbs 3.18 m (fastest inbound 12.41 m), slats 0.21 m,
/// but flaps+slats 0.78 m (t_f 8.4 s), above the rule's 0.5 m, as every lower optimum of
/// the earlier network found (0.64..0.65 m, README). Since session 29's first fallback
/// (`solve::FINE_START_FIRST_FALLBACK`) the slats case reaches a lower optimum (1.72418
/// against 2.04154) climbing 0.16 m: the same verdict. Since session 33's re-timed search
/// on the solve's own mesh (`solve::FINE_RETIME_ROUNDS`) the three flat inbounds reach
/// lower optima (clean 6.61722 -> 6.11157, slats 1.72418 -> 1.72402, flaps+slats 1.45239
/// -> 1.375179), climbing clean 2.74 m, slats 0.17 m, flaps+slats 0.83 m (0.74 m before):
/// the same verdict.
#[test]
fn finding8_inbound_flat_clean_climbs_flaps_cannot_start_slats_need_not_climb() {
    let mut cases: Vec<Result<TransitionResult, String>> = Vec::new();
    for hld in HldConfig::ALL {
        match try_solve(hld, Direction::Inbound, Weights::FLAT) {
            Ok((_, r)) => cases.push(Ok(r)),
            Err(e @ TransitionError::InfeasibleBoundary { .. }) => {
                println!("Inbound {hld} flat: {e}");
                cases.push(Err(e.to_string()));
            }
            Err(e) => panic!("{hld}: {e}"),
        }
    }
    // the library's verdict (the one `tailsit reproduce` prints), pinned as it comes out
    let (_, fastest) = solve(HldConfig::None, Direction::Inbound, Weights::FASTEST);
    let case = |k: usize| cases[k].as_ref().map_err(|e| e.as_str());
    let j = finding8_flat_inbound([case(0), case(1), case(2), case(3)], &fastest);
    println!("finding 8 verdict: {} ({})", j.verdict.text(), j.measured);
    assert_eq!(j.verdict, Verdict::NotReproduced, "{}", j.measured);
    let climb = |k: usize| {
        cases[k]
            .as_ref()
            .map(|r| r.max_climb_m())
            .unwrap_or(f64::NAN)
    };
    // without devices the vehicle cannot avoid climbing, and climbs less than in the
    // fastest inbound
    assert!(
        climb(0) > 0.5 && climb(0) < fastest.max_climb_m(),
        "clean: {}",
        climb(0)
    );
    // flaps: the start, level flight at 16 m/s, violates Table 2's pitch limit (the
    // flapped wing trims nose down, below -10 deg): no transition
    assert!(
        cases[1]
            .as_ref()
            .is_err_and(|e| e.contains("pitch") && e.contains("16 m/s")),
        "flaps now start: update the test, note and report"
    );
    // not reproduced: with slats the vehicle transitions without climbing (the rule's
    // 0.5 m), with flaps and slats it climbs more
    println!(
        "finding 8: 'slats and flaps+slats transition without climbing': slats {:.2} m, flaps+slats {:.2} m",
        climb(2),
        climb(3)
    );
    assert!(
        climb(2) < 0.5 && climb(3) > 0.5,
        "the slatted vehicles' climbs moved across the rule's 0.5 m: update the test, note and report"
    );
    for k in [0, 2, 3] {
        let r = cases[k].as_ref().unwrap();
        let v = Vehicle::reference(HldConfig::ALL[k]).unwrap();
        let w = r.margins(&v).worst;
        println!(
            "{}: t_f {:.2} s, worst margins: immersed wing {:.3} deg, tail {:.3} deg",
            HldConfig::ALL[k],
            r.t_f_s,
            w.wing_stall_deg,
            w.tail_stall_deg
        );
        assert!(r.nodes.iter().all(|n| n.diag.in_model_range));
    }
    // issue 16's metamodel target at the operating points the transitions reach (the
    // flat inbounds brake the propeller to inflow ratios beyond the trims'): the
    // network's largest thrust error at the nodes of these four transitions, against the
    // direct BEMT, <= 1 % of the largest thrust there (measured in session 28: 0.916 % of
    // 13.21 N, at the clean flat inbound's braking; the eighth rule of
    // `tests/metamodel_operating_points.rs` measured 0.763 % of the fastest outbound's
    // 15.85 N over five transitions, and 2.195 % before it)
    let (mut err, mut top) = (0.0f64, 0.0f64);
    for (k, r) in [(0, &fastest)]
        .into_iter()
        .chain([0, 2, 3].map(|k| (k, cases[k].as_ref().unwrap())))
    {
        let (e, t) = network_thrust_error(&Vehicle::reference(HldConfig::ALL[k]).unwrap(), r);
        (err, top) = (err.max(e), top.max(t));
    }
    println!(
        "the network at the nodes of the fastest and flat inbounds: largest thrust error {:.3} % of {top:.2} N",
        100.0 * err / top
    );
    assert!(err <= 0.01 * top, "{err} N of {top} N");
}

#[test]
fn fastest_inbound_with_slats_ends_at_its_best_acceptable_point() {
    // not a paper case: with the three starts on the fine mesh the SQP passed within the
    // acceptable tolerances (KKT 9.5e-6, violation 4.4e-7) and later failed its line
    // search; it used to report that failure (and before, locally_infeasible) with the
    // last iterate, then returned the best acceptable iterate as `acceptable`. Since the
    // coarse-to-fine starts (session 17) it ends `optimal` (KKT 9.0e-7, 313 iterations
    // over the seven solves); either status passes
    let v = Vehicle::reference(HldConfig::Slats).unwrap();
    let r = solve_transition(
        &v,
        TransitionSettings {
            direction: Direction::Inbound,
            weights: Weights::FASTEST,
            ..Default::default()
        },
        SqpSettings::default(),
        &mut |_| {},
    )
    .unwrap();
    println!(
        "inbound slats fastest: {} after {} iterations, KKT {:.1e}, violation {:.1e}, t_f {:.3} s",
        r.status.name(),
        r.iterations,
        r.kkt,
        r.violation,
        r.t_f_s
    );
    assert!(r.status.success(), "{:?}", r.status);
    assert!(r.kkt <= 1e-4 && r.violation <= 1e-4);
    assert!(r.nodes.iter().all(|n| n.diag.in_model_range));
}

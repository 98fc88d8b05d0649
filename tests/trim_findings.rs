//! The paper's trim findings (Section IV, Fig. 2 and 3) on the reconstructed
//! reference vehicle: the library's verdicts (`tailsit_trim::findings`, rules written
//! from the paper's words), each printed with the figure it rests on and pinned as it
//! comes out, so that any change shows; no physics is tuned per finding. Also: grid
//! determinism across thread counts, and that a non-converged point is never
//! reported as a trim.
mod common;
use std::sync::OnceLock;
use tailsit::aero::HldConfig;
use tailsit::dynamics::Vehicle;
use tailsit::trim::grid::{GridSettings, TrimGrid};
use tailsit::trim::TrimStatus;

fn grids() -> &'static Vec<TrimGrid> {
    static G: OnceLock<Vec<TrimGrid>> = OnceLock::new();
    G.get_or_init(|| {
        let base = Vehicle::reference(HldConfig::None).unwrap();
        HldConfig::ALL
            .iter()
            .map(|c| TrimGrid::solve(&base.clone().with_hld(*c), &GridSettings::default()).unwrap())
            .collect()
    })
}

/// The library's verdicts of findings 1..5 on the grids of the four configurations
/// (none, flaps, slats, flaps+slats), each printed with its measured figure.
fn verdicts(g: &[TrimGrid], label: &str) -> Vec<tailsit::trim::findings::Verdict> {
    use tailsit::trim::findings::*;
    let judged = [
        finding1_continuous_from_hover(&g[0]),
        finding2_stall_band(&g[0]),
        finding3_flaps_small(&g[0], &g[1], &g[2]),
        finding4_slats_descent(&g[2], &g[3]),
        finding5_flaps_slats_like_slats(&g[0], &g[2], &g[3]),
    ];
    for (n, j) in judged.iter().enumerate() {
        println!(
            "{label}, finding {} verdict: {} ({})",
            n + 1,
            j.verdict.text(),
            j.measured
        );
    }
    judged.iter().map(|j| j.verdict).collect()
}

/// The library's verdicts (the ones `tailsit reproduce` prints; rules written from the
/// paper's words), pinned as they come out so that any change shows. With the
/// effective-angle finite wing, the elevator as a lift increment, the gear drag built
/// up from components and the CG placed by its margin rule: 1 reproduced; 2 partly
/// (the band is 5.5..7.25 m/s, its lower end not within 1 m/s of 4); 3 partly (flaps
/// move the stall line 7.4 deg, more than half the slats' 9.5 deg); 4 not (the largest
/// descent rate falls to 0.68 m/s with slats at 7.75 m/s); 5 not (flaps+slats' lowest
/// gamma is 1.3 deg above the slats', outside -2..+0.5 deg). Since the tables' post-stall
/// region is Lindenburg's normal force (the validated choice, data/airfoils/README.md;
/// the rules unchanged): 1 reproduced; 2 partly (5.75..7.25 m/s); 3 partly (flaps 7.3 deg,
/// slats 8.7 deg); 4 not (slats 0.68 m/s at 7.75 m/s, flaps+slats 0.70 m/s at 5.75 m/s);
/// 5 **reproduced** (slats -7.3 deg, flaps+slats -7.0 deg: +0.3 deg, within -2..+0.5).
/// With the measured APC Slow Flyer 11x4.7 (session 26; the rules unchanged): 1
/// reproduced; 2 partly (5.5..7.5 m/s, all nine airspeeds stall-limited); 3 partly (flaps
/// 8.7 deg, slats 9.0 deg); 4 not (slats 0.57 m/s at 6.5 m/s, flaps+slats 1.00 m/s at
/// 5.75 m/s); 5 **not** (slats -7.0 deg, flaps+slats -10.6 deg: 3.6 deg better, outside
/// -2..+0.5).
#[test]
fn library_verdicts_of_the_trim_findings() {
    use tailsit::trim::findings::*;
    let v = verdicts(grids(), "paper models");
    assert_eq!(
        v,
        [
            Verdict::Reproduced,
            Verdict::Partly,
            Verdict::Partly,
            Verdict::NotReproduced,
            Verdict::NotReproduced
        ]
    );
}

/// The same verdicts with the `validated` model set (Prandtl tip and hub loss, blade
/// sections at their own Reynolds number, slipstream carried by the crossflow), pinned
/// as they came out when those sections joined the set: 1 reproduced; 2 not (a positive
/// gamma is needed at 3.5..7 m/s, but the immersed-wing stall limits none of those
/// airspeeds); 3 partly (flaps 14.5 deg, slats 2.2 deg); 4 not (with slats no descent at
/// 5.5 m/s); 5 not (slats 7.3 deg, flaps+slats -5.9 deg). With the tabulated BEMT in
/// place of the network (the set's surrogate rule, `ModelSet`'s docs) the same verdicts,
/// the figures moved a little: 2 at 3..7.25 m/s (none stall-limited), 3 flaps 14.1 deg,
/// slats 2.0 deg, 4 slats no descent at 5.25 m/s, 5 slats 7.4 deg, flaps+slats -6.0 deg;
/// with Lindenburg's post-stall normal force in the tables: the same verdicts, 3 flaps
/// 14.0 deg, slats 1.9 deg, 5 slats 7.3 deg, flaps+slats -6.0 deg. With the measured
/// 11x4.7 and the network as the set's surrogate again (session 26, by the surrogate
/// rule): the same verdicts; 2 at 3..7.25 m/s (none stall-limited), 3 flaps 15.2 deg,
/// slats 2.0 deg, 4 slats no descent at 5.75 m/s (-1.20 m/s), 5 slats 9.0 deg,
/// flaps+slats -6.1 deg.
#[test]
fn library_verdicts_of_the_trim_findings_with_the_validated_models() {
    use tailsit::dynamics::spec::ModelSet;
    use tailsit::trim::findings::*;
    let base = Vehicle::reference(HldConfig::None)
        .unwrap()
        .with_models(ModelSet::Validated)
        .unwrap();
    let g: Vec<TrimGrid> = HldConfig::ALL
        .iter()
        .map(|c| TrimGrid::solve(&base.clone().with_hld(*c), &GridSettings::default()).unwrap())
        .collect();
    let v = verdicts(&g, "validated models");
    assert_eq!(
        v,
        [
            Verdict::Reproduced,
            Verdict::NotReproduced,
            Verdict::Partly,
            Verdict::NotReproduced,
            Verdict::NotReproduced
        ]
    );
}

#[test]
fn grid_is_bit_identical_on_1_and_2_threads() {
    let v = Vehicle::reference(HldConfig::Slats).unwrap();
    let s = GridSettings {
        airspeed_step_m_s: 1.0,
        gamma_step_deg: 5.0,
        ..Default::default()
    };
    let a = TrimGrid::solve(&v, &GridSettings { threads: 1, ..s }).unwrap();
    let b = TrimGrid::solve(&v, &GridSettings { threads: 2, ..s }).unwrap();
    let c = TrimGrid::solve(&v, &GridSettings { threads: 2, ..s }).unwrap();
    let bits = |g: &TrimGrid| -> Vec<u64> {
        g.points
            .iter()
            .flat_map(|p| {
                p.trim
                    .state
                    .0
                    .iter()
                    .chain(p.trim.control.0.iter())
                    .chain(p.margins.values.iter())
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(bits(&b), bits(&c));
}

#[test]
fn non_converged_points_are_never_reported_as_trims() {
    for g in grids() {
        for p in &g.points {
            if p.trim.status != TrimStatus::Converged {
                assert!(!p.feasible());
                assert!(
                    p.trim.residual > g.settings.trim.tol
                        || p.trim.status == TrimStatus::OutOfRange,
                    "{:?} with residual {}",
                    p.trim.status,
                    p.trim.residual
                );
            } else {
                assert!(p.trim.residual <= g.settings.trim.tol && p.trim.diag.in_model_range);
            }
        }
        let conv = g.points.iter().filter(|p| p.trim.converged()).count();
        let out = g
            .points
            .iter()
            .filter(|p| p.trim.status == TrimStatus::OutOfRange)
            .count();
        println!("{conv} converged, {out} out of the model range, {} no trim (singular, limit, diverged) of {}", g.points.len() - conv - out, g.points.len());
    }
}

/// A declared constraint of the reconstruction (data/vehicles/README.md), from the
/// paper's words about its own vehicle: "a horizontal-tail stall constraint is not
/// critical in trimming flights" (Fig. 2, the clean configuration). Asserted on the
/// clean grid: no converged trim is infeasible by the tail's limit alone (every other
/// feasibility constraint holding). The other configurations are printed, not judged
/// (the paper says nothing of them).
#[test]
fn tail_stall_is_not_critical_in_clean_trims() {
    use tailsit::trim::ConstraintKind;
    for (c, g) in HldConfig::ALL.iter().zip(grids()) {
        let conv: Vec<_> = g.points.iter().filter(|p| p.trim.converged()).collect();
        let tail_only = conv
            .iter()
            .filter(|p| {
                let m = &p.margins;
                m.get(ConstraintKind::TailStall) < 0.0
                    && ConstraintKind::ALL.iter().all(|k| {
                        *k == ConstraintKind::TailStall
                            || !k.bounds_feasibility()
                            || m.get(*k) >= 0.0
                    })
            })
            .collect::<Vec<_>>();
        let (lo, hi) = conv
            .iter()
            .filter(|p| p.feasible())
            .map(|p| p.trim.diag.alpha_tail_rad.to_degrees())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| {
                (a.min(t), b.max(t))
            });
        let speeds = tail_only
            .iter()
            .map(|p| p.trim.airspeed_m_s)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        println!(
            "{c}: tail angle over the feasible trims {lo:.1}..{hi:.1} deg; {} of {} converged trims infeasible by the tail alone (airspeeds {:.2}..{:.2} m/s)",
            tail_only.len(),
            conv.len(),
            speeds.0,
            speeds.1
        );
        if *c == HldConfig::None {
            assert!(tail_only.is_empty(), "clean: the tail limit is critical");
        }
    }
}

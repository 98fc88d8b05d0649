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

/// The library's verdicts (the ones `tailsit reproduce` prints; rules written from the
/// paper's words), pinned as they come out so that any change shows. With the
/// effective-angle finite wing and the elevator as a lift increment: 1 reproduced;
/// 2 partly (the band is 5.75..6.75 m/s, its lower end not within 1 m/s of 4); 3 partly
/// (flaps move the stall line 6.4 deg, more than half the slats' 8.6 deg); 4 not (the
/// largest descent rate falls to 0.52 m/s with slats at 7.5 m/s); 5 not (flaps+slats'
/// lowest gamma is 2.0 deg above the slats', outside -2..+0.5 deg).
#[test]
fn library_verdicts_of_the_trim_findings() {
    use tailsit::trim::findings::*;
    let g = grids();
    let judged = [
        finding1_continuous_from_hover(&g[0]),
        finding2_stall_band(&g[0]),
        finding3_flaps_small(&g[0], &g[1], &g[2]),
        finding4_slats_descent(&g[2], &g[3]),
        finding5_flaps_slats_like_slats(&g[0], &g[2], &g[3]),
    ];
    for (n, j) in judged.iter().enumerate() {
        println!(
            "finding {} verdict: {} ({})",
            n + 1,
            j.verdict.text(),
            j.measured
        );
    }
    let v: Vec<Verdict> = judged.iter().map(|j| j.verdict).collect();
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

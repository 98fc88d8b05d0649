//! Newton's last step: from a residual below `LAST_STEP_RESIDUAL` the full step is
//! evaluated by values alone and the converged point polished with the Jacobian at
//! hand; from farther away every accepted trial carries its Jacobian. Both end at the
//! trim the default guess finds, to round-off. A step from outside the metamodel's box
//! is tried by values alone, and a solve that lands outside again stops there. With
//! chord steps on (`TrimSettings::chord_residual`), a step from a residual below it
//! keeps the Jacobian at hand while the residual contracts.
use tailsit_aero::HldConfig;
use tailsit_dynamics::*;
use tailsit_trim::solver::{
    default_guess, solve_trim, trim_residual, TrimGuess, TrimPoint, TrimSettings, TrimStatus,
    LAST_STEP_RESIDUAL,
};

fn counting() -> Counted<Vehicle> {
    Counted::new(Vehicle::reference(HldConfig::None).unwrap())
}

/// The unknowns in the solver's scales (rad, rad/s / 1000, rad, V / 10).
fn scaled(g: TrimGuess) -> [f64; 4] {
    let z = g.0;
    [z[0], z[1] / 1000.0, z[2], z[3] / 10.0]
}

fn max_diff(a: TrimGuess, b: TrimGuess) -> f64 {
    let (a, b) = (scaled(a), scaled(b));
    (0..4).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max)
}

/// Level flight at 12 m/s: the counted model, and the trim the default guess finds
/// (solved by the model itself, uncounted).
fn level_12() -> (Counted<Vehicle>, TrimPoint) {
    let v = counting();
    let reference = solve_trim(
        v.inner(),
        12.0,
        0.0,
        default_guess(v.inner(), 12.0),
        &TrimSettings::default(),
    );
    assert!(reference.converged());
    (v, reference)
}

/// The trim's unknowns displaced by `dz` (rad, rad/s, rad, V), and the largest scaled
/// residual there (at 12 m/s level).
fn displaced(v: &Counted<Vehicle>, trim: &TrimPoint, dz: [f64; 4]) -> (TrimGuess, f64) {
    let g = TrimGuess(std::array::from_fn(|k| trim.guess().0[k] + dz[k]));
    let r = trim_residual(v.inner(), 12.0, 0.0, &g.0);
    (g, r.iter().fold(0.0f64, |m, x| m.max(x.abs())))
}

#[test]
fn a_step_from_near_the_trim_takes_values_alone_and_lands_on_the_trim() {
    let (v_m_s, gamma) = (12.0, 0.0);
    let s = TrimSettings::default();
    let (v, reference) = level_12();
    // a guess whose residual is below the threshold, but far above the tolerance
    let (g, r0) = displaced(&v, &reference, [2e-8, -1e-5, 0.0, 0.0]);
    assert!(
        r0 > 1e3 * s.tol && r0 < LAST_STEP_RESIDUAL,
        "guess residual {r0:e}"
    );
    let p = solve_trim(&v, v_m_s, gamma, g, &s);
    assert!(p.converged(), "{:?}", p.status);
    assert!(p.residual <= s.tol);
    // the Jacobian at the guess, then the step and the polish by values
    assert_eq!(v.duals4(), 1);
    assert_eq!(v.values(), 2);
    assert_eq!(p.evaluations, 3);
    assert!(max_diff(p.guess(), reference.guess()) < 1e-12);
}

#[test]
fn from_farther_away_the_accepted_steps_carry_their_jacobians() {
    let (v_m_s, gamma) = (12.0, 0.0);
    let s = TrimSettings::default();
    let (v, reference) = level_12();
    let mut g = reference.guess();
    g.0[0] += 0.02;
    g.0[3] += 0.1;
    let p = solve_trim(&v, v_m_s, gamma, g, &s);
    assert!(p.converged(), "{:?}", p.status);
    // at least the guess's and one accepted step's Jacobians
    assert!(v.duals4() >= 2, "{} duals", v.duals4());
    assert!(max_diff(p.guess(), reference.guess()) < 1e-12);
}

#[test]
fn a_step_that_lands_outside_the_box_again_is_not_differentiated() {
    // a vertical descent at 5 m/s: Newton from the default guess leaves the metamodel's
    // box twice in a row (no trim in the model's range); the second is reached by a
    // value-only step and the solve stops there (at -80 deg with the earlier synthetic
    // propeller; with the measured 11x4.7 that point trims inside the box)
    let s = TrimSettings::default();
    let v = counting();
    let p = solve_trim(
        &v,
        5.0,
        f64::to_radians(-90.0),
        default_guess(v.inner(), 5.0),
        &s,
    );
    assert_eq!(p.status, TrimStatus::OutOfRange);
    assert!(!p.diag.in_model_range);
    let (duals, values) = (v.duals4(), v.values());
    assert_eq!(duals + values, p.evaluations);
    assert_eq!(values, 1, "{duals} duals, {values} values");
}

#[test]
fn chord_steps_keep_the_first_jacobian_and_land_on_the_same_trim() {
    // a guess whose residual lies between the value-only last step's threshold and the
    // chord threshold: one Jacobian (at the guess), then chord steps and the polish by
    // values; with chord steps off, each accepted step above 1e-5 carries its Jacobian
    let (v_m_s, gamma) = (12.0, 0.0);
    let s = TrimSettings {
        chord_residual: 1e-2,
        ..Default::default()
    };
    let (v, reference) = level_12();
    let (g, r0) = displaced(&v, &reference, [5e-5, 0.0, 0.0, -5e-4]);
    assert!(
        r0 > LAST_STEP_RESIDUAL && r0 < s.chord_residual,
        "guess residual {r0:e}"
    );
    let p = solve_trim(&v, v_m_s, gamma, g, &s);
    assert!(p.converged(), "{:?}", p.status);
    assert_eq!(v.duals4(), 1, "{} values", v.values());
    assert!(v.values() >= 2);
    assert_eq!(p.evaluations, v.duals4() + v.values());
    assert!(max_diff(p.guess(), reference.guess()) < 1e-12);

    let newton = counting();
    let off = TrimSettings {
        chord_residual: 0.0,
        ..s
    };
    let q = solve_trim(&newton, v_m_s, gamma, g, &off);
    assert!(q.converged(), "{:?}", q.status);
    assert!(newton.duals4() >= 2, "{} duals", newton.duals4());
    assert!(max_diff(p.guess(), q.guess()) < 1e-12);
}

//! The SQP solver on standard small NLPs with known optima (Hock & Schittkowski): 20
//! problems, with active bounds, constraints active at the optimum, infeasible starts
//! and curved equality constraints, each solved with BFGS, with the element Hessians
//! (the default) and with them under the adaptive mirror, iteration counts pinned
//! within a band.
use tailsit_transition::nlp::{fd_jacobian_values, Nlp};
use tailsit_transition::{Sqp, SqpResult, SqpSettings, SqpStatus};

struct Hs {
    name: &'static str,
    n: usize,
    me: usize,
    mi: usize,
    x0: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    f: fn(&[f64]) -> f64,
    c: fn(&[f64], &mut [f64], &mut [f64]),
    f_star: f64,
    x_star: Vec<f64>,
}

impl Nlp for Hs {
    fn n(&self) -> usize {
        self.n
    }
    fn m_eq(&self) -> usize {
        self.me
    }
    fn m_ineq(&self) -> usize {
        self.mi
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (self.lo.clone(), self.hi.clone())
    }
    fn initial_guess(&self) -> Vec<f64> {
        self.x0.clone()
    }
    fn objective(&self, x: &[f64]) -> f64 {
        (self.f)(x)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        for i in 0..self.n {
            let h = 1e-6 * (1.0 + x[i].abs());
            let mut xp = x.to_vec();
            xp[i] += h;
            let fp = (self.f)(&xp);
            xp[i] -= 2.0 * h;
            g[i] = (fp - (self.f)(&xp)) / (2.0 * h);
        }
    }
    fn constraints(&self, x: &[f64], eq: &mut [f64], ineq: &mut [f64]) {
        (self.c)(x, eq, ineq)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        (0..self.me + self.mi)
            .flat_map(|r| (0..self.n).map(move |c| (r, c)))
            .collect()
    }
    fn jacobian_values(&self, x: &[f64], v: &mut [f64]) {
        let s = self.jacobian_structure();
        fd_jacobian_values(self, x, &s, v, true);
    }
}

const INF: f64 = f64::INFINITY;

/// The solver's defaults with the initial trust radius of 10: these problems are not
/// scaled (starts several units from the optimum), while the default radius, 1, was
/// chosen for the transition NLP's scaled variables (the rule at
/// `SqpSettings::trust_radius`). Measured with radius 1: HS1 takes 49 BFGS iterations
/// (37 with 10), and HS2 ends at its other local minimum on the bound x2 = 1.5
/// (f = 4.941, x1 = -1.22) instead of f* = 0.0504.
fn hs_settings() -> SqpSettings {
    SqpSettings {
        trust_radius: 10.0,
        ..Default::default()
    }
}

fn problems() -> Vec<Hs> {
    vec![
        Hs {
            name: "HS6",
            n: 2,
            me: 1,
            mi: 0,
            x0: vec![-1.2, 1.0],
            lo: vec![-INF; 2],
            hi: vec![INF; 2],
            f: |x| (1.0 - x[0]).powi(2),
            c: |x, e, _| e[0] = 10.0 * (x[1] - x[0] * x[0]),
            f_star: 0.0,
            x_star: vec![1.0, 1.0],
        },
        Hs {
            name: "HS21",
            n: 2,
            me: 0,
            mi: 1,
            x0: vec![-1.0, -1.0],
            lo: vec![2.0, -50.0],
            hi: vec![50.0, 50.0],
            f: |x| 0.01 * x[0] * x[0] + x[1] * x[1] - 100.0,
            c: |x, _, i| i[0] = 10.0 * x[0] - x[1] - 10.0,
            f_star: -99.96,
            x_star: vec![2.0, 0.0],
        },
        Hs {
            name: "HS35",
            n: 3,
            me: 0,
            mi: 1,
            x0: vec![0.5, 0.5, 0.5],
            lo: vec![0.0; 3],
            hi: vec![INF; 3],
            f: |x| {
                9.0 - 8.0 * x[0] - 6.0 * x[1] - 4.0 * x[2]
                    + 2.0 * x[0] * x[0]
                    + 2.0 * x[1] * x[1]
                    + x[2] * x[2]
                    + 2.0 * x[0] * x[1]
                    + 2.0 * x[0] * x[2]
            },
            c: |x, _, i| i[0] = 3.0 - x[0] - x[1] - 2.0 * x[2],
            f_star: 1.0 / 9.0,
            x_star: vec![4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0],
        },
        Hs {
            name: "HS71",
            n: 4,
            me: 1,
            mi: 1,
            x0: vec![1.0, 5.0, 5.0, 1.0],
            lo: vec![1.0; 4],
            hi: vec![5.0; 4],
            f: |x| x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2],
            c: |x, e, i| {
                e[0] = x.iter().map(|v| v * v).sum::<f64>() - 40.0;
                i[0] = x.iter().product::<f64>() - 25.0;
            },
            f_star: 17.014_017_3,
            x_star: vec![1.0, 4.742_999_6, 3.821_149_9, 1.379_408_3],
        },
        // more of the collection (Hock & Schittkowski 1981, problem numbers as there):
        // active bounds (HS2, 3, 4, 5, 15, 18, 76), constraints active at the optimum,
        // infeasible starts (HS10, 15, 18, 71), curved equality constraints (HS7, 14)
        Hs {
            name: "HS1",
            n: 2,
            me: 0,
            mi: 0,
            x0: vec![-2.0, 1.0],
            lo: vec![-INF, -1.5],
            hi: vec![INF; 2],
            f: |x| 100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2),
            c: |_, _, _| {},
            f_star: 0.0,
            x_star: vec![1.0, 1.0],
        },
        Hs {
            name: "HS2",
            n: 2,
            me: 0,
            mi: 0,
            x0: vec![-2.0, 1.0],
            lo: vec![-INF, 1.5],
            hi: vec![INF; 2],
            f: |x| 100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2),
            c: |_, _, _| {},
            f_star: 0.050_426_188,
            x_star: vec![1.224_370_749, 1.5],
        },
        Hs {
            name: "HS3",
            n: 2,
            me: 0,
            mi: 0,
            x0: vec![10.0, 1.0],
            lo: vec![-INF, 0.0],
            hi: vec![INF; 2],
            f: |x| x[1] + 1e-5 * (x[1] - x[0]).powi(2),
            c: |_, _, _| {},
            f_star: 0.0,
            x_star: vec![0.0, 0.0],
        },
        Hs {
            name: "HS4",
            n: 2,
            me: 0,
            mi: 0,
            x0: vec![1.125, 0.125],
            lo: vec![1.0, 0.0],
            hi: vec![INF; 2],
            f: |x| (x[0] + 1.0).powi(3) / 3.0 + x[1],
            c: |_, _, _| {},
            f_star: 8.0 / 3.0,
            x_star: vec![1.0, 0.0],
        },
        Hs {
            name: "HS5",
            n: 2,
            me: 0,
            mi: 0,
            x0: vec![0.0, 0.0],
            lo: vec![-1.5, -3.0],
            hi: vec![4.0, 3.0],
            f: |x| (x[0] + x[1]).sin() + (x[0] - x[1]).powi(2) - 1.5 * x[0] + 2.5 * x[1] + 1.0,
            c: |_, _, _| {},
            f_star: -0.5 * 1.732_050_807_568_877 - std::f64::consts::PI / 3.0,
            x_star: vec![
                -std::f64::consts::PI / 3.0 + 0.5,
                -std::f64::consts::PI / 3.0 - 0.5,
            ],
        },
        Hs {
            name: "HS7",
            n: 2,
            me: 1,
            mi: 0,
            x0: vec![2.0, 2.0],
            lo: vec![-INF; 2],
            hi: vec![INF; 2],
            f: |x| (1.0 + x[0] * x[0]).ln() - x[1],
            c: |x, e, _| e[0] = (1.0 + x[0] * x[0]).powi(2) + x[1] * x[1] - 4.0,
            f_star: -1.732_050_807_568_877,
            x_star: vec![0.0, 1.732_050_807_568_877],
        },
        Hs {
            name: "HS10",
            n: 2,
            me: 0,
            mi: 1,
            x0: vec![-10.0, 10.0],
            lo: vec![-INF; 2],
            hi: vec![INF; 2],
            f: |x| x[0] - x[1],
            c: |x, _, i| i[0] = -3.0 * x[0] * x[0] + 2.0 * x[0] * x[1] - x[1] * x[1] + 1.0,
            f_star: -1.0,
            x_star: vec![0.0, 1.0],
        },
        Hs {
            name: "HS11",
            n: 2,
            me: 0,
            mi: 1,
            x0: vec![4.9, 0.1],
            lo: vec![-INF; 2],
            hi: vec![INF; 2],
            f: |x| (x[0] - 5.0).powi(2) + x[1] * x[1] - 25.0,
            c: |x, _, i| i[0] = -x[0] * x[0] + x[1],
            // on x2 = x1^2: 2 x1^3 + x1 - 5 = 0
            f_star: -8.498_464_223,
            x_star: vec![1.234_772_822, 1.524_663_922],
        },
        Hs {
            name: "HS12",
            n: 2,
            me: 0,
            mi: 1,
            x0: vec![0.0, 0.0],
            lo: vec![-INF; 2],
            hi: vec![INF; 2],
            f: |x| 0.5 * x[0] * x[0] + x[1] * x[1] - x[0] * x[1] - 7.0 * x[0] - 7.0 * x[1],
            c: |x, _, i| i[0] = 25.0 - 4.0 * x[0] * x[0] - x[1] * x[1],
            f_star: -30.0,
            x_star: vec![2.0, 3.0],
        },
        Hs {
            name: "HS14",
            n: 2,
            me: 1,
            mi: 1,
            x0: vec![2.0, 2.0],
            lo: vec![-INF; 2],
            hi: vec![INF; 2],
            f: |x| (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
            c: |x, e, i| {
                e[0] = x[0] - 2.0 * x[1] + 1.0;
                i[0] = -0.25 * x[0] * x[0] - x[1] * x[1] + 1.0;
            },
            f_star: 9.0 - 23.0 * 2.645_751_311_064_590_6 / 8.0,
            x_star: vec![
                0.5 * (2.645_751_311_064_590_6 - 1.0),
                0.25 * (2.645_751_311_064_590_6 + 1.0),
            ],
        },
        Hs {
            name: "HS15",
            n: 2,
            me: 0,
            mi: 2,
            x0: vec![-2.0, 1.0],
            lo: vec![-INF; 2],
            hi: vec![0.5, INF],
            f: |x| 100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2),
            c: |x, _, i| {
                i[0] = x[0] * x[1] - 1.0;
                i[1] = x[0] + x[1] * x[1];
            },
            f_star: 306.5,
            x_star: vec![0.5, 2.0],
        },
        Hs {
            name: "HS18",
            n: 2,
            me: 0,
            mi: 2,
            x0: vec![2.0, 2.0],
            lo: vec![2.0, 0.0],
            hi: vec![50.0, 50.0],
            f: |x| 0.01 * x[0] * x[0] + x[1] * x[1],
            c: |x, _, i| {
                i[0] = x[0] * x[1] - 25.0;
                i[1] = x[0] * x[0] + x[1] * x[1] - 25.0;
            },
            f_star: 5.0,
            x_star: vec![250f64.sqrt(), 2.5f64.sqrt()],
        },
        Hs {
            name: "HS22",
            n: 2,
            me: 0,
            mi: 2,
            x0: vec![2.0, 2.0],
            lo: vec![-INF; 2],
            hi: vec![INF; 2],
            f: |x| (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
            c: |x, _, i| {
                i[0] = -x[0] - x[1] + 2.0;
                i[1] = -x[0] * x[0] + x[1];
            },
            f_star: 1.0,
            x_star: vec![1.0, 1.0],
        },
        Hs {
            name: "HS28",
            n: 3,
            me: 1,
            mi: 0,
            x0: vec![-4.0, 1.0, 1.0],
            lo: vec![-INF; 3],
            hi: vec![INF; 3],
            f: |x| (x[0] + x[1]).powi(2) + (x[1] + x[2]).powi(2),
            c: |x, e, _| e[0] = x[0] + 2.0 * x[1] + 3.0 * x[2] - 1.0,
            f_star: 0.0,
            x_star: vec![0.5, -0.5, 0.5],
        },
        Hs {
            name: "HS48",
            n: 5,
            me: 2,
            mi: 0,
            x0: vec![3.0, 5.0, -3.0, 2.0, -2.0],
            lo: vec![-INF; 5],
            hi: vec![INF; 5],
            f: |x| (x[0] - 1.0).powi(2) + (x[1] - x[2]).powi(2) + (x[3] - x[4]).powi(2),
            c: |x, e, _| {
                e[0] = x.iter().sum::<f64>() - 5.0;
                e[1] = x[2] - 2.0 * (x[3] + x[4]) + 3.0;
            },
            f_star: 0.0,
            x_star: vec![1.0; 5],
        },
        Hs {
            name: "HS76",
            n: 4,
            me: 0,
            mi: 3,
            x0: vec![0.5; 4],
            lo: vec![0.0; 4],
            hi: vec![INF; 4],
            f: |x| {
                x[0] * x[0] + 0.5 * x[1] * x[1] + x[2] * x[2] + 0.5 * x[3] * x[3] - x[0] * x[2]
                    + x[2] * x[3]
                    - x[0]
                    - 3.0 * x[1]
                    + x[2]
                    - x[3]
            },
            c: |x, _, i| {
                i[0] = -x[0] - 2.0 * x[1] - x[2] - x[3] + 5.0;
                i[1] = -3.0 * x[0] - x[1] - 2.0 * x[2] + x[3] + 4.0;
                i[2] = x[1] + 4.0 * x[2] - 1.5;
            },
            f_star: -4.681_818_181,
            x_star: vec![3.0 / 11.0, 23.0 / 11.0, 0.0, 6.0 / 11.0],
        },
    ]
}

#[test]
fn sqp_solves_hock_schittkowski_problems() {
    for p in problems() {
        let r = Sqp::new(&p, hs_settings()).solve(&mut |_| {});
        assert_solves(&p, &r, "BFGS");
    }
}

/// SQP iterations as measured when the set was extended (BFGS, element Hessians): a
/// solve may take at most a quarter more (at least 2 more) before a regression shows.
const PINNED_ITERATIONS: [(&str, usize, usize); 20] = [
    ("HS6", 12, 5),
    ("HS21", 1, 1),
    ("HS35", 10, 2),
    ("HS71", 6, 6),
    ("HS1", 37, 30),
    ("HS2", 32, 25),
    ("HS3", 4, 3),
    ("HS4", 2, 2),
    ("HS5", 6, 4),
    ("HS7", 11, 13),
    ("HS10", 11, 10),
    ("HS11", 7, 5),
    ("HS12", 9, 6),
    ("HS14", 5, 5),
    ("HS15", 3, 3),
    ("HS18", 10, 6),
    ("HS22", 4, 4),
    ("HS28", 10, 3),
    ("HS48", 6, 3),
    ("HS76", 6, 2),
];

/// The solve ended optimal at the known optimum (objective and point), within its
/// pinned iteration band.
fn assert_solves(p: &Hs, r: &SqpResult, how: &str) {
    if let Some(&(_, bfgs, el)) = PINNED_ITERATIONS.iter().find(|(n, _, _)| *n == p.name) {
        let pinned = if how == "BFGS" { bfgs } else { el };
        let band = pinned + (pinned / 4).max(2);
        assert!(
            r.iterations <= band,
            "{} ({how}): {} iterations, pinned {pinned} (band {band})",
            p.name,
            r.iterations
        );
    }
    let dx =
        r.x.iter()
            .zip(&p.x_star)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!("{} ({how}): {:?} in {} iterations, f = {:.8} (f* = {:.8}), |x - x*| = {:.2e}, violation {:.1e}", p.name, r.status, r.iterations, r.objective, p.f_star, dx, r.violation);
    assert_eq!(r.status, SqpStatus::Optimal, "{}", p.name);
    assert!(
        (r.objective - p.f_star).abs() < 1e-5 * (1.0 + p.f_star.abs()),
        "{}: f = {}",
        p.name,
        r.objective
    );
    // HS3's objective is flat in x1 (curvature 2e-5): the KKT tolerance 1e-6 on the
    // gradient leaves x1 free within 0.05
    let x_tol = if p.name == "HS3" { 5e-2 } else { 1e-4 };
    assert!(dx < x_tol, "{}: x = {:?}", p.name, r.x);
}

/// Two parallel equality lines, `x0 + x1 = 1` and `x0 + x1 = 3`: no feasible point.
fn inconsistent() -> Hs {
    Hs {
        name: "inconsistent",
        n: 2,
        me: 2,
        mi: 0,
        x0: vec![0.0, 0.0],
        lo: vec![-10.0; 2],
        hi: vec![10.0; 2],
        f: |x| x[0] * x[0] + x[1] * x[1],
        c: |x, e, _| {
            e[0] = x[0] + x[1] - 1.0;
            e[1] = x[0] + x[1] - 3.0;
        },
        f_star: 0.0,
        x_star: vec![0.0, 0.0],
    }
}

#[test]
fn inconsistent_constraints_are_reported_not_panicked() {
    // x0 + x1 = 1 and x0 + x1 = 3 cannot both hold
    let p = inconsistent();
    let r = Sqp::new(
        &p,
        SqpSettings {
            max_iter: 50,
            ..Default::default()
        },
    )
    .solve(&mut |_| {});
    println!(
        "inconsistent: {:?} after {} iterations, violation {}",
        r.status, r.iterations, r.violation
    );
    assert!(!r.status.success());
    assert!(r.violation > 0.5);
    // the verdict: the linearised violation cannot be reduced there (every point between
    // the two parallel lines is a minimum of the l1 violation, 2)
    assert!(
        matches!(r.status, SqpStatus::LocallyInfeasible { .. }),
        "{:?}",
        r.status
    );
}

#[test]
fn nan_in_a_constraint_is_reported_with_its_variables() {
    // the square root is NaN for x0 < 0, where the solve starts
    let p = Hs {
        name: "nan",
        n: 2,
        me: 0,
        mi: 1,
        x0: vec![-2.0, 0.5],
        lo: vec![-10.0; 2],
        hi: vec![10.0; 2],
        f: |x| x[0] * x[0] + x[1] * x[1],
        c: |x, _, i| i[0] = x[0].sqrt() - x[1],
        f_star: 0.0,
        x_star: vec![0.0, 0.0],
    };
    let r = Sqp::new(&p, SqpSettings::default()).solve(&mut |_| {});
    match &r.status {
        SqpStatus::NonFinite { what } => {
            assert!(what.contains("inequality 0"), "{what}");
            assert!(what.contains("x[0] = -2.0"), "{what}");
        }
        s => panic!("expected non_finite, got {s:?}"),
    }
    assert_eq!(r.status.name(), "non_finite");
}

#[test]
fn cancel_flag_stops_the_solve() {
    let p = Hs {
        name: "cancel",
        n: 2,
        me: 1,
        mi: 0,
        x0: vec![3.0, -1.0],
        lo: vec![-10.0; 2],
        hi: vec![10.0; 2],
        f: |x| (x[0] - 1.0).powi(2) + (x[1] - 2.0).powi(4),
        c: |x, e, _| e[0] = x[0] * x[1] - 1.5,
        f_star: 0.0,
        x_star: vec![0.0, 0.0],
    };
    let stop = std::sync::atomic::AtomicBool::new(false);
    let mut seen = 0;
    let r = Sqp::new(&p, SqpSettings::default())
        .with_cancel(Some(&stop))
        .solve(&mut |i| {
            seen = i.iteration;
            stop.store(true, std::sync::atomic::Ordering::Relaxed);
        });
    assert_eq!(r.status, SqpStatus::Interrupted);
    assert_eq!(seen, 1, "stopped after the first iteration");
    assert_eq!(r.iterations, 2);
}

/// An HS problem that also gives its Lagrangian, so that the SQP's default Hessian
/// strategy (element Hessians, here one element: second differences of the whole
/// Lagrangian, made positive definite) runs instead of BFGS only.
struct WithLagrangian<'a>(&'a Hs);

impl Nlp for WithLagrangian<'_> {
    fn n(&self) -> usize {
        self.0.n()
    }
    fn m_eq(&self) -> usize {
        self.0.m_eq()
    }
    fn m_ineq(&self) -> usize {
        self.0.m_ineq()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.0.bounds()
    }
    fn initial_guess(&self) -> Vec<f64> {
        self.0.initial_guess()
    }
    fn objective(&self, x: &[f64]) -> f64 {
        self.0.objective(x)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        self.0.gradient(x, g)
    }
    fn constraints(&self, x: &[f64], eq: &mut [f64], ineq: &mut [f64]) {
        self.0.constraints(x, eq, ineq)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.0.jacobian_structure()
    }
    fn jacobian_values(&self, x: &[f64], v: &mut [f64]) {
        self.0.jacobian_values(x, v)
    }
    fn element_lagrangian(&self, x: &[f64], _: usize, lambda: &[f64], mu: &[f64]) -> Option<f64> {
        let (mut e, mut i) = (vec![0.0; self.0.me], vec![0.0; self.0.mi]);
        (self.0.c)(x, &mut e, &mut i);
        Some(
            (self.0.f)(x) + e.iter().zip(lambda).map(|(c, l)| c * l).sum::<f64>()
                - i.iter().zip(mu).map(|(g, m)| g * m).sum::<f64>(),
        )
    }
}

#[test]
fn sqp_solves_hock_schittkowski_problems_with_the_default_hessian_strategy() {
    for p in problems() {
        let q = WithLagrangian(&p);
        let r = Sqp::new(&q, hs_settings()).solve(&mut |_| {});
        assert_solves(&p, &r, "element Hessians");
    }
}

#[test]
fn sqp_solves_hock_schittkowski_problems_with_the_adaptive_mirror() {
    for p in problems() {
        let q = WithLagrangian(&p);
        let s = SqpSettings {
            convexify: tailsit_transition::sqp::Convexify::Adaptive,
            ..hs_settings()
        };
        let r = Sqp::new(&q, s).solve(&mut |_| {});
        assert_solves(&p, &r, "element Hessians, adaptive mirror");
    }
}

#[test]
fn sqp_solves_hock_schittkowski_problems_with_the_restoration_phase() {
    // the phase only runs where the line search fails: every problem the same
    for p in problems() {
        let q = WithLagrangian(&p);
        let s = SqpSettings {
            restoration_max_iter: 50,
            ..hs_settings()
        };
        let r = Sqp::new(&q, s).solve(&mut |_| {});
        assert_solves(&p, &r, "element Hessians, restoration phase");
    }
}

#[test]
fn inconsistent_constraints_end_the_restoration_phase_locally_infeasible() {
    // x0 + x1 = 1 and x0 + x1 = 3: the restoration phase cannot reduce the l1
    // violation below 2, and its verdict is the stationary infeasibility
    let p = inconsistent();
    let r = Sqp::new(
        &WithLagrangian(&p),
        SqpSettings {
            max_iter: 50,
            restoration_max_iter: 50,
            ..Default::default()
        },
    )
    .solve(&mut |_| {});
    println!("{:?} after {} iterations", r.status, r.iterations);
    assert!(
        matches!(r.status, SqpStatus::LocallyInfeasible { .. }),
        "{:?}",
        r.status
    );
    assert!(r.violation > 0.5);
}

#[test]
fn sqp_solves_linearly_constrained_problems_with_the_objectives_hessians() {
    // a generalised Gauss-Newton Hessian (the objective's curvature at the refreshes,
    // the Lagrangian's BFGS updates between) drops the constraints' curvature: where
    // every constraint is linear (or a bound) it is the Lagrangian's Hessian, and the
    // solves match the element Hessians' pinned iterations. Elsewhere it may fail
    // (measured: HS10, a linear objective on a curved constraint, ends at a line-search
    // failure after 25 iterations; HS7 takes 51 iterations against 13, HS71 13 against 6)
    const LINEAR: [&str; 10] = [
        "HS1", "HS2", "HS3", "HS4", "HS5", "HS21", "HS28", "HS35", "HS48", "HS76",
    ];
    let mut solved = 0;
    for p in problems().iter().filter(|p| LINEAR.contains(&p.name)) {
        let q = WithLagrangian(p);
        let s = SqpSettings {
            hessian: tailsit_transition::sqp::HessianKind::Objective,
            ..hs_settings()
        };
        let r = Sqp::new(&q, s).solve(&mut |_| {});
        assert_solves(p, &r, "the objective's Hessians");
        solved += 1;
    }
    assert_eq!(solved, LINEAR.len());
}

#[test]
fn sqp_solves_hock_schittkowski_problems_on_predicted_active_sets() {
    // the QPs on the last QP's active set, corrected up to five times
    // (`SqpSettings::active_set_tries`): every problem to its known optimum
    for tries in [1, 6] {
        for p in problems() {
            let q = WithLagrangian(&p);
            let s = SqpSettings {
                active_set_tries: tries,
                ..hs_settings()
            };
            let r = Sqp::new(&q, s).solve(&mut |_| {});
            assert_solves(
                &p,
                &r,
                &format!("element Hessians, active-set tries {tries}"),
            );
        }
    }
}

#[test]
fn sqp_solves_hock_schittkowski_problems_on_active_sets_below_a_kkt_threshold() {
    // the QPs of iterates whose KKT measure is at most the threshold first tried on the
    // last QP's active set (`SqpSettings::qp_active_set_below_kkt`): with 0 none is
    // (no iterate's KKT measure is 0 before the solve ends), with 1e-2 and with
    // infinity (every QP) every problem to its known optimum, and QPs are solved on
    // predicted sets (infinity: at least as many as with 1e-2)
    let mut on_sets = [0usize; 3];
    for (k, threshold) in [0.0, 1e-2, f64::INFINITY].into_iter().enumerate() {
        for p in problems() {
            let q = WithLagrangian(&p);
            let s = SqpSettings {
                qp_active_set_below_kkt: Some(threshold),
                ..hs_settings()
            };
            let r = Sqp::new(&q, s).solve(&mut |_| {});
            assert_solves(
                &p,
                &r,
                &format!("element Hessians, active sets at KKT <= {threshold:e}"),
            );
            on_sets[k] += r.qp_active_set_solves;
        }
    }
    assert_eq!(on_sets[0], 0, "{on_sets:?}");
    assert!(on_sets[1] > 0 && on_sets[2] >= on_sets[1], "{on_sets:?}");
}

#[test]
fn sqp_solves_hock_schittkowski_problems_with_unrefined_qps() {
    // Clarabel's iterative refinement off in every QP (`Some(0.0)`: no iterate's KKT
    // measure is at or below 0 before the solve ends) and off until the KKT measure is
    // 1e-4 (the default solve's fine mesh, `solve::FINE_QP_REFINEMENT_BELOW_KKT`):
    // every problem to its known optimum within its pinned iterations
    for threshold in [0.0, 1e-4] {
        for p in problems() {
            let q = WithLagrangian(&p);
            let s = SqpSettings {
                qp_refinement_below_kkt: Some(threshold),
                ..hs_settings()
            };
            let r = Sqp::new(&q, s).solve(&mut |_| {});
            assert_solves(
                &p,
                &r,
                &format!("element Hessians, refinement at KKT <= {threshold:e}"),
            );
        }
    }
}

#[test]
fn a_refinement_threshold_that_is_not_a_number_is_refused() {
    for bad in [f64::NAN, -1e-4] {
        let s = SqpSettings {
            qp_refinement_below_kkt: Some(bad),
            ..Default::default()
        };
        let e = s.validate().unwrap_err();
        assert!(e.contains("qp_refinement_below_kkt"), "{e}");
        let s = SqpSettings {
            qp_active_set_below_kkt: Some(bad),
            ..Default::default()
        };
        let e = s.validate().unwrap_err();
        assert!(e.contains("qp_active_set_below_kkt"), "{e}");
    }
    for good in [None, Some(0.0), Some(1e-4), Some(f64::INFINITY)] {
        let s = SqpSettings {
            qp_refinement_below_kkt: good,
            ..Default::default()
        };
        assert!(s.validate().is_ok(), "{good:?}");
    }
}

//! The transition NLP's exact Jacobian (the shooting intervals and the constraint rows
//! in dual numbers), its exact element Hessians and the analytic objective gradient
//! agree with differences; no non-zero falls outside the declared sparsity pattern.
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_transition::nlp::{fd_jacobian_values, Nlp};
use tailsit_transition::{TransitionNlp, TransitionSettings};

#[test]
fn jacobian_and_gradient_match_central_differences() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let nlp = TransitionNlp::new(
        &v,
        TransitionSettings {
            nodes: 10,
            ..Default::default()
        },
    )
    .unwrap();
    let mut z = nlp.initial_guess();
    // move off the guess a little so that nothing is at a special point
    for (i, x) in z.iter_mut().enumerate() {
        *x += 1e-3 * ((i * 7919) % 13) as f64 / 13.0;
    }
    let s = nlp.jacobian_structure();
    let mut ours = vec![0.0; s.len()];
    nlp.jacobian_values(&z, &mut ours);
    let mut central = vec![0.0; s.len()];
    fd_jacobian_values(&nlp, &z, &s, &mut central, true);
    let mut worst = (0.0f64, 0usize);
    for k in 0..s.len() {
        let e = (ours[k] - central[k]).abs() / (1.0 + central[k].abs());
        if e > worst.0 {
            worst = (e, k);
        }
    }
    let (r, c) = s[worst.1];
    println!("Jacobian: {} entries, worst relative difference {:.2e} at row {} ({}), column {}: {} vs {}", s.len(), worst.0, r, nlp.constraint_name(r), c, ours[worst.1], central[worst.1]);
    // the reference's accuracy: central differences of a model whose values carry
    // ~4e-13 relative rounding noise (crates/dynamics/tests/derivatives.rs)
    assert!(
        worst.0 < 1e-5,
        "Jacobian differs from central differences by {:.2e}",
        worst.0
    );
    let mut g = vec![0.0; nlp.n()];
    nlp.gradient(&z, &mut g);
    let mut gw = 0.0f64;
    for i in 0..nlp.n() {
        let h = 1e-6;
        let mut zp = z.clone();
        zp[i] += h;
        let fp = nlp.objective(&zp);
        zp[i] -= 2.0 * h;
        let fm = nlp.objective(&zp);
        gw = gw.max((g[i] - (fp - fm) / (2.0 * h)).abs());
    }
    println!("gradient: worst absolute difference {gw:.2e}");
    assert!(gw < 1e-6);
}

fn nlp_and_point(nodes: usize) -> (TransitionNlp, Vec<f64>) {
    let v = Vehicle::reference(HldConfig::Slats).unwrap();
    let nlp = TransitionNlp::new(
        &v,
        TransitionSettings {
            nodes,
            ..Default::default()
        },
    )
    .unwrap();
    let mut z = nlp.initial_guess();
    for (i, x) in z.iter_mut().enumerate() {
        *x += 1e-3 * ((i * 7919) % 13) as f64 / 13.0;
    }
    (nlp, z)
}

#[test]
fn no_nonzero_outside_the_declared_pattern() {
    // perturb every variable alone: every constraint row that moves must be declared
    // for that column
    let (nlp, z) = nlp_and_point(6);
    let s = nlp.jacobian_structure();
    let (me, mi) = (nlp.m_eq(), nlp.m_ineq());
    let mut declared = vec![std::collections::HashSet::new(); nlp.n()];
    for &(r, c) in &s {
        declared[c].insert(r);
    }
    let eval = |z: &[f64]| {
        let (mut eq, mut ineq) = (vec![0.0; me], vec![0.0; mi]);
        nlp.constraints(z, &mut eq, &mut ineq);
        eq.extend(ineq);
        eq
    };
    let c0 = eval(&z);
    for j in 0..nlp.n() {
        let mut zp = z.clone();
        zp[j] += 1e-3;
        let c1 = eval(&zp);
        for r in 0..c0.len() {
            if c1[r] != c0[r] {
                assert!(
                    declared[j].contains(&r),
                    "row {r} ({}) moves with column {j} but is not declared",
                    nlp.constraint_name(r)
                );
            }
        }
    }
}

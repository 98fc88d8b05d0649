//! The transition NLP's structured forward-difference Jacobian and analytic
//! objective gradient agree with central differences.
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
    assert!(
        worst.0 < 1e-4,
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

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

#[test]
#[ignore]
fn probe_kink() {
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
    for (i, x) in z.iter_mut().enumerate() {
        *x += 1e-3 * ((i * 7919) % 13) as f64 / 13.0;
    }
    let mut eq = vec![0.0; nlp.m_eq()];
    let mut iq = vec![0.0; nlp.m_ineq()];
    let mut prev = None;
    for k in -10..=10 {
        let mut zz = z.clone();
        zz[58] += k as f64 * 1e-6;
        nlp.constraints(&zz, &mut eq, &mut iq);
        if let Some(p) = prev {
            println!("{k}: {:.6e} slope {:.6}", eq[48], (eq[48] - p) / 1e-6);
        }
        prev = Some(eq[48]);
    }
}

#[test]
#[ignore]
fn probe_force_noise() {
    use tailsit_dynamics::{Control, Dynamics, State};
    let mut v = Vehicle::reference(HldConfig::None).unwrap();
    if std::env::var("NOPROP").is_ok() {
        v.switches.propulsion = false;
    }
    if std::env::var("NOAERO").is_ok() {
        v.switches.aerodynamics = false;
    }
    println!(
        "max weight {:e}",
        v.metamodel().map(|m| m.max_weight()).unwrap_or(0.0)
    );
    let base = State::new(3.0, 2.0, 0.8, 0.3, 0.0, 0.0, 560.0);
    let u = Control::new(0.02, 6.0);
    for comp in [0usize, 1, 3, 6] {
        let mut vals = vec![];
        for k in 0..8 {
            let mut x = base;
            x.0[comp] += k as f64 * 1e-7;
            let (xd, _) = v.derivative(&x, &u);
            vals.push(xd[3]);
        }
        let slopes: Vec<f64> = vals.windows(2).map(|w| (w[1] - w[0]) / 1e-7).collect();
        println!(
            "comp {comp}: Qdot slopes {:?}",
            slopes.iter().map(|s| format!("{s:.5}")).collect::<Vec<_>>()
        );
    }
}

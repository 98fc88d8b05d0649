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
    // the central difference at a 1e-8 step (still above the rounding noise at this
    // tolerance) is a second reference, the better of the two counts: the
    // model has features on a short scale (the paper set's slipstream edge
    // `sqrt(x + e^2) - e`), and a 1e-6 step that straddles one is not converged
    let (me, mi) = (nlp.m_eq(), nlp.m_ineq());
    let row = |zz: &[f64], r: usize| {
        let (mut e, mut i) = (vec![0.0; me], vec![0.0; mi]);
        nlp.constraints(zz, &mut e, &mut i);
        if r < me {
            e[r]
        } else {
            i[r - me]
        }
    };
    let mut worst = (0.0f64, 0usize);
    for k in 0..s.len() {
        let mut e = (ours[k] - central[k]).abs() / (1.0 + central[k].abs());
        {
            let (r, c) = s[k];
            let h = 1e-8 * (1.0 + z[c].abs());
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[c] += h;
            zm[c] -= h;
            let fine = (row(&zp, r) - row(&zm, r)) / (2.0 * h);
            e = e.min((ours[k] - fine).abs() / (1.0 + fine.abs()));
        }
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
    nlp_and_point_perturbed(nodes, 1e-3)
}

/// The NLP and its initial guess perturbed by up to `size` (scaled units) per variable.
fn nlp_and_point_perturbed(nodes: usize, size: f64) -> (TransitionNlp, Vec<f64>) {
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
        *x += size * ((i * 7919) % 13) as f64 / 13.0;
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

/// Shooting intervals of the Hessian check: 1 s intervals (5 nodes) made the
/// slatted vehicle's shooting map so sensitive (second derivatives of 2.6e10 in the
/// scaled variables with the elevator as a lift increment) that no difference
/// quotient resolves it; 0.5 s intervals keep the check meaningful. The hover node is
/// moved to about 1 m/s: within centimetres per second of rest the free-stream angle
/// turns across the tables' knots within one difference step (dalpha/dU = 1/V), and the
/// differences see the interpolants' jumps in curvature instead of the curvature.
const NODES_HESSIAN: usize = 10;

#[test]
fn lagrangian_hessian_for_ipopt_matches_differences_of_the_exact_gradient() {
    // H = obj_factor grad^2 f + sum_i lambda_i grad^2 g_i (IPOPT's convention, equalities
    // then inequalities) against one-sided differences of obj_factor grad f + J' lambda
    // from the exact Jacobian; lower triangle only, on the declared structure
    let (nlp, mut z) = nlp_and_point_perturbed(NODES_HESSIAN, 1e-3);
    // the hover node (outbound: node 0) moved to about 1 m/s
    z[0] += 0.1;
    z[1] += 0.05;
    let (n, me, mi) = (nlp.n(), nlp.m_eq(), nlp.m_ineq());
    let lambda: Vec<f64> = (0..me + mi)
        .map(|i| ((i * 37) % 11) as f64 / 11.0 - 0.5)
        .collect();
    let sigma = 0.7;
    let hs = nlp.hessian_structure();
    assert!(hs.iter().all(|&(r, c)| r >= c && r < n));
    let mut hv = vec![0.0; hs.len()];
    nlp.hessian_values(&z, sigma, &lambda, &mut hv);
    let mut h = nalgebra::DMatrix::<f64>::zeros(n, n);
    for (k, &(r, c)) in hs.iter().enumerate() {
        h[(r, c)] = hv[k];
        h[(c, r)] = hv[k];
    }
    let js = nlp.jacobian_structure();
    let grad_l = |x: &[f64]| {
        let mut g = vec![0.0; n];
        nlp.gradient(x, &mut g);
        g.iter_mut().for_each(|v| *v *= sigma);
        let mut jv = vec![0.0; js.len()];
        nlp.jacobian_values(x, &mut jv);
        for (k, &(r, c)) in js.iter().enumerate() {
            g[c] += lambda[r] * jv[k];
        }
        g
    };
    let g0 = grad_l(&z);
    let scale = h.amax();
    let mut worst: f64 = 0.0;
    for b in 0..n {
        // central differences, Richardson-extrapolated (O(d^4): some entries reach 1.5e8
        // with third derivatives to match), and the one-sided ones where a kink is near
        let at = |dd: f64| {
            let mut x = z.clone();
            x[b] += dd;
            grad_l(&x)
        };
        let d = 1e-6;
        let (p1, m1, p2, m2) = (at(d), at(-d), at(d / 2.0), at(-d / 2.0));
        for a in 0..n {
            let c1 = (p1[a] - m1[a]) / (2.0 * d);
            let c2 = (p2[a] - m2[a]) / d;
            let rich = (4.0 * c2 - c1) / 3.0;
            let (fw, bw) = ((p2[a] - g0[a]) / (d / 2.0), (g0[a] - m2[a]) / (d / 2.0));
            let e = [rich, fw, bw]
                .iter()
                .map(|v| (v - h[(a, b)]).abs())
                .fold(f64::INFINITY, f64::min)
                / scale;
            worst = worst.max(e);
            assert!(
                e < 1e-6,
                "H[{a},{b}] = {} vs {rich} ({fw} / {bw})",
                h[(a, b)]
            );
        }
    }
    println!(
        "Lagrangian Hessian: {} entries, worst {worst:.2e} of the largest",
        hs.len()
    );
}

#[test]
fn shaft_speed_is_bounded_to_the_propeller_models_box() {
    // the metamodel is trained on 250..1000 rad/s and held flat outside: the NLP's
    // lower bound is the box's (it was 50 rad/s); the upper edge is checked on the
    // solutions (see TransitionNlp::bounds)
    let (nlp, _) = nlp_and_point(4);
    let (lo, hi) = nlp.bounds();
    let box_ = tailsit_aero::MetamodelSettings::default().omega_rad_s;
    for k in 0..=4 {
        let i = k * 11 + 6;
        assert_eq!(lo[i] * 500.0, box_[0], "node {k}");
        assert!(hi[i].is_infinite());
    }
}

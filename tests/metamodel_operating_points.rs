//! The propeller metamodel against the direct BEMT where the vehicle flies: at every
//! feasible trim of a 1 m/s x 5 deg grid of the four configurations (each
//! propeller's operating point: shaft speed, axial and in-plane inflow), the thrust
//! error as a fraction of the largest thrust met there (issue 16's target: <= 1 %;
//! the worst point sits near the training box's lower shaft-speed edge). The same for
//! the tabulated BEMT (`bemt_table`), which meets the target.
use tailsit::aero::HldConfig;
use tailsit::dynamics::spec::PropellerModelKind;
use tailsit::dynamics::Vehicle;
use tailsit::trim::grid::{GridSettings, TrimGrid};

#[test]
fn metamodel_thrust_error_at_the_feasible_trims() {
    let (mut e_max, mut e2, mut n, mut t_max) = (0.0f64, 0.0, 0usize, 0.0f64);
    let mut worst = (0.0, 0.0, 0.0);
    // the tabulated BEMT: largest thrust and torque errors
    let (mut et_max, mut eq_max, mut q_max) = (0.0f64, 0.0f64, 0.0f64);
    for cfg in HldConfig::ALL {
        let meta = Vehicle::reference(cfg).unwrap();
        let bemt = meta
            .clone()
            .with_propeller_model(PropellerModelKind::Bemt)
            .unwrap();
        let table = meta
            .clone()
            .with_propeller_model(PropellerModelKind::BemtTable)
            .unwrap();
        let g = TrimGrid::solve(
            &meta,
            &GridSettings {
                airspeed_step_m_s: 1.0,
                gamma_step_deg: 5.0,
                ..Default::default()
            },
        )
        .unwrap();
        for p in g.points.iter().filter(|p| p.feasible()) {
            let x = &p.trim.state;
            let (om, u, w) = (x.omega_rad_s(), x.u_m_s(), x.w_m_s());
            let exact = bemt.propeller_forces(om, u, w).0;
            let a = exact.thrust_n;
            let b = meta.propeller_forces(om, u, w).0.thrust_n;
            let t = table.propeller_forces(om, u, w).0;
            et_max = et_max.max((t.thrust_n - a).abs());
            eq_max = eq_max.max((t.torque_nm - exact.torque_nm).abs());
            q_max = q_max.max(exact.torque_nm.abs());
            let e = (a - b).abs();
            if e > e_max {
                worst = (om, u, w);
            }
            e_max = e_max.max(e);
            e2 += e * e;
            n += 1;
            t_max = t_max.max(a.abs());
        }
    }
    let rms = (e2 / n as f64).sqrt();
    println!(
        "metamodel at {n} feasible trims: thrust error max {:.3} N ({:.2} % of the largest thrust {:.2} N) at omega {:.0} rad/s, U_p {:.2}, W_p {:.2} m/s; rms {:.3} N ({:.2} %)",
        e_max, 100.0 * e_max / t_max, t_max, worst.0, worst.1, worst.2, rms, 100.0 * rms / t_max
    );
    println!(
        "issue 16's target (max <= 1 % of the largest thrust): {}",
        if e_max <= 0.01 * t_max {
            "met"
        } else {
            "NOT met"
        }
    );
    // pinned as measured (max 2.10 %, rms 0.55 % with the paper's 120-centre network),
    // so that a change shows; the target is printed, not met. Measured alternatives:
    // 200 centres 1.47 / 0.40 %, 300 centres on 3000 samples (spread 0.35) 1.15 / 0.18 %
    // at 12 s of training; a box widened to 150 rad/s is worse (2.77 / 0.98 %)
    assert!(e_max <= 0.025 * t_max && rms <= 0.007 * t_max);
    println!(
        "tabulated BEMT at the same points: thrust error max {:.4} N ({:.3} % of the largest thrust), torque {:.5} N m ({:.3} % of the largest torque)",
        et_max, 100.0 * et_max / t_max, eq_max, 100.0 * eq_max / q_max
    );
    assert!(
        et_max <= 0.01 * t_max && eq_max <= 0.01 * q_max,
        "the tabulated BEMT misses issue 16's 1 % target"
    );
}

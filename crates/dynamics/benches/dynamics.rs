//! Benchmarks: one force evaluation and one RK4 step (metamodel and direct BEMT),
//! and a 10 s simulation at 1 ms.
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tailsit_aero::HldConfig;
use tailsit_dynamics::integrate::{step, Rk4};
use tailsit_dynamics::sim::{simulate, ControlSchedule, SimSettings};
use tailsit_dynamics::spec::PropellerModelKind;
use tailsit_dynamics::*;

fn benches(c: &mut Criterion) {
    let meta = Vehicle::reference(HldConfig::None).unwrap();
    let bemt = meta
        .clone()
        .with_propeller_model(PropellerModelKind::Bemt)
        .unwrap();
    let x = State::new(9.0, 3.0, 0.6, 0.01, 0.0, 0.0, 520.0);
    let u = Control::new(-0.1, 5.5);
    for (name, v) in [("metamodel", &meta), ("bemt", &bemt)] {
        c.bench_function(&format!("force_eval_{name}"), |b| {
            b.iter(|| black_box(v.forces(black_box(&x), black_box(&u))))
        });
        c.bench_function(&format!("rk4_step_{name}"), |b| {
            b.iter(|| {
                let mut f = |_t: f64, y: &nalgebra::SVector<f64, 7>| {
                    v.derivative(&State(*y), &u).0.to_vector()
                };
                black_box(step::<Rk4, 7>(&mut f, 0.0, &x.0, 1e-3))
            })
        });
    }
    // one model evaluation: value alone, with first derivatives (all 9 state and
    // control directions seeded, NDIR carried), with second derivatives
    c.bench_function("derivative_value_metamodel", |b| {
        b.iter(|| black_box(meta.derivative(black_box(&x), black_box(&u))))
    });
    c.bench_function("derivative_jacobians_metamodel", |b| {
        b.iter(|| black_box(meta.jacobians(black_box(&x), black_box(&u))))
    });
    {
        // the same first derivatives without the six-direction chain-rule lift
        use tailsit_dynamics::Dual1;
        let x1: [Dual1; 7] = std::array::from_fn(|i| Dual1::from_re(x.0[i]).derivative(i));
        let u1: [Dual1; 2] = std::array::from_fn(|i| Dual1::from_re(u.0[i]).derivative(7 + i));
        c.bench_function("derivative_dual_direct_metamodel", |b| {
            b.iter(|| black_box(meta.derivative_generic(black_box(&x1), black_box(&u1))))
        });
        c.bench_function("derivative_dual_metamodel", |b| {
            b.iter(|| black_box(meta.derivative_dual(black_box(&x1), black_box(&u1))))
        });
    }
    {
        // the trim's scalar, seeded as the trim seeds it (four of the states)
        let x4: [Dual4; 7] = std::array::from_fn(|i| {
            let d = Dual4::from_re(x.0[i]);
            if i < 4 {
                d.derivative(i)
            } else {
                d
            }
        });
        let u4: [Dual4; 2] = std::array::from_fn(|i| Dual4::from_re(u.0[i]));
        c.bench_function("derivative_dual4_metamodel", |b| {
            b.iter(|| black_box(meta.derivative_dual4(black_box(&x4), black_box(&u4))))
        });
    }
    let xs: [Dual2; 7] = std::array::from_fn(|i| Dual2::from_re(x.0[i]).derivative(i));
    let us: [Dual2; 2] = std::array::from_fn(|i| Dual2::from_re(u.0[i]).derivative(7 + i));
    c.bench_function("derivative_hessians_metamodel", |b| {
        b.iter(|| black_box(meta.derivative_dual2(black_box(&xs), black_box(&us))))
    });
    // the same without the six-direction chain-rule lift (the build-up in twelve)
    c.bench_function("derivative_hessians_direct_metamodel", |b| {
        b.iter(|| black_box(meta.derivative_generic(black_box(&xs), black_box(&us))))
    });
    // inputs with Hessians of their own, as at RK4's second to fourth stages
    let p: [Dual2; NDIR2] = std::array::from_fn(|k| Dual2::from_re(0.0).derivative(k));
    let curve = |v: f64, i: usize| {
        let mut d = Dual2::from_re(v);
        for k in 0..NDIR2 {
            d += p[k] * (0.1 * (i + k) as f64) + p[k] * p[(k + i) % NDIR2] * 0.01;
        }
        d
    };
    let xc: [Dual2; 7] = std::array::from_fn(|i| curve(x.0[i], i));
    let uc: [Dual2; 2] = std::array::from_fn(|i| curve(u.0[i], 7 + i));
    c.bench_function("derivative_hessians_stage_metamodel", |b| {
        b.iter(|| black_box(meta.derivative_dual2(black_box(&xc), black_box(&uc))))
    });
    // the state derivative alone (the transition's shooting intervals): five of the
    // diagnostics' 24 lifts
    c.bench_function("state_derivative_hessians_stage_metamodel", |b| {
        b.iter(|| black_box(meta.state_derivative_dual2(black_box(&xc), black_box(&uc))))
    });
    let hover = State::new(0.0, 0.0, 1.37, 0.0, 0.0, 0.0, 534.0);
    let sched = ControlSchedule::constant(Control::new(0.0277, 5.877));
    // the network, and the network tabulated (`--propeller table`, the cheaper surrogate)
    let table = meta
        .clone()
        .with_propeller_model(PropellerModelKind::Table)
        .unwrap();
    for (name, v) in [("metamodel", &meta), ("table_propeller", &table)] {
        c.bench_function(&format!("simulate_10s_1ms_{name}"), |b| {
            b.iter(|| {
                let mut n = 0usize;
                simulate(
                    v,
                    &hover,
                    &sched,
                    &SimSettings {
                        log_every: 1000,
                        ..Default::default()
                    },
                    &mut |_| n += 1,
                )
                .unwrap();
                black_box(n)
            })
        });
    }
    c.bench_function("derivative_value_table_propeller", |b| {
        b.iter(|| black_box(table.derivative(black_box(&x), black_box(&u))))
    });
}

criterion_group! {
    name = g;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = benches
}
criterion_main!(g);

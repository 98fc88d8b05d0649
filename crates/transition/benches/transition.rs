//! Benchmarks: one SQP iteration (model, derivatives, element Hessians, QP) and full
//! transitions at the default node count (outbound and inbound, clean and slats).
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_transition::*;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("transition");
    g.sample_size(10)
        .measurement_time(std::time::Duration::from_secs(10))
        .warm_up_time(std::time::Duration::from_millis(100));
    for hld in [HldConfig::None, HldConfig::Slats] {
        let v = Vehicle::reference(hld).unwrap();
        for dir in [Direction::Outbound, Direction::Inbound] {
            let s = TransitionSettings {
                direction: dir,
                ..Default::default()
            };
            let r = solve_transition(&v, s, SqpSettings::default(), &mut |_| {}).unwrap();
            println!(
                "{dir:?} {hld}: {} in {} iterations, {:.3} s (Clarabel {:.0} %, model and derivatives {:.0} %), t_f {:.3} s",
                r.status.name(), r.iterations, r.time_s, 100.0 * r.qp_time_s / r.time_s, 100.0 * r.eval_time_s / r.time_s, r.t_f_s
            );
            g.bench_function(format!("{:?}_{}", dir, hld.name()), |b| {
                b.iter(|| {
                    black_box(
                        solve_transition(&v, s, SqpSettings::default(), &mut |_| {})
                            .unwrap()
                            .t_f_s,
                    )
                })
            });
        }
    }
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let s = TransitionSettings::default();
    g.bench_function("setup_and_one_sqp_iteration_outbound_none", |b| {
        b.iter(|| {
            black_box(
                solve_transition(
                    &v,
                    s,
                    SqpSettings {
                        max_iter: 1,
                        ..Default::default()
                    },
                    &mut |_| {},
                )
                .unwrap()
                .objective,
            )
        })
    });
    g.finish();
}

criterion_group!(gr, benches);
criterion_main!(gr);

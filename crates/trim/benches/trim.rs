//! Benchmarks: one trim point, and the full default grid (0.25 m/s x 1 deg) per configuration.
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_trim::grid::{GridSettings, TrimGrid};
use tailsit_trim::solver::{solve_trim, TrimGuess, TrimSettings};

fn benches(c: &mut Criterion) {
    let base = Vehicle::reference(HldConfig::None).unwrap();
    let warm = TrimGuess([0.1, 500.0, 0.0, 5.0]);
    c.bench_function("trim_point_v12_level", |b| {
        b.iter(|| {
            black_box(solve_trim(
                &base,
                12.0,
                0.0,
                black_box(warm),
                &TrimSettings::default(),
            ))
        })
    });
    let table = base
        .clone()
        .with_propeller_model(tailsit_dynamics::spec::PropellerModelKind::Table)
        .unwrap();
    c.bench_function("trim_point_v12_level_table", |b| {
        b.iter(|| {
            black_box(solve_trim(
                &table,
                12.0,
                0.0,
                black_box(warm),
                &TrimSettings::default(),
            ))
        })
    });
    // a point of a grid row's march: 12 m/s level from the secant through the trims at
    // -2 and -1 deg, with the rows' chord steps and without the polish
    let row = TrimSettings {
        chord_residual: tailsit_trim::grid::ROW_CHORD_RESIDUAL,
        polish: tailsit_trim::grid::ROW_POLISH,
        ..TrimSettings::default()
    };
    let t2 = solve_trim(&base, 12.0, (-2f64).to_radians(), warm, &row)
        .guess()
        .0;
    let t1 = solve_trim(&base, 12.0, (-1f64).to_radians(), warm, &row)
        .guess()
        .0;
    let secant = TrimGuess(std::array::from_fn(|k| 2.0 * t1[k] - t2[k]));
    c.bench_function("trim_point_v12_level_row_march", |b| {
        b.iter(|| black_box(solve_trim(&base, 12.0, 0.0, black_box(secant), &row)))
    });
    let q = solve_trim(&base, 12.0, 0.0, secant, &row);
    println!(
        "trim point at 12 m/s level in a row's march: {} iterations, {} model evaluations",
        q.iterations, q.evaluations
    );
    let p = solve_trim(&base, 12.0, 0.0, warm, &TrimSettings::default());
    println!(
        "trim point at 12 m/s level: {} iterations, {} model evaluations",
        p.iterations, p.evaluations
    );
    for cfg in HldConfig::ALL {
        let v = base.clone().with_hld(cfg);
        c.bench_function(&format!("trim_grid_default_{}", cfg.name()), |b| {
            b.iter(|| {
                black_box(
                    TrimGrid::solve(&v, &GridSettings::default())
                        .unwrap()
                        .points
                        .len(),
                )
            })
        });
    }
    let vs: Vec<Vehicle> = HldConfig::ALL
        .iter()
        .map(|c| base.clone().with_hld(*c))
        .collect();
    c.bench_function("trim_grid_default_all_four", |b| {
        b.iter(|| {
            vs.iter()
                .map(|v| {
                    TrimGrid::solve(v, &GridSettings::default())
                        .unwrap()
                        .points
                        .len()
                })
                .sum::<usize>()
        })
    });
}

criterion_group! {
    name = g;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_millis(500));
    targets = benches
}
criterion_main!(g);

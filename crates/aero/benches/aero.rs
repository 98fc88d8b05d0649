//! Benchmarks: one airfoil lookup, one direct BEMT evaluation, one metamodel evaluation, through the network and through its table.
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::PathBuf;
use tailsit_aero::*;

fn data(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(p)
}

fn benches(c: &mut Criterion) {
    let s = SectionData::from_file(data("airfoils/naca4412_re200k.csv")).unwrap();
    let mut a = 0.0;
    c.bench_function("airfoil_lookup", |b| {
        b.iter(|| {
            a = (a + 0.37) % 3.0;
            black_box(s.coeffs(black_box(a)))
        })
    });
    let p = Propeller::from_file(data("propellers/ts11x7.csv")).unwrap();
    c.bench_function("bemt_direct", |b| {
        b.iter(|| black_box(p.solve(1.225, black_box(650.0), black_box(8.0), black_box(4.0))))
    });
    c.bench_function("bemt_direct_axial", |b| {
        b.iter(|| black_box(p.solve(1.225, black_box(650.0), black_box(8.0), black_box(0.0))))
    });
    let m = PropellerMetamodel::train(&p, &MetamodelSettings::default()).unwrap();
    c.bench_function("metamodel_eval", |b| {
        b.iter(|| black_box(m.eval(black_box(650.0), black_box(8.0), black_box(4.0))))
    });
    let t = m.tabulated([32, 32, 32]).unwrap();
    c.bench_function("metamodel_table_eval", |b| {
        b.iter(|| black_box(t.eval(black_box(650.0), black_box(8.0), black_box(4.0))))
    });
    c.bench_function("metamodel_train", |b| {
        b.iter(|| {
            black_box(
                PropellerMetamodel::train(&p, &MetamodelSettings::default())
                    .unwrap()
                    .n_centres(),
            )
        })
    });
}

criterion_group! {
    name = g;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = benches
}
criterion_main!(g);

//! One closed-loop 10 s outbound flight at a 1 ms step (LQR, light turbulence): the
//! unit of the Monte Carlo (`tailsit fly --runs`), with its preparation (gain schedule
//! and reference) and, as a Monte Carlo run costs, without it (the plan prepared once,
//! each run its own turbulence).
use criterion::{criterion_group, criterion_main, Criterion};
use tailsit_aero::HldConfig;
use tailsit_dynamics::wind::Intensity;
use tailsit_dynamics::Vehicle;
use tailsit_fly::{fly, fly_plan, FlightPlan, WindSettings};

fn bench(c: &mut Criterion) {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let plan = FlightPlan {
        duration_s: Some(10.0),
        wind: WindSettings {
            turbulence: Some(Intensity::Light),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut g = c.benchmark_group("fly");
    g.sample_size(10);
    g.bench_function("outbound_10s_1ms_lqr_light_turbulence", |b| {
        b.iter(|| fly_plan(&v, &plan, None).unwrap())
    });
    let vt = v
        .clone()
        .with_propeller_model(tailsit_dynamics::spec::PropellerModelKind::Table)
        .unwrap();
    g.bench_function(
        "outbound_10s_1ms_lqr_light_turbulence_table_propeller",
        |b| b.iter(|| fly_plan(&vt, &plan, None).unwrap()),
    );
    for (name, veh) in [("metamodel", &v), ("table_propeller", &vt)] {
        let p = plan.prepare(veh).unwrap();
        let wind = plan.wind_for_run(&p, 3).unwrap();
        let mut settings = p.settings;
        settings.log_every = usize::MAX; // as in the Monte Carlo
        g.bench_function(format!("flight_only_10s_1ms_lqr_light_{name}"), |b| {
            b.iter(|| {
                let mut ctl = p.controller.clone();
                fly(
                    veh,
                    &p.schedule,
                    &mut ctl,
                    &p.reference,
                    &wind,
                    &p.start,
                    &settings,
                    None,
                )
                .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! The measurement behind the rules for the metamodel's training settings
//! (`tests/metamodel_operating_points.rs`): the RBF network's largest thrust error
//! against the direct BEMT, as a percentage of the largest thrust met, for one set of
//! training settings.
//!
//! ```text
//! cargo run --release -p tailsit-trim --example metamodel_rule -- \
//!     SAMPLES CENTRES SPREAD RCOND TAIL_DEGREE [grid|offset|box]
//! ```
//! `grid` (default): the propeller operating points of the feasible trims of the
//! 1 m/s x 5 deg grid of the four configurations (the rules' selection set), with the
//! torque and induced-velocity errors; `offset`: the same grid offset by half a step (the
//! held-out confirmation); `box`: 2 000 Latin-hypercube points of the training box
//! (seed 7); `nodes FILE...`: the rows of transition CSVs (`tailsit transition --csv`,
//! the configuration from the name's end, `_slats.csv`). Set `TAILSIT_CACHE_DIR=off` to
//! train afresh; `DUMP=file` writes each trim's omega, U_p, W_p, BEMT thrust and the
//! network's thrust error (`grid`, `offset`); `SLAB=n` adds n training samples on the
//! operating slab (`slab_samples`, the sixth rule); `CUT=l` cuts the training domain and
//! the range at the inflow ratio l (`inflow_ratio_max`, the seventh rule);
//! `MODELS=validated` measures the validated set's network.
use tailsit_aero::HldConfig;
use tailsit_dynamics::spec::{ModelSet, PropellerModelKind};
use tailsit_dynamics::vehicle::reference_vehicle_path;
use tailsit_dynamics::Vehicle;
use tailsit_trim::grid::{GridSettings, TrimGrid};

fn vehicle(cfg: HldConfig, a: &[f64; 4], tail: usize) -> Vehicle {
    let mut v = Vehicle::reference(cfg).unwrap();
    if std::env::var("MODELS").is_ok_and(|m| m == "validated") {
        v = v.with_models(ModelSet::Validated).unwrap();
    }
    let mut spec = v.spec.clone();
    spec.propulsion.model = PropellerModelKind::Metamodel;
    let m = &mut spec.propulsion.metamodel;
    (m.samples, m.max_centres, m.spread, m.rcond) = (a[0] as usize, a[1] as usize, a[2], a[3]);
    m.tail_degree = tail;
    if let Ok(n) = std::env::var("SLAB") {
        m.slab_samples = n.parse().expect("SLAB: a sample count");
    }
    if let Ok(l) = std::env::var("CUT") {
        m.inflow_ratio_max = Some(l.parse().expect("CUT: an inflow ratio"));
    }
    Vehicle::build(spec, &reference_vehicle_path())
        .unwrap()
        .with_hld(cfg)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 5 {
        eprintln!(
            "usage: metamodel_rule SAMPLES CENTRES SPREAD RCOND TAIL_DEGREE [grid|offset|box]"
        );
        std::process::exit(2);
    }
    let num: [f64; 4] = std::array::from_fn(|k| args[k].parse().expect("a number"));
    let tail: usize = args[4].parse().expect("a degree");
    let set = args.get(5).map_or("grid", |s| s.as_str());
    let label = format!(
        "{set}: samples {} centres {} spread {} rcond {:e} tail {tail}",
        num[0], num[1], num[2], num[3]
    );
    if set == "nodes" {
        // the propeller operating points of transition CSVs (`tailsit transition --csv`),
        // each file with the HLD configuration in its name's last `_` field
        let (mut e, mut t, mut n) = (0.0f64, 0.0f64, 0usize);
        let mut worst = (0.0, 0.0, 0.0, String::new());
        let mut out = 0usize;
        for f in &args[6..] {
            let cfg = HldConfig::ALL
                .into_iter()
                .find(|c| {
                    f.trim_end_matches(".csv")
                        .ends_with(&format!("_{}", c.name()))
                })
                .unwrap_or(HldConfig::None);
            let meta = vehicle(cfg, &num, tail);
            let bemt = meta
                .clone()
                .with_propeller_model(PropellerModelKind::Bemt)
                .unwrap();
            let mount = &meta.spec.propulsion.mounts[0];
            let text = std::fs::read_to_string(f).expect("a transition CSV");
            let mut lines = text.lines();
            let head: Vec<&str> = lines.next().unwrap().split(',').collect();
            let col = |name: &str| head.iter().position(|h| *h == name).expect(name);
            let (io, iu, iw, iq) = (
                col("omega_rad_s"),
                col("u_m_s"),
                col("w_m_s"),
                col("q_deg_s"),
            );
            for l in lines {
                let v: Vec<f64> = l
                    .split(',')
                    .map(|x| x.parse().unwrap_or(f64::NAN))
                    .collect();
                let q = v[iq].to_radians();
                let (om, u, w) = (v[io], v[iu] + q * mount.z_m, v[iw] - q * mount.x_m);
                let x = bemt.propeller_forces(om, u, w).0.thrust_n;
                let (m, ok) = meta.propeller_forces(om, u, w);
                out += usize::from(!ok);
                let d = (x - m.thrust_n).abs();
                if d > e {
                    (e, worst) = (d, (om, u, w, f.clone()));
                }
                t = t.max(x.abs());
                n += 1;
            }
        }
        println!(
            "{label}: {n} transition nodes ({out} out of range), thrust max error {:.4} % of {t:.2} N at omega {:.0} rad/s, U_p {:.2}, W_p {:.2} m/s ({})",
            100.0 * e / t,
            worst.0,
            worst.1,
            worst.2,
            worst.3
        );
        return;
    }
    if set == "box" {
        let meta = vehicle(HldConfig::None, &num, tail);
        let bemt = meta
            .clone()
            .with_propeller_model(PropellerModelKind::Bemt)
            .unwrap();
        let s = meta.spec.propulsion.metamodel;
        let (mut e, mut t) = (0.0f64, 0.0f64);
        for p in tailsit_aero::rbf::latin_hypercube::<3>(2000, 7) {
            let om = s.omega_rad_s[0] + p[0] * (s.omega_rad_s[1] - s.omega_rad_s[0]);
            let u = s.u_p_m_s[0] + p[1] * (s.u_p_m_s[1] - s.u_p_m_s[0]);
            let w = s.w_p_max_m_s * p[2].sqrt();
            let (m, ok) = meta.propeller_forces(om, u, w);
            if !ok {
                continue;
            }
            let x = bemt.propeller_forces(om, u, w).0.thrust_n;
            e = e.max((x - m.thrust_n).abs());
            t = t.max(x.abs());
        }
        println!(
            "{label}: thrust max error {:.4} % of {t:.2} N",
            100.0 * e / t
        );
        return;
    }
    let grid = GridSettings {
        airspeed_step_m_s: 1.0,
        gamma_step_deg: 5.0,
        ..Default::default()
    };
    let grid = if set == "offset" {
        GridSettings {
            airspeed_m_s: [0.5, 19.5],
            gamma_deg: [-87.5, 87.5],
            ..grid
        }
    } else {
        grid
    };
    let (mut et, mut eq, mut ev, mut tm, mut qm, mut vm, mut e2) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0);
    let mut n = 0;
    let mut dump = std::env::var("DUMP")
        .ok()
        .map(|f| std::fs::File::create(f).unwrap());
    for cfg in HldConfig::ALL {
        let meta = vehicle(cfg, &num, tail);
        let bemt = meta
            .clone()
            .with_propeller_model(PropellerModelKind::Bemt)
            .unwrap();
        for p in TrimGrid::solve(&meta, &grid)
            .unwrap()
            .points
            .iter()
            .filter(|p| p.feasible())
        {
            let x = &p.trim.state;
            let (om, u, w) = (x.omega_rad_s(), x.u_m_s(), x.w_m_s());
            let e = bemt.propeller_forces(om, u, w).0;
            let m = meta.propeller_forces(om, u, w).0;
            let d = (e.thrust_n - m.thrust_n).abs();
            if let Some(f) = dump.as_mut() {
                use std::io::Write;
                writeln!(f, "{om} {u} {w} {} {}", e.thrust_n, m.thrust_n - e.thrust_n).unwrap();
            }
            (et, e2, n) = (et.max(d), e2 + d * d, n + 1);
            eq = eq.max((e.torque_nm - m.torque_nm).abs());
            ev = ev.max((e.induced_velocity_m_s - m.induced_velocity_m_s).abs());
            (tm, qm, vm) = (
                tm.max(e.thrust_n.abs()),
                qm.max(e.torque_nm.abs()),
                vm.max(e.induced_velocity_m_s.abs()),
            );
        }
    }
    println!(
        "{label}: {n} trims, thrust max {:.4} % rms {:.2} %; torque max {:.2} %; induced velocity max {:.2} %",
        100.0 * et / tm,
        100.0 * (e2 / n as f64).sqrt() / tm,
        100.0 * eq / qm,
        100.0 * ev / vm,
    );
}

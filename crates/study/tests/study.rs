//! Study files, variants, analyses, resuming and the result files.
use std::path::Path;
use tailsit_study::run::{journal_path, read_journal};
use tailsit_study::*;
use tailsit_transition::{Direction, TransitionSettings, Weights};

const SMALL: &str = r#"
name = "small"
sampling = "latin_hypercube"
samples = 4
seed = 3
configurations = ["none", "flaps"]
analyses = ["design", "envelope", "stability"]

[[parameter]]
name = "wing.chord_m"
range = [0.22, 0.28]

[[parameter]]
name = "cg_forward_m"
range = [-0.01, 0.01]
"#;

fn parse(text: &str) -> Result<StudyFile, StudyError> {
    StudyFile::from_toml_str(text, "test.toml", Path::new("."))
}

#[test]
fn malformed_study_files_name_the_line() {
    let cases: &[(&str, &str)] = &[
        (
            "name = \"x\"\n[[parameter]]\nname = \"wing.chordd_m\"\nrange = [0.2, 0.3]\n",
            "line 3: unknown parameter 'wing.chordd_m'",
        ),
        (
            "name = \"x\"\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.3, 0.3]\n",
            "line 4: parameter 'wing.chord_m': empty or invalid range",
        ),
        (
            "name = \"x\"\nsampling = \"grid\"\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.2, 0.3]\nsteps = -2\n",
            "line 6",
        ),
        ("name = \"x\"\nconfigurations = [\"wet\"]\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.2, 0.3]\n", "line 2: unknown configuration 'wet'"),
        ("name = \"x\"\nsamples = 0\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.2, 0.3]\n", "line 2: samples = 0"),
        ("name = \"x\"\nfrobnicate = 1\n", "frobnicate"),
        ("name = \"x\"\n", "no [[parameter]]"),
        ("name = \"x\"\ntransition_nodes = 2\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.2, 0.3]\n", "line 2: transition_nodes = 2"),
        (
            "name = \"x\"\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.2, 0.3]\n[[transition]]\ndirection = \"inbound\"\nweights = \"flat\"\n[[transition]]\ndirection = \"sideways\"\nweights = \"flat\"\n",
            "line 8: transition 2: unknown direction 'sideways'",
        ),
        (
            "name = \"x\"\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.2, 0.3]\n[[transition]]\ndirection = \"inbound\"\nweights = \"slow\"\n",
            "line 5: transition 1: weights 'slow'",
        ),
        (
            "name = \"x\"\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.2, 0.3]\n[[transition]]\ndirection = \"inbound\"\nweights = [0.0, 1.0, 0.1, 1e-5]\n",
            "W1 > 0",
        ),
        (
            "name = \"x\"\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.2, 0.3]\n[[transition]]\ndirection = \"inbound\"\nweights = \"flat\"\nconfigurations = [\"wet\"]\n",
            "unknown configuration 'wet'",
        ),
        (
            "name = \"x\"\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.2, 0.3]\n[[transition]]\ndirection = \"inbound\"\nweights = \"flat\"\n[[transition]]\ndirection = \"inbound\"\nweights = \"flat\"\n",
            "line 8: transition 2: label 'inbound_flat' used twice",
        ),
    ];
    for (text, needle) in cases {
        let e = parse(text).unwrap_err().to_string();
        assert!(e.contains(needle), "'{needle}' not in: {e}");
        assert!(!e.contains('\n'), "one line: {e}");
    }
}

#[test]
fn sampling_grid_list_and_latin_hypercube() {
    let g = parse("name = \"g\"\nsampling = \"grid\"\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.2, 0.3]\nsteps = 3\n[[parameter]]\nname = \"tail.chord_m\"\nrange = [0.1, 0.12]\nsteps = 2\n").unwrap();
    let v = variants(&g).unwrap();
    assert_eq!(v.len(), 6);
    assert_eq!(v[0].values, vec![0.2, 0.1]);
    assert_eq!(v[5].values, vec![0.3, 0.12]);
    assert!(v.iter().all(|x| x.vehicle_toml.is_ok()));
    let keys: std::collections::BTreeSet<_> = v.iter().map(|x| x.key.clone()).collect();
    assert_eq!(keys.len(), 6);
    let l = parse("name = \"l\"\nsampling = \"list\"\n[[parameter]]\nname = \"wing.chord_m\"\nvalues = [0.2, 0.25]\n").unwrap();
    assert_eq!(variants(&l).unwrap().len(), 2);
    let h = parse(SMALL).unwrap();
    let v = variants(&h).unwrap();
    assert_eq!(v.len(), 4);
    // one value per stratum on every axis
    let mut strata: Vec<usize> = v
        .iter()
        .map(|x| ((x.values[0] - 0.22) / 0.06 * 4.0) as usize)
        .collect();
    strata.sort();
    assert_eq!(strata, vec![0, 1, 2, 3]);
    // the same seed, the same variants
    assert_eq!(variants(&h).unwrap(), v);
    // the CG shift moves every x position
    let text = v[0].vehicle_toml.as_ref().unwrap();
    let t: toml::Table = toml::from_str(text).unwrap();
    let wing_x = t["wing"]["x_m"].as_float().unwrap();
    let base = tailsit_dynamics::Vehicle::reference(tailsit_aero::HldConfig::None)
        .unwrap()
        .spec
        .wing
        .x_m;
    approx_eq(wing_x, base - v[0].values[1]);
}

fn approx_eq(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} vs {b}");
}

#[test]
fn rows_invalid_variants_and_resuming_after_a_kill() {
    let mut s = parse(SMALL).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.parquet");
    let j = journal_path(&out);
    let o = RunOptions {
        journal: Some(&j),
        progress: &|_, _| {},
        cancel: None,
    };
    let first = run_study(&s, o).unwrap();
    assert_eq!((first.computed, first.reused), (4, 0));
    for r in &first.rows {
        assert_eq!(r.status, "ok", "{}", r.message);
        assert!(r.metrics["none.hover_throttle_v"] > 4.0);
        assert!(
            r.metrics["none.hover_max_real_1_s"] > 0.0,
            "the hover is unstable"
        );
        assert!(r.verdicts.contains_key("finding1") && r.verdicts.contains_key("finding2"));
    }
    // a kill: the journal keeps two rows and a torn third line
    let text = std::fs::read_to_string(&j).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    std::fs::write(
        &j,
        format!(
            "{}\n{}\n{}",
            lines[0],
            lines[1],
            &lines[2][..lines[2].len() / 2]
        ),
    )
    .unwrap();
    assert_eq!(read_journal(&j).unwrap().len(), 2);
    // every journal row reads back, NaN metrics (written as null) included
    assert!(
        first
            .rows
            .iter()
            .any(|r| r.metrics.values().any(|x| x.is_nan())),
        "no NaN metric to test with"
    );
    let second = run_study(&s, o).unwrap();
    assert_eq!((second.computed, second.reused), (2, 2));
    let strip = |rows: &[Row]| {
        rows.iter()
            .map(|r| Row {
                seconds: 0.0,
                ..r.clone()
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(
        format!("{:?}", strip(&first.rows)),
        format!("{:?}", strip(&second.rows))
    );
    // nothing left to do
    let third = run_study(&s, o).unwrap();
    assert_eq!((third.computed, third.reused), (0, 4));
    // files
    write_rows(&out, &third.rows).unwrap();
    let csv = dir.path().join("r.csv");
    write_rows(&csv, &third.rows).unwrap();
    let head = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = head.lines().next().unwrap().split(',').collect();
    assert!(
        header.contains(&"wing.chord_m")
            && header.contains(&"none.static_margin_16")
            && header.contains(&"finding2")
    );
    assert_eq!(head.lines().count(), 5);
    let reader =
        parquet::file::reader::SerializedFileReader::new(std::fs::File::open(&out).unwrap())
            .unwrap();
    use parquet::file::reader::FileReader;
    let md = reader.metadata();
    assert_eq!(md.file_metadata().num_rows(), 4);
    assert_eq!(
        md.file_metadata().schema_descr().num_columns(),
        header.len()
    );
    // an invalid variant is a row with the loader's message
    s.parameters[0].range = Some([-0.1, -0.05]);
    s.samples = 2;
    let bad = run_study(
        &s,
        RunOptions {
            journal: None,
            progress: &|_, _| {},
            cancel: None,
        },
    )
    .unwrap();
    assert!(
        bad.rows
            .iter()
            .all(|r| r.status == "invalid" && r.message.contains("wing.chord_m")),
        "{:?}",
        bad.rows[0]
    );
}

#[test]
fn propeller_diameter_and_pitch_are_study_parameters() {
    // the reference vehicle file leaves both to its blade table; a study may vary them
    let s = parse(
        "name = \"p\"\nsampling = \"list\"\nconfigurations = [\"none\"]\nanalyses = [\"design\"]\n\
         [[parameter]]\nname = \"propulsion.diameter_m\"\nvalues = [0.254, 0.3048, -0.1]\n\
         [[parameter]]\nname = \"propulsion.pitch_m\"\nvalues = [0.1778, 0.1778, 0.1778]\n",
    )
    .unwrap();
    let vs = variants(&s).unwrap();
    assert!(vs[0]
        .vehicle_toml
        .as_ref()
        .unwrap()
        .contains("diameter_m = 0.254"));
    let rows: Vec<Row> = vs.iter().map(|v| analyse_variant(&s, v)).collect();
    let hover = |r: &Row| r.metrics["none.hover_throttle_v"];
    let tw = |r: &Row| r.metrics["none.thrust_to_weight"];
    assert_eq!(
        (rows[0].status.as_str(), rows[1].status.as_str()),
        ("ok", "ok")
    );
    // a bigger propeller of the same pitch hovers at less voltage and has more static
    // thrust: the metamodel is retrained per variant, not shared
    assert!(
        hover(&rows[1]) < hover(&rows[0]) - 0.2,
        "{} {}",
        hover(&rows[0]),
        hover(&rows[1])
    );
    assert!(
        tw(&rows[1]) > tw(&rows[0]),
        "{} {}",
        tw(&rows[0]),
        tw(&rows[1])
    );
    // a negative diameter is the loader's refusal, naming the field
    assert_eq!(rows[2].status, "invalid");
    assert!(
        rows[2].message.contains("propulsion.diameter_m"),
        "{}",
        rows[2].message
    );
}

#[test]
fn transitions_analysis_gives_findings_6_and_7_as_the_library_judges_them() {
    // coarse transitions (24 nodes) to keep the test short; the clean configuration
    // only, so finding 8 (four configurations) is not judged
    let s = parse(
        "name = \"t\"\nsampling = \"list\"\nconfigurations = [\"none\"]\nanalyses = [\"transitions\"]\n\
         transition_nodes = 24\n[[parameter]]\nname = \"cg_forward_m\"\nvalues = [0.0]\n",
    )
    .unwrap();
    let v = &variants(&s).unwrap()[0];
    let row = analyse_variant(&s, v);
    assert_eq!(row.status, "ok", "{}", row.message);
    let vehicle = tailsit_dynamics::Vehicle::reference(tailsit_aero::HldConfig::None).unwrap();
    for (label, dir, w, k) in [
        ("outbound_fastest", Direction::Outbound, Weights::FASTEST, 6),
        ("inbound_fastest", Direction::Inbound, Weights::FASTEST, 7),
    ] {
        let r = tailsit_transition::solve_transition(
            &vehicle,
            TransitionSettings {
                direction: dir,
                weights: w,
                nodes: 24,
                ..Default::default()
            },
            Default::default(),
            &mut |_| {},
        )
        .unwrap();
        assert_eq!(
            row.verdicts[&format!("none.{label}.status")],
            r.status.name()
        );
        assert!((row.metrics[&format!("none.{label}.t_f_s")] - r.t_f_s).abs() < 1e-9);
        let j = if k == 6 {
            tailsit_transition::findings::finding6_outbound_level(&r)
        } else {
            tailsit_transition::findings::finding7_inbound_climbs(&r)
        };
        assert_eq!(row.verdicts[&format!("finding{k}.measured")], j.measured);
    }
    assert!(row.verdicts.contains_key("none.inbound_flat.status"));
    assert!(
        !row.verdicts.contains_key("finding8"),
        "needs all four configurations"
    );
    // the transitions' settings are part of the variant's key
    let s80 = parse(
        "name = \"t\"\nsampling = \"list\"\nconfigurations = [\"none\"]\nanalyses = [\"transitions\"]\n\
         [[parameter]]\nname = \"cg_forward_m\"\nvalues = [0.0]\n",
    )
    .unwrap();
    assert_ne!(variants(&s80).unwrap()[0].key, v.key);
}

/// The library's slats flat inbound at 24 nodes (the study tests' reference solve).
fn slats_flat_inbound_24(
    sqp: tailsit_transition::SqpSettings,
) -> tailsit_transition::TransitionResult {
    tailsit_transition::solve_transition(
        &tailsit_dynamics::Vehicle::reference(tailsit_aero::HldConfig::Slats).unwrap(),
        TransitionSettings {
            direction: Direction::Inbound,
            weights: Weights::FLAT,
            nodes: 24,
            ..Default::default()
        },
        sqp,
        &mut |_| {},
    )
    .unwrap()
}

/// A one-variant study of the slats inbound with the flat weights written as numbers,
/// at 24 nodes, with `extra` lines.
fn slats_numeric_flat_study(extra: &str) -> StudyFile {
    parse(&format!(
        "name = \"c\"\nsampling = \"list\"\nconfigurations = [\"slats\"]\nanalyses = [\"transitions\"]\n\
         transition_nodes = 24\n{extra}[[parameter]]\nname = \"cg_forward_m\"\nvalues = [0.0]\n\
         [[transition]]\ndirection = \"inbound\"\nweights = [0.1, 1.0, 0.1, 1e-5]\nconfigurations = [\"slats\"]\n",
    ))
    .unwrap()
}

#[test]
fn custom_transitions_and_a_case_without_a_transition_are_statuses_in_the_row() {
    // flaps: level flight at 16 m/s violates Table 2's pitch limit, so no transition
    // exists (a measured result, not a failure); slats with numeric weights at 24 nodes
    let s = parse(
        "name = \"c\"\nsampling = \"list\"\nconfigurations = [\"flaps\", \"slats\"]\nanalyses = [\"transitions\"]\n\
         transition_nodes = 24\n[[parameter]]\nname = \"cg_forward_m\"\nvalues = [0.0]\n\
         [[transition]]\ndirection = \"inbound\"\nweights = \"flat\"\nconfigurations = [\"flaps\"]\n\
         [[transition]]\ndirection = \"inbound\"\nweights = [0.1, 1.0, 0.1, 1e-5]\nconfigurations = [\"slats\"]\n",
    )
    .unwrap();
    let row = analyse_variant(&s, &variants(&s).unwrap()[0]);
    assert_eq!(row.status, "ok", "{}", row.message);
    assert_eq!(row.verdicts["flaps.inbound_flat.status"], "no_transition");
    assert!(row.verdicts["flaps.inbound_flat.message"].contains("pitch"));
    assert!(!row.metrics.contains_key("flaps.inbound_flat.t_f_s"));
    // the numeric weights equal the paper's flat set: the same optimum as the library's
    let st = &row.verdicts["slats.inbound_weights1.status"];
    let r = slats_flat_inbound_24(Default::default());
    assert_eq!(st, r.status.name());
    assert!(
        (row.metrics["slats.inbound_weights1.objective"] - r.objective).abs()
            < 1e-9 * r.objective.abs()
    );
    // no case for findings 6-8
    assert!((6..=8).all(|k| !row.verdicts.contains_key(&format!("finding{k}"))));

    // without the re-timed searches the row is the library's solve without them: on
    // this case the searches find a lower optimum (session 32: 3.244630 -> 1.720999)
    let s0 = slats_numeric_flat_study("transition_retime_rounds = 0\n");
    let row0 = analyse_variant(&s0, &variants(&s0).unwrap()[0]);
    assert_eq!(row0.status, "ok", "{}", row0.message);
    let r0 = slats_flat_inbound_24(tailsit_transition::SqpSettings {
        retime_rounds: 0,
        ..Default::default()
    });
    let j0 = row0.metrics["slats.inbound_weights0.objective"];
    assert!(
        (j0 - r0.objective).abs() < 1e-9 * r0.objective.abs(),
        "{j0} {}",
        r0.objective
    );
    assert!(
        r.objective < j0 * (1.0 - 1e-3),
        "the default searches lower this case: {} against {j0}",
        r.objective
    );
    // the setting is part of the key (the default's keys as before)
    let s_default = slats_numeric_flat_study(&format!(
        "transition_retime_rounds = {}\n",
        tailsit_transition::SqpSettings::default().retime_rounds
    ));
    let s_unset = slats_numeric_flat_study("");
    let key = |s: &StudyFile| variants(s).unwrap()[0].key.clone();
    assert_eq!(key(&s_default), key(&s_unset));
    assert_ne!(key(&s0), key(&s_unset));
}

#[test]
fn envelope_metrics_are_the_findings_measures() {
    let s = parse(
        "name = \"e\"\nsampling = \"list\"\nconfigurations = [\"slats\"]\nanalyses = [\"envelope\"]\n\
         [[parameter]]\nname = \"cg_forward_m\"\nvalues = [0.0]\n",
    )
    .unwrap();
    let row = analyse_variant(&s, &variants(&s).unwrap()[0]);
    assert_eq!(row.status, "ok", "{}", row.message);
    let v = tailsit_dynamics::Vehicle::reference(tailsit_aero::HldConfig::Slats).unwrap();
    let g = tailsit_trim::grid::TrimGrid::solve(
        &v,
        &tailsit_trim::grid::GridSettings {
            airspeed_step_m_s: 1.0,
            gamma_step_deg: 5.0,
            threads: 1,
            ..Default::default()
        },
    )
    .unwrap();
    let (d, at) = tailsit_trim::findings::descent_over_speed_range(&g);
    assert_eq!(row.metrics["slats.descent_everywhere_m_s"], d);
    assert_eq!(row.metrics["slats.descent_everywhere_at_m_s"], at);
    // the band minima cover the grid: their smallest is the grid's lowest feasible gamma
    let bands: Vec<f64> = ["0_to_5", "5_to_10", "10_to_15", "15_to_20"]
        .iter()
        .map(|b| row.metrics[&format!("slats.min_gamma_deg_{b}_m_s")])
        .collect();
    let lowest = g
        .points
        .iter()
        .filter(|p| p.feasible())
        .map(|p| p.trim.gamma_rad.to_degrees())
        .fold(f64::INFINITY, f64::min);
    let b = bands.iter().copied().fold(f64::INFINITY, f64::min);
    assert!((b - lowest).abs() < 1e-9, "{b} vs {lowest}");
    // with slats a slow vertical descent is feasible (Fig. 3b), fast flight descends
    // only at shallow angles (the throttle's 4 V floor)
    assert_eq!(bands[0], -90.0, "{bands:?}");
    assert!(bands[3] > -30.0, "{bands:?}");
}

#[test]
fn a_changed_table_changes_the_keys() {
    // a base vehicle in a folder of its own, its tables beside it
    let d = tempfile::tempdir().unwrap();
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data");
    for sub in ["vehicles", "airfoils", "propellers"] {
        std::fs::create_dir_all(d.path().join(sub)).unwrap();
        for e in std::fs::read_dir(data.join(sub)).unwrap() {
            let e = e.unwrap();
            if e.path().is_file() {
                std::fs::copy(e.path(), d.path().join(sub).join(e.file_name())).unwrap();
            }
        }
    }
    let text = "name = \"k\"\nbase = \"vehicles/reference.toml\"\nsampling = \"list\"\n[[parameter]]\nname = \"wing.chord_m\"\nvalues = [0.25]\n";
    let s = StudyFile::from_toml_str(text, "k.toml", d.path()).unwrap();
    let key = || variants(&s).unwrap()[0].key.clone();
    let k0 = key();
    assert_eq!(key(), k0, "deterministic");
    // the tail's table changes (one comment line): the vehicle file's text does not
    let tail = d.path().join("airfoils/naca0012_re150k.csv");
    let mut t = std::fs::read_to_string(&tail).unwrap();
    t.insert_str(0, "# edited\n");
    std::fs::write(&tail, t).unwrap();
    assert_ne!(
        key(),
        k0,
        "a changed airfoil table must not reuse journal rows"
    );
    // the blade's own airfoil table, referenced from the blade file
    let k1 = key();
    let foil = d.path().join("airfoils/naca4412_re100k.csv");
    let mut t = std::fs::read_to_string(&foil).unwrap();
    t.insert_str(0, "# edited\n");
    std::fs::write(&foil, t).unwrap();
    assert_ne!(key(), k1);
}

#[test]
fn the_cg_shift_moves_x_positions_set_by_other_parameters_in_any_order() {
    let mount_x = |text: &str| -> f64 {
        let s = parse(text).unwrap();
        let v = &variants(&s).unwrap()[0];
        let t: toml::Table = toml::from_str(v.vehicle_toml.as_ref().unwrap()).unwrap();
        t["propulsion"]["mounts"][0]["x_m"].as_float().unwrap()
    };
    let cg = "[[parameter]]\nname = \"cg_forward_m\"\nvalues = [0.02]\n";
    let mx = "[[parameter]]\nname = \"propulsion.mounts.0.x_m\"\nvalues = [0.31]\n";
    let head = "name = \"o\"\nsampling = \"list\"\n";
    let before = mount_x(&format!("{head}{cg}{mx}"));
    let after = mount_x(&format!("{head}{mx}{cg}"));
    // 0.31 m from the old CG is 0.29 m from a CG 0.02 m further forward
    assert!((before - 0.29).abs() < 1e-12, "{before}");
    assert_eq!(before, after);
}

#[test]
fn a_solve_that_fails_is_a_status_in_its_row_and_leaves_its_finding_unjudged() {
    // a 1 ms wall-time limit stops the SQP on its first iteration on any machine
    let s = parse(
        "name = \"f\"\nsampling = \"list\"\nconfigurations = [\"none\"]\nanalyses = [\"transitions\"]\n\
         transition_nodes = 24\ntransition_max_time_s = 0.001\n[[parameter]]\nname = \"cg_forward_m\"\nvalues = [0.0]\n\
         [[transition]]\ndirection = \"outbound\"\nweights = \"fastest\"\n",
    )
    .unwrap();
    let row = analyse_variant(&s, &variants(&s).unwrap()[0]);
    assert_eq!(row.status, "ok", "{}", row.message);
    assert_eq!(row.verdicts["none.outbound_fastest.status"], "time_limit");
    assert!(row.metrics["none.outbound_fastest.iterations"] >= 1.0);
    assert!(!row.verdicts.contains_key("finding6"));
    // and a bad limit is the file's error, naming the line
    let e = parse("name = \"f\"\ntransition_max_time_s = -1\n[[parameter]]\nname = \"cg_forward_m\"\nvalues = [0.0]\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 2: transition_max_time_s"), "{e}");
}

//! Study files, variants, analyses, resuming and the result files.
use std::path::Path;
use tailsit_study::run::{journal_path, read_journal};
use tailsit_study::*;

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
    approx_eq(wing_x, 0.09 - v[0].values[1]);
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

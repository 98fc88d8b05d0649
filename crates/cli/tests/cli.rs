//! The `tailsit` binary: bad invocations exit 2 with one clear line, a solver
//! failure exits 1, outputs are well formed, and the MCAP log reads back.
use std::path::PathBuf;
use std::process::Command;

/// A fine grid (0.05 m/s x 0.2 deg, one thread: ~10 s) written to the CSV given next.
const FINE_GRID_ONE_THREAD_CSV: [&str; 8] = [
    "trim",
    "--v-step",
    "0.05",
    "--gamma-step",
    "0.2",
    "--threads",
    "1",
    "--csv",
];

/// The binary under test: the installed one when `TAILSIT_BIN` is set
/// (`scripts/test-all.sh` installs it with `cargo install`), else cargo's build. It
/// runs in an empty temporary folder, so nothing of the checkout (no `data/`) is in
/// reach, with a metamodel cache of this test process.
fn bin() -> Command {
    let exe = std::env::var_os("TAILSIT_BIN")
        .filter(|s| !s.is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_tailsit")));
    let work = std::env::temp_dir().join(format!("tailsit_cli_cwd_{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let mut c = Command::new(exe);
    c.current_dir(&work).env(
        "TAILSIT_CACHE_DIR",
        std::env::temp_dir().join(format!("tailsit_cli_cache_{}", std::process::id())),
    );
    c
}

/// Asserts that a finished command exited 0, with its stdout and stderr in the
/// message when it did not.
fn assert_success(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "exit {:?}\nstdout: {}\nstderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tailsit_cli_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn bad_invocations_exit_2_with_one_line() {
    let cases: &[(&[&str], &str)] = &[
        (&["trim", "--v-step", "0"], "steps must be positive"),
        (&["trim", "--hld", "foo"], "unknown high-lift configuration"),
        (&["trim", "--v-range", "5", "1"], "airspeed range"),
        (&["trim", "--gamma-range", "-100", "0"], "gamma range"),
        (&["trim", "--v", "nan"], "finite"),
        (&["trim", "--v", "-3"], "airspeed"),
        // the single point's flight-path angle without its airspeed (the grid would
        // silently ignore it)
        (&["trim", "--gamma", "200"], "--v"),
        // clap's suggestion, on its own line in clap's message, kept in the one line
        (
            &["trim", "--vehicl", "x"],
            "similar argument exists: '--vehicle'",
        ),
        (
            &["trim", "--vehicle", "/nonexistent/v.toml"],
            "/nonexistent/v.toml",
        ),
        // a worker count no machine has (a pool of 100 000 took minutes to fail and
        // ignored SIGTERM meanwhile): refused before any thread starts
        (
            &["stability", "--threads", "100000"],
            "threads 100000 must be",
        ),
        (&["trim", "--threads", "5000"], "threads 5000 must be"),
        // the SQP's settings are checked before any solve starts
        (
            &[
                "transition",
                "--nodes",
                "4",
                "--qp-refinement-below-kkt",
                "nan",
            ],
            "qp_refinement_below_kkt = NaN",
        ),
        (
            &[
                "transition",
                "--nodes",
                "4",
                "--qp-active-set-below-kkt",
                "-1",
            ],
            "qp_active_set_below_kkt = -1",
        ),
        (
            &["fly", "--runs", "2", "--threads", "2000"],
            "threads 2000 must be",
        ),
        (&["simulate", "--duration", "-1"], "duration"),
        (&["simulate", "--state", "1,2,3"], "state"),
        (&["frobnicate"], "frobnicate"),
    ];
    for (args, needle) in cases {
        let out = bin().args(*args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        let lines: Vec<_> = err.lines().filter(|l| !l.trim().is_empty()).collect();
        assert_eq!(
            lines.len(),
            1,
            "{args:?} printed {} lines: {err}",
            lines.len()
        );
        assert!(err.contains(needle), "{args:?}: '{needle}' not in {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn solver_failure_exits_1() {
    // a 80-deg dive at 20 m/s needs more negative thrust than the propellers can give
    let out = bin()
        .args(["trim", "--v", "20", "--gamma", "-80"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("no trim"));
}

#[test]
fn trim_grid_outputs_are_well_formed() {
    let (csv, json, svg) = (tmp("g.csv"), tmp("g.json"), tmp("g.svg"));
    let out = bin()
        .args([
            "trim",
            "--hld",
            "slats",
            "--v-step",
            "2",
            "--gamma-step",
            "10",
            "--csv",
        ])
        .arg(&csv)
        .arg("--json")
        .arg(&json)
        .arg("--plot")
        .arg(&svg)
        .output()
        .unwrap();
    assert_success(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("limiting"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(header.contains(&"throttle_v") && header.contains(&"margin_immersed_wing_stall_deg"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 11 * 19);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["envelope"].as_array().unwrap().len(), 11);
    assert!(doc["constraint_lines_v_m_s_gamma_deg"]["immersed_wing_stall"].is_array());
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
}

#[test]
fn single_point_prints_everything() {
    // level flight inside the clean stall band (5.5..7.25 m/s): converged, infeasible
    let out = bin()
        .args(["trim", "--v", "6", "--gamma", "0"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    for k in [
        "status: converged",
        "throttle",
        "immersed",
        "immersed_wing_stall",
        "feasible: no",
    ] {
        assert!(s.contains(k), "'{k}' missing: {s}");
    }
}

#[test]
fn simulate_writes_csv_and_mcap_that_reads_back() {
    let (csv, mc) = (tmp("s.csv"), tmp("s.mcap"));
    let out = bin()
        .args([
            "simulate",
            "--trim-v",
            "10",
            "--duration",
            "1",
            "--step",
            "0.001",
            "--log-every",
            "10",
            "--csv",
        ])
        .arg(&csv)
        .arg("--mcap")
        .arg(&mc)
        .output()
        .unwrap();
    assert_success(&out);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 101);
    let bytes = std::fs::read(&mc).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("summary written");
    let topics: Vec<String> = summary.channels.values().map(|c| c.topic.clone()).collect();
    for t in ["/state", "/controls", "/forces", "/diagnostics", "/pose"] {
        assert!(topics.iter().any(|x| x == t), "{t} missing from {topics:?}");
    }
    let pose = summary
        .channels
        .values()
        .find(|c| c.topic == "/pose")
        .unwrap();
    assert_eq!(
        pose.schema.as_ref().unwrap().name,
        "foxglove.FrameTransform"
    );
    assert_eq!(pose.message_encoding, "json");
    let mut n = 0;
    let mut last_x = 0.0;
    let mut last_t = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == "/state" {
            let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            last_x = v["x_m"].as_f64().unwrap();
            last_t = m.log_time;
            n += 1;
        }
    }
    assert_eq!(n, 101);
    assert_eq!(last_t, 1_000_000_000);
    // level flight at 10 m/s: 10 m in 1 s
    assert!((last_x - 10.0).abs() < 1e-3, "x after 1 s: {last_x}");
    assert_eq!(summary.stats.unwrap().message_count, 5 * 101);
}

#[test]
fn transition_writes_csv_mcap_and_svg() {
    let (csv, mc, svg) = (tmp("t.csv"), tmp("t.mcap"), tmp("t.svg"));
    let out = bin()
        .args([
            "transition",
            "--direction",
            "outbound",
            "--nodes",
            "20",
            "--csv",
        ])
        .arg(&csv)
        .arg("--mcap")
        .arg(&mc)
        .arg("--plot")
        .arg(&svg)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_success(&out);
    for k in ["status: optimal", "t_f", "replay", "worst margins"] {
        assert!(stdout.contains(k), "'{k}' missing: {stdout}");
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"margin_wing_stall_deg") && header.contains(&"throttle_rate_v_s"));
    assert_eq!(text.lines().count(), 1 + 21);
    let bytes = std::fs::read(&mc).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("summary");
    assert_eq!(summary.stats.unwrap().message_count, 5 * 21);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    let bad = bin()
        .args(["transition", "--weights", "1,2"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let bad = bin()
        .args(["transition", "--hessian", "flipped"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("unknown Hessian convexification 'flipped'") && err.contains("adaptive"),
        "{err}"
    );
    let bad = bin()
        .args(["transition", "--speed", "50"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn failed_simulation_still_finalises_the_mcap_and_writes_no_csv() {
    let (csv, mc) = (tmp("fail.csv"), tmp("fail.mcap"));
    let _ = std::fs::remove_file(&csv);
    // an absurd shaft speed makes the model produce non-finite numbers
    let out = bin()
        .args([
            "simulate",
            "--state",
            "0,0,80,0,0,0,1e308",
            "--controls",
            "0,6",
            "--duration",
            "1",
            "--csv",
        ])
        .arg(&csv)
        .arg("--mcap")
        .arg(&mc)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("non-finite"), "{err}");
    assert!(!csv.exists(), "a failed run must not leave a CSV");
    let bytes = std::fs::read(&mc).unwrap();
    assert!(
        mcap::Summary::read(&bytes).unwrap().is_some(),
        "MCAP not finalised"
    );
}

#[test]
fn reproduce_coarse_writes_every_file_well_formed() {
    let dir = tmp("repro");
    let out = bin()
        .args(["reproduce", "--coarse", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    // eight findings rows, each with a measured figure and a verdict
    let rows: Vec<&str> = report
        .lines()
        .filter(|l| l.starts_with("| ") && l.chars().nth(2).is_some_and(|c| c.is_ascii_digit()))
        .collect();
    assert_eq!(rows.len(), 8, "{report}");
    for r in &rows {
        let cells: Vec<&str> = r.split('|').map(str::trim).collect();
        assert!(
            cells.len() >= 5 && cells[2..5].iter().all(|c| !c.is_empty()),
            "empty cell in {r}"
        );
        assert!(
            [
                "reproduced",
                "partly reproduced",
                "not reproduced",
                "failed"
            ]
            .contains(&cells[4]),
            "{r}"
        );
    }
    let mut svgs = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        let ext = p
            .extension()
            .map(|e| e.to_string_lossy().to_string())
            .unwrap_or_default();
        match ext.as_str() {
            "svg" => {
                let s = std::fs::read_to_string(&p).unwrap();
                assert!(
                    s.starts_with("<svg") && s.trim_end().ends_with("</svg>"),
                    "{name}"
                );
                assert_eq!(
                    s.matches('<').count(),
                    s.matches('>').count(),
                    "{name}: unbalanced tags"
                );
                assert!(
                    report.contains(&format!("({name})")),
                    "{name} not in the report"
                );
                svgs += 1;
            }
            "csv" => {
                let s = std::fs::read_to_string(&p).unwrap();
                let n = s.lines().next().unwrap().split(',').count();
                assert!(
                    s.lines().count() > 2 && s.lines().all(|l| l.split(',').count() == n),
                    "{name}: ragged CSV"
                );
            }
            "mcap" => {
                let b = std::fs::read(&p).unwrap();
                let summary = mcap::Summary::read(&b).unwrap().expect("summary");
                assert!(summary.stats.unwrap().message_count > 0, "{name}");
            }
            "json" => {
                let _: serde_json::Value =
                    serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
            }
            "md" => {}
            other => panic!("unexpected file {name} ({other})"),
        }
    }
    // 4 trim figures, 4 stability maps, the wind limits, 5 transition figures (the
    // flapped flat inbound has none: its start violates the tail limit of Table 2), the
    // comparison, 4 maps (propeller, motor, wing curves, tail immersion)
    assert_eq!(svgs, 19);
}

#[test]
fn reproduce_compare_models_judges_every_finding_with_both_sets() {
    let dir = tmp("repro_models");
    let out = bin()
        .args([
            "reproduce",
            "--coarse",
            "--nodes",
            "24",
            "--models",
            "paper",
        ])
        .args(["--compare-models", "validated", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(
        report.contains("| # | paper | measured, paper models | verdict, paper models | measured, validated models | verdict, validated models |"),
        "{report}"
    );
    assert!(report.contains("--models paper --compare-models validated"));
    assert!(
        report.contains("| findings with the validated model set | ok |"),
        "{report}"
    );
    let verdicts = [
        "reproduced",
        "partly reproduced",
        "not reproduced",
        "failed",
    ];
    let rows: Vec<Vec<&str>> = report
        .lines()
        .filter(|l| l.starts_with("| ") && l.chars().nth(2).is_some_and(|c| c.is_ascii_digit()))
        .map(|l| l.split('|').map(str::trim).collect())
        .collect();
    assert_eq!(rows.len(), 8, "{report}");
    for (k, c) in rows.iter().enumerate() {
        assert!(
            c.len() >= 8 && c[2..7].iter().all(|x| !x.is_empty()),
            "{c:?}"
        );
        assert!(
            verdicts.contains(&c[4]) && verdicts.contains(&c[6]),
            "{c:?}"
        );
        // the trim findings are judged with both sets; a transition finding left
        // unjudged says why
        if k < 5 {
            assert!(c[4] != "failed" && c[6] != "failed", "{c:?}");
        }
        if c[6] == "failed" {
            assert!(c[5].starts_with("not judged: "), "{c:?}");
        }
    }
    // the summary on stdout has both columns
    assert!(
        stdout.contains("paper") && stdout.contains("validated"),
        "{stdout}"
    );
    let first = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("1. "))
        .unwrap();
    assert_eq!(first.matches("reproduced").count(), 2, "{first}");
}

#[test]
fn killed_run_leaves_no_partial_output() {
    // a large grid written to CSV, killed while solving: no file appears, and an existing
    // good file survives a killed rewrite
    let csv = tmp("killed.csv");
    let _ = std::fs::remove_file(&csv);
    let run_and_kill = || {
        let mut child = bin()
            .args(FINE_GRID_ONE_THREAD_CSV)
            .arg(&csv)
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1500));
        child.kill().unwrap();
        let _ = child.wait();
    };
    run_and_kill();
    assert!(!csv.exists(), "a killed run left {}", csv.display());
    std::fs::write(&csv, "good\n").unwrap();
    run_and_kill();
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "good\n");
}

fn leftovers(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.contains(".tmp-"))
        .collect()
}

/// Runs a prepared `tailsit` command, sends it SIGINT (what Ctrl-C sends, with the
/// system's `kill`) after `after_ms`, and returns its exit code and stderr.
fn run_interrupted(cmd: &mut Command, after_ms: u64) -> (Option<i32>, String) {
    let child = cmd
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(after_ms));
    let ok = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    (out.status.code(), err)
}

#[test]
fn ctrl_c_stops_a_grid_cleanly() {
    // SIGINT while a fine grid streams to CSV: exit 130 with one line, no CSV and no
    // temporary file left, and an existing good file untouched
    let dir = tmp("sigint");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("fine.csv");
    std::fs::write(&csv, "good\n").unwrap();
    let (code, err) = run_interrupted(bin().args(FINE_GRID_ONE_THREAD_CSV).arg(&csv), 1500);
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "good\n");
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
}

#[test]
fn ctrl_c_stops_a_transition_cleanly() {
    let dir = tmp("sigint_tr");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("inbound.csv");
    let _ = std::fs::remove_file(&csv);
    let (code, err) = run_interrupted(
        bin()
            .args([
                "transition",
                "--direction",
                "inbound",
                "--hld",
                "slats",
                "--nodes",
                "160",
                "--csv",
            ])
            .arg(&csv),
        2500,
    );
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("interrupted after"), "{err}");
    assert!(!csv.exists());
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
}

#[test]
fn fine_grid_streams_with_bounded_memory() {
    // 0.05 m/s x 0.2 deg: 401 x 901 = 361 301 points (~200 MB of CSV); the rows stream
    // to the file, so the peak resident memory stays near the default grid's
    let csv = tmp("fine.csv");
    let out = bin()
        .args(["trim", "--v-step", "0.05", "--gamma-step", "0.2", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    let so = String::from_utf8_lossy(&out.stdout);
    assert_success(&out);
    let peak_mib: f64 = so
        .lines()
        .find_map(|l| l.strip_prefix("peak memory (resident): "))
        .and_then(|l| l.trim_end_matches(" MiB").parse().ok())
        .expect("peak memory line");
    let f = std::io::BufReader::new(std::fs::File::open(&csv).unwrap());
    let lines = std::io::BufRead::lines(f).count();
    assert_eq!(lines, 401 * 901 + 1);
    let bytes = std::fs::metadata(&csv).unwrap().len() as f64;
    println!(
        "fine grid: {lines} lines, {:.0} MB CSV, peak RSS {peak_mib:.1} MiB",
        bytes / 1e6
    );
    // the whole grid held in memory would take > 361 301 x 400 B = 145 MB
    assert!(peak_mib < 64.0, "peak RSS {peak_mib} MiB");
    std::fs::remove_file(&csv).unwrap();
}

#[test]
fn a_closed_stdout_pipe_stops_quietly_without_a_panic() {
    // `tailsit trim | head -1` where head has already gone: no panic message, status 141
    let mut child = bin()
        .args(["trim", "--v-step", "1", "--gamma-step", "5"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader closes before anything is printed
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(141), "{err}");
}

#[test]
fn ctrl_c_stops_a_simulation_with_a_finalised_mcap_and_no_csv() {
    let dir = tmp("sigint_sim");
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, mc) = (dir.join("long.csv"), dir.join("long.mcap"));
    let _ = std::fs::remove_file(&csv);
    let (code, err) = run_interrupted(
        bin()
            .args([
                "simulate",
                "--trim-v",
                "12",
                "--duration",
                "5000",
                "--log-every",
                "100",
                "--csv",
            ])
            .arg(&csv)
            .arg("--mcap")
            .arg(&mc),
        1500,
    );
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("interrupted at t ="), "{err}");
    assert!(!csv.exists());
    let bytes = std::fs::read(&mc).unwrap();
    assert!(
        mcap::Summary::read(&bytes).unwrap().is_some(),
        "MCAP not finalised"
    );
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
}

#[test]
fn ctrl_c_stops_reproduce_without_a_report() {
    let dir = tmp("sigint_repro");
    let _ = std::fs::remove_dir_all(&dir);
    let (code, err) = run_interrupted(bin().args(["reproduce", "--out"]).arg(&dir), 3000);
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(!dir.join("report.md").exists());
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
}

#[test]
fn vehicle_new_writes_an_editable_copy_that_trims_like_the_built_in_one() {
    let dir = tmp("new_vehicle");
    let _ = std::fs::remove_dir_all(&dir);
    let out = bin().args(["vehicle", "new"]).arg(&dir).output().unwrap();
    assert_success(&out);
    let file = dir.join("vehicle.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("airfoil = \"airfoils/naca4412_re200k.csv\""));
    assert!(
        text.contains("# paper, Section III.H"),
        "the reasons are kept"
    );
    // a second time refuses and names the file
    let again = bin().args(["vehicle", "new"]).arg(&dir).output().unwrap();
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("vehicle.toml"));
    let point = |extra: &[&std::ffi::OsStr]| {
        let o = bin()
            .args(["trim", "--v", "8", "--gamma", "0"])
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .skip(1) // names the vehicle
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(point(&[]), point(&["--vehicle".as_ref(), file.as_os_str()]));
    // show prints every field with resolved paths, and the shown file loads again
    let shown = bin()
        .args(["vehicle", "show", "--vehicle"])
        .arg(&file)
        .output()
        .unwrap();
    let shown = String::from_utf8_lossy(&shown.stdout).to_string();
    for field in [
        "mass_kg",
        "pitch_inertia_kg_m2",
        "elevator_limits_deg",
        "kv_rpm_per_v",
        "samples",
    ] {
        assert!(shown.contains(field), "{field} not shown");
    }
    let airfoil = dir.join("airfoils/naca4412_re200k.csv");
    assert!(shown.contains(&airfoil.display().to_string()), "{shown}");
    let copy = tmp("shown.toml");
    std::fs::write(&copy, &shown).unwrap();
    assert_eq!(point(&[]), point(&["--vehicle".as_ref(), copy.as_os_str()]));
}

#[test]
fn no_library_source_compiles_a_checkout_path_in() {
    // the defect this pins: the reference vehicle was found through a path built from
    // CARGO_MANIFEST_DIR, so an installed binary failed once the checkout moved
    let crates = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut offenders = Vec::new();
    let mut stack = vec![crates];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            if p.is_dir() && !["tests", "benches", "examples", "target"].contains(&name.as_str()) {
                stack.push(p);
            } else if name.ends_with(".rs") {
                let text = std::fs::read_to_string(&p).unwrap();
                if text.contains("env!(\"CARGO_MANIFEST_DIR\")") {
                    offenders.push(p);
                }
            }
        }
    }
    assert!(
        offenders.is_empty(),
        "checkout paths compiled in: {offenders:?}"
    );
    // and the reference vehicle loads from an empty working folder, from the bundle
    let out = bin().args(["vehicle", "show"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("<built-in>/airfoils/naca4412_re200k.csv"),
        "{text}"
    );
    // the gear drag built up from the file's components, as a number
    assert!(
        text.contains("# gear and other components: C_D 0.0143 on the wing area (built up"),
        "{text}"
    );
}

#[test]
fn linearize_prints_the_model_and_writes_json() {
    let json = tmp("lin.json");
    let out = bin()
        .args(["linearize", "--v", "16", "--gamma", "0", "--json"])
        .arg(&json)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_success(&out);
    for needle in [
        "A:",
        "B:",
        "short_period",
        "phugoid",
        "motor_lag",
        "controllable",
        "K:",
    ] {
        assert!(stdout.contains(needle), "'{needle}' not in {stdout}");
    }
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["a"].as_array().unwrap().len(), 6);
    assert_eq!(doc["b"][0].as_array().unwrap().len(), 2);
    assert_eq!(doc["states"][4], "h_m");
    assert!(doc["modes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|m| m["kind"] == "short_period"));
    assert_eq!(doc["controllability"]["rank"], 6);
    assert_eq!(doc["lqr"]["k"].as_array().unwrap().len(), 2);
    // reduced model: five states
    let out = bin()
        .args(["linearize", "--v", "0", "--reduced"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(
        stdout.contains("motor residualised") && stdout.contains("hover_pitch_divergence"),
        "{stdout}"
    );
    // bad input: exit 2, one line; no trim: exit 1
    let out = bin().args(["linearize", "--v", "-2"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = bin()
        .args(["linearize", "--v", "20", "--gamma", "-80"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no trim"));
}

#[test]
fn stability_and_design_write_their_files() {
    let (csv, svg, locus, json) = (tmp("st.csv"), tmp("st.svg"), tmp("loc.svg"), tmp("d.json"));
    let out = bin()
        .args(["stability", "--v-step", "2", "--gamma-step", "15", "--csv"])
        .arg(&csv)
        .arg("--plot")
        .arg(&svg)
        .arg("--locus-plot")
        .arg(&locus)
        .output()
        .unwrap();
    assert_success(&out);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[3], "max_real_1_s");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 11 * 13);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    // hover rows: unstable wherever feasible
    assert!(rows
        .iter()
        .filter(|r| r[0] == "0" && r[2] == "true")
        .all(|r| r[3].parse::<f64>().unwrap() > 0.0));
    for p in [&svg, &locus] {
        let s = std::fs::read_to_string(p).unwrap();
        assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
    }
    let out = bin()
        .args(["design", "--hld", "slats", "--json"])
        .arg(&json)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_success(&out);
    for needle in [
        "wing loading",
        "static margin",
        "thrust/weight",
        "glide",
        "hover modes",
    ] {
        assert!(stdout.contains(needle), "'{needle}' not in {stdout}");
    }
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["hld"], "slats");
    assert!(doc["static_margin"].as_array().unwrap().len() >= 3);
}

#[test]
fn fly_writes_csv_mcap_and_svg_and_runs_a_monte_carlo() {
    let (csv, mcap_path, svg, json) = (
        tmp("fly.csv"),
        tmp("fly.mcap"),
        tmp("fly.svg"),
        tmp("mc.json"),
    );
    let out = bin()
        .args(["fly", "--direction", "outbound", "--wind", "2", "--csv"])
        .arg(&csv)
        .arg("--mcap")
        .arg(&mcap_path)
        .arg("--plot")
        .arg(&svg)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_success(&out);
    assert!(stdout.contains("success"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"airspeed_ref_m_s") && header.contains(&"wind_x_m_s"));
    assert!(text
        .lines()
        .skip(1)
        .all(|l| l.split(',').count() == header.len()));
    // the MCAP carries the setpoint and the wind
    let bytes = std::fs::read(&mcap_path).unwrap();
    let topics: std::collections::BTreeSet<String> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap().channel.topic.clone())
        .collect();
    for t in ["/state", "/setpoint", "/wind", "/pose"] {
        assert!(topics.contains(t), "{t} missing: {topics:?}");
    }
    assert!(std::fs::read_to_string(&svg)
        .unwrap()
        .trim_end()
        .ends_with("</svg>"));
    let out = bin()
        .args([
            "fly",
            "--runs",
            "4",
            "--turbulence",
            "light",
            "--duration",
            "3",
            "--json",
        ])
        .arg(&json)
        .output()
        .unwrap();
    assert_success(&out);
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["summary"]["per_run"].as_array().unwrap().len(), 4);
    // bad input: one line, exit 2
    let out = bin()
        .args(["fly", "--turbulence", "hurricane"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = bin().args(["fly", "--speed", "50"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    // trim --wind reports hover and descent in the wind
    let out = bin()
        .args(["trim", "--wind", "6", "--v", "6"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("hover over a point") && stdout.contains("vertical descent at 2 m/s"),
        "{stdout}"
    );
}

#[test]
fn study_runs_resumes_and_names_the_line_of_a_bad_file() {
    let dir = tmp("study");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.toml");
    std::fs::write(
        &file,
        "name = \"cli\"\nsamples = 3\nconfigurations = [\"none\"]\nanalyses = [\"design\"]\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.22, 0.28]\n",
    )
    .unwrap();
    let out = dir.join("r.csv");
    let run = || {
        bin()
            .arg("study")
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap()
    };
    let first = run();
    let stdout = String::from_utf8_lossy(&first.stdout);
    assert!(
        first.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&first.stderr)
    );
    assert!(stdout.contains("3 computed"), "{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), 4);
    let second = run();
    assert!(String::from_utf8_lossy(&second.stdout).contains("0 computed, 3 from the journal"));
    std::fs::write(
        &file,
        "name = \"bad\"\n[[parameter]]\nname = \"wing.cord_m\"\nrange = [0.2, 0.3]\n",
    )
    .unwrap();
    let bad = run();
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(2), "{err}");
    assert!(
        err.contains("line 3") && err.contains("wing.cord_m"),
        "{err}"
    );
}

#[test]
fn a_killed_study_resumes_without_recomputing_finished_variants() {
    let dir = tmp("study_kill");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.toml");
    std::fs::write(
        &file,
        "name = \"kill\"\nsamples = 24\nconfigurations = [\"none\", \"slats\"]\nanalyses = [\"design\", \"envelope\"]\n[[parameter]]\nname = \"wing.chord_m\"\nrange = [0.22, 0.28]\n",
    )
    .unwrap();
    let out = dir.join("r.parquet");
    let journal = dir.join("r.parquet.journal.jsonl");
    let mut child = bin()
        .arg("study")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .arg("--threads")
        .arg("1")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // wait for some rows, then SIGKILL
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(&journal).map_or(0, |s| s.lines().count()) < 3 {
        assert!(t0.elapsed().as_secs() < 60, "no rows written");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!out.exists(), "a killed study wrote its result file");
    let kept = std::fs::read_to_string(&journal).unwrap().lines().count();
    assert!(kept < 24, "the study finished before the kill");
    let again = bin()
        .arg("study")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&again.stdout);
    assert!(again.status.success(), "{stdout}");
    let reused: usize = stdout
        .split(" from the journal")
        .next()
        .and_then(|s| s.rsplit(", ").next())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(
        reused >= kept.saturating_sub(1) && reused > 0,
        "{stdout} (journal had {kept})"
    );
    assert!(out.exists());
}

#[test]
fn ctrl_c_stops_a_transitions_study_within_a_variant() {
    // one variant of the paper's transitions at 80 nodes (about a minute): SIGINT after
    // 3 s stops its SQP (exit 130), journals no half-analysed variant, writes no result
    let dir = tmp("sigint_study");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("t.toml");
    std::fs::write(
        &file,
        "name = \"t\"\nsampling = \"list\"\nanalyses = [\"transitions\"]\n[[parameter]]\nname = \"cg_forward_m\"\nvalues = [0.0]\n",
    )
    .unwrap();
    let out = dir.join("r.csv");
    let journal = dir.join("r.csv.journal.jsonl");
    let _ = std::fs::remove_file(&journal);
    let t0 = std::time::Instant::now();
    let (code, err) = run_interrupted(bin().arg("study").arg(&file).arg("--out").arg(&out), 3000);
    let waited = t0.elapsed().as_secs_f64();
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(waited < 20.0, "took {waited:.1} s to stop");
    assert!(!out.exists());
    assert_eq!(
        std::fs::read_to_string(&journal).map_or(0, |s| s.lines().count()),
        0
    );
}

#[test]
fn transition_takes_the_hessian_convexification_and_names_it() {
    let out = bin()
        .args(["transition", "--nodes", "20", "--hessian", "adaptive"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_success(&out);
    assert!(stdout.contains("status: optimal"), "{stdout}");
    // every start is listed with the convexification it was solved with
    assert!(stdout.contains("adaptive mirror"), "{stdout}");
}

/// `tailsit transition` on 24 intervals with `case` and then `extra` arguments: its
/// standard output.
fn transition_24(case: &[&str], extra: &[&str]) -> String {
    let mut args = vec!["transition", "--nodes", "24"];
    args.extend_from_slice(case);
    args.extend_from_slice(extra);
    let out = bin().args(&args).output().unwrap();
    assert_success(&out);
    String::from_utf8_lossy(&out.stdout).to_string()
}

/// The first line of `out` that contains `pat` (empty if none).
fn line_with(out: &str, pat: &str) -> String {
    out.lines()
        .find(|l| l.contains(pat))
        .map(str::to_string)
        .unwrap_or_default()
}

#[test]
fn transition_takes_the_restoration_phase() {
    // the slats flat inbound on 24 intervals: the 7 s start (factor 1.4 of the default
    // 5 s guess) ends in a line-search failure without the phase, optimal with it
    let case = [
        "--direction",
        "inbound",
        "--weights",
        "flat",
        "--hld",
        "slats",
    ];
    let without = transition_24(&case, &[]);
    let with = transition_24(&case, &["--restoration", "50"]);
    assert!(
        line_with(&without, "t_f 7 s").contains("line_search_failure"),
        "{without}"
    );
    assert!(line_with(&with, "t_f 7 s").contains("optimal"), "{with}");
}

#[test]
fn transition_takes_the_stall_limit() {
    // the validated fastest inbound on 24 intervals: the 10 s start (factor 2 of the
    // default 5 s guess) takes elastic steps that do not reduce the violation; the
    // default stall limit ends it as stalled, `--stall 0` lets it run to the iteration
    // limit; the reported optimum (another start's) is the same
    let case = [
        "--direction",
        "inbound",
        "--weights",
        "fastest",
        "--models",
        "validated",
    ];
    let default = transition_24(&case, &[]);
    let never = transition_24(&case, &["--stall", "0"]);
    assert!(
        line_with(&default, "t_f 10 s").contains("stalled"),
        "{default}"
    );
    assert!(
        line_with(&never, "t_f 10 s").contains("iteration_limit"),
        "{never}"
    );
    let objective = line_with(&default, ", objective ");
    assert!(objective.starts_with("t_f "), "{default}");
    assert_eq!(objective, line_with(&never, ", objective "));
}

#[test]
fn transition_takes_the_active_set_prediction() {
    // the clean fastest outbound on 24 intervals: by default each start is solved twice,
    // the copy with the QPs on predicted active sets (`solve::COARSE_ACTIVE_SET_TRIES`;
    // none while it is 0); with `--active-set 6` every start's QPs are, and most QPs
    // are solved on the previous QP's active set; every start reaches the same optimum
    let plain = transition_24(&[], &[]);
    let predicted = transition_24(&[], &["--active-set", "6"]);
    let counts = |out: &str| -> (usize, usize) {
        let l = line_with(out, "QPs: ");
        let nums: Vec<usize> = l
            .split(|c: char| !c.is_ascii_digit())
            .filter(|t| !t.is_empty())
            .map(|t| t.parse().unwrap())
            .collect();
        assert_eq!(nums.len(), 2, "{out}");
        (nums[0], nums[1])
    };
    // the starts' lines (their re-timed solves, `solve::RETIME_ROUNDS`, follow them)
    let starts = |out: &str| -> Vec<String> {
        out.lines()
            .filter(|l| l.trim_start().starts_with("trim family, t_f") && !l.contains("re-timed"))
            .map(str::to_string)
            .collect()
    };
    let copies = tailsit_transition::solve::COARSE_ACTIVE_SET_TRIES != 0;
    let (ps, qs) = (starts(&plain), starts(&predicted));
    let with_copies = ps.iter().filter(|l| l.contains("active-set QPs")).count();
    assert_eq!(ps.len(), if copies { 10 } else { 5 }, "{plain}");
    assert_eq!(with_copies, if copies { 5 } else { 0 }, "{plain}");
    assert_eq!(qs.len(), 5, "{predicted}");
    assert!(
        qs.iter().all(|l| l.contains("active-set QPs")),
        "{predicted}"
    );
    let (n0, k0) = counts(&plain);
    let (n6, k6) = counts(&predicted);
    assert!(n0 > 50 && k0 < n0 && (k0 > 0) == copies, "{plain}");
    assert!(k6 > n6 / 2 && k6 <= n6, "{predicted}");
    let objective = line_with(&plain, ", objective ");
    assert!(objective.contains("objective 1.84"), "{plain}");
    assert_eq!(objective, line_with(&predicted, ", objective "));
}

#[test]
fn transition_takes_the_retime_rounds() {
    // the clean fastest inbound on 24 intervals: the default re-times the best start
    // (`solve::RETIME_ROUNDS`) and reports a lower optimum (session 32: 2.32978 against
    // the starts' 2.34353); `--retime-rounds 0` solves the starts alone
    let case = ["--direction", "inbound"];
    let searched = transition_24(&case, &[]);
    let plain = transition_24(&case, &["--retime-rounds", "0"]);
    assert!(!plain.contains("re-timed"), "{plain}");
    assert!(searched.contains("re-timed: "), "{searched}");
    let objective = |out: &str| -> f64 {
        let l = line_with(out, ", objective ");
        let t = l.split(", objective ").nth(1).unwrap_or_default();
        t.split(',')
            .next()
            .unwrap_or_default()
            .trim()
            .parse()
            .unwrap()
    };
    assert!(
        objective(&searched) < objective(&plain),
        "{searched}\n{plain}"
    );
}

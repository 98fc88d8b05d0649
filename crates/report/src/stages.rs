//! The stages of a run and the maps of the model.
use crate::findings::evaluate;
use crate::report::markdown;
use crate::ModelSet;
use crate::{err, Files, Report, ReportError, ReproduceSettings, Stage};
use plotters::prelude::SeriesLabelPosition;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_io::atomic::write_atomic;
use tailsit_io::mcap_log::McapLog;
use tailsit_io::output;
use tailsit_io::plot::line_chart;
use tailsit_transition::problem::TransitionError;
use tailsit_transition::{
    solve_transition_with_cancel, Direction, SqpSettings, TransitionResult, TransitionSettings,
    Weights,
};
use tailsit_trim::grid::{GridSettings, TrimGrid};

/// Why a transition of the report has no optimum.
enum SolveFailure {
    /// No feasible transition exists there (a boundary trim violates Table 2): a
    /// measured result for the findings, not a failed stage.
    NoTransition(String),
    /// The solve failed.
    Failed(String),
}

impl From<SolveFailure> for String {
    fn from(f: SolveFailure) -> String {
        match f {
            SolveFailure::NoTransition(e) | SolveFailure::Failed(e) => e,
        }
    }
}

/// Runs every stage on the vehicle file `vehicle` (None: the reference vehicle), writing
/// into `out`; `progress` gets one line per stage.
pub fn run(
    vehicle: Option<&Path>,
    out: &Path,
    s: &ReproduceSettings,
    progress: &mut dyn FnMut(&str),
) -> Result<Report, ReportError> {
    run_with_cancel(vehicle, out, s, progress, None)
}

/// [`run`] that stops at the next grid row or SQP iteration once `cancel` is set
/// (Ctrl-C): the stages already finished keep their files, the report is not written
/// and the error says where it stopped.
pub fn run_with_cancel(
    vehicle: Option<&Path>,
    out: &Path,
    s: &ReproduceSettings,
    progress: &mut dyn FnMut(&str),
    cancel: Option<&AtomicBool>,
) -> Result<Report, ReportError> {
    s.validate().map_err(ReportError::Settings)?;
    let cancelled = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    std::fs::create_dir_all(out).map_err(|cause| ReportError::Write {
        path: out.to_path_buf(),
        cause,
    })?;
    let path = vehicle
        .map(Path::to_path_buf)
        .unwrap_or_else(tailsit_dynamics::model::reference_vehicle_path);
    let base = match s.models {
        Some(m) => Vehicle::from_file(&path)?.with_models(m)?,
        None => Vehicle::from_file(&path)?,
    };
    let nodes = if s.coarse { s.nodes.min(40) } else { s.nodes };
    let mut stages = Vec::new();
    let mut stage = |name: &'static str,
                     progress: &mut dyn FnMut(&str),
                     f: &mut dyn FnMut(&mut Files) -> Result<(), String>| {
        progress(&format!("reproduce: {name} ..."));
        let t0 = std::time::Instant::now();
        let mut files = Vec::new();
        let r = if cancelled() {
            Err("interrupted".to_string())
        } else {
            f(&mut files)
        };
        let secs = t0.elapsed().as_secs_f64();
        progress(&format!(
            "reproduce: {name} {} in {secs:.1} s",
            if r.is_ok() { "done" } else { "FAILED" }
        ));
        stages.push(Stage {
            name,
            error: r.err(),
            seconds: secs,
            files,
        });
    };

    // 1. trim envelopes
    let gs = if s.coarse {
        GridSettings {
            airspeed_step_m_s: 1.0,
            gamma_step_deg: 5.0,
            ..Default::default()
        }
    } else {
        GridSettings::default()
    };
    let mut grids: Vec<Option<TrimGrid>> = vec![None, None, None, None];
    stage("trim envelopes (Fig. 2, 3)", progress, &mut |files| {
        for (k, cfg) in HldConfig::ALL.iter().enumerate() {
            let v = base.clone().with_hld(*cfg);
            let ctl = tailsit_trim::RunControl {
                progress: &|_| {},
                cancel,
            };
            let g = TrimGrid::solve_with_control(&v, &gs, ctl).map_err(err)?;
            let stem = format!("trim_{}", cfg.name().replace('+', "_"));
            write_atomic(&out.join(format!("{stem}.csv")), |w| {
                output::write_trim_csv(w, &g)
            })
            .map_err(err)?;
            let doc = serde_json::json!({"hld": cfg.name(), "envelope": g.envelope()});
            write_atomic(&out.join(format!("{stem}.json")), |w| {
                serde_json::to_writer_pretty(&mut *w, &doc).map_err(std::io::Error::other)
            })
            .map_err(err)?;
            tailsit_io::plot::write_trim_envelope_svg(
                &out.join(format!("{stem}.svg")),
                &tailsit_trim::GridSummary::from_grid(&g),
                &format!("Trimmed pitch attitude and constraints ({cfg})"),
            )
            .map_err(err)?;
            files.extend([
                format!("{stem}.svg"),
                format!("{stem}.csv"),
                format!("{stem}.json"),
            ]);
            grids[k] = Some(g);
        }
        Ok(())
    });

    // 1b. stability maps over the envelopes and hover/descent in a steady wind
    stage("stability maps and wind limits", progress, &mut |files| {
        let mut rows = Vec::new();
        for (k, cfg) in HldConfig::ALL.iter().enumerate() {
            let v = base.clone().with_hld(*cfg);
            let stem = cfg.name().replace('+', "_");
            if let Some(g) = &grids[k] {
                let map = tailsit_linear::stability_map(&v, g);
                let svg = tailsit_io::plot::stability_map_svg(
                    &tailsit_trim::GridSummary::from_grid(g),
                    &map,
                    &format!("Least stable eigenvalue over the trim envelope ({cfg})"),
                )
                .map_err(err)?;
                tailsit_io::plot::write_svg(&out.join(format!("stability_{stem}.svg")), &svg)
                    .map_err(err)?;
                files.push(format!("stability_{stem}.svg"));
            }
            let lims = tailsit_trim::wind_limits(
                &v,
                &[0.0, 1.0, 2.0],
                20.0,
                0.5,
                &tailsit_trim::TrimSettings::default(),
            );
            rows.push((cfg.name().to_string(), lims));
        }
        let svg = tailsit_io::plot::wind_limits_svg(
            &rows,
            "Hover and vertical descent over a point in a steady headwind",
        )
        .map_err(err)?;
        tailsit_io::plot::write_svg(&out.join("wind_limits.svg"), &svg).map_err(err)?;
        let doc = serde_json::json!(rows
            .iter()
            .map(|(c, l)| serde_json::json!({"hld": c, "limits": l}))
            .collect::<Vec<_>>());
        write_atomic(&out.join("wind_limits.json"), |w| {
            serde_json::to_writer_pretty(&mut *w, &doc).map_err(std::io::Error::other)
        })
        .map_err(err)?;
        files.extend([
            "wind_limits.svg".to_string(),
            "wind_limits.json".to_string(),
        ]);
        Ok(())
    });

    // 2-4. transitions
    let solve =
        |cfg: HldConfig, dir: Direction, w: Weights| solve_case(&base, cfg, dir, w, nodes, cancel);
    let write_transition = |v: &Vehicle,
                            r: &TransitionResult,
                            stem: &str,
                            title: &str,
                            files: &mut Files|
     -> Result<(), String> {
        write_atomic(&out.join(format!("{stem}.csv")), |w| {
            output::write_transition_csv(w, v, r)
        })
        .map_err(err)?;
        let mut m = McapLog::create(&out.join(format!("{stem}.mcap"))).map_err(err)?;
        for n in &r.nodes {
            m.log(&output::node_sample(v, n)).map_err(err)?;
        }
        m.finish().map_err(err)?;
        let svg = tailsit_io::plot::transition_svg(r, title).map_err(err)?;
        write_atomic(&out.join(format!("{stem}.svg")), |w| {
            std::io::Write::write_all(w, svg.as_bytes())
        })
        .map_err(err)?;
        files.extend([
            format!("{stem}.svg"),
            format!("{stem}.csv"),
            format!("{stem}.mcap"),
        ]);
        Ok(())
    };
    let mut outbound = None;
    stage(
        "fastest outbound transition, clean (Fig. 4)",
        progress,
        &mut |files| {
            let (v, r) = solve(HldConfig::None, Direction::Outbound, Weights::FASTEST)?;
            write_transition(
                &v,
                &r,
                "outbound_fastest_none",
                "Fastest outbound transition without HLDs",
                files,
            )?;
            outbound = Some(r);
            Ok(())
        },
    );
    let mut inbound = None;
    stage(
        "fastest inbound transition, clean (Fig. 5)",
        progress,
        &mut |files| {
            let (v, r) = solve(HldConfig::None, Direction::Inbound, Weights::FASTEST)?;
            write_transition(
                &v,
                &r,
                "inbound_fastest_none",
                "Fastest inbound transition without HLDs",
                files,
            )?;
            inbound = Some(r);
            Ok(())
        },
    );
    // per configuration: None while its solve failed, Err where no feasible transition
    // exists (a measured result), Ok with the optimum
    let mut flat: Vec<Option<Result<TransitionResult, String>>> = vec![None, None, None, None];
    stage(
        "flat inbound transitions, four configurations (Fig. 6)",
        progress,
        &mut |files| {
            let results = solve_flat_four(&base, nodes, cancel);
            let mut first_err = None;
            for (k, (cfg, r)) in HldConfig::ALL.iter().zip(results).enumerate() {
                match r {
                    Ok((v, r)) => {
                        write_transition(
                            &v,
                            &r,
                            &format!("inbound_flat_{}", cfg.name().replace('+', "_")),
                            &format!("Flat inbound transition ({cfg})"),
                            files,
                        )?;
                        flat[k] = Some(Ok(r));
                    }
                    Err(SolveFailure::NoTransition(e)) => flat[k] = Some(Err(e)),
                    Err(SolveFailure::Failed(e)) => {
                        first_err.get_or_insert(e);
                    }
                }
            }
            let series: Vec<(String, Vec<(f64, f64)>)> = HldConfig::ALL
                .iter()
                .zip(&flat)
                .filter_map(|(cfg, r)| {
                    let r = r.as_ref()?.as_ref().ok()?;
                    let xh = r.nodes.iter().map(|n| (n.state.x_m(), n.state.h_m()));
                    Some((cfg.name().to_string(), xh.collect()))
                })
                .collect();
            if !series.is_empty() {
                let svg = line_chart(
                    "Flat inbound transitions (w = 0.1, 1, 0.1, 1e-5)",
                    "X, m",
                    "H, m",
                    &series,
                    SeriesLabelPosition::UpperLeft,
                )?;
                write_atomic(&out.join("inbound_flat_comparison.svg"), |w| {
                    std::io::Write::write_all(w, svg.as_bytes())
                })
                .map_err(err)?;
                files.push("inbound_flat_comparison.svg".into());
            }
            first_err.map_or(Ok(()), Err)
        },
    );

    // 5. maps
    stage(
        "propeller, motor and airfoil maps",
        progress,
        &mut |files| {
            maps(&base, out, files)?;
            Ok(())
        },
    );

    // the findings with a second model set
    let mut compared = None;
    if let Some(set) = s.compare_models {
        let name = match set {
            ModelSet::Paper => "findings with the paper model set",
            ModelSet::Validated => "findings with the validated model set",
        };
        stage(name, progress, &mut |_| {
            let other = base.clone().with_models(set).map_err(err)?;
            compared = Some((set, findings_with(&other, &gs, nodes, cancel)?));
            Ok(())
        });
    }

    // findings
    let findings = evaluate(&grids, outbound.as_ref(), inbound.as_ref(), &flat);
    if cancelled() {
        let done: Vec<&str> = stages
            .iter()
            .filter(|s| s.error.is_none())
            .map(|s| s.name)
            .collect();
        return Err(ReportError::Interrupted {
            finished: done.iter().map(|s| s.to_string()).collect(),
            out: out.to_path_buf(),
        });
    }
    let report = Report {
        stages,
        findings,
        models: base.models(),
        compared,
    };
    let md = markdown(&report, &base, &path, s, nodes);
    let report_md = out.join("report.md");
    write_atomic(&report_md, |w| std::io::Write::write_all(w, md.as_bytes())).map_err(|cause| {
        ReportError::Write {
            path: report_md.clone(),
            cause,
        }
    })?;
    Ok(report)
}

/// One transition of the paper's cases on `base` with configuration `cfg`: a failed
/// solve is an error, a boundary trim outside Table 2 a measured "no transition".
fn solve_case(
    base: &Vehicle,
    cfg: HldConfig,
    dir: Direction,
    w: Weights,
    nodes: usize,
    cancel: Option<&AtomicBool>,
) -> Result<(Vehicle, TransitionResult), SolveFailure> {
    let v = base.clone().with_hld(cfg);
    let r = solve_transition_with_cancel(
        &v,
        TransitionSettings {
            direction: dir,
            weights: w,
            nodes,
            ..Default::default()
        },
        SqpSettings::default(),
        &mut |_| {},
        cancel,
    )
    .map_err(|e| match e {
        // a result, not a failure: no feasible transition starts or ends there
        e @ TransitionError::InfeasibleBoundary { .. } => SolveFailure::NoTransition(err(e)),
        e => SolveFailure::Failed(err(e)),
    })?;
    if !r.status.success() {
        return Err(SolveFailure::Failed(format!(
            "{dir:?} {cfg}: SQP {}",
            r.status.name()
        )));
    }
    Ok((v, r))
}

/// The flat inbound of each configuration (Fig. 6), in [`HldConfig::ALL`]'s order
/// ([`solve_cases`]).
fn solve_flat_four(
    base: &Vehicle,
    nodes: usize,
    cancel: Option<&AtomicBool>,
) -> Vec<Result<(Vehicle, TransitionResult), SolveFailure>> {
    let cases: Vec<_> = HldConfig::ALL
        .iter()
        .map(|&c| (c, Direction::Inbound, Weights::FLAT))
        .collect();
    solve_cases(base, &cases, nodes, cancel)
}

/// The transitions `cases` (configuration, direction, weights) on `base`, each on a
/// thread of its own, in the order given.
///
/// Rule for a thread per case (issue 15: `tailsit reproduce` in 15 s; session 30,
/// written before it was run). Seen: the flat inbounds' stage took 29.9 s of the paper
/// set's 40.7 s of stages, its four solves on two threads of two in [`HldConfig::ALL`]'s
/// order, so that the slats case (~17..20 s alone, the longest) and the flaps+slats case
/// (~6 s) ran one after the other on one thread while the other thread's clean case
/// (~3.5 s) and flapped case (no transition) ended early; the validated stage solved its
/// six transitions one after another (the fastest outbound, the fastest inbound, then
/// the flat four so). Every solve's result is independent of the threads it runs beside
/// (each start's SQP is deterministic; `tests/issue_determinism.rs`). The change: every
/// case on a thread of its own, the validated stage's six in one batch. Adopted if (a)
/// the report of `tailsit reproduce --compare-models validated` is the same but for its
/// stage times and every data file the same bytes, and (b) its wall time falls by at
/// least 10 %, by the medians of two alternated rounds (old, new, old, new; two cores).
///
/// Measured (one build, the old scheduling and the new alternated by an environment
/// switch since removed): **adopted**. (a) the report the same but for the stage times,
/// every CSV and SVG the same bytes, every MCAP file the same messages (topics, times
/// and payloads); the MCAP files' bytes differ after their one chunk, in the summary
/// section, between any two runs of either build (seen first here: the rule's "same
/// bytes" cannot hold for them, so they were judged by their messages). (b) wall 78.40
/// / 76.77 s before against 63.72 / 70.50 s (medians 77.59 / 67.11 s, 0.865 x): the flat
/// inbounds' stage 24.9 / 23.9 -> 21.4 / 21.6 s, the validated stage 42.8 / 44.3 ->
/// 34.0 / 39.6 s.
fn solve_cases(
    base: &Vehicle,
    cases: &[(HldConfig, Direction, Weights)],
    nodes: usize,
    cancel: Option<&AtomicBool>,
) -> Vec<Result<(Vehicle, TransitionResult), SolveFailure>> {
    std::thread::scope(|sc| {
        let hs: Vec<_> = cases
            .iter()
            .map(|&(c, d, w)| sc.spawn(move || solve_case(base, c, d, w, nodes, cancel)))
            .collect();
        hs.into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err(SolveFailure::Failed("solver thread panicked".into())))
            })
            .collect()
    })
}

/// The eight findings judged on `base` (another model set of the run's vehicle): the
/// four trim grids and the transitions they need, with the run's grid and node
/// count, no files written. A failed solve leaves its finding `failed`; the first
/// grid error stops the comparison.
fn findings_with(
    base: &Vehicle,
    gs: &GridSettings,
    nodes: usize,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<crate::Finding>, String> {
    let mut grids = Vec::new();
    for cfg in HldConfig::ALL {
        let ctl = tailsit_trim::RunControl {
            progress: &|_| {},
            cancel,
        };
        let g = TrimGrid::solve_with_control(&base.clone().with_hld(cfg), gs, ctl).map_err(err)?;
        grids.push(Some(g));
    }
    // a failed solve's message goes to the findings it leaves unjudged
    let mut failed: [Vec<String>; 3] = Default::default();
    let mut ok =
        |r: Result<(Vehicle, TransitionResult), SolveFailure>, what: &str, to: &[usize]| match r {
            Ok((_, r)) => Some(r),
            Err(SolveFailure::Failed(e) | SolveFailure::NoTransition(e)) => {
                for &k in to {
                    failed[k].push(format!("{what}: {e}"));
                }
                None
            }
        };
    // the fastest outbound and inbound (clean), then the flat inbound of each
    // configuration, in one batch ([`solve_cases`])
    let mut all = vec![
        (HldConfig::None, Direction::Outbound, Weights::FASTEST),
        (HldConfig::None, Direction::Inbound, Weights::FASTEST),
    ];
    all.extend(HldConfig::ALL.map(|c| (c, Direction::Inbound, Weights::FLAT)));
    let mut solved = solve_cases(base, &all, nodes, cancel);
    let flat_solved = solved.split_off(2);
    let mut fastest_solved = solved.into_iter();
    let mut next = || {
        fastest_solved
            .next()
            .unwrap_or_else(|| Err(SolveFailure::Failed("no result".into())))
    };
    let outbound = ok(next(), "fastest outbound", &[0]);
    let inbound = ok(next(), "fastest inbound", &[1, 2]);
    let flat: Vec<Option<Result<TransitionResult, String>>> = flat_solved
        .into_iter()
        .zip(HldConfig::ALL)
        .map(|(r, cfg)| match r {
            Ok((_, r)) => Some(Ok(r)),
            Err(SolveFailure::NoTransition(e)) => Some(Err(e)),
            Err(SolveFailure::Failed(e)) => {
                failed[2].push(format!("flat inbound {cfg}: {e}"));
                None
            }
        })
        .collect();
    let mut f = evaluate(&grids, outbound.as_ref(), inbound.as_ref(), &flat);
    for (row, why) in f.iter_mut().skip(5).zip(&failed) {
        if row.verdict == crate::Verdict::Failed {
            row.measured = format!("not judged: {}", why.join("; "));
        }
    }
    Ok(f)
}

fn maps(v: &Vehicle, out: &Path, files: &mut Files) -> Result<(), String> {
    let save = |name: &str, text: &str, files: &mut Files| -> Result<(), String> {
        write_atomic(&out.join(name), |w| {
            std::io::Write::write_all(w, text.as_bytes())
        })
        .map_err(err)?;
        files.push(name.to_string());
        Ok(())
    };
    // propeller: thrust against shaft speed at several axial speeds (BEMT and metamodel)
    let rho = v.spec.environment.rho_kg_m3;
    let mut csv = String::from("u_p_m_s,omega_rad_s,thrust_bemt_n,thrust_metamodel_n,torque_bemt_nm,induced_velocity_bemt_m_s\n");
    let mut series = Vec::new();
    for up in [0.0, 5.0, 10.0, 15.0] {
        let mut b = Vec::new();
        let mut m = Vec::new();
        for k in 0..=30 {
            let om = 250.0 + 25.0 * k as f64;
            let o = v.propeller().solve(rho, om, up, 0.0);
            let mm = v
                .metamodel()
                .map(|x| x.eval(om, up, 0.0).thrust_n)
                .unwrap_or(f64::NAN);
            let _ = writeln!(
                csv,
                "{up},{om},{},{mm},{},{}",
                o.thrust_n, o.torque_nm, o.induced_velocity_m_s
            );
            b.push((om, o.thrust_n));
            m.push((om, mm));
        }
        series.push((format!("BEMT, U_p = {up} m/s"), b));
        if v.metamodel().is_some() {
            series.push((format!("metamodel, U_p = {up} m/s"), m));
        }
    }
    save("propeller_map.csv", &csv, files)?;
    save(
        "propeller_map.svg",
        &line_chart(
            "Propeller thrust (one propeller)",
            "shaft speed, rad/s",
            "thrust, N",
            &series,
            SeriesLabelPosition::UpperRight,
        )?,
        files,
    )?;
    // motor: torque and current against speed at several voltages
    let mot = v.spec.propulsion.motor;
    let mut csv = String::from("voltage_v,omega_rad_s,torque_nm,current_a,power_w\n");
    let mut series = Vec::new();
    for volt in [4.0, 6.0, 8.0, 9.5] {
        let w0 = mot.no_load_speed_rad_s(volt);
        let pts: Vec<(f64, f64)> = (0..=40)
            .map(|k| {
                let om = w0 * k as f64 / 40.0;
                let o = mot.eval(volt, om);
                let _ = writeln!(
                    csv,
                    "{volt},{om},{},{},{}",
                    o.torque_nm, o.current_a, o.power_w
                );
                (om, o.torque_nm)
            })
            .collect();
        series.push((format!("{volt} V"), pts));
    }
    save("motor_map.csv", &csv, files)?;
    save(
        "motor_map.svg",
        &line_chart(
            "Motor torque, equation (8)",
            "shaft speed, rad/s",
            "torque, N m",
            &series,
            SeriesLabelPosition::UpperRight,
        )?,
        files,
    )?;
    // wing curves: C_L of the finite wing for the four configurations
    let mut csv =
        String::from("alpha_deg,cl_none,cl_flaps,cl_slats,cl_flaps_slats,cd_none,cm_none\n");
    let curves: Vec<_> = HldConfig::ALL
        .iter()
        .map(|c| v.clone().with_hld(*c).wing_curves().clone())
        .collect();
    let mut series: Vec<(String, Vec<(f64, f64)>)> = HldConfig::ALL
        .iter()
        .map(|c| (format!("C_L, {c}"), Vec::new()))
        .collect();
    for k in 0..=360 {
        let a = -90.0 + 0.5 * k as f64;
        let cs: Vec<_> = curves.iter().map(|w| w.coeffs(a.to_radians())).collect();
        let _ = writeln!(
            csv,
            "{a},{},{},{},{},{},{}",
            cs[0].cl, cs[1].cl, cs[2].cl, cs[3].cl, cs[0].cd, cs[0].cm
        );
        for (s, c) in series.iter_mut().zip(&cs) {
            s.1.push((a, c.cl));
        }
    }
    save("wing_curves.csv", &csv, files)?;
    save(
        "wing_curves.svg",
        &line_chart(
            "Main-wing lift coefficient (finite wing)",
            "angle of attack, deg",
            "C_L",
            &series,
            SeriesLabelPosition::UpperRight,
        )?,
        files,
    )?;
    tail_immersion(v, &save, files)
}

/// The immersed shares of the tail and the wing against the angle of attack: the
/// paper's straight slipstream and the one carried by the crossflow (`skewed`), at
/// 4, 8 and 12 m/s, shaft speed 650 rad/s (near the hover trim's), no pitch rate.
fn tail_immersion(
    v: &Vehicle,
    save: &dyn Fn(&str, &str, &mut Files) -> Result<(), String>,
    files: &mut Files,
) -> Result<(), String> {
    use tailsit_aero::slipstream::SlipstreamPath;
    use tailsit_dynamics::{Control, State};
    let mut skewed = v.clone();
    skewed.spec.propulsion.slipstream = SlipstreamPath::Skewed;
    let mut straight = v.clone();
    straight.spec.propulsion.slipstream = SlipstreamPath::Straight;
    let omega = 650.0;
    let u = Control::new(0.0, 7.0);
    let mut csv =
        String::from("path,airspeed_m_s,alpha_deg,tail_immersed_fraction,wing_immersed_fraction\n");
    let mut series = Vec::new();
    for (name, veh, speeds) in [
        ("skewed", &skewed, &[4.0, 8.0, 12.0][..]),
        ("straight", &straight, &[8.0][..]),
    ] {
        for &speed in speeds {
            let mut tail = Vec::new();
            for k in 0..=90 {
                let ad = k as f64;
                let a = ad.to_radians();
                let x = State::new(speed * a.cos(), speed * a.sin(), a, 0.0, 0.0, 0.0, omega);
                let d = veh.forces(&x, &u);
                let _ = writeln!(
                    csv,
                    "{name},{speed},{ad},{},{}",
                    d.tail_immersed_fraction, d.immersed_fraction
                );
                tail.push((ad, d.tail_immersed_fraction));
            }
            series.push((format!("tail, {name} stream, {speed} m/s"), tail));
        }
    }
    save("tail_immersion.csv", &csv, files)?;
    save(
        "tail_immersion.svg",
        &line_chart(
            "Immersed share of the horizontal tail (650 rad/s)",
            "angle of attack, deg",
            "immersed fraction of the tail area",
            &series,
            SeriesLabelPosition::UpperRight,
        )?,
        files,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The concurrent solves return each case's own result, in the order given, the
    /// same bits as the case solved alone (a coarse mesh, to keep it short).
    #[test]
    fn concurrent_cases_return_each_solo_result_in_order() {
        let base = Vehicle::reference(HldConfig::None).unwrap();
        let cases = [
            (HldConfig::Slats, Direction::Inbound, Weights::FLAT),
            (HldConfig::Flaps, Direction::Inbound, Weights::FLAT),
            (HldConfig::None, Direction::Outbound, Weights::FASTEST),
        ];
        let together = solve_cases(&base, &cases, 12, None);
        assert_eq!(together.len(), cases.len());
        for (&(c, d, w), r) in cases.iter().zip(&together) {
            let alone = solve_case(&base, c, d, w, 12, None);
            match (r, &alone) {
                (Ok((v, a)), Ok((_, b))) => {
                    assert_eq!(v.hld(), c);
                    assert_eq!(a.objective.to_bits(), b.objective.to_bits(), "{c} {d:?}");
                    assert_eq!(a.iterations, b.iterations);
                }
                (Err(SolveFailure::NoTransition(a)), Err(SolveFailure::NoTransition(b))) => {
                    assert_eq!(a, b)
                }
                _ => panic!("{c} {d:?}: the outcomes differ"),
            }
        }
        // the flapped configuration has no transition (its 16 m/s level trim is outside
        // Table 2), the other two a solved one
        assert!(matches!(together[1], Err(SolveFailure::NoTransition(_))));
        assert!(together[0].is_ok() && together[2].is_ok());
    }
}

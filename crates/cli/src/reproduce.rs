//! `tailsit reproduce`: the paper's analysis end to end on one vehicle, with figures,
//! data files and a findings table (`report.md`).
//!
//! Stages: trim envelopes for the four configurations (Fig. 2, 3), the fastest
//! outbound (Fig. 4) and inbound (Fig. 5) transitions without high-lift devices, the
//! flat inbound transitions for the four configurations (Fig. 6), and the propeller,
//! motor and airfoil maps the model uses. A stage that fails is reported as failed,
//! with its error, and the remaining stages still run. Figures are SVG (the plotting
//! crate's bitmap backend would need system fonts, so no PNG), data are CSV and JSON,
//! transitions also MCAP.
use crate::atomic::write_atomic;
use crate::mcap_log::McapLog;
use crate::output;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_transition::{
    solve_transition_with_cancel, Direction, SqpSettings, TransitionResult, TransitionSettings,
    Weights,
};
use tailsit_trim::findings;
use tailsit_trim::grid::{GridSettings, TrimGrid};

/// Settings of a reproduction run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReproduceSettings {
    /// Coarse grids and fewer nodes (for tests and quick looks): trim 1 m/s x 5 deg, 40 nodes
    /// (at 20-24 nodes the flat inbound with flaps fails in the QP).
    pub coarse: bool,
    /// Shooting intervals of the transitions (default 80; coarse 20).
    pub nodes: usize,
}

impl Default for ReproduceSettings {
    fn default() -> Self {
        ReproduceSettings {
            coarse: false,
            nodes: 80,
        }
    }
}

/// Verdict on one finding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The vehicle shows it.
    Reproduced,
    /// Some of it.
    Partly,
    /// Not shown.
    NotReproduced,
    /// The stage that measures it failed.
    Failed,
}

impl Verdict {
    /// The verdict as written in the report.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Partly => "partly reproduced",
            Verdict::NotReproduced => "not reproduced",
            Verdict::Failed => "failed",
        }
    }
}

/// One row of the findings table.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// 1..8.
    pub number: usize,
    /// The paper's words, in short.
    pub paper: &'static str,
    /// What was measured.
    pub measured: String,
    /// Verdict.
    pub verdict: Verdict,
}

/// One stage's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Name.
    pub name: &'static str,
    /// Error, if it failed.
    pub error: Option<String>,
    /// Wall time, s.
    pub seconds: f64,
    /// Files written (relative to the output folder).
    pub files: Vec<String>,
}

/// Everything a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Stages in order.
    pub stages: Vec<Stage>,
    /// The eight findings.
    pub findings: Vec<Finding>,
}

impl Report {
    /// Whether every stage succeeded.
    pub fn ok(&self) -> bool {
        self.stages.iter().all(|s| s.error.is_none())
    }
}

const PAPER: [&str; 8] = [
    "clean: feasible trims continuous from hover to horizontal flight",
    "clean: for V of about 4 to 8 m/s a positive flight-path angle is needed to avoid immersed-wing stall",
    "flaps: a small improvement only",
    "slats: a descent rate of 2 m/s feasible at every airspeed",
    "flaps+slats: about the same as slats",
    "outbound: a level transition without high-lift devices",
    "inbound, fastest: the vehicle climbs",
    "inbound, flat: clean and flaps must climb, slats and flaps+slats need not",
];

type Files = Vec<String>;

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Runs every stage on the vehicle file `vehicle` (None: the reference vehicle), writing
/// into `out`; `progress` gets one line per stage.
pub fn run(
    vehicle: Option<&Path>,
    out: &Path,
    s: &ReproduceSettings,
    progress: &mut dyn FnMut(&str),
) -> Result<Report, String> {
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
) -> Result<Report, String> {
    let cancelled = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let path = vehicle
        .map(Path::to_path_buf)
        .unwrap_or_else(tailsit_dynamics::model::reference_vehicle_path);
    let base = Vehicle::from_file(&path).map_err(err)?;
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
            crate::plot::write_trim_envelope_svg(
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

    // 2-4. transitions
    let solve = |cfg: HldConfig,
                 dir: Direction,
                 w: Weights|
     -> Result<(Vehicle, TransitionResult), String> {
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
        .map_err(err)?;
        if !r.status.success() {
            return Err(format!("{dir:?} {cfg}: SQP {}", r.status.name()));
        }
        Ok((v, r))
    };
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
        let svg = crate::plot::transition_svg(r, title).map_err(err)?;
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
    let mut flat: Vec<Option<TransitionResult>> = vec![None, None, None, None];
    stage(
        "flat inbound transitions, four configurations (Fig. 6)",
        progress,
        &mut |files| {
            // the four solves are independent: run them on two threads
            let results: Vec<Result<(Vehicle, TransitionResult), String>> =
                std::thread::scope(|sc| {
                    let hs: Vec<_> = HldConfig::ALL
                        .chunks(2)
                        .map(|ch| {
                            sc.spawn(move || {
                                ch.iter()
                                    .map(|c| solve(*c, Direction::Inbound, Weights::FLAT))
                                    .collect::<Vec<_>>()
                            })
                        })
                        .collect();
                    hs.into_iter()
                        .flat_map(|h| {
                            h.join().unwrap_or_else(|_| {
                                vec![
                                    Err("solver thread panicked".into()),
                                    Err("solver thread panicked".into()),
                                ]
                            })
                        })
                        .collect()
                });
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
                        flat[k] = Some(r);
                    }
                    Err(e) => {
                        first_err.get_or_insert(e);
                    }
                }
            }
            let series: Vec<(String, Vec<(f64, f64)>)> = HldConfig::ALL
                .iter()
                .zip(&flat)
                .filter_map(|(cfg, r)| {
                    let r = r.as_ref()?;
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

    // findings
    let findings = evaluate(&grids, outbound.as_ref(), inbound.as_ref(), &flat);
    if cancelled() {
        let done: Vec<&str> = stages
            .iter()
            .filter(|s| s.error.is_none())
            .map(|s| s.name)
            .collect();
        return Err(format!(
            "interrupted; finished stages ({}) keep their files in {}, no report written",
            if done.is_empty() {
                "none".to_string()
            } else {
                done.join("; ")
            },
            out.display()
        ));
    }
    let report = Report { stages, findings };
    let md = markdown(&report, &base, &path, s, nodes);
    write_atomic(&out.join("report.md"), |w| {
        std::io::Write::write_all(w, md.as_bytes())
    })
    .map_err(err)?;
    Ok(report)
}

fn evaluate(
    grids: &[Option<TrimGrid>],
    outbound: Option<&TransitionResult>,
    inbound: Option<&TransitionResult>,
    flat: &[Option<TransitionResult>],
) -> Vec<Finding> {
    let mut f = Vec::new();
    let row = |n: usize, measured: String, verdict: Verdict| Finding {
        number: n,
        paper: PAPER[n - 1],
        measured,
        verdict,
    };
    let failed = |n: usize| Finding {
        number: n,
        paper: PAPER[n - 1],
        measured: "its stage failed (see the stages)".into(),
        verdict: Verdict::Failed,
    };
    if let [Some(c), Some(fl), Some(sl), Some(fs)] = grids {
        let ok = findings::connected_hover_to_level(c, 16.0);
        f.push(row(
            1,
            format!(
                "feasible set connects hover to level flight at 16 m/s: {}",
                if ok { "yes" } else { "no" }
            ),
            if ok {
                Verdict::Reproduced
            } else {
                Verdict::NotReproduced
            },
        ));
        let band = findings::stall_band(c);
        let (lo, hi) = (
            band.first().copied().unwrap_or(f64::NAN),
            band.last().copied().unwrap_or(f64::NAN),
        );
        let v = if band.is_empty() {
            Verdict::NotReproduced
        } else if lo <= 5.0 && hi >= 7.0 && lo >= 3.0 && hi <= 11.0 {
            Verdict::Reproduced
        } else {
            Verdict::Partly
        };
        f.push(row(
            2,
            if band.is_empty() {
                "no stall band".into()
            } else {
                format!(
                    "no level or shallow-descent trim for V = {lo}..{hi} m/s (immersed-wing stall)"
                )
            },
            v,
        ));
        let (sc, sf, ss, sfs) = (
            findings::band_score(c, &band),
            findings::band_score(fl, &band),
            findings::band_score(sl, &band),
            findings::band_score(fs, &band),
        );
        let v = if sf < sc && sc - sf < 0.5 * (sc - ss) {
            Verdict::Reproduced
        } else {
            Verdict::NotReproduced
        };
        f.push(row(3, format!("stall line moves {:.1} deg with flaps, {:.1} deg with slats (mean over the clean band)", sc - sf, sc - ss), v));
        let (rate, at) = findings::min_descent_from(sl, 2.0);
        f.push(row(
            4,
            format!("smallest largest descent rate from 2 m/s up: {rate:.2} m/s at {at} m/s"),
            if rate >= 2.0 {
                Verdict::Reproduced
            } else {
                Verdict::NotReproduced
            },
        ));
        let v = if (sfs - ss).abs() <= 2.0 {
            Verdict::Reproduced
        } else {
            Verdict::NotReproduced
        };
        f.push(row(5, format!("mean lowest feasible gamma on the clean band: slats {ss:.1} deg, flaps+slats {sfs:.1} deg"), v));
    } else {
        (1..=5).for_each(|n| f.push(failed(n)));
    }
    match outbound {
        Some(r) => {
            let dx = r.nodes.last().map(|n| n.state.x_m()).unwrap_or(1.0);
            let level =
                r.max_altitude_change_m().abs() < 0.02 * dx && r.min_climb_rate_m_s() >= -1e-5;
            f.push(row(
                6,
                format!(
                    "t_f {:.2} s, altitude change {:.2} m over {:.1} m, mean throttle {:.2} V",
                    r.t_f_s,
                    r.max_altitude_change_m(),
                    dx,
                    r.mean_throttle_v()
                ),
                if level {
                    Verdict::Reproduced
                } else {
                    Verdict::NotReproduced
                },
            ));
        }
        None => f.push(failed(6)),
    }
    match inbound {
        Some(r) => f.push(row(
            7,
            format!("t_f {:.2} s, climbs {:.2} m", r.t_f_s, r.max_climb_m()),
            if r.max_climb_m() > 2.0 {
                Verdict::Reproduced
            } else {
                Verdict::NotReproduced
            },
        )),
        None => f.push(failed(7)),
    }
    if flat.iter().all(Option::is_some) {
        let c: Vec<f64> = flat
            .iter()
            .map(|r| r.as_ref().map(|r| r.max_climb_m()).unwrap_or(f64::NAN))
            .collect();
        let no_hld_climb = c[0] > 0.5 && c[1] > 0.5;
        let slats_level = c[2] < 0.5 && c[3] < 0.5;
        let v = match (no_hld_climb, slats_level) {
            (true, true) => Verdict::Reproduced,
            (true, false) | (false, true) => Verdict::Partly,
            _ => Verdict::NotReproduced,
        };
        f.push(row(
            8,
            format!(
                "highest climb: clean {:.2} m, flaps {:.2} m, slats {:.2} m, flaps+slats {:.2} m",
                c[0], c[1], c[2], c[3]
            ),
            v,
        ));
    } else {
        f.push(failed(8));
    }
    f
}

fn line_chart(
    title: &str,
    xdesc: &str,
    ydesc: &str,
    series: &[(String, Vec<(f64, f64)>)],
    legend: SeriesLabelPosition,
) -> Result<String, String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (800, 450)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let pts: Vec<&(f64, f64)> = series.iter().flat_map(|s| s.1.iter()).collect();
        if pts.is_empty() {
            return Err(format!("{title}: nothing to plot"));
        }
        let (x0, x1) = (
            pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min),
            pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max),
        );
        let (y0, y1) = (
            pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
            pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max),
        );
        let pad = 0.05 * (y1 - y0).max(1e-6);
        let mut c = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(err)?;
        c.configure_mesh()
            .x_desc(xdesc)
            .y_desc(ydesc)
            .draw()
            .map_err(err)?;
        for (i, (label, pts)) in series.iter().enumerate() {
            let col = Palette99::pick(i).to_rgba();
            c.draw_series(LineSeries::new(pts.iter().copied(), col.stroke_width(2)))
                .map_err(err)?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                });
        }
        c.configure_series_labels()
            .position(legend)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(buf)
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
    Ok(())
}

fn markdown(r: &Report, v: &Vehicle, path: &Path, s: &ReproduceSettings, nodes: usize) -> String {
    let mut m = String::new();
    let _ = writeln!(m, "# tailsit reproduce: {}\n", v.spec.name);
    let _ = writeln!(m, "Vehicle file: `{}`. Trim grid {}; transitions at {} nodes. Made by `tailsit reproduce{}`.\n", path.file_name().map(|f| f.to_string_lossy().to_string()).unwrap_or_default(), if s.coarse { "1 m/s x 5 deg (coarse)" } else { "0.25 m/s x 1 deg" }, nodes, if s.coarse { " --coarse" } else { "" });
    let _ = writeln!(
        m,
        "## Findings\n\n| # | paper | measured | verdict |\n|---|---|---|---|"
    );
    for f in &r.findings {
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} |",
            f.number,
            f.paper,
            f.measured,
            f.verdict.text()
        );
    }
    let _ = writeln!(
        m,
        "\n## Stages\n\n| stage | status | time, s |\n|---|---|---|"
    );
    for st in &r.stages {
        let _ = writeln!(
            m,
            "| {} | {} | {:.1} |",
            st.name,
            st.error
                .as_ref()
                .map(|e| format!("failed: {}", e.replace('|', "/")))
                .unwrap_or_else(|| "ok".into()),
            st.seconds
        );
    }
    let _ = writeln!(m, "\n## Figures\n");
    for st in &r.stages {
        for f in st.files.iter().filter(|f| f.ends_with(".svg")) {
            let _ = writeln!(m, "### {f}\n\n![{f}]({f})\n");
        }
    }
    m
}

/// Where a run's files go, for messages.
pub fn describe(out: &Path) -> PathBuf {
    out.join("report.md")
}

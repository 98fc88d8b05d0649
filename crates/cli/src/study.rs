//! `tailsit study FILE --out results.parquet`: a design study, in parallel and resumable.
use crate::common::{input, solver, Failure};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use tailsit_study::run::journal_path;
use tailsit_study::{run_study, write_rows, RunOptions, StudyError, StudyFile};

#[derive(Args, Debug)]
pub(crate) struct StudyArgs {
    /// The study file (TOML).
    pub(crate) file: PathBuf,
    /// Results: .parquet or .csv (a journal `<out>.journal.jsonl` beside it makes the
    /// run resumable).
    #[arg(long)]
    pub(crate) out: PathBuf,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub(crate) threads: usize,
    /// Write the findings' robustness and sensitivity table (markdown) here.
    #[arg(long)]
    pub(crate) report: Option<PathBuf>,
}

pub(crate) fn run_study_cmd(a: StudyArgs) -> Result<(), Failure> {
    let study = StudyFile::from_file(&a.file).map_err(input)?;
    let journal = journal_path(&a.out);
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("study {bar:40} {pos}/{len} variants {elapsed} eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let cancel = tailsit_cli::interrupt::install();
    let pool = crate::common::worker_pool(a.threads)?;
    let t0 = std::time::Instant::now();
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let r = pool.install(|| {
        run_study(
            &study,
            RunOptions {
                journal: Some(&journal),
                progress: &progress,
                cancel: Some(cancel),
            },
        )
    });
    bar.finish_and_clear();
    let out = match r {
        Ok(o) => o,
        Err(e @ StudyError::Cancelled { .. }) => {
            return Err(Failure {
                code: 130,
                err: e.into(),
            })
        }
        Err(e @ (StudyError::Io { .. } | StudyError::File { .. } | StudyError::Base(_))) => {
            return Err(input(e))
        }
        Err(e) => return Err(solver(e)),
    };
    let secs = t0.elapsed().as_secs_f64();
    write_rows(&a.out, &out.rows).map_err(input)?;
    let n = out.rows.len();
    let count = |s: &str| out.rows.iter().filter(|r| r.status == s).count();
    say!(
        "tailsit study '{}': {n} variants ({} computed, {} from the journal) in {secs:.2} s{}",
        study.name,
        out.computed,
        out.reused,
        if out.computed > 0 {
            format!(", {:.2} variants/s", out.computed as f64 / secs)
        } else {
            String::new()
        }
    );
    say!(
        "status: {} ok, {} invalid, {} failed",
        count("ok"),
        count("invalid"),
        count("failed")
    );
    // per finding: the fraction of valid variants with each verdict, and the
    // parameters it is most sensitive to
    let params: Vec<String> = study.parameters.iter().map(|p| p.name.clone()).collect();
    let sens = tailsit_study::sensitivity(&out.rows, &params);
    let mut md = format!(
        "# Study '{}': the paper's findings across {n} variants\n\n| finding | paper | reproduced | partly | not | most sensitive to (Spearman rho) |\n|---|---|---|---|---|---|\n",
        study.name
    );
    for f in &sens {
        let top: Vec<String> = f
            .ranked
            .iter()
            .filter(|(_, r)| r.is_finite())
            .take(3)
            .map(|(p, r)| format!("{p} ({r:+.2})"))
            .collect();
        let top = if top.is_empty() {
            "- (the verdict does not vary)".to_string()
        } else {
            top.join(", ")
        };
        say!(
            "  finding {}: reproduced {:.0} %, partly {:.0} %, not {:.0} % of {} variants; most sensitive to {top}",
            f.finding,
            100.0 * f.fractions[0],
            100.0 * f.fractions[1],
            100.0 * f.fractions[2],
            f.judged
        );
        md.push_str(&format!(
            "| {} | {} | {:.0} % | {:.0} % | {:.0} % | {top} |\n",
            f.finding,
            tailsit_trim::findings::PAPER[f.finding - 1],
            100.0 * f.fractions[0],
            100.0 * f.fractions[1],
            100.0 * f.fractions[2]
        ));
    }
    if let Some(p) = &a.report {
        // one scatter per finding whose verdict varies: the most sensitive parameter
        let stem = p.with_extension("");
        let mut figures = String::new();
        for f in &sens {
            let Some((param, rho)) = f.ranked.iter().find(|(_, r)| r.is_finite()) else {
                continue;
            };
            let name = format!(
                "{}_finding{}.svg",
                stem.file_name()
                    .map(|n| n.to_string_lossy().to_string())
                    .unwrap_or_default(),
                f.finding
            );
            let svg = tailsit_io::plot::study_scatter_svg(
                &out.rows,
                f.finding,
                param,
                &format!(
                    "Finding {} against {param} (Spearman rho {rho:+.2})",
                    f.finding
                ),
            )
            .map_err(input)?;
            tailsit_io::plot::write_svg(&p.with_file_name(&name), &svg).map_err(input)?;
            figures.push_str(&format!(
                "\n![finding {} against {param}]({name})\n",
                f.finding
            ));
        }
        md.push_str(&figures);
        tailsit_io::atomic::write_atomic(p, |w| std::io::Write::write_all(w, md.as_bytes()))
            .map_err(input)?;
        say!("wrote {}", p.display());
    }
    for r in out.rows.iter().filter(|r| r.status != "ok").take(5) {
        say!("  variant {} {}: {}", r.index, r.status, r.message);
    }
    say!("wrote {} (journal {})", a.out.display(), journal.display());
    Ok(())
}

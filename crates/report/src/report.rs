//! The markdown report.
use crate::{Report, ReproduceSettings};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use tailsit_dynamics::Vehicle;

/// What the two model sets are, in the report's words.
const MODEL_SETS: &str = "paper: uniform induced velocity without tip loss, one blade-section table, slipstream straight aft, the RBF network as the propeller surrogate; validated: per-annulus induced velocity with Prandtl's tip and hub loss, blade sections at their own Reynolds number, slipstream carried by the crossflow, the RBF network as the surrogate (the tabulated BEMT before the measured propeller)";

pub(crate) fn markdown(
    r: &Report,
    v: &Vehicle,
    path: &Path,
    s: &ReproduceSettings,
    nodes: usize,
) -> String {
    let mut m = String::new();
    let _ = writeln!(m, "# tailsit reproduce: {}\n", v.spec.name);
    let flags = format!(
        "{}{}{}",
        if s.coarse { " --coarse" } else { "" },
        s.models
            .map(|m| format!(" --models {m}"))
            .unwrap_or_default(),
        s.compare_models
            .map(|m| format!(" --compare-models {m}"))
            .unwrap_or_default()
    );
    let _ = writeln!(m, "Vehicle file: `{}`. Trim grid {}; transitions at {} nodes. Made by `tailsit reproduce{flags}`.\n", path.file_name().map(|f| f.to_string_lossy().to_string()).unwrap_or_default(), if s.coarse { "1 m/s x 5 deg (coarse)" } else { "0.25 m/s x 1 deg" }, nodes);
    let set = |m: Option<crate::ModelSet>| {
        m.map(|m| format!("{m} models"))
            .unwrap_or_else(|| "the vehicle file's models".into())
    };
    let main = set(r.models);
    match &r.compared {
        None => {
            let _ = writeln!(
                m,
                "## Findings\n\nJudged with {main} ({}).\n\n| # | paper | measured | verdict |\n|---|---|---|---|",
                MODEL_SETS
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
        }
        Some((other, cf)) => {
            let other = set(Some(*other));
            let _ = writeln!(
                m,
                "## Findings\n\nJudged with {main} and with {other} ({}); a finding whose verdicts differ depends on those modelling choices.\n\n| # | paper | measured, {main} | verdict, {main} | measured, {other} | verdict, {other} |\n|---|---|---|---|---|---|",
                MODEL_SETS
            );
            for (f, g) in r.findings.iter().zip(cf) {
                let _ = writeln!(
                    m,
                    "| {} | {} | {} | {} | {} | {} |",
                    f.number,
                    f.paper,
                    f.measured,
                    f.verdict.text(),
                    g.measured,
                    g.verdict.text()
                );
            }
        }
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
    design_section(&mut m, v);
    wind_section(&mut m, v);
    let _ = writeln!(m, "\n## Figures\n");
    for st in &r.stages {
        for f in st.files.iter().filter(|f| f.ends_with(".svg")) {
            let _ = writeln!(m, "### {f}\n\n![{f}]({f})\n");
        }
    }
    m
}

/// The design summary (`tailsit design`) of the vehicle as loaded, and its key lines
/// for the four configurations.
fn design_section(m: &mut String, v: &Vehicle) {
    use tailsit_aero::HldConfig;
    let _ = writeln!(m, "\n## Design summary\n");
    match tailsit_linear::design_summary(v, &Default::default()) {
        Ok(d) => {
            let _ = writeln!(m, "```text");
            for l in tailsit_io::output::design_lines(&d) {
                let _ = writeln!(m, "{l}");
            }
            let _ = writeln!(m, "```\n");
        }
        Err(e) => {
            let _ = writeln!(m, "not computed: {e}\n");
        }
    }
    let _ = writeln!(m, "| configuration | hover throttle, V | level flight infeasible, m/s | free-wing stall, m/s | best glide L/D at m/s | hover: least stable | cruise: short period wn, zeta | phugoid wn, zeta |\n|---|---|---|---|---|---|---|---|");
    let f = |x: f64, p: usize| {
        if x.is_finite() {
            format!("{x:.p$}")
        } else {
            "-".into()
        }
    };
    for h in HldConfig::ALL {
        let vh = v.clone().with_hld(h);
        let Ok(d) = tailsit_linear::design_summary(&vh, &Default::default()) else {
            let _ = writeln!(m, "| {h} | not computed | | | | | | |");
            continue;
        };
        let gaps = if d.level_gaps_m_s.is_empty() {
            "none".to_string()
        } else {
            d.level_gaps_m_s
                .iter()
                .map(|g| format!("{}..{}", g[0], g[1]))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let hover = tailsit_linear::map::least_stable(&d.hover_modes)
            .map(|md| format!("{} ({:+.2} 1/s)", md.kind.name(), md.real_1_s))
            .unwrap_or_else(|| "-".into());
        let mode = |k: tailsit_linear::ModeKind| {
            d.cruise_modes
                .iter()
                .find(|md| md.kind == k)
                .map(|md| {
                    format!(
                        "{} rad/s, {}",
                        f(md.natural_frequency_rad_s, 2),
                        f(md.damping_ratio, 2)
                    )
                })
                .unwrap_or_else(|| "-".into())
        };
        let _ = writeln!(
            m,
            "| {h} | {} | {gaps} | {} | {} at {} | {hover} | {} | {} |",
            f(d.hover_throttle_v, 2),
            f(d.free_wing_stall_speed_m_s, 2),
            f(d.best_glide_ratio, 1),
            f(d.best_glide_speed_m_s, 2),
            mode(tailsit_linear::ModeKind::ShortPeriod),
            mode(tailsit_linear::ModeKind::Phugoid)
        );
    }
}

/// The largest steady headwind for hover and vertical descent at 1 and 2 m/s over a
/// point, per configuration (`tailsit_trim::wind_limits`).
fn wind_section(m: &mut String, v: &Vehicle) {
    use tailsit_aero::HldConfig;
    let _ = writeln!(
        m,
        "\n## Hover and vertical descent over a point in a steady wind\n"
    );
    let _ = writeln!(m, "The vehicle faces the wind; a headwind w needs the trim at the air-relative velocity (hover: level flight at w). Largest headwind up to which every 0.5 m/s step is feasible, the constraint that ends it, and the infeasible bands up to 20 m/s (the paper: \"wind speeds greater than 4 m/s are not rare\").\n");
    let _ = writeln!(
        m,
        "| configuration | hover | descent 1 m/s | descent 2 m/s |\n|---|---|---|---|"
    );
    let ts = tailsit_trim::TrimSettings::default();
    for h in HldConfig::ALL {
        let vh = v.clone().with_hld(h);
        let lims = tailsit_trim::wind_limits(&vh, &[0.0, 1.0, 2.0], 20.0, 0.5, &ts);
        let cell = |l: &tailsit_trim::WindLimit| {
            let bands = if l.infeasible_bands_m_s.is_empty() {
                String::new()
            } else {
                format!(
                    "; infeasible {}",
                    l.infeasible_bands_m_s
                        .iter()
                        .map(|b| format!("{}..{}", b[0], b[1]))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            format!(
                "{} m/s{}{}",
                l.largest_wind_m_s,
                l.limited_by
                    .map(|k| format!(" ({})", k.name()))
                    .unwrap_or_else(|| " (every wind to 20 m/s)".into()),
                bands
            )
        };
        let _ = writeln!(
            m,
            "| {h} | {} | {} | {} |",
            cell(&lims[0]),
            cell(&lims[1]),
            cell(&lims[2])
        );
    }
}

/// Where a run's files go, for messages.
pub fn describe(out: &Path) -> PathBuf {
    out.join("report.md")
}

//! The trim-envelope figure of the paper (Fig. 2 and 3): a polar plot with the
//! airspeed V as the radius and the flight-path angle gamma as the angle, light
//! contours of the trimmed pitch attitude theta, and the constraint lines.
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;
use tailsit_trim::constraints::ConstraintKind;
use tailsit_trim::summary::GridSummary;

/// Errors of the plotting code.
#[derive(Debug, thiserror::Error)]
#[error("plot: {0}")]
pub struct PlotError(pub String);

/// Air-relative (V, gamma) to the figure's ground frame in a headwind `w` (m/s).
fn ground(v: f64, g_deg: f64, w: f64) -> (f64, f64) {
    let (x, y) = polar(v, g_deg);
    (x - w, y)
}

fn polar(v: f64, g_deg: f64) -> (f64, f64) {
    let g = g_deg.to_radians();
    (v * g.cos(), v * g.sin())
}

type Polar<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn de(e: plotters::drawing::DrawingAreaErrorKind<std::io::Error>) -> PlotError {
    PlotError(e.to_string())
}

/// The polar axes of Fig. 2/3 on a drawing area: V as radius, gamma as angle.
fn polar_chart<'a, 'b>(
    root: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    title: &str,
    vmax: f64,
    headwind: f64,
) -> Result<Polar<'a, 'b>, PlotError> {
    let pad = 0.08 * vmax;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(
            -pad - headwind.max(0.0)..vmax + pad,
            -(vmax + pad)..vmax + pad,
        )
        .map_err(de)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(if headwind == 0.0 {
            "V cos(gamma), m/s (horizontal)"
        } else {
            "ground speed, m/s (horizontal; headwind to the left)"
        })
        .y_desc(if headwind == 0.0 {
            "V sin(gamma), m/s (vertical)"
        } else {
            "climb rate over the ground, m/s"
        })
        .draw()
        .map_err(de)?;
    Ok(chart)
}

/// Arcs of constant airspeed and rays of constant flight-path angle.
fn polar_grid(chart: &mut Polar, vmax: f64) -> Result<(), PlotError> {
    let pad = 0.08 * vmax;
    let grey = RGBColor(200, 200, 200);
    let step = if vmax > 12.0 { 5.0 } else { 2.0 };
    let mut r = step;
    while r <= vmax + 1e-9 {
        let arc: Vec<(f64, f64)> = (0..=180).map(|k| polar(r, -90.0 + k as f64)).collect();
        chart
            .draw_series(LineSeries::new(arc, grey.stroke_width(1)))
            .map_err(de)?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{r} m/s"),
                polar(r, -2.0),
                ("sans-serif", 11)
                    .into_font()
                    .color(&RGBColor(120, 120, 120)),
            )))
            .map_err(de)?;
        r += step;
    }
    for g in (-90..=90).step_by(30) {
        chart
            .draw_series(LineSeries::new(
                vec![(0.0, 0.0), polar(vmax, g as f64)],
                grey.stroke_width(1),
            ))
            .map_err(de)?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{g} deg"),
                polar(vmax + 0.4 * pad, g as f64),
                ("sans-serif", 11),
            )))
            .map_err(de)?;
    }
    Ok(())
}

/// The constraint lines of Fig. 2/3, with legend entries.
fn constraint_lines(chart: &mut Polar, grid: &GridSummary, w: f64) -> Result<(), PlotError> {
    let lines = [
        (
            ConstraintKind::FullThrottle,
            RGBColor(180, 30, 30),
            2,
            "full throttle",
        ),
        (
            ConstraintKind::ZeroThrust,
            RGBColor(60, 120, 220),
            2,
            "zero thrust",
        ),
        (
            ConstraintKind::ImmersedWingStall,
            BLACK,
            3,
            "immersed-wing stall",
        ),
        (
            ConstraintKind::TailStall,
            RGBColor(230, 140, 20),
            1,
            "tail stall (+-15 deg)",
        ),
    ];
    for (k, col, width, label) in lines {
        let segs = grid.constraint_line(k);
        chart
            .draw_series(segs.iter().map(|s| {
                PathElement::new(
                    vec![ground(s[0].0, s[0].1, w), ground(s[1].0, s[1].1, w)],
                    col.stroke_width(width),
                )
            }))
            .map_err(de)?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(width))
            });
    }
    Ok(())
}

fn legend<'a, 'b: 'a>(chart: &mut Polar<'a, 'b>) -> Result<(), PlotError> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(de)
}

/// Renders the envelope figure into an SVG string.
pub fn trim_envelope_svg(grid: &GridSummary, title: &str) -> Result<String, PlotError> {
    trim_envelope_svg_in_wind(grid, title, 0.0)
}

/// The envelope figure in a steady headwind `headwind_m_s`, drawn over the ground:
/// every air-relative trim moved by the wind (hover over a point is where the figure's
/// origin lies inside the feasible region), the arcs and rays of ground speed and
/// ground-relative flight path centred on it.
pub fn trim_envelope_svg_in_wind(
    grid: &GridSummary,
    title: &str,
    headwind_m_s: f64,
) -> Result<String, PlotError> {
    let w = headwind_m_s;
    let mut buf = String::new();
    {
        let vmax = grid.settings.airspeed_m_s[1].max(1.0);
        let root = SVGBackend::with_string(&mut buf, (760, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(de)?;
        let mut chart = polar_chart(&root, title, vmax, w)?;
        // feasible points
        let feas: Vec<(f64, f64)> = grid
            .feasible_sample
            .iter()
            .map(|(v, g)| ground(*v, *g, w))
            .collect();
        chart
            .draw_series(
                feas.iter()
                    .map(|p| Circle::new(*p, 1, RGBColor(200, 235, 200).filled())),
            )
            .map_err(de)?;
        polar_grid(&mut chart, vmax)?;
        // theta contours
        let light = RGBColor(150, 170, 220);
        for (th, segs) in &grid.theta_contours {
            chart
                .draw_series(segs.iter().map(|s| {
                    PathElement::new(
                        vec![ground(s[0].0, s[0].1, w), ground(s[1].0, s[1].1, w)],
                        light.stroke_width(1),
                    )
                }))
                .map_err(de)?;
            if let Some(s) = segs.iter().max_by(|a, b| a[0].0.total_cmp(&b[0].0)) {
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{th}"),
                        ground(s[0].0, s[0].1, w),
                        ("sans-serif", 10).into_font().color(&light),
                    )))
                    .map_err(de)?;
            }
        }
        constraint_lines(&mut chart, grid, w)?;
        if w != 0.0 {
            chart
                .draw_series(std::iter::once(Cross::new(
                    (0.0, 0.0),
                    6,
                    BLACK.stroke_width(2),
                )))
                .map_err(de)?
                .label("hover over a point")
                .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
        }
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(de)?
            .label("feasible trim")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, RGBColor(160, 215, 160).filled()));
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
            .map_err(de)?
            .label("trimmed pitch attitude theta, deg")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], light.stroke_width(1))
            });
        legend(&mut chart)?;
        root.present().map_err(|e| PlotError(e.to_string()))?;
    }
    Ok(buf)
}

/// Colour of a growth rate: blue (stable) through white to red (unstable), saturating
/// at `+-scale` 1/s.
fn growth_colour(re: f64, scale: f64) -> RGBColor {
    let t = (re / scale).clamp(-1.0, 1.0);
    let mix = |a: u8, b: u8, f: f64| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    if t >= 0.0 {
        RGBColor(mix(245, 200, t), mix(245, 20, t), mix(245, 20, t))
    } else {
        RGBColor(mix(245, 30, -t), mix(245, 80, -t), mix(245, 200, -t))
    }
}

/// The stability map: per feasible trim point the real part of the least stable
/// eigenvalue (colour; the neutral altitude mode left out) on the polar axes of
/// Fig. 2/3, with the envelope's constraint lines.
pub fn stability_map_svg(
    grid: &GridSummary,
    map: &tailsit_linear::StabilityMap,
    title: &str,
) -> Result<String, PlotError> {
    let mut buf = String::new();
    {
        let vmax = grid.settings.airspeed_m_s[1].max(1.0);
        let root = SVGBackend::with_string(&mut buf, (760, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(de)?;
        let mut chart = polar_chart(&root, title, vmax, 0.0)?;
        let scale = 2.0;
        let dot =
            (600.0 / (vmax / grid.settings.airspeed_step_m_s.max(1e-3))).clamp(1.0, 4.0) as i32;
        chart
            .draw_series(map.linearised().map(|p| {
                Circle::new(
                    polar(p.airspeed_m_s, p.gamma_deg),
                    dot,
                    growth_colour(p.max_real_1_s, scale).filled(),
                )
            }))
            .map_err(de)?;
        polar_grid(&mut chart, vmax)?;
        constraint_lines(&mut chart, grid, 0.0)?;
        for (re, label) in [
            (-scale, "least stable Re(lambda) <= -2 1/s"),
            (-0.5 * scale, "-1 1/s"),
            (0.0, "0 (neutral)"),
            (0.5 * scale, "+1 1/s"),
            (scale, ">= +2 1/s (unstable)"),
        ] {
            let c = growth_colour(re, scale);
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(de)?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, c.filled()));
        }
        legend(&mut chart)?;
        root.present().map_err(|e| PlotError(e.to_string()))?;
    }
    Ok(buf)
}

/// The eigenvalues along the level-flight line in the complex plane, coloured by
/// airspeed (a root-locus style figure), the motor lag and the neutral altitude mode
/// included; the imaginary axis is drawn.
pub fn level_locus_svg(
    locus: &[tailsit_linear::LocusPoint],
    title: &str,
) -> Result<String, PlotError> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(de)?;
        let pts: Vec<(f64, f64, f64)> = locus
            .iter()
            .flat_map(|l| {
                l.modes.iter().flat_map(move |m| {
                    let a = (l.airspeed_m_s, m.real_1_s, m.imag_rad_s);
                    let b = (l.airspeed_m_s, m.real_1_s, -m.imag_rad_s);
                    if m.oscillatory() {
                        vec![a, b]
                    } else {
                        vec![a]
                    }
                })
            })
            .collect();
        if pts.is_empty() {
            return Err(PlotError("level-flight locus: no linearised point".into()));
        }
        let vmax = pts.iter().map(|p| p.0).fold(1e-9, f64::max);
        let x0 = pts.iter().map(|p| p.1).fold(0.0, f64::min) * 1.05 - 0.5;
        let x1 = pts.iter().map(|p| p.1).fold(0.0, f64::max) * 1.05 + 0.5;
        let y1 = pts.iter().map(|p| p.2.abs()).fold(1.0, f64::max) * 1.05;
        let mut c = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, -y1..y1)
            .map_err(de)?;
        c.configure_mesh()
            .x_desc("Re(lambda), 1/s")
            .y_desc("Im(lambda), rad/s")
            .draw()
            .map_err(de)?;
        c.draw_series(LineSeries::new(
            vec![(0.0, -y1), (0.0, y1)],
            BLACK.stroke_width(1),
        ))
        .map_err(de)?;
        let col = |v: f64| {
            let t = v / vmax;
            RGBColor(
                (40.0 + 200.0 * t) as u8,
                (60.0 + 40.0 * (1.0 - t)) as u8,
                (220.0 - 200.0 * t) as u8,
            )
        };
        c.draw_series(
            pts.iter()
                .map(|p| Cross::new((p.1, p.2), 3, col(p.0).stroke_width(1))),
        )
        .map_err(de)?;
        for v in [0.0, 0.5 * vmax, vmax] {
            let cc = col(v);
            c.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(de)?
                .label(format!("V = {v:.0} m/s"))
                .legend(move |(x, y)| Cross::new((x + 10, y), 4, cc.stroke_width(2)));
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(de)?;
        root.present().map_err(|e| PlotError(e.to_string()))?;
    }
    Ok(buf)
}

/// Writes an SVG string atomically.
pub fn write_svg(path: &Path, svg: &str) -> Result<(), PlotError> {
    crate::atomic::write_atomic(path, |w| std::io::Write::write_all(w, svg.as_bytes()))
        .map_err(|e| PlotError(e.to_string()))
}

/// Writes the envelope figure atomically.
pub fn write_trim_envelope_svg(
    path: &Path,
    grid: &GridSummary,
    title: &str,
) -> Result<(), PlotError> {
    write_svg(path, &trim_envelope_svg(grid, title)?)
}

type NodeValue = Box<dyn Fn(&tailsit_transition::solve::Node) -> f64>;

/// The transition figure of the paper (Fig. 4-6): the X-H trajectory with the pitch
/// attitude drawn as arrows every 0.1 t_f, and panels of airspeed, pitch, elevator,
/// throttle and immersed-wing angle of attack against time.
pub fn transition_svg(
    r: &tailsit_transition::TransitionResult,
    title: &str,
) -> Result<String, PlotError> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (900, 1200)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| PlotError(e.to_string()))?;
        let root = root
            .titled(title, ("sans-serif", 20))
            .map_err(|e| PlotError(e.to_string()))?;
        let (top, bottom) = root.split_vertically(420);
        let e =
            |e: plotters::drawing::DrawingAreaErrorKind<std::io::Error>| PlotError(e.to_string());
        let xs: Vec<f64> = r.nodes.iter().map(|n| n.state.x_m()).collect();
        let hs: Vec<f64> = r.nodes.iter().map(|n| n.state.h_m()).collect();
        let (x0, x1) = (
            xs.iter().cloned().fold(f64::INFINITY, f64::min),
            xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        );
        let (h0, h1) = (
            hs.iter().cloned().fold(f64::INFINITY, f64::min),
            hs.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        );
        let span = (x1 - x0).max(h1 - h0).max(1.0);
        let arrow = 0.05 * span;
        let mut chart = ChartBuilder::on(&top)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(
                (x0 - 2.0 * arrow)..(x1 + 2.0 * arrow),
                (h0 - 2.0 * arrow).min(-1.0)..(h1 + 2.0 * arrow).max(1.0),
            )
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("X, m")
            .y_desc("H, m")
            .draw()
            .map_err(e)?;
        chart
            .draw_series(LineSeries::new(
                xs.iter().cloned().zip(hs.iter().cloned()),
                BLACK.stroke_width(1),
            ))
            .map_err(e)?;
        // attitude arrows every 0.1 t_f (linear interpolation between nodes)
        for k in 0..=10 {
            let t = r.t_f_s * k as f64 / 10.0;
            let i = r
                .nodes
                .partition_point(|n| n.time_s < t)
                .clamp(1, r.nodes.len() - 1);
            let (a, b) = (&r.nodes[i - 1], &r.nodes[i]);
            let w = if b.time_s > a.time_s {
                ((t - a.time_s) / (b.time_s - a.time_s)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let lerp = |p: f64, q: f64| p + w * (q - p);
            let (x, h, th) = (
                lerp(a.state.x_m(), b.state.x_m()),
                lerp(a.state.h_m(), b.state.h_m()),
                lerp(a.state.theta_rad(), b.state.theta_rad()),
            );
            let tip = (x + arrow * th.cos(), h + arrow * th.sin());
            let back = th + std::f64::consts::PI;
            let hw = 0.35 * arrow;
            let wing1 = (
                tip.0 + hw * (back + 0.4).cos(),
                tip.1 + hw * (back + 0.4).sin(),
            );
            let wing2 = (
                tip.0 + hw * (back - 0.4).cos(),
                tip.1 + hw * (back - 0.4).sin(),
            );
            let col = RGBColor(200, 40, 40);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x, h), tip],
                    col.stroke_width(2),
                )))
                .map_err(e)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![wing1, tip, wing2],
                    col.stroke_width(2),
                )))
                .map_err(e)?;
        }
        let panels = bottom.split_evenly((5, 1));
        let series: [(&str, NodeValue); 5] = [
            ("airspeed, m/s", Box::new(|n| n.state.airspeed_m_s())),
            (
                "pitch theta, deg",
                Box::new(|n| n.state.theta_rad().to_degrees()),
            ),
            (
                "elevator, deg",
                Box::new(|n| n.control.elevator_rad().to_degrees()),
            ),
            ("throttle, V", Box::new(|n| n.control.throttle_v())),
            (
                "immersed-wing alpha, deg",
                Box::new(|n| n.diag.alpha_wing_immersed_rad.to_degrees()),
            ),
        ];
        for (area, (label, f)) in panels.iter().zip(series.iter()) {
            let ys: Vec<f64> = r.nodes.iter().map(f).collect();
            let (lo, hi) = (
                ys.iter().cloned().fold(f64::INFINITY, f64::min),
                ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            );
            let pad = ((hi - lo) * 0.1).max(0.5);
            let mut c = ChartBuilder::on(area)
                .margin(6)
                .x_label_area_size(25)
                .y_label_area_size(50)
                .build_cartesian_2d(0.0..r.t_f_s.max(1e-3), (lo - pad)..(hi + pad))
                .map_err(e)?;
            c.configure_mesh()
                .y_desc(*label)
                .x_desc("time, s")
                .label_style(("sans-serif", 10))
                .draw()
                .map_err(e)?;
            c.draw_series(LineSeries::new(
                r.nodes.iter().map(|n| n.time_s).zip(ys.iter().cloned()),
                RGBColor(30, 60, 160).stroke_width(2),
            ))
            .map_err(e)?;
        }
        root.present().map_err(|e| PlotError(e.to_string()))?;
    }
    Ok(buf)
}

/// A line chart of named series (x, y) with a legend, as SVG text.
pub fn line_chart(
    title: &str,
    xdesc: &str,
    ydesc: &str,
    series: &[(String, Vec<(f64, f64)>)],
    legend: SeriesLabelPosition,
) -> Result<String, String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (800, 450)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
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
            .map_err(|e| e.to_string())?;
        c.configure_mesh()
            .x_desc(xdesc)
            .y_desc(ydesc)
            .draw()
            .map_err(|e| e.to_string())?;
        for (i, (label, pts)) in series.iter().enumerate() {
            let col = Palette99::pick(i).to_rgba();
            c.draw_series(LineSeries::new(pts.iter().copied(), col.stroke_width(2)))
                .map_err(|e| e.to_string())?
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
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(buf)
}

/// One panel of [`panels_svg`]: its y label and named series of (x, y).
pub type Panel = (String, Vec<(String, Vec<(f64, f64)>)>);

/// Panels stacked over a shared x axis, each with its own y range and legend.
pub fn panels_svg(title: &str, x_desc: &str, panels: &[Panel]) -> Result<String, PlotError> {
    let mut buf = String::new();
    {
        let h = 60 + 230 * panels.len() as u32;
        let root = SVGBackend::with_string(&mut buf, (900, h)).into_drawing_area();
        root.fill(&WHITE).map_err(de)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(de)?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        let all: Vec<f64> = panels
            .iter()
            .flat_map(|p| p.1.iter().flat_map(|s| s.1.iter().map(|q| q.0)))
            .filter(|x| x.is_finite())
            .collect();
        let x0 = all.iter().copied().fold(f64::INFINITY, f64::min);
        let x1 = all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !(x1 > x0) {
            return Err(PlotError(format!("{title}: nothing to plot")));
        }
        for (area, (ydesc, series)) in areas.iter().zip(panels) {
            let ys: Vec<f64> = series
                .iter()
                .flat_map(|s| s.1.iter().map(|q| q.1))
                .filter(|y| y.is_finite())
                .collect();
            let y0 = ys.iter().copied().fold(f64::INFINITY, f64::min);
            let y1 = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let (y0, y1) = if y1 > y0 {
                (y0, y1)
            } else {
                (y0 - 1.0, y0 + 1.0)
            };
            let pad = 0.08 * (y1 - y0);
            let mut c = ChartBuilder::on(area)
                .margin(8)
                .x_label_area_size(30)
                .y_label_area_size(60)
                .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
                .map_err(de)?;
            c.configure_mesh()
                .x_desc(x_desc)
                .y_desc(ydesc.as_str())
                .draw()
                .map_err(de)?;
            for (i, (label, pts)) in series.iter().enumerate() {
                let col = Palette99::pick(i).to_rgba();
                let style = if label.contains("reference") {
                    col.stroke_width(1)
                } else {
                    col.stroke_width(2)
                };
                c.draw_series(LineSeries::new(pts.iter().copied(), style))
                    .map_err(de)?
                    .label(label.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                    });
            }
            c.configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .draw()
                .map_err(de)?;
        }
        root.present().map_err(|e| PlotError(e.to_string()))?;
    }
    Ok(buf)
}

/// Hover and vertical descent over a point in a steady headwind: one row per
/// configuration and descent rate, each headwind step green where the trim is feasible
/// and red where not.
pub fn wind_limits_svg(
    rows: &[(String, Vec<tailsit_trim::WindLimit>)],
    title: &str,
) -> Result<String, PlotError> {
    let mut buf = String::new();
    {
        let labels: Vec<String> = rows
            .iter()
            .flat_map(|(cfg, lims)| {
                lims.iter().map(move |l| {
                    if l.descent_rate_m_s == 0.0 {
                        format!("{cfg}: hover")
                    } else {
                        format!("{cfg}: descent {} m/s", l.descent_rate_m_s)
                    }
                })
            })
            .collect();
        let n = labels.len().max(1);
        let wmax = rows
            .iter()
            .flat_map(|r| {
                r.1.iter()
                    .flat_map(|l| l.points.iter().map(|p| p.headwind_m_s))
            })
            .fold(1.0, f64::max);
        let step = rows
            .iter()
            .flat_map(|r| r.1.iter())
            .find_map(|l| {
                (l.points.len() > 1).then(|| l.points[1].headwind_m_s - l.points[0].headwind_m_s)
            })
            .unwrap_or(1.0);
        let root =
            SVGBackend::with_string(&mut buf, (900, 120 + 28 * n as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(de)?;
        let mut c = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(10)
            .build_cartesian_2d(-0.5 * step..wmax * 1.45 + 0.5 * step, 0.0..n as f64)
            .map_err(de)?;
        c.configure_mesh()
            .disable_y_mesh()
            .y_labels(0)
            .x_desc("steady headwind, m/s (green: feasible, red: not)")
            .draw()
            .map_err(de)?;
        c.draw_series(labels.iter().enumerate().map(|(i, l)| {
            Text::new(
                l.clone(),
                (wmax + step, (n - 1 - i) as f64 + 0.65),
                ("sans-serif", 13),
            )
        }))
        .map_err(de)?;
        let mut row = 0usize;
        for (_, lims) in rows {
            for l in lims {
                let y0 = (n - 1 - row) as f64 + 0.15;
                let y1 = y0 + 0.7;
                c.draw_series(l.points.iter().map(|p| {
                    let col = if p.feasible {
                        RGBColor(120, 200, 120)
                    } else {
                        RGBColor(220, 90, 80)
                    };
                    Rectangle::new(
                        [
                            (p.headwind_m_s - 0.45 * step, y0),
                            (p.headwind_m_s + 0.45 * step, y1),
                        ],
                        col.filled(),
                    )
                }))
                .map_err(de)?;
                row += 1;
            }
        }
        root.present().map_err(|e| PlotError(e.to_string()))?;
    }
    Ok(buf)
}

/// A closed-loop flight: airspeed, altitude and pitch against their references, the
/// controls and the wind, against time.
pub fn flight_svg(samples: &[tailsit_fly::FlySample], title: &str) -> Result<String, PlotError> {
    let t = |f: &dyn Fn(&tailsit_fly::FlySample) -> f64| -> Vec<(f64, f64)> {
        samples.iter().map(|s| (s.time_s, f(s))).collect()
    };
    let panels: Vec<Panel> = vec![
        (
            "airspeed, m/s".into(),
            vec![
                ("flown".into(), t(&|s| s.state.airspeed_m_s())),
                ("reference".into(), t(&|s| s.reference.airspeed_m_s())),
            ],
        ),
        (
            "altitude, m".into(),
            vec![
                ("flown".into(), t(&|s| s.state.h_m())),
                ("reference".into(), t(&|s| s.reference.h_m())),
            ],
        ),
        (
            "pitch, deg".into(),
            vec![
                ("flown".into(), t(&|s| s.state.theta_rad().to_degrees())),
                (
                    "reference".into(),
                    t(&|s| s.reference.theta_rad().to_degrees()),
                ),
            ],
        ),
        (
            "controls".into(),
            vec![
                (
                    "elevator, deg".into(),
                    t(&|s| s.control.elevator_rad().to_degrees()),
                ),
                ("throttle, V".into(), t(&|s| s.control.throttle_v())),
            ],
        ),
        (
            "wind, m/s".into(),
            vec![
                ("along X".into(), t(&|s| s.wind_m_s[0])),
                ("up".into(), t(&|s| s.wind_m_s[1])),
            ],
        ),
    ];
    panels_svg(title, "time, s", &panels)
}

/// A study's scatter figure for one finding: each valid variant at its value of one
/// parameter (x) and its verdict (y: not reproduced 0, partly 0.5, reproduced 1, spread
/// a little by the variant's index so that equal points stay visible).
pub fn study_scatter_svg(
    rows: &[tailsit_study::Row],
    finding: usize,
    parameter: &str,
    title: &str,
) -> Result<String, PlotError> {
    let key = format!("finding{finding}");
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.status == "ok")
        .filter_map(|r| {
            let x = *r.parameters.get(parameter)?;
            let y = match r.verdicts.get(&key)?.as_str() {
                "reproduced" => 1.0,
                "partly" => 0.5,
                _ => 0.0,
            };
            // a deterministic spread of +-0.12 from the index
            let j = ((r.index as f64 * 0.618_033_988_749_895).fract() - 0.5) * 0.24;
            Some((x, y + j))
        })
        .collect();
    if pts.is_empty() {
        return Err(PlotError(format!("{title}: no variant judged")));
    }
    let x0 = pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let x1 = pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    let pad = 0.03 * (x1 - x0).max(1e-9);
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (700, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(de)?;
        let mut c = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(110)
            .build_cartesian_2d((x0 - pad)..(x1 + pad), -0.2..1.2)
            .map_err(de)?;
        c.configure_mesh()
            .x_desc(parameter)
            .y_labels(3)
            .y_label_formatter(&|y: &f64| {
                if (*y - 1.0).abs() < 0.01 {
                    "reproduced".into()
                } else if (*y - 0.5).abs() < 0.01 {
                    "partly".into()
                } else if y.abs() < 0.01 {
                    "not reproduced".into()
                } else {
                    String::new()
                }
            })
            .draw()
            .map_err(de)?;
        c.draw_series(
            pts.iter()
                .map(|p| Circle::new(*p, 3, RGBColor(40, 90, 180).filled())),
        )
        .map_err(de)?;
        root.present().map_err(|e| PlotError(e.to_string()))?;
    }
    Ok(buf)
}

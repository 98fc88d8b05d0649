//! The trim-envelope figure of the paper (Fig. 2 and 3): a polar plot with the
//! airspeed V as the radius and the flight-path angle gamma as the angle, light
//! contours of the trimmed pitch attitude theta, and the constraint lines.
use plotters::prelude::*;
use std::path::Path;
use tailsit_trim::constraints::ConstraintKind;
use tailsit_trim::grid::TrimGrid;

/// Errors of the plotting code.
#[derive(Debug, thiserror::Error)]
#[error("plot: {0}")]
pub struct PlotError(pub String);

fn polar(v: f64, g_deg: f64) -> (f64, f64) {
    let g = g_deg.to_radians();
    (v * g.cos(), v * g.sin())
}

/// Renders the envelope figure into an SVG string.
pub fn trim_envelope_svg(grid: &TrimGrid, title: &str) -> Result<String, PlotError> {
    let mut buf = String::new();
    {
        let vmax = grid.settings.airspeed_m_s[1].max(1.0);
        let root = SVGBackend::with_string(&mut buf, (760, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| PlotError(e.to_string()))?;
        let pad = 0.08 * vmax;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(-pad..vmax + pad, -(vmax + pad)..vmax + pad)
            .map_err(|e| PlotError(e.to_string()))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("V cos(gamma), m/s (horizontal)")
            .y_desc("V sin(gamma), m/s (vertical)")
            .draw()
            .map_err(|e| PlotError(e.to_string()))?;
        let e =
            |e: plotters::drawing::DrawingAreaErrorKind<std::io::Error>| PlotError(e.to_string());
        // feasible points
        let feas: Vec<(f64, f64)> = grid
            .points
            .iter()
            .filter(|p| p.feasible())
            .map(|p| polar(p.trim.airspeed_m_s, p.trim.gamma_rad.to_degrees()))
            .collect();
        chart
            .draw_series(
                feas.iter()
                    .map(|p| Circle::new(*p, 1, RGBColor(200, 235, 200).filled())),
            )
            .map_err(e)?;
        // polar grid
        let grey = RGBColor(200, 200, 200);
        let step = if vmax > 12.0 { 5.0 } else { 2.0 };
        let mut r = step;
        while r <= vmax + 1e-9 {
            let arc: Vec<(f64, f64)> = (0..=180).map(|k| polar(r, -90.0 + k as f64)).collect();
            chart
                .draw_series(LineSeries::new(arc, grey.stroke_width(1)))
                .map_err(e)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{r} m/s"),
                    polar(r, -2.0),
                    ("sans-serif", 11)
                        .into_font()
                        .color(&RGBColor(120, 120, 120)),
                )))
                .map_err(e)?;
            r += step;
        }
        for g in (-90..=90).step_by(30) {
            chart
                .draw_series(LineSeries::new(
                    vec![(0.0, 0.0), polar(vmax, g as f64)],
                    grey.stroke_width(1),
                ))
                .map_err(e)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{g} deg"),
                    polar(vmax + 0.4 * pad, g as f64),
                    ("sans-serif", 11),
                )))
                .map_err(e)?;
        }
        // theta contours
        let light = RGBColor(150, 170, 220);
        for th in (-30..=90).step_by(10) {
            let segs = grid.contour(
                |p| {
                    if p.trim.converged() && !p.trim.hover {
                        p.trim.state.theta_rad().to_degrees()
                    } else {
                        f64::NAN
                    }
                },
                th as f64,
            );
            chart
                .draw_series(segs.iter().map(|s| {
                    PathElement::new(
                        vec![polar(s[0].0, s[0].1), polar(s[1].0, s[1].1)],
                        light.stroke_width(1),
                    )
                }))
                .map_err(e)?;
            if let Some(s) = segs.iter().max_by(|a, b| a[0].0.total_cmp(&b[0].0)) {
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{th}"),
                        polar(s[0].0, s[0].1),
                        ("sans-serif", 10).into_font().color(&light),
                    )))
                    .map_err(e)?;
            }
        }
        // constraint lines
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
        for (k, col, w, label) in lines {
            let segs = grid.constraint_line(k);
            chart
                .draw_series(segs.iter().map(|s| {
                    PathElement::new(
                        vec![polar(s[0].0, s[0].1), polar(s[1].0, s[1].1)],
                        col.stroke_width(w),
                    )
                }))
                .map_err(e)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(w))
                });
        }
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(e)?
            .label("feasible trim")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, RGBColor(160, 215, 160).filled()));
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
            .map_err(e)?
            .label("trimmed pitch attitude theta, deg")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], light.stroke_width(1))
            });
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
        root.present().map_err(|e| PlotError(e.to_string()))?;
    }
    Ok(buf)
}

/// Writes the envelope figure atomically.
pub fn write_trim_envelope_svg(path: &Path, grid: &TrimGrid, title: &str) -> Result<(), PlotError> {
    let svg = trim_envelope_svg(grid, title)?;
    crate::atomic::write_atomic(path, |w| std::io::Write::write_all(w, svg.as_bytes()))
        .map_err(|e| PlotError(e.to_string()))
}

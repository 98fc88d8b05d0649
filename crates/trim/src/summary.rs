//! What is kept of a grid when its rows are streamed to a file: the envelope, the
//! counts, the constraint lines, the pitch-attitude contours and a decimated set of
//! feasible points for the figure. It is built row by row ([`GridSummary::push_row`])
//! and needs only the previous row, so its size grows with the grid's perimeter
//! (the contour lines), never with its area.
use crate::constraints::ConstraintKind;
use crate::grid::{
    constraint_value, contour_between_rows, envelope_row, level_column, EnvelopeRow, GridError,
    GridPoint, GridSettings, TrimGrid,
};

/// A line segment in (airspeed m/s, flight-path angle deg).
pub type Segment = [(f64, f64); 2];

/// Pitch-attitude contour levels drawn on the envelope figure, deg.
pub const THETA_LEVELS_DEG: [f64; 13] = [
    -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0,
];

/// Largest number of airspeeds and flight-path angles kept in the feasible-point sample.
const SAMPLE_MAX: (usize, usize) = (100, 200);

/// Row-by-row summary of a trim grid.
#[derive(Debug, Clone)]
pub struct GridSummary {
    /// Settings of the grid.
    pub settings: GridSettings,
    /// Envelope per airspeed, in airspeed order.
    pub envelope: Vec<EnvelopeRow>,
    /// Points seen.
    pub points: usize,
    /// Converged points.
    pub converged: usize,
    /// Feasible points.
    pub feasible: usize,
    /// Zero-margin lines of every constraint, in [`ConstraintKind::ALL`] order.
    pub constraint_lines: Vec<(ConstraintKind, Vec<Segment>)>,
    /// Contours of the trimmed pitch attitude at [`THETA_LEVELS_DEG`] (hover excluded).
    pub theta_contours: Vec<(f64, Vec<Segment>)>,
    /// Feasible points on a lattice of at most 100 x 200, as (V m/s, gamma deg).
    pub feasible_sample: Vec<(f64, f64)>,
    stride: (usize, usize),
    j0: usize,
    prev: Option<Vec<GridPoint>>,
}

fn theta_value(p: &GridPoint) -> f64 {
    if p.trim.converged() && !p.trim.hover {
        p.trim.state.theta_rad().to_degrees()
    } else {
        f64::NAN
    }
}

impl GridSummary {
    /// An empty summary for a grid with these settings.
    pub fn new(settings: &GridSettings) -> Self {
        let (nv, ng) = (settings.n_airspeed(), settings.n_gamma());
        GridSummary {
            settings: *settings,
            envelope: Vec::with_capacity(nv),
            points: 0,
            converged: 0,
            feasible: 0,
            constraint_lines: ConstraintKind::ALL.iter().map(|k| (*k, vec![])).collect(),
            theta_contours: THETA_LEVELS_DEG.iter().map(|t| (*t, vec![])).collect(),
            feasible_sample: vec![],
            stride: (
                nv.div_ceil(SAMPLE_MAX.0).max(1),
                ng.div_ceil(SAMPLE_MAX.1).max(1),
            ),
            j0: level_column(settings),
            prev: None,
        }
    }

    /// Adds row `i`; rows must come in airspeed order, each with every gamma.
    pub fn push_row(&mut self, i: usize, row: &[GridPoint]) -> Result<(), GridError> {
        let s = self.settings;
        if i != self.envelope.len() || row.len() != s.n_gamma() || i >= s.n_airspeed() {
            return Err(GridError::Output(format!(
                "grid summary: got row {i} with {} points, expected row {} with {}",
                row.len(),
                self.envelope.len(),
                s.n_gamma()
            )));
        }
        self.envelope.push(envelope_row(&s, self.j0, i, row));
        self.points += row.len();
        self.converged += row.iter().filter(|p| p.trim.converged()).count();
        self.feasible += row.iter().filter(|p| p.feasible()).count();
        if i.is_multiple_of(self.stride.0) {
            for (j, p) in row.iter().enumerate().step_by(self.stride.1) {
                if p.feasible() {
                    self.feasible_sample.push((s.airspeed(i), s.gamma(j)));
                }
            }
        }
        if let Some(prev) = &self.prev {
            for (k, segs) in self.constraint_lines.iter_mut() {
                let k = *k;
                contour_between_rows(&s, i - 1, prev, row, &|p| constraint_value(p, k), 0.0, segs);
            }
            for (level, segs) in self.theta_contours.iter_mut() {
                contour_between_rows(&s, i - 1, prev, row, &theta_value, *level, segs);
            }
        }
        match &mut self.prev {
            Some(p) => p.copy_from_slice(row),
            None => self.prev = Some(row.to_vec()),
        }
        Ok(())
    }

    /// The summary of a grid in memory.
    pub fn from_grid(grid: &TrimGrid) -> Self {
        let mut s = GridSummary::new(&grid.settings);
        for i in 0..grid.settings.n_airspeed() {
            // rows of a solved grid are complete and in order
            let _ = s.push_row(i, grid.row(i));
        }
        s
    }

    /// Whether every row has been seen.
    pub fn complete(&self) -> bool {
        self.envelope.len() == self.settings.n_airspeed()
    }

    /// Zero-margin line of one constraint.
    pub fn constraint_line(&self, k: ConstraintKind) -> &[Segment] {
        self.constraint_lines
            .iter()
            .find(|(c, _)| *c == k)
            .map(|(_, s)| s.as_slice())
            .unwrap_or(&[])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tailsit_dynamics::Vehicle;

    #[test]
    fn streamed_summary_matches_the_grid_in_memory() {
        let v = Vehicle::reference(Default::default()).unwrap();
        let s = GridSettings {
            airspeed_m_s: [0.0, 14.0],
            airspeed_step_m_s: 1.0,
            gamma_step_deg: 3.0,
            ..GridSettings::default()
        };
        let grid = TrimGrid::solve(&v, &s).unwrap();
        let mut streamed = GridSummary::new(&s);
        let mut rows = 0;
        TrimGrid::solve_streaming(&v, &s, Default::default(), 3, &mut |i, r| {
            // Debug strings compare NaN margins too (bit-identical rows)
            assert!(
                format!("{r:?}") == format!("{:?}", grid.row(i)),
                "row {i} differs when streamed"
            );
            rows += 1;
            streamed.push_row(i, r)
        })
        .unwrap();
        assert_eq!(rows, s.n_airspeed());
        let whole = GridSummary::from_grid(&grid);
        assert!(streamed.complete());
        assert_eq!(streamed.converged, whole.converged);
        assert_eq!(streamed.feasible, whole.feasible);
        assert!(whole.feasible > 0);
        for k in ConstraintKind::ALL {
            assert!(streamed.constraint_line(k) == grid.constraint_line(k).as_slice());
        }
        assert!(!grid
            .constraint_line(ConstraintKind::ImmersedWingStall)
            .is_empty());
        assert_eq!(
            format!("{:?}", streamed.envelope),
            format!("{:?}", grid.envelope())
        );
    }

    #[test]
    fn rows_out_of_order_are_refused() {
        let s = GridSettings::default();
        let mut sum = GridSummary::new(&s);
        let v = Vehicle::reference(Default::default()).unwrap();
        let p =
            crate::solver::solve_trim(&v, 0.0, 0.0, crate::solver::default_guess(&v, 0.0), &s.trim);
        let gp = GridPoint {
            trim: p,
            margins: crate::Margins::at(&v, &p),
        };
        let row = vec![gp; s.n_gamma()];
        assert!(sum.push_row(1, &row).is_err());
        assert!(sum.push_row(0, &row[1..]).is_err());
        assert!(sum.push_row(0, &row).is_ok());
    }

    #[test]
    fn cancelled_run_stops_with_cancelled() {
        let v = Vehicle::reference(Default::default()).unwrap();
        let stop = std::sync::atomic::AtomicBool::new(false);
        let ctl = crate::grid::RunControl {
            progress: &|n| {
                if n >= 2 {
                    stop.store(true, std::sync::atomic::Ordering::Relaxed)
                }
            },
            cancel: Some(&stop),
        };
        let mut seen = 0;
        let r = TrimGrid::solve_streaming(&v, &GridSettings::default(), ctl, 4, &mut |_, _| {
            seen += 1;
            Ok(())
        });
        assert!(matches!(r, Err(GridError::Cancelled)), "{r:?}");
        assert!(seen < GridSettings::default().n_airspeed());
    }
}

//! The findings table: the paper's eight findings, each judged by the library
//! function that owns its rule (`tailsit_trim::findings` for 1-5,
//! `tailsit_transition::findings` for 6-8) on this run's results.
use tailsit_transition::findings as tf;
use tailsit_transition::TransitionResult;
use tailsit_trim::findings::{self as trf, Judged, PAPER};
use tailsit_trim::grid::TrimGrid;

/// Verdict on one finding in a report: the library's verdict, or a failed stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Judged by the library's rule.
    Judged(trf::Verdict),
    /// The stage that measures it failed.
    Failed,
}

impl Verdict {
    /// The verdict as written in the report.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Judged(v) => v.text(),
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

pub(crate) fn evaluate(
    grids: &[Option<TrimGrid>],
    outbound: Option<&TransitionResult>,
    inbound: Option<&TransitionResult>,
    flat: &[Option<Result<TransitionResult, String>>],
) -> Vec<Finding> {
    let row = |n: usize, j: Option<Judged>| match j {
        Some(j) => Finding {
            number: n,
            paper: PAPER[n - 1],
            measured: j.measured,
            verdict: Verdict::Judged(j.verdict),
        },
        None => Finding {
            number: n,
            paper: PAPER[n - 1],
            measured: "its stage failed (see the stages)".into(),
            verdict: Verdict::Failed,
        },
    };
    let g = match grids {
        [Some(c), Some(fl), Some(sl), Some(fs)] => Some((c, fl, sl, fs)),
        _ => None,
    };
    fn case(r: &Result<TransitionResult, String>) -> Result<&TransitionResult, &str> {
        r.as_ref().map_err(|e| e.as_str())
    }
    let flat4 = match flat {
        [Some(a), Some(b), Some(c), Some(d)] => Some([case(a), case(b), case(c), case(d)]),
        _ => None,
    };
    vec![
        row(1, g.map(|g| trf::finding1_continuous_from_hover(g.0))),
        row(2, g.map(|g| trf::finding2_stall_band(g.0))),
        row(3, g.map(|g| trf::finding3_flaps_small(g.0, g.1, g.2))),
        row(4, g.map(|g| trf::finding4_slats_descent(g.2, g.3))),
        row(
            5,
            g.map(|g| trf::finding5_flaps_slats_like_slats(g.0, g.2, g.3)),
        ),
        row(6, outbound.map(tf::finding6_outbound_level)),
        row(7, inbound.map(tf::finding7_inbound_climbs)),
        row(
            8,
            flat4
                .zip(inbound)
                .map(|(f, fast)| tf::finding8_flat_inbound(f, fast)),
        ),
    ]
}

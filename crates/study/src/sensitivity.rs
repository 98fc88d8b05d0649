//! Which findings hold across a study, and what they are sensitive to.
//!
//! Per finding: the fractions of valid variants with each verdict, and the Spearman
//! rank correlation of every parameter with the verdict's score (reproduced 1, partly
//! 0.5, not 0; ties take average ranks), ranked by magnitude. A correlation near 0
//! says the finding does not depend on that parameter over the studied range.
use crate::analyse::Row;
use serde::Serialize;

/// One finding across a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FindingSensitivity {
    /// Finding number.
    pub finding: usize,
    /// Variants judged.
    pub judged: usize,
    /// Fractions reproduced, partly, not.
    pub fractions: [f64; 3],
    /// (parameter, Spearman rho), largest |rho| first (NaN where the score is constant).
    pub ranked: Vec<(String, f64)>,
}

fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|a, b| x[*a].total_cmp(&x[*b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]] == x[idx[i]] {
            j += 1;
        }
        let avg = 0.5 * (i + j) as f64 + 1.0;
        for k in i..=j {
            r[idx[k]] = avg;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation (NaN if either side is constant).
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let (rx, ry) = (ranks(x), ranks(y));
    let n = rx.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    if sxx == 0.0 || syy == 0.0 {
        f64::NAN
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

/// The sensitivity of every judged finding.
pub fn sensitivity(rows: &[Row], parameters: &[String]) -> Vec<FindingSensitivity> {
    let ok: Vec<&Row> = rows.iter().filter(|r| r.status == "ok").collect();
    (1..=8)
        .filter_map(|k| {
            let key = format!("finding{k}");
            let judged: Vec<(&Row, f64)> = ok
                .iter()
                .filter_map(|r| {
                    r.verdicts.get(&key).map(|v| {
                        let s = match v.as_str() {
                            "reproduced" => 1.0,
                            "partly" => 0.5,
                            _ => 0.0,
                        };
                        (*r, s)
                    })
                })
                .collect();
            if judged.is_empty() {
                return None;
            }
            let n = judged.len() as f64;
            let frac = |s: f64| judged.iter().filter(|j| j.1 == s).count() as f64 / n;
            let score: Vec<f64> = judged.iter().map(|j| j.1).collect();
            let mut ranked: Vec<(String, f64)> = parameters
                .iter()
                .map(|p| {
                    let x: Vec<f64> = judged
                        .iter()
                        .map(|j| j.0.parameters.get(p).copied().unwrap_or(f64::NAN))
                        .collect();
                    (p.clone(), spearman(&x, &score))
                })
                .collect();
            ranked.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
            Some(FindingSensitivity {
                finding: k,
                judged: judged.len(),
                fractions: [frac(1.0), frac(0.5), frac(0.0)],
                ranked,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn spearman_of_known_orders() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert!((spearman(&x, &[2.0, 4.0, 6.0, 8.0, 10.0]) - 1.0).abs() < 1e-12);
        assert!((spearman(&x, &[5.0, 4.0, 3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
        // ties take average ranks: x vs a step (0,0,1,1,1): rho = 0.866
        let r = spearman(&x, &[0.0, 0.0, 1.0, 1.0, 1.0]);
        assert!((r - 0.866_025_403_784_438_6).abs() < 1e-12, "{r}");
        assert!(spearman(&x, &[1.0; 5]).is_nan());
    }
}

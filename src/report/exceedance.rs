//! Exceedance probabilities $P\[Y > y_0\]$ per group with 95% intervals, and how the
//! estimate converges as samples accumulate (in sample order).

use super::intervals::{Z95, clopper_pearson, wilson};
use super::study_data::{Group, StudyData};

/// A threshold on an output: the event is `output > value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Threshold {
    /// Output name.
    pub output: String,
    /// Threshold value.
    pub value: f64,
}

impl Threshold {
    /// Parse `output=value` (as given to `--threshold`).
    pub fn parse(text: &str) -> Result<Self, String> {
        let (name, value) = text
            .split_once('=')
            .ok_or_else(|| format!("--threshold '{text}': expected OUTPUT=VALUE, e.g. ratio_h1=0.5"))?;
        let value: f64 =
            value.trim().parse().map_err(|_| format!("--threshold '{text}': `{}` is not a number", value.trim()))?;
        if !value.is_finite() {
            return Err(format!("--threshold '{text}': the value must be finite"));
        }
        Ok(Self { output: name.trim().to_string(), value })
    }
}

/// The estimate of one exceedance probability.
#[derive(Debug, Clone, PartialEq)]
pub struct Exceedance {
    /// The event.
    pub threshold: Threshold,
    /// Group label.
    pub group: String,
    /// Ok samples counted.
    pub trials: u64,
    /// Samples above the threshold.
    pub exceed: u64,
    /// $k/n$.
    pub estimate: f64,
    /// Wilson 95% interval.
    pub wilson: (f64, f64),
    /// Clopper–Pearson 95% interval.
    pub clopper_pearson: (f64, f64),
}

fn estimate(threshold: &Threshold, group: &str, values: &[f64]) -> Exceedance {
    let trials = values.len() as u64;
    let exceed = values.iter().filter(|&&v| v > threshold.value).count() as u64;
    Exceedance {
        threshold: threshold.clone(),
        group: group.to_string(),
        trials,
        exceed,
        estimate: if trials > 0 { exceed as f64 / trials as f64 } else { f64::NAN },
        wilson: wilson(exceed, trials, Z95),
        clopper_pearson: clopper_pearson(exceed, trials, 0.95),
    }
}

/// Ok values of `output` over `rows` (restricted to independent draws).
fn values(data: &StudyData, output: &str, rows: &[usize]) -> Vec<f64> {
    let column = data.output(output).unwrap_or_default();
    rows.iter().filter(|&&i| data.is_independent(i)).filter_map(|&i| column[i]).collect()
}

/// Every threshold in every group (and over all samples when there are several groups).
pub fn exceedances(data: &StudyData, thresholds: &[Threshold], groups: &[Group]) -> Vec<Exceedance> {
    let all: Vec<usize> = (0..data.rows.len()).collect();
    let mut out = Vec::new();
    for threshold in thresholds {
        if groups.len() > 1 {
            out.push(estimate(threshold, "all samples", &values(data, &threshold.output, &all)));
        }
        for group in groups {
            out.push(estimate(threshold, &group.label(), &values(data, &threshold.output, &group.rows)));
        }
    }
    out
}

/// Estimate and Wilson interval after the first $n$ ok samples of `rows`, for
/// $n = 16, 32, 64, \dots$ and all.
pub fn convergence(data: &StudyData, threshold: &Threshold, rows: &[usize]) -> Vec<(u64, f64, f64, f64)> {
    let v = values(data, &threshold.output, rows);
    let mut sizes: Vec<usize> =
        std::iter::successors(Some(16usize), |n| n.checked_mul(2)).take_while(|&n| n < v.len()).collect();
    sizes.push(v.len());
    sizes
        .into_iter()
        .filter(|&n| n > 0)
        .map(|n| {
            let e = estimate(threshold, "", &v[..n]);
            (n as u64, e.estimate, e.wilson.0, e.wilson.1)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_parse() {
        assert_eq!(Threshold::parse("ratio_h1=0.5").unwrap(), Threshold { output: "ratio_h1".into(), value: 0.5 });
        assert!(Threshold::parse("ratio_h1").is_err());
        assert!(Threshold::parse("ratio_h1=abc").is_err());
        assert!(Threshold::parse("ratio_h1=inf").is_err());
    }

    #[test]
    fn counts_strict_exceedance() {
        let t = Threshold { output: "y".into(), value: 1.0 };
        let e = estimate(&t, "g", &[0.5, 1.0, 1.5, 2.0]);
        assert_eq!((e.trials, e.exceed), (4, 2));
        assert_eq!(e.estimate, 0.5);
        assert!(e.wilson.0 < 0.5 && e.wilson.1 > 0.5);
    }
}

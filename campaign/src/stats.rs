//! Statistics of a campaign's rows: per metric and arm the distribution over the `ok` runs (median,
//! quartiles, worst = largest, mean), and for each arm after the first the *paired* difference
//! arm − first arm over the samples where both runs are ok: mean with a 95 % percentile-bootstrap
//! confidence interval, median, median relative difference, and the share of samples where each wins
//! (lower is better for every metric).
//!
//! Quantiles are the linear interpolation between order statistics (Hyndman & Fan type 7, numpy's
//! default). The bootstrap resamples the n paired differences with replacement [`BOOTSTRAP_RESAMPLES`]
//! times (ChaCha8 seeded from the campaign seed, the metric and the arm: the same rows give the same
//! intervals) and takes the 2.5 % and 97.5 % quantiles of the resampled means.

// 30 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::file::Campaign;
use crate::results::{RunRow, Status};

pub const BOOTSTRAP_RESAMPLES: usize = 4000;

/// Quantile p in [0, 1] of sorted data (type 7); NaN for no data.
pub fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * p;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

fn sorted(values: &[f64]) -> Vec<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v
}

fn mean(values: &[f64]) -> f64 {
    if values.is_empty() {
        f64::NAN
    } else {
        values.iter().sum::<f64>() / values.len() as f64
    }
}

/// The 95 % percentile-bootstrap interval of the mean.
pub fn bootstrap_mean_ci(values: &[f64], resamples: usize, seed: u64) -> (f64, f64) {
    if values.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = values.len();
    let mut means: Vec<f64> = (0..resamples)
        .map(|_| {
            let mut sum = 0.0;
            for _ in 0..n {
                sum += values[rng.random_range(0..n)];
            }
            sum / n as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    (
        quantile_sorted(&means, 0.025),
        quantile_sorted(&means, 0.975),
    )
}

/// One arm's distribution of one metric over its ok runs.
#[derive(Debug, Clone, Serialize)]
pub struct ArmStats {
    pub arm: String,
    pub n: usize,
    pub median: f64,
    pub q25: f64,
    pub q75: f64,
    /// The largest value (every metric: lower is better).
    pub worst: f64,
    pub mean: f64,
}

/// Arm − first arm, paired by sample.
#[derive(Debug, Clone, Serialize)]
pub struct PairedStats {
    /// "ABSTSMC − BSTSMC".
    pub comparison: String,
    pub n: usize,
    pub mean: f64,
    pub ci_low: f64,
    pub ci_high: f64,
    pub median: f64,
    /// Median of (arm − first) / first × 100 over the pairs with first ≠ 0.
    pub median_relative_percent: f64,
    /// Share of pairs where this arm is lower (better), higher, equal.
    pub wins: f64,
    pub losses: f64,
    pub ties: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct MetricStats {
    pub metric: String,
    pub arms: Vec<ArmStats>,
    pub paired: Vec<PairedStats>,
}

#[derive(Debug, Clone, Serialize)]
pub struct ArmCounts {
    pub arm: String,
    pub runs: usize,
    pub ok: usize,
    pub error: usize,
    pub diverged: usize,
}

/// Everything summary.md and summary.json say.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub campaign: String,
    pub runs: usize,
    pub samples: usize,
    pub bootstrap_resamples: usize,
    pub counts: Vec<ArmCounts>,
    pub metrics: Vec<MetricStats>,
}

/// The values of metric `m` per arm, indexed by sample (None unless that run is ok and finite).
fn by_sample(rows: &[RunRow], arms: usize, samples: usize, m: usize) -> Vec<Vec<Option<f64>>> {
    let mut table = vec![vec![None; samples]; arms];
    for row in rows {
        if row.status == Status::Ok && row.arm < arms && row.sample < samples {
            let v = row.metrics[m];
            if v.is_finite() {
                table[row.arm][row.sample] = Some(v);
            }
        }
    }
    table
}

/// Summarises the rows of a campaign (complete or not).
pub fn summarize(campaign: &Campaign, names: &[String], rows: &[RunRow]) -> Summary {
    let labels = campaign.arm_labels();
    let arms = labels.len();
    let samples = rows.iter().map(|r| r.sample + 1).max().unwrap_or(0);
    let counts = labels
        .iter()
        .enumerate()
        .map(|(a, label)| {
            let mine: Vec<&RunRow> = rows.iter().filter(|r| r.arm == a).collect();
            let count = |s: &str| mine.iter().filter(|r| r.status.name() == s).count();
            ArmCounts {
                arm: label.clone(),
                runs: mine.len(),
                ok: count("ok"),
                error: count("error"),
                diverged: count("diverged"),
            }
        })
        .collect();
    let metrics = names
        .iter()
        .enumerate()
        .map(|(m, name)| {
            let table = by_sample(rows, arms, samples, m);
            let arm_stats = table
                .iter()
                .zip(&labels)
                .map(|(values, label)| {
                    let present: Vec<f64> = values.iter().flatten().copied().collect();
                    let s = sorted(&present);
                    ArmStats {
                        arm: label.clone(),
                        n: s.len(),
                        median: quantile_sorted(&s, 0.5),
                        q25: quantile_sorted(&s, 0.25),
                        q75: quantile_sorted(&s, 0.75),
                        worst: s.last().copied().unwrap_or(f64::NAN),
                        mean: mean(&s),
                    }
                })
                .collect();
            let paired = (1..arms)
                .map(|a| {
                    let pairs: Vec<(f64, f64)> = table[0]
                        .iter()
                        .zip(&table[a])
                        .filter_map(|(b, x)| Some(((*b)?, (*x)?)))
                        .collect();
                    let diffs: Vec<f64> = pairs.iter().map(|(b, x)| x - b).collect();
                    let relative: Vec<f64> = pairs
                        .iter()
                        .filter(|(b, _)| *b != 0.0)
                        .map(|(b, x)| (x - b) / b * 100.0)
                        .collect();
                    let n = diffs.len();
                    let share = |f: &dyn Fn(f64) -> bool| {
                        if n == 0 {
                            f64::NAN
                        } else {
                            diffs.iter().filter(|d| f(**d)).count() as f64 / n as f64
                        }
                    };
                    let seed = campaign.seed
                        ^ ((m as u64) << 32)
                        ^ (a as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
                    let (ci_low, ci_high) = bootstrap_mean_ci(&diffs, BOOTSTRAP_RESAMPLES, seed);
                    PairedStats {
                        comparison: format!("{} − {}", labels[a], labels[0]),
                        n,
                        mean: mean(&diffs),
                        ci_low,
                        ci_high,
                        median: quantile_sorted(&sorted(&diffs), 0.5),
                        median_relative_percent: quantile_sorted(&sorted(&relative), 0.5),
                        wins: share(&|d| d < 0.0),
                        losses: share(&|d| d > 0.0),
                        ties: share(&|d| d == 0.0),
                    }
                })
                .collect();
            MetricStats {
                metric: name.clone(),
                arms: arm_stats,
                paired,
            }
        })
        .collect();
    Summary {
        campaign: campaign.path.display().to_string(),
        runs: rows.len(),
        samples,
        bootstrap_resamples: BOOTSTRAP_RESAMPLES,
        counts,
        metrics,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_are_numpys_linear_ones() {
        // numpy.quantile([1, 2, 4, 8, 16], [0, .25, .5, .6, 1]) = [1, 2, 4, 5.6, 16]
        let s = [1.0, 2.0, 4.0, 8.0, 16.0];
        let expected = [1.0, 2.0, 4.0, 5.6, 16.0];
        for (p, e) in [0.0, 0.25, 0.5, 0.6, 1.0].into_iter().zip(expected) {
            assert!((quantile_sorted(&s, p) - e).abs() < 1e-12, "p = {p}");
        }
        assert_eq!(quantile_sorted(&[3.0, 5.0], 0.5), 4.0);
    }

    #[test]
    fn bootstrap_interval_of_a_constant_is_the_constant() {
        assert_eq!(bootstrap_mean_ci(&[2.5; 20], 100, 1), (2.5, 2.5));
    }

    /// n = 2 values {0, 1}: a resample of two draws with replacement has mean 0, ½ or 1 with
    /// probability ¼, ½, ¼ (Binomial(2, ½)/2), so the 2.5 % and 97.5 % quantiles of the resampled
    /// means are exactly 0 and 1 (without replacement every mean would be ½).
    #[test]
    fn bootstrap_interval_of_two_values_is_exact() {
        assert_eq!(bootstrap_mean_ci(&[0.0, 1.0], 4000, 7), (0.0, 1.0));
    }

    /// An exactly known case where the percentiles matter: seven values, four of them 1. The number
    /// of ones in a resample is Binomial(7, 4/7): P(K = 0) = (3/7)^7 = 0.00266, P(K ≤ 1) = 0.02744.
    /// So the 2.5 % quantile of the resampled means is 1/7, while 3 % (or 5 %) would give 2/7. With
    /// 200,000 resamples the empirical P(K ≤ 1) is within 0.0004 (1 σ) of 0.02744: both margins, to
    /// 0.025 and 0.03, are 6 σ. Mirrored (three ones), the 97.5 % quantile is 6/7 (97 % would give 5/7).
    #[test]
    fn bootstrap_percentiles_are_the_2_5_and_97_5_ones() {
        let cdf_le_1 = (3.0f64 / 7.0).powi(7) + 7.0 * (4.0 / 7.0) * (3.0f64 / 7.0).powi(6);
        assert!((cdf_le_1 - 0.02744).abs() < 1e-5, "{cdf_le_1}");
        let four = [1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
        let (lo, _) = bootstrap_mean_ci(&four, 200_000, 5);
        assert_eq!(lo, 1.0 / 7.0);
        let three = four.map(|v| 1.0 - v);
        let (_, hi) = bootstrap_mean_ci(&three, 200_000, 6);
        assert_eq!(hi, 6.0 / 7.0);
    }

    /// For n normal-ish values the bootstrap interval of the mean is close to mean ± 1.96 s/√n.
    #[test]
    fn bootstrap_interval_matches_the_normal_theory_width() {
        let values: Vec<f64> = (0..400)
            .map(|i| ((i * 7919) % 400) as f64 / 400.0)
            .collect();
        let m = mean(&values);
        let sd = (values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / 399.0).sqrt();
        let half = 1.96 * sd / 20.0;
        let (lo, hi) = bootstrap_mean_ci(&values, 4000, 3);
        assert!((lo - (m - half)).abs() < 0.1 * half, "{lo} vs {}", m - half);
        assert!((hi - (m + half)).abs() < 0.1 * half, "{hi} vs {}", m + half);
    }
}

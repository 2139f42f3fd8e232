//! Sampling plans and distributions. A plan gives points u in [0, 1)^d (one coordinate per factor);
//! each factor's distribution maps its coordinate to a value by its quantile function, so every plan
//! works with every distribution:
//!
//! - **full factorial**: every combination of the factors' grids (a list of values, or `levels`
//!   points over a range: linear for uniform, geometric for log-uniform); the last factor varies
//!   fastest.
//! - **Latin hypercube** (McKay, Beckman & Conover 1979): for n samples each factor's range is cut in n
//!   equal-probability strata, and each stratum holds exactly one sample: u_{i,d} = (π_d(i) + U_{i,d}) / n
//!   with π_d a random permutation and U uniform in [0, 1), both from ChaCha8 seeded with the seed.
//! - **Sobol** (Joe–Kuo direction numbers, Owen-scrambled and shuffled by the seed: Burley 2020, the
//!   `sobol_burley` crate): any 2^k first points are a (t, k, d)-net. Coordinates are f32 (24 bits).
//!
//! A list of values drawn by LHS or Sobol takes value ⌊u · len⌋ (equal weights).

// 20 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::file::Campaign;

/// A factor's distribution.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// A list: a grid in factorial plans, drawn with equal weights otherwise.
    Values(Vec<f64>),
    Uniform {
        min: f64,
        max: f64,
    },
    LogUniform {
        min: f64,
        max: f64,
    },
    /// A normal distribution truncated to [min, max].
    Normal {
        mean: f64,
        sd: f64,
        min: f64,
        max: f64,
    },
}

/// The standard normal CDF.
fn phi(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// The standard normal quantile of p in (0, 1), by bisection on [`phi`] (to the last bit; a
/// campaign draws thousands, not billions).
fn phi_inverse(p: f64) -> f64 {
    let (mut lo, mut hi) = (-40.0f64, 40.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if phi(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

impl Distribution {
    /// The value at probability u in [0, 1).
    pub fn quantile(&self, u: f64) -> f64 {
        match self {
            Distribution::Values(values) => {
                let i = ((u * values.len() as f64) as usize).min(values.len() - 1);
                values[i]
            }
            Distribution::Uniform { min, max } => min + (max - min) * u,
            Distribution::LogUniform { min, max } => (min.ln() + (max.ln() - min.ln()) * u).exp(),
            Distribution::Normal { mean, sd, min, max } => {
                let (a, b) = (phi((min - mean) / sd), phi((max - mean) / sd));
                let p = a + (b - a) * u;
                (mean + sd * phi_inverse(p)).clamp(*min, *max)
            }
        }
    }

    /// The grid of a factorial plan: the values, or `levels` points from min to max (linear, or
    /// geometric for log-uniform; one level is the midpoint).
    pub fn grid(&self, levels: Option<usize>) -> Vec<f64> {
        match (self, levels) {
            (Distribution::Values(values), _) => values.clone(),
            (Distribution::Uniform { min, max }, Some(n)) => spaced(*min, *max, n, |x| x, |x| x),
            (Distribution::LogUniform { min, max }, Some(n)) => {
                spaced(*min, *max, n, f64::ln, f64::exp)
            }
            // Refused by the campaign file's validation.
            _ => Vec::new(),
        }
    }
}

/// n points from a to b, evenly spaced in `to`-space; the ends exactly a and b.
fn spaced(a: f64, b: f64, n: usize, to: fn(f64) -> f64, from: fn(f64) -> f64) -> Vec<f64> {
    if n == 1 {
        return vec![from(0.5 * (to(a) + to(b)))];
    }
    (0..n)
        .map(|i| {
            if i == 0 {
                a
            } else if i == n - 1 {
                b
            } else {
                from(to(a) + (to(b) - to(a)) * i as f64 / (n - 1) as f64)
            }
        })
        .collect()
}

/// How the samples are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plan {
    Factorial,
    LatinHypercube { samples: usize },
    Sobol { samples: usize },
}

/// One point of the plan: a value per factor (in the campaign's factor order).
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub index: usize,
    pub values: Vec<f64>,
}

/// One run: a sample under one arm of the paired factor. `id = sample · arms + arm`.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    pub id: usize,
    pub sample: usize,
    pub arm: usize,
    /// The factors' values (the sample's).
    pub values: Vec<f64>,
    /// The paired factor's value for this arm.
    pub paired: Option<f64>,
}

/// The points u in [0, 1)^d of a Latin hypercube of n samples.
pub fn latin_hypercube(n: usize, dimensions: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut points = vec![vec![0.0; dimensions]; n];
    for d in 0..dimensions {
        let mut strata: Vec<usize> = (0..n).collect();
        strata.shuffle(&mut rng);
        for (point, stratum) in points.iter_mut().zip(strata) {
            let jitter: f64 = rng.random();
            point[d] = (stratum as f64 + jitter) / n as f64;
        }
    }
    points
}

/// The first n points of the scrambled Sobol sequence in d dimensions.
pub fn sobol(n: usize, dimensions: usize, seed: u64) -> Vec<Vec<f64>> {
    // sobol_burley takes a 32-bit seed: fold the 64 bits.
    let seed = (seed ^ (seed >> 32)) as u32;
    (0..n)
        .map(|i| {
            (0..dimensions)
                .map(|d| f64::from(sobol_burley::sample(i as u32, d as u32, seed)))
                .collect()
        })
        .collect()
}

/// Every combination of the grids, the last varying fastest.
pub fn factorial(grids: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut points = vec![Vec::with_capacity(grids.len())];
    for grid in grids {
        points = points
            .into_iter()
            .flat_map(|p| {
                grid.iter().map(move |&v| {
                    let mut q = p.clone();
                    q.push(v);
                    q
                })
            })
            .collect();
    }
    points
}

impl Campaign {
    /// The samples of the plan, a pure function of the campaign file (the same file and seed give
    /// the same samples on any machine).
    pub fn samples(&self) -> Vec<Sample> {
        let d = self.factors.len();
        let values: Vec<Vec<f64>> = match self.plan {
            Plan::Factorial => {
                let grids: Vec<Vec<f64>> = self
                    .factors
                    .iter()
                    .map(|f| f.distribution.grid(f.levels))
                    .collect();
                factorial(&grids)
            }
            Plan::LatinHypercube { samples } => {
                self.map_points(latin_hypercube(samples, d, self.seed))
            }
            Plan::Sobol { samples } => self.map_points(sobol(samples, d, self.seed)),
        };
        values
            .into_iter()
            .enumerate()
            .map(|(index, values)| Sample { index, values })
            .collect()
    }

    fn map_points(&self, points: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
        points
            .into_iter()
            .map(|u| {
                self.factors
                    .iter()
                    .zip(u)
                    .map(|(f, u)| f.distribution.quantile(u))
                    .collect()
            })
            .collect()
    }

    /// Every run: each sample under each arm, in id order.
    pub fn runs(&self) -> Vec<RunSpec> {
        let arms = self.arms();
        self.samples()
            .into_iter()
            .flat_map(|sample| {
                (0..arms).map(move |arm| RunSpec {
                    id: sample.index * arms + arm,
                    sample: sample.index,
                    arm,
                    values: sample.values.clone(),
                    paired: self.paired.as_ref().map(|p| p.values[arm]),
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latin_hypercube_puts_one_sample_in_each_stratum() {
        for n in [1, 2, 7, 100] {
            let points = latin_hypercube(n, 3, 42);
            for d in 0..3 {
                let mut strata: Vec<usize> = points
                    .iter()
                    .map(|p| (p[d] * n as f64).floor() as usize)
                    .collect();
                strata.sort();
                assert_eq!(strata, (0..n).collect::<Vec<_>>(), "n = {n}, d = {d}");
            }
        }
        assert_eq!(latin_hypercube(10, 2, 1), latin_hypercube(10, 2, 1));
        assert_ne!(latin_hypercube(10, 2, 1), latin_hypercube(10, 2, 2));
    }

    /// The defining property of a Sobol sequence (a (t, m, s)-net in base 2 with t = 0 in one and two
    /// dimensions): any first 2^m points put exactly one point in each of the 2^m elementary intervals
    /// [k/2^m, (k+1)/2^m) of a coordinate, and in 2-D each of the 2^a × 2^(m−a) boxes holds one point.
    #[test]
    fn sobol_first_points_are_a_net() {
        for m in 1..=8u32 {
            let n = 1usize << m;
            let points = sobol(n, 2, 7);
            for d in 0..2 {
                let mut cells: Vec<usize> =
                    points.iter().map(|p| (p[d] * n as f64) as usize).collect();
                cells.sort();
                assert_eq!(cells, (0..n).collect::<Vec<_>>(), "m = {m}, d = {d}");
            }
            for a in 0..=m {
                let (nx, ny) = (1usize << a, 1usize << (m - a));
                let mut boxes: Vec<usize> = points
                    .iter()
                    .map(|p| (p[0] * nx as f64) as usize * ny + (p[1] * ny as f64) as usize)
                    .collect();
                boxes.sort();
                assert_eq!(boxes, (0..n).collect::<Vec<_>>(), "m = {m}, a = {a}");
            }
        }
    }

    #[test]
    fn factorial_runs_every_combination_last_fastest() {
        let points = factorial(&[vec![1.0, 2.0], vec![10.0, 20.0, 30.0]]);
        assert_eq!(
            points,
            vec![
                vec![1.0, 10.0],
                vec![1.0, 20.0],
                vec![1.0, 30.0],
                vec![2.0, 10.0],
                vec![2.0, 20.0],
                vec![2.0, 30.0]
            ]
        );
        assert_eq!(
            factorial(&[vec![0.0; 3], vec![0.0; 4], vec![0.0; 5]]).len(),
            60
        );
    }

    #[test]
    fn grids_are_linear_or_geometric_with_exact_ends() {
        let log = Distribution::LogUniform {
            min: 0.01,
            max: 10.0,
        }
        .grid(Some(4));
        assert_eq!(log[0], 0.01);
        assert_eq!(log[3], 10.0);
        assert!(
            (log[1] - 0.1).abs() < 1e-15 && (log[2] - 1.0).abs() < 1e-14,
            "{log:?}"
        );
        let lin = Distribution::Uniform { min: 0.0, max: 0.3 }.grid(Some(4));
        assert_eq!(lin[3], 0.3);
        assert!((lin[1] - 0.1).abs() < 1e-16);
    }

    #[test]
    fn quantiles_follow_the_definitions() {
        let u = Distribution::Uniform { min: 2.0, max: 4.0 };
        assert_eq!(u.quantile(0.25), 2.5);
        let l = Distribution::LogUniform {
            min: 1.0,
            max: 100.0,
        };
        assert!((l.quantile(0.5) - 10.0).abs() < 1e-12);
        let v = Distribution::Values(vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(
            [0.0, 0.24, 0.25, 0.99].map(|p| v.quantile(p)),
            [0.0, 0.0, 1.0, 3.0]
        );
        // Normal(0, 1) truncated to ±10 (the truncation removes ~1e-23): the textbook quantiles.
        let n = Distribution::Normal {
            mean: 0.0,
            sd: 1.0,
            min: -10.0,
            max: 10.0,
        };
        assert!((n.quantile(0.975) - 1.959963984540054).abs() < 1e-9);
        assert!((n.quantile(0.5)).abs() < 1e-12);
        // Truncated to [0, ∞): the median of a half-normal is Φ⁻¹(0.75) = 0.6744897501960817.
        let half = Distribution::Normal {
            mean: 0.0,
            sd: 1.0,
            min: 0.0,
            max: 50.0,
        };
        assert!((half.quantile(0.5) - 0.6744897501960817).abs() < 1e-9);
    }
}

//! Batches of paths until the standard error is small enough: the mean and
//! its standard error per channel, and the mean per order.

use crate::paths::{PathSample, REPORTED_ORDERS};
use crate::sampling::Rng;
use glam::DVec3;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// When to stop adding paths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopRule {
    /// Largest relative standard error accepted, per channel (0.003 = 0.3 %).
    pub rel_error: f64,
    /// Wall-clock limit per query.
    pub max_seconds: f64,
    /// Fewest paths before the error is trusted.
    pub min_paths: u64,
    /// Most paths (a bound for zero-radiance cases).
    pub max_paths: u64,
    pub seed: u64,
}

impl Default for StopRule {
    fn default() -> Self {
        StopRule {
            rel_error: 0.003,
            max_seconds: 120.0,
            min_paths: 4096,
            max_paths: 1 << 32,
            seed: 1,
        }
    }
}

/// A Monte Carlo estimate per channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    pub mean: DVec3,
    pub standard_error: DVec3,
    /// Mean of each order 1 … [`REPORTED_ORDERS`].
    pub orders: [DVec3; REPORTED_ORDERS],
    /// The standard error of each order's mean.
    pub orders_standard_error: [DVec3; REPORTED_ORDERS],
    /// Mean of the peak-only light ([`PathSample::peak`]).
    pub peak: DVec3,
    /// The largest total of a single path, per channel: see
    /// [`Estimate::largest_path_share`].
    pub largest: DVec3,
    pub paths: u64,
}

impl Estimate {
    /// The largest relative standard error over channels with light (0
    /// where the mean and the error are both 0).
    pub fn rel_error(&self) -> f64 {
        (0..3)
            .map(|c| {
                let (m, s) = (self.mean[c], self.standard_error[c]);
                if s == 0.0 {
                    0.0
                } else if m > 0.0 {
                    s / m
                } else {
                    f64::INFINITY
                }
            })
            .fold(0.0, f64::max)
    }

    /// The share of each channel's sum held by its largest path (0 where
    /// the sum is 0). In a light-tailed estimate it is a small fraction of
    /// the relative standard error, one that shrinks like 1/√N; a share
    /// near the relative standard error says a handful of rare paths make
    /// the answer, so that both the mean and its σ are likely low (see
    /// [`Estimate::outlier_dominated`]).
    pub fn largest_path_share(&self) -> DVec3 {
        let sum = self.mean * self.paths as f64;
        DVec3::select(sum.cmpgt(DVec3::ZERO), self.largest / sum, DVec3::ZERO)
    }

    /// Whether, in some channel, one path holds more than
    /// [`OUTLIER_SHARE_OF_ERROR`] of the relative standard error: the
    /// estimate rests on rare paths and its σ is not to be trusted.
    pub fn outlier_dominated(&self) -> bool {
        let share = self.largest_path_share();
        (0..3).any(|c| {
            let (m, s) = (self.mean[c], self.standard_error[c]);
            m > 0.0 && share[c] > OUTLIER_SHARE_OF_ERROR * s / m
        })
    }
}

/// A path holding more than this fraction of the relative standard error
/// (one path moving the mean by more than a quarter of σ) makes an
/// estimate outlier-dominated. Measured (`aresky truth`, 6–10 s a query):
/// `mars` and `mars-dusty` under a sun 45° 0.03–0.19 at 0.2–2.4 M paths;
/// the τ 5 storm under a sun 85° 0.31–0.50 at 1 M paths, where runs of
/// other seeds or lengths differ by several of their σ (blue 30° from the
/// sun: 336 k paths said −25 % ± 4 % against 4.9 M).
pub const OUTLIER_SHARE_OF_ERROR: f64 = 0.25;

/// Paths per chunk of a batch.
const CHUNK: u64 = 256;

#[derive(Default)]
struct Sums {
    n: u64,
    sum: DVec3,
    sum_sq: DVec3,
    orders: [DVec3; REPORTED_ORDERS],
    orders_sq: [DVec3; REPORTED_ORDERS],
    peak: DVec3,
    largest: DVec3,
}

impl Sums {
    fn add(&mut self, s: &PathSample) {
        self.n += 1;
        self.sum += s.total;
        self.sum_sq += s.total * s.total;
        for (a, b) in self.orders.iter_mut().zip(&s.orders) {
            *a += *b;
        }
        for (a, b) in self.orders_sq.iter_mut().zip(&s.orders) {
            *a += *b * *b;
        }
        self.peak += s.peak;
        self.largest = self.largest.max(s.total);
    }

    fn merge(mut self, o: Sums) -> Sums {
        self.n += o.n;
        self.sum += o.sum;
        self.sum_sq += o.sum_sq;
        for (a, b) in self.orders.iter_mut().zip(&o.orders) {
            *a += *b;
        }
        for (a, b) in self.orders_sq.iter_mut().zip(&o.orders_sq) {
            *a += *b;
        }
        self.peak += o.peak;
        self.largest = self.largest.max(o.largest);
        self
    }

    /// The standard error of the mean of samples with this sum and sum of
    /// squares.
    fn standard_error(&self, sum: DVec3, sum_sq: DVec3) -> DVec3 {
        let n = self.n.max(1) as f64;
        let mean = sum / n;
        let var = if self.n > 1 {
            ((sum_sq / n - mean * mean) * (n / (n - 1.0))).max(DVec3::ZERO)
        } else {
            DVec3::ZERO
        };
        (var / n).map(f64::sqrt)
    }

    fn estimate(&self) -> Estimate {
        let n = self.n.max(1) as f64;
        Estimate {
            mean: self.sum / n,
            standard_error: self.standard_error(self.sum, self.sum_sq),
            orders: self.orders.map(|o| o / n),
            orders_standard_error: std::array::from_fn(|k| {
                self.standard_error(self.orders[k], self.orders_sq[k])
            }),
            peak: self.peak / n,
            largest: self.largest,
            paths: self.n,
        }
    }
}

/// Runs `path(rng)` for paths 0, 1, 2, … (path i's generator depends only
/// on the seed, `stream` and i: the same answer on any number of threads)
/// in doubling batches until `rule` is met.
pub fn estimate(
    rule: &StopRule,
    stream: u64,
    path: impl Fn(&mut Rng) -> PathSample + Sync,
) -> Estimate {
    let started = Instant::now();
    let limit = Duration::from_secs_f64(rule.max_seconds.max(0.0));
    let mut sums = Sums::default();
    let mut batch = 1024u64;
    loop {
        let from = sums.n;
        // Fixed chunks summed in order: the same floating-point sums on
        // any number of threads.
        let chunks: Vec<Sums> = (0..batch.div_ceil(CHUNK))
            .into_par_iter()
            .map(|k| {
                let mut acc = Sums::default();
                for i in from + k * CHUNK..(from + (k + 1) * CHUNK).min(from + batch) {
                    let mut rng = Rng::new(rule.seed, stream, i);
                    acc.add(&path(&mut rng));
                }
                acc
            })
            .collect();
        sums = chunks.into_iter().fold(sums, Sums::merge);
        let e = sums.estimate();
        let done = (sums.n >= rule.min_paths && e.rel_error() <= rule.rel_error)
            || sums.n >= rule.max_paths
            || started.elapsed() >= limit;
        if done {
            return e;
        }
        // Batches grow toward what the error asks for, at most ×4.
        let need = if e.rel_error().is_finite() && e.rel_error() > 0.0 {
            (sums.n as f64 * (e.rel_error() / rule.rel_error).powi(2)) as u64
        } else {
            sums.n * 2
        };
        // … and no longer than the time left, at the speed so far.
        let per_path = started.elapsed().as_secs_f64() / sums.n as f64;
        let left = (limit.as_secs_f64() - started.elapsed().as_secs_f64()).max(0.0);
        let affordable = ((left / per_path.max(1e-9)) as u64).max(256);
        batch = need
            .saturating_sub(sums.n)
            .clamp(1024, sums.n * 4)
            .min(affordable)
            .min(rule.max_paths - sums.n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A path whose total is `draw(u)` in every channel, u uniform.
    fn run(paths: u64, draw: fn(f64) -> f64) -> Estimate {
        let rule = StopRule {
            rel_error: 0.0,
            max_paths: paths,
            ..StopRule::default()
        };
        estimate(&rule, 7, |rng| {
            let mut s = PathSample::zero();
            s.total = DVec3::splat(draw(rng.uniform()));
            s
        })
    }

    #[test]
    fn the_largest_share_is_the_largest_path_over_the_sum() {
        let draw: fn(f64) -> f64 = |u| u * u;
        let e = run(20_000, draw);
        // The same paths again, one by one.
        let rule = StopRule::default();
        let samples: Vec<f64> = (0..e.paths)
            .map(|i| draw(Rng::new(rule.seed, 7, i).uniform()))
            .collect();
        let want = samples.iter().cloned().fold(0.0, f64::max) / samples.iter().sum::<f64>();
        let got = e.largest_path_share();
        assert!((got.x - want).abs() <= 1e-12 * want, "{got} vs {want}");
    }

    #[test]
    fn heavy_tails_are_flagged_and_light_ones_are_not() {
        // Uniform: every path is alike.
        let light = run(1 << 16, |u| u);
        assert!(!light.outlier_dominated(), "{light:?}");
        // Pareto of index 1.1: a finite mean (11) and an infinite variance,
        // the sum made by its few largest terms.
        let heavy = run(1 << 16, |u| (1.0 - u).powf(-1.0 / 1.1));
        assert!(heavy.outlier_dominated(), "{heavy:?}");
    }
}

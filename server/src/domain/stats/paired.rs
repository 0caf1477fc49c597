//! Paired statistics: both teams on the same layout with the same mission seed.
//!
//! When every team of an experiment runs on each layout with the same seeds (the study's
//! design: "both methods were used on each variation"), the two runs of a (layout, seed)
//! form a *pair*, and what differs between them is the team, not the layout. Comparing
//! pair by pair removes the layouts' spread from the comparison.
//!
//! - **Who rescued everyone first**, per pair: a run that rescued everyone beats one that
//!   did not; between two that did, the sooner (equal times tie); two that did not tie.
//!   The drone team's *win rate* is its wins over all pairs (a tie is not a win), with a
//!   Wilson interval.
//! - **Time to full rescue, censoring-aware**: each run's restricted time `min(T, τ)`,
//!   `τ` the shortest time limit of the pairs' runs. Every run that did not rescue
//!   everyone is censored at its own time limit (`super::full_rescue`), which is ≥ τ, so
//!   its restricted time is exactly τ: the restricted times are fully observed, and their
//!   mean is the Kaplan–Meier RMST of the same runs. The paired *difference* is the mean
//!   over pairs of `r_drone − r_ground`; the *ratio* is `mean(r_drone) / mean(r_ground)`.
//! - **Intervals by resampling layouts**: a cluster bootstrap — layouts drawn with
//!   replacement (every pair of a drawn layout comes with it), [`BOOTSTRAP_RESAMPLES`]
//!   times from a fixed seed, so the same data give the same interval; the 2.5 % and
//!   97.5 % quantiles of the resampled difference and ratio (linear interpolation between
//!   order statistics, numpy's default). Runs of one layout are not independent: resampling
//!   runs would understate the spread between layouts.
//! - **Per-layout ratios**: each layout's `mean(r_drone) / mean(r_ground)` over its seeds,
//!   as a distribution (median and quartiles, numpy's default quantiles).
//!
//! A ratio whose ground side is τ for every pair (the ground team never rescued anyone
//! fully) is a bound, not an estimate: [`Paired::ground_never_done`] says so, and the
//! warnings and verdict built on it (`super::verdict`) say it in words.

use std::collections::BTreeMap;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::survival::Observation;
use super::wilson;

/// Resamples of the layout bootstrap.
pub const BOOTSTRAP_RESAMPLES: usize = 2000;
/// Seed of the bootstrap's generator (fixed: the same data give the same interval).
pub const BOOTSTRAP_SEED: u64 = 0x5a12_0001;

/// One pair: the two teams' times to full rescue on one layout with one seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Pair {
    /// Which layout (any key equal for the pairs of one layout: its content hash).
    pub layout: String,
    /// The mission seed.
    pub seed: u64,
    /// The drone team's time to full rescue.
    pub drone: Observation,
    /// The ground team's.
    pub ground: Observation,
}

/// Who rescued everyone first in a pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum First {
    /// The drone team.
    Drone,
    /// The ground team.
    Ground,
    /// Both at the same time, or neither.
    Tie,
}

/// Who of the pair rescued everyone first (module docs).
pub fn first(p: &Pair) -> First {
    match (p.drone.event, p.ground.event) {
        (true, false) => First::Drone,
        (false, true) => First::Ground,
        (false, false) => First::Tie,
        (true, true) => match p.drone.time.total_cmp(&p.ground.time) {
            std::cmp::Ordering::Less => First::Drone,
            std::cmp::Ordering::Greater => First::Ground,
            std::cmp::Ordering::Equal => First::Tie,
        },
    }
}

/// Median and quartiles of a distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quartiles {
    /// 25 % quantile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// 75 % quantile.
    pub q3: f64,
}

/// The paired section of a comparison (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Paired {
    /// Number of pairs.
    pub pairs: usize,
    /// Number of distinct layouts among them.
    pub layouts: usize,
    /// Pairs in which the drone team rescued everyone first.
    pub drone_first: usize,
    /// Pairs in which the ground team did.
    pub ground_first: usize,
    /// Pairs tied (the same time, or neither rescued everyone).
    pub ties: usize,
    /// `drone_first / pairs`.
    pub drone_win_rate: f64,
    /// Its 95 % Wilson interval.
    pub drone_win_rate_ci95: [f64; 2],
    /// The restriction τ, s: the shortest time limit of the pairs' runs.
    pub tau_s: f64,
    /// Mean restricted time to full rescue of the drone team over the pairs, s.
    pub drone_mean_s: f64,
    /// The same for the ground team, s.
    pub ground_mean_s: f64,
    /// Mean over pairs of drone − ground restricted time, s (< 0: the drone team sooner).
    pub difference_s: f64,
    /// Its 95 % layout-bootstrap interval, s; `None` with one layout (nothing to resample).
    pub difference_ci95: Option<[f64; 2]>,
    /// `drone_mean_s / ground_mean_s` (< 1: the drone team sooner); `None` when the ground
    /// mean is 0.
    pub ratio: Option<f64>,
    /// Its 95 % layout-bootstrap interval; `None` with one layout or no ratio.
    pub ratio_ci95: Option<[f64; 2]>,
    /// Per-layout ratios of mean restricted times (layouts whose ground mean is > 0).
    pub layout_ratios: Option<Quartiles>,
    /// Whether no ground run of any pair rescued everyone: its side is τ throughout and
    /// the ratio is an upper bound on the drone team's time relative to the ground's.
    pub ground_never_done: bool,
    /// Whether no drone run of any pair rescued everyone.
    pub drone_never_done: bool,
}

/// A quantile by linear interpolation between order statistics of sorted `v` (numpy's
/// default, R's type 7); `None` for no values.
pub fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let h = (n - 1) as f64 * q;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

fn quartiles(mut v: Vec<f64>) -> Option<Quartiles> {
    v.sort_by(f64::total_cmp);
    Some(Quartiles {
        q1: quantile(&v, 0.25)?,
        median: quantile(&v, 0.5)?,
        q3: quantile(&v, 0.75)?,
    })
}

/// Per layout: (sum of drone restricted times, sum of ground's, pairs).
type Sums = (f64, f64, usize);

/// A run's restricted time `min(T, τ)` (τ when not done).
pub(super) fn restricted(o: Observation, tau: f64) -> f64 {
    if o.event { o.time.min(tau) } else { tau }
}

/// The restriction τ of `pairs` (module docs): censored runs sit at their own limits and
/// the shortest is τ (a run done after it counts as τ, like every run not done by then);
/// with every run done, the latest time (no restriction binds).
pub(super) fn restriction(pairs: &[Pair]) -> f64 {
    let tau = pairs
        .iter()
        .flat_map(|p| [p.drone, p.ground])
        .filter(|o| !o.event)
        .map(|o| o.time)
        .fold(f64::INFINITY, f64::min);
    if tau.is_finite() {
        tau
    } else {
        pairs
            .iter()
            .flat_map(|p| [p.drone.time, p.ground.time])
            .fold(0.0, f64::max)
    }
}

/// The paired statistics of `pairs` (module docs); `None` without pairs or with a
/// non-finite time.
pub fn paired(pairs: &[Pair]) -> Option<Paired> {
    if pairs.is_empty()
        || pairs
            .iter()
            .any(|p| !(p.drone.time.is_finite() && p.ground.time.is_finite()))
    {
        return None;
    }
    let tau = restriction(pairs);
    let (mut drone_first, mut ground_first, mut ties) = (0, 0, 0);
    let mut by_layout: BTreeMap<&str, Sums> = BTreeMap::new();
    for p in pairs {
        match first(p) {
            First::Drone => drone_first += 1,
            First::Ground => ground_first += 1,
            First::Tie => ties += 1,
        }
        let e = by_layout.entry(&p.layout).or_default();
        e.0 += restricted(p.drone, tau);
        e.1 += restricted(p.ground, tau);
        e.2 += 1;
    }
    let layouts: Vec<Sums> = by_layout.into_values().collect();
    let n = pairs.len();
    let (sum_d, sum_g) = layouts
        .iter()
        .fold((0.0, 0.0), |(a, b), s| (a + s.0, b + s.1));
    let (drone_mean, ground_mean) = (sum_d / n as f64, sum_g / n as f64);
    let ratio = (ground_mean > 0.0).then(|| drone_mean / ground_mean);

    let (difference_ci95, ratio_ci95) = if layouts.len() > 1 {
        let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
        let mut diffs = Vec::with_capacity(BOOTSTRAP_RESAMPLES);
        let mut ratios = Vec::with_capacity(BOOTSTRAP_RESAMPLES);
        for _ in 0..BOOTSTRAP_RESAMPLES {
            let (mut a, mut b, mut k) = (0.0, 0.0, 0usize);
            for _ in 0..layouts.len() {
                let s = &layouts[rng.random_range(0..layouts.len())];
                a += s.0;
                b += s.1;
                k += s.2;
            }
            diffs.push((a - b) / k as f64);
            if b > 0.0 {
                ratios.push(a / b);
            }
        }
        let interval = |mut v: Vec<f64>| -> Option<[f64; 2]> {
            v.sort_by(f64::total_cmp);
            Some([quantile(&v, 0.025)?, quantile(&v, 0.975)?])
        };
        (interval(diffs), ratio.and_then(|_| interval(ratios)))
    } else {
        (None, None)
    };
    let wins = wilson(drone_first, n)?;
    Some(Paired {
        pairs: n,
        layouts: layouts.len(),
        drone_first,
        ground_first,
        ties,
        drone_win_rate: drone_first as f64 / n as f64,
        drone_win_rate_ci95: wins,
        tau_s: tau,
        drone_mean_s: drone_mean,
        ground_mean_s: ground_mean,
        difference_s: drone_mean - ground_mean,
        difference_ci95,
        ratio,
        ratio_ci95,
        layout_ratios: quartiles(
            layouts
                .iter()
                .filter(|s| s.1 > 0.0)
                .map(|s| s.0 / s.1)
                .collect(),
        ),
        ground_never_done: pairs.iter().all(|p| !p.ground.event),
        drone_never_done: pairs.iter().all(|p| !p.drone.event),
    })
}

/// The pairs of a fixture (`[{"layout", "seed", "drone": [time, done], "ground": …}]`, as
/// the numpy scripts write them), for the tests of this module and `super::crossover`.
#[cfg(test)]
pub(super) fn pairs_of_fixture(v: &serde_json::Value) -> Vec<Pair> {
    let o = |v: &serde_json::Value| Observation {
        time: v[0].as_f64().unwrap(),
        event: v[1].as_bool().unwrap(),
    };
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| Pair {
            layout: p["layout"].as_str().unwrap().into(),
            seed: p["seed"].as_u64().unwrap(),
            drone: o(&p["drone"]),
            ground: o(&p["ground"]),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair(layout: &str, seed: u64, d: (f64, bool), g: (f64, bool)) -> Pair {
        let o = |(t, e): (f64, bool)| Observation { time: t, event: e };
        Pair {
            layout: layout.into(),
            seed,
            drone: o(d),
            ground: o(g),
        }
    }

    #[test]
    fn who_was_first_by_hand() {
        assert_eq!(
            first(&pair("a", 0, (60.0, true), (300.0, false))),
            First::Drone
        );
        assert_eq!(
            first(&pair("a", 0, (300.0, false), (200.0, true))),
            First::Ground
        );
        assert_eq!(
            first(&pair("a", 0, (300.0, false), (600.0, false))),
            First::Tie
        );
        assert_eq!(first(&pair("a", 0, (70.0, true), (70.0, true))), First::Tie);
        assert_eq!(
            first(&pair("a", 0, (71.0, true), (70.0, true))),
            First::Ground
        );
    }

    /// Two layouts, censoring on both sides and a tie, by hand:
    /// layout a: (60 ✓, 300 ✗) → 60 vs 300; (80 ✓, 150 ✓) → 80 vs 150.
    /// layout b: (300 ✗, 300 ✗) → tie, 300 vs 300; (100 ✓, 100 ✓) → tie.
    /// τ = 300. Means: drone (60 + 80 + 300 + 100)/4 = 135, ground (300 + 150 + 300 + 100)/4
    /// = 212.5; difference −77.5; ratio 135/212.5 = 0.635294…; per layout a: 140/450,
    /// b: 400/400 = 1.
    #[test]
    fn paired_statistics_by_hand() {
        let p = paired(&[
            pair("a", 0, (60.0, true), (300.0, false)),
            pair("a", 1, (80.0, true), (150.0, true)),
            pair("b", 0, (300.0, false), (300.0, false)),
            pair("b", 1, (100.0, true), (100.0, true)),
        ])
        .unwrap();
        assert_eq!((p.pairs, p.layouts), (4, 2));
        assert_eq!((p.drone_first, p.ground_first, p.ties), (2, 0, 2));
        assert_eq!(p.drone_win_rate, 0.5);
        assert_eq!(Some(p.drone_win_rate_ci95), wilson(2, 4));
        assert_eq!(p.tau_s, 300.0);
        assert_eq!((p.drone_mean_s, p.ground_mean_s), (135.0, 212.5));
        assert_eq!(p.difference_s, -77.5);
        assert!((p.ratio.unwrap() - 135.0 / 212.5).abs() < 1e-15);
        let q = p.layout_ratios.unwrap();
        let (ra, rb) = (140.0 / 450.0, 1.0);
        assert!((q.median - (ra + rb) / 2.0).abs() < 1e-15);
        assert!((q.q1 - (ra + 0.25 * (rb - ra))).abs() < 1e-15);
        assert!((q.q3 - (ra + 0.75 * (rb - ra))).abs() < 1e-15);
        assert!(!p.ground_never_done && !p.drone_never_done);
        // Two layouts: a resample is aa, ab, ba or bb (a quarter of the draws each for aa
        // and bb), so the 2.5 % and 97.5 % quantiles are the extremes: aa's difference
        // (−240 − 70)/2 = −155 and bb's 0; aa's ratio 140/450 and bb's 1.
        let [lo, hi] = p.difference_ci95.unwrap();
        let aa = ((60.0 - 300.0) + (80.0 - 150.0)) / 2.0;
        let bb = 0.0;
        assert!(lo >= aa - 1e-12 && hi <= bb + 1e-12 && lo < p.difference_s && p.difference_s < hi);
        assert_eq!(
            (lo, hi),
            (aa, bb),
            "with 2,000 resamples both extremes are drawn"
        );
        let [rlo, rhi] = p.ratio_ci95.unwrap();
        assert_eq!((rlo, rhi), (ra, rb));
    }

    #[test]
    fn one_layout_has_no_bootstrap_and_a_never_done_ground_team_is_flagged() {
        let p = paired(&[
            pair("a", 0, (60.0, true), (600.0, false)),
            pair("a", 1, (64.0, true), (600.0, false)),
        ])
        .unwrap();
        assert_eq!((p.difference_ci95, p.ratio_ci95), (None, None));
        assert!(p.ground_never_done);
        assert_eq!(p.tau_s, 600.0);
        assert!((p.ratio.unwrap() - 62.0 / 600.0).abs() < 1e-15);
        assert_eq!(paired(&[]), None);
    }

    #[test]
    fn the_bootstrap_is_deterministic_and_resamples_layouts() {
        let pairs: Vec<Pair> = (0..12)
            .flat_map(|l| {
                (0..3).map(move |s| {
                    pair(
                        &format!("L{l}"),
                        s,
                        (50.0 + l as f64 + s as f64, true),
                        (100.0 + 10.0 * l as f64, l % 4 != 0),
                    )
                })
            })
            .collect();
        let a = paired(&pairs).unwrap();
        assert_eq!(paired(&pairs), Some(a.clone()));
        let [lo, hi] = a.ratio_ci95.unwrap();
        assert!(lo < a.ratio.unwrap() && a.ratio.unwrap() < hi, "{lo} {hi}");
        // Tripling the pairs within each layout adds no layout: an interval over layouts
        // stays as wide (one over runs would shrink by about √3).
        let tripled: Vec<Pair> = pairs
            .iter()
            .flat_map(|p| {
                (0..3).map(move |k| Pair {
                    seed: p.seed * 3 + k,
                    ..p.clone()
                })
            })
            .collect();
        let t = paired(&tripled).unwrap();
        assert_eq!(t.layouts, 12);
        let [tlo, thi] = t.ratio_ci95.unwrap();
        assert!((thi - tlo) > 0.8 * (hi - lo), "{tlo} {thi} vs {lo} {hi}");
    }

    /// Against numpy and scipy (`scripts/paired_fixtures.py`, its output committed beside
    /// this file): who was first, the Wilson interval, τ, the restricted means, their
    /// difference and ratio and the per-layout quartiles, with ties, censoring on both
    /// sides, different limits and a ground team never done.
    #[test]
    fn agree_with_numpy_and_scipy() {
        let doc: serde_json::Value =
            serde_json::from_str(include_str!("paired_fixtures.json")).unwrap();
        let cases = doc["cases"].as_array().unwrap();
        assert!(cases.len() >= 4);
        let close = |a: f64, b: &serde_json::Value, what: &str| {
            let b = b.as_f64().unwrap();
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                "{what}: {a} vs {b}"
            );
        };
        for c in cases {
            let name = c["name"].as_str().unwrap();
            let pairs = pairs_of_fixture(&c["pairs"]);
            let got = paired(&pairs).unwrap();
            let w = &c["expected"];
            let count = |k: &str| w[k].as_u64().unwrap() as usize;
            assert_eq!(
                (
                    got.pairs,
                    got.layouts,
                    got.drone_first,
                    got.ground_first,
                    got.ties
                ),
                (
                    count("pairs"),
                    count("layouts"),
                    count("drone_first"),
                    count("ground_first"),
                    count("ties")
                ),
                "{name}"
            );
            close(got.drone_win_rate, &w["drone_win_rate"], name);
            close(
                got.drone_win_rate_ci95[0],
                &w["drone_win_rate_ci95"][0],
                name,
            );
            close(
                got.drone_win_rate_ci95[1],
                &w["drone_win_rate_ci95"][1],
                name,
            );
            close(got.tau_s, &w["tau_s"], name);
            close(got.drone_mean_s, &w["drone_mean_s"], name);
            close(got.ground_mean_s, &w["ground_mean_s"], name);
            close(got.difference_s, &w["difference_s"], name);
            close(got.ratio.unwrap(), &w["ratio"], name);
            let q = got.layout_ratios.unwrap();
            close(q.q1, &w["layout_ratios"]["q1"], name);
            close(q.median, &w["layout_ratios"]["median"], name);
            close(q.q3, &w["layout_ratios"]["q3"], name);
            if got.layouts > 1 {
                let [lo, hi] = got.ratio_ci95.unwrap();
                assert!(
                    lo <= got.ratio.unwrap() && got.ratio.unwrap() <= hi,
                    "{name}"
                );
            }
        }
    }

    #[test]
    fn quantiles_as_numpy() {
        // numpy.quantile([1, 2, 4, 8], [0.25, 0.5, 0.75]) = [1.75, 3.0, 5.0].
        let v = [1.0, 2.0, 4.0, 8.0];
        assert_eq!(quantile(&v, 0.25), Some(1.75));
        assert_eq!(quantile(&v, 0.5), Some(3.0));
        assert_eq!(quantile(&v, 0.75), Some(5.0));
        assert_eq!(quantile(&[], 0.5), None);
    }
}

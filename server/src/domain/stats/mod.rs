//! Statistics of mission times, shared by the CLI (`sar compare`) and the service
//! (`GET /api/comparisons`, batches).
//!
//! # What is computed, and why this way
//! - [`summarize`]: n, mean, median, sample standard deviation (Bessel's n − 1) and the
//!   two-sided 95 % Student-t confidence interval of the mean,
//!   `mean ± t(0.975, n − 1) · s / √n`. Mission times of a few dozen seeds are far from
//!   "large n", so the t quantile (from `statrs`), not 1.96, is used.
//! - [`ratio_of_means`]: the ratio `R = mean(a) / mean(b)` (e.g. UAV/SLAM mission time)
//!   and its 95 % CI by the **delta method on the log scale**. For independent samples,
//!   `Var(ln R) ≈ s_a²/(n_a·ā²) + s_b²/(n_b·b̄²)` (the squared coefficients of variation of
//!   the two means). The interval is `exp(ln R ± t · √Var)` with the t quantile at the
//!   Welch–Satterthwaite degrees of freedom of the two terms. Working on the log scale
//!   keeps the interval positive and asymmetric, as a ratio of positive times should be.
//!   The two teams are treated as independent samples: a mission time exists only for
//!   successful runs, so the two teams' successes are generally not the same seeds and a
//!   paired analysis would silently drop data.
//! - Nothing here returns NaN or infinity: what cannot be computed is `None` (JSON
//!   `null`): the mean and median of no values, the standard deviation and interval of
//!   fewer than two, the ratio when either side has no values or a mean ≤ 0.
//! - Non-finite inputs (NaN, ±∞) are ignored: they are not measurements.

pub mod crossover;
pub mod deadline;
pub mod paired;
pub mod survival;
pub mod verdict;

use serde::{Deserialize, Serialize};
use sim_core::{MissionResult, Outcome, Team};
use statrs::distribution::{ContinuousCDF, StudentsT};
use statrs::statistics::{Data, Median, Statistics};

/// Confidence level of every interval in this module.
pub const CONFIDENCE: f64 = 0.95;

/// Descriptive statistics of one sample (e.g. the mission times of one team); the
/// default is the summary of no values.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Number of (finite) values.
    pub n: usize,
    /// Arithmetic mean; `None` when `n == 0`.
    pub mean: Option<f64>,
    /// Median (mean of the two middle values for even `n`); `None` when `n == 0`.
    pub median: Option<f64>,
    /// Sample standard deviation (n − 1 in the denominator); `None` when `n < 2`.
    pub std: Option<f64>,
    /// 95 % Student-t confidence interval of the mean, `[low, high]`; `None` when `n < 2`.
    pub ci95: Option<[f64; 2]>,
}

/// The ratio of two means with its confidence interval, see [`ratio_of_means`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ratio {
    /// `mean(a) / mean(b)`.
    pub ratio: f64,
    /// 95 % CI by the log-scale delta method; `None` when either sample has fewer than
    /// two values (no variance to propagate).
    pub ci95: Option<[f64; 2]>,
}

/// Two-sided t quantile `t(1 − (1 − CONFIDENCE)/2, df)`; `None` for `df` not > 0.
pub fn t_quantile(df: f64) -> Option<f64> {
    if !(df.is_finite() && df > 0.0) {
        return None;
    }
    let t = StudentsT::new(0.0, 1.0, df).ok()?;
    let q = t.inverse_cdf(1.0 - (1.0 - CONFIDENCE) / 2.0);
    q.is_finite().then_some(q)
}

fn finite(values: &[f64]) -> Vec<f64> {
    values.iter().copied().filter(|v| v.is_finite()).collect()
}

/// Summarise a sample; see the module docs for the definitions.
///
/// ```
/// let s = sar_server::domain::stats::summarize(&[1.0, 2.0, 3.0, 4.0]);
/// assert_eq!((s.n, s.mean, s.median), (4, Some(2.5), Some(2.5)));
/// assert!(sar_server::domain::stats::summarize(&[]).ci95.is_none());
/// ```
pub fn summarize(values: &[f64]) -> Summary {
    let v = finite(values);
    let n = v.len();
    if n == 0 {
        return Summary {
            n,
            mean: None,
            median: None,
            std: None,
            ci95: None,
        };
    }
    let mean = v.iter().mean();
    let median = Data::new(v.clone()).median();
    let (std, ci95) = if n >= 2 {
        let std = v.iter().std_dev();
        let half = t_quantile((n - 1) as f64).map(|t| t * std / (n as f64).sqrt());
        (Some(std), half.map(|h| [mean - h, mean + h]))
    } else {
        (None, None)
    };
    Summary {
        n,
        mean: Some(mean),
        median: Some(median),
        std,
        ci95,
    }
}

/// `mean(a) / mean(b)` with a 95 % CI by the delta method on the log scale (module docs).
///
/// `None` when either sample is empty or either mean is ≤ 0 (a ratio of times needs
/// positive times). When both samples have zero variance the interval is the point itself.
///
/// ```
/// let r = sar_server::domain::stats::ratio_of_means(&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.0]).unwrap();
/// assert!((r.ratio - 0.5).abs() < 1e-12);
/// let [lo, hi] = r.ci95.unwrap();
/// assert!(lo < 0.5 && 0.5 < hi);
/// ```
pub fn ratio_of_means(a: &[f64], b: &[f64]) -> Option<Ratio> {
    let (a, b) = (summarize(a), summarize(b));
    let (ma, mb) = (a.mean?, b.mean?);
    if ma <= 0.0 || mb <= 0.0 {
        return None;
    }
    let ratio = ma / mb;
    let ci95 = match (a.std, b.std) {
        (Some(sa), Some(sb)) => {
            // Squared coefficients of variation of the two means.
            let va = sa * sa / (a.n as f64 * ma * ma);
            let vb = sb * sb / (b.n as f64 * mb * mb);
            let var = va + vb;
            if var == 0.0 {
                Some([ratio, ratio])
            } else {
                let df = var * var / (va * va / (a.n as f64 - 1.0) + vb * vb / (b.n as f64 - 1.0));
                t_quantile(df).map(|t| {
                    let half = t * var.sqrt();
                    [ratio * (-half).exp(), ratio * half.exp()]
                })
            }
        }
        _ => None,
    };
    Some(Ratio { ratio, ci95 })
}

/// What one team achieved over a set of runs: the figures of `sar compare` and of the
/// service's comparisons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TeamStats {
    /// The team.
    pub team: Team,
    /// Runs counted (every outcome, cancelled runs excluded).
    pub n: usize,
    /// Runs with outcome `success`.
    pub successes: usize,
    /// `successes / n`; `None` when `n == 0`.
    pub success_rate: Option<f64>,
    /// Mission time, s, over the successful runs (only they have one).
    pub mission_time_s: Summary,
    /// Search time, s, over every run that finished its search phase.
    pub search_time_s: Summary,
    /// Rescue time (mission − search), s, over the successful runs that have one.
    pub rescue_time_s: Summary,
    /// The study's own end point, s: when the UGV's controller believed it was done
    /// (SPEC §1), over every run where that happened (whatever the outcome).
    #[serde(default)]
    pub controller_done_s: Summary,
    /// Restricted mean time to full rescue up to the time limit, s: every run counts, one
    /// that did not rescue everyone as not done by its time limit ([`full_rescue`]).
    #[serde(default)]
    pub full_rescue_rmst: Option<survival::Rmst>,
    /// Fraction of victims reached by time t (Kaplan–Meier over victims, a victim not
    /// reached censored at its run's time limit, [`victim_times`]), thinned to
    /// [`CURVE_POINTS`].
    #[serde(default)]
    pub victims_curve: Vec<CurvePoint>,
    /// Fraction of runs with every victim reached by time t (Kaplan–Meier over runs).
    #[serde(default)]
    pub runs_curve: Vec<CurvePoint>,
}

/// Most points of a rescue curve: the last Kaplan–Meier step of each of this many equal
/// time bins up to the last step (within a bin's width of the exact curve: 1.2 s of a
/// 600 s mission), so that a 10,000-mission comparison stays a small answer.
pub const CURVE_POINTS: usize = 500;

/// A point of a rescue curve: the fraction done by `t` (1 − the Kaplan–Meier `S(t)`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// Time, s.
    pub t: f64,
    /// Fraction done by `t`.
    pub fraction: f64,
    /// 95 % band; `None` where undefined (every unit done).
    pub ci95: Option<[f64; 2]>,
}

/// A rescue curve from Kaplan–Meier steps, thinned to at most [`CURVE_POINTS`] points.
pub fn rescue_curve(steps: &[survival::KmStep]) -> Vec<CurvePoint> {
    let Some(last) = steps.last() else {
        return Vec::new();
    };
    let width = last.t / CURVE_POINTS as f64;
    let bin = |t: f64| {
        if width > 0.0 {
            ((t / width).ceil() as usize).min(CURVE_POINTS)
        } else {
            0
        }
    };
    steps
        .iter()
        .enumerate()
        .filter(|(i, s)| steps.get(i + 1).is_none_or(|next| bin(next.t) != bin(s.t)))
        .map(|(_, s)| CurvePoint {
            t: s.t,
            fraction: 1.0 - s.survival,
            ci95: s.ci95.map(|[lo, hi]| [1.0 - hi, 1.0 - lo]),
        })
        .collect()
}

/// A run's time to full rescue, the one (time, event) pair every statistic of a run's
/// rescue reads (RMST, rescue curves, A₁₂, precision, team sizes, sweeps): its mission
/// time when it rescued everyone; otherwise *not rescued by its time limit*, censored at
/// the limit whatever the outcome. An `incomplete` run's robots stopped and nobody else
/// is coming, so censoring it when they stopped ("it may still happen later") would hand
/// its weight to the runs that did finish and underestimate the team's time.
///
/// Cancelled runs are not observations at all: the callers leave them out (and failed
/// missions have no result to pass).
pub fn full_rescue(r: &MissionResult) -> survival::Observation {
    match (r.outcome, r.mission_time_s) {
        (Outcome::Success, Some(t)) => survival::Observation::event(t),
        _ => survival::Observation::censored(r.options.time_limit_s),
    }
}

/// Each victim's time to being reached in a run: when it was reached, else not reached
/// by the run's time limit (censored there, as in [`full_rescue`]: a run that stopped
/// early reaches nobody later).
pub fn victim_times(r: &MissionResult) -> impl Iterator<Item = survival::Observation> + '_ {
    r.victims.iter().map(|v| match v.reached_at_s {
        Some(t) => survival::Observation::event(t),
        None => survival::Observation::censored(r.options.time_limit_s),
    })
}

/// The restriction of the RMST: the shortest time limit among the runs.
pub(crate) fn restriction<'a>(runs: impl IntoIterator<Item = &'a MissionResult>) -> f64 {
    runs.into_iter()
        .map(|r| r.options.time_limit_s)
        .fold(f64::INFINITY, f64::min)
}

/// Statistics of `team`'s runs among `results` (other teams' runs and cancelled runs are
/// ignored: a cancelled run says nothing about the team).
pub fn team_stats<'a>(
    team: Team,
    results: impl IntoIterator<Item = &'a MissionResult>,
) -> TeamStats {
    team_stats_with(team, results, Curves::Drawn)
}

/// Whether a computation draws the rescue curves (a sweep's grid does not show them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Curves {
    /// `victims_curve` and `runs_curve` filled.
    Drawn,
    /// Both left empty (everything else the same).
    Skipped,
}

/// [`team_stats`], drawing the rescue curves or not.
pub fn team_stats_with<'a>(
    team: Team,
    results: impl IntoIterator<Item = &'a MissionResult>,
    curves: Curves,
) -> TeamStats {
    let runs: Vec<&MissionResult> = results
        .into_iter()
        .filter(|r| r.team == team && r.outcome != Outcome::Cancelled)
        .collect();
    let n = runs.len();
    let successes = runs
        .iter()
        .filter(|r| r.outcome == Outcome::Success)
        .count();
    let pick = |f: fn(&MissionResult) -> Option<f64>| -> Vec<f64> {
        runs.iter().filter_map(|r| f(r)).collect()
    };
    // One Kaplan–Meier estimate of the time to full rescue for the RMST and the curve.
    let runs_km = survival::kaplan_meier(&runs.iter().map(|r| full_rescue(r)).collect::<Vec<_>>());
    TeamStats {
        team,
        n,
        successes,
        success_rate: (n > 0).then(|| successes as f64 / n as f64),
        mission_time_s: summarize(&pick(|r| {
            (r.outcome == Outcome::Success)
                .then_some(r.mission_time_s)
                .flatten()
        })),
        search_time_s: summarize(&pick(|r| r.search_time_s)),
        rescue_time_s: summarize(&pick(|r| {
            (r.outcome == Outcome::Success)
                .then_some(r.rescue_time_s)
                .flatten()
        })),
        controller_done_s: summarize(&pick(|r| r.controller_done_s)),
        // No runs: no restriction (∞), so no RMST.
        full_rescue_rmst: survival::rmst_of_curve(&runs_km, restriction(runs.iter().copied())),
        victims_curve: match curves {
            Curves::Drawn => rescue_curve(&survival::kaplan_meier(
                &runs
                    .iter()
                    .flat_map(|r| victim_times(r))
                    .collect::<Vec<_>>(),
            )),
            Curves::Skipped => Vec::new(),
        },
        runs_curve: match curves {
            Curves::Drawn => rescue_curve(&runs_km),
            Curves::Skipped => Vec::new(),
        },
    }
}

/// The teams' restricted mean times to full rescue compared, alone: what
/// [`compare_teams`] gives as `uav_slam_rmst`, without the rest (no curves, summaries or
/// A₁₂), for the precision curves, which need it at many seed counts.
pub fn rmst_comparison<'a>(
    results: impl IntoIterator<Item = &'a MissionResult> + Clone,
) -> Option<survival::RmstComparison> {
    let team = |team: Team| -> Option<survival::Rmst> {
        let runs: Vec<&MissionResult> = results
            .clone()
            .into_iter()
            .filter(|r| r.team == team && r.outcome != Outcome::Cancelled)
            .collect();
        let obs: Vec<survival::Observation> = runs.iter().map(|r| full_rescue(r)).collect();
        survival::rmst(&obs, restriction(runs.iter().copied()))
    };
    let (drone, ground) = pair_of(results.clone());
    let (a, b) = (team(drone)?, team(ground)?);
    survival::compare_rmst(&a, &b)
}

/// The drone team and the ground team among `results`: the first composition of each
/// kind present (the study's `uav_ugv` and `slam_ugv` when a kind is absent). A
/// comparison group holds one composition of each kind (see `comparisons.rs`).
pub fn pair_of<'a>(results: impl IntoIterator<Item = &'a MissionResult>) -> (Team, Team) {
    let (mut drone, mut ground) = (None, None);
    for r in results {
        let slot = if r.team.has_uavs() {
            &mut drone
        } else {
            &mut ground
        };
        slot.get_or_insert(r.team);
        if drone.is_some() && ground.is_some() {
            break;
        }
    }
    (
        drone.unwrap_or(Team::UAV_UGV),
        ground.unwrap_or(Team::SLAM_UGV),
    )
}

/// The drone team and the ground team on the same runs, with the ratio of their mean
/// mission times. The fields keep the study's team names; with other compositions
/// `uav_ugv` holds the drone team (of any size) and `slam_ugv` the ground team, each
/// naming its composition in `team`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TeamComparison {
    /// The drone-assisted team (`uav_ugv`).
    pub uav_ugv: TeamStats,
    /// The ground robot alone (`slam_ugv`).
    pub slam_ugv: TeamStats,
    /// mean mission time of `uav_ugv` / mean mission time of `slam_ugv` (< 1: the drone
    /// team is faster); `None` when either team has no success.
    pub uav_slam_ratio: Option<Ratio>,
    /// The same ratio of the mean `controller_done_s` (the study's end point); `None` when
    /// either team has none.
    #[serde(default)]
    pub uav_slam_controller_done_ratio: Option<Ratio>,
    /// The teams' restricted mean times to full rescue compared (drone team − / ÷ SLAM
    /// team), failures counted; `None` unless both have runs.
    #[serde(default)]
    pub uav_slam_rmst: Option<survival::RmstComparison>,
    /// Vargha–Delaney A₁₂: the probability that a drone-team run rescues everyone sooner
    /// than a SLAM run (failed runs ranked last); `None` unless both have runs.
    #[serde(default)]
    pub uav_sooner_a12: Option<survival::EffectSize>,
}

/// Compare the drone team with the ground team over `results` (any mix of both teams'
/// runs; with several compositions of a kind, the first of each, see [`pair_of`]).
pub fn compare_teams(results: &[MissionResult]) -> TeamComparison {
    compare_teams_with(results, Curves::Drawn)
}

/// [`compare_teams`], drawing the rescue curves or not.
pub fn compare_teams_with(results: &[MissionResult], curves: Curves) -> TeamComparison {
    let (drone, ground) = pair_of(results);
    compare_pair(results, drone, ground, curves)
}

/// Compare `drone` (the first side: ratios are its times over the other's) with
/// `ground` over `results` (other teams' runs ignored). The sides need not be of
/// different kinds: a sweep compares every team with its reference this way.
pub fn compare_pair(
    results: &[MissionResult],
    drone: Team,
    ground: Team,
    curves: Curves,
) -> TeamComparison {
    let times = |team: Team| -> Vec<f64> {
        results
            .iter()
            .filter(|r| r.team == team && r.outcome == Outcome::Success)
            .filter_map(|r| r.mission_time_s)
            .collect()
    };
    let done = |team: Team| -> Vec<f64> {
        results
            .iter()
            .filter(|r| r.team == team && r.outcome != Outcome::Cancelled)
            .filter_map(|r| r.controller_done_s)
            .collect()
    };
    let uav = team_stats_with(drone, results, curves);
    let slam = team_stats_with(ground, results, curves);
    let rescue = |team: Team| -> Vec<survival::Observation> {
        results
            .iter()
            .filter(|r| r.team == team && r.outcome != Outcome::Cancelled)
            .map(full_rescue)
            .collect()
    };
    TeamComparison {
        uav_slam_rmst: uav
            .full_rescue_rmst
            .as_ref()
            .zip(slam.full_rescue_rmst.as_ref())
            .and_then(|(a, b)| survival::compare_rmst(a, b)),
        uav_sooner_a12: survival::vargha_delaney(&rescue(drone), &rescue(ground)),
        uav_ugv: uav,
        slam_ugv: slam,
        uav_slam_ratio: ratio_of_means(&times(drone), &times(ground)),
        uav_slam_controller_done_ratio: ratio_of_means(&done(drone), &done(ground)),
    }
}

/// The pairs among `results`: a run of `drone` and a run of `ground` on the same layout
/// (scenario content hash) with the same seed, cancelled runs left out; with repeats of
/// one (layout, seed), the k-th run of each team pair up.
pub fn pairs_of(results: &[MissionResult], drone: Team, ground: Team) -> Vec<paired::Pair> {
    let key = |r: &MissionResult| (r.scenario.clone(), r.scenario_hash.clone(), r.seed);
    let mut grounds: std::collections::BTreeMap<_, std::collections::VecDeque<&MissionResult>> =
        std::collections::BTreeMap::new();
    for r in results
        .iter()
        .filter(|r| r.team == ground && r.outcome != Outcome::Cancelled)
    {
        grounds.entry(key(r)).or_default().push_back(r);
    }
    results
        .iter()
        .filter(|r| r.team == drone && r.outcome != Outcome::Cancelled)
        .filter_map(|d| {
            let g = grounds.get_mut(&key(d))?.pop_front()?;
            Some(paired::Pair {
                layout: format!("{}#{}", d.scenario, d.scenario_hash),
                seed: d.seed,
                drone: full_rescue(d),
                ground: full_rescue(g),
            })
        })
        .collect()
}

/// What a comparison means, beside its figures: the paired section (when its runs form
/// pairs), the warnings and the verdict ([`verdict`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assessment {
    /// Paired statistics over the (layout, seed) pairs; `None` without pairs.
    pub paired: Option<paired::Paired>,
    /// What the reader must know before trusting the figures.
    pub warnings: Vec<verdict::Warning>,
    /// One sentence a planner can read; `None` unless both teams have runs.
    pub verdict: Option<String>,
}

/// Assess the comparison `c` of `results` (its runs) on `scenario`.
pub fn assess(scenario: &str, results: &[MissionResult], c: &TeamComparison) -> Assessment {
    assess_with(scenario, results, c, verdict::DRONE_GROUND)
}

/// [`assess`], the sentences calling the two sides `sides` (e.g. a team of one kind
/// against a reference of the same kind).
pub fn assess_with(
    scenario: &str,
    results: &[MissionResult],
    c: &TeamComparison,
    sides: [&str; 2],
) -> Assessment {
    let paired = paired::paired(&pairs_of(results, c.uav_ugv.team, c.slam_ugv.team));
    let e = verdict::Evidence {
        scenario,
        results,
        drone: &c.uav_ugv,
        ground: &c.slam_ugv,
        rmst: c.uav_slam_rmst.as_ref(),
        paired: paired.as_ref(),
        sides,
    };
    Assessment {
        warnings: verdict::warnings(&e),
        verdict: verdict::verdict(&e),
        paired,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn the_rmst_comparison_alone_equals_the_full_one() {
        let fixtures: Vec<MissionResult> = (0..6)
            .flat_map(|seed| {
                Team::ALL.iter().copied().map(move |team| {
                    let s = sim_core::scenario::builtin("scenario-1").unwrap();
                    sim_core::run(
                        &s,
                        &sim_core::MissionOptions {
                            team,
                            seed,
                            noise: true,
                            time_limit_s: 70.0,
                            ..Default::default()
                        },
                    )
                    .unwrap()
                })
            })
            .collect();
        let full = compare_teams(&fixtures).uav_slam_rmst;
        assert!(full.is_some());
        assert_eq!(rmst_comparison(&fixtures), full);
        // Without curves: everything else equal.
        let mut drawn = compare_teams(&fixtures);
        let skipped = compare_teams_with(&fixtures, Curves::Skipped);
        assert!(!drawn.uav_ugv.runs_curve.is_empty());
        assert!(skipped.uav_ugv.runs_curve.is_empty() && skipped.slam_ugv.victims_curve.is_empty());
        for t in [&mut drawn.uav_ugv, &mut drawn.slam_ugv] {
            t.victims_curve.clear();
            t.runs_curve.clear();
        }
        assert_eq!(drawn, skipped);
    }

    #[test]
    fn t_quantiles_match_tables() {
        // Standard two-sided 95 % table values.
        assert!(close(t_quantile(1.0).unwrap(), 12.706, 1e-3));
        assert!(close(t_quantile(2.0).unwrap(), 4.303, 1e-3));
        assert!(close(t_quantile(9.0).unwrap(), 2.262, 1e-3));
        assert!(close(t_quantile(1e6).unwrap(), 1.960, 1e-3));
        assert_eq!(t_quantile(0.0), None);
        assert_eq!(t_quantile(f64::NAN), None);
    }

    #[test]
    fn summary_of_three_values_by_hand() {
        // mean 2, s² = ((−1)² + 0 + 1²)/2 = 1, half width = 4.3027 · 1/√3 = 2.4841.
        let s = summarize(&[3.0, 1.0, 2.0]);
        assert_eq!(s.n, 3);
        assert_eq!(s.mean, Some(2.0));
        assert_eq!(s.median, Some(2.0));
        assert!(close(s.std.unwrap(), 1.0, 1e-12));
        let [lo, hi] = s.ci95.unwrap();
        assert!(close(lo, 2.0 - 2.48414, 1e-4), "{lo}");
        assert!(close(hi, 2.0 + 2.48414, 1e-4), "{hi}");
    }

    #[test]
    fn median_of_even_count_is_mean_of_middle_pair() {
        let s = summarize(&[10.0, 1.0, 4.0, 2.0]);
        assert_eq!(s.median, Some(3.0));
        assert_eq!(s.mean, Some(4.25));
    }

    #[test]
    fn small_samples_give_none_not_nan() {
        let empty = summarize(&[]);
        assert_eq!(
            empty,
            Summary {
                n: 0,
                mean: None,
                median: None,
                std: None,
                ci95: None
            }
        );
        let one = summarize(&[7.5]);
        assert_eq!((one.n, one.mean, one.median), (1, Some(7.5), Some(7.5)));
        assert_eq!((one.std, one.ci95), (None, None));
        let json = serde_json::to_string(&one).unwrap();
        assert_eq!(
            json,
            r#"{"n":1,"mean":7.5,"median":7.5,"std":null,"ci95":null}"#
        );
    }

    #[test]
    fn non_finite_values_are_ignored() {
        let s = summarize(&[1.0, f64::NAN, 3.0, f64::INFINITY]);
        assert_eq!((s.n, s.mean), (2, Some(2.0)));
    }

    #[test]
    fn constant_sample_has_zero_width_interval() {
        let s = summarize(&[5.0, 5.0, 5.0]);
        assert_eq!(s.std, Some(0.0));
        assert_eq!(s.ci95, Some([5.0, 5.0]));
    }

    #[test]
    fn ratio_ci_by_hand() {
        // a = [1, 2, 3]: mean 2, s 1, n 3 → va = 1/(3·4) = 1/12.
        // b = [2, 4, 6]: mean 4, s 2, n 3 → vb = 4/(3·16) = 1/12.
        // var = 1/6; df = (1/6)² / (2 · (1/12)² / 2) = 4; t(0.975, 4) = 2.77645.
        // half = 2.77645 · √(1/6) = 1.13348; CI = 0.5 · e^(∓1.13348) = [0.16094, 1.55330].
        let r = ratio_of_means(&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.0]).unwrap();
        assert!(close(r.ratio, 0.5, 1e-12));
        let [lo, hi] = r.ci95.unwrap();
        assert!(close(lo, 0.16094, 1e-4), "{lo}");
        assert!(close(hi, 1.55330, 1e-4), "{hi}");
        // The log-scale interval is symmetric in ln R.
        assert!(close((hi / r.ratio).ln(), (r.ratio / lo).ln(), 1e-12));
    }

    #[test]
    fn ratio_edge_cases() {
        assert_eq!(ratio_of_means(&[], &[1.0, 2.0]), None);
        assert_eq!(ratio_of_means(&[1.0], &[]), None);
        assert_eq!(ratio_of_means(&[0.0, 0.0], &[1.0, 2.0]), None);
        let single = ratio_of_means(&[2.0], &[4.0, 4.0]).unwrap();
        assert_eq!((single.ratio, single.ci95), (0.5, None));
        let exact = ratio_of_means(&[2.0, 2.0], &[4.0, 4.0]).unwrap();
        assert_eq!(exact.ci95, Some([0.5, 0.5]));
        // One side without variance: df = n of the other side − 1.
        let half = ratio_of_means(&[1.0, 2.0, 3.0], &[4.0, 4.0]).unwrap();
        let t = t_quantile(2.0).unwrap();
        let h = t * (1.0f64 / 12.0).sqrt();
        let [lo, hi] = half.ci95.unwrap();
        assert!(close(lo, 0.5 * (-h).exp(), 1e-12) && close(hi, 0.5 * h.exp(), 1e-12));
    }

    /// A result of `team` with these end points (scenario-1, seed 0), for tests here and
    /// in the comparisons.
    pub(crate) fn run(
        team: Team,
        outcome: Outcome,
        mission: Option<f64>,
        search: Option<f64>,
    ) -> MissionResult {
        MissionResult {
            outcome,
            mission_time_s: mission,
            search_time_s: search,
            rescue_time_s: mission.zip(search).map(|(m, s)| m - s),
            sim_time_s: mission.unwrap_or(600.0),
            wall_time_s: 0.1,
            real_time_factor: 1000.0,
            steps: 1,
            victims: Vec::new(),
            uav_path_m: 0.0,
            ugv_path_m: 0.0,
            ugv_collisions: 0,
            false_detections: 0,
            controller_done_s: None,
            radio: Default::default(),
            fleet: None,
            scenario: "scenario-1".into(),
            team,
            detector: sim_core::Detector::Frame,
            seed: 0,
            version: sim_core::VERSION.into(),
            scenario_hash: String::new(),
            options: Default::default(),
        }
    }

    /// A fixture run (`scripts/censoring_fixtures.py`) as a result: its team, outcome,
    /// times, limit and victims.
    pub(crate) fn fixture_run(v: &serde_json::Value) -> MissionResult {
        let team: Team = serde_json::from_value(v["team"].clone()).unwrap();
        let outcome: Outcome = serde_json::from_value(v["outcome"].clone()).unwrap();
        let mut r = run(team, outcome, v["mission_time_s"].as_f64(), None);
        r.sim_time_s = v["sim_time_s"].as_f64().unwrap();
        r.options.time_limit_s = v["time_limit_s"].as_f64().unwrap();
        r.victims = v["victims_reached_s"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
            .map(|(i, t)| sim_core::VictimSummary {
                id: format!("v{i}"),
                position: [0.0, 0.0],
                detected_by: None,
                detected_at_s: None,
                reported_position: None,
                report_error_m: None,
                reached_at_s: t.as_f64(),
                passed_undetected_at_s: None,
                sightings: 0,
                reached_by: None,
                visits: 0,
            })
            .collect();
        r
    }

    /// Every point of a drawn curve lies on the independent Kaplan–Meier curve (`steps`:
    /// `{t, survival}`), and the curve ends at its last step (thinning keeps the last step
    /// of each bin).
    pub(crate) fn assert_curve(curve: &[CurvePoint], steps: &serde_json::Value, what: &str) {
        let steps = steps.as_array().unwrap();
        assert_eq!(curve.is_empty(), steps.is_empty(), "{what}: drawn");
        for p in curve {
            let s = steps
                .iter()
                .find(|s| s["t"].as_f64() == Some(p.t))
                .unwrap_or_else(|| panic!("{what}: no step at {}", p.t));
            let want = 1.0 - s["survival"].as_f64().unwrap();
            assert!(
                close(p.fraction, want, 1e-9),
                "{what} at {}: {} vs {want}",
                p.t,
                p.fraction
            );
        }
        if let (Some(p), Some(s)) = (curve.last(), steps.last()) {
            assert_eq!(Some(p.t), s["t"].as_f64(), "{what}: last step");
        }
    }

    /// Kaplan–Meier steps, unthinned, against lifelines' (every step, in order).
    fn assert_steps(km: &[survival::KmStep], steps: &serde_json::Value, what: &str) {
        let steps = steps.as_array().unwrap();
        assert_eq!(km.len(), steps.len(), "{what}: steps");
        for (k, w) in km.iter().zip(steps) {
            assert!(close(k.t, w["t"].as_f64().unwrap(), 1e-9), "{what}: t");
            let want = w["survival"].as_f64().unwrap();
            assert!(close(k.survival, want, 1e-9), "{what} at {}", k.t);
        }
    }

    /// The time to full rescue of whole runs against `lifelines` (and scipy for A₁₂), fed
    /// the pairs its script derives from the runs' records by the rule stated there:
    /// incomplete runs, timeouts at different limits, a team never done, one always done,
    /// and a real `sar compare` (`censoring_fixtures.json`).
    #[test]
    fn runs_and_victims_agree_with_lifelines() {
        let doc: serde_json::Value =
            serde_json::from_str(include_str!("censoring_fixtures.json")).unwrap();
        let groups = doc["groups"].as_array().unwrap();
        assert!(groups.len() >= 5, "hand-written groups and a real compare");
        for g in groups {
            let name = g["name"].as_str().unwrap();
            let results: Vec<MissionResult> = ["drone", "ground"]
                .iter()
                .flat_map(|side| g[side].as_array().unwrap().iter().map(fixture_run))
                .collect();
            let c = compare_teams(&results);
            let want = &g["expected"];
            for (side, st) in [("drone", &c.uav_ugv), ("ground", &c.slam_ugv)] {
                let w = &want[side];
                let what = format!("{name}, {side}");
                assert_eq!(st.n as u64, w["n"].as_u64().unwrap(), "{what}: n");
                assert_eq!(
                    st.successes as u64,
                    w["successes"].as_u64().unwrap(),
                    "{what}"
                );
                let r = st.full_rescue_rmst.unwrap();
                assert_eq!(r.tau, w["tau"].as_f64().unwrap(), "{what}: tau");
                assert!(
                    close(r.value, w["rmst"].as_f64().unwrap(), 1e-9),
                    "{what}: rmst {}",
                    r.value
                );
                assert!(
                    close(r.variance, w["rmst_variance"].as_f64().unwrap(), 1e-9),
                    "{what}: rmst variance"
                );
                assert_curve(&st.runs_curve, &w["runs_km"], &format!("{what}: runs"));
                assert_curve(
                    &st.victims_curve,
                    &w["victims_km"],
                    &format!("{what}: victims"),
                );
            }
            for (side, team) in [("drone", Team::UAV_UGV), ("ground", Team::SLAM_UGV)] {
                let runs: Vec<&MissionResult> = results
                    .iter()
                    .filter(|r| r.team == team && r.outcome != Outcome::Cancelled)
                    .collect();
                let what = format!("{name}, {side}");
                let obs: Vec<_> = runs.iter().map(|r| full_rescue(r)).collect();
                assert_steps(&survival::kaplan_meier(&obs), &want[side]["runs_km"], &what);
                let obs: Vec<_> = runs.iter().flat_map(|r| victim_times(r)).collect();
                assert_steps(
                    &survival::kaplan_meier(&obs),
                    &want[side]["victims_km"],
                    &what,
                );
            }
            let ratio = c.uav_slam_rmst.unwrap().ratio;
            assert!(
                close(ratio, want["rmst_ratio"].as_f64().unwrap(), 1e-9),
                "{name}: ratio"
            );
            let a12 = c.uav_sooner_a12.unwrap().a12;
            assert!(
                close(a12, want["a12"].as_f64().unwrap(), 1e-9),
                "{name}: a12"
            );
            // The comparison alone (precision curves, sweeps) reads the same pairs.
            assert_eq!(rmst_comparison(&results), c.uav_slam_rmst, "{name}");
        }
    }

    /// An incomplete run is not done by its time limit, not when its robots stopped; a
    /// victim it never reached likewise.
    #[test]
    fn a_run_that_stopped_early_is_censored_at_its_limit() {
        let mut r = run(Team::SLAM_UGV, Outcome::Incomplete, None, Some(100.0));
        r.sim_time_s = 140.0;
        r.options.time_limit_s = 300.0;
        r.victims = fixture_run(&serde_json::json!({
            "team": "slam_ugv", "outcome": "incomplete", "mission_time_s": null,
            "sim_time_s": 140.0, "time_limit_s": 300.0, "victims_reached_s": [90.0, null]
        }))
        .victims;
        assert_eq!(full_rescue(&r), survival::Observation::censored(300.0));
        let v: Vec<_> = victim_times(&r).collect();
        assert_eq!(
            v,
            [
                survival::Observation::event(90.0),
                survival::Observation::censored(300.0)
            ]
        );
        let ok = run(Team::UAV_UGV, Outcome::Success, Some(62.5), Some(40.0));
        assert_eq!(full_rescue(&ok), survival::Observation::event(62.5));
        let timeout = run(Team::UAV_UGV, Outcome::Timeout, None, None);
        assert_eq!(
            full_rescue(&timeout),
            survival::Observation::censored(timeout.options.time_limit_s)
        );
    }

    #[test]
    fn team_stats_count_successes_and_use_only_their_times() {
        use Outcome::*;
        let results = vec![
            run(Team::UAV_UGV, Success, Some(100.0), Some(80.0)),
            run(Team::UAV_UGV, Success, Some(120.0), Some(80.0)),
            run(Team::UAV_UGV, Timeout, None, Some(80.0)),
            run(Team::UAV_UGV, Cancelled, None, None),
            run(Team::SLAM_UGV, Success, Some(300.0), Some(200.0)),
            run(Team::SLAM_UGV, Incomplete, None, Some(250.0)),
        ];
        let c = compare_teams(&results);
        assert_eq!((c.uav_ugv.n, c.uav_ugv.successes), (3, 2));
        assert_eq!(c.uav_ugv.success_rate, Some(2.0 / 3.0));
        assert_eq!(c.uav_ugv.mission_time_s.mean, Some(110.0));
        assert_eq!(c.uav_ugv.search_time_s.n, 3);
        assert_eq!(c.uav_ugv.rescue_time_s.mean, Some(30.0));
        assert_eq!((c.slam_ugv.n, c.slam_ugv.successes), (2, 1));
        assert_eq!(c.slam_ugv.search_time_s.mean, Some(225.0));
        assert_eq!(c.slam_ugv.rescue_time_s.mean, Some(100.0));
        let r = c.uav_slam_ratio.unwrap();
        assert!(close(r.ratio, 110.0 / 300.0, 1e-12));
        // SLAM has a single success: no variance, no interval.
        assert_eq!(r.ci95, None);
    }

    #[test]
    fn no_runs_no_rates() {
        let c = compare_teams(&[]);
        assert_eq!((c.uav_ugv.n, c.uav_ugv.success_rate), (0, None));
        assert_eq!(c.uav_slam_ratio, None);
        let json = serde_json::to_value(&c).unwrap();
        assert!(json["uav_slam_ratio"].is_null());
        assert!(json["slam_ugv"]["mission_time_s"]["mean"].is_null());
    }
}

/// The 95 % Wilson score interval of a proportion `successes / n` (null when `n` is 0):
/// unlike the normal approximation it stays in [0, 1] and is not empty at 0 or n.
pub fn wilson(successes: usize, n: usize) -> Option<[f64; 2]> {
    if n == 0 {
        return None;
    }
    let (z, n) = (survival::z(), n as f64);
    let p = successes as f64 / n;
    let denom = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denom;
    Some([(centre - half).max(0.0), (centre + half).min(1.0)])
}

#[cfg(test)]
mod wilson_tests {
    use super::wilson;

    #[test]
    fn wilson_matches_the_published_example_and_the_edges() {
        // Newcombe (1998), Statistics in Medicine 17:857, example 81/263: 0.2553 to 0.3662.
        let [lo, hi] = wilson(81, 263).unwrap();
        assert!(
            (lo - 0.2553).abs() < 5e-5 && (hi - 0.3662).abs() < 5e-5,
            "{lo} {hi}"
        );
        // Hand-computed: 0/10 → [0, 0.2775], 5/10 → [0.2366, 0.7634].
        let [lo, hi] = wilson(0, 10).unwrap();
        assert!(lo.abs() < 1e-12 && (hi - 0.27753).abs() < 1e-5, "{lo} {hi}");
        let [lo, hi] = wilson(5, 10).unwrap();
        assert!((lo - 0.23659).abs() < 1e-5 && (hi - 0.76341).abs() < 1e-5);
        assert_eq!(wilson(0, 0), None);
    }
}

//! Answers that say what they mean: the warnings a comparison carries and its verdict, one
//! sentence a planner can read, built from the numbers.
//!
//! Warnings (each a stable `code` and a sentence):
//! - `no_variation`: a team rescued everyone in every run at the very same time (noise
//!   off, one layout): its intervals have zero width because nothing varied, not because
//!   the estimate is exact. (A team that never finished is `censored_at_limit`.)
//! - `censored_at_limit`: a team never rescued everyone within the limit: its restricted
//!   mean time is the limit itself and any ratio with it is a bound, not an estimate.
//! - `few_pairs`: a paired comparison of fewer than [`FEW_PAIRS`] pairs.
//! - `few_runs`: a team with fewer than [`FEW_RUNS`] runs.
//! - `mixed_versions`: the runs come from different builds of the simulation.
//!
//! The verdict leads with the paired comparison when there is one (who rescued everyone
//! first, the paired ratio), else with the restricted mean times; when the ground team
//! never finished it states the bound instead of a ratio; when neither finished it says
//! the comparison says nothing about speed.

use serde::{Deserialize, Serialize};
use sim_core::{MissionResult, Outcome};

use super::paired::Paired;
use super::survival::RmstComparison;
use super::{TeamStats, full_rescue};

/// Fewer pairs than this draw the `few_pairs` warning.
pub const FEW_PAIRS: usize = 10;
/// Fewer runs of a team than this draw the `few_runs` warning (unpaired comparisons).
pub const FEW_RUNS: usize = 5;

/// One warning: a stable code for tools and a sentence for people.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Warning {
    /// `no_variation`, `censored_at_limit`, `few_pairs`, `few_runs` or `mixed_versions`.
    pub code: String,
    /// What it means, in words.
    pub message: String,
}

impl Warning {
    fn new(code: &str, message: String) -> Self {
        Self {
            code: code.into(),
            message,
        }
    }
}

/// What a verdict is built from: one comparison of a drone team with a ground team.
#[derive(Debug, Clone, Copy)]
pub struct Evidence<'a> {
    /// The scenario (or the base scenario of generated layouts).
    pub scenario: &'a str,
    /// Every run of the comparison (both teams; cancelled ones are ignored).
    pub results: &'a [MissionResult],
    /// The drone team's statistics.
    pub drone: &'a TeamStats,
    /// The ground team's.
    pub ground: &'a TeamStats,
    /// The teams' restricted mean times compared, when both have runs.
    pub rmst: Option<&'a RmstComparison>,
    /// The paired section, when the runs form pairs.
    pub paired: Option<&'a Paired>,
    /// What the sentences call the two sides: [`DRONE_GROUND`], or other words when
    /// both sides are of one kind (a sweep's team against its reference).
    pub sides: [&'a str; 2],
}

/// The sides' words of a drone team against a ground team.
pub const DRONE_GROUND: [&str; 2] = ["drone team", "ground team"];

fn pct(x: f64) -> String {
    format!("{:.0} %", 100.0 * x)
}

fn limit(e: &Evidence<'_>) -> f64 {
    super::restriction(e.results)
}

/// The warnings of a comparison (module docs), in a fixed order.
pub fn warnings(e: &Evidence<'_>) -> Vec<Warning> {
    let mut out = Vec::new();
    for t in [e.drone, e.ground] {
        let obs: Vec<_> = e
            .results
            .iter()
            .filter(|r| r.team == t.team && r.outcome != Outcome::Cancelled)
            .map(full_rescue)
            .collect();
        // A team that never finished does not vary either; `censored_at_limit` says that.
        if obs.len() >= 2 && obs[0].event && obs.iter().all(|o| *o == obs[0]) {
            let what = format!("took {:.1} s to rescue everyone", obs[0].time);
            out.push(Warning::new(
                "no_variation",
                format!(
                    "All {} runs of {} {what}: its intervals have zero width because \
                     nothing varied between the runs (noise off, or one layout), not because \
                     the estimate is exact. Vary the layouts or turn noise on.",
                    obs.len(),
                    t.team
                ),
            ));
        }
    }
    for t in [e.drone, e.ground] {
        if t.n > 0 && t.successes == 0 {
            out.push(Warning::new(
                "censored_at_limit",
                format!(
                    "{} never rescued everyone within {:.0} s (0 of {} runs): its restricted \
                     mean time is the time limit itself, so a ratio with it is a bound, not \
                     an estimate.",
                    t.team,
                    limit(e),
                    t.n
                ),
            ));
        }
    }
    match e.paired {
        Some(p) if p.pairs < FEW_PAIRS => out.push(Warning::new(
            "few_pairs",
            format!(
                "Only {} pairs ({} layout{}): the paired figures can move a lot with more \
                 seeds or layouts.",
                p.pairs,
                p.layouts,
                if p.layouts == 1 { "" } else { "s" }
            ),
        )),
        Some(_) => {}
        None => {
            for t in [e.drone, e.ground] {
                if t.n > 0 && t.n < FEW_RUNS {
                    out.push(Warning::new(
                        "few_runs",
                        format!(
                            "Only {} runs of {}: its intervals are wide or missing.",
                            t.n, t.team
                        ),
                    ));
                }
            }
        }
    }
    let mut versions: Vec<&str> = e.results.iter().map(|r| r.version.as_str()).collect();
    versions.sort_unstable();
    versions.dedup();
    if versions.len() > 1 {
        out.push(Warning::new(
            "mixed_versions",
            format!(
                "The runs come from {} builds of the simulation ({}): differences between \
                 them may be the code's, not the teams'.",
                versions.len(),
                versions.join(", ")
            ),
        ));
    }
    out
}

/// The verdict: one sentence built from the numbers (module docs); `None` unless both
/// teams have runs.
pub fn verdict(e: &Evidence<'_>) -> Option<String> {
    let (d, g) = (e.drone, e.ground);
    if d.n == 0 || g.n == 0 {
        return None;
    }
    let limit = limit(e);
    let (dn, gn) = (d.team.to_string(), g.team.to_string());
    let [ds, gs] = e.sides;
    if d.successes == 0 && g.successes == 0 {
        return Some(format!(
            "Neither team rescued everyone within {limit:.0} s ({dn} 0/{}, {gn} 0/{}): this \
             comparison says nothing about which is faster; raise the time limit.",
            d.n, g.n
        ));
    }
    let ratio = e
        .paired
        .and_then(|p| p.ratio.map(|r| (r, p.ratio_ci95)))
        .or_else(|| e.rmst.map(|c| (c.ratio, Some(c.ratio_ci95))));
    if g.successes == 0 {
        let bound = ratio.map_or(String::new(), |(r, _)| {
            format!(
                ": the {ds}'s advantage is at least {:.1}×, bounded by the time limit",
                1.0 / r
            )
        });
        return Some(format!(
            "The {gs} ({gn}) never rescued everyone within {limit:.0} s (0/{}){bound}; \
             the {ds} ({dn}) rescued everyone in {}/{}.",
            g.n, d.successes, d.n
        ));
    }
    if d.successes == 0 {
        return Some(format!(
            "The {ds} ({dn}) never rescued everyone within {limit:.0} s (0/{}), while \
             the {gs} ({gn}) did in {}/{}: the {gs} is faster, by at least \
             the margin the time limit allows.",
            d.n, g.successes, g.n
        ));
    }
    let (r, ci) = ratio?;
    let ci_text = ci.map_or(String::new(), |[lo, hi]| format!(" ({lo:.2}–{hi:.2})"));
    let reading = match ci {
        Some([_, hi]) if hi < 1.0 => format!("the {ds} is faster"),
        Some([lo, _]) if lo > 1.0 => format!("the {gs} is faster"),
        Some(_) => "no clear difference at this sample size".to_owned(),
        None => "too few runs for an interval".to_owned(),
    };
    Some(match e.paired {
        Some(p) if p.layouts > 1 => format!(
            "On {} layouts of {}'s floor ({} pairs) the {ds} ({dn}) rescued everyone \
             first in {} ({}–{}, 95 % CI); its time to full rescue was {r:.2}× the \
             {gs}'s ({gn}){ci_text}: {reading}.",
            p.layouts,
            e.scenario,
            p.pairs,
            p.drone_first,
            pct(p.drone_win_rate_ci95[0]),
            pct(p.drone_win_rate_ci95[1]),
        ),
        Some(p) => format!(
            "On {} over {} paired seeds the {ds} ({dn}) rescued everyone first in {} \
             ({}–{}, 95 % CI); its time to full rescue was {r:.2}× the {gs}'s \
             ({gn}){ci_text}: {reading}. One layout only: this says nothing about other \
             layouts.",
            e.scenario,
            p.pairs,
            p.drone_first,
            pct(p.drone_win_rate_ci95[0]),
            pct(p.drone_win_rate_ci95[1]),
        ),
        None => format!(
            "On {} the {ds} ({dn}) rescued everyone in {}/{} runs and the {gs} \
             ({gn}) in {}/{}; the {ds}'s restricted mean time to full rescue was \
             {r:.2}× the {gs}'s{ci_text}: {reading}.",
            e.scenario, d.successes, d.n, g.successes, g.n
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::super::paired::{Pair, paired};
    use super::super::tests::run;
    use super::super::{compare_teams, full_rescue};
    use super::*;
    use sim_core::Team;

    fn evidence_of(results: &[MissionResult]) -> (Vec<Warning>, Option<String>) {
        let c = compare_teams(results);
        let pairs: Vec<Pair> = results
            .iter()
            .filter(|r| r.team == Team::UAV_UGV)
            .filter_map(|d| {
                let g = results
                    .iter()
                    .find(|g| g.team == Team::SLAM_UGV && g.seed == d.seed)?;
                Some(Pair {
                    layout: d.scenario_hash.clone(),
                    seed: d.seed,
                    drone: full_rescue(d),
                    ground: full_rescue(g),
                })
            })
            .collect();
        let p = paired(&pairs);
        let e = Evidence {
            scenario: "scenario-1",
            results,
            drone: &c.uav_ugv,
            ground: &c.slam_ugv,
            rmst: c.uav_slam_rmst.as_ref(),
            paired: p.as_ref(),
            sides: DRONE_GROUND,
        };
        (warnings(&e), verdict(&e))
    }

    fn seeded(mut r: MissionResult, seed: u64, hash: &str) -> MissionResult {
        r.seed = seed;
        r.scenario_hash = hash.into();
        r
    }

    fn codes(w: &[Warning]) -> Vec<&str> {
        w.iter().map(|w| w.code.as_str()).collect()
    }

    #[test]
    fn a_ground_team_that_never_finished_gives_a_bound_and_the_warnings() {
        // Ten identical drone runs (62.5 s) and ten ground timeouts at 600 s, one layout.
        let results: Vec<MissionResult> = (0..10)
            .flat_map(|s| {
                [
                    seeded(
                        run(Team::UAV_UGV, Outcome::Success, Some(62.5), Some(40.0)),
                        s,
                        "h",
                    ),
                    seeded(run(Team::SLAM_UGV, Outcome::Timeout, None, None), s, "h"),
                ]
            })
            .collect();
        let (w, v) = evidence_of(&results);
        assert_eq!(codes(&w), ["no_variation", "censored_at_limit"], "{w:?}");
        assert!(
            w[0].message
                .starts_with("All 10 runs of uav_ugv took 62.5 s to rescue everyone")
        );
        assert!(
            w[1].message
                .starts_with("slam_ugv never rescued everyone within 600 s (0 of 10 runs)")
        );
        let v = v.unwrap();
        // 600 / 62.5 = 9.6.
        assert_eq!(
            v,
            "The ground team (slam_ugv) never rescued everyone within 600 s (0/10): the drone \
             team's advantage is at least 9.6×, bounded by the time limit; the drone team \
             (uav_ugv) rescued everyone in 10/10."
        );
    }

    #[test]
    fn layouts_lead_the_verdict_with_who_was_first() {
        let results: Vec<MissionResult> = (0..12u64)
            .flat_map(|s| {
                let hash = format!("L{}", s % 4);
                let d = 60.0 + s as f64;
                let g = if s == 3 { 50.0 } else { 150.0 + 3.0 * s as f64 };
                [
                    seeded(
                        run(Team::UAV_UGV, Outcome::Success, Some(d), Some(40.0)),
                        s,
                        &hash,
                    ),
                    seeded(
                        run(Team::SLAM_UGV, Outcome::Success, Some(g), Some(90.0)),
                        s,
                        &hash,
                    ),
                ]
            })
            .collect();
        let (w, v) = evidence_of(&results);
        assert!(w.is_empty(), "{w:?}");
        let v = v.unwrap();
        assert!(
            v.starts_with(
                "On 4 layouts of scenario-1's floor (12 pairs) the drone team (uav_ugv) \
                 rescued everyone first in 11 ("
            ),
            "{v}"
        );
        assert!(v.ends_with("the drone team is faster."), "{v}");
    }

    #[test]
    fn neither_finishing_and_few_pairs_are_said() {
        let results: Vec<MissionResult> = (0..3)
            .flat_map(|s| {
                [
                    seeded(run(Team::UAV_UGV, Outcome::Incomplete, None, None), s, "h"),
                    seeded(run(Team::SLAM_UGV, Outcome::Timeout, None, None), s, "h"),
                ]
            })
            .collect();
        let (w, v) = evidence_of(&results);
        assert!(codes(&w).contains(&"few_pairs") && codes(&w).contains(&"censored_at_limit"));
        assert!(
            v.unwrap()
                .starts_with("Neither team rescued everyone within 600 s")
        );
        let mut mixed = results.clone();
        mixed[0].version = "0.0.9".into();
        assert!(codes(&evidence_of(&mixed).0).contains(&"mixed_versions"));
    }
}

//! Tests of the crossover: hand-made point sets (one crossing, none, two, an interval
//! spanning 1) and the comparison with numpy (`scripts/crossover_fixtures.py`).

use super::*;
use crate::domain::stats::survival::Observation;

const WORDS: Words<'static> = Words {
    sides: ["the drone team", "the ground team"],
    axis: "arena side",
    unit: "m",
};

/// `layouts` layouts of `seeds` seeds at `x`, the drone team done in `d(l, s)` and the
/// ground team in `g(l, s)` (`None`: not done by the limit, 1,000 s).
fn point(
    x: f64,
    layouts: usize,
    seeds: u64,
    d: impl Fn(usize, u64) -> Option<f64>,
    g: impl Fn(usize, u64) -> Option<f64>,
) -> (f64, Vec<Pair>) {
    let o = |t: Option<f64>| t.map_or(Observation::censored(1000.0), Observation::event);
    let pairs = (0..layouts)
        .flat_map(|l| {
            let (d, g) = (&d, &g);
            (0..seeds).map(move |s| Pair {
                layout: format!("x{x}-L{l}"),
                seed: s,
                drone: o(d(l, s)),
                ground: o(g(l, s)),
            })
        })
        .collect();
    (x, pairs)
}

/// A curve of ratios `r` at `x`, with a little spread between layouts (±`spread` of the
/// ground team's time, alternating) so each point has an interval.
fn curve(x: &[f64], r: &[f64], spread: f64) -> Vec<(f64, Vec<Pair>)> {
    x.iter()
        .zip(r)
        .map(|(&x, &r)| {
            point(
                x,
                12,
                2,
                move |l, _| Some(100.0 * r * (1.0 + spread * if l % 2 == 0 { 1.0 } else { -1.0 })),
                |_, _| Some(100.0),
            )
        })
        .collect()
}

#[test]
fn one_crossing_is_interpolated_on_the_log_ratio_with_its_direction() {
    let pts = curve(&[4.0, 8.0, 16.0, 32.0], &[1.5, 1.2, 0.8, 0.6], 0.02);
    let c = crossover(&pts, 1000.0, WORDS);
    let expected = 8.0 + 8.0 * 1.2f64.ln() / (1.2f64.ln() - 0.8f64.ln());
    let got = c.rmst_ratio.value.unwrap();
    assert!((got - expected).abs() < 1e-9, "{got} vs {expected}");
    assert_eq!(c.rmst_ratio.direction, Some(Direction::Above));
    assert_eq!(c.rmst_ratio.crossings.len(), 1);
    let [lo, hi] = c.rmst_ratio.ci95.unwrap();
    assert!(lo < got && got < hi && lo > 8.0 && hi < 16.0, "{lo} {hi}");
    assert_eq!(c.rmst_ratio.no_crossing_share, Some(0.0));
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    assert!(
        c.sentence
            .starts_with("The drone team is faster than the ground team above arena side 11.6 m (95 % interval 11."),
        "{}",
        c.sentence
    );
    assert!(c.sentence.contains("slower below it"), "{}", c.sentence);
    // The same points in another order give the same answer.
    let mut rev = pts.clone();
    rev.reverse();
    assert_eq!(crossover(&rev, 1000.0, WORDS), c);
}

#[test]
fn a_ratio_rising_through_one_is_faster_below() {
    let pts = curve(&[1.0, 2.0, 3.0], &[0.5, 0.9, 2.0], 0.01);
    let c = crossover(&pts, 1000.0, WORDS);
    assert_eq!(c.rmst_ratio.direction, Some(Direction::Below));
    let v = c.rmst_ratio.value.unwrap();
    assert!(v > 2.0 && v < 3.0);
    assert!(c.sentence.contains("faster than the ground team below"));
}

#[test]
fn no_crossing_in_the_range_is_said() {
    let pts = curve(&[4.0, 8.0, 16.0], &[1.4, 1.2, 1.1], 0.02);
    let c = crossover(&pts, 1000.0, WORDS);
    assert_eq!(c.rmst_ratio.value, None);
    assert_eq!(c.rmst_ratio.ci95, None);
    assert!(c.rmst_ratio.crossings.is_empty());
    assert_eq!(c.rmst_ratio.no_crossing_share, Some(1.0));
    let codes: Vec<&str> = c.warnings.iter().map(|w| w.code.as_str()).collect();
    assert_eq!(codes, ["no_crossover"]);
    assert!(
        c.sentence
            .contains("slower than the ground team at every arena side from 4 m to 16 m"),
        "{}",
        c.sentence
    );
    assert!(c.sentence.contains("1.10 to 1.40"), "{}", c.sentence);
}

#[test]
fn two_crossings_are_both_reported_and_none_is_chosen() {
    let pts = curve(&[4.0, 8.0, 16.0, 32.0], &[1.2, 0.8, 0.9, 1.3], 0.01);
    let c = crossover(&pts, 1000.0, WORDS);
    assert_eq!(c.rmst_ratio.value, None);
    assert_eq!(c.rmst_ratio.crossings.len(), 2);
    assert!(c.rmst_ratio.crossings[0] < 8.0 && c.rmst_ratio.crossings[1] > 16.0);
    assert!(c.warnings.iter().any(|w| w.code == "several_crossovers"));
    assert!(c.sentence.contains("crosses 1 2 times"), "{}", c.sentence);
}

#[test]
fn intervals_spanning_one_on_both_sides_leave_the_crossover_uncertain() {
    // A ratio of 1.05 then 0.95 with a ±40 % spread between layouts.
    let pts = curve(&[4.0, 8.0], &[1.05, 0.95], 0.4);
    let c = crossover(&pts, 1000.0, WORDS);
    assert!(c.rmst_ratio.value.is_some());
    for p in &c.points {
        let [lo, hi] = p.ratio_ci95.unwrap();
        assert!(lo < 1.0 && 1.0 < hi);
    }
    assert!(
        c.warnings.iter().any(|w| w.code == "crossover_uncertain"),
        "{:?}",
        c.warnings
    );
    // Resamples land on both sides: some do not cross at all.
    assert!(c.rmst_ratio.no_crossing_share.unwrap() > 0.05);
    assert!(c.sentence.contains("of layout resamples it does not cross"));
}

#[test]
fn a_point_without_pairs_is_skipped_and_named() {
    let mut pts = curve(&[4.0, 16.0], &[1.3, 0.7], 0.02);
    pts.push((8.0, Vec::new()));
    let c = crossover(&pts, 1000.0, WORDS);
    assert_eq!(
        c.points.iter().map(|p| p.x).collect::<Vec<_>>(),
        [4.0, 8.0, 16.0]
    );
    assert_eq!(c.points[1].ratio, None);
    let v = c.rmst_ratio.value.unwrap();
    assert!(v > 4.0 && v < 16.0);
    assert!(
        c.warnings
            .iter()
            .any(|w| w.code == "points_without_ratio" && w.message.contains("arena side 8 m"))
    );
}

#[test]
fn a_ground_team_never_done_makes_the_ratio_a_bound() {
    let pts = vec![
        point(4.0, 4, 1, |_, _| Some(100.0), |_, _| Some(80.0)),
        point(8.0, 4, 1, |_, _| Some(300.0), |_, _| None),
    ];
    let c = crossover(&pts, 1000.0, WORDS);
    assert!(c.points[1].second_never_done);
    assert!(c.warnings.iter().any(|w| w.code == "ratio_is_a_bound"));
    assert_eq!(c.rmst_ratio.direction, Some(Direction::Above));
}

/// The deadline view: at a 200 s deadline the drone team reaches everyone in 1/4, 1/2
/// and all of the pairs at 4, 8 and 16 m, the ground team in 3/4, 1/4 and none: the
/// probabilities cross between 4 and 8 m, linearly in P₁ − P₂.
#[test]
fn the_deadline_probabilities_cross_where_their_difference_does() {
    let done = |share: usize| move |l: usize, _| Some(if l % 4 < share { 150.0 } else { 250.0 });
    let pts = vec![
        point(4.0, 8, 1, done(1), done(3)),
        point(8.0, 8, 1, done(2), done(1)),
        point(16.0, 8, 1, done(4), done(0)),
    ];
    let c = crossover(&pts, 200.0, WORDS);
    let p: Vec<(f64, f64)> = c
        .points
        .iter()
        .map(|p| {
            (
                p.first_within.unwrap().probability,
                p.second_within.unwrap().probability,
            )
        })
        .collect();
    assert_eq!(p, [(0.25, 0.75), (0.5, 0.25), (1.0, 0.0)]);
    // g = −0.5 at 4 m, +0.25 at 8 m: 4 + 4 · 0.5 / 0.75.
    let v = c.deadline.value.unwrap();
    assert!((v - (4.0 + 4.0 * 0.5 / 0.75)).abs() < 1e-12, "{v}");
    assert_eq!(c.deadline.direction, Some(Direction::Above));
    assert!(
        c.sentence.contains(
            "Within 200 s, the drone team is likelier to reach everyone above arena side"
        ),
        "{}",
        c.sentence
    );
}

#[test]
fn the_bootstrap_is_deterministic() {
    let pts = curve(&[4.0, 8.0, 16.0], &[1.3, 1.0, 0.7], 0.2);
    assert_eq!(crossover(&pts, 500.0, WORDS), crossover(&pts, 500.0, WORDS));
}

/// Against numpy (`scripts/crossover_fixtures.py`, its output committed beside
/// `crossover.rs`): per point the paired ratio and the deadline probabilities, every
/// crossing of the estimate exactly; the bootstrap interval and the share without a
/// crossing from numpy's own generator (40,000 resamples), so within Monte Carlo error:
/// each end within 10 % of numpy's interval width, the share within 0.02.
#[test]
fn agree_with_numpy() {
    let doc: serde_json::Value =
        serde_json::from_str(include_str!("../crossover_fixtures.json")).unwrap();
    let cases = doc["cases"].as_array().unwrap();
    assert!(cases.len() >= 3);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let deadline = case["deadline_s"].as_f64().unwrap();
        let pts: Vec<(f64, Vec<Pair>)> = case["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                (
                    p["x"].as_f64().unwrap(),
                    crate::domain::stats::paired::pairs_of_fixture(&p["pairs"]),
                )
            })
            .collect();
        let got = crossover(&pts, deadline, WORDS);
        let want = &case["expected"];
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                "{name} {what}: {a} vs {b}"
            )
        };
        for (p, w) in got.points.iter().zip(want["points"].as_array().unwrap()) {
            close(p.ratio.unwrap(), w["ratio"].as_f64().unwrap(), "ratio");
            close(
                p.first_within.unwrap().probability,
                w["p_first"].as_f64().unwrap(),
                "p_first",
            );
            close(
                p.second_within.unwrap().probability,
                w["p_second"].as_f64().unwrap(),
                "p_second",
            );
        }
        for (kind, c) in [("rmst_ratio", &got.rmst_ratio), ("deadline", &got.deadline)] {
            let w = &want[kind];
            let crossings: Vec<f64> = w["crossings"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            assert_eq!(c.crossings.len(), crossings.len(), "{name} {kind}");
            for (a, b) in c.crossings.iter().zip(&crossings) {
                close(*a, *b, kind);
            }
            match w["ci95"].as_array() {
                Some(ci) => {
                    let (lo, hi) = (ci[0].as_f64().unwrap(), ci[1].as_f64().unwrap());
                    let [glo, ghi] = c
                        .ci95
                        .unwrap_or_else(|| panic!("{name} {kind}: no interval"));
                    let tol = 0.1 * (hi - lo);
                    assert!(
                        (glo - lo).abs() <= tol && (ghi - hi).abs() <= tol,
                        "{name} {kind}: [{glo}, {ghi}] vs numpy [{lo}, {hi}]"
                    );
                }
                None => assert_eq!(c.ci95, None, "{name} {kind}"),
            }
            let share = w["no_crossing_share"].as_f64().unwrap();
            let g = c.no_crossing_share.unwrap();
            assert!(
                (g - share).abs() <= 0.02,
                "{name} {kind}: share {g} vs {share}"
            );
        }
    }
}

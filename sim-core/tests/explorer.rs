//! The `explorer` team on whole missions: it reaches every victim on both
//! built-in scenarios and on generated layouts, the same seed gives the same result bit
//! for bit, its names and compositions parse, bad options are refused naming the field,
//! and its belief (grid, seen layer, frontiers, estimates) is exposed.

use sim_core::scenario::{GeneratorParams, builtin, generate};
use sim_core::{MissionError, MissionOptions, Outcome, Team, UgvController};

fn explorer(seed: u64) -> MissionOptions {
    MissionOptions {
        team: Team::EXPLORER_UGV,
        noise: true,
        seed,
        ..MissionOptions::default()
    }
}

#[test]
fn reaches_everyone_on_both_scenarios() {
    for name in ["scenario-1", "scenario-2"] {
        let s = builtin(name).unwrap();
        for seed in 0..2 {
            let r = sim_core::run(&s, &explorer(seed)).unwrap();
            assert_eq!(r.outcome, Outcome::Success, "{name} seed {seed}: {r:?}");
            assert!(
                r.victims
                    .iter()
                    .all(|v| v.detected_by.as_deref() == Some("ugv"))
            );
            assert!(r.controller_done_s.is_some() && r.search_time_s.is_some());
        }
    }
}

#[test]
fn reaches_everyone_on_generated_layouts() {
    for seed in [2, 3, 5] {
        let s = generate(&GeneratorParams {
            seed,
            rocks: 5 + (seed % 11) as usize,
            victims: 3,
            ..Default::default()
        });
        let r = sim_core::run(&s, &explorer(seed)).unwrap();
        assert_eq!(r.outcome, Outcome::Success, "generator seed {seed}");
    }
}

#[test]
fn after_search_also_reaches_everyone_and_only_after_the_search() {
    let s = builtin("scenario-1").unwrap();
    let mut o = explorer(0);
    o.explorer.visit = sim_core::ExplorerVisit::AfterSearch;
    let r = sim_core::run(&s, &o).unwrap();
    assert_eq!(r.outcome, Outcome::Success);
    // Driving past a detected victim reaches it at any time (docs/model.md §6.2); what the rule
    // changes is when the controller sets out to rescue.
    let search = r.search_time_s.unwrap();
    let mut m = sim_core::Mission::new(&s, &o).unwrap();
    while m.step() {}
    let rescues: Vec<f64> = m
        .events()
        .iter()
        .filter_map(|e| match e {
            sim_core::Event::PhaseChanged { t, phase, .. } if phase == "rescue" => Some(*t),
            _ => None,
        })
        .collect();
    assert!(
        !rescues.is_empty() && rescues.iter().all(|&t| t >= search),
        "{rescues:?}"
    );
}

#[test]
fn same_seed_same_result_bit_for_bit() {
    let s = builtin("scenario-2").unwrap();
    let o = MissionOptions {
        time_limit_s: 40.0,
        ..explorer(7)
    };
    let a = sim_core::run(&s, &o).unwrap();
    let b = sim_core::run(&s, &o).unwrap();
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
}

#[test]
fn names_and_compositions() {
    assert_eq!("explorer_ugv".parse::<Team>(), Ok(Team::EXPLORER_UGV));
    let t: Team = "explorer_3ugv".parse().unwrap();
    assert_eq!(
        (t.uavs, t.ugvs, t.ugv_controller),
        (0, 3, UgvController::Explorer)
    );
    assert_eq!(t.to_string(), "explorer_3ugv");
    let j: Team =
        serde_json::from_str(r#"{"uavs": 0, "ugvs": 2, "ugv_controller": "explorer"}"#).unwrap();
    assert_eq!(j.to_string(), "explorer_2ugv");
    assert_eq!(
        serde_json::to_string(&Team::EXPLORER_UGV).unwrap(),
        r#""explorer_ugv""#
    );
    // With UAVs it is the drone team whose ground robots explore (tests/drone_explorer.rs).
    let with_uav: Team =
        serde_json::from_str(r#"{"uavs": 1, "ugvs": 1, "ugv_controller": "explorer"}"#).unwrap();
    assert_eq!(with_uav.to_string(), "uav_explorer_ugv");
    assert!("explorer_5ugv".parse::<Team>().is_err());
}

#[test]
fn bad_options_are_refused_naming_the_field() {
    let s = builtin("scenario-1").unwrap();
    let mut o = explorer(0);
    o.explorer.seen_range_m = -1.0;
    match sim_core::Mission::new(&s, &o) {
        Err(MissionError::Option(field, _)) => assert_eq!(field, "explorer.seen_range_m"),
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("accepted"),
    }
    let e = serde_json::from_str::<MissionOptions>(r#"{"explorer": {"visit": "soon"}}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("soon") && e.contains("after_search"), "{e}");
}

#[test]
fn belief_is_exposed_and_frames_carry_the_grid() {
    let s = builtin("scenario-1").unwrap();
    let o = MissionOptions {
        time_limit_s: 20.0,
        ..explorer(1)
    };
    let mut m = sim_core::Mission::new(&s, &o).unwrap();
    while m.step() {}
    let snap = m.explorer_snapshot(0).expect("an explorer's belief");
    let n = snap.grid.n;
    assert_eq!((snap.seen.len(), snap.grid.cells.len()), (n * n, n * n));
    assert!(
        snap.seen.iter().filter(|&&v| v).count() > n * n / 10,
        "saw a tenth of the floor"
    );
    assert!(!snap.frontiers.is_empty(), "20 s in, the search goes on");
    assert!(m.frames()[0].grid.is_some(), "frame 0 carries the grid");
    assert!(m.explorer_snapshot(1).is_none());
}

#[test]
fn a_team_of_two_explorers_reaches_everyone() {
    let s = builtin("scenario-1").unwrap();
    let o = MissionOptions {
        team: Team::explorer(2),
        ..explorer(0)
    };
    let r = sim_core::run(&s, &o).unwrap();
    assert_eq!(r.outcome, Outcome::Success, "{:?}", r.victims);
}

/// Issue #37: with the service's noise (sensor and field), the estimate the explorer
/// believes when it detects a victim on scenario-1 is centimetres off, not metres (before
/// the range intervals and the belief gate, 1.0–2.3 m for two of the three victims: a
/// far blob joined a near victim's estimate, and a bearing-only estimate sat 0.6 m ahead
/// of the lens).
#[test]
fn victim_estimates_at_detection_are_within_a_reach_on_scenario_1() {
    let s = builtin("scenario-1").unwrap();
    let mut errors = Vec::new();
    for seed in 1..=3 {
        let o = MissionOptions {
            field_noise: sim_core::FieldNoise::ALL,
            ..explorer(seed)
        };
        let r = sim_core::run(&s, &o).unwrap();
        assert_eq!(r.outcome, Outcome::Success, "seed {seed}");
        errors.extend(
            r.victims
                .iter()
                .map(|v| v.report_error_m.expect("detected")),
        );
    }
    errors.sort_by(f64::total_cmp);
    let median = errors[errors.len() / 2];
    assert!(median <= 0.3, "median report error {median} m: {errors:?}");
}

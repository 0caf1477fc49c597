//! Whole missions: the study's scenario-1 is solved by `uav_ugv` with the `frame`
//! detector (all three victims detected by the UAV and reached by the UGV), identical
//! inputs give identical results, frames and events, and the drone-guided UGV gets round
//! a rock to a target behind it.
use sim_core::STEP_S as DT;
use sim_core::ugv::{DroneGuidedController, UgvSensors};
use sim_core::world::World;
use sim_core::{Detector, FieldNoise, Mission, MissionOptions, Outcome, Team, UgvStart, scenario};

#[test]
fn scenario1_uav_ugv_frame_finds_and_reaches_all_three() {
    let s = sim_core::scenario::builtin("scenario-1").unwrap();
    let r = sim_core::run(&s, &MissionOptions::default()).unwrap();
    assert_eq!(r.outcome, Outcome::Success, "{r:#?}");
    assert_eq!(r.victims.len(), 3);
    for v in &r.victims {
        assert_eq!(v.detected_by.as_deref(), Some("uav"), "{v:?}");
        assert!(v.report_error_m.unwrap() < 0.25, "{v:?}");
        assert!(v.reached_at_s.unwrap() <= r.mission_time_s.unwrap());
    }
    assert_eq!(r.radio.sent, 3);
    assert_eq!(r.radio.received, 3);
    let m = r.mission_time_s.unwrap();
    assert!(m > 20.0 && m < 300.0, "mission time {m}");
    assert!(r.ugv_path_m > 3.0);
    assert!(r.uav_path_m > 10.0);
}

#[test]
fn identical_inputs_give_identical_results_frames_and_events() {
    let s = sim_core::scenario::builtin("scenario-2").unwrap();
    let o = MissionOptions {
        team: Team::UAV_UGV,
        detector: Detector::Frame,
        ugv_start: UgvStart::OnReport,
        seed: 7,
        noise: true,
        time_limit_s: 60.0,
        ..Default::default()
    };
    let go = || {
        let mut m = Mission::new(&s, &o).unwrap();
        while m.step() {}
        (m.result(), m.frames().to_vec(), m.events().to_vec())
    };
    let a = go();
    let b = go();
    assert_eq!(a.0, b.0);
    assert_eq!(a.1, b.1);
    assert_eq!(a.2, b.2);
    assert!(a.1.len() >= 590);
    // A different seed changes the noisy run.
    let mut m = Mission::new(
        &s,
        &MissionOptions {
            seed: 8,
            ..o.clone()
        },
    )
    .unwrap();
    while m.step() {}
    assert_ne!(m.frames().to_vec(), a.1);
    // The SLAM team too (noise and its detour choices draw from the seed).
    let slam = MissionOptions {
        team: Team::SLAM_UGV,
        ..o.clone()
    };
    let go = || {
        let mut m = Mission::new(&s, &slam).unwrap();
        while m.step() {}
        (m.result(), m.frames().to_vec(), m.events().to_vec())
    };
    assert_eq!(go(), go());
}

#[test]
fn drone_guided_ugv_reaches_a_target_behind_a_rock() {
    // scenario-1: the UGV starts at (1.11, 3.32) facing +x; a rock sits at (1.77, 3.29).
    let s = sim_core::scenario::builtin("scenario-1").unwrap();
    let mut w = World::new(&s, false);
    let mut c = DroneGuidedController::new(UgvStart::OnReport);
    let target = [2.2, 3.3];
    c.receive(target[0], target[1]);
    let mut best = f64::INFINITY;
    for _ in 0..(90.0 / DT) as usize {
        let pose = w.ugv_pose();
        let rays = w.ir_rays(&pose);
        let mut sensors = UgvSensors::clear(pose.position, pose.heading);
        sensors.ir_distance = rays.map(|r| sim_core::ir::effective_distance(&r));
        sensors.ir_raw = sensors.ir_distance.map(sim_core::ir::raw_from_distance);
        let cmd = c.step(&sensors);
        w.drive_ugv(cmd.left, cmd.right);
        w.step();
        let p = w.ugv_pose().position;
        best = best.min((p[0] - target[0]).hypot(p[1] - target[1]));
        if best < 0.1 {
            break;
        }
    }
    assert!(best < 0.1, "closest approach {best} m");
}

#[test]
fn after_search_ugv_waits_for_the_coverage_path_on_report_does_not() {
    let s = sim_core::scenario::builtin("scenario-1").unwrap();
    let start = s.ugv_start.position;
    let moved_before = |o: &MissionOptions| {
        let mut m = Mission::new(&s, o).unwrap();
        while m.step() {}
        let r = m.result();
        let search = r.search_time_s.unwrap_or(f64::INFINITY);
        let moved = m.frames().iter().any(|f| {
            f.t < search
                && (f.ugv.position[0] - start[0]).hypot(f.ugv.position[1] - start[1]) > 0.01
        });
        (r, moved)
    };
    let after = MissionOptions {
        ugv_start: UgvStart::AfterSearch,
        ..Default::default()
    };
    let (r, moved) = moved_before(&after);
    assert_eq!(r.outcome, Outcome::Success);
    assert!(!moved, "the after_search UGV moved before the search ended");
    assert!(r.rescue_time_s.unwrap() > 0.0);
    let (r, moved) = moved_before(&MissionOptions::default());
    assert_eq!(r.outcome, Outcome::Success);
    assert!(moved, "the on_report UGV waited");
}

/// Every option of the strong baseline, alone and together, for both teams, with noise on:
/// two runs of the same inputs give the same result, frames and events, bit for bit.
#[test]
fn every_new_option_is_deterministic_with_noise() {
    use sim_core::{Spotting, UgvPlanner, VisitOrder};
    let s = sim_core::scenario::builtin("scenario-1").unwrap();
    let protocols = [
        (
            UgvPlanner::GridAstar,
            Spotting::Reference,
            VisitOrder::Fifo,
            Some(1.0),
            Some(8.0),
        ),
        (
            UgvPlanner::Reference,
            Spotting::Ranged,
            VisitOrder::Fifo,
            Some(1.0),
            Some(8.0),
        ),
        (
            UgvPlanner::Reference,
            Spotting::Reference,
            VisitOrder::Nearest,
            None,
            None,
        ),
        (
            UgvPlanner::GridAstar,
            Spotting::Ranged,
            VisitOrder::Nearest,
            Some(0.5),
            Some(4.0),
        ),
    ];
    for team in [Team::UAV_UGV, Team::SLAM_UGV] {
        for (ugv_planner, spotting, visit_order, approach_limit_m, avoid_timeout_s) in protocols {
            let o = MissionOptions {
                team,
                seed: 3,
                noise: true,
                time_limit_s: 120.0,
                ugv_planner,
                spotting,
                visit_order,
                approach_limit_m,
                avoid_timeout_s,
                ..Default::default()
            };
            let go = || {
                let mut m = Mission::new(&s, &o).unwrap();
                while m.step() {}
                (m.result(), m.frames().to_vec(), m.events().to_vec())
            };
            let (a, b) = (go(), go());
            assert_eq!(a.0, b.0, "{o:?}");
            assert_eq!(a.1, b.1, "{o:?}");
            assert_eq!(a.2, b.2, "{o:?}");
        }
    }
}

/// Frames taken while the mission runs (as the server's worker does, to encode them as
/// they come) are, joined, exactly the frames of the same mission never taken from,
/// grid snapshots on the same frames included.
#[test]
fn frames_taken_as_they_come_are_the_frames_kept_whole() {
    let scenario = sim_core::scenario::builtin("scenario-1").unwrap();
    let options = sim_core::MissionOptions {
        team: sim_core::Team::SLAM_UGV,
        time_limit_s: 30.0,
        frame_rate_hz: 20.0,
        ..Default::default()
    };
    let mut whole = sim_core::Mission::new(&scenario, &options).unwrap();
    while whole.step() {}
    let mut taken = Vec::new();
    let mut m = sim_core::Mission::new(&scenario, &options).unwrap();
    let mut steps = 0u64;
    while m.step() {
        steps += 1;
        if steps.is_multiple_of(97) {
            taken.extend(m.take_frames());
        }
    }
    taken.extend(m.take_frames());
    assert!(m.frames().is_empty());
    assert_eq!(taken, whole.frames());
    assert!(taken.iter().any(|f| f.grid.is_some()));
    assert_eq!(m.result().sim_time_s, whole.result().sim_time_s);
}

/// Field noise (track speed errors, gusts): the drone team's runs on one layout differ
/// across seeds as repeated runs in a real arena do, are bit-identical for one seed, and
/// with the sources off a noisy run is exactly the run without them (their generator is
/// their own).
#[test]
fn field_noise_varies_the_drone_team_and_changes_nothing_when_off() {
    let s = scenario::builtin("scenario-1").unwrap();
    let run_with = |seed: u64, field_noise: FieldNoise| {
        let r = sim_core::run(
            &s,
            &MissionOptions {
                team: Team::UAV_UGV,
                seed,
                noise: true,
                field_noise,
                time_limit_s: 150.0,
                ..Default::default()
            },
        )
        .unwrap();
        (r.outcome, r.mission_time_s, r.ugv_path_m, r.uav_path_m)
    };
    let plain: Vec<_> = (0..4)
        .map(|seed| run_with(seed, FieldNoise::NONE))
        .collect();
    let field: Vec<_> = (0..4).map(|seed| run_with(seed, FieldNoise::ALL)).collect();
    // Sensor noise alone barely moves the drone team; field noise moves it.
    let spread = |v: &[(Outcome, Option<f64>, f64, f64)]| {
        let t: Vec<f64> = v.iter().filter_map(|r| r.1).collect();
        t.iter().cloned().fold(f64::MIN, f64::max) - t.iter().cloned().fold(f64::MAX, f64::min)
    };
    assert!(
        field.iter().filter(|r| r.0 == Outcome::Success).count() >= 2,
        "{field:?}"
    );
    assert!(
        spread(&field) > 0.5,
        "field noise spread {} s",
        spread(&field)
    );
    assert!(
        spread(&field) > 5.0 * spread(&plain),
        "{field:?} vs {plain:?}"
    );
    assert_eq!(run_with(2, FieldNoise::ALL), field[2]);
    // Each source alone differs from none.
    for one in [
        FieldNoise {
            tracks: true,
            ..FieldNoise::NONE
        },
        FieldNoise {
            gusts: true,
            ..FieldNoise::NONE
        },
    ] {
        assert_ne!(run_with(1, one), plain[1], "{one:?}");
    }
    // Without noise the switches do nothing.
    let quiet = |field_noise| {
        sim_core::run(
            &s,
            &MissionOptions {
                seed: 1,
                field_noise,
                time_limit_s: 100.0,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let (a, b) = (quiet(FieldNoise::ALL), quiet(FieldNoise::NONE));
    assert_eq!(
        (
            a.mission_time_s,
            a.ugv_path_m,
            a.uav_path_m,
            a.victims,
            a.steps
        ),
        (
            b.mission_time_s,
            b.ugv_path_m,
            b.uav_path_m,
            b.victims,
            b.steps
        )
    );
}

/// Camera pixel noise alone changes what each team's cameras see somewhere over five
/// seeds (a different report, detection time or path), one seed gives one result, and
/// without `noise` the switch does nothing. The study's shirts render at G ≥ 92 and the
/// clamped noise moves a channel by at most 5 levels, so the front camera's test (G > 80)
/// cannot change: for the ground robots the shirts are dimmed until the test is marginal
/// on their side faces; the UAV's test
/// (G > 100) is marginal on the study's own shirts.
#[test]
fn camera_noise_changes_what_the_cameras_see() {
    let study = scenario::builtin("scenario-1").unwrap();
    let mut dim = study.clone();
    dim.victims
        .iter_mut()
        .for_each(|v| v.shirt_color = [0.0, 0.55, 0.0]);
    let camera = FieldNoise {
        camera: true,
        ..FieldNoise::NONE
    };
    let run = |team: Team, seed: u64, noise: bool, field_noise: FieldNoise| {
        let s = if team.has_uavs() { &study } else { &dim };
        let r = sim_core::run(
            s,
            &MissionOptions {
                team,
                seed,
                noise,
                field_noise,
                time_limit_s: 300.0,
                ..Default::default()
            },
        )
        .unwrap();
        serde_json::to_string(&(r.outcome, r.mission_time_s, r.ugv_path_m, &r.victims)).unwrap()
    };
    for team in [Team::UAV_UGV, Team::EXPLORER_UGV, Team::SLAM_UGV] {
        let differs = (0..5)
            .filter(|&seed| {
                run(team, seed, true, camera) != run(team, seed, true, FieldNoise::NONE)
            })
            .count();
        assert!(differs > 0, "{team:?}: camera noise changed none of 5 runs");
        assert_eq!(run(team, 1, true, camera), run(team, 1, true, camera));
        assert_eq!(
            run(team, 1, false, camera),
            run(team, 1, false, FieldNoise::NONE)
        );
    }
}

/// Each sensor-noise switch changes a noisy run when turned off; all switches off is the
/// noise-free run; without `noise` they do nothing. (That a switched-off source still draws
/// is `sensor_noise.rs`'s unit test.)
#[test]
fn each_sensor_noise_switch_acts_and_leaves_the_others_draws_alone() {
    use sim_core::SensorNoise;
    let s = scenario::builtin("scenario-1").unwrap();
    let run = |team: Team, noise: bool, sensor_noise: SensorNoise| {
        let r = sim_core::run(
            &s,
            &MissionOptions {
                team,
                seed: 2,
                noise,
                sensor_noise,
                time_limit_s: 300.0,
                ..Default::default()
            },
        )
        .unwrap();
        serde_json::to_string(&(r.outcome, r.ugv_path_m, r.uav_path_m, &r.victims)).unwrap()
    };
    let all = |team| run(team, true, SensorNoise::ALL);
    for (team, off) in [
        (
            Team::SLAM_UGV,
            SensorNoise {
                ir: false,
                ..SensorNoise::ALL
            },
        ),
        (
            Team::SLAM_UGV,
            SensorNoise {
                gps: false,
                ..SensorNoise::ALL
            },
        ),
        (
            Team::SLAM_UGV,
            SensorNoise {
                compass: false,
                ..SensorNoise::ALL
            },
        ),
        (
            Team::UAV_UGV,
            SensorNoise {
                gps: false,
                ..SensorNoise::ALL
            },
        ),
        (
            Team::UAV_UGV,
            SensorNoise {
                imu: false,
                ..SensorNoise::ALL
            },
        ),
    ] {
        assert_ne!(run(team, true, off), all(team), "{team:?} {off:?}");
    }
    // Everything off is the noise-free run (the draws are made and discarded).
    for team in [Team::SLAM_UGV, Team::UAV_UGV] {
        assert_eq!(
            run(team, true, SensorNoise::NONE),
            run(team, false, SensorNoise::ALL)
        );
    }
    // Without `noise` the switches do nothing.
    assert_eq!(
        run(Team::SLAM_UGV, false, SensorNoise::NONE),
        run(Team::SLAM_UGV, false, SensorNoise::ALL)
    );
}

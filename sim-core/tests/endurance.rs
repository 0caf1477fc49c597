//! The UAV's battery (docs/model.md §3.5): with a short battery on the study's floor the
//! UAV returns to its take-off pad, lands, swaps, takes off and resumes where it broke
//! off, still flying its whole path and finding every victim, later than on an unlimited
//! battery; it never flies below its reserve and is on its pad through every swap; each
//! drone of a team of several swaps its own battery; runs are deterministic; the time
//! home it plans with errs long against the airframe's real flight home; and the study's
//! run is unchanged by the default battery (it never comes near it).
use sim_core::STEP_S as DT;
use sim_core::uav::endurance::{self, Battery, BatteryCycle, Command, RETURN_MARGIN, Transition};
use sim_core::uav::{FlightController, FlightSensors};
use sim_core::world::World;
use sim_core::{Endurance, Event, Frame, Mission, MissionOptions, MissionResult, Outcome, Team};

fn sensors(w: &World) -> FlightSensors {
    let st = w.uav_state().unwrap();
    let (roll, pitch, yaw) = st.rotation.euler_angles();
    FlightSensors {
        position: st.position.into(),
        rpy: [roll, pitch, yaw],
        rates: [st.body_rates.x, st.body_rates.y],
    }
}

/// A battery of 90 s with a 10 s swap (and the default 20 % reserve).
const SHORT: Endurance = Endurance::Battery(Battery {
    flight_s: 90.0,
    swap_s: 10.0,
    reserve_fraction: 0.2,
});

fn run(
    team: Team,
    endurance: Endurance,
    field_noise: bool,
) -> (MissionResult, Vec<Frame>, Vec<Event>) {
    run_on(
        &sim_core::scenario::builtin("scenario-1").unwrap(),
        team,
        endurance,
        field_noise,
    )
}

fn run_on(
    s: &sim_core::Scenario,
    team: Team,
    endurance: Endurance,
    field_noise: bool,
) -> (MissionResult, Vec<Frame>, Vec<Event>) {
    let o = MissionOptions {
        team,
        endurance,
        noise: true,
        field_noise: if field_noise {
            sim_core::FieldNoise::ALL
        } else {
            sim_core::FieldNoise::NONE
        },
        seed: 3,
        // The ground robot sets off once the search is over, so the mission's time
        // follows the UAV's (with `on_report` the ground robot is the bottleneck here).
        ugv_start: sim_core::UgvStart::AfterSearch,
        frame_rate_hz: 25.0,
        time_limit_s: 1200.0,
        ..MissionOptions::default()
    };
    let mut m = Mission::new(s, &o).unwrap();
    while m.step() {}
    (m.result(), m.frames().to_vec(), m.events().to_vec())
}

fn uav_frames(f: &Frame) -> impl Iterator<Item = &sim_core::UavFrame> {
    f.uav.iter().chain(&f.other_uavs)
}

/// The battery events of robot `name` (`None`: a team of one UAV), in order, as kinds.
fn battery_kinds(events: &[Event], name: Option<&str>) -> Vec<&'static str> {
    events
        .iter()
        .filter_map(|e| match e {
            Event::BatteryLowReturn { robot, .. } if robot.as_deref() == name => Some("low"),
            Event::LandedForSwap { robot, .. } if robot.as_deref() == name => Some("landed"),
            Event::SwapDone { robot, .. } if robot.as_deref() == name => Some("swapped"),
            _ => None,
        })
        .collect()
}

#[test]
fn a_short_battery_returns_swaps_and_resumes_and_still_covers_everything() {
    let (unlimited, ..) = run(Team::UAV_UGV, Endurance::Unlimited, true);
    let (r, frames, events) = run(Team::UAV_UGV, SHORT, true);
    let s = sim_core::scenario::builtin("scenario-1").unwrap();
    let pad = s.uav_start.position;
    assert_eq!(unlimited.outcome, Outcome::Success);
    assert_eq!(r.outcome, Outcome::Success, "{r:?}");
    // The whole path flown and every victim found from the air, later than unlimited.
    let search = r.search_time_s.expect("the path is flown to its end");
    assert!(search > unlimited.search_time_s.unwrap() + 10.0, "{search}");
    assert!(r.mission_time_s.unwrap() > unlimited.mission_time_s.unwrap());
    assert!(
        r.victims
            .iter()
            .all(|v| v.detected_by.as_deref() == Some("uav"))
    );
    let uav = &r.fleet.as_ref().unwrap().robots[0];
    let b = uav.battery.expect("the UAV's battery figures");
    assert!(b.swaps >= 1, "{b:?}");
    assert_eq!(b.batteries, b.swaps + 1);
    assert!(
        (b.pad_s - f64::from(b.swaps) * (10.0 + DT)).abs() < 1e-6,
        "{b:?}"
    );
    assert!(b.min_soc >= 0.2, "flew below its reserve: {b:?}");
    assert!(unlimited.fleet.unwrap().robots[0].battery.is_none());
    // Each cycle in order: low, landed, swapped (perhaps a last low after the path).
    let kinds = battery_kinds(&events, None);
    let cycles = kinds.chunks(3).filter(|c| c.len() == 3).count();
    assert_eq!(cycles as u32, b.swaps);
    for c in kinds.chunks(3) {
        assert_eq!(c, &["low", "landed", "swapped"][..c.len()], "{kinds:?}");
    }
    // The frames: the battery never below the reserve nor above full, and on the pad with
    // the motors off through each swap.
    for f in &frames {
        let u = f.uav.as_ref().unwrap();
        let soc = u.battery.expect("frames carry the battery");
        assert!((0.2..=1.0).contains(&soc), "t {}: {soc}", f.t);
    }
    let landings: Vec<f64> = events
        .iter()
        .filter_map(|e| match e {
            Event::LandedForSwap { t, battery, .. } => {
                assert!(*battery >= 0.2, "landed below the reserve: {battery}");
                Some(*t)
            }
            _ => None,
        })
        .collect();
    assert_eq!(landings.len() as u32, b.swaps);
    for t in landings {
        let during: Vec<&Frame> = frames
            .iter()
            .filter(|f| f.t > t + 0.5 && f.t < t + 9.9)
            .collect();
        assert!(during.len() > 200, "{}", during.len());
        for f in during {
            let u = f.uav.as_ref().unwrap();
            assert_eq!(u.state, "swapping", "t {}", f.t);
            let off = (u.position[0] - pad[0]).hypot(u.position[1] - pad[1]);
            assert!(
                off < endurance::LAND_XY + 0.05 && (u.position[2] - pad[2]).abs() < 0.02,
                "{:?}",
                u.position
            );
        }
    }
    for phase in ["returning", "landing", "swapping", "taking_off", "resuming"] {
        assert!(
            frames
                .iter()
                .any(|f| f.uav.as_ref().unwrap().state == phase),
            "no frame {phase}"
        );
    }
    // Deterministic.
    let (again, frames2, events2) = run(Team::UAV_UGV, SHORT, true);
    assert_eq!(again, r);
    assert_eq!(frames2, frames);
    assert_eq!(events2, events);
}

#[test]
fn each_drone_of_a_team_swaps_its_own_battery() {
    // An 8 m floor, each UAV's strip longer than one battery.
    let floor = square_floor(2, 6, 2, 8.0);
    let battery = Endurance::Battery(Battery {
        flight_s: 110.0,
        swap_s: 10.0,
        reserve_fraction: 0.1,
    });
    let (r, frames, events) = run_on(&floor, Team::new(2, 1), battery, false);
    assert_eq!(r.outcome, Outcome::Success, "{r:?}");
    assert!(r.victims.iter().all(|v| v.detected_at_s.is_some()));
    let robots = &r.fleet.as_ref().unwrap().robots;
    for (i, name) in ["uav", "uav1"].into_iter().enumerate() {
        let b = robots[i].battery.expect("each UAV's battery");
        assert_eq!(robots[i].robot, name);
        assert!(b.swaps >= 1 && b.min_soc >= 0.1, "{name}: {b:?}");
        let kinds = battery_kinds(&events, Some(name));
        assert_eq!(
            kinds.iter().filter(|k| **k == "swapped").count() as u32,
            b.swaps,
            "{name}"
        );
    }
    // Frames carry both batteries, and they are not one battery shown twice.
    assert!(
        frames
            .iter()
            .all(|f| uav_frames(f).all(|u| u.battery.is_some()))
    );
    assert!(frames.iter().any(|f| {
        let socs: Vec<f64> = uav_frames(f).map(|u| u.battery.unwrap()).collect();
        socs.len() == 2 && (socs[0] - socs[1]).abs() > 0.05
    }));
}

#[test]
fn the_default_battery_leaves_the_study_run_unchanged() {
    let s = sim_core::scenario::builtin("scenario-2").unwrap();
    let go = |endurance| {
        let o = MissionOptions {
            endurance,
            noise: true,
            seed: 1,
            ..MissionOptions::default()
        };
        let mut m = Mission::new(&s, &o).unwrap();
        while m.step() {}
        let mut r = m.result();
        r.options.endurance = Endurance::Unlimited;
        for robot in &mut r.fleet.as_mut().unwrap().robots {
            robot.battery = None;
        }
        let frames: Vec<Frame> = m
            .frames()
            .iter()
            .cloned()
            .map(|mut f| {
                f.uav.as_mut().unwrap().battery = None;
                f
            })
            .collect();
        (r, frames, m.events().to_vec())
    };
    assert_eq!(go(Endurance::default()), go(Endurance::Unlimited));
}

#[test]
fn a_battery_too_short_for_the_path_is_refused_naming_the_field() {
    let s = sim_core::scenario::builtin("scenario-1").unwrap();
    let o = MissionOptions {
        endurance: Endurance::Battery(Battery {
            flight_s: 60.0,
            ..Battery::MAVIC_2_PRO
        }),
        ..MissionOptions::default()
    };
    match Mission::new(&s, &o) {
        Err(sim_core::MissionError::Option(field, msg)) => {
            assert_eq!(field, "endurance.flight_s");
            assert!(
                msg.contains("too short") && msg.contains("scenario-1"),
                "{msg}"
            );
        }
        other => panic!("accepted: {:?}", other.err()),
    }
    // A ground team has no UAV to refuse.
    let ground = MissionOptions {
        team: Team::SLAM_UGV,
        ..o
    };
    assert!(Mission::new(&s, &ground).is_ok());
}

/// On a 32 m floor, from 25 m out, the flight home and the landing take less time than
/// the planning speeds alone give (before the margin): the estimate errs long.
#[test]
fn the_time_home_it_plans_with_errs_long() {
    let s = square_floor(1, 0, 1, 32.0);
    let mut w = World::new(&s, true);
    let pad = s.uav_start.position;
    let far = [pad[0] + 25.0, pad[1], 2.0];
    let mut fc = FlightController::new(vec![far], pad);
    for _ in 0..(60.0 / DT) as u64 {
        let (f, tq, done) = fc.step(&sensors(&w));
        if done {
            break;
        }
        w.apply_uav_wrench(f, tq);
        w.step();
    }
    // A battery that is low at once: home from here.
    let mut c = BatteryCycle::new(
        Battery {
            flight_s: 30.0,
            reserve_fraction: 0.0,
            swap_s: 1.0,
        },
        pad,
    );
    let from = sensors(&w).position;
    let planned = endurance::time_home_s(from, pad);
    let mut t = 0.0;
    loop {
        let se = sensors(&w);
        let (cmd, ev) = c.step(se.position, Some(far));
        if t == 0.0 {
            assert_eq!(ev, Some(Transition::LowReturn));
        }
        if ev == Some(Transition::LandedForSwap) {
            break;
        }
        let (f, tq) = match cmd {
            Command::Follow => panic!("it goes home"),
            Command::FlyTo(x) => fc.fly_to(x, &se, w.uav_state().unwrap().velocity.into()),
            Command::MotorsOff => fc.motors_off(),
        };
        w.apply_uav_wrench(f, tq);
        w.step();
        t += DT;
        assert!(t < planned, "not home within the plan's {planned} s");
    }
    assert!(
        t < planned / RETURN_MARGIN,
        "home in {t} s, planned {planned} s with the margin"
    );
}

/// A generated square floor of `side` m (the generator's other defaults).
fn square_floor(
    seed: u64,
    rocks: usize,
    victims: usize,
    side: f64,
) -> sim_core::scenario::Scenario {
    sim_core::scenario::generate(&sim_core::scenario::GeneratorParams {
        seed,
        rocks,
        victims,
        arena: sim_core::scenario::Arena {
            center: [side / 2.0, side / 2.0],
            size: [side, side],
            ..sim_core::scenario::GeneratorParams::default().arena
        },
    })
}

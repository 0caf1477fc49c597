//! The quadrotor flies the built-in coverage path of scenario-1 to the end without
//! diverging: it stays within 0.5 m of the arena (it may overshoot the walls, which are 0.6 m high, at 2 m) and below 4 m, never tilts past
//! 0.3 rad, ends its search when the whole mission's does, and flies the path it was given.
use sim_core::STEP_S as DT;
use sim_core::uav::{FlightController, FlightSensors};
use sim_core::world::World;

#[test]
fn uav_completes_the_builtin_coverage_path() {
    let s = sim_core::scenario::builtin("scenario-1").unwrap();
    let mut w = World::new(&s, true);
    let p0 = s.uav_start.position;
    let mut fc = FlightController::new(s.uav_path(), p0);
    let mut finished_at = None;
    let mut max_tilt: f64 = 0.0;
    let mut path = 0.0;
    let mut last = nalgebra::Vector3::from(p0);
    for step in 0..(200.0 / DT) as u64 {
        let st = w.uav_state().unwrap();
        let sensors = FlightSensors::exact(&st);
        let [roll, pitch, _] = sensors.rpy;
        let (f, t, done) = fc.step(&sensors);
        if done {
            finished_at = Some(step as f64 * DT);
            break;
        }
        w.apply_uav_wrench(f, t);
        w.step();
        let p = w.uav_state().unwrap().position;
        path += (p - last).norm();
        last = p;
        max_tilt = max_tilt.max(roll.abs()).max(pitch.abs());
        assert!(
            p.x > -0.5 && p.x < 4.5 && p.y > -0.5 && p.y < 4.5 && p.z > 0.3 && p.z < 4.0,
            "flew away at t = {} s: {p:?}",
            step as f64 * DT
        );
    }
    let t = finished_at.expect("coverage path not finished within 200 s");
    eprintln!("coverage finished at {t:.2} s, path {path:.2} m, max tilt {max_tilt:.3} rad");
    assert!(max_tilt < 0.3, "tilted {max_tilt} rad");
    // The whole mission flies the same path with the same controller: its search ends
    // when this flight does, to the step (the mission records the step after the last).
    let r = sim_core::run(
        &s,
        &sim_core::MissionOptions {
            team: sim_core::Team::UAV_UGV,
            ..Default::default()
        },
    )
    .unwrap();
    let search = r.search_time_s.expect("the mission's search ends");
    assert!(
        (search - t).abs() <= 1.5 * DT,
        "flight {t} s vs the mission's search {search} s"
    );
    // Flown path against the waypoint polyline: it flies the whole path (no shorter than
    // the corners cut by the arrival radius allow) without wandering off it (the climb,
    // the corrections at each waypoint and the hover add about a third).
    let wp = s.uav_path();
    let mut legs = (nalgebra::Vector3::from(p0) - nalgebra::Vector3::from(wp[0])).norm();
    for pair in wp.windows(2) {
        legs += (nalgebra::Vector3::from(pair[1]) - nalgebra::Vector3::from(pair[0])).norm();
    }
    assert!(
        path > 0.95 * legs && path < 1.5 * legs,
        "path {path} m vs waypoints {legs} m"
    );
}

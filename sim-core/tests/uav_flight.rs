//! The quadrotor flies the built-in coverage path of scenario-1 to the end without
//! diverging: it stays within 0.5 m of the arena (it may overshoot the walls, which are 0.6 m high, at 2 m) and below 4 m, never tilts past
//! 0.3 rad, and finishes at a plausible speed.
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
        let (roll, pitch, yaw) = st.rotation.euler_angles();
        let sensors = FlightSensors {
            position: st.position.into(),
            rpy: [roll, pitch, yaw],
            rates: [st.body_rates.x, st.body_rates.y],
        };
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
    assert!(t > 40.0 && t < 150.0, "implausible coverage time {t}");
    assert!(path > 25.0 && path < 45.0, "path {path}");
}

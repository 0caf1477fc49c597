//! How well a UAV holds its coverage lanes on a site-size floor (docs/model.md §3.3): the
//! study's law (`uav_flight: reference`) passes each waypoint and, on a long lane, swings
//! wide of the next lane and flies a straight line from there to the lane's far end — a
//! weakness measured here, not hidden — while the lane law (`uav_flight: lane`) stays on
//! every lane within a quarter of the lane spacing, so the camera's footprint (1 m wide at
//! 2 m) leaves no strip of floor unseen.
use sim_core::STEP_S as DT;
use sim_core::uav::{FlightController, FlightPhase, FlightSensors, UavFlight};
use sim_core::world::World;

/// A bare square floor of `side` metres (no rocks), the generator's start corner.
fn bare_floor(side: f64) -> sim_core::scenario::Scenario {
    sim_core::scenario::generate(&sim_core::scenario::GeneratorParams {
        seed: 3,
        rocks: 0,
        victims: 1,
        arena: sim_core::scenario::Arena {
            center: [side / 2.0, side / 2.0],
            size: [side, side],
            ..sim_core::scenario::GeneratorParams::default().arena
        },
    })
}

/// Fly the first `lanes` lanes of `s`'s coverage path with `flight` (noise-free): the
/// largest horizontal distance from the lane's line over the middle third of each lane,
/// m, and the time to fly them, s.
fn lane_error(s: &sim_core::scenario::Scenario, flight: UavFlight, lanes: usize) -> (f64, f64) {
    let mut w = World::new(s, true);
    let path = s.uav_path();
    let mut fc = FlightController::new(path.clone(), s.uav_start.position);
    let mut worst: f64 = 0.0;
    let limit = (3_000.0 / DT) as u64;
    for step in 0..limit {
        let st = w.uav_state().unwrap();
        let sensors = FlightSensors::exact(&st);
        let (f, t, _) = fc.follow(flight, &sensors, st.velocity.into());
        let FlightPhase::Flying(i) = fc.follower.phase() else {
            panic!("path flown before {lanes} lanes")
        };
        // A lane is a leg along y between two waypoints of one x (after the climb).
        if i >= 2 && (path[i][0] - path[i - 1][0]).abs() < 1e-9 {
            let lane = (i - 2) / 2;
            if lane >= lanes {
                return (worst, step as f64 * DT);
            }
            let (y0, y1) = (
                path[i - 1][1].min(path[i][1]),
                path[i - 1][1].max(path[i][1]),
            );
            let third = (y1 - y0) / 3.0;
            let p = st.position;
            if p.y > y0 + third && p.y < y1 - third {
                worst = worst.max((p.x - path[i][0]).abs());
            }
        }
        w.apply_uav_wrench(f, t);
        w.step();
    }
    panic!("{lanes} lanes not flown within {} s", limit as f64 * DT);
}

#[test]
fn the_lane_law_holds_its_lanes_where_the_study_s_law_swings_off_them() {
    // The 64 m site of issue #37: lanes of 63 m (on 23 m lanes the study's law is still
    // within about 0.25 m; the swing grows with the lane's length).
    let s = bare_floor(64.0);
    let lanes = 4;
    let (reference, t_ref) = lane_error(&s, UavFlight::Reference, lanes);
    let (lane, t_lane) = lane_error(&s, UavFlight::Lane, lanes);
    eprintln!(
        "{lanes} lanes of 63 m: reference off by up to {reference:.2} m ({t_ref:.0} s), \
         lane by {lane:.3} m ({t_lane:.0} s)"
    );
    // The study's law: metres off its lanes at this size (two lane spacings and more).
    assert!(reference > 1.0, "reference law {reference} m off its lanes");
    // The lane law: within a quarter of the 0.5 m spacing, so the footprints overlap.
    assert!(lane < 0.125, "lane law {lane} m off its lanes");
    // It stops at each lane's end, but cruises the lanes as fast: not much slower.
    assert!(t_lane < 1.25 * t_ref, "lane law {t_lane} s vs {t_ref} s");
}

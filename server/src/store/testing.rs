//! Fixtures for the store's behaviour suites (`tests/store.rs`, runs against both
//! backends, and the unit tests beside each backend): a small valid mission and the
//! completion of a really simulated one. Not used by the service itself.

use sim_core::{Outcome, Team};
use uuid::Uuid;

use crate::domain::model::{
    CommonOptions, MissionSpec, MissionStatus, NewMission, OptionsRequest, now_ms,
};
use crate::store::Completion;

/// A queued-to-be mission of `scenario-1` (`uav_ugv`, 1 s limit) with this priority and
/// seed.
pub fn new_mission(priority: i64, seed: u64) -> NewMission {
    let common = CommonOptions::parse(
        OptionsRequest {
            time_limit_s: Some(1.0),
            ..OptionsRequest::default()
        },
        10.0,
    )
    .expect("fixed valid options");
    NewMission {
        sweep_point: None,
        retry_of: None,
        id: Uuid::now_v7(),
        batch_id: None,
        priority,
        spec: MissionSpec::new("scenario-1".into(), Team::UAV_UGV, seed, &common, None),
        scenario_spec: None,
        created_at: now_ms(),
    }
}

/// The completion of a 0.1 s simulation of `scenario-1`, recorded as mission `id`.
pub fn completion(id: Uuid) -> Completion {
    let scenario = sim_core::scenario::builtin("scenario-1").expect("built-in scenario");
    let mut m = sim_core::Mission::new(
        &scenario,
        &sim_core::MissionOptions {
            time_limit_s: 0.1,
            ..Default::default()
        },
    )
    .expect("valid options");
    while m.step() {}
    let result = m.result();
    assert_ne!(result.outcome, Outcome::Cancelled);
    let frames = crate::store::frames::encode(&crate::store::frames::Replay {
        mission_id: id,
        frame_rate_hz: 10.0,
        frames: m.frames(),
        events: m.events(),
    })
    .expect("encodable frames");
    Completion {
        status: MissionStatus::Finished,
        result: crate::domain::model::RunResult::of_this_build(result),
        frames,
    }
}

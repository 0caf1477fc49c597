//! One mission: its request, the normalised spec that is stored and re-run, its record
//! and the view that is answered.

use serde::{Deserialize, Serialize};
use sim_core::mission::RadioOptions;
use sim_core::{
    Detector, MissionOptions, Scenario, Spotting, Team, UgvPlanner, UgvStart, VisitOrder,
};
use uuid::Uuid;

use super::*;

/// `POST /api/missions` body.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionRequest {
    /// A built-in or stored scenario name (exactly one of `scenario` / `scenario_spec`).
    pub scenario: Option<String>,
    /// An inline scenario, validated like a stored one.
    pub scenario_spec: Option<Scenario>,
    /// Which team.
    pub team: Team,
    /// UAV detector (default `frame`).
    pub detector: Option<Detector>,
    /// When the drone-guided UGV leaves (default `on_report`).
    pub ugv_start: Option<UgvStart>,
    /// Seed; random (below 2^53) when absent, and stored.
    pub seed: Option<u64>,
    /// Seeded sensor noise (default on: the study's protocol).
    pub noise: Option<bool>,
    /// Field noise beyond the sensors' (default all on; acts only with noise).
    pub field_noise: Option<sim_core::FieldNoise>,
    /// Which sensor-noise sources act (default all; acting only with noise).
    pub sensor_noise: Option<sim_core::SensorNoise>,
    /// Simulated-time limit, s (default 600).
    pub time_limit_s: Option<f64>,
    /// Real-time factor for watching (1 = real time); absent = as fast as possible.
    pub pace: Option<f64>,
    /// Frame rate of the recorded trajectory, Hz (default: the server's `--frame-rate`).
    pub frame_rate_hz: Option<f64>,
    /// Radio link model (defaults: unlimited range, one-step latency, no loss).
    pub radio: Option<RadioOptions>,
    /// How the UGV finds its way (default `reference`; `grid_astar` is an improvement).
    pub ugv_planner: Option<UgvPlanner>,
    /// Where the SLAM robot places a spotted victim (default `reference`; `ranged`).
    pub spotting: Option<Spotting>,
    /// Order of victim visits (default `fifo`; `nearest`).
    pub visit_order: Option<VisitOrder>,
    /// SLAM APPROACH limit, m (absent: 1.0; `null`: none, as in the reference).
    #[serde(default, deserialize_with = "explicit")]
    pub approach_limit_m: Option<Option<f64>>,
    /// Blind-detour timeout, s (absent: 8; `null`: none, as in the reference).
    #[serde(default, deserialize_with = "explicit")]
    pub avoid_timeout_s: Option<Option<f64>>,
    /// SLAM teams of several UGVs share their sightings over the radio (default on).
    pub share_sightings: Option<bool>,
    /// The explorer's own parameters (each member optional, with sim-core's default).
    pub explorer: Option<sim_core::ExplorerOptions>,
    /// The UAVs' batteries (`"none"`: unlimited; each member optional, with sim-core's default).
    pub endurance: Option<sim_core::Endurance>,
    /// How the UAVs follow their paths (default `reference`; `lane` is an improvement).
    pub uav_flight: Option<sim_core::uav::UavFlight>,
}

/// The normalised, stored request of one mission: every default filled in, so that the
/// mission can be re-run exactly (also after a restart).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionSpec {
    /// Scenario name (for an inline scenario: its own `name`).
    pub scenario: String,
    /// Team.
    pub team: Team,
    /// Detector.
    pub detector: Detector,
    /// UGV departure protocol.
    pub ugv_start: UgvStart,
    /// Seed.
    pub seed: u64,
    /// Noise on.
    pub noise: bool,
    /// Field noise sources (stored specs from before the option ran without them).
    #[serde(default)]
    pub field_noise: sim_core::FieldNoise,
    /// Sensor-noise sources (stored specs from before the option ran with all of them).
    #[serde(default)]
    pub sensor_noise: sim_core::SensorNoise,
    /// Time limit, s.
    pub time_limit_s: f64,
    /// Frame rate, Hz.
    pub frame_rate_hz: f64,
    /// Radio model.
    pub radio: RadioOptions,
    /// How the UGV finds its way (stored specs from before the option: `reference`).
    #[serde(default)]
    pub ugv_planner: UgvPlanner,
    /// Where the SLAM robot places a spotted victim.
    #[serde(default)]
    pub spotting: Spotting,
    /// Order of victim visits.
    #[serde(default)]
    pub visit_order: VisitOrder,
    /// SLAM APPROACH limit, m (`null`: none).
    #[serde(default = "default_approach_limit")]
    pub approach_limit_m: Option<f64>,
    /// Blind-detour timeout, s (`null`: none).
    #[serde(default = "default_avoid_timeout")]
    pub avoid_timeout_s: Option<f64>,
    /// SLAM teams of several UGVs share sightings (stored specs from before: on).
    #[serde(default = "default_share_sightings")]
    pub share_sightings: bool,
    /// The explorer's own parameters (stored specs from before the option: defaults).
    #[serde(default)]
    pub explorer: sim_core::ExplorerOptions,
    /// The UAVs' batteries (stored specs from before the option: the Mavic 2 Pro's).
    #[serde(default)]
    pub endurance: sim_core::Endurance,
    /// How the UAVs follow their paths (stored specs from before the option: the study's).
    #[serde(default)]
    pub uav_flight: sim_core::uav::UavFlight,
    /// Real-time factor; `null` = as fast as possible.
    pub pace: Option<f64>,
}

pub(super) fn default_approach_limit() -> Option<f64> {
    MissionOptions::default().approach_limit_m
}

pub(super) fn default_avoid_timeout() -> Option<f64> {
    MissionOptions::default().avoid_timeout_s
}

/// The default of `share_sightings` (on).
pub fn default_share_sightings() -> bool {
    MissionOptions::default().share_sightings
}

impl MissionSpec {
    /// Build from validated parts.
    pub fn new(
        scenario: String,
        team: Team,
        seed: u64,
        common: &CommonOptions,
        pace: Option<f64>,
    ) -> Self {
        Self {
            scenario,
            team,
            detector: common.detector,
            ugv_start: common.ugv_start,
            seed,
            noise: common.noise,
            field_noise: common.field_noise,
            sensor_noise: common.sensor_noise,
            time_limit_s: common.time_limit_s,
            frame_rate_hz: common.frame_rate_hz,
            radio: common.radio.clone(),
            ugv_planner: common.ugv_planner,
            spotting: common.spotting,
            visit_order: common.visit_order,
            approach_limit_m: common.approach_limit_m,
            avoid_timeout_s: common.avoid_timeout_s,
            share_sightings: common.share_sightings,
            explorer: common.explorer.clone(),
            endurance: common.endurance,
            uav_flight: common.uav_flight,
            pace,
        }
    }

    /// The sim-core options of this mission.
    pub fn options(&self) -> MissionOptions {
        MissionOptions {
            team: self.team,
            detector: self.detector,
            ugv_start: self.ugv_start,
            seed: self.seed,
            noise: self.noise,
            field_noise: self.field_noise,
            sensor_noise: self.sensor_noise,
            time_limit_s: self.time_limit_s,
            frame_rate_hz: self.frame_rate_hz,
            radio: self.radio.clone(),
            ugv_planner: self.ugv_planner,
            spotting: self.spotting,
            visit_order: self.visit_order,
            approach_limit_m: self.approach_limit_m,
            avoid_timeout_s: self.avoid_timeout_s,
            share_sightings: self.share_sightings,
            explorer: self.explorer.clone(),
            endurance: self.endurance,
            uav_flight: self.uav_flight,
        }
    }
}

/// A mission to be put in the queue.
#[derive(Debug, Clone)]
pub struct NewMission {
    /// Its id (UUID v7: time-ordered).
    pub id: Uuid,
    /// The batch it belongs to.
    pub batch_id: Option<Uuid>,
    /// Higher runs first; single missions (1) overtake batches (0) so that a user who
    /// submits one mission to watch it does not wait behind a thousand-seed batch.
    pub priority: i64,
    /// What to run.
    pub spec: MissionSpec,
    /// The inline scenario, when the request carried one.
    pub scenario_spec: Option<Scenario>,
    /// Acceptance time, Unix ms.
    pub created_at: i64,
    /// The grid point of a sweep's mission (index into the sweep's points).
    pub sweep_point: Option<u32>,
    /// The failed or cancelled attempt this mission retries.
    pub retry_of: Option<Uuid>,
}

/// One mission as stored.
#[derive(Debug, Clone)]
pub struct MissionRecord {
    /// Id.
    pub id: Uuid,
    /// Batch, if any.
    pub batch_id: Option<Uuid>,
    /// Lifecycle status.
    pub status: MissionStatus,
    /// Normalised request.
    pub spec: MissionSpec,
    /// Whether the scenario came inline with the request.
    pub inline_scenario: bool,
    /// Simulated seconds reached (last progress report, or the end).
    pub sim_time_s: f64,
    /// Times a worker has started it (> 1 after a crash or a graceful-stop re-queue).
    pub attempts: i64,
    /// A cancel was asked for while running.
    pub cancel_requested: bool,
    /// Unix ms.
    pub created_at: i64,
    /// Unix ms of the (latest) start.
    pub started_at: Option<i64>,
    /// Unix ms of the end.
    pub finished_at: Option<i64>,
    /// Why it failed.
    pub error: Option<String>,
    /// The result, when finished (also for a cancelled running mission: partial).
    pub result: Option<RunResult>,
    /// Unix ms at which the retention policy deleted its recorded frames (results and
    /// per-victim rows are kept); `None` while they are stored, or were never recorded.
    pub recording_pruned_at: Option<i64>,
}

impl MissionRecord {
    /// Why this mission's recording is gone, when the retention policy pruned it (its
    /// result is kept); `None` while the recording is kept.
    pub fn recording_pruned_notice(&self) -> Option<String> {
        let at = self.recording_pruned_at?;
        Some(format!(
            "the recording of mission {} was deleted at {} by this server's retention policy          (--max-recordings-bytes / --max-recording-age-s); its result is kept          (GET /api/missions/{})",
            self.id,
            rfc3339(at),
            self.id
        ))
    }
}

/// Progress of a mission.
#[derive(Debug, Clone, Serialize)]
pub struct Progress {
    /// Simulated seconds so far.
    pub sim_time_s: f64,
    /// `sim_time_s / time_limit_s` in [0, 1] (1 once finished).
    pub fraction: f64,
}

/// The JSON of one mission (`GET /api/missions/{id}` and list items).
#[derive(Debug, Clone, Serialize)]
pub struct MissionView {
    /// Id.
    pub id: Uuid,
    /// Batch id or null.
    pub batch_id: Option<Uuid>,
    /// Lifecycle status.
    pub status: MissionStatus,
    /// Scenario name.
    pub scenario: String,
    /// Team.
    pub team: Team,
    /// Detector.
    pub detector: Detector,
    /// Seed.
    pub seed: u64,
    /// True when the scenario was sent inline (`scenario_spec`).
    pub inline_scenario: bool,
    /// The normalised request.
    pub request: MissionSpec,
    /// Progress.
    pub progress: Progress,
    /// Worker starts so far.
    pub attempts: i64,
    /// A cancel was asked for.
    pub cancel_requested: bool,
    /// RFC 3339.
    pub created_at: String,
    /// RFC 3339 or null.
    pub started_at: Option<String>,
    /// RFC 3339 or null.
    pub finished_at: Option<String>,
    /// Why it failed, or null.
    pub error: Option<String>,
    /// The `MissionResult` once finished, or null.
    pub result: Option<RunResult>,
    /// True once the retention policy (`--max-recordings-bytes`, `--max-recording-age-s`)
    /// deleted its recorded frames: its result stays, `…/frames` answers 410.
    pub recording_pruned: bool,
}

/// Unix ms → RFC 3339 (UTC, millisecond precision).
pub fn rfc3339(ms: i64) -> String {
    use time::format_description::well_known::Rfc3339;
    time::OffsetDateTime::from_unix_timestamp_nanos(ms as i128 * 1_000_000)
        .ok()
        .and_then(|t| t.format(&Rfc3339).ok())
        .unwrap_or_default()
}

/// Now, Unix ms.
pub fn now_ms() -> i64 {
    (time::OffsetDateTime::now_utc().unix_timestamp_nanos() / 1_000_000) as i64
}

impl From<MissionRecord> for MissionView {
    fn from(r: MissionRecord) -> Self {
        let fraction = if r.status == MissionStatus::Finished {
            1.0
        } else {
            (r.sim_time_s / r.spec.time_limit_s).clamp(0.0, 1.0)
        };
        Self {
            id: r.id,
            batch_id: r.batch_id,
            status: r.status,
            scenario: r.spec.scenario.clone(),
            team: r.spec.team,
            detector: r.spec.detector,
            seed: r.spec.seed,
            inline_scenario: r.inline_scenario,
            progress: Progress {
                sim_time_s: r.sim_time_s,
                fraction,
            },
            request: r.spec,
            attempts: r.attempts,
            cancel_requested: r.cancel_requested,
            created_at: rfc3339(r.created_at),
            started_at: r.started_at.map(rfc3339),
            finished_at: r.finished_at.map(rfc3339),
            error: r.error,
            result: r.result,
            recording_pruned: r.recording_pruned_at.is_some(),
        }
    }
}

/// Filters of `GET /api/missions` (and of `missions.csv`).
#[derive(Debug, Clone, Default)]
pub struct MissionFilter {
    /// Scenario name.
    pub scenario: Option<String>,
    /// Team.
    pub team: Option<Team>,
    /// Detector.
    pub detector: Option<Detector>,
    /// Status.
    pub status: Option<MissionStatus>,
    /// Batch id.
    pub batch: Option<Uuid>,
}

/// A page of missions, newest first.
#[derive(Debug, Clone)]
pub struct MissionPage {
    /// The missions.
    pub missions: Vec<MissionRecord>,
    /// Cursor of the next (older) page, or `None` at the end.
    pub next: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_are_rfc3339() {
        assert_eq!(rfc3339(0), "1970-01-01T00:00:00Z");
        assert_eq!(rfc3339(1_500), "1970-01-01T00:00:01.5Z");
    }
}

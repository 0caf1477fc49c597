//! Batches of missions: the request, the stored spec (a batch's, a sweep's or a report's), counts by
//! status, progress, and the view that is answered.

use crate::domain::error::DomainError;
use crate::domain::sweeps::{ARENA_SIDE_RANGE, MAX_DENSITY};
use serde::{Deserialize, Serialize};
use sim_core::mission::RadioOptions;
use sim_core::{Detector, Spotting, Team, UgvPlanner, UgvStart, VisitOrder};
use uuid::Uuid;

use super::*;

/// A batch (or sweep) to be stored with its missions, or one to which they are added.
#[derive(Debug, Clone)]
pub struct NewBatch {
    /// Its id.
    pub id: Uuid,
    /// The normalised request, as answered by `GET /api/batches/{id}`.
    pub request: StoredSpec,
    /// Acceptance time, Unix ms.
    pub created_at: i64,
    /// Free labels to find it by.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
    /// `Some(n)`: the batch exists with `n` missions (as read before planning) and the
    /// new missions are added to it, its stored request replaced by `request`; the store
    /// refuses with a conflict (the store's `StoreError::Conflict`) when it
    /// changed meanwhile.
    pub extends: Option<i64>,
}

/// What a batch row stores: a batch's request or a sweep's (`batches.kind`).
// One per batch row, read and written once per request: boxing the larger variant (a
// batch's spec, with the explorer's options) would save nothing that matters.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum StoredSpec {
    /// Scenarios × teams × seeds.
    Batch(BatchSpec),
    /// Grid points × teams × seeds.
    Sweep(crate::domain::sweeps::SweepSpec),
    /// A site report: compositions × layouts × seeds.
    Report(crate::domain::reports::ReportSpec),
}

/// The growth of a kind that never grows by itself (a report).
const NO_GROWTH: &UntilSpec = &UntilSpec {
    until_ci_half_width: None,
    max_count: None,
    until_step: None,
};

impl StoredSpec {
    /// `batch`, `sweep` or `report`: the stored kind.
    pub fn kind(&self) -> &'static str {
        match self {
            StoredSpec::Batch(_) => "batch",
            StoredSpec::Sweep(_) => "sweep",
            StoredSpec::Report(_) => "report",
        }
    }

    /// Its seeds (every point or scenario × team runs each).
    pub fn seeds(&self) -> &[u64] {
        match self {
            StoredSpec::Batch(b) => &b.seeds,
            StoredSpec::Sweep(s) => &s.seeds,
            StoredSpec::Report(r) => &r.seeds,
        }
    }

    /// Its growth until a precision is reached.
    pub fn until(&self) -> &UntilSpec {
        match self {
            StoredSpec::Batch(b) => &b.until,
            StoredSpec::Sweep(s) => &s.until,
            StoredSpec::Report(_) => NO_GROWTH,
        }
    }
}

/// `POST /api/batches` body: scenarios × teams × seeds.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatchRequest {
    /// One scenario name (or use `scenarios`).
    pub scenario: Option<String>,
    /// Several scenario names.
    pub scenarios: Option<Vec<String>>,
    /// Teams (default both).
    pub teams: Option<Vec<Team>>,
    /// Detector (default `frame`).
    pub detector: Option<Detector>,
    /// UGV departure protocol.
    pub ugv_start: Option<UgvStart>,
    /// Noise on (default on).
    pub noise: Option<bool>,
    /// Field noise sources (default all on; acting only with noise).
    pub field_noise: Option<sim_core::FieldNoise>,
    /// Which sensor-noise sources act (default all; acting only with noise).
    pub sensor_noise: Option<sim_core::SensorNoise>,
    /// Time limit, s.
    pub time_limit_s: Option<f64>,
    /// Frame rate, Hz.
    pub frame_rate_hz: Option<f64>,
    /// Radio model.
    pub radio: Option<RadioOptions>,
    /// How the UGV finds its way (default `reference`).
    pub ugv_planner: Option<UgvPlanner>,
    /// Where the SLAM robot places a spotted victim (default `reference`).
    pub spotting: Option<Spotting>,
    /// Order of victim visits (default `fifo`).
    pub visit_order: Option<VisitOrder>,
    /// SLAM APPROACH limit, m (absent: 1.0; `null`: none).
    #[serde(default, deserialize_with = "explicit")]
    pub approach_limit_m: Option<Option<f64>>,
    /// Blind-detour timeout, s (absent: 8; `null`: none).
    #[serde(default, deserialize_with = "explicit")]
    pub avoid_timeout_s: Option<Option<f64>>,
    /// SLAM teams of several UGVs share sightings (default on).
    pub share_sightings: Option<bool>,
    /// The explorer's own parameters (each member optional, with sim-core's default).
    pub explorer: Option<sim_core::ExplorerOptions>,
    /// The UAVs' batteries (`"none"`: unlimited; each member optional, with sim-core's default).
    pub endurance: Option<sim_core::Endurance>,
    /// How the UAVs follow their paths (default `reference`; `lane` is an improvement).
    pub uav_flight: Option<sim_core::uav::UavFlight>,
    /// Run every team on this many layouts of each scenario's floor (the study's design).
    pub layouts: Option<LayoutsRequest>,
    /// Explicit seeds (or use `seed_start` + `count`).
    pub seeds: Option<Vec<u64>>,
    /// First seed of a range (default 0).
    pub seed_start: Option<u64>,
    /// Number of seeds of a range.
    pub count: Option<u64>,
    /// Add seeds until the RMST ratio's 95 % CI is at most this wide on either side.
    pub until_ci_half_width: Option<f64>,
    /// With `until_ci_half_width`: seeds at the most.
    pub max_count: Option<u64>,
    /// Labels to find the batch by.
    pub tags: Option<Vec<String>>,
    /// Free text.
    pub note: Option<String>,
}

/// The normalised batch request, stored and answered.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchSpec {
    /// Scenario names.
    pub scenarios: Vec<String>,
    /// Teams.
    pub teams: Vec<Team>,
    /// Detector.
    pub detector: Detector,
    /// UGV departure protocol.
    pub ugv_start: UgvStart,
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
    /// How the UGV finds its way.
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
    /// SLAM teams of several UGVs share sightings.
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
    /// The layouts every team runs on (none: each scenario as it is).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layouts: Option<LayoutsSpec>,
    /// Every seed, run for every scenario × team (the same seeds for both teams).
    pub seeds: Vec<u64>,
    /// Growth until a precision is reached (fields absent when not asked for).
    #[serde(flatten)]
    pub until: UntilSpec,
}

/// A batch's or sweep's growth until its RMST ratio is precise enough (see
/// [`crate::domain::control`]); every field `None` when not asked for.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct UntilSpec {
    /// Seeds are added until the RMST ratio's 95 % CI is at most this wide on either
    /// side, in every group (point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until_ci_half_width: Option<f64>,
    /// Seeds at the most.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_count: Option<u64>,
    /// Seeds added at a time (as many as at first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until_step: Option<u64>,
}

impl UntilSpec {
    /// The growth of a request whose first seeds number `first` (checked by
    /// [`crate::domain::plan::until_of`]).
    pub fn new(until_ci_half_width: Option<f64>, max_count: Option<u64>, first: usize) -> Self {
        Self {
            until_step: until_ci_half_width.map(|_| first as u64),
            until_ci_half_width,
            max_count,
        }
    }
}

impl BatchSpec {
    /// The mission options every mission of the batch runs with.
    pub fn common(&self) -> CommonOptions {
        CommonOptions {
            detector: self.detector,
            ugv_start: self.ugv_start,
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

/// Missions of a batch by status.
#[derive(Debug, Clone, Serialize, Default)]
pub struct StatusCounts {
    /// Waiting.
    pub queued: usize,
    /// Being simulated.
    pub running: usize,
    /// Ran to their end (whatever their outcome).
    pub finished: usize,
    /// Could not run.
    pub failed: usize,
    /// Stopped by a user.
    pub cancelled: usize,
}

impl StatusCounts {
    /// Count `missions` by status.
    pub fn of<'a>(missions: impl IntoIterator<Item = &'a MissionBrief>) -> Self {
        let mut counts = Self::default();
        for m in missions {
            *counts.slot(m.status) += 1;
        }
        counts
    }

    /// The counter of `status`.
    pub fn slot(&mut self, status: MissionStatus) -> &mut usize {
        match status {
            MissionStatus::Queued => &mut self.queued,
            MissionStatus::Running => &mut self.running,
            MissionStatus::Finished => &mut self.finished,
            MissionStatus::Failed => &mut self.failed,
            MissionStatus::Cancelled => &mut self.cancelled,
        }
    }

    /// Every mission counted.
    pub fn total(&self) -> usize {
        self.queued + self.running + self.finished + self.failed + self.cancelled
    }

    /// Missions that have ended (finished, failed or cancelled).
    pub fn ended(&self) -> usize {
        self.finished + self.failed + self.cancelled
    }

    /// Ended / all, in [0, 1] (1 without missions).
    pub fn progress(&self) -> f64 {
        match self.total() {
            0 => 1.0,
            n => self.ended() as f64 / n as f64,
        }
    }
}

/// How far a batch or sweep has got, over the missions that count: in every view of one.
#[derive(Debug, Clone, Serialize)]
pub struct RunProgress {
    /// Missions that count (retried attempts are not counted).
    pub mission_count: usize,
    /// Those missions by status.
    pub counts: StatusCounts,
    /// Ended missions / all that count, in [0, 1].
    pub progress: f64,
    /// Every mission that counts has ended.
    pub done: bool,
}

impl From<StatusCounts> for RunProgress {
    fn from(counts: StatusCounts) -> Self {
        Self {
            mission_count: counts.total(),
            progress: counts.progress(),
            done: counts.ended() == counts.total(),
            counts,
        }
    }
}

/// The missions of a batch that count: every attempt that has not been retried (a retry
/// is a new mission, and the attempt it replaces stays in the history).
pub fn current_missions(missions: &[MissionBrief]) -> impl Iterator<Item = &MissionBrief> {
    let retried: std::collections::HashSet<Uuid> =
        missions.iter().filter_map(|m| m.retry_of).collect();
    missions.iter().filter(move |m| !retried.contains(&m.id))
}

/// `GET /api/batches/{id}` answer.
#[derive(Serialize)]
pub struct BatchView {
    /// Batch id.
    pub id: Uuid,
    /// RFC 3339.
    pub created_at: String,
    /// The normalised request.
    pub request: BatchSpec,
    /// Labels.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
    /// Counts and progress.
    #[serde(flatten)]
    pub run: RunProgress,
    /// Every mission in short, in submission order (retried attempts included, each
    /// retry naming the attempt it replaces in `retry_of`).
    pub missions: Vec<MissionBrief>,
    /// Team comparison over its finished missions, per scenario content × protocol.
    pub comparison: Vec<crate::domain::comparisons::ComparisonGroup>,
    /// The widest RMST-ratio CI half-width over the groups after each number of seeds
    /// ("have I run enough seeds?").
    pub precision: Vec<crate::domain::comparisons::Precision>,
    /// A batch over team compositions: every team side by side per scenario, each
    /// against the first listed (empty for the study's two teams alone).
    pub team_sizes: Vec<crate::domain::comparisons::TeamSizes>,
}

impl BatchView {
    /// The view of a stored batch (`spec` its request) with the comparison of its
    /// finished missions.
    pub fn new(
        batch: BatchRecord,
        spec: BatchSpec,
        comparison: Vec<crate::domain::comparisons::ComparisonGroup>,
        precision: Vec<crate::domain::comparisons::Precision>,
        team_sizes: Vec<crate::domain::comparisons::TeamSizes>,
    ) -> Self {
        Self {
            id: batch.id,
            created_at: rfc3339(batch.created_at),
            request: spec,
            tags: batch.tags,
            note: batch.note,
            run: StatusCounts::of(current_missions(&batch.missions)).into(),
            missions: batch.missions,
            comparison,
            precision,
            team_sizes,
        }
    }
}

/// A stored batch with its missions' short form.
#[derive(Debug, Clone)]
pub struct BatchRecord {
    /// Id.
    pub id: Uuid,
    /// Normalised request.
    pub request: StoredSpec,
    /// Unix ms.
    pub created_at: i64,
    /// Missions stored (retries included).
    pub mission_count: i64,
    /// Labels.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
    /// Its missions, in submission order.
    pub missions: Vec<MissionBrief>,
}

/// A mission in short (batch listings).
#[derive(Debug, Clone, Serialize)]
pub struct MissionBrief {
    /// Id.
    pub id: Uuid,
    /// Scenario.
    pub scenario: String,
    /// Team.
    pub team: Team,
    /// Detector.
    pub detector: Detector,
    /// Seed.
    pub seed: u64,
    /// Status.
    pub status: MissionStatus,
    /// Outcome (`success`, `incomplete`, `timeout`, `cancelled`) once there is a result.
    pub outcome: Option<String>,
    /// Mission time, s, when successful.
    pub mission_time_s: Option<f64>,
    /// A sweep's mission: its grid point.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub point: Option<u32>,
    /// The earlier attempt this mission retries.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub retry_of: Option<Uuid>,
}

impl MissionBrief {
    /// A mission just accepted.
    pub fn queued(m: &NewMission) -> Self {
        Self {
            id: m.id,
            scenario: m.spec.scenario.clone(),
            team: m.spec.team,
            detector: m.spec.detector,
            seed: m.spec.seed,
            status: MissionStatus::Queued,
            outcome: None,
            mission_time_s: None,
            point: m.sweep_point,
            retry_of: m.retry_of,
        }
    }
}

/// `layouts` of a batch request: layouts drawn on each scenario's floor (its arena, walls,
/// boxes and start poses kept; rocks and victims drawn anew, every victim reachable),
/// every team run on each with the same seeds.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutsRequest {
    /// How many layouts (1 to 1,000).
    pub count: u32,
    /// Rocks per layout, `[low, high]` inclusive (default `[4, 12]`).
    pub rocks: Option<[u32; 2]>,
    /// Victims per layout, `[low, high]` inclusive (default: the scenario's count).
    pub victims: Option<[u32; 2]>,
    /// Seed of the draws (default 0).
    pub seed: Option<u64>,
    /// A square floor of this side, m, from the scenario's north-west corner (its start
    /// poses and pad kept; [`sim_core::scenario::on_square_floor`]).
    pub arena_size_m: Option<f64>,
    /// Rocks per m² of the floor instead of `rocks` (every layout the same count).
    pub rocks_per_m2: Option<f64>,
    /// Victims per 100 m² of the floor instead of `victims` (at least one).
    pub victims_per_100m2: Option<f64>,
}

/// The layouts of a batch as stored: layout `i` of a scenario is a function of the
/// scenario, these and `i` ([`sim_core::scenario::layout`]). The floor and density
/// fields are absent when not used, so older stored specs read and write unchanged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutsSpec {
    /// How many.
    pub count: u32,
    /// Rocks per layout, `[low, high]`.
    pub rocks: [u32; 2],
    /// Victims per layout, `[low, high]`; `null`: each scenario's own count.
    pub victims: Option<[u32; 2]>,
    /// Seed of the draws.
    pub seed: u64,
    /// The square floor's side, m; absent: each scenario's own floor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arena_size_m: Option<f64>,
    /// Rocks per m² (then `rocks` is not used).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rocks_per_m2: Option<f64>,
    /// Victims per 100 m² (then `victims` is not used).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub victims_per_100m2: Option<f64>,
}

/// Default rocks per layout.
pub const DEFAULT_LAYOUT_ROCKS: [u32; 2] = [4, 12];

impl LayoutsRequest {
    /// Defaults filled in and the ranges checked against every scenario of the batch;
    /// errors name `layouts.count`, `layouts.rocks`, `layouts.victims`,
    /// `layouts.arena_size_m`, `layouts.rocks_per_m2`, `layouts.victims_per_100m2`.
    pub fn spec(&self, scenarios: &[sim_core::Scenario]) -> Result<LayoutsSpec, DomainError> {
        for (name, given, density) in [
            ("rocks_per_m2", self.rocks.is_some(), self.rocks_per_m2),
            (
                "victims_per_100m2",
                self.victims.is_some(),
                self.victims_per_100m2,
            ),
        ] {
            if let Some(d) = density {
                let count = name.split('_').next().unwrap_or(name);
                if given {
                    return Err(DomainError::invalid(
                        format!("layouts.{name}"),
                        format!("give {count} or {name}, not both"),
                    ));
                }
                if !(d.is_finite() && (0.0..=MAX_DENSITY).contains(&d)) {
                    return Err(DomainError::invalid(
                        format!("layouts.{name}"),
                        format!("must be a number from 0 to {MAX_DENSITY}"),
                    ));
                }
            }
        }
        if let Some(side) = self.arena_size_m {
            let (lo, hi) = ARENA_SIDE_RANGE;
            if !(side.is_finite() && (lo..=hi).contains(&side)) {
                return Err(DomainError::invalid(
                    "layouts.arena_size_m",
                    format!("must be {lo} to {hi} m"),
                ));
            }
        }
        let spec = LayoutsSpec {
            count: self.count,
            rocks: self.rocks.unwrap_or(DEFAULT_LAYOUT_ROCKS),
            victims: self.victims,
            seed: self.seed.unwrap_or(0),
            arena_size_m: self.arena_size_m,
            rocks_per_m2: self.rocks_per_m2,
            victims_per_100m2: self.victims_per_100m2,
        };
        for s in scenarios {
            let floor = spec.floor(s)?;
            spec.params(&floor).validate().map_err(|e| match e {
                // a density's count out of range names the density
                sim_core::scenario::LayoutError::Invalid { field, message }
                    if field == "layouts.rocks" && spec.rocks_per_m2.is_some() =>
                {
                    DomainError::invalid("layouts.rocks_per_m2", message)
                }
                sim_core::scenario::LayoutError::Invalid { field, message }
                    if field == "layouts.victims" && spec.victims_per_100m2.is_some() =>
                {
                    DomainError::invalid("layouts.victims_per_100m2", message)
                }
                e => layout_error(e),
            })?;
            // `{name}.L{8 hex}.{index}` must still be a scenario name (64 characters).
            let longest = s.name.len() + ".L00000000.".len() + (spec.count - 1).to_string().len();
            if longest > 64 {
                return Err(DomainError::invalid(
                    "layouts",
                    format!(
                        "scenario '{}' is too long a name for its layouts' names ({longest} of 64 characters)",
                        s.name
                    ),
                ));
            }
        }
        Ok(spec)
    }
}

impl LayoutsSpec {
    /// The floor the layouts of `base` are drawn on: `base` itself, or with
    /// `arena_size_m` `base` on that square floor.
    pub fn floor(&self, base: &sim_core::Scenario) -> Result<sim_core::Scenario, DomainError> {
        match self.arena_size_m {
            None => Ok(base.clone()),
            Some(side) => sim_core::scenario::on_square_floor(base, side).map_err(layout_error),
        }
    }

    /// sim-core's parameters for layouts on `floor` (densities counted on its area).
    pub fn params(&self, floor: &sim_core::Scenario) -> sim_core::scenario::LayoutParams {
        let n = floor.victims.len().max(1) as u32;
        let area = sim_core::scenario::density_area_m2(floor);
        let count = |d: f64, per: f64, least: usize| {
            let c = sim_core::scenario::count_for_density(d, area, per).max(least);
            let c = u32::try_from(c).unwrap_or(u32::MAX);
            [c, c]
        };
        sim_core::scenario::LayoutParams {
            count: self.count,
            rocks: self.rocks_per_m2.map_or(self.rocks, |d| count(d, 1.0, 0)),
            victims: self
                .victims_per_100m2
                .map(|d| count(d, 100.0, 1))
                .or(self.victims)
                .unwrap_or([n, n]),
            seed: self.seed,
        }
    }

    /// Layout `index` of `base`.
    pub fn layout(
        &self,
        base: &sim_core::Scenario,
        index: u32,
    ) -> Result<sim_core::Scenario, DomainError> {
        let floor = self.floor(base)?;
        sim_core::scenario::layout(&floor, &self.params(&floor), index).map_err(layout_error)
    }
}

fn layout_error(e: sim_core::scenario::LayoutError) -> DomainError {
    match e {
        sim_core::scenario::LayoutError::Invalid { field, message } => {
            DomainError::invalid(field, message)
        }
        e @ sim_core::scenario::LayoutError::Unreachable { .. } => {
            DomainError::invalid("layouts", e.to_string())
        }
    }
}

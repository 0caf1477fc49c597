//! A sweep request as sent: its base, the axes it may vary and the generator's
//! parameters.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use sim_core::scenario::GeneratorParams;
use sim_core::{Detector, RadioOptions, Spotting, Team, UgvPlanner, UgvStart, VisitOrder};

use crate::domain::error::DomainError;
use crate::domain::model::{MISSION_OPTIONS, explicit};

/// Sweep axes beside the mission options': the scenario, the generator's parameters and
/// the team sizes.
const OTHER_AXES: &[&str] = &[
    "generator.arena_size_m",
    "generator.rocks",
    "generator.seed",
    "generator.victims",
    "layouts.count",
    "layouts.rocks",
    "layouts.seed",
    "layouts.victims",
    "scenario",
    "ugv_controller",
    "uavs",
    "ugvs",
];

/// The axes a sweep may vary, in name order: every mission option that changes behaviour
/// (the axes of [`MISSION_OPTIONS`]), the scenario, the generator's parameters and the
/// team sizes.
pub static AXES: LazyLock<Vec<&'static str>> = LazyLock::new(|| {
    let mut axes: Vec<&'static str> = MISSION_OPTIONS
        .iter()
        .flat_map(|o| o.axes.iter().copied())
        .chain(OTHER_AXES.iter().copied())
        .collect();
    axes.sort_unstable();
    axes
});

/// `POST /api/sweeps` body.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRequest {
    /// A mission request without `team`, `seed` and `pace`: `scenario` or `generator`,
    /// and any mission option.
    pub base: Map<String, Value>,
    /// Axis name → a list of values or a range `{"from", "to", "step"}` (none: one point).
    pub axes: Option<Map<String, Value>>,
    /// Teams (default both): any number of compositions of either kind.
    pub teams: Option<Vec<Team>>,
    /// The team every other team is compared with (default: the first drone team, else
    /// the first team).
    pub reference: Option<Team>,
    /// Explicit seeds (or `seed_start` + `count`).
    pub seeds: Option<Vec<u64>>,
    /// First seed of a range (default 0).
    pub seed_start: Option<u64>,
    /// Number of seeds of a range.
    pub count: Option<u64>,
    /// Add seeds until every point's RMST ratio CI is at most this wide on either side.
    pub until_ci_half_width: Option<f64>,
    /// With `until_ci_half_width`: seeds at the most.
    pub max_count: Option<u64>,
    /// Labels.
    pub tags: Option<Vec<String>>,
    /// Free text.
    pub note: Option<String>,
}

/// A point's request: the base with the axis values set.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PointRequest {
    pub(crate) scenario: Option<String>,
    pub(crate) generator: Option<GeneratorRequest>,
    pub(crate) detector: Option<Detector>,
    pub(crate) ugv_start: Option<UgvStart>,
    pub(crate) noise: Option<bool>,
    pub(crate) field_noise: Option<sim_core::FieldNoise>,
    pub(crate) sensor_noise: Option<sim_core::SensorNoise>,
    pub(crate) layouts: Option<crate::domain::model::LayoutsRequest>,
    pub(crate) time_limit_s: Option<f64>,
    pub(crate) frame_rate_hz: Option<f64>,
    pub(crate) radio: Option<RadioOptions>,
    pub(crate) ugv_planner: Option<UgvPlanner>,
    pub(crate) spotting: Option<Spotting>,
    pub(crate) visit_order: Option<VisitOrder>,
    #[serde(default, deserialize_with = "explicit")]
    pub(crate) approach_limit_m: Option<Option<f64>>,
    #[serde(default, deserialize_with = "explicit")]
    pub(crate) avoid_timeout_s: Option<Option<f64>>,
    pub(crate) share_sightings: Option<bool>,
    pub(crate) explorer: Option<sim_core::ExplorerOptions>,
    /// The drone team's UAVs at this point (an axis; the base cannot set it).
    pub(crate) uavs: Option<u8>,
    /// Every team's UGVs at this point.
    pub(crate) ugvs: Option<u8>,
    /// The ground-only team's controller at this point (an axis; the base cannot set it).
    pub(crate) ugv_controller: Option<sim_core::UgvController>,
}

/// A generated scenario's parameters (sim-core's generator).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorRequest {
    /// Generator seed (default 0).
    pub seed: Option<u64>,
    /// Rocks (default 10).
    pub rocks: Option<usize>,
    /// Victims (default 3).
    pub victims: Option<usize>,
    /// Side of the square floor, m (default 4, the study's).
    pub arena_size_m: Option<f64>,
}

/// Most rocks or victims a generated scenario may ask for.
pub const MAX_GENERATED: usize = 500;
/// The generator's floor sides, m.
pub const ARENA_SIDE_RANGE: (f64, f64) = (2.0, 50.0);

impl GeneratorRequest {
    /// The generator's parameters, checked (errors name `{field}.rocks`, …).
    pub fn params(&self, field: &str) -> Result<GeneratorParams, DomainError> {
        let mut p = GeneratorParams {
            seed: self.seed.unwrap_or(0),
            ..GeneratorParams::default()
        };
        for (name, value) in [("rocks", self.rocks), ("victims", self.victims)] {
            if let Some(n) = value {
                if n > MAX_GENERATED {
                    return Err(DomainError::invalid(
                        format!("{field}.{name}"),
                        format!("must be 0 to {MAX_GENERATED}"),
                    ));
                }
                if name == "rocks" {
                    p.rocks = n;
                } else {
                    p.victims = n;
                }
            }
        }
        if p.victims == 0 {
            return Err(DomainError::invalid(
                format!("{field}.victims"),
                "a scenario needs at least one victim",
            ));
        }
        if let Some(side) = self.arena_size_m {
            let (lo, hi) = ARENA_SIDE_RANGE;
            if !(side.is_finite() && (lo..=hi).contains(&side)) {
                return Err(DomainError::invalid(
                    format!("{field}.arena_size_m"),
                    format!("must be {lo} to {hi} m"),
                ));
            }
            p.arena.size = [side, side];
            p.arena.center = [side / 2.0, side / 2.0];
        }
        Ok(p)
    }
}

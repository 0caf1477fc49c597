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
    "generator.rocks_per_m2",
    "generator.seed",
    "generator.victims",
    "generator.victims_per_100m2",
    "layouts.arena_size_m",
    "layouts.count",
    "layouts.rocks",
    "layouts.rocks_per_m2",
    "layouts.seed",
    "layouts.victims",
    "layouts.victims_per_100m2",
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
    /// The deadline of the deadline view, s (default each point's time limit; at most
    /// the smallest time limit of the points).
    pub deadline_s: Option<f64>,
    /// The axis to find the crossover along (default: every numeric axis with at least
    /// two values); it must be such an axis.
    pub crossover_axis: Option<String>,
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
    /// The UAVs' batteries (`"none"`: unlimited; each member optional, with sim-core's default).
    pub(crate) endurance: Option<sim_core::Endurance>,
    /// How the UAVs follow their paths (default `reference`; `lane` is an improvement).
    pub(crate) uav_flight: Option<sim_core::uav::UavFlight>,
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
    /// Rocks per m² of floor instead of a count (the study's floors hold about 0.3–0.75),
    /// so that clutter stays constant as the floor grows; rounded to a whole rock.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rocks_per_m2: Option<f64>,
    /// Victims per 100 m² of floor instead of a count; rounded, at least one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub victims_per_100m2: Option<f64>,
}

/// Most rocks or victims a generated scenario may ask for (a 64 × 64 m site at the
/// study's clutter holds about 1,200 rocks; the cost table of docs/benchmarks.md goes to
/// 5,000).
pub const MAX_GENERATED: usize = 5000;
/// The generator's floor sides, m.
pub const ARENA_SIDE_RANGE: (f64, f64) = (2.0, 128.0);
/// Most rocks per m² or victims per 100 m² a density may ask for (a scale-3 rock keeps
/// 0.75 m from the next, so a floor holds under two per m²).
pub const MAX_DENSITY: f64 = 100.0;

/// A count given as a count or as a density per `per_m2` m² of a floor of `area_m2`:
/// both given is an error naming the density; the result at most [`MAX_GENERATED`]
/// (victims: [`sim_core::scenario::MAX_VICTIMS`]).
/// `None`: neither was given.
pub fn count_or_density(
    field: &str,
    (count_name, count): (&str, Option<usize>),
    (density_name, density): (&str, Option<f64>),
    area_m2: f64,
    per_m2: f64,
) -> Result<Option<usize>, DomainError> {
    let n = match (count, density) {
        (None, None) => return Ok(None),
        (Some(_), Some(_)) => {
            return Err(DomainError::invalid(
                format!("{field}.{density_name}"),
                format!("give {count_name} or {density_name}, not both"),
            ));
        }
        (Some(n), None) => (n, count_name),
        (None, Some(d)) => {
            if !(d.is_finite() && (0.0..=MAX_DENSITY).contains(&d)) {
                return Err(DomainError::invalid(
                    format!("{field}.{density_name}"),
                    format!("must be a number from 0 to {MAX_DENSITY}"),
                ));
            }
            (
                sim_core::scenario::count_for_density(d, area_m2, per_m2),
                density_name,
            )
        }
    };
    // Victims are bounded by what a scenario may hold (sim-core's MAX_VICTIMS).
    let max = if count_name == "victims" {
        sim_core::scenario::MAX_VICTIMS
    } else {
        MAX_GENERATED
    };
    if n.0 > max {
        return Err(DomainError::invalid(
            format!("{field}.{}", n.1),
            format!("asks for {} objects: must be 0 to {max}", n.0),
        ));
    }
    Ok(Some(n.0))
}

impl GeneratorRequest {
    /// The generator's parameters, checked (errors name `{field}.rocks`, …), on the
    /// study's 4 × 4 m floor unless `arena_size_m` says otherwise.
    pub fn params(&self, field: &str) -> Result<GeneratorParams, DomainError> {
        self.params_on(field, None)
    }

    /// The same on a named scenario's `floor`: its arena unless `arena_size_m` is given
    /// (densities count on the floor used), its victim count the default.
    pub fn params_on(
        &self,
        field: &str,
        floor: Option<&sim_core::scenario::Scenario>,
    ) -> Result<GeneratorParams, DomainError> {
        let mut p = GeneratorParams {
            seed: self.seed.unwrap_or(0),
            ..GeneratorParams::default()
        };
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
        } else if let Some(base) = floor {
            p.arena = base.arena.clone();
        }
        if let Some(base) = floor {
            p.victims = base.victims.len().max(1);
        }
        let area = p.arena.size[0] * p.arena.size[1];
        if let Some(n) = count_or_density(
            field,
            ("rocks", self.rocks),
            ("rocks_per_m2", self.rocks_per_m2),
            area,
            1.0,
        )? {
            p.rocks = n;
        }
        if let Some(n) = count_or_density(
            field,
            ("victims", self.victims),
            ("victims_per_100m2", self.victims_per_100m2),
            area,
            100.0,
        )? {
            p.victims = n.max(usize::from(self.victims.is_none()));
        }
        if p.victims == 0 {
            return Err(DomainError::invalid(
                format!("{field}.victims"),
                "a scenario needs at least one victim",
            ));
        }
        Ok(p)
    }
}

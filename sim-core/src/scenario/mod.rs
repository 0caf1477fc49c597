//! Scenarios as data (docs/model.md §2, §7): the serde model of `shared/scenarios/*.json`, its
//! validation, the two built-in study scenarios, a seeded generator, and the boustrophedon
//! waypoint lists for arenas that do not list their own.
//!
//! The field names (`model.rs`) are the file format and must keep loading. `rock.rs` holds
//! the reference rock mesh, `validate.rs` the one validator.
//!
//! ```
//! use sim_core::scenario::{self, Scenario};
//! let s: Scenario = scenario::builtin("scenario-1").unwrap();
//! assert_eq!(s.victims.len(), 3);
//! s.validate().unwrap();
//! let err = scenario::from_json(r#"{"name": ""}"#).unwrap_err();
//! assert!(!err.field.is_empty());
//! ```

pub mod fleet;
mod floor;
mod generate;
pub mod import;
mod json_path;
mod layouts;
mod model;
mod paths;
mod rock;
mod validate;

pub use floor::{FLOOR_CELL, FloorMap, ScanBlock, blocked_scan_legs, site_coverage_path};
pub use generate::{GeneratorParams, generate};
pub use layouts::{
    LayoutError, LayoutParams, MAX_LAYOUTS, count_for_density, density_area_m2, family, layout,
    layout_family, on_square_floor, unreachable_victims,
};
pub use model::*;
pub use paths::{
    DEFAULT_LANE_SPACING, DEFAULT_UAV_ALTITUDE, UGV_SCAN_LANE_SPACING, UGV_SCAN_WALL_MARGIN,
    uav_coverage_path, ugv_scan_path,
};
pub use rock::*;

/// The names of the built-in scenarios, in order.
pub fn builtin_names() -> &'static [&'static str] {
    &["scenario-1", "scenario-2"]
}

/// A built-in scenario by name (`scenario-1`, `scenario-2`), embedded from `data/`.
pub fn builtin(name: &str) -> Option<Scenario> {
    let text = match name {
        "scenario-1" => include_str!("../../data/scenario-1.json"),
        "scenario-2" => include_str!("../../data/scenario-2.json"),
        _ => return None,
    };
    // The embedded files are tested to parse and validate (`builtins_load_and_validate`).
    from_json(text).ok()
}

/// Parse and validate a scenario from JSON text.
///
/// Parse errors (unknown fields, wrong types, missing fields, bad syntax) are reported
/// with the JSON path of the place serde stopped at (e.g. `obstacles[0].scael` for an
/// unknown field, `victims[1].position` for a wrong type) and serde's message, which
/// includes line and column. Then [`Scenario::validate`] runs.
pub fn from_json(text: &str) -> Result<Scenario, ScenarioError> {
    let scenario: Scenario = serde_json::from_str(text).map_err(|e| {
        let field = json_path::path_at(text, e.line(), e.column());
        let field = if field.is_empty() {
            "scenario".to_string()
        } else {
            field
        };
        ScenarioError::new(field, e.to_string())
    })?;
    scenario.validate()?;
    Ok(scenario)
}

impl Scenario {
    /// The scenario's content hash: SHA-256 of its JSON (fields in declaration order,
    /// numbers as `serde_json` writes them), lower-case hex. A built-in and a custom
    /// scenario of equal content hash alike; two contents under one name do not. Every
    /// result carries it, so that comparisons never pool different arenas silently.
    pub fn content_hash(&self) -> String {
        use sha2::{Digest, Sha256};
        use std::fmt::Write;
        // A scenario is plain data: serialising it cannot fail.
        let json = serde_json::to_vec(self).unwrap_or_default();
        Sha256::digest(&json)
            .iter()
            .fold(String::with_capacity(64), |mut s, b| {
                let _ = write!(s, "{b:02x}");
                s
            })
    }

    /// The UAV coverage path: the listed `uav_waypoints`, or a generated boustrophedon
    /// ([`uav_coverage_path`] with 0.5 m lanes at 2.0 m) when absent.
    pub fn uav_path(&self) -> Vec<[f64; 3]> {
        match &self.uav_waypoints {
            Some(w) => w.clone(),
            None => uav_coverage_path(
                &self.arena,
                [self.uav_start.position[0], self.uav_start.position[1]],
                DEFAULT_LANE_SPACING,
                DEFAULT_UAV_ALTITUDE,
            ),
        }
    }

    /// The SLAM scan waypoints: the listed `ugv_scan_waypoints`, or a generated
    /// lawn-mower ([`ugv_scan_path`]) when absent.
    pub fn ugv_scan_path(&self) -> Vec<[f64; 2]> {
        match &self.ugv_scan_waypoints {
            Some(w) => w.clone(),
            None => ugv_scan_path(&self.arena, self.ugv_start.position),
        }
    }

    /// The rocks, in scenario order.
    pub fn rocks(&self) -> impl Iterator<Item = &Rock> {
        self.obstacles.iter().filter_map(|o| match o {
            Obstacle::Rock(r) => Some(r),
            Obstacle::Box(_) => None,
        })
    }
}

#[cfg(test)]
mod tests;

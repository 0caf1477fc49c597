//! The `explorer` controller's options (`MissionOptions::explorer`): every parameter with
//! its default, its unit and its range, checked once by [`ExplorerOptions::check`], which
//! names the bad field (`explorer.seen_range_m`). The choices and their literature are in
//! `docs/baselines.md`.

use serde::{Deserialize, Serialize};

/// When the explorer rescues the victims it has found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExplorerVisit {
    /// Break off exploring for the nearest known, unvisited victim as soon as it is
    /// confirmed (default).
    #[default]
    Immediate,
    /// Explore until no reachable frontier is left, then visit every victim found on a
    /// nearest-first tour improved by 2-opt.
    AfterSearch,
}

impl ExplorerVisit {
    /// Every value, in declaration order.
    pub const ALL: &'static [ExplorerVisit] =
        &[ExplorerVisit::Immediate, ExplorerVisit::AfterSearch];

    /// The snake_case name used in the API and CLI.
    pub fn as_str(self) -> &'static str {
        match self {
            ExplorerVisit::Immediate => "immediate",
            ExplorerVisit::AfterSearch => "after_search",
        }
    }
}

/// The `explorer` controller's parameters. Defaults are chosen from the hardware's
/// geometry (see each field), never tuned to a result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExplorerOptions {
    /// Rescue order: `immediate` (default) or `after_search`.
    pub visit: ExplorerVisit,
    /// Side of a map cell, m (default 0.05: four times finer than the reference's
    /// 0.195 m, the UGV's width). Range 0.02–0.2.
    pub cell_m: f64,
    /// Floor within this range of the lens, inside the field of view and before the floor
    /// ends, counts as seen, m (default 2.0: a lying victim there still fills
    /// `min_blob_px`, tested in `camera/front_view.rs`). Range 0.3–5.
    pub seen_range_m: f64,
    /// Floor nearer than this to the lens is below the image's lower edge, m (default
    /// 0.2: the lowest image row meets the floor 0.12 m ahead of a lens 0.037 m up,
    /// plus a victim's half-length). Range 0–1, below `seen_range_m`.
    pub seen_min_m: f64,
    /// The seen layer leaves out this much of each side of the field of view, rad
    /// (default 0.1: a victim at the edge of the image is cut). Range 0–0.45.
    pub fov_margin_rad: f64,
    /// Smallest green blob that is a victim, reference pixels (default 100: 10 % of the
    /// reference's 31 × 31 window, the study's threshold). Range 1–100000.
    pub min_blob_px: f64,
    /// The camera looks every this many seconds (default 0.1, the frame rate). Range
    /// 0.008–2.
    pub look_period_s: f64,
    /// The map is updated from a look (its floor ranges into the occupancy and the seen
    /// layer, the IR cones' clearing) this often, s, rounded to a whole number of looks
    /// (every look when below `look_period_s`); the looks between two updates are for
    /// detection alone (default 0.2: the 5 Hz update of the ROS navigation stack's
    /// costmaps, a cell's width of travel at full speed; chosen for speed, its effect
    /// measured in `docs/baselines.md`). Range 0.008–2.
    pub map_period_s: f64,
    /// Obstacles are inflated by this radius for planning, m (default 0.12: the body's
    /// half-diagonal 0.063 m, a cell for where in its cell the obstacle's surface is, and
    /// a margin for tracking; 0.08 before issue #37 touched rocks 10–70 times a mission).
    /// Range 0–0.5.
    pub inflation_m: f64,
    /// Chi-squared gate (2 degrees of freedom) of associating a sighting with a victim
    /// estimate, and of merging two estimates (default 9.21: 99 %). Range 0.1–100.
    pub gate_chi2: f64,
    /// Sightings before a victim estimate is driven to, and believed once it is also
    /// localised ([`super::fusion::BELIEVE_SIGMA_M`]) (default 2). Range 1–100.
    pub min_sightings: u32,
    /// Standard deviation of a blob's bearing, rad (default 0.03: about half a victim's
    /// width at 1 m). Range 0.001–1.
    pub bearing_sigma_rad: f64,
    /// Standard deviation of a sighting's range prior (the middle of its range interval:
    /// the blob's size and its lowest green row's ground point bound it), as a fraction
    /// of the interval's width (default 0.25: the interval spans ± 2 σ). Range 0.01–2.
    pub range_sigma_frac: f64,
    /// Size term added to the standard deviation across the ray, m (default 0.05: half a
    /// victim's torso length at scale 0.25). Range 0–1.
    pub extent_sigma_m: f64,
    /// A sighting without a range interval carries a weak range prior this far ahead of
    /// the lens, m (default 0.6; camera sightings have an interval since issue #37).
    /// Range 0.1–5.
    pub bearing_prior_m: f64,
    /// Standard deviation of that prior, m (default 1.0). Range 0.1–10.
    pub bearing_prior_sigma_m: f64,
    /// Frontier clusters with fewer cells are ignored (default 3). Range 1–1000.
    pub min_frontier_cells: u32,
    /// Added to a frontier's path cost in its utility gain / (cost + this), m (default
    /// 0.5: two seconds of driving). Range 0.01–100.
    pub cost_offset_m: f64,
    /// The plan is redone at least this often, s (default 2.0). Range 0.1–60.
    pub replan_s: f64,
    /// ... and, for a new obstacle on the path, a goal no longer a frontier or a newly
    /// believed victim, at most this often, s (default 0.5: each plan is one wavefront
    /// over the whole grid). Range 0–60.
    pub replan_min_s: f64,
    /// A goal without progress for this long is given up, s (default 15: five times
    /// what a 0.25 m/s robot needs to pivot and cover a metre). Range 1–600.
    pub stuck_s: f64,
    /// A victim counts as visited by the controller within this distance of its
    /// estimate, m (default 0.05, the drive law's arrival tolerance; the ground-truth rule
    /// is 0.25 m). Range 0.02–0.25.
    pub visit_tolerance_m: f64,
    /// A blob's lowest green row shows the shirt's near edge, on or above the floor: the
    /// victim's centre is at most this much beyond that row's ground point, m (default
    /// 0.04: half the torso's 0.075 m width at the built-in scale 0.25). Range 0–0.5.
    pub near_edge_offset_m: f64,
}

impl Default for ExplorerOptions {
    fn default() -> Self {
        Self {
            visit: ExplorerVisit::Immediate,
            cell_m: 0.05,
            seen_range_m: 2.0,
            seen_min_m: 0.2,
            fov_margin_rad: 0.1,
            min_blob_px: 100.0,
            look_period_s: 0.1,
            map_period_s: 0.2,
            inflation_m: 0.12,
            gate_chi2: 9.21,
            min_sightings: 2,
            bearing_sigma_rad: 0.03,
            range_sigma_frac: 0.25,
            extent_sigma_m: 0.05,
            bearing_prior_m: 0.6,
            bearing_prior_sigma_m: 1.0,
            min_frontier_cells: 3,
            cost_offset_m: 0.5,
            replan_s: 2.0,
            replan_min_s: 0.5,
            stuck_s: 15.0,
            visit_tolerance_m: 0.05,
            near_edge_offset_m: 0.04,
        }
    }
}

impl ExplorerOptions {
    /// `Err((field, message))` naming the first out-of-range field (`explorer.cell_m`, …).
    pub fn check(&self) -> Result<(), (String, String)> {
        let ranges: [(&str, f64, f64, f64); 20] = [
            ("cell_m", self.cell_m, 0.02, 0.2),
            ("seen_range_m", self.seen_range_m, 0.3, 5.0),
            ("seen_min_m", self.seen_min_m, 0.0, 1.0),
            ("fov_margin_rad", self.fov_margin_rad, 0.0, 0.45),
            ("min_blob_px", self.min_blob_px, 1.0, 100000.0),
            ("look_period_s", self.look_period_s, 0.008, 2.0),
            ("map_period_s", self.map_period_s, 0.008, 2.0),
            ("inflation_m", self.inflation_m, 0.0, 0.5),
            ("gate_chi2", self.gate_chi2, 0.1, 100.0),
            ("min_sightings", f64::from(self.min_sightings), 1.0, 100.0),
            ("bearing_sigma_rad", self.bearing_sigma_rad, 0.001, 1.0),
            ("range_sigma_frac", self.range_sigma_frac, 0.01, 2.0),
            ("extent_sigma_m", self.extent_sigma_m, 0.0, 1.0),
            ("bearing_prior_m", self.bearing_prior_m, 0.1, 5.0),
            (
                "bearing_prior_sigma_m",
                self.bearing_prior_sigma_m,
                0.1,
                10.0,
            ),
            (
                "min_frontier_cells",
                f64::from(self.min_frontier_cells),
                1.0,
                1000.0,
            ),
            ("cost_offset_m", self.cost_offset_m, 0.01, 100.0),
            ("replan_s", self.replan_s, 0.1, 60.0),
            ("replan_min_s", self.replan_min_s, 0.0, 60.0),
            ("stuck_s", self.stuck_s, 1.0, 600.0),
        ];
        for (name, v, lo, hi) in ranges.into_iter().chain([
            ("visit_tolerance_m", self.visit_tolerance_m, 0.02, 0.25),
            ("near_edge_offset_m", self.near_edge_offset_m, 0.0, 0.5),
        ]) {
            if !(v.is_finite() && v >= lo && v <= hi) {
                return Err((
                    format!("explorer.{name}"),
                    format!("must be a finite number from {lo} to {hi}"),
                ));
            }
        }
        if self.seen_min_m >= self.seen_range_m {
            return Err((
                "explorer.seen_min_m".into(),
                "must be below explorer.seen_range_m".into(),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_pass_and_every_bad_value_names_its_field() {
        assert_eq!(ExplorerOptions::default().check(), Ok(()));
        type Case = (fn(&mut ExplorerOptions), &'static str);
        let cases: [Case; 6] = [
            (|o| o.cell_m = 0.0, "explorer.cell_m"),
            (|o| o.seen_range_m = f64::NAN, "explorer.seen_range_m"),
            (|o| o.min_sightings = 0, "explorer.min_sightings"),
            (|o| o.seen_min_m = 0.5, "explorer.seen_min_m"),
            (|o| o.visit_tolerance_m = 0.3, "explorer.visit_tolerance_m"),
            (|o| o.map_period_s = 3.0, "explorer.map_period_s"),
        ];
        for (set, field) in cases {
            let mut o = ExplorerOptions {
                seen_range_m: 0.4,
                ..ExplorerOptions::default()
            };
            if field != "explorer.seen_min_m" {
                o.seen_range_m = 2.0;
            }
            set(&mut o);
            assert_eq!(o.check().unwrap_err().0, field);
        }
    }

    #[test]
    fn an_unknown_visit_value_is_refused_naming_the_field() {
        let e = serde_json::from_str::<crate::MissionOptions>(
            r#"{"team": "explorer_ugv", "explorer": {"visit": "later"}}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("later") && e.contains("immediate"), "{e}");
        let o: crate::MissionOptions =
            serde_json::from_str(r#"{"explorer": {"visit": "after_search"}}"#).unwrap();
        assert_eq!(o.explorer.visit, ExplorerVisit::AfterSearch);
    }
}

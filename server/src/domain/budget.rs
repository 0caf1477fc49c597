//! The recording budget: how much a mission may record, checked when a request is planned
//! (before anything is queued), so that no accepted mission can hold or store an unbounded
//! recording.
//!
//! A mission records one frame every `1 / frame_rate_hz` simulated seconds up to its
//! `time_limit_s`; a `slam_ugv` mission adds a snapshot of its occupancy grid to every
//! 10th frame, whose size grows with the square of the arena's side (the built-in arena's
//! grid is 20 × 20 cells; a 200 m arena's is 1,026 × 1,026, about 4 MB per snapshot). The
//! budget is therefore counted in **frame units**: one recorded frame, or
//! [`GRID_CELLS_PER_FRAME`] cells of a grid snapshot (about the bytes of one frame). A
//! mission's count is its upper bound (it may end earlier), so the check never depends on
//! how the simulation goes.

use sim_core::Team;
use sim_core::mapping::OccupancyGrid;
use sim_core::scenario::Scenario;

use crate::domain::error::DomainError;
use crate::domain::model::CommonOptions;

/// Cells of an occupancy-grid snapshot that count as one frame unit (a frame without a
/// grid is a few hundred bytes in memory and in MessagePack; a cell is a 4-byte `f32`).
pub const GRID_CELLS_PER_FRAME: u64 = 100;
/// `slam_ugv` records its grid with every this-many-th frame (sim-core's recorder).
const FRAMES_PER_GRID: u64 = 10;
/// Default `--max-frames-per-mission`: the longest mission (3,600 s) at the default 10 Hz
/// in the built-in arena with its grid, twice over (the default time limit uses a small
/// part of it).
pub const DEFAULT_MAX_FRAMES_PER_MISSION: u64 = 72_000;
/// Default `--max-frames-per-batch`: a batch of the largest size (10,000 missions) at the
/// default 600 s and 10 Hz fits whatever its teams.
pub const DEFAULT_MAX_FRAMES_PER_BATCH: u64 = 100_000_000;

/// The per-mission and per-batch bounds, in frame units (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordingBudget {
    /// Most frame units one mission may record (`--max-frames-per-mission`).
    pub per_mission: u64,
    /// Most frame units all the missions of one batch may record together
    /// (`--max-frames-per-batch`).
    pub per_batch: u64,
}

impl Default for RecordingBudget {
    fn default() -> Self {
        Self {
            per_mission: DEFAULT_MAX_FRAMES_PER_MISSION,
            per_batch: DEFAULT_MAX_FRAMES_PER_BATCH,
        }
    }
}

/// Frame units a mission of `team` in `scenario` with `options` records at most: its
/// frames (one at t = 0, then one per `1 / frame_rate_hz` up to the time limit; a frame of
/// a team of more than two robots counts once per two robots, rounded up) and, for SLAM
/// teams, the share of its grid snapshots. A mission recording none (`frame_rate_hz` 0)
/// records nothing.
pub fn mission_frame_units(scenario: &Scenario, team: Team, options: &CommonOptions) -> u64 {
    if options.frame_rate_hz == 0.0 {
        return 0;
    }
    let frames = (options.time_limit_s * options.frame_rate_hz)
        .ceil()
        .max(0.0) as u64
        + 1;
    // A frame of a team of more than two robots counts once per two robots.
    let units = frames.saturating_mul((team.robots() as u64).div_ceil(2).max(1));
    let grid = match team.ugv_controller {
        sim_core::UgvController::Explorer => {
            // The explorer's grid at its own cell size (robot 0's), as often as the SLAM
            // robot's.
            let n = sim_core::ugv::explorer::ExplorerMap::new(
                scenario.arena.bounds(),
                options.explorer.cell_m,
                0.0,
            )
            .size() as u64;
            let per_snapshot = (n * n).div_ceil(GRID_CELLS_PER_FRAME);
            frames.div_ceil(FRAMES_PER_GRID) * per_snapshot
        }
        sim_core::UgvController::Slam => {
            let n = OccupancyGrid::for_arena(&scenario.arena).n() as u64;
            let per_snapshot = (n * n).div_ceil(GRID_CELLS_PER_FRAME);
            frames.div_ceil(FRAMES_PER_GRID) * per_snapshot
        }
        sim_core::UgvController::DroneGuided => 0,
    };
    units.saturating_add(grid)
}

impl RecordingBudget {
    /// 422 naming `frame_rate_hz` when one mission would record more than the budget.
    pub fn check_mission(&self, units: u64) -> Result<(), DomainError> {
        if units > self.per_mission {
            return Err(DomainError::invalid(
                "frame_rate_hz",
                format!(
                    "frame_rate_hz × time_limit_s (with the occupancy grid's share) records up to \
                     {units} frame units, beyond this server's budget of {} per mission \
                     (--max-frames-per-mission); lower frame_rate_hz or time_limit_s, or record \
                     none (frame_rate_hz 0)",
                    self.per_mission
                ),
            ));
        }
        Ok(())
    }

    /// 422 naming `frame_rate_hz` when a batch's missions together would record more than
    /// the batch budget (the batch is refused whole).
    pub fn check_batch(&self, total_units: u64, missions: usize) -> Result<(), DomainError> {
        if total_units > self.per_batch {
            return Err(DomainError::invalid(
                "frame_rate_hz",
                format!(
                    "{missions} missions record up to {total_units} frame units together, beyond \
                     this server's budget of {} per batch (--max-frames-per-batch); lower \
                     frame_rate_hz or time_limit_s, record none (frame_rate_hz 0), or submit \
                     fewer missions",
                    self.per_batch
                ),
            ));
        }
        Ok(())
    }
}

/// `common` recording at `rate` Hz instead (for [`fitting_rate`]'s trials).
pub fn at_rate(common: &CommonOptions, rate: f64) -> CommonOptions {
    CommonOptions {
        frame_rate_hz: rate,
        ..common.clone()
    }
}

/// The lowest frame rate [`fitting_rate`] offers, Hz.
pub const MIN_FITTING_RATE_HZ: f64 = 0.001;

/// The highest frame rate, Hz, at most `current` and rounded down to two significant
/// digits, at which `fits(rate)` holds (`fits` is false above some rate and true below
/// it: frame units grow with the rate); `None` when not even [`MIN_FITTING_RATE_HZ`]
/// fits (a grid share or a time limit too large whatever the rate).
pub fn fitting_rate(current: f64, fits: impl Fn(f64) -> bool) -> Option<f64> {
    if !(current.is_finite() && current > 0.0 && fits(MIN_FITTING_RATE_HZ)) {
        return None;
    }
    if fits(current) {
        return Some(current);
    }
    let (mut lo, mut hi) = (MIN_FITTING_RATE_HZ, current);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if fits(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // Two significant digits, rounded down (so it still fits).
    let scale = 10f64.powi(1 - lo.log10().floor() as i32);
    let nice = (lo * scale).floor() / scale;
    Some(if fits(nice) { nice } else { lo }.max(MIN_FITTING_RATE_HZ))
}

/// `e` (a budget error) with the frame rate that would fit said in it, in a fixed form
/// the dashboard reads: `…; frame_rate_hz ≤ 0.5 fits`.
pub fn with_fitting_rate(e: DomainError, rate: Option<f64>) -> DomainError {
    match (e, rate) {
        (DomainError::Invalid { field, message }, Some(r)) => DomainError::Invalid {
            field,
            message: format!("{message}; frame_rate_hz ≤ {r} fits"),
        },
        (e, _) => e,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::model::OptionsRequest;

    fn options(time_limit_s: f64, frame_rate_hz: f64) -> CommonOptions {
        CommonOptions::parse(
            OptionsRequest {
                time_limit_s: Some(time_limit_s),
                frame_rate_hz: Some(frame_rate_hz),
                ..OptionsRequest::default()
            },
            10.0,
        )
        .unwrap()
    }

    #[test]
    fn units_count_frames_and_the_grid_share() {
        let s = sim_core::scenario::builtin("scenario-1").unwrap();
        // 600 s at 10 Hz: 6,001 frames; the built-in 20 × 20 grid is 4 units, on 601 frames.
        assert_eq!(
            mission_frame_units(&s, Team::UAV_UGV, &options(600.0, 10.0)),
            6_001
        );
        assert_eq!(
            mission_frame_units(&s, Team::SLAM_UGV, &options(600.0, 10.0)),
            6_001 + 601 * 4
        );
        let budget = RecordingBudget::default();
        assert!(
            budget
                .check_mission(mission_frame_units(
                    &s,
                    Team::SLAM_UGV,
                    &options(3600.0, 10.0)
                ))
                .is_ok()
        );
        let e = budget
            .check_mission(mission_frame_units(
                &s,
                Team::UAV_UGV,
                &options(3600.0, 125.0),
            ))
            .unwrap_err();
        assert_eq!(e.field(), Some("frame_rate_hz"));
    }

    /// Recording none fits any question: an explorer on scenario-1 for the longest limit.
    #[test]
    fn a_mission_recording_none_records_nothing() {
        let s = sim_core::scenario::builtin("scenario-1").unwrap();
        let none = options(3600.0, 0.0);
        assert_eq!(mission_frame_units(&s, Team::EXPLORER_UGV, &none), 0);
        assert_eq!(mission_frame_units(&s, Team::SLAM_UGV, &none), 0);
    }

    /// The rate offered is the highest of two significant digits that fits, and fits.
    #[test]
    fn the_fitting_rate_fits_and_is_the_highest_of_two_digits() {
        let s = sim_core::scenario::builtin("scenario-1").unwrap();
        let budget = RecordingBudget::default();
        let fits = |r: f64| {
            budget
                .check_mission(mission_frame_units(&s, Team::SLAM_UGV, &options(1800.0, r)))
                .is_ok()
        };
        let r = fitting_rate(125.0, fits).unwrap();
        assert!(fits(r), "{r}");
        // Two significant digits, and the next step up does not fit.
        assert!(format!("{r}").trim_start_matches("0.").len() <= 3, "{r}");
        let step = 10f64.powi(r.log10().floor() as i32 - 1);
        assert!(!fits(r + step), "{r} + {step}");
        assert_eq!(fitting_rate(10.0, fits), Some(10.0), "10 Hz fits as it is");
        assert_eq!(fitting_rate(10.0, |_| false), None);
        let e = with_fitting_rate(DomainError::invalid("frame_rate_hz", "too much"), Some(0.5));
        assert!(e.to_string().ends_with("frame_rate_hz ≤ 0.5 fits"), "{e}");
    }

    #[test]
    fn a_large_arena_counts_its_grid() {
        let mut s = sim_core::scenario::builtin("scenario-1").unwrap();
        s.arena.size = [200.0, 200.0];
        let n = OccupancyGrid::for_arena(&s.arena).n() as u64;
        assert!(n > 1_000, "{n}");
        let units = mission_frame_units(&s, Team::SLAM_UGV, &options(600.0, 10.0));
        assert_eq!(units, 6_001 + 601 * (n * n).div_ceil(GRID_CELLS_PER_FRAME));
        assert!(RecordingBudget::default().check_mission(units).is_err());
    }
}

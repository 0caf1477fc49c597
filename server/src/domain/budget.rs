//! The recording budget: how much a mission may record, checked when a request is planned
//! (before anything is queued), so that no accepted mission can hold or store an unbounded
//! recording.
//!
//! A mission records one frame every `1 / frame_rate_hz` simulated seconds up to its
//! `time_limit_s`; a SLAM or explorer mission adds its occupancy grid to every 10th frame,
//! whose size grows with the square of the arena's side (the built-in arena's SLAM grid
//! is 20 × 20 cells; a 200 m arena's is 1,026 × 1,026, about 4 MB per snapshot). A large
//! grid (at least [`sim_core::mission::PATCH_MIN_CELLS`] cells) goes with every
//! [`sim_core::mission::LARGE_GRID_EVERY`]-th frame instead, whole on every
//! [`sim_core::mission::keyframe_every`]-th of those and otherwise as at most
//! [`sim_core::mission::PATCH_MAX_TILES`] changed tiles. The budget is therefore counted
//! in **frame units**: one recorded frame, or [`GRID_CELLS_PER_FRAME`] cells of a grid
//! (about the bytes of one frame). A mission's count is its upper bound (it may end
//! earlier), so the check never depends on how the simulation goes.
//!
//! **Memory.** A worker's peak memory is its process's own (the binary, the runtime, the
//! store's pool: [`WORKER_BASE_BYTES`]) plus, for each mission it simulates at once,
//! [`mission_memory_bytes`]: the world (a fixed part and a part per object), each ground
//! robot's map at its bytes per cell, and the recording it holds (one chunk of frames of
//! its robots, the grids of that chunk, the recorder's copy of a large grid, and the
//! compressed recording so far). The budget check refuses, before anything is queued, a
//! mission whose bound exceeds `--max-mission-memory-mb`, naming the field that
//! contributes most; so with `--workers W` a worker node stays below
//! `WORKER_BASE_BYTES + W × --max-mission-memory-mb`.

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
/// Default `--max-frames-per-mission`: the longest mission (6 h) of a drone team at the
/// default 10 Hz (216,001 frames), or an hour of an explorer on a 64 × 64 m site with its
/// grid (about 290,000), fits; 3,600 s at 125 Hz (450,001 frames) does not.
pub const DEFAULT_MAX_FRAMES_PER_MISSION: u64 = 400_000;
/// Default `--max-frames-per-batch`: a batch of the largest size (10,000 missions) at the
/// default 600 s and 10 Hz fits whatever its teams.
pub const DEFAULT_MAX_FRAMES_PER_BATCH: u64 = 100_000_000;

/// The per-mission and per-batch bounds, in frame units, and one mission's memory bound
/// (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordingBudget {
    /// Most frame units one mission may record (`--max-frames-per-mission`).
    pub per_mission: u64,
    /// Most frame units all the missions of one batch may record together
    /// (`--max-frames-per-batch`).
    pub per_batch: u64,
    /// Most bytes one mission's memory bound may reach (`--max-mission-memory-mb`).
    pub memory_per_mission: u64,
}

impl Default for RecordingBudget {
    fn default() -> Self {
        Self {
            per_mission: DEFAULT_MAX_FRAMES_PER_MISSION,
            per_batch: DEFAULT_MAX_FRAMES_PER_BATCH,
            memory_per_mission: DEFAULT_MAX_MISSION_MEMORY_MB << 20,
        }
    }
}

impl RecordingBudget {
    /// No bound at all (a headless run that keeps no recording and may use the machine).
    pub const UNBOUNDED: Self = Self {
        per_mission: u64::MAX,
        per_batch: u64::MAX,
        memory_per_mission: u64::MAX,
    };

    /// 422 when one mission's memory bound exceeds the budget, naming what contributes
    /// most: `frame_rate_hz` (the recording), `explorer.cell_m` (an explorer's maps) or
    /// `scenario` (its objects, or the SLAM grid of its arena).
    pub fn check_memory(&self, m: MissionMemory, team: Team) -> Result<(), DomainError> {
        let total = m.total();
        if total <= self.memory_per_mission {
            return Ok(());
        }
        let field = if m.recording >= m.maps && m.recording >= m.world {
            "frame_rate_hz"
        } else if m.maps >= m.world && team.ugv_controller == sim_core::UgvController::Explorer {
            "explorer.cell_m"
        } else {
            "scenario"
        };
        Err(DomainError::invalid(
            field,
            format!(
                "this mission may need up to {} MB of memory (world {} MB, maps {} MB, \
                 recording {} MB), beyond this server's {} MB per mission \
                 (--max-mission-memory-mb); lower {field} or time_limit_s, or use a smaller site",
                total.div_ceil(1 << 20),
                m.world.div_ceil(1 << 20),
                m.maps.div_ceil(1 << 20),
                m.recording.div_ceil(1 << 20),
                self.memory_per_mission >> 20
            ),
        ))
    }
}

/// Cells of the grid a team's ground robots map (robot 0's, which the frames carry),
/// and its bytes per cell in memory per robot; `None` for the drone-guided robot.
fn grid_of(scenario: &Scenario, team: Team, options: &CommonOptions) -> Option<(u64, u64)> {
    match team.ugv_controller {
        sim_core::UgvController::Explorer => {
            // The explorer's grid at its own cell size (robot 0's).
            let n = sim_core::ugv::explorer::ExplorerMap::new(
                scenario.arena.bounds(),
                options.explorer.cell_m,
                0.0,
            )
            .size() as u64;
            Some((n * n, EXPLORER_BYTES_PER_CELL))
        }
        sim_core::UgvController::Slam => {
            let n = OccupancyGrid::for_arena(&scenario.arena).n() as u64;
            Some((n * n, SLAM_BYTES_PER_CELL))
        }
        sim_core::UgvController::DroneGuided => None,
    }
}

/// Frames (one at t = 0, then one per `1 / frame_rate_hz` up to the time limit) and the
/// frame units of their grids; none at all for a mission recording none (`frame_rate_hz`
/// 0).
fn frames_and_grid_units(scenario: &Scenario, team: Team, options: &CommonOptions) -> (u64, u64) {
    if options.frame_rate_hz == 0.0 {
        return (0, 0);
    }
    use sim_core::mission::{
        LARGE_GRID_EVERY, PATCH_MAX_TILES, PATCH_MIN_CELLS, TILE, keyframe_every,
    };
    let frames = (options.time_limit_s * options.frame_rate_hz)
        .ceil()
        .max(0.0) as u64
        + 1;
    let grid = match grid_of(scenario, team, options) {
        None => 0,
        Some((cells, _)) if cells < PATCH_MIN_CELLS as u64 => {
            frames.div_ceil(FRAMES_PER_GRID) * cells.div_ceil(GRID_CELLS_PER_FRAME)
        }
        Some((cells, _)) => {
            let grids = frames.div_ceil(LARGE_GRID_EVERY);
            let keys = grids.div_ceil(keyframe_every(cells));
            let patch = cells.min((PATCH_MAX_TILES * TILE * TILE) as u64);
            keys * cells.div_ceil(GRID_CELLS_PER_FRAME)
                + (grids - keys) * patch.div_ceil(GRID_CELLS_PER_FRAME)
        }
    };
    (frames, grid)
}

/// Frame units a mission of `team` in `scenario` with `options` records at most: its
/// frames (a frame of a team of more than two robots counts once per two robots,
/// rounded up) and, for SLAM and explorer teams, the share of their grids (module docs).
pub fn mission_frame_units(scenario: &Scenario, team: Team, options: &CommonOptions) -> u64 {
    let (frames, grid) = frames_and_grid_units(scenario, team, options);
    // A frame of a team of more than two robots counts once per two robots.
    let units = frames.saturating_mul((team.robots() as u64).div_ceil(2).max(1));
    units.saturating_add(grid)
}

/// Memory of a process that runs missions, beside the missions themselves: the binary,
/// the async runtime, the store's connections and caches (bytes; measured by
/// `docs/benchmarks.md#site-scale` as the peak of the smallest missions).
pub const WORKER_BASE_BYTES: u64 = 32 << 20;
/// A mission's world beside its objects: rapier's sets and pipelines, the robots, the
/// cameras' buffers (bytes).
pub const WORLD_BASE_BYTES: u64 = 8 << 20;
/// Per obstacle or victim: its collider and convex shape in rapier, its solid in the
/// sensors' scene and its entries in the sensors' spatial index (bytes).
pub const BYTES_PER_OBJECT: u64 = 16 << 10;
/// An explorer's map and planner per cell of its grid: log-odds (4), five cell flags
/// (5), inflation count (2), and the frontier search's buffers (wavefront cost, parent,
/// labels, stack, sizes, sorted lists: 76), plus slack (bytes).
pub const EXPLORER_BYTES_PER_CELL: u64 = 96;
/// The SLAM robot's grid per cell: the `f32` value and its planner's buffers (bytes).
pub const SLAM_BYTES_PER_CELL: u64 = 16;
/// A recorded frame in memory per robot (poses, states, targets), upper bound (bytes).
pub const FRAME_BYTES_PER_ROBOT: u64 = 512;
/// A grid cell in a recorded frame: its `f32` value and the explorer's seen byte.
pub const GRID_FRAME_BYTES_PER_CELL: u64 = 5;
/// The compressed recording so far, per frame unit (a measured envelope, not a
/// guarantee: recordings compress 5–30×; docs/benchmarks.md#site-scale).
pub const COMPRESSED_BYTES_PER_UNIT: u64 = 100;
/// Frames a worker holds before encoding them (the store's chunk).
const CHUNK_FRAMES: u64 = 500;

/// What one mission's memory bound is made of, bytes ([`mission_memory_bytes`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MissionMemory {
    /// The world: [`WORLD_BASE_BYTES`] + objects × [`BYTES_PER_OBJECT`].
    pub world: u64,
    /// The ground robots' maps: robots × cells × bytes per cell.
    pub maps: u64,
    /// The recording held: a chunk of frames, the grids of that chunk, the recorder's
    /// copy of a large grid and the compressed recording so far.
    pub recording: u64,
}

impl MissionMemory {
    /// The bound, bytes.
    pub fn total(&self) -> u64 {
        self.world
            .saturating_add(self.maps)
            .saturating_add(self.recording)
    }
}

/// The upper bound of one mission's memory in a worker (module docs): world + maps +
/// recording, each as [`MissionMemory`] says.
pub fn mission_memory_bytes(
    scenario: &Scenario,
    team: Team,
    options: &CommonOptions,
) -> MissionMemory {
    use sim_core::mission::{LARGE_GRID_EVERY, PATCH_MAX_TILES, PATCH_MIN_CELLS, TILE};
    let objects = (scenario.obstacles.len() + scenario.victims.len()) as u64;
    let world = WORLD_BASE_BYTES.saturating_add(objects.saturating_mul(BYTES_PER_OBJECT));
    let ugvs = u64::from(team.ugvs);
    let (frames, grid_units) = frames_and_grid_units(scenario, team, options);
    let held = frames.min(CHUNK_FRAMES);
    let mut recording = held * team.robots() as u64 * FRAME_BYTES_PER_ROBOT;
    let mut maps = 0;
    if let Some((cells, per_cell)) = grid_of(scenario, team, options) {
        maps = ugvs.saturating_mul(cells).saturating_mul(per_cell);
        let whole = cells.saturating_mul(GRID_FRAME_BYTES_PER_CELL);
        let grids_held = if cells < PATCH_MIN_CELLS as u64 {
            held.div_ceil(FRAMES_PER_GRID) * whole
        } else {
            // two key frames at most in a chunk, the recorder's copy, the grid being
            // built, and the chunk's patches
            let patch =
                cells.min((PATCH_MAX_TILES * TILE * TILE) as u64) * GRID_FRAME_BYTES_PER_CELL;
            4 * whole + held.div_ceil(LARGE_GRID_EVERY) * patch
        };
        recording = recording.saturating_add(grids_held);
    }
    let units = frames
        .saturating_mul((team.robots() as u64).div_ceil(2).max(1))
        .saturating_add(grid_units);
    recording = recording.saturating_add(units.saturating_mul(COMPRESSED_BYTES_PER_UNIT));
    MissionMemory {
        world,
        maps,
        recording,
    }
}

/// Default `--max-mission-memory-mb`: a mission of any team on a 64 × 64 m site at the
/// study's clutter, recorded at the default rate for an hour, fits.
pub const DEFAULT_MAX_MISSION_MEMORY_MB: u64 = 1024;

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
                .check_mission(mission_frame_units(&s, Team::SLAM_UGV, &options(3600.0, r)))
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
    fn a_large_arena_counts_its_grid_as_key_frames_and_patches() {
        let mut s = sim_core::scenario::builtin("scenario-1").unwrap();
        s.arena.size = [200.0, 200.0];
        let n = OccupancyGrid::for_arena(&s.arena).n() as u64;
        assert!(n > 1_000, "{n}");
        let units = mission_frame_units(&s, Team::SLAM_UGV, &options(600.0, 10.0));
        // 121 grid frames (every 50th of 6,001), a key frame every 65th: 2 whole grids
        // and 119 patches of at most 16,384 cells.
        let whole = (n * n).div_ceil(GRID_CELLS_PER_FRAME);
        assert_eq!(sim_core::mission::keyframe_every(n * n), 65);
        assert_eq!(units, 6_001 + 2 * whole + 119 * 164);
        assert!(RecordingBudget::default().check_mission(units).is_ok());
        let six_hours = mission_frame_units(&s, Team::SLAM_UGV, &options(21_600.0, 10.0));
        let e = RecordingBudget::default()
            .check_mission(six_hours)
            .unwrap_err();
        assert_eq!(e.field(), Some("frame_rate_hz"));
    }

    /// The memory bound is the stated formula, and a mission over the budget is refused
    /// naming the field that contributes most.
    #[test]
    fn the_memory_bound_follows_its_formula_and_refuses_naming_the_field() {
        let mut s = sim_core::scenario::builtin("scenario-1").unwrap();
        let objects = (s.obstacles.len() + s.victims.len()) as u64;
        let m = mission_memory_bytes(&s, Team::UAV_UGV, &options(600.0, 10.0));
        assert_eq!(m.world, WORLD_BASE_BYTES + objects * BYTES_PER_OBJECT);
        assert_eq!(m.maps, 0);
        assert_eq!(
            m.recording,
            500 * 2 * FRAME_BYTES_PER_ROBOT + 6_001 * COMPRESSED_BYTES_PER_UNIT
        );
        let e = mission_memory_bytes(&s, Team::EXPLORER_UGV, &options(600.0, 10.0));
        assert_eq!(e.maps, 80 * 80 * EXPLORER_BYTES_PER_CELL);
        // The explorer with drones keeps each ground robot's map too (and records the
        // UAV): one map per explorer, with drones or without.
        let d = mission_memory_bytes(&s, Team::UAV_EXPLORER_UGV, &options(600.0, 10.0));
        assert_eq!(d.maps, e.maps);
        assert!(d.recording > e.recording, "{d:?} against {e:?}");
        let two = mission_memory_bytes(
            &s,
            "2uav_explorer_2ugv".parse().unwrap(),
            &options(600.0, 10.0),
        );
        assert_eq!(two.maps, 2 * e.maps);
        // A 64 × 64 m site: every team of one robot each fits the default.
        s.arena.size = [64.0, 64.0];
        s.arena.center = [32.0, 32.0];
        let budget = RecordingBudget::default();
        for team in [Team::UAV_UGV, Team::SLAM_UGV, Team::EXPLORER_UGV] {
            let m = mission_memory_bytes(&s, team, &options(3600.0, 10.0));
            assert!(budget.check_memory(m, team).is_ok(), "{team:?}: {m:?}");
        }
        // A small budget refuses the explorer's map by its cell size, a long fast
        // recording by its rate.
        let small = RecordingBudget {
            memory_per_mission: 64 << 20,
            ..RecordingBudget::default()
        };
        let m = mission_memory_bytes(&s, Team::EXPLORER_UGV, &options(600.0, 1.0));
        let err = small.check_memory(m, Team::EXPLORER_UGV).unwrap_err();
        assert_eq!(err.field(), Some("explorer.cell_m"), "{err}");
        assert!(err.to_string().contains("--max-mission-memory-mb"), "{err}");
        let m = mission_memory_bytes(&s, Team::UAV_UGV, &options(21_600.0, 100.0));
        let err = small.check_memory(m, Team::UAV_UGV).unwrap_err();
        assert_eq!(err.field(), Some("frame_rate_hz"), "{err}");
    }
}

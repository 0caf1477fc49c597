//! What selects a run besides the scenario (SPEC §1, §4, §5): the team, the detector, the
//! UGV's start rule, the radio model, and the strong-baseline options beside the study's
//! protocol. CONTRACT: these serde shapes are the JSON the API takes and stores.

use serde::{Deserialize, Serialize};

use super::MissionError;

/// Which team runs the mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Team {
    /// Quadrotor search + drone-guided ground robot.
    UavUgv,
    /// Ground robot alone with occupancy-grid SLAM sweep and revisit.
    SlamUgv,
}

/// UAV victim detector (SPEC §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Detector {
    /// Every pixel, connected blobs, centroid projected to the ground (default).
    #[default]
    Frame,
    /// The study's description: only the centre pixel.
    CenterPixel,
    /// The reference code's oracle: true positions of all unreported victims on any hit.
    Supervisor,
}

/// When the drone-guided UGV sets off (SPEC §5.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UgvStart {
    /// As soon as the first coordinate arrives (default).
    #[default]
    OnReport,
    /// Only after the UAV has finished its coverage path (the study's protocol).
    AfterSearch,
}

/// How a ground robot finds its way to a target (either team).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UgvPlanner {
    /// The study's: drive straight at the target, blind detours on a front reading (and, for
    /// the SLAM robot, the grid path check's detours). SPEC §5.
    #[default]
    Reference,
    /// An improvement: A* over the robot's own occupancy grid from its IR readings with
    /// its footprint inflated, replanning when a cell on the path turns occupied, giving
    /// up a target it cannot reach within a bounded effort (see `ugv/planner.rs`).
    GridAstar,
}

/// Where the SLAM robot believes a spotted victim is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Spotting {
    /// The study's: 0.15 m ahead of the robot when the window turns green. SPEC §5.2.
    #[default]
    Reference,
    /// An improvement: from the green pixels' bearing and the ground-plane intersection of
    /// their lowest row in the front camera's image, so one victim is stored once.
    Ranged,
}

/// In which order known victims are visited (both teams).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VisitOrder {
    /// The study's: first come, first served (drone-guided), storage order (SLAM).
    #[default]
    Fifo,
    /// An improvement: greedy nearest-first over the known, unvisited victims.
    Nearest,
}

macro_rules! snake_enum {
    ($t:ty { $($v:ident => $s:literal),+ $(,)? }) => {
        impl $t {
            /// Every value, in declaration order.
            pub const ALL: &'static [$t] = &[$(<$t>::$v),+];
            /// The snake_case name used in the API and CLI.
            pub fn as_str(self) -> &'static str {
                match self { $(<$t>::$v => $s),+ }
            }
        }
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
        impl std::str::FromStr for $t {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                match s {
                    $($s => Ok(<$t>::$v),)+
                    _ => Err(format!(
                        "unknown value '{s}', expected one of: {}",
                        [$($s),+].join(", ")
                    )),
                }
            }
        }
    };
}
snake_enum!(Team { UavUgv => "uav_ugv", SlamUgv => "slam_ugv" });
snake_enum!(Detector { Frame => "frame", CenterPixel => "center_pixel", Supervisor => "supervisor" });
snake_enum!(UgvStart { OnReport => "on_report", AfterSearch => "after_search" });
snake_enum!(UgvPlanner { Reference => "reference", GridAstar => "grid_astar" });
snake_enum!(Spotting { Reference => "reference", Ranged => "ranged" });
snake_enum!(VisitOrder { Fifo => "fifo", Nearest => "nearest" });

/// Radio link model (SPEC §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RadioOptions {
    /// Maximum range, m; `None` = unlimited.
    pub range_m: Option<f64>,
    /// Delivery latency in physics steps (default 1).
    pub latency_steps: u32,
    /// Probability in [0, 1] that a message is lost.
    pub loss: f64,
}

impl Default for RadioOptions {
    fn default() -> Self {
        Self {
            range_m: None,
            latency_steps: 1,
            loss: 0.0,
        }
    }
}

/// Default of [`MissionOptions::approach_limit_m`], m.
pub const DEFAULT_APPROACH_LIMIT_M: f64 = 1.0;
/// Default of [`MissionOptions::avoid_timeout_s`], s.
pub const DEFAULT_AVOID_TIMEOUT_S: f64 = 8.0;

/// Everything that selects a run besides the scenario. Same scenario + options → same result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MissionOptions {
    /// Which team.
    pub team: Team,
    /// UAV detector.
    pub detector: Detector,
    /// When the drone-guided UGV leaves.
    pub ugv_start: UgvStart,
    /// Seed of every random choice and noise source.
    pub seed: u64,
    /// Seeded sensor noise (GPS, IMU, gyro, IR, compass) on.
    pub noise: bool,
    /// Simulated-time limit, s (default 600).
    pub time_limit_s: f64,
    /// Rate of recorded frames, Hz (default 10).
    pub frame_rate_hz: f64,
    /// Radio link model.
    pub radio: RadioOptions,
    /// How the UGV finds its way (default: the study's `reference`).
    pub ugv_planner: UgvPlanner,
    /// Where the SLAM robot places a spotted victim (default: the study's `reference`).
    pub spotting: Spotting,
    /// Order of victim visits, both teams (default: the study's `fifo`).
    pub visit_order: VisitOrder,
    /// The SLAM robot's APPROACH gives up after driving this far, m; `None`: no limit, as
    /// in the reference (which can drive into a wall when ALIGN stopped a few degrees
    /// off). Default 1.0 m, an improvement: three times the stand-off plus the spot
    /// distance.
    pub approach_limit_m: Option<f64>,
    /// A blind detour (AVOID_OBSTACLE) not reached within this many seconds is given up,
    /// s; `None`: no timeout, as in the reference (which can hang on a detour point
    /// inside a rock). Default 8 s, an improvement: four times what 0.3 m takes.
    pub avoid_timeout_s: Option<f64>,
}

impl Default for MissionOptions {
    fn default() -> Self {
        Self {
            team: Team::UavUgv,
            detector: Detector::Frame,
            ugv_start: UgvStart::OnReport,
            seed: 0,
            noise: false,
            time_limit_s: 600.0,
            frame_rate_hz: 10.0,
            radio: RadioOptions::default(),
            ugv_planner: UgvPlanner::Reference,
            spotting: Spotting::Reference,
            visit_order: VisitOrder::Fifo,
            approach_limit_m: Some(DEFAULT_APPROACH_LIMIT_M),
            avoid_timeout_s: Some(DEFAULT_AVOID_TIMEOUT_S),
        }
    }
}

impl MissionOptions {
    /// The one validator of mission options (the server maps its errors to field paths):
    /// `Err(MissionError::Option(field, message))` naming the first bad field.
    pub fn validate(&self) -> Result<(), MissionError> {
        let bad = |field: &str, msg: String| Err(MissionError::Option(field.into(), msg));
        if !(self.time_limit_s.is_finite()
            && self.time_limit_s > 0.0
            && self.time_limit_s <= MAX_TIME_LIMIT_S)
        {
            return bad(
                "time_limit_s",
                format!("must be a finite number > 0 and at most {MAX_TIME_LIMIT_S} s"),
            );
        }
        let max_rate = 1.0 / crate::STEP_S;
        if !(self.frame_rate_hz.is_finite()
            && self.frame_rate_hz > 0.0
            && self.frame_rate_hz <= max_rate)
        {
            return bad(
                "frame_rate_hz",
                format!("must be > 0 and at most {max_rate} (one frame per step)"),
            );
        }
        crate::radio::check_options(&self.radio).map_err(|(f, m)| MissionError::Option(f, m))?;
        if let Some(m) = self.approach_limit_m
            && !(m.is_finite() && m > 0.0 && m <= MAX_LIMIT_M)
        {
            return bad(
                "approach_limit_m",
                format!(
                    "must be a finite number > 0 and at most {MAX_LIMIT_M}, or null (no limit)"
                ),
            );
        }
        if let Some(s) = self.avoid_timeout_s
            && !(s.is_finite() && s > 0.0 && s <= MAX_AVOID_TIMEOUT_S)
        {
            return bad(
                "avoid_timeout_s",
                format!(
                    "must be a finite number > 0 and at most {MAX_AVOID_TIMEOUT_S}, or null (no timeout)"
                ),
            );
        }
        Ok(())
    }
}

impl MissionOptions {
    /// The name of the protocol beside the study's: `reference`, or the improvements that
    /// are on, joined by `+` (`grid_astar+ranged+nearest`).
    pub fn protocol_name(&self) -> String {
        let mut on = Vec::new();
        if self.ugv_planner != UgvPlanner::Reference {
            on.push(self.ugv_planner.as_str());
        }
        if self.spotting != Spotting::Reference {
            on.push(self.spotting.as_str());
        }
        if self.visit_order != VisitOrder::Fifo {
            on.push(self.visit_order.as_str());
        }
        if on.is_empty() {
            "reference".into()
        } else {
            on.join("+")
        }
    }
}

/// The cases of one team that `sar bench` and `cargo bench -p sim-core` both measure:
/// every detector (the drone team's) with the study's protocol, then the default detector
/// with each improvement that applies alone, and all of them together.
pub fn benchmark_cases(team: Team) -> Vec<MissionOptions> {
    let base = MissionOptions {
        team,
        ..MissionOptions::default()
    };
    let detectors: &[Detector] = match team {
        Team::UavUgv => Detector::ALL,
        Team::SlamUgv => &[Detector::Frame],
    };
    let mut out: Vec<MissionOptions> = detectors
        .iter()
        .map(|&detector| MissionOptions {
            detector,
            ..base.clone()
        })
        .collect();
    out.push(MissionOptions {
        ugv_planner: UgvPlanner::GridAstar,
        ..base.clone()
    });
    if team == Team::SlamUgv {
        out.push(MissionOptions {
            spotting: Spotting::Ranged,
            ..base.clone()
        });
    }
    out.push(MissionOptions {
        visit_order: VisitOrder::Nearest,
        ..base.clone()
    });
    out.push(MissionOptions {
        ugv_planner: UgvPlanner::GridAstar,
        spotting: if team == Team::SlamUgv {
            Spotting::Ranged
        } else {
            Spotting::Reference
        },
        visit_order: VisitOrder::Nearest,
        ..base
    });
    out
}

/// Longest `time_limit_s`, s: one simulated hour, ten times the study's default (longer
/// runs are almost surely a typo, and would tie up a service's worker).
pub const MAX_TIME_LIMIT_S: f64 = 3600.0;
/// Largest `approach_limit_m`, m (the largest arena side).
pub const MAX_LIMIT_M: f64 = crate::scenario::MAX_ARENA_SIDE;
/// Largest `avoid_timeout_s`, s.
pub const MAX_AVOID_TIMEOUT_S: f64 = 3600.0;

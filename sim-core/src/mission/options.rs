//! What selects a run besides the scenario (docs/model.md §3.4, §5, §6): the team, the
//! detector, the UGV's start rule, the radio model, and the strong-baseline options beside
//! the study's protocol. CONTRACT: these serde shapes are the JSON the API takes and
//! stores.

use serde::{Deserialize, Serialize};

use super::MissionError;
pub use crate::detection::Detector;
pub use crate::radio::RadioOptions;
pub use crate::scenario::{MAX_UAVS, MAX_UGVS};
pub use crate::uav::endurance::{Battery, Endurance};
pub use crate::ugv::explorer::{ExplorerOptions, ExplorerVisit};
pub use crate::ugv::planner::UgvPlanner;
pub use crate::ugv::{
    DEFAULT_APPROACH_LIMIT_M, DEFAULT_AVOID_TIMEOUT_S, Spotting, UgvStart, VisitOrder,
};

/// What a team's ground robots run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UgvController {
    /// Drive to the victims the UAVs radio (docs/model.md §5.5); with several ground robots, agree
    /// who goes where over the radio (`claims.rs`).
    DroneGuided,
    /// Occupancy-grid SLAM sweep and revisit (docs/model.md §5.6); with several ground robots, each
    /// sweeps its own strip of the scan lanes.
    Slam,
    /// Not the study's: a strong ground-only baseline on the same hardware — frontier
    /// exploration on a "seen floor" layer, whole-image victim detection with fused
    /// ground-plane estimates, and a travel-minimising rescue order (`ugv/explorer/`,
    /// options [`ExplorerOptions`], docs/baselines.md). Alone (`uavs: 0`), or with UAVs
    /// whose reports it drives to while exploring on its own (docs/model.md §5.8).
    Explorer,
}

/// Which team runs the mission: how many UAVs and UGVs, and what the UGVs run.
///
/// The study's two teams keep their names: `uav_ugv` (one UAV, one drone-guided UGV) and
/// `slam_ugv` (one SLAM UGV alone). Other compositions are named `{k}uav_{m}ugv`
/// (drone-guided) and `slam_{m}ugv`: `2uav_1ugv`, `1uav_2ugv`, `slam_2ugv`; the explorer
/// teams `explorer_ugv`, `explorer_{m}ugv` alone and `uav_explorer_ugv`,
/// `{k}uav_explorer_{m}ugv` with drones. In JSON a team
/// is its name, or an object `{"uavs": 2, "ugvs": 2, "ugv_controller": "drone_guided"}`
/// (`ugv_controller` may be left out: `drone_guided` with UAVs, `slam` without); it is
/// always written as its name.
///
/// ```
/// use sim_core::{Team, UgvController};
/// let t: Team = serde_json::from_str(r#"{"uavs": 2, "ugvs": 1}"#).unwrap();
/// assert_eq!(t.to_string(), "2uav_1ugv");
/// assert_eq!(t.ugv_controller, UgvController::DroneGuided);
/// assert_eq!("uav_ugv".parse::<Team>(), Ok(Team::UAV_UGV));
/// assert_eq!("1uav_1ugv".parse::<Team>(), Ok(Team::UAV_UGV));
/// assert_eq!(serde_json::to_string(&Team::SLAM_UGV).unwrap(), r#""slam_ugv""#);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Team {
    /// UAVs, 0–[`MAX_UAVS`] (0 with `slam`, at least 1 with `drone_guided`, any with
    /// `explorer`).
    pub uavs: u8,
    /// UGVs, 1–[`MAX_UGVS`].
    pub ugvs: u8,
    /// What the UGVs run.
    pub ugv_controller: UgvController,
}

/// Names of the explorer teams by `ugvs` (`explorer_ugv`, `explorer_2ugv`, …).
const EXPLORER_NAMES: [&str; 5] = [
    "",
    "explorer_ugv",
    "explorer_2ugv",
    "explorer_3ugv",
    "explorer_4ugv",
];

/// Names of the drone teams whose ground robots explore, by `[uavs][ugvs]` (`uavs` ≥ 1).
const DRONE_EXPLORER_NAMES: [[&str; 5]; 5] = [
    ["", "", "", "", ""],
    [
        "",
        "uav_explorer_ugv",
        "1uav_explorer_2ugv",
        "1uav_explorer_3ugv",
        "1uav_explorer_4ugv",
    ],
    [
        "",
        "2uav_explorer_1ugv",
        "2uav_explorer_2ugv",
        "2uav_explorer_3ugv",
        "2uav_explorer_4ugv",
    ],
    [
        "",
        "3uav_explorer_1ugv",
        "3uav_explorer_2ugv",
        "3uav_explorer_3ugv",
        "3uav_explorer_4ugv",
    ],
    [
        "",
        "4uav_explorer_1ugv",
        "4uav_explorer_2ugv",
        "4uav_explorer_3ugv",
        "4uav_explorer_4ugv",
    ],
];

/// Team names by `[uavs][ugvs]` (drone-guided with UAVs, SLAM without).
const TEAM_NAMES: [[&str; 5]; 5] = [
    ["", "slam_ugv", "slam_2ugv", "slam_3ugv", "slam_4ugv"],
    ["", "uav_ugv", "1uav_2ugv", "1uav_3ugv", "1uav_4ugv"],
    ["", "2uav_1ugv", "2uav_2ugv", "2uav_3ugv", "2uav_4ugv"],
    ["", "3uav_1ugv", "3uav_2ugv", "3uav_3ugv", "3uav_4ugv"],
    ["", "4uav_1ugv", "4uav_2ugv", "4uav_3ugv", "4uav_4ugv"],
];

impl Team {
    /// The study's drone-assisted team: one UAV, one drone-guided UGV.
    pub const UAV_UGV: Team = Team {
        uavs: 1,
        ugvs: 1,
        ugv_controller: UgvController::DroneGuided,
    };
    /// The study's baseline: one SLAM UGV alone.
    pub const SLAM_UGV: Team = Team {
        uavs: 0,
        ugvs: 1,
        ugv_controller: UgvController::Slam,
    };
    /// The study's two teams, drone team first.
    pub const ALL: &'static [Team] = &[Team::UAV_UGV, Team::SLAM_UGV];
    /// The strong ground-only baseline: one exploring ground robot alone (docs/model.md §5.7).
    pub const EXPLORER_UGV: Team = Team::explorer(1);
    /// One UAV and one exploring ground robot (docs/model.md §5.8): the explorer with the
    /// drone's reports.
    pub const UAV_EXPLORER_UGV: Team = Team::drone_explorer(1, 1);

    /// `ugvs` exploring ground robots alone (`explorer_ugv`, `explorer_2ugv`, …).
    pub const fn explorer(ugvs: u8) -> Team {
        Team {
            uavs: 0,
            ugvs,
            ugv_controller: UgvController::Explorer,
        }
    }

    /// `uavs` UAVs and `ugvs` exploring ground robots (`uav_explorer_ugv`,
    /// `2uav_explorer_1ugv`, …; with `uavs` 0 the explorer team alone).
    pub const fn drone_explorer(uavs: u8, ugvs: u8) -> Team {
        Team {
            uavs,
            ugvs,
            ugv_controller: UgvController::Explorer,
        }
    }

    /// Does this team have ground robots alone (either ground-only kind)?
    pub fn is_ground_only(self) -> bool {
        self.uavs == 0
    }

    /// `uavs` UAVs and `ugvs` UGVs, drone-guided with UAVs and SLAM without.
    pub const fn new(uavs: u8, ugvs: u8) -> Team {
        Team {
            uavs,
            ugvs,
            ugv_controller: if uavs > 0 {
                UgvController::DroneGuided
            } else {
                UgvController::Slam
            },
        }
    }

    /// Every valid composition: 0 + 1 … 0 + 4 (SLAM), then 1 + 1 … 4 + 4 (drone-guided).
    pub fn compositions() -> impl Iterator<Item = Team> {
        (0..=MAX_UAVS).flat_map(|k| (1..=MAX_UGVS).map(move |m| Team::new(k, m)))
    }

    /// Does this team fly drones (its UGVs drone-guided, or explorers with drones)? The
    /// drone team of a comparison, against a ground-only one ([`Team::is_ground_only`]).
    pub fn has_uavs(self) -> bool {
        self.uavs > 0
    }

    /// One robot of each kind at most: the study's own teams.
    pub fn is_single(self) -> bool {
        self.uavs <= 1 && self.ugvs == 1
    }

    /// Robots in the team.
    pub fn robots(self) -> usize {
        usize::from(self.uavs) + usize::from(self.ugvs)
    }

    /// `Err((field, message))` naming the first bad part (`team.uavs`, `team.ugvs`,
    /// `team.ugv_controller`).
    pub fn check(self) -> Result<(), (String, String)> {
        if self.uavs > MAX_UAVS {
            return Err(("team.uavs".into(), format!("must be 0–{MAX_UAVS}")));
        }
        if !(1..=MAX_UGVS).contains(&self.ugvs) {
            return Err(("team.ugvs".into(), format!("must be 1–{MAX_UGVS}")));
        }
        match (self.ugv_controller, self.uavs) {
            (UgvController::DroneGuided, 0) => Err((
                "team.ugv_controller".into(),
                "drone_guided needs at least one UAV (use slam or explorer for ground robots alone)"
                    .into(),
            )),
            (UgvController::Slam, k) if k > 0 => Err((
                "team.ugv_controller".into(),
                "slam is for ground robots alone (uavs: 0); with UAVs use drone_guided or explorer"
                    .into(),
            )),
            _ => Ok(()),
        }
    }

    /// The team's name (`uav_ugv`, `slam_ugv`, `2uav_1ugv`, `slam_2ugv`; `invalid_team`
    /// for a composition [`Team::check`] refuses).
    pub fn as_str(self) -> &'static str {
        if self.check().is_err() {
            return "invalid_team";
        }
        if self.ugv_controller == UgvController::Explorer {
            return match self.uavs {
                0 => EXPLORER_NAMES[usize::from(self.ugvs)],
                k => DRONE_EXPLORER_NAMES[usize::from(k)][usize::from(self.ugvs)],
            };
        }
        TEAM_NAMES[usize::from(self.uavs)][usize::from(self.ugvs)]
    }
}

impl std::fmt::Display for Team {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Team {
    type Err = String;
    /// A team name, `{k}uav_{m}ugv`, `slam_{m}ugv`, or `k+m` (drone-guided with UAVs).
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "unknown team '{s}', expected uav_ugv, slam_ugv, a composition such as \
                 2uav_1ugv or slam_2ugv, the explorer baseline explorer_ugv or \
                 explorer_2ugv, the drone team whose ground robots explore uav_explorer_ugv \
                 or 2uav_explorer_1ugv, or k+m (0–{MAX_UAVS} UAVs + 1–{MAX_UGVS} UGVs)"
            )
        };
        let digit = |d: &str| d.parse::<u8>().ok().filter(|_| d.len() == 1);
        let team = if let Some((k, m)) = s.split_once('+') {
            Team::new(digit(k).ok_or_else(bad)?, digit(m).ok_or_else(bad)?)
        } else if let Some(m) = s.strip_prefix("slam_").and_then(|r| r.strip_suffix("ugv")) {
            let m = if m.is_empty() { Some(1) } else { digit(m) };
            Team::new(0, m.ok_or_else(bad)?)
        } else if let Some(m) = s
            .strip_prefix("explorer_")
            .and_then(|r| r.strip_suffix("ugv"))
        {
            let m = if m.is_empty() { Some(1) } else { digit(m) };
            Team::explorer(m.ok_or_else(bad)?)
        } else if s == "uav_ugv" {
            Team::UAV_UGV
        } else if s == "uav_explorer_ugv" {
            Team::UAV_EXPLORER_UGV
        } else if let Some((k, m)) = s
            .strip_suffix("ugv")
            .and_then(|r| r.split_once("uav_explorer_"))
        {
            let k = digit(k).filter(|&k| k > 0).ok_or_else(bad)?;
            Team::drone_explorer(k, digit(m).ok_or_else(bad)?)
        } else {
            let (k, m) = s
                .strip_suffix("ugv")
                .and_then(|r| r.split_once("uav_"))
                .ok_or_else(bad)?;
            let k = digit(k).filter(|&k| k > 0).ok_or_else(bad)?;
            Team::new(k, digit(m).ok_or_else(bad)?)
        };
        team.check().map_err(|(f, m)| format!("{s}: {f} {m}"))?;
        Ok(team)
    }
}

impl Serialize for Team {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for Team {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Team;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "a team name (uav_ugv, slam_ugv, explorer_ugv, 2uav_1ugv, …) or {\"uavs\", \"ugvs\", \"ugv_controller\"}",
                )
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Team, E> {
                v.parse().map_err(E::custom)
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Team, A::Error> {
                use serde::de::Error;
                let (mut uavs, mut ugvs, mut controller) = (None, None, None);
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "uavs" => uavs = Some(map.next_value::<u8>()?),
                        "ugvs" => ugvs = Some(map.next_value::<u8>()?),
                        "ugv_controller" => controller = Some(map.next_value::<UgvController>()?),
                        other => {
                            return Err(A::Error::unknown_field(
                                other,
                                &["uavs", "ugvs", "ugv_controller"],
                            ));
                        }
                    }
                }
                let ugvs = ugvs.ok_or_else(|| A::Error::missing_field("ugvs"))?;
                let uavs = uavs.ok_or_else(|| A::Error::missing_field("uavs"))?;
                let mut team = Team::new(uavs, ugvs);
                if let Some(c) = controller {
                    team.ugv_controller = c;
                }
                Ok(team)
            }
        }
        d.deserialize_any(V)
    }
}

snake_enum!(UgvController { DroneGuided => "drone_guided", Slam => "slam", Explorer => "explorer" });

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
    /// Which sensor-noise sources act when `noise` is on (default all; `sensor_noise.rs`).
    pub sensor_noise: super::SensorNoise,
    /// Field noise beyond the sensors' (track speed errors, UAV gusts), each acting only
    /// with `noise` on (`disturbance.rs`). Default none: the study's models.
    pub field_noise: super::FieldNoise,
    /// Simulated-time limit, s (default 600).
    pub time_limit_s: f64,
    /// Rate of recorded frames, Hz (default 10); 0 records none (the outcome, events
    /// and figures are the same: frames only observe).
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
    /// SLAM teams of several ground robots: each robot radios the victims it stores, and
    /// a robot does not store (so does not revisit) a victim a teammate has reported
    /// (`claims.rs`). Default on; off, each robot keeps to its own sightings. Read by no
    /// team of one ground robot.
    pub share_sightings: bool,
    /// The `explorer` controller's parameters (read by no other team; defaults documented
    /// on [`ExplorerOptions`] and in `docs/baselines.md`).
    pub explorer: ExplorerOptions,
    /// The UAVs' batteries (default the Mavic 2 Pro's: 31 min, a 20 % reserve, a 120 s
    /// swap; `"none"`: unlimited, the study's model). Read by teams with UAVs only; the
    /// study's flights of about 71 s never reach it (docs/model.md §3.5).
    pub endurance: Endurance,
    /// How the UAVs follow their coverage paths (default: the study's `reference` law,
    /// which passes each waypoint; `lane`, an improvement, holds the lane: `uav.rs`,
    /// docs/model.md §3.3). Read by teams with UAVs only.
    pub uav_flight: crate::uav::UavFlight,
}

impl Default for MissionOptions {
    fn default() -> Self {
        Self {
            team: Team::UAV_UGV,
            detector: Detector::Frame,
            ugv_start: UgvStart::OnReport,
            seed: 0,
            noise: false,
            sensor_noise: super::SensorNoise::ALL,
            field_noise: super::FieldNoise::NONE,
            time_limit_s: 600.0,
            frame_rate_hz: 10.0,
            radio: RadioOptions::default(),
            ugv_planner: UgvPlanner::Reference,
            spotting: Spotting::Reference,
            visit_order: VisitOrder::Fifo,
            approach_limit_m: Some(DEFAULT_APPROACH_LIMIT_M),
            avoid_timeout_s: Some(DEFAULT_AVOID_TIMEOUT_S),
            share_sightings: true,
            explorer: ExplorerOptions::default(),
            endurance: Endurance::default(),
            uav_flight: crate::uav::UavFlight::Reference,
        }
    }
}

impl MissionOptions {
    /// The one validator of mission options (the server maps its errors to field paths):
    /// `Err(MissionError::Option(field, message))` naming the first bad field.
    pub fn validate(&self) -> Result<(), MissionError> {
        let bad = |field: &str, msg: String| Err(MissionError::Option(field.into(), msg));
        self.team
            .check()
            .map_err(|(f, m)| MissionError::Option(f, m))?;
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
            && self.frame_rate_hz >= 0.0
            && self.frame_rate_hz <= max_rate)
        {
            return bad(
                "frame_rate_hz",
                format!("must be 0 (record none) to {max_rate} (one frame per step)"),
            );
        }
        crate::radio::check_options(&self.radio).map_err(|(f, m)| MissionError::Option(f, m))?;
        self.explorer
            .check()
            .map_err(|(f, m)| MissionError::Option(f, m))?;
        self.endurance
            .check()
            .map_err(|(f, m)| MissionError::Option(f, m))?;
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
    /// are on, joined by `+` (`grid_astar+ranged+nearest`; `lane_flight` for UAVs on the
    /// lane law).
    pub fn protocol_name(&self) -> String {
        let lane = self.team.uavs > 0 && self.uav_flight == crate::uav::UavFlight::Lane;
        if self.team.ugv_controller == UgvController::Explorer {
            // The explorer is not the study's protocol with improvements: name its rule.
            let rule = format!("explorer+{}", self.explorer.visit.as_str());
            return if lane { rule + "+lane_flight" } else { rule };
        }
        let mut on = Vec::new();
        if lane {
            on.push("lane_flight");
        }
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
    let slam = team.ugv_controller == UgvController::Slam;
    let detectors: &[Detector] = if slam {
        &[Detector::Frame]
    } else {
        Detector::ALL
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
    if slam {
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
        spotting: if slam {
            Spotting::Ranged
        } else {
            Spotting::Reference
        },
        visit_order: VisitOrder::Nearest,
        ..base
    });
    out
}

/// The team cases `sar bench` and `cargo bench -p sim-core` measure besides the study's
/// teams: default options for 2 + 2 and 4 + 4 drone teams and 2 and 4 SLAM robots.
pub fn team_benchmark_cases() -> Vec<MissionOptions> {
    [
        Team::new(2, 2),
        Team::new(4, 4),
        Team::new(0, 2),
        Team::new(0, 4),
    ]
    .into_iter()
    .map(|team| MissionOptions {
        team,
        ..MissionOptions::default()
    })
    .collect()
}

/// The explorer cases `sar bench` and `cargo bench -p sim-core` measure: one
/// explorer with each `visit` rule, and four explorers, default options otherwise.
pub fn explorer_benchmark_cases() -> Vec<MissionOptions> {
    let one = |visit| MissionOptions {
        team: Team::EXPLORER_UGV,
        explorer: ExplorerOptions {
            visit,
            ..ExplorerOptions::default()
        },
        ..MissionOptions::default()
    };
    vec![
        one(ExplorerVisit::Immediate),
        one(ExplorerVisit::AfterSearch),
        MissionOptions {
            team: Team::explorer(4),
            ..MissionOptions::default()
        },
    ]
}

/// Longest `time_limit_s`, s: six simulated hours, time for a drone to cover a 64 × 64 m
/// site with battery swaps and for a ground robot to sweep it (longer runs are almost
/// surely a typo, and would tie up a service's worker).
pub const MAX_TIME_LIMIT_S: f64 = 21_600.0;
/// Largest `approach_limit_m`, m (the largest arena side).
pub const MAX_LIMIT_M: f64 = crate::scenario::MAX_ARENA_SIDE;
/// Largest `avoid_timeout_s`, s.
pub const MAX_AVOID_TIMEOUT_S: f64 = 3600.0;

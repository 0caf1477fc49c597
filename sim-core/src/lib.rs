//! Pure, deterministic simulation of an aerial-supported ground search-and-rescue team.
//!
//! # Layout
//! - [`scenario`]: the serde model of a scenario (arena, obstacles, victims, start poses,
//!   waypoint lists), its validation, the built-in study scenarios and a seeded generator.
//! - [`mission`]: the step-wise [`Mission`] runner with one agent type per team; its
//!   options ([`MissionOptions`]) and what it records ([`MissionResult`], [`Frame`],
//!   [`Event`]) are the contract shared with the server.
//! - [`world`]: the rapier3d world (floor, walls, rocks, boxes, UAV and UGV bodies) and an
//!   analytic copy of the static scene for cheap ray casts (IR sensors, camera occlusion).
//! - [`uav`]: the quadrotor's cascaded flight controller, mixer, propeller wrench and
//!   waypoint follower.
//! - [`camera`]: victims' visual geometry, lighting, and the ray-cast cameras, one file
//!   each: the UAV's downward camera and the SLAM UGV's front camera, with exact fast paths.
//! - [`detection`]: the UAV's three detectors (`frame`, `center_pixel`, `supervisor`),
//!   de-duplication and tagging.
//! - [`claims`]: how several ground robots agree over the radio who goes where.
//! - [`ir`], [`radio`], [`mapping`], [`ugv`]: the Webots infra-red sensor model, the
//!   channel-1 radio link, the occupancy grid, and the UGV's drive law, controllers and
//!   the `grid_astar` planner.
//!
//! Layers run one way: `mission` combines the modules above it and none of them imports
//! it. Each option enum lives in the module it configures (`Detector` in [`detection`],
//! `RadioOptions` in [`radio`], `UgvStart`, `UgvPlanner`, `Spotting`, `VisitOrder` in
//! [`ugv`]) and [`mission`] re-exports it beside [`MissionOptions`].
//!
//! The simulated model is described section by section in `docs/model.md`; comments cite
//! it by section ("docs/model.md §5.2").
//!
//! `sim-core` knows nothing of HTTP, tokio, SQL or wall clocks: it takes a scenario,
//! options and a seed, and returns results and frames. Same inputs, same outputs, bit for bit.
#![deny(missing_docs)]

/// `ALL`, `as_str`, `Display` and `FromStr` of a snake_case option enum, for the option
/// enums declared in the modules they configure.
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

pub mod camera;
pub mod claims;
pub mod detection;
pub mod ir;
pub mod mapping;
pub mod mission;
pub mod radio;
pub mod scenario;
pub mod uav;
pub mod ugv;
pub mod world;

pub use mission::{
    Battery, Detector, Endurance, Event, ExplorerOptions, ExplorerVisit, FieldNoise, Frame,
    Mission, MissionError, MissionOptions, MissionResult, Outcome, RadioOptions, RadioStats,
    STEP_S, SensorNoise, Spotting, StepClock, StepPart, Team, UavFrame, UgvController, UgvFrame,
    UgvPlanner, UgvStart, VictimFrame, VictimSummary, VisitOrder, benchmark_cases,
    explorer_benchmark_cases, run, team_benchmark_cases,
};
pub use radio::{Delivery, RadioLink};
pub use scenario::{Scenario, ScenarioError};
pub use ugv::{DriveLaw, TrackCommand, UgvSensors};

/// The code version recorded in every result, so a run can be replayed exactly.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

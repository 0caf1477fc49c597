//! The team in the field as one value: one agent type per kind of team (`teams.rs`,
//! `explorer_team.rs`, `drone_explorer_team.rs`), and the dispatch of what every kind
//! does (its step) or only some do (fly UAVs).

use super::{Shared, drone_explorer_team, explorer_team, teams};
use crate::ugv::UgvSensors;
use crate::world::{GroundPose, World};

/// The team in the field: one agent type per kind of team, each with its own step.
#[allow(clippy::large_enum_variant)]
pub(super) enum TeamAgents {
    /// Quadrotors + drone-guided UGVs.
    Drone(teams::DroneTeam),
    /// SLAM UGVs alone.
    Slam(Box<teams::SlamTeam>),
    /// Exploring UGVs alone (docs/model.md §5.7).
    Explorer(Box<explorer_team::ExplorerTeam>),
    /// Quadrotors + exploring UGVs (docs/model.md §5.8).
    DroneExplorer(Box<drone_explorer_team::DroneExplorerTeam>),
}

impl TeamAgents {
    /// The team's own step: detection, radio, controllers, commands.
    pub(super) fn step(
        &mut self,
        sh: &mut Shared,
        world: &mut World,
        t: f64,
        step: u64,
        poses: &[GroundPose],
        sensors: &[UgvSensors],
    ) {
        match self {
            TeamAgents::Drone(team) => team.step(sh, world, t, step, poses, sensors),
            TeamAgents::Slam(team) => team.step(sh, world, t, step, poses, sensors),
            TeamAgents::Explorer(team) => team.step(sh, world, t, step, poses, sensors),
            TeamAgents::DroneExplorer(team) => team.step(sh, world, t, step, poses, sensors),
        }
    }

    /// The UAVs of a team with drones.
    pub(super) fn drones(&self) -> Option<&super::drones::Drones> {
        match self {
            TeamAgents::Drone(team) => Some(team.drones()),
            TeamAgents::DroneExplorer(team) => Some(team.drones()),
            TeamAgents::Slam(_) | TeamAgents::Explorer(_) => None,
        }
    }
}

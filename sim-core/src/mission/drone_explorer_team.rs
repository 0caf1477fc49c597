//! The drone team whose ground robots explore (issue #36: `uav_explorer_ugv` and
//! `{k}uav_explorer_{m}ugv`), as an agent type: the UAVs fly, detect and radio `"X, Y\0"`
//! exactly as in the drone-guided team ([`Drones`]), and each ground robot is the explorer
//! (`ugv/explorer/`: its own map, planner, pure pursuit, whole-image detection and
//! fusion, stepped by [`ExplorerTeam`]). So "is the drone worth it?" compares the same
//! ground robot with and without the drone.
//!
//! # Choices
//! - A drone's report is a believed victim estimate in the robot's own fusion
//!   ([`crate::ugv::explorer::ExplorerController::add_report`], σ 0.05 m: the radio's two decimals), so the
//!   explorer's rescue rule decides when it goes: with `explorer.visit: immediate` (the
//!   default) to the nearest wanted victim by path cost whenever one is pending (a
//!   report or its own find), exploring the frontiers while none is. Its own sightings of
//!   a reported victim fuse into the same estimate. A robot that had nothing left to
//!   explore is woken by a report.
//! - Several ground robots agree who goes to a drone's report as the drone-guided team's
//!   do, by the claims protocol (`claims.rs`: `CLAIM`/`DONE`/`FREE` on channel 2; ties to
//!   the lower id; the next claim by `visit_order`): a robot holds at most one claimed
//!   report (it is "free" while it holds none), receives it as an estimate when it wins
//!   it, leaves it (held as visited) when it loses it, and reports `DONE` once it has
//!   visited an estimate within the claims' match radius of it. Its own finds it drives
//!   to itself and, with `share_sightings`, radios as `SEEN` as the explorer team does;
//!   it radios no exploration goals (on this channel `CLAIM` names a victim).
//! - The search is the UAVs' (their strips flown), as in the drone-guided team;
//!   `ugv_start` is not read (the explorer sets off at once and explores while it waits).
//! - The team is done for good once the search is over, no report or teammate message is
//!   in flight, every claim is settled and every explorer is done; `controller_done_s`
//!   is then that time, as for the explorer team.

use super::drones::Drones;
use super::ground::{GroundRobot, GroundTeam};
use super::teams::{Broadcast, FrameParts};
use super::{MissionOptions, RadioStats, Shared};
use crate::claims::{Allocator, MATCH_RADIUS, Order, PeerKind};
use crate::scenario::{Pose2, Pose3, Scenario};
use crate::ugv::UgvSensors;
use crate::world::{GroundPose, World};

use super::explorer_team::ExplorerTeam;

/// Quadrotors + exploring UGVs.
pub(super) struct DroneExplorerTeam {
    drones: Drones,
    ground: ExplorerTeam,
    /// Per UGV, who goes to which report (teams of several UGVs; empty for one).
    allocs: Vec<Allocator>,
    names: Vec<String>,
}

impl DroneExplorerTeam {
    pub(super) fn new(
        scenario: &Scenario,
        options: &MissionOptions,
        truth: &[[f64; 2]],
        uav_starts: &[Pose3],
        ugv_starts: &[Pose2],
    ) -> Self {
        let allocs = if ugv_starts.len() > 1 {
            (0..ugv_starts.len())
                .map(|i| Allocator::new(i as u8, options.visit_order))
                .collect()
        } else {
            Vec::new()
        };
        Self {
            drones: Drones::new(scenario, options, truth, uav_starts, ugv_starts.len()),
            ground: ExplorerTeam::new(scenario, options, ugv_starts).without_goal_claims(),
            allocs,
            names: (0..ugv_starts.len())
                .map(|i| super::teams::robot_name("ugv", i))
                .collect(),
        }
    }

    /// The UAVs.
    pub(super) fn drones(&self) -> &Drones {
        &self.drones
    }

    /// The ground robots.
    pub(super) fn ground(&self) -> &ExplorerTeam {
        &self.ground
    }

    /// One step: the UAVs fly, look and report; each UGV takes its reports (and, in a
    /// team of several, its teammates' messages and its claim), then looks and drives.
    pub(super) fn step(
        &mut self,
        sh: &mut Shared,
        world: &mut World,
        t: f64,
        step: u64,
        poses: &[GroundPose],
        sensors: &[UgvSensors],
    ) {
        self.drones.fly(sh, world, t, step);
        for (i, (pose, s)) in poses.iter().zip(sensors).enumerate() {
            // The claimed report before this step's messages (one may take it away).
            let held = self.allocs.get(i).and_then(Allocator::target);
            self.deliver(sh, t, step, i, pose.position);
            if let Some(alloc) = self.allocs.get_mut(i) {
                let ctl = self.ground.ctl_mut(i);
                // A claimed report the robot has visited is done.
                if alloc
                    .target()
                    .is_some_and(|p| ctl.visited_near(p, MATCH_RADIUS))
                {
                    alloc.arrived();
                }
                let free = alloc.target().is_none();
                match alloc.step(step, s.position, free, true) {
                    Order::Carry => {}
                    Order::Go(p) => ctl.add_report(p),
                    Order::Drop => {
                        if let Some(p) = held {
                            ctl.leave_to_teammate(p, MATCH_RADIUS);
                        }
                    }
                }
                for bytes in alloc.outbox() {
                    self.ground.queue(Broadcast {
                        from: i,
                        at: pose.position,
                        bytes,
                    });
                }
            }
            self.ground.look_and_drive(sh, world, t, step, i, pose, s);
        }
        self.ground.send(sh, t, step);
    }

    /// Radio deliveries to UGV `i` at `at`: the UAVs' reports (to its claims, or straight
    /// to its controller when it is the only ground robot), then its teammates' messages.
    fn deliver(&mut self, sh: &mut Shared, t: f64, step: u64, i: usize, at: [f64; 2]) {
        let (named, names) = (self.drones.named(), &self.names);
        let robot = || named.then(|| names[i].clone());
        let alloc = self.allocs.get_mut(i);
        let ctl = self.ground.ctl_mut(i);
        match alloc {
            Some(alloc) => {
                self.drones
                    .deliver(sh, t, step, i, at, robot, |p| alloc.report(p));
                let share = sh.options.share_sightings;
                self.ground.hear(sh, t, step, i, at, |ctl, m| match m.kind {
                    PeerKind::Seen if share => ctl.add_visited_by_teammate(m.at),
                    PeerKind::Seen => {}
                    PeerKind::Claim | PeerKind::Done | PeerKind::Free => alloc.hear(m, step),
                });
            }
            None => self
                .drones
                .deliver(sh, t, step, i, at, robot, |p| ctl.add_report(p)),
        }
    }

    /// After rapier's step: the UAVs' path lengths.
    pub(super) fn record(&mut self, world: &World) {
        self.drones.record(world);
    }

    /// `Some(controller_done_s)` once the search is over, nothing is in flight, every
    /// claim is settled and every explorer is done (first at that time).
    pub(super) fn controller_done(&mut self, sh: &Shared, t: f64) -> Option<Option<f64>> {
        let quiet = sh.search_time_s.is_some()
            && (0..self.names.len()).all(|i| self.drones.in_flight(i) == 0)
            && self
                .ground
                .robots()
                .iter()
                .all(|g| g.peer().in_flight() == 0)
            && self.allocs.iter().all(Allocator::settled);
        if quiet {
            self.ground.controller_done(t)
        } else {
            None
        }
    }

    /// The UAV reports' counters (summed over the receiving UGVs) and the ground robots'
    /// own.
    pub(super) fn radio_stats(&self) -> (RadioStats, RadioStats) {
        (self.drones.report_stats(), self.ground.peer_stats())
    }

    pub(super) fn frame_parts(&self, world: &World, with_grid: bool) -> FrameParts {
        let mut parts = self.ground.frame_parts(with_grid);
        parts.uavs = self.drones.frames(world);
        parts
    }
}

//! The `explorer` team as an agent type (issue #25): m exploring ground robots alone, each
//! with its whole front image, its own map and its own victim estimates. A step is handed
//! the world, the shared record and the UGVs' poses and sensor readings, as the other
//! teams' are.
//!
//! # Choices
//! - The camera looks every `explorer.look_period_s` (rounded to whole steps), and the map
//!   is updated from every `explorer.map_period_s / look_period_s`-th look, from the
//!   robot's true pose (the image is what the world shows); the controller places what it
//!   sees with its believed (noisy) pose.
//! - A victim is detected by the first sighting of it (its blob: renderer ground truth,
//!   docs/model.md §6.2) that is fused into a believed estimate (`explorer.min_sightings`), at that
//!   estimate's position. One estimate may so detect two victims whose sightings it has
//!   fused; reaching each still needs the robot within 0.25 m of it.
//! - Teams of several explorers radio each believed victim (`SEEN`, as SLAM teams share
//!   sightings with `share_sightings`); a robot that hears one holds it as visited by its
//!   teammate, so each victim is driven to by the robot that found it. Each also radios
//!   its exploration goal whenever it picks a new one (`CLAIM`); a robot leaves the
//!   frontiers within half the seen range of a teammate's goal to that teammate while
//!   others remain (a simple coordination in the spirit of Burgard et al., "Coordinated
//!   multi-robot exploration", IEEE T-RO 2005).

use super::disturbance::CameraStream;
use super::ground::{GroundRobot, GroundTeam};
use super::{MissionOptions, Shared};
use crate::camera::{FrontCamera, FrontView, ImageBlob, PixelNoise, VIEW_COLUMNS};
use crate::claims::PeerKind;
use crate::radio::RadioLink;
use crate::scenario::{Pose2, Scenario};
use crate::ugv::UgvSensors;
use crate::ugv::explorer::{ExplorerController, ExplorerSnapshot};
use crate::world::{GroundPose, World};

use super::teams::{Broadcast, FrameParts, UgvParts, broadcast, hear_peers, peer_link, robot_name};

/// One exploring ground robot.
pub(super) struct ExplorerUgv {
    ctl: ExplorerController,
    camera: FrontCamera,
    view: FrontView,
    floor: [f64; VIEW_COLUMNS],
    blobs: Vec<ImageBlob>,
    /// Its teammates' messages.
    peer: RadioLink,
    /// The true pose of its last look: an unmoved robot's camera shows the same (the
    /// scene is static and this team tags no one), so it does not look again. With camera
    /// noise on its images differ, but only in noise: the controller looks on moving, and
    /// never fuses one view's geometry twice as if it were two observations.
    looked_from: Option<GroundPose>,
    /// The true pose of its last map update: an unmoved robot's floor ranges are the
    /// same, so they are not cast again.
    mapped_from: Option<GroundPose>,
    /// Camera pixel noise (`field_noise.camera`).
    noise: Option<PixelNoise>,
}

/// Exploring UGVs alone (`explorer_ugv` and its larger compositions).
pub(super) struct ExplorerTeam {
    ugvs: Vec<ExplorerUgv>,
    names: Vec<String>,
    /// Steps between two looks of the camera.
    look_steps: u64,
    /// Looks between two map updates.
    map_looks: u64,
    /// Floor ranges are cast this far, m.
    max_range: f64,
    min_blob_px: f64,
    /// Radio own finds (`SEEN`): several robots and `share_sightings`.
    share: bool,
    /// Radio exploration goals (`CLAIM`) when sharing; off where `CLAIM` means a
    /// victim claim (`claims.rs`, the drone team whose ground robots explore).
    goal_claims: bool,
    done_at: Option<f64>,
    raw: Vec<Option<Vec<u8>>>,
    outbox: Vec<Broadcast>,
}

impl GroundRobot for ExplorerUgv {
    fn done(&self) -> bool {
        self.ctl.done()
    }
    fn state_name(&self) -> &'static str {
        self.ctl.state_name()
    }
    fn peer(&self) -> &RadioLink {
        &self.peer
    }
}

impl GroundTeam for ExplorerTeam {
    type Robot = ExplorerUgv;
    fn robots(&self) -> &[ExplorerUgv] {
        &self.ugvs
    }
    fn done_at(&mut self) -> &mut Option<f64> {
        &mut self.done_at
    }
}

impl ExplorerTeam {
    pub(super) fn new(scenario: &Scenario, options: &MissionOptions, starts: &[Pose2]) -> Self {
        let floor = scenario.arena.bounds();
        let o = &options.explorer;
        let ugvs = starts
            .iter()
            .enumerate()
            .map(|(i, start)| ExplorerUgv {
                ctl: ExplorerController::new(floor, start.yaw, o),
                camera: FrontCamera::new(),
                view: FrontView::new(),
                floor: [o.seen_range_m; VIEW_COLUMNS],
                blobs: Vec::with_capacity(scenario.victims.len()),
                peer: peer_link(options, i),
                looked_from: None,
                mapped_from: None,
                noise: options.field_noise.camera_noise(
                    options.seed,
                    options.noise,
                    CameraStream::Ugv(i),
                ),
            })
            .collect();
        Self {
            ugvs,
            names: (0..starts.len()).map(|i| robot_name("ugv", i)).collect(),
            look_steps: ((o.look_period_s / crate::STEP_S).round() as u64).max(1),
            map_looks: ((o.map_period_s / o.look_period_s).round() as u64).max(1),
            max_range: o.seen_range_m,
            min_blob_px: o.min_blob_px,
            share: starts.len() > 1 && options.share_sightings,
            goal_claims: true,
            done_at: None,
            raw: Vec::new(),
            outbox: Vec::new(),
        }
    }

    /// One step of every robot: teammates' messages, the camera's look (every
    /// `look_steps`), the controller, and the record of newly believed victims.
    pub(super) fn step(
        &mut self,
        sh: &mut Shared,
        world: &mut World,
        t: f64,
        step: u64,
        poses: &[GroundPose],
        sensors: &[UgvSensors],
    ) {
        for (i, (pose, s)) in poses.iter().zip(sensors).enumerate() {
            if self.share {
                self.hear(sh, t, step, i, pose.position, |ctl, m| match m.kind {
                    PeerKind::Seen => ctl.add_visited_by_teammate(m.at),
                    PeerKind::Claim => ctl.teammate_goal(m.robot, m.at),
                    PeerKind::Done | PeerKind::Free => {}
                });
            }
            self.look_and_drive(sh, world, t, step, i, pose, s);
        }
        if sh.search_time_s.is_none() && self.ugvs.iter().all(|g| g.ctl.search_finished()) {
            sh.search_time_s = Some(t);
        }
        self.send(sh, t, step);
    }

    /// Robot `i`'s teammates' messages due at `step`, each handed to `on` with its
    /// controller.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn hear(
        &mut self,
        sh: &mut Shared,
        t: f64,
        step: u64,
        i: usize,
        at: [f64; 2],
        mut on: impl FnMut(&mut ExplorerController, &crate::claims::PeerMessage),
    ) {
        let g = &mut self.ugvs[i];
        hear_peers(
            sh,
            t,
            step,
            &mut g.peer,
            at,
            &self.names[i],
            &mut self.raw,
            |m| on(&mut g.ctl, m),
        );
    }

    /// Robot `i`'s camera look (every `look_steps`), its controller's step and command,
    /// and the record (and, sharing, the radio) of its newly believed victims and new
    /// exploration goals.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn look_and_drive(
        &mut self,
        sh: &mut Shared,
        world: &mut World,
        t: f64,
        step: u64,
        i: usize,
        pose: &GroundPose,
        s: &UgvSensors,
    ) {
        let g = &mut self.ugvs[i];
        let look = step.is_multiple_of(self.look_steps);
        // A look detects when the robot has moved since the last, and updates the map
        // every `map_looks` looks when it has moved since the last update.
        let detect = look && g.looked_from != Some(*pose);
        let map = look
            && (step / self.look_steps).is_multiple_of(self.map_looks)
            && g.mapped_from != Some(*pose);
        if detect || map {
            g.view.set_noise(g.noise.map(|n| n.frame(step)));
            let cam = g.camera.pose(pose.position, pose.heading);
            if map {
                g.mapped_from = Some(*pose);
                g.view.floor_ranges(
                    &world.scene,
                    &cam,
                    pose.heading,
                    self.max_range,
                    &mut g.floor,
                );
            }
            g.blobs.clear();
            if detect {
                g.looked_from = Some(*pose);
                g.view.blobs(
                    &cam,
                    &sh.render_scene(world),
                    self.min_blob_px,
                    &mut g.blobs,
                );
            }
            g.ctl.look_with(
                s,
                map.then_some(&g.floor),
                &g.blobs,
                Some(g.view.column_dirs()),
            );
        }
        let cmd = g.ctl.step(s);
        world.drive_ugv_of(i, cmd.left, cmd.right);
        if let Some(goal) = g.ctl.take_new_goal()
            && self.share
            && self.goal_claims
        {
            self.outbox.push(Broadcast {
                from: i,
                at: pose.position,
                bytes: crate::claims::format_peer(PeerKind::Claim, i as u8, goal),
            });
        }
        for c in g.ctl.take_confirmed() {
            if sh.tracks[c.owner].detected_at_s.is_some() {
                continue;
            }
            sh.detect(t, "ugv", Some(c.owner), c.position);
            if self.share {
                self.outbox.push(Broadcast {
                    from: i,
                    at: pose.position,
                    bytes: crate::claims::format_peer(PeerKind::Seen, i as u8, c.position),
                });
            }
        }
    }

    /// Queue robot `i`'s message for this step's broadcast.
    pub(super) fn queue(&mut self, b: Broadcast) {
        self.outbox.push(b);
    }

    /// This step's broadcasts, delivered into the other robots' peer links.
    pub(super) fn send(&mut self, sh: &mut Shared, t: f64, step: u64) {
        if !self.outbox.is_empty() {
            let mut peers: Vec<&mut RadioLink> =
                self.ugvs.iter_mut().map(|g| &mut g.peer).collect();
            broadcast(sh, t, step, &mut self.outbox, &self.names, &mut peers);
        }
    }

    /// Robot `i`'s controller, to hand it reports.
    pub(super) fn ctl_mut(&mut self, i: usize) -> &mut ExplorerController {
        &mut self.ugvs[i].ctl
    }

    /// These robots radio no exploration goals (their teammates' `CLAIM`s are victim
    /// claims).
    pub(super) fn without_goal_claims(mut self) -> Self {
        self.goal_claims = false;
        self
    }

    /// Robot `i`'s belief: grid, seen layer, frontiers, fused estimates.
    pub(super) fn snapshot(&self, i: usize) -> Option<ExplorerSnapshot> {
        self.ugvs.get(i).map(|g| g.ctl.snapshot())
    }

    pub(super) fn frame_parts(&self, with_grid: bool) -> FrameParts {
        FrameParts {
            uavs: Vec::new(),
            ugvs: self
                .ugvs
                .iter()
                .map(|g| UgvParts {
                    state: g.ctl.state_name(),
                    target: g.ctl.target(),
                    detour: None,
                })
                .collect(),
            // The map of robot 0 (each robot keeps its own), as the SLAM team's, with its seen
            // layer, frontiers and estimates.
            grid: with_grid.then(|| self.ugvs[0].ctl.grid_frame()),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::mission::{Mission, MissionOptions, Team};
    use crate::scenario::builtin;

    /// Robot 0's looks and map updates over 20 s of scenario-1 with `map_period_s`.
    fn look_counts(map_period_s: f64) -> (u64, u64) {
        let s = builtin("scenario-1").unwrap();
        let o = MissionOptions {
            team: Team::EXPLORER_UGV,
            time_limit_s: 20.0,
            explorer: crate::ugv::explorer::ExplorerOptions {
                map_period_s,
                ..Default::default()
            },
            ..MissionOptions::default()
        };
        let mut m = Mission::new(&s, &o).unwrap();
        while m.step() {}
        match &m.team {
            crate::mission::TeamAgents::Explorer(t) => t.ugvs[0].ctl.look_counts(),
            _ => unreachable!("an explorer team"),
        }
    }

    /// The camera detects at every look and the map is updated every `map_period_s`
    /// (rounded to whole looks; every look when shorter than a look's period).
    #[test]
    fn the_map_is_updated_every_map_period_and_detection_runs_every_look() {
        let (looks, maps) = look_counts(0.2);
        assert!(looks > 150, "{looks} looks in 20 s");
        let ratio = looks as f64 / maps as f64;
        assert!(
            (1.8..=2.2).contains(&ratio),
            "{looks} looks, {maps} map updates"
        );
        let (looks, maps) = look_counts(0.4);
        let ratio = looks as f64 / maps as f64;
        assert!(
            (3.6..=4.4).contains(&ratio),
            "{looks} looks, {maps} map updates"
        );
        for every_look in [0.1, 0.05] {
            let (looks, maps) = look_counts(every_look);
            assert_eq!(looks, maps, "map_period_s {every_look}");
        }
    }

    /// The frames that carry robot 0's grid carry its seen layer, frontiers and estimates
    /// beside it, as its snapshot gives them; other frames carry neither.
    #[test]
    fn frames_carry_the_belief_beside_the_grid() {
        let s = builtin("scenario-1").unwrap();
        let o = MissionOptions {
            team: Team::EXPLORER_UGV,
            time_limit_s: 10.0,
            ..MissionOptions::default()
        };
        let mut m = Mission::new(&s, &o).unwrap();
        while m.step() {}
        let with: Vec<_> = m.frames().iter().filter_map(|f| f.grid.as_ref()).collect();
        assert!(with.len() >= 2, "{} grids", with.len());
        assert!(with.iter().all(|g| g.explorer.is_some()));
        let last = m.explorer_snapshot(0).unwrap();
        let now = m.frame();
        let layers = now.grid.as_ref().unwrap().explorer.as_ref().unwrap();
        let seen: Vec<u8> = last.seen.iter().map(|&b| u8::from(b)).collect();
        assert_eq!(layers.seen, seen);
        assert!(layers.seen.contains(&1), "something seen in 10 s");
        assert_eq!(layers.frontiers, last.frontiers);
        assert_eq!(layers.estimates.len(), last.estimates.len());
    }
}

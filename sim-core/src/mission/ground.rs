//! What the two ground-only teams (SLAM robots, explorers) share in how a mission books
//! them: when every controller is first done, each robot's state and whether it is still
//! busy, and the counters of their own radio messages.

use super::RadioStats;
use crate::radio::RadioLink;

/// One robot of a ground-only team.
pub(super) trait GroundRobot {
    /// Its controller is done for good.
    fn done(&self) -> bool;
    /// Its controller's state, for frames.
    fn state_name(&self) -> &'static str;
    /// Its link for its teammates' messages.
    fn peer(&self) -> &RadioLink;
}

/// A ground-only team: its robots, and when they were all first done.
pub(super) trait GroundTeam {
    /// Its kind of robot.
    type Robot: GroundRobot;
    /// The robots, in id order.
    fn robots(&self) -> &[Self::Robot];
    /// When every controller was first done (`None`: not yet).
    fn done_at(&mut self) -> &mut Option<f64>;

    /// `Some(controller_done_s)` once every controller is done.
    fn controller_done(&mut self, t: f64) -> Option<Option<f64>> {
        if self.robots().iter().all(GroundRobot::done) {
            self.done_at().get_or_insert(t);
        }
        (*self.done_at()).map(Some)
    }

    /// Robot `i`'s controller state.
    fn ugv_state_name(&self, i: usize) -> &'static str {
        self.robots()[i].state_name()
    }

    /// Robot `i` is not done yet.
    fn ugv_busy(&self, i: usize) -> bool {
        !self.robots()[i].done()
    }

    /// The robots' own messages' counters.
    fn peer_stats(&self) -> RadioStats {
        let mut peers = RadioStats::default();
        for r in self.robots() {
            peers.add(r.peer().stats());
        }
        peers
    }
}

//! How each mission event reads in `/events`: its log level, its name and its text.

use sim_core::Event;

/// Level (foxglove.Log), source name and text of an event.
pub(super) fn describe(e: &Event) -> (u8, &'static str, String) {
    const INFO: u8 = 2;
    const WARNING: u8 = 3;
    let pos = |p: &[f64; 2]| format!("({:.3}, {:.3})", p[0], p[1]);
    let uav = |robot: &Option<String>| robot.as_deref().unwrap_or("uav").to_uppercase();
    match e {
        Event::VictimDetected {
            by,
            victim_id,
            position,
            ..
        } => (
            INFO,
            if by == "uav" { "uav" } else { "ugv" },
            format!(
                "{} detected {} at {}",
                by.to_uppercase(),
                victim_id.as_deref().unwrap_or("a victim"),
                pos(position)
            ),
        ),
        Event::MessageSent { text, .. } => (INFO, "radio", format!("radio sent \"{text}\"")),
        Event::MessageReceived { text, .. } => {
            (INFO, "radio", format!("radio received \"{text}\""))
        }
        Event::MessageRejected { text, .. } => {
            (WARNING, "radio", format!("radio rejected \"{text}\""))
        }
        Event::VictimReached { victim_id, .. } => (INFO, "ugv", format!("UGV reached {victim_id}")),
        Event::VictimPassedUndetected { victim_id, .. } => (
            INFO,
            "ugv",
            format!("UGV passed {victim_id}, not yet detected (does not count)"),
        ),
        Event::TargetAbandoned { target, reason, .. } => (
            WARNING,
            "ugv",
            format!("UGV gave up the target {} ({reason})", pos(target)),
        ),
        Event::PhaseChanged { agent, phase, .. } => (
            INFO,
            if agent == "uav" { "uav" } else { "ugv" },
            format!("{} → {phase}", agent.to_uppercase()),
        ),
        Event::Collision { .. } => (WARNING, "ugv", "UGV collision".to_string()),
        Event::BatteryLowReturn { battery, robot, .. } => (
            WARNING,
            "uav",
            format!(
                "{} battery low ({:.0} %): returning to its pad",
                uav(robot),
                battery * 100.0
            ),
        ),
        Event::LandedForSwap { battery, robot, .. } => (
            INFO,
            "uav",
            format!(
                "{} landed for a battery swap ({:.0} % left)",
                uav(robot),
                battery * 100.0
            ),
        ),
        Event::SwapDone { swaps, robot, .. } => (
            INFO,
            "uav",
            format!("{} battery swapped (swap {swaps}): taking off", uav(robot)),
        ),
        Event::DuplicateVisit {
            victim_id, robot, ..
        } => (
            WARNING,
            "ugv",
            format!(
                "{} arrived at {victim_id}, already visited (duplicate visit)",
                robot.to_uppercase()
            ),
        ),
    }
}

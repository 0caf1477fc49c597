//! Text formatting of the CLI's reports: the mission report of `sar run` and small
//! helpers for tables. Missing values print as `—`, never as `NaN`.

use std::fmt::Write;

use sim_core::{Detector, MissionResult, Outcome, Team};

/// `value` with `decimals` digits, or `—` when absent or not finite.
pub fn num(value: Option<f64>, decimals: usize) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v:.decimals$}"),
        _ => "—".into(),
    }
}

/// `(x, y)` with two decimals, or `—`.
pub fn xy(p: Option<[f64; 2]>) -> String {
    match p {
        Some([x, y]) => format!("({x:.2}, {y:.2})"),
        None => "—".into(),
    }
}

/// `[lo, hi]` with `decimals` digits, or `—`.
pub fn interval(ci: Option<[f64; 2]>, decimals: usize) -> String {
    match ci {
        Some([lo, hi]) => format!("[{lo:.decimals$}, {hi:.decimals$}]"),
        None => "—".into(),
    }
}

/// How the detector is shown everywhere: `supervisor` is labelled as the oracle it is, and
/// the UAV detector is marked unused for the team without a UAV.
pub fn detector_label(detector: Detector, team: Team) -> String {
    let base = match detector {
        Detector::Supervisor => "supervisor (ORACLE: reports true victim positions)".to_owned(),
        d => d.as_str().to_owned(),
    };
    match team.ugv_controller {
        sim_core::UgvController::DroneGuided => base,
        sim_core::UgvController::Explorer if team.has_uavs() => base,
        sim_core::UgvController::Slam => format!("{base}, unused by slam_ugv"),
        sim_core::UgvController::Explorer => format!("{base}, unused by {team}"),
    }
}

fn outcome_line(r: &MissionResult) -> String {
    let reached = r
        .victims
        .iter()
        .filter(|v| v.reached_at_s.is_some())
        .count();
    let total = r.victims.len();
    match r.outcome {
        Outcome::Success => format!("SUCCESS: all {total} victims reached"),
        Outcome::Incomplete => format!(
            "INCOMPLETE: the controllers finished with {reached} of {total} victims reached"
        ),
        Outcome::Timeout => format!(
            "TIMEOUT: the {:.0} s limit ran out with {reached} of {total} victims reached",
            r.options.time_limit_s
        ),
        Outcome::Cancelled => format!("CANCELLED with {reached} of {total} victims reached"),
    }
}

/// The readable mission report of `sar run` (without `--json`).
pub fn mission_report(r: &MissionResult) -> String {
    let mut s = String::new();
    let o = &r.options;
    let _ = writeln!(s, "SAR mission report: {} / {}", r.scenario, r.team);
    let ugv_start = match r.team.ugv_controller {
        sim_core::UgvController::DroneGuided => o.ugv_start.to_string(),
        sim_core::UgvController::Slam => format!("{} (unused by slam_ugv)", o.ugv_start),
        sim_core::UgvController::Explorer => {
            format!(
                "{} (unused by {}; visit {})",
                o.ugv_start,
                r.team,
                o.explorer.visit.as_str()
            )
        }
    };
    let _ = writeln!(
        s,
        "  detector {}; ugv_start {ugv_start}; seed {}; noise {}; time limit {} s; sim-core {}",
        detector_label(r.detector, r.team),
        r.seed,
        if o.noise { "on" } else { "off" },
        o.time_limit_s,
        r.version
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "Outcome       {}", outcome_line(r));
    let _ = writeln!(s, "Mission time  {} s", num(r.mission_time_s, 2));
    let _ = writeln!(s, "Search time   {} s", num(r.search_time_s, 2));
    let _ = writeln!(s, "Rescue time   {} s", num(r.rescue_time_s, 2));
    let _ = writeln!(s);
    let _ = writeln!(s, "Victims");
    let _ = writeln!(
        s,
        "  {:<8} {:<14} {:<9} {:>10} {:<14} {:>9} {:>12}",
        "id", "true (x, y)", "found by", "found at s", "reported", "error m", "reached at s"
    );
    for v in &r.victims {
        let _ = writeln!(
            s,
            "  {:<8} {:<14} {:<9} {:>10} {:<14} {:>9} {:>12}",
            v.id,
            xy(Some(v.position)),
            v.detected_by.as_deref().unwrap_or("—"),
            num(v.detected_at_s, 2),
            xy(v.reported_position),
            num(v.report_error_m, 3),
            num(v.reached_at_s, 2),
        );
    }
    if r.victims.is_empty() {
        let _ = writeln!(s, "  (none recorded)");
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "Paths         UAV {:.2} m, UGV {:.2} m; UGV collisions {}",
        r.uav_path_m, r.ugv_path_m, r.ugv_collisions
    );
    let _ = writeln!(
        s,
        "Radio         sent {}, received {}, rejected {}, dropped {}",
        r.radio.sent, r.radio.received, r.radio.rejected, r.radio.dropped
    );
    let _ = writeln!(
        s,
        "Simulation    {} steps of {} ms, {:.2} s simulated in {:.4} s wall: {}x real time",
        r.steps,
        sim_core::STEP_S * 1000.0,
        r.sim_time_s,
        r.wall_time_s,
        num(Some(r.real_time_factor), 0)
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_values_print_as_dash() {
        assert_eq!(num(None, 2), "—");
        assert_eq!(num(Some(f64::NAN), 2), "—");
        assert_eq!(num(Some(1.234), 2), "1.23");
        assert_eq!(xy(Some([1.0, 2.345])), "(1.00, 2.35)");
        assert_eq!(interval(Some([1.0, 2.0]), 1), "[1.0, 2.0]");
        assert_eq!(interval(None, 1), "—");
    }

    #[test]
    fn supervisor_is_labelled_oracle() {
        assert!(detector_label(Detector::Supervisor, Team::UAV_UGV).contains("ORACLE"));
        assert_eq!(detector_label(Detector::Frame, Team::UAV_UGV), "frame");
        assert!(detector_label(Detector::Frame, Team::SLAM_UGV).contains("unused"));
    }
}

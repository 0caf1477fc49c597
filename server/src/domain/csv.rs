//! The CSV exports: `GET /api/comparisons.csv` (a row per comparison group and team),
//! `GET /api/missions.csv` (a row per mission), and the cells the sweep grid's CSV shares
//! with them. Every column is described in `openapi.yaml`.

use crate::domain::comparisons::ComparisonGroup;
use sim_core::MissionResult;

use crate::domain::model::MissionRecord;
use crate::domain::stats::survival::{EffectSize, RmstComparison};

/// A CSV cell: the number, or empty.
pub(crate) fn num(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

/// The CSV cells of the RMST ratio and A₁₂ with their intervals (both exports).
pub(crate) fn ratio_a12_cells(
    rmst: Option<&RmstComparison>,
    a12: Option<&EffectSize>,
) -> [String; 6] {
    [
        num(rmst.map(|r| r.ratio)),
        num(rmst.map(|r| r.ratio_ci95[0])),
        num(rmst.map(|r| r.ratio_ci95[1])),
        num(a12.map(|e| e.a12)),
        num(a12.and_then(|e| e.ci95).map(|c| c[0])),
        num(a12.and_then(|e| e.ci95).map(|c| c[1])),
    ]
}

/// A CSV document (RFC 4180 quoting by the `csv` crate): the header, then the rows.
fn csv_document(header: &str, rows: impl Iterator<Item = Vec<String>>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing to memory cannot fail; a row of the wrong length would be a bug here.
    let mut write = |record: &[String]| {
        w.write_record(record)
            .expect("CSV rows have the header's length")
    };
    write(&header.split(',').map(str::to_owned).collect::<Vec<_>>());
    for row in rows {
        write(&row);
    }
    let bytes = w.into_inner().expect("CSV to memory");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

/// Header of `GET /api/comparisons.csv`.
/// (It ends with `layouts` and [`PAIRED_CSV_COLUMNS`]; a test holds them together.)
pub const COMPARISON_CSV_HEADER: &str = "scenario,detector,team,n,succeeded,success_rate,mean_s,median_s,std_s,ci95_low,ci95_high,mean_search_s,mean_rescue_s,uav_slam_ratio,ratio_ci95_low,ratio_ci95_high,mean_controller_done_s,controller_done_ci95_low,controller_done_ci95_high,rmst_s,rmst_ci95_low,rmst_ci95_high,uav_slam_rmst_difference,rmst_difference_ci95_low,rmst_difference_ci95_high,uav_slam_rmst_ratio,rmst_ratio_ci95_low,rmst_ratio_ci95_high,uav_sooner_a12,a12_ci95_low,a12_ci95_high,protocol,version,scenario_hash,sim_build,layouts,pairs,pair_layouts,drone_first,ground_first,ties,drone_win_rate,win_rate_ci95_low,win_rate_ci95_high,paired_difference_s,paired_difference_ci95_low,paired_difference_ci95_high,paired_ratio,paired_ratio_ci95_low,paired_ratio_ci95_high,warnings,verdict";

/// One row per group × team.
pub fn comparisons_csv(groups: &[ComparisonGroup]) -> String {
    let rows = groups.iter().flat_map(|g| {
        let ratio = g.uav_slam_ratio.as_ref();
        let (rmst, a12) = (g.uav_slam_rmst, g.uav_sooner_a12);
        [
            (g.teams.drone.team.to_string(), &g.teams.drone),
            (g.teams.ground.team.to_string(), &g.teams.ground),
        ]
        .map(|(team, t)| {
            vec![
                g.scenario.clone(),
                g.detector.to_string(),
                team.to_owned(),
                t.n.to_string(),
                t.succeeded.to_string(),
                num(t.success_rate),
                num(t.mean_s),
                num(t.median_s),
                num(t.std_s),
                num(t.ci95.map(|c| c[0])),
                num(t.ci95.map(|c| c[1])),
                num(t.mean_search_s),
                num(t.mean_rescue_s),
                num(ratio.map(|r| r.ratio)),
                num(ratio.and_then(|r| r.ci95).map(|c| c[0])),
                num(ratio.and_then(|r| r.ci95).map(|c| c[1])),
                num(t.mean_controller_done_s),
                num(t.controller_done_ci95.map(|c| c[0])),
                num(t.controller_done_ci95.map(|c| c[1])),
                num(t.rmst_s),
                num(t.rmst_ci95.map(|c| c[0])),
                num(t.rmst_ci95.map(|c| c[1])),
                num(rmst.map(|r| r.difference)),
                num(rmst.map(|r| r.difference_ci95[0])),
                num(rmst.map(|r| r.difference_ci95[1])),
            ]
            .into_iter()
            .chain(ratio_a12_cells(rmst.as_ref(), a12.as_ref()))
            .chain([
                g.protocol.name.clone(),
                g.version.clone(),
                g.scenario_hash.clone(),
                g.sim_build.clone(),
            ])
            .chain([g.layouts.map_or(String::new(), |n| n.to_string())])
            .chain(paired_cells(
                g.paired.as_ref(),
                &g.warnings,
                g.verdict.as_deref(),
            ))
            .collect()
        })
    });
    csv_document(COMPARISON_CSV_HEADER, rows)
}

/// The columns of [`paired_cells`], in order (after a comparison's `layouts`, or a sweep
/// point's A₁₂).
pub const PAIRED_CSV_COLUMNS: &str = "pairs,pair_layouts,drone_first,ground_first,ties,drone_win_rate,win_rate_ci95_low,win_rate_ci95_high,paired_difference_s,paired_difference_ci95_low,paired_difference_ci95_high,paired_ratio,paired_ratio_ci95_low,paired_ratio_ci95_high,warnings,verdict";

/// A comparison's paired section, warnings (codes, `;`-separated) and verdict, as cells.
pub(crate) fn paired_cells(
    p: Option<&crate::domain::stats::paired::Paired>,
    warnings: &[crate::domain::stats::verdict::Warning],
    verdict: Option<&str>,
) -> Vec<String> {
    let int = |v: Option<usize>| v.map_or(String::new(), |n| n.to_string());
    vec![
        int(p.map(|p| p.pairs)),
        int(p.map(|p| p.layouts)),
        int(p.map(|p| p.drone_first)),
        int(p.map(|p| p.ground_first)),
        int(p.map(|p| p.ties)),
        num(p.map(|p| p.drone_win_rate)),
        num(p.map(|p| p.drone_win_rate_ci95[0])),
        num(p.map(|p| p.drone_win_rate_ci95[1])),
        num(p.map(|p| p.difference_s)),
        num(p.and_then(|p| p.difference_ci95).map(|c| c[0])),
        num(p.and_then(|p| p.difference_ci95).map(|c| c[1])),
        num(p.and_then(|p| p.ratio)),
        num(p.and_then(|p| p.ratio_ci95).map(|c| c[0])),
        num(p.and_then(|p| p.ratio_ci95).map(|c| c[1])),
        warnings
            .iter()
            .map(|w| w.code.as_str())
            .collect::<Vec<_>>()
            .join(";"),
        verdict.unwrap_or_default().to_owned(),
    ]
}

/// Header of `GET /api/missions.csv`.
pub const MISSIONS_CSV_HEADER: &str = "id,batch_id,status,scenario,team,detector,ugv_start,seed,noise,time_limit_s,outcome,mission_time_s,search_time_s,rescue_time_s,sim_time_s,wall_time_s,real_time_factor,steps,victims,victims_reached,ugv_collisions,uav_path_m,ugv_path_m,radio_sent,radio_received,radio_rejected,created_at,finished_at,error,controller_done_s,victims_passed_undetected,false_detections,ugv_planner,spotting,visit_order,approach_limit_m,avoid_timeout_s";

/// One row per mission.
pub fn missions_csv(missions: &[MissionRecord]) -> String {
    csv_document(MISSIONS_CSV_HEADER, missions.iter().map(mission_row))
}

/// Rows of `GET /api/missions.csv` without the header: the streamed export writes
/// [`missions_csv`] of its first page, then this of every following page.
pub fn missions_csv_rows(missions: &[MissionRecord]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    for m in missions {
        w.write_record(mission_row(m))
            .expect("CSV rows have the header's length");
    }
    let bytes = w.into_inner().expect("CSV to memory");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

/// One mission's row of `missions.csv`.
fn mission_row(m: &MissionRecord) -> Vec<String> {
    {
        let r = m.result.as_ref();
        let outcome = r
            .and_then(|r| serde_json::to_value(r.outcome).ok())
            .and_then(|v| v.as_str().map(str::to_owned))
            .unwrap_or_default();
        let opt = |f: &dyn Fn(&MissionResult) -> String| r.map(|r| f(r)).unwrap_or_default();
        vec![
            m.id.to_string(),
            m.batch_id.map(|b| b.to_string()).unwrap_or_default(),
            m.status.api_name().to_owned(),
            m.spec.scenario.clone(),
            m.spec.team.to_string(),
            m.spec.detector.to_string(),
            m.spec.ugv_start.to_string(),
            m.spec.seed.to_string(),
            m.spec.noise.to_string(),
            m.spec.time_limit_s.to_string(),
            outcome,
            opt(&|r| num(r.mission_time_s)),
            opt(&|r| num(r.search_time_s)),
            opt(&|r| num(r.rescue_time_s)),
            opt(&|r| r.sim_time_s.to_string()),
            opt(&|r| r.wall_time_s.to_string()),
            opt(&|r| r.real_time_factor.to_string()),
            opt(&|r| r.steps.to_string()),
            opt(&|r| r.victims.len().to_string()),
            opt(&|r| {
                r.victims
                    .iter()
                    .filter(|v| v.reached_at_s.is_some())
                    .count()
                    .to_string()
            }),
            opt(&|r| r.ugv_collisions.to_string()),
            opt(&|r| r.uav_path_m.to_string()),
            opt(&|r| r.ugv_path_m.to_string()),
            opt(&|r| r.radio.sent.to_string()),
            opt(&|r| r.radio.received.to_string()),
            opt(&|r| r.radio.rejected.to_string()),
            crate::domain::model::rfc3339(m.created_at),
            m.finished_at
                .map(crate::domain::model::rfc3339)
                .unwrap_or_default(),
            m.error.clone().unwrap_or_default(),
            opt(&|r| num(r.controller_done_s)),
            opt(&|r| {
                r.victims
                    .iter()
                    .filter(|v| v.passed_undetected_at_s.is_some())
                    .count()
                    .to_string()
            }),
            opt(&|r| r.false_detections.to_string()),
            m.spec.ugv_planner.to_string(),
            m.spec.spotting.to_string(),
            m.spec.visit_order.to_string(),
            num(m.spec.approach_limit_m),
            num(m.spec.avoid_timeout_s),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_are_quoted() {
        let doc = csv_document(
            "a,b,c",
            [vec!["a,b".into(), "say \"x\"".into(), "plain".into()]].into_iter(),
        );
        assert_eq!(doc, "a,b,c\n\"a,b\",\"say \"\"x\"\"\",plain\n");
    }

    #[test]
    fn the_comparison_header_ends_with_the_paired_columns() {
        assert!(COMPARISON_CSV_HEADER.ends_with(&format!(",layouts,{PAIRED_CSV_COLUMNS}")));
        assert_eq!(
            paired_cells(None, &[], None).len(),
            PAIRED_CSV_COLUMNS.split(',').count()
        );
    }
}

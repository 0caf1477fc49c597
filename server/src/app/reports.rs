//! A site report planned over the store: its request split by the domain
//! ([`crate::domain::reports`]), its site resolved as a sweep's point is (a built-in,
//! stored, inline or generated scenario and its layouts), then planned.

use sim_core::Scenario;

use crate::app::{Error, scenarios, sweeps};
use crate::domain::budget::RecordingBudget;
use crate::domain::reports::{
    ReportPlan, ReportRequest, ReportSpec, plan_report, report_error, split,
};
use crate::domain::sweeps::sweep_base;
use crate::store::MissionStore;

/// Check and plan a report request (`POST /api/reports`, its preview, `sar report`).
pub async fn build_report(
    store: &dyn MissionStore,
    default_frame_rate: f64,
    budget: RecordingBudget,
    req: ReportRequest,
) -> Result<ReportPlan, Error> {
    let parts = split(req)?;
    if let Some(spec) = &parts.scenario_spec {
        scenarios::check_inline(store, spec, "scenario_spec").await?;
    }
    let (base, axes) = sweep_base(&parts.sweep, default_frame_rate).map_err(report_error)?;
    let mut points = sweeps::resolve_points(store, &base, &axes, parts.scenario_spec.as_ref())
        .await
        .map_err(|e| e.map_domain(report_error))?;
    let point = points.remove(0);
    Ok(plan_report(parts, base, point, budget)?)
}

/// The picture of a stored report's site: its first layout, or its scenario as it is.
pub async fn site_picture(store: &dyn MissionStore, spec: &ReportSpec) -> Result<Scenario, Error> {
    let sweep = spec.sweep();
    let mut points =
        sweeps::resolve_points(store, &sweep.base, &sweep.axes, spec.scenario_spec.as_ref())
            .await?;
    let p = points.remove(0);
    Ok(p.layouts
        .into_iter()
        .next()
        .unwrap_or_else(|| (*p.content).clone()))
}

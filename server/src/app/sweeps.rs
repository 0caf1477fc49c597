//! A sweep request planned over the store: the grid expanded by the domain
//! ([`crate::domain::sweeps`]), each point's scenario found by name, or generated and
//! checked against the stored names.

use std::collections::HashMap;
use std::sync::Arc;

use serde_json::{Map, Value};
use sim_core::Scenario;

use crate::app::{Error, scenarios};
use crate::domain::budget::RecordingBudget;
use crate::domain::error::DomainError;
use crate::domain::model::UntilSpec;
use crate::domain::sweeps::{
    Axis, Point, SweepPlan, SweepRequest, SweepSpec, check_point_sizes, generated, plan_sweep,
    point_error, point_request, sweep_base,
};
use crate::store::MissionStore;

/// Resolve every point of `base` × `axes` (see [`crate::domain::sweeps`]); the base's
/// frame rate is filled in already. `inline`: a scenario sent with the request (a site
/// report's `scenario_spec`, checked already), found by its name before the store and
/// sent inline with the missions.
pub async fn resolve_points(
    store: &dyn MissionStore,
    base: &Map<String, Value>,
    axes: &[Axis],
    inline: Option<&Scenario>,
) -> Result<Vec<Point>, Error> {
    let named = async |name: &str| -> Result<(Scenario, bool), Error> {
        match inline.filter(|s| s.name == name) {
            Some(s) => Ok((s.clone(), true)),
            None => Ok((scenarios::require(store, name, "scenario").await?, false)),
        }
    };
    let spec = SweepSpec {
        base: base.clone(),
        axes: axes.to_vec(),
        teams: Vec::new(),
        reference: None,
        deadline_s: None,
        crossover_axis: None,
        seeds: Vec::new(),
        until: UntilSpec::default(),
    };
    type Found = (String, Option<Scenario>, Arc<Scenario>);
    let mut found_by_key: HashMap<String, Found> = HashMap::new();
    let mut points = Vec::with_capacity(spec.point_count());
    for index in 0..spec.point_count() {
        let (values, req, common) = point_request(&spec, index)?;
        let at_point = |e: DomainError| point_error(e, axes, &values);
        let key = serde_json::to_string(&(&req.scenario, &req.generator)).unwrap_or_default();
        let (scenario, scenario_spec, content) = match found_by_key.get(&key) {
            Some(found) => found.clone(),
            None => {
                let found = match (&req.scenario, &req.generator) {
                    (None, None) => {
                        return Err(DomainError::invalid(
                            "base.scenario",
                            "required: a scenario name (or `generator`, or a `scenario` axis)",
                        )
                        .into());
                    }
                    (Some(name), None) => {
                        let (content, sent) =
                            named(name).await.map_err(|e| e.map_domain(at_point))?;
                        (
                            name.clone(),
                            sent.then(|| content.clone()),
                            Arc::new(content),
                        )
                    }
                    (floor, Some(g)) => {
                        // With a named scenario the generator fills that scenario's floor
                        // (and, unless told, with as many victims).
                        let base = match floor {
                            Some(name) => {
                                Some(named(name).await.map_err(|e| e.map_domain(at_point))?.0)
                            }
                            None => None,
                        };
                        let params = g.params_on("generator", base.as_ref()).map_err(at_point)?;
                        let s = generated(&params, floor.as_deref(), g.arena_size_m.is_some());
                        if let Some((known, _)) = scenarios::lookup(store, &s.name).await?
                            && known != s
                        {
                            return Err(at_point(DomainError::invalid(
                                "generator",
                                format!(
                                    "a stored scenario is named '{}'; rename it so that results are not mixed",
                                    s.name
                                ),
                            ))
                            .into());
                        }
                        (s.name.clone(), Some(s.clone()), Arc::new(s))
                    }
                };
                found_by_key.insert(key, found.clone());
                found
            }
        };
        check_point_sizes(&req, axes, &values)?;
        let layouts = match &req.layouts {
            None => Vec::new(),
            Some(l) => {
                let spec = l.spec(std::slice::from_ref(&*content)).map_err(at_point)?;
                (0..spec.count)
                    .map(|i| spec.layout(&content, i))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(at_point)?
            }
        };
        points.push(Point {
            index: index as u32,
            scenario,
            scenario_spec,
            common,
            uavs: req.uavs,
            ugvs: req.ugvs,
            ugv_controller: req.ugv_controller,
            content,
            layouts,
        });
    }
    Ok(points)
}

/// Expand and validate a sweep request (`POST /api/sweeps`, its preview, `sar sweep`).
pub async fn build_sweep(
    store: &dyn MissionStore,
    default_frame_rate: f64,
    budget: RecordingBudget,
    req: SweepRequest,
) -> Result<SweepPlan, Error> {
    let (base, axes) = sweep_base(&req, default_frame_rate)?;
    let points = resolve_points(store, &base, &axes, None).await?;
    Ok(plan_sweep(req, base, axes, points, budget)?)
}

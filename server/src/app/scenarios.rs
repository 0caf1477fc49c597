//! Scenarios by name over the store: the built-ins of sim-core first, then the custom ones
//! users stored; and the one scenario a given mission runs in.

use sim_core::Scenario;
use uuid::Uuid;

use crate::app::Error;
use crate::domain::catalog::{builtin, builtin_names};
use crate::domain::error::DomainError;
use crate::store::{MissionStore, StoreError};

/// Look a scenario up by name: built-in first, then stored (`true` when built in).
/// `Ok(None)` when unknown.
pub async fn lookup(
    store: &dyn MissionStore,
    name: &str,
) -> Result<Option<(Scenario, bool)>, StoreError> {
    if let Some(s) = builtin(name) {
        return Ok(Some((s, true)));
    }
    Ok(store.scenario(name).await?.map(|s| (s, false)))
}

/// Like [`lookup`], but an unknown name is refused naming `field` (and the known names).
pub async fn require(store: &dyn MissionStore, name: &str, field: &str) -> Result<Scenario, Error> {
    match lookup(store, name).await? {
        Some((s, _)) => Ok(s),
        None => {
            let mut known = builtin_names();
            known.extend(store.scenarios().await?.into_iter().map(|s| s.name));
            Err(DomainError::invalid(
                field,
                format!("unknown scenario '{name}' (known: {})", known.join(", ")),
            )
            .into())
        }
    }
}

/// An inline scenario (a request's `scenario_spec`) checked as a client's scenario is
/// (errors name `field`), and refused naming `{field}.name` when its name is that of
/// another built-in or stored scenario (so that results of two contents are not mixed).
pub async fn check_inline(
    store: &dyn MissionStore,
    spec: &Scenario,
    field: &str,
) -> Result<(), Error> {
    crate::domain::catalog::validate_client(spec, field)?;
    if let Some((known, _)) = lookup(store, &spec.name).await?
        && known != *spec
    {
        return Err(DomainError::invalid(
            format!("{field}.name"),
            format!(
                "'{}' names another scenario; rename the inline one so results are not mixed",
                spec.name
            ),
        )
        .into());
    }
    Ok(())
}

/// The imported sites (`sim_core::scenario::import::is_site`) among the stored scenarios
/// that `results` ran on, by name (a layout's result counts for its base): what
/// [`crate::domain::comparisons::compare_on`] judges the SLAM robot's scan path on.
pub async fn sites_of(
    store: &dyn MissionStore,
    results: &[crate::domain::model::RunResult],
) -> Result<std::collections::BTreeMap<String, Scenario>, StoreError> {
    let names: std::collections::BTreeSet<&str> = results
        .iter()
        .map(|r| {
            sim_core::scenario::layout_family(&r.result.scenario)
                .map_or(r.result.scenario.as_str(), |(base, _)| base)
        })
        .filter(|n| builtin(n).is_none())
        .collect();
    let mut sites = std::collections::BTreeMap::new();
    for name in names {
        if let Some(s) = store.scenario(name).await?
            && sim_core::scenario::import::is_site(&s)
        {
            sites.insert(name.to_owned(), s);
        }
    }
    Ok(sites)
}

/// The scenario mission `id` runs in: the inline one stored with it (`inline`), or the
/// built-in or stored one its name `scenario` finds. `Ok(None)` when it no longer exists.
pub async fn of_mission(
    store: &dyn MissionStore,
    id: Uuid,
    scenario: &str,
    inline: bool,
) -> Result<Option<Scenario>, StoreError> {
    if inline {
        store.mission_scenario_spec(id).await
    } else {
        Ok(lookup(store, scenario).await?.map(|(s, _)| s))
    }
}

/// Layout `index` of a batch run on layouts (its floors scenario-major: layout `i` of the
/// `k`-th scenario is floor `k · count + i`), regenerated from the batch's stored spec and
/// the base scenario: the same scenario, bit for bit, as its missions ran in.
pub async fn batch_layout(
    store: &dyn MissionStore,
    batch: &crate::domain::model::BatchSpec,
    index: u64,
) -> Result<(String, Scenario), Error> {
    let Some(layouts) = &batch.layouts else {
        return Err(DomainError::NotFound(
            "this batch runs its scenarios as they are: it has no layouts".into(),
        )
        .into());
    };
    let count = u64::from(layouts.count);
    let total = count * batch.scenarios.len() as u64;
    if index >= total {
        return Err(DomainError::NotFound(format!(
            "no layout {index}: the batch has {total} (0 to {})",
            total - 1
        ))
        .into());
    }
    let base_name = &batch.scenarios[(index / count) as usize];
    let base = require(store, base_name, "scenarios").await?;
    let layout = layouts.layout(&base, (index % count) as u32)?;
    Ok((base_name.clone(), layout))
}

/// A site imported and stored: its name, the format read and what the files held that
/// was not imported.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ImportedSite {
    /// The stored scenario's name (usable in missions, batches, sweeps, comparisons).
    pub name: String,
    /// `ros_map`, `webots` or `movingai`.
    pub format: &'static str,
    /// What was skipped, named.
    pub skipped: Vec<String>,
    /// The stored scenario, in brief.
    pub scenario: crate::domain::model::ScenarioBrief,
}

/// The import options of an upload's text fields (`victims`, `seed`, `name`,
/// `wall_height`, `cell_m`, `start` as `x,y`), each refused by name when it is not a
/// number of the right kind; an unknown field is refused too.
pub fn import_options(
    fields: &[(String, String)],
) -> Result<sim_core::scenario::import::ImportOptions, DomainError> {
    let mut o = sim_core::scenario::import::ImportOptions::default();
    let number = |k: &str, v: &str| -> Result<f64, DomainError> {
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| DomainError::invalid(k, format!("'{v}' is not a finite number")))
    };
    for (k, v) in fields {
        match k.as_str() {
            "victims" => {
                o.victims = Some(v.trim().parse().map_err(|_| {
                    DomainError::invalid(k, format!("'{v}' is not a whole number from 1 to 100"))
                })?)
            }
            "seed" => {
                o.seed = v.trim().parse().map_err(|_| {
                    DomainError::invalid(k, format!("'{v}' is not a seed (0 to 2^64 - 1)"))
                })?
            }
            "name" => o.name = Some(v.trim().to_string()),
            "wall_height" => o.wall_height = Some(number(k, v)?),
            "cell_m" => o.cell_m = Some(number(k, v)?),
            "start" => {
                let (x, y) = v
                    .split_once(',')
                    .ok_or_else(|| DomainError::invalid(k, "expected x,y in m"))?;
                o.start = Some([number(k, x)?, number(k, y)?]);
            }
            other => {
                return Err(DomainError::invalid(
                    other,
                    "unknown field (expected files and victims, seed, name, wall_height, cell_m, start)",
                ));
            }
        }
    }
    Ok(o)
}

/// Import a site from uploaded files (never from the server's file system: a name in an
/// upload only finds another uploaded part) and store it as a scenario. A refused file
/// is a 422 naming the field (or `file`) with the file and line in the message; a taken
/// name is a conflict; nothing is stored unless the whole import succeeds.
pub async fn import(
    store: &dyn MissionStore,
    files: Vec<sim_core::scenario::import::Upload>,
    fields: &[(String, String)],
) -> Result<ImportedSite, Error> {
    use sim_core::scenario::import::{self as site, Limits};
    let opts = import_options(fields)?;
    if files.is_empty() {
        return Err(DomainError::invalid(
            "file",
            "no file uploaded: give a .wbt, a .map, or a ROS map's .yaml with its image",
        )
        .into());
    }
    // Parsing and conversion are CPU work: off the async executor.
    let got = tokio::task::spawn_blocking(move || site::import(&files, &opts, &Limits::default()))
        .await
        .map_err(|e| DomainError::invalid("file", format!("the import failed: {e}")))?
        .map_err(|e| {
            DomainError::invalid(
                e.field.clone().unwrap_or_else(|| "file".into()),
                e.to_string(),
            )
        })?;
    let s = got.scenario;
    crate::domain::catalog::validate_client(&s, "")?;
    if crate::domain::catalog::is_generated_name(&s.name) {
        return Err(DomainError::Conflict {
            code: "name_taken",
            message: format!(
                "'{}' has the form of a generated floor's name ('generated-…' or '…-gen-s…'): \
                 give another name",
                s.name
            ),
        }
        .into());
    }
    if builtin(&s.name).is_some() || store.scenario(&s.name).await?.is_some() {
        return Err(DomainError::Conflict {
            code: "name_taken",
            message: format!("a scenario named '{}' exists: give another name", s.name),
        }
        .into());
    }
    store.insert_scenario(&s).await?;
    Ok(ImportedSite {
        name: s.name.clone(),
        format: got.format.as_str(),
        skipped: got.skipped,
        scenario: crate::domain::model::ScenarioBrief::of(&s, false),
    })
}

//! `sar sweep`: the body of `POST /api/sweeps` run headless — expanded and checked by the
//! same code as the API ([`crate::domain::sweeps`]), every mission run in parallel across
//! cores (rayon) with a progress bar on stderr, and the grid printed as a table, as the
//! API's JSON (`--json`) or as its CSV (`--csv`).

use std::fmt::Write;
use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use sim_core::Scenario;

use super::CliError;
use super::report::{interval, num};
use super::run::run_mission;
use crate::app::sweeps::build_sweep;
use crate::domain::model::{
    BatchRecord, MissionBrief, MissionStatus, NewBatch, NewMission, RunResult,
};
use crate::domain::sweeps::{SweepRequest, SweepView, sweep_csv};
use crate::store::{DbLocation, LeasePolicy};

/// Flags of `sar sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// The sweep: a JSON file in the form of `POST /api/sweeps`'s body, `-` for stdin, or
    /// the JSON itself (starting with `{`).
    #[arg(value_name = "REQUEST")]
    pub request: String,
    /// A database whose stored scenarios the request may name (built-ins and generated
    /// scenarios need none).
    #[arg(long, value_name = "PATH|URL")]
    pub db: Option<DbLocation>,
    /// Frame rate for requests that give none, Hz (frames are not kept by `sar sweep`).
    #[arg(long, default_value_t = 10.0)]
    pub frame_rate: f64,
    /// Expand and check the request, print the preview, run nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Print the grid as the API's `GET /api/sweeps/{id}` JSON.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print the grid as the API's CSV.
    #[arg(long)]
    pub csv: bool,
}

pub(crate) fn read_request(arg: &str) -> Result<String, CliError> {
    if arg.trim_start().starts_with('{') {
        return Ok(arg.to_owned());
    }
    if arg == "-" {
        return std::io::read_to_string(std::io::stdin())
            .map_err(|e| CliError::input(format!("reading the request from stdin: {e}")));
    }
    let path = PathBuf::from(arg);
    std::fs::read_to_string(&path)
        .map_err(|e| CliError::input(format!("reading {}: {e}", path.display())))
}

/// `sar sweep`: plan, run, summarise, format.
pub fn execute(args: &SweepArgs) -> Result<String, CliError> {
    let text = read_request(&args.request)?;
    let req: SweepRequest = crate::domain::json::parse_json(text.as_bytes())
        .map_err(|e| CliError::input(format!("REQUEST: {}", field_message(&e))))?;
    let (plan, scenarios) = with_store(args.db.as_ref(), async |store| {
        // `sar sweep` keeps no frames: no recording budget applies.
        let unbounded = crate::domain::budget::RecordingBudget::UNBOUNDED;
        let plan = build_sweep(store, args.frame_rate, unbounded, req)
            .await
            .map_err(|e| CliError::input(format!("REQUEST: {}", field_message(&e))))?;
        let scenarios = point_scenarios(store, &plan.points).await?;
        Ok((plan, scenarios))
    })?;
    if args.dry_run {
        let preview = crate::domain::sweeps::SweepPreview::of(&plan);
        return super::scenarios::to_json(&preview);
    }
    let results = run_all(&plan.missions, &scenarios)?;
    let batch = finished_batch(&plan.batch, &plan.missions);
    let view = SweepView::new(batch, plan.spec, results);
    if args.csv {
        return Ok(sweep_csv(&view));
    }
    if args.json {
        return super::scenarios::to_json(&view);
    }
    Ok(format_grid(&view))
}

/// Run `f` over a scenario store: the database of `db` (its stored scenarios may be
/// named), or a scratch one removed afterwards (built-ins and generated scenarios need
/// none). `sar sweep` and `sar report` plan through it.
pub(crate) fn with_store<T>(
    db: Option<&DbLocation>,
    f: impl AsyncFnOnce(&dyn crate::store::MissionStore) -> Result<T, CliError>,
) -> Result<T, CliError> {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| CliError::input(format!("starting the runtime: {e}")))?;
    runtime.block_on(async {
        let scratch = tempfile_dir()?;
        let db = db
            .cloned()
            .unwrap_or_else(|| DbLocation::Sqlite(scratch.join("scenarios.db")));
        let store = crate::store::open(&db, LeasePolicy::default())
            .await
            .map_err(|e| CliError::input(format!("--db: {e:#}")))?;
        let done = f(store.as_ref()).await;
        store.close().await;
        let _ = std::fs::remove_dir_all(&scratch);
        done
    })
}

/// Each point's scenario content: generated and inline ones travel with the plan, named
/// ones are read from the store.
pub(crate) async fn point_scenarios(
    store: &dyn crate::store::MissionStore,
    points: &[crate::domain::sweeps::Point],
) -> Result<Vec<Scenario>, CliError> {
    let mut scenarios = Vec::with_capacity(points.len());
    for p in points {
        scenarios.push(match &p.scenario_spec {
            Some(s) => s.clone(),
            None => crate::app::scenarios::require(store, &p.scenario, "scenario")
                .await
                .map_err(|e| CliError::input(format!("REQUEST: {}", field_message(&e))))?,
        });
    }
    Ok(scenarios)
}

/// Run every mission on every core (rayon) with a progress bar on stderr: each in its
/// own inline scenario (a layout) or its point's (`scenarios`, by point index).
pub(crate) fn run_all(
    missions: &[NewMission],
    scenarios: &[Scenario],
) -> Result<Vec<(u32, RunResult)>, CliError> {
    let bar =
        ProgressBar::with_draw_target(Some(missions.len() as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} missions ({eta} left)",
    ) {
        bar.set_style(style);
    }
    let results = missions
        .par_iter()
        .map(|m| {
            let point = m.sweep_point.unwrap_or(0);
            // A layout travels with its mission; otherwise the point's scenario.
            let scenario = m
                .scenario_spec
                .as_ref()
                .unwrap_or(&scenarios[point as usize]);
            let r = run_mission(scenario, &m.spec.options());
            bar.inc(1);
            r.map(|r| (point, RunResult::of_this_build(r)))
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();
    Ok(results)
}

/// The batch record of `batch` with every one of its `missions` finished.
pub(crate) fn finished_batch(batch: &NewBatch, missions: &[NewMission]) -> BatchRecord {
    BatchRecord {
        id: batch.id,
        request: batch.request.clone(),
        created_at: batch.created_at,
        mission_count: missions.len() as i64,
        tags: batch.tags.clone(),
        note: batch.note.clone(),
        missions: missions
            .iter()
            .map(|m| MissionBrief {
                status: MissionStatus::Finished,
                ..MissionBrief::queued(m)
            })
            .collect(),
    }
}

/// A fresh scratch directory for the scenario store when no `--db` is given.
fn tempfile_dir() -> Result<PathBuf, CliError> {
    let dir = std::env::temp_dir().join(format!(
        "sar-sweep-{}-{}",
        std::process::id(),
        uuid::Uuid::new_v4().simple()
    ));
    std::fs::create_dir_all(&dir)
        .map_err(|e| CliError::input(format!("creating {}: {e}", dir.display())))?;
    Ok(dir)
}

/// An API error as the CLI says it (`field: message`, as the error displays itself).
pub(crate) fn field_message(e: &impl std::fmt::Display) -> String {
    e.to_string()
}

/// The text table: one line per point and team.
pub fn format_grid(v: &SweepView) -> String {
    let mut s = String::new();
    let axes: Vec<&str> = v.request.axes.iter().map(|a| a.name.as_str()).collect();
    let _ = writeln!(
        s,
        "sar sweep: {} points × {} teams × {} seeds = {} missions; axes: {}",
        v.points.len(),
        v.request.teams.len(),
        v.request.seeds.len(),
        v.run.mission_count,
        if axes.is_empty() {
            "none".to_owned()
        } else {
            axes.join(", ")
        }
    );
    let _ = writeln!(
        s,
        "RMST: restricted mean time to full rescue, failures counted; mean: over successful runs only"
    );
    let _ = writeln!(
        s,
        "{:>5}  {:<40} {:<9} {:>7} {:>9} {:<20} {:>9}  {:<24} {:>6}  {:<22}",
        "point",
        "values",
        "team",
        "success",
        "RMST s",
        "RMST 95 % CI",
        "mean s",
        "RMST ratio vs reference",
        "A12",
        "P(all by deadline)"
    );
    for p in &v.points {
        let values: Vec<String> = p
            .values
            .iter()
            .map(|(k, x)| match x {
                serde_json::Value::String(t) => format!("{k}={t}"),
                other => format!("{k}={other}"),
            })
            .collect();
        for (i, t) in v
            .request
            .teams
            .iter()
            .filter_map(|name| p.teams.get(&name.to_string()).map(|t| (name, t)))
            .enumerate()
        {
            let (name, t) = t;
            let team = t.team.to_string();
            if t.n == 0 {
                continue;
            }
            // A team's ratio against the reference, its own time divided.
            let (ratio, a12) = match p.comparisons.iter().find(|c| c.team == *name) {
                Some(c) => {
                    let mine = c.first == *name;
                    (
                        c.rmst
                            .map(|r| {
                                let (q, [lo, hi]) = if mine {
                                    (r.ratio, r.ratio_ci95)
                                } else {
                                    (
                                        1.0 / r.ratio,
                                        [1.0 / r.ratio_ci95[1], 1.0 / r.ratio_ci95[0]],
                                    )
                                };
                                format!("{q:.3} {}", interval(Some([lo, hi]), 3))
                            })
                            .unwrap_or_else(|| "—".into()),
                        num(
                            c.first_sooner_a12
                                .map(|e| if mine { e.a12 } else { 1.0 - e.a12 }),
                            3,
                        ),
                    )
                }
                None => (String::new(), String::new()),
            };
            let _ = writeln!(
                s,
                "{:>5}  {:<40} {:<9} {:>7} {:>9} {:<20} {:>9}  {:<24} {:>6}  {:<22}",
                if i == 0 {
                    p.index.to_string()
                } else {
                    String::new()
                },
                if i == 0 {
                    values.join(" ")
                } else {
                    String::new()
                },
                team,
                format!("{}/{}", t.succeeded, t.n),
                num(t.rmst_s, 1),
                interval(t.rmst_ci95, 1),
                num(t.mean_s, 1),
                ratio,
                a12,
                within(t.within_deadline.as_ref())
            );
        }
    }
    s.push_str(&format_crossovers(v));
    s
}

/// A probability within the deadline and its interval, e.g. `0.85 [0.70, 0.93]`.
pub fn within(w: Option<&crate::domain::stats::deadline::Within>) -> String {
    w.map_or_else(
        || "—".into(),
        |w| format!("{:.2} {}", w.probability, interval(Some(w.ci95), 2)),
    )
}

/// The crossovers of a sweep: per team against its reference along each numeric axis,
/// the sentence first, its warnings, then the curve point by point.
pub fn format_crossovers(v: &SweepView) -> String {
    let mut s = String::new();
    for c in &v.crossovers {
        let held: Vec<String> = c.values.iter().map(|(k, x)| format!("{k}={x}")).collect();
        let _ = writeln!(
            s,
            "\ncrossover of {} ÷ {} along {}{}:",
            c.first,
            c.second,
            c.axis,
            if held.is_empty() {
                String::new()
            } else {
                format!(" ({})", held.join(" "))
            }
        );
        let _ = writeln!(s, "  {}", c.crossover.sentence);
        for w in &c.crossover.warnings {
            let _ = writeln!(s, "  warning {}: {}", w.code, w.message);
        }
        let r = &c.crossover.rmst_ratio;
        let _ = writeln!(
            s,
            "  RMST ratio crosses 1 at {} 95 % CI {} (resamples without a crossing: {}); deadline {:.0} s: probabilities cross at {} 95 % CI {}",
            num(r.value, 2),
            interval(r.ci95, 2),
            num(r.no_crossing_share, 3),
            c.crossover.deadline_s,
            num(c.crossover.deadline.value, 2),
            interval(c.crossover.deadline.ci95, 2)
        );
        let _ = writeln!(
            s,
            "  {:>10} {:>6} {:>8} {:<18} {:<22} {:<22}",
            "value",
            "pairs",
            "ratio",
            "ratio 95 % CI",
            format!("P {}", c.first),
            format!("P {}", c.second)
        );
        for p in &c.crossover.points {
            let _ = writeln!(
                s,
                "  {:>10} {:>6} {:>8} {:<18} {:<22} {:<22}",
                p.x,
                p.pairs,
                num(p.ratio, 3),
                interval(p.ratio_ci95, 3),
                within(p.first_within.as_ref()),
                within(p.second_within.as_ref())
            );
        }
    }
    s
}

//! `sar report`: a site report (the body of `POST /api/reports`, from flags or a JSON
//! request) run headless — planned by the API's own code ([`crate::domain::reports`]),
//! every mission run in parallel across cores with a progress bar on stderr — printed as
//! its verdict first, then the ranked table, or as the API's JSON (`--json`).

use std::fmt::Write;
use std::path::PathBuf;

use clap::Args;
use serde_json::{Map, Value, json};
use sim_core::Team;

use super::CliError;
use super::compare::{parse_count_range, parse_seeds};
use super::report::{interval, num};
use super::run::{MissionFlags, parse_positive};
use super::sweep::{
    field_message, finished_batch, point_scenarios, read_request, run_all, with_store,
};
use crate::app::reports::build_report;
use crate::domain::model::MISSION_OPTIONS;
use crate::domain::reports::{ReportRequest, ReportView, duration_words, team_words};
use crate::store::DbLocation;

/// Flags of `sar report`.
#[derive(Debug, Clone, Args)]
pub struct ReportArgs {
    /// The report as JSON in the form of `POST /api/reports`'s body: a file, `-` for stdin,
    /// or the JSON itself. Without it the flags below make the request (the mission flags
    /// are not read with it).
    #[arg(value_name = "REQUEST", conflicts_with_all = ["scenario", "scenario_file", "compositions", "layouts", "seeds", "deadline", "level"])]
    pub request: Option<String>,
    /// The site: a built-in scenario (or one stored in `--db`).
    #[arg(long, value_name = "NAME", conflicts_with = "scenario_file")]
    pub scenario: Option<String>,
    /// The site: a scenario JSON file (e.g. from `sar scenario import`), sent inline.
    #[arg(long, value_name = "FILE")]
    pub scenario_file: Option<PathBuf>,
    /// The compositions fielded (default explorer_ugv,explorer_2ugv,uav_ugv,2uav_1ugv,2uav_2ugv).
    #[arg(long, value_name = "A,B,…", value_delimiter = ',')]
    pub compositions: Option<Vec<Team>>,
    /// Victim layouts on the site's floor, every composition on each (none: the site as it
    /// is).
    #[arg(long, value_name = "N")]
    pub layouts: Option<u32>,
    /// Victims per layout: `A..B` (inclusive) or `N` (default: the site's count).
    #[arg(long, value_name = "A..B", value_parser = parse_count_range, requires = "layouts")]
    pub victims: Option<[u32; 2]>,
    /// Rocks per layout: `A..B` (inclusive) or `N` (default 4..12).
    #[arg(long, value_name = "A..B", value_parser = parse_count_range, requires = "layouts")]
    pub rocks: Option<[u32; 2]>,
    /// Seed of the layouts' draws.
    #[arg(long, value_name = "N", requires = "layouts")]
    pub layout_seed: Option<u64>,
    /// Seeds every composition runs on every layout: `A..B`, `A..=B` or `N` (default 0).
    #[arg(long, value_name = "A..B", value_parser = parse_seeds)]
    pub seeds: Option<std::ops::Range<u64>>,
    /// The deadline, s (default the time limit).
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = parse_positive)]
    pub deadline: Option<f64>,
    /// The probability within the deadline a composition must reach, in (0, 1).
    #[arg(long, value_name = "P", allow_negative_numbers = true)]
    pub level: Option<f64>,
    /// What one drone costs (default 1: robots as the cost).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    pub cost_uav: Option<f64>,
    /// What one ground robot costs (default 1).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    pub cost_ugv: Option<f64>,
    /// Mission options (as for `sar run`).
    #[command(flatten)]
    pub mission: MissionFlags,
    /// A database whose stored scenarios `--scenario` may name.
    #[arg(long, value_name = "PATH|URL")]
    pub db: Option<DbLocation>,
    /// Print the report as the API's `GET /api/reports/{id}` JSON.
    #[arg(long)]
    pub json: bool,
}

impl ReportArgs {
    /// The request these flags make (the API's field names).
    fn request_from_flags(&self) -> Result<Map<String, Value>, CliError> {
        let mut m = Map::new();
        if let Some(name) = &self.scenario {
            m.insert("scenario".into(), json!(name));
        }
        if let Some(path) = &self.scenario_file {
            let s = super::scenarios::load_file(path)
                .map_err(|e| CliError::input(format!("--scenario-file {}", e.message)))?;
            m.insert("scenario_spec".into(), json!(s));
        }
        if self.scenario.is_none() && self.scenario_file.is_none() {
            return Err(CliError::input(
                "one of --scenario, --scenario-file or REQUEST is required",
            ));
        }
        if let Some(c) = &self.compositions {
            m.insert("compositions".into(), json!(c));
        }
        if let Some(count) = self.layouts {
            let mut l = json!({"count": count});
            if let Some(v) = self.victims {
                l["victims"] = json!(v);
            }
            if let Some(r) = self.rocks {
                l["rocks"] = json!(r);
            }
            if let Some(s) = self.layout_seed {
                l["seed"] = json!(s);
            }
            m.insert("layouts".into(), l);
        }
        if let Some(r) = &self.seeds {
            m.insert("seeds".into(), json!(r.clone().collect::<Vec<u64>>()));
        }
        if let Some(d) = self.deadline {
            m.insert("deadline_s".into(), json!(d));
        }
        if let Some(l) = self.level {
            m.insert("level".into(), json!(l));
        }
        if self.cost_uav.is_some() || self.cost_ugv.is_some() {
            m.insert(
                "costs".into(),
                json!({"uav": self.cost_uav.unwrap_or(1.0), "ugv": self.cost_ugv.unwrap_or(1.0)}),
            );
        }
        // The mission flags, by the API's option names (frames: none kept headless).
        let options = serde_json::to_value(self.mission.options(Team::UAV_UGV, 0))
            .map_err(|e| CliError::input(format!("serialising the options: {e}")))?;
        for o in MISSION_OPTIONS.iter().filter(|o| o.name != "frame_rate_hz") {
            if let Some(v) = options.get(o.name) {
                m.insert(o.name.into(), v.clone());
            }
        }
        Ok(m)
    }
}

/// A request field's name as its flag (`deadline_s` → `--deadline`), for messages.
fn as_flag(message: &str) -> String {
    const FLAGS: &[(&str, &str)] = &[
        ("deadline_s", "--deadline"),
        ("level", "--level"),
        ("costs.uav", "--cost-uav"),
        ("costs.ugv", "--cost-ugv"),
        ("compositions", "--compositions"),
        ("layouts", "--layouts"),
        ("seeds", "--seeds"),
        ("scenario_spec", "--scenario-file"),
        ("scenario", "--scenario"),
        ("time_limit_s", "--time-limit"),
    ];
    for (field, flag) in FLAGS {
        if message.starts_with(field) {
            return format!("{flag}: {message}");
        }
    }
    message.to_owned()
}

/// `sar report`: plan, run, rank, format.
pub fn execute(args: &ReportArgs) -> Result<String, CliError> {
    let (map, from_flags) = match &args.request {
        Some(r) => {
            let text = read_request(r)?;
            let v: Value = crate::domain::json::parse_json(text.as_bytes())
                .map_err(|e| CliError::input(format!("REQUEST: {}", field_message(&e))))?;
            match v {
                Value::Object(m) => (m, false),
                _ => return Err(CliError::input("REQUEST: must be a JSON object")),
            }
        }
        None => (args.request_from_flags()?, true),
    };
    let say = |e: &crate::app::Error| {
        let m = field_message(e);
        CliError::input(if from_flags {
            as_flag(&m)
        } else {
            format!("REQUEST: {m}")
        })
    };
    let (plan, scenarios) = with_store(args.db.as_ref(), async |store| {
        // No frames are kept headless: no recording budget, and none recorded.
        let unbounded = crate::domain::budget::RecordingBudget::UNBOUNDED;
        let plan = build_report(store, 0.0, unbounded, ReportRequest(map))
            .await
            .map_err(|e| say(&e))?;
        let scenarios = point_scenarios(store, std::slice::from_ref(&plan.point)).await?;
        Ok((plan, scenarios))
    })?;
    let results = run_all(&plan.missions, &scenarios)?;
    let batch = finished_batch(&plan.batch, &plan.missions);
    let view = ReportView::new(
        batch,
        plan.spec,
        results.into_iter().map(|(_, r)| r.result).collect(),
    );
    if args.json {
        return super::scenarios::to_json(&view);
    }
    Ok(format_report(&view))
}

/// The text report: the verdict, then the ranked table and the warnings.
pub fn format_report(v: &ReportView) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{}", v.verdict);
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "sar report: {} compositions × {} layouts × {} seeds = {} missions; deadline {}, level {} %",
        v.request.compositions.len(),
        v.site.layouts.max(1),
        v.request.seeds.len(),
        v.run.mission_count,
        duration_words(v.deadline_s),
        (v.level * 100.0).round()
    );
    let _ = writeln!(
        s,
        "P: Kaplan–Meier probability of reaching everyone within the deadline; RMST: restricted mean time to full rescue, failures counted"
    );
    let _ = writeln!(
        s,
        "{:>4}  {:<14} {:<28} {:>6} {:>7} {:>6} {:<16} {:>9} {:<20}",
        "rank", "team", "robots", "cost", "success", "P", "P 95 % CI", "RMST s", "RMST 95 % CI"
    );
    for (i, r) in v.table.iter().enumerate() {
        let w = r.within_deadline;
        let _ = writeln!(
            s,
            "{:>4}  {:<14} {:<28} {:>6} {:>7} {:>6} {:<16} {:>9} {:<20} {}",
            i + 1,
            r.team.to_string(),
            team_words(r.team),
            num(Some(r.cost), 1),
            format!("{}/{}", r.succeeded, r.n),
            num(w.map(|w| w.probability), 3),
            interval(w.map(|w| w.ci95), 3),
            num(r.rmst_s, 1),
            interval(r.rmst_ci95, 1),
            if v.cheapest == Some(r.team) {
                "← cheapest at the level"
            } else if r.meets_level {
                "meets the level"
            } else {
                ""
            }
        );
    }
    for w in &v.warnings {
        let _ = writeln!(s, "warning [{}]: {}", w.code, w.message);
    }
    s
}

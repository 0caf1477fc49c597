//! `sar scenarios` and `sar scenario generate|validate|show|import`, and how the other
//! commands load the scenario they are given (`--scenario NAME` or `--scenario-file FILE`).

use std::fmt::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use serde::Serialize;
use sim_core::Scenario;
use sim_core::scenario::{self, Obstacle};

use super::CliError;

/// Where a command's scenario comes from: exactly one of a built-in name or a JSON file.
#[derive(Debug, Clone, Args)]
#[group(required = true, multiple = false)]
pub struct ScenarioSource {
    /// A built-in scenario (see `sar scenarios`): scenario-1 or scenario-2.
    #[arg(long, value_name = "NAME")]
    pub scenario: Option<String>,
    /// A scenario JSON file (the format of the built-ins; validated before use).
    #[arg(long, value_name = "FILE")]
    pub scenario_file: Option<PathBuf>,
}

impl ScenarioSource {
    /// Load and validate the scenario, naming the flag (and field) on failure.
    pub fn load(&self) -> Result<Scenario, CliError> {
        match (&self.scenario, &self.scenario_file) {
            (Some(name), _) => builtin(name),
            (None, Some(path)) => load_file(path)
                .map_err(|e| CliError::input(format!("--scenario-file {}", e.message))),
            (None, None) => Err(CliError::input(
                "one of --scenario or --scenario-file is required",
            )),
        }
    }
}

/// A built-in scenario by name, or an error naming `--scenario` and the valid names.
pub fn builtin(name: &str) -> Result<Scenario, CliError> {
    scenario::builtin(name).ok_or_else(|| {
        CliError::input(format!(
            "--scenario: unknown scenario '{name}', expected one of: {}",
            scenario::builtin_names().join(", ")
        ))
    })
}

/// Read, parse and validate a scenario file. The error message starts with the path and
/// names the offending field, e.g. `s.json: victims[1].position: outside the arena`.
pub fn load_file(path: &Path) -> Result<Scenario, CliError> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{shown}: cannot read: {e}")))?;
    // `from_json` also validates.
    scenario::from_json(&text).map_err(|e| CliError::input(format!("{shown}: {e}")))
}

/// Flags of `sar scenarios`.
#[derive(Debug, Clone, Args)]
pub struct ListArgs {
    /// Print the list as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `sar scenario` subcommands.
#[derive(Debug, Clone, Subcommand)]
pub enum ScenarioCommand {
    /// Print a random, valid scenario as JSON (deterministic per seed).
    Generate(GenerateArgs),
    /// Check a scenario file; exit 1 with the offending field named if it is invalid.
    Validate {
        /// The scenario JSON file.
        file: PathBuf,
    },
    /// Print a built-in scenario's full data as JSON.
    Show {
        /// Built-in scenario name.
        name: String,
    },
    /// Import a site (a ROS map .yaml with its image, a Webots .wbt or a MovingAI .map)
    /// and print it as scenario JSON (docs/sites.md).
    Import(ImportArgs),
}

/// Flags of `sar scenario import`.
#[derive(Debug, Clone, Args)]
pub struct ImportArgs {
    /// The site's file: a ROS map .yaml (its image is read from beside it), a Webots .wbt
    /// or a MovingAI .map; the format comes from its extension and content.
    pub file: PathBuf,
    /// Place this many victims by seed on reachable floor instead of the file's (needed
    /// when the file has none).
    #[arg(long)]
    pub victims: Option<u32>,
    /// Seed of the victims' placement.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The scenario's name (default: the file's stem).
    #[arg(long)]
    pub name: Option<String>,
    /// Height of walls made from occupied cells, m (default 0.6, the study arena's).
    #[arg(long, value_name = "M")]
    pub wall_height: Option<f64>,
    /// Cell side of a MovingAI map, m (default 0.25).
    #[arg(long, value_name = "M")]
    pub cell_m: Option<f64>,
    /// Start point of both robots, `X,Y` in m (default: the file's, or the free point
    /// nearest the map's origin with room for the take-off pad).
    #[arg(long, value_name = "X,Y", value_parser = parse_point)]
    pub start: Option<[f64; 2]>,
}

fn parse_point(s: &str) -> Result<[f64; 2], String> {
    let (x, y) = s.split_once(',').ok_or("expected X,Y")?;
    let f = |v: &str| {
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or(format!("'{v}' is not a finite number"))
    };
    Ok([f(x)?, f(y)?])
}

/// `sar scenario import`: read the file (and, for a ROS map, the image its YAML names,
/// relative to the YAML), convert, print the scenario; what was skipped goes to stderr.
fn import(a: &ImportArgs) -> Result<String, CliError> {
    use sim_core::scenario::import::{self as site, ImportOptions, Limits, SiteFormat, Upload};
    let read = |path: &Path| {
        std::fs::read(path)
            .map_err(|e| CliError::input(format!("{}: cannot read: {e}", path.display())))
    };
    let main_name = a.file.file_name().map_or_else(
        || a.file.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let bytes = read(&a.file)?;
    let mut files = vec![Upload {
        name: main_name.clone(),
        bytes,
    }];
    let fail = |e: site::ParseError| CliError::input(format!("{}", e));
    if site::detect(&main_name, &files[0].bytes) == Some(SiteFormat::RosMap) {
        let meta = site::ros_map::parse_yaml(&main_name, &files[0].bytes).map_err(fail)?;
        let rel = site::ros_map::image_path(&main_name, &meta).map_err(fail)?;
        let dir = a.file.parent().unwrap_or(Path::new(""));
        let image = read(&dir.join(&rel))?;
        files.push(Upload {
            name: rel,
            bytes: image,
        });
    }
    let opts = ImportOptions {
        name: a.name.clone(),
        victims: a.victims,
        seed: a.seed,
        wall_height: a.wall_height,
        cell_m: a.cell_m,
        start: a.start,
    };
    let got = site::import(&files, &opts, &Limits::default()).map_err(fail)?;
    if !got.skipped.is_empty() {
        eprintln!("skipped: {}", got.skipped.join(", "));
    }
    to_json(&got.scenario)
}

/// Flags of `sar scenario generate`.
#[derive(Debug, Clone, Args)]
pub struct GenerateArgs {
    /// Seed of the generator.
    #[arg(long)]
    pub seed: u64,
    /// Number of rocks (default 10).
    #[arg(long, conflicts_with = "rocks_per_m2")]
    pub rocks: Option<usize>,
    /// Number of victims (default 3).
    #[arg(long, conflicts_with = "victims_per_100m2")]
    pub victims: Option<usize>,
    /// Side of the square floor, m (default the study's 4 × 4 m floor).
    #[arg(long, allow_negative_numbers = true)]
    pub arena_size: Option<f64>,
    /// Rocks per m² of floor instead of `--rocks` (rounded).
    #[arg(long, allow_negative_numbers = true)]
    pub rocks_per_m2: Option<f64>,
    /// Victims per 100 m² of floor instead of `--victims` (rounded, at least one).
    #[arg(long, allow_negative_numbers = true)]
    pub victims_per_100m2: Option<f64>,
}

/// One line of `sar scenarios`.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioInfo {
    /// Name to pass to `--scenario`.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Floor size (x, y), m.
    pub arena_size: [f64; 2],
    /// Number of victims.
    pub victims: usize,
    /// Number of rocks.
    pub rocks: usize,
    /// Number of boxes (the take-off pad is one).
    pub boxes: usize,
}

impl ScenarioInfo {
    /// Summarise a scenario.
    pub fn of(s: &Scenario) -> Self {
        let rocks = s
            .obstacles
            .iter()
            .filter(|o| matches!(o, Obstacle::Rock(_)))
            .count();
        Self {
            name: s.name.clone(),
            description: s.description.clone(),
            arena_size: s.arena.size,
            victims: s.victims.len(),
            rocks,
            boxes: s.obstacles.len() - rocks,
        }
    }
}

/// `value` as pretty JSON with a final newline: what every command's `--json` prints.
pub(crate) fn to_json<T: Serialize>(value: &T) -> Result<String, CliError> {
    let mut s = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::input(format!("serialising: {e}")))?;
    s.push('\n');
    Ok(s)
}

/// `sar scenarios`: the built-ins as a table or JSON.
pub fn list(args: &ListArgs) -> Result<String, CliError> {
    let infos: Vec<ScenarioInfo> = scenario::builtin_names()
        .iter()
        .map(|n| builtin(n).map(|s| ScenarioInfo::of(&s)))
        .collect::<Result<_, _>>()?;
    if args.json {
        return to_json(&infos);
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<12} {:>9} {:>7} {:>5} {:>5}  description",
        "name", "arena m", "victims", "rocks", "boxes"
    );
    for i in &infos {
        let _ = writeln!(
            s,
            "{:<12} {:>9} {:>7} {:>5} {:>5}  {}",
            i.name,
            format!("{}x{}", i.arena_size[0], i.arena_size[1]),
            i.victims,
            i.rocks,
            i.boxes,
            i.description
        );
    }
    Ok(s)
}

/// A generator request's error naming its flag: `.arena_size_m` → `--arena-size`,
/// `.rocks_per_m2` → `--rocks-per-m2`, ….
fn flag_error(e: &crate::domain::error::DomainError) -> String {
    match e {
        crate::domain::error::DomainError::Invalid { field, message } => {
            let name = field.trim_start_matches('.');
            let flag = match name {
                "arena_size_m" => "arena-size".to_owned(),
                other => other.replace('_', "-"),
            };
            format!("--{flag}: {message}")
        }
        other => other.to_string(),
    }
}

/// `sar scenario …`.
pub fn execute(command: &ScenarioCommand) -> Result<String, CliError> {
    match command {
        ScenarioCommand::Generate(a) => {
            // The API's generator request, so that the ranges and their messages are one.
            let params = crate::domain::sweeps::GeneratorRequest {
                seed: Some(a.seed),
                rocks: a.rocks,
                victims: a.victims,
                arena_size_m: a.arena_size,
                rocks_per_m2: a.rocks_per_m2,
                victims_per_100m2: a.victims_per_100m2,
            }
            .params("")
            .map_err(|e| CliError::input(flag_error(&e)))?;
            let s = scenario::generate(&params);
            // The generator promises validity; never print a scenario that is not.
            s.validate()
                .map_err(|e| CliError::input(format!("generated scenario is invalid: {e}")))?;
            // A crowded request yields fewer objects rather than an invalid scenario: say so
            // on stderr (stdout stays the scenario alone).
            let got = ScenarioInfo::of(&s);
            if got.rocks < params.rocks || got.victims < params.victims {
                eprintln!(
                    "warning: the floor is full: placed {} of {} rocks and {} of {} victims",
                    got.rocks, params.rocks, got.victims, params.victims
                );
            }
            to_json(&s)
        }
        ScenarioCommand::Validate { file } => {
            let s = load_file(file)?;
            let i = ScenarioInfo::of(&s);
            Ok(format!(
                "{}: valid scenario '{}' ({} victims, {} rocks, {} boxes)\n",
                file.display(),
                i.name,
                i.victims,
                i.rocks,
                i.boxes
            ))
        }
        ScenarioCommand::Show { name } => to_json(&builtin(name)?),
        ScenarioCommand::Import(a) => import(a),
    }
}

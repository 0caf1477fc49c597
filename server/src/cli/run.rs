//! `sar run`: one mission, as a readable mission report or (`--json`) the `MissionResult`.

use std::time::Instant;

use clap::Args;
use sim_core::{
    Detector, MissionError, MissionOptions, MissionResult, RadioOptions, Scenario, Spotting, Team,
    UgvPlanner, UgvStart, VisitOrder,
};

use super::CliError;
use super::scenarios::ScenarioSource;

/// Flags of `sar run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Which scenario.
    #[command(flatten)]
    pub source: ScenarioSource,
    /// Which team: uav_ugv (drone + ground robot), slam_ugv (ground robot alone), the
    /// exploring ground baseline explorer_ugv, or a composition such as 2uav_1ugv,
    /// slam_2ugv, explorer_2ugv (or give --uavs / --ugvs).
    #[arg(long, required_unless_present_any = ["uavs", "ugvs"])]
    pub team: Option<Team>,
    /// A team of this many UAVs (0–4; 0: SLAM ground robots alone), drone-guided UGVs
    /// with UAVs; overrides --team's UAV count.
    #[arg(long, value_name = "K")]
    pub uavs: Option<u8>,
    /// A team of this many UGVs (1–4); overrides --team's UGV count.
    #[arg(long, value_name = "M")]
    pub ugvs: Option<u8>,
    /// Seed of every random choice and noise source. Default 0, so that a bare `sar run`
    /// is reproducible (the API draws a random seed when none is given).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    pub seed: u64,
    /// Mission options shared with `sar compare`.
    #[command(flatten)]
    pub mission: MissionFlags,
    /// Print the MissionResult as JSON on stdout instead of the report.
    #[arg(long)]
    pub json: bool,
    /// Also write the run's replay trace to FILE as JSON: `{"result", "events", "frames"}`
    /// (frames at --frame-rate), for plotting or offline replay.
    #[arg(long, value_name = "FILE")]
    pub trace: Option<std::path::PathBuf>,
    /// Also write the run's recording to FILE as MCAP, for Foxglove or Lichtblick (see
    /// docs/recordings.md).
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<std::path::PathBuf>,
    /// Rate of the recorded frames, Hz (what --trace writes).
    #[arg(long, value_name = "HZ", default_value_t = 10.0, allow_negative_numbers = true,
          value_parser = parse_positive)]
    pub frame_rate: f64,
}

impl RunArgs {
    /// The team of `--team`, `--uavs`, `--ugvs` (the counts override the team's).
    pub fn team(&self) -> Result<Team, CliError> {
        let base = self.team.unwrap_or(Team::UAV_UGV);
        let team = if base.ugv_controller == sim_core::UgvController::Explorer {
            // --uavs and --ugvs size an explorer team, with drones or without.
            Team::drone_explorer(
                self.uavs.unwrap_or(base.uavs),
                self.ugvs.unwrap_or(base.ugvs),
            )
        } else if self.uavs.is_some() || self.ugvs.is_some() {
            Team::new(
                self.uavs.unwrap_or(base.uavs),
                self.ugvs.unwrap_or(base.ugvs),
            )
        } else {
            base
        };
        team.check().map_err(|(field, msg)| {
            let flag = field.strip_prefix("team.").unwrap_or("team");
            CliError::input(format!("--{flag}: {msg}"))
        })?;
        Ok(team)
    }
}

/// What `sar run --trace FILE` writes.
#[derive(serde::Serialize)]
struct Trace<'a> {
    /// With its simulation build, as `--json` prints it.
    result: &'a crate::domain::model::RunResult,
    events: &'a [sim_core::Event],
    frames: &'a [sim_core::Frame],
}

/// Mission options common to `sar run` and `sar compare` (names as in the API).
#[derive(Debug, Clone, Args)]
pub struct MissionFlags {
    /// UAV victim detector: frame (default), center_pixel, or supervisor (an ORACLE that
    /// reports true positions, kept to reproduce the reference code).
    #[arg(long, default_value_t = Detector::Frame)]
    pub detector: Detector,
    /// When the drone-guided UGV sets off: on_report (default) or after_search (the
    /// study's protocol).
    #[arg(long, default_value_t = UgvStart::OnReport)]
    pub ugv_start: UgvStart,
    /// Seeded sensor noise (GPS, IMU, gyro, IR, compass): on by default, as in the study's
    /// protocol; `--noise false` for the noise-free model (a bare `--noise` is on).
    #[arg(long, value_name = "BOOL", default_value_t = true, action = clap::ArgAction::Set,
          num_args = 0..=1, default_missing_value = "true")]
    pub noise: bool,
    /// Sensor-noise sources acting with noise on: `ir,gps,compass,imu` (the default), some
    /// of them, or `none` (docs/experiments.md).
    #[arg(long, value_name = "LIST", default_value = "ir,gps,compass,imu", value_parser = parse_sensor_noise)]
    pub sensor_noise: sim_core::SensorNoise,
    /// Field noise beyond the sensors', acting only with noise on: `tracks,gusts,camera`
    /// (the default), some of them, or `none` (docs/experiments.md).
    #[arg(long, value_name = "LIST", default_value = "tracks,gusts,camera", value_parser = parse_field_noise)]
    pub field_noise: sim_core::FieldNoise,
    /// Simulated-time limit, s.
    #[arg(long, value_name = "S", default_value_t = 600.0, allow_negative_numbers = true,
          value_parser = parse_positive)]
    pub time_limit: f64,
    /// Radio range, m (default: unlimited).
    #[arg(long, value_name = "M", allow_negative_numbers = true, value_parser = parse_positive)]
    pub radio_range: Option<f64>,
    /// Radio delivery latency in 8 ms physics steps.
    #[arg(long, value_name = "STEPS", default_value_t = 1)]
    pub radio_latency_steps: u32,
    /// Probability in [0, 1] that a radio message is lost.
    #[arg(long, value_name = "P", default_value_t = 0.0, allow_negative_numbers = true,
          value_parser = parse_probability)]
    pub radio_loss: f64,
    /// How the UGV finds its way: reference (the study's straight drive and blind
    /// detours) or grid_astar (an improvement: A* over its own IR map).
    #[arg(long, default_value_t = UgvPlanner::Reference)]
    pub ugv_planner: UgvPlanner,
    /// Where the SLAM robot places a spotted victim: reference (0.15 m ahead) or ranged
    /// (an improvement: from the camera image).
    #[arg(long, default_value_t = Spotting::Reference)]
    pub spotting: Spotting,
    /// Order of victim visits, both teams: fifo (the study's) or nearest.
    #[arg(long, default_value_t = VisitOrder::Fifo)]
    pub visit_order: VisitOrder,
    /// The SLAM robot's APPROACH gives up after this many metres; `none`: no limit, as in
    /// the reference.
    #[arg(long, value_name = "M|none", default_value = "1", allow_negative_numbers = true,
          value_parser = parse_limit)]
    pub approach_limit: Limit,
    /// A blind detour not reached within this many seconds is given up; `none`: no
    /// timeout, as in the reference.
    #[arg(long, value_name = "S|none", default_value = "8", allow_negative_numbers = true,
          value_parser = parse_limit)]
    pub avoid_timeout: Limit,
    /// SLAM teams of several ground robots share the victims they store over the radio
    /// (`true`, the default), or each keeps to its own sightings (`false`).
    #[arg(long, value_name = "BOOL", default_value_t = true, action = clap::ArgAction::Set)]
    pub share_sightings: bool,
    /// The explorer's own parameters as a JSON object, each member optional (e.g.
    /// `{"visit":"after_search","cell_m":0.1}`; see docs/baselines.md); read by explorer
    /// teams only.
    #[arg(long, value_name = "JSON", default_value = "{}", value_parser = parse_explorer)]
    pub explorer: sim_core::ExplorerOptions,
    /// The UAVs' batteries: `none` (unlimited, the study's model) or a JSON object, each
    /// member optional (e.g. `{"flight_s":600,"swap_s":60}`; default the DJI Mavic 2 Pro's
    /// 31 min, a 20 % reserve and a 120 s swap: docs/model.md §3.5).
    #[arg(long, value_name = "none|JSON", default_value = "{}", value_parser = parse_endurance)]
    pub endurance: sim_core::Endurance,
    /// How the UAVs follow their coverage paths: reference (the study's law, which passes
    /// each waypoint and at a long lane's end swings wide of the next) or lane (an
    /// improvement: holds the lane and stops at each waypoint; docs/model.md §3.3).
    #[arg(long, default_value_t = sim_core::uav::UavFlight::Reference)]
    pub uav_flight: sim_core::uav::UavFlight,
}

/// Parse `--endurance`: `none`, or a JSON object of the battery's members (absent members:
/// defaults).
pub fn parse_endurance(s: &str) -> Result<sim_core::Endurance, String> {
    if s == "none" {
        return Ok(sim_core::Endurance::Unlimited);
    }
    serde_json::from_str(s).map_err(|e| format!("not none or an endurance object: {e}"))
}

/// Parse `--explorer`: a JSON object of the explorer's options (absent members: defaults).
pub fn parse_explorer(s: &str) -> Result<sim_core::ExplorerOptions, String> {
    serde_json::from_str(s).map_err(|e| format!("not an explorer options object: {e}"))
}

/// A limit that the reference does not have: a finite number > 0, or `none`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit(pub Option<f64>);

/// Parse a [`Limit`]: a finite number > 0, or `none`.
pub fn parse_limit(s: &str) -> Result<Limit, String> {
    if s.eq_ignore_ascii_case("none") {
        return Ok(Limit(None));
    }
    parse_positive(s)
        .map(|v| Limit(Some(v)))
        .map_err(|e| format!("{e} (or 'none')"))
}

/// Parse a list of switched-on sources: `none`, or some of `names` comma-separated; one
/// flag per name, in order.
fn parse_sources<const N: usize>(s: &str, names: [&str; N]) -> Result<[bool; N], String> {
    let mut on = [false; N];
    if s.trim() == "none" {
        return Ok(on);
    }
    for part in s.split(',').map(str::trim) {
        let Some(i) = names.iter().position(|n| *n == part) else {
            return Err(format!(
                "unknown source '{part}': expected none, or a list of {}",
                names.join(", ")
            ));
        };
        on[i] = true;
    }
    Ok(on)
}

/// Parse `--sensor-noise`: `none`, or a comma-separated list of `ir`, `gps`, `compass` and
/// `imu`.
pub fn parse_sensor_noise(s: &str) -> Result<sim_core::SensorNoise, String> {
    let [ir, gps, compass, imu] = parse_sources(s, ["ir", "gps", "compass", "imu"])?;
    Ok(sim_core::SensorNoise {
        ir,
        gps,
        compass,
        imu,
    })
}

/// Parse `--field-noise`: `none`, or a comma-separated list of `tracks`, `gusts` and
/// `camera`.
pub fn parse_field_noise(s: &str) -> Result<sim_core::FieldNoise, String> {
    let [tracks, gusts, camera] = parse_sources(s, ["tracks", "gusts", "camera"])?;
    Ok(sim_core::FieldNoise {
        tracks,
        gusts,
        camera,
    })
}

impl MissionFlags {
    /// The API's mission options for `team` and `seed` with these flags.
    pub fn options(&self, team: Team, seed: u64) -> MissionOptions {
        MissionOptions {
            team,
            detector: self.detector,
            ugv_start: self.ugv_start,
            seed,
            noise: self.noise,
            field_noise: self.field_noise,
            sensor_noise: self.sensor_noise,
            time_limit_s: self.time_limit,
            radio: RadioOptions {
                range_m: self.radio_range,
                latency_steps: self.radio_latency_steps,
                loss: self.radio_loss,
            },
            ugv_planner: self.ugv_planner,
            spotting: self.spotting,
            visit_order: self.visit_order,
            approach_limit_m: self.approach_limit.0,
            avoid_timeout_s: self.avoid_timeout.0,
            share_sightings: self.share_sightings,
            explorer: self.explorer.clone(),
            endurance: self.endurance,
            uav_flight: self.uav_flight,
            ..MissionOptions::default()
        }
    }
}

/// A finite number > 0.
pub fn parse_positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("must be a finite number > 0, got '{s}'")),
    }
}

/// A probability in [0, 1].
pub fn parse_probability(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("must be a number in [0, 1], got '{s}'")),
    }
}

/// The CLI flag that sets a `MissionOptions` field, to name it in errors.
fn flag_of(field: &str) -> String {
    match field {
        "time_limit_s" => "--time-limit".into(),
        "frame_rate_hz" => "--frame-rate".into(),
        "radio.range_m" | "range_m" => "--radio-range".into(),
        "radio.latency_steps" | "latency_steps" => "--radio-latency-steps".into(),
        "radio.loss" | "loss" => "--radio-loss".into(),
        "approach_limit_m" => "--approach-limit".into(),
        "avoid_timeout_s" => "--avoid-timeout".into(),
        // An explorer member is a key of --explorer's JSON object.
        other if other.starts_with("explorer.") => {
            format!("--explorer {}", &other["explorer.".len()..])
        }
        other if other.starts_with("endurance.") => {
            format!("--endurance {}", &other["endurance.".len()..])
        }
        other => format!("--{}", other.replace('_', "-")),
    }
}

/// A `MissionError` as a CLI error naming the flag (options) or the scenario field.
pub fn mission_error(e: MissionError) -> CliError {
    match e {
        MissionError::Option(field, msg) => CliError::input(format!("{}: {msg}", flag_of(&field))),
        MissionError::Scenario(e) => CliError::input(format!("invalid scenario: {e}")),
    }
}

/// Run one whole mission and record its wall-clock time (sim-core reads no clock).
pub fn run_mission(
    scenario: &Scenario,
    options: &MissionOptions,
) -> Result<MissionResult, CliError> {
    let start = Instant::now();
    let mut result = sim_core::run(scenario, options).map_err(mission_error)?;
    result.set_wall_time(start.elapsed().as_secs_f64());
    Ok(result)
}

/// Frames a recording run holds before writing them to its MCAP file.
const MCAP_FRAMES_HELD: usize = 500;

/// `sar run --mcap FILE` without `--trace`: run the mission while writing its MCAP file
/// (a chunk of frames at a time, so a long mission never holds its frames), then the
/// result. The file is the one written of the whole recording at the end.
fn record_mcap(
    path: &std::path::Path,
    scenario: &Scenario,
    options: &MissionOptions,
) -> Result<MissionResult, CliError> {
    let started_at_ms = crate::domain::model::now_ms();
    let start = Instant::now();
    let mut m = sim_core::Mission::new(scenario, options).map_err(mission_error)?;
    let head = crate::recording::export::RecordingHead {
        mission_id: None,
        scenario,
        options,
        started_at_ms,
    };
    let mut stream = super::export::create_stream(path, &head)?;
    // The time spent writing is not the simulation's (as without --mcap).
    let mut writing = std::time::Duration::ZERO;
    let mut events = 0;
    loop {
        let going = m.step();
        if !going || m.frames().len() >= MCAP_FRAMES_HELD {
            let t0 = Instant::now();
            // The events so far before the frames recorded with them.
            stream.push_events(&m.events()[events..]);
            events = m.events().len();
            stream
                .push_frames(&m.take_frames())
                .map_err(|e| super::export::mcap_error(path, e))?;
            writing += t0.elapsed();
        }
        if !going {
            break;
        }
    }
    let mut result = m.result();
    result.set_wall_time(start.elapsed().saturating_sub(writing).as_secs_f64());
    super::export::close_stream(path, stream, Some(&result))?;
    Ok(result)
}

/// `sar run`: the report or JSON text to print.
pub fn execute(args: &RunArgs) -> Result<String, CliError> {
    let scenario = args.source.load()?;
    let options = MissionOptions {
        frame_rate_hz: args.frame_rate,
        ..args.mission.options(args.team()?, args.seed)
    };
    let result = if args.trace.is_none() && args.mcap.is_none() {
        run_mission(&scenario, &options)?
    } else if let (None, Some(path)) = (&args.trace, &args.mcap) {
        record_mcap(path, &scenario, &options)?
    } else {
        let started_at_ms = crate::domain::model::now_ms();
        let start = Instant::now();
        let mut m = sim_core::Mission::new(&scenario, &options).map_err(mission_error)?;
        while m.step() {}
        let mut result = m.result();
        result.set_wall_time(start.elapsed().as_secs_f64());
        if let Some(path) = &args.trace {
            let run = crate::domain::model::RunResult::of_this_build(result.clone());
            let trace = Trace {
                result: &run,
                events: m.events(),
                frames: m.frames(),
            };
            let write = || -> Result<(), String> {
                let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
                let mut w = std::io::BufWriter::new(file);
                serde_json::to_writer(&mut w, &trace).map_err(|e| e.to_string())?;
                std::io::Write::flush(&mut w).map_err(|e| e.to_string())
            };
            write().map_err(|e| {
                CliError::input(format!("--trace: cannot write '{}': {e}", path.display()))
            })?;
        }
        if let Some(path) = &args.mcap {
            let rec = crate::recording::MissionRecording {
                head: crate::recording::export::RecordingHead {
                    mission_id: None,
                    scenario: &scenario,
                    options: &options,
                    started_at_ms,
                },
                frames: m.frames(),
                events: m.events(),
                result: Some(&result),
            };
            super::export::write_file(path, &rec)?;
        }
        result
    };
    if args.json {
        // With the build of the simulation code that produced it, as the service stores it.
        let result = crate::domain::model::RunResult::of_this_build(result);
        let mut s = serde_json::to_string_pretty(&result)
            .map_err(|e| CliError::input(format!("serialising the result: {e}")))?;
        s.push('\n');
        Ok(s)
    } else {
        Ok(super::report::mission_report(&result))
    }
}

#[cfg(test)]
mod option_flags {
    use clap::{Args, Command};

    use super::{MissionFlags, RunArgs};
    use crate::domain::model::MISSION_OPTIONS;

    /// `--explorer` takes a JSON object of any of the explorer's members (the rest their
    /// defaults), refuses an unknown one, and its errors name the member.
    #[test]
    fn explorer_options_come_as_a_json_object() {
        let o = super::parse_explorer(r#"{"visit":"after_search"}"#).unwrap();
        assert_eq!(o.visit, sim_core::ExplorerVisit::AfterSearch);
        assert_eq!(o.cell_m, sim_core::ExplorerOptions::default().cell_m);
        assert!(
            super::parse_explorer(r#"{"zz":1}"#)
                .unwrap_err()
                .contains("zz")
        );
        assert_eq!(super::flag_of("explorer.cell_m"), "--explorer cell_m");
    }

    /// `--field-noise` takes `none` or a list of sources; the default is all three, and an
    /// unknown source is refused by name.
    #[test]
    fn field_noise_is_a_list_of_sources() {
        use sim_core::FieldNoise;
        let p = super::parse_field_noise;
        assert_eq!(p("none").unwrap(), FieldNoise::NONE);
        assert_eq!(p("tracks,gusts,camera").unwrap(), FieldNoise::ALL);
        assert_eq!(
            p("camera").unwrap(),
            FieldNoise {
                camera: true,
                ..FieldNoise::NONE
            }
        );
        assert!(p("camera,lens").unwrap_err().contains("'lens'"));
        let default = MISSION_OPTIONS
            .iter()
            .find(|o| o.name == "field_noise")
            .unwrap()
            .default;
        assert_eq!(serde_json::to_string(&FieldNoise::ALL).unwrap(), default);
        let s = super::parse_sensor_noise;
        assert_eq!(s("ir,gps,compass,imu").unwrap(), sim_core::SensorNoise::ALL);
        assert_eq!(s("none").unwrap(), sim_core::SensorNoise::NONE);
        assert!(s("ir,sonar").unwrap_err().contains("'sonar'"));
    }

    /// One protocol: the CLI's flags left out give the service's defaults
    /// ([`crate::domain::model::service_defaults`]: sensor and field noise on), for every
    /// kind of team, so `sar run`, `sar compare`, `sar teams` and `sar baselines` publish
    /// tables of the protocol the API runs.
    #[test]
    fn the_flags_default_to_the_services_defaults() {
        use clap::FromArgMatches;
        let m = MissionFlags::augment_args(Command::new("sar"))
            .try_get_matches_from(["sar"])
            .unwrap();
        let flags = MissionFlags::from_arg_matches(&m).unwrap();
        for team in [
            sim_core::Team::UAV_UGV,
            sim_core::Team::SLAM_UGV,
            sim_core::Team::EXPLORER_UGV,
            sim_core::Team::UAV_EXPLORER_UGV,
        ] {
            let cli = flags.options(team, 3);
            assert_eq!(
                cli,
                crate::domain::model::service_defaults(team, 3),
                "{team}"
            );
            assert!(cli.noise && cli.field_noise == sim_core::FieldNoise::ALL);
            let title = crate::domain::model::protocol_title(&cli);
            assert!(
                title.starts_with("protocol: service defaults (sensor + field noise on")
                    && !title.contains("except"),
                "{title}"
            );
        }
        let quiet = sim_core::MissionOptions {
            field_noise: sim_core::FieldNoise::NONE,
            ..flags.options(sim_core::Team::UAV_UGV, 0)
        };
        assert!(
            crate::domain::model::protocol_title(&quiet).ends_with("except field_noise none"),
            "{}",
            crate::domain::model::protocol_title(&quiet)
        );
    }

    /// Every mission option has the flags its declaration names, and every flag of the
    /// mission options is declared by one.
    #[test]
    fn every_option_has_its_flags() {
        let flags: Vec<String> = MissionFlags::augment_args(Command::new("sar"))
            .get_arguments()
            .filter_map(|a| a.get_long().map(|l| format!("--{l}")))
            .collect();
        let run: Vec<String> = RunArgs::augment_args(Command::new("sar"))
            .get_arguments()
            .filter_map(|a| a.get_long().map(|l| format!("--{l}")))
            .collect();
        for o in MISSION_OPTIONS {
            for flag in o.cli {
                assert!(run.iter().any(|f| f == flag), "{}: sar run {flag}", o.name);
            }
        }
        for flag in &flags {
            assert!(
                MISSION_OPTIONS
                    .iter()
                    .any(|o| o.cli.contains(&flag.as_str())),
                "{flag} sets no declared option"
            );
        }
    }
}

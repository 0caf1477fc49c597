//! The mission options a request may give, beside its scenario, team and seed: defaults
//! filled in and every value checked once, by sim-core's validator.

use serde::Deserialize;
use sim_core::mission::RadioOptions;
use sim_core::{
    Detector, Endurance, ExplorerOptions, MissionError, MissionOptions, Spotting, Team, UgvPlanner,
    UgvStart, VisitOrder,
};
use uuid::Uuid;

use super::*;
use crate::domain::error::DomainError;

/// One mission option, declared once: the name it has in every request, stored spec and
/// result (`options.<name>`), what it holds, its default, the values it takes, what it
/// does, whether it changes the simulated behaviour (and so is a sweep axis), the `sar`
/// flags that set it and the sweep axes it gives.
///
/// The structs that carry options (the requests, [`ProtocolRequest`], [`CommonOptions`],
/// [`MissionSpec`], [`BatchSpec`], sim-core's `MissionOptions`), the CLI and
/// `openapi.yaml` are held against [`MISSION_OPTIONS`] by tests that fail when one of
/// them lacks an option or has one that is not declared; the sweep axes are derived from
/// it ([`crate::domain::sweeps::AXES`] is checked against it the same way).
#[derive(Debug, Clone, Copy)]
pub struct OptionDecl {
    /// Field name in requests, specs and results.
    pub name: &'static str,
    /// What it holds (a type of `openapi.yaml`, or a JSON type with its unit).
    pub kind: &'static str,
    /// Its default as JSON (`server` for the server's `--frame-rate`).
    pub default: &'static str,
    /// The values it takes.
    pub range: &'static str,
    /// What it does.
    pub doc: &'static str,
    /// True when it changes what the robots do (a sweep axis); false for what only
    /// changes the record (the frame rate).
    pub changes_behaviour: bool,
    /// The `sar run` / `sar compare` / `sar teams` flags that set it.
    pub cli: &'static [&'static str],
    /// The sweep axes it gives (an object option gives one per member).
    pub axes: &'static [&'static str],
}

/// Every mission option a request may give, beside its scenario, team, seed and pace.
pub const MISSION_OPTIONS: &[OptionDecl] = &[
    OptionDecl {
        name: "detector",
        kind: "Detector",
        default: "\"frame\"",
        range: "frame, center_pixel, supervisor",
        doc: "how the UAV finds victims in its camera image",
        changes_behaviour: true,
        cli: &["--detector"],
        axes: &["detector"],
    },
    OptionDecl {
        name: "ugv_start",
        kind: "UgvStart",
        default: "\"on_report\"",
        range: "on_report, after_search",
        doc: "when the drone-guided UGV sets off",
        changes_behaviour: true,
        cli: &["--ugv-start"],
        axes: &["ugv_start"],
    },
    OptionDecl {
        name: "noise",
        kind: "boolean",
        default: "true",
        range: "true, false",
        doc: "seeded sensor noise (GPS, IMU, gyro, IR, compass): on, as in the study's protocol",
        changes_behaviour: true,
        cli: &["--noise"],
        axes: &["noise"],
    },
    OptionDecl {
        name: "sensor_noise",
        kind: "SensorNoise",
        default: "{\"ir\":true,\"gps\":true,\"compass\":true,\"imu\":true}",
        range: "ir, gps, compass, imu: true or false",
        doc: "which sensor-noise sources act with noise on (IR table noise, GPS, the ground robots' compass, the UAVs' inertial unit and gyro); one switched off still draws, so the others are unchanged",
        changes_behaviour: true,
        cli: &["--sensor-noise"],
        axes: &[
            "sensor_noise.ir",
            "sensor_noise.gps",
            "sensor_noise.compass",
            "sensor_noise.imu",
        ],
    },
    OptionDecl {
        name: "field_noise",
        kind: "FieldNoise",
        default: "{\"tracks\":true,\"gusts\":true,\"camera\":true}",
        range: "tracks, gusts, camera: true or false",
        doc: "field noise beyond the sensors' (track speed errors, UAV gusts, camera pixel noise), acting only with noise on",
        changes_behaviour: true,
        cli: &["--field-noise"],
        axes: &[
            "field_noise.tracks",
            "field_noise.gusts",
            "field_noise.camera",
        ],
    },
    OptionDecl {
        name: "time_limit_s",
        kind: "number, s",
        default: "600.0",
        range: "> 0",
        doc: "simulated-time limit of the mission",
        changes_behaviour: true,
        cli: &["--time-limit"],
        axes: &["time_limit_s"],
    },
    OptionDecl {
        name: "frame_rate_hz",
        kind: "number, Hz",
        default: "server",
        range: "≥ 0 (0: record none)",
        doc: "rate of the recorded frames (the server's `--frame-rate` when absent); 0 records none (no replay or MCAP; results as usual)",
        changes_behaviour: false,
        cli: &["--frame-rate"],
        axes: &[],
    },
    OptionDecl {
        name: "radio",
        kind: "RadioOptions",
        default: "{\"range_m\":null,\"latency_steps\":1,\"loss\":0.0}",
        range: "range_m > 0 or null, latency_steps >= 0, loss 0 to 1",
        doc: "the radio link between the robots",
        changes_behaviour: true,
        cli: &["--radio-range", "--radio-latency-steps", "--radio-loss"],
        axes: &["radio.latency_steps", "radio.loss", "radio.range_m"],
    },
    OptionDecl {
        name: "ugv_planner",
        kind: "UgvPlanner",
        default: "\"reference\"",
        range: "reference, grid_astar",
        doc: "how the UGV finds its way",
        changes_behaviour: true,
        cli: &["--ugv-planner"],
        axes: &["ugv_planner"],
    },
    OptionDecl {
        name: "spotting",
        kind: "Spotting",
        default: "\"reference\"",
        range: "reference, ranged",
        doc: "where the SLAM robot places a spotted victim",
        changes_behaviour: true,
        cli: &["--spotting"],
        axes: &["spotting"],
    },
    OptionDecl {
        name: "visit_order",
        kind: "VisitOrder",
        default: "\"fifo\"",
        range: "fifo, nearest",
        doc: "order of the victim visits, both teams",
        changes_behaviour: true,
        cli: &["--visit-order"],
        axes: &["visit_order"],
    },
    OptionDecl {
        name: "approach_limit_m",
        kind: "ApproachLimit",
        default: "1.0",
        range: "> 0, or null: no limit (the reference's)",
        doc: "the SLAM robot's APPROACH gives up after driving this far",
        changes_behaviour: true,
        cli: &["--approach-limit"],
        axes: &["approach_limit_m"],
    },
    OptionDecl {
        name: "avoid_timeout_s",
        kind: "AvoidTimeout",
        default: "8.0",
        range: "> 0, or null: no timeout (the reference's)",
        doc: "a blind detour not reached within this time is given up",
        changes_behaviour: true,
        cli: &["--avoid-timeout"],
        axes: &["avoid_timeout_s"],
    },
    OptionDecl {
        name: "share_sightings",
        kind: "boolean",
        default: "true",
        range: "true, false",
        doc: "SLAM teams of several ground robots share the victims they store",
        changes_behaviour: true,
        cli: &["--share-sightings"],
        axes: &["share_sightings"],
    },
    OptionDecl {
        name: "explorer",
        kind: "ExplorerOptions",
        default: "{\"visit\":\"immediate\",\"cell_m\":0.05,\"seen_range_m\":2.0,\"seen_min_m\":0.2,\"fov_margin_rad\":0.1,\"min_blob_px\":100.0,\"look_period_s\":0.1,\"map_period_s\":0.2,\"inflation_m\":0.12,\"gate_chi2\":9.21,\"min_sightings\":2,\"bearing_sigma_rad\":0.03,\"range_sigma_frac\":0.25,\"extent_sigma_m\":0.05,\"near_edge_offset_m\":0.04,\"bearing_prior_m\":0.6,\"bearing_prior_sigma_m\":1.0,\"min_frontier_cells\":3,\"cost_offset_m\":0.5,\"replan_s\":2.0,\"replan_min_s\":0.5,\"stuck_s\":15.0,\"visit_tolerance_m\":0.05}",
        range: "each member optional, with its range (docs/baselines.md); visit: immediate, after_search",
        doc: "the explorer ground robot's own parameters (read by explorer teams only)",
        changes_behaviour: true,
        cli: &["--explorer"],
        axes: &[
            "explorer.bearing_prior_m",
            "explorer.bearing_prior_sigma_m",
            "explorer.bearing_sigma_rad",
            "explorer.cell_m",
            "explorer.cost_offset_m",
            "explorer.extent_sigma_m",
            "explorer.fov_margin_rad",
            "explorer.gate_chi2",
            "explorer.inflation_m",
            "explorer.look_period_s",
            "explorer.map_period_s",
            "explorer.min_blob_px",
            "explorer.min_frontier_cells",
            "explorer.min_sightings",
            "explorer.near_edge_offset_m",
            "explorer.range_sigma_frac",
            "explorer.replan_min_s",
            "explorer.replan_s",
            "explorer.seen_min_m",
            "explorer.seen_range_m",
            "explorer.stuck_s",
            "explorer.visit",
            "explorer.visit_tolerance_m",
        ],
    },
    OptionDecl {
        name: "endurance",
        kind: "Endurance",
        default: "{\"flight_s\":1860.0,\"reserve_fraction\":0.2,\"swap_s\":120.0}",
        range: "\"none\" (unlimited), or flight_s > 0 to 21600, reserve_fraction 0 to 0.9, swap_s 0 to 3600 (each optional); a path out of one battery's reach is refused",
        doc: "the UAVs' batteries: flight time per battery (the DJI Mavic 2 Pro's 31 min), the reserve kept for landing, the swap on the pad (docs/model.md §3.5); read by teams with UAVs only",
        changes_behaviour: true,
        cli: &["--endurance"],
        axes: &[
            "endurance",
            "endurance.flight_s",
            "endurance.reserve_fraction",
            "endurance.swap_s",
        ],
    },
    OptionDecl {
        name: "uav_flight",
        kind: "UavFlight",
        default: "\"reference\"",
        range: "reference, lane",
        doc: "how the UAVs follow their coverage paths: the study's law (passes each waypoint; on long lanes it swings wide of the next lane and flies off it) or lane (an improvement: holds the lane, stops at each waypoint; docs/model.md §3.3); read by teams with UAVs only",
        changes_behaviour: true,
        cli: &["--uav-flight"],
        axes: &["uav_flight"],
    },
];

/// Options whose default in a request (the study's protocol: Webots always applies its
/// noise) differs from sim-core's library default (the study's noise-free models, so that
/// a library user gets the exact models unless asking for noise): `noise` (false) and
/// `field_noise` (none).
pub const NOISE_FREE_IN_SIM_CORE: &[&str] = &["noise", "field_noise"];

/// Options of sim-core's `MissionOptions` that the service does not offer: every mission
/// it runs has them at sim-core's default. Each sim-core option must be declared here or
/// in [`MISSION_OPTIONS`], so that a new one cannot go unnoticed.
pub const SIM_ONLY_OPTIONS: &[&str] = &[];

/// Present-or-absent for a field where `null` is a value (e.g. `approach_limit_m: null`,
/// no limit): absent → `None`, `null` → `Some(None)`, a number → `Some(Some(n))`.
pub fn explicit<'de, D, T>(d: D) -> Result<Option<Option<T>>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    Option::<T>::deserialize(d).map(Some)
}

/// The strong-baseline options beside the study's protocol, as requested (absent fields
/// take the study's defaults; see `MissionOptions`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ProtocolRequest {
    /// `ugv_planner`.
    pub ugv_planner: Option<UgvPlanner>,
    /// `spotting`.
    pub spotting: Option<Spotting>,
    /// `visit_order`.
    pub visit_order: Option<VisitOrder>,
    /// `approach_limit_m` (`Some(None)`: null, no limit).
    pub approach_limit_m: Option<Option<f64>>,
    /// `avoid_timeout_s` (`Some(None)`: null, no timeout).
    pub avoid_timeout_s: Option<Option<f64>>,
    /// `share_sightings`.
    pub share_sightings: Option<bool>,
    /// `explorer` (absent members take sim-core's defaults).
    pub explorer: Option<ExplorerOptions>,
    /// `endurance` (absent members take sim-core's defaults).
    pub endurance: Option<Endurance>,
    /// `uav_flight`.
    pub uav_flight: Option<sim_core::uav::UavFlight>,
}

/// The mission-option fields of a request as sent (absent: the service's defaults), for
/// [`CommonOptions::parse`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OptionsRequest {
    /// `detector`.
    pub detector: Option<Detector>,
    /// `ugv_start`.
    pub ugv_start: Option<UgvStart>,
    /// `noise` (default on).
    pub noise: Option<bool>,
    /// `field_noise` (default all sources).
    pub field_noise: Option<sim_core::FieldNoise>,
    /// `sensor_noise` (default all sources).
    pub sensor_noise: Option<sim_core::SensorNoise>,
    /// `time_limit_s`.
    pub time_limit_s: Option<f64>,
    /// `frame_rate_hz` (default: the server's).
    pub frame_rate_hz: Option<f64>,
    /// `radio`.
    pub radio: Option<RadioOptions>,
    /// The strong-baseline options.
    pub protocol: ProtocolRequest,
}

/// Options shared by single missions and batches, validated; field names as in requests.
#[derive(Debug, Clone)]
pub struct CommonOptions {
    /// Detector.
    pub detector: Detector,
    /// UGV departure protocol.
    pub ugv_start: UgvStart,
    /// Noise on.
    pub noise: bool,
    /// Field noise sources.
    pub field_noise: sim_core::FieldNoise,
    /// Sensor-noise sources.
    pub sensor_noise: sim_core::SensorNoise,
    /// Time limit, s.
    pub time_limit_s: f64,
    /// Frame rate, Hz.
    pub frame_rate_hz: f64,
    /// Radio model.
    pub radio: RadioOptions,
    /// How the UGV finds its way.
    pub ugv_planner: UgvPlanner,
    /// Where the SLAM robot places a spotted victim.
    pub spotting: Spotting,
    /// Order of victim visits.
    pub visit_order: VisitOrder,
    /// SLAM APPROACH limit, m (`None`: none).
    pub approach_limit_m: Option<f64>,
    /// Blind-detour timeout, s (`None`: none).
    pub avoid_timeout_s: Option<f64>,
    /// SLAM teams share sightings.
    pub share_sightings: bool,
    /// The explorer's own parameters.
    pub explorer: ExplorerOptions,
    /// The UAVs' batteries.
    pub endurance: Endurance,
    /// How the UAVs follow their paths.
    pub uav_flight: sim_core::uav::UavFlight,
}

/// What single-mission and batch requests share: their mission-option fields, parsed by
/// one [`CommonOptions::parse`].
macro_rules! request_options {
    ($($request:ty),*) => {$(
        impl $request {
            /// The request's strong-baseline options.
            pub fn protocol(&self) -> ProtocolRequest {
                ProtocolRequest {
                    ugv_planner: self.ugv_planner,
                    spotting: self.spotting,
                    visit_order: self.visit_order,
                    approach_limit_m: self.approach_limit_m,
                    avoid_timeout_s: self.avoid_timeout_s,
                    share_sightings: self.share_sightings,
                    explorer: self.explorer.clone(),
                    endurance: self.endurance,
                    uav_flight: self.uav_flight,
                }
            }

            /// The request's mission options with defaults filled in (the frame rate's is
            /// the server's), checked once; errors name the field.
            pub fn options(&self, default_frame_rate: f64) -> Result<CommonOptions, DomainError> {
                CommonOptions::parse(
                    OptionsRequest {
                        detector: self.detector,
                        ugv_start: self.ugv_start,
                        noise: self.noise,
                        field_noise: self.field_noise,
                        sensor_noise: self.sensor_noise,
                        time_limit_s: self.time_limit_s,
                        frame_rate_hz: self.frame_rate_hz,
                        radio: self.radio.clone(),
                        protocol: self.protocol(),
                    },
                    default_frame_rate,
                )
            }
        }
    )*};
}

request_options!(MissionRequest, BatchRequest);

impl CommonOptions {
    /// Apply defaults (the frame rate's is `default_frame_rate`) and check ranges; errors
    /// name the request field.
    pub fn parse(req: OptionsRequest, default_frame_rate: f64) -> Result<Self, DomainError> {
        let OptionsRequest {
            detector,
            ugv_start,
            noise,
            field_noise,
            sensor_noise,
            time_limit_s,
            frame_rate_hz,
            radio,
            protocol,
        } = req;
        let defaults = MissionOptions::default();
        let time_limit_s = time_limit_s.unwrap_or(defaults.time_limit_s);
        let frame_rate_hz = frame_rate_hz.unwrap_or(default_frame_rate);
        let radio = radio.unwrap_or_default();
        let common = Self {
            detector: detector.unwrap_or_default(),
            ugv_start: ugv_start.unwrap_or_default(),
            // The study's protocol: Webots always applies its sensor noise.
            noise: noise.unwrap_or(true),
            field_noise: field_noise.unwrap_or(sim_core::FieldNoise::ALL),
            sensor_noise: sensor_noise.unwrap_or(sim_core::SensorNoise::ALL),
            time_limit_s,
            frame_rate_hz,
            radio,
            ugv_planner: protocol.ugv_planner.unwrap_or_default(),
            spotting: protocol.spotting.unwrap_or_default(),
            visit_order: protocol.visit_order.unwrap_or_default(),
            approach_limit_m: protocol
                .approach_limit_m
                .unwrap_or(defaults.approach_limit_m),
            avoid_timeout_s: protocol.avoid_timeout_s.unwrap_or(defaults.avoid_timeout_s),
            share_sightings: protocol.share_sightings.unwrap_or(defaults.share_sightings),
            explorer: protocol.explorer.unwrap_or_default(),
            endurance: protocol.endurance.unwrap_or_default(),
            uav_flight: protocol.uav_flight.unwrap_or_default(),
        };
        // sim-core's validator is the one check of every mission option.
        let probe = MissionSpec::new(String::new(), Team::UAV_UGV, 0, &common, None);
        probe.options().validate().map_err(|e| match e {
            MissionError::Option(field, msg) => DomainError::invalid(&field, msg),
            MissionError::Scenario(e) => DomainError::invalid("scenario", e.to_string()),
        })?;
        Ok(common)
    }
}

/// The service's defaults: the options of a mission request that sets none of them
/// (sensor and field noise on, the study's controllers with the default limits), for
/// `team` and `seed`. The one protocol of every published table: `sar run`, `sar compare`,
/// `sar teams` and `sar baselines` default to it (the CLI's flags are checked against it
/// by a test in `cli/run.rs`), and so does the API.
pub fn service_defaults(team: Team, seed: u64) -> MissionOptions {
    let common = CommonOptions::parse(
        OptionsRequest::default(),
        MissionOptions::default().frame_rate_hz,
    )
    .expect("the service's defaults are valid");
    MissionSpec::new(String::new(), team, seed, &common, None).options()
}

/// The protocol of missions run with `options` (any team or seed), for a table's title:
/// `protocol: service defaults (sensor + field noise on, …)`, or the service's defaults
/// and the options that differ from them (`protocol: service defaults except
/// field_noise none, …`). The frame rate is not named (it changes no outcome).
pub fn protocol_title(options: &MissionOptions) -> String {
    let defaults = service_defaults(options.team, options.seed);
    let d = &defaults;
    let base = format!(
        "service defaults (sensor + field noise on, detector {}, ugv_start {}, planner {}, \
         visit order {}, time limit {} s)",
        d.detector, d.ugv_start, d.ugv_planner, d.visit_order, d.time_limit_s
    );
    let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) = (
        serde_json::to_value(options),
        serde_json::to_value(&defaults),
    ) else {
        return format!("protocol: {base}");
    };
    let differs: Vec<String> = a
        .iter()
        .filter(|(k, v)| k.as_str() != "frame_rate_hz" && b.get(k.as_str()) != Some(v))
        .map(|(k, v)| match (k.as_str(), v) {
            ("noise", serde_json::Value::Bool(false)) => "noise off".to_owned(),
            ("field_noise" | "sensor_noise", v) => format!("{k} {}", sources(v)),
            (_, serde_json::Value::String(s)) => format!("{k} {s}"),
            (_, v) => format!("{k} {v}"),
        })
        .collect();
    if differs.is_empty() {
        format!("protocol: {base}")
    } else {
        format!("protocol: {base} except {}", differs.join(", "))
    }
}

/// A noise-sources object (`{"tracks": true, …}`) as the CLI writes it: `tracks,gusts`
/// or `none`.
fn sources(v: &serde_json::Value) -> String {
    let on: Vec<&str> = v
        .as_object()
        .map(|o| {
            o.iter()
                .filter(|(_, on)| on.as_bool() == Some(true))
                .map(|(k, _)| k.as_str())
                .collect()
        })
        .unwrap_or_default();
    if on.is_empty() {
        "none".into()
    } else {
        on.join(",")
    }
}

/// Check an optional `pace`.
pub fn parse_pace(pace: Option<f64>) -> Result<Option<f64>, DomainError> {
    match pace {
        Some(p) if !(p.is_finite() && p > 0.0 && p <= MAX_PACE) => Err(DomainError::invalid(
            "pace",
            format!("must be > 0 and <= {MAX_PACE} (or absent: as fast as possible)"),
        )),
        p => Ok(p),
    }
}

/// A random seed below [`RANDOM_SEED_BOUND`].
pub fn random_seed() -> u64 {
    Uuid::new_v4().as_u64_pair().0 % RANDOM_SEED_BOUND
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use super::*;

    #[test]
    fn common_options_name_the_bad_field() {
        let bad = |tl: Option<f64>, fr: Option<f64>, radio: Option<RadioOptions>| {
            CommonOptions::parse(
                OptionsRequest {
                    time_limit_s: tl,
                    frame_rate_hz: fr,
                    radio,
                    ..OptionsRequest::default()
                },
                10.0,
            )
            .unwrap_err()
            .field()
            .map(str::to_owned)
        };
        assert_eq!(bad(Some(0.0), None, None).as_deref(), Some("time_limit_s"));
        assert_eq!(bad(Some(1e9), None, None).as_deref(), Some("time_limit_s"));
        assert_eq!(
            bad(None, Some(-1.0), None).as_deref(),
            Some("frame_rate_hz")
        );
        let radio = RadioOptions {
            loss: 1.5,
            ..Default::default()
        };
        assert_eq!(bad(None, None, Some(radio)).as_deref(), Some("radio.loss"));
        let ok = CommonOptions::parse(OptionsRequest::default(), 10.0).unwrap();
        assert_eq!(
            (ok.approach_limit_m, ok.avoid_timeout_s),
            (Some(1.0), Some(8.0))
        );
        let protocol = |approach: Option<Option<f64>>| ProtocolRequest {
            approach_limit_m: approach,
            ..ProtocolRequest::default()
        };
        let p = |approach| {
            CommonOptions::parse(
                OptionsRequest {
                    protocol: protocol(approach),
                    ..OptionsRequest::default()
                },
                10.0,
            )
        };
        assert_eq!(
            p(Some(None)).unwrap().approach_limit_m,
            None,
            "null: no limit"
        );
        assert_eq!(
            p(Some(Some(-1.0))).unwrap_err().field(),
            Some("approach_limit_m"),
            "sim-core's validator names the field"
        );
        assert_eq!((ok.time_limit_s, ok.frame_rate_hz), (600.0, 10.0));
        // The explorer's options: sim-core's check names the member.
        let explorer = |o: ExplorerOptions| {
            CommonOptions::parse(
                OptionsRequest {
                    protocol: ProtocolRequest {
                        explorer: Some(o),
                        ..ProtocolRequest::default()
                    },
                    ..OptionsRequest::default()
                },
                10.0,
            )
        };
        let bad = ExplorerOptions {
            cell_m: 1.0,
            ..ExplorerOptions::default()
        };
        assert_eq!(explorer(bad).unwrap_err().field(), Some("explorer.cell_m"));
        let fine = ExplorerOptions {
            cell_m: 0.1,
            ..ExplorerOptions::default()
        };
        assert_eq!(explorer(fine).unwrap().explorer.cell_m, 0.1);
        assert!(parse_pace(Some(0.0)).is_err());
        assert_eq!(parse_pace(Some(10.0)).unwrap(), Some(10.0));
    }

    #[test]
    fn random_seeds_fit_in_a_javascript_number() {
        for _ in 0..100 {
            assert!(random_seed() < RANDOM_SEED_BOUND);
        }
    }

    /// The field names a request type accepts, read from serde's refusal of an unknown one.
    fn accepted_fields(refusal: &crate::domain::error::DomainError) -> BTreeSet<String> {
        let message = refusal.to_string();
        let list = message
            .split("expected one of ")
            .nth(1)
            .unwrap_or_else(|| panic!("not an unknown-field refusal: {message}"));
        list.split(", ")
            .map(|f| f.trim_matches('`').to_string())
            .collect()
    }

    fn declared() -> BTreeSet<String> {
        MISSION_OPTIONS.iter().map(|o| o.name.to_string()).collect()
    }

    fn without(set: BTreeSet<String>, others: &[&str]) -> BTreeSet<String> {
        set.into_iter()
            .filter(|f| !others.contains(&f.as_str()))
            .collect()
    }

    fn keys(v: &serde_json::Value) -> BTreeSet<String> {
        v.as_object().unwrap().keys().cloned().collect()
    }

    #[test]
    fn every_option_is_declared_once_and_carried_by_every_struct() {
        use crate::domain::json::{parse_json, parse_value};
        let mut names: Vec<&str> = MISSION_OPTIONS.iter().map(|o| o.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(
            names.len(),
            MISSION_OPTIONS.len(),
            "an option is declared twice"
        );

        // The requests: a single mission, a batch, a sweep's point.
        let refusal = parse_json::<MissionRequest>(br#"{"team": "uav_ugv", "zz": 1}"#).unwrap_err();
        let mission = without(
            accepted_fields(&refusal),
            &["scenario", "scenario_spec", "team", "seed", "pace"],
        );
        assert_eq!(mission, declared(), "MissionRequest");
        let refusal = parse_json::<BatchRequest>(br#"{"zz": 1}"#).unwrap_err();
        let batch = without(
            accepted_fields(&refusal),
            &[
                "scenario",
                "scenarios",
                "teams",
                "seeds",
                "seed_start",
                "count",
                "layouts",
                "until_ci_half_width",
                "max_count",
                "tags",
                "note",
            ],
        );
        assert_eq!(batch, declared(), "BatchRequest");
        let refusal =
            parse_value::<crate::domain::sweeps::PointRequest>(serde_json::json!({"zz": 1}))
                .unwrap_err();
        let point = without(
            accepted_fields(&refusal),
            &[
                "scenario",
                "generator",
                "layouts",
                "uavs",
                "ugvs",
                "ugv_controller",
            ],
        );
        assert_eq!(point, declared(), "a sweep point's request");

        // The normalised, stored spec; sim-core's options; a batch's stored spec.
        let common = CommonOptions::parse(OptionsRequest::default(), 10.0).unwrap();
        let spec = serde_json::to_value(MissionSpec::new(
            "scenario-1".into(),
            Team::UAV_UGV,
            0,
            &common,
            None,
        ))
        .unwrap();
        let spec_options = without(keys(&spec), &["scenario", "team", "seed", "pace"]);
        assert_eq!(spec_options, declared(), "MissionSpec");
        let sim = serde_json::to_value(MissionOptions::default()).unwrap();
        let mut sim_only = vec!["team", "seed"];
        sim_only.extend(SIM_ONLY_OPTIONS);
        assert_eq!(
            without(keys(&sim), &sim_only),
            declared(),
            "sim-core's MissionOptions"
        );
        let mut batch_spec = spec.clone();
        let fields = batch_spec.as_object_mut().unwrap();
        for f in ["scenario", "team", "seed", "pace"] {
            fields.remove(f);
        }
        fields.insert("scenarios".into(), serde_json::json!(["scenario-1"]));
        fields.insert("teams".into(), serde_json::json!(["uav_ugv"]));
        fields.insert("seeds".into(), serde_json::json!([0]));
        let batch_spec: BatchSpec = serde_json::from_value(batch_spec).unwrap();
        let batch_spec = serde_json::to_value(batch_spec).unwrap();
        assert_eq!(
            without(keys(&batch_spec), &["scenarios", "teams", "seeds"]),
            declared(),
            "BatchSpec"
        );

        // Defaults as declared, and as a request without options gets them.
        for o in MISSION_OPTIONS {
            if o.default == "server" {
                assert_eq!(spec[o.name], 10.0, "{}: the server's default", o.name);
                continue;
            }
            let default: serde_json::Value = serde_json::from_str(o.default).unwrap();
            if NOISE_FREE_IN_SIM_CORE.contains(&o.name) {
                let quiet = serde_json::to_value(MissionOptions {
                    noise: false,
                    field_noise: sim_core::FieldNoise::NONE,
                    ..MissionOptions::default()
                })
                .unwrap();
                assert_eq!(sim[o.name], quiet[o.name], "{}: sim-core's default", o.name);
                assert_ne!(sim[o.name], default, "{}: listed but not different", o.name);
            } else {
                assert_eq!(sim[o.name], default, "{}: sim-core's default", o.name);
            }
            assert_eq!(spec[o.name], default, "{}: a request's default", o.name);
        }
    }

    #[test]
    fn sweep_axes_are_the_options_that_change_behaviour() {
        for o in MISSION_OPTIONS {
            assert_eq!(o.changes_behaviour, !o.axes.is_empty(), "{}", o.name);
            for axis in o.axes {
                assert!(
                    *axis == o.name || axis.starts_with(&format!("{}.", o.name)),
                    "{}: axis {axis}",
                    o.name
                );
                assert!(crate::domain::sweeps::AXES.contains(axis), "{axis}");
            }
        }
    }
}

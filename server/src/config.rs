//! Service configuration: every flag also from an environment variable (`sar serve --help`).

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use crate::domain::budget::{self, RecordingBudget};
pub use crate::logging::LogFormat;
use crate::store::{DbLocation, LeasePolicy, RetentionPolicy};

/// Flags of `sar serve` (and of `sar` with no subcommand).
///
/// Defaults are chosen for one researcher's machine: loopback only, a SQLite file under
/// `./data`, one simulation worker per core.
#[derive(Debug, Clone, clap::Args)]
pub struct ServeConfig {
    /// Address to bind (loopback by default; bind 0.0.0.0 only behind a token).
    #[arg(long, env = "SAR_BIND", default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,

    /// The database: a SQLite file (a bare path or `sqlite://PATH`; its directory is
    /// created when missing) or `postgres://USER@HOST/DB`, shared by any number of API and
    /// worker nodes (docs/operations.md, "Scaling out").
    #[arg(
        long,
        env = "SAR_DB",
        default_value = "./data/sar.db",
        hide_env_values = true
    )]
    pub db: DbLocation,

    /// Simulation workers (missions run at the same time); default one per CPU core;
    /// 0 = accept and store missions without running any (an API-only node).
    #[arg(long, env = "SAR_WORKERS", default_value_t = default_workers())]
    pub workers: usize,

    /// PostgreSQL only: seconds a claim holds without a progress report (workers report
    /// every 0.3 s); after that any node's sweeper puts the mission back in the queue.
    #[arg(long, env = "SAR_LEASE_S", default_value_t = 30.0)]
    pub lease_s: f64,

    /// PostgreSQL only: a mission whose lease ran out this many times is failed (with the
    /// reason stored) instead of queued again.
    #[arg(long, env = "SAR_MAX_ATTEMPTS", default_value_t = 3)]
    pub max_attempts: u32,

    /// PostgreSQL with workers: the URL at which API nodes reach this node's internal live
    /// endpoint (`/internal/live/{id}`, on this node's --bind); default
    /// `http://<bind address>`. Give the address other machines use when binding 0.0.0.0.
    #[arg(long, env = "SAR_LIVE_URL")]
    pub live_url: Option<String>,

    /// Most missions waiting in the queue; beyond it submissions get 429 + Retry-After.
    #[arg(long, env = "SAR_QUEUE_CAPACITY", default_value_t = 100_000)]
    pub queue_capacity: usize,

    /// Default rate of recorded frames (replay and live view), Hz, when a request gives none.
    #[arg(long, env = "SAR_FRAME_RATE", default_value_t = 10.0)]
    pub frame_rate: f64,

    /// Largest accepted request body, bytes (413 beyond).
    #[arg(long, env = "SAR_MAX_BODY_BYTES", default_value_t = 1 << 20)]
    pub max_body_bytes: usize,

    /// Per-request timeout of the HTTP API, seconds (WebSocket streams are not limited).
    #[arg(long, env = "SAR_REQUEST_TIMEOUT_S", default_value_t = 30.0)]
    pub request_timeout_s: f64,

    /// On SIGINT/SIGTERM: how long running missions may go on before they are stopped
    /// and put back in the queue (they re-run from the start on the next start-up).
    #[arg(long, env = "SAR_SHUTDOWN_GRACE_S", default_value_t = 5.0)]
    pub shutdown_grace_s: f64,

    /// CPU scheduling of the simulation threads (Linux). `nice` (default): they run at
    /// `--worker-nice` beside the other threads, sharing the CPU by weight. `idle`:
    /// simulations run only on CPU time no other thread wants (SCHED_IDLE), so a request
    /// or a live viewer never waits behind a simulation's time slice — the lowest API
    /// latency, but simulations stall entirely while anything else on the machine is busy
    /// (a build, say). Either way simulations use every otherwise idle core.
    #[arg(long, env = "SAR_WORKER_POLICY", value_enum, default_value_t = WorkerPolicy::Nice)]
    pub worker_policy: WorkerPolicy,

    /// Nice value of the simulation threads with `--worker-policy nice` (Linux; 0 = as
    /// the service). Positive values let the API and live viewers win the CPU over batch
    /// simulations.
    #[arg(long, env = "SAR_WORKER_NICE", default_value_t = 10)]
    pub worker_nice: i32,

    /// Directory served at `/` (the dashboard). When the default `static` is not found
    /// under the working directory, the checkout's own `static/` (where this binary was
    /// built) is served instead, so `sar` works from any directory; see
    /// [`ServeConfig::dashboard_dir`].
    #[arg(long, env = "SAR_STATIC_DIR", default_value = "static")]
    pub static_dir: PathBuf,

    /// Token required (as `Authorization: Bearer <token>`) on every mutating request when
    /// set (see `http::auth`). Absent = open.
    #[arg(long, env = "SAR_API_TOKEN", hide_env_values = true)]
    pub api_token: Option<String>,

    /// Guard reads of `/api/…` and `/metrics` with the token too (needs `--api-token`);
    /// see `http::auth`.
    #[arg(long, env = "SAR_PRIVATE")]
    pub private: bool,

    /// Browser origin allowed to call the API cross-site (repeatable; env: comma-separated).
    /// None by default: no CORS headers are sent. See `http::auth`.
    #[arg(long, env = "SAR_CORS_ORIGIN", value_delimiter = ',')]
    pub cors_origin: Vec<String>,

    /// Also serve running missions live over the Foxglove WebSocket protocol on this port
    /// (same address as --bind): `ws://HOST:PORT` opens in Foxglove or Lichtblick. Off by
    /// default. See docs/recordings.md.
    #[arg(long, env = "SAR_FOXGLOVE_PORT", value_name = "PORT")]
    pub foxglove_port: Option<u16>,
    /// Recording budget of one mission, in frame units (a recorded frame, or 100 cells of
    /// a `slam_ugv` occupancy-grid snapshot): `frame_rate_hz × time_limit_s` (with the
    /// grid's share) beyond it is refused with 422 naming `frame_rate_hz`. The default
    /// holds the longest drone mission (6 h) at 10 Hz.
    #[arg(long, env = "SAR_MAX_FRAMES_PER_MISSION", default_value_t = budget::DEFAULT_MAX_FRAMES_PER_MISSION)]
    pub max_frames_per_mission: u64,
    /// Recording budget of one batch (all its missions together), in frame units; a batch
    /// beyond it is refused whole (422). The default holds 10,000 missions of 600 s at 10 Hz.
    #[arg(long, env = "SAR_MAX_FRAMES_PER_BATCH", default_value_t = budget::DEFAULT_MAX_FRAMES_PER_BATCH)]
    pub max_frames_per_batch: u64,
    /// Memory bound of one mission, MB (world, maps and held recording: the formula of
    /// docs/operations.md#memory); a mission beyond it is refused with 422 naming the
    /// field that contributes most. A worker node stays below its base + workers × this.
    #[arg(long, env = "SAR_MAX_MISSION_MEMORY_MB", default_value_t = budget::DEFAULT_MAX_MISSION_MEMORY_MB)]
    pub max_mission_memory_mb: u64,
    /// Most heavy requests (replay frames, MCAP recordings, CSV exports) answered at once;
    /// beyond it they get 429 + Retry-After while light routes answer as usual.
    #[arg(long, env = "SAR_MAX_HEAVY_REQUESTS", default_value_t = 4)]
    pub max_heavy_requests: usize,
    /// Retention: most bytes of stored (compressed) recordings; after a mission is stored
    /// the oldest recordings beyond it are deleted (results kept, `…/frames` → 410).
    /// 0 = no bound.
    #[arg(long, env = "SAR_MAX_RECORDINGS_BYTES", default_value_t = DEFAULT_MAX_RECORDINGS_BYTES)]
    pub max_recordings_bytes: u64,
    /// Retention: recordings of missions finished longer ago than this many seconds are
    /// deleted (results kept). Absent = no age limit.
    #[arg(long, env = "SAR_MAX_RECORDING_AGE_S")]
    pub max_recording_age_s: Option<f64>,
    /// Log lines on stdout: `text` (coloured on a terminal only, never with NO_COLOR) or
    /// `json` (one object per line with timestamp, level, target, message, request_id,
    /// mission_id, batch_id; for log collectors). The level: RUST_LOG (default info).
    #[arg(long, env = "SAR_LOG_FORMAT", value_enum, default_value_t = LogFormat::Text)]
    pub log_format: LogFormat,
}

/// Default `--max-recordings-bytes`: 10 GiB of compressed recordings (about 80,000
/// missions of 600 s at 10 Hz).
pub const DEFAULT_MAX_RECORDINGS_BYTES: u64 = 10 << 30;

impl Default for ServeConfig {
    fn default() -> Self {
        Self {
            bind: SocketAddr::from(([127, 0, 0, 1], 8080)),
            db: DbLocation::Sqlite(PathBuf::from("./data/sar.db")),
            workers: default_workers(),
            lease_s: 30.0,
            max_attempts: 3,
            live_url: None,
            queue_capacity: 100_000,
            frame_rate: 10.0,
            max_body_bytes: 1 << 20,
            request_timeout_s: 30.0,
            shutdown_grace_s: 5.0,
            worker_policy: WorkerPolicy::Nice,
            worker_nice: 10,
            static_dir: PathBuf::from("static"),
            api_token: None,
            private: false,
            cors_origin: Vec::new(),
            foxglove_port: None,
            max_frames_per_mission: budget::DEFAULT_MAX_FRAMES_PER_MISSION,
            max_frames_per_batch: budget::DEFAULT_MAX_FRAMES_PER_BATCH,
            max_mission_memory_mb: budget::DEFAULT_MAX_MISSION_MEMORY_MB,
            max_heavy_requests: 4,
            max_recordings_bytes: DEFAULT_MAX_RECORDINGS_BYTES,
            max_recording_age_s: None,
            log_format: LogFormat::Text,
        }
    }
}

/// Flags of `sar worker`: a worker-only node on a shared PostgreSQL database. It serves
/// no API; it claims, simulates and stores missions that API nodes accepted.
#[derive(Debug, Clone, clap::Args)]
pub struct WorkerConfig {
    /// The shared database: `postgres://USER@HOST/DB` (a SQLite file belongs to the one
    /// `sar serve` that opened it).
    #[arg(long, env = "SAR_DB", hide_env_values = true)]
    pub db: DbLocation,

    /// Simulation workers; default one per CPU core.
    #[arg(long, env = "SAR_WORKERS", default_value_t = default_workers())]
    pub workers: usize,

    /// Seconds a claim holds without a progress report (see `sar serve --lease-s`).
    #[arg(long, env = "SAR_LEASE_S", default_value_t = 30.0)]
    pub lease_s: f64,

    /// Lost leases after which a mission is failed (see `sar serve --max-attempts`).
    #[arg(long, env = "SAR_MAX_ATTEMPTS", default_value_t = 3)]
    pub max_attempts: u32,

    /// On SIGINT/SIGTERM: how long running missions may go on before they are stopped
    /// and put back in the queue for another node; 0 (default) = at once.
    #[arg(long, env = "SAR_SHUTDOWN_GRACE_S", default_value_t = 0.0)]
    pub shutdown_grace_s: f64,

    /// CPU scheduling of the simulation threads (see `sar serve --worker-policy`).
    #[arg(long, env = "SAR_WORKER_POLICY", value_enum, default_value_t = WorkerPolicy::Nice)]
    pub worker_policy: WorkerPolicy,

    /// Nice value of the simulation threads (see `sar serve --worker-nice`).
    #[arg(long, env = "SAR_WORKER_NICE", default_value_t = 10)]
    pub worker_nice: i32,

    /// Address of this node's internal live endpoint, from which API nodes relay the
    /// live view of the missions it runs (bind an address they can reach).
    #[arg(long, env = "SAR_LIVE_BIND", default_value = "127.0.0.1:0")]
    pub live_bind: SocketAddr,

    /// The URL API nodes use for that endpoint; default `http://<live-bind address>`.
    #[arg(long, env = "SAR_LIVE_URL")]
    pub live_url: Option<String>,

    /// When set, the live endpoint answers only requests bearing this token
    /// (`Authorization: Bearer …`); give the API nodes the same `--api-token`.
    #[arg(long, env = "SAR_API_TOKEN", hide_env_values = true)]
    pub api_token: Option<String>,
    /// Retention: most bytes of stored recordings (see `sar serve --max-recordings-bytes`);
    /// a worker node prunes after storing, as an API node with workers does.
    #[arg(long, env = "SAR_MAX_RECORDINGS_BYTES", default_value_t = DEFAULT_MAX_RECORDINGS_BYTES)]
    pub max_recordings_bytes: u64,
    /// Retention: most age of a recording, s (see `sar serve --max-recording-age-s`).
    #[arg(long, env = "SAR_MAX_RECORDING_AGE_S")]
    pub max_recording_age_s: Option<f64>,
    /// Log lines on stdout: `text` or `json` (see `sar serve --log-format`).
    #[arg(long, env = "SAR_LOG_FORMAT", value_enum, default_value_t = LogFormat::Text)]
    pub log_format: LogFormat,
}

impl WorkerConfig {
    /// The node's settings in the service's terms (`bind` is the live endpoint's; no API
    /// is served), validated.
    pub fn into_serve_config(self) -> anyhow::Result<ServeConfig> {
        if !self.db.is_postgres() {
            anyhow::bail!(
                "--db: sar worker needs a shared postgres:// database; a SQLite file is run by \
                 the one `sar serve` that opened it"
            );
        }
        if self.workers == 0 {
            anyhow::bail!("--workers must be at least 1 on a worker node");
        }
        let config = ServeConfig {
            db: self.db,
            workers: self.workers,
            lease_s: self.lease_s,
            max_attempts: self.max_attempts,
            shutdown_grace_s: self.shutdown_grace_s,
            worker_policy: self.worker_policy,
            worker_nice: self.worker_nice,
            bind: self.live_bind,
            live_url: self.live_url,
            api_token: self.api_token,
            max_recordings_bytes: self.max_recordings_bytes,
            max_recording_age_s: self.max_recording_age_s,
            log_format: self.log_format,
            ..ServeConfig::default()
        };
        config.validate()?;
        Ok(config)
    }
}

/// How simulation threads share the CPU with the rest of the service (`--worker-policy`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum WorkerPolicy {
    /// SCHED_IDLE: only CPU time nothing else wants.
    Idle,
    /// The normal policy at `--worker-nice`.
    Nice,
}

/// One worker per CPU core.
pub fn default_workers() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

impl ServeConfig {
    /// Reject values that cannot work, naming the flag.
    pub fn validate(&self) -> anyhow::Result<()> {
        if !(self.frame_rate.is_finite() && self.frame_rate > 0.0 && self.frame_rate <= 125.0) {
            anyhow::bail!("--frame-rate must be in (0, 125] Hz (one frame per 8 ms step at most)");
        }
        if self.max_frames_per_mission == 0 || self.max_frames_per_batch == 0 {
            anyhow::bail!("--max-frames-per-mission and --max-frames-per-batch must be at least 1");
        }
        if let Some(age) = self.max_recording_age_s
            && !(age.is_finite() && age > 0.0)
        {
            anyhow::bail!("--max-recording-age-s must be > 0");
        }
        if !(1..=10_000).contains(&self.max_heavy_requests) {
            anyhow::bail!("--max-heavy-requests must be 1 to 10000");
        }
        if self.queue_capacity == 0 {
            anyhow::bail!("--queue-capacity must be at least 1");
        }
        if !(self.request_timeout_s.is_finite() && self.request_timeout_s > 0.0) {
            anyhow::bail!("--request-timeout-s must be > 0");
        }
        if !(self.shutdown_grace_s.is_finite() && self.shutdown_grace_s >= 0.0) {
            anyhow::bail!("--shutdown-grace-s must be >= 0");
        }
        if !(self.lease_s.is_finite() && (1.0..=86_400.0).contains(&self.lease_s)) {
            anyhow::bail!("--lease-s must be 1 to 86400 s");
        }
        if !(1..=100).contains(&self.max_attempts) {
            anyhow::bail!("--max-attempts must be 1 to 100");
        }
        if !(0..=19).contains(&self.worker_nice) {
            anyhow::bail!("--worker-nice must be 0 to 19");
        }
        if let Some(url) = &self.live_url
            && !(url.starts_with("http://") || url.starts_with("https://"))
        {
            anyhow::bail!("--live-url must start with http:// or https://");
        }
        check_access(self)?;
        Ok(())
    }
}

impl ServeConfig {
    /// The recording budget requests are planned against.
    pub fn recording_budget(&self) -> RecordingBudget {
        RecordingBudget {
            per_mission: self.max_frames_per_mission,
            per_batch: self.max_frames_per_batch,
            memory_per_mission: self.max_mission_memory_mb.saturating_mul(1 << 20),
        }
    }

    /// The retention policy of recordings (`--max-recordings-bytes`,
    /// `--max-recording-age-s`).
    pub fn retention_policy(&self) -> RetentionPolicy {
        RetentionPolicy {
            max_bytes: (self.max_recordings_bytes > 0).then_some(self.max_recordings_bytes),
            max_age_ms: self
                .max_recording_age_s
                .map(|s| (s * 1000.0).min(9e15) as i64),
        }
    }

    /// How claims are held on a shared (PostgreSQL) database.
    pub fn lease_policy(&self) -> LeasePolicy {
        LeasePolicy {
            lease: Duration::from_secs_f64(self.lease_s),
            max_attempts: self.max_attempts,
        }
    }

    /// The dashboard directory actually served: `static_dir` if it exists, else (for the
    /// relative default only) the workspace's `static/` next to this crate's sources.
    pub fn dashboard_dir(&self) -> PathBuf {
        if self.static_dir.is_dir() || self.static_dir.is_absolute() {
            return self.static_dir.clone();
        }
        let built_in = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../static");
        if built_in.is_dir() {
            built_in
        } else {
            self.static_dir.clone()
        }
    }
}

/// Start-up checks of the access settings (API token, `--private`, CORS origins), naming
/// the flag; the HTTP layer that enforces them is `http::auth`.
fn check_access(config: &ServeConfig) -> anyhow::Result<()> {
    if config.private && config.api_token.is_none() {
        anyhow::bail!("--private needs --api-token (or SAR_API_TOKEN): reads are guarded by it");
    }
    if config
        .api_token
        .as_deref()
        .is_some_and(|t| t.trim().is_empty())
    {
        anyhow::bail!("--api-token must not be empty");
    }
    if config
        .api_token
        .as_deref()
        .is_some_and(|t| t.bytes().any(|b| !b.is_ascii_graphic()))
    {
        anyhow::bail!("--api-token may only hold printable ASCII without spaces");
    }
    for o in &config.cors_origin {
        let ok = (o.starts_with("http://") || o.starts_with("https://"))
            && !o.ends_with('/')
            && axum::http::HeaderValue::from_str(o).is_ok();
        if !ok {
            anyhow::bail!(
                "--cors-origin '{o}': expected an origin such as http://localhost:5173 (scheme, host, optional port, no path)"
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn dashboard_dir_falls_back_to_the_checkouts_static() {
        let mut c = ServeConfig {
            static_dir: "no-such-dir-here".into(),
            ..ServeConfig::default()
        };
        assert!(c.dashboard_dir().join("index.html").is_file());
        c.static_dir = "/definitely/not/here".into();
        assert_eq!(
            c.dashboard_dir(),
            std::path::PathBuf::from("/definitely/not/here")
        );
    }

    use super::*;

    #[test]
    fn defaults_are_valid_and_loopback() {
        let c = ServeConfig::default();
        c.validate().unwrap();
        assert!(c.bind.ip().is_loopback());
        assert!(c.workers >= 1);
    }

    #[test]
    fn bad_frame_rate_is_rejected() {
        let c = ServeConfig {
            frame_rate: 0.0,
            ..Default::default()
        };
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .contains("--frame-rate")
        );
    }

    fn config(token: Option<&str>, private: bool) -> ServeConfig {
        ServeConfig {
            api_token: token.map(str::to_owned),
            private,
            ..ServeConfig::default()
        }
    }

    #[test]
    fn bad_access_settings_name_the_flag() {
        let e = check_access(&config(None, true)).unwrap_err().to_string();
        assert!(e.contains("--private"), "{e}");
        let e = check_access(&config(Some(" "), false))
            .unwrap_err()
            .to_string();
        assert!(e.contains("--api-token"), "{e}");
        let c = ServeConfig {
            cors_origin: vec!["http://x.org/path/".into()],
            ..ServeConfig::default()
        };
        assert!(
            check_access(&c)
                .unwrap_err()
                .to_string()
                .contains("--cors-origin")
        );
        let c = ServeConfig {
            cors_origin: vec!["http://localhost:5173".into()],
            ..ServeConfig::default()
        };
        check_access(&c).unwrap();
    }
}

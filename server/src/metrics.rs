//! Prometheus metrics of the service (`GET /metrics`, text exposition format).

use prometheus::{
    Encoder, Histogram, HistogramOpts, IntCounter, IntCounterVec, IntGauge, Opts, Registry,
    TextEncoder,
};

/// Every metric the service exports, registered in its own registry (no globals, so tests
/// can run many apps in one process).
pub struct Metrics {
    registry: Registry,
    /// `sar_queue_depth`: missions waiting (set from the store at each scrape).
    pub queue_depth: IntGauge,
    /// `sar_missions_running`: missions being simulated now.
    pub running: IntGauge,
    /// `sar_workers`: simulation workers of this process.
    pub workers: IntGauge,
    /// `sar_missions_finished_total{outcome}`: `success`, `incomplete`, `timeout`,
    /// `cancelled` (from results) and `failed` (no result).
    pub finished: IntCounterVec,
    /// `sar_missions_accepted_total`.
    pub accepted: IntCounter,
    /// `sar_missions_rejected_total`: submissions refused with 429 (queue full).
    pub rejected: IntCounter,
    /// `sar_mission_wall_seconds`: wall-clock duration of each simulated mission.
    pub wall_seconds: Histogram,
    /// `sar_mission_sim_seconds`: simulated duration of each mission.
    pub sim_seconds: Histogram,
    /// `sar_mission_real_time_factor`: simulated / wall seconds of each mission.
    pub real_time_factor: Histogram,
    /// `sar_live_viewers`: WebSocket viewers connected now.
    pub viewers: IntGauge,
    /// `sar_live_lagged_messages_total`: messages slow viewers skipped.
    pub lagged: IntCounter,
    /// `sar_heavy_requests_rejected_total`: heavy requests refused with 429
    /// (`--max-heavy-requests` in flight).
    pub heavy_rejected: IntCounter,
    /// `sar_heavy_requests_in_flight`: heavy requests being answered (set at each scrape).
    pub heavy_in_flight: IntGauge,
    /// `sar_recordings_bytes`: stored (compressed) recordings, bytes (set at each scrape).
    pub recordings_bytes: IntGauge,
    /// `sar_database_bytes`: the database's size on disk, bytes (set at each scrape).
    pub database_bytes: IntGauge,
    /// `sar_recordings_pruned_total`: recordings deleted by the retention policy (here).
    pub recordings_pruned: IntCounter,
    /// `sar_storage_degraded`: 1 while writes fail for a full disk or an I/O error (set at
    /// each scrape; see [`crate::store::health`]). Its companion
    /// `sar_storage_failures_total{kind}` is the store's, registered by
    /// [`Metrics::register_storage`].
    pub storage_degraded: IntGauge,
}

impl Metrics {
    /// Create and register every metric.
    pub fn new() -> Self {
        let registry = Registry::new();
        let queue_depth =
            IntGauge::new("sar_queue_depth", "Missions waiting in the queue").unwrap();
        let running =
            IntGauge::new("sar_missions_running", "Missions being simulated now").unwrap();
        let workers = IntGauge::new("sar_workers", "Simulation workers of this process").unwrap();
        let finished = IntCounterVec::new(
            Opts::new(
                "sar_missions_finished_total",
                "Missions finished, by outcome",
            ),
            &["outcome"],
        )
        .unwrap();
        let accepted = IntCounter::new("sar_missions_accepted_total", "Missions accepted").unwrap();
        let rejected = IntCounter::new(
            "sar_missions_rejected_total",
            "Missions refused because the queue was full",
        )
        .unwrap();
        let wall_seconds = Histogram::with_opts(
            HistogramOpts::new(
                "sar_mission_wall_seconds",
                "Wall-clock duration of missions",
            )
            .buckets(vec![
                0.01, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0, 60.0, 300.0, 900.0,
            ]),
        )
        .unwrap();
        let sim_seconds = Histogram::with_opts(
            HistogramOpts::new("sar_mission_sim_seconds", "Simulated duration of missions")
                .buckets(vec![
                    10.0, 30.0, 60.0, 90.0, 120.0, 180.0, 300.0, 450.0, 600.0, 1200.0, 3600.0,
                ]),
        )
        .unwrap();
        let real_time_factor = Histogram::with_opts(
            HistogramOpts::new(
                "sar_mission_real_time_factor",
                "Simulated seconds per wall-clock second of missions",
            )
            .buckets(vec![
                0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 5000.0,
            ]),
        )
        .unwrap();
        let viewers = IntGauge::new("sar_live_viewers", "WebSocket viewers connected").unwrap();
        let lagged = IntCounter::new(
            "sar_live_lagged_messages_total",
            "Live messages skipped by slow viewers",
        )
        .unwrap();
        let heavy_rejected = IntCounter::new(
            "sar_heavy_requests_rejected_total",
            "Heavy requests (frames, recordings, CSV) refused with 429",
        )
        .unwrap();
        let heavy_in_flight = IntGauge::new(
            "sar_heavy_requests_in_flight",
            "Heavy requests (frames, recordings, CSV) being answered",
        )
        .unwrap();
        let recordings_bytes = IntGauge::new(
            "sar_recordings_bytes",
            "Stored (compressed) mission recordings, bytes",
        )
        .unwrap();
        let database_bytes =
            IntGauge::new("sar_database_bytes", "Size of the database on disk, bytes").unwrap();
        let recordings_pruned = IntCounter::new(
            "sar_recordings_pruned_total",
            "Recordings deleted by the retention policy",
        )
        .unwrap();
        let storage_degraded = IntGauge::new(
            "sar_storage_degraded",
            "1 while database writes fail for a full disk or an I/O error",
        )
        .unwrap();
        for c in [
            Box::new(queue_depth.clone()) as Box<dyn prometheus::core::Collector>,
            Box::new(storage_degraded.clone()),
            Box::new(running.clone()),
            Box::new(workers.clone()),
            Box::new(finished.clone()),
            Box::new(accepted.clone()),
            Box::new(rejected.clone()),
            Box::new(wall_seconds.clone()),
            Box::new(sim_seconds.clone()),
            Box::new(real_time_factor.clone()),
            Box::new(viewers.clone()),
            Box::new(lagged.clone()),
            Box::new(heavy_rejected.clone()),
            Box::new(heavy_in_flight.clone()),
            Box::new(recordings_bytes.clone()),
            Box::new(database_bytes.clone()),
            Box::new(recordings_pruned.clone()),
        ] {
            registry.register(c).expect("metric names are unique");
        }
        Self {
            registry,
            queue_depth,
            running,
            workers,
            finished,
            accepted,
            rejected,
            wall_seconds,
            sim_seconds,
            real_time_factor,
            viewers,
            lagged,
            heavy_rejected,
            heavy_in_flight,
            recordings_bytes,
            database_bytes,
            recordings_pruned,
            storage_degraded,
        }
    }

    /// Export the store's `sar_storage_failures_total{kind}`.
    pub fn register_storage(&self, health: &crate::store::health::StorageHealth) {
        let _ = self.registry.register(Box::new(health.failures().clone()));
    }

    /// The text exposition of every metric.
    pub fn render(&self) -> String {
        let mut buf = Vec::new();
        let _ = TextEncoder::new().encode(&self.registry.gather(), &mut buf);
        String::from_utf8(buf).unwrap_or_default()
    }
}

impl Default for Metrics {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_every_family() {
        let m = Metrics::new();
        m.finished.with_label_values(&["success"]).inc();
        m.wall_seconds.observe(0.2);
        let text = m.render();
        for name in [
            "sar_queue_depth",
            "sar_missions_running",
            "sar_missions_finished_total{outcome=\"success\"} 1",
            "sar_mission_wall_seconds_bucket",
            "sar_mission_real_time_factor",
        ] {
            assert!(text.contains(name), "{name} missing in\n{text}");
        }
    }
}

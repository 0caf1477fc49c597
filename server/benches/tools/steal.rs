//! Time the hypervisor took from this VM's CPUs ("steal", `/proc/stat`) while a
//! measurement ran, so that a benchmark can show when a stall was the host's and not the
//! service's: on the 2-core VM the figures in the README come from, the host now and then
//! deschedules one virtual CPU for 100 ms, which is a p99 of 50–80 ms in a 5 s run at
//! 10,000 requests/s however fast the service answers.
//!
//! A sampling thread reads `/proc/stat` every 10 ms; [`StealMonitor::stop`] gives the
//! total and the largest single burst seen on any CPU. Linux only; elsewhere (or without
//! `/proc`) it reports nothing.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

/// How often the sampler reads `/proc/stat`.
const SAMPLE: Duration = Duration::from_millis(10);

/// Steal seen during a measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steal {
    /// Total over all CPUs, ms.
    pub total_ms: f64,
    /// Largest steal of one CPU within one sample, ms (a burst of about this length).
    pub max_burst_ms: f64,
}

impl std::fmt::Display for Steal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "host steal {:.0} ms (largest burst {:.0} ms)",
            self.total_ms, self.max_burst_ms
        )
    }
}

/// Per-CPU steal, in clock ticks, from the text of `/proc/stat`.
pub fn parse_per_cpu_steal(stat: &str) -> Vec<u64> {
    stat.lines()
        .filter(|l| l.starts_with("cpu") && l.as_bytes().get(3).is_some_and(u8::is_ascii_digit))
        .filter_map(|l| l.split_whitespace().nth(8)?.parse().ok())
        .collect()
}

fn read_steal() -> Option<Vec<u64>> {
    let v = parse_per_cpu_steal(&std::fs::read_to_string("/proc/stat").ok()?);
    (!v.is_empty()).then_some(v)
}

/// A running steal sampler.
pub struct StealMonitor {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<Option<Steal>>>,
}

impl StealMonitor {
    /// Start sampling.
    pub fn start() -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let flag = stop.clone();
        // USER_HZ: the unit of /proc/stat (100 on every Linux this runs on).
        let tick_ms = 1000.0 / 100.0;
        let thread = std::thread::Builder::new()
            .name("steal-monitor".into())
            .spawn(move || {
                let first = read_steal()?;
                let (mut prev, mut max_burst) = (first.clone(), 0u64);
                while !flag.load(Ordering::Relaxed) {
                    std::thread::sleep(SAMPLE);
                    let now = read_steal()?;
                    for (n, p) in now.iter().zip(&prev) {
                        max_burst = max_burst.max(n.saturating_sub(*p));
                    }
                    prev = now;
                }
                let total: u64 = prev
                    .iter()
                    .zip(&first)
                    .map(|(n, f)| n.saturating_sub(*f))
                    .sum();
                Some(Steal {
                    total_ms: total as f64 * tick_ms,
                    max_burst_ms: max_burst as f64 * tick_ms,
                })
            })
            .ok();
        Self { stop, thread }
    }

    /// Stop sampling; `None` where steal cannot be read.
    pub fn stop(mut self) -> Option<Steal> {
        self.stop.store(true, Ordering::Relaxed);
        self.thread.take()?.join().ok()?
    }
}

/// "; host steal …" for a report line, or nothing where steal cannot be read.
pub fn describe(steal: Option<Steal>) -> String {
    steal.map(|s| format!("; {s}")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_steal_column_of_each_cpu_only() {
        let stat = "cpu  10 0 20 300 4 0 1 77 0 0\n\
                    cpu0 5 0 10 150 2 0 1 30 0 0\n\
                    cpu1 5 0 10 150 2 0 0 47 0 0\n\
                    intr 12345\n\
                    ctxt 999\n";
        assert_eq!(parse_per_cpu_steal(stat), vec![30, 47]);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn the_monitor_reads_this_machine() {
        let m = StealMonitor::start();
        std::thread::sleep(Duration::from_millis(50));
        let s = m.stop().expect("/proc/stat has a steal column");
        assert!(s.total_ms >= 0.0 && s.max_burst_ms <= s.total_ms, "{s:?}");
        assert!(describe(Some(s)).starts_with("; host steal "));
    }
}

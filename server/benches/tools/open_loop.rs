//! An open-loop HTTP/1.1 load generator: GET one path at a fixed rate, whatever the
//! server's answers do, and record each request's latency.
//!
//! A closed-loop tool such as `wrk` sends a connection's next request only when the last
//! answer arrived, so it measures latency at whatever throughput saturates the machine,
//! and a stall delays the requests that would have seen it (coordinated omission). Here
//! every request has its scheduled time (`rate` per second, spread over the connections)
//! and its latency is counted from that time, so a stall is charged to every request it
//! delays. The latency from the actual send is recorded too.
//!
//! Each connection is an OS thread of its own with a blocking socket that sleeps until
//! its next request is due (the kernel's high-resolution timers wake it within tens of
//! microseconds, where an async runtime's millisecond timer would add up to 1 ms to every
//! latency counted from the schedule). Requests are written and answers parsed by hand
//! (one request in flight per keep-alive connection), which keeps the generator's own CPU
//! use small on a 2-core machine. Only for 127.0.0.1 targets.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

use anyhow::{Context, bail};

/// What a run measured.
#[derive(Debug, Clone)]
pub struct OpenLoopReport {
    /// Requests scheduled per second.
    pub rate: f64,
    /// Requests scheduled.
    pub scheduled: usize,
    /// Answers with status 200.
    pub ok: usize,
    /// Answers with another status.
    pub not_ok: usize,
    /// Wall time from the first scheduled request to the last answer, s.
    pub elapsed_s: f64,
    /// Latency from each request's scheduled time, µs, sorted.
    pub from_schedule_us: Vec<u64>,
    /// Latency from each request's actual send, µs, sorted.
    pub from_send_us: Vec<u64>,
}

impl OpenLoopReport {
    /// Answers per second achieved.
    pub fn achieved_rate(&self) -> f64 {
        (self.ok + self.not_ok) as f64 / self.elapsed_s
    }

    /// The `p` quantile (0..=1) of the latency from the scheduled time, ms.
    pub fn scheduled_ms(&self, p: f64) -> f64 {
        quantile_ms(&self.from_schedule_us, p)
    }

    /// The `p` quantile (0..=1) of the latency from the actual send, ms.
    pub fn sent_ms(&self, p: f64) -> f64 {
        quantile_ms(&self.from_send_us, p)
    }
}

/// Nearest-rank quantile of sorted µs values, in ms.
fn quantile_ms(sorted_us: &[u64], p: f64) -> f64 {
    if sorted_us.is_empty() {
        return f64::NAN;
    }
    let rank = (p.clamp(0.0, 1.0) * sorted_us.len() as f64).ceil() as usize;
    sorted_us[rank.clamp(1, sorted_us.len()) - 1] as f64 / 1e3
}

/// GET `path` on `addr` at `rate` requests/s for `duration` over `connections` keep-alive
/// connections. Blocks the calling thread (call it from `spawn_blocking` in async code).
pub fn run(
    addr: SocketAddr,
    path: &str,
    rate: f64,
    duration: Duration,
    connections: usize,
) -> anyhow::Result<OpenLoopReport> {
    if !addr.ip().is_loopback() {
        bail!("the load generator only targets 127.0.0.1, not {addr}");
    }
    if !(rate > 0.0 && rate.is_finite()) || connections == 0 {
        bail!("rate must be positive and connections at least 1");
    }
    let request =
        format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\nUser-Agent: sar-open-loop\r\n\r\n");
    let mut streams = Vec::with_capacity(connections);
    for _ in 0..connections {
        let s = TcpStream::connect_timeout(&addr, Duration::from_secs(5)).context("connecting")?;
        s.set_nodelay(true)?;
        s.set_read_timeout(Some(Duration::from_secs(30)))?;
        streams.push(s);
    }
    let total = (rate * duration.as_secs_f64()).round() as usize;
    let period = Duration::from_secs_f64(1.0 / rate);
    let start = Instant::now() + Duration::from_millis(20);
    let samples = std::thread::scope(|scope| {
        let handles: Vec<_> = streams
            .into_iter()
            .enumerate()
            .map(|(c, stream)| {
                let request = request.as_bytes();
                std::thread::Builder::new()
                    .name(format!("open-loop-{c}"))
                    .spawn_scoped(scope, move || {
                        connection(stream, request, start, period, c, connections, total)
                    })
            })
            .collect::<Result<_, _>>()?;
        let mut samples = Vec::with_capacity(total);
        for h in handles {
            samples.extend(
                h.join()
                    .map_err(|_| anyhow::anyhow!("a connection thread panicked"))??,
            );
        }
        anyhow::Ok(samples)
    })?;
    let elapsed_s = start.elapsed().as_secs_f64();
    let mut from_schedule_us: Vec<u64> = samples.iter().map(|s| s.from_schedule_us).collect();
    let mut from_send_us: Vec<u64> = samples.iter().map(|s| s.from_send_us).collect();
    from_schedule_us.sort_unstable();
    from_send_us.sort_unstable();
    let ok = samples.iter().filter(|s| s.ok).count();
    Ok(OpenLoopReport {
        rate,
        scheduled: total,
        ok,
        not_ok: samples.len() - ok,
        elapsed_s,
        from_schedule_us,
        from_send_us,
    })
}

struct Sample {
    from_schedule_us: u64,
    from_send_us: u64,
    ok: bool,
}

/// Connection `c` of `n` sends requests `c, c + n, c + 2n, …` of the schedule.
fn connection(
    mut stream: TcpStream,
    request: &[u8],
    start: Instant,
    period: Duration,
    c: usize,
    n: usize,
    total: usize,
) -> anyhow::Result<Vec<Sample>> {
    let mut samples = Vec::with_capacity(total / n + 1);
    let mut buf = vec![0u8; 64 * 1024];
    for k in (c..total).step_by(n) {
        let due = start + period.mul_f64(k as f64);
        let now = Instant::now();
        if due > now {
            std::thread::sleep(due - now);
        }
        let sent = Instant::now();
        stream.write_all(request).context("sending")?;
        let status = read_response(&mut stream, &mut buf)?;
        let done = Instant::now();
        samples.push(Sample {
            from_schedule_us: done.saturating_duration_since(due).as_micros() as u64,
            from_send_us: done.saturating_duration_since(sent).as_micros() as u64,
            ok: status == 200,
        });
    }
    Ok(samples)
}

/// Read one answer with a `Content-Length` body; its status code.
fn read_response(stream: &mut TcpStream, buf: &mut Vec<u8>) -> anyhow::Result<u16> {
    let mut len = 0;
    let head_end = loop {
        if len == buf.len() {
            buf.resize(buf.len() * 2, 0);
        }
        let n = stream.read(&mut buf[len..]).context("reading")?;
        if n == 0 {
            bail!("the server closed the connection");
        }
        len += n;
        if let Some(i) = buf[..len].windows(4).position(|w| w == b"\r\n\r\n") {
            break i + 4;
        }
    };
    let head = std::str::from_utf8(&buf[..head_end]).context("answer head is not UTF-8")?;
    let status: u16 = head
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .context("no status code in the answer")?;
    let body_len: usize = head
        .lines()
        .find_map(|l| {
            let (name, value) = l.split_once(':')?;
            name.eq_ignore_ascii_case("content-length")
                .then(|| value.trim().parse().ok())?
        })
        .context("the answer has no Content-Length")?;
    let mut have = len - head_end;
    while have < body_len {
        let want = (body_len - have).min(buf.len());
        let n = stream.read(&mut buf[..want]).context("reading")?;
        if n == 0 {
            bail!("the server closed the connection mid-body");
        }
        have += n;
    }
    if have > body_len {
        bail!("more bytes than one answer: the server pipelined?");
    }
    Ok(status)
}

#[cfg(test)]
mod tests {
    use super::quantile_ms;

    #[test]
    fn nearest_rank_quantiles() {
        let v: Vec<u64> = (1..=100).map(|i| i * 1000).collect();
        assert_eq!(quantile_ms(&v, 0.5), 50.0);
        assert_eq!(quantile_ms(&v, 0.99), 99.0);
        assert_eq!(quantile_ms(&v, 1.0), 100.0);
        assert_eq!(quantile_ms(&v, 0.0), 1.0);
        assert!(quantile_ms(&[], 0.5).is_nan());
    }
}

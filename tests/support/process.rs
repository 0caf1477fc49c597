//! The REAL `sar` binary as a child process, for the suites that must kill, signal or
//! restart the server (crash, graceful stop, start-up errors, request ids in the log).
//!
//! # Finding the binary
//! Cargo builds `sar` before the integration tests and benches of its package and gives
//! its path as `CARGO_BIN_EXE_sar`, so the binary under test is always the current one,
//! built with the test's own profile.
//!
//! # Its environment
//! The child's `SAR_*` variables are exactly those `sar serve` reads, taken from
//! [`ServeConfig`]'s own flag definitions ([`serve_env_vars`]), so a new flag can never
//! leak from the caller's shell into a test server.
//!
//! # Talking to it
//! The child binds `127.0.0.1:0` and logs `serving on http://127.0.0.1:PORT`; [`start`]
//! reads the port from that line and waits (bounded) for `/healthz`. Its stdout and
//! stderr are collected line by line ([`ServerProcess::logs`]). Every wait here is
//! bounded by [`PROCESS_WAIT`]; a child still alive when its handle drops is killed.

use std::ffi::{OsStr, OsString};
use std::io::{BufRead, BufReader};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use clap::Args;
use sar_server::config::{ServeConfig, WorkerConfig};

/// Upper bound of every wait on a child process (start-up, exit).
pub const PROCESS_WAIT: Duration = Duration::from_secs(60);

/// The environment variables `sar serve` and `sar worker` read (`SAR_BIND`, `SAR_DB`,
/// `SAR_LIVE_BIND`, …), from the `env = …` of each flag of [`ServeConfig`] and
/// [`WorkerConfig`].
pub fn serve_env_vars() -> Vec<OsString> {
    let serve = ServeConfig::augment_args(clap::Command::new("serve"));
    let worker = WorkerConfig::augment_args(clap::Command::new("worker"));
    let mut vars: Vec<OsString> = [serve, worker]
        .iter()
        .flat_map(|c| c.get_arguments().filter_map(|a| a.get_env()))
        .map(OsStr::to_os_string)
        .collect();
    vars.sort();
    vars.dedup();
    vars
}

/// A `Command` for the `sar` binary with a clean `SAR_*` environment, no `GLIBC_TUNABLES`, plain (uncoloured)
/// INFO logs, and the repository's `static/` directory.
pub fn sar_command() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_sar"));
    for v in serve_env_vars() {
        cmd.env_remove(v);
    }
    // `sar` chooses its glibc tunables itself (see `sar_server::string_functions`).
    cmd.env_remove(sar_server::string_functions::ENV);
    cmd.env("RUST_LOG", "info")
        .env("NO_COLOR", "1")
        .env(
            "SAR_STATIC_DIR",
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../static"),
        )
        .stdin(Stdio::null());
    cmd
}

/// Run `sar <args>` to its end (bounded by [`PROCESS_WAIT`]): (exit status, stdout, stderr).
pub fn run_to_exit(args: &[&str]) -> (ExitStatus, String, String) {
    let mut child = sar_command()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn sar");
    let out = collect(&mut child);
    let status = wait_bounded(&mut child, PROCESS_WAIT).unwrap_or_else(|| {
        let _ = child.kill();
        panic!("sar {args:?} did not exit within {PROCESS_WAIT:?}");
    });
    // The reader threads end at EOF, right after the exit.
    let deadline = Instant::now() + Duration::from_secs(5);
    while !out.done() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
    }
    (status, out.stdout(), out.stderr())
}

/// `kill -9` the child and wait (bounded) until it is gone.
fn kill9(child: &mut Child) {
    child.kill().expect("SIGKILL");
    wait_bounded(child, PROCESS_WAIT).expect("killed process exits");
}

/// Send SIGTERM (via `kill -TERM`, so no libc dependency) without waiting.
fn sigterm(child: &Child) {
    let status = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("run kill -TERM");
    assert!(status.success(), "kill -TERM failed");
}

/// Poll `try_wait` until the child exits or `limit` passes.
fn wait_bounded(child: &mut Child, limit: Duration) -> Option<ExitStatus> {
    let deadline = Instant::now() + limit;
    loop {
        if let Some(s) = child.try_wait().expect("try_wait") {
            return Some(s);
        }
        if Instant::now() >= deadline {
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Lines read so far from a child's stdout and stderr.
#[derive(Default)]
struct Lines {
    stdout: Vec<String>,
    stderr: Vec<String>,
    /// Streams that reached end of file (2 = both).
    closed: usize,
}

/// Shared handle on the [`Lines`] of one child.
#[derive(Clone, Default)]
struct Output {
    lines: Arc<Mutex<Lines>>,
}

impl Output {
    fn stdout(&self) -> String {
        self.lines.lock().unwrap().stdout.join("\n")
    }
    fn stderr(&self) -> String {
        self.lines.lock().unwrap().stderr.join("\n")
    }
    fn done(&self) -> bool {
        self.lines.lock().unwrap().closed == 2
    }
}

fn collect(child: &mut Child) -> Output {
    let out = Output::default();
    let stdout = child.stdout.take().expect("piped stdout");
    let stderr = child.stderr.take().expect("piped stderr");
    for (k, stream) in [
        (0usize, Box::new(stdout) as Box<dyn std::io::Read + Send>),
        (1, Box::new(stderr)),
    ] {
        let out = out.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stream).lines() {
                let Ok(line) = line else { break };
                let mut g = out.lines.lock().unwrap();
                if k == 0 {
                    g.stdout.push(line);
                } else {
                    g.stderr.push(line);
                }
            }
            out.lines.lock().unwrap().closed += 1;
        });
    }
    out
}

/// A `sar serve` child process on `127.0.0.1`.
pub struct ServerProcess {
    /// Where it listens.
    pub addr: SocketAddr,
    /// Its database file.
    pub db: PathBuf,
    /// A client with a timeout.
    pub client: reqwest::Client,
    child: Child,
    out: Output,
}

/// Start `sar serve --bind 127.0.0.1:0 --db <db> <extra>` and wait until it is healthy.
pub async fn start(db: &Path, extra: &[&str]) -> ServerProcess {
    start_with_env(db, extra, &[]).await
}

/// Like [`start`], with extra environment variables (e.g. a quieter `RUST_LOG`; keep
/// `sar_server=info`, whose "serving on" line gives the port).
pub async fn start_with_env(db: &Path, extra: &[&str], env: &[(&str, &str)]) -> ServerProcess {
    let mut cmd = sar_command();
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.arg("serve")
        .args(["--bind", "127.0.0.1:0", "--db"])
        .arg(db)
        .args(extra);
    spawn_healthy(cmd, "serving on http://", db).await
}

/// Start `cmd` (a [`sar_command`] with `serve` and its flags; `--bind 127.0.0.1:0`
/// among them) and wait until it is healthy, as [`start`] does.
pub async fn start_command(cmd: Command, db: &Path) -> ServerProcess {
    spawn_healthy(cmd, "serving on http://", db).await
}

/// Start `sar worker --db <db> --live-bind 127.0.0.1:0 <extra>` (a worker-only node) and
/// wait until its internal live endpoint answers `/healthz`; `addr` is that endpoint.
pub async fn start_worker(db: &str, extra: &[&str]) -> ServerProcess {
    let mut cmd = sar_command();
    cmd.args(["worker", "--db", db, "--live-bind", "127.0.0.1:0"])
        .args(extra);
    spawn_healthy(cmd, "live endpoint on http://", Path::new(db)).await
}

/// Spawn `cmd`, read its address from the log line starting with `marker`, and wait
/// (bounded by [`PROCESS_WAIT`]) until `/healthz` there answers 200.
async fn spawn_healthy(mut cmd: Command, marker: &str, db: &Path) -> ServerProcess {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn sar");
    let out = collect(&mut child);
    let deadline = Instant::now() + PROCESS_WAIT;
    let addr = loop {
        if let Some(addr) = out
            .stdout()
            .lines()
            .find_map(|l| l.split(marker).nth(1))
            // Up to the end of the address (a space, or a JSON line's closing quote).
            .and_then(|rest| {
                rest.split(|c: char| !(c.is_ascii_alphanumeric() || ".:[]".contains(c)))
                    .next()
            })
            .and_then(|a| a.parse::<SocketAddr>().ok())
        {
            break addr;
        }
        if let Some(status) = child.try_wait().expect("try_wait") {
            panic!(
                "sar exited during start-up ({status}):\n{}\n{}",
                out.stdout(),
                out.stderr()
            );
        }
        assert!(
            Instant::now() < deadline,
            "sar did not log its address ({marker})"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    assert!(addr.ip().is_loopback(), "test servers bind loopback only");
    let client = reqwest::Client::builder()
        .timeout(Duration::from_secs(30))
        .build()
        .expect("client");
    let server = ServerProcess {
        addr,
        db: db.to_path_buf(),
        client,
        child,
        out,
    };
    loop {
        if let Ok(r) = server.client.get(server.url("/healthz")).send().await
            && r.status() == 200
        {
            return server;
        }
        assert!(Instant::now() < deadline, "sar did not become healthy");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

impl ServerProcess {
    /// `http://127.0.0.1:PORT` + `path`.
    pub fn url(&self, path: &str) -> String {
        format!("http://{}{}", self.addr, path)
    }

    /// `ws://127.0.0.1:PORT` + `path`.
    pub fn ws_url(&self, path: &str) -> String {
        format!("ws://{}{}", self.addr, path)
    }

    /// The process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Everything it wrote to stdout (the log) so far.
    pub fn logs(&self) -> String {
        self.out.stdout()
    }

    /// Everything it wrote to stderr so far.
    pub fn stderr(&self) -> String {
        self.out.stderr()
    }

    /// `kill -9`: no chance to clean up. Returns once the process is gone.
    pub fn kill9(&mut self) {
        kill9(&mut self.child);
    }

    /// Send SIGTERM (via `kill -TERM`, so no libc dependency) without waiting.
    pub fn sigterm(&self) {
        sigterm(&self.child);
    }

    /// Wait (bounded by `limit`) for the process to exit; `None` if it is still running.
    pub fn wait_exit(&mut self, limit: Duration) -> Option<ExitStatus> {
        wait_bounded(&mut self.child, limit)
    }

    /// `GET path`'s body as text (any status).
    pub async fn get_text(&self, path: &str) -> String {
        let resp = self.client.get(self.url(path)).send().await.expect("GET");
        resp.text().await.expect("body")
    }

    /// `GET path` → (status, JSON body or `Value::Null`).
    pub async fn get_json(&self, path: &str) -> (u16, serde_json::Value) {
        let resp = self.client.get(self.url(path)).send().await.expect("GET");
        let status = resp.status().as_u16();
        (status, resp.json().await.unwrap_or(serde_json::Value::Null))
    }

    /// The ids of the missions `GET /api/missions?<query>` lists (one page, up to 500).
    pub async fn mission_ids(&self, query: &str) -> std::collections::BTreeSet<String> {
        let (status, list) = self
            .get_json(&format!("/api/missions?limit=500&{query}"))
            .await;
        assert_eq!(status, 200, "{list}");
        list["missions"]
            .as_array()
            .expect("missions")
            .iter()
            .map(|m| m["id"].as_str().expect("id").to_owned())
            .collect()
    }

    /// Poll mission `id` until it has ended (finished, failed or cancelled), for at most
    /// [`super::WAIT`]; its JSON then.
    pub async fn wait_ended(&self, id: &str) -> serde_json::Value {
        let deadline = tokio::time::Instant::now() + super::WAIT;
        loop {
            let (status, m) = self.get_json(&format!("/api/missions/{id}")).await;
            assert_eq!(status, 200, "{m}");
            if matches!(
                m["status"].as_str(),
                Some("finished" | "failed" | "cancelled")
            ) {
                return m;
            }
            assert!(tokio::time::Instant::now() < deadline, "mission {id}: {m}");
            tokio::time::sleep(std::time::Duration::from_millis(25)).await;
        }
    }

    /// `POST path` with a JSON body → (status, JSON body or `Value::Null`).
    pub async fn post_json(
        &self,
        path: &str,
        body: &serde_json::Value,
    ) -> (u16, serde_json::Value) {
        let resp = self
            .client
            .post(self.url(path))
            .json(body)
            .send()
            .await
            .expect("POST");
        let status = resp.status().as_u16();
        (status, resp.json().await.unwrap_or(serde_json::Value::Null))
    }
}

impl Drop for ServerProcess {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(None)) {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

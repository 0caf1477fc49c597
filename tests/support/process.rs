//! The REAL `sar` binary as a child process, for the suites that must kill, signal or
//! restart the server (crash, graceful stop, start-up errors, request ids in the log).
//!
//! # Finding the binary
//! Cargo only exposes `CARGO_BIN_EXE_<name>` to the integration tests of the package that
//! owns the binary, and `sar` belongs to `sar-server`, not to this crate. So
//! [`sar_binary`] runs `cargo build -p sar-server --bin sar` once per test process (a
//! no-op when it is up to date, and it keeps a stale binary from being tested) with the
//! same profile as the test executable, then takes `target/<profile>/sar` next to the
//! test executable (`target/<profile>/deps/<test>-<hash>`). `SAR_BIN` overrides both.
//!
//! # Talking to it
//! The child binds `127.0.0.1:0` and logs `serving on http://127.0.0.1:PORT`; [`start`]
//! reads the port from that line and waits (bounded) for `/healthz`. Its stdout and
//! stderr are collected line by line ([`ServerProcess::logs`]). Every wait here is
//! bounded by [`PROCESS_WAIT`]; a child still alive when its handle drops is killed.

use std::io::{BufRead, BufReader};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

/// Upper bound of every wait on a child process (start-up, exit).
pub const PROCESS_WAIT: Duration = Duration::from_secs(60);

/// Environment variables of `sar serve` that must not leak from the caller's shell into
/// a test server.
const SAR_ENV: &[&str] = &[
    "SAR_BIND",
    "SAR_DB",
    "SAR_WORKERS",
    "SAR_QUEUE_CAPACITY",
    "SAR_FRAME_RATE",
    "SAR_MAX_BODY_BYTES",
    "SAR_REQUEST_TIMEOUT_S",
    "SAR_SHUTDOWN_GRACE_S",
    "SAR_STATIC_DIR",
    "SAR_API_TOKEN",
    "SAR_PRIVATE",
    "SAR_CORS_ORIGIN",
];

/// Path of an up-to-date `sar` binary (see the module docs).
pub fn sar_binary() -> PathBuf {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        if let Ok(p) = std::env::var("SAR_BIN") {
            return PathBuf::from(p);
        }
        let exe = std::env::current_exe().expect("test executable path");
        // target/<profile>/deps/<test>-<hash> → target/<profile>
        let profile_dir = exe
            .parent()
            .and_then(Path::parent)
            .expect("test executable lives in target/<profile>/deps")
            .to_path_buf();
        let profile = profile_dir
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("debug")
            .to_string();
        let target_dir = profile_dir.parent().expect("target dir").to_path_buf();
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut cmd = Command::new(cargo);
        cmd.args(["build", "-q", "-p", "sar-server", "--bin", "sar"])
            .arg("--target-dir")
            .arg(&target_dir)
            .current_dir(env!("CARGO_MANIFEST_DIR"));
        match profile.as_str() {
            "debug" => {}
            "release" => {
                cmd.arg("--release");
            }
            other => {
                cmd.args(["--profile", other]);
            }
        }
        let status = cmd
            .status()
            .expect("running cargo build for the sar binary");
        assert!(
            status.success(),
            "cargo build -p sar-server --bin sar failed"
        );
        let bin = profile_dir.join(format!("sar{}", std::env::consts::EXE_SUFFIX));
        assert!(bin.exists(), "{} missing after the build", bin.display());
        bin
    })
    .clone()
}

/// A `Command` for the `sar` binary with a clean `SAR_*` environment, no `GLIBC_TUNABLES`, plain (uncoloured)
/// INFO logs, and the repository's `static/` directory.
pub fn sar_command() -> Command {
    let mut cmd = Command::new(sar_binary());
    for v in SAR_ENV {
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
    let mut child = cmd
        .arg("serve")
        .args(["--bind", "127.0.0.1:0", "--db"])
        .arg(db)
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn sar serve");
    let out = collect(&mut child);
    let deadline = Instant::now() + PROCESS_WAIT;
    let addr = loop {
        if let Some(addr) = out
            .stdout()
            .lines()
            .find_map(|l| l.split("serving on http://").nth(1))
            .and_then(|rest| rest.split_whitespace().next())
            .and_then(|a| a.parse::<SocketAddr>().ok())
        {
            break addr;
        }
        if let Some(status) = child.try_wait().expect("try_wait") {
            panic!(
                "sar serve exited during start-up ({status}):\n{}\n{}",
                out.stdout(),
                out.stderr()
            );
        }
        assert!(
            Instant::now() < deadline,
            "sar serve did not log its address"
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
        assert!(
            Instant::now() < deadline,
            "sar serve did not become healthy"
        );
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
        self.child.kill().expect("SIGKILL");
        wait_bounded(&mut self.child, PROCESS_WAIT).expect("killed process exits");
    }

    /// Send SIGTERM (via `kill -TERM`, so no libc dependency) without waiting.
    pub fn sigterm(&self) {
        let status = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status()
            .expect("run kill -TERM");
        assert!(status.success(), "kill -TERM failed");
    }

    /// Wait (bounded by `limit`) for the process to exit; `None` if it is still running.
    pub fn wait_exit(&mut self, limit: Duration) -> Option<ExitStatus> {
        wait_bounded(&mut self.child, limit)
    }

    /// `GET path` → (status, JSON body or `Value::Null`).
    pub async fn get_json(&self, path: &str) -> (u16, serde_json::Value) {
        let resp = self.client.get(self.url(path)).send().await.expect("GET");
        let status = resp.status().as_u16();
        (status, resp.json().await.unwrap_or(serde_json::Value::Null))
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

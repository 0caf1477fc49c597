//! Service configuration: every flag also from an environment variable.

use std::net::SocketAddr;

/// Flags of `sar serve` (and of `sar` with no subcommand).
#[derive(Debug, Clone, clap::Args)]
pub struct ServeConfig {
    /// Address to bind (loopback by default).
    #[arg(long, env = "SAR_BIND", default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,
}

impl Default for ServeConfig {
    fn default() -> Self {
        Self {
            bind: SocketAddr::from(([127, 0, 0, 1], 8080)),
        }
    }
}

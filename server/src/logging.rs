//! The log: `tracing` events written to stdout (the service) or stderr (the CLI), as
//! plain text or as JSON lines (`--log-format`, `SAR_LOG_FORMAT`); the level from
//! `RUST_LOG`.
//!
//! - **text**: one line per event; ANSI colours only when the stream is a terminal and
//!   `NO_COLOR` is unset or empty (<https://no-color.org>), so `sar serve > server.log`
//!   writes plain text.
//! - **json**: one JSON object per line for a collector (Loki, Elasticsearch, journald's
//!   `journalctl -o json` pipes, …): `timestamp` (RFC 3339, UTC), `level`, `target`,
//!   `message`, the event's own fields, and the fields of every span it is in, flattened
//!   into the object — so a request's lines carry its `request_id` (and `method`, `uri`),
//!   a mission's its `mission_id` and `batch_id`. No colour, ever.

use std::io::IsTerminal;

use serde_json::{Map, Value};
use tracing::field::{Field, Visit};
use tracing::{Event, Subscriber};
use tracing_subscriber::fmt::format::{JsonFields, Writer};
use tracing_subscriber::fmt::{FmtContext, FormatEvent, FormatFields, FormattedFields};
use tracing_subscriber::registry::LookupSpan;

/// How log lines are written (`--log-format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum LogFormat {
    /// Human-readable lines; coloured on a terminal only.
    #[default]
    Text,
    /// One JSON object per line (see the module docs).
    Json,
}

/// Where the log goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogStream {
    /// The service's log.
    Stdout,
    /// The CLI's (stdout carries its results).
    Stderr,
}

/// Whether text lines may carry ANSI colours: `stream` is a terminal and `NO_COLOR` is
/// unset or empty.
pub fn colours(stream_is_terminal: bool, no_color: Option<&std::ffi::OsStr>) -> bool {
    stream_is_terminal && no_color.is_none_or(|v| v.is_empty())
}

/// Install the global subscriber: `format` lines on `stream`, at `RUST_LOG` or else
/// `default_level`.
pub fn init(format: LogFormat, stream: LogStream, default_level: &str) {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| default_level.into());
    let terminal = match stream {
        LogStream::Stdout => std::io::stdout().is_terminal(),
        LogStream::Stderr => std::io::stderr().is_terminal(),
    };
    let builder = tracing_subscriber::fmt().with_env_filter(filter);
    let result = match (format, stream) {
        (LogFormat::Text, s) => {
            let builder =
                builder.with_ansi(colours(terminal, std::env::var_os("NO_COLOR").as_deref()));
            match s {
                LogStream::Stdout => builder.try_init(),
                LogStream::Stderr => builder.with_writer(std::io::stderr).try_init(),
            }
        }
        (LogFormat::Json, s) => {
            let builder = builder
                .with_ansi(false)
                .fmt_fields(JsonFields::new())
                .event_format(JsonLines);
            match s {
                LogStream::Stdout => builder.try_init(),
                LogStream::Stderr => builder.with_writer(std::io::stderr).try_init(),
            }
        }
    };
    // Already installed (a test harness): keep that one.
    let _ = result;
}

/// The JSON-lines event format (see the module docs). Span fields are kept as JSON by
/// [`JsonFields`] when the span is created; each event parses and merges them, root span
/// first, then its own fields.
pub struct JsonLines;

impl<S, N> FormatEvent<S, N> for JsonLines
where
    S: Subscriber + for<'a> LookupSpan<'a>,
    N: for<'a> FormatFields<'a> + 'static,
{
    fn format_event(
        &self,
        ctx: &FmtContext<'_, S, N>,
        mut writer: Writer<'_>,
        event: &Event<'_>,
    ) -> std::fmt::Result {
        let meta = event.metadata();
        let mut line = Map::new();
        line.insert("timestamp".into(), Value::String(timestamp()));
        line.insert("level".into(), Value::String(meta.level().as_str().into()));
        line.insert("target".into(), Value::String(meta.target().into()));
        if let Some(scope) = ctx.event_scope() {
            for span in scope.from_root() {
                let extensions = span.extensions();
                if let Some(fields) = extensions.get::<FormattedFields<N>>()
                    && let Ok(Value::Object(fields)) = serde_json::from_str::<Value>(fields)
                {
                    line.extend(fields);
                }
            }
        }
        event.record(&mut FieldsInto(&mut line));
        writeln!(writer, "{}", Value::Object(line))
    }
}

/// Now, RFC 3339 in UTC (nanoseconds).
fn timestamp() -> String {
    use time::format_description::well_known::Rfc3339;
    time::OffsetDateTime::now_utc()
        .format(&Rfc3339)
        .unwrap_or_default()
}

/// Records an event's fields into a JSON object (numbers and booleans as such).
struct FieldsInto<'a>(&'a mut Map<String, Value>);

impl Visit for FieldsInto<'_> {
    fn record_f64(&mut self, field: &Field, value: f64) {
        let v = serde_json::Number::from_f64(value).map_or(Value::Null, Value::Number);
        self.0.insert(field.name().into(), v);
    }
    fn record_i64(&mut self, field: &Field, value: i64) {
        self.0.insert(field.name().into(), value.into());
    }
    fn record_u64(&mut self, field: &Field, value: u64) {
        self.0.insert(field.name().into(), value.into());
    }
    fn record_bool(&mut self, field: &Field, value: bool) {
        self.0.insert(field.name().into(), value.into());
    }
    fn record_str(&mut self, field: &Field, value: &str) {
        self.0.insert(field.name().into(), value.into());
    }
    fn record_debug(&mut self, field: &Field, value: &dyn std::fmt::Debug) {
        self.0
            .insert(field.name().into(), Value::String(format!("{value:?}")));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    #[test]
    fn colours_only_on_a_terminal_without_no_color() {
        assert!(colours(true, None));
        assert!(colours(true, Some("".as_ref())));
        assert!(!colours(true, Some("1".as_ref())));
        assert!(!colours(false, None));
    }

    #[derive(Clone, Default)]
    struct Buffer(Arc<Mutex<Vec<u8>>>);

    impl std::io::Write for Buffer {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn json_lines_carry_the_fields_of_their_spans() {
        let buffer = Buffer::default();
        let writer = buffer.clone();
        let subscriber = tracing_subscriber::fmt()
            .with_ansi(false)
            .fmt_fields(JsonFields::new())
            .event_format(JsonLines)
            .with_writer(move || writer.clone())
            .finish();
        tracing::subscriber::with_default(subscriber, || {
            let request = tracing::info_span!("request", request_id = "r-1");
            let _r = request.enter();
            let mission = tracing::info_span!("mission", mission_id = %"m-1", batch_id = %"b-1");
            let _m = mission.enter();
            tracing::info!(outcome = "success", sim_s = 12.5, "mission finished");
        });
        let text = String::from_utf8(buffer.0.lock().unwrap().clone()).unwrap();
        let line: Value = serde_json::from_str(text.trim()).expect(&text);
        assert_eq!(line["message"], "mission finished");
        assert_eq!(line["level"], "INFO");
        assert_eq!(line["request_id"], "r-1");
        assert_eq!(line["mission_id"], "m-1");
        assert_eq!(line["batch_id"], "b-1");
        assert_eq!(line["outcome"], "success");
        assert_eq!(line["sim_s"], 12.5);
        assert!(line["timestamp"].as_str().unwrap().ends_with('Z'), "{line}");
        assert!(line["target"].as_str().unwrap().starts_with("sar_server"));
    }
}

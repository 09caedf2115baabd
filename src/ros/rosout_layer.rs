//! `tracing` output that also reaches `/rosout` (rcl_interfaces/msg/Log), so that
//! ROS tools see the nodes' logs.

use std::fmt::Write as _;
use std::sync::{Arc, Mutex, OnceLock};

use ros2_client::Publisher;

use crate::msgs::builtin_interfaces::Time;
use crate::msgs::rcl_interfaces::Log;
use tracing::field::{Field, Visit};
use tracing::{Event, Level, Subscriber};
use tracing_subscriber::layer::Context;
use tracing_subscriber::prelude::*;
use tracing_subscriber::{EnvFilter, Layer};

/// Where log records go once the node exists.
struct RosoutSink {
    node_name: String,
    publisher: Publisher<Log>,
}

static SINK: OnceLock<Arc<Mutex<Option<RosoutSink>>>> = OnceLock::new();

fn sink() -> &'static Arc<Mutex<Option<RosoutSink>>> {
    SINK.get_or_init(|| Arc::new(Mutex::new(None)))
}

/// How a process logs (from its ROS arguments).
#[derive(Debug, Clone, PartialEq)]
pub struct LogOptions {
    /// Every logger's level (`--log-level level`); INFO if none.
    pub level: Option<String>,
    /// One logger's level (`--log-level name:=level`): the node's own name sets this
    /// crate's records, any other name is a library's target (`rustdds`, `ros2_client`).
    pub logger_levels: Vec<(String, String)>,
    /// The names the node answers to (its default and `__node` names).
    pub node_names: Vec<String>,
    /// Records on the console (stderr), as rcutils prints them.
    pub console: bool,
}

impl LogOptions {
    /// The `tracing` filter: `RUST_LOG` if set, else the levels asked for, with the
    /// transport quiet unless a level names it.
    pub fn filter(&self) -> String {
        if let Ok(env) = std::env::var("RUST_LOG") {
            return env;
        }
        let level = self.level.as_deref().unwrap_or("info").to_lowercase();
        let mut directives = vec![level, "rustdds=off".to_string(), "ros2_client=warn".to_string()];
        for (name, level) in &self.logger_levels {
            let target = if self.node_names.contains(name) { env!("CARGO_CRATE_NAME") } else { name.as_str() };
            directives.push(format!("{target}={level}"));
        }
        directives.join(",")
    }
}

/// Installs the process's tracing subscriber: the console (stderr, rcutils' format
/// `[LEVEL] [seconds.nanoseconds] [node]: message`) unless disabled, plus `/rosout` once
/// [`attach_rosout`] is called, both filtered by the levels asked for. Safe to call twice
/// (the first call's options hold).
pub fn init_logging(options: &LogOptions) {
    if let Some(name) = options.node_names.last() {
        let _ = LOGGER_NAME.set(name.clone());
    }
    let filter = options.filter();
    let console = options.console.then_some(ConsoleLayer);
    let _ = tracing_subscriber::registry()
        .with(EnvFilter::try_new(&filter).unwrap_or_else(|_| EnvFilter::new("info")))
        .with(console)
        .with(RosoutLayer)
        .try_init();
}

/// The logger name the console prints: the node's (set before the node exists).
static LOGGER_NAME: OnceLock<String> = OnceLock::new();

/// rcutils' console output: `[INFO] [1735040000.123456789] [icub_sim]: message`.
struct ConsoleLayer;

impl<S: Subscriber> Layer<S> for ConsoleLayer {
    fn on_event(&self, event: &Event<'_>, _ctx: Context<'_, S>) {
        let mut v = MessageVisitor(String::new());
        event.record(&mut v);
        let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
        let severity = match *event.metadata().level() {
            Level::ERROR => "ERROR",
            Level::WARN => "WARN",
            Level::INFO => "INFO",
            _ => "DEBUG",
        };
        let name = LOGGER_NAME.get().map_or(env!("CARGO_CRATE_NAME"), String::as_str);
        let line = format!("[{severity}] [{}.{:09}] [{name}]: {}\n", now.as_secs(), now.subsec_nanos(), v.0);
        let _ = std::io::Write::write_all(&mut std::io::stderr().lock(), line.as_bytes());
    }
}

/// Sends this process's log records at INFO and above to `publisher` from now on.
pub fn attach_rosout(node_name: &str, publisher: Publisher<Log>) {
    if let Ok(mut s) = sink().lock() {
        *s = Some(RosoutSink { node_name: node_name.to_string(), publisher });
    }
}

struct RosoutLayer;

thread_local! {
    /// This thread is inside [`RosoutLayer::on_event`], publishing a record.
    static PUBLISHING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

struct MessageVisitor(String);

impl Visit for MessageVisitor {
    fn record_debug(&mut self, field: &Field, value: &dyn std::fmt::Debug) {
        if field.name() == "message" {
            let _ = write!(self.0, "{value:?}");
        } else {
            let _ = write!(self.0, " {}={value:?}", field.name());
        }
    }
    fn record_str(&mut self, field: &Field, value: &str) {
        if field.name() == "message" {
            self.0.push_str(value);
        } else {
            let _ = write!(self.0, " {}={value}", field.name());
        }
    }
}

impl<S: Subscriber> Layer<S> for RosoutLayer {
    fn on_event(&self, event: &Event<'_>, _ctx: Context<'_, S>) {
        let meta = event.metadata();
        let level = *meta.level();
        if level > Level::INFO {
            return;
        }
        // The transport's own records would loop back through the transport.
        let target = meta.target();
        if target.starts_with("rustdds") || target.starts_with("ros2_client") || target.starts_with("mio") {
            return;
        }
        // A record logged while this thread publishes one (the transport logging from
        // inside `publish`) is not sent: it would wait on the lock this thread holds.
        // Records of other threads wait for the lock (try_lock dropped a record whenever
        // two threads logged at once: the simulator's step and command threads do).
        if PUBLISHING.with(|p| p.get()) {
            return;
        }
        let Ok(guard) = sink().lock() else { return };
        let Some(s) = guard.as_ref() else { return };
        PUBLISHING.with(|p| p.set(true));
        let mut v = MessageVisitor(String::new());
        event.record(&mut v);
        let level = match level {
            Level::ERROR => Log::ERROR,
            Level::WARN => Log::WARN,
            _ => Log::INFO,
        };
        let _ = s.publisher.publish(Log {
            stamp: Time::now(),
            level,
            name: s.node_name.clone(),
            msg: v.0,
            file: meta.file().unwrap_or_default().to_string(),
            function: meta.module_path().unwrap_or_default().to_string(),
            line: meta.line().unwrap_or_default(),
        });
        PUBLISHING.with(|p| p.set(false));
    }
}

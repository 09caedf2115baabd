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

/// Installs the process's tracing subscriber: stderr (filtered by `RUST_LOG` or
/// `level`) plus `/rosout` once [`attach_rosout`] is called. Safe to call twice.
pub fn init_logging(level: Option<&str>) {
    let filter = std::env::var("RUST_LOG")
        .ok()
        .or_else(|| level.map(|l| format!("{},rustdds=off,ros2_client=warn", l.to_lowercase())))
        .unwrap_or_else(|| "info,rustdds=off,ros2_client=warn".to_string());
    let fmt = tracing_subscriber::fmt::layer().with_writer(std::io::stderr).with_target(false);
    let _ = tracing_subscriber::registry()
        .with(EnvFilter::try_new(&filter).unwrap_or_else(|_| EnvFilter::new("info")))
        .with(fmt)
        .with(RosoutLayer)
        .try_init();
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

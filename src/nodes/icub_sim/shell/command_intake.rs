//! The simulator's incoming commands, read on a thread of their own.
//!
//! Taking from a RustDDS reader costs a system call even when nothing is there (it first
//! drains the reader's notification socket): five command readers polled every 1 ms step
//! were a tenth of the step thread's time. Here one thread waits on all of them at once
//! (their async streams, woken by RustDDS) and forwards each message through a channel
//! the step thread drains without a system call.

use std::thread::JoinHandle;

use crossbeam_channel::{unbounded, Receiver};
use futures::stream::{select_all, BoxStream, StreamExt};
use ros2_client::Subscription;

use crate::msgs::cds_reach_msgs::Perturbation;
use crate::msgs::sensor_msgs::JointState;
use crate::robot::Part;

/// One message for the simulator.
#[derive(Debug, Clone)]
pub enum Incoming {
    /// A joint command of one part.
    Command(Part, JointState),
    /// A perturbation request.
    Perturbation(Perturbation),
}

/// The reading thread and its channel.
pub struct CommandIntake {
    incoming: Receiver<Incoming>,
    _reader: JoinHandle<()>,
}

impl CommandIntake {
    /// Starts the thread over the command subscriptions of each part and the perturbation
    /// subscription. It ends with the process.
    pub fn start(
        commands: Vec<(Part, Subscription<JointState>)>,
        perturbations: Subscription<Perturbation>,
    ) -> std::io::Result<Self> {
        let (tx, rx) = unbounded();
        let reader = std::thread::Builder::new().name("command intake".into()).spawn(move || {
            // an error names its topic
            type Item = Result<Incoming, (String, String)>;
            let mut streams: Vec<BoxStream<'_, Item>> = Vec::new();
            for (part, sub) in &commands {
                let (part, topic) = (*part, part.command_topic());
                let stream = sub.async_stream().map(move |r| {
                    r.map(|(m, _)| Incoming::Command(part, m)).map_err(|e| (topic.clone(), format!("{e:?}")))
                });
                streams.push(stream.boxed());
            }
            let perturb = perturbations.async_stream().map(|r| {
                r.map(|(m, _)| Incoming::Perturbation(m))
                    .map_err(|e| ("/icub/sim/perturb".to_string(), format!("{e:?}")))
            });
            streams.push(perturb.boxed());
            let mut all = select_all(streams);
            let mut refused = std::collections::HashSet::new();
            futures::executor::block_on(async {
                while let Some(item) = all.next().await {
                    match item {
                        Ok(incoming) => {
                            if tx.send(incoming).is_err() {
                                return; // the step loop has ended
                            }
                        }
                        Err((topic, e)) => {
                            if refused.insert(topic.clone()) {
                                tracing::warn!(
                                    "{topic}: ignoring a message that is not of the topic's type: {e} (logged once)"
                                );
                            }
                        }
                    }
                }
            });
        })?;
        Ok(CommandIntake { incoming: rx, _reader: reader })
    }

    /// Hands every message that has arrived to `f`, in arrival order; returns how many.
    pub fn drain(&self, mut f: impl FnMut(Incoming)) -> usize {
        let mut n = 0;
        while let Ok(m) = self.incoming.try_recv() {
            f(m);
            n += 1;
        }
        n
    }
}

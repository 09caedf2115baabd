//! The simulator's incoming commands, read on a thread of their own.
//!
//! Taking from a RustDDS reader costs a system call even when nothing is there (it first
//! drains the reader's notification socket): five command readers polled every 1 ms step
//! were a tenth of the step thread's time. Here one thread waits on all of them at once
//! (their async streams, woken by RustDDS) and forwards each message through a channel
//! the step thread drains without a system call.
//!
//! The channel is bounded ([`CAPACITY`]): a step thread that falls behind (or has stopped
//! after a divergence and only discards) never makes it grow; when it is full the oldest
//! message gives way to the newest, counted and logged once.

use std::thread::JoinHandle;

use crossbeam_channel::{bounded, Receiver, TrySendError};
use futures::stream::{select_all, BoxStream, StreamExt};
use ros2_client::Subscription;

use crate::msgs::cds_reach_msgs::Perturbation;
use crate::msgs::sensor_msgs::JointState;
use crate::msgs::std_msgs::Float64MultiArray;
use crate::msgs::trajectory_msgs::JointTrajectory;
use crate::robot::Part;

/// One message for the simulator.
#[derive(Debug, Clone)]
pub enum Incoming {
    /// A joint command of one part.
    Command(Part, JointState),
    /// A joint trajectory for one part.
    Trajectory(Part, JointTrajectory),
    /// Positions of all of one part's joints, in [`Part::joints`] order.
    Positions(Part, Float64MultiArray),
    /// A perturbation request.
    Perturbation(Perturbation),
}

/// The command subscriptions of one part: joint states by name, trajectories, and
/// forward-controller position arrays.
pub struct PartInputs {
    pub part: Part,
    /// The resolved names of the three topics (for the logs).
    pub topics: [String; 3],
    pub joint_state: Subscription<JointState>,
    pub trajectory: Subscription<JointTrajectory>,
    pub positions: Subscription<Float64MultiArray>,
}

/// Most messages waiting for the step thread: 2.5 s of the suite's commands (four parts at
/// 100 Hz), where the step thread takes them every 1 ms step.
pub const CAPACITY: usize = 1024;

/// The reading thread and its channel.
pub struct CommandIntake {
    incoming: Receiver<Incoming>,
    _reader: JoinHandle<()>,
}

impl CommandIntake {
    /// Starts the thread over the command subscriptions of each part and the perturbation
    /// subscription. It ends with the process.
    pub fn start(
        commands: Vec<PartInputs>,
        perturbations: (Subscription<Perturbation>, String),
    ) -> std::io::Result<Self> {
        let (tx, rx) = bounded(CAPACITY);
        let oldest = rx.clone();
        let reader = std::thread::Builder::new().name("command intake".into()).spawn(move || {
            // an error names its topic
            type Item = Result<Incoming, (String, String)>;
            let mut streams: Vec<BoxStream<'_, Item>> = Vec::new();
            for inputs in &commands {
                let part = inputs.part;
                let [topic, t_topic, p_topic] = inputs.topics.clone();
                let stream = inputs.joint_state.async_stream().map(move |r| {
                    r.map(|(m, _)| Incoming::Command(part, m)).map_err(|e| (topic.clone(), format!("{e:?}")))
                });
                streams.push(stream.boxed());
                let stream = inputs.trajectory.async_stream().map(move |r| {
                    r.map(|(m, _)| Incoming::Trajectory(part, m)).map_err(|e| (t_topic.clone(), format!("{e:?}")))
                });
                streams.push(stream.boxed());
                let stream = inputs.positions.async_stream().map(move |r| {
                    r.map(|(m, _)| Incoming::Positions(part, m)).map_err(|e| (p_topic.clone(), format!("{e:?}")))
                });
                streams.push(stream.boxed());
            }
            let (perturbations, perturb_topic) = &perturbations;
            let perturb = perturbations.async_stream().map(|r| {
                r.map(|(m, _)| Incoming::Perturbation(m)).map_err(|e| (perturb_topic.clone(), format!("{e:?}")))
            });
            streams.push(perturb.boxed());
            let mut all = select_all(streams);
            let mut refused = std::collections::HashSet::new();
            let mut dropped = 0_u64;
            futures::executor::block_on(async {
                while let Some(item) = all.next().await {
                    match item {
                        Ok(incoming) => match push_newest(&tx, &oldest, incoming) {
                            Some(0) => {}
                            Some(n) => {
                                if dropped == 0 {
                                    tracing::warn!(
                                        "commands arrive faster than the simulator takes them: \
                                         {CAPACITY} waiting, the oldest dropped (logged once)"
                                    );
                                }
                                dropped += n;
                            }
                            // not while this thread holds `oldest`: it ends with the process
                            None => return,
                        },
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

/// Sends `message` on a bounded channel, taking the oldest waiting message off (through
/// `oldest`, a receiver of the same channel) while it is full: how many gave way, or None when
/// the receiving side has ended.
fn push_newest<T>(tx: &crossbeam_channel::Sender<T>, oldest: &Receiver<T>, mut message: T) -> Option<u64> {
    let mut dropped = 0;
    loop {
        match tx.try_send(message) {
            Ok(()) => return Some(dropped),
            Err(TrySendError::Full(back)) => {
                // the step thread may have taken it first: then nothing is dropped here
                if oldest.try_recv().is_ok() {
                    dropped += 1;
                }
                message = back;
            }
            Err(TrySendError::Disconnected(_)) => return None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_channel_keeps_the_newest_messages_and_counts_the_ones_dropped() {
        let (tx, rx) = bounded(3);
        let oldest = rx.clone();
        let dropped: Vec<Option<u64>> = (0..5).map(|k| push_newest(&tx, &oldest, k)).collect();
        assert_eq!(dropped, [Some(0), Some(0), Some(0), Some(1), Some(1)]);
        assert_eq!(rx.try_iter().collect::<Vec<_>>(), [2, 3, 4], "the newest three, in order");
        drop((rx, oldest));
        assert_eq!(push_newest(&tx, &bounded(1).1, 9), None, "the receivers are gone");
    }
}

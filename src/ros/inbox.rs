//! Taking messages without trusting the wire: a sample that does not deserialise as
//! the topic's type (a publisher of another type, a truncated or oversized message)
//! is logged once per subscription, counted and skipped; the node keeps running.

use ros2_client::{MessageInfo, Subscription};

/// A subscription with bad-message accounting.
pub struct Inbox<M> {
    subscription: Subscription<M>,
    topic: String,
    rejected: u64,
}

impl<M: 'static + serde::de::DeserializeOwned> Inbox<M> {
    pub fn new(subscription: Subscription<M>, topic: impl Into<String>) -> Self {
        Inbox { subscription, topic: topic.into(), rejected: 0 }
    }

    /// Hands every waiting good message to `f`; returns how many there were.
    pub fn drain(&mut self, mut f: impl FnMut(M, MessageInfo)) -> usize {
        let mut n = 0;
        loop {
            match self.subscription.take() {
                Ok(Some((m, info))) => {
                    n += 1;
                    f(m, info);
                }
                Ok(None) => return n,
                Err(e) => {
                    if self.rejected == 0 {
                        tracing::warn!("{}: ignoring a message that is not of the topic's type: {e:?}", self.topic);
                    }
                    self.rejected += 1;
                }
            }
        }
    }

    /// The newest waiting good message, if any (older ones are dropped).
    pub fn latest(&mut self) -> Option<M> {
        let mut last = None;
        self.drain(|m, _| last = Some(m));
        last
    }

    /// Messages refused so far.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    pub fn subscription(&self) -> &Subscription<M> {
        &self.subscription
    }
}

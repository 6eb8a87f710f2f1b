//! One client's subscriptions: subscription id -> channel, with the spec's rules (one subscription per
//! channel, ids not reused while active, only advertised channels).

use std::collections::BTreeMap;

use super::protocol::{ClientOp, Subscription};
use crate::channels::Topic;

#[derive(Debug, Default)]
pub struct Subscriptions {
    by_id: BTreeMap<u32, Topic>,
}

impl Subscriptions {
    /// Applies a client operation; the problems, one sentence each, for `status` replies.
    pub fn apply(&mut self, op: ClientOp) -> Vec<String> {
        let mut problems = Vec::new();
        match op {
            ClientOp::Subscribe(subscriptions) => {
                for Subscription { id, channel_id } in subscriptions {
                    let Some(topic) = Topic::from_id(channel_id) else {
                        problems.push(format!("subscription {id}: no channel {channel_id}"));
                        continue;
                    };
                    if self.by_id.contains_key(&id) {
                        problems.push(format!("subscription id {id} is already in use"));
                    } else if self.by_id.values().any(|t| *t == topic) {
                        problems.push(format!(
                            "channel {channel_id} ({}) is already subscribed",
                            topic.name()
                        ));
                    } else {
                        self.by_id.insert(id, topic);
                    }
                }
            }
            ClientOp::Unsubscribe(ids) => {
                for id in ids {
                    if self.by_id.remove(&id).is_none() {
                        problems.push(format!("no subscription {id} to end"));
                    }
                }
            }
        }
        problems
    }

    /// The subscription id that receives `topic`, if any.
    pub fn id_for(&self, topic: Topic) -> Option<u32> {
        self.by_id.iter().find(|(_, t)| **t == topic).map(|(id, _)| *id)
    }

    pub fn is_empty(&self) -> bool {
        self.by_id.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn subscribe(pairs: &[(u32, u64)]) -> ClientOp {
        ClientOp::Subscribe(
            pairs
                .iter()
                .map(|&(id, channel_id)| Subscription { id, channel_id })
                .collect(),
        )
    }

    #[test]
    fn subscribing_routes_a_channel_to_its_id_and_refuses_what_the_spec_forbids() {
        let mut subs = Subscriptions::default();
        assert!(subs.apply(subscribe(&[(7, 1), (8, 4)])).is_empty());
        assert_eq!(subs.id_for(Topic::Hcsr04), Some(7));
        assert_eq!(subs.id_for(Topic::TofTransform), Some(8));
        assert_eq!(subs.id_for(Topic::Tof), None);
        let problems = subs.apply(subscribe(&[(7, 3), (9, 1), (10, 99)]));
        assert_eq!(problems.len(), 3, "{problems:?}");
        assert!(problems[0].contains("already in use"));
        assert!(problems[1].contains("already subscribed"));
        assert!(problems[2].contains("no channel 99"));
        assert!(subs.apply(ClientOp::Unsubscribe(vec![7])).is_empty());
        assert_eq!(subs.id_for(Topic::Hcsr04), None);
        assert_eq!(subs.apply(ClientOp::Unsubscribe(vec![7])).len(), 1);
        // After unsubscribing, the id may be reused.
        assert!(subs.apply(subscribe(&[(7, 3)])).is_empty());
    }
}

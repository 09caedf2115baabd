//! What every DS node does around its level, written once for the three (`gaze_ds`, `arm_ds`,
//! `hand_ds`), free of messages: the planner's segments (a stop segment makes the node hold
//! and keep its goals for when the reach goes on), the master's deadline (silent past it, the
//! node holds), the control clock, and the first command's wait (the node names the inputs it
//! still waits for). Each node's own part, what turns its inputs into a command, is an
//! [`Embodiment`]; the ROS shell ([`super::shell`]) only moves messages in and out.

use std::time::Duration;

use crate::nodes::control_clock::ControlClock;
use crate::nodes::first_command::{FirstCommand, Need, FIRST_COMMAND_PATIENCE};
use crate::nodes::watchdog::{Watchdog, WatchdogEvent};
use crate::types::Segment;

/// One DS node's own part: its inputs, its core's step, its command.
pub trait Embodiment {
    /// What the master gives: ξ̃ from a coupling, vision's objects for the gaze.
    type Master;
    /// One joint reading of the node's joints.
    type Reading;
    /// What a step commands.
    type Command;
    /// The input whose silence makes the node hold (its master's topic).
    const MASTER: &'static str;
    /// What the node does while it holds, for its log ("the arm stops").
    const HOLDING: &'static str;

    /// A segment of the planner that does not stop the reach.
    fn take_segment(&mut self, segment: &Segment);
    fn take_master(&mut self, master: Self::Master);
    fn take_reading(&mut self, reading: Self::Reading);
    /// The inputs besides `/clock` the first command waits for, and whether each was heard.
    fn needs(&self) -> Vec<Need>;
    /// One control cycle of `dt` seconds; what it has to say goes to `said` (logged once
    /// where the embodiment keeps count).
    fn step(&mut self, dt: f64, said: &mut Vec<String>) -> Option<Self::Command>;
}

/// What one pass of the node's loop gives the shell: lines to log, and the command of a
/// control cycle that was due and not held.
#[derive(Debug)]
pub struct Tick<C> {
    pub said: Vec<String>,
    pub command: Option<C>,
}

/// A DS node between passes of its loop.
pub struct DsNode<E: Embodiment> {
    pub embodiment: E,
    clock: ControlClock,
    master: Watchdog,
    first: FirstCommand,
    /// The clock has ticked once.
    ticked: bool,
    /// The planner's last segment stopped the reach.
    stopped: bool,
    /// The index of the last segment taken.
    segment_index: u32,
    said: Vec<String>,
}

impl<E: Embodiment> DsNode<E> {
    /// At `control_rate_hz` on the node's clock; the master's deadline `input_timeout` (wall).
    pub fn new(embodiment: E, control_rate_hz: f64, input_timeout: Duration) -> Self {
        DsNode {
            embodiment,
            clock: ControlClock::hz(control_rate_hz),
            master: Watchdog::new(E::MASTER, input_timeout),
            first: FirstCommand::new(0, FIRST_COMMAND_PATIENCE),
            ticked: false,
            stopped: false,
            segment_index: 0,
            said: Vec::new(),
        }
    }

    /// The index of the last segment taken.
    pub fn segment_index(&self) -> u32 {
        self.segment_index
    }

    /// Whether the planner has the reach stopped.
    pub fn stopped(&self) -> bool {
        self.stopped
    }

    /// The planner's segment (sent again while nothing changes): a stop is said once.
    pub fn take_segment(&mut self, segment: &Segment) {
        match segment.stop_reason() {
            Some(reason) => {
                if !self.stopped {
                    self.said.push(format!("the planner stopped the reach ({reason}): {}", E::HOLDING));
                }
                self.stopped = true;
            }
            None => {
                self.stopped = false;
                self.embodiment.take_segment(segment);
                self.segment_index = segment.index;
            }
        }
    }

    /// The master's message, heard at `wall_ns`.
    pub fn take_master(&mut self, master: E::Master, wall_ns: i64) {
        self.embodiment.take_master(master);
        if self.master.feed(wall_ns) == Some(WatchdogEvent::Recovered) {
            self.said.push(format!("{} is back", E::MASTER));
        }
    }

    pub fn take_reading(&mut self, reading: E::Reading) {
        self.embodiment.take_reading(reading);
    }

    /// One pass of the loop at `now_ns` on the node's clock (sim time) and `wall_ns` since
    /// the node started: the command when a control cycle is due, the reach not stopped and
    /// the master alive.
    pub fn tick(&mut self, now_ns: i64, wall_ns: i64) -> Tick<E::Command> {
        let mut said = std::mem::take(&mut self.said);
        if let (_, Some(WatchdogEvent::Expired { silent_for })) = self.master.check(wall_ns) {
            said.push(format!("nothing on {} for {:.2} s: {}", E::MASTER, silent_for.as_secs_f64(), E::HOLDING));
        }
        // what the node has heard matters only while it waits (no list is built per pass after)
        if self.first.waiting() {
            let mut needs = vec![Need { what: "/clock", has: self.ticked }];
            needs.extend(self.embodiment.needs());
            if let Some(overdue) = self.first.overdue(wall_ns, &needs) {
                said.push(overdue);
            }
        }
        let Some(dt) = self.clock.tick(now_ns) else { return Tick { said, command: None } };
        self.ticked = true;
        // Without its master the level would drift from the others: hold until it speaks.
        if self.stopped || self.master.must_hold(wall_ns) {
            return Tick { said, command: None };
        }
        let command = self.embodiment.step(dt, &mut said);
        if command.is_some() {
            self.first.commanded();
        }
        Tick { said, command }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::types::SegmentKind;
    use nalgebra::Point3;

    /// Counts its steps; commands the number of steps so far.
    #[derive(Default)]
    struct Counter {
        goal: Option<u32>,
        steps: u32,
    }

    impl Embodiment for Counter {
        type Master = ();
        type Reading = ();
        type Command = u32;
        const MASTER: &'static str = "/master";
        const HOLDING: &'static str = "the counter holds";
        fn take_segment(&mut self, s: &Segment) {
            self.goal = Some(s.index);
        }
        fn take_master(&mut self, _: ()) {}
        fn take_reading(&mut self, _: ()) {}
        fn needs(&self) -> Vec<Need> {
            vec![Need { what: "/planner/segment", has: self.goal.is_some() }]
        }
        fn step(&mut self, _: f64, _: &mut Vec<String>) -> Option<u32> {
            self.goal?;
            self.steps += 1;
            Some(self.steps)
        }
    }

    fn segment(index: u32, kind: SegmentKind) -> Segment {
        Segment {
            index,
            kind,
            visual_target: "target".into(),
            visual_target_position: Point3::origin(),
            palm_goal: Point3::origin(),
            hand_configuration: [0.0; crate::types::HAND_DOF],
            hand_orientation: None,
            reason: if kind == SegmentKind::Stop { "the target is lost".into() } else { String::new() },
        }
    }

    const MS: i64 = 1_000_000;

    fn node() -> DsNode<Counter> {
        DsNode::new(Counter::default(), 100.0, Duration::from_millis(500))
    }

    #[test]
    fn steps_every_period_once_the_master_speaks_and_holds_when_it_falls_silent() {
        let mut n = node();
        n.take_segment(&segment(1, SegmentKind::Grasp));
        assert!(n.tick(0, 0).command.is_none(), "the clock's first reading starts the count");
        assert!(n.tick(10 * MS, 1).command.is_none(), "the master never spoke");
        n.take_master((), 2);
        assert_eq!(n.tick(20 * MS, 3).command, Some(1));
        assert!(n.tick(25 * MS, 4).command.is_none(), "not due yet");
        let silent = n.tick(30 * MS, 600 * MS);
        assert!(silent.command.is_none(), "the master's deadline passed");
        assert!(silent.said.iter().any(|s| s.contains("nothing on /master") && s.contains("holds")), "{silent:?}");
        assert!(n.tick(40 * MS, 700 * MS).said.is_empty(), "said once");
        n.take_master((), 701 * MS);
        let back = n.tick(50 * MS, 702 * MS);
        assert_eq!(back.command, Some(2));
        assert_eq!(back.said, ["/master is back"]);
    }

    #[test]
    fn a_stop_segment_holds_the_node_says_why_once_and_keeps_its_goals_for_the_next() {
        let mut n = node();
        n.take_segment(&segment(1, SegmentKind::Via));
        n.take_master((), 0);
        n.tick(0, 0);
        assert!(n.tick(10 * MS, 1).command.is_some());
        n.take_segment(&segment(2, SegmentKind::Stop));
        n.take_segment(&segment(2, SegmentKind::Stop));
        let held = n.tick(20 * MS, 2);
        assert!(held.command.is_none() && n.stopped());
        assert_eq!(held.said, ["the planner stopped the reach (the target is lost): the counter holds"]);
        assert_eq!((n.segment_index(), n.embodiment.goal), (1, Some(1)), "the goals before the stop kept");
        n.take_segment(&segment(3, SegmentKind::Grasp));
        assert!(n.tick(30 * MS, 3).command.is_some() && !n.stopped());
        assert_eq!(n.segment_index(), 3);
    }

    #[test]
    fn a_node_that_never_commands_names_what_it_waits_for_once() {
        let mut n = node();
        n.tick(0, 0);
        n.tick(10 * MS, 1);
        let late = n.tick(20 * MS, FIRST_COMMAND_PATIENCE.as_nanos() as i64);
        let said = late.said.join("\n");
        assert!(said.contains("nothing heard yet on /planner/segment") && !said.contains("/clock"), "{said}");
        assert!(n.tick(30 * MS, FIRST_COMMAND_PATIENCE.as_nanos() as i64 + 1).said.is_empty());
    }
}

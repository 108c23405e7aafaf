//! Running a loaded program as the controller would: immediate commands,
//! then the stored program from its first line, every commanded pose
//! through the robot model's inverse kinematics (an unreachable one stops
//! the run, as the controller's position error does), the tool reference
//! handed to a [`Workcell`] that says which contact inputs are on.

use super::command::{Command, Hand, Pose};
use super::emulator::Loaded;
use super::reach::Arm;
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// What the program acts on: the robot's tool reference (base frame, mm)
/// in a world that may push back through the passive wrist.
pub trait Workcell {
    /// Moves the tool reference in a straight line to `reference_mm`.
    fn move_reference(&mut self, reference_mm: Vector3<f64>);
    /// Whether input bit `bit` is on now.
    fn input(&self, bit: u8) -> bool;
    fn grip(&mut self, closed: bool);
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The program line of the `ED` that ended the run, if one did.
    pub ended_at: Option<u32>,
    /// File line and reason of a controller error that stopped the run.
    pub error: Option<(usize, String)>,
    /// Program lines executed.
    pub executed: usize,
}

/// Runs `loaded`, starting with the tool at `start`. `max_lines` bounds
/// the run (a program that loops forever is an error here).
pub fn execute(
    loaded: &Loaded,
    arm: &Arm,
    start: Pose,
    cell: &mut dyn Workcell,
    max_lines: usize,
) -> Outcome {
    let mut positions: BTreeMap<u32, Pose> = BTreeMap::new();
    let pose = start;
    let mut joints = match arm.joints_for(&pose, None) {
        Ok(q) => q,
        Err(e) => {
            return Outcome {
                ended_at: None,
                error: Some((0, format!("the start pose is unreachable: {e}"))),
                executed: 0,
            }
        }
    };
    let mut outcome = Outcome {
        ended_at: None,
        error: None,
        executed: 0,
    };
    let mut arm_state = ArmState {
        arm,
        pose,
        joints: &mut joints,
    };
    for (_, c) in &loaded.immediate {
        if let Command::PositionDefine(n, p) = c {
            positions.insert(*n, *p);
        }
    }
    let mut flow = Flow::default();
    let mut next = loaded.program.keys().next().copied();
    while let Some(n) = next {
        let Some((line, c)) = loaded.program.get(&n) else {
            break;
        };
        if outcome.executed >= max_lines {
            outcome.error = Some((*line, format!("still running after {max_lines} lines")));
            break;
        }
        outcome.executed += 1;
        next = loaded.program.range(n + 1..).next().map(|(k, _)| *k);
        match c {
            Command::PositionDefine(k, p) => {
                positions.insert(*k, *p);
            }
            Command::Move(k, h) | Command::MoveStraight(k, _, h) => {
                let Some(p) = positions.get(k).copied() else {
                    outcome.error = Some((*line, format!("position {k} is not defined")));
                    break;
                };
                cell.grip(*h == Hand::Closed);
                if !arm_state.go(p, *line, cell, &mut outcome) {
                    break;
                }
            }
            Command::MovePose(p) if !arm_state.go(*p, *line, cell, &mut outcome) => break,
            Command::Draw(d) => {
                let p = arm_state.pose;
                let t = [p[0] + d[0], p[1] + d[1], p[2] + d[2], p[3], p[4]];
                if !arm_state.go(t, *line, cell, &mut outcome) {
                    break;
                }
            }
            Command::Here(k) => {
                positions.insert(*k, arm_state.pose);
            }
            Command::GripOpen => cell.grip(false),
            Command::GripClose => cell.grip(true),
            Command::TestBit { on, bit, line: to } if cell.input(*bit) == *on => {
                next = flow.jump(*to)
            }
            Command::Goto(to) => next = flow.jump(*to),
            Command::Repeat(count) => flow.repeat(loaded, n, *count),
            Command::Next => {
                if let Some(body) = flow.next() {
                    next = Some(body);
                }
            }
            Command::SetCounter(c, v) => {
                flow.counters.insert(*c, *v);
            }
            Command::DecrementCounter(c) => *flow.counters.entry(*c).or_default() -= 1,
            Command::CompareCounter(c) => {
                flow.register = flow.counters.get(c).copied().unwrap_or(0)
            }
            Command::JumpNotEqual(v, to) if flow.register != *v => next = flow.jump(*to),
            Command::End => {
                outcome.ended_at = Some(n);
                break;
            }
            // Speed, tool length, grip force, timers: no effect on where the
            // quasi-static world ends up.
            _ => {}
        }
    }
    outcome
}

/// Program control state: open `RC` loops (first body line, its `NX`
/// line, passes left), counters and the internal register.
#[derive(Default)]
struct Flow {
    loops: Vec<(u32, u32, u32)>,
    counters: BTreeMap<u8, i32>,
    register: i32,
}

impl Flow {
    /// Opens the loop of the `RC count` on line `at`.
    fn repeat(&mut self, loaded: &Loaded, at: u32, count: u32) {
        let mut depth = 0usize;
        let close = loaded.program.range(at + 1..).find_map(|(n, (_, c))| {
            match c {
                Command::Repeat(_) => depth += 1,
                Command::Next if depth == 0 => return Some(*n),
                Command::Next => depth -= 1,
                _ => {}
            }
            None
        });
        // The loader refuses an RC without its NX.
        if let Some(close) = close {
            self.loops.push((at + 1, close, count));
        }
    }

    /// At an `NX`: the body's first line while passes are left.
    fn next(&mut self) -> Option<u32> {
        let (body, _, left) = self.loops.last_mut()?;
        *left -= 1;
        if *left > 0 {
            Some(*body)
        } else {
            self.loops.pop();
            None
        }
    }

    /// A jump to `to`: it leaves the loops whose body does not hold it
    /// (U: the manual's rule for jumping out of an RC loop is not known).
    fn jump(&mut self, to: u32) -> Option<u32> {
        while self
            .loops
            .last()
            .is_some_and(|(body, close, _)| !(*body..=*close).contains(&to))
        {
            self.loops.pop();
        }
        Some(to)
    }
}

struct ArmState<'a> {
    arm: &'a Arm,
    pose: Pose,
    joints: &'a mut Vec<f64>,
}

impl ArmState<'_> {
    /// Moves to `target`, checking reach; false on a position error.
    fn go(
        &mut self,
        target: Pose,
        line: usize,
        cell: &mut dyn Workcell,
        outcome: &mut Outcome,
    ) -> bool {
        match self.arm.joints_for(&target, Some(self.joints)) {
            Ok(q) => {
                *self.joints = q;
                self.pose = target;
                cell.move_reference(Vector3::new(target[0], target[1], target[2]));
                true
            }
            Err(e) => {
                outcome.error = Some((
                    line,
                    format!(
                        "position error: [{:.1}, {:.1}, {:.1}] unreachable: {e}",
                        target[0], target[1], target[2]
                    ),
                ));
                false
            }
        }
    }
}

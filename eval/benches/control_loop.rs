//! Cost of one control cycle: the executor's `receive` + `cycle` on the
//! corner task's first subtask, and one step of the simulated robot. The
//! 1 kHz real-time figures come from tests/control_loop_netns.rs (ignored
//! by default: it runs 60 s).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use phd_eval::sim_robot::{SimRobot, SimRobotConfig};
use phd_runtime::executor::{Executor, ExecutorConfig};
use phd_runtime::messages::{channels, Message, Pose, RobotState};
use phd_runtime::robot::Robot;

const CORNER: &str = include_str!("../../examples/tasks/corner.phd");

fn control_loop(c: &mut Criterion) {
    let parsed = phd_compiler::parse(CORNER);
    let Ok(plan) = phd_compiler::plan::lower(&parsed.file, CORNER) else {
        panic!("examples/tasks/corner.phd does not lower");
    };
    let mut executor = Executor::new(plan, ExecutorConfig::default());
    let mut sequence = 0;
    c.bench_function("executor receive + cycle (corner, approach)", |b| {
        b.iter(|| {
            sequence += 1;
            let state = RobotState {
                sequence,
                time_us: sequence * 1000,
                pose: Pose::at([250.0, -60.0, 200.0]),
                ..RobotState::default()
            };
            executor.receive(channels::ROBOT_STATE, &state.encode());
            black_box(executor.cycle(sequence * 1000))
        })
    });
    let Ok(world) = phd_sim::worlds::builtin("corner") else {
        panic!("no built-in corner world");
    };
    let mut robot = SimRobot::new(&world, SimRobotConfig::default());
    let mut t = 0;
    c.bench_function("sim robot step (corner, free space)", |b| {
        b.iter(|| {
            t += 1000;
            black_box(robot.step(t, 0.001))
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_secs(1));
    targets = control_loop
}
criterion_main!(benches);

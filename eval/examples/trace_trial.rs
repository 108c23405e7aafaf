//! One trial of a script, traced: where each subtask ended, on which
//! predicate, with the force then, and the force every 0.1 s. For finding
//! why a set's trials fail (`phd eval --keep` keeps the script).
//!
//!     cargo run -p phd-eval --release --example trace_trial -- WORLD SCRIPT TX TY TZ RX RY RZ

use nalgebra::Vector3;
use phd_demo::Misalignment;
use phd_eval::sim_robot::{SimRobot, SimRobotConfig};
use phd_runtime::executor::{Executor, ExecutorConfig};
use phd_runtime::messages::{channels, Message};
use phd_runtime::robot::Robot;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let world = phd_sim::worlds::builtin(&args[1]).expect("world");
    let src = std::fs::read_to_string(&args[2]).expect("script");
    let v: Vec<f64> = args[3..9]
        .iter()
        .map(|a| a.parse().expect("number"))
        .collect();
    let misalignment = Misalignment {
        translation_mm: [v[0], v[1], v[2]],
        rotation_deg: [v[3], v[4], v[5]],
    };
    let parsed = phd_compiler::parse(&src);
    let plan = phd_compiler::plan::lower(&parsed.file, &src).expect("lowers");
    let mut robot = SimRobot::new(
        &world,
        SimRobotConfig {
            placement: world.spec.placement,
            misalignment: Some(misalignment),
            ..SimRobotConfig::default()
        },
    );
    let config = ExecutorConfig::default();
    let dt_s = 1.0 / config.rate_hz;
    let mut executor = Executor::new(plan, config);
    let mut seen = 0;
    for cycle in 1..200_000u64 {
        let time_us = (cycle as f64 * dt_s * 1e6).round() as i64;
        let state = robot.step(time_us, dt_s);
        if cycle % 100 == 0 {
            let p = robot.to_world(robot.position_mm());
            let f = Vector3::from(state.wrench.force_n);
            println!(
                "t {:6.2} world [{:7.1} {:7.1} {:7.1}] f [{:6.2} {:6.2} {:6.2}]",
                cycle as f64 * dt_s,
                p.x,
                p.y,
                p.z,
                f.x,
                f.y,
                f.z
            );
        }
        executor.receive(channels::ROBOT_STATE, &state.encode());
        let out = executor.cycle(time_us);
        if let Some(command) = &out.command {
            robot.receive(channels::COMPLIANCE_COMMAND, &command.encode());
        }
        for e in &executor.ended[seen..] {
            println!(
                "ENDED {} predicate {:?} at cycle {} base {:?} force {:?}",
                e.name,
                e.predicate,
                e.cycle,
                e.position_mm.as_slice(),
                e.force_n.as_slice()
            );
        }
        seen = executor.ended.len();
        if let Some(o) = out.outcome {
            println!("OUTCOME {o}");
            break;
        }
    }
}

//! Cost of the per-cycle message work: encoding a command, decoding a state,
//! and one publish → receive over the in-process `memq://` bus.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use phd_runtime::bus::Bus;
use phd_runtime::messages::{
    channels, ComplianceCommand, ComplianceFrame, Message, Pose, RobotState,
};

fn command() -> ComplianceCommand {
    ComplianceCommand {
        sequence: 1,
        reference: Pose::at([205.0, 61.0, 160.0]),
        frame: ComplianceFrame::Contact,
        stiffness_n_per_mm: [0.8, 1.2, 0.8],
        nominal_force_n: [0.0, 0.0, 6.0],
        ..ComplianceCommand::default()
    }
}

fn codec(c: &mut Criterion) {
    let command = command();
    c.bench_function("encode compliance_command_t", |b| {
        b.iter(|| black_box(&command).encode())
    });
    let state = RobotState {
        sequence: 7,
        pose: Pose::at([1.0, 2.0, 3.0]),
        ..RobotState::default()
    }
    .encode();
    c.bench_function("decode robot_state_t", |b| {
        b.iter(|| RobotState::decode(black_box(&state)))
    });
}

fn memq(c: &mut Criterion) {
    let Ok(mut bus) = Bus::new("memq://") else {
        panic!("memq:// bus");
    };
    let Ok(_sub) = bus.subscribe(channels::COMPLIANCE_COMMAND) else {
        panic!("subscribe");
    };
    let command = command();
    c.bench_function("memq publish + receive compliance_command_t", |b| {
        b.iter(|| {
            let sent = bus.publish(channels::COMPLIANCE_COMMAND, &command);
            let got = bus.recv_timeout(Duration::from_millis(100));
            assert!(sent.is_ok() && matches!(got, Ok(Some(_))));
        })
    });
}

criterion_group!(benches, codec, memq);
criterion_main!(benches);

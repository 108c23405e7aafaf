//! Building the lid-on-box command file, and one emulated run of it
//! against the phd-sim world (the unit of the 1,000-seed success rate).

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use phd_demo::Misalignment;

fn build(c: &mut Criterion) {
    c.bench_function("movemaster_build_lid_on_box", |b| {
        b.iter(|| common::build_example("lid_on_box").expect("builds"))
    });
}

fn emulate(c: &mut Criterion) {
    let file = common::build_example("lid_on_box").expect("builds");
    let world = common::sim_cell::lid_on_box_world();
    let profile = common::profile();
    let m = Misalignment {
        translation_mm: [3.0, -2.0, 1.0],
        rotation_deg: [0.5, -0.5, 1.0],
    };
    c.bench_function("movemaster_emulate_lid_on_box", |b| {
        b.iter(|| {
            common::sim_cell::run(&file, &world, &m, &profile, 110.0)
                .trace
                .len()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = build, emulate
}
criterion_main!(benches);

//! Parse, check (robot-free, evidence, RV-M1 model) and lower a generated
//! script of 1,000 subtasks (goal: < 50 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use phd_compiler::check::robot::{check_robot, load_chain};
use std::fmt::Write;

fn script(n: usize) -> String {
    let mut s = String::from("task generated {\n  robot rv_m1\n  tool gripper at [0, 0, 50] mm\n");
    for i in 0..n {
        // Short moves inside the RV-M1's workspace, in front of the base.
        let y = (i % 40) as f64 * 5.0 - 100.0;
        let _ = write!(
            s,
            "\n  guarded s{i} {{\n    comply in surface(normal [0, 0, -1]) {{\n      stiffness x >= 0.9 N/mm, y <= 1.2 N/mm, z >= 0.9 N/mm\n      \
             force 6 N along normal\n    }}\n    path [[300, {y}, 250], [310, {y}, 240]] mm buffer 10 mm\n    speed 20 mm/s\n    \
             until force along [1, 0, 0] > 3.1 N\n    evidence {{ misalignment 1.5 deg, buffer 10 mm, d 189 mm, f_max 12 N, mu 0.66 }}\n  }}\n"
        );
    }
    s.push_str("}\n");
    s
}

fn bench(c: &mut Criterion) {
    let text = script(1000);
    let urdf = include_str!("../../targets/robots/rv_m1.urdf");
    let mut group = c.benchmark_group("1k subtasks");
    group.sample_size(10);
    group.bench_function("parse+check+lower", |b| {
        b.iter(|| {
            let parsed = phd_compiler::parse(&text);
            let mut d = phd_compiler::check::check(&parsed.file);
            let plan = phd_compiler::plan::lower(&parsed.file, &text).expect("clean");
            d.extend(phd_compiler::check::evidence::check(&parsed.file, &plan));
            assert!(d.is_empty(), "{d:?}");
            plan
        })
    });
    group.bench_function("parse+check+lower+robot", |b| {
        b.iter(|| {
            let parsed = phd_compiler::parse(&text);
            let plan = phd_compiler::plan::lower(&parsed.file, &text).expect("clean");
            let (chain, name) =
                load_chain(urdf, "rv_m1.urdf", None, None, &parsed.file).expect("chain");
            let d = check_robot(&parsed.file, &plan, &chain, &name);
            assert!(
                d.iter()
                    .all(|d| d.severity != phd_compiler::diagnostics::Severity::Error),
                "{:?}",
                d.first()
            );
            plan
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

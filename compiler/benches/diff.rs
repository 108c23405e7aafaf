//! The semantic diff of two scripts of 1,000 subtasks: one speed edit, and
//! every subtask renamed (the pairing's worst case: every pair of unmatched
//! subtasks is compared). `cargo bench -p phd-compiler --bench diff`.

use criterion::{criterion_group, criterion_main, Criterion};
use phd_compiler::diff::diff;

/// A script of 1,000 subtasks named `{prefix}{i}`; subtask 500 at `speed`.
fn script(prefix: &str, speed: u32) -> String {
    let mut s = String::from("task t {\n");
    for i in 0..1000 {
        let v = if i == 500 { speed } else { 20 };
        s.push_str(&format!(
            "  guarded {prefix}{i} {{\n    path [[{i}, 0, 300], [182.5, 40, 214]] mm buffer 2.5 mm\n    \
             speed {v} mm/s\n    until force along [1, 0, 0] > 3.1 N or distance >= 41 mm\n    \
             evidence {{ demos 10, f_max 12 N, mu 0.66 }}\n  }}\n\n"
        ));
    }
    s + "}\n"
}

fn bench(c: &mut Criterion) {
    let a = script("s", 20);
    let mut group = c.benchmark_group("diff of 1k subtasks");
    group.sample_size(10);
    for (what, b) in [
        ("one speed edit", script("s", 30)),
        ("all renamed", script("r", 20)),
    ] {
        group.bench_function(what, |bench| {
            bench.iter(|| diff(&a, &b).map(|d| d.subtasks.len()))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

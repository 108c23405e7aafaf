//! Parse and print a generated script of 1,000 and 10,000 subtasks (goal:
//! parse + print of 10,000 under 100 ms, linear in subtasks).

use criterion::{criterion_group, BenchmarkId, Criterion};
use std::fmt::Write;

/// A script of `n` subtasks in the shape `phd analyze` writes.
pub fn script(n: usize) -> String {
    let mut s =
        String::from("task generated {\n  robot rv_m1\n  tool gripper at [0, 0, 105] mm\n\n");
    s.push_str("  supervise {\n    force < 16 N\n    speed < 150 mm/s\n  }\n");
    for i in 0..n {
        let x = i as f64 * 0.5;
        let _ = write!(
            s,
            "\n  guarded s{i} {{ // contact state {i}\n    comply in surface(normal [0.01, -0.03, -1]) {{\n      \
             stiffness x >= 0.8 N/mm, y <= 1.2 N/mm, z >= 0.8 N/mm\n      force 6 N along normal\n    }}\n    \
             path [[{x}, 0, 300], [182.5, 40, 214], [205, 61.25, 160]] mm buffer 2.5 mm\n    speed 20 mm/s\n    \
             until force along [1, 0, 0] > 3.1 N or distance >= 41 mm\n    \
             evidence {{ demos 10, misalignment 1.5 deg, f_max 12 N, mu 0.66 }}\n  }}\n"
        );
    }
    s.push_str("}\n");
    s
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("subtasks");
    group.sample_size(10);
    for n in [1_000usize, 10_000] {
        let text = script(n);
        let parsed = phd_compiler::parse(&text);
        assert!(parsed.diagnostics.is_empty());
        group.bench_with_input(BenchmarkId::new("parse", n), &text, |b, t| {
            b.iter(|| phd_compiler::parse(t))
        });
        group.bench_with_input(BenchmarkId::new("print", n), &parsed.file, |b, f| {
            b.iter(|| phd_compiler::printer::print(f))
        });
        group.bench_with_input(BenchmarkId::new("parse+print", n), &text, |b, t| {
            b.iter(|| phd_compiler::printer::print(&phd_compiler::parse(t).file))
        });
    }
    group.bench_function("parse+check+print/10000", |b| {
        let text = script(10_000);
        b.iter(|| {
            let p = phd_compiler::parse(&text);
            let d = phd_compiler::check::check(&p.file);
            (phd_compiler::printer::print(&p.file), d.len())
        })
    });
    group.finish();
}

/// This thread's CPU time, s (the machine may be shared: wall time would
/// count the other processes' share).
fn cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

/// Parse + print per CPU time, best of 10, after criterion's figures.
fn cpu_figures() {
    for n in [1_000usize, 10_000] {
        let text = script(n);
        let best = (0..10)
            .map(|_| {
                let start = cpu_s();
                std::hint::black_box(phd_compiler::printer::print(
                    &phd_compiler::parse(&text).file,
                ));
                cpu_s() - start
            })
            .fold(f64::INFINITY, f64::min);
        println!(
            "parse+print {n} subtasks: {:.1} ms CPU (best of 10)",
            best * 1e3
        );
    }
}

criterion_group!(benches, bench);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    cpu_figures();
}

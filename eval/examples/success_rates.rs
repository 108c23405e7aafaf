//! The success rate of every hand-written example task over N seeded
//! misaligned workpieces of its world (default 100), with the first
//! failures of each. A report, not a test.
//!
//!     cargo run -p phd-eval --release --example success_rates [-- N]

#[path = "../tests/sim_support/mod.rs"]
mod support;

use support::runs::{success, FINAL_SUBTASK};

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(100);
    for (task, _) in FINAL_SUBTASK {
        let failures: Vec<String> = (0..seeds)
            .filter_map(|seed| success(task, None, seed).err())
            .collect();
        println!("{task}: {}/{seeds} succeed", seeds - failures.len() as u64);
        for f in failures.iter().take(3) {
            println!("  {f}");
        }
    }
}

//! The contact example tasks at all 64 corners of their worlds'
//! misalignment range (CI runs a balanced 16 of them, eval/tests/
//! executor_sim.rs). Exits non-zero if any corner fails.
//!
//!     cargo run -p phd-eval --release --example range_corners

#[path = "../tests/sim_support/mod.rs"]
mod support;

use support::runs::{range_corner, success};

fn main() -> std::process::ExitCode {
    let mut failed = 0;
    for task in ["corner", "lid_on_box"] {
        let failures: Vec<String> = (0..64)
            .filter_map(|i| success(task, Some(range_corner(task, i)), 0).err())
            .collect();
        println!("{task}: {}/64 corners succeed", 64 - failures.len());
        for f in &failures {
            println!("  {f}");
        }
        failed += failures.len();
    }
    if failed > 0 {
        std::process::ExitCode::from(1)
    } else {
        std::process::ExitCode::SUCCESS
    }
}

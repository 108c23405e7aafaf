//! Report: per contact state of the corner task, how many of SEEDS sets
//! (default 30, from FIRST_SEED, default 3001) end by a learned condition
//! (type 1), with each set's thresholds.
//! `[SEEDS=30 FIRST_SEED=3001] cargo run --release -p phd-analysis --example termination_sweep`

#[allow(dead_code, unused_imports)]
#[path = "../tests/termination_corner.rs"]
mod termination_corner;

fn main() {
    termination_corner::sweep_per_state_detectability();
}

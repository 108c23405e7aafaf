//! Report: the spatial free-motion analysis on 30 fresh obstacles3d sets
//! (seeds 100–129) at a buffer of BUFFER_MM (default 2): the figures of
//! every set and which ones the method refuses.
//! `cargo run --release -p phd-analysis --example free_space_sweep [-- 1.5]`

#[allow(dead_code, unused_imports)]
#[path = "../tests/free_space_sim_3d.rs"]
mod free_space_sim_3d;

fn main() {
    let buffer_mm = match std::env::args().nth(1).map(|a| a.parse::<f64>()) {
        None => 2.0,
        Some(Ok(b)) if b > 0.0 => b,
        Some(_) => {
            eprintln!("usage: free_space_sweep [BUFFER_MM > 0]");
            std::process::exit(2);
        }
    };
    free_space_sim_3d::sweep(buffer_mm);
}

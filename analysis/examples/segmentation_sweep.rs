//! Report: segmentation of the corner and lid_on_box worlds over seeds
//! 3001–3050 (or `PHD_SWEEP_SEEDS=first-last`): per boundary, the mean and
//! largest error against the labels and the checked physical change.
//! `cargo run --release -p phd-analysis --example segmentation_sweep`

#[allow(dead_code, unused_imports)]
#[path = "../tests/segmentation_sim.rs"]
mod segmentation_sim;

fn main() {
    segmentation_sim::sweep_boundary_errors();
}

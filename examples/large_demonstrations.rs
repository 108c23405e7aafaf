//! Writes a large demonstration set for measuring `phd analyze`:
//! `large_demonstrations SRC OUT ROWS` resamples every demonstration of
//! the folder SRC (examples/demos/corner, say) to ROWS rows over the same
//! duration (phd::fuzz::csv::resampled: the same motion and noise, at
//! ROWS / duration Hz) and writes them with their metadata and the world
//! to OUT. Then, for instance,
//! `/usr/bin/time -v target/release/phd analyze OUT -o task.phd`.

use phd_demo::{read_csv, write_csv};
use std::path::PathBuf;

fn main() {
    let mut args = std::env::args().skip(1);
    let src = PathBuf::from(args.next().expect("SRC"));
    let out = PathBuf::from(args.next().expect("OUT"));
    let rows: f64 = args.next().and_then(|a| a.parse().ok()).expect("ROWS");
    std::fs::create_dir_all(&out).expect("OUT");
    std::fs::copy(src.join("world.toml"), out.join("world.toml")).expect("world.toml");
    for path in phd::fuzz::files_in(&src, "csv").expect("SRC") {
        let name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        let text = std::fs::read_to_string(&path).expect("csv");
        let file = read_csv(&text, &name).expect("a demonstration");
        let s = &file.demonstration.samples;
        let duration_s = s[s.len() - 1].t_s - s[0].t_s;
        let rate_hz = (rows - 1.0) / duration_s;
        let fast = phd::fuzz::csv::resampled(&file.demonstration, rate_hz);
        let meta: Vec<(&str, String)> = file
            .metadata
            .entries
            .iter()
            .map(|(k, v)| match k.as_str() {
                "sample_rate_hz" => (k.as_str(), rate_hz.to_string()),
                _ => (k.as_str(), v.clone()),
            })
            .collect();
        std::fs::write(out.join(&name), write_csv(&fast, &meta)).expect("write");
        println!("{name}: {} rows at {rate_hz:.0} Hz", fast.samples.len());
    }
}

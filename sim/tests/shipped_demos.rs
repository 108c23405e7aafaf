//! The demonstration sets shipped in examples/demos/ read back with the
//! demonstration reader, agree with their sidecars, and have the shape the
//! analysis expects (thesis §2.3, App. III, §3.6).

use std::path::Path;

fn check(dir: &str, count: usize, rate_hz: f64, states: usize) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/demos")
        .join(dir);
    for i in 0..count {
        let csv = dir.join(format!("demo_{i:02}.csv"));
        let text = std::fs::read_to_string(&csv).expect("shipped csv");
        let file = phd_demo::read_csv(&text, &csv.display().to_string()).expect("parses");
        let json =
            std::fs::read_to_string(dir.join(format!("demo_{i:02}.truth.json"))).expect("sidecar");
        let truth = phd_demo::GroundTruth::from_json(&json, "sidecar").expect("sidecar parses");
        let n = file.demonstration.samples.len();
        assert_eq!(truth.labels.len(), n);
        assert_eq!(truth.true_position_mm.len(), n);
        assert_eq!(truth.sample_rate_hz, rate_hz);
        assert_eq!(file.metadata.tool_mass_kg, Some(truth.tool_mass_kg));
        assert_eq!(file.metadata.gravity_m_per_s2, Some(truth.gravity_m_per_s2));
        let distinct: std::collections::BTreeSet<u8> = truth.labels.iter().copied().collect();
        assert_eq!(distinct.len(), states, "{}", csv.display());
        let dt = file.demonstration.samples[1].t_s - file.demonstration.samples[0].t_s;
        assert!((dt - 1.0 / rate_hz).abs() < 1e-12);
    }
    assert!(!dir.join(format!("demo_{count:02}.csv")).exists());
}

#[test]
fn shipped_sets_are_readable_and_consistent() {
    check("obstacles2d", 10, 20.0, 1);
    check("obstacles3d", 15, 20.0, 1);
    check("corner", 10, 37.0, 6);
}

//! Writing a demonstration and reading it back gives the same bits.

use phd_demo::{read_csv, write_csv, Demonstration, Sample};

fn awkward(k: usize) -> f64 {
    // Values whose decimal forms are long or extreme: thirds, tenths,
    // subnormals, huge and tiny magnitudes, negative zero.
    let table = [
        0.1,
        1.0 / 3.0,
        -2.0 / 7.0,
        1e-300,
        5e-324,
        1.7976931348623157e308,
        -0.0,
        123456.78901234567,
        std::f64::consts::PI,
        -9.81 * 0.3,
    ];
    table[k % table.len()] * if k % 3 == 0 { 1.0 } else { -1.0 }
}

#[test]
fn write_then_read_is_bit_exact() {
    let samples: Vec<Sample> = (0..200)
        .map(|i| Sample {
            t_s: i as f64 / 37.0,
            position_mm: [awkward(i), awkward(i + 1), awkward(i + 2)],
            force_n: [awkward(i + 3), awkward(i + 4), awkward(i + 5)],
            grip_closed: i % 7 != 0,
        })
        .collect();
    let demo = Demonstration {
        name: "demo_07".into(),
        samples,
    };
    let text = write_csv(
        &demo,
        &[("world", "corner".into()), ("tool_mass_kg", "0.3".into())],
    );
    let back = read_csv(&text, "out/demo_07.csv").expect("own output parses");
    assert_eq!(back.demonstration.name, "demo_07");
    assert_eq!(back.metadata.get("world"), Some("corner"));
    assert_eq!(back.metadata.world.as_deref(), Some("corner"));
    assert_eq!(back.metadata.tool_mass_kg, Some(0.3));
    assert_eq!(back.demonstration.samples.len(), demo.samples.len());
    for (a, b) in demo.samples.iter().zip(&back.demonstration.samples) {
        assert_eq!(a.t_s.to_bits(), b.t_s.to_bits());
        for k in 0..3 {
            assert_eq!(a.position_mm[k].to_bits(), b.position_mm[k].to_bits());
            assert_eq!(a.force_n[k].to_bits(), b.force_n[k].to_bits());
        }
        assert_eq!(a.grip_closed, b.grip_closed);
    }
}

#[test]
fn columns_in_any_order_and_extra_columns() {
    let text = "grip,fz,fy,fx,z,y,x,t,roll\n1,6,5,4,3,2,1,0.5,9\n";
    let d = read_csv(text, "a.csv").expect("valid");
    let s = d.demonstration.samples[0];
    assert_eq!(s.t_s, 0.5);
    assert_eq!(s.position_mm, [1.0, 2.0, 3.0]);
    assert_eq!(s.force_n, [4.0, 5.0, 6.0]);
    assert!(s.grip_closed);
}

#[test]
fn ground_truth_round_trips() {
    let gt = phd_demo::GroundTruth {
        world: "corner".into(),
        seed: 7,
        index: 2,
        sample_rate_hz: 37.0,
        tool_mass_kg: 0.3,
        gravity_m_per_s2: [0.0, 0.0, -9.81],
        sphere_radius_mm: 12.5,
        misalignment: phd_demo::Misalignment {
            translation_mm: [1.5, -20.25, 3.0],
            rotation_deg: [0.5, -1.0 / 3.0, 6.0],
        },
        contact_states: vec!["free".into(), "ramp".into()],
        labels: vec![0, 0, 1],
        contact_count: vec![0, 0, 1],
        true_position_mm: (0..300)
            .map(|i| {
                [
                    awkward(i),
                    awkward(i + 1) * 1e-3,
                    (i as f64).sqrt() * 17.123456789,
                ]
            })
            .collect(),
    };
    let back = phd_demo::GroundTruth::from_json(&gt.to_json(), "t.json").expect("parses");
    assert_eq!(back, gt);
    for (a, b) in gt.true_position_mm.iter().zip(&back.true_position_mm) {
        for k in 0..3 {
            assert_eq!(a[k].to_bits(), b[k].to_bits(), "{} vs {}", a[k], b[k]);
        }
    }
    let err = phd_demo::GroundTruth::from_json("{\"world\": 3}", "t.json").expect_err("bad");
    assert_eq!(err.file, "t.json");
}

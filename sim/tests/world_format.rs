//! The world format: every example world on disk parses (and is the one
//! embedded in the binary), and bad worlds are rejected with a message that
//! names the file and the problem.

use phd_sim::{worlds, World};
use std::path::Path;

#[test]
fn example_worlds_on_disk_parse_and_match_the_embedded_ones() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/worlds");
    for (name, embedded) in worlds::BUILTIN {
        let path = dir.join(format!("{name}.toml"));
        let text = std::fs::read_to_string(&path).expect("example world on disk");
        assert_eq!(text, embedded, "{name}: embedded copy differs");
        let w = World::from_toml_str(&text, &path.display().to_string()).expect("parses");
        assert_eq!(w.spec.name, name);
    }
    let names: Vec<&str> = worlds::BUILTIN.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        names,
        [
            "obstacles2d",
            "obstacles2d_varied",
            "obstacles3d",
            "corner",
            "lid_on_box"
        ]
    );
}

fn corner_with(from: &str, to: &str) -> String {
    let text = worlds::builtin_text("corner").expect("corner").to_string();
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

#[test]
fn bad_worlds_are_rejected_with_file_and_reason() {
    let cases = [
        (corner_with("friction = 0.45", "friction = \"high\""), "friction"),
        (corner_with("sample_rate_hz = 37.0", "sample_rate_hz = 0.0"), "sample_rate_hz"),
        (corner_with("until_group = \"floor\"", "until_group = \"flor\""), "no piece has group `flor`"),
        (corner_with("shape = \"prism\"", "shape = \"sphere\""), "shape"),
        (corner_with("label = 5", "label = 9"), "label 9"),
        (
            corner_with(
                "polygon = [[-150.0, 10.0], [40.0, 10.0], [-15.0, 50.0], [-80.0, 65.0], [-150.0, 20.0]]",
                "polygon = [[-150.0, 10.0], [40.0, 10.0], [-100.0, 20.0], [-80.0, 65.0], [-150.0, 20.0]]",
            ),
            "not convex",
        ),
        (corner_with("until = \"distance\"", "until = \"whenever\""), "unknown variant `whenever`"),
        (corner_with("[noise]", "[noise]\nbogus = 1"), "bogus"),
    ];
    for (text, expected) in cases {
        let err = World::from_toml_str(&text, "bad/corner.toml")
            .expect_err(expected)
            .to_string();
        assert!(err.starts_with("bad/corner.toml:"), "{err}");
        assert!(err.contains(expected), "expected `{expected}` in: {err}");
    }
    // The line and column point at the value (counted here by hand).
    let text = corner_with("friction = 0.45", "friction = \"high\"");
    let line = 1 + text[..text.find("friction = \"high\"").expect("edited")]
        .matches('\n')
        .count();
    let err = World::from_toml_str(&text, "bad/corner.toml").expect_err("friction");
    assert!(
        err.to_string()
            .starts_with(&format!("bad/corner.toml:{line}:12: ")),
        "{err}"
    );
    // A check after parsing points at the header of the phase it refuses.
    let text = corner_with("label = 5", "label = 9");
    let at = text.find("label = 9").expect("edited");
    let header = text[..at].rfind("[[task.phase]]").expect("a phase");
    let line = 1 + text[..header].matches('\n').count();
    let err = World::from_toml_str(&text, "bad/corner.toml").expect_err("label");
    assert!(
        err.to_string()
            .starts_with(&format!("bad/corner.toml:{line}:1: task.phase[")),
        "{err}"
    );
    let err = worlds::builtin("nowhere").expect_err("unknown").to_string();
    assert!(err.contains("corner"), "{err}");
}

#[test]
fn misalignment_stays_inside_the_world_ranges() {
    let world = worlds::builtin("corner").expect("world");
    let range = world.spec.workpiece.misalignment;
    let mut largest = [0.0f64; 6];
    for (_, truth) in phd_sim::demonstrate(&world, 1, 9)
        .iter()
        .chain(&phd_sim::demonstrate(&world, 1, 10))
    {
        let m = truth.misalignment;
        for k in 0..3 {
            assert!(m.translation_mm[k].abs() <= range.translation_mm[k]);
            assert!(m.rotation_deg[k].abs() <= range.rotation_deg[k]);
            largest[k] = largest[k].max(m.translation_mm[k].abs());
            largest[k + 3] = largest[k + 3].max(m.rotation_deg[k].abs());
        }
        assert_eq!(truth.sample_rate_hz, 37.0);
        assert_eq!(truth.tool_mass_kg, 0.35);
    }
    assert!(largest.iter().all(|&v| v > 0.0));
}

/// A world lies in each robot's base frame by its `[placements.NAME]`, the
/// world's own `[placement]` for a robot it does not list; a placement that
/// is not finite is refused at its table.
#[test]
fn each_robot_gets_its_placement_and_others_the_worlds() {
    let text = corner_with(
        "[placements.lbr_iiwa]\norigin_mm = [600.0, 0.0, 100.0]\nyaw_deg = 0.0",
        "[placements.lbr_iiwa]\norigin_mm = [550.0, 10.0, -5.0]\nyaw_deg = 180.0",
    );
    let w = World::from_toml_str(&text, "corner.toml").expect("parses");
    let own = w.spec.placement;
    assert_eq!(own.origin_mm, [290.0, -8.0, -3.0]);
    let iiwa = w.spec.placement_for(Some("lbr_iiwa"));
    assert_eq!((iiwa.origin_mm, iiwa.yaw_deg), ([550.0, 10.0, -5.0], 180.0));
    assert_eq!(w.spec.placement_for(Some("ur5")), own);
    assert_eq!(w.spec.placement_for(None), own);
    let bad = corner_with(
        "[placements.panda]\norigin_mm = [600.0, 0.0, 100.0]\nyaw_deg = 0.0",
        "[placements.panda]\nyaw_deg = nan",
    );
    let e = World::from_toml_str(&bad, "corner.toml").expect_err("nan yaw");
    let shown = e.to_string();
    assert!(
        shown.contains("placements.panda") && shown.contains("finite"),
        "{shown}"
    );
    // Its line: the table's header.
    let line = bad
        .lines()
        .position(|l| l == "[placements.panda]")
        .expect("header")
        + 1;
    assert!(shown.contains(&format!(":{line}:")), "{shown}");
}

/// corner and lid_on_box place the 7-axis arms of runtime/peers (their
/// URDFs' robot names) apart from the RV-M1 (reachability with the tool
/// down: tests/robot_placements.rs).
#[test]
fn corner_and_lid_on_box_list_the_peer_arms() {
    for world in ["corner", "lid_on_box"] {
        let w = worlds::builtin(world).expect("world");
        for robot in ["lbr_iiwa", "panda"] {
            assert!(w.spec.placements.contains_key(robot), "{world}: {robot}");
            assert_ne!(w.spec.placement_for(Some(robot)), w.spec.placement);
        }
    }
}

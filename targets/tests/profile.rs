//! The profile loader: the shipped RV-M1 profile says what MOVEMASTER.md
//! found in the real clients, and bad profiles are rejected with their line.

mod common;

use phd_targets::profile::{FlowControl, Parity};
use phd_targets::Profile;

#[test]
fn shipped_profile_has_the_client_serial_settings_and_memory() {
    let p = common::profile();
    // MOVEMASTER.md §1 (H): 9600 baud, 7 data bits, even parity, 2 stop bits.
    assert_eq!(p.serial.baud, 9600);
    assert_eq!(p.serial.data_bits, 7);
    assert_eq!(p.serial.parity, Parity::Even);
    assert_eq!(p.serial.stop_bits, 2);
    assert_eq!(p.serial.flow_control, FlowControl::RtsCts);
    assert_eq!(p.serial.line_end, "\r");
    // §3 (H): 629 positions (SW `MovePath`).
    assert_eq!(p.memory.positions, 629);
    // §2 (H): SP 0 … SP 9.
    assert_eq!(p.speed.levels_mm_s.len(), 10);
    assert_eq!(Profile::rv_m1(), p);
}

#[test]
fn speed_levels_never_exceed_the_requested_speed() {
    let p = common::profile();
    for v in [5.0, 10.0, 15.0, 60.0, 61.0, 1000.0] {
        let level = p.speed_level(v) as usize;
        let mm_s = p.speed.levels_mm_s[level];
        // Never faster than asked, unless even the slowest level is.
        assert!(mm_s <= v || level == 0, "{v} -> level {level} ({mm_s})");
        if level + 1 < p.speed.levels_mm_s.len() {
            assert!(
                p.speed.levels_mm_s[level + 1] > v,
                "{v}: a faster level also fits"
            );
        }
    }
}

#[test]
fn wrist_stiffness_along_a_diagonal_is_the_weighted_sum() {
    let p = common::profile();
    let k = p.wrist.stiffness_n_per_mm;
    let d = nalgebra::Vector3::new(0.6, 0.0, -0.8);
    // dᵀ diag(k) d by hand.
    let expected = 0.36 * k[0] + 0.64 * k[2];
    assert!((p.wrist_stiffness_along(&d) - expected).abs() < 1e-12);
}

fn error_of(text: &str) -> String {
    match Profile::from_toml_str(text, "bad.toml") {
        Ok(_) => panic!("accepted a bad profile"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_profiles_are_rejected_with_file_and_line() {
    let good = common::read("targets/profiles/rv_m1.toml");
    // A wrong type: the line of `baud`.
    let line = good
        .lines()
        .position(|l| l.starts_with("baud"))
        .expect("baud")
        + 1;
    let e = error_of(&good.replace("baud = 9600", "baud = \"fast\""));
    assert!(e.starts_with(&format!("bad.toml:{line}:")), "{e}");
    // A bit mapped twice.
    let e = error_of(&good.replace("bit = 2", "bit = 1"));
    assert!(
        e.contains("mapped twice") && e.starts_with("bad.toml:"),
        "{e}"
    );
    // Speed levels out of order.
    let e = error_of(&good.replace("[10.0, 20.0,", "[20.0, 10.0,"));
    assert!(e.contains("increasing"), "{e}");
    // An unknown key is a typo, not ignored.
    let e = error_of(&good.replace("[wrist]", "[wrist]\nstifness = 1"));
    assert!(e.contains("stifness"), "{e}");
    // A direction that is not a unit vector.
    let e = error_of(&good.replace(
        "direction = [-1.0, 0.0, 0.0]",
        "direction = [-2.0, 0.0, 0.0]",
    ));
    assert!(e.contains("unit vector"), "{e}");
}

#[test]
fn target_capabilities_come_from_the_profiles() {
    use phd_targets::{LcmProfile, Target};
    // MOVEMASTER.md §5 (H): no force or torque sensing, encoder positions
    // only; the profile's contact switches stand for force.
    let rv_m1 = Target::movemaster().capabilities();
    assert!(!rv_m1.senses_force && !rv_m1.senses_velocity);
    assert!(rv_m1.contact_input);
    // runtime/lcm/robot_state_t.lcm: every state carries the wrench and the
    // tool pose (the executor estimates velocity from it).
    let state = common::read("runtime/lcm/robot_state_t.lcm");
    assert!(state.contains("wrench_t wrench;") && state.contains("pose_t pose;"));
    let lcm = Target::lcm().capabilities();
    assert!(lcm.senses_force && lcm.senses_velocity && !lcm.contact_input);
    assert_eq!(
        Target::lcm(),
        Target::Lcm(
            LcmProfile::from_toml_str(&common::read("targets/profiles/lcm.toml"), "lcm.toml")
                .expect("lcm profile")
        )
    );
    // A profile without its senses is refused, with the place.
    let text = common::read("targets/profiles/rv_m1.toml").replace("[senses]", "[sensez]");
    assert!(error_of(&text).contains("bad.toml"), "{}", error_of(&text));
}

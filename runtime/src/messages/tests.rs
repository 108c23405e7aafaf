//! Codec tests that need no peer: fingerprints pinned from lcm-gen's output,
//! byte layouts written out by hand, and rejection of malformed input.

use super::*;

// Base hashes and fingerprints as printed by `lcm-gen -p` (1.5.3 from PyPI,
// and identically by Debian's 1.3.1) for runtime/lcm/*.lcm: the constant in
// each `_get_hash_recursive`, and its value for `parents = []`.
const LCM_GEN: [(&Schema, u64, u64); 6] = [
    (
        &geometry::POSE_SCHEMA,
        0x8aad_f6f5_021b_b19a,
        0x155b_edea_0437_6335,
    ),
    (
        &geometry::WRENCH_SCHEMA,
        0x8878_9674_fa61_4ea4,
        0x10f1_2ce9_f4c2_9d49,
    ),
    (
        &robot_state::ROBOT_STATE_SCHEMA,
        0x5a9e_e08c_9daa_09fa,
        0x01d7_f6c1_2d48_14f1,
    ),
    (
        &compliance_command::COMPLIANCE_COMMAND_SCHEMA,
        0xeafb_45f2_1bc7_71fc,
        0x2b66_438c_486c_70cc,
    ),
    (
        &task_status::TASK_STATUS_SCHEMA,
        0xed62_fc60_cb68_61f1,
        0xdac5_f8c1_96d0_c3e3,
    ),
    (
        &demo_sample::DEMO_SAMPLE_SCHEMA,
        0x3e4c_5dd9_0271_30e9,
        0x7c98_bbb2_04e2_61d2,
    ),
];

#[test]
fn base_hashes_and_fingerprints_match_lcm_gen() {
    for (schema, base, full) in LCM_GEN {
        assert_eq!(base_hash(schema), base, "base hash of {}", schema.type_name);
        assert_eq!(
            fingerprint(schema),
            full,
            "fingerprint of {}",
            schema.type_name
        );
    }
}

#[test]
fn trait_fingerprints_are_the_compile_time_ones() {
    const ROBOT: u64 = RobotState::FINGERPRINT;
    assert_eq!(ROBOT, 0x01d7_f6c1_2d48_14f1);
    assert_eq!(ComplianceCommand::FINGERPRINT, 0x2b66_438c_486c_70cc);
    assert_eq!(TaskStatus::FINGERPRINT, 0xdac5_f8c1_96d0_c3e3);
    assert_eq!(DemoSample::FINGERPRINT, 0x7c98_bbb2_04e2_61d2);
}

#[test]
fn pose_bytes_are_fingerprint_then_big_endian_doubles() {
    let pose = Pose {
        position_mm: [1.0, -2.0, 0.5],
        orientation_wxyz: [1.0, 0.0, 0.0, 0.0],
    };
    let mut want = vec![0x15, 0x5b, 0xed, 0xea, 0x04, 0x37, 0x63, 0x35];
    // IEEE 754 binary64, big-endian: 1.0, -2.0, 0.5, 1.0, 0, 0, 0.
    for hi in [0x3ff0u16, 0xc000, 0x3fe0, 0x3ff0, 0, 0, 0] {
        want.extend_from_slice(&hi.to_be_bytes());
        want.extend_from_slice(&[0; 6]);
    }
    assert_eq!(pose.encode(), want);
}

#[test]
fn strings_carry_a_length_that_counts_the_nul() {
    let status = TaskStatus {
        task: "ab".into(),
        ..TaskStatus::default()
    };
    let bytes = status.encode();
    // fingerprint, time_us, sequence, then int32 3, 'a', 'b', NUL.
    assert_eq!(&bytes[24..31], &[0, 0, 0, 3, b'a', b'b', 0]);
    // then subtask_index (0), the empty subtask string (length 1, NUL).
    assert_eq!(&bytes[31..40], &[0, 0, 0, 0, 0, 0, 0, 1, 0]);
    // ... state, the empty reason, two counts, executor_id, the empty failure.
    assert_eq!(bytes.len(), 8 + 16 + 7 + 4 + 5 + 1 + 5 + 8 + 8 + 5);
}

fn sample_state() -> RobotState {
    RobotState {
        time_us: 1_700_000_000_123_456,
        sequence: 42,
        pose: Pose {
            position_mm: [182.0, 40.5, 214.25],
            orientation_wxyz: [0.5, 0.5, -0.5, 0.5],
        },
        wrench: Wrench {
            force_n: [0.1, -2.4, 7.4],
            torque_n_mm: [10.0, 0.0, -3.5],
        },
        gripper_opening_mm: 31.5,
        gripper_closed: true,
        controller_id: 7,
    }
}

#[test]
fn every_type_round_trips() {
    let state = sample_state();
    assert_eq!(RobotState::decode(&state.encode()), Ok(state));
    let command = ComplianceCommand {
        frame: ComplianceFrame::Contact,
        stiffness_n_per_mm: [0.8, 1.2, 0.8],
        nominal_force_n: [0.0, 0.0, 6.0],
        ..ComplianceCommand::default()
    };
    assert_eq!(ComplianceCommand::decode(&command.encode()), Ok(command));
    let status = TaskStatus {
        task: "corner_insert".into(),
        subtask: "slide".into(),
        state: TaskState::SafeStop,
        reason: "force 17.2 N over the 16 N limit — stopped".into(),
        ignored_wrong_fingerprint: 3,
        ..TaskStatus::default()
    };
    assert_eq!(TaskStatus::decode(&status.encode()), Ok(status.clone()));
    let sample = DemoSample {
        demonstration: "corner/03".into(),
        t_s: 1.25,
        grip_closed: true,
        ..DemoSample::default()
    };
    assert_eq!(DemoSample::decode(&sample.encode()), Ok(sample));
}

#[test]
fn malformed_messages_are_rejected_with_the_reason() {
    let bytes = sample_state().encode();
    let type_name = "phd.robot_state_t";
    assert!(matches!(
        TaskStatus::decode(&bytes),
        Err(DecodeError::WrongFingerprint {
            found: 0x01d7_f6c1_2d48_14f1,
            ..
        })
    ));
    assert_eq!(
        RobotState::decode(&bytes[..bytes.len() - 1]),
        Err(DecodeError::Truncated {
            type_name,
            // the last member, controller_id: 7 of its 8 bytes are there.
            offset: bytes.len() - 16,
            needed: 1
        })
    );
    assert!(matches!(
        RobotState::decode(&bytes[..5]),
        Err(DecodeError::Truncated {
            offset: 0,
            needed: 3,
            ..
        })
    ));
    let mut long = bytes.clone();
    long.push(0);
    assert_eq!(
        RobotState::decode(&long),
        Err(DecodeError::TrailingBytes {
            type_name,
            extra: 1
        })
    );

    let mut status = TaskStatus::default().encode();
    status[24..28].copy_from_slice(&0i32.to_be_bytes()); // string length 0
    assert!(matches!(
        TaskStatus::decode(&status),
        Err(DecodeError::BadString { offset: 16, .. })
    ));
    let mut status = TaskStatus::default().encode();
    status[28] = b'x'; // the NUL of `task` replaced
    assert!(matches!(
        TaskStatus::decode(&status),
        Err(DecodeError::BadString { .. })
    ));
    let mut status = TaskStatus::default().encode();
    status[8 + 16 + 5 + 4 + 5] = 9; // state
    assert!(matches!(
        TaskStatus::decode(&status),
        Err(DecodeError::BadEnum {
            member: "state",
            value: 9,
            ..
        })
    ));
}

mod arbitrary_bytes {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        // Whatever arrives on a channel, decoding returns (never panics), and
        // it only succeeds when the bytes re-encode to themselves.
        #[test]
        fn decoding_garbage_never_panics(body in proptest::collection::vec(any::<u8>(), 0..200)) {
            for fingerprint in [RobotState::FINGERPRINT, TaskStatus::FINGERPRINT, DemoSample::FINGERPRINT] {
                let mut bytes = fingerprint.to_be_bytes().to_vec();
                bytes.extend_from_slice(&body);
                if let Ok(m) = RobotState::decode(&bytes) {
                    // booleans other than 0/1 decode as true and re-encode as 1
                    prop_assert_eq!(RobotState::decode(&m.encode()), Ok(m));
                }
                if let Ok(m) = TaskStatus::decode(&bytes) {
                    prop_assert_eq!(m.encode(), bytes.clone());
                }
                if let Ok(m) = DemoSample::decode(&bytes) {
                    prop_assert_eq!(DemoSample::decode(&m.encode()), Ok(m));
                }
            }
        }

        #[test]
        fn every_truncation_of_a_valid_message_is_an_error(cut in 0usize..150) {
            let bytes = sample_state().encode();
            let cut = cut.min(bytes.len() - 1);
            prop_assert!(
                matches!(RobotState::decode(&bytes[..cut]), Err(DecodeError::Truncated { .. })),
                "cut at {}", cut
            );
        }
    }
}

//! `--marker-channel`: a start and a stop message on a channel of its own
//! mark each demonstration, for arms without a gripper status. The
//! committed teaching log with its gripper messages replaced by one marker
//! message at each closing and opening (the gripper's own transitions are
//! the truth) records the same demonstrations as the gripper does, except
//! the CSV's gripper column, which then has no gripper to report.

use phd_record::{record_log_with, RecordCode, SplitConfig, StreamReader};
use phd_runtime::arm::lcmt::SchunkWsgStatus;
use phd_runtime::bus::LogEvent;
use phd_runtime::eventlog::{encode_event, read_events};
use phd_runtime::messages::Message;

const MARKER: &str = "TEACH_MARK";
mod support;

fn reader(marker: Option<&str>) -> StreamReader {
    support::iiwa_reader(None, marker)
}

/// The log with each gripper transition replaced by a marker message and
/// every other gripper message dropped; `drop_last` leaves out the last
/// marker (a stop that never came).
fn marked_log(drop_last: bool) -> Vec<u8> {
    let bytes = support::committed_log();
    let mut events = Vec::new();
    let mut closed = false;
    for e in read_events(&bytes).expect("events") {
        if e.channel != "SCHUNK_WSG_STATUS" {
            events.push(e);
            continue;
        }
        let wsg = SchunkWsgStatus::decode(&e.data).expect("wsg");
        let now = wsg.actual_force.abs() >= support::GRIP_FORCE_N;
        if now != closed {
            closed = now;
            events.push(LogEvent {
                channel: MARKER.into(),
                data: b"any message".to_vec(),
                ..e
            });
        }
    }
    if drop_last {
        let last = events
            .iter()
            .rposition(|e| e.channel == MARKER)
            .expect("a marker");
        events.remove(last);
    }
    events
        .iter()
        .enumerate()
        .flat_map(|(n, e)| {
            encode_event(&LogEvent {
                event_number: n as i64,
                ..e.clone()
            })
        })
        .collect()
}

#[test]
fn marker_messages_cut_the_demonstrations_the_gripper_cuts() {
    let log = support::committed_log();
    let config = SplitConfig::default();
    let by_gripper = record_log_with(&log, &mut reader(None), &config).expect("records");
    let by_marker =
        record_log_with(&marked_log(false), &mut reader(Some(MARKER)), &config).expect("records");
    assert_eq!(by_marker.demos.len(), by_gripper.demos.len());
    assert!(by_gripper.demos.len() >= 2);
    for (m, g) in by_marker.demos.iter().zip(&by_gripper.demos) {
        assert_eq!(m.start_utime, g.start_utime);
        assert_eq!(m.bias_n, g.bias_n);
        let (ms, gs) = (&m.demonstration.samples, &g.demonstration.samples);
        assert_eq!(ms.len(), gs.len());
        for (a, b) in ms.iter().zip(gs) {
            assert_eq!(
                (a.t_s, a.position_mm, a.force_n),
                (b.t_s, b.position_mm, b.force_n)
            );
            assert!(!a.grip_closed, "no gripper status was read");
        }
    }
}

#[test]
fn a_start_without_a_stop_is_refused_naming_the_demonstration() {
    // As a gripper that never opens: no rest after it to measure the drift.
    let err = record_log_with(
        &marked_log(true),
        &mut reader(Some(MARKER)),
        &SplitConfig::default(),
    )
    .expect_err("refused");
    assert_eq!(err.code, RecordCode::NothingRecorded, "{err}");
    assert_eq!(err.demonstration.as_deref(), Some("demo_01"), "{err}");
}

#[test]
fn no_marker_message_is_nothing_recorded() {
    let log = support::committed_log();
    let err = record_log_with(&log, &mut reader(Some(MARKER)), &SplitConfig::default())
        .expect_err("no demonstration");
    assert_eq!(err.code, RecordCode::NothingRecorded, "{err}");
}

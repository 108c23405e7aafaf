//! `--wrench-channel`: the force of each sample is the newest message on a
//! force/torque channel (`phd.wrench_t` or `phd.demo_sample_t`) before its
//! status, not the joint-torque estimate; a channel that falls silent is
//! D0010 at the time it does. The committed teaching log's statuses, each
//! preceded by a wrench message this test makes (its force is the truth).

use phd_record::{record_log_with, RecordCode, SplitConfig, StreamReader};
use phd_runtime::arm::ArmKind;
use phd_runtime::bus::LogEvent;
use phd_runtime::eventlog::{encode_event, read_events};
use phd_runtime::messages::{DemoSample, Message, Wrench};

const CHANNEL: &str = "FT_SENSOR";

mod support;

fn reader() -> StreamReader {
    support::iiwa_reader(Some(CHANNEL), None)
}

/// The sensor's force before status `k`: never what the arm's torques say.
fn truth(k: usize) -> [f64; 3] {
    let x = k as f64;
    [
        0.25 * (x * 0.01).sin(),
        -0.3 + 1e-4 * x,
        1.5 + 0.5 * (x * 0.003).cos(),
    ]
}

/// The log with a wrench message before each status, except `skip`.
fn with_wrenches(skip: std::ops::Range<usize>) -> (Vec<u8>, Vec<(i64, [f64; 3])>) {
    let bytes = support::committed_log();
    let mut out = Vec::new();
    let mut expected = Vec::new();
    let (mut k, mut n) = (0, 0);
    for e in read_events(&bytes).expect("events") {
        if e.channel == "IIWA_STATUS" {
            let f = truth(k);
            if !skip.contains(&k) {
                // Every other one as the project's demo_sample_t.
                let data = if k % 2 == 0 {
                    Wrench {
                        force_n: f,
                        torque_n_mm: [0.0; 3],
                    }
                    .encode()
                } else {
                    DemoSample {
                        force_n: f,
                        ..DemoSample::default()
                    }
                    .encode()
                };
                let wrench = LogEvent {
                    event_number: n,
                    timestamp_us: e.timestamp_us,
                    channel: CHANNEL.into(),
                    data,
                };
                out.extend(encode_event(&wrench));
                n += 1;
            }
            let utime = ArmKind::Iiwa.decode_status(&e.data).expect("status").utime;
            expected.push((utime, f));
            k += 1;
        }
        out.extend(encode_event(&LogEvent {
            event_number: n,
            ..e
        }));
        n += 1;
    }
    (out, expected)
}

#[test]
fn each_sample_takes_the_newest_wrench_before_its_status() {
    let (log, expected) = with_wrenches(0..0);
    let mut r = reader();
    let config = SplitConfig {
        remove_bias: false,
        ..SplitConfig::default()
    };
    let recording = record_log_with(&log, &mut r, &config).expect("records");
    assert_eq!(r.samples().len(), expected.len());
    for (s, (utime, f)) in r.samples().iter().zip(&expected) {
        assert_eq!(s.utime, *utime);
        assert_eq!(s.force_n, *f, "at {utime}");
    }
    // The demonstrations hold those forces (world = base frame here).
    let demo = &recording.demos[0];
    let first = expected
        .iter()
        .find(|(u, _)| *u == demo.start_utime)
        .expect("start");
    // Written at the recording's resolution, 1e-4 N.
    let written = demo.demonstration.samples[0].force_n;
    let near = (0..3).all(|i| (written[i] - first.1[i]).abs() <= 0.5e-4 + 1e-12);
    assert!(near, "{written:?} vs {:?}", first.1);
}

#[test]
fn a_silent_wrench_channel_is_a_gap() {
    let statuses = with_wrenches(0..0).1.len();
    let (log, expected) = with_wrenches(statuses / 2..statuses / 2 + 12);
    let err = record_log_with(&log, &mut reader(), &SplitConfig::default()).expect_err("a gap");
    assert_eq!(err.code, RecordCode::StreamGap, "{err}");
    // The last message came before status s/2 - 1, so after status s/2 - 2
    // (its age counts from there); at 200 Hz status s/2 + 9 is the first
    // more than 50 ms later: 55 ms.
    let first = expected[0].0;
    let at = expected[statuses / 2 + 9].0;
    let text = err.to_string();
    assert!(text.contains("no message on FT_SENSOR for 55 ms"), "{text}");
    assert!(
        text.contains(&format!("at {:.3} s", (at - first) as f64 * 1e-6)),
        "{text}"
    );
}

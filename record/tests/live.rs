//! Live recording over liblcm's in-process bus (`memq://`): the committed
//! teaching log's messages published in order give the recording the log
//! itself gives, and the progress callback sees every status.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use phd_record::live::{record_live, subscribe, LiveLimits};
use phd_record::{record_log_with, SplitConfig, StreamReader};
use phd_runtime::bus::Bus;

mod support;

fn reader() -> StreamReader {
    support::iiwa_reader(None, None)
}

#[test]
fn a_live_stream_records_what_its_log_records() {
    std::env::set_var("LCM_DEFAULT_URL", "memq://");
    let bytes = support::committed_log();
    let config = SplitConfig::default();
    let from_log = record_log_with(&bytes, &mut reader(), &config).expect("records");

    let mut bus = Bus::new("memq://").expect("memq");
    subscribe(&mut bus, &reader()).expect("subscribe");
    let events = phd_runtime::eventlog::read_events(&bytes).expect("events");
    for e in &events {
        bus.publish_bytes(&e.channel, &e.data).expect("publish");
    }
    let limits = LiveLimits {
        demonstrations: None,
        silence: Duration::from_millis(200),
        startup: Duration::from_secs(2),
    };
    let mut seen = Vec::new();
    let stop = AtomicBool::new(false);
    let (live, _) = record_live(&mut bus, reader(), &config, &limits, &stop, |p| {
        seen.push((p.samples, p.demonstrations, p.sample.grip_closed))
    })
    .expect("records live");
    assert_eq!(live, from_log);
    let statuses = events.iter().filter(|e| e.channel == "IIWA_STATUS").count();
    assert_eq!(seen.len(), statuses);
    assert_eq!(seen.last().map(|s| s.1), Some(2), "two openings counted");
}

#[test]
fn a_silent_bus_is_nothing_recorded() {
    let mut bus = Bus::new("memq://").expect("memq");
    subscribe(&mut bus, &reader()).expect("subscribe");
    let limits = LiveLimits {
        demonstrations: None,
        silence: Duration::from_millis(50),
        startup: Duration::from_millis(100),
    };
    let stop = AtomicBool::new(false);
    let err = record_live(
        &mut bus,
        reader(),
        &SplitConfig::default(),
        &limits,
        &stop,
        |_| {},
    )
    .expect_err("nothing");
    assert_eq!(err.code.code(), "D0016");
}

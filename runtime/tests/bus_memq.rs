//! The bus over liblcm's in-process (`memq://`) and log-file (`file://`)
//! providers: publish and receive, timeouts, event logs written and read back.
//! Every `Bus` here gets its URL explicitly; nothing touches the network.

use std::time::{Duration, Instant};

use phd_runtime::bus::{Bus, BusError, Handled, LogReader, LogWriter};
use phd_runtime::messages::{
    channels, DecodeError, Message, Pose, RobotState, TaskState, TaskStatus, Wrench,
};

fn state(sequence: i64) -> RobotState {
    RobotState {
        time_us: 1_000 * sequence,
        sequence,
        pose: Pose::at([100.0 + sequence as f64, 40.0, 214.0]),
        wrench: Wrench {
            force_n: [0.0, -0.6 * sequence as f64, -0.8],
            torque_n_mm: [0.0; 3],
        },
        gripper_opening_mm: 20.0,
        gripper_closed: sequence % 2 == 0,
        controller_id: sequence,
    }
}

#[test]
fn memq_delivers_published_messages_in_order_with_channel_names(
) -> Result<(), Box<dyn std::error::Error>> {
    let mut bus = Bus::new("memq://")?;
    let _state = bus.subscribe(channels::ROBOT_STATE)?;
    let _status = bus.subscribe("PHD_TASK_.*")?;
    for s in 0..5 {
        bus.publish(channels::ROBOT_STATE, &state(s))?;
    }
    let status = TaskStatus {
        task: "corner_insert".into(),
        state: TaskState::Comply,
        ..TaskStatus::default()
    };
    bus.publish(channels::TASK_STATUS, &status)?;
    bus.publish_bytes("UNRELATED", &[1, 2, 3])?;

    let mut received = Vec::new();
    while let Some(event) = bus.recv_timeout(Duration::from_millis(200))? {
        received.push(event);
    }
    assert_eq!(received.len(), 6, "the UNRELATED channel is not subscribed");
    for (s, event) in received[..5].iter().enumerate() {
        assert_eq!(event.channel, channels::ROBOT_STATE);
        assert_eq!(event.decode::<RobotState>()?, state(s as i64));
    }
    assert_eq!(received[5].channel, channels::TASK_STATUS);
    assert_eq!(received[5].decode::<TaskStatus>()?, status);
    // The same bytes seen as the wrong type: refused, with the reason.
    assert!(matches!(
        received[0].decode::<TaskStatus>(),
        Err(DecodeError::WrongFingerprint { .. })
    ));
    Ok(())
}

#[test]
fn a_timeout_is_not_an_error_and_waits_about_as_long_as_asked(
) -> Result<(), Box<dyn std::error::Error>> {
    let mut bus = Bus::new("memq://")?;
    let _sub = bus.subscribe(".*")?;
    let start = Instant::now();
    assert_eq!(
        bus.handle_timeout(Duration::from_millis(50))?,
        Handled::Timeout
    );
    let waited = start.elapsed();
    assert!(
        waited >= Duration::from_millis(45),
        "returned after {waited:?}"
    );
    assert!(
        waited < Duration::from_millis(1000),
        "returned after {waited:?}"
    );
    assert_eq!(bus.poll()?, 0);
    assert!(bus.recv_timeout(Duration::ZERO)?.is_none());
    Ok(())
}

#[test]
fn unsubscribed_channels_are_no_longer_queued() -> Result<(), Box<dyn std::error::Error>> {
    let mut bus = Bus::new("memq://")?;
    let sub = bus.subscribe("A")?;
    bus.publish_bytes("A", b"one")?;
    assert_eq!(bus.poll()?, 1);
    bus.unsubscribe(sub)?;
    bus.publish_bytes("A", b"two")?;
    bus.poll()?;
    let got: Vec<_> = std::iter::from_fn(|| bus.try_recv())
        .map(|e| e.data)
        .collect();
    assert_eq!(got, vec![b"one".to_vec()]);
    Ok(())
}

#[test]
fn bad_urls_are_refused_with_the_url() {
    let err = Bus::new("nosuchprovider://x").err().map(|e| e.to_string());
    assert_eq!(
        err.as_deref(),
        Some("LCM: cannot create a bus for provider URL `nosuchprovider://x`")
    );
}

#[test]
fn recording_writes_every_message_seen_to_an_event_log() -> Result<(), Box<dyn std::error::Error>> {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("run.lcmlog");
    {
        let mut bus = Bus::new("memq://")?;
        bus.record(&path)?;
        for s in 0..10 {
            bus.publish(channels::ROBOT_STATE, &state(s))?;
        }
        bus.publish(channels::TASK_STATUS, &TaskStatus::default())?;
        assert_eq!(bus.poll()?, 11);
    }
    let events: Vec<_> = LogReader::open(&path)?.collect();
    assert_eq!(events.len(), 11);
    for (s, event) in events[..10].iter().enumerate() {
        assert_eq!(event.channel, channels::ROBOT_STATE);
        assert_eq!(event.event_number, s as i64);
        assert_eq!(RobotState::decode(&event.data)?, state(s as i64));
    }
    assert_eq!(events[10].channel, channels::TASK_STATUS);
    assert!(events
        .windows(2)
        .all(|w| w[0].timestamp_us <= w[1].timestamp_us));
    Ok(())
}

#[test]
fn the_file_provider_writes_publications_to_a_log() -> Result<(), Box<dyn std::error::Error>> {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("published.lcmlog");
    {
        let bus = Bus::new(&format!("file://{}?mode=w", path.display()))?;
        for s in 0..3 {
            bus.publish(channels::ROBOT_STATE, &state(s))?;
        }
    }
    let decoded: Vec<RobotState> = LogReader::open(&path)?
        .map(|e| RobotState::decode(&e.data))
        .collect::<Result<_, _>>()?;
    assert_eq!(decoded, (0..3).map(state).collect::<Vec<_>>());

    // And reading it back through the provider in read mode, as fast as it
    // goes; liblcm reports the end of the log as a handling error.
    let url = format!("file://{}?speed=0", path.display());
    let mut bus = Bus::new(&url)?;
    let _sub = bus.subscribe(".*")?;
    let mut replayed = Vec::new();
    let end = loop {
        match bus.recv_timeout(Duration::from_millis(200)) {
            Ok(Some(event)) => replayed.push(event.decode::<RobotState>()?),
            other => break other,
        }
    };
    assert_eq!(replayed, (0..3).map(state).collect::<Vec<_>>());
    assert_eq!(end, Err(BusError::Handle { url }));
    Ok(())
}

#[test]
fn log_writer_and_reader_keep_timestamps_channels_and_bytes(
) -> Result<(), Box<dyn std::error::Error>> {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("direct.lcmlog");
    {
        let mut log = LogWriter::create(&path)?;
        log.write(5, "EMPTY", &[])?;
        log.write(1_700_000_000_000_000, "BYTES", &[0, 255, 7])?;
    }
    let events: Vec<_> = LogReader::open(&path)?
        .map(|e| (e.timestamp_us, e.channel, e.data))
        .collect();
    assert_eq!(
        events,
        vec![
            (5, "EMPTY".to_owned(), vec![]),
            (1_700_000_000_000_000, "BYTES".to_owned(), vec![0, 255, 7])
        ]
    );
    assert!(LogReader::open(&dir.path().join("missing.lcmlog")).is_err());
    Ok(())
}

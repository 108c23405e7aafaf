//! Uploading over a pseudo-terminal to the emulated controller, with the
//! profile's serial settings, as `phd send` does: a generated file goes up
//! whole and runs; a file with a bad line stops there, names that line of
//! the file and leaves the controller reset (RS).

mod common;

use phd_targets::movemaster::controller::Controller;
use phd_targets::movemaster::serial;
use phd_targets::movemaster::upload::{commands, dry_run, upload, UploadError};
use serialport::{SerialPort, TTYPort};
use std::sync::mpsc;
use std::time::Duration;

/// Runs the emulated controller on the master side of a pty pair and
/// uploads `file` through the slave's path; returns the upload's result
/// and what the controller accepted, rejected and whether it ran.
fn over_pty(file: &str, run: bool) -> (Result<usize, UploadError>, Vec<String>, usize, bool) {
    let (mut master, slave) = TTYPort::pair().expect("pty pair");
    master
        .set_timeout(Duration::from_millis(200))
        .expect("timeout");
    let path = slave.name().expect("slave name");
    let mut profile = common::profile();
    // The real 100 ms pause per write is the profile's; 1 ms keeps the test fast.
    profile.serial.write_delay_ms = 1;
    let (tx, rx) = mpsc::channel();
    let p = profile.clone();
    let emulator = std::thread::spawn(move || {
        let arm = common::arm(110.0);
        let mut c = Controller::new(&p, Some(&arm));
        let _ = c.serve(&mut master);
        let _ = tx.send((c.accepted.clone(), c.rejected.len(), c.ran));
    });
    let mut link = serial::open(&path, &profile, Duration::from_secs(5)).expect("open the pty");
    let result = upload(file, &mut link, run);
    drop(link);
    drop(slave);
    let (accepted, rejected, ran) = rx
        .recv_timeout(Duration::from_secs(20))
        .expect("emulator ends");
    let _ = emulator.join();
    (result, accepted, rejected, ran)
}

#[test]
fn a_generated_file_uploads_whole_and_runs() {
    let file = common::build_example("lid_on_box").expect("builds");
    let (result, accepted, rejected, ran) = over_pty(&file, true);
    let sent = result.expect("upload");
    let cmds: Vec<&str> = commands(&file).into_iter().map(|(_, c)| c).collect();
    assert_eq!(sent, cmds.len());
    assert_eq!(
        accepted, cmds,
        "the controller stored exactly the file's commands"
    );
    assert_eq!(rejected, 0);
    assert!(ran, "RN started the program");
}

#[test]
fn a_bad_line_is_reported_with_its_file_line() {
    let good = common::build_example("obstacles2d").expect("builds");
    // Line 12 of the file becomes a speed level the controller lacks.
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let target = lines
        .iter()
        .position(|l| l.ends_with(" SP 4") || l.contains(" SP "))
        .expect("an SP line");
    let number = lines[target].split(' ').next().unwrap_or("1").to_string();
    lines[target] = format!("{number} SP 12");
    let bad = lines.join("\n") + "\n";
    let (result, accepted, rejected, ran) = over_pty(&bad, true);
    match result {
        Err(UploadError::Rejected {
            line,
            command,
            code,
        }) => {
            assert_eq!(line, target + 1, "the file line of the bad command");
            assert_eq!(command, format!("{number} SP 12"));
            assert_eq!(code, "2");
        }
        other => panic!("expected a rejection, got {other:?}"),
    }
    assert_eq!(rejected, 1);
    assert!(!ran);
    // Everything before the bad line was stored, nothing after it.
    assert_eq!(
        accepted.len(),
        commands(&bad)
            .iter()
            .filter(|(l, _)| *l < target + 1)
            .count()
    );
}

#[test]
fn dry_run_lists_each_command_then_an_error_read() {
    let file = common::build_example("obstacles2d").expect("builds");
    let out = dry_run(&file, true);
    let cmds = commands(&file);
    assert_eq!(out.len(), 2 * cmds.len() + 2);
    assert!(out.iter().skip(1).step_by(2).all(|l| l == "ER"));
    assert_eq!(out[out.len() - 2], "RN 1");
}

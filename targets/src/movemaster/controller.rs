//! The emulated controller on the serial line: takes command lines as the
//! real controller does, checks each with the emulator's rules, keeps the
//! error state (`ER` answers 0, or 2 after a rejected line, until `RS`) and
//! ignores commands while in error, as the real one does.

use super::command::Command;
use super::emulator::{load, Rule};
use super::reach::Arm;
use crate::profile::Profile;
use std::io::{self, BufRead, Write};

pub struct Controller<'a> {
    profile: &'a Profile,
    arm: Option<&'a Arm>,
    error: u8,
    /// Every accepted line, in order.
    pub accepted: Vec<String>,
    /// Lines rejected, with the reason.
    pub rejected: Vec<(String, String)>,
    /// Whether `RN` started the program.
    pub ran: bool,
}

impl<'a> Controller<'a> {
    pub fn new(profile: &'a Profile, arm: Option<&'a Arm>) -> Controller<'a> {
        Controller {
            profile,
            arm,
            error: 0,
            accepted: Vec::new(),
            rejected: Vec::new(),
            ran: false,
        }
    }

    /// Handles one received line; returns the reply, if the command has one.
    pub fn handle(&mut self, line: &str) -> Option<String> {
        let line = line.trim();
        match line {
            "" => return None,
            "ER" => return Some(self.error.to_string()),
            "RS" => {
                self.error = 0;
                return None;
            }
            _ if self.error != 0 => return None,
            _ => {}
        }
        if let Some(rest) = line.strip_prefix("RN") {
            // The whole program is checked when it starts: jumps and moves
            // to lines and positions that were never stored.
            let text = self.accepted.join("\n");
            match (load(&text, self.profile, None), rest.trim().parse::<u32>()) {
                (Ok(_), Ok(_)) => self.ran = true,
                (Err(r), _) => self.fail(
                    line,
                    r.iter()
                        .map(|x| x.to_string())
                        .collect::<Vec<_>>()
                        .join("; "),
                ),
                (_, Err(_)) => self.fail(line, "RN needs a line number".into()),
            }
            return None;
        }
        match load(line, self.profile, self.arm) {
            Ok(_) => self.accepted.push(line.to_string()),
            Err(r) => {
                // References to other lines are only known at `RN`.
                let local: Vec<String> = r
                    .iter()
                    .filter(|x| {
                        !matches!(
                            x.rule,
                            Rule::UndefinedLine | Rule::UndefinedPosition | Rule::UnmatchedLoop
                        )
                    })
                    .map(|x| format!("{:?}: {}", x.rule, x.message))
                    .collect();
                if local.is_empty() {
                    self.accepted.push(line.to_string());
                } else {
                    self.fail(line, local.join("; "));
                }
            }
        }
        if line == Command::Where.mnemonic() {
            return Some("+0.0,+0.0,+0.0,+0.0,+0.0".into());
        }
        None
    }

    fn fail(&mut self, line: &str, why: String) {
        self.error = 2;
        self.rejected.push((line.to_string(), why));
    }

    /// Serves a byte stream until it closes: lines end with CR (LF ignored);
    /// replies end with CR LF.
    pub fn serve<S: io::Read + Write>(&mut self, stream: S) -> io::Result<()> {
        let mut reader = io::BufReader::new(stream);
        let mut buf = Vec::new();
        loop {
            buf.clear();
            match reader.read_until(b'\r', &mut buf) {
                Ok(0) => return Ok(()),
                Ok(_) => {}
                Err(e) if e.kind() == io::ErrorKind::TimedOut => continue,
                // A pseudo-terminal whose other end closed reads EIO.
                Err(e) if e.raw_os_error() == Some(5) => return Ok(()),
                Err(e) => return Err(e),
            }
            let text = String::from_utf8_lossy(&buf).replace(['\r', '\n'], "");
            if let Some(reply) = self.handle(&text) {
                let w = reader.get_mut();
                w.write_all(reply.as_bytes())?;
                w.write_all(b"\r\n")?;
                w.flush()?;
            }
        }
    }
}

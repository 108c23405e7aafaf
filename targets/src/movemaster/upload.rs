//! Uploading a command file as the real clients do (MOVEMASTER.md §1):
//! one command per line ended by CR, a pause, then `ER`; on a reply other
//! than `0` the client sends `RS` and stops, naming the failing line. The
//! transport is any [`Link`]; [`super::serial`] opens a real port.

use super::emulator::split_number;
use super::file::COMMENT;
use crate::profile::Profile;
use std::io::{self, BufRead, Write};
use std::time::Duration;

/// A line-oriented connection to the controller.
pub trait Link {
    fn send(&mut self, command: &str) -> io::Result<()>;
    /// One reply line, without its CR LF.
    fn receive(&mut self) -> io::Result<String>;
}

/// A [`Link`] over a byte stream (a serial port, a pseudo-terminal).
pub struct StreamLink<S: io::Read + Write> {
    reader: io::BufReader<S>,
    line_end: String,
    delay: Duration,
}

impl<S: io::Read + Write> StreamLink<S> {
    pub fn new(stream: S, profile: &Profile) -> StreamLink<S> {
        StreamLink {
            reader: io::BufReader::new(stream),
            line_end: profile.serial.line_end.clone(),
            delay: Duration::from_millis(profile.serial.write_delay_ms),
        }
    }
}

impl<S: io::Read + Write> Link for StreamLink<S> {
    fn send(&mut self, command: &str) -> io::Result<()> {
        let w = self.reader.get_mut();
        w.write_all(command.as_bytes())?;
        w.write_all(self.line_end.as_bytes())?;
        w.flush()?;
        // SW/JS wait 100 ms after every write before reading `ER`.
        std::thread::sleep(self.delay);
        Ok(())
    }

    fn receive(&mut self) -> io::Result<String> {
        let mut line = String::new();
        if self.reader.read_line(&mut line)? == 0 {
            return Err(io::Error::new(
                io::ErrorKind::UnexpectedEof,
                "the controller closed the line",
            ));
        }
        Ok(line.trim_end_matches(['\r', '\n']).to_string())
    }
}

/// The commands of a file to send, with their file lines (comments and
/// blank lines are never sent).
pub fn commands(file: &str) -> Vec<(usize, &str)> {
    file.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with(COMMENT))
        .collect()
}

/// What went wrong during an upload.
#[derive(Debug)]
pub enum UploadError {
    /// The controller answered `ER` with `code` after this file line.
    Rejected {
        line: usize,
        command: String,
        code: String,
    },
    Io {
        line: usize,
        error: io::Error,
    },
}

impl std::fmt::Display for UploadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UploadError::Rejected {
                line,
                command,
                code,
            } => {
                let why = match code.as_str() {
                    "1" => "hardware error",
                    "2" => "position or format error",
                    _ => "error",
                };
                write!(
                    f,
                    "line {line}: the controller rejected `{command}` (ER {code}: {why}); sent RS"
                )
            }
            UploadError::Io { line, error } => write!(f, "line {line}: {error}"),
        }
    }
}

impl std::error::Error for UploadError {}

fn exchange(link: &mut dyn Link, line: usize, command: &str) -> Result<(), UploadError> {
    let io = |error| UploadError::Io { line, error };
    link.send(command).map_err(io)?;
    link.send("ER").map_err(io)?;
    let code = link.receive().map_err(io)?;
    if code.trim() == "0" {
        return Ok(());
    }
    link.send("RS").map_err(io)?;
    Err(UploadError::Rejected {
        line,
        command: command.to_string(),
        code: code.trim().to_string(),
    })
}

/// Uploads every command of `file`, then (with `run`) starts the program
/// at its first line with `RN`. Returns the number of commands sent.
pub fn upload(file: &str, link: &mut dyn Link, run: bool) -> Result<usize, UploadError> {
    let cmds = commands(file);
    for (line, command) in &cmds {
        exchange(link, *line, command)?;
    }
    if run {
        let first = cmds.iter().find_map(|(_, c)| split_number(c).0);
        let last = cmds.last().map_or(0, |(l, _)| *l);
        exchange(link, last, &format!("RN {}", first.unwrap_or("1")))?;
    }
    Ok(cmds.len())
}

/// What [`upload`] would send, one line each, as a dry run prints it.
pub fn dry_run(file: &str, run: bool) -> Vec<String> {
    let cmds = commands(file);
    let mut out: Vec<String> = cmds
        .iter()
        .flat_map(|(line, c)| [format!("{c}    ; file line {line}"), "ER".to_string()])
        .collect();
    if run {
        let first = cmds
            .iter()
            .find_map(|(_, c)| split_number(c).0)
            .unwrap_or("1");
        out.push(format!("RN {first}"));
        out.push("ER".into());
    }
    out
}

//! A network namespace with only a multicast-capable loopback, created by a
//! test and deleted on drop (needs root), so udpm traffic never reaches the
//! host network. Every command is bounded by coreutils `timeout`.
#![allow(dead_code)] // shared by several test binaries

use std::process::Command;

pub struct Netns {
    pub name: String,
    url: String,
}

fn ip(args: &[&str]) -> Result<(), String> {
    let out = Command::new("timeout")
        .arg("10")
        .arg("ip")
        .args(args)
        .output()
        .map_err(|e| format!("ip {args:?}: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "ip {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

impl Netns {
    /// A namespace named after `tag` and this process; `url` is what its
    /// commands get as LCM_DEFAULT_URL.
    pub fn create(tag: &str, url: &str) -> Result<Self, String> {
        let name = format!("phd-{tag}-{}", std::process::id());
        ip(&["netns", "add", &name])?;
        let ns = Netns {
            name,
            url: url.to_owned(),
        };
        ip(&["-n", &ns.name, "link", "set", "lo", "up"])?;
        ip(&["-n", &ns.name, "link", "set", "lo", "multicast", "on"])?;
        ip(&["-n", &ns.name, "route", "add", "224.0.0.0/4", "dev", "lo"])?;
        Ok(ns)
    }

    /// `program` run inside the namespace, at most `seconds` long.
    pub fn command(&self, seconds: u32, program: &std::path::Path) -> Command {
        self.command_with(seconds, &[], program)
    }

    /// The same under a scheduling policy, e.g. `chrt -f 50` (SCHED_FIFO).
    pub fn command_with(
        &self,
        seconds: u32,
        prefix: &[&str],
        program: &std::path::Path,
    ) -> Command {
        let mut cmd = Command::new("timeout");
        cmd.arg(seconds.to_string())
            .args(prefix)
            .args(["ip", "netns", "exec", &self.name])
            .arg(program)
            .env("LCM_DEFAULT_URL", &self.url);
        cmd
    }
}

impl Drop for Netns {
    fn drop(&mut self) {
        if let Err(e) = ip(&["netns", "del", &self.name]) {
            eprintln!("netns: could not delete namespace {}: {e}", self.name);
        }
    }
}

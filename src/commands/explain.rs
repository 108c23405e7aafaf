//! `phd explain CODE`: what a diagnostic code means, why, and an example.

use anyhow::{bail, Result};
use phd_compiler::diagnostics::{Code, CODES};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// A diagnostic code, e.g. E0302; without one, lists all codes.
    code: Option<String>,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let Some(id) = &args.code else {
        for c in CODES {
            println!("{}  {}", c.id, c.title);
        }
        return Ok(ExitCode::SUCCESS);
    };
    let Some(code) = Code::from_id(id) else {
        bail!("no diagnostic code `{id}`; `phd explain` lists them");
    };
    let info = code.info();
    println!(
        "{}: {}\n\n{}\n\nFor example:\n\n    {}",
        info.id, info.title, info.why, info.example
    );
    Ok(ExitCode::SUCCESS)
}

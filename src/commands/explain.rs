//! `phd explain CODE`: what a diagnostic code means, why, and an example:
//! the compiler's codes (E…) and the Movemaster backend's (M…).

use anyhow::{bail, Result};
use phd_compiler::diagnostics::CODES;
use phd_targets::movemaster::codes::MCODES;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// A diagnostic code, e.g. E0302 or M0004; without one, lists all codes.
    code: Option<String>,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let table = CODES
        .iter()
        .map(|c| (c.id, c.title, c.why, c.example))
        .chain(MCODES.iter().map(|c| (c.id, c.title, c.why, c.example)));
    let Some(id) = &args.code else {
        for (id, title, _, _) in table {
            println!("{id}  {title}");
        }
        return Ok(ExitCode::SUCCESS);
    };
    let Some((id, title, why, example)) = table.clone().find(|c| c.0.eq_ignore_ascii_case(id))
    else {
        bail!("no diagnostic code `{id}`; `phd explain` lists them");
    };
    println!("{id}: {title}\n\n{why}\n\nFor example:\n\n    {example}");
    Ok(ExitCode::SUCCESS)
}

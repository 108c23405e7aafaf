//! `phd explain CODE`: what a diagnostic code means, why, and an example,
//! from the one table (the compiler's codes E… and the Movemaster
//! backend's M…); a retired id names the code that replaced it.

use anyhow::Result;
use phd::pipeline::coded::bad_argument;
use phd_compiler::diagnostics::{retired, Code, CODES, RETIRED};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// A diagnostic code, e.g. E0302 or M0003; without one, lists all codes.
    code: Option<String>,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let Some(id) = &args.code else {
        for c in CODES {
            println!("{}  {}", c.id, c.title);
        }
        println!("\nretired (never reused):");
        for r in RETIRED {
            println!("{}  now {}: {}", r.id, r.now.id(), r.title);
        }
        return Ok(ExitCode::SUCCESS);
    };
    if let Some(r) = retired(id) {
        println!(
            "{}: retired ({}); reported as {} now\n",
            r.id,
            r.title,
            r.now.id()
        );
        return explain(r.now);
    }
    let Some(code) = Code::from_id(id) else {
        return Err(bad_argument(
            "CODE",
            format!("no diagnostic code `{id}`; `phd explain` lists them"),
        ));
    };
    explain(code)
}

fn explain(code: Code) -> Result<ExitCode> {
    let c = code.info();
    println!(
        "{}: {}\n\n{}\n\nFor example:\n\n    {}",
        c.id, c.title, c.why, c.example
    );
    Ok(ExitCode::SUCCESS)
}

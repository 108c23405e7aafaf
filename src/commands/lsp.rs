//! `phd lsp`: the language server (phd::lsp) on standard input and output.

use anyhow::Result;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Accepted for editors that pass it; stdio is the only transport.
    #[arg(long)]
    stdio: bool,
}

pub fn run(_args: &Args) -> Result<ExitCode> {
    let (connection, io) = lsp_server::Connection::stdio();
    phd::lsp::serve(&connection)?;
    drop(connection);
    io.join()?;
    Ok(ExitCode::SUCCESS)
}

//! Writing outputs: atomically (a crash never leaves a half-written file).

use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;

/// Writes to a temporary file beside `path`, then renames it over `path`,
/// so a crash never leaves a half-written script.
pub fn write_atomically(path: &Path, contents: &str) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut tmp = tempfile::NamedTempFile::new_in(dir)
        .with_context(|| format!("creating a file in {}", dir.display()))?;
    tmp.write_all(contents.as_bytes())?;
    tmp.as_file().sync_all()?;
    if let Ok(meta) = std::fs::metadata(path) {
        // Keep the original file's permissions.
        let _ = std::fs::set_permissions(tmp.path(), meta.permissions());
    }
    tmp.persist(path)
        .with_context(|| format!("replacing {}", path.display()))?;
    Ok(())
}

/// Writes `contents` to `path`, or to standard output for `-`.
pub fn write_or_stdout(path: &Path, contents: &str) -> Result<()> {
    if path.as_os_str() == "-" {
        print!("{contents}");
        Ok(())
    } else {
        write_atomically(path, contents)
    }
}

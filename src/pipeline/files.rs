//! Writing outputs safely, for every command: atomically (a temporary file
//! beside the target, then a rename, so a crash never leaves half a file),
//! never through a symbolic link, never over a file the command read,
//! never over an existing file or into a used folder without `--force`,
//! and with the permissions the umask gives a new file (an existing file
//! replaced keeps its own). A character device or a named pipe
//! (`/dev/null`, a FIFO) is written into, never replaced: a rename over
//! it would put a regular file where the device was.

use super::coded::{fail, Coded};
use anyhow::Result;
use phd_compiler::diagnostics::Code;
use std::io::Write;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};

/// What an output may replace.
#[derive(Debug, Clone, Default)]
pub struct Overwrite {
    /// `--force`: an existing regular file (or a used folder) may go.
    pub force: bool,
    /// Files the command reads: never replaced, `--force` or not.
    pub inputs: Vec<PathBuf>,
}

impl Overwrite {
    pub fn new(force: bool) -> Self {
        Overwrite {
            force,
            inputs: Vec::new(),
        }
    }

    /// Every file in `dir` (not recursive) counts as an input.
    pub fn reading_folder(mut self, dir: &Path) -> Self {
        if let Ok(entries) = std::fs::read_dir(dir) {
            self.inputs
                .extend(entries.flatten().map(|e| e.path()).filter(|p| p.is_file()));
        }
        self
    }

    pub fn reading(mut self, file: &Path) -> Self {
        self.inputs.push(file.to_owned());
        self
    }
}

fn same_file(a: &std::fs::Metadata, b: &Path) -> bool {
    std::fs::metadata(b).is_ok_and(|m| m.dev() == a.dev() && m.ino() == a.ino())
}

/// Refuses an output path the policy does not allow (call it before the
/// work, so a refusal costs nothing).
pub fn check_output(path: &Path, policy: &Overwrite) -> Result<()> {
    if path.as_os_str() == "-" {
        return Ok(());
    }
    let Ok(meta) = std::fs::symlink_metadata(path) else {
        return Ok(());
    };
    if meta.file_type().is_symlink() {
        return fail(
            Code::FileIsLink,
            path.display(),
            "a symbolic link: phd does not write through links (name the file itself)",
        );
    }
    if meta.is_dir() {
        return fail(Code::FileIsFolder, path.display(), "a folder, not a file");
    }
    if is_stream(&meta) {
        return Ok(());
    }
    if !meta.is_file() {
        return fail(
            Code::FileUnwritable,
            path.display(),
            "neither a regular file, a character device nor a named pipe",
        );
    }
    if policy.inputs.iter().any(|input| same_file(&meta, input)) {
        return fail(
            Code::FileIsInput,
            path.display(),
            "an input of this command: refusing to write over it",
        );
    }
    if !policy.force {
        return fail(
            Code::FileExists,
            path.display(),
            "exists: pass --force to replace it",
        );
    }
    Ok(())
}

/// Refuses a non-empty output folder without `force`.
pub fn check_output_folder(dir: &Path, force: bool) -> Result<()> {
    if std::fs::symlink_metadata(dir).is_ok_and(|m| m.file_type().is_symlink()) {
        return fail(
            Code::FileIsLink,
            dir.display(),
            "a symbolic link: name the folder itself",
        );
    }
    let used = std::fs::read_dir(dir).is_ok_and(|mut entries| entries.next().is_some());
    if used && !force {
        return fail(
            Code::FolderNotEmpty,
            dir.display(),
            "not empty: pass --force to write into it",
        );
    }
    Ok(())
}

/// [`check_output`], then [`write_atomically`].
pub fn write_output(path: &Path, contents: &str, policy: &Overwrite) -> Result<()> {
    check_output(path, policy)?;
    write_or_stdout(path, contents)
}

/// Writes to a temporary file beside `path`, then renames it over `path`,
/// so a crash never leaves a half-written file. A new file gets mode 0666
/// less the umask (the temporary file is opened with it); a replaced one
/// keeps its permissions.
pub fn write_atomically(path: &Path, contents: &str) -> Result<()> {
    if std::fs::metadata(path).is_ok_and(|m| is_stream(&m)) {
        return write_into_stream(path, contents);
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    // The system's reason alone: the temporary file's random name would
    // only confuse.
    let unwritable = |e: std::io::Error| {
        let reason = match (e.raw_os_error(), e.kind()) {
            (Some(n), _) => std::io::Error::from_raw_os_error(n).to_string(),
            (None, std::io::ErrorKind::NotFound) => format!("no folder {}", dir.display()),
            (None, kind) => kind.to_string(),
        };
        Coded::at(
            Code::FileUnwritable,
            path,
            format!("cannot be written: {reason}"),
        )
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".phd-")
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(dir)
        .map_err(unwritable)?;
    tmp.write_all(contents.as_bytes()).map_err(unwritable)?;
    tmp.as_file().sync_all().map_err(unwritable)?;
    if let Ok(meta) = std::fs::metadata(path) {
        // Keep the original file's permissions and owner (the owner only
        // where the user may give it: root, or the user's own group).
        let _ = std::fs::set_permissions(tmp.path(), meta.permissions());
        let _ = std::os::unix::fs::fchown(tmp.as_file(), Some(meta.uid()), Some(meta.gid()));
    }
    tmp.persist(path).map_err(|e| unwritable(e.error))?;
    Ok(())
}

/// A character device or a named pipe: what is written goes through it,
/// nothing is stored in its place.
fn is_stream(meta: &std::fs::Metadata) -> bool {
    let kind = meta.file_type();
    kind.is_char_device() || kind.is_fifo()
}

/// Writes into a device or pipe as it is (no temporary file, no rename).
fn write_into_stream(path: &Path, contents: &str) -> Result<()> {
    write_in_place(path, contents, false)
}

/// Opens `path` for writing and writes `contents`; a `file` is cut to
/// them first and synced after (a device or pipe is neither).
fn write_in_place(path: &Path, contents: &str, file: bool) -> Result<()> {
    let unwritable = |e: std::io::Error| {
        Coded::at(
            Code::FileUnwritable,
            path,
            format!("cannot be written: {e}"),
        )
    };
    let mut out = std::fs::OpenOptions::new()
        .write(true)
        .truncate(file)
        .open(path)
        .map_err(unwritable)?;
    out.write_all(contents.as_bytes()).map_err(unwritable)?;
    if file {
        out.sync_all().map_err(unwritable)?;
    }
    Ok(())
}

/// Rewrites an existing file: atomically ([`write_atomically`], keeping its
/// mode and owner) unless other names link to it, in place then (the inode
/// stays, so every hard link sees the new text, and its mode and owner are
/// its own; a crash mid-write can leave it cut short: the price of the
/// links).
pub fn rewrite(path: &Path, contents: &str) -> Result<()> {
    let linked = std::fs::metadata(path).is_ok_and(|m| m.nlink() > 1);
    if !linked {
        return write_atomically(path, contents);
    }
    write_in_place(path, contents, true)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_rule_refuses_what_it_must_and_no_more() {
        let dir = tempfile::tempdir().expect("tempdir");
        let file = dir.path().join("task.phd");
        let input = dir.path().join("demo_00.csv");
        std::fs::write(&input, "t\n").expect("write");
        let policy = Overwrite::new(false).reading(&input);
        // A new file: written.
        write_output(&file, "a", &policy).expect("new file");
        // An existing one: refused without --force, replaced with it.
        let e = write_output(&file, "b", &policy).expect_err("exists");
        assert!(e.to_string().contains("--force"), "{e}");
        assert!(e.to_string().starts_with("error[F0001]"), "{e}");
        assert_eq!(std::fs::read_to_string(&file).expect("read"), "a");
        write_output(&file, "b", &Overwrite::new(true)).expect("forced");
        assert_eq!(std::fs::read_to_string(&file).expect("read"), "b");
        // An input: refused even with --force, also through a hard link.
        let forced = Overwrite::new(true).reading(&input);
        assert!(write_output(&input, "x", &forced).is_err());
        let hard = dir.path().join("hard.csv");
        std::fs::hard_link(&input, &hard).expect("hard link");
        assert!(write_output(&hard, "x", &forced).is_err());
        assert_eq!(std::fs::read_to_string(&input).expect("read"), "t\n");
        // A symbolic link: refused, the target untouched.
        let link = dir.path().join("link.phd");
        std::os::unix::fs::symlink(&file, &link).expect("symlink");
        let e = write_output(&link, "c", &Overwrite::new(true)).expect_err("link");
        assert!(e.to_string().contains("symbolic link"), "{e}");
        assert_eq!(std::fs::read_to_string(&file).expect("read"), "b");
        // A used folder: refused without --force.
        assert!(check_output_folder(dir.path(), false).is_err());
        check_output_folder(dir.path(), true).expect("forced");
        check_output_folder(&dir.path().join("new"), false).expect("a new folder");
    }

    #[test]
    fn a_named_pipe_is_written_into_and_stays_a_pipe() {
        let dir = tempfile::tempdir().expect("tempdir");
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .expect("mkfifo runs");
        assert!(made.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read_to_string(fifo).expect("read the pipe"))
        };
        // No --force: a pipe is not a file that could be lost.
        write_output(&fifo, "through", &Overwrite::new(false)).expect("write into the pipe");
        // The kind first: had a file been renamed over the pipe, the reader
        // would wait for a writer forever.
        let kind = std::fs::symlink_metadata(&fifo).expect("meta").file_type();
        assert!(kind.is_fifo(), "the pipe was replaced by {kind:?}");
        assert_eq!(reader.join().expect("reader"), "through");
    }

    #[test]
    fn a_new_file_gets_the_umask_mode_and_a_replaced_one_keeps_its_own() {
        let dir = tempfile::tempdir().expect("tempdir");
        let file = dir.path().join("out.txt");
        write_atomically(&file, "a").expect("write");
        // What the umask gives a new file: compare with one std creates.
        let probe = dir.path().join("probe");
        std::fs::write(&probe, "").expect("probe");
        let mode = |p: &Path| std::fs::metadata(p).expect("meta").permissions().mode() & 0o777;
        assert_eq!(mode(&file), mode(&probe));
        std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o640)).expect("chmod");
        write_atomically(&file, "b").expect("rewrite");
        assert_eq!(mode(&file), 0o640);
    }
}

//! Outputs never destroy files: each rule of `pipeline::files` through the
//! commands that write. `analyze`, `build`, `report` and `demonstrate`
//! refuse an existing file or a used folder without `--force` and a file
//! they read even with it; `fmt` skips read-only files (and goes on with
//! the rest of the list), formats a symbolic link's target and keeps the
//! mode.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn phd(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_phd"))
        .args(args)
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("phd runs")
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// A copy of the shipped 2D demonstrations, so refusals are tested on
/// files this test owns.
fn demos(tmp: &Path) -> PathBuf {
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/demos/obstacles2d");
    let to = tmp.join("demos");
    std::fs::create_dir(&to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("demos") {
        let p = e.expect("entry").path();
        std::fs::copy(&p, to.join(p.file_name().expect("name"))).expect("copy");
    }
    to
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn analyze_refuses_existing_outputs_and_never_writes_over_an_input() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let d = demos(tmp.path());
    let out = tmp.path().join("task.phd");
    std::fs::write(&out, "// hand-edited\n").expect("write");
    let o = phd(&["analyze", s(&d), "-o", s(&out)]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&out).expect("read"),
        "// hand-edited\n"
    );
    let o = phd(&["analyze", s(&d), "-o", s(&out), "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&out)
        .expect("read")
        .contains("task "));
    // Inputs: refused even with --force, unchanged.
    let csv = std::fs::read_dir(&d)
        .expect("demos")
        .map(|e| e.expect("entry").path())
        .find(|p| p.extension().is_some_and(|x| x == "csv"))
        .expect("a csv");
    let before = std::fs::read(&csv).expect("read");
    let o = phd(&["analyze", s(&d), "-o", s(&csv), "--force"]);
    assert!(stderr(&o).contains("input"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&csv).expect("read"), before);
    let other = tmp.path().join("other.phd");
    let o = phd(&[
        "analyze",
        s(&d),
        "-o",
        s(&other),
        "--json",
        s(&csv),
        "--force",
    ]);
    assert!(!o.status.success());
    assert!(!other.exists(), "refused before any output is written");
    // A symbolic link as the output: refused, its target untouched.
    let link = tmp.path().join("link.phd");
    std::os::unix::fs::symlink(&out, &link).expect("symlink");
    let o = phd(&["analyze", s(&d), "-o", s(&link), "--force"]);
    assert!(stderr(&o).contains("symbolic link"), "{}", stderr(&o));
}

#[test]
fn build_never_writes_over_its_script_and_demonstrate_not_into_a_used_folder() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let script = tmp.path().join("corner.phd");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tasks/corner.phd"),
        &script,
    )
    .expect("copy");
    let before = std::fs::read(&script).expect("read");
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("targets/robots/rv_m1.urdf");
    let o = phd(&[
        "build",
        s(&script),
        "--target",
        "movemaster",
        "--robot",
        s(&urdf),
        "-o",
        s(&script),
        "--force",
    ]);
    assert!(stderr(&o).contains("input"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&script).expect("read"), before);

    let used = tmp.path().join("used");
    std::fs::create_dir(&used).expect("mkdir");
    std::fs::write(used.join("world.toml"), "# another world\n").expect("write");
    let o = phd(&[
        "demonstrate",
        "--world",
        "obstacles2d",
        "--count",
        "1",
        "--out",
        s(&used),
    ]);
    assert!(stderr(&o).contains("not empty"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(used.join("world.toml")).expect("read"),
        "# another world\n"
    );
}

#[test]
fn fmt_skips_read_only_files_formats_through_links_keeps_the_mode_and_reports_each() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let messy = "task t {\n      guarded a {   move along [0,0,1]\n  until time >= 1 s }\n}\n";
    let read_only = tmp.path().join("ro.phd");
    let target = tmp.path().join("target.phd");
    let link = tmp.path().join("link.phd");
    let missing = tmp.path().join("missing.phd");
    let plain = tmp.path().join("plain.phd");
    for p in [&read_only, &target, &plain] {
        std::fs::write(p, messy).expect("write");
    }
    std::fs::set_permissions(&read_only, std::fs::Permissions::from_mode(0o444)).expect("chmod");
    std::fs::set_permissions(&plain, std::fs::Permissions::from_mode(0o640)).expect("chmod");
    std::os::unix::fs::symlink(&target, &link).expect("symlink");
    let o = phd(&["fmt", s(&read_only), s(&missing), s(&link), s(&plain)]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("read-only"), "{err}");
    assert!(err.contains("missing.phd"), "{err}");
    // The read-only file is as it was; the others after it were formatted.
    assert_eq!(std::fs::read_to_string(&read_only).expect("read"), messy);
    let formatted = std::fs::read_to_string(&target).expect("read");
    assert_ne!(formatted, messy);
    assert!(std::fs::symlink_metadata(&link)
        .expect("link")
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read_to_string(&plain).expect("read"), formatted);
    let mode = std::fs::metadata(&plain)
        .expect("meta")
        .permissions()
        .mode()
        & 0o777;
    assert_eq!(mode, 0o640);
}

#[test]
fn fmt_keeps_hard_links_and_the_owner() {
    use std::os::unix::fs::MetadataExt;
    let tmp = tempfile::tempdir().expect("tempdir");
    let messy = "task t {\n      guarded a {   move along [0,0,1]\n  until time >= 1 s }\n}\n";
    let file = tmp.path().join("a.phd");
    let other_name = tmp.path().join("b.phd");
    std::fs::write(&file, messy).expect("write");
    std::fs::hard_link(&file, &other_name).expect("hard link");
    let owned = tmp.path().join("owned.phd");
    std::fs::write(&owned, messy).expect("write");
    // Another owner than the one running phd, where the test may give one
    // (as root): the rewrite must not take the file over.
    let chowned = std::os::unix::fs::chown(&owned, Some(4321), Some(4321)).is_ok();
    let ino = std::fs::metadata(&file).expect("meta").ino();
    let o = phd(&["fmt", s(&file), s(&owned)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let formatted = std::fs::read_to_string(&file).expect("read");
    assert_ne!(formatted, messy);
    // One inode, two names, both formatted.
    assert_eq!(std::fs::metadata(&file).expect("meta").ino(), ino);
    assert_eq!(std::fs::metadata(&other_name).expect("meta").ino(), ino);
    assert_eq!(
        std::fs::read_to_string(&other_name).expect("read"),
        formatted
    );
    assert_eq!(std::fs::metadata(&file).expect("meta").nlink(), 2);
    assert_eq!(std::fs::read_to_string(&owned).expect("read"), formatted);
    if chowned {
        let m = std::fs::metadata(&owned).expect("meta");
        assert_eq!((m.uid(), m.gid()), (4321, 4321));
    }
}

#[test]
fn report_refuses_an_existing_page_and_its_input_and_build_an_existing_file_or_link() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let json = tmp.path().join("eval.json");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("eval/results/obstacles2d.json"),
        &json,
    )
    .expect("copy");
    let page = tmp.path().join("page.html");
    std::fs::write(&page, "kept").expect("write");
    let o = phd(&["report", "--eval", s(&json), "--out", s(&page)]);
    assert!(stderr(&o).starts_with("error[F0001]"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&page).expect("read"), "kept");
    let before = std::fs::read(&json).expect("read");
    let o = phd(&["report", "--eval", s(&json), "--out", s(&json), "--force"]);
    assert!(stderr(&o).starts_with("error[F0002]"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&json).expect("read"), before);
    let o = phd(&["report", "--eval", s(&json), "--out", s(&page), "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&page)
        .expect("read")
        .contains("<html"));

    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tasks/obstacles2d.phd");
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("targets/robots/rv_m1.urdf");
    let out = tmp.path().join("task.mvm");
    std::fs::write(&out, "kept").expect("write");
    let build = |out: &Path| {
        phd(&[
            "build",
            s(&script),
            "--target",
            "movemaster",
            "--robot",
            s(&urdf),
            "-o",
            s(out),
        ])
    };
    let o = build(&out);
    assert!(stderr(&o).starts_with("error[F0001]"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&out).expect("read"), "kept");
    let link = tmp.path().join("link.mvm");
    std::os::unix::fs::symlink(&out, &link).expect("symlink");
    let o = build(&link);
    assert!(stderr(&o).starts_with("error[F0003]"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&out).expect("read"), "kept");
}

/// The mode of a new output is 0666 less the umask, whatever the umask
/// (the shell sets it for the one command), and no temporary file stays.
#[test]
fn new_outputs_respect_the_umask_and_leave_no_temporary_file() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let d = demos(tmp.path());
    for (umask, mode) in [("022", 0o644), ("027", 0o640), ("077", 0o600)] {
        let out = tmp.path().join(format!("task_{umask}.phd"));
        let line = format!(
            "umask {umask}; exec '{}' analyze '{}' -o '{}'",
            env!("CARGO_BIN_EXE_phd"),
            s(&d),
            s(&out)
        );
        let o = Command::new("sh")
            .args(["-c", &line])
            .env("LCM_DEFAULT_URL", "memq://")
            .output()
            .expect("sh runs");
        assert!(o.status.success(), "{}", stderr(&o));
        let got = std::fs::metadata(&out).expect("meta").permissions().mode() & 0o777;
        assert_eq!(got, mode, "umask {umask}");
    }
    let left: Vec<_> = std::fs::read_dir(tmp.path())
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".phd-"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn scene_refuses_an_existing_file_and_never_writes_over_the_urdf_or_world() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let urdf = tmp.path().join("iiwa.urdf");
    let shipped =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("runtime/peers/models/kuka_iiwa_primitive.urdf");
    std::fs::copy(&shipped, &urdf).expect("copy");
    let world = tmp.path().join("world.toml");
    let shipped_world =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/worlds/lid_on_box.toml");
    std::fs::copy(&shipped_world, &world).expect("copy world");
    let out = tmp.path().join("scene.json");
    std::fs::write(&out, "{}\n").expect("write");
    let scene = |out: &Path, force: bool| {
        let mut a = vec![
            "scene",
            "--world",
            s(&world),
            "--robot",
            s(&urdf),
            "--out",
            s(out),
        ];
        if force {
            a.push("--force");
        }
        phd(&a)
    };
    let o = scene(&out, false);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).starts_with("error[F0001]"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&out).expect("read"), "{}\n");
    for input in [&urdf, &world] {
        let before = std::fs::read(input).expect("read");
        let o = scene(input, true);
        assert!(stderr(&o).starts_with("error[F0002]"), "{}", stderr(&o));
        assert_eq!(std::fs::read(input).expect("read"), before);
    }
    let o = scene(&out, true);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("read")).expect("JSON");
    assert_eq!(json["pieces"].as_array().map(Vec::len), Some(2), "{json}");
}

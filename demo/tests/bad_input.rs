//! Every bad demonstration file under tests/cases/ must give the coded error
//! its name starts with (D0001…), naming the file and the line; the rendered
//! error is snapshotted beside the input.

use phd_demo::read_csv;
use std::fs;
use std::path::Path;

#[test]
fn every_bad_case_gives_its_code() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases");
    let mut names: Vec<_> = fs::read_dir(&dir)
        .expect("tests/cases exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    names.sort();
    assert!(names.len() >= 8, "expected a case per code");
    for path in names {
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        let text = fs::read_to_string(&path).expect("case readable");
        let file = format!("cases/{stem}.csv");
        let err = match read_csv(&text, &file) {
            Ok(_) => panic!("{file} was accepted"),
            Err(e) => e,
        };
        let expected_code = &stem[..5];
        assert_eq!(err.code.code(), expected_code, "{file}: {err}");
        assert_eq!(err.file, file);
        insta::assert_snapshot!(stem.clone(), format!("{text}\n---\n{err}"));
    }
}

#[test]
fn reader_errors_from_a_reader_too() {
    let bytes: &[u8] = &[0xff, 0xfe, b'\n'];
    let err = phd_demo::read_csv_from(bytes, "bin.csv").expect_err("not UTF-8");
    assert_eq!(err.code.code(), "D0007");
}

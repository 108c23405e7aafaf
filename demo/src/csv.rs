//! The demonstration CSV format: `t,x,y,z,fx,fy,fz,grip` (s, mm, N, grip 0/1).
//!
//! Lines starting with `#` are comments; before the header, comments of the
//! form `# key: value` are metadata (the simulator writes `world`,
//! `tool_mass_kg`, `gravity_m_per_s2`, `force_frame` there so analysis can
//! remove the tool's weight). Columns may come in any order and extra columns
//! (orientation, for instance) are ignored. Numbers are written with Rust's
//! shortest round-trip `Display` of `f64`, so writing and reading is exact.

use crate::error::{DemoError, ErrorCode};
use crate::{Demonstration, Metadata, Sample};
use std::io::Read;

/// The columns every demonstration file must have.
pub const REQUIRED_COLUMNS: [&str; 8] = ["t", "x", "y", "z", "fx", "fy", "fz", "grip"];

/// A demonstration read from a file, with the file's metadata comments.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoFile {
    pub demonstration: Demonstration,
    /// `# key: value` comments before the header, parsed.
    pub metadata: Metadata,
}

/// Writes a demonstration as CSV, with `# key: value` metadata lines first.
pub fn write_csv(demo: &Demonstration, metadata: &[(&str, String)]) -> String {
    let mut out = String::with_capacity(64 * (demo.samples.len() + 4));
    for (key, value) in metadata {
        // One line per entry: a newline inside a value would end the comment.
        let value = value.replace(['\n', '\r'], " ");
        out.push_str(&format!("# {key}: {value}\n"));
    }
    out.push_str(&REQUIRED_COLUMNS.join(","));
    out.push('\n');
    for s in &demo.samples {
        let [x, y, z] = s.position_mm;
        let [fx, fy, fz] = s.force_n;
        let grip = u8::from(s.grip_closed);
        out.push_str(&format!("{},{x},{y},{z},{fx},{fy},{fz},{grip}\n", s.t_s));
    }
    out
}

/// Reads a demonstration from a reader; `file` names it in errors and its
/// stem becomes the demonstration's name.
pub fn read_csv_from<R: Read>(mut reader: R, file: &str) -> Result<DemoFile, DemoError> {
    let mut text = String::new();
    reader.read_to_string(&mut text).map_err(|e| DemoError {
        code: ErrorCode::Unreadable,
        file: file.to_string(),
        line: 0,
        message: format!("cannot read the file: {e}"),
    })?;
    read_csv(&text, file)
}

/// Reads a demonstration from CSV text; `file` names it in errors and its
/// stem becomes the demonstration's name.
pub fn read_csv(text: &str, file: &str) -> Result<DemoFile, DemoError> {
    let err = |line| {
        move |(code, message): (ErrorCode, String)| DemoError {
            code,
            file: file.to_string(),
            line,
            message,
        }
    };
    let mut metadata = Metadata::default();
    let mut columns: Option<([usize; 8], usize)> = None;
    let mut samples: Vec<Sample> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(comment) = line.strip_prefix('#') {
            if columns.is_none() {
                if let Some((key, value)) = comment.split_once(':') {
                    metadata
                        .insert(key.trim(), value.trim())
                        .map_err(err(line_no))?;
                }
            }
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let Some((cols, width)) = columns else {
            columns = Some((parse_header(&cells).map_err(err(line_no))?, cells.len()));
            continue;
        };
        let sample = parse_sample(&cells, &cols, width).map_err(err(line_no))?;
        if let Some(last) = samples.last() {
            if sample.t_s <= last.t_s {
                return Err(err(line_no)((
                    ErrorCode::TimeNotIncreasing,
                    format!(
                        "time {} s does not increase (previous {} s)",
                        sample.t_s, last.t_s
                    ),
                )));
            }
        }
        samples.push(sample);
    }
    if columns.is_none() {
        return Err(err(0)((
            ErrorCode::MissingColumn,
            format!("no header line: expected `{}`", REQUIRED_COLUMNS.join(",")),
        )));
    }
    Ok(DemoFile {
        demonstration: Demonstration {
            name: file_stem(file),
            samples,
        },
        metadata,
    })
}

/// One sample line's cells, `cols` the header's column indices and
/// `width` its number of cells.
fn parse_sample(
    cells: &[&str],
    cols: &[usize; 8],
    width: usize,
) -> Result<Sample, (ErrorCode, String)> {
    if cells.len() < width {
        return Err((
            ErrorCode::TruncatedLine,
            format!(
                "truncated line: {} cells, the header has {width}",
                cells.len()
            ),
        ));
    }
    if cells.len() > width {
        return Err((
            ErrorCode::ExtraCells,
            format!("{} cells, the header has {width}", cells.len()),
        ));
    }
    let mut values = [0.0; 7];
    for (k, value) in values.iter_mut().enumerate() {
        let cell = cells[cols[k]];
        let name = REQUIRED_COLUMNS[k];
        *value = cell.parse::<f64>().map_err(|_| {
            (
                ErrorCode::NonNumericCell,
                format!("column `{name}`: `{cell}` is not a number"),
            )
        })?;
        if !value.is_finite() {
            return Err((
                ErrorCode::NotFinite,
                format!("column `{name}`: `{cell}` is not a finite number"),
            ));
        }
    }
    let grip_closed = match cells[cols[7]] {
        "0" => false,
        "1" => true,
        other => {
            return Err((
                ErrorCode::NonNumericCell,
                format!("column `grip`: `{other}` is not 0 or 1"),
            ))
        }
    };
    Ok(Sample {
        t_s: values[0],
        position_mm: [values[1], values[2], values[3]],
        force_n: [values[4], values[5], values[6]],
        grip_closed,
    })
}

/// Maps each required column to its index in the header.
fn parse_header(cells: &[&str]) -> Result<[usize; 8], (ErrorCode, String)> {
    for (i, a) in cells.iter().enumerate() {
        if cells[..i].contains(a) {
            return Err((
                ErrorCode::DuplicateColumn,
                format!("the header names column `{a}` twice"),
            ));
        }
    }
    let mut cols = [0; 8];
    for (k, name) in REQUIRED_COLUMNS.iter().enumerate() {
        cols[k] = cells.iter().position(|c| c == name).ok_or_else(|| {
            (
                ErrorCode::MissingColumn,
                format!(
                    "missing column `{name}` (the header must name {})",
                    REQUIRED_COLUMNS.join(",")
                ),
            )
        })?;
    }
    Ok(cols)
}

fn file_stem(file: &str) -> String {
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    match base.rsplit_once('.') {
        Some((stem, _)) if !stem.is_empty() => stem.to_string(),
        _ => base.to_string(),
    }
}

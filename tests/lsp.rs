//! `phd lsp` end to end: a client that speaks JSON-RPC with LSP's
//! Content-Length framing over the server's stdin and stdout, as an editor
//! does. Open a script, get its diagnostics, edit, get the new ones,
//! hover, format, symbols, definition, and apply a code action. Prints the
//! keystroke-to-diagnostics time on the largest example.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;
use std::process::{ChildStdin, ChildStdout, Command, Stdio};
use std::time::Instant;

struct Client {
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
    next_id: i64,
}

impl Client {
    fn send(&mut self, message: &Value) {
        let body = serde_json::to_string(message).expect("json");
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).expect("write");
        self.stdin.flush().expect("flush");
    }

    fn receive(&mut self) -> Value {
        let mut length = 0;
        loop {
            let mut line = String::new();
            self.stdout.read_line(&mut line).expect("header");
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some(n) = line.strip_prefix("Content-Length: ") {
                length = n.parse().expect("length");
            }
        }
        let mut body = vec![0; length];
        self.stdout.read_exact(&mut body).expect("body");
        serde_json::from_slice(&body).expect("a JSON message")
    }

    fn request(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        self.send(&json!({ "jsonrpc": "2.0", "id": id, "method": method, "params": params }));
        loop {
            let m = self.receive();
            if m["id"] == id {
                return m["result"].clone();
            }
        }
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(&json!({ "jsonrpc": "2.0", "method": method, "params": params }));
    }

    fn diagnostics(&mut self) -> Vec<Value> {
        loop {
            let m = self.receive();
            if m["method"] == "textDocument/publishDiagnostics" {
                return m["params"]["diagnostics"]
                    .as_array()
                    .cloned()
                    .unwrap_or_default();
            }
        }
    }
}

const URI: &str = "file:///work/corner.phd";

/// The codes of the errors (the RV-M1 the script names adds an E0402
/// warning on corner.phd, as `phd check --robot` does).
fn codes(d: &[Value]) -> Vec<String> {
    d.iter()
        .filter(|d| d["severity"] == 1)
        .map(|d| d["code"].as_str().unwrap_or("").to_string())
        .collect()
}

#[test]
fn an_editor_session() {
    let corner = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tasks/corner.phd"),
    )
    .expect("corner.phd");
    let mut child = Command::new(env!("CARGO_BIN_EXE_phd"))
        .arg("lsp")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("phd lsp");
    let mut c = Client {
        stdin: child.stdin.take().expect("stdin"),
        stdout: BufReader::new(child.stdout.take().expect("stdout")),
        next_id: 0,
    };
    let init = c.request(
        "initialize",
        json!({ "processId": null, "rootUri": null, "capabilities": {} }),
    );
    assert_eq!(init["capabilities"]["hoverProvider"], true);
    c.notify("initialized", json!({}));

    let bad = corner.replacen("force 8.9 N along normal", "force 30 N along normal", 1);
    c.notify(
        "textDocument/didOpen",
        json!({ "textDocument": { "uri": URI, "languageId": "phd", "version": 1, "text": bad } }),
    );
    let d = c.diagnostics();
    assert_eq!(codes(&d), ["E0309"]);
    let at = bad[..bad.find("30 N along").expect("edit")].lines().count() - 1;
    let e0309 = d.iter().find(|d| d["code"] == "E0309").expect("E0309");
    assert_eq!(e0309["range"]["start"]["line"], at);

    // Keystrokes: each change is answered with the diagnostics of the new text.
    let mut times = Vec::new();
    for version in 2..22 {
        let text = if version % 2 == 0 {
            corner.clone()
        } else {
            bad.clone()
        };
        let t = Instant::now();
        c.notify("textDocument/didChange", json!({ "textDocument": { "uri": URI, "version": version }, "contentChanges": [{ "text": text }] }));
        let d = c.diagnostics();
        times.push(t.elapsed().as_secs_f64() * 1e3);
        assert_eq!(codes(&d).is_empty(), version % 2 == 0, "{d:?}");
    }
    times.sort_by(f64::total_cmp);
    eprintln!(
        "keystroke to diagnostics on corner.phd ({} lines): median {:.2} ms, max {:.2} ms over {} changes",
        corner.lines().count(),
        times[times.len() / 2],
        times[times.len() - 1],
        times.len()
    );

    // Hover inside along_corner: its evidence and eq. 3.33 with the numbers.
    let line = corner[..corner.find("stiffness across <= 0.64").expect("line")]
        .lines()
        .count();
    let hover = c.request(
        "textDocument/hover",
        json!({ "textDocument": { "uri": URI }, "position": { "line": line, "character": 8 } }),
    );
    let md = hover["contents"]["value"].as_str().unwrap_or_default();
    assert!(
        md.contains("along_corner") && md.contains("misalignment 6 deg"),
        "{md}"
    );
    assert!(md.contains("(eq. 3.33)"), "{md}");

    let symbols = c.request(
        "textDocument/documentSymbol",
        json!({ "textDocument": { "uri": URI } }),
    );
    let names: Vec<&str> = symbols
        .as_array()
        .expect("symbols")
        .iter()
        .filter_map(|s| s["name"].as_str())
        .collect();
    assert_eq!(
        names,
        [
            "approach",
            "down_slope",
            "along_corner",
            "along_wall",
            "across_floor",
            "to_stop"
        ]
    );

    // Definition of a subtask named in a comment.
    let with_ref = corner.replacen("// State 6:", "// State 6 (after across_floor):", 1);
    c.notify("textDocument/didChange", json!({ "textDocument": { "uri": URI, "version": 30 }, "contentChanges": [{ "text": with_ref }] }));
    c.diagnostics();
    let at = with_ref.find("after across_floor").expect("ref") + "after ".len() + 2;
    let l = with_ref[..at].lines().count() - 1;
    let col = at - with_ref[..at].rfind('\n').map_or(0, |i| i + 1);
    let def = c.request(
        "textDocument/definition",
        json!({ "textDocument": { "uri": URI }, "position": { "line": l, "character": col } }),
    );
    let target = with_ref.find("guarded across_floor").expect("def");
    assert_eq!(
        def["range"]["start"]["line"],
        with_ref[..target].lines().count() - 1
    );

    // Formatting a messy buffer gives the canonical text.
    let messy = corner.replacen("  robot rv_m1", "      robot    rv_m1", 1);
    c.notify("textDocument/didChange", json!({ "textDocument": { "uri": URI, "version": 31 }, "contentChanges": [{ "text": messy }] }));
    c.diagnostics();
    let edits = c.request("textDocument/formatting", json!({ "textDocument": { "uri": URI }, "options": { "tabSize": 2, "insertSpaces": true } }));
    assert_eq!(edits[0]["newText"].as_str(), Some(corner.as_str()));

    // A code action normalises a direction; applying it clears the diagnostic.
    let long = corner.replacen("[0, 1, 0] > 6.2 N", "[0, 2, 0] > 6.2 N", 1);
    c.notify("textDocument/didChange", json!({ "textDocument": { "uri": URI, "version": 32 }, "contentChanges": [{ "text": long }] }));
    let d: Vec<Value> = c
        .diagnostics()
        .into_iter()
        .filter(|d| d["code"] == "E0301")
        .collect();
    assert_eq!(codes(&d), ["E0301"]);
    // Actions are offered where the diagnostic is, not elsewhere.
    let elsewhere = c.request("textDocument/codeAction", json!({ "textDocument": { "uri": URI }, "range": { "start": { "line": 0, "character": 0 }, "end": { "line": 0, "character": 0 } }, "context": { "diagnostics": [] } }));
    assert_eq!(elsewhere, json!([]));
    let actions = c.request("textDocument/codeAction", json!({ "textDocument": { "uri": URI }, "range": d[0]["range"], "context": { "diagnostics": [d[0]] } }));
    let edit = &actions[0]["edit"]["changes"][URI][0];
    assert_eq!(edit["newText"], "[0, 1, 0]");
    let start = &edit["range"]["start"];
    let line_start: usize = long
        .split_inclusive('\n')
        .take(start["line"].as_u64().expect("line") as usize)
        .map(str::len)
        .sum();
    let from = line_start + start["character"].as_u64().expect("col") as usize;
    let fixed = format!(
        "{}[0, 1, 0]{}",
        &long[..from],
        &long[from + "[0, 2, 0]".len()..]
    );
    assert_eq!(fixed, corner, "the edit replaces exactly the vector");
    c.notify("textDocument/didChange", json!({ "textDocument": { "uri": URI, "version": 33 }, "contentChanges": [{ "text": fixed }] }));
    assert!(codes(&c.diagnostics()).is_empty());

    c.request("shutdown", Value::Null);
    c.notify("exit", Value::Null);
    assert!(child.wait().expect("exit").success());
}

//! `phd lsp`: a language server for `.phd` scripts over one connection
//! (standard input and output for editors). Full-text sync; on open and
//! on every change the script is checked (the robot-free checks, the
//! evidence and the supervise envelope) and its diagnostics published.
//! Formatting is `phd fmt`; hover on a subtask shows its evidence and the
//! stiffness bounds it implies with the thesis equation; document symbols
//! are the subtasks; go to definition jumps from a subtask name (in a
//! comment, a diagnostic) to its `guarded`; a code action normalises a
//! direction that is not a unit vector (E0301).

use lsp_server::{Connection, Message, Notification, Request, RequestId, Response};
use phd_compiler::diagnostics::{Code, Diagnostic, Severity};
use phd_compiler::syntax::ast::{File, SubtaskItem, TaskItem};
use phd_compiler::Span;
use serde_json::{json, Value};
use std::collections::HashMap;

/// What the server announces in `initialize`.
pub fn capabilities() -> Value {
    json!({
        "textDocumentSync": 1,
        "documentFormattingProvider": true,
        "hoverProvider": true,
        "documentSymbolProvider": true,
        "definitionProvider": true,
        "codeActionProvider": true,
    })
}

/// Serves one client until it asks to shut down.
pub fn serve(connection: &Connection) -> anyhow::Result<()> {
    connection.initialize(capabilities())?;
    let mut docs: HashMap<String, String> = HashMap::new();
    for message in &connection.receiver {
        match message {
            Message::Request(req) => {
                if connection.handle_shutdown(&req)? {
                    return Ok(());
                }
                let result = request(&docs, &req);
                connection
                    .sender
                    .send(Message::Response(Response::new_ok(req.id.clone(), result)))?;
            }
            Message::Notification(n) => {
                if let Some((uri, text)) = changed(&n) {
                    let published = publish(&uri, &text);
                    docs.insert(uri, text);
                    connection.sender.send(Message::Notification(published))?;
                }
            }
            Message::Response(_) => {}
        }
    }
    Ok(())
}

/// The document a `didOpen` or `didChange` (full sync) leaves.
fn changed(n: &Notification) -> Option<(String, String)> {
    let doc = &n.params["textDocument"];
    let uri = doc["uri"].as_str()?.to_string();
    let text = match n.method.as_str() {
        "textDocument/didOpen" => doc["text"].as_str()?,
        "textDocument/didChange" => {
            n.params["contentChanges"].as_array()?.last()?["text"].as_str()?
        }
        _ => return None,
    };
    Some((uri, text.to_string()))
}

/// The checks an editor shows as you type.
pub fn diagnostics(text: &str) -> Vec<Diagnostic> {
    phd_compiler::check::check_all(text, &Default::default())
}

fn publish(uri: &str, text: &str) -> Notification {
    let items: Vec<Value> = diagnostics(text)
        .iter()
        .map(|d| {
            json!({
                "range": range(text, d.primary_span()),
                "severity": if d.severity == Severity::Error { 1 } else { 2 },
                "code": d.code.id(),
                "source": "phd",
                "message": match &d.help {
                    Some(h) => format!("{}\nhelp: {h}", d.message),
                    None => d.message.clone(),
                },
            })
        })
        .collect();
    Notification::new(
        "textDocument/publishDiagnostics".into(),
        json!({ "uri": uri, "diagnostics": items }),
    )
}

fn request(docs: &HashMap<String, String>, req: &Request) -> Value {
    let uri = req.params["textDocument"]["uri"]
        .as_str()
        .unwrap_or_default();
    let Some(text) = docs.get(uri) else {
        return Value::Null;
    };
    let at = || offset(text, &req.params["position"]);
    match req.method.as_str() {
        "textDocument/formatting" => formatting(text),
        "textDocument/documentSymbol" => symbols(text),
        "textDocument/hover" => hover(text, at()),
        "textDocument/definition" => definition(uri, text, at()),
        "textDocument/codeAction" => code_actions(uri, text),
        _ => Value::Null,
    }
}

/// An LSP position (0-based line, UTF-16 character) of a byte offset.
fn position(text: &str, offset: usize) -> Value {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    json!({
        "line": before.matches('\n').count(),
        "character": before[line_start..].encode_utf16().count(),
    })
}

fn range(text: &str, span: Span) -> Value {
    json!({ "start": position(text, span.start as usize), "end": position(text, span.end as usize) })
}

/// The byte offset of an LSP position.
fn offset(text: &str, p: &Value) -> usize {
    let line = p["line"].as_u64().unwrap_or(0) as usize;
    let character = p["character"].as_u64().unwrap_or(0) as usize;
    let start: usize = text.split_inclusive('\n').take(line).map(str::len).sum();
    let rest = &text[start.min(text.len())..];
    let mut units = 0;
    for (i, c) in rest.char_indices() {
        if units >= character || c == '\n' {
            return start + i;
        }
        units += c.len_utf16();
    }
    text.len()
}

fn formatting(text: &str) -> Value {
    let parsed = phd_compiler::parse(text);
    if phd_compiler::diagnostics::has_errors(&parsed.diagnostics) {
        return Value::Null;
    }
    let formatted = phd_compiler::printer::print(&parsed.file);
    if formatted == text {
        return json!([]);
    }
    json!([{ "range": range(text, Span::new(0..text.len())), "newText": formatted }])
}

fn guarded(file: &File) -> impl Iterator<Item = (&phd_compiler::syntax::ast::Guarded, Span)> {
    file.task
        .iter()
        .flat_map(|t| &t.body.items)
        .filter_map(|i| match &i.kind {
            TaskItem::Guarded(g) => Some((g, i.span)),
            _ => None,
        })
}

fn symbols(text: &str) -> Value {
    let parsed = phd_compiler::parse(text);
    let items: Vec<Value> = guarded(&parsed.file)
        .map(|(g, span)| {
            json!({
                "name": g.name.name,
                "detail": "guarded",
                "kind": 12, // Function: a subtask is a step of the task
                "range": range(text, span),
                "selectionRange": range(text, g.name.span),
            })
        })
        .collect();
    json!(items)
}

/// The word (identifier characters) around `at`.
fn word_at(text: &str, at: usize) -> &str {
    let is_word = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let at = at.min(text.len());
    let start = text[..at].rfind(|c: char| !is_word(c)).map_or(0, |i| i + 1);
    let end = text[at..]
        .find(|c: char| !is_word(c))
        .map_or(text.len(), |i| at + i);
    &text[start..end]
}

fn definition(uri: &str, text: &str, at: usize) -> Value {
    let word = word_at(text, at);
    let parsed = phd_compiler::parse(text);
    let name = guarded(&parsed.file)
        .find(|(g, _)| g.name.name == word)
        .map(|(g, _)| g.name.span);
    name.map_or(
        Value::Null,
        |span| json!({ "uri": uri, "range": range(text, span) }),
    )
}

/// The subtask at `at`: its evidence, and the stiffness bounds the thesis
/// derives from it (eq. 3.26/3.29 on one surface, 3.33 on an edge).
fn hover(text: &str, at: usize) -> Value {
    let parsed = phd_compiler::parse(text);
    let Some((g, span)) = guarded(&parsed.file).find(|(_, s)| s.contains(at as u32)) else {
        return Value::Null;
    };
    let mut md = format!("**subtask `{}`**\n\n", g.name.name);
    let evidence = g.body.items.iter().find_map(|i| match &i.kind {
        SubtaskItem::Evidence(e) => Some(i.span.to(e.span)),
        _ => None,
    });
    match evidence {
        Some(e) => {
            md += &format!(
                "evidence (what the analysis measured): `{}`\n\n",
                text[e.range()].trim()
            );
        }
        None => md += "no evidence: its numbers are not backed by the demonstrations\n\n",
    }
    md += &bounds(text, &g.name.name);
    json!({ "contents": { "kind": "markdown", "value": md }, "range": range(text, span) })
}

/// The derived stiffness bounds of subtask `name`, with their equations.
fn bounds(text: &str, name: &str) -> String {
    let parsed = phd_compiler::parse(text);
    let Ok(plan) = phd_compiler::plan::lower(&parsed.file, text) else {
        return String::new();
    };
    let Some(s) = plan.steps.iter().find_map(|s| match s {
        phd_compiler::plan::Step::Subtask(s) if s.name == name => Some(s),
        _ => None,
    }) else {
        return String::new();
    };
    let Some(c) = &s.compliance else {
        return String::new();
    };
    let ambiguous = parsed
        .file
        .task
        .iter()
        .flat_map(|t| &t.body.items)
        .any(|i| match &i.kind {
            TaskItem::Guarded(g) if g.name.name == name => g
                .body
                .items
                .iter()
                .any(|i| matches!(&i.kind, SubtaskItem::Comply(c) if c.frame.args.len() > 1)),
            _ => false,
        });
    let Some(b) = phd_compiler::check::evidence::derive(c, ambiguous, &s.evidence) else {
        return String::new();
    };
    let mut out = String::from("stiffness bounds re-derived from the evidence:\n\n");
    for (axis, r) in ["x", "y", "z"].iter().zip([b.x, b.y, b.z]) {
        if let Some(lo) = r.at_least {
            out += &format!(
                "- {axis} ≥ {:.3} N/mm (eq. {})\n",
                lo.stiffness_n_per_mm, lo.equation
            );
        }
        if let Some(hi) = r.at_most {
            out += &format!(
                "- {axis} ≤ {:.3} N/mm (eq. {})\n",
                hi.stiffness_n_per_mm, hi.equation
            );
        }
    }
    out
}

/// Quick fixes: normalise every direction that is not a unit vector.
fn code_actions(uri: &str, text: &str) -> Value {
    let actions: Vec<Value> = diagnostics(text)
        .iter()
        .filter(|d| d.code == Code::NotUnitVector)
        .filter_map(|d| {
            let span = d.primary_span();
            let fixed = normalised(text.get(span.range())?)?;
            Some(json!({
                "title": format!("normalise to {fixed}"),
                "kind": "quickfix",
                "edit": { "changes": { uri: [{ "range": range(text, span), "newText": fixed }] } },
            }))
        })
        .collect();
    json!(actions)
}

/// `[0, 0, -2]` as the unit vector `[0, 0, -1]`, to the analysis's 3 decimals.
fn normalised(vector: &str) -> Option<String> {
    let inner = vector.trim().strip_prefix('[')?.strip_suffix(']')?;
    let v: Vec<f64> = inner
        .split(',')
        .map(|c| c.trim().parse().ok())
        .collect::<Option<_>>()?;
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm == 0.0 {
        return None;
    }
    let parts: Vec<String> = v
        .iter()
        .map(|x| phd_compiler::printer::number((x / norm * 1000.0).round() / 1000.0))
        .collect();
    Some(format!("[{}]", parts.join(", ")))
}

/// The id type the test client uses.
pub fn id(n: i32) -> RequestId {
    RequestId::from(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_round_trip_and_vectors_normalise() {
        let text = "ab\ncd°e\nf";
        let p = position(text, text.find('e').expect("e"));
        assert_eq!(p, json!({ "line": 1, "character": 3 }));
        assert_eq!(offset(text, &p), text.find('e').expect("e"));
        assert_eq!(normalised("[0, 0, -2]").as_deref(), Some("[0, 0, -1]"));
        assert_eq!(normalised("[3, 4, 0]").as_deref(), Some("[0.6, 0.8, 0]"));
        assert_eq!(word_at("guarded slide {", 9), "slide");
    }
}

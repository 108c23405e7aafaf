//! `phd lsp`: a language server for `.phd` scripts over one connection
//! (standard input and output for editors). Full-text sync; on open and
//! on every change the script is checked (the robot-free checks, the
//! evidence and the supervise envelope) and its diagnostics published.
//! Formatting is `phd fmt`; hover on a subtask shows its evidence and the
//! stiffness bounds it implies with the thesis equation; document symbols
//! are the subtasks; go to definition jumps from a subtask name (in a
//! comment, a diagnostic) to its `guarded`; code actions are the fixes of
//! [`actions`]. The robot the script names is loaded ([`robot`]), so reach
//! and joint-speed diagnostics appear as `phd check --robot` gives them.

pub mod actions;
pub mod robot;

use lsp_server::{Connection, Message, Notification, Request, RequestId, Response};
use phd_compiler::diagnostics::{Diagnostic, Severity};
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
    let mut docs: HashMap<String, Document> = HashMap::new();
    let mut models = Models::default();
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
                    let doc = Document {
                        model: models.of(&uri, &text),
                        text,
                    };
                    let published = publish(&uri, &doc);
                    docs.insert(uri, doc);
                    connection.sender.send(Message::Notification(published))?;
                }
            }
            Message::Response(_) => {}
        }
    }
    Ok(())
}

/// An open script and the robot model it names.
struct Document {
    text: String,
    model: Option<robot::Model>,
}

/// The robot models found so far, by script and robot name (read once:
/// a keystroke does not rescan the folder).
#[derive(Default)]
struct Models(HashMap<(String, String), Option<robot::Model>>);

impl Models {
    fn of(&mut self, uri: &str, text: &str) -> Option<robot::Model> {
        let parsed = phd_compiler::parse(text);
        let name = parsed
            .file
            .task
            .iter()
            .flat_map(|t| &t.body.items)
            .find_map(|i| match &i.kind {
                TaskItem::Robot(r) => Some(r.name.clone()),
                _ => None,
            })?;
        self.0
            .entry((uri.to_string(), name.clone()))
            .or_insert_with(|| robot::find(uri, &name))
            .clone()
    }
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

/// The checks an editor shows as you type: `phd check`'s, against the
/// robot model when one was found.
pub fn diagnostics(text: &str, model: Option<&robot::Model>) -> Vec<Diagnostic> {
    let against = phd_compiler::check::Against {
        urdf: model.map(|m| (m.urdf.as_str(), m.origin.as_str(), None, None)),
        target: None,
    };
    phd_compiler::check::check_all(text, &against)
}

fn publish(uri: &str, doc: &Document) -> Notification {
    let text = &doc.text;
    let items: Vec<Value> = diagnostics(text, doc.model.as_ref())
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

fn request(docs: &HashMap<String, Document>, req: &Request) -> Value {
    let uri = req.params["textDocument"]["uri"]
        .as_str()
        .unwrap_or_default();
    let Some(doc) = docs.get(uri) else {
        return Value::Null;
    };
    let text = &doc.text;
    let at = || offset(text, &req.params["position"]);
    match req.method.as_str() {
        "textDocument/formatting" => formatting(text),
        "textDocument/documentSymbol" => symbols(text),
        "textDocument/hover" => hover(text, at()),
        "textDocument/definition" => definition(uri, text, at()),
        "textDocument/codeAction" => code_actions(uri, doc, &req.params["range"]),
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

/// The quick fixes for the diagnostics that meet `range`.
fn code_actions(uri: &str, doc: &Document, asked: &Value) -> Value {
    let text = &doc.text;
    let (from, to) = (offset(text, &asked["start"]), offset(text, &asked["end"]));
    let all = diagnostics(text, doc.model.as_ref());
    let meeting: Vec<&Diagnostic> = all
        .iter()
        .filter(|d| {
            let s = d.primary_span();
            (s.start as usize) <= to && from <= s.end as usize
        })
        .collect();
    let actions: Vec<Value> = actions::fixes(text, &meeting)
        .iter()
        .map(|f| {
            json!({
                "title": f.title,
                "kind": "quickfix",
                "isPreferred": true,
                "edit": { "changes": { uri: [{ "range": range(text, f.span), "newText": f.new_text }] } },
            })
        })
        .collect();
    json!(actions)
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
        assert_eq!(
            actions::normalised("[0, 0, -2]").as_deref(),
            Some("[0, 0, -1]")
        );
        assert_eq!(
            actions::normalised("[3, 4, 0]").as_deref(),
            Some("[0.6, 0.8, 0]")
        );
        assert_eq!(word_at("guarded slide {", 9), "slide");
    }
}

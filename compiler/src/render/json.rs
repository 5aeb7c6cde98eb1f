//! JSON lines: one object per diagnostic, positions 1-based with columns in characters.

use super::SourceFile;
use crate::Level;
use crate::diagnostic::{Diagnostic, Label};
use crate::{LineIndex, Span};
use serde_json::{Value, json};

fn position(index: &LineIndex, span: Span) -> serde_json::Map<String, Value> {
    let (line, column) = index.line_col(span.start as usize);
    let (end_line, end_column) = index.line_col(span.end as usize);
    let mut map = serde_json::Map::new();
    map.insert("line".into(), json!(line));
    map.insert("column".into(), json!(column));
    map.insert("end_line".into(), json!(end_line));
    map.insert("end_column".into(), json!(end_column));
    map.insert("byte_start".into(), json!(span.start));
    map.insert("byte_end".into(), json!(span.end));
    map
}

fn label(index: &LineIndex, label: &Label, key: &str) -> Value {
    let mut map = position(index, label.span);
    map.insert(key.into(), json!(label.message));
    Value::Object(map)
}

pub fn to_json(file: &SourceFile, index: &LineIndex, d: &Diagnostic) -> Value {
    json!({
        "severity": d.level.as_str(),
        "code": d.code,
        "message": d.message,
        "file": file.name,
        "primary": label(index, &d.primary, "label"),
        "labels": d.labels.iter().map(|l| label(index, l, "message")).collect::<Vec<_>>(),
        "notes": d.notes,
        "help": d.help,
        "suggestions": d.suggestions.iter().map(|s| json!({
            "message": s.message,
            "applicability": s.applicability,
            "edits": s.edits.iter().map(|e| {
                let mut map = position(index, e.span);
                map.insert("replacement".into(), json!(e.replacement));
                if !e.placeholders.is_empty() {
                    let parts = e.placeholders.iter().map(|p| json!({"byte_start": p.start, "byte_end": p.end}));
                    map.insert("placeholders".into(), parts.collect());
                }
                Value::Object(map)
            }).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

/// All diagnostics as JSON lines, each ending in a newline.
pub fn json_line(file: &SourceFile, diagnostics: &[Diagnostic]) -> String {
    let index = LineIndex::new(file.text);
    let mut out = String::new();
    for d in diagnostics {
        out.push_str(&to_json(file, &index, d).to_string());
        out.push('\n');
    }
    out
}

/// A problem that is no file's diagnostic (a file that cannot be read, an output that cannot be
/// written, a usage error) as a JSON line of the same schema: no code, file nor position.
pub fn json_message(level: Level, message: &str, notes: &[String]) -> String {
    let value = json!({
        "severity": level.as_str(),
        "code": null,
        "message": message,
        "file": null,
        "primary": null,
        "labels": [],
        "notes": notes,
        "help": [],
        "suggestions": [],
    });
    format!("{value}\n")
}

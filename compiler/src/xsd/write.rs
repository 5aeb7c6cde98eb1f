//! The schema's XML, written with quick-xml's writer: one element, comment or annotation a line,
//! two spaces of indentation a level, blank lines between declarations.
//!
//! The layout is written as text events rather than by `Writer::new_with_indent`, whose
//! indentation breaks the line before every tag (an annotation would take three lines) and has
//! no blank lines. Attribute values and texts are escaped here, not by quick-xml: every
//! character outside printable ASCII in a value becomes a character reference, which quick-xml's
//! escaping does not do.

use quick_xml::Writer;
use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::name::QName;
use std::borrow::Cow;
use std::fmt::Write as _;

/// A schema being written: the writer and the current depth of elements.
pub(super) struct Xsd {
    writer: Writer<Vec<u8>>,
    depth: usize,
}

impl Xsd {
    /// A schema that begins with its XML declaration.
    pub fn new() -> Xsd {
        let mut writer = Writer::new(Vec::new());
        writer.config_mut().add_space_before_slash_in_empty_elements = false;
        let mut x = Xsd { writer, depth: 0 };
        x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
        x.newline();
        x
    }

    /// The schema's text.
    pub fn finish(self) -> String {
        // Every event was made from `str`s.
        String::from_utf8(self.writer.into_inner()).expect("the writer wrote UTF-8")
    }

    fn event<'a>(&mut self, event: Event<'a>) {
        // The writer writes into a `Vec`, which takes every byte.
        self.writer
            .write_event(event)
            .expect("writing into memory succeeds");
    }

    /// Text already escaped (or white space).
    fn raw_text(&mut self, text: &str) {
        self.event(Event::Text(BytesText::from_escaped(text)));
    }

    fn indent(&mut self) {
        if self.depth > 0 {
            self.raw_text(&"  ".repeat(self.depth));
        }
    }

    fn newline(&mut self) {
        self.raw_text("\n");
    }

    pub fn blank(&mut self) {
        self.newline();
    }

    fn start<'a>(name: &'a str, attributes: &[(&'a str, &str)]) -> BytesStart<'a> {
        let mut start = BytesStart::new(name);
        for &(key, value) in attributes {
            start.push_attribute(Attribute {
                key: QName(key),
                value: Cow::Owned(escape_attribute(value)),
            });
        }
        start
    }

    pub fn open(&mut self, name: &str, attributes: &[(&str, &str)]) {
        self.indent();
        self.event(Event::Start(Self::start(name, attributes)));
        self.newline();
        self.depth += 1;
    }

    pub fn empty(&mut self, name: &str, attributes: &[(&str, &str)]) {
        self.indent();
        self.event(Event::Empty(Self::start(name, attributes)));
        self.newline();
    }

    pub fn close(&mut self, name: &str) {
        self.depth -= 1;
        self.indent();
        self.event(Event::End(BytesEnd::new(name)));
        self.newline();
    }

    /// An `xs:annotation` with `text` as its documentation, on one line; nothing for a blank
    /// text.
    pub fn doc(&mut self, text: &str) {
        if text.trim().is_empty() {
            return;
        }
        self.indent();
        self.event(Event::Start(BytesStart::new("xs:annotation")));
        self.event(Event::Start(BytesStart::new("xs:documentation")));
        self.raw_text(&escape_text(text.trim()));
        self.event(Event::End(BytesEnd::new("xs:documentation")));
        self.event(Event::End(BytesEnd::new("xs:annotation")));
        self.newline();
    }

    /// A comment of several lines, each indented one step more than the comment's marks.
    pub fn comment(&mut self, lines: &[String]) {
        let indent = "  ".repeat(self.depth);
        let mut body = String::from("\n");
        for line in lines {
            let _ = writeln!(body, "{indent}  {}", sanitize_comment(line));
        }
        body.push_str(&indent);
        self.indent();
        self.event(Event::Comment(BytesText::from_escaped(body)));
        self.newline();
    }

    /// A blank line, then a one-line comment that titles what follows.
    pub fn section(&mut self, title: &str) {
        self.blank();
        self.indent();
        let body = format!(" ==== {} ==== ", sanitize_comment(title));
        self.event(Event::Comment(BytesText::from_escaped(body)));
        self.newline();
    }
}

/// Whether XML 1.0 allows `c` in a document.
pub(super) fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | ' '..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..)
}

/// Text for an attribute value: XML's specials, and every character that is not printable
/// ASCII, as character references (so that white space survives attribute-value normalization,
/// and look-alikes such as the Kelvin sign stay told apart from `K`).
fn escape_attribute(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            ' '..='~' => out.push(c),
            c => {
                let _ = write!(out, "&#x{:X};", c as u32);
            }
        }
    }
    out
}

fn escape_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            c if is_xml_char(c) => out.push(c),
            _ => out.push('\u{FFFD}'),
        }
    }
    out
}

/// A comment's text: no `--`, no characters XML refuses.
fn sanitize_comment(text: &str) -> String {
    let mut out: String = text
        .chars()
        .map(|c| if is_xml_char(c) { c } else { '\u{FFFD}' })
        .collect();
    while out.contains("--") {
        out = out.replace("--", "- -");
    }
    if out.ends_with('-') {
        out.push(' ');
    }
    out
}

//! The XML reader: quick-xml events to the element tree, with TML's limits and refusals.

use super::{Attribute, Document, Element, ElementId, Link};
use crate::codes;
use crate::diagnostic::{Applicability, Diagnostic, Edit};
use crate::layout::Layout;
use crate::limits::InputLimits;
use crate::span::Span;
use quick_xml::errors::{Error as XmlError, SyntaxError};
use quick_xml::escape::{EscapeError, unescape};
use quick_xml::events::attributes::AttrError;
use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;

/// Checks the size and the encoding of raw bytes before any parsing.
pub fn decode<'a>(bytes: &'a [u8], limits: &InputLimits) -> Result<&'a str, Box<Diagnostic>> {
    if bytes.len() > limits.max_file_bytes {
        return Err(Box::new(too_large(bytes.len(), limits)));
    }
    std::str::from_utf8(bytes).map_err(|e| Box::new(invalid_utf8(bytes, e)))
}

fn too_large(len: usize, limits: &InputLimits) -> Diagnostic {
    Diagnostic::new(
        codes::TOO_LARGE,
        format!(
            "the file is {len} bytes, more than the limit of {} bytes",
            limits.max_file_bytes
        ),
        Span::new(0, 0),
    )
    .with_help("split the mission, or check that this is the file you meant")
}

fn invalid_utf8(bytes: &[u8], e: std::str::Utf8Error) -> Diagnostic {
    {
        let at = e.valid_up_to();
        let len = e.error_len().unwrap_or(bytes.len() - at).max(1);
        Diagnostic::new(
            codes::INVALID_UTF8,
            "the file is not valid UTF-8",
            Span::new(at, at),
        )
        .with_primary_message(format!(
            "invalid byte sequence {} at byte {at}",
            hex(&bytes[at..(at + len).min(bytes.len())])
        ))
        .with_help("TML files are UTF-8; convert the file, for example with `iconv -t UTF-8`")
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes
        .iter()
        .map(|b| format!("{b:#04x}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Parses the whole text; never fails, every problem becomes a diagnostic.
pub fn parse<'a>(source: &'a str, limits: &InputLimits) -> (Document<'a>, Vec<Diagnostic>) {
    let mut parser = Parser {
        source,
        limits,
        doc: Document {
            source,
            elements: Vec::new(),
            attributes: Vec::new(),
            root: None,
            well_formed: true,
        },
        stack: Vec::new(),
        diagnostics: Vec::new(),
        root_closed: false,
        layout: std::cell::OnceCell::new(),
        scan_budget: std::cell::Cell::new(4 * source.len() + 4096),
        comments: Vec::new(),
    };
    if source.len() > limits.max_file_bytes {
        parser.fatal(too_large(source.len(), limits));
    } else {
        parser.run();
    }
    if !parser.doc.well_formed
        && parser.doc.root.is_some()
        && let Some(first) = parser.diagnostics.first_mut()
    {
        first
            .notes
            .push("the mission's meaning is checked once the XML is well formed".to_string());
    }
    (parser.doc, parser.diagnostics)
}

/// An attribute value with its character and entity references replaced, borrowed when it has
/// none (the usual case, and the cheap one).
fn unescape_if_needed(raw: &str) -> Result<std::borrow::Cow<'_, str>, EscapeError> {
    if raw.as_bytes().contains(&b'&') {
        unescape(raw)
    } else {
        Ok(std::borrow::Cow::Borrowed(raw))
    }
}

struct Open {
    id: ElementId,
    last_child: Option<ElementId>,
}

struct Parser<'a, 'l> {
    source: &'a str,
    limits: &'l InputLimits,
    doc: Document<'a>,
    stack: Vec<Open>,
    diagnostics: Vec<Diagnostic>,
    root_closed: bool,
    /// The file's indentation, read once a fix needs it.
    layout: std::cell::OnceCell<Layout<'a>>,
    /// Bytes the fixes that close elements may still read, so that a file of many unclosed
    /// elements costs time linear in its size: past it, no such fix is offered.
    scan_budget: std::cell::Cell<usize>,
    /// The comments read so far, in order: a closing tag a fix inserts never goes inside one.
    comments: Vec<Span>,
}

impl<'a> Parser<'a, '_> {
    fn run(&mut self) {
        let bom = if self.source.starts_with('\u{feff}') {
            3
        } else {
            0
        };
        // quick-xml drops one leading BOM itself and counts positions from after it; given the
        // text after our own BOM check it would drop a second BOM too and shift every span.
        let mut reader = Reader::from_str(self.source);
        let config = reader.config_mut();
        config.trim_text(false);
        config.check_end_names = false;
        config.expand_empty_elements = false;
        loop {
            let before = bom + reader.buffer_position() as usize;
            let event = match reader.read_event() {
                Ok(event) => event,
                Err(e) => {
                    let at = bom + reader.error_position() as usize;
                    self.xml_error(&e, at);
                    return;
                }
            };
            let after = bom + reader.buffer_position() as usize;
            let span = Span::new(before, after);
            match event {
                Event::Start(tag) => {
                    if !self.start(&tag, span, false) {
                        return;
                    }
                }
                Event::Empty(tag) => {
                    if !self.start(&tag, span, true) {
                        return;
                    }
                }
                Event::End(tag) => {
                    let name = tag.name().0;
                    if !self.end(name, span) {
                        return;
                    }
                }
                Event::Text(text) => self.text(text.as_bytes(), span),
                Event::CData(_) => self.unexpected_text(span),
                Event::GeneralRef(r) => {
                    let known = r.is_char_ref()
                        || matches!(&*r as &str, "lt" | "gt" | "amp" | "apos" | "quot");
                    if known {
                        self.unexpected_text(span);
                    } else {
                        self.unknown_entity(&r, span);
                    }
                }
                Event::DocType(_) => self.doctype(span),
                Event::Decl(_) => self.declaration(span, bom),
                Event::Comment(_) => self.comments.push(span),
                Event::PI(_) => {}
                Event::Eof => {
                    self.eof();
                    return;
                }
            }
        }
    }

    /// The one character at byte `at` (moved back to a character boundary), or the empty span
    /// at the end of the text: a span for "here" that never cuts a character.
    fn char_at(&self, at: usize) -> Span {
        let mut at = at.min(self.source.len());
        while !self.source.is_char_boundary(at) {
            at -= 1;
        }
        let len = self.source[at..].chars().next().map_or(0, char::len_utf8);
        Span::new(at, at + len)
    }

    fn fatal(&mut self, diagnostic: Diagnostic) {
        self.doc.well_formed = false;
        self.diagnostics.push(diagnostic);
    }

    fn xml_error(&mut self, e: &XmlError, at: usize) {
        let end = self.source.len();
        let diagnostic = match e {
            XmlError::Syntax(kind) => {
                let what = match kind {
                    SyntaxError::InvalidBangMarkup => None,
                    SyntaxError::UnclosedPI => Some("a processing instruction"),
                    SyntaxError::UnclosedXmlDecl => Some("the XML declaration"),
                    SyntaxError::UnclosedComment => Some("a comment"),
                    SyntaxError::UnclosedDoctype => Some("a DOCTYPE"),
                    SyntaxError::UnclosedCData => Some("a CDATA section"),
                    SyntaxError::UnclosedTag => Some("a tag"),
                    SyntaxError::UnclosedSingleQuotedAttributeValue
                    | SyntaxError::UnclosedDoubleQuotedAttributeValue => Some("an attribute value"),
                };
                match what {
                    Some(what) => Diagnostic::new(
                        codes::UNEXPECTED_EOF,
                        format!("the file ends inside {what}"),
                        Span::new(end, end),
                    )
                    .with_label(self.char_at(at), format!("{what} starts here")),
                    None => {
                        let bang = self.char_at(at);
                        Diagnostic::new(
                            codes::XML_SYNTAX,
                            "`<!` starts neither a comment, a CDATA section nor a DOCTYPE",
                            bang.to(self.char_at(bang.end as usize)),
                        )
                    }
                }
            }
            other => Diagnostic::new(
                codes::XML_SYNTAX,
                format!("malformed XML: {other}"),
                self.char_at(at),
            ),
        };
        self.fatal(diagnostic);
    }

    /// Reads a start tag; false when parsing must stop.
    fn start(&mut self, tag: &BytesStart<'a>, span: Span, self_closing: bool) -> bool {
        let name_len = tag.name().0.len();
        let name_start = span.start as usize + 1;
        let name = &self.source[name_start..name_start + name_len];
        let name_span = Span::new(name_start, name_start + name_len);
        if self.stack.len() >= self.limits.max_depth {
            self.fatal(
                Diagnostic::new(
                    codes::TOO_DEEP,
                    format!(
                        "elements nest deeper than the limit of {} levels",
                        self.limits.max_depth
                    ),
                    name_span,
                )
                .with_help(
                    "a real mission nests a few levels deep; check the file for runaway nesting",
                ),
            );
            return false;
        }
        if self.stack.is_empty() && self.doc.root.is_some() {
            let diagnostic = Diagnostic::new(
                codes::CONTENT_AFTER_ROOT,
                "a second top-level element",
                name_span,
            )
            .with_help("a TML file holds exactly one <mission> element");
            let diagnostic = match self.doc.root {
                Some(root) => diagnostic.with_label(
                    self.doc.element(root).name_span,
                    "the root element is this one",
                ),
                None => diagnostic,
            };
            self.fatal(diagnostic);
            return false;
        }
        let attrs_start = self.doc.attributes.len() as u32;
        if !self.attributes(tag, span) {
            return false;
        }
        let id = ElementId(self.doc.elements.len() as u32);
        let parent = self
            .stack
            .last()
            .map_or(Link::NONE, |open| Link::to(open.id));
        self.doc.elements.push(Element {
            name,
            name_span,
            span,
            start_tag: span,
            self_closing,
            attrs: (attrs_start, self.doc.attributes.len() as u32),
            parent,
            first_child: Link::NONE,
            next_sibling: Link::NONE,
        });
        match self.stack.last_mut() {
            Some(open) => {
                match open.last_child {
                    Some(prev) => self.doc.elements[prev.0 as usize].next_sibling = Link::to(id),
                    None => self.doc.elements[open.id.0 as usize].first_child = Link::to(id),
                }
                open.last_child = Some(id);
            }
            None => self.doc.root = Some(id),
        }
        if self_closing {
            if self.stack.is_empty() {
                self.root_closed = true;
            }
        } else {
            self.stack.push(Open {
                id,
                last_child: None,
            });
        }
        true
    }

    fn attributes(&mut self, tag: &BytesStart<'a>, span: Span) -> bool {
        let base = self.source.as_ptr() as usize;
        let tag_content = span.start as usize + 1;
        let first = self.doc.attributes.len();
        // Every attribute written counts toward the limit, duplicates too: otherwise a file of
        // one attribute repeated could make one diagnostic per copy.
        let mut written = 0;
        for attr in tag.attributes().with_checks(false) {
            let attr = match attr {
                Ok(attr) => attr,
                Err(e) => {
                    self.attr_error(&e, tag_content, span);
                    return false;
                }
            };
            let key = attr.key.0;
            let key_start = (key.as_ptr() as usize).wrapping_sub(base);
            let name = match self.source.get(key_start..key_start + key.len()) {
                Some(name) => name,
                None => {
                    self.fatal(Diagnostic::new(
                        codes::XML_SYNTAX,
                        "malformed attribute",
                        span,
                    ));
                    return false;
                }
            };
            let name_span = Span::new(key_start, key_start + key.len());
            let raw_len = attr.value.len();
            let value_start = (attr.value.as_ptr() as usize).wrapping_sub(base);
            let Some(raw) = self
                .source
                .get(value_start..value_start.wrapping_add(raw_len))
            else {
                self.fatal(Diagnostic::new(
                    codes::XML_SYNTAX,
                    "malformed attribute value",
                    name_span,
                ));
                return false;
            };
            let value_span = Span::new(value_start, value_start + raw_len);
            written += 1;
            if written > self.limits.max_attributes {
                self.fatal(Diagnostic::new(
                    codes::TOO_MANY,
                    format!(
                        "this element has more than {} attributes",
                        self.limits.max_attributes
                    ),
                    name_span,
                ));
                return false;
            }
            if let Some(previous) = self.doc.attributes[first..].iter().find(|a| a.name == name) {
                let previous = previous.name_span;
                self.diagnostics.push(
                    Diagnostic::new(
                        codes::DUPLICATE_ATTRIBUTE,
                        format!("attribute `{name}` is given twice"),
                        name_span,
                    )
                    .with_label(previous, "first given here")
                    .with_help("remove one of them"),
                );
                continue;
            }
            // Most values hold no reference: borrow them without quick-xml's unescape.
            let value = match unescape_if_needed(raw) {
                Ok(value) => value,
                Err(e) => {
                    self.escape_error(&e, value_span);
                    std::borrow::Cow::Borrowed(raw)
                }
            };
            self.doc.attributes.push(Attribute {
                name,
                name_span,
                value,
                value_span,
            });
        }
        true
    }

    fn attr_error(&mut self, e: &AttrError, tag_content: usize, span: Span) {
        let (at, message) = match *e {
            AttrError::ExpectedEq(p) => (p, "expected `=` after the attribute name".to_string()),
            AttrError::ExpectedValue(p) => (p, "expected a quoted value after `=`".to_string()),
            AttrError::UnquotedValue(p) => (p, "attribute values must be quoted".to_string()),
            AttrError::ExpectedQuote(p, q) => (
                p,
                format!("the attribute value is not closed with `{}`", q as char),
            ),
            AttrError::Duplicated(p, _) => (p, "an attribute is given twice".to_string()),
        };
        let at = (tag_content + at).min(span.end as usize);
        // One character, never cutting one nor passing the tag's end.
        let mut here = self.char_at(at);
        if here.end > span.end {
            here = Span::new(here.start as usize, here.start as usize);
        }
        let mut d = Diagnostic::new(codes::XML_SYNTAX, message, here);
        if matches!(e, AttrError::UnquotedValue(_)) {
            // The unquoted value runs to the next space or the end of the tag.
            let rest = &self.source[at..span.end as usize];
            let mut len = rest
                .find(|c: char| c.is_ascii_whitespace() || c == '>')
                .unwrap_or(rest.len());
            if rest[..len].ends_with('/') && rest[len..].starts_with('>') {
                len -= 1;
            }
            if len > 0 {
                let value = &rest[..len];
                let value_span = Span::new(at, at + len);
                d.primary.span = value_span;
                d = d.with_replacement(
                    format!("write `\"{value}\"`"),
                    value_span,
                    format!("\"{value}\""),
                    Applicability::MachineApplicable,
                );
            } else {
                d = d.with_help("write the value in double quotes, as in name=\"value\"");
            }
        }
        self.fatal(d);
    }

    fn escape_error(&mut self, e: &EscapeError, value_span: Span) {
        let base = value_span.start as usize;
        let diagnostic = match e {
            EscapeError::UnrecognizedEntity(range, name) => Diagnostic::new(
                codes::UNKNOWN_ENTITY,
                format!("unknown entity `&{name};`"),
                Span::new(base + range.start - 1, base + range.end + 1),
            )
            .with_help("TML expands only &lt; &gt; &amp; &apos; &quot; and character references such as &#233;; write the text itself"),
            EscapeError::UnterminatedEntity(range) => Diagnostic::new(
                codes::UNKNOWN_ENTITY,
                "`&` starts a reference that has no `;`",
                Span::new(base + range.start, base + range.end),
            )
            .with_help("write `&amp;` for a literal `&`"),
            other => Diagnostic::new(
                codes::UNKNOWN_ENTITY,
                format!("invalid character reference: {other}"),
                value_span,
            ),
        };
        self.fatal(diagnostic);
    }

    /// Closes elements up to the one named; false when the tag closes nothing, which stops
    /// parsing (every later closing tag would be reported against the wrong element).
    fn end(&mut self, name: &str, span: Span) -> bool {
        let name_span = Span::new(
            (span.start as usize + 2).min(span.end as usize),
            (span.start as usize + 2 + name.len()).min(span.end as usize),
        );
        let Some(depth) = self
            .stack
            .iter()
            .rposition(|open| self.doc.element(open.id).name == name)
        else {
            let mut d = Diagnostic::new(
                codes::MISMATCHED_END_TAG,
                format!("closing tag `</{name}>` matches no open element"),
                name_span,
            );
            if let Some(open) = self.stack.last() {
                let element = self.doc.element(open.id);
                d = d.with_label(
                    element.name_span,
                    format!("`<{}>` is open here", element.name),
                );
                d = self.misspelt_end_tag(d, name, span, name_span);
            } else {
                d = d.with_help("remove it");
            }
            self.fatal(d);
            return false;
        };
        if depth + 1 != self.stack.len() {
            let innermost = self.doc.element(self.stack[self.stack.len() - 1].id);
            let mut d = Diagnostic::new(
                codes::MISMATCHED_END_TAG,
                format!(
                    "closing tag `</{name}>` while `<{}>` is still open",
                    innermost.name
                ),
                name_span,
            );
            for open in self.stack[depth + 1..].iter().rev() {
                let element = self.doc.element(open.id);
                d = d.with_label(
                    element.name_span,
                    format!("`<{}>` opened here is not closed", element.name),
                );
            }
            d = self.close_before(d, name, span, depth);
            self.fatal(d);
        }
        while self.stack.len() > depth {
            let open = self.stack.pop().expect("depth is within the stack");
            self.doc.elements[open.id.0 as usize].span.end = span.end;
        }
        if self.stack.is_empty() {
            self.root_closed = true;
        }
        true
    }

    /// `d`, on the closing tag `span` of `name` that closes the open element at `depth` with
    /// others inside it still open, with the fix that closes them.
    fn close_before(&self, d: Diagnostic, name: &str, span: Span, depth: usize) -> Diagnostic {
        // The element the tag was meant for: by its indentation, when it begins its line.
        let layout = self.layout();
        let at = span.start as usize;
        let indented = |id: ElementId| {
            let start = self.doc.element(id).span.start as usize;
            layout.begins_line(start) && layout.indent_of(start) == layout.indent_of(at)
        };
        let meant = self.stack[..=depth]
            .iter()
            .rposition(|o| self.doc.element(o.id).name == name && indented(o.id))
            .filter(|_| layout.begins_line(at));
        let unclosed: Vec<ElementId> = self.stack[meant.unwrap_or(depth) + 1..]
            .iter()
            .map(|o| o.id)
            .collect();
        let Some((edits, laid_out)) = self.closes(&unclosed, at) else {
            return d;
        };
        let sure = laid_out && meant.is_some();
        let what = self.close_tags(&unclosed);
        d.with_suggestion(
            format!("close {what} before this tag"),
            edits,
            if sure {
                Applicability::MachineApplicable
            } else {
                Applicability::MaybeIncorrect
            },
        )
    }

    fn layout(&self) -> &Layout<'a> {
        self.layout.get_or_init(|| Layout::of(self.source))
    }

    /// `d` with the fix of a closing tag that matches no open element: its name written as the
    /// open element's it is a slip of (surely, for the innermost one; the inner ones closed
    /// before it otherwise), else as the innermost's.
    fn misspelt_end_tag(
        &self,
        d: Diagnostic,
        name: &str,
        span: Span,
        name_span: Span,
    ) -> Diagnostic {
        let innermost_first: Vec<&str> = self
            .stack
            .iter()
            .rev()
            .map(|o| self.doc.element(o.id).name)
            .collect();
        let meant = crate::suggest::closest(name, innermost_first.iter().copied())
            .and_then(|m| innermost_first.iter().position(|n| *n == m));
        match meant {
            Some(0) | None => {
                let open = innermost_first[0];
                d.with_replacement(
                    format!("close `<{open}>` instead"),
                    name_span,
                    open,
                    if meant.is_some() {
                        Applicability::MachineApplicable
                    } else {
                        Applicability::MaybeIncorrect
                    },
                )
            }
            Some(k) => {
                let open = innermost_first[k];
                let inner: Vec<ElementId> = self.stack[self.stack.len() - k..]
                    .iter()
                    .map(|o| o.id)
                    .collect();
                let Some((mut edits, _)) = self.closes(&inner, span.start as usize) else {
                    return d;
                };
                edits.push(Edit::new(name_span, open));
                let what = self.close_tags(&inner);
                d.with_suggestion(
                    format!("close {what}, then `<{open}>`"),
                    edits,
                    Applicability::MaybeIncorrect,
                )
            }
        }
    }

    /// `</a>`, `</a> and </b>`, ... for elements given outermost first, in the order they close.
    fn close_tags(&self, unclosed: &[ElementId]) -> String {
        let tags: Vec<String> = unclosed
            .iter()
            .rev()
            .map(|&id| format!("`<{}>`", self.doc.element(id).name))
            .collect();
        tags.join(", then ")
    }

    /// The edits that close `unclosed` (outermost first) by `at` (a closing tag, or the end of
    /// the text): each where the indentation says its content ends, at the first line after
    /// its start tag indented no deeper than it, on a line of its own at its indentation. True
    /// when the indentation says each ends right before `at`, which begins its line: where the
    /// parser took it to end. None when the scan budget is spent.
    fn closes(&self, unclosed: &[ElementId], at: usize) -> Option<(Vec<Edit>, bool)> {
        let cost: usize = unclosed
            .iter()
            .map(|&id| at.saturating_sub(self.doc.element(id).span.start as usize))
            .sum();
        self.scan_budget
            .set(self.scan_budget.get().checked_sub(cost)?);
        let layout = self.layout();
        let width = |offset: usize| layout.indent_of(offset).chars().count();
        // The end of a text that does not end its last line: the closes go on a new line.
        let new_line = at == self.source.len() && !layout.begins_line(at);
        let at_line = new_line || layout.begins_line(at);
        let line_of_at = if new_line { at } else { layout.line_start(at) };
        // A line whose first character stands in a comment (its first line or a later one).
        let comment = |line: usize| {
            let first = line + layout.indent_of(line).len();
            let i = self
                .comments
                .partition_point(|c| (c.start as usize) <= first);
            i > 0 && first < self.comments[i - 1].end as usize
        };
        let mut points = Vec::with_capacity(unclosed.len());
        let mut limit = at;
        let mut laid_out = true;
        for &id in unclosed {
            let start = self.doc.element(id).span.start as usize;
            let own_line = layout.begins_line(start);
            let own = width(start);
            // `lines_after` gives only lines that start by `limit`.
            let found = own_line
                .then(|| {
                    layout
                        .lines_after(start, limit)
                        .find(|&line| width(line) <= own && !comment(line))
                })
                .flatten();
            let point = match found {
                Some(line) => line,
                None if at_line && own_line && line_of_at <= limit => line_of_at,
                None => {
                    laid_out = false;
                    at
                }
            };
            if point < start || point > limit {
                laid_out = false;
            }
            limit = point;
            points.push((point, id));
        }
        if !laid_out {
            points.iter_mut().for_each(|p| p.0 = at);
        }
        let sure = laid_out && at_line && points.iter().all(|p| p.0 == line_of_at);
        // Innermost first at each point: they are inserted together, in closing order.
        let mut edits: Vec<Edit> = Vec::new();
        for &(point, id) in points.iter().rev() {
            let element = self.doc.element(id);
            let tag = format!("</{}>", element.name);
            let text = if laid_out && (layout.begins_line(point) || new_line) {
                let indent = layout.indent_of(element.span.start as usize);
                format!("{indent}{tag}{}", layout.eol())
            } else {
                tag
            };
            match edits.iter_mut().find(|e| e.span.start as usize == point) {
                Some(e) => e.replacement.push_str(&text),
                None if new_line && point == at => {
                    edits.push(Edit::insert(point, format!("{}{text}", layout.eol())))
                }
                None => edits.push(Edit::insert(point, text)),
            }
        }
        edits.sort_by_key(|e| e.span.start);
        Some((edits, sure))
    }

    fn text(&mut self, text: &[u8], span: Span) {
        if text.iter().all(|b| b.is_ascii_whitespace()) {
            return;
        }
        let start =
            span.start as usize + text.iter().take_while(|b| b.is_ascii_whitespace()).count();
        let end = span.end as usize
            - text
                .iter()
                .rev()
                .take_while(|b| b.is_ascii_whitespace())
                .count();
        self.unexpected_text(Span::new(start, end));
    }

    fn unexpected_text(&mut self, span: Span) {
        if self.root_closed && self.stack.is_empty() {
            self.diagnostics.push(
                Diagnostic::new(
                    codes::CONTENT_AFTER_ROOT,
                    "text after the root element",
                    span,
                )
                .with_help("remove it, or make it a comment: <!-- ... -->"),
            );
        } else {
            self.diagnostics.push(
                Diagnostic::new(
                    codes::UNEXPECTED_TEXT,
                    "text stands where only elements belong",
                    span,
                )
                .with_help(
                    "TML carries everything in attributes; make this a comment: <!-- ... -->",
                ),
            );
        }
    }

    fn unknown_entity(&mut self, name: &str, span: Span) {
        self.fatal(
            Diagnostic::new(
                codes::UNKNOWN_ENTITY,
                format!("unknown entity `&{name};`"),
                span,
            )
            .with_help("TML expands only &lt; &gt; &amp; &apos; &quot; and character references"),
        );
    }

    /// An XML declaration stands first in the file, after the byte order mark alone (XML 1.0,
    /// 2.8): one after white space or anything else is not well-formed.
    fn declaration(&mut self, span: Span, bom: usize) {
        let start = span.start as usize;
        if start == bom {
            return;
        }
        let before = &self.source[bom..start];
        let keyword = Span::new(start, (start + 5).min(span.end as usize));
        let mut d = Diagnostic::new(
            codes::XML_SYNTAX,
            "the XML declaration must start the file",
            keyword,
        );
        if before
            .chars()
            .all(|c| c.is_ascii_whitespace() || c == '\u{feff}')
        {
            let replacement = if bom == 0 && before.contains('\u{feff}') {
                "\u{feff}"
            } else {
                ""
            };
            d = d
                .with_label(
                    Span::new(bom, start),
                    "only a byte order mark may stand before it",
                )
                .with_replacement(
                    "remove what stands before it",
                    Span::new(bom, start),
                    replacement,
                    Applicability::MachineApplicable,
                );
        } else {
            d = d.with_help(
                "an XML declaration may stand only at the very start of the file; remove this one",
            );
        }
        self.fatal(d);
    }

    fn doctype(&mut self, span: Span) {
        let keyword = Span::new(
            span.start as usize,
            (span.start as usize + 9).min(span.end as usize),
        );
        self.fatal(
            Diagnostic::new(
                codes::DOCTYPE_REFUSED,
                "a DOCTYPE is refused: TML files declare no entities and no DTD",
                keyword,
            )
            .with_label(span, "nothing in this declaration is read or expanded")
            .with_replacement(
                "remove the declaration",
                span,
                "",
                Applicability::MachineApplicable,
            ),
        );
    }

    fn eof(&mut self) {
        let end = self.source.len();
        if let Some(open) = self.stack.last() {
            let element = self.doc.element(open.id);
            let mut d = Diagnostic::new(
                codes::UNEXPECTED_EOF,
                format!("the file ends while `<{}>` is open", element.name),
                Span::new(end, end),
            );
            for open in self.stack.iter().rev().take(4) {
                let element = self.doc.element(open.id);
                d = d.with_label(
                    element.name_span,
                    format!("`<{}>` opened here", element.name),
                );
            }
            let unclosed: Vec<ElementId> = self.stack.iter().map(|o| o.id).collect();
            if let Some((edits, _)) = self.closes(&unclosed, end) {
                let what = self.close_tags(&unclosed);
                d = d.with_suggestion(
                    format!("the file may be truncated: close {what} at its end"),
                    edits,
                    Applicability::MaybeIncorrect,
                );
            }
            self.fatal(d);
        } else if self.doc.root.is_none() && self.doc.well_formed {
            self.fatal(
                Diagnostic::new(
                    codes::EMPTY_DOCUMENT,
                    "the file holds no element",
                    Span::new(0, 0),
                )
                .with_help("a TML file holds one <mission name=\"...\"> element"),
            );
        }
    }
}

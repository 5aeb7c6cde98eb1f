//! The file as the formatter reads it: every element, comment, processing instruction, text and
//! the XML declaration, in order, with of the layout between them only what the formatter keeps
//! (whether a blank line or nothing at all separated a node from the one before it).
//!
//! [`crate::syntax`] keeps only elements and attributes, and drops an attribute given twice;
//! a formatter must lose nothing, so it reads the text again with quick-xml, configured as the
//! parser is, after the parser has found it well formed.

use crate::span::Span;
use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;
use std::ops::Range;

pub(super) type NodeId = u32;

pub(super) enum Kind {
    Element(Element),
    /// A comment, a processing instruction or the XML declaration, kept as written.
    Trivia,
    /// Character data: text, references and CDATA sections (an error in TML, kept as written).
    Text,
}

pub(super) struct Element {
    pub name: Span,
    /// Into [`Tree::attributes`].
    pub attributes: Range<u32>,
    pub children: Vec<NodeId>,
    /// Written `<x/>`, as opposed to `<x></x>`.
    pub self_closed: bool,
    /// It or an element inside it has a `label` attribute (names a memory label).
    pub labels: bool,
}

pub(super) struct Node {
    pub kind: Kind,
    /// An element from `<` to its last `>`; text without the white space around it.
    pub span: Span,
    /// The white space that starts the source line the node starts on.
    pub indent: Span,
    /// A blank line separates it from what stands before it.
    pub blank_before: bool,
    /// It starts on the line where what stands before it (a sibling, or the parent's start tag)
    /// ends.
    pub same_line: bool,
}

pub(super) struct Attribute {
    pub name: Span,
    /// The raw value, between the quotes.
    pub value: Span,
    pub quote: u8,
}

pub(super) struct Tree<'a> {
    pub source: &'a str,
    pub nodes: Vec<Node>,
    pub attributes: Vec<Attribute>,
    /// The nodes outside the root element, and the root.
    pub top: Vec<NodeId>,
    pub root: Option<NodeId>,
    pub bom: bool,
}

impl Tree<'_> {
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id as usize]
    }

    pub fn element(&self, id: NodeId) -> Option<&Element> {
        match &self.node(id).kind {
            Kind::Element(e) => Some(e),
            _ => None,
        }
    }

    pub fn name(&self, id: NodeId) -> &str {
        self.element(id)
            .map_or("", |e| &self.source[e.name.range()])
    }

    pub fn attributes(&self, element: &Element) -> &[Attribute] {
        &self.attributes[element.attributes.start as usize..element.attributes.end as usize]
    }

    pub fn text(&self, span: Span) -> &str {
        &self.source[span.range()]
    }
}

/// White space between nodes, as the parser takes it (it ignores text of nothing else).
pub(super) fn is_space(b: u8) -> bool {
    b.is_ascii_whitespace()
}

/// Where reading stopped, for a text the parser found well formed but this reader did not (a
/// disagreement between the two, which would be a bug).
pub(super) struct Unreadable {
    pub at: usize,
    pub message: String,
}

struct Reading<'a> {
    tree: Tree<'a>,
    /// Open elements, innermost last.
    stack: Vec<NodeId>,
    /// Line breaks in the white space since the last node or tag.
    breaks: usize,
    /// The character data not yet made a node: its start, its end, and the indentation of the
    /// line it starts on.
    text: Option<(usize, usize, Span)>,
    /// The start of the current source line and the white space that begins it.
    line: (usize, Span),
}

pub(super) fn read(source: &str) -> Result<Tree<'_>, Unreadable> {
    let bom = source.starts_with('\u{feff}');
    let offset = if bom { 3 } else { 0 };
    let mut r = Reading {
        tree: Tree {
            source,
            nodes: Vec::new(),
            attributes: Vec::new(),
            top: Vec::new(),
            root: None,
            bom,
        },
        stack: Vec::new(),
        breaks: 0,
        text: None,
        line: (offset, Span::new(offset, offset)),
    };
    r.line.1 = r.indent_of_line(offset);
    // As in the parser: quick-xml drops a leading BOM and counts positions after it.
    let mut reader = Reader::from_str(source);
    let config = reader.config_mut();
    config.trim_text(false);
    config.check_end_names = false;
    config.expand_empty_elements = false;
    loop {
        let before = offset + reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|e| Unreadable {
            at: offset + reader.error_position() as usize,
            message: format!("malformed XML: {e}"),
        })?;
        let after = offset + reader.buffer_position() as usize;
        if !matches!(
            event,
            Event::Text(_) | Event::GeneralRef(_) | Event::CData(_)
        ) {
            r.flush_text();
        }
        match event {
            Event::Start(tag) => r.start(&tag, before, after, false)?,
            Event::Empty(tag) => r.start(&tag, before, after, true)?,
            Event::End(_) => {
                let open = r.stack.pop().ok_or_else(|| Unreadable {
                    at: before,
                    message: "a closing tag closes nothing".to_string(),
                })?;
                r.tree.nodes[open as usize].span.end = after as u32;
                r.breaks = 0;
                r.labels_up(open);
            }
            Event::Text(_) | Event::GeneralRef(_) | Event::CData(_) => {
                let (start, indent) = r.text.map_or((before, r.line.1), |(s, _, i)| (s, i));
                r.text = Some((start, after, indent));
            }
            Event::Comment(_) | Event::Decl(_) | Event::PI(_) => {
                r.push(Kind::Trivia, Span::new(before, after));
            }
            Event::DocType(_) => {
                return Err(Unreadable {
                    at: before,
                    message: "a DOCTYPE".to_string(),
                });
            }
            Event::Eof => break,
        }
        r.advance_line(before, after);
    }
    if let Some(&open) = r.stack.last() {
        return Err(Unreadable {
            at: r.tree.node(open).span.start as usize,
            message: "an element is not closed".to_string(),
        });
    }
    Ok(r.tree)
}

impl<'a> Reading<'a> {
    /// The white space at the start of the line that starts at `start`.
    fn indent_of_line(&self, start: usize) -> Span {
        let bytes = self.tree.source.as_bytes();
        let end = bytes[start..]
            .iter()
            .position(|&b| b != b' ' && b != b'\t')
            .map_or(bytes.len(), |n| start + n);
        Span::new(start, end)
    }

    /// Notes the line breaks inside `before..after`, so that a node knows its line's indentation.
    fn advance_line(&mut self, before: usize, after: usize) {
        let slice = &self.tree.source.as_bytes()[before..after];
        if let Some(n) = slice.iter().rposition(|&b| b == b'\n') {
            let start = before + n + 1;
            self.line = (start, self.indent_of_line(start));
        }
    }

    /// Makes the pending character data a node, or layout when it is only white space.
    fn flush_text(&mut self) {
        let Some((start, end, line_indent)) = self.text.take() else {
            return;
        };
        let bytes = &self.tree.source.as_bytes()[start..end];
        let lead = bytes.iter().take_while(|&&b| is_space(b)).count();
        if lead == bytes.len() {
            self.breaks += count_breaks(bytes);
            return;
        }
        let trail = bytes.iter().rev().take_while(|&&b| is_space(b)).count();
        self.breaks += count_breaks(&bytes[..lead]);
        // The text's own line: the one its first character stands on.
        let first = start + lead;
        let indent = match bytes[..lead].iter().rposition(|&b| b == b'\n') {
            Some(n) => self.indent_of_line(start + n + 1),
            None => line_indent,
        };
        self.push_at(Kind::Text, Span::new(first, end - trail), indent);
        self.breaks = count_breaks(&bytes[bytes.len() - trail..]);
    }

    fn push(&mut self, kind: Kind, span: Span) -> NodeId {
        let indent = self.line.1;
        self.push_at(kind, span, indent)
    }

    fn push_at(&mut self, kind: Kind, span: Span, indent: Span) -> NodeId {
        let id = self.tree.nodes.len() as NodeId;
        self.tree.nodes.push(Node {
            kind,
            span,
            indent,
            blank_before: self.breaks >= 2,
            same_line: self.breaks == 0,
        });
        self.breaks = 0;
        match self.stack.last() {
            Some(&parent) => {
                if let Kind::Element(e) = &mut self.tree.nodes[parent as usize].kind {
                    e.children.push(id);
                }
            }
            None => self.tree.top.push(id),
        }
        id
    }

    fn start(
        &mut self,
        tag: &BytesStart<'a>,
        before: usize,
        after: usize,
        self_closed: bool,
    ) -> Result<(), Unreadable> {
        let source = self.tree.source;
        let name_len = tag.name().0.len();
        let name = Span::new(before + 1, before + 1 + name_len);
        let first = self.tree.attributes.len() as u32;
        let base = source.as_ptr() as usize;
        for attr in tag.attributes().with_checks(false) {
            let attr = attr.map_err(|e| Unreadable {
                at: before,
                message: format!("malformed attribute: {e}"),
            })?;
            let key_start = (attr.key.0.as_ptr() as usize).wrapping_sub(base);
            let value_start = (attr.value.as_ptr() as usize).wrapping_sub(base);
            let value_end = value_start.wrapping_add(attr.value.len());
            let quote = value_start
                .checked_sub(1)
                .and_then(|q| source.as_bytes().get(q).copied());
            let (Some(quote @ (b'"' | b'\'')), true, true) = (
                quote,
                source
                    .get(key_start..key_start + attr.key.0.len())
                    .is_some(),
                source.get(value_start..value_end).is_some(),
            ) else {
                return Err(Unreadable {
                    at: before,
                    message: "malformed attribute".to_string(),
                });
            };
            self.tree.attributes.push(Attribute {
                name: Span::new(key_start, key_start + attr.key.0.len()),
                value: Span::new(value_start, value_end),
                quote,
            });
        }
        let attributes = first..self.tree.attributes.len() as u32;
        let labels = self.tree.attributes[first as usize..]
            .iter()
            .any(|a| &source[a.name.range()] == "label");
        let id = self.push(
            Kind::Element(Element {
                name,
                attributes,
                children: Vec::new(),
                self_closed,
                labels,
            }),
            Span::new(before, after),
        );
        if self.stack.is_empty() && self.tree.root.is_none() {
            self.tree.root = Some(id);
        }
        if self_closed {
            self.labels_up(id);
        } else {
            self.stack.push(id);
        }
        Ok(())
    }

    /// Tells the parent of a closed element that a label stands inside it.
    fn labels_up(&mut self, closed: NodeId) {
        let labels = matches!(&self.tree.nodes[closed as usize].kind, Kind::Element(e) if e.labels);
        if let (true, Some(&parent)) = (labels, self.stack.last())
            && let Kind::Element(e) = &mut self.tree.nodes[parent as usize].kind
        {
            e.labels = true;
        }
    }
}

fn count_breaks(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| b == b'\n').count()
}

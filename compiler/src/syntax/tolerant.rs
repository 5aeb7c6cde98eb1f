//! A tolerant reading of XML that is being typed: the whole text as a flat tree of elements with
//! the spans [`parse`](super::parse) gives on well-formed XML, never stopping at an error.
//!
//! A half-typed tag ends where the next `<` begins, an attribute value whose closing quote is not
//! typed yet ends at the end of its line (or at a `<`, which no value may hold), an end tag that
//! closes nothing is set aside, and elements left open are closed by their ancestor's end tag or
//! by the end of the text. The scan is one pass, linear in the text (the open-element stack is
//! bounded, so matching an end tag is too). The language server reads the cursor's context from
//! it; it lives beside the parser so that the two are held to the same spans.

use crate::span::Span;
use std::borrow::Cow;
use std::ops::Range;

/// Deeper elements are read as leaves, which keeps end-tag matching linear. The checker refuses
/// missions deeper than 128 levels anyway.
const MAX_DEPTH: usize = 256;

/// The elements of a text, in document order: an element's descendants follow it contiguously.
pub struct Tree<'a> {
    pub text: &'a str,
    pub elements: Vec<Element>,
    attrs: Vec<Attr>,
    /// Comments, CDATA sections, processing instructions, declarations; `bool`: terminated.
    quiet: Vec<(Span, bool)>,
    /// End tags that close no open element (often one being typed); `bool`: has its `>`.
    stray_ends: Vec<(Span, bool)>,
}

#[derive(Clone, Debug)]
pub struct Element {
    /// The name after `<`; empty for a lone `<`.
    pub name: Span,
    /// From `<` to after `>`, or to where the unfinished tag stops.
    pub start_tag: Span,
    /// The start tag has its `>` (or `/>`).
    pub tag_closed: bool,
    pub self_closing: bool,
    pub end_tag: Option<Span>,
    /// The whole element: to the end of its end tag; to the end of its start tag when it has no
    /// content; when it is never closed, to where an enclosing element's end tag begins or to the
    /// end of the text.
    pub span: Span,
    pub parent: Option<usize>,
    /// One past the index of its last descendant.
    subtree_end: usize,
    attrs: (usize, usize),
}

impl Element {
    /// Whether the element holds content: a start tag with `>`, not self-closed, with a name.
    pub fn has_content(&self) -> bool {
        self.tag_closed && !self.self_closing && !self.name.is_empty()
    }
}

#[derive(Clone, Debug)]
pub struct Attr {
    pub name: Span,
    /// The raw value after the opening quote: to the closing quote, or, when that is missing, to
    /// the end of the line or a `<`. None without `=` and a quote.
    pub value: Option<Span>,
    pub quote: u8,
    /// The closing quote is there.
    pub closed: bool,
}

/// The bytes that end a name: white space and markup.
const NAME_ENDS: [bool; 256] = {
    let mut ends = [false; 256];
    let mut i = 0;
    while i < 256 {
        let c = i as u8;
        ends[i] = c.is_ascii_whitespace() || matches!(c, b'/' | b'>' | b'<' | b'=' | b'"' | b'\'');
        i += 1;
    }
    ends
};

fn is_name_byte(c: u8) -> bool {
    !NAME_ENDS[c as usize]
}

/// Where the name that starts at `k` (or would) ends.
pub fn skip_name(b: &[u8], mut k: usize) -> usize {
    while k < b.len() && is_name_byte(b[k]) {
        k += 1;
    }
    k
}

fn skip_ws(b: &[u8], mut k: usize) -> usize {
    while k < b.len() && b[k].is_ascii_whitespace() {
        k += 1;
    }
    k
}

fn find(b: &[u8], from: usize, what: &[u8]) -> Option<usize> {
    if from >= b.len() {
        return None;
    }
    memchr::memmem::find(&b[from..], what).map(|p| from + p)
}

/// A quoted value whose quote is at `q`: (end of the value, closed, where scanning goes on).
fn quoted(b: &[u8], q: usize) -> (usize, bool, usize) {
    let quote = b[q];
    let stop = |from: usize| memchr::memchr2(quote, b'<', &b[from..]).map(|p| from + p);
    let first_newline = |to: usize| memchr::memchr(b'\n', &b[q + 1..to]).map(|p| q + 1 + p);
    match stop(q + 1) {
        Some(p) if b[p] == quote => (p, true, p + 1),
        Some(p) => {
            let end = first_newline(p).unwrap_or(p);
            (end, false, end)
        }
        None => {
            let end = first_newline(b.len()).unwrap_or(b.len());
            (end, false, end)
        }
    }
}

impl<'a> Tree<'a> {
    pub fn new(text: &'a str) -> Tree<'a> {
        let b = text.as_bytes();
        // About one element and one attribute per 40 bytes in real missions.
        let mut tree = Tree {
            text,
            elements: Vec::with_capacity(text.len() / 40),
            attrs: Vec::with_capacity(text.len() / 40),
            quiet: Vec::new(),
            stray_ends: Vec::new(),
        };
        let mut stack: Vec<usize> = Vec::new();
        let mut i = 0;
        while let Some(p) = memchr::memchr(b'<', &b[i.min(b.len())..]) {
            let lt = i + p;
            let rest = &b[lt..];
            let skip_to = |close: &[u8], from: usize| match find(b, from, close) {
                Some(e) => (e + close.len(), true),
                None => (b.len(), false),
            };
            if rest.starts_with(b"<!--") {
                let (end, done) = skip_to(b"-->", lt + 4);
                tree.quiet.push((Span::new(lt, end), done));
                i = end;
            } else if rest.starts_with(b"<![CDATA[") {
                let (end, done) = skip_to(b"]]>", lt + 9);
                tree.quiet.push((Span::new(lt, end), done));
                i = end;
            } else if rest.starts_with(b"<!") {
                let (end, done) = skip_to(b">", lt + 2);
                tree.quiet.push((Span::new(lt, end), done));
                i = end;
            } else if rest.starts_with(b"<?") {
                let (end, done) = skip_to(b"?>", lt + 2);
                tree.quiet.push((Span::new(lt, end), done));
                i = end;
            } else if rest.starts_with(b"</") {
                i = tree.end_tag(lt, &mut stack);
            } else {
                i = tree.start_tag(lt, &mut stack);
            }
        }
        let len = tree.elements.len();
        for open in stack {
            let e = &mut tree.elements[open];
            e.span.end = b.len() as u32;
            e.subtree_end = len;
        }
        tree
    }

    fn end_tag(&mut self, lt: usize, stack: &mut Vec<usize>) -> usize {
        let b = self.text.as_bytes();
        let name_end = skip_name(b, lt + 2);
        let stop = memchr::memchr2(b'>', b'<', &b[name_end..]).map(|p| name_end + p);
        let (end, closed) = match stop {
            Some(k) if b[k] == b'>' => (k + 1, true),
            Some(k) => (k, false),
            None => (b.len(), false),
        };
        let name = &self.text[lt + 2..name_end];
        let depth = if name.is_empty() {
            None
        } else {
            stack.iter().rposition(|&e| self.name(e) == name)
        };
        let Some(depth) = depth else {
            self.stray_ends.push((Span::new(lt, end), closed));
            return end;
        };
        let count = self.elements.len();
        for &open in &stack[depth + 1..] {
            let e = &mut self.elements[open];
            e.span.end = lt as u32;
            e.subtree_end = count;
        }
        let e = &mut self.elements[stack[depth]];
        e.end_tag = Some(Span::new(lt, end));
        e.span.end = end as u32;
        e.subtree_end = count;
        stack.truncate(depth);
        end
    }

    fn start_tag(&mut self, lt: usize, stack: &mut Vec<usize>) -> usize {
        let b = self.text.as_bytes();
        let name_end = skip_name(b, lt + 1);
        let first_attr = self.attrs.len();
        let mut k = name_end;
        let (end, closed, self_closing) = loop {
            k = skip_ws(b, k);
            if k >= b.len() {
                break (b.len(), false, false);
            }
            match b[k] {
                b'>' => break (k + 1, true, false),
                b'/' if b.get(k + 1) == Some(&b'>') => break (k + 2, true, true),
                b'<' => break (k, false, false),
                // A value without a name: skipped whole, so that its quotes stay paired.
                b'"' | b'\'' => k = quoted(b, k).2,
                b'/' | b'=' => k += 1,
                _ => {
                    let name_start = k;
                    k = skip_name(b, k);
                    let mut attr = Attr {
                        name: Span::new(name_start, k),
                        value: None,
                        quote: 0,
                        closed: false,
                    };
                    let eq = skip_ws(b, k);
                    if b.get(eq) == Some(&b'=') {
                        let q = skip_ws(b, eq + 1);
                        k = q;
                        if let Some(&quote @ (b'"' | b'\'')) = b.get(q) {
                            let (value_end, value_closed, next) = quoted(b, q);
                            attr.value = Some(Span::new(q + 1, value_end));
                            attr.quote = quote;
                            attr.closed = value_closed;
                            k = next;
                        }
                    }
                    self.attrs.push(attr);
                }
            }
        };
        let index = self.elements.len();
        let element = Element {
            name: Span::new(lt + 1, name_end),
            start_tag: Span::new(lt, end),
            tag_closed: closed,
            self_closing,
            end_tag: None,
            span: Span::new(lt, end),
            parent: stack.last().copied(),
            subtree_end: index + 1,
            attrs: (first_attr, self.attrs.len()),
        };
        let push = element.has_content() && stack.len() < MAX_DEPTH;
        self.elements.push(element);
        if push {
            stack.push(index);
        }
        end
    }

    pub fn name(&self, e: usize) -> &'a str {
        &self.text[self.elements[e].name.range()]
    }

    pub fn attrs(&self, e: usize) -> &[Attr] {
        let (start, end) = self.elements[e].attrs;
        &self.attrs[start..end]
    }

    /// The indices (into the tree's attributes) of the element's attributes.
    pub fn attr_indices(&self, e: usize) -> Range<usize> {
        let (start, end) = self.elements[e].attrs;
        start..end
    }

    pub fn attr_at(&self, index: usize) -> &Attr {
        &self.attrs[index]
    }

    /// The index (into the tree's attributes) of the element's first attribute called `name`.
    pub fn attr_index(&self, e: usize, name: &str) -> Option<usize> {
        let (start, end) = self.elements[e].attrs;
        (start..end).find(|&i| self.text(self.attrs[i].name) == name)
    }

    pub fn attr(&self, e: usize, name: &str) -> Option<&Attr> {
        self.attr_index(e, name).map(|i| &self.attrs[i])
    }

    pub fn text(&self, s: Span) -> &'a str {
        &self.text[s.range()]
    }

    /// An attribute's value with references replaced (as written when they do not parse), not
    /// trimmed; empty when it has none.
    pub fn value(&self, attr: &Attr) -> Cow<'a, str> {
        let Some(v) = attr.value else {
            return Cow::Borrowed("");
        };
        let raw = self.text(v);
        if raw.contains('&') {
            match quick_xml::escape::unescape(raw) {
                Ok(s) => Cow::Owned(s.into_owned()),
                Err(_) => Cow::Borrowed(raw),
            }
        } else {
            Cow::Borrowed(raw)
        }
    }

    /// The trimmed value of the element's attribute `name`.
    pub fn attr_value(&self, e: usize, name: &str) -> Option<String> {
        self.attr(e, name).map(|a| self.value(a).trim().to_string())
    }

    pub fn children(&self, e: usize) -> impl Iterator<Item = usize> + '_ {
        let end = self.elements[e].subtree_end;
        let mut next = e + 1;
        std::iter::from_fn(move || {
            if next >= end {
                return None;
            }
            let child = next;
            next = self.elements[child].subtree_end;
            Some(child)
        })
    }

    /// Comments, CDATA sections, processing instructions and declarations in document order,
    /// each with whether it is terminated.
    pub fn quiet(&self) -> &[(Span, bool)] {
        &self.quiet
    }

    /// End tags that close no open element, in document order, each with whether it has its
    /// `>`.
    pub fn stray_ends(&self) -> &[(Span, bool)] {
        &self.stray_ends
    }

    /// The comments, terminated or not, in document order.
    pub fn comments(&self) -> impl Iterator<Item = Span> + '_ {
        self.quiet
            .iter()
            .map(|(s, _)| *s)
            .filter(|s| self.text[s.range()].starts_with("<!--"))
    }

    pub fn top_level(&self) -> impl Iterator<Item = usize> + '_ {
        let mut next = 0;
        std::iter::from_fn(move || {
            let e = next;
            let element = self.elements.get(e)?;
            next = element.subtree_end;
            Some(e)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limits::InputLimits;
    use crate::syntax::{ElementId, parse};

    #[test]
    fn the_tree_closes_what_the_author_left_open() {
        let text = "<mission name=\"m\">\n  <task name=\"a\">\n    <action name=\"X\">\n  </task>\n  <task name=\"b\"/>\n";
        let tree = Tree::new(text);
        let names: Vec<(&str, Option<&str>)> = (0..tree.elements.len())
            .map(|e| (tree.name(e), tree.elements[e].parent.map(|p| tree.name(p))))
            .collect();
        assert_eq!(
            names,
            [
                ("mission", None),
                ("task", Some("mission")),
                ("action", Some("task")),
                ("task", Some("mission")),
            ]
        );
        assert_eq!(tree.elements[0].span.end as usize, text.len());
        assert_eq!(tree.children(0).collect::<Vec<_>>(), [1, 3]);
        assert_eq!(tree.children(1).collect::<Vec<_>>(), [2]);
    }

    /// On well-formed missions the tolerant tree is the parser's: the same elements, spans,
    /// attributes and values (every mission under `missions/`, broken ones included, and the
    /// shared corpus beside the repository; without it a notice, or a failure under CI).
    #[test]
    fn agrees_with_the_parser_on_the_shipped_missions() {
        let mut dirs = vec![tml_test_support::root().join("missions")];
        dirs.extend(tml_test_support::skip::shared(
            "agrees_with_the_parser_on_the_shipped_missions on ../shared",
        ));
        let mut seen = 0;
        while let Some(dir) = dirs.pop() {
            for entry in std::fs::read_dir(dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    dirs.push(path);
                    continue;
                }
                if path.extension().is_none_or(|e| e != "xml") {
                    continue;
                }
                let Ok(text) = std::fs::read_to_string(&path) else {
                    continue;
                };
                let (doc, _) = parse(&text, &InputLimits::default());
                if !doc.well_formed {
                    continue;
                }
                let tree = Tree::new(&text);
                let name = path.display();
                assert_eq!(doc.elements.len(), tree.elements.len(), "{name}");
                for (i, el) in doc.elements.iter().enumerate() {
                    let mine = &tree.elements[i];
                    assert_eq!((el.name_span, el.span), (mine.name, mine.span), "{name}");
                    assert_eq!(el.parent().map(|p| p.0 as usize), mine.parent, "{name}");
                    let theirs = doc.attributes(ElementId(i as u32));
                    // The parser keeps the first of duplicated attributes only.
                    let ours: Vec<&Attr> = tree
                        .attrs(i)
                        .iter()
                        .enumerate()
                        .filter(|(k, a)| {
                            !tree.attrs(i)[..*k]
                                .iter()
                                .any(|b| tree.text(b.name) == tree.text(a.name))
                        })
                        .map(|(_, a)| a)
                        .collect();
                    assert_eq!(theirs.len(), ours.len(), "{name}");
                    for (a, b) in theirs.iter().zip(ours) {
                        assert_eq!((a.name_span, a.value_span), (b.name, b.value.unwrap()));
                        assert_eq!(&*a.value, &*tree.value(b), "{name}");
                    }
                }
                seen += 1;
            }
        }
        assert!(seen >= 50, "{seen}");
    }
}

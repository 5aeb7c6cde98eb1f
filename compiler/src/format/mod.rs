//! `tmlc fmt`: one canonical layout of TML (`docs/formatting.md`).
//!
//! A formatter earns trust by never changing what a file means and by leaving a formatted file
//! alone, so both are tested on every mission we have (`tests/fmt.rs`): the formatted mission
//! compiles to the same state machine, and formatting twice changes nothing. To that end the
//! layout is re-made, but everything the author wrote is kept: comments and processing
//! instructions (which move with the element they precede), the XML declaration, attribute
//! values byte for byte, text (an error in TML, still the author's), the BOM and the line
//! breaks. Children move only into the order the language writes them in, and only where the
//! checker gives their order no meaning (`order`).
//!
//! A file that is not well-formed XML is refused with the parser's diagnostics, as the checker
//! gives them; a file with TML errors in well-formed XML is formatted. Everything here is linear
//! in the size of the file.

mod order;
mod print;
mod range;
mod tree;

#[cfg(test)]
mod tests;

use crate::codes;
use crate::diagnostic::{self, Diagnostic, Edit};
use crate::layout::line_ending;
use crate::limits::InputLimits;
use crate::span::Span;
use crate::syntax;
use print::Printer;

/// The file in the canonical layout, or the diagnostics that make it not well-formed XML (those
/// the checker reports, sorted as it sorts them).
pub fn format(text: &str) -> Result<String, Vec<Diagnostic>> {
    let tree = read(text)?;
    Ok(Printer::new(&tree, line_ending(text)).document())
}

/// The edits that lay out the smallest run of whole sibling elements covering `range` (byte
/// offsets), each on lines of its own, at their depth; the whole file when the range reaches
/// outside the root element. The elements of the run keep their order among themselves (their
/// parent's order is the parent's to make); inside them everything is formatted. No edit when
/// that part is formatted already; at most one edit, the part that changes. White space at the
/// edges of `range` is not part of it.
pub fn format_range(text: &str, range: Span) -> Result<Vec<Edit>, Vec<Diagnostic>> {
    let tree = read(text)?;
    let newline = line_ending(text);
    let range = without_blank_edges(
        text,
        (range.start as usize).min(text.len()),
        (range.end as usize).min(text.len()),
    );
    let (span, replacement) = match range::select(&tree, range) {
        Some(selection) => (
            selection.span,
            Printer::new(&tree, newline).siblings(
                &selection.items,
                selection.depth,
                selection.parent,
                selection.handling_before,
            ),
        ),
        None => (
            Span::new(0, text.len()),
            Printer::new(&tree, newline).document(),
        ),
    };
    Ok(changed(text, span, &replacement).into_iter().collect())
}

/// `start..end` without the white space at its edges: a selection of whole lines (from the
/// start of one line to the start of the one after, as editors send it) covers the elements on
/// those lines, not the parent whose white space it reaches into.
fn without_blank_edges(text: &str, mut start: usize, mut end: usize) -> Span {
    let blank = |b: u8| b.is_ascii_whitespace();
    let bytes = text.as_bytes();
    while start < end && blank(bytes[start]) {
        start += 1;
    }
    while end > start && blank(bytes[end - 1]) {
        end -= 1;
    }
    Span::new(start, end)
}

/// The tree of a well-formed text, or the parser's diagnostics.
fn read(text: &str) -> Result<tree::Tree<'_>, Vec<Diagnostic>> {
    let (doc, mut diagnostics) = syntax::parse(text, &InputLimits::DEFAULT);
    if !doc.well_formed {
        diagnostic::sort(&mut diagnostics);
        return Err(diagnostics);
    }
    tree::read(text).map_err(|e| {
        let mut at = e.at.min(text.len());
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        vec![
            Diagnostic::new(codes::XML_SYNTAX, e.message, Span::new(at, at)).with_note(
                "the formatter could not read what the parser accepted; please report this",
            ),
        ]
    })
}

/// The one edit that turns `text[span]` into `replacement`, narrowed to what differs; none when
/// nothing does.
fn changed(text: &str, span: Span, replacement: &str) -> Option<Edit> {
    let old = &text[span.range()];
    if old == replacement {
        return None;
    }
    let mut prefix = old
        .bytes()
        .zip(replacement.bytes())
        .take_while(|(a, b)| a == b)
        .count();
    while !old.is_char_boundary(prefix) || !replacement.is_char_boundary(prefix) {
        prefix -= 1;
    }
    let (old_rest, new_rest) = (&old[prefix..], &replacement[prefix..]);
    let mut suffix = old_rest
        .bytes()
        .rev()
        .zip(new_rest.bytes().rev())
        .take_while(|(a, b)| a == b)
        .count();
    while !old_rest.is_char_boundary(old_rest.len() - suffix)
        || !new_rest.is_char_boundary(new_rest.len() - suffix)
    {
        suffix -= 1;
    }
    let start = span.start as usize + prefix;
    let end = span.end as usize - suffix;
    Some(Edit::new(
        Span::new(start, end),
        &new_rest[..new_rest.len() - suffix],
    ))
}

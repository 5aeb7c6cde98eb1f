//! How a suggestion lays out the lines it inserts: indented as the lines around them are, in the
//! file's own unit (tabs, or as many spaces as its lines step by) and with its own line endings
//! (CRLF kept). Every suggestion that inserts lines goes through here, so that a fix never leaves
//! the file worse laid out than the author wrote it.

use crate::diagnostic::Edit;
use crate::layout::Layout;
use crate::span::Span;
use crate::syntax::{Document, ElementId};
use std::ops::Range;

/// Where a new child element goes among an element's children.
#[derive(Clone, Copy, Debug)]
pub enum Place {
    First,
    Last,
    After(ElementId),
}

/// An element to insert: its text, on one line, and the parts of it left for the author to write
/// (byte offsets into `text`).
pub struct Child<'t> {
    pub text: &'t str,
    pub placeholders: Vec<Range<usize>>,
}

impl<'t> Child<'t> {
    pub fn new(text: &'t str) -> Child<'t> {
        Child {
            text,
            placeholders: Vec::new(),
        }
    }
}

/// The edit that inserts `children` into `parent` at `place`: each on a line of its own,
/// indented as the siblings around it are or one level deeper than `parent`, where `parent`
/// begins its line; inline where it shares its line with what comes before. A self-closed parent
/// is opened and closed around them.
pub fn insert_children(
    doc: &Document,
    layout: &Layout,
    parent: ElementId,
    place: Place,
    children: &[Child],
) -> Edit {
    let element = doc.element(parent);
    let source = layout.source();
    let eol = layout.eol();
    let own_line = layout.begins_line(element.span.start as usize);
    let parent_indent = layout.indent_of(element.span.start as usize);
    let deeper = layout.deeper(parent_indent);
    // The span replaced, what goes before and after the children, and the indentation of the
    // lines they go on (none: inline).
    let (span, before, after, indent): (Span, String, String, Option<String>) = if element
        .self_closing
    {
        let end = element.start_tag.end as usize;
        let close = format!("</{}>", element.name);
        let span = Span::new(end - 2, end);
        if own_line {
            let before = format!(">{eol}{deeper}");
            (
                span,
                before,
                format!("{eol}{parent_indent}{close}"),
                Some(deeper),
            )
        } else {
            (span, ">".to_string(), close, None)
        }
    } else {
        let sibling = match place {
            Place::After(child) => Some((child, false)),
            Place::Last => doc.children(parent).last().map(|c| (c, false)),
            Place::First => doc.children(parent).next().map(|c| (c, true)),
        };
        match sibling {
            Some((child, before_it)) => {
                let child = doc.element(child).span;
                let (start, end) = (child.start as usize, child.end as usize);
                let alone = layout.begins_line(start) && (before_it || layout.ends_line(end));
                let indent = layout.indent_of(start).to_string();
                match (alone, before_it) {
                    (true, true) => {
                        let at = layout.line_start(start);
                        (
                            Span::new(at, at),
                            indent.clone(),
                            eol.to_string(),
                            Some(indent),
                        )
                    }
                    (true, false) => (
                        Span::new(end, end),
                        format!("{eol}{indent}"),
                        String::new(),
                        Some(indent),
                    ),
                    (false, true) => (Span::new(start, start), String::new(), String::new(), None),
                    (false, false) => (Span::new(end, end), String::new(), String::new(), None),
                }
            }
            None => {
                let tag_end = element.start_tag.end as usize;
                let close = source[..element.span.end as usize]
                    .rfind("</")
                    .filter(|&c| c >= tag_end)
                    .unwrap_or(element.span.end as usize);
                if own_line && source[tag_end..close].trim().is_empty() {
                    let before = format!("{eol}{deeper}");
                    let after = format!("{eol}{parent_indent}");
                    (Span::new(tag_end, close), before, after, Some(deeper))
                } else if own_line && layout.begins_line(close) {
                    let at = layout.line_start(close);
                    (
                        Span::new(at, at),
                        deeper.clone(),
                        eol.to_string(),
                        Some(deeper),
                    )
                } else {
                    (Span::new(close, close), String::new(), String::new(), None)
                }
            }
        }
    };
    let between = indent.map_or_else(String::new, |indent| format!("{eol}{indent}"));
    let mut replacement = before;
    let mut placeholders = Vec::new();
    for (i, child) in children.iter().enumerate() {
        if i > 0 {
            replacement.push_str(&between);
        }
        let at = replacement.len();
        placeholders.extend(child.placeholders.iter().map(|p| p.start + at..p.end + at));
        replacement.push_str(child.text);
    }
    replacement.push_str(&after);
    Edit {
        span,
        replacement,
        placeholders,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limits::InputLimits;

    fn apply(source: &str, edit: &Edit) -> String {
        let mut out = source.to_string();
        out.replace_range(edit.span.range(), &edit.replacement);
        out
    }

    /// `text` inserted into the first element named `parent` of `source`.
    fn inserted(source: &str, parent: &str, place: Place) -> String {
        let (doc, diagnostics) = crate::syntax::parse(source, &InputLimits::default());
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        let id = (0..doc.elements.len())
            .map(|i| ElementId(i as u32))
            .find(|&id| doc.element(id).name == parent)
            .unwrap();
        let layout = Layout::of(source);
        let children = [Child::new("<new/>"), Child::new("<two/>")];
        apply(
            source,
            &insert_children(&doc, &layout, id, place, &children),
        )
    }

    #[test]
    fn reads_the_unit_and_the_line_ending() {
        let four = "<a>\n    <b>\n        <c/>\n    </b>\n</a>\n";
        assert_eq!(Layout::of(four).unit(), "    ");
        assert_eq!(Layout::of(four).eol(), "\n");
        let tabs = "<a>\r\n\t<b>\r\n\t\t<c/>\r\n\t</b>\r\n</a>\r\n";
        assert_eq!(Layout::of(tabs).unit(), "\t");
        assert_eq!(Layout::of(tabs).eol(), "\r\n");
        assert_eq!(Layout::of("<a/>").unit(), "  ");
        // One odd line does not outvote the rest.
        let mostly_two = "<a>\n  <b>\n    <c/>\n  </b>\n  <d>\n     <e/>\n  </d>\n  <f>\n    <g/>\n  </f>\n</a>\n";
        assert_eq!(Layout::of(mostly_two).unit(), "  ");
    }

    #[test]
    fn children_go_on_lines_of_their_own_as_their_siblings_are_indented() {
        let source = "<a>\n    <b>\n        <c/>\n    </b>\n</a>\n";
        assert_eq!(
            inserted(source, "b", Place::Last),
            "<a>\n    <b>\n        <c/>\n        <new/>\n        <two/>\n    </b>\n</a>\n"
        );
        assert_eq!(
            inserted(source, "b", Place::First),
            "<a>\n    <b>\n        <new/>\n        <two/>\n        <c/>\n    </b>\n</a>\n"
        );
    }

    #[test]
    fn a_self_closed_parent_is_opened_around_them() {
        let source = "<a>\r\n\t<b/>\r\n</a>\r\n";
        assert_eq!(
            inserted(source, "b", Place::Last),
            "<a>\r\n\t<b>\r\n\t\t<new/>\r\n\t\t<two/>\r\n\t</b>\r\n</a>\r\n"
        );
        assert_eq!(
            inserted("<a><b/></a>", "b", Place::Last),
            "<a><b><new/><two/></b></a>"
        );
    }

    #[test]
    fn an_empty_parent_gets_them_one_level_deeper() {
        assert_eq!(
            inserted("<a>\n  <b></b>\n</a>", "b", Place::Last),
            "<a>\n  <b>\n    <new/>\n    <two/>\n  </b>\n</a>"
        );
        assert_eq!(
            inserted("<a>\n  <b>\n  </b>\n</a>", "b", Place::First),
            "<a>\n  <b>\n    <new/>\n    <two/>\n  </b>\n</a>"
        );
        assert_eq!(
            inserted("<a>\n  <b><!-- keep --></b>\n</a>", "b", Place::First),
            "<a>\n  <b><!-- keep --><new/><two/></b>\n</a>"
        );
    }

    #[test]
    fn children_on_the_parents_line_stay_inline() {
        assert_eq!(
            inserted("<a>\n  <b><c/></b>\n</a>", "b", Place::First),
            "<a>\n  <b><new/><two/><c/></b>\n</a>"
        );
        assert_eq!(
            inserted("<a>\n  <b><c/></b>\n</a>", "b", Place::Last),
            "<a>\n  <b><c/><new/><two/></b>\n</a>"
        );
    }

    #[test]
    fn placeholders_follow_their_child() {
        let source = "<a>\n  <b/>\n</a>";
        let (doc, _) = crate::syntax::parse(source, &InputLimits::default());
        let layout = Layout::of(source);
        let children = [
            Child::new("<x/>"),
            Child {
                text: "<y v=\"\"/>",
                placeholders: std::iter::once(6..6).collect(),
            },
        ];
        let edit = insert_children(&doc, &layout, ElementId(1), Place::Last, &children);
        let at = edit.placeholders[0].start;
        assert_eq!(&edit.replacement[at - 6..at + 3], "<y v=\"\"/>");
    }
}

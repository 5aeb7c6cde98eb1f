//! Formatting part of a file: the smallest run of whole sibling elements that covers a range and
//! stands on lines of its own, re-laid at its depth.

use super::order::Context;
use super::tree::{Kind, NodeId, Tree};
use crate::span::Span;

/// What a range formats: sibling nodes (elements, with the comments between them and those that
/// end the last one's line), their depth and what their parent is read as (`None` for the top
/// of the file).
pub(super) struct Selection {
    pub items: Vec<NodeId>,
    pub depth: usize,
    pub parent: Option<Context>,
    /// An `<event_handling>` stands before them among their siblings (so none of them is the
    /// first, the one the checker reads).
    pub handling_before: bool,
    /// The source they replace: from the start of the first one's line to the end of the last.
    pub span: Span,
}

/// One level of the walk down from the root: the siblings, which of them is on the way down,
/// and what their parent is read as.
struct Level<'t> {
    siblings: &'t [NodeId],
    index: usize,
    parent: Option<Context>,
}

/// The selection for `range`, or `None` when only the whole file covers it (the range reaches
/// outside the root element, or the root shares a line with something else).
pub(super) fn select(tree: &Tree, range: Span) -> Option<Selection> {
    let root = tree.root?;
    let root_span = tree.node(root).span;
    if range.start < root_span.start || range.end > root_span.end {
        return None;
    }
    let index = tree.top.iter().position(|&n| n == root)?;
    let mut path = vec![Level {
        siblings: &tree.top,
        index,
        parent: None,
    }];
    // Down while one child element holds the whole range.
    let mut runs: Vec<Option<(usize, usize)>> = vec![None];
    loop {
        let level = &path[path.len() - 1];
        let id = level.siblings[level.index];
        let context = context_of(tree, level);
        let Some(element) = tree.element(id) else {
            break;
        };
        let children = element.children.as_slice();
        let inside = |n: &NodeId| {
            let s = tree.node(*n).span;
            tree.element(*n).is_some() && s.start <= range.start && range.end <= s.end
        };
        if let Some(index) = children.iter().position(inside) {
            path.push(Level {
                siblings: children,
                index,
                parent: Some(context),
            });
            runs.push(None);
            continue;
        }
        // Several children, or none: the run of those the range touches, if it covers it.
        let touched: Vec<usize> = children
            .iter()
            .enumerate()
            .filter(|(_, n)| {
                let s = tree.node(**n).span;
                tree.element(**n).is_some() && s.start < range.end && range.start < s.end
            })
            .map(|(i, _)| i)
            .collect();
        if let (Some(&first), Some(&last)) = (touched.first(), touched.last()) {
            let last = with_trailing(tree, children, last);
            let covered = tree
                .node(children[first])
                .span
                .to(tree.node(children[last]).span);
            if covered.start <= range.start && range.end <= covered.end {
                path.push(Level {
                    siblings: children,
                    index: first,
                    parent: Some(context),
                });
                runs.push(Some((first, last)));
            }
        }
        break;
    }
    // Up until the run stands on lines of its own.
    while let (Some(level), Some(run)) = (path.last(), runs.last()) {
        let (first, last) = run.unwrap_or((
            level.index,
            with_trailing(tree, level.siblings, level.index),
        ));
        let start = tree.node(level.siblings[first]).span.start as usize;
        let end = tree.node(level.siblings[last]).span.end as usize;
        let source = tree.source;
        let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
        let before = &source[line_start..start];
        let line_end = source[end..].find('\n').map_or(source.len(), |i| end + i);
        let after = &source[end..line_end];
        let blank = |s: &str| s.bytes().all(|b| matches!(b, b' ' | b'\t' | b'\r'));
        // The BOM belongs to the file, not to a line.
        let before = before.strip_prefix('\u{feff}').unwrap_or(before);
        if blank(before) && blank(after) {
            // Trailing white space goes too, the line break stays.
            let end = end + after.strip_suffix('\r').unwrap_or(after).len();
            return Some(Selection {
                items: level.siblings[first..=last].to_vec(),
                depth: path.len() - 1,
                parent: level.parent,
                handling_before: handling_before(tree, &level.siblings[..first]),
                span: Span::new(start - before.len(), end),
            });
        }
        path.pop();
        runs.pop();
    }
    None
}

/// The index of the last of the comments that end the line of `siblings[i]`.
fn with_trailing(tree: &Tree, siblings: &[NodeId], i: usize) -> usize {
    let mut last = i;
    while let Some(&next) = siblings.get(last + 1) {
        let node = tree.node(next);
        if !(matches!(node.kind, Kind::Trivia) && node.same_line) {
            break;
        }
        last += 1;
    }
    last
}

/// What the element on the way down at `level` is read as.
fn context_of(tree: &Tree, level: &Level) -> Context {
    let id = level.siblings[level.index];
    match level.parent {
        None => Context::root(tree, id),
        Some(parent) => parent.child(
            tree.name(id),
            !handling_before(tree, &level.siblings[..level.index]),
        ),
    }
}

fn handling_before(tree: &Tree, siblings: &[NodeId]) -> bool {
    siblings.iter().any(|&n| tree.name(n) == "event_handling")
}

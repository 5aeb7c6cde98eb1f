//! Printing a tree in the canonical layout (`docs/formatting.md`).

use super::order::{self, Context};
use super::tree::{Kind, Node, NodeId, Tree};

/// One level of indentation.
pub const INDENT: &str = "  ";

pub(super) struct Printer<'t, 'a> {
    tree: &'t Tree<'a>,
    out: String,
    newline: &'static str,
    /// The depth of the line being written, for the comments that end it.
    line_depth: usize,
}

impl<'t, 'a> Printer<'t, 'a> {
    pub fn new(tree: &'t Tree<'a>, newline: &'static str) -> Self {
        Printer {
            tree,
            out: String::with_capacity(tree.source.len() + tree.source.len() / 8),
            newline,
            line_depth: 0,
        }
    }

    /// The whole file, with its BOM if it had one, ending in a line break.
    pub fn document(mut self) -> String {
        if self.tree.bom {
            self.out.push('\u{feff}');
        }
        self.sequence(&self.tree.top, 0, None, true, false);
        self.out.push_str(self.newline);
        if !self.tree.bom && self.out.starts_with('\u{feff}') {
            // Text that starts with U+FEFF (an error, still the author's) would become the
            // file's BOM at its first byte.
            self.out.insert_str(0, self.newline);
        }
        self.out
    }

    /// Siblings at `depth` from the start of a line (its indentation included), children of an
    /// element read as `parent` (`None` at the top of the file), after an `<event_handling>` if
    /// `handling_before`: the text that replaces them when a range is formatted.
    pub fn siblings(
        mut self,
        items: &[NodeId],
        depth: usize,
        parent: Option<Context>,
        handling_before: bool,
    ) -> String {
        self.sequence(items, depth, parent, true, handling_before);
        self.out
    }

    fn newline(&mut self) {
        self.out.push_str(self.newline);
    }

    fn indent(&mut self, depth: usize) {
        for _ in 0..depth {
            self.out.push_str(INDENT);
        }
    }

    /// Siblings, each on a line of its own but the comments that end the line before them.
    /// `parent` is `None` at the top of the file; `at_start` says that nothing is written yet on
    /// the current line (else it holds the parent's start tag); `handling_seen`, that an
    /// `<event_handling>` came before them.
    fn sequence(
        &mut self,
        items: &[NodeId],
        depth: usize,
        parent: Option<Context>,
        at_start: bool,
        mut handling_seen: bool,
    ) {
        let tree = self.tree;
        let mut own_line = false;
        for (k, &id) in items.iter().enumerate() {
            let node = tree.node(id);
            let first = k == 0 && at_start;
            if matches!(node.kind, Kind::Trivia) && node.same_line && !first {
                self.out.push(' ');
                self.block(node, self.line_depth);
                continue;
            }
            if !first {
                self.newline();
                if node.blank_before && own_line {
                    self.newline();
                }
            }
            own_line = true;
            self.indent(depth);
            self.line_depth = depth;
            match &node.kind {
                Kind::Element(_) => {
                    let name = tree.name(id);
                    let context = match parent {
                        Some(parent) => parent.child(name, !handling_seen),
                        None if tree.root == Some(id) => Context::root(tree, id),
                        None => Context::Other,
                    };
                    handling_seen |= name == "event_handling";
                    let next_is_argument = || {
                        items[k + 1..]
                            .iter()
                            .find(|&&n| tree.element(n).is_some())
                            .is_some_and(|&n| tree.name(n) == "argument")
                    };
                    self.element(id, depth, context, next_is_argument);
                }
                Kind::Trivia | Kind::Text => self.block(node, depth),
            }
        }
    }

    fn element(
        &mut self,
        id: NodeId,
        depth: usize,
        context: Context,
        next_is_argument: impl Fn() -> bool,
    ) {
        let tree = self.tree;
        let Some(element) = tree.element(id) else {
            return;
        };
        let name = tree.text(element.name);
        self.out.push('<');
        self.out.push_str(name);
        for attribute in tree.attributes(element) {
            let value = tree.text(attribute.value);
            // Single quotes stay only where double ones would need the value escaped.
            let quote = if attribute.quote == b'\'' && value.contains('"') {
                '\''
            } else {
                '"'
            };
            self.out.push(' ');
            self.out.push_str(tree.text(attribute.name));
            self.out.push('=');
            self.out.push(quote);
            self.out.push_str(value);
            self.out.push(quote);
        }
        if element.children.is_empty() {
            // `<action></action>` before an `<argument>` keeps its closing tag: self-closed, it
            // would take the argument as its own (`docs/language.md` 4.7).
            if element.self_closed || name != "action" || !next_is_argument() {
                self.out.push_str("/>");
            } else {
                self.out.push_str("></");
                self.out.push_str(name);
                self.out.push('>');
            }
            return;
        }
        self.out.push('>');
        let children = order::ordered(tree, &element.children, context);
        self.sequence(&children, depth + 1, Some(context), false, false);
        self.newline();
        self.indent(depth);
        self.line_depth = depth;
        self.out.push_str("</");
        self.out.push_str(name);
        self.out.push('>');
    }

    /// A comment, processing instruction, declaration or text: its first line where the printer
    /// stands, the others as written but re-indented by as much as the first line moved, and
    /// every line without trailing white space.
    fn block(&mut self, node: &Node, depth: usize) {
        let tree = self.tree;
        let old = tree.text(node.indent);
        for (i, line) in tree.text(node.span).split('\n').enumerate() {
            let line = line.trim_end_matches([' ', '\t', '\r']);
            if i > 0 {
                self.newline();
                match line.strip_prefix(old) {
                    _ if line.is_empty() => {}
                    Some(rest) => {
                        self.indent(depth);
                        self.out.push_str(rest);
                    }
                    None => self.out.push_str(line),
                }
            } else {
                self.out.push_str(line);
            }
        }
    }
}

//! Folding ranges: every element over several lines and every comment over several lines.
//!
//! As HTML and XML editors fold, an element's end tag stays showing when it begins its line
//! (`<task name="Leg">…` above `</task>`); otherwise the fold runs to the element's last line,
//! but for a line that has more text after the element, which stays showing too (clients fold
//! whole lines). Read with the tolerant scan, so an element left open folds to where it ends.

use super::{Fold, FoldKind};
use tml_compiler::syntax::tolerant::Tree;

pub fn folding_ranges(text: &str) -> Vec<Fold> {
    let tree = Tree::new(text);
    let b = text.as_bytes();
    let newlines: Vec<usize> = memchr::memchr_iter(b'\n', b).collect();
    let line = |offset: usize| newlines.partition_point(|&p| p < offset) as u32;
    // The line of the last byte before `end`, less one when more than white space follows on it.
    // Only the white space next to a place is read, never the rest of its line: a mission
    // written on one line would make that quadratic.
    let blank = |c: &&u8| c.is_ascii_whitespace() && **c != b'\n';
    let last_line = |start: usize, end: usize| {
        let last = line(end.max(start + 1) - 1);
        let after = b[end.min(b.len())..].iter().find(|c| !blank(c));
        match after {
            None | Some(b'\n') => last,
            Some(_) => last.saturating_sub(1),
        }
    };
    let begins_line = |at: usize| {
        let before = b[..at].iter().rev().find(|c| !blank(c));
        matches!(before, None | Some(b'\n'))
    };
    let mut depth = vec![0u32; tree.elements.len()];
    let mut folds = Vec::new();
    for (e, element) in tree.elements.iter().enumerate() {
        depth[e] = element.parent.map_or(0, |p| depth[p] + 1);
        let start = element.span.start as usize;
        let end_line = match element.end_tag {
            Some(end) if begins_line(end.start as usize) => {
                line(end.start as usize).saturating_sub(1)
            }
            _ => last_line(start, element.span.end as usize),
        };
        folds.push(Fold {
            start_line: line(start),
            end_line,
            kind: FoldKind::Element,
            depth: depth[e],
        });
    }
    for comment in tree.comments() {
        let (start, end) = (comment.start as usize, comment.end as usize);
        // Inside the innermost element that holds it.
        let before = tree
            .elements
            .partition_point(|e| (e.span.start as usize) < start);
        let mut enclosing = before.checked_sub(1);
        while let Some(e) = enclosing {
            if tree.elements[e].span.end as usize >= end {
                break;
            }
            enclosing = tree.elements[e].parent;
        }
        folds.push(Fold {
            start_line: line(start),
            end_line: last_line(start, end),
            kind: FoldKind::Comment,
            depth: enclosing.map_or(0, |e| depth[e] + 1),
        });
    }
    folds.retain(|f| f.end_line > f.start_line);
    folds.sort_by_key(|f| (f.start_line, std::cmp::Reverse(f.end_line), f.depth));
    folds.dedup_by_key(|f| (f.start_line, f.end_line));
    folds
}

/// The `limit` outermost folds (a client may ask for fewer), in the order given.
pub fn outermost(mut folds: Vec<Fold>, limit: usize) -> Vec<Fold> {
    if folds.len() > limit {
        let mut by_depth: Vec<(u32, usize)> = folds
            .iter()
            .enumerate()
            .map(|(i, f)| (f.depth, i))
            .collect();
        by_depth.sort_unstable();
        let mut keep = vec![false; folds.len()];
        for &(_, i) in &by_depth[..limit] {
            keep[i] = true;
        }
        let mut k = keep.into_iter();
        folds.retain(|_| k.next().unwrap_or(false));
    }
    folds
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each fold as (first line, last line, kind), 1-based as an editor shows them.
    fn folds(text: &str) -> Vec<(u32, u32, FoldKind)> {
        folding_ranges(text)
            .into_iter()
            .map(|f| (f.start_line + 1, f.end_line + 1, f.kind))
            .collect()
    }

    use FoldKind::{Comment, Element};

    #[test]
    fn folds_as_data() {
        let text = "<mission name=\"m\">
  <!-- Two lines
       of comment. -->
  <task name=\"a\">
    <action name=\"GO_TO_POINT\">
      <argument name=\"coordinates\" value=\"(1, 2, 3)\"/>
    </action>
  </task>
  <task name=\"b\"><action name=\"LAND\"/></task>
  <task name=\"c\"
        ><action name=\"LAND\"/></task> <!-- trailing -->
  <condition parameter=\"BATTERY_CHARGE_PERCENTAGE\"
             comparison=\"less than\"
             value=\"20\"/>
  <!-- one line -->
</mission>
";
        assert_eq!(
            folds(text),
            [
                (1, 15, Element),
                (2, 3, Comment),
                (4, 7, Element),
                (5, 6, Element),
                // `c` ends on a line with more after it, which stays: nothing is left to fold.
                (12, 14, Element),
            ]
        );
    }

    #[test]
    fn unfinished_text_folds_to_where_it_stops() {
        let text = "<mission name=\"m\">\n  <task name=\"a\">\n    <action name=\"LAND\n  <!-- not closed\n\n";
        assert_eq!(
            folds(text),
            [(1, 5, Element), (2, 5, Element), (4, 5, Comment)]
        );
        assert_eq!(folds(""), []);
        assert_eq!(folds("<a>\r\n</a>\r\n"), []);
        assert_eq!(folds("<a>\r\n<b/>\r\n</a>\r\n"), [(1, 2, Element)]);
    }

    #[test]
    fn the_outermost_are_kept() {
        let text = include_str!("../../../../missions/search_5_1.xml");
        let all = folding_ranges(text);
        assert!(all.len() > 10, "{all:?}");
        let kept = outermost(all.clone(), 3);
        assert_eq!(kept.len(), 3);
        assert_eq!(kept[0], all[0]);
        let max = kept.iter().map(|f| f.depth).max().unwrap();
        assert!(
            all.iter()
                .filter(|f| f.depth < max)
                .all(|f| kept.contains(f))
        );
        assert_eq!(outermost(all.clone(), 1000), all);
    }
}

//! The lines that differ between two texts: the one line diff under `tmlc fmt --check`,
//! `tmlc --fix --dry-run` and the edits the language server sends for formatting and fixing.
//!
//! It is imara-diff's Myers diff with git's cost heuristics and its slider post-processing: fast
//! on texts that share almost nothing (a file written with no indentation next to its formatted
//! self: 31 s with a plain patience diff at 47,000 lines) and on the many repeated lines of a
//! mission (where its histogram diff took 20 times as long). No deadline, so the same texts give
//! the same hunks.

use imara_diff::{Algorithm, Diff, InternedInput};
use std::ops::Range;

/// Lines `old` of the old text replaced by lines `new` of the new one (each line with its line
/// break, indices from 0; an empty range inserts or removes).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Hunk {
    pub old: Range<usize>,
    pub new: Range<usize>,
}

/// The hunks that turn `old` into `new`, in order and apart from one another.
pub fn hunks(old: &str, new: &str) -> Vec<Hunk> {
    let input = InternedInput::new(old, new);
    let mut diff = Diff::compute(Algorithm::Myers, &input);
    diff.postprocess_lines(&input);
    diff.hunks()
        .map(|h| Hunk {
            old: h.before.start as usize..h.before.end as usize,
            new: h.after.start as usize..h.after.end as usize,
        })
        .collect()
}

/// The lines of `text`, each with its line break (the last may have none).
pub fn lines(text: &str) -> Vec<&str> {
    text.split_inclusive('\n').collect()
}

/// Where each of [`lines`] starts, then the end of the text: line `i` is `starts[i]..starts[i + 1]`.
pub fn line_starts(text: &str) -> Vec<usize> {
    std::iter::once(0)
        .chain(text.split_inclusive('\n').scan(0, |at, line| {
            *at += line.len();
            Some(*at)
        }))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply(old: &str, new: &str) -> String {
        let (o, n) = (lines(old), lines(new));
        let mut out = String::new();
        let mut at = 0;
        for h in hunks(old, new) {
            assert!(at <= h.old.start);
            out.extend(o[at..h.old.start].iter().copied());
            out.extend(n[h.new.clone()].iter().copied());
            at = h.old.end;
        }
        out.extend(o[at..].iter().copied());
        out
    }

    #[test]
    fn hunks_turn_the_old_text_into_the_new() {
        let cases = [
            ("", ""),
            ("", "a\n"),
            ("a\n", ""),
            ("a\nb\nc\n", "a\nc\n"),
            ("a\nb", "a\nb\n"),
            ("a\r\nb\r\n", "a\nb\n"),
            ("x\ny\nx\ny\n", "y\nx\ny\nx\n"),
        ];
        for (old, new) in cases {
            assert_eq!(apply(old, new), new, "{old:?} -> {new:?}");
        }
        assert_eq!(hunks("a\nb\nc\n", "a\nB\nc\n").len(), 1);
        assert!(hunks("same\n", "same\n").is_empty());
    }

    #[test]
    fn texts_that_share_no_line_give_one_hunk() {
        let old: String = (0..50_000).map(|i| format!("<t n=\"{i}\">\n")).collect();
        let new: String = (0..50_000).map(|i| format!("  <t n=\"{i}\">\n")).collect();
        assert_eq!(
            hunks(&old, &new),
            [Hunk {
                old: 0..50_000,
                new: 0..50_000
            }]
        );
    }
}

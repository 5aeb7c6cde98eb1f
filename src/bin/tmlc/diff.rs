//! Unified diffs of what `tmlc fmt --check` and `tmlc --fix --dry-run` would change, as
//! `diff -u` writes them: `patch` and `git apply` take them back.

use tml_compiler::line_diff::{self, Hunk};

/// Unchanged lines shown around a change; changes closer than twice this share a hunk.
const CONTEXT: usize = 3;

/// A unified diff of the file `name` from its `old` text to its `new` one (each header says
/// which it is: "original", "formatted"), as `diff -u` writes it and `patch` and `git apply`
/// read it; empty when the texts are the same.
pub fn unified(name: &str, old_is: &str, old: &str, new_is: &str, new: &str) -> String {
    let hunks = line_diff::hunks(old, new);
    if hunks.is_empty() {
        return String::new();
    }
    let (old_lines, new_lines) = (line_diff::lines(old), line_diff::lines(new));
    let mut out = format!("--- {name}\t({old_is})\n+++ {name}\t({new_is})\n");
    for group in groups(&hunks) {
        let (first, last) = (&group[0], &group[group.len() - 1]);
        let before = first.old.start.min(CONTEXT);
        let after = (old_lines.len() - last.old.end).min(CONTEXT);
        let (old_start, new_start) = (first.old.start - before, first.new.start - before);
        let (old_end, new_end) = (last.old.end + after, last.new.end + after);
        out.push_str(&format!(
            "@@ -{} +{} @@\n",
            range(old_start, old_end - old_start),
            range(new_start, new_end - new_start)
        ));
        let mut at = old_start;
        for hunk in group {
            write_lines(&mut out, ' ', &old_lines[at..hunk.old.start]);
            write_lines(&mut out, '-', &old_lines[hunk.old.clone()]);
            write_lines(&mut out, '+', &new_lines[hunk.new.clone()]);
            at = hunk.old.end;
        }
        write_lines(&mut out, ' ', &old_lines[at..old_end]);
    }
    out
}

/// The hunks in runs whose changes are close enough to share their context.
fn groups(hunks: &[Hunk]) -> impl Iterator<Item = &[Hunk]> {
    hunks.chunk_by(|a, b| b.old.start - a.old.end <= 2 * CONTEXT)
}

/// A hunk header's range: its first line (from 1) and count; for no lines, the line before.
fn range(start: usize, count: usize) -> String {
    match count {
        0 => format!("{start},0"),
        n => format!("{},{n}", start + 1),
    }
}

fn write_lines(out: &mut String, mark: char, lines: &[&str]) {
    for text in lines {
        out.push(mark);
        out.push_str(text);
        if !text.ends_with('\n') {
            out.push_str("\n\\ No newline at end of file\n");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_close_together_share_a_hunk_and_far_apart_do_not() {
        let old: String = (1..=20).map(|i| format!("l{i}\n")).collect();
        let near = old.replace("l5\n", "five\n").replace("l11\n", "eleven\n");
        assert_eq!(
            unified("f", "a", &old, "b", &near).matches("@@ -").count(),
            1
        );
        let far = old.replace("l2\n", "two\n").replace("l19\n", "nineteen\n");
        let diff = unified("f", "a", &old, "b", &far);
        assert_eq!(diff.matches("@@ -").count(), 2, "{diff}");
        assert!(
            diff.contains("@@ -1,5 +1,5 @@\n l1\n-l2\n+two\n l3\n l4\n l5\n"),
            "{diff}"
        );
        assert!(diff.contains("@@ -16,5 +16,5 @@\n"), "{diff}");
    }

    #[test]
    fn a_missing_last_line_break_is_marked() {
        let diff = unified("f", "a", "x\ny", "b", "x\ny\n");
        assert_eq!(
            diff,
            "--- f\t(a)\n+++ f\t(b)\n@@ -1,2 +1,2 @@\n x\n-y\n\\ No newline at end of file\n+y\n"
        );
        assert_eq!(
            unified("f", "a", "", "b", "x\n"),
            "--- f\t(a)\n+++ f\t(b)\n@@ -0,0 +1,1 @@\n+x\n"
        );
        assert_eq!(unified("f", "a", "same\n", "b", "same\n"), "");
    }
}

//! Unified diffs of what `tmlc fmt --check` and `tmlc --fix --dry-run` would change, as
//! `diff -u` writes them: `patch` and `git apply` take them back.

/// Changed lines (old and new, after the lines both share at the start and the end) past which
/// the diff is one hunk: Myers' algorithm takes time (old + new) × distance, which for unrelated
/// texts of this size is a fraction of a second, and grows with the square.
const MAX_DIFFED_LINES: usize = 16_384;

/// A unified diff of the file `name` from its `old` text to its `new` one (each header says
/// which it is: "original", "formatted"), as `diff -u` writes it and `patch` and `git apply` read
/// it; past [`MAX_DIFFED_LINES`] one hunk replaces the changed part whole.
pub fn unified(name: &str, old_is: &str, old: &str, new_is: &str, new: &str) -> String {
    let (old_header, new_header) = (format!("{name}\t({old_is})"), format!("{name}\t({new_is})"));
    let old_lines: Vec<&str> = old.split_inclusive('\n').collect();
    let new_lines: Vec<&str> = new.split_inclusive('\n').collect();
    let prefix = old_lines
        .iter()
        .zip(&new_lines)
        .take_while(|(a, b)| a == b)
        .count();
    let suffix = old_lines[prefix..]
        .iter()
        .rev()
        .zip(new_lines[prefix..].iter().rev())
        .take_while(|(a, b)| a == b)
        .count();
    let changed = old_lines.len() + new_lines.len() - 2 * (prefix + suffix);
    if changed <= MAX_DIFFED_LINES {
        return similar::TextDiff::configure()
            .algorithm(similar::Algorithm::Patience)
            .diff_lines(old, new)
            .unified_diff()
            .context_radius(3)
            .header(&old_header, &new_header)
            .to_string();
    }
    let before = prefix.min(3);
    let after = suffix.min(3);
    let start = prefix - before;
    let (old_end, new_end) = (
        old_lines.len() - suffix + after,
        new_lines.len() - suffix + after,
    );
    let range = |count: usize| match count {
        0 => format!("{start},0"),
        n => format!("{},{n}", start + 1),
    };
    let mut out = format!(
        "--- {old_header}\n+++ {new_header}\n@@ -{} +{} @@\n",
        range(old_end - start),
        range(new_end - start)
    );
    let mut line = |mark: char, text: &str| {
        out.push(mark);
        out.push_str(text);
        if !text.ends_with('\n') {
            out.push_str("\n\\ No newline at end of file\n");
        }
    };
    for text in &old_lines[start..prefix] {
        line(' ', text);
    }
    for text in &old_lines[prefix..old_lines.len() - suffix] {
        line('-', text);
    }
    for text in &new_lines[prefix..new_lines.len() - suffix] {
        line('+', text);
    }
    for text in &old_lines[old_lines.len() - suffix..old_end] {
        line(' ', text);
    }
    out
}

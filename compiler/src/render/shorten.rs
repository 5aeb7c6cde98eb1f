//! Messages, labels, notes and help as the human rendering prints them: bounded.
//!
//! They quote what the user wrote (`unknown action `...``), and what the user wrote may be a
//! megabyte. Each quoted stretch (between backticks) keeps its first and last characters around
//! `…`, each text keeps its first [`MAX_CHARS`] characters, and control characters show as their
//! pictures. The JSON rendering keeps every text exact.

use super::window::{ELLIPSIS, shown, shown_as_is};
use std::borrow::Cow;

/// The most characters of one quoted stretch shown.
pub const MAX_QUOTED: usize = 100;

/// The most characters of one message, label, note or help shown.
pub const MAX_CHARS: usize = 1000;

/// `text` bounded as the module says; borrowed when nothing needed to change.
pub fn shorten(text: &str) -> Cow<'_, str> {
    if fits(text) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len().min(4 * MAX_CHARS));
    let parts: Vec<&str> = text.split('`').collect();
    // An odd number of parts has every backtick paired; otherwise the last one opens nothing.
    let paired = parts.len() % 2 == 1;
    for (i, part) in parts.iter().enumerate() {
        if i > 0 {
            out.push('`');
        }
        let quoted = i % 2 == 1 && (paired || i + 1 < parts.len());
        if quoted {
            push_quoted(&mut out, part);
        } else {
            out.extend(
                part.chars()
                    .take(MAX_CHARS + 1)
                    .map(|c| shown(c).unwrap_or(c)),
            );
        }
        if out.len() > 4 * MAX_CHARS {
            break;
        }
    }
    if let Some((cut, _)) = out.char_indices().nth(MAX_CHARS) {
        out.truncate(cut);
        out.push(ELLIPSIS);
    }
    Cow::Owned(out)
}

/// Whether `text` is shown as it is: short enough, no quoted stretch too long or on several
/// lines, no character shown as another.
fn fits(text: &str) -> bool {
    text.len() <= MAX_CHARS
        && shown_as_is(text)
        && text
            .split('`')
            .skip(1)
            .step_by(2)
            .all(|quoted| quoted.len() <= MAX_QUOTED && !quoted.contains('\n'))
}

/// A quoted stretch: whole if short, else its ends around `…`; newlines show as `␊` so that a
/// name keeps to one line.
fn push_quoted(out: &mut String, part: &str) {
    let shown_char = |c: char| match c {
        '\n' => '\u{240a}',
        c => shown(c).unwrap_or(c),
    };
    let count = part.chars().take(MAX_QUOTED + 1).count();
    if count <= MAX_QUOTED {
        out.extend(part.chars().map(shown_char));
        return;
    }
    let half = (MAX_QUOTED - 1) / 2;
    out.extend(part.chars().take(half).map(shown_char));
    out.push(ELLIPSIS);
    let tail: Vec<char> = part.chars().rev().take(MAX_QUOTED - 1 - half).collect();
    out.extend(tail.into_iter().rev().map(shown_char));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_texts_are_untouched() {
        assert!(matches!(shorten("no action `X`"), Cow::Borrowed(_)));
        let long = format!("the profile has: {}", "A, ".repeat(100));
        assert_eq!(shorten(&long), long);
    }

    #[test]
    fn a_long_quoted_name_keeps_its_ends() {
        let name = format!("start{}end", "x".repeat(1_000_000));
        let text = format!("no action `{name}`; did you mean `TAKE_OFF`?");
        let short = shorten(&text);
        assert!(short.starts_with("no action `startxxx"), "{short}");
        assert!(
            short.ends_with("xxend`; did you mean `TAKE_OFF`?"),
            "{short}"
        );
        assert_eq!(short.chars().filter(|&c| c == ELLIPSIS).count(), 1);
        assert!(short.chars().count() < MAX_QUOTED + 40);
    }

    #[test]
    fn a_long_text_is_cut() {
        let text = "word ".repeat(100_000);
        let short = shorten(&text);
        assert_eq!(short.chars().count(), MAX_CHARS + 1);
        assert!(short.ends_with(ELLIPSIS));
    }

    #[test]
    fn control_characters_show_and_an_unpaired_backtick_quotes_nothing() {
        assert_eq!(
            shorten("a\u{1b}[31m `b\nc` `d"),
            "a\u{241b}[31m `b\u{240a}c` `d"
        );
    }
}

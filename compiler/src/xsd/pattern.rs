//! XSD regular expressions for the checker's name matching (`profile::names_fold`): every case
//! of every letter, as the Unicode case tables give them, and the runs of `_` and white space
//! that separate words.

use super::write::is_xml_char;
use std::fmt::Write as _;
use std::sync::OnceLock;

/// The pattern matching exactly the texts whose `names_fold` is `folded`: each word's letters in
/// any case, words separated by runs of `_` and white space, runs allowed around them.
pub(super) fn fold_pattern(folded: &str) -> String {
    let sep = class(&separators());
    let words: Vec<&str> = folded.split(' ').filter(|w| !w.is_empty()).collect();
    if words.is_empty() {
        // A spelling of `_` alone: any run of separators with a `_` in it (a blank one is
        // TML0115).
        return format!("{sep}*_{sep}*");
    }
    let mut out = format!("{sep}*");
    for (i, word) in words.iter().enumerate() {
        if i > 0 {
            let _ = write!(out, "{sep}+");
        }
        let chars: Vec<char> = word.chars().collect();
        out.push_str(&word_pattern(&chars));
    }
    let _ = write!(out, "{sep}*");
    out
}

/// The texts whose lower case is `lower`: per character the class of characters whose lower
/// case it is, and, where a character lowers to several (U+0130 to `i` and U+0307), that one.
fn word_pattern(lower: &[char]) -> String {
    let case = case_table();
    let multi: Vec<&(char, String)> = case
        .multi
        .iter()
        .filter(|(_, s)| {
            let s: Vec<char> = s.chars().collect();
            lower.windows(s.len()).any(|w| w == s.as_slice())
        })
        .collect();
    if multi.is_empty() {
        return lower.iter().map(|&l| class(&case.upper_of(l))).collect();
    }
    // Rare: alternatives at each place a multi-character lowering matches.
    fn go(lower: &[char], multi: &[&(char, String)], case: &CaseTable) -> String {
        let Some(&first) = lower.first() else {
            return String::new();
        };
        let mut alternatives = vec![format!(
            "{}{}",
            class(&case.upper_of(first)),
            go(&lower[1..], multi, case)
        )];
        for (c, s) in multi {
            let s: Vec<char> = s.chars().collect();
            if lower.starts_with(&s) {
                alternatives.push(format!(
                    "{}{}",
                    class(&[*c]),
                    go(&lower[s.len()..], multi, case)
                ));
            }
        }
        if alternatives.len() == 1 {
            alternatives.pop().unwrap_or_default()
        } else {
            format!("({})", alternatives.join("|"))
        }
    }
    go(lower, &multi, case)
}

struct CaseTable {
    /// Characters whose lower case is one other character, by that character.
    single: Vec<(char, char)>,
    /// Characters whose lower case is several characters.
    multi: Vec<(char, String)>,
}

impl CaseTable {
    /// Every XML character whose lower case is exactly `l`.
    fn upper_of(&self, l: char) -> Vec<char> {
        let mut out = Vec::new();
        if is_xml_char(l) && lower_is(l, l) {
            out.push(l);
        }
        let start = self.single.partition_point(|&(lower, _)| lower < l);
        out.extend(
            self.single[start..]
                .iter()
                .take_while(|&&(lower, _)| lower == l)
                .map(|&(_, c)| c),
        );
        out.sort_unstable();
        out.dedup();
        out
    }
}

fn lower_is(c: char, l: char) -> bool {
    let mut lower = c.to_lowercase();
    lower.next() == Some(l) && lower.next().is_none()
}

fn case_table() -> &'static CaseTable {
    static TABLE: OnceLock<CaseTable> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut single = Vec::new();
        let mut multi = Vec::new();
        for c in (0..=0x10_FFFFu32).filter_map(char::from_u32) {
            if !is_xml_char(c) {
                continue;
            }
            let lower: String = c.to_lowercase().collect();
            let mut chars = lower.chars();
            match (chars.next(), chars.next()) {
                (Some(l), None) if l != c => single.push((l, c)),
                (Some(_), Some(_)) => multi.push((c, lower)),
                _ => {}
            }
        }
        single.sort_unstable();
        CaseTable { single, multi }
    })
}

/// The characters `str::trim` and `names_fold` take for white space, as XML can carry them.
pub(super) fn whitespace() -> &'static [char] {
    static CHARS: OnceLock<Vec<char>> = OnceLock::new();
    CHARS.get_or_init(|| {
        (0..=0x10_FFFFu32)
            .filter_map(char::from_u32)
            .filter(|c| c.is_whitespace() && is_xml_char(*c))
            .collect()
    })
}

/// What separates the words of a name for `names_fold`: white space and `_`.
fn separators() -> Vec<char> {
    let mut out = whitespace().to_vec();
    out.push('_');
    out.sort_unstable();
    out
}

/// A regular expression matching one of `chars`.
pub(super) fn class(chars: &[char]) -> String {
    match chars {
        [one] => escape_regex(*one),
        _ => format!("[{}]", class_body(chars)),
    }
}

/// The inside of a character class for `chars`, runs written as ranges, XML's four white space
/// characters as `\s`.
pub(super) fn class_body(chars: &[char]) -> String {
    let mut sorted = chars.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let mut out = String::new();
    const XML_SPACE: [char; 4] = ['\t', '\n', '\r', ' '];
    if XML_SPACE.iter().all(|c| sorted.contains(c)) {
        sorted.retain(|c| !XML_SPACE.contains(c));
        out.push_str("\\s");
    }
    let mut i = 0;
    while i < sorted.len() {
        let start = sorted[i];
        let mut end = start;
        while i + 1 < sorted.len() && sorted[i + 1] as u32 == end as u32 + 1 {
            i += 1;
            end = sorted[i];
        }
        out.push_str(&escape_regex(start));
        if end as u32 > start as u32 + 1 {
            out.push('-');
        }
        if end != start {
            out.push_str(&escape_regex(end));
        }
        i += 1;
    }
    out
}

/// One character in an XSD regular expression, escaped when it is a metacharacter.
fn escape_regex(c: char) -> String {
    if "\\|.?*+(){}-[]^".contains(c) {
        format!("\\{c}")
    } else {
        c.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fold_patterns_take_every_case_and_separator() {
        let p = fold_pattern("take off");
        assert!(p.contains("[Kk\u{212A}]"), "{p}");
        assert!(p.contains('_'), "{p}");
        // U+0130 lowers to `i` and U+0307: it stands for both.
        let p = fold_pattern("i\u{307}x");
        assert!(p.contains('\u{130}'), "{p}");
    }
}

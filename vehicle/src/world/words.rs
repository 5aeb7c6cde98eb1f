//! "Did you mean": the closest known spelling to a misspelt key or word.

/// The candidate closest to `written` if it is close enough to be a slip; ties go to the
/// earlier candidate, so the answer never depends on hashing.
pub(super) fn closest<'c>(written: &str, candidates: &[&'c str]) -> Option<&'c str> {
    let folded = fold(written);
    let mut best: Option<(usize, &'c str)> = None;
    for &candidate in candidates {
        let c = fold(candidate);
        let distance = strsim::damerau_levenshtein(&folded, &c);
        let longest = folded.chars().count().max(c.chars().count());
        if distance * 3 > longest {
            continue;
        }
        if best.is_none_or(|(d, _)| distance < d) {
            best = Some((distance, candidate));
        }
    }
    best.map(|(_, c)| c)
}

/// Case, spaces, hyphens and underscores do not tell words apart.
fn fold(word: &str) -> String {
    word.chars()
        .filter(|c| !matches!(c, ' ' | '_' | '-'))
        .flat_map(char::to_lowercase)
        .collect()
}

/// The `help:` line for a misspelling, when a close spelling exists.
pub(super) fn did_you_mean(written: &str, candidates: &[&str]) -> Option<String> {
    closest(written, candidates).map(|c| format!("did you mean `{c}`?"))
}

#[cfg(test)]
mod tests {
    use super::closest;

    #[test]
    fn finds_slips_and_refuses_strangers() {
        let keys = ["max_speed", "max_acceleration", "radius"];
        assert_eq!(closest("max_sped", &keys), Some("max_speed"));
        assert_eq!(closest("MaxSpeed", &keys), Some("max_speed"));
        assert_eq!(closest("radus", &keys), Some("radius"));
        assert_eq!(closest("colour", &keys), None);
    }
}

//! "Did you mean": the closest known spelling to a misspelt name.

use crate::profile::NameIndex;

/// The candidate closest to `written`, if it is close enough to be a plausible slip. Ties go
/// to the earlier candidate, so the answer never depends on hashing.
pub fn closest<'c>(
    written: &str,
    candidates: impl IntoIterator<Item = &'c str>,
) -> Option<&'c str> {
    let folded = crate::profile::names_fold(written);
    let mut best: Option<(usize, &str)> = None;
    for candidate in candidates {
        let c = crate::profile::names_fold(candidate);
        let distance = strsim::damerau_levenshtein(&folded, &c);
        let longest = folded.chars().count().max(c.chars().count());
        let contains =
            !folded.is_empty() && (c.contains(&folded) || folded.contains(&c)) && c.len() > 2;
        if distance * 3 > longest && !contains {
            continue;
        }
        if best.is_none_or(|(d, _)| distance < d) {
            best = Some((distance, candidate));
        }
    }
    best.map(|(_, c)| c)
}

pub fn closest_name<'i>(written: &str, index: &'i NameIndex) -> Option<&'i str> {
    closest(written, index.current_spellings())
}

#[cfg(test)]
mod tests {
    use super::closest;

    #[test]
    fn finds_slips() {
        let names = ["TAKE_OFF", "LAND", "GO_TO_POINT"];
        assert_eq!(closest("TAKEOFF", names), Some("TAKE_OFF"));
        assert_eq!(closest("go_to_pont", names), Some("GO_TO_POINT"));
        assert_eq!(closest("FLY", names), None);
    }
}

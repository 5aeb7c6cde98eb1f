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
    let written_len = folded.chars().count();
    for candidate in candidates {
        let c = crate::profile::names_fold(candidate);
        let candidate_len = c.chars().count();
        let longest = written_len.max(candidate_len);
        let apart = written_len.abs_diff(candidate_len);
        let contains =
            !folded.is_empty() && (c.contains(&folded) || folded.contains(&c)) && c.len() > 2;
        // One name inside the other is as far as their lengths are apart; names whose lengths
        // are too far apart are no slip, and are not compared (a megabyte of name would cost a
        // matrix of a megabyte per candidate).
        let distance = if contains {
            apart
        } else if apart * 3 > longest {
            continue;
        } else {
            strsim::damerau_levenshtein(&folded, &c)
        };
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

    #[test]
    fn a_name_inside_another_is_as_far_as_their_lengths() {
        let names = ["TAKE_OFF", "LAND", "GO_TO_POINT"];
        assert_eq!(closest("GO_TO", names), Some("GO_TO_POINT"));
        assert_eq!(closest("LANDING", names), Some("LAND"));
        // A huge name holding one of them still finds it, and one holding none finds nothing.
        let huge = format!("{}TAKE_OFF{}", "x".repeat(1 << 20), "y".repeat(1 << 20));
        assert_eq!(closest(&huge, names), Some("TAKE_OFF"));
        assert_eq!(closest(&"z".repeat(1 << 20), names), None);
        // As comparing every pair in full would answer.
        let in_full = |written: &str| {
            let folded = crate::profile::names_fold(written);
            let mut best: Option<(usize, &str)> = None;
            for candidate in names {
                let c = crate::profile::names_fold(candidate);
                let distance = strsim::damerau_levenshtein(&folded, &c);
                let longest = folded.chars().count().max(c.chars().count());
                let contains = !folded.is_empty()
                    && (c.contains(&folded) || folded.contains(&c))
                    && c.len() > 2;
                if (distance * 3 <= longest || contains) && best.is_none_or(|(d, _)| distance < d) {
                    best = Some((distance, candidate));
                }
            }
            best.map(|(_, c)| c)
        };
        for written in [
            "TAKEOF",
            "LNAD",
            "go-to-point",
            "GOTOPOINT",
            "TAKE",
            "OFF",
            "LAN",
            "",
            "GO_TO_POINTS",
            "take off now",
            "X",
            "TAKE_OFF_LAND",
        ] {
            assert_eq!(closest(written, names), in_full(written), "{written:?}");
        }
    }
}

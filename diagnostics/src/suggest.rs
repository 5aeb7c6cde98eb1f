//! "Did you mean": the closest known spelling to a misspelt name, one rule for every reader.
//!
//! Names are compared folded ([`fold`]: case, and runs of spaces and underscores, do not tell
//! them apart) by Damerau-Levenshtein distance (strsim). A candidate is a plausible slip when the
//! distance is at most a third of the longer name, or when one name holds the other (then they
//! are as far apart as their lengths). Ties go to the earlier candidate, so the answer never
//! depends on hashing.

/// The candidate closest to `written`, if it is close enough to be a plausible slip.
pub fn closest<'c>(
    written: &str,
    candidates: impl IntoIterator<Item = &'c str>,
) -> Option<&'c str> {
    let folded = fold(written);
    let mut best: Option<(usize, &str)> = None;
    let written_len = folded.chars().count();
    for candidate in candidates {
        let c = fold(candidate);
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

/// Case-folded form with runs of spaces and underscores made one space, so that
/// `go to point`, `Go_To_Point` and `GO_TO_POINT` fold alike.
pub fn fold(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for word in name
        .split(|c: char| c.is_whitespace() || c == '_')
        .filter(|w| !w.is_empty())
    {
        if !out.is_empty() {
            out.push(' ');
        }
        out.extend(word.chars().flat_map(char::to_lowercase));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{closest, fold};

    #[test]
    fn finds_slips() {
        let names = ["TAKE_OFF", "LAND", "GO_TO_POINT"];
        assert_eq!(closest("TAKEOFF", names), Some("TAKE_OFF"));
        assert_eq!(closest("go_to_pont", names), Some("GO_TO_POINT"));
        assert_eq!(closest("FLY", names), None);
        let keys = ["max_speed", "max_acceleration", "radius"];
        assert_eq!(closest("max_sped", keys), Some("max_speed"));
        assert_eq!(closest("MaxSpeed", keys), Some("max_speed"));
        assert_eq!(closest("radus", keys), Some("radius"));
        assert_eq!(closest("colour", keys), None);
    }

    #[test]
    fn ties_go_to_the_earlier_candidate() {
        assert_eq!(closest("cat", ["cab", "car"]), Some("cab"));
        assert_eq!(closest("cat", ["car", "cab"]), Some("car"));
        assert_eq!(closest("x", ["a", "b"]), None);
        assert_eq!(closest("anything", []), None);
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
            let folded = fold(written);
            let mut best: Option<(usize, &str)> = None;
            for candidate in names {
                let c = fold(candidate);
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

    #[test]
    fn folding_ignores_case_and_runs_of_spaces_and_underscores() {
        assert_eq!(fold("  Go__To Point "), "go to point");
        assert_eq!(fold("GO_TO_POINT"), fold("go to point"));
        assert_ne!(fold("go-to-point"), fold("go to point"));
    }
}

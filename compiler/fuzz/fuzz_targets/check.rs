//! Fuzz target `check`: any bytes through `check_bytes` with the built-in profile.
//!
//! Beyond "never panics" (and, under the sanitizer, no memory error, no unbounded recursion),
//! it asserts what every caller relies on: each span of each diagnostic (primary, labels,
//! suggestion edits) lies within the input and, when the input is UTF-8, on character
//! boundaries; diagnostics come sorted by position; a mission is given exactly when there is no
//! error; and both renderers accept the result.

#![no_main]

use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use tml_compiler::check;
use tml_compiler::limits::Limits;
use tml_compiler::profile::Profile;
use tml_compiler::render::{self, SourceFile};

fn profile() -> &'static Profile {
    static PROFILE: OnceLock<Profile> = OnceLock::new();
    PROFILE.get_or_init(Profile::builtin)
}

fuzz_target!(|data: &[u8]| {
    let checked = check::check_bytes(data, profile(), &Limits::default());
    let text = std::str::from_utf8(data).ok();
    for d in &checked.diagnostics {
        let spans = std::iter::once(d.primary.span)
            .chain(d.labels.iter().map(|l| l.span))
            .chain(d.suggestions.iter().flat_map(|s| s.edits.iter().map(|e| e.span)));
        for span in spans {
            assert!(span.start <= span.end, "{}: reversed span {span:?}", d.code);
            assert!(
                span.end as usize <= data.len(),
                "{}: span {span:?} past the end ({} bytes)",
                d.code,
                data.len()
            );
            if let Some(text) = text {
                assert!(
                    text.is_char_boundary(span.start as usize)
                        && text.is_char_boundary(span.end as usize),
                    "{}: span {span:?} cuts a character",
                    d.code
                );
            }
        }
    }
    let keys: Vec<_> = checked
        .diagnostics
        .iter()
        .map(|d| (d.primary.span.start, d.primary.span.end, d.code))
        .collect();
    assert!(keys.windows(2).all(|w| w[0] <= w[1]), "unsorted: {keys:?}");
    assert_eq!(checked.mission.is_some(), checked.error_count() == 0);
    if let Some(text) = text {
        let file = SourceFile {
            name: "fuzz.xml",
            text,
        };
        let _ = render::render_human(&file, &checked.diagnostics);
        let _ = render::json_line(&file, &checked.diagnostics);
    }
});

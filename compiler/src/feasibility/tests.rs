//! The checks on the section 5.1 mission; `tests/feasibility_checks.rs` has one mission per code.

use crate::compile::{Feasibility, Options, compile_source_in};
use crate::limits::InputLimits;
use crate::profile::Profile;
use tml_vehicle::world::default_world;

/// Every diagnostic of compiling `text` in the default world with the built-in profile.
pub(super) fn in_default_world(text: &str) -> Vec<crate::Diagnostic> {
    let world = default_world();
    let compiled = compile_source_in(
        text,
        &Profile::builtin(),
        &InputLimits::default(),
        Options::default(),
        Feasibility::In(&world),
    );
    compiled.diagnostics
}

/// Every diagnostic in the default world: code, primary text, message.
fn findings(text: &str) -> Vec<(String, String, String)> {
    in_default_world(text)
        .iter()
        .map(|d| {
            (
                d.code.to_string(),
                text[d.primary.span.range()].to_string(),
                d.message.clone(),
            )
        })
        .collect()
}

const SEARCH: &str = include_str!("../../../missions/search_5_1.xml");

#[test]
fn the_section_5_1_mission_is_clean_with_avoid_obstacles() {
    assert_eq!(findings(SEARCH), []);
}

#[test]
fn without_avoid_obstacles_its_first_leg_hits_the_pole() {
    let text = SEARCH.replace("<skill name=\"AVOID_OBSTACLES\"/>", "");
    let found = findings(&text);
    assert_eq!(
        found.len(),
        2,
        "the first leg and the handler's way back: {found:?}"
    );
    assert!(
        found
            .iter()
            .all(|(code, at, _)| code == "TML1005" && at == "GO_TO_POINT")
    );
}

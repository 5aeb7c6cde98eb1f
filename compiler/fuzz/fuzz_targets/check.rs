//! Fuzz target `check`: any bytes through `check_bytes` with the built-in profile.
//!
//! Beyond "never panics" (and, under the sanitizer, no memory error, no unbounded recursion),
//! it asserts the invariants every caller relies on, the same ones the property tests assert
//! (`tml_test_support::invariants`).

#![no_main]

use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use tml_compiler::check;
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_test_support::invariants;

fn profile() -> &'static Profile {
    static PROFILE: OnceLock<Profile> = OnceLock::new();
    PROFILE.get_or_init(Profile::builtin)
}

fuzz_target!(|data: &[u8]| {
    let checked = check::check_bytes(data, profile(), &InputLimits::default());
    if let Some(violation) = invariants::violation(data, &checked, profile()) {
        panic!("{violation}");
    }
});

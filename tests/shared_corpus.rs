//! The paper's listings and the real Aerostack files in `../shared`: each draws exactly the
//! diagnostics the dialect notes predict, and their rendering is pinned by snapshots.

mod support;

use support::{check_file, codes_and_lines, display_name, human, json, shared};
use tml_compiler::Level;
use tml_compiler::codes;

fn expect(relative: &str, expected: &[&str]) {
    let Some(dir) = shared(relative) else { return };
    let path = dir.join(relative);
    let (text, checked) = check_file(&path);
    assert_eq!(codes_and_lines(&text, &checked), expected, "{relative}");
    let name = display_name(&path);
    let stem = relative
        .replace('/', "__")
        .trim_end_matches(".xml")
        .to_string();
    snapshot!(
        format!("shared__{stem}.human"),
        human(&name, &text, &checked)
    );
    snapshot!(format!("shared__{stem}.json"), json(&name, &text, &checked));
}

#[test]
fn example1_is_clean() {
    expect("paper/example1_mission.xml", &[]);
}

#[test]
fn appendix_a_reports_exactly_its_slips() {
    expect(
        "paper/appendix_a_imav2016.xml",
        &[
            "TML0113@11", // MEMORIZE_POINT's argument after the self-closed action
            "TML0600@39", // label="yes" on `build map`
            "TML0113@71", // GO_TO_POINT to the door
            "TML0113@76", // ROTATE_YAW's angle
            "TML0600@76", // label="90"
            "TML0113@80", // MOVE_FORWARDS's distance
            "TML0113@88", // GO_TO_POINT to the operating zone
        ],
    );
}

#[test]
fn fragments_get_the_root_error() {
    expect("paper/example2_task_fragment.xml", &["TML0100@1"]);
    expect("paper/example3_event_fragment.xml", &["TML0100@1"]);
}

#[test]
fn d1_files_check_without_errors() {
    expect("corpus/aerostack/d1_square_with_pole.xml", &[]);
    // The one D0 spelling in a D1 file draws only its deprecation warning.
    expect(
        "corpus/aerostack/d1_wiki_example_gregale.xml",
        &["TML0206@105"],
    );
    // `RECOGNIZED_ARUCO_MARKERS equal 0` compares a set with one value: a warning, not an error.
    expect(
        "corpus/aerostack/d1_search_in_a_square_gregale.xml",
        &["TML0404@86"],
    );
}

#[test]
fn d0_file_draws_deprecation_warnings_only() {
    let Some(dir) = shared("d0") else { return };
    let path = dir.join("corpus/aerostack/d0_first_release_test.xml");
    let (text, checked) = check_file(&path);
    assert!(!checked.diagnostics.is_empty());
    for d in &checked.diagnostics {
        assert_eq!(
            (d.level, d.code),
            (Level::Warning, codes::DEPRECATED_D0),
            "{}",
            d.message
        );
        assert!(
            !d.suggestions.is_empty(),
            "every D0 form has a fix-it: {}",
            d.message
        );
    }
    assert!(checked.mission.is_some());
    let stem = "corpus__aerostack__d0_first_release_test";
    snapshot!(
        format!("shared__{stem}.human"),
        human(&display_name(&path), &text, &checked)
    );
    snapshot!(
        format!("shared__{stem}.json"),
        json(&display_name(&path), &text, &checked)
    );
}

#[test]
fn d3_file_gets_the_dialect_error() {
    expect("corpus/aerostack/d3_levant_behaviors.xml", &["TML0102@10"]);
}

#[test]
fn every_shared_file_is_covered() {
    let Some(dir) = shared("coverage") else {
        return;
    };
    let mut seen = Vec::new();
    for sub in ["paper", "corpus/aerostack"] {
        for entry in std::fs::read_dir(dir.join(sub)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "xml") {
                let (_, checked) = check_file(&path);
                let _ = checked;
                seen.push(path.file_name().unwrap().to_string_lossy().into_owned());
            }
        }
    }
    seen.sort();
    let known = [
        "appendix_a_imav2016.xml",
        "d0_first_release_test.xml",
        "d1_search_in_a_square_gregale.xml",
        "d1_square_with_pole.xml",
        "d1_wiki_example_gregale.xml",
        "d3_levant_behaviors.xml",
        "example1_mission.xml",
        "example2_task_fragment.xml",
        "example3_event_fragment.xml",
    ];
    for name in &seen {
        assert!(
            known.contains(&name.as_str()),
            "{name} in ../shared has no expectation in this test yet"
        );
    }
}

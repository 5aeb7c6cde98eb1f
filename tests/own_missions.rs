//! Our own missions in `missions/` check clean: no error and no warning.

mod support;

use support::{check_file, display_name, root};

#[test]
fn shipped_missions_are_clean() {
    let mut count = 0;
    for entry in std::fs::read_dir(root().join("missions")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "xml") {
            let (text, checked) = check_file(&path);
            let rendered = support::human(&display_name(&path), &text, &checked);
            assert!(
                checked.diagnostics.is_empty(),
                "{}:\n{rendered}",
                path.display()
            );
            assert!(checked.mission.is_some());
            count += 1;
        }
    }
    assert!(
        count >= 2,
        "missions/ holds the IMAV 2016 and section 5.1 missions"
    );
}

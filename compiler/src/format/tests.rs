//! What the formatter assumes of the checker, held against the checker itself; the formatter's
//! behaviour is tested as data in `tests/fmt.rs` and `tests/fmt/cases.toml`.

use super::order::Context;
use super::*;
use crate::check::{self, schema};
use crate::codes::Code;
use crate::compile::{self, Options};
use crate::profile::Profile;

fn missions() -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut dirs = vec![tml_test_support::root().join("missions")];
    dirs.extend(tml_test_support::skip::shared(
        "the formatter's reading of ../shared",
    ));
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "xml") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// `order::other_dialect` and the root rule mirror `check::dialect`: the formatter reads a file
/// as a D1 mission exactly when the checker does.
#[test]
fn the_formatter_reads_as_a_mission_what_the_checker_reads_as_one() {
    let refused = [
        codes::ROOT_NOT_MISSION,
        codes::DIALECT_D2,
        codes::DIALECT_D3,
    ];
    let crafted = [
        r#"<mission name="m" macro_task="x"><task name="t"/></mission>"#,
        r#"<mission name="m"><task name="t"><call name="x"/></task></mission>"#,
        r#"<mission name="m"><task name="t"><condition belief="x"/></task></mission>"#,
        r#"<mission name="m" belief="x"><task name="t"/></mission>"#,
        r#"<mission name="m"><task_tree/></mission>"#,
        r#"<event name="e"/>"#,
        r#"<mission name="m"><task name="t"><action name="LAND"/></task></mission>"#,
    ];
    let files = missions();
    assert!(files.len() >= 100);
    let texts = files
        .iter()
        .filter_map(|p| std::fs::read_to_string(p).ok())
        .chain(crafted.iter().map(|s| s.to_string()));
    let profile = Profile::builtin();
    let mut missions = 0;
    for text in texts {
        let Ok(tree) = read(&text) else { continue };
        let Some(root) = tree.root else { continue };
        let checked = check::check_source(&text, &profile, &InputLimits::DEFAULT);
        let checker = !checked
            .diagnostics
            .iter()
            .any(|d| refused.contains(&d.code));
        let formatter = Context::root(&tree, root) == Context::Mission;
        assert_eq!(formatter, checker, "{text}");
        missions += usize::from(formatter);
    }
    assert!(missions >= 90);
}

/// The groups the formatter orders are the children the schema allows (an `<argument>` only
/// after an action, where it moves with it).
#[test]
fn the_formatter_orders_exactly_the_children_the_schema_allows() {
    for (parent, context) in [
        ("mission", Context::Mission),
        ("task", Context::Task),
        ("event", Context::Event),
    ] {
        let allowed = schema::spec(parent).unwrap().children;
        for name in allowed.iter().filter(|&&n| n != "argument") {
            assert!(context.rank(name).is_some(), "{parent} > {name}");
        }
        for name in ["argument", "speed", "event", "mission"] {
            assert!(context.rank(name).is_none(), "{parent} > {name}");
        }
    }
}

/// Why children that name labels keep their order: the checker numbers labels as it first
/// meets them, and that numbering is the state machine's. Here the language's order would put
/// the condition on `b` before the action that memorizes `a`, and renumber both.
#[test]
fn children_that_name_labels_keep_their_order() {
    let written = r#"<mission name="m">
  <task name="Remember">
    <task name="Start">
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="a"/>
      </action>
    </task>
    <condition label="b" comparison="known" value="no"/>
  </task>
  <task name="Go">
    <action name="GO_TO_POINT">
      <argument name="coordinates" label="a"/>
    </action>
  </task>
  <event_handling>
    <event name="Mark">
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="b"/>
      </action>
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="20"/>
      <termination mode="CONTINUE"/>
    </event>
  </event_handling>
</mission>
"#;
    let reordered = written
        .replace(
            "    <condition label=\"b\" comparison=\"known\" value=\"no\"/>\n",
            "",
        )
        .replace(
            "  <task name=\"Remember\">\n",
            "  <task name=\"Remember\">\n    <condition label=\"b\" comparison=\"known\" value=\"no\"/>\n",
        );
    let profile = Profile::builtin();
    let machine = |text: &str| {
        let compiled =
            compile::compile_source(text, &profile, &InputLimits::DEFAULT, Options::default());
        let codes: Vec<Code> = compiled.diagnostics.iter().map(|d| d.code).collect();
        let module = compiled.module.unwrap_or_else(|| panic!("{codes:?}"));
        crate::ir::text::print(&module, &profile)
    };
    assert_ne!(machine(written), machine(&reordered));
    // Only the event moves its condition: its action names a label, the condition none.
    let formatted = format(written).unwrap();
    assert_eq!(machine(&formatted), machine(written));
    assert!(formatted.contains("  <task name=\"Remember\">\n    <task name=\"Start\">"));
    assert!(formatted.contains(
        "<event name=\"Mark\">\n      <condition parameter=\"BATTERY_CHARGE_PERCENTAGE\""
    ));
}

#[test]
fn a_changed_part_is_narrowed_to_whole_characters() {
    let text = "<a>é1</a>";
    let edit = changed(text, Span::new(0, text.len()), "<a>è1</a>").unwrap();
    assert_eq!(edit.span, Span::new(3, 5));
    assert_eq!(edit.replacement, "è");
    assert_eq!(changed(text, Span::new(0, 3), "<a>"), None);
    let edit = changed("aXa", Span::new(0, 3), "aa").unwrap();
    assert_eq!(
        (edit.span, edit.replacement.as_str()),
        (Span::new(1, 2), "")
    );
}

//! Go to definition: from a task reference to the task it denotes, from a memory label that is
//! read to the MEMORIZE_POINTs that write it.
//!
//! The document is read with the tolerant scan of [`context`] rather than `syntax::parse`, which
//! stops at the first XML error: a reference still finds a task written after a half-typed tag.
//! References resolve as the checker resolves them (`check::references::resolve_path`).

use super::context::{self, At, LabelRole, Role};
use tml_compiler::Span;
use tml_compiler::profile::Profile;
use tml_compiler::syntax::tolerant::Tree;

pub fn definition(text: &str, offset: usize, profile: &Profile) -> Vec<Span> {
    let tree = Tree::new(text);
    let o = context::clamp(text, offset);
    let At::AttributeValue { element, attr } = context::locate(&tree, o) else {
        return Vec::new();
    };
    let written = tree.value(tree.attr_at(attr));
    let written = written.trim();
    match context::role(&tree, profile, element, attr) {
        Role::TaskReference => {
            let tasks = context::tasks(&tree);
            context::resolve(&tasks, written)
                .into_iter()
                .map(|t| {
                    let e = tasks[t as usize].element;
                    tree.attr(e, "name")
                        .and_then(|a| a.value)
                        .unwrap_or(tree.elements[e].name)
                })
                .collect()
        }
        Role::Label(LabelRole::Read) => context::label_writes(&tree, profile)
            .into_iter()
            .filter(|(label, _)| label == written)
            .filter_map(|(_, a)| tree.attr_at(a).value)
            .collect(),
        Role::Label(LabelRole::Write)
        | Role::Action
        | Role::Skill
        | Role::ArgumentName(_)
        | Role::ArgumentValue(..)
        | Role::Parameter
        | Role::Comparison { .. }
        | Role::ConditionValue { .. }
        | Role::TaskName
        | Role::EventName
        | Role::Mode
        | Role::Other => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The texts of the spans `definition` gives at `$0`, and the lines they stand on.
    fn targets(marked: &str) -> Vec<(String, usize)> {
        let at = marked.find("$0").expect("a $0 marker");
        let text = marked.replacen("$0", "", 1);
        definition(&text, at, &Profile::builtin())
            .into_iter()
            .map(|s| {
                let line = text[..s.start as usize].matches('\n').count() + 1;
                (text[s.range()].to_string(), line)
            })
            .collect()
    }

    const MISSION: &str = r#"<mission name="m">
  <task name="Survey">
    <task name="Corner"><action name="MEMORIZE_POINT"><argument name="coordinates" label="home"/></action></task>
    <task name="Go"><action name="GO_TO_POINT"><argument name="coordinates" label="home"/></action></task>
  </task>
  <task name="Back">
    <task name="Corner"><action name="STABILIZE"/></task>
    <task name="corner b"><action name="LAND"/></task>
  </task>
  <task name="Again"><action name="REMEMBER_POINT"><argument name="point_name" value="home"/></action></task>
  <event_handling>
    <event name="e">
      $EVENT
      <termination mode="CONTINUE"/>
    </event>
  </event_handling>
</mission>
"#;

    fn event(body: &str) -> String {
        MISSION.replace("$EVENT", body)
    }

    #[test]
    fn definitions_as_data() {
        let cases: Vec<(String, Vec<(&str, usize)>)> = vec![
            (
                event("<condition currentTask=\"Survey/Cor$0ner\"/>"),
                vec![("Corner", 3)],
            ),
            (
                event("<condition current_task=\"Back/Corner$0\"/>"),
                vec![("Corner", 7)],
            ),
            // Ambiguous: every candidate.
            (
                event("<condition currentTask=\"$0Corner\"/>"),
                vec![("Corner", 3), ("Corner", 7)],
            ),
            // Root-anchored wins.
            (
                event("<condition currentTask=\"Back$0\"/>"),
                vec![("Back", 6)],
            ),
            // Case-folded as a fallback.
            (
                event("<condition currentTask=\"CORNER_B$0\"/>"),
                vec![("corner b", 8)],
            ),
            (event("<condition currentTask=\"Nowhere$0\"/>"), vec![]),
            (event("<condition currentTask=\"$0\"/>"), vec![]),
            (
                event(
                    "<condition parameter=\"CURRENT_TASK\" comparison=\"equal\" value=\" Go $0\"/>",
                ),
                vec![("Go", 4)],
            ),
            (
                event("<termination mode=\"JUMP_TO_TASK\" task=\"Again$0\"/>"),
                vec![("Again", 10)],
            ),
            // An unclosed quote at the cursor.
            (
                event("<termination mode=\"JUMP_TO_TASK\" task=\"Survey/Go$0"),
                vec![("Go", 4)],
            ),
            // Labels: from a read to every write, D0 `point_name` included.
            (
                MISSION.replace(
                    "label=\"home\"/></action></task>\n  </task>",
                    "label=\"ho$0me\"/></action></task>\n  </task>",
                ),
                vec![("home", 3), ("home", 10)],
            ),
            (
                event("<condition label=\"home$0\" comparison=\"known\" value=\"yes\"/>"),
                vec![("home", 3), ("home", 10)],
            ),
            // From a write: nothing.
            (
                MISSION.replacen("label=\"home\"", "label=\"$0home\"", 1),
                vec![],
            ),
            (event("<condition label=\"away$0\"/>"), vec![]),
            (event("<condition parameter=\"visualMarker$0\"/>"), vec![]),
        ];
        for (text, want) in cases {
            let got = targets(&text);
            let want: Vec<(String, usize)> =
                want.into_iter().map(|(s, l)| (s.to_string(), l)).collect();
            assert_eq!(got, want, "{text}");
        }
    }

    #[test]
    fn errors_elsewhere_do_not_hide_the_target() {
        // A half-typed tag before the target and a broken end tag after it.
        let text = event("<condition currentTask=\"Back/corner b$0\"/>")
            .replace(
                "<task name=\"Back\">",
                "<task name=\"Back\">\n    <act name=\"\n",
            )
            .replace("</event_handling>", "</event_handlin");
        assert_eq!(targets(&text), [("corner b".to_string(), 10)]);
    }

    /// A profile that makes JUMP_TO_TASK an action with a `task` argument, as some dialects do:
    /// its value is a task reference like any other.
    #[test]
    fn a_jump_action_in_the_profile() {
        let source = format!(
            "{}\n[[action]]\nname = \"JUMP_TO_TASK\"\nbehavior = \"stabilize\"\n\n[[action.argument]]\nname = \"task\"\ntype = \"text\"\nrequired = true\n",
            tml_compiler::profile::BUILTIN_SOURCE
        );
        let profile = tml_compiler::profile::load(&source).unwrap();
        let marked = event(
            "<action name=\"JUMP_TO_TASK\"><argument name=\"task\" value=\"Survey/G$0o\"/></action>",
        );
        let at = marked.find("$0").unwrap();
        let text = marked.replacen("$0", "", 1);
        let got: Vec<&str> = definition(&text, at, &profile)
            .into_iter()
            .map(|s| &text[s.range()])
            .collect();
        assert_eq!(got, ["Go"]);
        let labels: Vec<String> = crate::ide::complete(&text, at, &profile)
            .items
            .into_iter()
            .map(|c| c.label)
            .collect();
        assert_eq!(labels, ["Survey/Go"]);
        assert!(definition(&text, at, &Profile::builtin()).is_empty());
    }
}

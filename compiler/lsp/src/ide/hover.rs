//! Hover: what the attribute value under the cursor means, from the profile and the document.

use super::Hover;
use super::context::{self, At, LabelRole, Role};
use tml_compiler::mission::{Comparison, Mode};
use tml_compiler::profile::describe::{self, Style};
use tml_compiler::profile::{self, ActionId, Found, ParameterId, Profile, SkillId};
use tml_compiler::syntax::tolerant::Tree;

pub fn hover(text: &str, offset: usize, profile: &Profile) -> Option<Hover> {
    let tree = Tree::new(text);
    let o = context::clamp(text, offset);
    let At::AttributeValue { element, attr } = context::locate(&tree, o) else {
        return None;
    };
    let a = tree.attr_at(attr);
    let span = a.value?;
    let value = tree.value(a);
    let written = value.trim();
    let markdown = match context::role(&tree, profile, element, attr) {
        Role::Action => {
            let found = profile.find_action(written)?;
            let id = ActionId(found.id());
            let mut md = action_markdown(profile, id);
            let def = profile.action(id);
            spelling_note(&mut md, written, &def.name, found, |l| &def.legacy[l].name);
            md
        }
        Role::Skill => {
            let found = profile.find_skill(written)?;
            let id = SkillId(found.id());
            let mut md = skill_markdown(profile, id);
            let def = profile.skill(id);
            spelling_note(&mut md, written, &def.name, found, |l| &def.legacy[l]);
            md
        }
        Role::ArgumentName(Some(action)) => {
            let def = profile.action(action);
            let found = def.find_argument(written)?;
            let arg = &def.arguments[found.id() as usize];
            let mut md = argument_markdown(def, arg);
            spelling_note(&mut md, written, &arg.name, found, |l| &arg.legacy[l].name);
            md
        }
        Role::Parameter => {
            let found = profile.find_parameter(written)?;
            let id = ParameterId(found.id());
            let mut md = parameter_markdown(profile, id);
            let def = profile.parameter(id);
            spelling_note(&mut md, written, &def.name, found, |l| &def.legacy[l].name);
            md
        }
        Role::Comparison { .. } => {
            let folded = profile::names_fold(written);
            let (word, meaning) = comparison_meaning(&folded)?;
            format!("**{word}** (comparison): {meaning}")
        }
        Role::Mode => {
            let (mode, spelling) = Mode::ALL
                .iter()
                .find(|(_, s)| profile::names_fold(s) == profile::names_fold(written))?;
            format!("**{spelling}** (termination mode): {}", mode.meaning())
        }
        Role::TaskReference => task_reference_markdown(&tree, written),
        Role::TaskName => {
            let tasks = context::tasks(&tree);
            let t = tasks.iter().position(|t| t.element == element)?;
            format!("Task `{}`", context::path(&tasks, t as u32))
        }
        Role::Label(role) => label_markdown(&tree, profile, written, role),
        Role::ArgumentValue(action, index) => {
            let def = profile.action(action);
            argument_markdown(def, &def.arguments[index])
        }
        Role::ConditionValue {
            parameter: Some(p),
            label: false,
        } => parameter_markdown(profile, p),
        Role::ArgumentName(None) | Role::ConditionValue { .. } | Role::EventName | Role::Other => {
            return None;
        }
    };
    Some(Hover { span, markdown })
}

/// A note when the name is written another way than its canonical spelling.
fn spelling_note<'p>(
    md: &mut String,
    written: &str,
    canonical: &str,
    found: Found,
    legacy: impl Fn(usize) -> &'p String,
) {
    match found {
        Found::Legacy(_, l) => md.push_str(&format!(
            "\n\n*`{}` is the deprecated D0 spelling of `{canonical}`.*",
            legacy(l)
        )),
        Found::Case(..) => md.push_str(&format!("\n\n*Spelt `{canonical}`.*")),
        Found::Current(_) if written != canonical => md.push_str(&format!(
            "\n\n*`{written}` is another name of `{canonical}`.*"
        )),
        Found::Current(_) => {}
    }
}

fn also_written<'s>(md: &mut String, aliases: impl Iterator<Item = &'s str>, legacy: Vec<&str>) {
    let aliases: Vec<String> = aliases.map(|a| format!("`{a}`")).collect();
    if !aliases.is_empty() {
        md.push_str(&format!("\n\nAlso written {}.", aliases.join(", ")));
    }
    if !legacy.is_empty() {
        let legacy: Vec<String> = legacy.iter().map(|a| format!("`{a}`")).collect();
        md.push_str(&format!(
            "\n\nD0 spelling (deprecated): {}.",
            legacy.join(", ")
        ));
    }
}

pub(super) fn action_markdown(profile: &Profile, id: ActionId) -> String {
    let def = profile.action(id);
    let mut md = format!(
        "**{}** (action: {}; {})",
        def.name,
        describe::category(def.category),
        describe::flight(def.flight)
    );
    if !def.doc.is_empty() {
        md.push_str(&format!("\n\n{}", def.doc));
    }
    also_written(
        &mut md,
        def.aliases.iter().map(String::as_str),
        def.legacy.iter().map(|l| l.name.as_str()).collect(),
    );
    if def.arguments.is_empty() {
        md.push_str("\n\nNo arguments.");
        return md;
    }
    if !def.one_of.is_empty() {
        let alternatives: Vec<String> = def
            .one_of
            .iter()
            .map(|alt| {
                alt.iter()
                    .map(|&i| format!("`{}`", def.arguments[i].name))
                    .collect::<Vec<_>>()
                    .join(" with ")
            })
            .collect();
        md.push_str(&format!(
            "\n\nGive exactly one of: {}.",
            alternatives.join("; ")
        ));
    }
    md.push_str("\n\nArguments:");
    for arg in &def.arguments {
        md.push_str(&format!(
            "\n- `{}`: {}",
            arg.name,
            describe::argument_facts(arg, Style::Markdown)
        ));
        if !arg.doc.is_empty() {
            md.push_str(&format!(". {}", arg.doc));
        }
    }
    md
}

pub(super) fn argument_markdown(action: &profile::Action, arg: &profile::Argument) -> String {
    let mut md = format!(
        "**{}** (argument of `{}`): {}",
        arg.name,
        action.name,
        describe::argument_facts(arg, Style::Markdown)
    );
    if !arg.doc.is_empty() {
        md.push_str(&format!("\n\n{}", arg.doc));
    }
    also_written(
        &mut md,
        arg.aliases.iter().map(String::as_str),
        arg.legacy.iter().map(|l| l.name.as_str()).collect(),
    );
    md
}

pub(super) fn skill_markdown(profile: &Profile, id: SkillId) -> String {
    let def = profile.skill(id);
    let mut md = format!("**{}** (skill)", def.name);
    if !def.doc.is_empty() {
        md.push_str(&format!("\n\n{}", def.doc));
    }
    let fed: Vec<String> = profile
        .parameters
        .iter()
        .filter(|p| p.skill == Some(id))
        .map(|p| format!("`{}`", p.name))
        .collect();
    if fed.is_empty() {
        md.push_str("\n\nFeeds no parameter.");
    } else {
        md.push_str(&format!(
            "\n\nFeeds {} (no value while the skill is off).",
            fed.join(", ")
        ));
    }
    also_written(
        &mut md,
        def.aliases.iter().map(String::as_str),
        def.legacy.iter().map(String::as_str).collect(),
    );
    md
}

pub(super) fn parameter_markdown(profile: &Profile, id: ParameterId) -> String {
    let def = profile.parameter(id);
    let mut md = format!(
        "**{}** (parameter): {}",
        def.name,
        describe::parameter_facts(profile, def, Style::Markdown)
    );
    if !def.doc.is_empty() {
        md.push_str(&format!("\n\n{}", def.doc));
    }
    also_written(
        &mut md,
        def.aliases.iter().map(String::as_str),
        def.legacy.iter().map(|l| l.name.as_str()).collect(),
    );
    md
}

/// A comparison word (folded) with its canonical spelling and meaning; `known` and D0's `less`
/// included.
pub(super) fn comparison_meaning(folded: &str) -> Option<(&'static str, &'static str)> {
    if folded == "known" {
        return Some((
            "known",
            "with `value=\"yes\"`, holds once the memory label has been memorized; with `no`, before",
        ));
    }
    if folded == "less" {
        return Some(("less", "the D0 spelling of `less than` (deprecated)"));
    }
    let (c, spelling) = Comparison::ALL.iter().find(|(_, s)| *s == folded)?;
    Some((spelling, c.meaning()))
}

fn task_reference_markdown(tree: &Tree, written: &str) -> String {
    let tasks = context::tasks(tree);
    let found = context::resolve(&tasks, written);
    let describe = |t: u32| {
        let e = tasks[t as usize].element;
        let subtasks = tasks.iter().filter(|c| c.parent == Some(t)).count();
        let body = if subtasks > 0 {
            format!("{subtasks} subtask{}", if subtasks == 1 { "" } else { "s" })
        } else {
            tree.children(e)
                .find(|&c| tree.name(c) == "action")
                .and_then(|c| tree.attr_value(c, "name"))
                .map_or_else(|| "no action".to_string(), |a| format!("action `{a}`"))
        };
        format!("`{}` ({body})", context::path(&tasks, t))
    };
    match found.as_slice() {
        [] => format!("No task matches `{written}`."),
        [one] => format!("Task {}", describe(*one)),
        many => {
            let mut md = format!("`{written}` matches {} tasks:", many.len());
            for &t in many.iter().take(8) {
                md.push_str(&format!("\n- {}", describe(t)));
            }
            md
        }
    }
}

fn label_markdown(tree: &Tree, profile: &Profile, label: &str, role: LabelRole) -> String {
    let writes = context::label_writes(tree, profile)
        .into_iter()
        .filter(|(l, _)| l == label)
        .count();
    let verb = match role {
        LabelRole::Write => "memorized here",
        LabelRole::Read => "read here",
    };
    format!(
        "Memory label `{label}`, {verb}; memorized by {writes} MEMORIZE_POINT{}.",
        if writes == 1 { "" } else { "s" }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hover_at(marked: &str) -> Option<Hover> {
        let at = marked.find("$0").expect("a $0 marker");
        let text = marked.replacen("$0", "", 1);
        hover(&text, at, &Profile::builtin())
    }

    fn wrap(events: &str, body: &str) -> String {
        format!(
            "<mission name=\"m\">\n  <task name=\"Take off\"><action name=\"TAKE_OFF\"/></task>\n  <task name=\"Leg\">\n    <task name=\"Go\">{body}</task>\n  </task>\n  <event_handling>{events}</event_handling>\n</mission>\n"
        )
    }

    #[test]
    fn hovers_as_data() {
        let cases: &[(&str, &[&str])] = &[
            (
                "<action name=\"GO_TO_$0POINT\"/>",
                &[
                    "**GO_TO_POINT**",
                    "translation",
                    "Fly to a point",
                    "Give exactly one of: `coordinates`; `relative coordinates`",
                    "- `coordinates`: point (x, y, z), in m, or a memory label",
                    "- `relative coordinates`: point",
                ],
            ),
            (
                "<action name=\"WAIT$0\"/>",
                &[
                    "- `duration`: number, in s, required, at least 0. How long",
                    "D0 spelling (deprecated): `HOVER`",
                ],
            ),
            ("<action name=\"FLIP\"/>$0", &[]),
            (
                "<action name=\"HOV$0ER\"/>",
                &[
                    "**WAIT**",
                    "`HOVER` is the deprecated D0 spelling of `WAIT`",
                ],
            ),
            (
                "<action name=\"go to point$0\"/>",
                &["**GO_TO_POINT**", "Spelt `GO_TO_POINT`"],
            ),
            (
                "<action name=\"FLIP\"><argument name=\"direction\" value=\"$0\"/></action>",
                &["one of `front`, `back`, `left`, `right`", "default `front`"],
            ),
            ("<action name=\"TAKE_OFF\"$0/>", &[]),
            (
                "<skill name=\"RECOGNIZE_ARUCO$0_MARKERS\"/>",
                &[
                    "**RECOGNIZE_ARUCO_MARKERS** (skill)",
                    "Feeds `RECOGNIZED_ARUCO_MARKERS`",
                ],
            ),
            (
                "<behavior name=\"avoidingObstacles$0\"/>",
                &[
                    "**AVOID_OBSTACLES**",
                    "Feeds no parameter",
                    "deprecated D0 spelling",
                ],
            ),
            (
                "<action name=\"WAIT\"><argument name=\"ti$0me\" value=\"1\"/></action>",
                &[
                    "**duration** (argument of `WAIT`): number, in s",
                    "How long to hover",
                    "`time` is another name of `duration`",
                ],
            ),
            (
                "<action name=\"GO_TO_POINT\"/><argument name=\"point$0\" value=\"(1, 2, 3)\"/>",
                &["**coordinates** (argument of `GO_TO_POINT`)"],
            ),
            (
                "<condition parameter=\"BATTERY$0_CHARGE_PERCENTAGE\" comparison=\"less than\" value=\"20\"/>",
                &[
                    "**BATTERY_CHARGE_PERCENTAGE** (parameter): number, in %, from 0 to 100, given by the vehicle",
                    "remaining charge",
                ],
            ),
            (
                "<condition parameter=\"Item A found$0\"/>",
                &["yes or no", "fed by the skill `RECOGNIZE_ITEMS`"],
            ),
            (
                "<condition parameter=\"CURRENT_TASK$0\"/>",
                &["task path", "the runtime: the task that is running"],
            ),
            (
                "<condition parameter=\"x\" comparison=\"less$0 than\" value=\"1\"/>",
                &["**less than** (comparison): holds while the parameter is below the value"],
            ),
            (
                "<condition label=\"x\" comparison=\"known$0\" value=\"yes\"/>",
                &["**known** (comparison)"],
            ),
            (
                "<termination mode=\"JUMP_TO_TASK$0\" task=\"Go\"/>",
                &["**JUMP_TO_TASK** (termination mode): continue at the task"],
            ),
            (
                "<termination mode=\"abort_mission$0\"/>",
                &["**ABORT_MISSION** (termination mode): stop the mission, aborted"],
            ),
            ("<ending step=\"CONTINUE$0\"/>", &["**CONTINUE**"]),
            (
                "<condition parameter=\"observed_color\" comparison=\"equal\" value=\"re$0d\"/>",
                &["**observed_color** (parameter): word, one of `red`"],
            ),
            (
                "<condition label=\"x\" comparison=\"known\" value=\"yes$0\"/>",
                &[],
            ),
        ];
        for (body, expected) in cases {
            let text = if body.contains("<condition")
                || body.contains("<termination")
                || body.contains("<ending")
            {
                wrap(&format!("<event name=\"e\">{body}</event>"), "")
            } else {
                wrap("", body)
            };
            let got = hover_at(&text);
            if expected.is_empty() {
                assert_eq!(got, None, "{body}");
                continue;
            }
            let got = got.unwrap_or_else(|| panic!("no hover for {body}"));
            for e in *expected {
                assert!(
                    got.markdown.contains(e),
                    "{body}: {e:?} not in\n{}",
                    got.markdown
                );
            }
        }
    }

    #[test]
    fn the_span_is_the_value() {
        let text = "<mission name=\"m\"><task name=\"t\"><action name=\"LAND\"/></task></mission>";
        let at = text.find("LAND").unwrap() + 2;
        let h = hover(text, at, &Profile::builtin()).unwrap();
        assert_eq!(&text[h.span.range()], "LAND");
    }

    #[test]
    fn tasks_and_labels() {
        let text = wrap(
            "<event name=\"e\"><condition currentTask=\"Go$0\"/><termination mode=\"CONTINUE\"/></event>",
            "<action name=\"MEMORIZE_POINT\"><argument name=\"coordinates\" label=\"home\"/></action>",
        );
        let h = hover_at(&text).unwrap();
        assert_eq!(h.markdown, "Task `Leg/Go` (action `MEMORIZE_POINT`)");
        let text = text.replace("currentTask=\"Go$0\"", "currentTask=\"Leg$0\"");
        assert_eq!(hover_at(&text).unwrap().markdown, "Task `Leg` (1 subtask)");
        let text = text.replace("currentTask=\"Leg$0\"", "current_task=\"Nope$0\"");
        assert_eq!(hover_at(&text).unwrap().markdown, "No task matches `Nope`.");
        let text = text
            .replace("label=\"home\"", "label=\"ho$0me\"")
            .replace("Nope$0", "Nope");
        assert!(
            hover_at(&text)
                .unwrap()
                .markdown
                .contains("Memory label `home`, memorized here; memorized by 1 MEMORIZE_POINT.")
        );
        let text = text
            .replace("name=\"Go\">", "name=\"G$0o\">")
            .replace("ho$0me", "home");
        assert_eq!(hover_at(&text).unwrap().markdown, "Task `Leg/Go`");
    }

    #[test]
    fn unicode_and_unclosed_quotes() {
        let text = "<mission name=\"é 😀 ü\">\n<task name=\"😀\"><action name=\"LAND$0";
        let h = hover_at(text).unwrap();
        assert!(h.markdown.starts_with("**LAND**"));
        let text = "<mission name=\"é 😀 ü\">\n<task name=\"😀\"><action name=\"LA$0ND\n</task>";
        assert!(hover_at(text).unwrap().markdown.starts_with("**LAND**"));
    }
}

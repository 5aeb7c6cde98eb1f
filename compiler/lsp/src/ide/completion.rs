//! Completion: names from the profile, values of their types, and the document's own tasks and
//! memory labels, by where the cursor is.
//!
//! D0 spellings (`HOVER`, `avoidingObstacles`, `point_name`, `<behavior>`, `<ending>`...) are
//! offered after the current ones, marked deprecated, so that an editor can show them struck
//! through: they still check, with a warning. The editor filters by what is typed (`replace` is
//! the whole word or value under the cursor, and a missing closing quote is part of `insert`);
//! only the document's tasks and labels, thousands in a large mission, are filtered here first,
//! loosely enough (the typed characters in order) never to hide one the editor would show, and
//! at most [`MAX_DOCUMENT_ITEMS`] of them are given, the best matches first (the name starts
//! with what is typed, then holds it, then holds its characters in order), the list marked
//! incomplete so that the editor asks again as more is typed (as clangd does).

use super::context::{self, At, Role};
use super::{Completion, CompletionKind, Completions, hover};
use std::collections::{HashMap, HashSet};
use tml_compiler::Span;
use tml_compiler::check::schema;
use tml_compiler::mission::{Comparison, Mode};
use tml_compiler::profile::describe::{self, Style};
use tml_compiler::profile::{ActionId, ArgType, Found, ParamType, ParameterId, Profile, SkillId};
use tml_compiler::syntax::tolerant::Tree;

/// The most of the document's own tasks or labels offered at once.
pub const MAX_DOCUMENT_ITEMS: usize = 1000;

pub fn complete(text: &str, offset: usize, profile: &Profile) -> Completions {
    let tree = Tree::new(text);
    let o = context::clamp(text, offset);
    let mut incomplete = false;
    let items = match context::locate(&tree, o) {
        At::AttributeValue { element, attr } => {
            values(&tree, profile, element, attr, o, &mut incomplete)
        }
        At::ElementName { element, word } => elements(&tree, element, word),
        At::AttributeName { element, word } => attributes(&tree, element, word),
        At::EndTagName { word, open } => open
            .map(|e| {
                let name = tree.name(e);
                vec![item(name, CompletionKind::Element, word, name.to_string())]
            })
            .unwrap_or_default(),
        At::Content { .. } | At::Nowhere => Vec::new(),
    };
    Completions { items, incomplete }
}

fn item(label: &str, kind: CompletionKind, replace: Span, insert: String) -> Completion {
    Completion {
        label: label.to_string(),
        kind,
        detail: None,
        documentation: None,
        replace,
        insert,
        deprecated: false,
    }
}

/// Text for an attribute value between `quote`s, with the closing quote when it is missing.
struct ValueSlot {
    replace: Span,
    quote: u8,
    close: bool,
}

impl ValueSlot {
    fn insert(&self, value: &str) -> String {
        let mut out = context::escape(value, self.quote);
        if self.close {
            out.push(self.quote as char);
        }
        out
    }

    fn item(&self, label: &str, kind: CompletionKind) -> Completion {
        item(label, kind, self.replace, self.insert(label))
    }
}

fn values(
    tree: &Tree,
    profile: &Profile,
    element: usize,
    attr: usize,
    o: usize,
    incomplete: &mut bool,
) -> Vec<Completion> {
    let a = tree.attr_at(attr);
    let Some(replace) = a.value else {
        return Vec::new();
    };
    // What is typed before the cursor, as the editor filters by it.
    let typed = tree.text(Span::new(replace.start as usize, o)).trim_start();
    let slot = ValueSlot {
        replace,
        quote: a.quote,
        close: !a.closed,
    };
    match context::role(tree, profile, element, attr) {
        Role::Action => actions(profile, &slot),
        Role::Skill => skills(profile, &slot),
        Role::ArgumentName(Some(action)) => {
            let given = context::argument_action(tree, element)
                .map(|a| context::given_arguments(tree, profile, a, action, element))
                .unwrap_or_default();
            arguments(profile, action, &given, &slot)
        }
        Role::ArgumentValue(action, index) => {
            let arg = &profile.action(action).arguments[index];
            match arg.ty {
                ArgType::Enum => words(&arg.values, &slot),
                ArgType::Bool => yes_no(&slot),
                ArgType::Number | ArgType::Integer | ArgType::Point | ArgType::Text => Vec::new(),
            }
        }
        Role::Parameter => parameters(profile, &slot),
        Role::Comparison { parameter, label } => comparisons(profile, parameter, label, &slot),
        Role::ConditionValue { label: true, .. } => yes_no(&slot),
        Role::ConditionValue {
            parameter: Some(p), ..
        } => {
            let def = profile.parameter(p);
            match def.ty {
                ParamType::Enum => words(&def.values, &slot),
                ParamType::Bool => yes_no(&slot),
                ParamType::Number | ParamType::Set | ParamType::Task => Vec::new(),
            }
        }
        Role::TaskReference => tasks(tree, typed, &slot, incomplete),
        Role::Label(context::LabelRole::Read) => labels(tree, profile, typed, &slot, incomplete),
        Role::Mode => modes(&slot),
        Role::ArgumentName(None)
        | Role::ConditionValue { .. }
        | Role::Label(context::LabelRole::Write)
        | Role::TaskName
        | Role::EventName
        | Role::Other => Vec::new(),
    }
}

/// The current spellings of a name index (canonical names and aliases), then the legacy ones.
fn spellings<'p>(
    current: impl Iterator<Item = &'p str>,
    legacy: impl Iterator<Item = (&'p str, u32)>,
    find: impl Fn(&str) -> Option<Found>,
) -> Vec<(&'p str, u32, bool)> {
    let mut out: Vec<(&str, u32, bool)> = current
        .filter_map(|s| find(s).map(|f| (s, f.id(), false)))
        .collect();
    out.extend(legacy.map(|(s, id)| (s, id, true)));
    out
}

fn actions(profile: &Profile, slot: &ValueSlot) -> Vec<Completion> {
    let legacy = profile
        .actions
        .iter()
        .enumerate()
        .flat_map(|(i, a)| a.legacy.iter().map(move |l| (l.name.as_str(), i as u32)));
    spellings(profile.action_spellings(), legacy, |s| {
        profile.find_action(s)
    })
    .into_iter()
    .map(|(spelling, id, deprecated)| {
        let def = profile.action(ActionId(id));
        let arguments: Vec<&str> = def.arguments.iter().map(|a| a.name.as_str()).collect();
        let mut detail = describe::category(def.category).to_string();
        if !arguments.is_empty() {
            detail.push_str(&format!(": {}", arguments.join(", ")));
        }
        if spelling != def.name {
            detail = format!("{} ({detail})", def.name);
        }
        Completion {
            detail: Some(detail),
            documentation: Some(hover::action_markdown(profile, ActionId(id))),
            deprecated,
            ..slot.item(spelling, CompletionKind::Action)
        }
    })
    .collect()
}

fn skills(profile: &Profile, slot: &ValueSlot) -> Vec<Completion> {
    let legacy = profile
        .skills
        .iter()
        .enumerate()
        .flat_map(|(i, s)| s.legacy.iter().map(move |l| (l.as_str(), i as u32)));
    spellings(profile.skill_spellings(), legacy, |s| profile.find_skill(s))
        .into_iter()
        .map(|(spelling, id, deprecated)| {
            let def = profile.skill(SkillId(id));
            Completion {
                detail: (spelling != def.name).then(|| def.name.clone()),
                documentation: Some(hover::skill_markdown(profile, SkillId(id))),
                deprecated,
                ..slot.item(spelling, CompletionKind::Skill)
            }
        })
        .collect()
}

fn arguments(
    profile: &Profile,
    action: ActionId,
    given: &[usize],
    slot: &ValueSlot,
) -> Vec<Completion> {
    let def = profile.action(action);
    let legacy = def
        .arguments
        .iter()
        .enumerate()
        .flat_map(|(i, a)| a.legacy.iter().map(move |l| (l.name.as_str(), i as u32)));
    spellings(def.argument_spellings(), legacy, |s| def.find_argument(s))
        .into_iter()
        .filter(|(_, index, _)| {
            let i = *index as usize;
            // Not given yet, and not excluded by an argument of another `one_of` alternative.
            let excluded = |g: &usize| {
                def.one_of
                    .iter()
                    .any(|alt| alt.contains(&i) && !alt.contains(g))
                    && def
                        .one_of
                        .iter()
                        .any(|alt| alt.contains(g) && !alt.contains(&i))
            };
            !given.contains(&i) && !given.iter().any(excluded)
        })
        .map(|(spelling, index, deprecated)| {
            let arg = &def.arguments[index as usize];
            let mut detail = describe::argument_facts(arg, Style::Markdown);
            if spelling != arg.name {
                detail = format!("{} ({detail})", arg.name);
            }
            Completion {
                detail: Some(detail),
                documentation: Some(hover::argument_markdown(def, arg)),
                deprecated,
                ..slot.item(spelling, CompletionKind::Argument)
            }
        })
        .collect()
}

fn parameters(profile: &Profile, slot: &ValueSlot) -> Vec<Completion> {
    let legacy = profile
        .parameters
        .iter()
        .enumerate()
        .flat_map(|(i, p)| p.legacy.iter().map(move |l| (l.name.as_str(), i as u32)));
    spellings(profile.parameter_spellings(), legacy, |s| {
        profile.find_parameter(s)
    })
    .into_iter()
    .map(|(spelling, id, deprecated)| {
        let def = profile.parameter(ParameterId(id));
        let mut detail = describe::parameter_facts(profile, def, Style::Markdown);
        if spelling != def.name {
            detail = format!("{} ({detail})", def.name);
        }
        Completion {
            detail: Some(detail),
            documentation: Some(hover::parameter_markdown(profile, ParameterId(id))),
            deprecated,
            ..slot.item(spelling, CompletionKind::Parameter)
        }
    })
    .collect()
}

fn words(values: &[String], slot: &ValueSlot) -> Vec<Completion> {
    values
        .iter()
        .map(|v| slot.item(v, CompletionKind::Value))
        .collect()
}

fn yes_no(slot: &ValueSlot) -> Vec<Completion> {
    ["yes", "no"]
        .iter()
        .map(|v| slot.item(v, CompletionKind::Value))
        .collect()
}

/// The comparisons that fit the parameter's type (all, and `known`, when it is not known yet;
/// only `known` on a label), as the checker accepts them (`equal` on a set draws a warning, so
/// `includes` comes first there).
fn comparisons(
    profile: &Profile,
    parameter: Option<ParameterId>,
    label: bool,
    slot: &ValueSlot,
) -> Vec<Completion> {
    use Comparison::*;
    let mut words: Vec<&str> = Vec::new();
    if !label {
        let fits: Vec<Comparison> = match parameter.map(|p| profile.parameter(p).ty) {
            Some(ParamType::Number) => {
                vec![Equal, NotEqual, Less, LessOrEqual, Greater, GreaterOrEqual]
            }
            Some(ParamType::Set) => vec![Includes, Equal, NotEqual],
            Some(ParamType::Enum | ParamType::Bool | ParamType::Task) => vec![Equal, NotEqual],
            None => Comparison::ALL.iter().map(|(c, _)| *c).collect(),
        };
        words.extend(fits.into_iter().map(Comparison::spelling));
    }
    if label || parameter.is_none() {
        words.push("known");
    }
    words
        .into_iter()
        .map(|w| Completion {
            detail: hover::comparison_meaning(w).map(|(_, m)| m.to_string()),
            ..slot.item(w, CompletionKind::Comparison)
        })
        .collect()
}

fn modes(slot: &ValueSlot) -> Vec<Completion> {
    Mode::ALL
        .iter()
        .map(|(mode, spelling)| Completion {
            detail: Some(mode.meaning().to_string()),
            ..slot.item(spelling, CompletionKind::Termination)
        })
        .collect()
}

/// How well labels match what is typed, ignoring case ([`super::match_rank`]); None when a label
/// does not hold the typed characters in order (what an editor's fuzzy filter asks of an item at
/// least, so leaving out the others changes nothing it shows, and the list stays a superset while
/// more is typed).
struct Ranker {
    typed: String,
    label: String,
}

impl Ranker {
    fn new(typed: &str) -> Ranker {
        Ranker {
            typed: typed.chars().flat_map(char::to_lowercase).collect(),
            label: String::new(),
        }
    }

    fn rank(&mut self, label: &str) -> Option<u8> {
        self.label.clear();
        self.label
            .extend(label.chars().flat_map(char::to_lowercase));
        super::match_rank(&self.typed, &self.label)
    }
}

/// The best `MAX_DOCUMENT_ITEMS` of ranked items (by rank, then in the order given).
fn best<T>(mut ranked: Vec<(u8, T)>, incomplete: &mut bool) -> impl Iterator<Item = T> {
    ranked.sort_by_key(|(rank, _)| *rank);
    if ranked.len() > MAX_DOCUMENT_ITEMS {
        ranked.truncate(MAX_DOCUMENT_ITEMS);
        *incomplete = true;
    }
    ranked.into_iter().map(|(_, item)| item)
}

/// Every task: by its name when no other task has it, else (or when a path is being typed) by
/// its path from the root. Only those that match what is typed: a large mission has thousands.
fn tasks(tree: &Tree, typed: &str, slot: &ValueSlot, incomplete: &mut bool) -> Vec<Completion> {
    let tasks = context::tasks(tree);
    let by_path = typed.contains('/');
    let mut count: HashMap<&str, u32> = HashMap::with_capacity(tasks.len());
    for t in &tasks {
        *count.entry(&*t.name).or_default() += 1;
    }
    let paths = context::paths(&tasks);
    let mut ranker = Ranker::new(typed);
    let ranked = tasks
        .iter()
        .zip(paths)
        .filter(|(t, _)| !t.name.is_empty())
        .filter_map(|(t, path)| {
            let unique = count.get(&*t.name) == Some(&1);
            let (label, detail) = if unique && !by_path {
                (t.name.to_string(), Some(path))
            } else {
                (path, None)
            };
            Some((ranker.rank(&label)?, (label, detail)))
        })
        .collect();
    best(ranked, incomplete)
        .map(|(label, detail)| Completion {
            detail,
            ..slot.item(&label, CompletionKind::Task)
        })
        .collect()
}

/// The labels memorized in the document that match what is typed, each once, in document order.
fn labels(
    tree: &Tree,
    profile: &Profile,
    typed: &str,
    slot: &ValueSlot,
    incomplete: &mut bool,
) -> Vec<Completion> {
    let mut seen = HashSet::new();
    let mut ranker = Ranker::new(typed);
    let ranked = context::label_writes(tree, profile)
        .into_iter()
        .filter(|(l, _)| !l.is_empty() && seen.insert(l.clone()))
        .filter_map(|(l, _)| Some((ranker.rank(&l)?, l)))
        .collect();
    best(ranked, incomplete)
        .map(|l| Completion {
            detail: Some("memorized point".to_string()),
            ..slot.item(&l, CompletionKind::Label)
        })
        .collect()
}

fn element_detail(name: &str) -> &'static str {
    match name {
        "mission" => "the mission: skills, tasks, event handling",
        "task" => "a task: conditions, then an action or subtasks",
        "skill" => "a skill active while the enclosing task runs",
        "behavior" => "D0 form of <skill>",
        "repeat" => "run the task several times",
        "condition" => "a condition that must hold",
        "action" => "an action of the vehicle profile",
        "argument" => "an argument of the action",
        "event_handling" => "the mission's events",
        "event" => "a situation, its actions and its termination",
        "termination" => "how the mission goes on after the event",
        "ending" => "D0 form of <termination>",
        _ => "",
    }
}

/// The elements that may appear only once among their siblings, each group with its D0 form.
const ONCE: &[&[&str]] = &[&["event_handling"], &["repeat"], &["termination", "ending"]];

/// The elements that may stand where `element` is typed, in its parent (only `<mission>` at
/// the top): not one that may appear once and stands there already.
fn elements(tree: &Tree, element: usize, word: Span) -> Vec<Completion> {
    let parent_element = tree.elements[element].parent;
    let parent = parent_element.map(|p| tree.name(p));
    let allowed: &[&str] = match parent {
        None => &["mission"],
        Some(p) => schema::spec(p).map_or(&[], |s| s.children),
    };
    let siblings: Vec<&str> = parent_element
        .map(|p| {
            tree.children(p)
                .filter(|&c| c != element)
                .map(|c| tree.name(c))
                .collect()
        })
        .unwrap_or_default();
    let taken = |n: &str| {
        ONCE.iter()
            .any(|group| group.contains(&n) && siblings.iter().any(|s| group.contains(s)))
    };
    allowed
        .iter()
        // An argument outside an action is the paper's slip, accepted with an error.
        .filter(|n| **n != "argument" || parent == Some("action"))
        .filter(|n| !taken(n))
        .map(|n| Completion {
            detail: Some(element_detail(n).to_string()),
            deprecated: matches!(*n, "behavior" | "ending"),
            ..item(n, CompletionKind::Element, word, n.to_string())
        })
        .collect()
}

/// The attributes of the element not given yet (the one being typed aside).
fn attributes(tree: &Tree, element: usize, word: Span) -> Vec<Completion> {
    let Some(spec) = schema::spec(tree.name(element)) else {
        return Vec::new();
    };
    let present: Vec<&str> = tree
        .attrs(element)
        .iter()
        .filter(|a| a.name != word)
        .map(|a| tree.text(a.name))
        .collect();
    let either_task = |a: &str| matches!(a, "currentTask" | "current_task");
    // A task's conditions cannot name the current task (TML0405): only an event's do.
    let in_task = tree.name(element) == "condition"
        && tree.elements[element]
            .parent
            .is_some_and(|p| tree.name(p) == "task");
    spec.attributes
        .iter()
        .filter(|a| !present.contains(a))
        .filter(|a| !(either_task(a) && present.iter().any(|p| either_task(p))))
        .filter(|a| !(either_task(a) && in_task))
        .map(|a| Completion {
            detail: spec.required.contains(a).then(|| "required".to_string()),
            ..item(a, CompletionKind::Attribute, word, a.to_string())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels_at(marked: &str) -> Vec<String> {
        complete_at(marked).into_iter().map(|c| c.label).collect()
    }

    fn complete_at(marked: &str) -> Vec<Completion> {
        let at = marked.find("$0").expect("a $0 marker");
        let text = marked.replacen("$0", "", 1);
        complete(&text, at, &Profile::builtin()).items
    }

    const MISSION: &str = r#"<mission name="Survey é 😀">
  <task name="Preparation">
    <task name="Take off"><action name="TAKE_OFF"/></task>
    <task name="Remember">
      <action name="MEMORIZE_POINT"><argument name="coordinates" label="start"/></action>
    </task>
    <task name="Old"><action name="REMEMBER_POINT"><argument name="point_name" value="old home"/></action></task>
  </task>
  <task name="Leg">
    <task name="Take off"><action name="STABILIZE"/></task>
    <task name="Fly">$TASK</task>
  </task>
  <event_handling>
    <event name="e">$EVENT</event>
  </event_handling>
</mission>
"#;

    fn in_task(body: &str) -> String {
        MISSION.replace("$TASK", body).replace("$EVENT", "")
    }

    fn in_event(body: &str) -> String {
        MISSION.replace("$TASK", "").replace("$EVENT", body)
    }

    fn has(got: &[String], want: &[&str]) -> bool {
        want.iter().all(|w| got.iter().any(|g| g == w))
    }

    #[test]
    fn completions_as_data() {
        // (text, labels that must be offered, labels that must not)
        let cases: Vec<(String, &[&str], &[&str])> = vec![
            (
                in_task("<action name=\"$0\"/>"),
                &["GO_TO_POINT", "WAIT", "TAKE_OFF"],
                &[],
            ),
            (
                in_task("<action name=\"GO$0"),
                &["GO_TO_POINT", "HOVER"],
                &[],
            ),
            (
                in_event("<action name=\"$0\"/>"),
                &["LAND", "FLIP_FRONT"],
                &[],
            ),
            (
                in_task("<skill name=\"$0\"/>"),
                &["AVOID_OBSTACLES", "avoidingObstacles"],
                &["GO_TO_POINT"],
            ),
            (in_task("<behavior name='$0'/>"), &["RECOGNIZE_ITEMS"], &[]),
            (
                in_task("<action name=\"GO_TO_POINT\"><argument name=\"$0\"/></action>"),
                &[
                    "coordinates",
                    "point",
                    "relative coordinates",
                    "relative point",
                    "point_name",
                ],
                &["duration"],
            ),
            (
                in_task(
                    "<action name=\"GO_TO_POINT\"><argument name=\"point\" value=\"(1,2,3)\"/><argument name=\"$0\"/></action>",
                ),
                // `relative coordinates` is the other alternative of `one_of`.
                &[],
                &[],
            ),
            (
                in_task(
                    "<action name=\"MOVE\"><argument name=\"direction\" value=\"up\"/><argument name=\"$0\"/></action>",
                ),
                &["distance"],
                &["coordinates", "point", "direction"],
            ),
            (
                in_task(
                    "<action name=\"GO_TO_POINT\"><argument name=\"$0\"/><argument name=\"coordinates\" value=\"(1,2,3)\"/></action>",
                ),
                &[],
                &[],
            ),
            (
                in_task("<action name=\"WAIT\"/>\n<argument name=\"$0\"/>"),
                &["duration", "time"],
                &[],
            ),
            (
                in_task("<action name=\"NOPE\"><argument name=\"$0\"/></action>"),
                &[],
                &["duration"],
            ),
            (
                in_task(
                    "<action name=\"MOVE\"><argument name=\"direction\" value=\"$0\"/></action>",
                ),
                &["forward", "up", "down"],
                &[],
            ),
            (
                in_task(
                    "<action name=\"EXPLORE_SPACE\"><argument value=\"$0\" name=\"build map\"/></action>",
                ),
                &["yes", "no"],
                &[],
            ),
            (
                in_task(
                    "<action name=\"GO_TO_POINT\"><argument name=\"coordinates\" label=\"$0\"/></action>",
                ),
                &["start", "old home"],
                &[],
            ),
            (
                in_task(
                    "<action name=\"GO_TO_POINT\"><argument name=\"point_name\" value=\"$0\"/></action>",
                ),
                &["start", "old home"],
                &[],
            ),
            (
                in_task(
                    "<action name=\"MEMORIZE_POINT\"><argument name=\"coordinates\" label=\"$0\"/></action>",
                ),
                &[],
                &["start"],
            ),
            (
                in_event("<condition label=\"$0\"/>"),
                &["start", "old home"],
                &[],
            ),
            (
                in_event("<condition parameter=\"$0\"/>"),
                &[
                    "BATTERY_CHARGE_PERCENTAGE",
                    "Item A found",
                    "percentageBatteryCharge",
                ],
                &[],
            ),
            (
                in_event("<condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" comparison=\"$0\"/>"),
                &["less than", "greater than or equal to", "equal"],
                &["includes", "known"],
            ),
            (
                in_event("<condition parameter=\"RECOGNIZED_ARUCO_MARKERS\" comparison=\"$0\"/>"),
                &["includes"],
                &["less than"],
            ),
            (
                in_event("<condition parameter=\"observed_color\" comparison=\"$0\"/>"),
                &["equal", "not equal to"],
                &["less than", "includes"],
            ),
            (
                in_event("<condition comparison=\"$0\"/>"),
                &["includes", "less than", "known"],
                &[],
            ),
            (
                in_event("<condition label=\"start\" comparison=\"$0\"/>"),
                &["known"],
                &["equal"],
            ),
            (
                in_event("<condition label=\"start\" comparison=\"known\" value=\"$0\"/>"),
                &["yes", "no"],
                &[],
            ),
            (
                in_event(
                    "<condition parameter=\"observed_color\" comparison=\"equal\" value=\"$0\"/>",
                ),
                &["red", "green"],
                &["yes"],
            ),
            (
                in_event(
                    "<condition parameter=\"Bucket A found\" comparison=\"equal\" value=\"$0\"/>",
                ),
                &["yes", "no"],
                &[],
            ),
            (
                in_event(
                    "<condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" comparison=\"equal\" value=\"$0\"/>",
                ),
                &[],
                &["yes"],
            ),
            (
                in_event(
                    "<condition parameter=\"CURRENT_TASK\" comparison=\"equal\" value=\"$0\"/>",
                ),
                &["Remember", "Preparation/Take off", "Leg/Take off"],
                &["Take off"],
            ),
            (
                in_event("<condition currentTask=\"$0\"/>"),
                &["Preparation", "Fly", "Old"],
                &[],
            ),
            (
                in_event("<condition current_task=\"Le$0"),
                &["Leg"],
                &["Fly", "Old"],
            ),
            // What is typed filters the document's tasks loosely, as an editor's fuzzy match.
            (
                in_event("<condition currentTask=\"ptof$0\"/>"),
                &["Preparation/Take off"],
                &["Leg/Take off", "Leg"],
            ),
            (
                in_event("<condition currentTask=\"leg/$0\"/>"),
                &["Leg/Fly", "Leg/Take off"],
                &["Fly", "Remember", "Preparation/Remember"],
            ),
            (
                in_event("<condition currentTask=\"PREP$0\"/>"),
                &["Preparation", "Preparation/Take off"],
                &["Remember"],
            ),
            (
                in_event("<condition label=\"ho$0\"/>"),
                &["old home"],
                &["start"],
            ),
            (
                in_event("<termination mode=\"JUMP_TO_TASK\" task=\"$0\"/>"),
                &["Leg/Take off"],
                &[],
            ),
            (
                in_event("<termination mode=\"$0\"/>"),
                &[
                    "NEXT_TASK",
                    "REPEAT_TASK",
                    "ABORT_MISSION",
                    "END_MISSION",
                    "CONTINUE",
                    "ABORT_TASK",
                    "JUMP_TO_TASK",
                ],
                &[],
            ),
            (in_event("<ending step=\"$0\"/>"), &["CONTINUE"], &[]),
            (
                in_task("<$0"),
                &["skill", "repeat", "condition", "action", "task", "behavior"],
                &["argument", "event", "mission"],
            ),
            (
                in_task("<action name=\"WAIT\"><$0</action>"),
                &["argument"],
                &["task"],
            ),
            (
                in_event("<$0"),
                &["condition", "action", "termination", "ending"],
                &["task", "argument"],
            ),
            (
                MISSION.replace("<event_handling>", "<event_handling><ev$0"),
                &["event"],
                &[],
            ),
            ("<$0".to_string(), &["mission"], &["task"]),
            (
                "<mission name=\"x\">\n  <$0\n</mission>".to_string(),
                &["task", "event_handling", "skill"],
                &[],
            ),
            (in_task("<action $0/>"), &["name"], &[]),
            (in_task("<action name=\"WAIT\" $0/>"), &[], &["name"]),
            (
                in_event("<condition parameter=\"x\" $0"),
                &["comparison", "value", "label"],
                &["parameter"],
            ),
            (
                in_event("<condition currentTask=\"x\" $0/>"),
                &["parameter"],
                &["current_task", "currentTask"],
            ),
            (
                in_event("<condition $0/>"),
                &["parameter", "currentTask", "current_task"],
                &[],
            ),
            (
                in_task("<condition $0/>"),
                &["parameter", "label"],
                &["currentTask", "current_task"],
            ),
            (
                MISSION.replace("<event_handling>", "<$0\n  <event_handling>"),
                &["task", "skill"],
                &["event_handling"],
            ),
            (
                in_task("<repeat times=\"2\"/><$0"),
                &["condition", "skill"],
                &["repeat"],
            ),
            (
                in_event("<termination mode=\"CONTINUE\"/><$0"),
                &["action"],
                &["termination", "ending"],
            ),
            (in_event("<termination mo$0"), &["mode", "task"], &[]),
            (in_event("<event_handling $0"), &[], &["name"]),
            (in_task("<action name=\"WAIT\">\n</ac$0"), &["action"], &[]),
            (
                in_task("<action name=\"WAIT\"/>$0"),
                &[],
                &["name", "action"],
            ),
            (in_task("<!-- <action name=\"$0\" -->"), &[], &["LAND"]),
        ];
        for (text, want, unwanted) in &cases {
            let got = labels_at(text);
            assert!(has(&got, want), "{text}\nwanted {want:?}\ngot {got:?}");
            for u in *unwanted {
                assert!(
                    !got.iter().any(|g| g == u),
                    "{text}\nunwanted {u}, got {got:?}"
                );
            }
            if want.is_empty() && unwanted.is_empty() {
                assert!(got.is_empty(), "{text}: {got:?}");
            }
        }
    }

    #[test]
    fn replace_insert_and_details() {
        let marked = in_task("<action name=\"GO_$0TO\"/>");
        let at = marked.find("$0").unwrap();
        let text = marked.replacen("$0", "", 1);
        let got = complete(&text, at, &Profile::builtin()).items;
        let go = got.iter().find(|c| c.label == "GO_TO_POINT").unwrap();
        assert_eq!(&text[go.replace.range()], "GO_TO");
        assert_eq!(go.insert, "GO_TO_POINT");
        assert_eq!(go.kind, CompletionKind::Action);
        assert!(!go.deprecated);
        assert_eq!(
            go.detail.as_deref(),
            Some("translation: coordinates, relative coordinates")
        );
        assert!(
            go.documentation
                .as_deref()
                .unwrap()
                .contains("Fly to a point")
        );
        let hover = got.iter().find(|c| c.label == "HOVER").unwrap();
        assert!(hover.deprecated);
        assert_eq!(hover.detail.as_deref(), Some("WAIT (hovering: duration)"));

        // An unclosed value: the value runs to the end of the line, and the quote is added.
        let marked = in_task("<action name=\"WA$0\n");
        let at = marked.find("$0").unwrap();
        let text = marked.replacen("$0", "", 1);
        let got = complete(&text, at, &Profile::builtin()).items;
        let wait = got.iter().find(|c| c.label == "WAIT").unwrap();
        assert_eq!(&text[wait.replace.range()], "WA");
        assert_eq!(wait.insert, "WAIT\"");

        let got = complete_at(&in_task(
            "<action name=\"WAIT\"><argument name=\"$0\"/></action>",
        ));
        let d = got.iter().find(|c| c.label == "duration").unwrap();
        assert_eq!(
            d.detail.as_deref(),
            Some("number, in s, required, at least 0")
        );
        assert_eq!(d.kind, CompletionKind::Argument);
        let got = complete_at(&in_task(
            "<action name=\"FLIP\"><argument name=\"$0\"/></action>",
        ));
        assert_eq!(
            got[0].detail.as_deref(),
            Some("word, default `front`, one of `front`, `back`, `left`, `right`")
        );

        let got = complete_at(&in_event("<condition parameter=\"$0\"/>"));
        let p = got
            .iter()
            .find(|c| c.label == "percentageBatteryCharge")
            .unwrap();
        assert!(p.deprecated);
        assert_eq!(p.kind, CompletionKind::Parameter);

        let got = complete_at(&in_task("<$0"));
        let behavior = got.iter().find(|c| c.label == "behavior").unwrap();
        assert!(behavior.deprecated);
        assert!(behavior.replace.is_empty());
        assert_eq!(behavior.insert, "behavior");
    }

    #[test]
    fn values_are_escaped() {
        let text = "<mission name=\"m\"><task name=\"A &amp; B\"><action name=\"LAND\"/></task><event_handling><event name=\"e\"><condition currentTask='$0'/></event></event_handling></mission>";
        let got = complete_at(text);
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].label, "A & B");
        assert_eq!(got[0].insert, "A &amp; B");
    }

    #[test]
    fn unicode_before_the_cursor() {
        let text =
            "<mission name=\"é😀\">\n<!-- ü é 😀 -->\n<task name=\"ü😀\">\n<action name=\"é😀$0";
        let got = labels_at(text);
        assert!(got.contains(&"LAND".to_string()));
        let text = "<mission name=\"é😀\">\n<task name=\"ü😀\"><action name=\"LAND\"/></task><event_handling><event name=\"e\"><condition currentTask=\"😀$0";
        assert_eq!(labels_at(text), ["ü😀"]);
    }
}

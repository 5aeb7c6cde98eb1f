//! An XML Schema (XSD 1.0) of TML generated from a vehicle profile (`tmlc schema`,
//! `docs/schema.md`), so that generic XML editors validate and complete missions too.
//!
//! The schema is held to one rule: everything `tmlc` checks without an error validates, and of
//! the errors, every one that an XSD 1.0 content model or simple type can say is refused. So
//! what the checker only warns about validates: D0 forms (`<behavior>`, `<ending>`, `HOVER`,
//! `less`), names that differ only in case, `_` or spaces (`Take_Off`), children out of the
//! canonical order, arguments after a self-closed `<action/>`, events without a condition.
//! Completion offers the current spellings (canonical names and aliases), each documented from
//! the profile; the other spellings the checker accepts validate through a pattern member of
//! the same union type, one pattern per spelling that matches exactly the texts the checker's
//! name lookup (`profile::names_fold`) takes for it.
//!
//! What XSD 1.0 cannot say stays with the compiler: anything that depends on another
//! attribute's value (arguments by action, values by parameter, `task` of JUMP_TO_TASK, the
//! three forms of a condition), task references and memory labels. [`ENFORCED`], [`XML_LEVEL`]
//! and [`PARTLY_ENFORCED`] list what it refuses; `tests/schema.rs` holds it to them and to the
//! checker. The schema is stricter than the checker in two places only: elements inside the
//! elements `check::schema` gives no children (which the checker does not look into), and XML
//! that quick-xml lets pass but XML 1.0 refuses (`<` in an attribute value).
//!
//! The output depends on the profile alone (same profile, same bytes); in attribute values every
//! character outside printable ASCII is a character reference.

use crate::check::schema::ELEMENTS;
use crate::codes::{self, Code};
use crate::mission::{Comparison, Mode};
use crate::profile::describe::{self, Style};
use crate::profile::{ParamType, Profile, names_fold};
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::sync::OnceLock;

/// The layout of the generated schema; raised when its types or structure change.
pub const FORMAT: u32 = 1;

/// Error codes the schema refuses in every form: no mission that draws one validates.
pub const ENFORCED: &[Code] = &[
    codes::ROOT_NOT_MISSION,
    codes::DIALECT_D2,
    codes::DIALECT_D3,
    codes::UNKNOWN_ELEMENT,
    codes::MISPLACED_ELEMENT,
    codes::SEVERAL_ACTIONS,
    codes::EMPTY_TASK,
    codes::ACTION_AND_SUBTASKS,
    codes::DUPLICATE_ELEMENT,
    codes::NO_TASKS,
    codes::NO_TERMINATION,
    codes::EMPTY_VALUE,
    codes::UNKNOWN_ACTION,
    codes::UNKNOWN_SKILL,
    codes::UNKNOWN_PARAMETER,
    codes::UNKNOWN_COMPARISON,
    codes::UNKNOWN_MODE,
    codes::CURRENT_TASK_IN_TASK,
    codes::INVALID_REPEAT,
];

/// Error codes of files that are not well-formed XML 1.0: every XML parser refuses them, so no
/// schema validator passes them either.
pub const XML_LEVEL: &[Code] = &[
    codes::XML_SYNTAX,
    codes::UNEXPECTED_EOF,
    codes::UNKNOWN_ENTITY,
    codes::EMPTY_DOCUMENT,
    codes::DUPLICATE_ATTRIBUTE,
    codes::CONTENT_AFTER_ROOT,
    codes::MISMATCHED_END_TAG,
];

/// Error codes the schema refuses in some forms only, with the forms it refuses.
pub const PARTLY_ENFORCED: &[(Code, &str)] = &[
    (
        codes::INVALID_UTF8,
        "a file without an encoding declaration (one that declares another encoding is read in it)",
    ),
    (
        codes::UNEXPECTED_TEXT,
        "text and CDATA sections, except white space written as character references, or as a \
         CDATA section inside an element without children",
    ),
    (
        codes::TOO_MANY,
        "more attributes than the limit, unless most are namespace declarations (any element \
         has at most six attributes of its own)",
    ),
    (
        codes::UNKNOWN_ATTRIBUTE,
        "every attribute an element does not have, except namespace declarations (`xmlns`, \
         `xmlns:p`) and the `xsi:` attributes of XML Schema instances, which a validator reads \
         itself and tmlc ignores (`xsi:noNamespaceSchemaLocation` points an editor at the schema)",
    ),
    (
        codes::MISSING_ATTRIBUTE,
        "the required attributes of each element, and `ending step=\"JUMP_TO_TASK\"` (which can \
         have no `task`); not `task` of `termination mode=\"JUMP_TO_TASK\"` nor the `comparison` \
         and `value` a condition's form needs",
    ),
    (
        codes::STRAY_ARGUMENT,
        "an `<argument>` that does not directly follow an `<action>` (or its other arguments); \
         not one after an `<action>` closed with `</action>`, which only the compiler tells from \
         `<action/>`",
    ),
    (
        codes::UNKNOWN_ARGUMENT,
        "an argument name that no action of the profile takes",
    ),
    (
        codes::DUPLICATE_ARGUMENT,
        "the same spelling twice in one action; not two spellings (an alias, another case) of \
         one argument",
    ),
    (
        codes::KNOWN_ON_PARAMETER,
        "`known` on a name that is no parameter of the profile (the label the author meant)",
    ),
];

/// The attributes of `<condition>` that only an event's conditions take (TML0405 in a task).
const EVENT_ONLY_CONDITION_ATTRIBUTES: &[&str] = &["currentTask", "current_task"];

/// The schema for `profile`.
pub fn generate(profile: &Profile) -> String {
    let mut x = Xsd::default();
    x.line(r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    x.comment(&[
        format!(
            "An XML Schema (XSD 1.0) of TML for the vehicle profile \"{}\".",
            profile.name
        ),
        format!(
            "Written by `tmlc schema` {} (schema format {FORMAT}): regenerate it, do not edit it.",
            env!("CARGO_PKG_VERSION")
        ),
        "It validates every mission tmlc checks without an error, and refuses the errors an XSD"
            .to_string(),
        "can say (structure, names from the profile); the rest only tmlc checks: docs/schema.md."
            .to_string(),
    ]);
    x.open(
        "xs:schema",
        &[
            ("xmlns:xs", "http://www.w3.org/2001/XMLSchema"),
            ("elementFormDefault", "unqualified"),
            ("attributeFormDefault", "unqualified"),
            (
                "version",
                &format!("tml-{FORMAT} {}", sanitize_token(&profile.name)),
            ),
        ],
    );
    let mut about = format!("TML missions for the vehicle profile `{}`", profile.name);
    if !profile.description.trim().is_empty() {
        about.push_str(": ");
        about.push_str(profile.description.trim());
    }
    about.push_str(
        ". Generated by `tmlc schema -o tml.xsd` (`--profile FILE` for another vehicle).",
    );
    x.doc(&about);

    x.blank();
    x.open("xs:element", &[("name", "mission"), ("type", "Mission")]);
    x.doc(
        "The root: a mission. Children: mission-wide <skill>s, one or more <task>s run in \
         sequence, at most one <event_handling>.",
    );
    x.close("xs:element");

    elements(&mut x);
    structure(&mut x);
    vocabulary(&mut x, profile);
    values(&mut x);

    x.close("xs:schema");
    x.out
}

// ---- Element declarations --------------------------------------------------------------------

/// An element's declaration: its model group, name, type, documentation, and the name of the
/// `xs:unique` that keeps its arguments' names apart, if any.
struct Declaration {
    group: &'static str,
    name: &'static str,
    ty: &'static str,
    doc: &'static str,
    unique_arguments: Option<&'static str>,
}

const DECLARATIONS: &[Declaration] = &[
    Declaration {
        group: "SkillElement",
        name: "skill",
        ty: "Skill",
        doc: "A skill active while the enclosing task (or the whole mission) runs.",
        unique_arguments: None,
    },
    Declaration {
        group: "BehaviorElement",
        name: "behavior",
        ty: "Skill",
        doc: "The D0 form of <skill> (deprecated: tmlc warns, TML0206, and rewrites it).",
        unique_arguments: None,
    },
    Declaration {
        group: "RepeatElement",
        name: "repeat",
        ty: "Repeat",
        doc: "Run the task this many times (at most one per task).",
        unique_arguments: None,
    },
    Declaration {
        group: "TaskConditionElement",
        name: "condition",
        ty: "TaskCondition",
        doc: "Must hold when the task is entered, or the task is skipped: parameter + \
              comparison + value, or label + comparison=\"known\" + value=\"yes|no\".",
        unique_arguments: None,
    },
    Declaration {
        group: "EventConditionElement",
        name: "condition",
        ty: "EventCondition",
        doc: "One of the event's conditions (all must hold): parameter + comparison + value, \
              label + comparison=\"known\" + value=\"yes|no\", or currentTask=\"path/of/task\".",
        unique_arguments: None,
    },
    Declaration {
        group: "ActionElement",
        name: "action",
        ty: "Action",
        doc: "An action of the vehicle profile, with its <argument>s.",
        unique_arguments: Some("ArgumentNamedOnceInAnAction"),
    },
    Declaration {
        group: "ArgumentElement",
        name: "argument",
        ty: "Argument",
        doc: "An argument of the enclosing action: value=\"...\", or label=\"...\" for a \
              memorized point. Which names and values an action takes only tmlc checks.",
        unique_arguments: None,
    },
    Declaration {
        group: "TaskElement",
        name: "task",
        ty: "Task",
        doc: "A task: <skill>s, an optional <repeat>, <condition>s, then either one <action> \
              or subtasks run in sequence.",
        // Arguments standing after a self-closed action all belong to the task's one action.
        unique_arguments: Some("ArgumentNamedOnceAfterAnAction"),
    },
    Declaration {
        group: "EventHandlingElement",
        name: "event_handling",
        ty: "EventHandling",
        doc: "The mission's events (at most one <event_handling>).",
        unique_arguments: None,
    },
    Declaration {
        group: "EventElement",
        name: "event",
        ty: "Event",
        doc: "An event: <condition>s (a conjunction), <action>s performed in order when it \
              fires, and one <termination>.",
        unique_arguments: None,
    },
    Declaration {
        group: "TerminationElement",
        name: "termination",
        ty: "Termination",
        doc: "How the mission goes on after the event's actions.",
        unique_arguments: None,
    },
    Declaration {
        group: "EndingElement",
        name: "ending",
        ty: "Ending",
        doc: "The D0 form of <termination> (deprecated: tmlc warns, TML0206, and rewrites it).",
        unique_arguments: None,
    },
];

/// One model group per element, so that each is declared (and documented) once however many
/// content models use it.
fn elements(x: &mut Xsd) {
    x.section("Elements: each declared once, in a group of its own");
    for d in DECLARATIONS {
        x.blank();
        x.open("xs:group", &[("name", d.group)]);
        x.open("xs:sequence", &[]);
        x.open("xs:element", &[("name", d.name), ("type", d.ty)]);
        x.doc(d.doc);
        if let Some(unique) = d.unique_arguments {
            x.open("xs:unique", &[("name", unique)]);
            x.doc("An argument named twice (TML0302).");
            x.empty("xs:selector", &[("xpath", "argument")]);
            x.empty("xs:field", &[("xpath", "@name")]);
            x.close("xs:unique");
        }
        x.close("xs:element");
        x.close("xs:sequence");
        x.close("xs:group");
    }
}

// ---- Content models --------------------------------------------------------------------------

/// A particle of a content model: a model group by name, a sequence or a choice, with how often
/// it occurs.
enum P {
    Group(&'static str, Occurs),
    Seq(Vec<P>, Occurs),
    Choice(Vec<P>, Occurs),
}

#[derive(Clone, Copy, PartialEq)]
enum Occurs {
    One,
    Optional,
    Any,
}

impl Occurs {
    fn attributes(self) -> Vec<(&'static str, &'static str)> {
        match self {
            Occurs::One => vec![],
            Occurs::Optional => vec![("minOccurs", "0")],
            Occurs::Any => vec![("minOccurs", "0"), ("maxOccurs", "unbounded")],
        }
    }
}

/// The group `name`, once.
fn one(name: &'static str) -> P {
    P::Group(name, Occurs::One)
}

/// The group `name`, any number of times.
fn any(name: &'static str) -> P {
    P::Group(name, Occurs::Any)
}

fn seq(items: Vec<P>) -> P {
    P::Seq(items, Occurs::One)
}

fn optional(items: Vec<P>) -> P {
    P::Seq(items, Occurs::Optional)
}

fn choice(items: Vec<P>) -> P {
    P::Choice(items, Occurs::One)
}

fn particle(x: &mut Xsd, p: &P) {
    match p {
        P::Group(name, occurs) => {
            let mut attributes = vec![("ref", *name)];
            attributes.extend(occurs.attributes());
            x.empty("xs:group", &attributes);
        }
        P::Seq(items, occurs) | P::Choice(items, occurs) => {
            let tag = if matches!(p, P::Seq(..)) {
                "xs:sequence"
            } else {
                "xs:choice"
            };
            x.open(tag, &occurs.attributes());
            for item in items {
                particle(x, item);
            }
            x.close(tag);
        }
    }
}

/// The complex types: which children each element takes, in which orders, with which counts.
///
/// The checker's order rules (TML0114) and the place of `<event_handling>` are warnings or not
/// checked, so the content models let those children stand in any order, and count only what is
/// an error: at most one `<repeat>` and `<action>` per task, an action or subtasks but not both
/// nor neither, arguments only right after an action, one termination per event, at least one
/// task and at most one `<event_handling>` per mission. Each model is deterministic (Unique
/// Particle Attribution): the first `<repeat>`, `<action>`, `<task>` or `<event_handling>`
/// decides the branch.
fn structure(x: &mut Xsd) {
    x.section("Content models");

    // Groups of elements that may stand anywhere among their siblings.
    group(
        x,
        "MissionSkills",
        "Skills of the whole mission (their place among the tasks is only a warning, TML0114).",
        choice(vec![one("SkillElement"), one("BehaviorElement")]),
    );
    group(
        x,
        "MissionSkillsOrTasks",
        "",
        choice(vec![
            one("SkillElement"),
            one("BehaviorElement"),
            one("TaskElement"),
        ]),
    );
    group(
        x,
        "TaskHead",
        "Skills and conditions of a task (their order is only a warning, TML0114).",
        choice(vec![
            one("SkillElement"),
            one("BehaviorElement"),
            one("TaskConditionElement"),
        ]),
    );
    group(
        x,
        "TaskHeadOrSubtask",
        "",
        choice(vec![
            one("SkillElement"),
            one("BehaviorElement"),
            one("TaskConditionElement"),
            one("TaskElement"),
        ]),
    );
    group(
        x,
        "ActionWithArguments",
        "An action, and the arguments that stand right after it when it is self-closed (the \
         paper's Appendix A slip: tmlc takes them as the action's, with warning TML0113).",
        seq(vec![one("ActionElement"), any("ArgumentElement")]),
    );
    group(
        x,
        "EventStep",
        "A condition, or an action with its arguments, of an event (their order is only a \
         warning, TML0114).",
        choice(vec![
            one("EventConditionElement"),
            one("ActionWithArguments"),
        ]),
    );
    group(
        x,
        "EventEnd",
        "",
        choice(vec![one("TerminationElement"), one("EndingElement")]),
    );

    // mission := skill* ( task (skill|task)* (event_handling (skill|task)*)?
    //                   | event_handling skill* task (skill|task)* )
    complex(x, "Mission", |x| {
        let tasks_first = seq(vec![
            one("TaskElement"),
            any("MissionSkillsOrTasks"),
            optional(vec![
                one("EventHandlingElement"),
                any("MissionSkillsOrTasks"),
            ]),
        ]);
        let events_first = seq(vec![
            one("EventHandlingElement"),
            any("MissionSkills"),
            one("TaskElement"),
            any("MissionSkillsOrTasks"),
        ]);
        particle(
            x,
            &seq(vec![
                any("MissionSkills"),
                choice(vec![tasks_first, events_first]),
            ]),
        );
        attribute(x, "name", "Name", true, "The mission's name.");
    });

    // task := head* ( repeat head* ( action argument* head* | task (head|task)* )
    //               | action argument* head* (repeat head*)?
    //               | task (head|task)* (repeat (head|task)*)? )
    complex(x, "Task", |x| {
        let leaf = seq(vec![one("ActionWithArguments"), any("TaskHead")]);
        let compound = seq(vec![one("TaskElement"), any("TaskHeadOrSubtask")]);
        let repeat_first = seq(vec![
            one("RepeatElement"),
            any("TaskHead"),
            choice(vec![leaf, compound]),
        ]);
        let action_first = seq(vec![
            one("ActionWithArguments"),
            any("TaskHead"),
            optional(vec![one("RepeatElement"), any("TaskHead")]),
        ]);
        let subtask_first = seq(vec![
            one("TaskElement"),
            any("TaskHeadOrSubtask"),
            optional(vec![one("RepeatElement"), any("TaskHeadOrSubtask")]),
        ]);
        particle(
            x,
            &seq(vec![
                any("TaskHead"),
                choice(vec![repeat_first, action_first, subtask_first]),
            ]),
        );
        attribute(
            x,
            "name",
            "Name",
            true,
            "The task's name; names need not be unique, only references to them must resolve.",
        );
    });

    // Leaf elements take no children and no text; white space between tags is allowed.
    leaf(x, "Skill", |x| {
        attribute(
            x,
            "name",
            "SkillName",
            true,
            "A skill of the vehicle profile.",
        );
    });
    leaf(x, "Repeat", |x| {
        attribute(
            x,
            "times",
            "RepeatTimes",
            true,
            "How many times the task runs: 1 to 4294967295.",
        );
    });
    leaf(x, "TaskCondition", |x| condition_attributes(x, false));
    leaf(x, "EventCondition", |x| condition_attributes(x, true));

    complex(x, "Action", |x| {
        particle(x, &seq(vec![any("ArgumentElement")]));
        attribute(
            x,
            "name",
            "ActionName",
            true,
            "An action of the vehicle profile.",
        );
    });
    leaf(x, "Argument", |x| {
        attribute(
            x,
            "name",
            "ArgumentName",
            true,
            "An argument of the enclosing action.",
        );
        attribute(
            x,
            "value",
            "xs:string",
            false,
            "The argument's value; its syntax depends on the action and the argument, which \
             only tmlc checks. Give value or label, not both.",
        );
        attribute(
            x,
            "label",
            "Name",
            false,
            "A memory label: where the argument's point is read from (or, for MEMORIZE_POINT, \
             written to).",
        );
    });

    complex(x, "EventHandling", |x| {
        particle(x, &seq(vec![any("EventElement")]));
    });
    // event := (condition | action argument*)* termination (condition | action argument*)*
    complex(x, "Event", |x| {
        particle(
            x,
            &seq(vec![any("EventStep"), one("EventEnd"), any("EventStep")]),
        );
        attribute(x, "name", "Name", true, "The event's name.");
    });
    leaf(x, "Termination", |x| {
        attribute(
            x,
            "mode",
            "TerminationMode",
            true,
            "How the mission goes on.",
        );
        attribute(
            x,
            "task",
            "Name",
            false,
            "For JUMP_TO_TASK (required there, which only tmlc checks): the path of the task \
             to go on at, names joined by `/`.",
        );
    });
    leaf(x, "Ending", |x| {
        attribute(
            x,
            "step",
            "EndingStep",
            true,
            "The D0 spelling of termination's mode (deprecated).",
        );
    });
}

fn condition_attributes(x: &mut Xsd, in_event: bool) {
    let spec = ELEMENTS
        .iter()
        .find(|e| e.name == "condition")
        .expect("the condition element is in the table");
    for name in spec.attributes {
        if !in_event && EVENT_ONLY_CONDITION_ATTRIBUTES.contains(name) {
            continue;
        }
        let (ty, doc) = match *name {
            "parameter" => (
                "ParameterName",
                "A parameter of the vehicle profile, compared with value.",
            ),
            "comparison" => (
                "ComparisonWord",
                "How the parameter is compared with value (`known` for a label).",
            ),
            "value" => (
                "xs:string",
                "The value compared with; its syntax depends on the parameter, which only tmlc \
                 checks (yes or no for a label).",
            ),
            "label" => (
                "Name",
                "A memory label: the condition tests whether it is known (comparison=\"known\").",
            ),
            "currentTask" => (
                "Name",
                "The path of a task, names joined by `/`: holds while that task runs.",
            ),
            "current_task" => ("Name", "The paper's Appendix A spelling of currentTask."),
            other => unreachable!("condition attribute {other} without a type"),
        };
        attribute(x, name, ty, false, doc);
    }
}

fn group(x: &mut Xsd, name: &str, doc: &str, content: P) {
    x.blank();
    x.open("xs:group", &[("name", name)]);
    if !doc.is_empty() {
        x.doc(doc);
    }
    particle(x, &content);
    x.close("xs:group");
}

fn complex(x: &mut Xsd, name: &str, body: impl FnOnce(&mut Xsd)) {
    x.blank();
    x.open("xs:complexType", &[("name", name)]);
    body(x);
    x.close("xs:complexType");
}

/// An element without children whose content may only be white space: simple content of type
/// `NoText` (an empty content model would refuse the white space the checker allows).
fn leaf(x: &mut Xsd, name: &str, attributes: impl FnOnce(&mut Xsd)) {
    complex(x, name, |x| {
        x.open("xs:simpleContent", &[]);
        x.open("xs:extension", &[("base", "NoText")]);
        attributes(x);
        x.close("xs:extension");
        x.close("xs:simpleContent");
    });
}

fn attribute(x: &mut Xsd, name: &str, ty: &str, required: bool, doc: &str) {
    let mut attributes = vec![("name", name), ("type", ty)];
    if required {
        attributes.push(("use", "required"));
    }
    x.open("xs:attribute", &attributes);
    x.doc(doc);
    x.close("xs:attribute");
}

// ---- Names from the profile and the language -------------------------------------------------

/// A spelling offered for completion, with its documentation.
struct Word {
    spelling: String,
    doc: String,
}

/// A spelling that validates but is not offered (a D0 form), with why.
struct Hidden {
    spelling: String,
    note: String,
}

/// A name's current spellings, offered with its documentation, and its D0 ones, which validate
/// but are not offered.
fn spellings<'a>(
    words: &mut Vec<Word>,
    hidden: &mut Vec<Hidden>,
    name: &str,
    aliases: &[String],
    legacy: impl Iterator<Item = &'a str>,
    doc: String,
) {
    words.push(Word {
        spelling: name.trim().to_string(),
        doc: doc.clone(),
    });
    for alias in aliases {
        words.push(Word {
            spelling: alias.trim().to_string(),
            doc: format!("Another name of {name}. {doc}"),
        });
    }
    for spelling in legacy {
        hidden.push(Hidden {
            spelling: spelling.trim().to_string(),
            note: format!("the D0 form of {name} (TML0206)"),
        });
    }
}

fn vocabulary(x: &mut Xsd, profile: &Profile) {
    x.section("Names: the profile's vocabulary and the language's words");

    // Actions.
    let mut words = Vec::new();
    let mut hidden = Vec::new();
    for action in &profile.actions {
        let legacy = action.legacy.iter().map(|l| l.name.as_str());
        let doc = action_doc(action);
        spellings(
            &mut words,
            &mut hidden,
            &action.name,
            &action.aliases,
            legacy,
            doc,
        );
    }
    names_type(
        x,
        "ActionName",
        "An action of the vehicle profile (unknown: TML0200). Spellings that differ in case, \
         `_` or spaces validate too (tmlc warns, TML0205), as do D0 names (TML0206).",
        &words,
        &hidden,
    );

    // Argument names: every action's, since which action takes which is not the schema's to say.
    let mut by_spelling: Vec<(String, Vec<String>)> = Vec::new();
    let mut hidden = Vec::new();
    for action in &profile.actions {
        for argument in &action.arguments {
            let doc = format!("{}: {}", action.name, argument_doc(argument));
            let mut add = |spelling: &str, doc: String| {
                let spelling = spelling.trim().to_string();
                match by_spelling.iter_mut().find(|(s, _)| *s == spelling) {
                    Some((_, docs)) => docs.push(doc),
                    None => by_spelling.push((spelling, vec![doc])),
                }
            };
            add(&argument.name, doc.clone());
            for alias in &argument.aliases {
                add(alias, format!("another name of `{}`, {doc}", argument.name));
            }
            for legacy in &argument.legacy {
                hidden.push(Hidden {
                    spelling: legacy.name.trim().to_string(),
                    note: format!(
                        "the D0 form of `{}` of {} (TML0206)",
                        argument.name, action.name
                    ),
                });
            }
        }
    }
    let words: Vec<Word> = by_spelling
        .into_iter()
        .map(|(spelling, docs)| Word {
            spelling,
            doc: format!("Argument of {}", docs.join("; of ")),
        })
        .collect();
    names_type(
        x,
        "ArgumentName",
        "An argument of some action of the vehicle profile; whether the enclosing action takes \
         it only tmlc checks (TML0300).",
        &words,
        &hidden,
    );

    // Skills.
    let mut words = Vec::new();
    let mut hidden = Vec::new();
    for skill in &profile.skills {
        let legacy = skill.legacy.iter().map(String::as_str);
        let doc = skill.doc.clone();
        spellings(
            &mut words,
            &mut hidden,
            &skill.name,
            &skill.aliases,
            legacy,
            doc,
        );
    }
    names_type(
        x,
        "SkillName",
        "A skill of the vehicle profile (unknown: TML0201).",
        &words,
        &hidden,
    );

    // Parameters.
    let mut words = Vec::new();
    let mut hidden = Vec::new();
    let mut legacy_comparisons = Vec::new();
    for parameter in &profile.parameters {
        let names = parameter.legacy.iter().map(|l| l.name.as_str());
        let doc = parameter_doc(profile, parameter);
        let (name, aliases) = (&parameter.name, &parameter.aliases);
        spellings(&mut words, &mut hidden, name, aliases, names, doc);
        for legacy in &parameter.legacy {
            // The checker matches a legacy comparison against the folded text, so only a
            // spelling already folded can ever match.
            for (old, _) in &legacy.comparisons {
                if names_fold(old) == *old {
                    legacy_comparisons.push(Hidden {
                        spelling: old.clone(),
                        note: format!("a D0 comparison of {} (TML0206)", legacy.name.trim()),
                    });
                }
            }
        }
    }
    names_type(
        x,
        "ParameterName",
        "A parameter of the vehicle profile (unknown: TML0202).",
        &words,
        &hidden,
    );

    // Comparisons.
    let mut words: Vec<Word> = Comparison::ALL
        .iter()
        .map(|(c, s)| Word {
            spelling: s.to_string(),
            doc: sentence(c.meaning()),
        })
        .collect();
    words.push(Word {
        spelling: "known".to_string(),
        doc: "Whether a memory label has been written: with label=\"...\" and value=\"yes\" or \
              \"no\"."
            .to_string(),
    });
    let mut hidden = vec![Hidden {
        spelling: "less".to_string(),
        note: "the D0 form of `less than` (TML0206)".to_string(),
    }];
    hidden.extend(legacy_comparisons);
    names_type(
        x,
        "ComparisonWord",
        "A comparison of TML (unknown: TML0203), matched ignoring case, `_` and spaces. Which \
         comparisons fit which parameter only tmlc checks (TML0400).",
        &words,
        &hidden,
    );

    // Termination modes, and the D0 `ending step`, which cannot name a task to jump to.
    let modes = |jump: bool| -> Vec<Word> {
        Mode::ALL
            .iter()
            .filter(|(m, _)| jump || *m != Mode::JumpToTask)
            .map(|(m, s)| Word {
                spelling: s.to_string(),
                doc: sentence(m.meaning()),
            })
            .collect()
    };
    names_type(
        x,
        "TerminationMode",
        "A termination mode of TML (unknown: TML0204); other case validates too (tmlc warns, \
         TML0205).",
        &modes(true),
        &[],
    );
    names_type(
        x,
        "EndingStep",
        "A termination mode in D0's `ending step`; not JUMP_TO_TASK, whose `task` an <ending> \
         cannot give (TML0106).",
        &modes(false),
        &[],
    );
}

/// `NAME` (a union): `NAMEWord`, the offered spellings as an enumeration for completion, and
/// `NAMESpelling`, a pattern per spelling (offered or not) matching what the checker accepts.
fn names_type(x: &mut Xsd, name: &str, doc: &str, words: &[Word], hidden: &[Hidden]) {
    let word_type = format!("{name}Word");
    let spelling_type = format!("{name}Spelling");
    x.blank();
    x.open("xs:simpleType", &[("name", name)]);
    x.doc(doc);
    let members = if words.is_empty() {
        spelling_type.clone()
    } else {
        format!("{word_type} {spelling_type}")
    };
    x.empty("xs:union", &[("memberTypes", &members)]);
    x.close("xs:simpleType");

    let mut seen = BTreeSet::new();
    if !words.is_empty() {
        x.blank();
        x.open("xs:simpleType", &[("name", &word_type)]);
        x.open("xs:restriction", &[("base", "xs:token")]);
        for word in words {
            // The enumeration compares collapsed text; a spelling with inner runs of spaces
            // could not be written, and a repeated one is offered once.
            let collapsed = collapse(&word.spelling);
            if collapsed.is_empty() || !seen.insert(collapsed.clone()) {
                continue;
            }
            x.open("xs:enumeration", &[("value", &collapsed)]);
            x.doc(word.doc.trim());
            x.close("xs:enumeration");
        }
        x.close("xs:restriction");
        x.close("xs:simpleType");
    }

    x.blank();
    x.open("xs:simpleType", &[("name", &spelling_type)]);
    x.doc(
        "Every spelling the checker accepts: any case, runs of `_` and white space between \
         words and around them.",
    );
    x.open("xs:restriction", &[("base", "xs:string")]);
    let mut folded_seen = BTreeSet::new();
    let all = words.iter().map(|w| (w.spelling.as_str(), None)).chain(
        hidden
            .iter()
            .map(|h| (h.spelling.as_str(), Some(h.note.as_str()))),
    );
    let mut any = false;
    for (spelling, note) in all {
        let folded = names_fold(spelling);
        if !folded_seen.insert(folded.clone()) {
            continue;
        }
        any = true;
        x.open("xs:pattern", &[("value", &fold_pattern(&folded))]);
        match note {
            Some(note) => x.doc(&format!("`{spelling}`: {note}")),
            None => x.doc(&format!("`{spelling}`")),
        }
        x.close("xs:pattern");
    }
    if !any {
        // Nothing is accepted: the empty text is the only match of the pattern, and it is too
        // short.
        x.empty("xs:pattern", &[("value", "")]);
        x.empty("xs:minLength", &[("value", "1")]);
    }
    x.close("xs:restriction");
    x.close("xs:simpleType");
}

fn action_doc(action: &crate::profile::Action) -> String {
    let mut doc = action.doc.trim().to_string();
    if action.arguments.is_empty() {
        doc.push_str(" No arguments.");
        return doc.trim().to_string();
    }
    doc.push_str(" Arguments: ");
    let arguments: Vec<String> = action
        .arguments
        .iter()
        .map(|a| format!("{} ({})", a.name, describe::argument_facts(a, Style::Plain)))
        .collect();
    doc.push_str(&arguments.join("; "));
    if !action.one_of.is_empty() {
        let groups: Vec<String> = action
            .one_of
            .iter()
            .map(|group| {
                group
                    .iter()
                    .map(|&i| action.arguments[i].name.as_str())
                    .collect::<Vec<_>>()
                    .join(" + ")
            })
            .collect();
        let _ = write!(doc, ". Exactly one of: {}", groups.join(" | "));
    }
    doc.push('.');
    doc.trim().to_string()
}

fn argument_doc(argument: &crate::profile::Argument) -> String {
    let facts = describe::argument_facts(argument, Style::Plain);
    format!("{} ({facts}). {}", argument.name, argument.doc.trim())
        .trim()
        .to_string()
}

fn parameter_doc(profile: &Profile, parameter: &crate::profile::Parameter) -> String {
    let facts = describe::parameter_facts(profile, parameter, Style::Plain);
    let comparisons = match parameter.ty {
        ParamType::Number => {
            "equal, not equal to, less than (or equal to), greater than (or equal to)"
        }
        ParamType::Set => "includes",
        ParamType::Enum | ParamType::Bool | ParamType::Task => "equal, not equal to",
    };
    format!(
        "{} ({facts}; compared with {comparisons})",
        parameter.doc.trim()
    )
    .trim()
    .to_string()
}

/// A meaning in words as a sentence: capitalized, with a full stop.
fn sentence(meaning: &str) -> String {
    let mut chars = meaning.chars();
    let first = chars.next().map(|c| c.to_uppercase().collect::<String>());
    format!("{}{}.", first.unwrap_or_default(), chars.as_str())
}

// ---- Value syntax typed by the attribute alone -----------------------------------------------

fn values(x: &mut Xsd) {
    x.section("Values");
    let ws = class(whitespace());
    let not_ws = format!("[^{}]", class_body(whitespace()));

    x.blank();
    x.open("xs:simpleType", &[("name", "Name")]);
    x.doc("A name, label or task path: any text but an empty or blank one (TML0115).");
    x.open("xs:restriction", &[("base", "xs:string")]);
    x.empty(
        "xs:pattern",
        &[("value", &format!("[\\s\\S]*{not_ws}[\\s\\S]*"))],
    );
    x.close("xs:restriction");
    x.close("xs:simpleType");

    x.blank();
    x.open("xs:simpleType", &[("name", "RepeatTimes")]);
    x.doc(
        "A positive integer up to 4294967295, digits only, white space around it allowed \
         (else TML0410).",
    );
    x.open("xs:restriction", &[("base", "xs:string")]);
    x.empty(
        "xs:pattern",
        &[(
            "value",
            &format!("{ws}*0*({}){ws}*", at_most(u32::MAX as u64)),
        )],
    );
    x.close("xs:restriction");
    x.close("xs:simpleType");

    x.blank();
    x.open("xs:simpleType", &[("name", "NoText")]);
    x.doc("No text: only white space may stand between the tags (TML0009).");
    x.open("xs:restriction", &[("base", "xs:string")]);
    x.empty("xs:pattern", &[("value", "[ \t\r\n]*")]);
    x.close("xs:restriction");
    x.close("xs:simpleType");
}

/// A regular expression for the decimal numbers from 1 to `max` without leading zeros.
fn at_most(max: u64) -> String {
    let digits: Vec<u8> = max.to_string().bytes().map(|b| b - b'0').collect();
    let n = digits.len();
    let mut alternatives = Vec::new();
    // Fewer digits than `max`.
    if n > 1 {
        alternatives.push(if n == 2 {
            "[1-9]".to_string()
        } else {
            format!("[1-9][0-9]{{0,{}}}", n - 2)
        });
    }
    // As many digits: the same prefix, then a smaller digit, then anything.
    for i in 0..n {
        let low = if i == 0 { 1 } else { 0 };
        let d = digits[i];
        if d > low {
            let prefix: String = digits[..i].iter().map(|d| (b'0' + d) as char).collect();
            let rest = n - i - 1;
            let range = if d - 1 == low {
                format!("{low}")
            } else {
                format!("[{low}-{}]", d - 1)
            };
            let tail = match rest {
                0 => String::new(),
                1 => "[0-9]".to_string(),
                r => format!("[0-9]{{{r}}}"),
            };
            alternatives.push(format!("{prefix}{range}{tail}"));
        }
    }
    alternatives.push(max.to_string());
    alternatives.join("|")
}

// ---- Patterns for the checker's name matching ------------------------------------------------

/// The pattern matching exactly the texts whose `names_fold` is `folded`: each word's letters in
/// any case, words separated by runs of `_` and white space, runs allowed around them.
fn fold_pattern(folded: &str) -> String {
    let sep = class(&separators());
    let words: Vec<&str> = folded.split(' ').filter(|w| !w.is_empty()).collect();
    if words.is_empty() {
        // A spelling of `_` alone: any run of separators with a `_` in it (a blank one is
        // TML0115).
        return format!("{sep}*_{sep}*");
    }
    let mut out = format!("{sep}*");
    for (i, word) in words.iter().enumerate() {
        if i > 0 {
            let _ = write!(out, "{sep}+");
        }
        let chars: Vec<char> = word.chars().collect();
        out.push_str(&word_pattern(&chars));
    }
    let _ = write!(out, "{sep}*");
    out
}

/// The texts whose lower case is `lower`: per character the class of characters whose lower
/// case it is, and, where a character lowers to several (U+0130 to `i` and U+0307), that one.
fn word_pattern(lower: &[char]) -> String {
    let case = case_table();
    let multi: Vec<&(char, String)> = case
        .multi
        .iter()
        .filter(|(_, s)| {
            let s: Vec<char> = s.chars().collect();
            lower.windows(s.len()).any(|w| w == s.as_slice())
        })
        .collect();
    if multi.is_empty() {
        return lower.iter().map(|&l| class(&case.upper_of(l))).collect();
    }
    // Rare: alternatives at each place a multi-character lowering matches.
    fn go(lower: &[char], multi: &[&(char, String)], case: &CaseTable) -> String {
        let Some(&first) = lower.first() else {
            return String::new();
        };
        let mut alternatives = vec![format!(
            "{}{}",
            class(&case.upper_of(first)),
            go(&lower[1..], multi, case)
        )];
        for (c, s) in multi {
            let s: Vec<char> = s.chars().collect();
            if lower.starts_with(&s) {
                alternatives.push(format!(
                    "{}{}",
                    class(&[*c]),
                    go(&lower[s.len()..], multi, case)
                ));
            }
        }
        if alternatives.len() == 1 {
            alternatives.pop().unwrap_or_default()
        } else {
            format!("({})", alternatives.join("|"))
        }
    }
    go(lower, &multi, case)
}

struct CaseTable {
    /// Characters whose lower case is one other character, by that character.
    single: Vec<(char, char)>,
    /// Characters whose lower case is several characters.
    multi: Vec<(char, String)>,
}

impl CaseTable {
    /// Every XML character whose lower case is exactly `l`.
    fn upper_of(&self, l: char) -> Vec<char> {
        let mut out = Vec::new();
        if is_xml_char(l) && lower_is(l, l) {
            out.push(l);
        }
        let start = self.single.partition_point(|&(lower, _)| lower < l);
        out.extend(
            self.single[start..]
                .iter()
                .take_while(|&&(lower, _)| lower == l)
                .map(|&(_, c)| c),
        );
        out.sort_unstable();
        out.dedup();
        out
    }
}

fn lower_is(c: char, l: char) -> bool {
    let mut lower = c.to_lowercase();
    lower.next() == Some(l) && lower.next().is_none()
}

fn case_table() -> &'static CaseTable {
    static TABLE: OnceLock<CaseTable> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut single = Vec::new();
        let mut multi = Vec::new();
        for c in (0..=0x10_FFFFu32).filter_map(char::from_u32) {
            if !is_xml_char(c) {
                continue;
            }
            let lower: String = c.to_lowercase().collect();
            let mut chars = lower.chars();
            match (chars.next(), chars.next()) {
                (Some(l), None) if l != c => single.push((l, c)),
                (Some(_), Some(_)) => multi.push((c, lower)),
                _ => {}
            }
        }
        single.sort_unstable();
        CaseTable { single, multi }
    })
}

fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | ' '..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..)
}

/// The characters `str::trim` and `names_fold` take for white space, as XML can carry them.
fn whitespace() -> &'static [char] {
    static CHARS: OnceLock<Vec<char>> = OnceLock::new();
    CHARS.get_or_init(|| {
        (0..=0x10_FFFFu32)
            .filter_map(char::from_u32)
            .filter(|c| c.is_whitespace() && is_xml_char(*c))
            .collect()
    })
}

/// What separates the words of a name for `names_fold`: white space and `_`.
fn separators() -> Vec<char> {
    let mut out = whitespace().to_vec();
    out.push('_');
    out.sort_unstable();
    out
}

/// A regular expression matching one of `chars`.
fn class(chars: &[char]) -> String {
    match chars {
        [one] => escape_regex(*one),
        _ => format!("[{}]", class_body(chars)),
    }
}

/// The inside of a character class for `chars`, runs written as ranges, XML's four white space
/// characters as `\s`.
fn class_body(chars: &[char]) -> String {
    let mut sorted = chars.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let mut out = String::new();
    const XML_SPACE: [char; 4] = ['\t', '\n', '\r', ' '];
    if XML_SPACE.iter().all(|c| sorted.contains(c)) {
        sorted.retain(|c| !XML_SPACE.contains(c));
        out.push_str("\\s");
    }
    let mut i = 0;
    while i < sorted.len() {
        let start = sorted[i];
        let mut end = start;
        while i + 1 < sorted.len() && sorted[i + 1] as u32 == end as u32 + 1 {
            i += 1;
            end = sorted[i];
        }
        out.push_str(&escape_regex(start));
        if end as u32 > start as u32 + 1 {
            out.push('-');
        }
        if end != start {
            out.push_str(&escape_regex(end));
        }
        i += 1;
    }
    out
}

/// One character in an XSD regular expression, escaped when it is a metacharacter.
fn escape_regex(c: char) -> String {
    if "\\|.?*+(){}-[]^".contains(c) {
        format!("\\{c}")
    } else {
        c.to_string()
    }
}

// ---- Writing ---------------------------------------------------------------------------------

#[derive(Default)]
struct Xsd {
    out: String,
    depth: usize,
}

impl Xsd {
    fn line(&mut self, text: &str) {
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn blank(&mut self) {
        self.out.push('\n');
    }

    fn tag(name: &str, attributes: &[(&str, &str)], end: &str) -> String {
        let mut text = format!("<{name}");
        for (key, value) in attributes {
            let _ = write!(text, " {key}=\"{}\"", escape_attribute(value));
        }
        text.push_str(end);
        text
    }

    fn open(&mut self, name: &str, attributes: &[(&str, &str)]) {
        let tag = Self::tag(name, attributes, ">");
        self.line(&tag);
        self.depth += 1;
    }

    fn empty(&mut self, name: &str, attributes: &[(&str, &str)]) {
        let tag = Self::tag(name, attributes, "/>");
        self.line(&tag);
    }

    fn close(&mut self, name: &str) {
        self.depth -= 1;
        self.line(&format!("</{name}>"));
    }

    fn doc(&mut self, text: &str) {
        if text.trim().is_empty() {
            return;
        }
        self.line(&format!(
            "<xs:annotation><xs:documentation>{}</xs:documentation></xs:annotation>",
            escape_text(text.trim())
        ));
    }

    fn comment(&mut self, lines: &[String]) {
        self.line("<!--");
        for line in lines {
            self.line(&format!("  {}", sanitize_comment(line)));
        }
        self.line("-->");
    }

    fn section(&mut self, title: &str) {
        self.blank();
        self.line(&format!("<!-- ==== {} ==== -->", sanitize_comment(title)));
    }
}

/// Text for an attribute value: XML's specials, and every character that is not printable
/// ASCII, as character references (so that white space survives attribute-value normalization,
/// and look-alikes such as the Kelvin sign stay told apart from `K`).
fn escape_attribute(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            ' '..='~' => out.push(c),
            c => {
                let _ = write!(out, "&#x{:X};", c as u32);
            }
        }
    }
    out
}

fn escape_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            c if is_xml_char(c) => out.push(c),
            _ => out.push('\u{FFFD}'),
        }
    }
    out
}

/// A comment's text: no `--`, no characters XML refuses.
fn sanitize_comment(text: &str) -> String {
    let mut out: String = text
        .chars()
        .map(|c| if is_xml_char(c) { c } else { '\u{FFFD}' })
        .collect();
    while out.contains("--") {
        out = out.replace("--", "- -");
    }
    if out.ends_with('-') {
        out.push(' ');
    }
    out
}

/// The profile name as one token for the `version` attribute.
fn sanitize_token(text: &str) -> String {
    let token: String = text
        .chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect();
    if token.is_empty() {
        "unnamed".to_string()
    } else {
        token
    }
}

/// Runs of XML white space made one space, none at the ends: what `xs:token` compares.
fn collapse(text: &str) -> String {
    text.split([' ', '\t', '\n', '\r'])
        .filter(|w| !w.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_most_covers_exactly_one_to_max() {
        for max in [1u64, 9, 10, 19, 20, 99, 100, 305, 4294967295] {
            let regex = at_most(max);
            for alternative in regex.split('|') {
                assert!(!alternative.is_empty(), "{regex}");
            }
            // The values themselves are matched by xmllint in tests/schema.rs.
            assert!(regex.ends_with(&max.to_string()), "{regex}");
        }
        assert_eq!(at_most(9), "[1-8]|9");
        assert_eq!(at_most(20), "[1-9]|1[0-9]|20");
        assert_eq!(at_most(305), "[1-9][0-9]{0,1}|[1-2][0-9]{2}|30[0-4]|305");
    }

    #[test]
    fn fold_patterns_take_every_case_and_separator() {
        let p = fold_pattern("take off");
        assert!(p.contains("[Kk\u{212A}]"), "{p}");
        assert!(p.contains('_'), "{p}");
        // U+0130 lowers to `i` and U+0307: it stands for both.
        let p = fold_pattern("i\u{307}x");
        assert!(p.contains('\u{130}'), "{p}");
    }

    /// The content models and attributes of the generated schema, read back, are the table's:
    /// a child or an attribute added to `check::schema::ELEMENTS` fails here until the schema
    /// takes it.
    #[test]
    fn every_element_takes_the_children_and_attributes_of_the_table() {
        use crate::syntax::{self, Document, ElementId};
        use std::collections::BTreeMap;
        let text = generate(&Profile::builtin());
        let (doc, diagnostics) = syntax::parse(&text, &crate::limits::Limits::default());
        assert!(doc.well_formed, "{diagnostics:?}");
        let attr = |el: ElementId, name: &str| {
            doc.attribute(el, name)
                .map(|a| a.value.to_string())
                .unwrap_or_default()
        };
        let root = doc.root.expect("a root");
        let top: Vec<ElementId> = doc.children(root).collect();
        let named = |kind: &str| -> BTreeMap<String, ElementId> {
            top.iter()
                .filter(|&&e| doc.element(e).name == kind)
                .map(|&e| (attr(e, "name"), e))
                .collect()
        };
        let groups = named("xs:group");
        let types = named("xs:complexType");
        // Element names reachable from `el` through particles and group references, with the
        // element declarations (name, type) met on the way.
        fn reach(
            doc: &Document,
            el: ElementId,
            groups: &BTreeMap<String, ElementId>,
            out: &mut BTreeSet<(String, String)>,
        ) {
            for child in doc.children(el) {
                let attr = |name: &str| {
                    doc.attribute(child, name)
                        .map(|a| a.value.to_string())
                        .unwrap_or_default()
                };
                match doc.element(child).name {
                    "xs:element" => {
                        out.insert((attr("name"), attr("type")));
                    }
                    "xs:group" => reach(doc, groups[&attr("ref")], groups, out),
                    "xs:sequence" | "xs:choice" => reach(doc, child, groups, out),
                    _ => {}
                }
            }
        }
        let mut declared: BTreeSet<(String, String)> = BTreeSet::new();
        for &group in groups.values() {
            reach(&doc, group, &groups, &mut declared);
        }
        declared.insert(("mission".to_string(), "Mission".to_string()));
        fn attributes(doc: &Document, el: ElementId, out: &mut Vec<(String, bool)>) {
            for child in doc.children(el) {
                if doc.element(child).name == "xs:attribute" {
                    let get = |n: &str| doc.attribute(child, n).map(|a| a.value.to_string());
                    out.push((
                        get("name").unwrap_or_default(),
                        get("use").as_deref() == Some("required"),
                    ));
                } else {
                    attributes(doc, child, out);
                }
            }
        }
        for spec in ELEMENTS {
            let types_of: Vec<&String> = declared
                .iter()
                .filter(|(name, _)| name == spec.name)
                .map(|(_, ty)| ty)
                .collect();
            assert!(!types_of.is_empty(), "<{}> is declared", spec.name);
            for ty in types_of {
                let mut children = BTreeSet::new();
                reach(&doc, types[ty], &groups, &mut children);
                let children: BTreeSet<&str> = children.iter().map(|(n, _)| n.as_str()).collect();
                let expected: BTreeSet<&str> = spec.children.iter().copied().collect();
                assert_eq!(children, expected, "children of <{}> ({ty})", spec.name);
                let mut found = Vec::new();
                attributes(&doc, types[ty], &mut found);
                let expected: Vec<(String, bool)> = spec
                    .attributes
                    .iter()
                    .filter(|a| {
                        ty != "TaskCondition" || !EVENT_ONLY_CONDITION_ATTRIBUTES.contains(a)
                    })
                    .map(|a| (a.to_string(), spec.required.contains(a)))
                    .collect();
                assert_eq!(found, expected, "attributes of <{}> ({ty})", spec.name);
            }
        }
    }

    #[test]
    fn the_schema_is_deterministic_and_names_its_profile() {
        let profile = Profile::builtin();
        let a = generate(&profile);
        assert_eq!(a, generate(&profile));
        assert!(a.contains("aerostack-default"));
        assert!(a.contains(env!("CARGO_PKG_VERSION")));
    }
}

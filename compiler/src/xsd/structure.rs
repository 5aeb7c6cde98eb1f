//! The schema's elements and content models: each element declared once, in a model group of
//! its own, and the complex types that say which children each element takes, in which orders,
//! with which counts (the checker's structure rules that are errors, `check::schema::ELEMENTS`).

use super::write::Xsd;
use crate::check::schema::ELEMENTS;

/// The attributes of `<condition>` that only an event's conditions take (TML0405 in a task).
pub(super) const EVENT_ONLY_CONDITION_ATTRIBUTES: &[&str] = &["currentTask", "current_task"];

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
pub(super) fn elements(x: &mut Xsd) {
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
pub(super) fn content_models(x: &mut Xsd) {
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

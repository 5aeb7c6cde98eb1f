//! Which elements TML has, which attributes each takes, and where each may stand.

pub struct ElementSpec {
    pub name: &'static str,
    pub attributes: &'static [&'static str],
    pub required: &'static [&'static str],
    pub children: &'static [&'static str],
}

pub const ELEMENTS: &[ElementSpec] = &[
    ElementSpec {
        name: "mission",
        attributes: &["name"],
        required: &["name"],
        children: &["skill", "behavior", "task", "event_handling"],
    },
    ElementSpec {
        name: "task",
        attributes: &["name"],
        required: &["name"],
        children: &[
            "skill",
            "behavior",
            "repeat",
            "condition",
            "action",
            "task",
            "argument",
        ],
    },
    ElementSpec {
        name: "skill",
        attributes: &["name"],
        required: &["name"],
        children: &[],
    },
    ElementSpec {
        name: "behavior",
        attributes: &["name"],
        required: &["name"],
        children: &[],
    },
    ElementSpec {
        name: "repeat",
        attributes: &["times"],
        required: &["times"],
        children: &[],
    },
    ElementSpec {
        name: "condition",
        attributes: &[
            "parameter",
            "comparison",
            "value",
            "label",
            "currentTask",
            "current_task",
        ],
        required: &[],
        children: &[],
    },
    ElementSpec {
        name: "action",
        attributes: &["name"],
        required: &["name"],
        children: &["argument"],
    },
    ElementSpec {
        name: "argument",
        attributes: &["name", "value", "label"],
        required: &["name"],
        children: &[],
    },
    ElementSpec {
        name: "event_handling",
        attributes: &[],
        required: &[],
        children: &["event"],
    },
    ElementSpec {
        name: "event",
        attributes: &["name"],
        required: &["name"],
        children: &["condition", "action", "termination", "ending", "argument"],
    },
    ElementSpec {
        name: "termination",
        attributes: &["mode", "task"],
        required: &["mode"],
        children: &[],
    },
    ElementSpec {
        name: "ending",
        attributes: &["step"],
        required: &["step"],
        children: &[],
    },
];

pub fn spec(name: &str) -> Option<&'static ElementSpec> {
    ELEMENTS.iter().find(|s| s.name == name)
}

/// The elements under which `name` may stand, for "belongs in" help.
pub fn parents_of(name: &str) -> Vec<&'static str> {
    ELEMENTS
        .iter()
        .filter(|s| s.children.contains(&name))
        .map(|s| s.name)
        .collect()
}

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
    let index = match name {
        "mission" => 0,
        "task" => 1,
        "skill" => 2,
        "behavior" => 3,
        "repeat" => 4,
        "condition" => 5,
        "action" => 6,
        "argument" => 7,
        "event_handling" => 8,
        "event" => 9,
        "termination" => 10,
        "ending" => 11,
        _ => return None,
    };
    Some(&ELEMENTS[index])
}

/// The elements under which `name` may stand, for "belongs in" help.
pub fn parents_of(name: &str) -> Vec<&'static str> {
    ELEMENTS
        .iter()
        .filter(|s| s.children.contains(&name))
        .map(|s| s.name)
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn spec_finds_every_element_by_its_name() {
        for spec in super::ELEMENTS {
            assert_eq!(super::spec(spec.name).map(|s| s.name), Some(spec.name));
        }
        assert!(super::spec("speed").is_none());
    }
}

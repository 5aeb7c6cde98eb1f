//! A generator of large, realistic and clean TML missions, for the robustness tests
//! (`tests/robustness.rs`), the formatter's and the language server's tests, and the
//! benchmarks and examples that measure the compiler at sizes no hand-written mission has.
//!
//! A mission of `n` tasks is: a take-off task, sections of up to ten groups of up to eight leaf
//! tasks each, then a landing task. Leaves cycle through the profile's actions with realistic
//! arguments (points, durations, angles, enumerations); every section memorizes a point in its
//! first leaf and flies back to it in its last; some groups carry skills, `repeat`, parameter and
//! `known` conditions; an `<event_handling>` has events with a `currentTask` reference, a
//! `JUMP_TO_TASK` target and a label read. The result checks with no diagnostic at all, which
//! the tests and the benchmark assert.

use std::fmt::Write;

/// A generated mission and what it holds, for assertions.
pub struct Generated {
    pub text: String,
    /// `<task>` elements.
    pub tasks: usize,
    /// All elements (start tags and self-closed tags).
    pub elements: usize,
    /// All attributes.
    pub attributes: usize,
}

const GROUPS_PER_SECTION: usize = 10;
const LEAVES_PER_GROUP: usize = 8;

struct Writer {
    out: String,
    depth: usize,
    tasks: usize,
    elements: usize,
    attributes: usize,
}

impl Writer {
    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
    }

    fn tag(&mut self, name: &str, attrs: &[(&str, &str)], empty: bool) {
        self.indent();
        self.out.push('<');
        self.out.push_str(name);
        for (key, value) in attrs {
            let _ = write!(self.out, " {key}=\"{value}\"");
        }
        self.out.push_str(if empty { "/>\n" } else { ">\n" });
        self.elements += 1;
        self.attributes += attrs.len();
        if name == "task" {
            self.tasks += 1;
        }
        if !empty {
            self.depth += 1;
        }
    }

    fn open(&mut self, name: &str, attrs: &[(&str, &str)]) {
        self.tag(name, attrs, false);
    }

    fn empty(&mut self, name: &str, attrs: &[(&str, &str)]) {
        self.tag(name, attrs, true);
    }

    fn close(&mut self, name: &str) {
        self.depth -= 1;
        self.indent();
        let _ = writeln!(self.out, "</{name}>");
    }

    /// A leaf task with one action and its arguments.
    fn leaf(&mut self, name: &str, action: &str, arguments: &[(&str, &str, &str)]) {
        self.open("task", &[("name", name)]);
        if arguments.is_empty() {
            self.empty("action", &[("name", action)]);
        } else {
            self.open("action", &[("name", action)]);
            for (arg, kind, value) in arguments {
                self.empty("argument", &[("name", arg), (kind, value)]);
            }
            self.close("action");
        }
        self.close("task");
    }

    /// The `i`-th ordinary leaf: the actions a real mission uses, in turn.
    fn ordinary_leaf(&mut self, name: &str, i: usize) {
        let x = format!("{}.{}", i % 17, i % 10);
        let y = format!("{}.5", i % 13);
        // Below the built-in profile's ceiling (3 m for the body's top), so that the checks
        // that need no world find nothing either.
        let z = format!("{}.5", i % 3);
        match i % 8 {
            0 => {
                let point = format!("({x}, {y}, {z})");
                self.leaf(name, "GO_TO_POINT", &[("coordinates", "value", &point)]);
            }
            1 => {
                let duration = format!("{}", 1 + i % 5);
                self.leaf(name, "WAIT", &[("duration", "value", &duration)]);
            }
            2 => {
                let angle = format!("{}", (i * 15) % 360);
                self.leaf(
                    name,
                    "ROTATE_YAW",
                    &[("orientation angle", "value", &angle)],
                );
            }
            3 => {
                let directions = ["forward", "backward", "left", "right", "up", "down"];
                let distance = format!("{}.25", i % 4);
                self.leaf(
                    name,
                    "MOVE",
                    &[
                        ("direction", "value", directions[i % directions.len()]),
                        ("distance", "value", &distance),
                    ],
                );
            }
            4 => self.leaf(name, "STABILIZE", &[]),
            5 => {
                let point = format!("({x}, -{y}, 0)");
                self.leaf(
                    name,
                    "GO_TO_POINT",
                    &[("relative coordinates", "value", &point)],
                );
            }
            6 => {
                let distance = format!("{}.5", 1 + i % 3);
                self.leaf(name, "MOVE_FORWARDS", &[("distance", "value", &distance)]);
            }
            _ => {
                let directions = ["front", "back", "left", "right"];
                self.leaf(
                    name,
                    "FLIP",
                    &[("direction", "value", directions[i % directions.len()])],
                );
            }
        }
    }
}

/// A clean mission of exactly `tasks` `<task>` elements (at least 8).
pub fn mission(tasks: usize) -> Generated {
    assert!(tasks >= 8, "the generator needs at least 8 tasks");
    let mut w = Writer {
        out: String::with_capacity(tasks * 200),
        depth: 0,
        tasks: 0,
        elements: 0,
        attributes: 0,
    };
    w.out.push_str(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- Generated by tml's tests. -->\n",
    );
    let title = format!("Generated mission of {tasks} tasks");
    w.open("mission", &[("name", &title)]);
    w.empty("skill", &[("name", "AVOID_OBSTACLES")]);
    w.empty("skill", &[("name", "RECOGNIZE_ARUCO_MARKERS")]);
    w.leaf("Take off", "TAKE_OFF", &[]);

    // Plan the sections: each holds one section task, its groups and their leaves.
    let mut remaining = tasks - 2;
    let mut sections: Vec<Vec<usize>> = Vec::new();
    // A section needs at least its own task, one group and two leaves (so that its first leaf
    // memorizes a point and another flies back to it); fewer remaining become extra leaves.
    while remaining >= 4 {
        remaining -= 1;
        let mut groups = Vec::new();
        while groups.len() < GROUPS_PER_SECTION && remaining >= 3 {
            remaining -= 1;
            let leaves = LEAVES_PER_GROUP.min(remaining);
            remaining -= leaves;
            groups.push(leaves);
        }
        sections.push(groups);
    }

    let mut leaf_number = 0;
    for (s, groups) in sections.iter().enumerate() {
        let section = format!("Section {s}");
        let label = format!("start of section {s}");
        let last_group = groups.len() - 1;
        w.open("task", &[("name", &section)]);
        if s % 4 == 1 {
            w.empty("skill", &[("name", "SELF_LOCATE_BY_MARKERS")]);
        }
        if s % 3 == 2 {
            w.empty(
                "condition",
                &[
                    ("parameter", "BATTERY_CHARGE_PERCENTAGE"),
                    ("comparison", "greater than"),
                    ("value", "30"),
                ],
            );
        }
        for (g, &leaves) in groups.iter().enumerate() {
            let group = format!("Group {s}.{g}");
            w.open("task", &[("name", &group)]);
            if g % 5 == 3 {
                w.empty("skill", &[("name", "RECOGNIZE_ITEMS")]);
            }
            if g % 7 == 4 {
                w.empty("repeat", &[("times", "2")]);
            }
            if g == last_group && g > 0 {
                w.empty(
                    "condition",
                    &[("label", &label), ("comparison", "known"), ("value", "yes")],
                );
            }
            for l in 0..leaves {
                let name = format!("Step {s}.{g}.{l}");
                let first = g == 0 && l == 0;
                let last = g == last_group && l + 1 == leaves;
                if first {
                    w.leaf(&name, "MEMORIZE_POINT", &[("coordinates", "label", &label)]);
                } else if last {
                    w.leaf(&name, "GO_TO_POINT", &[("coordinates", "label", &label)]);
                } else {
                    w.ordinary_leaf(&name, leaf_number);
                }
                leaf_number += 1;
            }
            w.close("task");
        }
        w.close("task");
    }
    for i in 0..remaining {
        let name = format!("Extra wait {i}");
        w.leaf(&name, "WAIT", &[("duration", "value", "1")]);
    }
    w.leaf("Land", "LAND", &[]);

    let watched = format!("Section 0/Group 0.{}", sections[0].len() - 1);
    w.open("event_handling", &[]);
    w.open("event", &[("name", "Marker seen")]);
    w.empty("condition", &[("currentTask", &watched)]);
    w.empty(
        "condition",
        &[
            ("parameter", "RECOGNIZED_ARUCO_MARKERS"),
            ("comparison", "includes"),
            ("value", "1"),
        ],
    );
    w.empty("action", &[("name", "STABILIZE")]);
    w.open("action", &[("name", "GO_TO_POINT")]);
    w.empty(
        "argument",
        &[("name", "coordinates"), ("label", "start of section 0")],
    );
    w.close("action");
    w.empty("termination", &[("mode", "CONTINUE")]);
    w.close("event");
    w.open("event", &[("name", "Action timed out")]);
    w.empty(
        "condition",
        &[
            ("parameter", "ACTION_FAILURE"),
            ("comparison", "equal"),
            ("value", "timeout"),
        ],
    );
    w.empty("termination", &[("mode", "JUMP_TO_TASK"), ("task", "Land")]);
    w.close("event");
    w.open("event", &[("name", "Low battery")]);
    w.empty(
        "condition",
        &[
            ("parameter", "BATTERY_CHARGE_PERCENTAGE"),
            ("comparison", "less than"),
            ("value", "15"),
        ],
    );
    w.empty("action", &[("name", "LAND")]);
    w.empty("termination", &[("mode", "ABORT_MISSION")]);
    w.close("event");
    w.close("event_handling");
    w.close("mission");
    assert_eq!(w.tasks, tasks, "the generator's plan is exact");
    Generated {
        text: w.out,
        tasks: w.tasks,
        elements: w.elements,
        attributes: w.attributes,
    }
}

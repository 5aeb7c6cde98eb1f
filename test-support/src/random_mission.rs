//! Random small missions and scripted environments, as proptest strategies, for the optimizer's
//! equivalence property (`tests/optimizer.rs`), the VM's (`tests/vm_equivalence.rs`,
//! `tests/vm_no_alloc.rs`) and the formatter's (`tests/fmt.rs`).
//!
//! A mission is generated as a [`MissionSpec`] (a tree of tasks of depth at most 4, mission
//! skills, events) and rendered as TML text, so it goes through checking and lowering like a real
//! one. The spec is valid by construction: task names are unique (`t0`, `t1`, ... in document
//! order) so every task reference resolves, labels are read only when some action writes them,
//! comparisons fit their parameters and values lie in their ranges. It aims at what the passes
//! rewrite: single-child compounds, repeated and guarded tasks, skills on nested tasks and the
//! mission, conditions that are constant or contradictory, `known` labels, skill-fed parameters,
//! events scoped by `currentTask` with every termination mode (jumps to any task), and handler
//! bodies that repeat. A script gives statuses (running, done, failed with a reason) and
//! parameter values that change over the steps, within the profile's ranges.

use proptest::prelude::*;
use proptest::sample::Index;
use std::fmt::Write;
use tml_compiler::interp::timeline::Step;
use tml_compiler::interp::{ParamValue, Status, Timeline};
use tml_compiler::profile::{ParameterId, Profile};

const LABELS: [&str; 3] = ["a", "b", "c"];
const SKILLS: [&str; 4] = [
    "AVOID_OBSTACLES",
    "RECOGNIZE_ARUCO_MARKERS",
    "RECOGNIZE_ITEMS",
    "RECOGNIZE_VISUAL_MARKERS",
];
const COMPARISONS: [&str; 6] = [
    "equal",
    "not equal to",
    "less than",
    "less than or equal to",
    "greater than",
    "greater than or equal to",
];
const COLORS: [&str; 3] = ["red", "green", "blue"];

#[derive(Debug, Clone)]
pub struct MissionSpec {
    /// A bit set over [`SKILLS`].
    pub skills: u8,
    pub tasks: Vec<TaskSpec>,
    pub events: Vec<EventSpec>,
}

#[derive(Debug, Clone)]
pub struct TaskSpec {
    pub skills: u8,
    pub repeat: Option<u32>,
    pub conditions: Vec<ConditionSpec>,
    pub body: Body,
}

#[derive(Debug, Clone)]
pub enum Body {
    Action(ActionSpec),
    Tasks(Vec<TaskSpec>),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActionSpec {
    TakeOff,
    Land,
    Stabilize,
    Wait(u8),
    GoTo(u8),
    GoToLabel(u8),
    Memorize(u8),
    MoveForwards(u8),
    Flip(u8),
    Rotate(u8),
    PickUp,
    Explore(bool),
}

#[derive(Debug, Clone)]
pub enum ConditionSpec {
    /// A comparison of [`COMPARISONS`] with a percentage.
    Battery(u8, u8),
    /// `greater than` the first and `less than` the second: sometimes impossible.
    BatteryBand(u8, u8),
    Color(bool, u8),
    /// `Item A found`, fed by RECOGNIZE_ITEMS.
    Item(bool, bool),
    /// `includes`, `equal`, `not equal to` on RECOGNIZED_ARUCO_MARKERS (fed by a skill).
    Markers(u8, u8),
    /// `visualMarker` (fed by a skill, no range).
    Visual(u8, u8),
    Known(u8, bool),
    /// `CURRENT_TASK` equal (or not) to a task.
    Task(bool, Index),
    /// `action confirmation` equal success (or failure).
    Outcome(bool),
    /// `ACTION_FAILURE` equal timeout (or general).
    Failure(bool),
    /// Two conditions that often contradict each other: `known` yes and no on a label (0), a
    /// color equal and not equal to one value (1), markers equal to one and including another (2).
    Contradiction(u8, u8, u8),
}

#[derive(Debug, Clone)]
pub struct EventSpec {
    pub current_task: Option<Index>,
    pub conditions: Vec<ConditionSpec>,
    pub actions: Vec<ActionSpec>,
    pub termination: TerminationSpec,
}

#[derive(Debug, Clone)]
pub enum TerminationSpec {
    Next,
    Continue,
    Repeat,
    Abort,
    Jump(Index),
    AbortMission,
    EndMission,
}

fn skill_set() -> impl Strategy<Value = u8> {
    prop_oneof![5 => Just(0u8), 3 => 1u8..16]
}

fn action() -> impl Strategy<Value = ActionSpec> {
    use ActionSpec::*;
    prop_oneof![
        1 => Just(TakeOff),
        1 => Just(Land),
        2 => Just(Stabilize),
        2 => (0u8..3).prop_map(Wait),
        2 => (0u8..3).prop_map(GoTo),
        3 => (0u8..3).prop_map(GoToLabel),
        3 => (0u8..3).prop_map(Memorize),
        1 => (0u8..3).prop_map(MoveForwards),
        1 => (0u8..2).prop_map(Flip),
        1 => (0u8..3).prop_map(Rotate),
        1 => Just(PickUp),
        1 => any::<bool>().prop_map(Explore),
    ]
}

fn battery_value() -> impl Strategy<Value = u8> {
    prop_oneof![
        3 => prop::sample::select(vec![0u8, 1, 10, 15, 20, 50, 80, 99, 100]),
        1 => 0u8..=100,
    ]
}

fn condition() -> impl Strategy<Value = ConditionSpec> {
    use ConditionSpec::*;
    prop_oneof![
        4 => (0u8..6, battery_value()).prop_map(|(c, v)| Battery(c, v)),
        1 => (battery_value(), battery_value()).prop_map(|(a, b)| BatteryBand(a, b)),
        2 => (any::<bool>(), 0u8..3).prop_map(|(e, v)| Color(e, v)),
        2 => (any::<bool>(), any::<bool>()).prop_map(|(e, v)| Item(e, v)),
        2 => (0u8..3, 1u8..4).prop_map(|(c, v)| Markers(c, v)),
        1 => (0u8..6, 0u8..3).prop_map(|(c, v)| Visual(c, v)),
        3 => (0u8..3, any::<bool>()).prop_map(|(l, k)| Known(l, k)),
        3 => (any::<bool>(), any::<Index>()).prop_map(|(e, t)| Task(e, t)),
        2 => any::<bool>().prop_map(Outcome),
        1 => any::<bool>().prop_map(Failure),
        1 => (0u8..3, 0u8..3, 0u8..3).prop_map(|(k, v, w)| Contradiction(k, v, w)),
    ]
}

fn conditions() -> impl Strategy<Value = Vec<ConditionSpec>> {
    prop_oneof![
        3 => Just(Vec::new()),
        2 => prop::collection::vec(condition(), 1..=1),
        1 => prop::collection::vec(condition(), 2..=3),
    ]
}

/// A task's skills, `repeat` and conditions.
fn header() -> impl Strategy<Value = (u8, Option<u32>, Vec<ConditionSpec>)> {
    (
        skill_set(),
        prop_oneof![6 => Just(None), 1 => Just(Some(1u32)), 2 => Just(Some(2)), 1 => Just(Some(3))],
        conditions(),
    )
}

fn task() -> impl Strategy<Value = TaskSpec> {
    let leaf = (header(), action()).prop_map(|((skills, repeat, conditions), a)| TaskSpec {
        skills,
        repeat,
        conditions,
        body: Body::Action(a),
    });
    leaf.prop_recursive(3, 24, 3, |inner| {
        let children = prop_oneof![
            3 => prop::collection::vec(inner.clone(), 1..=1),
            2 => prop::collection::vec(inner, 2..=3),
        ];
        (header(), children).prop_map(|((skills, repeat, conditions), tasks)| TaskSpec {
            skills,
            repeat,
            conditions,
            body: Body::Tasks(tasks),
        })
    })
}

fn event_action() -> impl Strategy<Value = ActionSpec> {
    use ActionSpec::*;
    prop_oneof![
        3 => Just(Land),
        2 => Just(Stabilize),
        1 => (0u8..2).prop_map(Flip),
        2 => (0u8..3).prop_map(Memorize),
        1 => (0u8..3).prop_map(GoToLabel),
        1 => (0u8..3).prop_map(GoTo),
        1 => (0u8..3).prop_map(Wait),
    ]
}

/// A few bodies many events share, or any other.
fn body() -> impl Strategy<Value = Vec<ActionSpec>> {
    use ActionSpec::*;
    prop_oneof![
        3 => Just(vec![Land]),
        2 => Just(vec![Stabilize, Land]),
        2 => Just(vec![Memorize(0)]),
        1 => Just(Vec::new()),
        3 => prop::collection::vec(event_action(), 0..=3),
    ]
}

fn termination() -> impl Strategy<Value = TerminationSpec> {
    use TerminationSpec::*;
    prop_oneof![
        2 => Just(Next),
        2 => Just(Continue),
        2 => Just(Repeat),
        2 => Just(Abort),
        3 => any::<Index>().prop_map(Jump),
        1 => Just(AbortMission),
        1 => Just(EndMission),
    ]
}

fn event() -> impl Strategy<Value = EventSpec> {
    (
        prop_oneof![1 => Just(None), 2 => any::<Index>().prop_map(Some)],
        conditions(),
        body(),
        termination(),
    )
        .prop_map(
            |(current_task, conditions, actions, termination)| EventSpec {
                current_task,
                conditions,
                actions,
                termination,
            },
        )
}

/// A random mission spec; render it with [`MissionSpec::render`].
pub fn mission() -> impl Strategy<Value = MissionSpec> {
    (
        skill_set(),
        prop::collection::vec(task(), 1..=3),
        prop::collection::vec(event(), 0..=4),
    )
        .prop_map(|(skills, tasks, events)| MissionSpec {
            skills,
            tasks,
            events,
        })
}

struct Renderer {
    out: String,
    /// Task names are `t{n}`, numbered in document order.
    next_task: usize,
    tasks: usize,
    written: Vec<u8>,
}

impl MissionSpec {
    /// The mission as TML text.
    pub fn render(&self) -> String {
        let mut written = Vec::new();
        let mut tasks = 0;
        for t in &self.tasks {
            t.visit(&mut |t| {
                tasks += 1;
                if let Body::Action(ActionSpec::Memorize(l)) = t.body {
                    written.push(l);
                }
            });
        }
        for e in &self.events {
            for a in &e.actions {
                if let ActionSpec::Memorize(l) = a {
                    written.push(*l);
                }
            }
        }
        written.sort_unstable();
        written.dedup();
        let mut r = Renderer {
            out: String::with_capacity(2048),
            next_task: 0,
            tasks,
            written,
        };
        r.out.push_str("<mission name=\"random\">\n");
        r.skills(self.skills, 1);
        for t in &self.tasks {
            r.task(t, 1);
        }
        if !self.events.is_empty() {
            r.out.push_str("  <event_handling>\n");
            for (i, e) in self.events.iter().enumerate() {
                r.event(i, e);
            }
            r.out.push_str("  </event_handling>\n");
        }
        r.out.push_str("</mission>\n");
        r.out
    }
}

impl TaskSpec {
    fn visit(&self, f: &mut impl FnMut(&TaskSpec)) {
        f(self);
        if let Body::Tasks(children) = &self.body {
            for c in children {
                c.visit(f);
            }
        }
    }
}

impl Renderer {
    fn indent(&mut self, depth: usize) {
        for _ in 0..depth {
            self.out.push_str("  ");
        }
    }

    fn line(&mut self, depth: usize, text: &str) {
        self.indent(depth);
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn skills(&mut self, set: u8, depth: usize) {
        for (i, name) in SKILLS.iter().enumerate() {
            if set & (1 << i) != 0 {
                self.line(depth, &format!("<skill name=\"{name}\"/>"));
            }
        }
    }

    fn task_name(&self, index: &Index) -> String {
        format!("t{}", index.index(self.tasks))
    }

    /// A label some action writes, or `None` when there is none.
    fn label(&self, l: u8) -> Option<&'static str> {
        if self.written.is_empty() {
            return None;
        }
        let written = if self.written.contains(&l) {
            l
        } else {
            self.written[l as usize % self.written.len()]
        };
        Some(LABELS[written as usize])
    }

    fn task(&mut self, t: &TaskSpec, depth: usize) {
        let name = format!("t{}", self.next_task);
        self.next_task += 1;
        self.line(depth, &format!("<task name=\"{name}\">"));
        self.skills(t.skills, depth + 1);
        if let Some(n) = t.repeat {
            self.line(depth + 1, &format!("<repeat times=\"{n}\"/>"));
        }
        for c in &t.conditions {
            self.condition(c, depth + 1);
        }
        match &t.body {
            Body::Action(a) => self.action(*a, depth + 1),
            Body::Tasks(children) => {
                for c in children {
                    self.task(c, depth + 1);
                }
            }
        }
        self.line(depth, "</task>");
    }

    fn compare(&mut self, depth: usize, parameter: &str, comparison: &str, value: &str) {
        self.line(
            depth,
            &format!(
                "<condition parameter=\"{parameter}\" comparison=\"{comparison}\" value=\"{value}\"/>"
            ),
        );
    }

    fn condition(&mut self, c: &ConditionSpec, depth: usize) {
        let equal = |e: bool| if e { "equal" } else { "not equal to" };
        let battery = "BATTERY_CHARGE_PERCENTAGE";
        match c {
            ConditionSpec::Battery(cmp, v) => {
                self.compare(depth, battery, COMPARISONS[*cmp as usize], &v.to_string())
            }
            ConditionSpec::BatteryBand(low, high) => {
                self.compare(depth, battery, "greater than", &low.to_string());
                self.compare(depth, battery, "less than", &high.to_string());
            }
            ConditionSpec::Color(e, v) => {
                self.compare(depth, "observed_color", equal(*e), COLORS[*v as usize])
            }
            ConditionSpec::Item(e, v) => self.compare(
                depth,
                "Item A found",
                equal(*e),
                if *v { "yes" } else { "no" },
            ),
            ConditionSpec::Markers(cmp, v) => {
                let cmp = ["includes", "equal", "not equal to"][*cmp as usize];
                self.compare(depth, "RECOGNIZED_ARUCO_MARKERS", cmp, &v.to_string())
            }
            ConditionSpec::Visual(cmp, v) => self.compare(
                depth,
                "visualMarker",
                COMPARISONS[*cmp as usize],
                &v.to_string(),
            ),
            ConditionSpec::Known(l, known) => {
                if let Some(label) = self.label(*l) {
                    let value = if *known { "yes" } else { "no" };
                    self.line(
                        depth,
                        &format!(
                            "<condition label=\"{label}\" comparison=\"known\" value=\"{value}\"/>"
                        ),
                    );
                }
            }
            ConditionSpec::Task(e, t) => {
                let name = self.task_name(t);
                self.compare(depth, "CURRENT_TASK", equal(*e), &name)
            }
            ConditionSpec::Outcome(success) => self.compare(
                depth,
                "action confirmation",
                "equal",
                if *success { "success" } else { "failure" },
            ),
            ConditionSpec::Failure(timeout) => self.compare(
                depth,
                "ACTION_FAILURE",
                "equal",
                if *timeout { "timeout" } else { "general" },
            ),
            ConditionSpec::Contradiction(2, v, w) => {
                let markers = "RECOGNIZED_ARUCO_MARKERS";
                self.compare(depth, markers, "equal", &(v + 1).to_string());
                self.compare(depth, markers, "includes", &(w + 1).to_string());
            }
            ConditionSpec::Contradiction(kind, v, _) => match self.label(*v) {
                Some(label) if *kind == 0 => {
                    for value in ["yes", "no"] {
                        self.line(
                            depth,
                            &format!("<condition label=\"{label}\" comparison=\"known\" value=\"{value}\"/>"),
                        );
                    }
                }
                _ => {
                    let color = COLORS[*v as usize];
                    self.compare(depth, "observed_color", "equal", color);
                    self.compare(depth, "observed_color", "not equal to", color);
                }
            },
        }
    }

    fn action(&mut self, a: ActionSpec, depth: usize) {
        let (name, argument): (&str, Option<(&str, String, bool)>) = match a {
            ActionSpec::TakeOff => ("TAKE_OFF", None),
            ActionSpec::Land => ("LAND", None),
            ActionSpec::Stabilize => ("STABILIZE", None),
            ActionSpec::Wait(v) => ("WAIT", Some(("duration", (v + 1).to_string(), false))),
            ActionSpec::GoTo(v) => (
                "GO_TO_POINT",
                Some(("coordinates", format!("({v}, 1, 2.5)"), false)),
            ),
            ActionSpec::GoToLabel(l) => match self.label(l) {
                Some(label) => (
                    "GO_TO_POINT",
                    Some(("coordinates", label.to_string(), true)),
                ),
                None => (
                    "GO_TO_POINT",
                    Some(("coordinates", "(0, 0, 1)".to_string(), false)),
                ),
            },
            ActionSpec::Memorize(l) => (
                "MEMORIZE_POINT",
                Some(("coordinates", LABELS[l as usize].to_string(), true)),
            ),
            ActionSpec::MoveForwards(v) => {
                ("MOVE_FORWARDS", Some(("distance", v.to_string(), false)))
            }
            ActionSpec::Flip(v) => (
                "FLIP",
                Some((
                    "direction",
                    ["front", "back"][v as usize].to_string(),
                    false,
                )),
            ),
            ActionSpec::Rotate(v) => (
                "ROTATE_YAW",
                Some((
                    "orientation angle",
                    (i32::from(v) * 90 - 90).to_string(),
                    false,
                )),
            ),
            ActionSpec::PickUp => ("PICK_UP_ITEM", None),
            ActionSpec::Explore(map) => (
                "EXPLORE_SPACE",
                Some((
                    "build map",
                    if map { "yes" } else { "no" }.to_string(),
                    false,
                )),
            ),
        };
        match argument {
            None => self.line(depth, &format!("<action name=\"{name}\"/>")),
            Some((argument, value, label)) => {
                let kind = if label { "label" } else { "value" };
                self.line(depth, &format!("<action name=\"{name}\">"));
                self.line(
                    depth + 1,
                    &format!("<argument name=\"{argument}\" {kind}=\"{value}\"/>"),
                );
                self.line(depth, "</action>");
            }
        }
    }

    fn event(&mut self, i: usize, e: &EventSpec) {
        self.line(2, &format!("<event name=\"e{i}\">"));
        if let Some(t) = &e.current_task {
            let name = self.task_name(t);
            self.line(3, &format!("<condition currentTask=\"{name}\"/>"));
        }
        for c in &e.conditions {
            self.condition(c, 3);
        }
        for a in &e.actions {
            self.action(*a, 3);
        }
        let mode = match &e.termination {
            TerminationSpec::Next => "NEXT_TASK",
            TerminationSpec::Continue => "CONTINUE",
            TerminationSpec::Repeat => "REPEAT_TASK",
            TerminationSpec::Abort => "ABORT_TASK",
            TerminationSpec::Jump(t) => {
                let name = self.task_name(t);
                self.line(
                    3,
                    &format!("<termination mode=\"JUMP_TO_TASK\" task=\"{name}\"/>"),
                );
                self.line(2, "</event>");
                return;
            }
            TerminationSpec::AbortMission => "ABORT_MISSION",
            TerminationSpec::EndMission => "END_MISSION",
        };
        self.line(3, &format!("<termination mode=\"{mode}\"/>"));
        self.line(2, "</event>");
    }
}

// ---- Scripts --------------------------------------------------------------------------------

/// The parameters a script sets, with the values it may give them.
#[derive(Debug, Clone, Copy)]
enum Setting {
    Battery(u8),
    Markers(u8),
    Color(u8),
    Item(bool),
    Bucket(bool),
    Visual(u8),
}

const PARAMETERS: [&str; 6] = [
    "BATTERY_CHARGE_PERCENTAGE",
    "RECOGNIZED_ARUCO_MARKERS",
    "observed_color",
    "Item A found",
    "Bucket A found",
    "visualMarker",
];

fn setting() -> impl Strategy<Value = (Setting, bool)> {
    let value = prop_oneof![
        4 => battery_value().prop_map(Setting::Battery),
        3 => (0u8..8).prop_map(Setting::Markers),
        2 => (0u8..3).prop_map(Setting::Color),
        2 => any::<bool>().prop_map(Setting::Item),
        1 => any::<bool>().prop_map(Setting::Bucket),
        1 => (0u8..3).prop_map(Setting::Visual),
    ];
    // Now and then the value is cleared instead.
    (value, prop::bool::weighted(0.1))
}

fn status() -> impl Strategy<Value = Status> {
    prop_oneof![
        5 => Just(Status::Running),
        4 => Just(Status::Done),
        1 => prop::sample::select(vec!["timeout", "general", "battery"])
            .prop_map(|r| Status::Failed(r.to_string())),
    ]
}

/// A random script over the built-in profile's vehicle parameters.
pub fn script() -> impl Strategy<Value = Timeline> {
    let profile = Profile::builtin();
    let ids: Vec<ParameterId> = PARAMETERS
        .iter()
        .map(|p| {
            ParameterId(
                profile
                    .find_parameter(p)
                    .expect("a built-in parameter")
                    .id(),
            )
        })
        .collect();
    let step = (
        status(),
        prop_oneof![4 => Just(1u32), 1 => 2u32..4],
        prop::collection::vec(setting(), 0..=2),
    );
    prop::collection::vec(step, 0..=16).prop_map(move |steps| Timeline {
        steps: steps
            .into_iter()
            .map(|(status, repeat, settings)| Step {
                status,
                repeat,
                set: settings
                    .into_iter()
                    .map(|(setting, clear)| {
                        let (i, value) = match setting {
                            Setting::Battery(v) => (0, ParamValue::Number(f64::from(v))),
                            Setting::Markers(bits) => (
                                1,
                                ParamValue::Set(
                                    (0..3)
                                        .filter(|b| bits & (1 << b) != 0)
                                        .map(|b| f64::from(b + 1))
                                        .collect(),
                                ),
                            ),
                            Setting::Color(v) => (2, ParamValue::Enum(v as usize)),
                            Setting::Item(b) => (3, ParamValue::Bool(b)),
                            Setting::Bucket(b) => (4, ParamValue::Bool(b)),
                            Setting::Visual(v) => (5, ParamValue::Number(f64::from(v))),
                        };
                        (ids[i], (!clear).then_some(value))
                    })
                    .collect(),
            })
            .collect(),
    })
}

/// The script as TOML, to replay a failure with `examples/trace.rs`.
pub fn script_toml(script: &Timeline, profile: &Profile) -> String {
    let mut out = String::new();
    for step in &script.steps {
        out.push_str("[[step]]\n");
        match &step.status {
            Status::Running => out.push_str("action = \"running\"\n"),
            Status::Done => {}
            Status::Failed(reason) => {
                let _ = writeln!(out, "action = \"failed\"\nreason = \"{reason}\"");
            }
        }
        if step.repeat != 1 {
            let _ = writeln!(out, "repeat = {}", step.repeat);
        }
        if !step.set.is_empty() {
            let parts: Vec<String> = step
                .set
                .iter()
                .map(|(id, v)| {
                    let p = profile.parameter(*id);
                    let value = match v {
                        None => "\"none\"".to_string(),
                        Some(ParamValue::Number(x)) => x.to_string(),
                        Some(ParamValue::Set(items)) => format!(
                            "[{}]",
                            items
                                .iter()
                                .map(f64::to_string)
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                        Some(ParamValue::Enum(i)) => format!("\"{}\"", p.values[*i]),
                        Some(ParamValue::Bool(b)) => {
                            format!("\"{}\"", if *b { "yes" } else { "no" })
                        }
                    };
                    format!("\"{}\" = {value}", p.name)
                })
                .collect();
            let _ = writeln!(out, "set = {{ {} }}", parts.join(", "));
        }
    }
    out
}

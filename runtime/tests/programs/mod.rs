//! Hand-built programs for the runtime's tests: a realistic vocabulary and a builder that lays
//! out a task tree the way the compiler's back end does (states in depth-first order, child
//! lists contiguous, exit effects undoing entry effects), so tests need not depend on the
//! compiler. A module of the runtime's tests (`mod programs;`) like `vm_support`: they alone
//! use it, and the shared `tml-test-support` cannot depend on the runtime they test.
#![allow(dead_code)]

use tml_runtime::behavior::{Behavior, Role};
use tml_runtime::binary;
use tml_runtime::program::{
    Action, ArgValue, Argument, ArgumentDef, Call, Condition, Debug, Effect, Event, Location, NONE,
    Outcome, ParamType, Parameter, Program, Range, Source, State, StateKind, Termination,
    Vocabulary,
};

pub fn vocabulary() -> Vocabulary {
    let arg = |name: &str, values: &[&str], writes_label: bool| ArgumentDef {
        name: name.into(),
        writes_label,
        role: Role::Other,
        values: values.iter().map(|&v| v.into()).collect(),
    };
    let action = |name: &str, commands_vehicle: bool, arguments: Vec<ArgumentDef>| Action {
        name: name.into(),
        // The behaviour matters here only for whether the action commands the vehicle.
        behavior: if commands_vehicle {
            Behavior::Stabilize
        } else {
            Behavior::Memorize
        },
        arguments,
    };
    let param = |name: &str, ty, source, skill, values: &[&str]| Parameter {
        name: name.into(),
        ty,
        source,
        skill,
        values: values.iter().map(|&v| v.into()).collect(),
    };
    Vocabulary {
        actions: vec![
            action("TAKE_OFF", true, vec![]),
            action("LAND", true, vec![]),
            action(
                "GO_TO_POINT",
                true,
                vec![arg("coordinates", &[], false), arg("speed", &[], false)],
            ),
            action("MEMORIZE_POINT", false, vec![arg("label", &[], true)]),
            action("WAIT", true, vec![arg("duration", &[], false)]),
            action(
                "FLIP",
                true,
                vec![arg("direction", &["front", "back", "left", "right"], false)],
            ),
            action(
                "SAY",
                false,
                vec![arg("message", &[], false), arg("loud", &[], false)],
            ),
        ],
        skills: vec!["AVOID_OBSTACLES".into(), "RECOGNIZE_ARUCO_MARKERS".into()],
        parameters: vec![
            param(
                "battery_charge_percentage",
                ParamType::Number,
                Source::Vehicle,
                NONE,
                &[],
            ),
            param(
                "aruco_visual_markers",
                ParamType::Set,
                Source::Vehicle,
                1,
                &[],
            ),
            param(
                "action_confirmation",
                ParamType::Enum,
                Source::ActionOutcome,
                NONE,
                &["success", "failure"],
            ),
            param(
                "action_failure",
                ParamType::Enum,
                Source::ActionFailure,
                NONE,
                &["timeout", "blocked"],
            ),
            param("emergency", ParamType::Bool, Source::Vehicle, NONE, &[]),
            param(
                "current_task",
                ParamType::Task,
                Source::CurrentTask,
                NONE,
                &[],
            ),
        ],
    }
}

/// A task of the tree to build.
pub struct Task {
    pub name: String,
    pub repeat: u32,
    pub guard: Vec<Condition>,
    /// Skills switched on while the task is active.
    pub skills: Vec<u32>,
    pub body: Body,
}

pub enum Body {
    /// An action by name with its arguments by name.
    Call(&'static str, Vec<(&'static str, ArgValue)>),
    Children(Vec<Task>),
}

pub fn leaf(name: &str, action: &'static str, args: Vec<(&'static str, ArgValue)>) -> Task {
    Task {
        name: name.into(),
        repeat: 1,
        guard: vec![],
        skills: vec![],
        body: Body::Call(action, args),
    }
}

pub fn compound(name: &str, children: Vec<Task>) -> Task {
    Task {
        name: name.into(),
        repeat: 1,
        guard: vec![],
        skills: vec![],
        body: Body::Children(children),
    }
}

impl Task {
    pub fn repeat(mut self, n: u32) -> Task {
        self.repeat = n;
        self
    }

    pub fn guard(mut self, c: Condition) -> Task {
        self.guard.push(c);
        self
    }

    pub fn skill(mut self, s: u32) -> Task {
        self.skills.push(s);
        self
    }
}

pub struct Builder {
    pub p: Program,
    debug: Debug,
    line: u32,
}

impl Default for Builder {
    fn default() -> Self {
        Builder::new()
    }
}

impl Builder {
    pub fn new() -> Builder {
        Builder {
            p: Program {
                vocabulary: vocabulary(),
                ..Program::default()
            },
            debug: Debug {
                file: "mission.xml".into(),
                mission: "test mission".into(),
                ..Debug::default()
            },
            line: 1,
        }
    }

    fn next_location(&mut self) -> Location {
        self.line += 1;
        Location {
            line: self.line,
            column: 3 + self.line % 7,
        }
    }

    pub fn number(&mut self, x: f64) -> u32 {
        self.p.numbers.push(x);
        self.p.numbers.len() as u32 - 1
    }

    pub fn point(&mut self, x: [f64; 3]) -> u32 {
        self.p.points.push(x);
        self.p.points.len() as u32 - 1
    }

    pub fn text(&mut self, s: &str) -> u32 {
        self.p.texts.push(s.into());
        self.p.texts.len() as u32 - 1
    }

    pub fn label(&mut self, name: &str) -> u32 {
        self.debug.labels.push(name.into());
        self.p.labels += 1;
        self.p.labels - 1
    }

    pub fn call(&mut self, action: &str, args: &[(&str, ArgValue)]) -> u32 {
        let a = self
            .p
            .vocabulary
            .actions
            .iter()
            .position(|x| x.name.is(action))
            .expect("an action of the test vocabulary");
        let start = self.p.arguments.len();
        for (name, value) in args {
            let index = self.p.vocabulary.actions[a]
                .arguments
                .iter()
                .position(|x| x.name.is(name))
                .expect("an argument of the action");
            self.p.arguments.push(Argument {
                index: index as u32,
                value: *value,
            });
        }
        self.p.calls.push(Call {
            action: a as u32,
            arguments: Range::new(start, args.len()),
        });
        let at = self.next_location();
        self.debug.call_locations.push(at);
        self.p.calls.len() as u32 - 1
    }

    pub fn guard(&mut self, conditions: &[Condition]) -> Range {
        let start = self.p.guards.len();
        for c in conditions {
            self.p.guards.push(self.p.conditions.len() as u32);
            self.p.conditions.push(*c);
            let at = self.next_location();
            self.debug.condition_locations.push(at);
        }
        Range::new(start, conditions.len())
    }

    pub fn event(
        &mut self,
        name: &str,
        scope: u32,
        guard: &[Condition],
        body: &[u32],
        termination: Termination,
    ) {
        let guard = self.guard(guard);
        let start = self.p.body_calls.len();
        self.p.body_calls.extend_from_slice(body);
        self.p.events.push(Event {
            scope,
            guard,
            body: Range::new(start, body.len()),
            termination,
        });
        self.debug.event_names.push(name.into());
        let at = self.next_location();
        self.debug.event_locations.push(at);
    }

    /// Lays out the tree under the root (state 0) with the mission's skills; the root's
    /// children are `tasks`. Must be called before `event` refers to states by index.
    pub fn tree(&mut self, mission_skills: &[u32], tasks: Vec<Task>) {
        let root = Task {
            name: String::new(),
            repeat: 1,
            guard: vec![],
            skills: mission_skills.to_vec(),
            body: Body::Children(tasks),
        };
        self.place(&root, NONE, "");
    }

    fn place(&mut self, task: &Task, parent: u32, prefix: &str) -> u32 {
        let s = self.p.states.len();
        let path = if parent == NONE {
            String::new()
        } else if prefix.is_empty() {
            task.name.clone()
        } else {
            format!("{prefix}/{}", task.name)
        };
        let task_index = if parent == NONE {
            NONE
        } else {
            self.debug.task_paths.push(path.clone());
            self.debug.task_paths.len() as u32 - 1
        };
        let at = if parent == NONE {
            Location::default()
        } else {
            self.next_location()
        };
        self.debug.state_locations.push(at);
        let guard = self.guard(&task.guard);
        let entry_start = self.p.effects.len();
        for &k in &task.skills {
            self.p.effects.push(Effect::SkillOn(k));
        }
        let exit_start = self.p.effects.len();
        for &k in task.skills.iter().rev() {
            self.p.effects.push(Effect::SkillOff(k));
        }
        self.p.states.push(State {
            parent,
            kind: StateKind::Leaf(0),
            next: NONE,
            repeat: task.repeat,
            guard,
            entry: Range::new(entry_start, task.skills.len()),
            exit: Range::new(exit_start, task.skills.len()),
        });
        self.debug.state_tasks.push(task_index);
        let kind = match &task.body {
            Body::Call(action, args) => StateKind::Leaf(self.call(action, args)),
            Body::Children(children) => {
                let placed: Vec<u32> = children
                    .iter()
                    .map(|c| self.place(c, s as u32, &path))
                    .collect();
                for pair in placed.windows(2) {
                    self.p.states[pair[0] as usize].next = pair[1];
                }
                let start = self.p.children.len();
                self.p.children.extend_from_slice(&placed);
                StateKind::Compound(Range::new(start, placed.len()))
            }
        };
        self.p.states[s].kind = kind;
        s as u32
    }

    pub fn finish(self, debug: bool) -> Program {
        let mut p = self.p;
        p.debug = Some(self.debug);
        // The layout the binary reader rebuilds (tables in state order, then event order).
        let p = binary::read(&binary::write(&p)).expect("the builder's program encodes");
        if debug { p } else { binary::strip(&p) }
    }
}

/// Take off, fly to a point, land.
pub fn simple() -> Program {
    let mut b = Builder::new();
    let point = b.point([1.0, 2.0, 3.5]);
    b.tree(
        &[],
        vec![
            leaf("take off", "TAKE_OFF", vec![]),
            leaf(
                "go",
                "GO_TO_POINT",
                vec![("coordinates", ArgValue::Point(point))],
            ),
            leaf("land", "LAND", vec![]),
        ],
    );
    b.finish(true)
}

/// A mission in the manner of the IMAV 2016 one: skills, a repeated search with guards,
/// memorized points, and events of every termination kind.
pub fn imav() -> Program {
    let mut b = Builder::new();
    let home = b.label("home");
    let found = b.label("marker");
    let low = b.number(25.0);
    let speed = b.number(1.5);
    let marker = b.number(7.0);
    let wait = b.number(2.0);
    let p1 = b.point([0.0, 0.0, 1.5]);
    let p2 = b.point([4.0, -2.0, 1.5]);
    let p3 = b.point([8.25, 3.0, 2.0]);
    let hello = b.text("searching");
    let battery = |c, n| Condition::Compare {
        parameter: 0,
        comparison: c,
        value: tml_runtime::program::Value::Number(n),
    };
    use tml_runtime::program::Comparison as C;
    b.tree(
        &[0],
        vec![
            leaf("take off", "TAKE_OFF", vec![]),
            leaf(
                "remember home",
                "MEMORIZE_POINT",
                vec![("label", ArgValue::Label(home))],
            ),
            compound(
                "search",
                vec![
                    leaf(
                        "say",
                        "SAY",
                        vec![
                            ("message", ArgValue::Text(hello)),
                            ("loud", ArgValue::Bool(true)),
                        ],
                    ),
                    leaf(
                        "first",
                        "GO_TO_POINT",
                        vec![
                            ("coordinates", ArgValue::Point(p2)),
                            ("speed", ArgValue::Number(speed)),
                        ],
                    ),
                    leaf(
                        "second",
                        "GO_TO_POINT",
                        vec![("coordinates", ArgValue::Point(p3))],
                    )
                    .guard(battery(C::Greater, low)),
                    compound(
                        "look",
                        vec![
                            leaf("flip", "FLIP", vec![("direction", ArgValue::Enum(2))]),
                            leaf("wait", "WAIT", vec![("duration", ArgValue::Number(wait))]),
                        ],
                    )
                    .skill(1)
                    .repeat(2),
                ],
            )
            .repeat(3)
            .guard(Condition::Known {
                label: home,
                known: true,
            }),
            leaf(
                "back",
                "GO_TO_POINT",
                vec![("coordinates", ArgValue::Label(home))],
            ),
            leaf("land", "LAND", vec![]),
        ],
    );
    // States: 0 root, 1 take off, 2 remember, 3 search, 4 say, 5 first, 6 second, 7 look,
    // 8 flip, 9 wait, 10 back, 11 land.
    let land = b.call("LAND", &[]);
    let remember = b.call("MEMORIZE_POINT", &[("label", ArgValue::Label(found))]);
    let go_home = b.call("GO_TO_POINT", &[("coordinates", ArgValue::Label(home))]);
    let go_p1 = b.call("GO_TO_POINT", &[("coordinates", ArgValue::Point(p1))]);
    b.event(
        "low battery",
        0,
        &[battery(C::Less, low)],
        &[go_home, land],
        Termination::End(Outcome::Aborted),
    );
    b.event(
        "marker seen",
        3,
        &[Condition::Compare {
            parameter: 1,
            comparison: C::Includes,
            value: tml_runtime::program::Value::Number(marker),
        }],
        &[remember],
        Termination::Abort(3),
    );
    b.event(
        "blocked",
        3,
        &[Condition::Compare {
            parameter: 3,
            comparison: C::Equal,
            value: tml_runtime::program::Value::Enum(1),
        }],
        &[go_p1],
        Termination::Repeat(NONE),
    );
    b.event(
        "failed",
        0,
        &[
            Condition::Compare {
                parameter: 2,
                comparison: C::Equal,
                value: tml_runtime::program::Value::Enum(1),
            },
            Condition::InState {
                state: 7,
                negated: true,
            },
        ],
        &[],
        Termination::Continue,
    );
    b.event(
        "emergency",
        0,
        &[Condition::Compare {
            parameter: 4,
            comparison: C::Equal,
            value: tml_runtime::program::Value::Bool(true),
        }],
        &[land],
        Termination::End(Outcome::Failed),
    );
    b.event(
        "skip look",
        7,
        &[Condition::Const(true)],
        &[],
        Termination::Next,
    );
    b.event(
        "again",
        8,
        &[Condition::Known {
            label: found,
            known: false,
        }],
        &[],
        Termination::Repeat(7),
    );
    b.event(
        "home",
        5,
        &[Condition::Const(false)],
        &[],
        Termination::Jump(10),
    );
    b.event(
        "done",
        11,
        &[Condition::Const(false)],
        &[],
        Termination::End(Outcome::Completed),
    );
    b.finish(true)
}

/// A generated program of `sections` repeated search sections (a few hundred bytes each).
pub fn large(sections: usize) -> Program {
    let mut b = Builder::new();
    let home = b.label("home");
    let mut tasks = vec![leaf("take off", "TAKE_OFF", vec![])];
    for i in 0..sections {
        let p = b.point([i as f64, -(i as f64), 1.0 + i as f64 / 8.0]);
        let n = b.number(i as f64 * 0.5);
        let mut section = compound(
            &format!("section {i}"),
            vec![
                leaf(
                    "go",
                    "GO_TO_POINT",
                    vec![
                        ("coordinates", ArgValue::Point(p)),
                        ("speed", ArgValue::Number(n)),
                    ],
                ),
                leaf(
                    "mark",
                    "MEMORIZE_POINT",
                    vec![("label", ArgValue::Label(home))],
                ),
                leaf(
                    "flip",
                    "FLIP",
                    vec![("direction", ArgValue::Enum((i % 4) as u32))],
                ),
            ],
        )
        .repeat(1 + (i % 3) as u32);
        if i % 2 == 1 {
            section = section.skill((i % 2) as u32).guard(Condition::Compare {
                parameter: 0,
                comparison: tml_runtime::program::Comparison::GreaterOrEqual,
                value: tml_runtime::program::Value::Number(n),
            });
        }
        tasks.push(section);
    }
    tasks.push(leaf("land", "LAND", vec![]));
    b.tree(&[0], tasks);
    let land = b.call("LAND", &[]);
    let low = b.number(20.0);
    b.event(
        "low battery",
        0,
        &[Condition::Compare {
            parameter: 0,
            comparison: tml_runtime::program::Comparison::Less,
            value: tml_runtime::program::Value::Number(low),
        }],
        &[land],
        Termination::End(Outcome::Aborted),
    );
    b.event(
        "jump",
        2,
        &[Condition::Known {
            label: home,
            known: true,
        }],
        &[],
        Termination::Jump(1),
    );
    b.finish(true)
}

/// Recomputes the header's checksum after a test changed the content.
pub fn fix_checksum(bytes: &mut [u8]) {
    if bytes.len() >= HEADER {
        let crc = crc32fast::hash(&bytes[HEADER..]);
        bytes[12..16].copy_from_slice(&crc.to_le_bytes());
    }
}

/// The header's length: the checksum covers what follows it.
pub const HEADER: usize = 16;

/// Reads a varint at `at`: its value and the offset after it.
pub fn varint(bytes: &[u8], mut at: usize) -> (u64, usize) {
    let mut value = 0;
    let mut shift = 0;
    loop {
        let b = bytes[at];
        at += 1;
        value |= u64::from(b & 0x7f) << shift;
        shift += 7;
        if b & 0x80 == 0 {
            return (value, at);
        }
    }
}

/// A section as the table lists it.
#[derive(Debug, Clone, Copy)]
pub struct SectionEntry {
    pub kind: u8,
    /// Where its entry in the table is, and where its length varint is.
    pub entry: usize,
    pub len_at: usize,
    pub offset: usize,
    pub len: usize,
}

/// The section table of a well-formed file.
pub fn sections(bytes: &[u8]) -> Vec<SectionEntry> {
    let (count, mut at) = varint(bytes, HEADER);
    let mut out = Vec::new();
    for _ in 0..count {
        let entry = at;
        let kind = bytes[at];
        let (len, next) = varint(bytes, at + 1);
        out.push(SectionEntry {
            kind,
            entry,
            len_at: at + 1,
            offset: 0,
            len: len as usize,
        });
        at = next;
    }
    for s in &mut out {
        s.offset = at;
        at += s.len;
    }
    out
}

/// The offset of section `kind`'s first byte.
pub fn section_at(bytes: &[u8], kind: u8) -> usize {
    sections(bytes)
        .into_iter()
        .find(|s| s.kind == kind)
        .expect("the section is present")
        .offset
}

/// CRC-32 (IEEE), bitwise, as `docs/bytecode.md` defines it: to check the crate agrees.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

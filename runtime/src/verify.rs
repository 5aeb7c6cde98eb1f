//! The verifier: every index, range, count and limit of a program checked once, so that running
//! it can never index out of bounds, loop within a step or recurse, and skill counters stay
//! balanced. The rules are listed in `docs/bytecode.md`; each refusal names the table and the
//! record. Every check is linear in the size of the program, so a hostile file cannot make
//! loading slow.

use crate::program::{
    Action, ArgValue, Condition, Effect, NONE, Name, ParamType, Program, Range, Role, StateKind,
    Termination, Value,
};

/// The deepest active path, the root included: the VM preallocates its path stack from it.
pub const MAX_DEPTH: usize = 128;
/// The most records of any one table, and the most memory labels.
pub const MAX_TABLE: usize = 1 << 24;
/// The most records all ranges of one kind may cover together (effects of entries, arguments of
/// calls), which the verifier walks range by range.
pub const MAX_REFERENCES: usize = 1 << 24;

/// A program every index of which has been checked: the only thing the VM runs. Only
/// [`verify`] makes one.
#[derive(Debug, Clone)]
pub struct Verified {
    program: Program,
    max_depth: usize,
}

impl Verified {
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// The number of states on the longest path from the root to a leaf, the root included
    /// (at least 2, at most [`MAX_DEPTH`]).
    pub fn max_depth(&self) -> usize {
        self.max_depth
    }
}

/// A table of the program, to say where a refused record is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Table {
    Vocabulary,
    Numbers,
    Points,
    Texts,
    States,
    Children,
    Conditions,
    Guards,
    Effects,
    Calls,
    Arguments,
    BodyCalls,
    Events,
    Labels,
    Debug,
}

impl Table {
    /// How many tables there are.
    pub const COUNT: usize = Table::Debug as usize + 1;
}

/// Why a program was refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VerifyError {
    /// What is wrong, naming the table and the index.
    pub reason: String,
    /// The table holding the refused record.
    pub table: Table,
    /// The record's index in that table, when the problem is one record.
    pub index: Option<usize>,
}

impl std::fmt::Display for VerifyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.reason)
    }
}

impl std::error::Error for VerifyError {}

fn fail<T>(table: Table, index: Option<usize>, reason: String) -> Result<T, VerifyError> {
    Err(VerifyError {
        reason,
        table,
        index,
    })
}

macro_rules! ensure {
    ($cond:expr, $table:ident, $index:expr, $($fmt:tt)+) => {
        if !$cond {
            return fail(Table::$table, $index, format!($($fmt)+));
        }
    };
}

/// Checks the program; the rules are `docs/bytecode.md`'s "The verifier".
pub fn verify(program: Program) -> Result<Verified, VerifyError> {
    sizes(&program)?;
    vocabulary(&program)?;
    constants(&program)?;
    let max_depth = tree(&program)?;
    states(&program)?;
    conditions(&program)?;
    calls(&program)?;
    events(&program)?;
    debug(&program)?;
    names(&program)?;
    Ok(Verified { program, max_depth })
}

fn inside(range: Range, len: usize) -> bool {
    range.start as usize + range.len as usize <= len
}

fn show(range: Range) -> String {
    format!(
        "{}..{}",
        range.start,
        u64::from(range.start) + u64::from(range.len)
    )
}

fn sizes(p: &Program) -> Result<(), VerifyError> {
    let v = &p.vocabulary;
    let tables = [
        (Table::Vocabulary, "actions", v.actions.len()),
        (Table::Vocabulary, "skills", v.skills.len()),
        (Table::Vocabulary, "parameters", v.parameters.len()),
        (Table::Numbers, "numbers", p.numbers.len()),
        (Table::Points, "points", p.points.len()),
        (Table::Texts, "texts", p.texts.len()),
        (Table::States, "states", p.states.len()),
        (Table::Children, "children", p.children.len()),
        (Table::Conditions, "conditions", p.conditions.len()),
        (Table::Guards, "guards", p.guards.len()),
        (Table::Effects, "effects", p.effects.len()),
        (Table::Calls, "calls", p.calls.len()),
        (Table::Arguments, "arguments", p.arguments.len()),
        (Table::BodyCalls, "body calls", p.body_calls.len()),
        (Table::Events, "events", p.events.len()),
        (Table::Labels, "labels", p.labels as usize),
    ];
    for (table, name, len) in tables {
        if len > MAX_TABLE {
            return fail(
                table,
                None,
                format!("{len} {name}: more than the limit of {MAX_TABLE}"),
            );
        }
    }
    Ok(())
}

fn vocabulary(p: &Program) -> Result<(), VerifyError> {
    let v = &p.vocabulary;
    unique("action", v.actions.iter().map(|a| &a.name))?;
    unique("skill", v.skills.iter())?;
    unique("parameter", v.parameters.iter().map(|a| &a.name))?;
    for action in &v.actions {
        unique(
            &format!("argument of action `{}`", action.name),
            action.arguments.iter().map(|a| &a.name),
        )?;
        for argument in &action.arguments {
            unique(
                &format!("word of argument `{}` of `{}`", argument.name, action.name),
                argument.values.iter(),
            )?;
        }
        roles(action)?;
    }
    for parameter in &v.parameters {
        unique(
            &format!("word of parameter `{}`", parameter.name),
            parameter.values.iter(),
        )?;
    }
    for parameter in &v.parameters {
        ensure!(
            parameter.skill == NONE || (parameter.skill as usize) < v.skills.len(),
            Vocabulary,
            None,
            "parameter `{}` is fed by skill {}, but there are {} skills",
            parameter.name,
            parameter.skill,
            v.skills.len()
        );
    }
    Ok(())
}

/// Each argument plays a role of its action's behaviour, or none, and no role twice: a vehicle
/// binds the behaviour's inputs by role.
fn roles(action: &Action) -> Result<(), VerifyError> {
    let allowed = action.behavior.roles();
    for (i, argument) in action.arguments.iter().enumerate() {
        let role = argument.role;
        if role == Role::Other {
            continue;
        }
        ensure!(
            allowed.contains(&role),
            Vocabulary,
            None,
            "argument `{}` of action `{}` plays the role `{}`, which the behaviour `{}` does not have",
            argument.name,
            action.name,
            role.name(),
            action.behavior.name()
        );
        ensure!(
            action.arguments[..i].iter().all(|a| a.role != role),
            Vocabulary,
            None,
            "two arguments of action `{}` play the role `{}`",
            action.name,
            role.name()
        );
    }
    Ok(())
}

/// Names bind by hash, so the hashes of one list must differ.
fn unique<'a>(what: &str, names: impl Iterator<Item = &'a Name>) -> Result<(), VerifyError> {
    let mut sorted: Vec<&Name> = names.collect();
    sorted.sort_unstable_by_key(|n| n.hash);
    match sorted.windows(2).find(|w| w[0].hash == w[1].hash) {
        Some(w) if w[0] == w[1] => fail(
            Table::Vocabulary,
            None,
            format!("{what} name `{}` appears twice", w[0]),
        ),
        Some(w) => fail(
            Table::Vocabulary,
            None,
            format!(
                "{what} names `{}` and `{}` have the same hash, so a vehicle cannot tell them apart",
                w[0], w[1]
            ),
        ),
        None => Ok(()),
    }
}

fn constants(p: &Program) -> Result<(), VerifyError> {
    for (i, x) in p.numbers.iter().enumerate() {
        ensure!(
            x.is_finite(),
            Numbers,
            Some(i),
            "number {i} is not finite ({x})"
        );
    }
    for (i, point) in p.points.iter().enumerate() {
        ensure!(
            point.iter().all(|x| x.is_finite()),
            Points,
            Some(i),
            "point {i} has a coordinate that is not finite ({point:?})"
        );
    }
    Ok(())
}

/// The task tree: state 0 is the root, every other state is reached once through its parent's
/// child list, in depth-first order, with `parent` and `next` agreeing. Returns the depth.
fn tree(p: &Program) -> Result<usize, VerifyError> {
    let states = &p.states;
    ensure!(
        !states.is_empty(),
        States,
        None,
        "there are no states (state 0 must be the root)"
    );
    let root = &states[0];
    ensure!(
        root.parent == NONE,
        States,
        Some(0),
        "the root (state 0) has parent {}",
        root.parent
    );
    ensure!(
        root.next == NONE,
        States,
        Some(0),
        "the root (state 0) has a sequence transition to {}",
        root.next
    );
    compound(p, 0)?;
    let StateKind::Compound(root_children) = root.kind else {
        return fail(
            Table::States,
            Some(0),
            "the root (state 0) is not compound".into(),
        );
    };
    // The compound states on the path being walked: index, child list, children seen.
    let mut stack: Vec<(usize, Range, u32)> = Vec::with_capacity(MAX_DEPTH);
    stack.push((0, root_children, 0));
    let mut max_depth = 1;
    let mut visited = 1;
    while let Some(top) = stack.last_mut() {
        let (s, list, seen) = *top;
        if seen == list.len {
            stack.pop();
            continue;
        }
        top.2 += 1;
        let i = list.start as usize + seen as usize;
        let c = p.children[i] as usize;
        ensure!(
            c < states.len(),
            Children,
            Some(i),
            "child list entry {i} of state {s} names state {c}, but there are {} states",
            states.len()
        );
        ensure!(
            c >= visited,
            States,
            Some(c),
            "state {c} appears twice in the task tree (again in the child list of state {s})"
        );
        ensure!(
            c == visited,
            States,
            Some(c),
            "state {c} is reached where depth-first order puts state {visited}: states must be numbered in depth-first order"
        );
        visited += 1;
        let state = &states[c];
        ensure!(
            state.parent as usize == s,
            States,
            Some(c),
            "state {c} is a child of state {s} but names {} as its parent",
            state.parent
        );
        let next = if seen + 1 < list.len {
            p.children[i + 1]
        } else {
            NONE
        };
        ensure!(
            state.next == next,
            States,
            Some(c),
            "state {c}'s sequence transition is {}, not its next sibling {}",
            state.next,
            if next == NONE {
                "(none)".to_string()
            } else {
                next.to_string()
            }
        );
        let depth = stack.len() + 1;
        ensure!(
            depth <= MAX_DEPTH,
            States,
            Some(c),
            "state {c} is at depth {depth}, deeper than the limit of {MAX_DEPTH}"
        );
        max_depth = max_depth.max(depth);
        if let StateKind::Compound(children) = state.kind {
            compound(p, c)?;
            stack.push((c, children, 0));
        }
    }
    ensure!(
        visited == states.len(),
        States,
        Some(visited),
        "state {visited} is not in the task tree: no child list reaches it"
    );
    Ok(max_depth)
}

fn compound(p: &Program, s: usize) -> Result<(), VerifyError> {
    let StateKind::Compound(list) = p.states[s].kind else {
        return Ok(());
    };
    ensure!(
        list.len >= 1,
        States,
        Some(s),
        "compound state {s} has no children"
    );
    ensure!(
        inside(list, p.children.len()),
        States,
        Some(s),
        "state {s}'s child list {} is outside the children table ({} entries)",
        show(list),
        p.children.len()
    );
    Ok(())
}

fn states(p: &Program) -> Result<(), VerifyError> {
    let mut effect_budget = MAX_REFERENCES;
    for (s, state) in p.states.iter().enumerate() {
        ensure!(
            state.repeat >= 1,
            States,
            Some(s),
            "state {s} repeats {} times (at least 1)",
            state.repeat
        );
        for (name, range, len, table) in [
            ("guard", state.guard, p.guards.len(), "guards"),
            ("entry effects", state.entry, p.effects.len(), "effects"),
            ("exit effects", state.exit, p.effects.len(), "effects"),
        ] {
            ensure!(
                inside(range, len),
                States,
                Some(s),
                "state {s}'s {name} {} is outside the {table} table ({len} entries)",
                show(range)
            );
        }
        if let StateKind::Leaf(call) = state.kind {
            ensure!(
                (call as usize) < p.calls.len(),
                States,
                Some(s),
                "leaf state {s} requests call {call}, but there are {} calls",
                p.calls.len()
            );
        }
        ensure!(
            state.entry.len as usize <= effect_budget,
            States,
            Some(s),
            "the states' entry effects add up to more than the limit of {MAX_REFERENCES}"
        );
        effect_budget -= state.entry.len as usize;
        let entry = &p.effects[state.entry.indices()];
        let exit = &p.effects[state.exit.indices()];
        let undone = entry.len() == exit.len()
            && entry.iter().rev().zip(exit).all(|(e, x)| match (*e, *x) {
                (Effect::SkillOn(a), Effect::SkillOff(b))
                | (Effect::SkillOff(a), Effect::SkillOn(b)) => a == b,
                (Effect::SkillOn(_), Effect::SkillOn(_))
                | (Effect::SkillOff(_), Effect::SkillOff(_)) => false,
            });
        ensure!(
            undone,
            States,
            Some(s),
            "state {s}'s exit effects {} do not undo its entry effects {} (the reverse, with on and off swapped)",
            show(state.exit),
            show(state.entry)
        );
    }
    for (i, &c) in p.guards.iter().enumerate() {
        ensure!(
            (c as usize) < p.conditions.len(),
            Guards,
            Some(i),
            "guard entry {i} names condition {c}, but there are {} conditions",
            p.conditions.len()
        );
    }
    let skills = p.vocabulary.skills.len();
    for (i, effect) in p.effects.iter().enumerate() {
        let (Effect::SkillOn(k) | Effect::SkillOff(k)) = *effect;
        ensure!(
            (k as usize) < skills,
            Effects,
            Some(i),
            "effect {i} switches skill {k}, but there are {skills} skills"
        );
    }
    Ok(())
}

fn conditions(p: &Program) -> Result<(), VerifyError> {
    let parameters = &p.vocabulary.parameters;
    for (i, condition) in p.conditions.iter().enumerate() {
        match *condition {
            Condition::Compare {
                parameter, value, ..
            } => {
                let Some(def) = parameters.get(parameter as usize) else {
                    return fail(
                        Table::Conditions,
                        Some(i),
                        format!(
                            "condition {i} tests parameter {parameter}, but there are {} parameters",
                            parameters.len()
                        ),
                    );
                };
                match value {
                    Value::Number(n) => {
                        ensure!(
                            matches!(def.ty, ParamType::Number | ParamType::Set),
                            Conditions,
                            Some(i),
                            "condition {i} compares parameter `{}` ({:?}) with a number",
                            def.name,
                            def.ty
                        );
                        ensure!(
                            (n as usize) < p.numbers.len(),
                            Conditions,
                            Some(i),
                            "condition {i} compares with number {n}, but there are {} numbers",
                            p.numbers.len()
                        );
                    }
                    Value::Enum(v) => {
                        ensure!(
                            def.ty == ParamType::Enum,
                            Conditions,
                            Some(i),
                            "condition {i} compares parameter `{}` ({:?}) with an enumeration value",
                            def.name,
                            def.ty
                        );
                        ensure!(
                            (v as usize) < def.values.len(),
                            Conditions,
                            Some(i),
                            "condition {i} compares parameter `{}` with value {v}, but it has {} values",
                            def.name,
                            def.values.len()
                        );
                    }
                    Value::Bool(_) => {
                        ensure!(
                            def.ty == ParamType::Bool,
                            Conditions,
                            Some(i),
                            "condition {i} compares parameter `{}` ({:?}) with yes or no",
                            def.name,
                            def.ty
                        );
                    }
                }
            }
            Condition::Known { label, .. } => {
                ensure!(
                    label < p.labels,
                    Conditions,
                    Some(i),
                    "condition {i} tests label {label}, but there are {} labels",
                    p.labels
                );
            }
            Condition::InState { state, .. } => {
                ensure!(
                    (state as usize) < p.states.len(),
                    Conditions,
                    Some(i),
                    "condition {i} tests state {state}, but there are {} states",
                    p.states.len()
                );
            }
            Condition::Const(_) => {}
        }
    }
    Ok(())
}

fn calls(p: &Program) -> Result<(), VerifyError> {
    let actions = &p.vocabulary.actions;
    let widest = actions.iter().map(|a| a.arguments.len()).max().unwrap_or(0);
    // The last call (plus one) that gave each argument, to find one given twice.
    let mut given = vec![0u32; widest];
    let mut budget = MAX_REFERENCES;
    for (k, call) in p.calls.iter().enumerate() {
        let Some(def) = actions.get(call.action as usize) else {
            return fail(
                Table::Calls,
                Some(k),
                format!(
                    "call {k} performs action {}, but there are {} actions",
                    call.action,
                    actions.len()
                ),
            );
        };
        ensure!(
            inside(call.arguments, p.arguments.len()),
            Calls,
            Some(k),
            "call {k}'s arguments {} are outside the arguments table ({} entries)",
            show(call.arguments),
            p.arguments.len()
        );
        ensure!(
            call.arguments.len as usize <= budget,
            Calls,
            Some(k),
            "the calls' arguments add up to more than the limit of {MAX_REFERENCES}"
        );
        budget -= call.arguments.len as usize;
        for a in call.arguments.indices() {
            let argument = p.arguments[a];
            let at = Some(a);
            let Some(arg_def) = def.arguments.get(argument.index as usize) else {
                return fail(
                    Table::Arguments,
                    at,
                    format!(
                        "argument {a} of call {k} is argument {} of `{}`, which has {}",
                        argument.index,
                        def.name,
                        def.arguments.len()
                    ),
                );
            };
            let seen = &mut given[argument.index as usize];
            ensure!(
                *seen != k as u32 + 1,
                Arguments,
                at,
                "call {k} gives argument `{}` of `{}` twice",
                arg_def.name,
                def.name
            );
            *seen = k as u32 + 1;
            let name = &arg_def.name;
            match argument.value {
                ArgValue::Number(n) => ensure!(
                    (n as usize) < p.numbers.len(),
                    Arguments,
                    at,
                    "argument {a} (`{name}`) is number {n}, but there are {} numbers",
                    p.numbers.len()
                ),
                ArgValue::Point(n) => ensure!(
                    (n as usize) < p.points.len(),
                    Arguments,
                    at,
                    "argument {a} (`{name}`) is point {n}, but there are {} points",
                    p.points.len()
                ),
                ArgValue::Enum(v) => ensure!(
                    (v as usize) < arg_def.values.len(),
                    Arguments,
                    at,
                    "argument {a} (`{name}`) is value {v}, but `{name}` has {} values",
                    arg_def.values.len()
                ),
                ArgValue::Bool(_) => {}
                ArgValue::Text(n) => ensure!(
                    (n as usize) < p.texts.len(),
                    Arguments,
                    at,
                    "argument {a} (`{name}`) is text {n}, but there are {} texts",
                    p.texts.len()
                ),
                ArgValue::Label(l) => ensure!(
                    l < p.labels,
                    Arguments,
                    at,
                    "argument {a} (`{name}`) is label {l}, but there are {} labels",
                    p.labels
                ),
            }
            ensure!(
                !arg_def.writes_label || matches!(argument.value, ArgValue::Label(_)),
                Arguments,
                at,
                "argument {a} (`{name}` of `{}`) writes a label but is not given one",
                def.name
            );
        }
    }
    for (i, &c) in p.body_calls.iter().enumerate() {
        ensure!(
            (c as usize) < p.calls.len(),
            BodyCalls,
            Some(i),
            "body call entry {i} names call {c}, but there are {} calls",
            p.calls.len()
        );
    }
    Ok(())
}

fn events(p: &Program) -> Result<(), VerifyError> {
    let n = p.states.len();
    for (e, event) in p.events.iter().enumerate() {
        let at = Some(e);
        ensure!(
            (event.scope as usize) < n,
            Events,
            at,
            "event {e} is scoped in state {}, but there are {n} states",
            event.scope
        );
        ensure!(
            inside(event.guard, p.guards.len()),
            Events,
            at,
            "event {e}'s guard {} is outside the guards table ({} entries)",
            show(event.guard),
            p.guards.len()
        );
        ensure!(
            inside(event.body, p.body_calls.len()),
            Events,
            at,
            "event {e}'s body {} is outside the body calls table ({} entries)",
            show(event.body),
            p.body_calls.len()
        );
        let target = match event.termination {
            Termination::Repeat(s) | Termination::Abort(s) if s == NONE => None,
            Termination::Repeat(s) | Termination::Abort(s) | Termination::Jump(s) => Some(s),
            Termination::Next | Termination::Continue | Termination::End(_) => None,
        };
        if let Some(t) = target {
            ensure!(
                t != 0,
                Events,
                at,
                "event {e}'s termination targets the root (state 0)"
            );
            ensure!(
                (t as usize) < n,
                Events,
                at,
                "event {e}'s termination targets state {t}, but there are {n} states"
            );
        }
    }
    Ok(())
}

fn debug(p: &Program) -> Result<(), VerifyError> {
    let Some(d) = &p.debug else {
        return Ok(());
    };
    let lengths = [
        ("event names", d.event_names.len(), "events", p.events.len()),
        ("label names", d.labels.len(), "labels", p.labels as usize),
        ("state tasks", d.state_tasks.len(), "states", p.states.len()),
        (
            "state locations",
            d.state_locations.len(),
            "states",
            p.states.len(),
        ),
        (
            "call locations",
            d.call_locations.len(),
            "calls",
            p.calls.len(),
        ),
        (
            "condition locations",
            d.condition_locations.len(),
            "conditions",
            p.conditions.len(),
        ),
        (
            "event locations",
            d.event_locations.len(),
            "events",
            p.events.len(),
        ),
    ];
    for (what, len, table, want) in lengths {
        ensure!(
            len == want,
            Debug,
            None,
            "the debug section has {len} {what} for {want} {table}"
        );
    }
    for (s, (&task, state)) in d.state_tasks.iter().zip(&p.states).enumerate() {
        ensure!(
            s != 0 || task == NONE,
            Debug,
            None,
            "the root (state 0) stands for task {task}"
        );
        ensure!(
            task != NONE || !matches!(state.kind, StateKind::Leaf(_)),
            Debug,
            None,
            "leaf state {s} stands for no task"
        );
        ensure!(
            task == NONE || (task as usize) < d.task_paths.len(),
            Debug,
            None,
            "state {s} stands for task {task}, but the debug section names {} tasks",
            d.task_paths.len()
        );
    }
    Ok(())
}

/// The names' texts are there when the debug section is (which stores them), and hash to what
/// is bound.
fn names(p: &Program) -> Result<(), VerifyError> {
    let debug = p.debug.is_some();
    for name in p.vocabulary.names() {
        match &name.text {
            Some(text) if Name::hash_of(text) != name.hash => {
                return fail(
                    Table::Vocabulary,
                    None,
                    format!(
                        "the name `{text}` does not have its hash {:#010x}",
                        name.hash
                    ),
                );
            }
            None if debug => {
                return fail(
                    Table::Vocabulary,
                    None,
                    format!("the name {name} has no text although the debug section is there"),
                );
            }
            _ => {}
        }
    }
    Ok(())
}

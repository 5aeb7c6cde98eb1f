//! `tmlc --emit=ir`: the state machine as text, for people reading what the compiler made of a
//! mission and for snapshots that show what each optimizer pass changes.
//!
//! The form is stable: it depends on the module alone, never on spans or hashing. Every state is
//! one line, indented under its parent, with its handle (`[3]`), so that the events' targets and
//! `in [3]` conditions can be followed. Names (parameters, skills, actions, arguments, enumeration
//! words, labels) come from the profile and the module, never as numbers.

use super::{ActionCall, Condition, Effect, Handle, Module, State, StateKind, Termination, Value};
use crate::mission::ArgValue;
use crate::profile::Profile;

/// The module as text: its states (the task tree), its events in priority order, its final states.
pub fn print(module: &Module, profile: &Profile) -> String {
    let mut out = format!("module {:?}\n", module.name);
    if module.labels.is_empty() {
        out.push_str("labels: none\n");
    } else {
        let labels: Vec<String> = module.labels.iter().map(|l| format!("{l:?}")).collect();
        out.push_str(&format!("labels: {}\n", labels.join(", ")));
    }

    out.push_str("\nstates\n");
    let mut stack = vec![(module.root, 1usize)];
    while let Some((s, depth)) = stack.pop() {
        out.push_str(&"  ".repeat(depth));
        out.push_str(&state_line(module, profile, s));
        out.push('\n');
        stack.extend(module.children(s).iter().rev().map(|&c| (c, depth + 1)));
    }

    out.push_str("\nevents\n");
    if module.events.is_empty() {
        out.push_str("  none\n");
    }
    for (e, event) in module.events.iter() {
        let mut head = format!(
            "  #{} {:?}  scope {}",
            e.index(),
            event.name,
            state_ref(module, event.scope)
        );
        if !event.guard.is_empty() {
            head.push_str(&format!("  if {}", guard(module, profile, &event.guard)));
        }
        head.push_str(&format!("  body b{}", event.body.index()));
        out.push_str(&head);
        out.push('\n');
        for &a in &module.bodies[event.body].actions {
            out.push_str(&format!(
                "      do {}\n",
                call(module, profile, &module.actions[a])
            ));
        }
        out.push_str(&format!(
            "      then {}\n",
            termination(module, event.termination)
        ));
    }

    out.push_str("\nfinals\n");
    for f in module.finals {
        out.push_str(&format!(
            "  [{}] final {}\n",
            f.index(),
            module.states[f].name
        ));
    }
    out
}

fn state_line(module: &Module, profile: &Profile, s: Handle<State>) -> String {
    let st = &module.states[s];
    let kind = match st.kind {
        StateKind::Compound(_) => "compound",
        StateKind::Leaf(_) => "leaf",
        StateKind::Final(_) => "final",
    };
    let mut line = format!("[{}] {kind} {:?}", s.index(), st.name);
    match st.tasks.as_slice() {
        [] => {}
        [task] => line.push_str(&format!("  task {:?}", module.task_paths[task.0 as usize])),
        tasks => {
            let paths: Vec<String> = tasks
                .iter()
                .map(|t| format!("{:?}", module.task_paths[t.0 as usize]))
                .collect();
            line.push_str(&format!("  tasks {}", paths.join(" ")));
        }
    }
    if !st.guard.is_empty() {
        line.push_str(&format!("  if {}", guard(module, profile, &st.guard)));
    }
    if st.repeat != 1 {
        line.push_str(&format!("  repeat {}", st.repeat));
    }
    if !st.entry.is_empty() {
        line.push_str(&format!("  entry {}", effects(profile, &st.entry)));
    }
    if !st.exit.is_empty() {
        line.push_str(&format!("  exit {}", effects(profile, &st.exit)));
    }
    if let StateKind::Leaf(a) = st.kind {
        line.push_str(&format!(
            "  do {}",
            call(module, profile, &module.actions[a])
        ));
    }
    match (st.next, st.parent) {
        (Some(n), _) => line.push_str(&format!("  next [{}]", n.index())),
        (None, Some(p)) => line.push_str(&format!("  next end of [{}]", p.index())),
        (None, None) if s == module.root => {
            let done = module.final_state(super::Outcome::Completed);
            line.push_str(&format!(
                "  next [{}] {}",
                done.index(),
                module.states[done].name
            ));
        }
        (None, None) => {}
    }
    line
}

/// A state as a reference: its handle and its innermost task path.
pub(super) fn state_ref(module: &Module, s: Handle<State>) -> String {
    format!("[{}] {:?}", s.index(), module.state_path(s))
}

/// A conjunction, `and` between its conditions.
pub(super) fn guard(module: &Module, profile: &Profile, guard: &[Handle<Condition>]) -> String {
    let parts: Vec<String> = guard
        .iter()
        .map(|&c| condition(module, profile, &module.conditions[c]))
        .collect();
    parts.join(" and ")
}

pub(super) fn condition(module: &Module, profile: &Profile, condition: &Condition) -> String {
    match condition {
        Condition::Compare {
            parameter,
            comparison,
            value,
        } => {
            let p = profile.parameter(*parameter);
            let value = match *value {
                Value::Number(x) => number(x),
                Value::Enum(i) => p.values.get(i).map_or_else(|| format!("#{i}"), |w| word(w)),
                Value::Bool(b) => yes_no(b).to_string(),
            };
            format!("{} {} {value}", word(&p.name), comparison.spelling())
        }
        Condition::Known { label, known } => {
            let name = module
                .labels
                .get(label.0 as usize)
                .map_or("?", String::as_str);
            format!("{}known {name:?}", if *known { "" } else { "not " })
        }
        Condition::InState { state, negated } => {
            format!(
                "{}in {}",
                if *negated { "not " } else { "" },
                state_ref(module, *state)
            )
        }
        Condition::Const(b) => b.to_string(),
    }
}

/// An action call, `NAME` or `NAME(argument: value, ...)` in the order the arguments were written.
pub(super) fn call(module: &Module, profile: &Profile, call: &ActionCall) -> String {
    let def = profile.action(call.action);
    if call.arguments.is_empty() {
        return def.name.clone();
    }
    let arguments: Vec<String> = call
        .arguments
        .iter()
        .map(|arg| {
            let a = def.arguments.get(arg.index);
            let name = a.map_or_else(|| format!("#{}", arg.index), |a| a.name.clone());
            let value = match &arg.value {
                ArgValue::Number(x) => number(*x),
                ArgValue::Point([x, y, z]) => {
                    format!("({}, {}, {})", number(*x), number(*y), number(*z))
                }
                ArgValue::Enum(i) => a
                    .and_then(|a| a.values.get(*i))
                    .map_or_else(|| format!("#{i}"), |w| word(w)),
                ArgValue::Bool(b) => yes_no(*b).to_string(),
                ArgValue::Text(t) => format!("{t:?}"),
                ArgValue::Label(l) => {
                    let label = module.labels.get(l.0 as usize).map_or("?", String::as_str);
                    format!("label {label:?}")
                }
            };
            format!("{name}: {value}")
        })
        .collect();
    format!("{}({})", def.name, arguments.join(", "))
}

/// Skill switching, `+SKILL` on and `-SKILL` off.
pub(super) fn effects(profile: &Profile, effects: &[Effect]) -> String {
    let parts: Vec<String> = effects
        .iter()
        .map(|e| match *e {
            Effect::SkillOn(k) => format!("+{}", profile.skill(k).name),
            Effect::SkillOff(k) => format!("-{}", profile.skill(k).name),
        })
        .collect();
    parts.join(" ")
}

/// Where a handler sends control, with its target resolved.
pub(super) fn termination(module: &Module, termination: Termination) -> String {
    match termination {
        Termination::Next => "next".to_string(),
        Termination::Continue => "continue".to_string(),
        Termination::Repeat(Some(s)) => format!("repeat {}", state_ref(module, s)),
        Termination::Repeat(None) => "repeat the interrupted leaf".to_string(),
        Termination::Abort(Some(s)) => format!("abort {}", state_ref(module, s)),
        Termination::Abort(None) => "abort the interrupted leaf".to_string(),
        Termination::Jump(s) => format!("jump {}", state_ref(module, s)),
        Termination::Final(f) => format!("end [{}] {}", f.index(), module.states[f].name),
    }
}

/// A number as the shortest text that reads back as the same `f64` (`6`, `0.5`, `-2.25`).
pub(super) fn number(x: f64) -> String {
    format!("{x}")
}

/// A name as it stands, or quoted when it is not one word (`"Item A found"`), so that a
/// condition reads unambiguously.
fn word(name: &str) -> String {
    let plain = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_alphanumeric() || c == '_' || c == '-' || c == '.');
    if plain {
        name.to_string()
    } else {
        format!("{name:?}")
    }
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

#[cfg(test)]
pub(super) mod tests {
    use super::print;
    use crate::compile::{Options, compile_source};
    use crate::ir::{Condition, Module};
    use crate::limits::InputLimits;
    use crate::mission::TaskId;
    use crate::profile::Profile;

    /// A mission using every construct the printers show: repeats, guards of each kind, skills,
    /// every termination, scopes on leaves and compounds.
    pub const SAMPLE: &str = r#"<mission name="Sample &quot;q&quot; \">
  <skill name="AVOID_OBSTACLES"/>
  <task name="Take off"><action name="TAKE_OFF"/></task>
  <task name="Mark"><action name="MEMORIZE_POINT"><argument name="coordinates" label="home"/></action></task>
  <task name="Loop">
    <repeat times="3"/>
    <task name="Step"><repeat times="2"/><action name="MOVE_FORWARDS"><argument name="distance" value="0.5"/></action></task>
    <task name="Turn">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="greater than" value="30"/>
      <condition label="home" comparison="known" value="yes"/>
      <action name="ROTATE_YAW"><argument name="orientation angle" value="90"/></action>
    </task>
    <task name="Flip"><action name="FLIP"><argument name="direction" value="back"/></action></task>
  </task>
  <task name="Land"><action name="LAND"/></task>
  <event_handling>
    <event name="Jump">
      <condition currentTask="Loop"/>
      <condition parameter="observed_color" comparison="equal" value="red"/>
      <action name="STABILIZE"/>
      <action name="GO_TO_POINT"><argument name="coordinates" label="home"/></action>
      <termination mode="JUMP_TO_TASK" task="Land"/>
    </event>
    <event name="Again">
      <condition currentTask="Loop/Turn"/>
      <condition parameter="action confirmation" comparison="equal" value="failure"/>
      <termination mode="REPEAT_TASK"/>
    </event>
    <event name="Skip">
      <condition currentTask="Loop"/>
      <condition parameter="ACTION_FAILURE" comparison="equal" value="timeout"/>
      <termination mode="ABORT_TASK"/>
    </event>
    <event name="Back">
      <condition currentTask="Loop/Step"/>
      <condition parameter="CURRENT_TASK" comparison="not equal to" value="Loop/Turn"/>
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="41"/>
      <termination mode="JUMP_TO_TASK" task="Loop"/>
    </event>
    <event name="Seen">
      <condition currentTask="Loop"/>
      <condition parameter="Item A found" comparison="equal" value="yes"/>
      <termination mode="CONTINUE"/>
    </event>
    <event name="Next one">
      <condition currentTask="Loop/Flip"/>
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="10"/>
      <termination mode="NEXT_TASK"/>
    </event>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="5"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
    <event name="Done">
      <condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="includes" value="7"/>
      <termination mode="END_MISSION"/>
    </event>
  </event_handling>
</mission>"#;

    pub fn sample(profile: &Profile) -> Module {
        let compiled = compile_source(
            SAMPLE,
            profile,
            &InputLimits::default(),
            Options { optimize: false },
        );
        let errors: Vec<_> = compiled
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .collect();
        assert!(errors.is_empty(), "{errors:#?}");
        compiled.module.expect("the sample compiles")
    }

    #[test]
    fn every_construct_reads_by_name() {
        let profile = Profile::builtin();
        let text = print(&sample(&profile), &profile);
        for line in [
            "module \"Sample \\\"q\\\" \\\\\"\n",
            "labels: \"home\"\n",
            "  [0] compound \"Sample \\\"q\\\" \\\\\"  entry +AVOID_OBSTACLES  exit -AVOID_OBSTACLES  next [8] completed\n",
            "    [2] leaf \"Mark\"  task \"Mark\"  do MEMORIZE_POINT(coordinates: label \"home\")  next [3]\n",
            "    [3] compound \"Loop\"  task \"Loop\"  repeat 3  next [7]\n",
            "      [4] leaf \"Step\"  task \"Loop/Step\"  repeat 2  do MOVE_FORWARDS(distance: 0.5)  next [5]\n",
            "      [5] leaf \"Turn\"  task \"Loop/Turn\"  if BATTERY_CHARGE_PERCENTAGE greater than 30 and known \"home\"  do ROTATE_YAW(orientation angle: 90)  next [6]\n",
            "      [6] leaf \"Flip\"  task \"Loop/Flip\"  do FLIP(direction: back)  next end of [3]\n",
            "  #0 \"Jump\"  scope [3] \"Loop\"  if observed_color equal red  body b0\n      do STABILIZE\n      do GO_TO_POINT(coordinates: label \"home\")\n      then jump [7] \"Land\"\n",
            "  #1 \"Again\"  scope [5] \"Loop/Turn\"  if \"action confirmation\" equal failure  body b1\n      then repeat [5] \"Loop/Turn\"\n",
            "  #2 \"Skip\"  scope [3] \"Loop\"  if ACTION_FAILURE equal timeout  body b2\n      then abort [3] \"Loop\"\n",
            "  #3 \"Back\"  scope [4] \"Loop/Step\"  if not in [5] \"Loop/Turn\" and BATTERY_CHARGE_PERCENTAGE less than 41  body b3\n      then jump [3] \"Loop\"\n",
            "  #4 \"Seen\"  scope [3] \"Loop\"  if \"Item A found\" equal yes  body b4\n      then continue\n",
            "      then next\n",
            "      do LAND\n      then end [9] aborted\n",
            "  #7 \"Done\"  scope [0] \"Sample \\\"q\\\" \\\\\"  if RECOGNIZED_ARUCO_MARKERS includes 7  body b7\n      then end [8] completed\n",
            "\nfinals\n  [8] final completed\n  [9] final aborted\n  [10] final failed\n",
        ] {
            assert!(text.contains(line), "{line:?} in\n{text}");
        }
        assert!(!text.contains("span"), "no spans in the text form");
    }

    #[test]
    fn optimized_forms_print_too() {
        // What the optimizer may leave: states standing for several tasks, constant conditions,
        // bodies shared by events, a termination without a named state.
        let profile = Profile::builtin();
        let mut module = sample(&profile);
        let loop_state = crate::ir::Handle::new(3);
        module.states[loop_state].tasks.push(TaskId(3));
        let t = module
            .conditions
            .append(Condition::Const(true), crate::Span::default());
        module.states[loop_state].guard = vec![t];
        let first = module.events.handles().next().unwrap();
        let last = module.events.handles().last().unwrap();
        module.events[last].body = module.events[first].body;
        module.events[last].termination = crate::ir::Termination::Abort(None);
        assert_eq!(crate::ir::validate(&module, &profile), Ok(()));
        let text = print(&module, &profile);
        assert!(
            text.contains("[3] compound \"Loop\"  tasks \"Loop\" \"Loop/Step\"  if true  repeat 3"),
            "{text}"
        );
        assert!(text.contains("#7 \"Done\"  scope [0] \"Sample \\\"q\\\" \\\\\"  if RECOGNIZED_ARUCO_MARKERS includes 7  body b0\n      do STABILIZE\n"), "{text}");
        assert!(text.contains("then abort the interrupted leaf\n"), "{text}");
    }
}

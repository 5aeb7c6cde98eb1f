//! The disassembler: a verified program as a listing people can read (`tmlc --emit=asm`,
//! `tmlrt --disasm`). Every table is shown: the vocabulary, the constants, the states as a tree
//! with their guards and effects, the calls with their arguments by name, the conditions and the
//! events with their terminations; each with `file:line:col` when the debug section is there.
//! Deterministic, and it only reads what the verifier has checked.

use crate::behavior::Role;
use crate::binary::tags::TerminationKind;
use crate::program::{
    self, ArgValue, Condition, Effect, Location, NONE, Program, Range, StateKind, Termination,
    Value,
};
use crate::verify::Verified;
use std::fmt::Write;

/// The listing of the whole program.
pub fn print(verified: &Verified) -> String {
    let p = verified.program();
    let mut out = String::new();
    let l = Listing {
        p,
        depth: verified.max_depth(),
    };
    l.header(&mut out);
    l.vocabulary(&mut out);
    l.constants(&mut out);
    l.states(&mut out);
    l.calls(&mut out);
    l.conditions(&mut out);
    l.events(&mut out);
    out
}

struct Listing<'a> {
    p: &'a Program,
    depth: usize,
}

impl Listing<'_> {
    fn header(&self, out: &mut String) {
        let p = self.p;
        match &p.debug {
            Some(d) => _ = writeln!(out, "mission {:?} from {}", d.mission, d.file),
            None => out.push_str("mission (stripped: no debug section)\n"),
        }
        _ = writeln!(
            out,
            "{} states, {} calls, {} conditions, {} events, {} labels, depth {}",
            p.states.len(),
            p.calls.len(),
            p.conditions.len(),
            p.events.len(),
            p.labels,
            self.depth,
        );
    }

    fn vocabulary(&self, out: &mut String) {
        let v = &self.p.vocabulary;
        out.push_str("\nvocabulary\n");
        for (i, action) in v.actions.iter().enumerate() {
            _ = write!(
                out,
                "  action {i} {} ({})",
                action.name,
                action.behavior.name()
            );
            if !action.commands_vehicle() {
                out.push_str(" (instant: does not command the vehicle)");
            }
            out.push('\n');
            for (j, arg) in action.arguments.iter().enumerate() {
                _ = write!(out, "    argument {j} {}", arg.name);
                if !arg.values.is_empty() {
                    _ = write!(out, " {{{}}}", program::join(&arg.values, ", "));
                }
                if arg.role != Role::Other {
                    _ = write!(out, " ({})", arg.role.name());
                }
                if arg.writes_label {
                    out.push_str(" (writes a label)");
                }
                out.push('\n');
            }
        }
        for (i, skill) in v.skills.iter().enumerate() {
            _ = writeln!(out, "  skill {i} {skill}");
        }
        for (i, param) in v.parameters.iter().enumerate() {
            _ = write!(
                out,
                "  parameter {i} {}: {} from {}",
                param.name,
                param.ty.name(),
                param.source.name()
            );
            if !param.values.is_empty() {
                _ = write!(out, " {{{}}}", program::join(&param.values, ", "));
            }
            if param.skill != NONE {
                _ = write!(
                    out,
                    ", while skill {} is on",
                    v.skills[param.skill as usize]
                );
            }
            out.push('\n');
        }
    }

    fn constants(&self, out: &mut String) {
        let p = self.p;
        if !(p.numbers.is_empty() && p.points.is_empty() && p.texts.is_empty() && p.labels == 0) {
            out.push_str("\nconstants\n");
        }
        for (i, x) in p.numbers.iter().enumerate() {
            _ = writeln!(out, "  number {i} = {x}");
        }
        for (i, point) in p.points.iter().enumerate() {
            _ = writeln!(out, "  point {i} = {}", point_text(point));
        }
        for (i, text) in p.texts.iter().enumerate() {
            _ = writeln!(out, "  text {i} = {text:?}");
        }
        for i in 0..p.labels {
            _ = writeln!(out, "  label {i} = {}", self.label(i));
        }
    }

    fn states(&self, out: &mut String) {
        let p = self.p;
        out.push_str("\nstates\n");
        let mut depths = vec![0usize; p.states.len()];
        for (s, state) in p.states.iter().enumerate() {
            let depth = match state.parent {
                NONE => 1,
                parent => depths[parent as usize] + 1,
            };
            depths[s] = depth;
            let indent = "  ".repeat(depth);
            let mut line = format!("{indent}{}", self.state_name(s as u32));
            match state.kind {
                StateKind::Compound(children) => {
                    _ = write!(line, " compound of {}", children.len);
                }
                StateKind::Leaf(call) => {
                    _ = write!(line, " leaf: {}", self.call_text(call));
                }
            }
            if state.repeat != 1 {
                _ = write!(line, ", repeat {}", state.repeat);
            }
            if state.guard.len > 0 {
                _ = write!(line, ", if {}", self.guard_text(state.guard));
            }
            if state.entry.len > 0 {
                _ = write!(line, ", entry {}", self.effects_text(state.entry));
            }
            if state.exit.len > 0 {
                _ = write!(line, ", exit {}", self.effects_text(state.exit));
            }
            let location = self.location(|d| d.state_locations.get(s).copied());
            push_line(out, line, location);
        }
    }

    fn calls(&self, out: &mut String) {
        let p = self.p;
        if p.calls.is_empty() {
            return;
        }
        out.push_str("\ncalls\n");
        for k in 0..p.calls.len() {
            let location = self.location(|d| d.call_locations.get(k).copied());
            push_line(out, format!("  {}", self.call_text(k as u32)), location);
        }
    }

    fn conditions(&self, out: &mut String) {
        let p = self.p;
        if p.conditions.is_empty() {
            return;
        }
        out.push_str("\nconditions\n");
        for (i, c) in p.conditions.iter().enumerate() {
            let location = self.location(|d| d.condition_locations.get(i).copied());
            push_line(out, format!("  c{i} {}", self.condition_text(c)), location);
        }
    }

    fn events(&self, out: &mut String) {
        let p = self.p;
        if p.events.is_empty() {
            return;
        }
        out.push_str("\nevents (in priority order)\n");
        for (e, event) in p.events.iter().enumerate() {
            let mut line = format!("  e{e}");
            if let Some(name) = p.debug.as_ref().and_then(|d| d.event_names.get(e)) {
                _ = write!(line, " {name:?}");
            }
            _ = write!(line, " in {}", self.state_name(event.scope));
            if event.guard.len > 0 {
                _ = write!(line, " when {}", self.guard_text(event.guard));
            }
            if event.body.len > 0 {
                let calls: Vec<String> = p.body_calls[event.body.indices()]
                    .iter()
                    .map(|&k| self.call_text(k))
                    .collect();
                _ = write!(line, " do {}", calls.join("; "));
            }
            let kind = TerminationKind::of(&event.termination).name();
            let target = match event.termination {
                Termination::Next | Termination::Continue => String::new(),
                Termination::Repeat(s) | Termination::Abort(s) => format!(" {}", self.target(s)),
                Termination::Jump(s) => format!(" {}", self.state_name(s)),
                Termination::End(o) => format!(" {}", o.name()),
            };
            _ = write!(line, " then {kind}{target}");
            let location = self.location(|d| d.event_locations.get(e).copied());
            push_line(out, line, location);
        }
    }

    fn state_name(&self, s: u32) -> String {
        if s == 0 {
            return "s0 (mission)".to_string();
        }
        match self.p.debug.as_ref().and_then(|d| d.task_of(s)) {
            Some(path) => format!("s{s} {path:?}"),
            None => format!("s{s}"),
        }
    }

    fn target(&self, s: u32) -> String {
        match s {
            NONE => "the interrupted leaf".to_string(),
            s => self.state_name(s),
        }
    }

    fn label(&self, l: u32) -> String {
        match self.p.debug.as_ref().and_then(|d| d.labels.get(l as usize)) {
            Some(name) => name.clone(),
            None => format!("label {l}"),
        }
    }

    fn call_text(&self, k: u32) -> String {
        let p = self.p;
        let call = p.calls[k as usize];
        let action = &p.vocabulary.actions[call.action as usize];
        let arguments: Vec<String> = p.arguments[call.arguments.indices()]
            .iter()
            .map(|a| {
                let def = &action.arguments[a.index as usize];
                let value = match a.value {
                    ArgValue::Number(n) => p.numbers[n as usize].to_string(),
                    ArgValue::Point(n) => point_text(&p.points[n as usize]),
                    ArgValue::Enum(v) => def.values[v as usize].to_string(),
                    ArgValue::Bool(b) => yes_no(b).to_string(),
                    ArgValue::Text(n) => format!("{:?}", p.texts[n as usize]),
                    ArgValue::Label(l) => self.label(l),
                };
                format!("{} = {value}", def.name)
            })
            .collect();
        format!("call {k} {}({})", action.name, arguments.join(", "))
    }

    fn guard_text(&self, guard: Range) -> String {
        let parts: Vec<String> = self.p.guards[guard.indices()]
            .iter()
            .map(|&c| {
                format!(
                    "c{c} {}",
                    self.condition_text(&self.p.conditions[c as usize])
                )
            })
            .collect();
        parts.join(" and ")
    }

    fn condition_text(&self, condition: &Condition) -> String {
        let p = self.p;
        match *condition {
            Condition::Compare {
                parameter,
                comparison,
                value,
            } => {
                let def = &p.vocabulary.parameters[parameter as usize];
                let op = comparison.name();
                let value = match value {
                    Value::Number(n) => p.numbers[n as usize].to_string(),
                    Value::Enum(v) => def.values[v as usize].to_string(),
                    Value::Bool(b) => yes_no(b).to_string(),
                };
                format!("{} {op} {value}", def.name)
            }
            Condition::Known { label, known } => format!(
                "{} is {}",
                self.label(label),
                if known { "known" } else { "not known" }
            ),
            Condition::InState { state, negated } => format!(
                "{}in {}",
                if negated { "not " } else { "" },
                self.state_name(state)
            ),
            Condition::Const(b) => b.to_string(),
        }
    }

    fn effects_text(&self, range: Range) -> String {
        let skills = &self.p.vocabulary.skills;
        let parts: Vec<String> = self.p.effects[range.indices()]
            .iter()
            .map(|e| match *e {
                Effect::SkillOn(k) => format!("on {}", skills[k as usize]),
                Effect::SkillOff(k) => format!("off {}", skills[k as usize]),
            })
            .collect();
        parts.join(", ")
    }

    /// `file:line:col` from the debug section, when it is there and knows the place.
    fn location(&self, get: impl Fn(&crate::program::Debug) -> Option<Location>) -> Option<String> {
        let d = self.p.debug.as_ref()?;
        let at = get(d)?;
        (at.line != 0).then(|| format!("{}:{}:{}", d.file, at.line, at.column))
    }
}

fn push_line(out: &mut String, line: String, location: Option<String>) {
    out.push_str(&line);
    if let Some(at) = location {
        out.push_str("  @ ");
        out.push_str(&at);
    }
    out.push('\n');
}

fn point_text(point: &[f64; 3]) -> String {
    format!("({}, {}, {})", point[0], point[1], point[2])
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

//! What a run shows: the actions requested (with their arguments and the active skills), the
//! events fired, and how the mission ended (S12). Two runs behave the same exactly when their
//! traces are equal; the optimizer is held to that. A detailed trace ([`super::run_detailed`])
//! also has what happens inside the machine (states entered, left and skipped, skills switched,
//! actions ending, labels written), to hold the bytecode VM to every event it reports. The
//! rendered form, one line per entry, is specified in `docs/semantics.md` ("The trace").

use crate::ir::{Handle, Module, Outcome, State};
use crate::mission::{ArgValue, LabelId, TaskId};
use crate::profile::{ActionId, Profile, SkillId};
use std::fmt::Write;

#[derive(Debug, Clone, PartialEq)]
pub enum Entry {
    Request {
        step: u64,
        action: ActionId,
        /// (profile argument index, value), in the order written.
        arguments: Vec<(usize, ArgValue)>,
        /// The active skills, by id.
        skills: Vec<SkillId>,
        by: By,
    },
    Fire {
        step: u64,
        event: String,
    },
    End {
        step: u64,
        end: End,
    },
    /// A run of a state began (its guard held, or a jump entered it as an ancestor): detailed
    /// traces only, as are the entries below.
    Enter {
        step: u64,
        state: Handle<State>,
        run: u32,
    },
    /// A run of a state ended.
    Exit {
        step: u64,
        state: Handle<State>,
    },
    /// A state's guard was false on entry (S2).
    Skip {
        step: u64,
        state: Handle<State>,
    },
    /// A skill was switched on (its first active state entered) or off (its last left).
    Skill {
        step: u64,
        skill: SkillId,
        on: bool,
    },
    /// The action being waited for, or one done at once (S9a), ended: done, or failed with
    /// the vehicle's reason.
    ActionEnd {
        step: u64,
        action: ActionId,
        failed: Option<String>,
    },
    /// A finished action wrote a label (S5).
    Memorize {
        step: u64,
        label: LabelId,
    },
}

/// Who requested an action.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum By {
    Task(TaskId),
    Event(String),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    Outcome(Outcome),
    /// The run was stopped after the step limit.
    StepLimit,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    pub entries: Vec<Entry>,
}

impl Trace {
    pub fn end(&self) -> Option<End> {
        match self.entries.last() {
            Some(Entry::End { end, .. }) => Some(*end),
            Some(
                Entry::Request { .. }
                | Entry::Fire { .. }
                | Entry::Enter { .. }
                | Entry::Exit { .. }
                | Entry::Skip { .. }
                | Entry::Skill { .. }
                | Entry::ActionEnd { .. }
                | Entry::Memorize { .. },
            )
            | None => None,
        }
    }

    /// One line per entry, naming everything by the mission's and the profile's names.
    pub fn render(&self, module: &Module, profile: &Profile) -> String {
        let mut out = String::new();
        for entry in &self.entries {
            match entry {
                Entry::Request {
                    step,
                    action,
                    arguments,
                    skills,
                    by,
                } => {
                    let def = profile.action(*action);
                    let _ = write!(out, "{step} request {}", def.name);
                    for (index, value) in arguments {
                        let argument = &def.arguments[*index];
                        let _ = write!(out, " {:?}=", argument.name);
                        match value {
                            ArgValue::Number(x) => {
                                let _ = write!(out, "{x}");
                            }
                            ArgValue::Point([x, y, z]) => {
                                let _ = write!(out, "({x}, {y}, {z})");
                            }
                            ArgValue::Enum(i) => out.push_str(&argument.values[*i]),
                            ArgValue::Bool(b) => out.push_str(if *b { "yes" } else { "no" }),
                            ArgValue::Text(t) => {
                                let _ = write!(out, "{t:?}");
                            }
                            ArgValue::Label(l) => {
                                let _ = write!(out, "label {:?}", module.labels[l.0 as usize]);
                            }
                        }
                    }
                    if !skills.is_empty() {
                        let names: Vec<&str> = skills
                            .iter()
                            .map(|s| profile.skill(*s).name.as_str())
                            .collect();
                        let _ = write!(out, " skills={}", names.join(","));
                    }
                    match by {
                        By::Task(t) => {
                            let _ = write!(out, " by {:?}", module.task_paths[t.0 as usize]);
                        }
                        By::Event(e) => {
                            let _ = write!(out, " by event {e:?}");
                        }
                    }
                }
                Entry::Fire { step, event } => {
                    let _ = write!(out, "{step} fire {event:?}");
                }
                Entry::End { step, end } => {
                    let what = match end {
                        End::Outcome(o) => o.name(),
                        End::StepLimit => "step limit",
                    };
                    let _ = write!(out, "{step} end {what}");
                }
                Entry::Enter { step, state, run } => {
                    let _ = write!(out, "{step} enter {} run {run}", task(module, *state));
                }
                Entry::Exit { step, state } => {
                    let _ = write!(out, "{step} exit {}", task(module, *state));
                }
                Entry::Skip { step, state } => {
                    let _ = write!(out, "{step} skip {}", task(module, *state));
                }
                Entry::Skill { step, skill, on } => {
                    let switched = if *on { "on" } else { "off" };
                    let _ = write!(
                        out,
                        "{step} skill {} {switched}",
                        profile.skill(*skill).name
                    );
                }
                Entry::ActionEnd {
                    step,
                    action,
                    failed,
                } => {
                    let name = &profile.action(*action).name;
                    let _ = match failed {
                        None => write!(out, "{step} action {name} done"),
                        Some(reason) => write!(out, "{step} action {name} failed {reason:?}"),
                    };
                }
                Entry::Memorize { step, label } => {
                    let _ = write!(
                        out,
                        "{step} memorize label {:?}",
                        module.labels[label.0 as usize]
                    );
                }
            }
            out.push('\n');
        }
        out
    }
}

/// A state by the path of the innermost task it stands for; the root as `mission`.
fn task(module: &Module, state: Handle<State>) -> String {
    match module.states[state].tasks.last() {
        Some(t) => format!("{:?}", module.task_paths[t.0 as usize]),
        None => "mission".to_string(),
    }
}

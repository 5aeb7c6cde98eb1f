//! What a run shows: the actions requested (with their arguments and the active skills), the
//! events fired, and how the mission ended (S12). Two runs behave the same exactly when their
//! traces are equal; the optimizer and the bytecode VM are held to that. The rendered form, one
//! line per entry, is specified in `docs/semantics.md` ("The trace").

use crate::ir::{Module, Outcome};
use crate::mission::{ArgValue, TaskId};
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
            Some(Entry::Request { .. } | Entry::Fire { .. }) | None => None,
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
            }
            out.push('\n');
        }
        out
    }
}

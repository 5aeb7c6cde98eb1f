//! The world's scripted faults, due at their ticks: one-off changes (a battery drop, a faster
//! drain, an armed action failure) and effects that last a while (a wind gust, a localisation
//! drift, a marker dropout). Obstacles that appear are `surroundings`'.

use crate::binding;
use crate::clock::ticks;
use tml_runtime::Program;
use tml_vehicle::geometry::V2;
use tml_vehicle::world::{FaultKind, World};

/// Which requests an armed failure matches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Target {
    Any,
    Action(u32),
    /// The action named is not in the program.
    Never,
}

#[derive(Debug, Clone)]
pub(crate) struct Armed {
    pub target: Target,
    pub reason: u32,
    /// For notes.
    pub text: String,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Effect {
    Wind(V2),
    Drift(V2),
    Dropout(Option<u32>),
}

/// A fault due at a tick, with its failure binding resolved.
#[derive(Debug, Clone)]
struct Due {
    tick: u64,
    kind: FaultKind,
    armed: Option<Armed>,
}

#[derive(Debug, Clone)]
pub(crate) struct Faults {
    due: Vec<Due>,
    next: usize,
    armed: Vec<Armed>,
    /// Each effect and the tick it ends at.
    effects: Vec<(u64, Effect)>,
    drain_factor: f64,
}

/// What one due fault does at once to the rest of the simulator.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Applied {
    BatteryDrop(f64),
    Other,
}

impl Faults {
    pub(crate) fn new(world: &World, program: &Program) -> Faults {
        let v = &program.vocabulary;
        let due = world
            .faults
            .iter()
            .map(|f| Due {
                tick: ticks(f.at),
                armed: match &f.kind {
                    FaultKind::ActionFailure { action, reason } => Some(Armed {
                        target: match action {
                            None => Target::Any,
                            Some(name) => v.action(name).map_or(Target::Never, Target::Action),
                        },
                        reason: binding::reason(program, reason),
                        text: format!(
                            "{} fails ({reason})",
                            action.as_deref().unwrap_or("any action")
                        ),
                    }),
                    _ => None,
                },
                kind: f.kind.clone(),
            })
            .collect();
        Faults {
            due,
            next: 0,
            armed: Vec::new(),
            effects: Vec::with_capacity(world.faults.len()),
            drain_factor: 1.0,
        }
    }

    /// Applies the faults due by `tick`, calling `note` for each; ends the effects that ended.
    pub(crate) fn advance(&mut self, tick: u64, mut note: impl FnMut(String, Applied)) {
        self.effects.retain(|&(end, _)| end > tick);
        while let Some(d) = self.due.get(self.next) {
            if d.tick > tick {
                break;
            }
            self.next += 1;
            let (text, applied) = match &d.kind {
                FaultKind::ActionFailure { .. } => {
                    let armed = d.armed.clone().expect("bound");
                    let text = format!("fault: the next request of {}", armed.text);
                    self.armed.push(armed);
                    (text, Applied::Other)
                }
                FaultKind::BatteryDrop { percent } => (
                    format!("fault: the battery drops by {percent:.1} %"),
                    Applied::BatteryDrop(*percent),
                ),
                FaultKind::BatteryDrain { factor } => {
                    self.drain_factor *= factor;
                    (
                        format!("fault: the battery drains {factor:.2} times faster"),
                        Applied::Other,
                    )
                }
                FaultKind::WindGust { velocity, duration } => {
                    self.effects
                        .push((tick + ticks(*duration), Effect::Wind(*velocity)));
                    (
                        format!(
                            "fault: a wind gust of ({:.2}, {:.2}) m/s for {duration:.1} s",
                            velocity.x, velocity.y
                        ),
                        Applied::Other,
                    )
                }
                FaultKind::LocalizationLoss { drift, duration } => {
                    self.effects
                        .push((tick + ticks(*duration), Effect::Drift(*drift)));
                    (
                        format!(
                            "fault: localisation lost, drifting ({:.2}, {:.2}) m/s for {duration:.1} s",
                            drift.x, drift.y
                        ),
                        Applied::Other,
                    )
                }
                FaultKind::MarkerDropout { id, duration } => {
                    self.effects
                        .push((tick + ticks(*duration), Effect::Dropout(*id)));
                    let which = id.map_or("every marker".to_string(), |i| format!("marker {i}"));
                    (
                        format!("fault: {which} drops out for {duration:.1} s"),
                        Applied::Other,
                    )
                }
            };
            note(text, applied);
        }
    }

    /// The reason a request of `action` fails with, consuming the armed failure, if one matches.
    pub(crate) fn take_failure(&mut self, action: u32) -> Option<Armed> {
        let i = self
            .armed
            .iter()
            .position(|a| a.target == Target::Any || a.target == Target::Action(action))?;
        Some(self.armed.remove(i))
    }

    /// The factor on the battery's drain, 1 unless a fault changed it.
    pub(crate) fn drain_factor(&self) -> f64 {
        self.drain_factor
    }

    pub(crate) fn wind(&self) -> V2 {
        self.sum(|e| match e {
            Effect::Wind(v) => Some(v),
            _ => None,
        })
    }

    pub(crate) fn drift(&self) -> V2 {
        self.sum(|e| match e {
            Effect::Drift(v) => Some(v),
            _ => None,
        })
    }

    pub(crate) fn dropped(&self, id: u32) -> bool {
        self.effects
            .iter()
            .any(|(_, e)| matches!(e, Effect::Dropout(d) if d.is_none_or(|d| d == id)))
    }

    fn sum(&self, pick: impl Fn(Effect) -> Option<V2>) -> V2 {
        self.effects
            .iter()
            .filter_map(|&(_, e)| pick(e))
            .fold(V2::zeros(), |a, b| a + b)
    }
}

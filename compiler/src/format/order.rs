//! The order the language writes children in (`docs/language.md`, 4.2, 4.3 and 4.10), and which
//! children the formatter may move into it.
//!
//! Moving is safe only where the checker gives order no meaning: between the groups of a
//! mission (skills, tasks, the event handling), of a task (skills, `repeat`, conditions, then
//! the action or subtasks) and of an event (conditions, actions, the termination), never within
//! a group (the order of an event's actions is its meaning, and the first `<repeat>` of two is
//! the one that counts). Where the checker reads something it does not understand (an unknown
//! or misplaced element, an argument outside any action, text, another dialect) nothing moves.
//!
//! Nor does anything move where it would renumber the memory labels: the checker numbers them
//! in the order it first meets them, which is the state machine's table of labels. So the
//! children that name a label (a `label=` in them) keep their order among themselves, or, where
//! the language's order would change it, nothing moves in that parent and TML0114 stays.

use super::tree::{Kind, NodeId, Tree};
use std::borrow::Cow;

/// What the checker takes an element for, which decides what may move among its children.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Context {
    Mission,
    Task,
    /// The first `<event_handling>` of the mission (a second is an error, and not read).
    EventHandling,
    Event,
    /// Anything else: its children keep their order.
    Other,
}

impl Context {
    /// The root's context: a mission, when the checker reads the file as D1.
    pub fn root(tree: &Tree, root: NodeId) -> Context {
        if tree.name(root) == "mission" && !other_dialect(tree) {
            Context::Mission
        } else {
            Context::Other
        }
    }

    /// The context of a child named `name`; `first_handling` says whether no `<event_handling>`
    /// came before it among its siblings.
    pub fn child(self, name: &str, first_handling: bool) -> Context {
        match (self, name) {
            (Context::Mission | Context::Task, "task") => Context::Task,
            (Context::Mission, "event_handling") if first_handling => Context::EventHandling,
            (Context::EventHandling, "event") => Context::Event,
            _ => Context::Other,
        }
    }

    /// The group a child named `name` belongs to, in the order the groups are written; `None`
    /// for a child that may not stand here (an `<argument>` stands only after an action).
    pub(super) fn rank(self, name: &str) -> Option<u8> {
        match self {
            Context::Mission => match name {
                "skill" | "behavior" => Some(0),
                "task" => Some(1),
                "event_handling" => Some(2),
                _ => None,
            },
            Context::Task => match name {
                "skill" | "behavior" => Some(0),
                "repeat" => Some(1),
                "condition" => Some(2),
                "action" | "task" => Some(3),
                _ => None,
            },
            Context::Event => match name {
                "condition" => Some(0),
                "action" => Some(1),
                "termination" | "ending" => Some(2),
                _ => None,
            },
            Context::EventHandling | Context::Other => None,
        }
    }

    /// Whether an `<argument>` after a self-closed `<action/>` is taken as that action's here
    /// (the Appendix A slip, `docs/language.md` 4.7): it then moves with the action.
    fn adopts_arguments(self) -> bool {
        matches!(self, Context::Task | Context::Event)
    }
}

/// A run of children that moves as one: the comments before an element, the element, the
/// arguments it adopts and the comments on its last line. `rank` is `None` for the comments
/// that end the parent, which stay last.
struct Unit {
    start: usize,
    end: usize,
    rank: Option<u8>,
    /// An element of it names a memory label.
    labels: bool,
}

/// The children in the order they are printed: in the language's order where they may move,
/// else as written.
pub(super) fn ordered<'c>(
    tree: &Tree,
    children: &'c [NodeId],
    context: Context,
) -> Cow<'c, [NodeId]> {
    if matches!(context, Context::Other | Context::EventHandling)
        || in_order(tree, children, context)
    {
        return Cow::Borrowed(children);
    }
    let Some(units) = units(tree, children, context) else {
        return Cow::Borrowed(children);
    };
    let in_order = units
        .windows(2)
        .all(|w| w[0].rank.unwrap_or(u8::MAX) <= w[1].rank.unwrap_or(u8::MAX));
    if in_order {
        return Cow::Borrowed(children);
    }
    // The units that name labels, in their written order, must stay in it.
    let mut previous = 0;
    for rank in units.iter().filter(|u| u.labels).filter_map(|u| u.rank) {
        if rank < previous {
            return Cow::Borrowed(children);
        }
        previous = rank;
    }
    let head = units.first().map_or(children.len(), |u| u.start);
    let mut units = units;
    // Stable: within a group the written order stays, and the closing comments stay last.
    units.sort_by_key(|u| u.rank.unwrap_or(u8::MAX));
    let mut out = Vec::with_capacity(children.len());
    out.extend_from_slice(&children[..head]);
    for u in &units {
        out.extend_from_slice(&children[u.start..u.end]);
    }
    Cow::Owned(out)
}

/// Whether nothing would move: the elements stand in the language's order already, or one of
/// them may not move (which [`units`] would find too). The common case, found without
/// allocating.
fn in_order(tree: &Tree, children: &[NodeId], context: Context) -> bool {
    let mut highest = 0;
    for &id in children {
        if tree.element(id).is_none() {
            continue;
        }
        let name = tree.name(id);
        if name == "argument" {
            continue;
        }
        match context.rank(name) {
            Some(rank) if rank < highest => return false,
            Some(rank) => highest = rank,
            None => return true,
        }
    }
    true
}

/// The children cut into units, after the comments on the parent's start tag line; `None` when
/// one of them may not move (text, an unknown or misplaced element, an argument outside any
/// action).
fn units(tree: &Tree, children: &[NodeId], context: Context) -> Option<Vec<Unit>> {
    let mut units: Vec<Unit> = Vec::new();
    let mut pending: Option<usize> = None;
    // Whether the last element that was no argument is a self-closed action.
    let mut adopting = false;
    for (i, &id) in children.iter().enumerate() {
        let node = tree.node(id);
        match &node.kind {
            Kind::Trivia if node.same_line => {
                if pending.is_none()
                    && let Some(last) = units.last_mut()
                {
                    last.end = i + 1;
                }
            }
            Kind::Trivia => {
                pending.get_or_insert(i);
            }
            Kind::Text => return None,
            Kind::Element(element) => {
                let name = tree.name(id);
                if name == "argument" && context.adopts_arguments() {
                    let last = units.last_mut().filter(|_| adopting)?;
                    last.end = i + 1;
                    last.labels |= element.labels;
                    pending = None;
                    continue;
                }
                let rank = context.rank(name)?;
                adopting = name == "action" && element.self_closed;
                units.push(Unit {
                    start: pending.take().unwrap_or(i),
                    end: i + 1,
                    rank: Some(rank),
                    labels: element.labels,
                });
            }
        }
    }
    if let Some(start) = pending {
        units.push(Unit {
            start,
            end: children.len(),
            rank: None,
            labels: false,
        });
    }
    Some(units)
}

/// Whether the file bears a mark of D2 or D3, which the checker refuses whole
/// (`check::dialect`, whose marks these are; a test holds the two together).
fn other_dialect(tree: &Tree) -> bool {
    tree.nodes.iter().any(|node| {
        let Kind::Element(element) = &node.kind else {
            return false;
        };
        let has = |wanted: &str| {
            tree.attributes(element)
                .iter()
                .any(|a| tree.text(a.name) == wanted)
        };
        match tree.text(element.name) {
            "macro_task" | "call" | "task_tree" | "recurrent_behavior" | "consult" => true,
            "mission" => has("macro_task") || has("root_task"),
            _ => has("belief"),
        }
    })
}

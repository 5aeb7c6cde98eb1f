//! Which `known yes` guards no memorizing can precede: the task waits for a label that cannot
//! have been written when it starts.
//!
//! Reachability over the control-flow graph, in linear time thanks to its program order: from a
//! node, sequence flow reaches every later node, so all a node reaches is everything from the
//! earliest target of the back edges (repeats, events going back) it can reach, found by one
//! suffix-minimum pass. A label may be known at a state's entry when some writer (a
//! MEMORIZE_POINT leaf, from where its action runs, or an event handler, from where its
//! termination goes) reaches that entry. Over-approximate on purpose: a guard is reported only
//! when no path at all can write the label first.

use super::cfg::{Cfg, Edge, Node};
use super::tree::Tree;
use crate::ir::{ActionCall, Condition, Handle, Module, State, StateKind};
use crate::mission::LabelId;
use crate::profile::Profile;
use petgraph::visit::EdgeRef;

/// A `known yes` guard that cannot hold: its state, the condition, and the writer that comes
/// first (where the label is memorized, too late).
pub struct Unwritten {
    pub state: Handle<State>,
    pub condition: Handle<Condition>,
    pub writer: Option<Handle<ActionCall>>,
}

/// Skips states already dead in `cfg`.
pub fn unwritten(module: &Module, profile: &Profile, tree: &Tree, cfg: &Cfg) -> Vec<Unwritten> {
    let reach = earliest_reach(tree, cfg);
    let far = u32::MAX;
    let mut first: Vec<(u32, Option<Handle<ActionCall>>)> = vec![(far, None); module.labels.len()];
    let mut note = |label: LabelId, from: u32, action: Handle<ActionCall>| {
        if let Some(slot) = first.get_mut(label.0 as usize) {
            let at = reach.get(from as usize).copied().unwrap_or(far);
            if at < slot.0 || slot.1.is_none() {
                *slot = (at.min(slot.0), Some(action));
            }
        }
    };
    for &leaf in &tree.leaves {
        if let StateKind::Leaf(a) = module.states[leaf].kind {
            for label in written(module, profile, a) {
                note(label, tree.running(leaf), a);
            }
        }
    }
    let mut resumes = vec![far; module.events.len()];
    for e in cfg.graph.edge_references() {
        if let Edge::Handler(ev) | Edge::Finish(ev) | Edge::Resume(ev) = *e.weight()
            && let Some(slot) = resumes.get_mut(ev.index())
            && (e.target().index() as u32) < tree.len
        {
            *slot = (*slot).min(e.target().index() as u32);
        }
    }
    for (e, event) in module.events.iter() {
        let from = resumes[e.index()];
        if from == far {
            continue;
        }
        for &a in &module.bodies[event.body].actions {
            for label in written(module, profile, a) {
                note(label, from, a);
            }
        }
    }
    let mut out = Vec::new();
    for &s in &tree.preorder {
        if cfg.is_dead(s) {
            continue;
        }
        let entry = tree.entry(s);
        let never = module.states[s].guard.iter().find(|&&c| {
            matches!(module.conditions[c], Condition::Known { label, known: true }
                if first.get(label.0 as usize).is_some_and(|(at, _)| *at > entry))
        });
        if let Some(&condition) = never {
            let Condition::Known { label, .. } = module.conditions[condition] else {
                continue;
            };
            out.push(Unwritten {
                state: s,
                condition,
                writer: first[label.0 as usize].1,
            });
        }
    }
    out
}

/// The labels an action memorizes.
fn written<'m>(
    module: &'m Module,
    profile: &'m Profile,
    a: Handle<ActionCall>,
) -> impl Iterator<Item = LabelId> + 'm {
    module.actions[a].written_labels(profile)
}

/// For every tree node, the earliest tree node control can reach from it.
fn earliest_reach(tree: &Tree, cfg: &Cfg) -> Vec<u32> {
    let n = tree.len as usize;
    let mut best: Vec<u32> = (0..tree.len).collect();
    let hub_target = |hub| {
        cfg.graph
            .edges(hub)
            .find_map(|e| matches!(e.weight(), Edge::Handler(_)).then(|| e.target().index()))
    };
    for e in cfg.graph.edge_references() {
        let (from, to) = (e.source().index(), e.target().index());
        let to = match cfg.graph[e.target()] {
            Node::Hub(_) => match hub_target(e.target()) {
                Some(t) => t,
                None => continue,
            },
            Node::Entry(_) | Node::Running(_) | Node::Exit(_) | Node::End => to,
        };
        if from < n && to < n && to < best[from] as usize {
            best[from] = to as u32;
        }
    }
    // best[x] becomes the earliest back-edge target from x or after it, then the fixpoint.
    for x in (0..n.saturating_sub(1)).rev() {
        best[x] = best[x].min(best[x + 1]);
    }
    for x in 0..n {
        let via = best[x] as usize;
        best[x] = if via >= x { x as u32 } else { best[via] };
    }
    best
}

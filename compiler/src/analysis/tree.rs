//! The task tree numbered in program order, the backbone every check walks.
//!
//! Each state of the tree gets consecutive numbers as control meets it: its entry, for a leaf the
//! point where its action runs, then (after its children) its exit. Sequence flow therefore only
//! goes to larger numbers, a state's subtree is the interval from its entry to its exit, and only
//! repeats and events go back. The numbers are the control-flow graph's node indices.

use crate::ir::{Handle, Module, State, StateKind};
use crate::profile::{Profile, SkillId};

/// Not a node: the state is outside the task tree (a final state).
pub const NONE: u32 = u32::MAX;

pub struct Tree {
    /// Entry node by state index ([`NONE`] outside the tree).
    pub entry: Vec<u32>,
    /// Exit node by state index.
    pub exit: Vec<u32>,
    /// Number of nodes in the tree; the end of the mission is node `len`.
    pub len: u32,
    /// The tree's states, parents before children, in document order.
    pub preorder: Vec<Handle<State>>,
    /// The leaves in document order (their entries increase).
    pub leaves: Vec<Handle<State>>,
}

impl Tree {
    pub fn new(module: &Module) -> Tree {
        let n = module.states.len();
        let mut tree = Tree {
            entry: vec![NONE; n],
            exit: vec![NONE; n],
            len: 0,
            preorder: Vec::with_capacity(n),
            leaves: Vec::new(),
        };
        let mut next = 0u32;
        let mut stack: Vec<(Handle<State>, usize)> = Vec::new();
        let mut pending = Some(module.root);
        loop {
            if let Some(s) = pending.take() {
                tree.entry[s.index()] = next;
                tree.preorder.push(s);
                if let StateKind::Compound(_) = module.states[s].kind {
                    next += 1;
                    stack.push((s, 0));
                } else {
                    tree.exit[s.index()] = next + 2;
                    tree.leaves.push(s);
                    next += 3;
                }
            }
            let Some((s, i)) = stack.last_mut() else {
                break;
            };
            if let Some(&c) = module.children(*s).get(*i) {
                *i += 1;
                pending = Some(c);
            } else {
                tree.exit[s.index()] = next;
                next += 1;
                stack.pop();
            }
        }
        tree.len = tree
            .exit
            .get(module.root.index())
            .map_or(0, |&e| e.saturating_add(1));
        tree
    }

    pub fn entry(&self, s: Handle<State>) -> u32 {
        self.entry[s.index()]
    }

    pub fn exit(&self, s: Handle<State>) -> u32 {
        self.exit[s.index()]
    }

    /// Where a leaf's action runs.
    pub fn running(&self, leaf: Handle<State>) -> u32 {
        self.entry(leaf) + 1
    }

    /// The end of the mission (`completed`).
    pub fn end(&self) -> u32 {
        self.len
    }

    pub fn in_tree(&self, s: Handle<State>) -> bool {
        self.entry.get(s.index()).is_some_and(|&e| e != NONE)
    }

    /// Whether `inner` is `outer` or inside it.
    pub fn within(&self, inner: Handle<State>, outer: Handle<State>) -> bool {
        self.in_tree(inner)
            && self.in_tree(outer)
            && self.entry(outer) <= self.entry(inner)
            && self.entry(inner) <= self.exit(outer)
    }

    /// The leaves inside `s`, in document order.
    pub fn leaves_in(&self, s: Handle<State>) -> &[Handle<State>] {
        if !self.in_tree(s) {
            return &[];
        }
        let (from, to) = (self.entry(s), self.exit(s));
        let start = self.leaves.partition_point(|l| self.entry(*l) < from);
        let end = self.leaves.partition_point(|l| self.entry(*l) <= to);
        &self.leaves[start..end.max(start)]
    }

    /// Where control goes when `s` is done: its next sibling, else its parent's exit, else the end.
    pub fn succ(&self, module: &Module, s: Handle<State>) -> u32 {
        let state = &module.states[s];
        match (state.next, state.parent) {
            (Some(n), _) => self.entry(n),
            (None, Some(p)) => self.exit(p),
            (None, None) => self.end(),
        }
    }
}

/// For the skills that events' parameters need: whether each is active at each state (switched
/// on by the mission, the state or an ancestor).
pub struct Skills {
    active: Vec<(SkillId, Vec<u64>)>,
}

impl Skills {
    pub fn new(module: &Module, profile: &Profile, tree: &Tree) -> Skills {
        let mut needed: Vec<SkillId> = module
            .events
            .iter()
            .flat_map(|(_, e)| e.scope_condition.iter().chain(&e.guard))
            .filter_map(|&c| match module.conditions[c] {
                crate::ir::Condition::Compare { parameter, .. } => {
                    profile.parameters.get(parameter.0 as usize)?.skill
                }
                crate::ir::Condition::Known { .. }
                | crate::ir::Condition::InState { .. }
                | crate::ir::Condition::Const(_) => None,
            })
            .collect();
        needed.sort();
        needed.dedup();
        let words = module.states.len().div_ceil(64);
        let active = needed
            .into_iter()
            .map(|skill| {
                let mut bits = vec![0u64; words];
                let on = crate::ir::Effect::SkillOn(skill);
                for &s in &tree.preorder {
                    let state = &module.states[s];
                    let inherited = state.parent.is_some_and(|p| get(&bits, p.index()));
                    if inherited || state.entry.contains(&on) {
                        bits[s.index() / 64] |= 1 << (s.index() % 64);
                    }
                }
                (skill, bits)
            })
            .collect();
        Skills { active }
    }

    /// Whether `skill` may be active while `s` runs (true for a skill no event needs: unknown).
    pub fn active(&self, skill: SkillId, s: Handle<State>) -> bool {
        match self.active.binary_search_by_key(&skill, |(k, _)| *k) {
            Ok(i) => get(&self.active[i].1, s.index()),
            Err(_) => true,
        }
    }
}

fn get(bits: &[u64], i: usize) -> bool {
    bits.get(i / 64).is_some_and(|w| w >> (i % 64) & 1 == 1)
}

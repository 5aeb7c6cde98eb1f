//! The control-flow graph the checks walk: a petgraph view of the state machine.
//!
//! Nodes are the tree's program points ([`Tree`]: a state's entry, a leaf's running action, a
//! state's exit), the end of the mission, and one hub per event whose termination leaves the
//! interrupted leaf (a jump, or a repeat or abort of a named task). Edges are the sequence flow,
//! a guard's skip, a bounded `repeat`, a leaf's request and completion, and the event transitions
//! from every leaf where the event may fire. An event may fire at a leaf of its scope while every
//! condition can hold there: a parameter fed by a skill only where the skill is active, a
//! `currentTask` only inside its task. The guard edge into a state that can never run is *dead*:
//! the checks after [`Cfg::kill`] do not cross it.

use super::tree::{NONE, Skills, Tree};
use crate::ir::{Condition, EventTransition, Handle, Module, State, StateKind, Termination};
use crate::profile::Profile;
use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::{Bfs, EdgeFiltered, VisitMap, Visitable};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    Entry(Handle<State>),
    Running(Handle<State>),
    Exit(Handle<State>),
    End,
    Hub(Handle<EventTransition>),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// Sequence flow, or a guard found false (the state is skipped).
    Flow,
    /// Into a compound's first child, past its guard.
    Enter(Handle<State>),
    /// A leaf passes its guard and requests its action.
    Request(Handle<State>),
    /// A leaf's action is done.
    Done(Handle<State>),
    /// A run of a repeated state is over and the next begins.
    Repeat,
    /// An event fires at a leaf and control goes to its hub.
    Fire(Handle<EventTransition>),
    /// An event's actions run and its termination takes control here.
    Handler(Handle<EventTransition>),
    /// CONTINUE when the interrupted action was done at the firing step: its completion, the
    /// event's actions, then the leaf's sequence transition.
    Finish(Handle<EventTransition>),
    /// CONTINUE: the event's actions run and the interrupted action is requested again.
    Resume(Handle<EventTransition>),
}

pub type Graph = DiGraph<Node, Edge>;
pub type Seen = <Graph as Visitable>::Map;

pub struct Cfg {
    pub graph: Graph,
    /// Per event, the leaves where it may fire (document order), as a range of `fire_leaves`.
    fires: Vec<(u32, u32)>,
    fire_leaves: Vec<Handle<State>>,
    /// Per state: its guard edge is dead (the state can never run).
    dead: Vec<bool>,
}

impl Cfg {
    /// `impossible[e]`: event `e`'s conditions contradict each other, so it fires nowhere.
    pub fn build(
        module: &Module,
        profile: &Profile,
        tree: &Tree,
        skills: &Skills,
        impossible: &[bool],
    ) -> Cfg {
        let mut graph = Graph::with_capacity(tree.len as usize + 1, tree.len as usize * 3 / 2);
        for _ in 0..tree.len {
            graph.add_node(Node::End);
        }
        for &s in &tree.preorder {
            graph[node(tree.entry(s))] = Node::Entry(s);
            graph[node(tree.exit(s))] = Node::Exit(s);
            if let StateKind::Leaf(_) = module.states[s].kind {
                graph[node(tree.running(s))] = Node::Running(s);
            }
        }
        let end = graph.add_node(Node::End);
        debug_assert_eq!(end.index() as u32, tree.end());
        for &s in &tree.preorder {
            let state = &module.states[s];
            let (entry, exit, succ) = (
                node(tree.entry(s)),
                node(tree.exit(s)),
                node(tree.succ(module, s)),
            );
            match &state.kind {
                StateKind::Compound(children) => {
                    let first = children.first().map_or(exit, |c| node(tree.entry(*c)));
                    graph.add_edge(entry, first, Edge::Enter(s));
                }
                StateKind::Leaf(_) | StateKind::Final(_) => {
                    let running = node(tree.running(s));
                    graph.add_edge(entry, running, Edge::Request(s));
                    graph.add_edge(running, exit, Edge::Done(s));
                }
            }
            if !state
                .guard
                .iter()
                .all(|c| module.conditions[*c] == Condition::Const(true))
            {
                graph.add_edge(entry, succ, Edge::Flow);
            }
            if state.repeat > 1 {
                graph.add_edge(exit, entry, Edge::Repeat);
            }
            graph.add_edge(exit, succ, Edge::Flow);
        }
        let mut cfg = Cfg {
            graph,
            fires: Vec::with_capacity(module.events.len()),
            fire_leaves: Vec::new(),
            dead: vec![false; module.states.len()],
        };
        for (e, event) in module.events.iter() {
            let start = cfg.fire_leaves.len() as u32;
            if !impossible.get(e.index()).copied().unwrap_or(false) {
                let fires = tree.leaves_in(event.scope).iter().filter(|&&leaf| {
                    event
                        .guard
                        .iter()
                        .all(|&c| can_hold(module, profile, tree, skills, c, leaf))
                });
                cfg.fire_leaves.extend(fires);
            }
            cfg.fires.push((start, cfg.fire_leaves.len() as u32));
            cfg.connect(module, tree, e, event);
        }
        cfg
    }

    fn connect(
        &mut self,
        module: &Module,
        tree: &Tree,
        e: Handle<EventTransition>,
        event: &EventTransition,
    ) {
        let (start, end) = self.fires[e.index()];
        let target = match event.termination {
            Termination::Repeat(Some(s)) | Termination::Jump(s) => Some(tree.entry(s)),
            Termination::Abort(Some(s)) => Some(tree.succ(module, s)),
            Termination::Final(_) => return,
            Termination::Repeat(None)
            | Termination::Abort(None)
            | Termination::Next
            | Termination::Continue => None,
        };
        if start == end || target == Some(NONE) {
            return;
        }
        if let Some(target) = target {
            let hub = self.graph.add_node(Node::Hub(e));
            self.graph.add_edge(hub, node(target), Edge::Handler(e));
            for i in start..end {
                let leaf = self.fire_leaves[i as usize];
                self.graph
                    .add_edge(node(tree.running(leaf)), hub, Edge::Fire(e));
            }
            return;
        }
        for i in start..end {
            let leaf = self.fire_leaves[i as usize];
            let running = node(tree.running(leaf));
            let (to, edge) = match event.termination {
                Termination::Continue => (tree.exit(leaf), Edge::Finish(e)),
                Termination::Next => (tree.exit(leaf), Edge::Handler(e)),
                Termination::Repeat(_) => (tree.entry(leaf), Edge::Handler(e)),
                Termination::Abort(_) | Termination::Jump(_) | Termination::Final(_) => {
                    (tree.succ(module, leaf), Edge::Handler(e))
                }
            };
            self.graph.add_edge(running, node(to), edge);
            if event.termination == Termination::Continue {
                self.graph.add_edge(running, running, Edge::Resume(e));
            }
        }
    }

    /// The leaves where the event may fire, in document order.
    pub fn fires(&self, e: Handle<EventTransition>) -> &[Handle<State>] {
        let (start, end) = self.fires.get(e.index()).copied().unwrap_or_default();
        &self.fire_leaves[start as usize..end as usize]
    }

    /// Marks states that can never run: their guard edges are dead from now on.
    pub fn kill(&mut self, states: impl IntoIterator<Item = Handle<State>>) {
        for s in states {
            self.dead[s.index()] = true;
        }
    }

    pub fn is_dead(&self, s: Handle<State>) -> bool {
        self.dead[s.index()]
    }

    /// Whether control can cross this edge (it is not the guard edge of a dead state).
    pub fn live(&self, edge: Edge) -> bool {
        match edge {
            Edge::Enter(s) | Edge::Request(s) => !self.dead[s.index()],
            Edge::Flow
            | Edge::Done(_)
            | Edge::Repeat
            | Edge::Fire(_)
            | Edge::Handler(_)
            | Edge::Finish(_)
            | Edge::Resume(_) => true,
        }
    }

    /// The nodes control can reach from the start of the mission.
    pub fn reachable(&self, tree: &Tree, module: &Module) -> Seen {
        let live = EdgeFiltered::from_fn(&self.graph, |e| self.live(*e.weight()));
        let mut bfs = Bfs::new(&live, node(tree.entry(module.root)));
        while bfs.next(&live).is_some() {}
        bfs.discovered
    }
}

pub fn node(index: u32) -> NodeIndex {
    NodeIndex::new(index as usize)
}

pub fn is_reached(seen: &Seen, index: u32) -> bool {
    seen.is_visited(&node(index))
}

/// Whether the condition can hold while `leaf` runs: a parameter fed by a skill needs the skill
/// active there, a `currentTask` needs the leaf inside (or outside) its task.
pub fn can_hold(
    module: &Module,
    profile: &Profile,
    tree: &Tree,
    skills: &Skills,
    c: Handle<Condition>,
    leaf: Handle<State>,
) -> bool {
    match module.conditions[c] {
        Condition::Compare { parameter, .. } => profile
            .parameters
            .get(parameter.0 as usize)
            .and_then(|p| p.skill)
            .is_none_or(|skill| skills.active(skill, leaf)),
        Condition::InState { state, negated } => tree.within(leaf, state) != negated,
        Condition::Known { .. } => true,
        Condition::Const(b) => b,
    }
}

//! TML0802: jump and repeat loops that can go round without ever moving the vehicle.
//!
//! An event terminated by JUMP_TO_TASK or REPEAT_TASK sends control back; if it can come round
//! to fire again along a path on which no action (of a task or of a handler) displaces the
//! vehicle, the mission can spin in place for ever. The graph is the live control-flow graph
//! without the edges of displacing actions (and of events whose handler displaces); a loop edge
//! lies on such a cycle when its two ends share a strongly connected component. The components
//! are computed only over the nodes between the loop edges' targets and sources.

use super::cfg::{Cfg, Edge, Node, Seen, is_reached};
use super::tree::Tree;
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::ir::{EventTransition, Handle, Module, StateKind, Termination};
use crate::profile::Profile;
use petgraph::algo::kosaraju_scc;
use petgraph::graph::{EdgeIndex, NodeIndex};
use petgraph::visit::{Bfs, EdgeFiltered, EdgeRef, NodeFiltered, Reversed, VisitMap};
use rustc_hash::FxHashMap;

pub fn report(
    module: &Module,
    profile: &Profile,
    tree: &Tree,
    cfg: &Cfg,
    reached: &Seen,
    out: &mut Vec<Diagnostic>,
) {
    let moves = |a| {
        profile
            .actions
            .get(module.actions[a].action.0 as usize)
            .is_some_and(|def| def.displaces())
    };
    let handler_moves: Vec<bool> = module
        .events
        .iter()
        .map(|(_, e)| module.bodies[e.body].actions.iter().any(|&a| moves(a)))
        .collect();
    let still = |edge: Edge| {
        cfg.live(edge)
            && match edge {
                Edge::Request(s) => match module.states[s].kind {
                    StateKind::Leaf(a) => !moves(a),
                    StateKind::Compound(_) | StateKind::Final(_) => true,
                },
                Edge::Fire(e) | Edge::Handler(e) | Edge::Finish(e) => !handler_moves[e.index()],
                Edge::Resume(_) => false,
                Edge::Flow | Edge::Enter(_) | Edge::Done(_) | Edge::Repeat => true,
            }
    };
    let loops: Vec<EdgeIndex> = cfg
        .graph
        .edge_references()
        .filter(|e| match *e.weight() {
            Edge::Handler(ev) => {
                still(*e.weight())
                    && matches!(
                        module.events[ev].termination,
                        Termination::Jump(_) | Termination::Repeat(_)
                    )
            }
            Edge::Flow
            | Edge::Enter(_)
            | Edge::Request(_)
            | Edge::Done(_)
            | Edge::Repeat
            | Edge::Fire(_)
            | Edge::Finish(_)
            | Edge::Resume(_) => false,
        })
        .map(|e| e.id())
        .collect();
    if loops.is_empty() {
        return;
    }
    let filtered = EdgeFiltered::from_fn(&cfg.graph, |e| still(*e.weight()));
    let ends = |pick: fn((NodeIndex, NodeIndex)) -> NodeIndex| {
        loops
            .iter()
            .filter_map(|&e| cfg.graph.edge_endpoints(e))
            .map(pick)
    };
    let mut between = spread(&filtered, ends(|(_, to)| to));
    between.intersect_with(&spread(Reversed(&filtered), ends(|(from, _)| from)));
    let inner = NodeFiltered(&filtered, &between);
    let mut component: FxHashMap<NodeIndex, usize> = FxHashMap::default();
    let components = kosaraju_scc(&inner);
    for (i, nodes) in components.iter().enumerate() {
        for &n in nodes {
            component.insert(n, i);
        }
    }
    let mut reported: Vec<Handle<EventTransition>> = Vec::new();
    for &e in &loops {
        let (Some((from, to)), Edge::Handler(ev)) = (cfg.graph.edge_endpoints(e), cfg.graph[e])
        else {
            continue;
        };
        let same = component
            .get(&from)
            .is_some_and(|c| component.get(&to) == Some(c));
        if !same || !is_reached(reached, from.index() as u32) || reported.contains(&ev) {
            continue;
        }
        reported.push(ev);
        let nodes = &components[component[&from]];
        out.push(diagnostic(module, tree, cfg, ev, nodes));
    }
}

/// Every node reachable in `g` from any of `starts`.
fn spread<G>(g: G, starts: impl Iterator<Item = NodeIndex>) -> Seen
where
    G: petgraph::visit::IntoNeighbors<NodeId = NodeIndex> + petgraph::visit::Visitable<Map = Seen>,
{
    let mut bfs = Bfs {
        stack: std::collections::VecDeque::new(),
        discovered: g.visit_map(),
    };
    for s in starts {
        if bfs.discovered.visit(s) {
            bfs.stack.push_back(s);
        }
    }
    while bfs.next(g).is_some() {}
    bfs.discovered
}

fn diagnostic(
    module: &Module,
    tree: &Tree,
    cfg: &Cfg,
    e: Handle<EventTransition>,
    nodes: &[NodeIndex],
) -> Diagnostic {
    let event = &module.events[e];
    let primary = match event.termination {
        Termination::Jump(t) => format!("`JUMP_TO_TASK` goes back to `{}`", module.state_path(t)),
        Termination::Repeat(Some(s)) => {
            format!("`REPEAT_TASK` starts `{}` again", module.state_path(s))
        }
        // Only jumps and repeats close a loop.
        Termination::Repeat(None)
        | Termination::Next
        | Termination::Continue
        | Termination::Abort(_)
        | Termination::Final(_) => "`REPEAT_TASK` starts the interrupted task again".to_string(),
    };
    let mut leaves: Vec<u32> = nodes
        .iter()
        .filter_map(|&n| match cfg.graph[n] {
            Node::Running(s) => Some(tree.entry(s)),
            Node::Entry(_) | Node::Exit(_) | Node::End | Node::Hub(_) => None,
        })
        .collect();
    leaves.sort_unstable();
    let mut d = Diagnostic::new(
        codes::IDLE_LOOP,
        format!(
            "event `{}` can loop without ever moving the vehicle",
            event.name
        ),
        event.termination_span,
    )
    .with_primary_message(primary);
    for &entry in leaves.iter().take(3) {
        if let Node::Entry(s) = cfg.graph[NodeIndex::new(entry as usize)]
            && let StateKind::Leaf(a) = module.states[s].kind
        {
            d = d.with_label(
                module.actions.span(a),
                "on the loop, and does not move the vehicle",
            );
        }
    }
    d.with_note(
        "no action on the loop, of a task or of the event, changes the vehicle's position, altitude or \
         heading, so the event can fire again and again with nothing changing",
    )
    .with_help(
        "end the loop: go on with NEXT_TASK or ABORT_TASK, bound it with `<repeat times=\"N\"/>`, or put an action that moves the vehicle on it",
    )
}

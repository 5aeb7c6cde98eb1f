//! `tmlc --emit=dot`: the state machine as a Graphviz graph, to see a mission's control flow.
//!
//! Compound states are clusters, leaves are boxes labelled with their task and action, the final
//! states are double circles. Solid edges are sequence transitions (drawn between siblings; a
//! cluster's edge stands for its last child's) and repeats (`×N`); dashed edges are events, from
//! their scope to where their termination sends control. Edges to and from clusters attach to a
//! leaf inside and are clipped at the cluster's border (`compound=true`, `lhead`/`ltail`).

use super::text;
use super::{Handle, Module, Outcome, State, StateKind, Termination};
use crate::profile::Profile;

pub fn print(module: &Module, profile: &Profile) -> String {
    let mut dot = Dot {
        module,
        profile,
        out: String::new(),
    };
    dot.line(0, &format!("digraph {} {{", quote(&[module.name.as_str()])));
    dot.line(1, "compound=true;");
    dot.line(1, "node [shape=box, style=rounded, fontsize=10];");
    dot.line(1, "edge [fontsize=9];");
    dot.line(1, "start [shape=point, width=0.15];");
    dot.state(module.root, 1);
    for f in module.finals {
        let label = quote(&[module.states[f].name.as_str()]);
        dot.line(
            1,
            &format!("s{} [label={label}, shape=doublecircle];", f.index()),
        );
    }
    let finals: Vec<String> = module
        .finals
        .iter()
        .map(|f| format!("s{};", f.index()))
        .collect();
    dot.line(1, &format!("{{ rank=sink; {} }}", finals.join(" ")));
    dot.edge(None, module.root, &[]);
    dot.edges();
    dot.line(0, "}");
    dot.out
}

struct Dot<'a> {
    module: &'a Module,
    profile: &'a Profile,
    out: String,
}

impl Dot<'_> {
    fn line(&mut self, depth: usize, text: &str) {
        self.out.push_str(&"  ".repeat(depth));
        self.out.push_str(text);
        self.out.push('\n');
    }

    /// The state's node, or its cluster with everything inside.
    fn state(&mut self, s: Handle<State>, depth: usize) {
        let (module, profile) = (self.module, self.profile);
        let st = &module.states[s];
        let mut label = vec![st.name.clone()];
        if let StateKind::Leaf(a) = st.kind {
            label.push(text::call(module, profile, &module.actions[a]));
        }
        if !st.guard.is_empty() {
            label.push(format!("if {}", text::guard(module, profile, &st.guard)));
        }
        if !st.entry.is_empty() {
            label.push(text::effects(profile, &st.entry));
        }
        let lines: Vec<&str> = label.iter().map(String::as_str).collect();
        match &st.kind {
            StateKind::Compound(children) => {
                self.line(depth, &format!("subgraph cluster_{} {{", s.index()));
                self.line(depth + 1, &format!("label={};", quote(&lines)));
                for &c in children {
                    self.state(c, depth + 1);
                }
                self.line(depth, "}");
            }
            StateKind::Leaf(_) | StateKind::Final(_) => {
                self.line(depth, &format!("s{} [label={}];", s.index(), quote(&lines)));
            }
        }
    }

    fn edges(&mut self) {
        let module = self.module;
        for s in module.tree() {
            let st = &module.states[s];
            if let Some(n) = st.next {
                self.edge(Some(s), n, &[]);
            } else if s == module.root {
                self.edge(Some(s), module.final_state(Outcome::Completed), &[]);
            }
            if st.repeat > 1 {
                self.edge(
                    Some(s),
                    s,
                    &[format!("label={}", quote(&[&format!("×{}", st.repeat)]))],
                );
            }
        }
        for (e, event) in module.events.iter() {
            let dashed = |label: String| vec!["style=dashed".to_string(), format!("label={label}")];
            let target = match event.termination {
                Termination::Jump(t) => Some((t, "jump to")),
                Termination::Final(t) => Some((t, "")),
                Termination::Repeat(Some(t)) => Some((t, "repeat")),
                Termination::Abort(Some(t)) => Some((self.exit(t), "abort")),
                Termination::Repeat(None)
                | Termination::Abort(None)
                | Termination::Next
                | Termination::Continue => None,
            };
            match target {
                Some((t, mode)) => {
                    // An edge into a cluster that holds the scope cannot end at its border: the
                    // label names the state entered.
                    let inside = self.is_cluster(t) && module.is_within(event.scope, t);
                    let note = match (mode, inside) {
                        ("" | "jump to", false) => None,
                        (mode, false) => Some(format!("({mode})")),
                        (mode, true) => Some(format!("({mode} {})", module.states[t].name)),
                    };
                    let label = match &note {
                        Some(note) => quote(&[&event.name, note]),
                        None => quote(&[&event.name]),
                    };
                    self.edge(Some(event.scope), t, &dashed(label));
                }
                // Control stays with whichever leaf the event interrupted: a leaf scope loops on
                // itself, a compound one points at a note saying what happens to that leaf.
                None if !self.is_cluster(event.scope) => {
                    let label = quote(&[
                        &event.name,
                        &format!("({})", interrupted(event.termination)),
                    ]);
                    self.edge(Some(event.scope), event.scope, &dashed(label));
                }
                None => {
                    let note = format!("e{}", e.index());
                    let text = format!("the interrupted leaf: {}", interrupted(event.termination));
                    self.line(
                        1,
                        &format!(
                            "{note} [label={}, style=\"dashed,rounded\", fontsize=9];",
                            quote(&[&text])
                        ),
                    );
                    let tail = self.leaf(event.scope, true).index();
                    let attrs = dashed(quote(&[&event.name])).join(", ");
                    self.line(
                        1,
                        &format!(
                            "s{tail} -> {note} [ltail=cluster_{}, {attrs}];",
                            event.scope.index()
                        ),
                    );
                }
            }
        }
    }

    /// An edge between two states (from the start point when `from` is `None`). A cluster's edge
    /// leaves from its last leaf and enters at its first, clipped at the border unless one end
    /// lies inside the other.
    fn edge(&mut self, from: Option<Handle<State>>, to: Handle<State>, attributes: &[String]) {
        let module = self.module;
        let mut attrs: Vec<String> = Vec::new();
        let tail = match from {
            None => "start".to_string(),
            Some(f) => {
                if self.is_cluster(f) && !module.is_within(to, f) {
                    attrs.push(format!("ltail=cluster_{}", f.index()));
                }
                format!("s{}", self.leaf(f, true).index())
            }
        };
        if self.is_cluster(to) && !from.is_some_and(|f| module.is_within(f, to)) {
            attrs.push(format!("lhead=cluster_{}", to.index()));
        }
        let head = format!("s{}", self.leaf(to, false).index());
        attrs.extend(attributes.iter().cloned());
        let attrs = if attrs.is_empty() {
            String::new()
        } else {
            format!(" [{}]", attrs.join(", "))
        };
        self.line(1, &format!("{tail} -> {head}{attrs};"));
    }

    /// Where control goes when `s` is left for good: the sequence transition of `s` or of its
    /// innermost ancestor that has one, else the mission is completed. (The remaining runs of a
    /// repeating ancestor are not drawn, as a cluster's own edge does not draw them.)
    fn exit(&self, s: Handle<State>) -> Handle<State> {
        let module = self.module;
        module
            .ancestry(s)
            .find_map(|a| module.states[a].next)
            .unwrap_or_else(|| module.final_state(Outcome::Completed))
    }

    fn is_cluster(&self, s: Handle<State>) -> bool {
        matches!(self.module.states[s].kind, StateKind::Compound(_))
    }

    /// The state itself when it is a node, else its last (or first) leaf.
    fn leaf(&self, mut s: Handle<State>, last: bool) -> Handle<State> {
        loop {
            let children = self.module.children(s);
            let next = if last {
                children.last()
            } else {
                children.first()
            };
            match next {
                Some(&c) => s = c,
                None => return s,
            }
        }
    }
}

/// What a termination without a target does to the leaf the event interrupted.
fn interrupted(termination: Termination) -> &'static str {
    match termination {
        Termination::Next => "next",
        Termination::Continue => "continue",
        Termination::Repeat(_) => "repeat",
        Termination::Abort(_) => "abort",
        Termination::Jump(_) | Termination::Final(_) => "",
    }
}

/// A quoted DOT string of centred lines, with quotes and backslashes escaped.
fn quote(lines: &[&str]) -> String {
    let escaped: Vec<String> = lines
        .iter()
        .map(|l| {
            let mut e = String::with_capacity(l.len());
            for c in l.chars() {
                match c {
                    '"' => e.push_str("\\\""),
                    '\\' => e.push_str("\\\\"),
                    '\n' => e.push_str("\\n"),
                    c if c.is_control() => e.push(' '),
                    c => e.push(c),
                }
            }
            e
        })
        .collect();
    format!("\"{}\"", escaped.join("\\n"))
}

#[cfg(test)]
mod tests {
    use super::print;
    use crate::ir::text::tests::sample;
    use crate::profile::Profile;

    struct Graph {
        /// Each node with the clusters it is inside.
        nodes: Vec<(String, Vec<String>)>,
        /// Tail, head, attributes.
        edges: Vec<(String, String, String)>,
    }

    fn is_id(s: &str) -> bool {
        s == "start"
            || (s.len() > 1
                && (s.starts_with('s') || s.starts_with('e'))
                && s[1..].chars().all(|c| c.is_ascii_digit()))
    }

    /// Reads back the nodes, clusters and edges of a printed graph.
    fn read(dot: &str) -> Graph {
        let (mut nodes, mut edges, mut open) = (Vec::new(), Vec::new(), Vec::new());
        for line in dot.lines().map(str::trim) {
            if let Some(cluster) = line.strip_prefix("subgraph ") {
                open.push(cluster.trim_end_matches(" {").to_string());
            } else if line == "}" {
                open.pop();
            } else if let Some((tail, rest)) = line.split_once(" -> ").filter(|(t, _)| is_id(t)) {
                let (head, attrs) = rest.split_once([' ', ';']).unwrap_or((rest, ""));
                edges.push((
                    tail.to_string(),
                    head.to_string(),
                    attrs.trim_end_matches(';').to_string(),
                ));
            } else if let Some((id, _)) = line.split_once(" [").filter(|(id, _)| is_id(id)) {
                nodes.push((id.to_string(), open.clone()));
            }
        }
        Graph { nodes, edges }
    }

    fn clip<'a>(attrs: &'a str, key: &str) -> Option<&'a str> {
        let start = attrs.find(key)? + key.len();
        attrs[start..].split([',', ']']).next()
    }

    #[test]
    fn edges_join_declared_nodes_and_clip_at_their_clusters() {
        let profile = Profile::builtin();
        let module = sample(&profile);
        let dot = print(&module, &profile);
        assert!(
            dot.starts_with("digraph \"Sample \\\"q\\\" \\\\\" {\n"),
            "{dot}"
        );
        let graph = read(&dot);
        let inside = |node: &str, cluster: &str| {
            let (_, clusters) = graph
                .nodes
                .iter()
                .find(|(id, _)| id == node)
                .unwrap_or_else(|| panic!("{node} is declared in\n{dot}"));
            clusters.iter().any(|c| c == cluster)
        };
        for (tail, head, attrs) in &graph.edges {
            inside(tail, "");
            inside(head, "");
            if let Some(c) = clip(attrs, "ltail=") {
                assert!(
                    inside(tail, c) && !inside(head, c),
                    "{tail} -> {head} {attrs}"
                );
            }
            if let Some(c) = clip(attrs, "lhead=") {
                assert!(
                    inside(head, c) && !inside(tail, c),
                    "{tail} -> {head} {attrs}"
                );
            }
        }
        let dashed = graph
            .edges
            .iter()
            .filter(|e| e.2.contains("style=dashed"))
            .count();
        assert_eq!(dashed, module.events.len(), "one dashed edge per event");
        for edge in [
            ("s6", "s4", "[label=\"×3\"]"),
            ("s4", "s4", "[label=\"×2\"]"),
            (
                "s6",
                "s7",
                "[ltail=cluster_3, style=dashed, label=\"Jump\"]",
            ),
            ("s5", "s5", "[style=dashed, label=\"Again\\n(repeat)\"]"),
            (
                "s6",
                "s7",
                "[ltail=cluster_3, style=dashed, label=\"Skip\\n(abort)\"]",
            ),
            (
                "s4",
                "s4",
                "[style=dashed, label=\"Back\\n(jump to Loop)\"]",
            ),
            (
                "s6",
                "e4",
                "[ltail=cluster_3, style=dashed, label=\"Seen\"]",
            ),
            ("s6", "s6", "[style=dashed, label=\"Next one\\n(next)\"]"),
            (
                "s7",
                "s9",
                "[ltail=cluster_0, style=dashed, label=\"Low battery\"]",
            ),
            ("start", "s1", "[lhead=cluster_0]"),
            ("s2", "s4", "[lhead=cluster_3]"),
            ("s6", "s7", "[ltail=cluster_3]"),
        ] {
            let found = graph
                .edges
                .iter()
                .any(|(t, h, a)| (t.as_str(), h.as_str(), a.as_str()) == edge);
            assert!(found, "{edge:?} in\n{dot}");
        }
        assert!(
            dot.contains("e4 [label=\"the interrupted leaf: continue\""),
            "{dot}"
        );
        assert!(
            dot.contains("s9 [label=\"aborted\", shape=doublecircle];"),
            "{dot}"
        );
    }
}

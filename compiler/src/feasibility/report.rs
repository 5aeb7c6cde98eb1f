//! Findings as diagnostics: one code per constraint, on the action, with the numbers, the task
//! or event that leads there, the state the action starts from, and a fix.

use crate::codes::{self, Code};
use crate::diagnostic::Diagnostic;
use crate::ir::{EventTransition, Handle, Module, State as IrState};
use crate::span::Span;
use std::collections::BTreeSet;
use tml_vehicle::feasibility::{Constraint, State as ModelState, Violation, functions};
use tml_vehicle::world::World;

/// Where an action runs: in a task of the main line, in a handler firing during one, or in a
/// task reached after a handler (on the path its termination takes).
#[derive(Debug, Clone, Copy)]
pub enum Place {
    Task(Handle<IrState>),
    Handler {
        event: Handle<EventTransition>,
        during: Handle<IrState>,
    },
    After {
        event: Handle<EventTransition>,
        during: Handle<IrState>,
        task: Handle<IrState>,
    },
}

/// The action a finding is about.
pub struct Site<'a> {
    pub name: &'a str,
    pub span: Span,
    pub place: Place,
    /// The state it starts from, put in words only when a finding is reported.
    pub state: Start,
}

/// The vehicle's state a finding's note describes.
#[derive(Debug, Clone, Copy)]
pub enum Start {
    /// Where the vehicle is before the action is not known.
    Unknown,
    /// The state the action starts from; `lowest` when it is the lowest battery while an event
    /// watches (a handler's action).
    Before { state: ModelState, lowest: bool },
    /// The state right after the action (TML1007).
    After(ModelState),
}

impl Start {
    fn describe(&self) -> String {
        let on = |b: bool| if b { "on" } else { "off" };
        match *self {
            Start::Unknown => "where the vehicle is before this action is not known (after an \
                               EXPLORE_SPACE, a label not memorized on this path or a frame the \
                               world does not have): only its destination was checked"
                .to_string(),
            Start::Before { state: s, lowest } => format!(
                "the action starts with the vehicle {} at {}, {:.2} % of battery{}, {:.2} s into \
                 the mission at the latest, AVOID_OBSTACLES {}",
                if s.airborne {
                    "flying"
                } else {
                    "on the ground"
                },
                show(s.position),
                s.battery,
                if lowest {
                    " (the lowest while the event watches)"
                } else {
                    ""
                },
                s.time,
                on(s.avoid_obstacles)
            ),
            Start::After(s) => format!(
                "after it the vehicle is at {} with {:.2} % of battery, AVOID_OBSTACLES {}",
                show(s.position),
                s.battery,
                on(s.avoid_obstacles)
            ),
        }
    }
}

/// Collects the findings, each (code, action) once.
#[derive(Default)]
pub struct Reporter {
    pub out: Vec<Diagnostic>,
    seen: BTreeSet<(Code, Span)>,
}

impl Reporter {
    pub fn push(&mut self, d: Diagnostic) {
        if self.seen.insert((d.code, d.primary.span)) {
            self.out.push(d);
        }
    }
}

impl Extend<Diagnostic> for Reporter {
    fn extend<I: IntoIterator<Item = Diagnostic>>(&mut self, iter: I) {
        for d in iter {
            self.push(d);
        }
    }
}

/// The code of a violated constraint; `None` for `Ground`, which TML0803/TML0804 report.
pub fn code_of(c: Constraint) -> Option<Code> {
    Some(match c {
        Constraint::Clearance => codes::TOO_CLOSE,
        Constraint::Battery => codes::BATTERY_SHORT,
        Constraint::Speed => codes::TOO_SLOW,
        Constraint::Geofence => codes::OUTSIDE_FENCE,
        Constraint::NoPath => codes::NO_PATH,
        Constraint::PathClearance => codes::STRAIGHT_INTO_OBSTACLE,
        Constraint::Ground => return None,
    })
}

/// What the checks know beyond the violation, for the help line.
pub struct Context<'a> {
    pub module: &'a Module,
    pub world: &'a World,
    pub present: &'a [bool],
    pub radius: f64,
    /// The point c1 was measured at (the destination, the ground below, the take-off point).
    pub point: [f64; 3],
}

pub fn violation(cx: &Context<'_>, site: &Site<'_>, v: &Violation) -> Option<Diagnostic> {
    let code = code_of(v.constraint)?;
    let name = site.name;
    let (headline, help) = match v.constraint {
        Constraint::Clearance => (
            format!("`{name}` takes the vehicle too close to an obstacle"),
            away(cx, v),
        ),
        Constraint::PathClearance => (
            format!("`{name}` flies a straight leg into an obstacle"),
            Some(format!(
                "turn on AVOID_OBSTACLES where this runs (`<skill name=\"AVOID_OBSTACLES\"/>` in {}), \
                 so that the leg is planned around the obstacle",
                place_name(cx.module, site.place)
            )),
        ),
        Constraint::Battery => (
            format!("the battery does not last through `{name}`"),
            Some("land earlier, or shorten the flight before this action".to_string()),
        ),
        Constraint::Speed => (
            format!("`{name}` cannot arrive in time"),
            Some("split the leg into shorter ones, each within the time it has".to_string()),
        ),
        Constraint::Geofence => (
            format!("`{name}` leaves the geofence"),
            Some("keep the destination inside the fence and below the ceiling".to_string()),
        ),
        Constraint::NoPath => (
            format!("`{name}` has no path to its destination"),
            Some(
                "move the destination into free space the vehicle can reach, or fly first to \
                 the altitude it is at (paths are planned at the lower of the two altitudes)"
                    .to_string(),
            ),
        ),
        Constraint::Ground => return None,
    };
    let d = Diagnostic::new(code, format!("{headline}: {}", v.message), site.span)
        .with_primary_message(primary(v));
    Some(finish(cx.module, site, d, help))
}

/// TML1007: after the action the vehicle cannot return to `home` and land.
pub fn no_return(
    module: &Module,
    site: &Site<'_>,
    home: [f64; 3],
    needed: Option<f64>,
    left: f64,
    reserve: f64,
) -> Diagnostic {
    let home = show(home);
    let message = match needed {
        Some(n) => format!(
            "after `{}` the vehicle cannot return to the take-off point {home} and land: that needs \
             {n:.2} % of battery, {:.2} % is left above the {reserve:.2} % reserve",
            site.name,
            left.max(0.0)
        ),
        None => format!(
            "after `{}` the vehicle cannot return to the take-off point {home} and land: \
             AVOID_OBSTACLES finds no path back",
            site.name
        ),
    };
    let d = Diagnostic::new(codes::NO_RETURN, message, site.span)
        .with_primary_message("from here the battery cannot bring the vehicle home");
    let help = "land earlier, or return towards the take-off point before this action";
    finish(module, site, d, Some(help.to_string()))
}

fn finish(module: &Module, site: &Site<'_>, d: Diagnostic, help: Option<String>) -> Diagnostic {
    let d = match site.place {
        Place::Task(task) => d.with_label(
            module.states.span(task),
            format!("in task `{}`", module.state_path(task)),
        ),
        Place::Handler { event, during } => d.with_label(
            module.events.span(event),
            format!(
                "when the event fires during `{}`",
                module.state_path(during)
            ),
        ),
        Place::After {
            event,
            during,
            task,
        } => d
            .with_label(
                module.events.span(event),
                format!(
                    "after event `{}` fires during `{}`",
                    module.events[event].name,
                    module.state_path(during)
                ),
            )
            .with_label(
                module.states.span(task),
                format!("in task `{}`", module.state_path(task)),
            ),
    };
    let d = d.with_note(site.state.describe());
    match help {
        Some(h) => d.with_help(h),
        None => d,
    }
}

fn primary(v: &Violation) -> String {
    match v.constraint {
        Constraint::Clearance | Constraint::PathClearance if v.available < 0.0 => format!(
            "the body overlaps the obstacle by {:.2} m; {:.2} m of clearance needed",
            -v.available, v.needed
        ),
        Constraint::Clearance | Constraint::PathClearance => format!(
            "the body {:.2} m from the obstacle, {:.2} m needed",
            v.available, v.needed
        ),
        Constraint::Battery => format!(
            "needs {:.2} % of battery, {:.2} % is left",
            v.needed,
            v.available.max(0.0)
        ),
        Constraint::Speed => format!("needs {:.2} s, has {:.2} s", v.needed, v.available.max(0.0)),
        Constraint::Geofence => {
            format!("{:.2} m against a limit of {:.2} m", v.needed, v.available)
        }
        Constraint::NoPath => "no path".to_string(),
        Constraint::Ground => String::new(),
    }
}

/// "Move the destination N m away from <obstacle>".
fn away(cx: &Context<'_>, v: &Violation) -> Option<String> {
    let (i, _) = functions::nearest_obstacle(cx.world, cx.present, cx.point, cx.radius)?;
    let by = ((v.needed - v.available) * 100.0 - 1e-6).ceil() / 100.0 + 0.01;
    Some(format!(
        "move the point {by:.2} m further from obstacle `{}`",
        cx.world.obstacles[i].name
    ))
}

fn place_name(module: &Module, place: Place) -> String {
    match place {
        Place::Task(task) | Place::Handler { during: task, .. } | Place::After { task, .. } => {
            format!("task `{}` or a task around it", module.state_path(task))
        }
    }
}

/// A point in messages.
pub fn show(p: [f64; 3]) -> String {
    format!("({:.2}, {:.2}, {:.2})", p[0], p[1], p[2])
}

//! Reading an action's `behavior` and its arguments' `role`s, the data the vehicles bind an
//! action by. Each is checked here, once, so that a vehicle never meets an action it cannot
//! read: the behaviour is a known word, each role one the behaviour has, played once, by an
//! argument of the right type, and the roles the behaviour needs are there. Every problem is
//! TML0702 on the word, with the words it could be.

use super::file::{self, ArgType, Category, FlightClass};
use super::{Argument, Behavior, Direction, Role};
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::span::Span;
use crate::suggest;
use toml::Spanned;

/// The category the paper's Table 2 puts a behaviour in.
pub fn category(behavior: Behavior) -> Category {
    match behavior {
        Behavior::TakeOff | Behavior::Land => Category::TakeoffLanding,
        Behavior::Stabilize | Behavior::Hover => Category::Hover,
        Behavior::GoToPoint
        | Behavior::Move
        | Behavior::MoveForwards
        | Behavior::FlyThroughFrame
        | Behavior::Explore => Category::Translation,
        Behavior::Turn | Behavior::Flip => Category::Rotation,
        Behavior::PickUp | Behavior::Drop => Category::Manipulation,
        Behavior::Memorize => Category::Memory,
    }
}

/// The flight relation of a behaviour's action that does not state one.
pub fn default_flight(behavior: Behavior) -> FlightClass {
    match behavior {
        Behavior::TakeOff => FlightClass::TakeOff,
        Behavior::Land => FlightClass::Land,
        Behavior::Memorize => FlightClass::Any,
        Behavior::Stabilize
        | Behavior::Hover
        | Behavior::GoToPoint
        | Behavior::Move
        | Behavior::MoveForwards
        | Behavior::Turn
        | Behavior::Flip
        | Behavior::FlyThroughFrame
        | Behavior::Explore
        | Behavior::PickUp
        | Behavior::Drop => FlightClass::Airborne,
    }
}

/// The sets of roles of which a behaviour's action must have at least one complete set.
fn needs(behavior: Behavior) -> &'static [&'static [Role]] {
    match behavior {
        Behavior::Hover => &[&[Role::Duration]],
        Behavior::GoToPoint => &[&[Role::Point], &[Role::Offset]],
        Behavior::Move => &[&[Role::Offset], &[Role::Direction, Role::Distance]],
        Behavior::MoveForwards => &[&[Role::Distance]],
        Behavior::Turn => &[&[Role::Heading], &[Role::Angle]],
        Behavior::FlyThroughFrame => &[&[Role::FrameColor]],
        Behavior::TakeOff
        | Behavior::Land
        | Behavior::Stabilize
        | Behavior::Flip
        | Behavior::Explore
        | Behavior::PickUp
        | Behavior::Drop
        | Behavior::Memorize => &[],
    }
}

/// The type an argument playing `role` must have.
fn wants(role: Role) -> Option<ArgType> {
    match role {
        Role::Other => None,
        Role::Point | Role::Offset => Some(ArgType::Point),
        Role::Distance | Role::Duration | Role::Heading | Role::Angle => Some(ArgType::Number),
        Role::Direction | Role::FrameColor => Some(ArgType::Enum),
    }
}

fn words<T: Copy>(all: &[T], word: fn(T) -> &'static str) -> String {
    all.iter()
        .map(|&x| format!("`{}`", word(x)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn unknown(
    what: &str,
    written: &Spanned<String>,
    known: impl Iterator<Item = &'static str> + Clone,
    all: String,
) -> Diagnostic {
    let span = super::load::span_of(written);
    let d = Diagnostic::new(
        codes::PROFILE_INVALID,
        format!("unknown {what} `{}`", written.get_ref()),
        span,
    );
    match suggest::closest(written.get_ref(), known) {
        Some(close) => d.with_help(format!("did you mean `{close}`? The {what}s are {all}")),
        None => d.with_help(format!("the {what}s are {all}")),
    }
}

/// The action's behaviour (`None` when it is not a known word), category and default flight;
/// problems go to `out`.
pub fn behavior(
    action: &file::ActionDef,
    out: &mut Vec<Diagnostic>,
) -> (Option<Behavior>, Category, FlightClass) {
    let Some(behavior) = Behavior::from_word(action.behavior.get_ref().trim()) else {
        out.push(unknown(
            "behaviour",
            &action.behavior,
            Behavior::ALL.iter().map(|b| b.name()),
            words(&Behavior::ALL, Behavior::name),
        ));
        // Recovery: the rest of the action is still checked.
        let category = action
            .category
            .as_ref()
            .map_or(Category::Hover, |c| *c.get_ref());
        return (None, category, FlightClass::Airborne);
    };
    let category = category(behavior);
    if let Some(given) = &action.category
        && *given.get_ref() != category
    {
        out.push(
            Diagnostic::new(
                codes::PROFILE_INVALID,
                format!(
                    "action `{}` has the behaviour `{}`, whose category is {}, not {}",
                    action.name.get_ref(),
                    behavior.name(),
                    category_word(category),
                    category_word(*given.get_ref())
                ),
                super::load::span_of(given),
            )
            .with_help("leave `category` out: the behaviour gives it"),
        );
    }
    (Some(behavior), category, default_flight(behavior))
}

fn category_word(c: Category) -> &'static str {
    match c {
        Category::Translation => "`translation`",
        Category::Rotation => "`rotation`",
        Category::TakeoffLanding => "`takeoff_landing`",
        Category::Manipulation => "`manipulation`",
        Category::Hover => "`hover`",
        Category::Memory => "`memory`",
    }
}

/// The role of one argument, checked against the behaviour (when it is known) and the
/// argument's type.
pub fn role(
    behavior: Option<Behavior>,
    action: &str,
    def: &file::ArgumentDef,
    out: &mut Vec<Diagnostic>,
) -> Role {
    let Some(written) = &def.role else {
        return Role::Other;
    };
    let span = super::load::span_of(written);
    let Some(role) = Role::from_word(written.get_ref().trim()) else {
        out.push(unknown(
            "role",
            written,
            Role::ALL.iter().map(|r| r.name()),
            words(&Role::ALL, Role::name),
        ));
        return Role::Other;
    };
    let invalid = |message: String| Diagnostic::new(codes::PROFILE_INVALID, message, span);
    let Some(behavior) = behavior else {
        return role;
    };
    if role != Role::Other && !behavior.roles().contains(&role) {
        let help = match behavior.roles() {
            [] => format!("the behaviour `{}` reads no argument", behavior.name()),
            roles => format!(
                "the roles of `{}` are {}",
                behavior.name(),
                words(roles, Role::name)
            ),
        };
        out.push(
            invalid(format!(
                "action `{action}`'s behaviour `{}` has no role `{}`",
                behavior.name(),
                role.name()
            ))
            .with_help(help),
        );
        return Role::Other;
    }
    let ty = *def.ty.get_ref();
    if let Some(want) = wants(role)
        && want != ty
        && !(want == ArgType::Number && ty == ArgType::Integer)
    {
        out.push(invalid(format!(
            "an argument playing `{}` must be of type `{}`",
            role.name(),
            type_word(want)
        )));
        return Role::Other;
    }
    if role == Role::Direction {
        for word in &def.values {
            if Direction::from_word(word).is_none() {
                out.push(
                    invalid(format!(
                        "`{word}` of argument `{}` is no direction",
                        def.name.get_ref()
                    ))
                    .with_help(format!(
                        "a `direction` argument's values are direction words: {}",
                        words(&Direction::ALL, Direction::word)
                    )),
                );
            }
        }
    }
    role
}

fn type_word(t: ArgType) -> &'static str {
    match t {
        ArgType::Number => "number",
        ArgType::Integer => "integer",
        ArgType::Point => "point",
        ArgType::Enum => "enum",
        ArgType::Bool => "bool",
        ArgType::Text => "text",
    }
}

/// Each role played once, and the roles the behaviour needs present.
pub fn complete(
    behavior: Behavior,
    action: &Spanned<String>,
    arguments: &[Argument],
    role_spans: &[Option<Span>],
    out: &mut Vec<Diagnostic>,
) {
    for (i, a) in arguments.iter().enumerate() {
        if a.role != Role::Other && arguments[..i].iter().any(|b| b.role == a.role) {
            let span = role_spans[i].unwrap_or_else(|| super::load::span_of(action));
            out.push(Diagnostic::new(
                codes::PROFILE_INVALID,
                format!(
                    "two arguments of action `{}` play the role `{}`",
                    action.get_ref(),
                    a.role.name()
                ),
                span,
            ));
        }
    }
    let has = |r: &Role| arguments.iter().any(|a| a.role == *r);
    let sets = needs(behavior);
    if !sets.is_empty() && !sets.iter().any(|set| set.iter().all(has)) {
        let wanted = sets
            .iter()
            .map(|set| words(set, Role::name).replace(", ", " and "))
            .collect::<Vec<_>>()
            .join(", or ");
        out.push(
            Diagnostic::new(
                codes::PROFILE_INVALID,
                format!(
                    "action `{}`'s behaviour `{}` needs an argument playing {wanted}",
                    action.get_ref(),
                    behavior.name()
                ),
                super::load::span_of(action),
            )
            .with_help("give the argument that carries it `role = \"...\"`"),
        );
    }
}

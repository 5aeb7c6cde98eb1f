//! What an action does physically, as data. A vehicle profile names each action's behaviour and
//! the role each of its arguments plays in it; the program carries both, so the simulator, the
//! scripted vehicle and the feasibility checks bind an action by what it does, never by what it
//! is called. Renaming an action in a profile changes nothing but its name.
//!
//! The words are the profile's (`behavior = "go_to_point"`, `role = "point"`): each behaviour's
//! and role's `name`, with its byte, is its tag in `binary::tags`; the direction words of a
//! `direction` argument's values are written here, once.

/// What an action does to the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum Behavior {
    /// Climb from the ground to the take-off altitude.
    TakeOff = 0,
    /// Descend and land where it is.
    Land = 1,
    /// Hold the position until steady (at most a few seconds).
    Stabilize = 2,
    /// Hover in place for a `duration`.
    Hover = 3,
    /// Fly to a `point` (or a label holding one), or by an `offset` from where it is, facing
    /// along the flight.
    GoToPoint = 4,
    /// Move by an `offset`, or a `distance` in a `direction` relative to the heading, keeping
    /// the heading.
    Move = 5,
    /// Move a `distance` along the heading.
    MoveForwards = 6,
    /// Turn to a `heading`, or by an `angle`.
    Turn = 7,
    /// A flip: a short manoeuvre that ends where it began.
    Flip = 8,
    /// Fly to the frame of a `frame_color` and through it.
    FlyThroughFrame = 9,
    /// Sweep the free space; where it ends is not known beforehand.
    Explore = 10,
    /// Pick up the item below.
    PickUp = 11,
    /// Drop the carried item.
    Drop = 12,
    /// Write the vehicle's position into a label: done at once, commanding nothing.
    Memorize = 13,
}

/// The role an argument plays in its action's behaviour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum Role {
    /// None: the argument means nothing to the vehicle's motion.
    Other = 0,
    /// A destination (x, y, z) in the world frame, or a label that holds one.
    Point = 1,
    /// A displacement (dx, dy, dz) from the current position.
    Offset = 2,
    /// An enumeration whose values are direction words ([`Direction`]).
    Direction = 3,
    /// A distance, m.
    Distance = 4,
    /// A time, s.
    Duration = 5,
    /// An absolute heading, degrees counter-clockwise from +x.
    Heading = 6,
    /// A turn by this many degrees, counter-clockwise.
    Angle = 7,
    /// An enumeration of frame colours.
    FrameColor = 8,
}

/// A direction relative to the vehicle's heading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    Forward,
    Backward,
    Left,
    Right,
    Up,
    Down,
}

impl Behavior {
    /// The behaviour the profile's `word` names.
    pub fn from_word(word: &str) -> Option<Behavior> {
        Behavior::ALL.into_iter().find(|b| b.name() == word)
    }

    /// The roles its arguments may play, each at most once.
    pub fn roles(self) -> &'static [Role] {
        match self {
            Behavior::Hover => &[Role::Duration],
            Behavior::GoToPoint => &[Role::Point, Role::Offset],
            Behavior::Move => &[Role::Offset, Role::Direction, Role::Distance],
            Behavior::MoveForwards => &[Role::Distance],
            Behavior::Turn => &[Role::Heading, Role::Angle],
            Behavior::FlyThroughFrame => &[Role::FrameColor],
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

    /// Whether it commands the vehicle (and so preempts, or is preempted by, another action):
    /// all but [`Behavior::Memorize`], which an event performs at once.
    pub fn commands_vehicle(self) -> bool {
        self != Behavior::Memorize
    }
}

impl Role {
    /// The role the profile's `word` names; [`Role::Other`] (`other`) is what an argument
    /// without `role` plays.
    pub fn from_word(word: &str) -> Option<Role> {
        Role::ALL.into_iter().find(|r| r.name() == word)
    }
}

impl Direction {
    pub const ALL: [Direction; 6] = [
        Direction::Forward,
        Direction::Backward,
        Direction::Left,
        Direction::Right,
        Direction::Up,
        Direction::Down,
    ];

    pub fn word(self) -> &'static str {
        match self {
            Direction::Forward => "forward",
            Direction::Backward => "backward",
            Direction::Left => "left",
            Direction::Right => "right",
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }

    pub fn from_word(word: &str) -> Option<Direction> {
        Direction::ALL.into_iter().find(|d| d.word() == word)
    }

    /// The direction a program's word names (bound by hash, so a stripped program binds too).
    pub fn of(name: &crate::program::Name) -> Option<Direction> {
        Direction::ALL.into_iter().find(|d| name.is(d.word()))
    }

    /// The unit vector in the vehicle's frame: x along the heading, y to its left, z up.
    pub fn body(self) -> [f64; 3] {
        match self {
            Direction::Forward => [1.0, 0.0, 0.0],
            Direction::Backward => [-1.0, 0.0, 0.0],
            Direction::Left => [0.0, 1.0, 0.0],
            Direction::Right => [0.0, -1.0, 0.0],
            Direction::Up => [0.0, 0.0, 1.0],
            Direction::Down => [0.0, 0.0, -1.0],
        }
    }

    /// The unit vector in the world frame for a vehicle heading `yaw_deg`.
    pub fn world(self, yaw_deg: f64) -> [f64; 3] {
        let [f, l, u] = self.body();
        let (s, c) = yaw_deg.to_radians().sin_cos();
        [f * c - l * s, f * s + l * c, u]
    }
}

/// Refuses, at load, a program with an action whose behaviour `vehicle` cannot carry out: the
/// message names the first such action and the behaviour, so that no flight starts that would
/// fail at the request.
pub fn refuse_unsupported(
    program: &crate::Program,
    vehicle: &str,
    supported: &[Behavior],
) -> Result<(), String> {
    match program
        .vocabulary
        .actions
        .iter()
        .find(|a| !supported.contains(&a.behavior))
    {
        Some(a) => Err(format!(
            "{vehicle} cannot carry out action `{}`: it has no `{}` behaviour",
            a.name,
            a.behavior.name()
        )),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_vehicle_without_a_behaviour_refuses_the_program() {
        use crate::program::{Action, Name, Program};
        let mut program = Program::default();
        program.vocabulary.actions.push(Action {
            name: Name::new("BACKFLIP"),
            behavior: Behavior::Flip,
            arguments: Vec::new(),
        });
        let all_but_flip: Vec<Behavior> = Behavior::ALL
            .into_iter()
            .filter(|&b| b != Behavior::Flip)
            .collect();
        assert_eq!(
            refuse_unsupported(&program, "the autopilot", &all_but_flip),
            Err(
                "the autopilot cannot carry out action `BACKFLIP`: it has no `flip` behaviour"
                    .into()
            )
        );
        assert_eq!(refuse_unsupported(&program, "x", &Behavior::ALL), Ok(()));
    }

    #[test]
    fn words_and_bytes_round_trip() {
        for (i, b) in Behavior::ALL.into_iter().enumerate() {
            assert_eq!(b as usize, i);
            assert_eq!(Behavior::from_word(b.name()), Some(b));
            assert_eq!(Behavior::try_from(b as u8), Ok(b));
        }
        for (i, r) in Role::ALL.into_iter().enumerate() {
            assert_eq!(r as usize, i);
            assert_eq!(Role::from_word(r.name()), Some(r));
            assert_eq!(Role::try_from(r as u8), Ok(r));
        }
        for d in Direction::ALL {
            assert_eq!(Direction::from_word(d.word()), Some(d));
        }
        assert!(Behavior::try_from(14).is_err());
        assert!(Role::try_from(9).is_err());
    }

    #[test]
    fn left_is_a_quarter_turn_from_forward() {
        let [x, y, _] = Direction::Left.world(90.0);
        assert!((x + 1.0).abs() < 1e-12 && y.abs() < 1e-12);
        let [x, y, _] = Direction::Forward.world(90.0);
        assert!(x.abs() < 1e-12 && (y - 1.0).abs() < 1e-12);
    }
}

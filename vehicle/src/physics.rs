//! The physical constants the simulator flies by and the feasibility model predicts with, written
//! once so that the two cannot drift apart.

/// Arrival: within this distance of the point, m, slower than this speed, m/s, and with the
/// heading within this of the wanted one, degrees.
pub const ARRIVE_DIST: f64 = 0.05;
pub const ARRIVE_SPEED: f64 = 0.05;
pub const ARRIVE_YAW: f64 = 1.0;
/// Segments shorter than this, m, do not turn the heading when facing the travel.
pub const TURN_MIN: f64 = 0.3;
/// FLIP needs this altitude, m (below the take-off altitude, so a flip right after take-off
/// works), and takes this long, s.
pub const FLIP_MIN_ALTITUDE: f64 = 0.5;
pub const FLIP_TIME: f64 = 1.0;
/// PICK_UP_ITEM works below this altitude, m.
pub const PICK_MAX_ALTITUDE: f64 = 1.5;
/// STABILIZE is done at the latest after this long, s.
pub const STABILIZE_MAX: f64 = 3.0;
/// GO_TO_RECTANGLE flies through the frame: from this far before its centre to this far beyond.
pub const THROUGH: f64 = 1.0;

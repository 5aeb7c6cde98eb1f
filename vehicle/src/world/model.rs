//! The world as the simulator uses it: plain data, already checked (`super::parse` builds it from
//! a TOML file and refuses anything inconsistent, so the simulator never checks again).
//!
//! Units: metres, seconds, degrees (headings counter-clockwise from +x), percent of battery.
//! The frame is the mission's: x east, y north, z up; the ground is z = 0.

use nalgebra::{Point2, Point3, Vector2};

#[derive(Debug, Clone, PartialEq)]
pub struct World {
    pub name: String,
    /// The flyable volume: x and y from `min` to `max`, z from 0 to `ceiling`.
    pub bounds: Bounds,
    pub start: Pose,
    pub vehicle: VehicleSpec,
    pub battery: BatterySpec,
    pub sensors: SensorSpec,
    pub obstacles: Vec<Obstacle>,
    pub markers: Vec<Marker>,
    pub items: Vec<Item>,
    pub buckets: Vec<Bucket>,
    pub frames: Vec<Frame>,
    pub zones: Vec<Zone>,
    /// Sorted by time (stable for equal times: file order). An obstacle that appears is not a
    /// fault here but an [`Obstacle`] with `appears_at`.
    pub faults: Vec<Fault>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min: Point2<f64>,
    pub max: Point2<f64>,
    pub ceiling: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub position: Point3<f64>,
    pub yaw_deg: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleSpec {
    /// Horizontal speed limit, m/s.
    pub max_speed: f64,
    pub max_climb_rate: f64,
    pub max_descent_rate: f64,
    /// Acceleration limit, m/s^2.
    pub max_acceleration: f64,
    pub max_yaw_rate_deg: f64,
    pub takeoff_altitude: f64,
    pub takeoff_time: f64,
    pub landing_speed: f64,
    /// The vehicle's radius for collisions, m.
    pub radius: f64,
    /// The clearance path planning keeps from obstacles beyond `radius`, m.
    pub clearance: f64,
    /// The planning grid's cell size, m.
    pub grid_cell: f64,
    /// An action that has not finished after this long fails with reason `timeout`.
    pub action_timeout: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatterySpec {
    /// Charge at the start, percent.
    pub initial: f64,
    /// Percent per second while airborne.
    pub per_second_airborne: f64,
    /// Percent per metre travelled (horizontal and vertical alike).
    pub per_metre: f64,
    /// Percent per second per active skill.
    pub per_second_per_skill: f64,
    /// Percent per second per carried item.
    pub per_second_per_item: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorSpec {
    /// The front camera's field of view, degrees.
    pub camera_h_fov_deg: f64,
    pub camera_v_fov_deg: f64,
    /// Markers are seen between these distances, m.
    pub marker_min_range: f64,
    pub marker_max_range: f64,
    /// A marker is seen only when the camera is within this angle of its facing direction.
    pub marker_max_incidence_deg: f64,
    /// Items and buckets are recognized inside a downward disc of this radius, m.
    pub footprint_radius: f64,
    /// Frames are seen up to this distance, m (and within the camera's field of view).
    pub frame_max_range: f64,
    /// The standard deviation of the position estimate's error, m, fresh each tick in x and y
    /// (0: exact).
    pub position_noise: f64,
    /// The probability that a marker in view is missed in a tick (0: never).
    pub marker_miss: f64,
    /// The probability that an item or a bucket in the footprint is missed in a tick (0: never).
    pub item_miss: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    pub name: String,
    pub shape: Shape,
    /// From the ground up, m.
    pub height: f64,
    /// When it appears, s; `None` for always there (the world file's `obstacle` fault sets it).
    pub appears_at: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// An axis-aligned box: centre and full size in x and y.
    Box {
        center: Point2<f64>,
        size: Vector2<f64>,
    },
    Cylinder {
        center: Point2<f64>,
        radius: f64,
    },
}

/// An ArUco-like marker: an identifier on a vertical face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker {
    pub id: u32,
    pub position: Point3<f64>,
    /// The direction the marker faces, degrees.
    pub facing_deg: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// As the profile's parameters name it: `A` for `Item A found`.
    pub name: String,
    pub position: Point3<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Bucket {
    /// `A` for `Bucket A found`; an item dropped into a bucket of its name is delivered.
    pub name: String,
    pub position: Point3<f64>,
    pub radius: f64,
}

/// A coloured frame (a door or a window) the vehicle can fly to and through.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// One of the profile's `frame color` words.
    pub color: String,
    /// The centre of the opening.
    pub center: Point3<f64>,
    pub width: f64,
    pub height: f64,
    /// The direction the frame faces (its normal), degrees.
    pub facing_deg: f64,
}

/// A named area on the ground, for tests and plots (the operating zone).
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    pub name: String,
    pub min: Point2<f64>,
    pub max: Point2<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    /// Simulated seconds from the start.
    pub at: f64,
    pub kind: FaultKind,
}

#[derive(Debug, Clone, PartialEq)]
pub enum FaultKind {
    /// The next request of `action` (or of any action when `None`) at or after `at` fails with
    /// `reason` (one of `ACTION_FAILURE`'s words: `timeout`, `general`).
    ActionFailure {
        action: Option<String>,
        reason: String,
    },
    /// The charge drops by `percent` at once.
    BatteryDrop { percent: f64 },
    /// The drain rates are multiplied by `factor` from `at` on.
    BatteryDrain { factor: f64 },
    /// A constant push, m/s, added to the velocity for `duration` s.
    WindGust {
        velocity: Vector2<f64>,
        duration: f64,
    },
    /// The position estimate drifts by `drift` m/s for `duration` s (the vehicle believes it is
    /// where it is not; SELF_LOCATE_BY_MARKERS corrects it when a marker is in view).
    LocalizationLoss { drift: Vector2<f64>, duration: f64 },
    /// Marker `id` (every marker when `None`) is not seen for `duration` s.
    MarkerDropout { id: Option<u32>, duration: f64 },
}
